//! `cdpr.explore`, `cdpr.merge`, `cdpr.candidates`: the design explorer of `cdpr explore` and
//! `cdpr merge` ([`cdpr::explore::Explorer`], [`cdpr::explore::Selection`],
//! [`cdpr::explore::merge_parts`]). Candidates go in and out as dicts laid out as the
//! commands' JSON (index, transmission, global), so that the parts of a sharded run are plain
//! picklable values and a part written by `cdpr explore` merges with parts made here.

use crate::design::model_of;
use crate::{arg_error, design_error};
use cdpr::design::limits;
use cdpr::explore::{
    Candidate, Enumeration, Explorer, Filter, Index, Options, Pareto, ParetoUse, Rank, Selection,
    legs_of, merge_parts,
};
use cdpr::grid::AverageOver;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::collections::HashMap;

/// The default of `max_candidates` (`cdpr explore --max-candidates`).
const DEFAULT_MAX_CANDIDATES: u64 = 10_000_000;

/// The selection options shared by explore and merge, as Python gives them.
struct SelectionIn {
    rank: Option<String>,
    top: Option<usize>,
    min: Option<HashMap<String, f64>>,
    pareto: Option<(String, String)>,
}

/// The [`Selection`] of the options (as `cdpr explore`'s `selection_of`).
fn selection_of(py: Python<'_>, s: &SelectionIn, distinct: bool) -> PyResult<Selection> {
    let rank = match &s.rank {
        Some(r) => Rank::parse(r).map_err(|e| arg_error(py, "rank", &e.to_string()))?,
        None => Rank::default(),
    };
    let mut filter = Filter::default();
    for (name, &v) in s.min.iter().flatten() {
        let i = Index::parse(name).ok_or_else(|| {
            let msg = format!(
                "'{}' is not an index: give gdi, gsi, gsm, wcw, wfw or capacity",
                cdpr::cli::printable(name)
            );
            arg_error(py, "min", &msg)
        })?;
        if !v.is_finite() || v.abs() > limits::MAX_COORDINATE {
            let msg = format!("{v} for {name} is not a usable bound: give e.g. 0.9");
            return Err(arg_error(py, "min", &msg));
        }
        filter.min[i as usize] = Some(v);
    }
    let pareto = match &s.pareto {
        None => None,
        Some((a, b)) => match (Index::parse(a), Index::parse(b)) {
            (Some(x), Some(y)) if x != y => Some(Pareto {
                x,
                y,
                use_: ParetoUse::Keep,
            }),
            _ => {
                let msg = "not two different indices: give e.g. (\"gdi\", \"gsi\")";
                return Err(arg_error(py, "pareto", msg));
            }
        },
    };
    Ok(Selection {
        rank,
        filter,
        distinct,
        pareto,
        top: s.top.filter(|&t| t > 0),
    })
}

/// Refuses a selection by wfw or capacity for candidates without the force analysis.
fn refuse_forces_without_forces(py: Python<'_>, sel: &Selection, what: &str) -> PyResult<()> {
    match sel.indices_used().into_iter().find(|i| i.needs_forces()) {
        None => Ok(()),
        Some(i) => {
            let arg = if sel.rank.weights[i as usize] != 0.0 {
                "rank"
            } else if sel.filter.min[i as usize].is_some() {
                "min"
            } else {
                "pareto"
            };
            let msg = format!("{} needs the force analysis but {what}", i.name());
            Err(arg_error(py, arg, &msg))
        }
    }
}

/// Candidates as the commands' JSON: dicts index, transmission, global (gdi, gsi, gsm, wcw,
/// and with `forces` wfw and capacity).
fn candidates_out<'py>(
    py: Python<'py>,
    list: &[Candidate],
    forces: bool,
) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for c in list {
        let g = &c.global;
        let gd = PyDict::new(py);
        gd.set_item("gdi", g.gdi)?;
        gd.set_item("gsi", g.gsi)?;
        gd.set_item("gsm", g.gsm)?;
        gd.set_item("wcw", g.wcw)?;
        if forces {
            gd.set_item("wfw", g.wfw)?;
            gd.set_item("capacity", g.capacity)?;
        }
        let d = PyDict::new(py);
        d.set_item("index", c.index)?;
        d.set_item("transmission", rows_of(&c.transmission))?;
        d.set_item("global", gd)?;
        out.append(d)?;
    }
    Ok(out)
}

/// C as rows of Python ints (a `Vec<u8>` would become `bytes`).
pub(crate) fn rows_of(t: &[Vec<u8>]) -> Vec<Vec<u32>> {
    t.iter()
        .map(|r| r.iter().map(|&v| u32::from(v)).collect())
        .collect()
}

/// The `(a, b)` of a Pareto option given as a tuple or as "a,b".
fn pareto_of(p: Option<&Bound<'_, PyAny>>) -> PyResult<Option<(String, String)>> {
    let Some(p) = p else { return Ok(None) };
    if p.cast::<PyString>().is_ok() {
        let s: String = p.extract()?;
        let (a, b) = s.split_once(',').unwrap_or((&s, ""));
        return Ok(Some((a.trim().to_string(), b.trim().to_string())));
    }
    p.extract().map(Some)
}

/// explore(design, actuators, *, shard=None, rank=None, top=20, min=None, pareto=None,
/// distinct=False, allow_unused=False, nx=None, ny=None, over="wcw", threads=None,
/// max_candidates=10_000_000) -> list[dict]
///
/// Every transmission matrix C for the design's cables and m = actuators actuators, evaluated
/// on the grid and ranked, best first: `cdpr explore DESIGN.json --actuators M ...`, by the
/// same functions, with the GIL released. Each candidate is a dict as in the command's JSON:
/// {"index": int, "transmission": [[0/1, ...], ...], "global": {"gdi", "gsi", "gsm", "wcw"
/// (and "wfw", "capacity" with a forces section)}}.
///
/// shard=(i, n), i from 0 to n - 1 (as range(n) gives; the command's --shard I/N counts from
/// 1): evaluate only the i-th of n contiguous slices of the enumeration, so that the slices of
/// range(n) partition it; merge the parts with cdpr.merge(parts). The candidates' count:
/// cdpr.candidates(design, actuators).
///
/// rank: "gdi" (default), "gdi+wcw" or weights "gdi=1,wcw=0.5"; top: keep the best top (0 or
/// None: all); min: lower bounds, e.g. {"wcw": 0.9}; pareto: ("gdi", "gsi") keeps the front;
/// distinct: one candidate per physically distinct design; threads: default every core.
#[pyfunction]
#[pyo3(signature = (design, actuators, *, shard = None, rank = None, top = Some(20), min = None,
    pareto = None, distinct = false, allow_unused = false, nx = None, ny = None, over = "wcw",
    threads = None, max_candidates = DEFAULT_MAX_CANDIDATES))]
#[allow(clippy::too_many_arguments)]
pub fn explore<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyAny>,
    actuators: usize,
    shard: Option<(u64, u64)>,
    rank: Option<String>,
    top: Option<usize>,
    min: Option<HashMap<String, f64>>,
    pareto: Option<&Bound<'py, PyAny>>,
    distinct: bool,
    allow_unused: bool,
    nx: Option<usize>,
    ny: Option<usize>,
    over: &str,
    threads: Option<usize>,
    max_candidates: u64,
) -> PyResult<Bound<'py, PyList>> {
    let s = SelectionIn {
        rank,
        top,
        min,
        pareto: pareto_of(pareto)?,
    };
    let sel = selection_of(py, &s, distinct)?;
    let over: AverageOver = over
        .parse()
        .map_err(|e: cdpr::Error| arg_error(py, "over", &e.to_string()))?;
    let design = model_of(py, design)?;
    let forces = design.forces.is_some();
    if !forces {
        refuse_forces_without_forces(
            py,
            &sel,
            "the design has no forces section: add one (tension bounds and the load), or \
             select by gdi, gsi, gsm or wcw",
        )?;
    }
    let e = Enumeration::new(design.cable_count(), actuators, allow_unused)
        .map_err(|e| design_error(py, &e))?;
    let range = match shard {
        Some((i, n)) if n == 0 || i >= n => {
            let msg = format!("({i}, {n}) is not (i, n) with 0 <= i < n: e.g. shard=(2, 8)");
            return Err(arg_error(py, "shard", &msg));
        }
        Some((i, n)) => e.shard(i, n),
        None => 0..e.count(),
    };
    let count = range.end - range.start;
    if count > max_candidates {
        let msg = format!(
            "{count} candidates to evaluate, more than the cap of {max_candidates} a run: split \
             the run with shard=(i, n) (n = {} or more) and cdpr.merge the parts, use fewer \
             cables or actuators, or raise max_candidates",
            count.div_ceil(max_candidates.max(1))
        );
        return Err(arg_error(py, "max_candidates", &msg));
    }
    let opts = Options {
        actuators,
        allow_unused,
        nx,
        ny,
        over,
    };
    let explorer = Explorer::new(&design, &opts).map_err(|e| design_error(py, &e))?;
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        b = b.num_threads(t.clamp(1, 1024));
    }
    let pool = b
        .build()
        .map_err(|e| arg_error(py, "threads", &format!("cannot start the threads ({e})")))?;
    let kept = py.detach(|| {
        let all = pool.install(|| explorer.evaluate_range_parallel(range));
        sel.apply(all, explorer.cable_legs())
    });
    candidates_out(py, &kept.candidates, forces)
}

/// Reads one part: a list of candidate dicts, a `cdpr explore` JSON output (its text, or the
/// path of the file).
fn part_of(py: Python<'_>, part: &Bound<'_, PyAny>) -> PyResult<Vec<Candidate>> {
    let text: String = if let Some(t) = part
        .extract::<String>()
        .ok()
        .filter(|t| t.trim_start().starts_with('['))
    {
        t
    } else if part.cast::<PyString>().is_ok() || part.hasattr("__fspath__")? {
        let os = py.import("os")?;
        let path: String = os.call_method1("fspath", (part,))?.extract()?;
        std::fs::read_to_string(&path).map_err(|e| {
            let msg = format!("cannot read '{}' ({e})", cdpr::cli::printable(&path));
            arg_error(py, "parts", &msg)
        })?
    } else {
        py.import("cdpr._support")?
            .call_method1("json_text", (part,))?
            .extract()?
    };
    let list: Vec<Candidate> = serde_json::from_str(&text).map_err(|e| {
        let msg = format!("a part is not a list of explore's candidates ({e})");
        arg_error(py, "parts", &msg)
    })?;
    for c in &list {
        let m = c.transmission.len();
        let ok = (1..=limits::MAX_ACTUATORS).contains(&m)
            && c.transmission
                .iter()
                .all(|r| r.len() <= limits::MAX_CABLES && r.iter().all(|&v| v <= 1))
            && (0.0..=1.0).contains(&c.global.wcw)
            && c.global.wfw.is_none_or(|v| (0.0..=1.0).contains(&v))
            && c.global.capacity.is_none_or(f64::is_finite);
        if !ok {
            let msg = format!(
                "candidate {} is not a 0/1 transmission with WCW (and WFW) ratios in [0, 1]: \
                 give the unedited output of explore",
                c.index
            );
            return Err(arg_error(py, "parts", &msg));
        }
    }
    Ok(list)
}

/// merge(parts, *, rank=None, top=20, min=None, pareto=None, distinct=None) -> list[dict]
///
/// Merges the outputs of explore(..., shard=(i, n)) runs (lists of candidate dicts, or
/// `cdpr explore` JSON outputs: their text or their paths) into one ranked list, as `cdpr merge PART.json...` does: a
/// candidate present in several parts counts once. Each part keeps only its own best top, so
/// make the parts with the same rank and filters and a top at least as large (or top=0).
/// distinct: the design the parts were explored from, to keep one candidate of each
/// physically distinct design.
#[pyfunction]
#[pyo3(signature = (parts, *, rank = None, top = Some(20), min = None, pareto = None,
    distinct = None))]
pub fn merge<'py>(
    py: Python<'py>,
    parts: &Bound<'py, PyAny>,
    rank: Option<String>,
    top: Option<usize>,
    min: Option<HashMap<String, f64>>,
    pareto: Option<&Bound<'py, PyAny>>,
    distinct: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let s = SelectionIn {
        rank,
        top,
        min,
        pareto: pareto_of(pareto)?,
    };
    let sel = selection_of(py, &s, distinct.is_some())?;
    let mut all_parts = Vec::new();
    for p in parts.try_iter()? {
        all_parts.push(part_of(py, &p?)?);
    }
    let all = merge_parts(all_parts).map_err(|e| design_error(py, &e))?;
    let mut legs = Vec::new();
    if let Some(d) = distinct {
        let design = model_of(py, d)?;
        legs = legs_of(&design);
        if let Some(c) = all.iter().find(|c| c.transmission[0].len() != legs.len()) {
            let msg = format!(
                "the design has {} cables but candidate {} has {}: give the design the parts \
                 were explored from",
                legs.len(),
                c.index,
                c.transmission[0].len()
            );
            return Err(arg_error(py, "distinct", &msg));
        }
    }
    let forces = all.iter().any(|c| c.global.wfw.is_some());
    if !forces && !all.is_empty() {
        refuse_forces_without_forces(
            py,
            &sel,
            "no candidate of the parts has wfw: explore a design with a forces section, or \
             select by gdi, gsi, gsm or wcw",
        )?;
    }
    let kept = py.detach(|| sel.apply(all, &legs));
    candidates_out(py, &kept.candidates, forces)
}

/// candidates(design, actuators, allow_unused=False) -> int: how many transmission matrices
/// explore enumerates (`cdpr explore --count`), to choose the number of shards.
#[pyfunction]
#[pyo3(signature = (design, actuators, allow_unused = false))]
pub fn candidates(
    py: Python<'_>,
    design: &Bound<'_, PyAny>,
    actuators: usize,
    allow_unused: bool,
) -> PyResult<u64> {
    let design = model_of(py, design)?;
    let e = Enumeration::new(design.cable_count(), actuators, allow_unused)
        .map_err(|e| design_error(py, &e))?;
    Ok(e.count())
}
