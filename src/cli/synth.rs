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
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(1),
        indicatif::ProgressDrawTarget::stderr(),
    );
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
            if c.certified { "certified" } else { "not certified" },
            c.lower_bound.map_or("none".to_string(), |v| format!("{v:.6}")),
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
