//! What the page shows of a rigid platform's cables at its pose: which cables interfere with
//! another one or cross the platform ([`crate::interference`]), for the robot view's warning;
//! and a slot's issue-10 maps ([`RigidMaps`]): interference-free, usable workspace,
//! orientation workspaces.

use super::slot::Slot;
use crate::design::Platform;
use crate::grid::{Grid, Maps};
use crate::interference::{FreeCount, Interference, Report, interference_map};
use crate::orientation::{OrientationRows, orientation_rows};
use crate::render::contour::usable_boundary;
use crate::render::contour::wcw_boundary;
use crate::report::{GlobalView, fmt4};
use crate::robot::Robot;

/// The rigid-platform and interference views of one slot at a pose (from
/// [`super::Session::rigid`]).
#[derive(Debug, Clone, Copy)]
pub struct RigidPart<'a> {
    slot: &'a Slot,
    pose: (f64, f64),
}

impl<'a> RigidPart<'a> {
    /// The views of `slot` at `pose` (metres).
    pub fn new(slot: &'a Slot, pose: (f64, f64)) -> Self {
        RigidPart { slot, pose }
    }

    /// Per cable of the slot's design: whether, at the platform's pose (x, y and the
    /// workspace's phi), it interferes with another cable or crosses the platform. All false
    /// when the design cannot be compiled for the test.
    pub fn cable_warnings(&self) -> Vec<bool> {
        let d = &self.slot.design;
        let k = d.cables.len();
        let Ok(i) = Interference::new(d) else {
            return vec![false; k];
        };
        let ((x, y), phi) = (self.pose, d.workspace.phi);
        let mut r = Report::new();
        i.at(x, y, phi, &mut r);
        (0..k)
            .map(|j| r.crosses(j) || (0..k).any(|o| r.interferes(j, o)))
            .collect()
    }
}

/// A boundary as segments in metres.
pub type Segments = Vec<[[f64; 2]; 2]>;

/// The orientation workspaces of a slot whose design has a `phi_range`: the share of sampled
/// orientations with wrench closure (or, with a `forces` section, wrench feasibility) at each
/// pose of the x-y grid, and the boundaries of the total-orientation and maximal workspaces.
#[derive(Debug, Clone, PartialEq)]
pub struct OrientationView {
    /// count / nphi per pose ([`crate::orientation::fraction_of`]).
    pub fraction: Vec<f32>,
    /// `cdpr eval`'s `global.orientation.total` (or, for the wrench-feasible view,
    /// `global.orientation.wrench_feasible.total`).
    pub total: f64,
    /// The maximal workspace ratio.
    pub maximal: f64,
    /// The total-orientation workspace's boundary (drawn solid).
    pub total_segments: Segments,
    /// The maximal workspace's boundary (drawn dashed).
    pub maximal_segments: Segments,
}

/// The issue-10 maps of a slot, taken on the slot's grid at its `phi`: the interference-free
/// map and the usable workspace's boundary (rigid designs only: they are computed on the main
/// thread after the workers' maps, and for a point platform's 512 x 512 grid the pairwise
/// segment tests would cost more than the 60 Hz frame the page keeps), and the orientation
/// workspaces (a design with a `phi_range`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RigidMaps {
    /// 1 where no cables interfere and none crosses the platform, 0 elsewhere; empty when the
    /// interference test could not be set up.
    pub interference_free: Vec<u8>,
    /// Its counts (`global.interference_free` is their ratio).
    pub free: FreeCount,
    /// The usable workspace's boundary (wrench closure and interference-free), dashed.
    pub usable_segments: Segments,
    /// With a `phi_range`: wrench closure.
    pub orientation: Option<OrientationView>,
    /// With a `phi_range` and a `forces` section: wrench feasibility.
    pub orientation_feasible: Option<OrientationView>,
}

impl OrientationView {
    /// The view of one condition's counts per pose (`counts` of `nphi` samples on `g`) and
    /// its global ratios.
    fn of(counts: &[u32], nphi: usize, g: &Grid, ratios: crate::orientation::Ratios) -> Self {
        use crate::orientation::{fraction_of, maximal_of, total_of};
        OrientationView {
            fraction: fraction_of(counts, nphi),
            total: ratios.total,
            maximal: ratios.maximal,
            total_segments: wcw_boundary(&total_of(counts, nphi), g),
            maximal_segments: wcw_boundary(&maximal_of(counts), g),
        }
    }
}

impl RigidMaps {
    /// The maps of `robot` on the grid of `maps` (its single-phi maps, for the usable
    /// workspace).
    pub fn of(robot: &Robot, maps: &Maps) -> RigidMaps {
        let g = &maps.grid;
        let mut out = RigidMaps::default();
        let rigid = robot.design().platform == Platform::Rigid;
        if let Some(f) = (rigid.then(|| Interference::new(robot.design()).ok())).flatten() {
            (out.interference_free, out.free) = interference_map(&f, g);
            out.usable_segments = usable_boundary(&maps.wrench_closure, &out.interference_free, g);
        }
        if let Some(phis) = robot.design().workspace.phi_samples() {
            let n = g.poses();
            let forces = robot.forces().is_some();
            let (mut closure, mut feasible) =
                (vec![0u32; n], vec![0u32; if forces { n } else { 0 }]);
            let rows = OrientationRows {
                closure: &mut closure,
                feasible: forces.then_some(&mut feasible[..]),
            };
            let counts = orientation_rows(robot, g, &phis, 0..g.ny, rows);
            let global = counts.global();
            let closure_ratios = crate::orientation::Ratios {
                total: global.total,
                maximal: global.maximal,
            };
            out.orientation = Some(OrientationView::of(&closure, phis.len(), g, closure_ratios));
            out.orientation_feasible =
                (global.wrench_feasible).map(|r| OrientationView::of(&feasible, phis.len(), g, r));
        }
        out
    }

    /// Whether the interference map covers `grid`.
    pub fn has_interference(&self, grid: &Grid) -> bool {
        self.interference_free.len() == grid.poses()
    }

    /// The orientation view, when it covers `grid`.
    pub fn orientation_on(&self, grid: &Grid) -> Option<&OrientationView> {
        (self.orientation.as_ref()).filter(|o| o.fraction.len() == grid.poses())
    }

    /// The wrench-feasible orientation view, when it covers `grid`.
    pub fn orientation_feasible_on(&self, grid: &Grid) -> Option<&OrientationView> {
        (self.orientation_feasible.as_ref()).filter(|o| o.fraction.len() == grid.poses())
    }
}

/// The global figures of a slot's issue-10 maps, for the table: the orientation workspaces'
/// ratios (total, maximal) and the interference-free ratio, `None` where the design has no
/// such map. Kept apart from the maps so that a preview's maps leave the last full grid's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RigidGlobal {
    /// With a `phi_range`: wrench closure's [total, maximal].
    pub orientation: Option<[f64; 2]>,
    /// With a `phi_range` and forces: wrench feasibility's [total, maximal].
    pub orientation_feasible: Option<[f64; 2]>,
    /// A rigid design's interference-free ratio.
    pub interference_free: Option<f64>,
}

impl RigidGlobal {
    /// The figures of `r`, the maps of `grid`.
    pub fn of(r: &RigidMaps, grid: &Grid) -> RigidGlobal {
        let pair = |o: Option<&OrientationView>| o.map(|o| [o.total, o.maximal]);
        RigidGlobal {
            orientation: pair(r.orientation_on(grid)),
            orientation_feasible: pair(r.orientation_feasible_on(grid)),
            interference_free: r.has_interference(grid).then(|| r.free.ratio()),
        }
    }
}

/// The issue-10 cells of the global table.
pub(super) fn table_cells(v: &mut GlobalView, r: &RigidGlobal) {
    let part = |o: Option<[f64; 2]>, k: usize| fmt4(o.map(|o| o[k]));
    v.orientation_total = part(r.orientation, 0);
    v.orientation_maximal = part(r.orientation, 1);
    v.orientation_wfw_total = part(r.orientation_feasible, 0);
    v.orientation_wfw_maximal = part(r.orientation_feasible, 1);
    v.interference_free = fmt4(r.interference_free);
}

/// The ratios a / b of the issue-10 cells.
pub(super) fn table_ratios(v: &mut GlobalView, a: &RigidGlobal, b: &RigidGlobal) {
    let ratio = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) if y != 0.0 => Some(x / y),
        _ => None,
    };
    let part = |o: Option<[f64; 2]>, k: usize| o.map(|o| o[k]);
    let (oa, ob) = (a.orientation, b.orientation);
    v.orientation_total = fmt4(ratio(part(oa, 0), part(ob, 0)));
    v.orientation_maximal = fmt4(ratio(part(oa, 1), part(ob, 1)));
    let (fa, fb) = (a.orientation_feasible, b.orientation_feasible);
    v.orientation_wfw_total = fmt4(ratio(part(fa, 0), part(fb, 0)));
    v.orientation_wfw_maximal = fmt4(ratio(part(fa, 1), part(fb, 1)));
    v.interference_free = fmt4(ratio(a.interference_free, b.interference_free));
}

/// Appends the issue-10 values at (x, y) of `slot`'s grid to a hover readout.
pub(super) fn hover_more(out: &mut String, slot: &Slot, x: f64, y: f64) {
    let g = &slot.maps.grid;
    let Some((i, r)) = g.cell_of(x, y).filter(|_| !out.is_empty()) else {
        return;
    };
    let p = r * g.nx + i;
    if slot.rigid.has_interference(g) {
        out.push_str(match slot.rigid.interference_free[p] {
            1 => " · interference-free",
            _ => " · cables interfere",
        });
    }
    if let Some(o) = slot.rigid.orientation_on(g) {
        out.push_str(&format!(" · orientation fraction {:.3}", o.fraction[p]));
    }
    if let Some(o) = slot.rigid.orientation_feasible_on(g) {
        out.push_str(&format!(" (wrench-feasible {:.3})", o.fraction[p]));
    }
}

/// [`crate::report::csv`] of the slot's maps with an `interference_free` column (0/1) and,
/// with a phi range, an `orientation_fraction` column (and, with forces too, an
/// `orientation_fraction_wrench_feasible` column), when they cover the grid.
pub(super) fn csv(slot: &Slot) -> String {
    let g = &slot.maps.grid;
    let base = crate::report::csv(&slot.maps);
    let r = &slot.rigid;
    let free = (r.has_interference(g)).then_some(&r.interference_free);
    let orient = r.orientation_on(g).map(|o| &o.fraction);
    let feasible = r.orientation_feasible_on(g).map(|o| &o.fraction);
    if free.is_none() && orient.is_none() {
        return base;
    }
    let mut out = String::with_capacity(base.len() + g.poses() * 20);
    for (k, line) in base.lines().enumerate() {
        out.push_str(line);
        if k == 0 {
            for (name, on) in [
                ("interference_free", free.is_some()),
                ("orientation_fraction", orient.is_some()),
                ("orientation_fraction_wrench_feasible", feasible.is_some()),
            ] {
                if on {
                    out.push(',');
                    out.push_str(name);
                }
            }
        } else {
            if let Some(f) = free {
                out.push_str(&format!(",{}", f[k - 1]));
            }
            for o in [orient, feasible].into_iter().flatten() {
                out.push_str(&format!(",{}", o[k - 1]));
            }
        }
        out.push('\n');
    }
    out
}
