//! `cdpr bench [--n 512] [--preset ID] [--repeat 10] [--kernel K] [--json]`: evaluates all four maps (and the
//! global sums) of each preset on an n x n grid over its workspace, single-threaded, and
//! prints poses per second: the best of `--repeat` runs, and the slowest for the spread.
//! `--kernel portable|avx2|avx512` picks the build of the point-platform kernel (default:
//! the widest this CPU runs). A rigid preset gets a second line: the interference-free map
//! alone ([`crate::interference::interference_map`]), best of the same runs.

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
    } else if args.preset.as_deref().is_none_or(|id| id == "synth3b") {
        super::synth::bench(io)?;
    }
    Ok(())
}
