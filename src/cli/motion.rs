//! `cdpr motion DESIGN.json [--dt S] [--csv]`: the design's `trajectory` evaluated at every
//! sample ([`crate::motion::Motion::run`]): JSON with `samples`, `summary` and `infeasible`,
//! or with `--csv` one row a sample under the header of [`crate::motion::Path::columns`]
//! (empty cells where undefined).

use super::args::MotionArgs;
use super::{Io, Outcome, read_design, write_json};
use crate::motion::{Motion, Path, Summary};
use serde::Serialize;
use std::io::Write;

#[derive(Serialize)]
struct SampleOut<'a> {
    t: f64,
    pose: &'a [f64],
    velocity: &'a [f64],
    acceleration: &'a [f64],
    lengths: Vec<Option<f64>>,
    actuator_lengths: Vec<Option<f64>>,
    actuator_speeds: Vec<Option<f64>>,
    tensions: Option<&'a [f64]>,
    tension_margin: Option<f64>,
    capacity_margin: Option<f64>,
    wrench_feasible: Option<bool>,
    wrench_closure: bool,
    interference: &'a [[usize; 2]],
    platform_crossing: &'a [usize],
}

#[derive(Serialize)]
struct MotionOut<'a> {
    name: &'a str,
    samples: Vec<SampleOut<'a>>,
    summary: &'a Summary,
    infeasible: &'a [[f64; 2]],
}

fn defined(v: &[f64]) -> Vec<Option<f64>> {
    v.iter().map(|&x| (!x.is_nan()).then_some(x)).collect()
}

/// `cdpr motion`.
pub fn run(args: &MotionArgs, io: &mut Io<'_>) -> Outcome {
    let design = read_design(&args.design, io.stdin)?;
    let motion = Motion::new(&design, args.dt)?;
    let path = motion.run();
    if args.csv {
        return write_csv(io.stdout, &path);
    }
    let n = motion.robot().dof();
    let samples = (0..path.len())
        .map(|i| SampleOut {
            t: path.t[i],
            pose: &path.pose[i][..n],
            velocity: &path.velocity[i][..n],
            acceleration: &path.acceleration[i][..n],
            lengths: defined(path.lengths(i)),
            actuator_lengths: defined(path.actuator_lengths(i)),
            actuator_speeds: defined(path.actuator_speeds(i)),
            tensions: path.tensions(i),
            tension_margin: path.tension_margin[i],
            capacity_margin: path.capacity_margin[i],
            wrench_feasible: path.wrench_feasible[i],
            wrench_closure: path.wrench_closure[i],
            interference: path.interference(i),
            platform_crossing: path.platform_crossing(i),
        })
        .collect();
    let out = MotionOut {
        name: &design.name,
        samples,
        summary: &Summary::of(&path),
        infeasible: &path.infeasible,
    };
    write_json(io.stdout, &out, false)
}

/// One row a sample ([`Path::csv`], the page's export too).
fn write_csv(out: &mut dyn Write, path: &Path) -> Outcome {
    out.write_all(path.csv().as_bytes())?;
    out.flush()?;
    Ok(())
}
