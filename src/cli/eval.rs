//! `cdpr eval DESIGN.json [--nx N --ny N] [--maps] [--over wcw|grid]`: the global indices over
//! the workspace grid and, with `--maps`, the four maps. A design with a `forces` section also
//! gets `wfw` and `capacity` (null when no pose is wrench-feasible) in `global`, and the maps
//! `wrench_feasible` (0/1) and `capacity_margin` (N, null where undefined). Every design also
//! gets the interference-free ratio and, with `phi_range`, the orientation workspaces (see
//! `workspaces` below).

use super::args::EvalArgs;
use super::{Io, Outcome, read_design, with_grid_flags, write_json};
use crate::design::Platform;
use crate::grid::{self, GlobalIndices, Grid, Maps};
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

/// The global indices as they serialise ([`GlobalIndices`]), then the workspaces' indices.
#[derive(Serialize)]
struct GlobalOut<'a> {
    #[serde(flatten)]
    indices: &'a GlobalIndices,
    #[serde(flatten)]
    workspaces: workspaces::Globals,
}

/// The grid's maps as they serialise ([`Maps`]), then the workspaces' maps.
#[derive(Serialize)]
struct MapsOut<'a> {
    #[serde(flatten)]
    maps: &'a Maps,
    #[serde(flatten)]
    workspaces: workspaces::Maps,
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
    global: GlobalOut<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    maps: Option<MapsOut<'a>>,
}

/// The note printed beside the characteristic length of a rigid platform.
pub const RIGID_NOTE: &str = "rotation scaled by L: the indices use the moment row of A divided \
                              by L (N m -> N), so K is in N/m throughout";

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
    let (extra_global, extra_maps) = workspaces::evaluate(&robot, &g, maps.is_some())?;
    let rigid = design.platform == Platform::Rigid;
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
            indices: &gi,
            workspaces: extra_global,
        },
        maps: maps.as_ref().map(|m| MapsOut {
            maps: m,
            workspaces: extra_maps.unwrap_or_default(),
        }),
    };
    write_json(io.stdout, &out, maps.is_some())
}

/// Issue 10: the interference-free ratio (every design) and the orientation workspaces (a
/// design with `phi_range`), in `global` and, with `--maps`, in `maps`.
mod workspaces {
    use crate::error::Result;
    use crate::grid::Grid;
    use crate::interference::{self, Interference};
    use crate::orientation::{self, OrientationGlobal};
    use crate::robot::Robot;
    use serde::Serialize;

    /// Added to `global`.
    #[derive(Serialize)]
    pub(super) struct Globals {
        /// Share of grid poses (at `phi`) with no interfering pair and no platform crossing.
        interference_free: f64,
        /// With `phi_range`: the total-orientation and maximal workspace ratios.
        #[serde(skip_serializing_if = "Option::is_none")]
        orientation: Option<OrientationGlobal>,
    }

    /// Added to `maps`.
    #[derive(Serialize, Default)]
    pub(super) struct Maps {
        /// 0/1 at `phi`.
        interference_free: Vec<u8>,
        /// With `phi_range`: the share of sampled orientations with wrench closure.
        #[serde(skip_serializing_if = "Option::is_none")]
        orientation_fraction: Option<Vec<f32>>,
        /// With `phi_range` and `forces`: the share that are wrench-feasible.
        #[serde(skip_serializing_if = "Option::is_none")]
        orientation_fraction_wrench_feasible: Option<Vec<f32>>,
    }

    /// Both, the maps only with `--maps`.
    pub(super) fn evaluate(
        robot: &Robot,
        g: &Grid,
        with_maps: bool,
    ) -> Result<(Globals, Option<Maps>)> {
        let f = Interference::new(robot.design())?;
        let (free, count) = interference::interference_map(&f, g);
        let orient = robot
            .design()
            .workspace
            .phi_samples()
            .map(|phis| orientation::evaluate(robot, g, &phis));
        let global = Globals {
            interference_free: count.ratio(),
            orientation: orient.as_ref().map(|(_, c)| c.global()),
        };
        let maps = with_maps.then(|| Maps {
            interference_free: free,
            orientation_fraction: orient.as_ref().map(|(m, _)| m.fraction()),
            orientation_fraction_wrench_feasible: orient
                .as_ref()
                .filter(|(m, _)| !m.feasible.is_empty())
                .map(|(m, _)| m.feasible_fraction()),
        });
        Ok((global, maps))
    }
}
