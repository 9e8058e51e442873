//! `cdpr bench [--n 512] [--preset ID] [--repeat 10] [--kernel K] [--json]`: evaluates all four maps (and the
//! global sums) of each preset on an n x n grid over its workspace, single-threaded, and
//! prints poses per second: the best of `--repeat` runs, and the slowest for the spread.
//! `--kernel portable|avx2|avx512` picks the build of the point-platform kernel (default:
//! the widest this CPU runs). A rigid preset gets a second line: the interference-free map
//! alone ([`crate::interference::interference_map`]), best of the same runs. Last, the motion
//! figure (issue 16, [`motion_design`]): samples per second of [`crate::motion::Motion::run`]
//! on a 10,001-sample path of rigid8p-load with a mass, tensions and interference.

use super::args::BenchArgs;
use super::{Io, Outcome, printable, usage, write_json};
use crate::design::Platform;
use crate::grid::{self, Grid};
use crate::interference::{Interference, interference_map};
use crate::lanes::Kernel;
use crate::presets;
use crate::robot::Robot;
use serde::Serialize;
use std::time::Instant;

#[derive(Serialize)]
struct Figure {
    id: &'static str,
    n: usize,
    poses: usize,
    runs: usize,
    best_poses_per_second: f64,
    worst_poses_per_second: f64,
}

/// `cdpr bench`.
pub fn run(args: &BenchArgs, io: &mut Io<'_>) -> Outcome {
    let parsed = args
        .kernel
        .as_deref()
        .map_or(Ok(grid::point_kernel()), str::parse::<Kernel>);
    let Some(kernel) = parsed.ok().filter(|&k| grid::kernel_available(k)) else {
        return Err(usage(format!(
            "--kernel: '{}' is not a kernel build this CPU runs: use portable, avx2 or avx512 \
             (this CPU's widest: {})",
            printable(args.kernel.as_deref().unwrap_or_default()),
            grid::point_kernel()
        )));
    };
    let (n, runs) = (args.n, args.repeat);
    let chosen: Vec<_> = presets::all()
        .into_iter()
        .filter(|p| args.preset.as_deref().is_none_or(|id| p.id == id))
        .collect();
    let json = args.json;
    if !json {
        writeln!(
            io.stdout,
            "all four maps on {n} x {n} poses, single-threaded, best (slowest) of {runs} runs; \
             point-platform kernel: {kernel}",
        )?;
    }
    let mut figures = Vec::new();
    for p in chosen {
        let robot = Robot::new(&p.design)?;
        let mut g = Grid::of(&robot);
        g.nx = n;
        g.ny = n;
        let (mut best, mut worst) = (f64::INFINITY, 0.0f64);
        let mut checksum = 0.0;
        for _ in 0..runs {
            let t = Instant::now();
            let Some((maps, acc)) = grid::evaluate_with_kernel(&robot, &g, kernel) else {
                return Err(usage("--kernel: not available on this CPU"));
            };
            let dt = t.elapsed().as_secs_f64().max(1e-9);
            // use the results so that nothing is optimised away
            checksum += acc.grid.sum[0] + maps.wrench_closure[maps.wrench_closure.len() / 2] as f64;
            best = best.min(dt);
            worst = worst.max(dt);
        }
        let poses = g.poses();
        let fig = Figure {
            id: p.id,
            n,
            poses,
            runs,
            best_poses_per_second: poses as f64 / best,
            worst_poses_per_second: poses as f64 / worst,
        };
        if !json {
            writeln!(
                io.stdout,
                "{:<8} {:>7.1} M poses/s ({:>5.1})  {:>7.2} ms per grid  [checksum {:.3}]",
                fig.id,
                fig.best_poses_per_second / 1e6,
                fig.worst_poses_per_second / 1e6,
                best * 1e3,
                checksum / runs as f64
            )?;
        }
        if !json && p.design.platform == Platform::Rigid {
            let f = Interference::new(&p.design)?;
            let (mut best, mut free) = (f64::INFINITY, 0);
            for _ in 0..runs {
                let t = Instant::now();
                free += interference_map(&f, &g).1.free;
                best = best.min(t.elapsed().as_secs_f64());
            }
            writeln!(
                io.stdout,
                "{:<8} interference {n} x {n}: {:.2} ms per map  [{} free poses]",
                fig.id,
                best * 1e3,
                free / runs
            )?;
        }
        figures.push(fig);
    }
    if json {
        write_json(io.stdout, &figures, false)?;
    } else {
        if args.preset.as_deref().is_none_or(|id| id == "rigid8p-load") {
            write_motion_figure(io, runs)?;
        }
        if args.preset.as_deref().is_none_or(|id| id == "synth3b") {
            super::synth::bench(io)?;
        }
    }
    Ok(())
}

/// The motion figure's line.
fn write_motion_figure(io: &mut Io<'_>, runs: usize) -> Outcome {
    let (samples, best, worst, cpu, infeasible) = motion_figure(runs)?;
    let per_cpu = cpu.map_or(String::new(), |c| {
        format!(
            ", {:.0} samples per CPU second",
            (samples * runs) as f64 / c
        )
    });
    writeln!(
        io.stdout,
        "motion   rigid8p-load with 5 kg, {samples} samples: {:.0} samples/s ({:.0}){per_cpu}, \
         {:.2} ms per path  [{infeasible} infeasible samples]",
        samples as f64 / best,
        samples as f64 / worst,
        best * 1e3
    )?;
    Ok(())
}

/// rigid8p-load carrying its 5 kg as a mass (inertia 0.01 kg m^2, centre of mass 0.04 m
/// off the reference point, gravity [0, -9.81]) along a quintic path over its workspace
/// through five waypoints in 10 s, sampled every millisecond: 10,001 samples.
pub fn motion_design() -> crate::Design {
    use crate::design::Mass;
    use crate::motion::{Interpolation, Trajectory, Waypoint};
    let mut d = presets::rigid_parallelogram_load();
    if let Some(f) = &mut d.forces {
        f.load = Default::default();
        f.mass = Some(Mass {
            mass: 5.0,
            inertia: Some(0.01),
            com: Some([0.04, 0.0]),
        });
        f.gravity = Some([0.0, -9.81]);
    }
    let poses = [
        [0.3, 0.3, 0.0],
        [0.7, 0.35, 0.2],
        [0.65, 0.7, -0.1],
        [0.3, 0.65, 0.15],
        [0.5, 0.5, 0.0],
    ];
    let points = poses
        .iter()
        .enumerate()
        .map(|(i, p)| Waypoint {
            t: 2.5 * i as f64,
            pose: p.to_vec(),
            velocity: None,
            acceleration: None,
        })
        .collect();
    d.trajectory = Some(Trajectory {
        interpolation: Interpolation::Quintic,
        time_step: 0.001,
        points,
    });
    d
}

/// The CPU time this thread has used, seconds (Linux: /proc/thread-self/stat, in clock ticks
/// of 10 ms), so that a busy machine's waits do not count; `None` elsewhere.
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // the fields after the command name (which is in parentheses and may hold spaces)
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (utime, stime) = (
        f.get(11)?.parse::<f64>().ok()?,
        f.get(12)?.parse::<f64>().ok()?,
    );
    Some((utime + stime) / 100.0)
}

/// (samples, best and worst seconds per path, CPU seconds of all runs, infeasible samples)
/// of `runs` runs.
type MotionFigure = (usize, f64, f64, Option<f64>, usize);

fn motion_figure(runs: usize) -> std::result::Result<MotionFigure, super::Failure> {
    let motion = crate::motion::Motion::new(&motion_design(), None)?;
    let (mut best, mut worst, mut infeasible) = (f64::INFINITY, 0.0f64, 0);
    let cpu0 = thread_cpu_seconds();
    for _ in 0..runs {
        let t = Instant::now();
        let path = motion.run();
        let summary = crate::motion::Summary::of(&path);
        let dt = t.elapsed().as_secs_f64().max(1e-9);
        infeasible = summary.infeasible_samples;
        best = best.min(dt);
        worst = worst.max(dt);
    }
    let cpu = cpu0
        .zip(thread_cpu_seconds())
        .map(|(a, b)| b - a)
        .filter(|&c| c >= 0.2);
    Ok((motion.times().len(), best, worst, cpu, infeasible))
}
