//! `Design.synthesise`: the design of a design file's `synthesis` section, by the function
//! `cdpr synth` calls ([`cdpr::synthesis::synthesize`], in a rayon pool of `threads`), with the
//! GIL released; the outcome as the command's JSON gives it, the design as a `cdpr.Design`.

use crate::design::Design;
use crate::{arg_error, convert, design_error};
use cdpr::synthesis::{Options, synthesize};
use pyo3::prelude::*;
use std::time::Instant;

/// The result of Design.synthesise(): what `cdpr synth DESIGN.json` prints.
///
/// - design: the Design found (the input with the anchors, platform points and C replaced,
///   its synthesis section kept so that it can be run again);
/// - objective: its objective on the search's finest sample (capacity: N, wcw: radians,
///   gdi: the mean dexterity);
/// - certificate: dict certified, lower_bound, boxes_proved, boxes_failed, boxes_undecided,
///   failed (the failed then undecided boxes), sampled_min, evaluated;
/// - evaluations: design evaluations used (never above the budget); candidates, pruned: the
///   transmission matrices considered and those the necessary conditions discarded;
/// - top: list of dicts {transmission, anchors, (platform), objective}, the best design per
///   C, best first; pareto: with a range of actuators, list of {actuators, objective,
///   transmission}, else None;
/// - seconds: the run's wall time (the one value that differs from run to run).
#[pyclass(module = "cdpr", frozen)]
pub struct Synthesis {
    /// The design found.
    #[pyo3(get)]
    design: Py<Design>,
    /// Its objective on the finest sample.
    #[pyo3(get)]
    objective: f64,
    /// The proof over the region.
    #[pyo3(get)]
    certificate: Py<PyAny>,
    /// Design evaluations used.
    #[pyo3(get)]
    evaluations: u64,
    /// Candidate transmission matrices.
    #[pyo3(get)]
    candidates: usize,
    /// Of them, discarded by the necessary conditions.
    #[pyo3(get)]
    pruned: usize,
    /// The best design per C, best first.
    #[pyo3(get)]
    top: Py<PyAny>,
    /// The Pareto front over the actuator counts (None for one count).
    #[pyo3(get)]
    pareto: Py<PyAny>,
    /// Wall time, s.
    #[pyo3(get)]
    seconds: f64,
}

#[pymethods]
impl Synthesis {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let certified = self
            .certificate
            .bind(py)
            .get_item("certified")
            .and_then(|v| v.extract::<bool>())
            .unwrap_or(false);
        Ok(format!(
            "<cdpr.Synthesis: objective {}, {}, {} evaluations, design {}>",
            self.objective,
            if certified {
                "certified"
            } else {
                "not certified"
            },
            self.evaluations,
            self.design.bind(py).repr()?
        ))
    }
}

/// A whole number argument in lo..=hi, else a DesignError naming it.
fn within(py: Python<'_>, arg: &str, v: Option<i64>, lo: i64, hi: i64, what: &str) -> PyResult<()> {
    match v {
        Some(v) if v < lo || v > hi => Err(arg_error(
            py,
            arg,
            &format!("is {v}: give {what}, from {lo} to {hi}"),
        )),
        _ => Ok(()),
    }
}

/// `Design.synthesise` (documented there).
pub(crate) fn run(
    py: Python<'_>,
    design: &cdpr::Design,
    seed: Option<u64>,
    evaluations: Option<i64>,
    threads: Option<i64>,
    top: Option<i64>,
) -> PyResult<Synthesis> {
    let max = i64::try_from(cdpr::synthesis::spec::MAX_EVALUATIONS).unwrap_or(i64::MAX);
    within(
        py,
        "evaluations",
        evaluations,
        1,
        max,
        "the most design evaluations",
    )?;
    within(py, "threads", threads, 1, 1024, "how many threads to use")?;
    within(py, "top", top, 1, 1000, "how many designs to list")?;
    if design.synthesis.is_none() {
        return Err(arg_error(
            py,
            "synthesis",
            "is missing: add a synthesis section (region, anchors, actuators, ...) to the \
             design file (see cdpr.preset(\"synth3b\"))",
        ));
    }
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        b = b.num_threads(usize::try_from(t).unwrap_or(1));
    }
    let pool = b
        .build()
        .map_err(|e| arg_error(py, "threads", &format!("cannot start the threads ({e})")))?;
    let opts = Options {
        seed,
        evaluations: evaluations.and_then(|n| u64::try_from(n).ok()),
        top: top.and_then(|n| usize::try_from(n).ok()).unwrap_or(5),
        ..Options::default()
    };
    let t0 = Instant::now();
    let out = py
        .detach(|| pool.install(|| synthesize(design, &opts, None)))
        .map_err(|e| design_error(py, &e))?;
    let seconds = t0.elapsed().as_secs_f64();
    Ok(Synthesis {
        design: Py::new(py, Design { inner: out.design })?,
        objective: out.objective,
        certificate: convert::ser_to_py(py, &out.certificate)?.unbind(),
        evaluations: out.evaluations,
        candidates: out.candidates,
        pruned: out.pruned,
        top: convert::ser_to_py(py, &out.top)?.unbind(),
        pareto: convert::ser_to_py(py, &out.pareto)?.unbind(),
        seconds,
    })
}
