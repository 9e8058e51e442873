//! `cdpr synth DESIGN.json [--seed S] [--evaluations N] [--threads T] [--top K] [--quiet]`:
//! [`crate::synthesis::synthesize`] on the design file's `synthesis` section, printed as
//! JSON (design, objective, certificate, evaluations, seconds, top, pareto), with a progress
//! bar on standard error when it is a terminal.

use super::args::SynthArgs;
use super::{Failure, Io, Outcome, read_design, usage, write_json};
use crate::design::Design;
use crate::error::Error;
use crate::synthesis::{Certificate, Options, ParetoPoint, TopDesign, synthesize};
use serde::Serialize;
use std::time::Instant;

/// What `cdpr synth` prints.
#[derive(Serialize)]
struct SynthOut<'a> {
    design: &'a Design,
    objective: f64,
    certificate: &'a Certificate,
    evaluations: u64,
    seconds: f64,
    candidates: usize,
    pruned: usize,
    top: &'a [TopDesign],
    #[serde(skip_serializing_if = "Option::is_none")]
    pareto: Option<&'a [ParetoPoint]>,
}

/// The bar: evaluations of the budget, the best objective so far and an ETA.
fn bar() -> indicatif::ProgressBar {
    let bar =
        indicatif::ProgressBar::with_draw_target(Some(1), indicatif::ProgressDrawTarget::stderr());
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "synth: {wide_bar} {pos}/{len} evaluations, best {msg}, {eta} left",
    ) {
        bar.set_style(style);
    }
    bar
}

/// `cdpr synth`.
pub fn run(a: &SynthArgs, io: &mut Io<'_>) -> Outcome {
    let design = read_design(&a.design, io.stdin)?;
    if design.synthesis.is_none() {
        return Err(Failure::Input(Error::field(
            "synthesis",
            "is missing: add a synthesis section (region, anchors, actuators, ...) to the \
             design file (see `cdpr preset synth3b`)",
        )));
    }
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = a.threads {
            b = b.num_threads(t);
        }
        b.build()
            .map_err(|e| usage(format!("--threads: cannot start the threads ({e})")))?
    };
    let opts = Options {
        seed: a.seed,
        evaluations: a.evaluations.map(|n| n as u64),
        top: a.top,
        ..Options::default()
    };
    let shown = (!a.quiet && io.stderr_is_terminal).then(bar);
    let t0 = Instant::now();
    let out = pool.install(|| {
        let mut cb = |used: u64, total: u64, best: f64| {
            if let Some(b) = &shown {
                b.set_length(total);
                b.set_position(used);
                b.set_message(format!("{best:.4}"));
            }
        };
        synthesize(&design, &opts, Some(&mut cb))
    });
    if let Some(b) = shown {
        b.finish_and_clear();
    }
    let out = out?;
    let seconds = t0.elapsed().as_secs_f64();
    if !a.quiet {
        let c = &out.certificate;
        writeln!(
            io.stderr,
            "synth: {} evaluations of {} candidate C ({} pruned) in {:.1} s; objective {:.6}; \
             certificate: {} (bound {}, {} boxes proved, {} failed, {} undecided)",
            out.evaluations,
            out.candidates,
            out.pruned,
            seconds,
            out.objective,
            if c.certified {
                "certified"
            } else {
                "not certified"
            },
            c.lower_bound
                .map_or("none".to_string(), |v| format!("{v:.6}")),
            c.boxes_proved,
            c.boxes_failed,
            c.boxes_undecided
        )
        .map_err(Failure::Output)?;
    }
    write_json(
        io.stdout,
        &SynthOut {
            design: &out.design,
            objective: out.objective,
            certificate: &out.certificate,
            evaluations: out.evaluations,
            seconds,
            candidates: out.candidates,
            pruned: out.pruned,
            top: &out.top,
            pareto: out.pareto.as_deref(),
        },
        false,
    )
}

/// The synthesis figures of `cdpr bench`: design evaluations per second (one thread, an
/// 8-cable 4-actuator point design with forces on a 16 x 16 sample of its region), synth3b
/// end to end on every core, and its certified margin against Fig. 3b's own and against a
/// plain random search with ten times the evaluations.
pub(super) fn bench(io: &mut Io<'_>) -> Outcome {
    use crate::synthesis::eval::{Cand, Problem, Sample};
    use crate::synthesis::rng::Rng;
    use crate::synthesis::{assess, certify, search};
    let d = crate::presets::synth_3b();
    let s = d.synthesis.clone().unwrap_or_else(|| unreachable!());
    let p = Problem::new(&d, &s);
    let c = Cand::new(&p, d.transmission.clone());
    let sample = Sample::grid(s.region.x, s.region.y, [0.0, 0.0], 16, 1);
    let mut rng = Rng::new(1);
    let xs: Vec<Vec<f64>> = (0..1000)
        .map(|_| {
            p.lo.iter()
                .zip(&p.hi)
                .map(|(&l, &h)| rng.uniform(l, h))
                .collect()
        })
        .collect();
    let mut best = f64::INFINITY;
    let mut check = 0.0;
    let cpu0 = cpu_seconds();
    let t0 = Instant::now();
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..20 {
            for x in &xs {
                check += p.value(&p.geometry(x), &c, &sample).max(-1e3);
            }
        }
        best = best.min(t.elapsed().as_secs_f64() / 20_000.0);
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
    writeln!(
        io.stdout,
        "synthesis: {:.0} design evaluations/s (8 cables, 4 actuators, forces, 16 x 16 \
         sample, one thread, best of 5; {} per CPU-second: {:.0} % of a core was ours) \
         [checksum {:.3}]",
        1.0 / best,
        cpu.map_or("n/a".to_string(), |c| format!("{:.0}", 1e5 / c.max(1e-9))),
        cpu.map_or(f64::NAN, |c| 100.0 * c / wall),
        check / 1e5
    )?;
    let opts = Options::default();
    let t = Instant::now();
    let out = synthesize(&d, &opts, None)?;
    let secs = t.elapsed().as_secs_f64();
    let found = out.certificate.lower_bound.unwrap_or(f64::NAN);
    writeln!(
        io.stdout,
        "synthesis: synth3b in {secs:.2} s on {} threads, {} evaluations: objective {:.3} N, \
         certified {} (bound {found:.3} N, {} boxes)",
        rayon::current_num_threads(),
        out.evaluations,
        out.objective,
        out.certificate.certified,
        out.certificate.boxes_proved
    )?;
    let mut own = crate::presets::payload_3b();
    own.synthesis = Some(s.clone());
    let (own_value, own_cert) = assess(&own, &opts)?;
    writeln!(
        io.stdout,
        "synthesis: Fig. 3b's own design over the same region: objective {own_value:.3} N, \
         certified bound {:.3} N",
        own_cert.lower_bound.unwrap_or(f64::NAN)
    )?;
    let t = Instant::now();
    let n = 10 * out.evaluations;
    let (cands, r) = search::random_search(&p, &s, n, 1)?;
    let rc = certify(
        &p,
        &p.geometry(&r.x),
        &cands[r.cand],
        opts.max_boxes,
        opts.rel_gap,
    );
    writeln!(
        io.stdout,
        "synthesis: random search, {n} evaluations in {:.1} s: objective {:.3} N, certified \
         bound {:.3} N",
        t.elapsed().as_secs_f64(),
        r.value,
        rc.lower_bound.unwrap_or(f64::NAN)
    )?;
    Ok(())
}

/// This process's CPU time (user + system), seconds, from /proc/self/stat (Linux, 100 ticks
/// a second); `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after = text.rsplit_once(')')?.1;
    let f: Vec<&str> = after.split_whitespace().collect();
    let (u, s) = (
        f.get(11)?.parse::<f64>().ok()?,
        f.get(12)?.parse::<f64>().ok()?,
    );
    Some((u + s) / 100.0)
}
