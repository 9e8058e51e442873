//! `Design.motion`: the design's `trajectory` evaluated at every sample, by the functions
//! `cdpr motion` calls ([`cdpr::motion::Motion::new`], [`cdpr::motion::Motion::run`]), with
//! the GIL released; the samples come out as numpy arrays (one row a sample), the summary and
//! the infeasible intervals as the command's JSON gives them.

use crate::design::platform_name;
use crate::{convert, design_error};
use cdpr::motion::{Motion as CoreMotion, Path};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// The result of Design.motion(dt): what `cdpr motion DESIGN.json [--dt DT]` prints, the
/// samples as arrays (n samples, n = 2 degrees of freedom for a point platform, 3 for a rigid
/// one, k cables, m actuators), NaN where the command prints null:
///
/// - t (n,): the sample times, s;
/// - pose, velocity, acceleration (n, dof): [x, y(, phi)], their rates and accelerations;
/// - lengths (n, k): cable lengths, m; actuator_lengths, actuator_speeds (n, m): q = C l, m,
///   and its rate, m/s (NaN where a cable has zero length);
/// - tensions (n, m), N: NaN in the rows where no tensions within the bounds hold the
///   required wrench (and everywhere without a forces section);
/// - tension_margin, capacity_margin (n,), N: NaN where undefined or without forces;
/// - wrench_feasible (n,) bool (None without a forces section), wrench_closure (n,) bool;
/// - infeasible_samples (n,) bool: not wrench-feasible (without forces: not in wrench
///   closure) or a cable interferes;
/// - interference: per sample, the (i, j) cable pairs that touch (from 1); platform_crossing:
///   per sample, the cables (from 1) that cross the platform;
/// - summary: dict, the command's `summary` (samples, duration, infeasible_samples, columns
///   [{name, min, max, mean, defined}], actuators [{actuator, max_speed, max_speed_t,
///   max_tension, max_tension_t}]);
/// - infeasible: list of [t0, t1], the infeasible intervals, s;
/// - name, platform.
#[pyclass(module = "cdpr", frozen)]
pub struct Motion {
    /// The design's name.
    #[pyo3(get)]
    name: String,
    /// "point" or "rigid".
    #[pyo3(get)]
    platform: &'static str,
    /// Sample times, s, (n,).
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// Poses, (n, dof).
    #[pyo3(get)]
    pose: Py<PyArray2<f64>>,
    /// Velocities, (n, dof).
    #[pyo3(get)]
    velocity: Py<PyArray2<f64>>,
    /// Accelerations, (n, dof).
    #[pyo3(get)]
    acceleration: Py<PyArray2<f64>>,
    /// Cable lengths, m, (n, k).
    #[pyo3(get)]
    lengths: Py<PyArray2<f64>>,
    /// Actuator lengths q = C l, m, (n, m).
    #[pyo3(get)]
    actuator_lengths: Py<PyArray2<f64>>,
    /// Actuator speeds, m/s, (n, m).
    #[pyo3(get)]
    actuator_speeds: Py<PyArray2<f64>>,
    /// Tensions, N, (n, m), NaN rows where none hold the wrench.
    #[pyo3(get)]
    tensions: Py<PyArray2<f64>>,
    /// Tension margin, N, (n,), NaN where undefined.
    #[pyo3(get)]
    tension_margin: Py<PyArray1<f64>>,
    /// Capacity margin, N, (n,), NaN where undefined.
    #[pyo3(get)]
    capacity_margin: Py<PyArray1<f64>>,
    /// Wrench feasibility, (n,) bool; None without a forces section.
    #[pyo3(get)]
    wrench_feasible: Option<Py<PyArray1<bool>>>,
    /// Wrench closure, (n,) bool.
    #[pyo3(get)]
    wrench_closure: Py<PyArray1<bool>>,
    /// Infeasible samples, (n,) bool.
    #[pyo3(get)]
    infeasible_samples: Py<PyArray1<bool>>,
    /// Per sample, the interfering cable pairs (from 1).
    #[pyo3(get)]
    interference: Vec<Vec<(usize, usize)>>,
    /// Per sample, the cables (from 1) crossing the platform.
    #[pyo3(get)]
    platform_crossing: Vec<Vec<usize>>,
    /// The command's `summary`.
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// The infeasible intervals [t0, t1], s.
    #[pyo3(get)]
    infeasible: Vec<[f64; 2]>,
}

#[pymethods]
impl Motion {
    /// Number of samples.
    fn __len__(&self, py: Python<'_>) -> usize {
        self.t.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "<cdpr.Motion '{}': {} samples, {} infeasible intervals>",
            self.name,
            self.__len__(py),
            self.infeasible.len()
        )
    }
}

/// An (n, cols) float64 array of the rows `row(i)` (each `cols` long).
fn rows<'a>(
    py: Python<'_>,
    n: usize,
    cols: usize,
    row: impl Fn(usize) -> &'a [f64],
) -> PyResult<Py<PyArray2<f64>>> {
    let flat: Vec<f64> = (0..n).flat_map(|i| row(i).iter().copied()).collect();
    let a = Array2::from_shape_vec((n, cols), flat)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).unbind())
}

/// An (n,) float64 array, NaN for None.
fn column(py: Python<'_>, v: &[Option<f64>]) -> Py<PyArray1<f64>> {
    let v: Vec<f64> = v.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
    PyArray1::from_vec(py, v).unbind()
}

/// `Design.motion` (documented there).
pub(crate) fn run(py: Python<'_>, design: &cdpr::Design, dt: Option<f64>) -> PyResult<Motion> {
    if let (Some(dt), Some(tr)) = (dt, &design.trajectory) {
        // the core names the command's --dt; here the argument is dt
        cdpr::motion::validate_time_step(tr, dt, "dt").map_err(|e| design_error(py, &e))?;
    }
    let computed = py.detach(|| -> cdpr::Result<(Path, usize)> {
        let motion = CoreMotion::new(design, dt)?;
        Ok((motion.run(), motion.robot().dof()))
    });
    let (path, dof) = computed.map_err(|e| design_error(py, &e))?;
    arrays(py, design, &path, dof)
}

/// The arrays and lists of a computed path.
fn arrays(py: Python<'_>, design: &cdpr::Design, path: &Path, dof: usize) -> PyResult<Motion> {
    let n = path.len();
    let (k, m) = (path.k, path.m);
    let nan_row = vec![f64::NAN; m];
    let wrench_feasible = path.forces.then(|| {
        let v: Vec<bool> = path
            .wrench_feasible
            .iter()
            .map(|w| *w == Some(true))
            .collect();
        PyArray1::from_vec(py, v).unbind()
    });
    Ok(Motion {
        name: design.name.clone(),
        platform: platform_name(design.platform),
        t: convert::vector(py, &path.t).unbind(),
        pose: rows(py, n, dof, |i| &path.pose[i][..dof])?,
        velocity: rows(py, n, dof, |i| &path.velocity[i][..dof])?,
        acceleration: rows(py, n, dof, |i| &path.acceleration[i][..dof])?,
        lengths: rows(py, n, k, |i| path.lengths(i))?,
        actuator_lengths: rows(py, n, m, |i| path.actuator_lengths(i))?,
        actuator_speeds: rows(py, n, m, |i| path.actuator_speeds(i))?,
        tensions: rows(py, n, m, |i| path.tensions(i).unwrap_or(&nan_row))?,
        tension_margin: column(py, &path.tension_margin),
        capacity_margin: column(py, &path.capacity_margin),
        wrench_feasible,
        wrench_closure: PyArray1::from_slice(py, &path.wrench_closure).unbind(),
        infeasible_samples: PyArray1::from_slice(py, &path.infeasible_samples).unbind(),
        interference: (0..n)
            .map(|i| path.interference(i).iter().map(|&[a, b]| (a, b)).collect())
            .collect(),
        platform_crossing: (0..n).map(|i| path.platform_crossing(i).to_vec()).collect(),
        summary: convert::ser_to_py(py, &cdpr::motion::Summary::of(path))?.unbind(),
        infeasible: path.infeasible.clone(),
    })
}
