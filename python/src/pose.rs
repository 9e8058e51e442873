//! `Design.pose`: every matrix and index at one pose, the force analysis and the interfering
//! cables, by the functions `cdpr pose` calls ([`cdpr::Robot::analyse`],
//! [`cdpr::statics::pose_forces`], [`cdpr::interference::Interference::at`]).

use crate::design::platform_name;
use crate::evaluate::RIGID_NOTE;
use crate::{arg_error, convert, design_error};
use cdpr::forces::ForceSpec;
use cdpr::interference::{Interference, Report};
use cdpr::{Platform, Robot};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The result of Design.pose(x, y, phi): what `cdpr pose DESIGN.json X Y [PHI]` prints.
///
/// - A (wrench matrix, n x m), J (Jacobian, m x n), K (stiffness matrix, n x n): float64
///   arrays, n = 2 (point) or 3 (rigid; the moment row of A in N m per N);
/// - lengths (k), unit_vectors (k x 2), total_lengths (m): float64 arrays;
/// - indices: dict dexterity, stiffness_index, stiffness_magnitude (None where undefined),
///   wrench_closure (bool);
/// - forces: None without a forces section, else dict wrench_feasible (bool),
///   capacity_margin (N or None), tensions (float64 array of m, N, or None when no tensions
///   within the bounds hold the load), tension_margin (N or None);
/// - interference: list of (i, j) cable pairs that touch (from 1), platform_crossing: list of
///   the cables (from 1) that cross the platform;
/// - x, y, phi (None for a point platform), name, platform, characteristic_length, note.
#[pyclass(module = "cdpr", frozen)]
pub struct Pose {
    /// The design's name.
    #[pyo3(get)]
    name: String,
    /// "point" or "rigid".
    #[pyo3(get)]
    platform: &'static str,
    /// x, metres.
    #[pyo3(get)]
    x: f64,
    /// y, metres.
    #[pyo3(get)]
    y: f64,
    /// phi, radians (None for a point platform).
    #[pyo3(get)]
    phi: Option<f64>,
    /// The wrench matrix A, n x m.
    #[pyo3(get, name = "A")]
    a: Py<PyArray2<f64>>,
    /// The Jacobian J, m x n.
    #[pyo3(get, name = "J")]
    j: Py<PyArray2<f64>>,
    /// The stiffness matrix K, n x n, N/m.
    #[pyo3(get, name = "K")]
    k: Py<PyArray2<f64>>,
    /// Cable lengths, k.
    #[pyo3(get)]
    lengths: Py<PyArray1<f64>>,
    /// Unit vectors along the cables (platform to base), k x 2.
    #[pyo3(get)]
    unit_vectors: Py<PyArray2<f64>>,
    /// Summed lengths per actuator, m.
    #[pyo3(get)]
    total_lengths: Py<PyArray1<f64>>,
    /// The local indices.
    #[pyo3(get)]
    indices: Py<PyDict>,
    /// The force analysis (None without a forces section).
    #[pyo3(get)]
    forces: Option<Py<PyDict>>,
    /// Interfering cable pairs (from 1).
    #[pyo3(get)]
    interference: Vec<(usize, usize)>,
    /// Cables (from 1) crossing the platform.
    #[pyo3(get)]
    platform_crossing: Vec<usize>,
    /// L of a rigid platform, metres.
    #[pyo3(get)]
    characteristic_length: Option<f64>,
    /// What L does to the indices (rigid platforms).
    #[pyo3(get)]
    note: Option<&'static str>,
}

#[pymethods]
impl Pose {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "<cdpr.Pose '{}' at x={}, y={}{}: indices={}>",
            self.name,
            self.x,
            self.y,
            self.phi.map_or(String::new(), |p| format!(", phi={p}")),
            self.indices.bind(py).repr()?
        ))
    }
}

/// `Design.pose` (documented there).
pub(crate) fn run(
    py: Python<'_>,
    design: &cdpr::Design,
    x: f64,
    y: f64,
    phi: Option<f64>,
) -> PyResult<Pose> {
    let phi = match (design.platform, phi) {
        (Platform::Point, Some(_)) => {
            return Err(arg_error(
                py,
                "phi",
                "a point platform has no orientation: leave phi out, or set platform to \
                 \"rigid\"",
            ));
        }
        (Platform::Point, None) => None,
        (Platform::Rigid, phi) => Some(phi.unwrap_or(design.workspace.phi)),
    };
    let computed = py.detach(|| -> cdpr::Result<_> {
        let robot = Robot::new(design)?;
        let p = phi.unwrap_or(0.0);
        let a = robot.analyse(x, y, p)?;
        let forces =
            ForceSpec::new(design)?.map(|spec| cdpr::statics::pose_forces(&robot, &spec, &a, p));
        let mut contacts = Report::new();
        Interference::new(design)?.at(x, y, p, &mut contacts);
        Ok((a, forces, contacts))
    });
    let (a, forces, contacts) = computed.map_err(|e| design_error(py, &e))?;
    let indices = PyDict::new(py);
    indices.set_item("dexterity", a.indices.dexterity)?;
    indices.set_item("stiffness_index", a.indices.stiffness_index)?;
    indices.set_item("stiffness_magnitude", a.indices.stiffness_magnitude)?;
    indices.set_item("wrench_closure", a.indices.wrench_closure)?;
    let forces = match forces {
        None => None,
        Some(f) => {
            let d = PyDict::new(py);
            d.set_item("wrench_feasible", f.wrench_feasible)?;
            d.set_item("capacity_margin", f.capacity_margin)?;
            let t = f.tensions.as_deref().map(|t| convert::vector(py, t));
            d.set_item("tensions", t)?;
            d.set_item("tension_margin", f.tension_margin)?;
            Some(d.unbind())
        }
    };
    let uv: Vec<Vec<f64>> = a.unit_vectors.iter().map(|u| u.to_vec()).collect();
    let unit_vectors = PyArray2::from_vec2(py, &uv)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let rigid = design.platform == Platform::Rigid;
    Ok(Pose {
        name: design.name.clone(),
        platform: platform_name(design.platform),
        x,
        y,
        phi,
        a: convert::matrix(py, &a.wrench_matrix).unbind(),
        j: convert::matrix(py, &a.jacobian).unbind(),
        k: convert::matrix(py, &a.stiffness_matrix).unbind(),
        lengths: convert::vector(py, &a.lengths).unbind(),
        unit_vectors: unit_vectors.unbind(),
        total_lengths: convert::vector(py, &a.total_lengths).unbind(),
        indices: indices.unbind(),
        forces,
        interference: contacts.pairs().map(|[i, j]| (i, j)).collect(),
        platform_crossing: contacts.platform_crossing().collect(),
        characteristic_length: a.characteristic_length,
        note: rigid.then_some(RIGID_NOTE),
    })
}
