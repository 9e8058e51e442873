//! `cdpr eval DESIGN.json [--nx N --ny N] [--maps] [--over wcw|grid]`: the global indices over
//! the workspace grid and, with `--maps`, the four maps. A design with a `forces` section also
//! gets `wfw` and `capacity` (null when no pose is wrench-feasible) in `global`, and the maps
//! `wrench_feasible` (0/1) and `capacity_margin` (N, null where undefined).

use super::args::EvalArgs;
use super::{Io, Outcome, read_design, with_grid_flags, write_json};
use crate::design::Platform;
use crate::grid::{self, AverageOver, Grid, Maps};
use crate::robot::Robot;
use serde::Serialize;

#[derive(Serialize)]
struct GridOut {
    x: [f64; 2],
    y: [f64; 2],
    nx: usize,
    ny: usize,
    phi: f64,
}

#[derive(Serialize)]
struct Undefined {
    dexterity: usize,
    stiffness_index: usize,
    stiffness_magnitude: usize,
}

#[derive(Serialize)]
struct GlobalOut {
    gdi: Option<f64>,
    gsi: Option<f64>,
    gsm: Option<f64>,
    wcw: f64,
    averaged_over: AverageOver,
    averaged_poses: usize,
    wrench_closure_poses: usize,
    undefined: Undefined,
    #[serde(skip_serializing_if = "Option::is_none")]
    wfw: Option<f64>,
    /// Present (possibly null) exactly when `wfw` is.
    #[serde(skip_serializing_if = "Option::is_none")]
    capacity: Option<Option<f64>>,
}

#[derive(Serialize)]
struct MapsOut {
    dexterity: Vec<Option<f32>>,
    stiffness_index: Vec<Option<f32>>,
    stiffness_magnitude: Vec<Option<f32>>,
    wrench_closure: Vec<u8>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wrench_feasible: Option<Vec<u8>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    capacity_margin: Option<Vec<Option<f32>>>,
}

#[derive(Serialize)]
struct EvalOut<'a> {
    name: &'a str,
    platform: Platform,
    poses: usize,
    grid: GridOut,
    #[serde(skip_serializing_if = "Option::is_none")]
    characteristic_length: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<&'static str>,
    global: GlobalOut,
    #[serde(skip_serializing_if = "Option::is_none")]
    maps: Option<MapsOut>,
}

/// The note printed beside the characteristic length of a rigid platform.
pub const RIGID_NOTE: &str = "rotation scaled by L: the indices use the moment row of A divided \
                              by L (N m -> N), so K is in N/m throughout";

fn optional(v: &[f32]) -> Vec<Option<f32>> {
    v.iter().map(|&x| (!x.is_nan()).then_some(x)).collect()
}

/// `cdpr eval`.
pub fn run(a: &EvalArgs, io: &mut Io<'_>) -> Outcome {
    let over = a.over;
    let mut design = read_design(&a.design, io.stdin)?;
    let w = &mut design.workspace;
    w.nx = a.nx.unwrap_or(w.nx);
    w.ny = a.ny.unwrap_or(w.ny);
    let from_flags = a.nx.is_some() || a.ny.is_some();
    let robot = Robot::new(&design).map_err(|e| with_grid_flags(e, from_flags))?;
    let g = Grid::of(&robot);
    let (maps, acc) = if a.maps {
        let (m, a) = grid::evaluate(&robot, &g);
        (Some(m), a)
    } else {
        (None, grid::evaluate_rows(&robot, &g, 0..g.ny, None))
    };
    let gi = acc.global(over);
    let rigid = design.platform == Platform::Rigid;
    let forces = robot.forces().is_some();
    let out = EvalOut {
        name: &design.name,
        platform: design.platform,
        poses: gi.poses,
        grid: GridOut {
            x: g.x,
            y: g.y,
            nx: g.nx,
            ny: g.ny,
            phi: g.phi,
        },
        characteristic_length: rigid.then(|| robot.characteristic_length()),
        note: rigid.then_some(RIGID_NOTE),
        global: GlobalOut {
            gdi: gi.gdi,
            gsi: gi.gsi,
            gsm: gi.gsm,
            wcw: gi.wcw,
            averaged_over: gi.averaged_over,
            averaged_poses: match over {
                AverageOver::Wcw => gi.wrench_closure_poses,
                AverageOver::Grid => gi.poses,
            },
            wrench_closure_poses: gi.wrench_closure_poses,
            undefined: Undefined {
                dexterity: gi.undefined[0],
                stiffness_index: gi.undefined[1],
                stiffness_magnitude: gi.undefined[2],
            },
            wfw: gi.wfw,
            capacity: gi.wfw.map(|_| gi.capacity),
        },
        maps: maps.as_ref().map(|m: &Maps| MapsOut {
            dexterity: optional(&m.dexterity),
            stiffness_index: optional(&m.stiffness_index),
            stiffness_magnitude: optional(&m.stiffness_magnitude),
            wrench_closure: m.wrench_closure.clone(),
            wrench_feasible: forces.then(|| m.wrench_feasible.clone()),
            capacity_margin: forces.then(|| optional(&m.capacity_margin)),
        }),
    };
    write_json(io.stdout, &out, maps.is_some())
}
