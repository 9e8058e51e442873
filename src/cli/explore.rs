//! `cdpr explore DESIGN.json --actuators M [...]`: every transmission matrix for the design's
//! cables and M actuators, evaluated on the grid and ranked (JSON, best first; `--csv` for
//! CSV). `cdpr bench-explore` times the paper's case: fig3a's 8 cables, 4 actuators, 64 x 64.
//!
//! The selection options (`--rank`, `--top`, `--min-*`, `--pareto`, `--csv`) are shared with
//! `cdpr merge`.

use super::args::{BenchExploreArgs, ExploreArgs, SelectionArgs};
use super::{Failure, Io, Outcome, progress, read_design, usage, with_grid_flags, write_json};
use crate::error::Error;
use crate::explore::{
    Candidate, Enumeration, Explorer, Filter, Index, Options, Pareto, ParetoUse, Selection,
};
use crate::presets;
use serde::Serialize;
use std::io::Write;
use std::ops::Range;
use std::time::Instant;

/// The selection the options ask for: [`explore::Selection`], the one pipeline of the core;
/// `distinct` is `--distinct` (explore's flag, or merge's `--distinct DESIGN.json`).
pub(super) fn selection_of(a: &SelectionArgs, distinct: bool) -> Selection {
    Selection {
        rank: a.rank.unwrap_or_default(),
        filter: Filter {
            min: [
                a.min_gdi,
                a.min_gsi,
                a.min_gsm,
                a.min_wcw,
                a.min_wfw,
                a.min_capacity,
            ],
        },
        distinct,
        pareto: a.pareto.map(|(x, y)| Pareto {
            x,
            y,
            use_: ParetoUse::Keep,
        }),
        top: (a.top > 0).then_some(a.top),
    }
}

/// Refuses a selection by `wfw` or `capacity` (`--rank`, `--min-*`, `--pareto`) when the
/// candidates have no force analysis; `what` says where they come from and what to do.
pub(super) fn refuse_forces_without_forces(sel: &Selection, what: &str) -> Outcome {
    match sel.indices_used().into_iter().find(|i| i.needs_forces()) {
        Some(i) => Err(usage(format!(
            "{}: {} needs the force analysis but {what}",
            flag_of(sel, i),
            i.name()
        ))),
        None => Ok(()),
    }
}

/// The option that asks for index `i` in `sel`: `--rank`, `--min-*` or `--pareto`.
fn flag_of(sel: &Selection, i: Index) -> String {
    if sel.rank.weights[i as usize] != 0.0 {
        "--rank".to_string()
    } else if sel.filter.min[i as usize].is_some() {
        format!("--min-{}", i.name())
    } else {
        "--pareto".to_string()
    }
}

/// Writes candidates as a JSON array with one candidate per line, or as CSV; with `forces`
/// (the design has a `forces` section) with the columns `wfw` and `capacity` after `wcw`.
pub(super) fn write_candidates(
    out: &mut dyn Write,
    list: &[Candidate],
    csv: bool,
    forces: bool,
) -> Outcome {
    if csv {
        let extra = if forces { "wfw,capacity," } else { "" };
        writeln!(out, "index,gdi,gsi,gsm,wcw,{extra}transmission")?;
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        for c in list {
            let rows: Vec<String> = c
                .transmission
                .iter()
                .map(|r| r.iter().map(|v| v.to_string()).collect())
                .collect();
            let g = &c.global;
            let extra = if forces {
                format!("{},{},", opt(g.wfw), opt(g.capacity))
            } else {
                String::new()
            };
            writeln!(
                out,
                "{},{},{},{},{},{extra}{}",
                c.index,
                opt(g.gdi),
                opt(g.gsi),
                opt(g.gsm),
                g.wcw,
                rows.join(" ")
            )?;
        }
        return Ok(());
    }
    if list.is_empty() {
        writeln!(out, "[]")?;
        return Ok(());
    }
    writeln!(out, "[")?;
    for (i, c) in list.iter().enumerate() {
        let line = serde_json::to_string(c)
            .map_err(|e| Failure::Input(Error::internal(format!("cannot write JSON: {e}"))))?;
        writeln!(out, "  {line}{}", if i + 1 < list.len() { "," } else { "" })?;
    }
    writeln!(out, "]")?;
    Ok(())
}

#[cfg(not(target_arch = "wasm32"))]
fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        b = b.num_threads(t);
    }
    b.build()
        .map_err(|e| usage(format!("--threads: cannot start the threads ({e})")))
}

#[derive(Serialize)]
struct CountOut {
    cables: usize,
    actuators: usize,
    allow_unused: bool,
    candidates: u64,
}

/// `cdpr explore`.
pub fn run(a: &ExploreArgs, io: &mut Io<'_>) -> Outcome {
    let sel = selection_of(&a.selection, a.distinct);
    let opts = Options {
        actuators: a.actuators,
        allow_unused: a.allow_unused,
        nx: a.nx,
        ny: a.ny,
        over: a.over,
    };
    let design = read_design(&a.design, io.stdin)?;
    let forces = design.forces.is_some();
    if !forces {
        refuse_forces_without_forces(
            &sel,
            "the design has no forces section: add one (tension bounds and the load), or \
             select by gdi, gsi, gsm or wcw",
        )?;
    }
    let e = Enumeration::new(design.cable_count(), a.actuators, a.allow_unused)?;
    if a.count {
        let out = CountOut {
            cables: e.cables(),
            actuators: e.actuators(),
            allow_unused: e.allow_unused(),
            candidates: e.count(),
        };
        return write_json(io.stdout, &out, false);
    }
    let range = match a.shard {
        Some((i, n)) => e.shard(i, n),
        None => 0..e.count(),
    };
    refuse_above_cap(&e, &range, a)?;
    let from_flags = a.nx.is_some() || a.ny.is_some();
    let explorer = Explorer::new(&design, &opts).map_err(|e| with_grid_flags(e, from_flags))?;
    let p = pool(a.threads)?;
    let all = progress::evaluate(&explorer, range, &p, a.progress, io)?;
    let kept = sel.apply(all, explorer.cable_legs());
    write_candidates(io.stdout, &kept.candidates, a.selection.csv, forces)
}

/// Refuses at once a run of more candidates than `--max-candidates`.
fn refuse_above_cap(e: &Enumeration, range: &Range<u64>, a: &ExploreArgs) -> Outcome {
    let n = range.end - range.start;
    let cap = a.max_candidates as u64;
    if n <= cap {
        return Ok(());
    }
    let what = match a.shard {
        Some((i, k)) => format!("shard {}/{k} holds {n} candidates", i + 1),
        None => format!(
            "{} cables and {} actuators give {n} candidates",
            e.cables(),
            e.actuators()
        ),
    };
    let parts = n.div_ceil(cap);
    Err(usage(format!(
        "--max-candidates: {what}, more than the cap of {cap} a run: split the run with \
         --shard I/N (N = {parts} or more; merge the parts with `cdpr merge`, whose --distinct \
         DESIGN.json keeps one of each physically distinct design), use fewer cables or \
         actuators, or raise --max-candidates"
    )))
}

#[derive(Serialize)]
struct BenchOut {
    design: &'static str,
    cables: usize,
    actuators: usize,
    candidates: u64,
    nx: usize,
    ny: usize,
    threads: usize,
    precompute_seconds: f64,
    evaluate_seconds: f64,
    total_seconds: f64,
    candidate_poses_per_second: f64,
}

/// `cdpr bench-explore [--n 64] [--actuators 4] [--repeat 3] [--json]`: the explorer on
/// fig3a's cables, one thread and then every core; best of `--repeat` runs.
pub fn run_bench(a: &BenchExploreArgs, io: &mut Io<'_>) -> Outcome {
    let (n, m, runs) = (a.n, a.actuators, a.repeat);
    let all_threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |t| t.get()));
    let mut design = presets::fig3a();
    design.workspace.nx = n;
    design.workspace.ny = n;
    let opts = Options::new(m);
    let mut figures = Vec::new();
    let mut thread_counts = vec![1];
    if all_threads > 1 {
        thread_counts.push(all_threads);
    }
    for threads in thread_counts {
        let p = pool(Some(threads))?;
        let mut best: Option<(f64, f64, u64)> = None;
        for _ in 0..runs {
            let t0 = Instant::now();
            let explorer = Explorer::new(&design, &opts)?;
            let t1 = Instant::now();
            let all = p.install(|| explorer.evaluate_range_parallel(0..explorer.count()));
            let t2 = Instant::now();
            let pre = (t1 - t0).as_secs_f64();
            let eval = (t2 - t1).as_secs_f64();
            if best.is_none_or(|(bp, be, _)| pre + eval < bp + be) {
                best = Some((pre, eval, all.len() as u64));
            }
        }
        let (pre, eval, count) = best.unwrap_or((0.0, 0.0, 0));
        figures.push(BenchOut {
            design: "fig3a",
            cables: design.cable_count(),
            actuators: m,
            candidates: count,
            nx: n,
            ny: n,
            threads,
            precompute_seconds: pre,
            evaluate_seconds: eval,
            total_seconds: pre + eval,
            candidate_poses_per_second: (count as f64 * (n * n) as f64) / eval.max(1e-12),
        });
    }
    if a.json {
        return write_json(io.stdout, &figures, false);
    }
    for b in &figures {
        writeln!(
            io.stdout,
            "explore {} cables={} m={} candidates={} grid={}x{} threads={}: {:.3} s \
             (precompute {:.4} s, evaluate {:.3} s, {:.1} M candidate-poses/s), best of {runs}",
            b.design,
            b.cables,
            b.actuators,
            b.candidates,
            b.nx,
            b.ny,
            b.threads,
            b.total_seconds,
            b.precompute_seconds,
            b.evaluate_seconds,
            b.candidate_poses_per_second / 1e6
        )?;
    }
    Ok(())
}
