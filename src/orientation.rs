//! Orientation workspaces of a rigid platform (issue 10, §2): over a range of orientations
//! sampled at phi_s = lo + (hi - lo) s / (nphi - 1), s = 0..nphi-1 ([`Workspace::phi_samples`]),
//! at each (x, y) of the grid
//!
//! - the **orientation count**: how many of the sampled phi_s give wrench closure (the
//!   orientation fraction is that count over nphi, [`OrientationMaps::fraction`]);
//! - the **total-orientation** workspace: the poses where it holds at every sample;
//! - the **maximal** workspace: the poses where it holds at some sample;
//!
//! and, for a design with a `forces` section, the same for wrench feasibility.
//!
//! Entry points: [`orientation_rows`] (a band of rows, for callers that spread the rows over
//! threads or Web Workers: bands are independent and their [`OrientationCounts`] merge),
//! [`evaluate`] (the whole grid) and [`of_design`] (the design's own grid and range).
//!
//! Each sample is one call of [`grid::evaluate_rows`] on the band with `Grid { phi: phi_s, .. }`,
//! so the counts are those of the single-phi maps to the bit, whatever kernel the grid runs.
//! Memory is O(band): the counts plus one band of single-phi maps, reused for every sample.
//!
//! [`Workspace::phi_samples`]: crate::design::Workspace::phi_samples

use crate::grid::{self, Grid, Maps};
use crate::robot::Robot;
use serde::Serialize;
use std::ops::Range;

/// The band's counts: per pose of the band (row-major, x fastest, indexed from the band's
/// first row), how many sampled orientations satisfy each condition.
pub struct OrientationRows<'a> {
    /// Samples with wrench closure, one per pose of the band.
    pub closure: &'a mut [u32],
    /// Samples that are wrench-feasible, one per pose of the band; `None` to skip (it is
    /// computed only when the design has a `forces` section).
    pub feasible: Option<&'a mut [u32]>,
}

/// Poses of the x-y grid in the total-orientation and in the maximal workspace.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// Poses where the condition holds at every sampled orientation.
    pub total: usize,
    /// Poses where it holds at some sampled orientation.
    pub maximal: usize,
}

impl Tally {
    fn add(&mut self, count: u32, nphi: usize) {
        self.total += (count as usize == nphi) as usize;
        self.maximal += (count > 0) as usize;
    }

    fn merge(&mut self, o: &Tally) {
        self.total += o.total;
        self.maximal += o.maximal;
    }

    fn ratios(&self, poses: usize) -> Ratios {
        let r = |n: usize| {
            if poses > 0 {
                n as f64 / poses as f64
            } else {
                0.0
            }
        };
        Ratios {
            total: r(self.total),
            maximal: r(self.maximal),
        }
    }
}

/// The counts of a band (or of the whole grid, once merged).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OrientationCounts {
    /// Poses of the x-y grid counted.
    pub poses: usize,
    /// Wrench closure.
    pub closure: Tally,
    /// Wrench feasibility; `None` when not computed (no `forces` section, or not asked for).
    pub feasible: Option<Tally>,
}

impl OrientationCounts {
    /// Adds another band's counts.
    pub fn merge(&mut self, o: &OrientationCounts) {
        self.poses += o.poses;
        self.closure.merge(&o.closure);
        self.feasible = match (self.feasible, o.feasible) {
            (Some(mut a), Some(b)) => {
                a.merge(&b);
                Some(a)
            }
            (a, b) => a.or(b),
        };
    }

    /// The global ratios (shares of the x-y grid's poses).
    pub fn global(&self) -> OrientationGlobal {
        OrientationGlobal {
            total: self.closure.ratios(self.poses).total,
            maximal: self.closure.ratios(self.poses).maximal,
            wrench_feasible: self.feasible.map(|t| t.ratios(self.poses)),
        }
    }
}

/// Two shares of the grid's poses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ratios {
    /// Share of poses in the total-orientation workspace.
    pub total: f64,
    /// Share of poses in the maximal workspace.
    pub maximal: f64,
}

/// `global.orientation` of `cdpr eval`: the wrench-closure ratios and, with forces, the
/// wrench-feasible ones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrientationGlobal {
    /// Share of the grid's poses with wrench closure at every sampled orientation.
    pub total: f64,
    /// Share with wrench closure at some sampled orientation.
    pub maximal: f64,
    /// The same for wrench feasibility, when the design has a `forces` section.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wrench_feasible: Option<Ratios>,
}

/// The band at one orientation (`grid.phi`) by the grid's kernel: wrench closure into
/// `band.wrench_closure` and, when the band has room for them (a design with forces, asked
/// for), wrench feasibility into `band.wrench_feasible` (the grid's force maps, issue 9).
fn band_at(robot: &Robot, grid: &Grid, rows: Range<usize>, b: &mut Maps) {
    grid::evaluate_rows(robot, grid, rows, Some(b.rows_mut()));
}

/// Counts rows `rows` of `grid` over the orientations `phis` (`grid.phi` is ignored): for each
/// pose of the band, the number of `phis` with wrench closure into `out.closure` and, when
/// `out.feasible` is given and the design has a `forces` section, the number that are
/// wrench-feasible. Both slices hold at least `rows.len() * grid.nx` entries and are
/// overwritten. Returns the band's tallies, which [`OrientationCounts::merge`] adds up.
///
/// A pose with no sample (empty `phis`) counts in neither workspace.
pub fn orientation_rows(
    robot: &Robot,
    grid: &Grid,
    phis: &[f64],
    rows: Range<usize>,
    out: OrientationRows<'_>,
) -> OrientationCounts {
    let n = rows.len() * grid.nx;
    let closure = &mut out.closure[..n];
    closure.fill(0);
    let has_forces = robot.forces().is_some();
    let mut feasible = out.feasible.filter(|_| has_forces).map(|f| &mut f[..n]);
    if let Some(f) = feasible.as_mut() {
        f.fill(0);
    }
    // one band of single-phi maps, reused for every sample
    let mut band = Maps::empty(grid.rows(rows.clone()), feasible.is_some());
    for &phi in phis {
        let g = Grid { phi, ..*grid };
        band_at(robot, &g, rows.clone(), &mut band);
        for (c, &w) in closure.iter_mut().zip(&band.wrench_closure) {
            *c += w as u32;
        }
        if let Some(f) = feasible.as_mut() {
            for (c, &w) in f.iter_mut().zip(&band.wrench_feasible) {
                *c += w as u32;
            }
        }
    }
    let nphi = phis.len();
    let mut counts = OrientationCounts {
        poses: n,
        ..OrientationCounts::default()
    };
    let tally = |v: &[u32]| {
        let mut t = Tally::default();
        v.iter().for_each(|&c| t.add(c, nphi));
        t
    };
    counts.closure = if nphi > 0 {
        tally(closure)
    } else {
        Tally::default()
    };
    counts.feasible = feasible.map(|f| if nphi > 0 { tally(f) } else { Tally::default() });
    counts
}

/// The orientation counts over a whole grid.
#[derive(Debug, Clone, PartialEq)]
pub struct OrientationMaps {
    /// The x-y grid (its `phi` is not used).
    pub grid: Grid,
    /// The sampled orientations.
    pub phis: Vec<f64>,
    /// Per pose (row-major, x fastest, from y_min): samples with wrench closure.
    pub closure: Vec<u32>,
    /// Per pose: wrench-feasible samples; empty without a `forces` section.
    pub feasible: Vec<u32>,
}

/// count / nphi as f32 per pose (0 for no samples): the orientation fraction.
pub fn fraction_of(counts: &[u32], nphi: usize) -> Vec<f32> {
    let n = nphi.max(1) as f64;
    counts.iter().map(|&c| (c as f64 / n) as f32).collect()
}

/// 1 where the condition holds at every one of the `nphi` samples (the total-orientation
/// workspace), 0 elsewhere (for the contour code).
pub fn total_of(counts: &[u32], nphi: usize) -> Vec<u8> {
    let n = nphi as u32;
    counts.iter().map(|&c| (n > 0 && c == n) as u8).collect()
}

/// 1 where the condition holds at some sample (the maximal workspace), 0 elsewhere.
pub fn maximal_of(counts: &[u32]) -> Vec<u8> {
    counts.iter().map(|&c| (c > 0) as u8).collect()
}

impl OrientationMaps {
    /// The orientation fraction of wrench closure: count / nphi, in [0, 1].
    pub fn fraction(&self) -> Vec<f32> {
        fraction_of(&self.closure, self.phis.len())
    }

    /// The orientation fraction of wrench feasibility; empty without forces.
    pub fn feasible_fraction(&self) -> Vec<f32> {
        fraction_of(&self.feasible, self.phis.len())
    }

    /// The total-orientation workspace of wrench closure, 0/1 (for the contour code).
    pub fn total(&self) -> Vec<u8> {
        total_of(&self.closure, self.phis.len())
    }

    /// The maximal workspace of wrench closure, 0/1.
    pub fn maximal(&self) -> Vec<u8> {
        maximal_of(&self.closure)
    }
}

/// The orientation counts and tallies over the whole `grid`, single-threaded.
pub fn evaluate(robot: &Robot, grid: &Grid, phis: &[f64]) -> (OrientationMaps, OrientationCounts) {
    let n = grid.poses();
    let has_forces = robot.forces().is_some();
    let mut closure = vec![0u32; n];
    let mut feasible = vec![0u32; if has_forces { n } else { 0 }];
    let out = OrientationRows {
        closure: &mut closure,
        feasible: has_forces.then_some(&mut feasible[..]),
    };
    let counts = orientation_rows(robot, grid, phis, 0..grid.ny, out);
    let maps = OrientationMaps {
        grid: *grid,
        phis: phis.to_vec(),
        closure,
        feasible,
    };
    (maps, counts)
}

/// The orientation workspaces of the design's own grid and `phi_range` / `nphi`; `None` when
/// the design has no orientation range.
pub fn of_design(robot: &Robot) -> Option<(OrientationMaps, OrientationCounts)> {
    let phis = robot.design().workspace.phi_samples()?;
    Some(evaluate(robot, &Grid::of(robot), &phis))
}
