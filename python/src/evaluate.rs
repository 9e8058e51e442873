//! `Design.evaluate`: the global indices over the workspace grid and the maps, computed by the
//! functions `cdpr eval` calls ([`cdpr::grid::evaluate`] with maps, [`cdpr::grid::evaluate_rows`]
//! without, then the interference-free and orientation workspaces), with the GIL released.
//! The global indices come out as the `global` object of `cdpr eval`'s JSON; the maps as
//! (ny, nx) float64 arrays with NaN where undefined.

use crate::design::platform_name;
use crate::{arg_error, convert, design_error};
use cdpr::grid::{self, AverageOver, GlobalIndices, Grid};
use cdpr::interference::{self, Interference};
use cdpr::orientation::{self, OrientationGlobal};
use cdpr::{Platform, Robot};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The note `cdpr eval` and `cdpr pose` print beside the characteristic length of a rigid
/// platform (the CLI's `eval::RIGID_NOTE`, in a private module; the tests compare the two).
pub(crate) const RIGID_NOTE: &str = "rotation scaled by L: the indices use the moment row of A \
                                     divided by L (N m -> N), so K is in N/m throughout";

/// The result of Design.evaluate(): the global indices and the maps over the workspace grid.
///
/// - global_: dict, the "global" object of `cdpr eval`'s JSON: gdi, gsi, gsm (None when no
///   pose of the averaging set has them), wcw, averaged_over, averaged_poses,
///   wrench_closure_poses, undefined {dexterity, stiffness_index, stiffness_magnitude}, with
///   a forces section wfw and capacity, interference_free, and with phi_range orientation.
/// - maps: dict of name -> (ny, nx) float64 array, row 0 at y_min, column 0 at x_min, NaN
///   where the index is undefined; 0/1 maps hold 0.0 and 1.0. The names are those of
///   `cdpr eval --maps`: dexterity, stiffness_index, stiffness_magnitude, wrench_closure,
///   (forces) wrench_feasible, capacity_margin, interference_free, (phi_range)
///   orientation_fraction, (phi_range and forces) orientation_fraction_wrench_feasible.
///   Each is also an attribute: ev.dexterity is ev.maps["dexterity"]. Empty with maps=False.
/// - x, y: the cell centres along x (nx values) and y (ny values), metres.
/// - grid: dict x [min, max], y [min, max], nx, ny, phi, as `cdpr eval` prints it.
/// - name, platform, poses, characteristic_length and note (rigid platforms).
#[pyclass(module = "cdpr", frozen)]
pub struct Evaluation {
    /// The design's name.
    #[pyo3(get)]
    name: String,
    /// "point" or "rigid".
    #[pyo3(get)]
    platform: &'static str,
    /// nx * ny.
    #[pyo3(get)]
    poses: usize,
    /// The grid: x, y (ranges), nx, ny, phi.
    #[pyo3(get)]
    grid: Py<PyDict>,
    /// The global indices (the "global" object of `cdpr eval`).
    #[pyo3(get, name = "global_")]
    global: Py<PyDict>,
    /// The maps by name, (ny, nx) float64 arrays.
    #[pyo3(get)]
    maps: Py<PyDict>,
    /// Cell centres along x.
    #[pyo3(get)]
    x: Py<PyArray1<f64>>,
    /// Cell centres along y.
    #[pyo3(get)]
    y: Py<PyArray1<f64>>,
    /// L of a rigid platform, metres (None for a point platform).
    #[pyo3(get)]
    characteristic_length: Option<f64>,
    /// What L does to the indices (rigid platforms).
    #[pyo3(get)]
    note: Option<&'static str>,
}

#[pymethods]
impl Evaluation {
    /// A map by name (ev.dexterity is ev.maps["dexterity"]).
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        match self.maps.bind(py).get_item(name)? {
            Some(v) => Ok(v.unbind()),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "'Evaluation' has no attribute or map '{name}'"
            ))),
        }
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let g = self.grid.bind(py);
        let names: Vec<String> = self.maps.bind(py).keys().extract()?;
        Ok(format!(
            "<cdpr.Evaluation '{}': {}x{} grid, global_={}, maps=[{}]>",
            self.name,
            g.get_item("nx")?.map_or(0, |v| v.extract().unwrap_or(0)),
            g.get_item("ny")?.map_or(0, |v| v.extract().unwrap_or(0)),
            self.global.bind(py).repr()?,
            names.join(", ")
        ))
    }
}

/// What the core computes (without the GIL), before conversion.
struct Computed {
    design: cdpr::Design,
    grid: Grid,
    gi: GlobalIndices,
    forces: bool,
    characteristic_length: Option<f64>,
    interference_free: f64,
    orientation: Option<OrientationGlobal>,
    maps: Vec<(&'static str, Map)>,
}

/// A map as the core gives it (row-major, x fastest, row 0 at y_min).
enum Map {
    /// NaN where undefined.
    F32(Vec<f32>),
    /// 0/1.
    U8(Vec<u8>),
}

impl Map {
    /// Widens the values into `out` (as many), exactly.
    fn widen_into(&self, out: &mut [f64]) {
        match self {
            Map::F32(v) => out.iter_mut().zip(v).for_each(|(o, &x)| *o = f64::from(x)),
            Map::U8(v) => out.iter_mut().zip(v).for_each(|(o, &x)| *o = f64::from(x)),
        }
    }
}

/// The maps as (ny, nx) float64 numpy arrays. numpy allocates them (it backs large arrays
/// with huge pages, a few page faults instead of thousands) and the values are widened into
/// them with the GIL released.
fn arrays<'py>(
    py: Python<'py>,
    maps: &[(&'static str, Map)],
    nx: usize,
    ny: usize,
) -> PyResult<Bound<'py, PyDict>> {
    if maps.is_empty() {
        // maps=False: the GIL is let go once, around the computation (a test relies on it)
        return Ok(PyDict::new(py));
    }
    // SAFETY: new arrays, C-contiguous, filled below before any Python code sees them.
    let made: Vec<Bound<'py, PyArray2<f64>>> = maps
        .iter()
        .map(|_| unsafe { PyArray2::<f64>::new(py, [ny, nx], false) })
        .collect();
    let mut slices = Vec::with_capacity(made.len());
    for a in &made {
        // SAFETY: each array is ours alone until returned; one slice per array.
        let s = unsafe { a.as_slice_mut() }
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        slices.push(s);
    }
    py.detach(|| {
        for ((_, m), out) in maps.iter().zip(slices) {
            m.widen_into(out);
        }
    });
    let d = PyDict::new(py);
    for ((name, _), a) in maps.iter().zip(made) {
        d.set_item(*name, a)?;
    }
    Ok(d)
}

/// The core's part of `cdpr eval` (its `run` and `workspaces::evaluate`), maps as arrays.
fn compute(design: cdpr::Design, over: AverageOver, with_maps: bool) -> cdpr::Result<Computed> {
    let robot = Robot::new(&design)?;
    let g = Grid::of(&robot);
    let (maps, acc) = if with_maps {
        let (m, a) = grid::evaluate(&robot, &g);
        (Some(m), a)
    } else {
        (None, grid::evaluate_rows(&robot, &g, 0..g.ny, None))
    };
    let gi = acc.global(over);
    let f = Interference::new(robot.design())?;
    let (free, count) = interference::interference_map(&f, &g);
    let orient = design
        .workspace
        .phi_samples()
        .map(|phis| orientation::evaluate(&robot, &g, &phis));
    let forces = robot.forces().is_some();
    let mut out = Vec::new();
    if let Some(m) = maps {
        out.push(("dexterity", Map::F32(m.dexterity)));
        out.push(("stiffness_index", Map::F32(m.stiffness_index)));
        out.push(("stiffness_magnitude", Map::F32(m.stiffness_magnitude)));
        out.push(("wrench_closure", Map::U8(m.wrench_closure)));
        if forces {
            out.push(("wrench_feasible", Map::U8(m.wrench_feasible)));
            out.push(("capacity_margin", Map::F32(m.capacity_margin)));
        }
        out.push(("interference_free", Map::U8(free)));
        if let Some((om, _)) = &orient {
            out.push(("orientation_fraction", Map::F32(om.fraction())));
            if !om.feasible.is_empty() {
                let ff = om.feasible_fraction();
                out.push(("orientation_fraction_wrench_feasible", Map::F32(ff)));
            }
        }
    }
    let rigid = design.platform == Platform::Rigid;
    Ok(Computed {
        characteristic_length: rigid.then(|| robot.characteristic_length()),
        design,
        grid: g,
        gi,
        forces,
        interference_free: count.ratio(),
        orientation: orient.as_ref().map(|(_, c)| c.global()),
        maps: out,
    })
}

/// The "global" object of `cdpr eval`, in its order.
fn global_dict<'py>(
    py: Python<'py>,
    c: &Computed,
    over: AverageOver,
) -> PyResult<Bound<'py, PyDict>> {
    let gi = &c.gi;
    let d = PyDict::new(py);
    d.set_item("gdi", gi.gdi)?;
    d.set_item("gsi", gi.gsi)?;
    d.set_item("gsm", gi.gsm)?;
    d.set_item("wcw", gi.wcw)?;
    d.set_item("averaged_over", gi.averaged_over.name())?;
    let averaged = match over {
        AverageOver::Wcw => gi.wrench_closure_poses,
        AverageOver::Grid => gi.poses,
    };
    d.set_item("averaged_poses", averaged)?;
    d.set_item("wrench_closure_poses", gi.wrench_closure_poses)?;
    let u = PyDict::new(py);
    u.set_item("dexterity", gi.undefined[0])?;
    u.set_item("stiffness_index", gi.undefined[1])?;
    u.set_item("stiffness_magnitude", gi.undefined[2])?;
    d.set_item("undefined", u)?;
    if c.forces {
        d.set_item("wfw", gi.wfw)?;
        d.set_item("capacity", gi.capacity)?;
    }
    d.set_item("interference_free", c.interference_free)?;
    if let Some(o) = &c.orientation {
        d.set_item("orientation", convert::ser_to_py(py, o)?)?;
    }
    Ok(d)
}

/// `Design.evaluate` (documented there).
pub(crate) fn run(
    py: Python<'_>,
    design: &cdpr::Design,
    nx: Option<i64>,
    ny: Option<i64>,
    over: &str,
    maps: bool,
) -> PyResult<Evaluation> {
    let over: AverageOver = over
        .parse()
        .map_err(|e: cdpr::Error| arg_error(py, "over", &e.to_string()))?;
    let mut design = design.clone();
    for (arg, v, slot) in [
        ("nx", nx, &mut design.workspace.nx),
        ("ny", ny, &mut design.workspace.ny),
    ] {
        if let Some(v) = v {
            *slot = usize::try_from(v).ok().filter(|&n| n > 0).ok_or_else(|| {
                arg_error(
                    py,
                    arg,
                    &format!("{v} is not a number of cells: give 1 or more"),
                )
            })?;
        }
    }
    let c = py
        .detach(|| compute(design, over, maps))
        .map_err(|e| design_error(py, &e))?;
    let g = &c.grid;
    let grid = PyDict::new(py);
    grid.set_item("x", g.x.to_vec())?;
    grid.set_item("y", g.y.to_vec())?;
    grid.set_item("nx", g.nx)?;
    grid.set_item("ny", g.ny)?;
    grid.set_item("phi", g.phi)?;
    let xs: Vec<f64> = (0..g.nx).map(|i| g.x_at(i)).collect();
    let ys: Vec<f64> = (0..g.ny).map(|r| g.y_at(r)).collect();
    let global = global_dict(py, &c, over)?;
    let rigid = c.design.platform == Platform::Rigid;
    let out = arrays(py, &c.maps, g.nx, g.ny)?;
    Ok(Evaluation {
        name: c.design.name.clone(),
        platform: platform_name(c.design.platform),
        poses: c.gi.poses,
        grid: grid.unbind(),
        global: global.unbind(),
        maps: out.unbind(),
        x: PyArray1::from_vec(py, xs).unbind(),
        y: PyArray1::from_vec(py, ys).unbind(),
        characteristic_length: c.characteristic_length,
        note: rigid.then_some(RIGID_NOTE),
    })
}
