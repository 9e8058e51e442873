//! `cdpr.Design`: a validated design file ([`cdpr::Design`]), made from a dict, a path, the
//! JSON text, a preset or a share link; `cdpr.preset`, `cdpr.presets`.

use crate::{arg_error, convert, design_error};
use cdpr::Platform;
use cdpr::link::{self, LinkState};
use cdpr::presets as builtin;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};

/// A design of a planar cable-driven parallel robot: the design file's model, validated.
///
/// Design(model) takes the design file as a dict (the JSON's structure), as the JSON text
/// (a str starting with "{"), or as the path of a design file (a str or os.PathLike); or
/// another Design. It is checked as `cdpr eval` checks a file: a problem raises
/// cdpr.DesignError naming the field (e.g. "cables[1].base[0]").
///
/// Also: cdpr.preset(name), Design.from_link(link).
///
/// Methods: evaluate(nx, ny, over) -> Evaluation (global indices and maps), pose(x, y, phi)
/// -> Pose (A, J, K, indices, forces), motion(dt) -> Motion (the trajectory's samples),
/// synthesise(seed, evaluations, threads, top) -> Synthesis (anchors and C for the synthesis
/// section), to_json(), to_dict(), link(url); and
/// cdpr.explore(design, actuators=m, ...) enumerates its transmission matrices.
///
/// A Design is immutable and pickles as its JSON (so it can be sent to worker processes).
#[pyclass(module = "cdpr", frozen)]
pub struct Design {
    pub(crate) inner: cdpr::Design,
}

/// The core design for a Python model: a Design, a dict, JSON text, or a path.
pub(crate) fn model_of(py: Python<'_>, model: &Bound<'_, PyAny>) -> PyResult<cdpr::Design> {
    if let Ok(d) = model.cast::<Design>() {
        return Ok(d.get().inner.clone());
    }
    let text: String = if model.cast::<PyString>().is_ok() {
        let s: String = model.extract()?;
        if s.trim_start().starts_with('{') {
            s
        } else {
            return from_path(py, &s);
        }
    } else if model.hasattr("__fspath__")? {
        let os = py.import("os")?;
        let path: String = os.call_method1("fspath", (model,))?.extract()?;
        return from_path(py, &path);
    } else if model.cast::<PyDict>().is_ok() || model.hasattr("keys")? {
        py.import("cdpr._support")?
            .call_method1("json_text", (model,))?
            .extract()?
    } else {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "Design(model): give a dict, the JSON text, or a path, not {}",
            model.get_type().name()?
        )));
    };
    let text_ref = text.as_str();
    py.detach(|| cdpr::Design::from_json(text_ref))
        .map_err(|e| design_error(py, &e))
}

/// A design file read as `cdpr eval` reads it ([`cdpr::cli::read_design`]: the same size cap
/// and messages).
fn from_path(py: Python<'_>, path: &str) -> PyResult<cdpr::Design> {
    if path == "-" {
        return Err(arg_error(
            py,
            "model",
            "'-' (standard input) is not read here: give a path, the JSON text or a dict",
        ));
    }
    cdpr::cli::read_design(path, &mut std::io::empty()).map_err(|f| match f {
        cdpr::cli::Failure::Input(e) => design_error(py, &e),
        cdpr::cli::Failure::Output(e) => pyo3::exceptions::PyOSError::new_err(e.to_string()),
    })
}

/// A CASPR file for argument `arg`: its XML text (a str starting with "<") or a path (a str
/// or os.PathLike), read as `cdpr import caspr` reads it (the same size cap and messages).
fn xml_of(py: Python<'_>, arg: &str, file: &Bound<'_, PyAny>) -> PyResult<String> {
    let path: String = if file.cast::<PyString>().is_ok() {
        let s: String = file.extract()?;
        if s.trim_start().starts_with('<') {
            return Ok(s);
        }
        if s == "-" {
            return Err(arg_error(
                py,
                arg,
                "'-' (standard input) is not read here: give a path or the XML text",
            ));
        }
        s
    } else if file.hasattr("__fspath__")? {
        py.import("os")?
            .call_method1("fspath", (file,))?
            .extract()?
    } else {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{arg}: give the path of a CASPR file or its XML text, not {}",
            file.get_type().name()?
        )));
    };
    let source = cdpr::cli::Source {
        name: arg,
        cap: cdpr::cli::MAX_INPUT,
        remedy: "give the path of a CASPR model file or its XML text",
    };
    let (bytes, what) =
        cdpr::cli::read_capped(&path, &mut std::io::empty(), &source).map_err(|f| match f {
            cdpr::cli::Failure::Input(e) => design_error(py, &e),
            cdpr::cli::Failure::Output(e) => pyo3::exceptions::PyOSError::new_err(e.to_string()),
        })?;
    String::from_utf8(bytes).map_err(|_| {
        arg_error(
            py,
            arg,
            &format!("{what} is not UTF-8 text: save it as UTF-8 XML"),
        )
    })
}

/// "point" or "rigid", as in the design file.
pub(crate) fn platform_name(p: Platform) -> &'static str {
    match p {
        Platform::Point => "point",
        Platform::Rigid => "rigid",
    }
}

#[pymethods]
impl Design {
    #[new]
    #[pyo3(text_signature = "(model)")]
    fn new(py: Python<'_>, model: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Design {
            inner: model_of(py, model)?,
        })
    }

    /// Design.from_link(link) -> Design: the design of a share link (its fragment "#v1...",
    /// with or without "#", or a whole URL), as `cdpr unlink LINK` reads it.
    #[staticmethod]
    fn from_link(py: Python<'_>, link: &str) -> PyResult<Design> {
        let state = link::decode(link).map_err(|e| design_error(py, &e))?;
        Ok(Design {
            inner: state.design,
        })
    }

    /// Design.from_caspr(bodies, cables, trajectories=None, cable_set=None, trajectory=None)
    /// -> Design: a CASPR model as `cdpr import caspr` reads it (one rigid link or a point
    /// mass, ideal cables, C = identity, its trajectory); each file a path or its XML text.
    /// What the design cannot hold is said in a UserWarning each ("CASPR import: ...");
    /// what cannot be imported raises DesignError.
    #[staticmethod]
    #[pyo3(signature = (bodies, cables, trajectories = None, cable_set = None, trajectory = None))]
    fn from_caspr(
        py: Python<'_>,
        bodies: &Bound<'_, PyAny>,
        cables: &Bound<'_, PyAny>,
        trajectories: Option<&Bound<'_, PyAny>>,
        cable_set: Option<&str>,
        trajectory: Option<&str>,
    ) -> PyResult<Design> {
        if trajectory.is_some() && trajectories.is_none() {
            return Err(arg_error(
                py,
                "trajectory",
                "chooses among the trajectories of a trajectories file: give trajectories too",
            ));
        }
        let b = xml_of(py, "bodies", bodies)?;
        let c = xml_of(py, "cables", cables)?;
        let t = trajectories
            .map(|t| xml_of(py, "trajectories", t))
            .transpose()?;
        let imported = py
            .detach(|| cdpr::caspr::import(&b, &c, t.as_deref(), cable_set, trajectory))
            .map_err(|e| design_error(py, &e))?;
        let warnings = py.import("warnings")?;
        let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
        for w in &imported.warnings {
            // stacklevel 2: the warning points at the caller's line
            warnings.call_method1("warn", (format!("CASPR import: {w}"), &category, 2))?;
        }
        Ok(Design {
            inner: imported.design,
        })
    }

    /// to_json() -> str: the design file (pretty JSON), as `cdpr preset NAME` prints it.
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// to_dict() -> dict: the design file as a dict (json.loads of to_json()).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::ser_to_py(py, &self.inner)
    }

    /// link(url="") -> str: the share link that opens the design on the page, "URL#v1...",
    /// as `cdpr link DESIGN.json --url URL` prints it (the fragment alone without url).
    #[pyo3(signature = (url = ""))]
    fn link(&self, py: Python<'_>, url: &str) -> PyResult<String> {
        if url.contains('#') {
            return Err(arg_error(
                py,
                "url",
                &format!(
                    "'{}' already has a fragment (#...): give the page's address without it",
                    cdpr::cli::printable(url)
                ),
            ));
        }
        let fragment = link::encode(&LinkState::of(self.inner.clone()));
        Ok(format!("{url}#{fragment}"))
    }

    /// evaluate(nx=None, ny=None, over="wcw", maps=True) -> Evaluation
    ///
    /// The global indices over the workspace grid (nx x ny cells, default the design's
    /// workspace.nx and .ny) and, with maps=True, the maps: what `cdpr eval DESIGN.json --nx NX
    /// --ny NY --over OVER --maps` computes, by the same functions (single-threaded, with the
    /// GIL released). over: "wcw" averages GDI, GSI and GSM over the wrench-closure poses (as
    /// the paper's Table 1), "grid" over every pose. maps=False computes the global indices
    /// alone (as without --maps).
    ///
    /// The maps are (ny, nx) float64 arrays: row r at y[r], column c at x[c] (cell centres,
    /// row 0 at y_min), NaN where the index is undefined: ev.dexterity[r, c].
    #[pyo3(signature = (nx = None, ny = None, over = "wcw", maps = true))]
    fn evaluate(
        &self,
        py: Python<'_>,
        nx: Option<i64>,
        ny: Option<i64>,
        over: &str,
        maps: bool,
    ) -> PyResult<crate::evaluate::Evaluation> {
        crate::evaluate::run(py, &self.inner, nx, ny, over, maps)
    }

    /// pose(x, y, phi=None) -> Pose
    ///
    /// Every matrix and index at the pose (x, y) (and phi, radians, for a rigid platform;
    /// default the workspace's phi), the force analysis there (with a forces section) and the
    /// cables that touch or cross the platform: what `cdpr pose DESIGN.json X Y [PHI]` prints.
    #[pyo3(signature = (x, y, phi = None))]
    fn pose(
        &self,
        py: Python<'_>,
        x: f64,
        y: f64,
        phi: Option<f64>,
    ) -> PyResult<crate::pose::Pose> {
        crate::pose::run(py, &self.inner, x, y, phi)
    }

    /// motion(dt=None) -> Motion
    ///
    /// The design's trajectory evaluated at every sample (every dt seconds, default the
    /// trajectory's time_step, and at its end): what `cdpr motion DESIGN.json --dt DT`
    /// prints, by the same functions, with the GIL released. The samples are arrays, one row
    /// a sample: t, pose, velocity, acceleration, lengths, actuator_lengths, actuator_speeds,
    /// tensions, tension_margin, capacity_margin (float64, NaN where the command prints null),
    /// wrench_feasible, wrench_closure, infeasible_samples (bool); .summary (dict) and
    /// .infeasible ([t0, t1] intervals) as in the command's JSON. A design without a
    /// trajectory section, or a dt that is not positive or gives more than 10^6 samples,
    /// raises DesignError naming the field ("trajectory", "dt").
    #[pyo3(signature = (dt = None))]
    fn motion(&self, py: Python<'_>, dt: Option<f64>) -> PyResult<crate::motion::Motion> {
        crate::motion::run(py, &self.inner, dt)
    }

    /// synthesise(seed=None, evaluations=None, threads=None, top=None) -> Synthesis
    ///
    /// The anchors and transmission matrix that meet the design's synthesis section
    /// (region, anchor boxes, actuators, objective), with a certificate over the whole
    /// region: what `cdpr synth DESIGN.json --seed S --evaluations N --threads T --top K`
    /// prints, by the same function, with the GIL released. seed and evaluations default to
    /// the section's seed and budget.evaluations, threads to every core (the result does not
    /// depend on it), top to 5. .design is the Design found; .objective, .certificate,
    /// .evaluations, .top, .pareto as in the command's JSON. A design without a synthesis
    /// section, or an argument out of range, raises DesignError naming the field.
    #[pyo3(signature = (seed = None, evaluations = None, threads = None, top = None))]
    fn synthesise(
        &self,
        py: Python<'_>,
        seed: Option<u64>,
        evaluations: Option<i64>,
        threads: Option<i64>,
        top: Option<i64>,
    ) -> PyResult<crate::synth::Synthesis> {
        crate::synth::run(py, &self.inner, seed, evaluations, threads, top)
    }

    /// The design's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// "point" (2 degrees of freedom) or "rigid" (3).
    #[getter]
    fn platform(&self) -> &'static str {
        platform_name(self.inner.platform)
    }

    /// k, the number of cables.
    #[getter]
    fn cables(&self) -> usize {
        self.inner.cable_count()
    }

    /// m, the number of actuators (rows of the transmission matrix C).
    #[getter]
    fn actuators(&self) -> usize {
        self.inner.actuator_count()
    }

    /// C, m x k, as a list of rows of 0/1.
    #[getter]
    fn transmission(&self) -> Vec<Vec<u32>> {
        crate::explore::rows_of(&self.inner.transmission)
    }

    fn __repr__(&self) -> String {
        let w = &self.inner.workspace;
        format!(
            "<cdpr.Design '{}': {} platform, k={} cables, m={} actuators, grid {}x{}>",
            self.inner.name,
            self.platform(),
            self.cables(),
            self.actuators(),
            w.nx,
            w.ny
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Design>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    /// Pickles as (Design, (its JSON text,)).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let cls = py.get_type::<Design>();
        let args = PyTuple::new(py, [self.inner.to_json()])?;
        PyTuple::new(py, [cls.into_any(), args.into_any()])
    }
}

/// preset(name) -> Design: a built-in design, as `cdpr preset NAME` prints it (see presets()).
#[pyfunction]
pub fn preset(py: Python<'_>, name: &str) -> PyResult<Design> {
    match builtin::get(name) {
        Some(inner) => Ok(Design { inner }),
        None => {
            let ids: Vec<&str> = builtin::all()
                .iter()
                .chain(&builtin::requirements())
                .map(|p| p.id)
                .collect();
            Err(arg_error(
                py,
                "name",
                &format!(
                    "there is no preset '{}': use one of {}",
                    cdpr::cli::printable(name),
                    ids.join(", ")
                ),
            ))
        }
    }
}

/// presets() -> list[dict]: the built-in designs, as `cdpr presets --json` lists them
/// (id, name, platform, cables, actuators).
#[pyfunction]
pub fn presets<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for p in builtin::all() {
        let d = PyDict::new(py);
        d.set_item("id", p.id)?;
        d.set_item("name", &p.design.name)?;
        d.set_item("platform", platform_name(p.design.platform))?;
        d.set_item("cables", p.design.cable_count())?;
        d.set_item("actuators", p.design.actuator_count())?;
        list.append(d)?;
    }
    Ok(list)
}
