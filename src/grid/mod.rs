//! Maps over the workspace grid and the global indices (eqs. 12, 16, the GSM formula and the
//! WCW ratio).
//!
//! The grid samples the centres of nx x ny equal cells covering the workspace rectangle, row by
//! row from y_min, x fastest. Entry points: [`evaluate`] (maps and global indices),
//! [`global_indices`] (the global indices alone, no maps kept) and [`evaluate_rows`] (a band of
//! rows, for callers that split the work across threads).
//!
//! # Which poses the global indices average over
//!
//! Eq. 12 integrates over W, "the robot's workspace"; the paper's Table 1 is reproduced to its
//! two decimals when W is the wrench-closure workspace (the poses of the grid that are wrench
//! closure) and E S = 1 N. That is the default ([`AverageOver::Wcw`]); [`AverageOver::Grid`]
//! averages over every pose of the grid instead. Poses where an index is undefined are left
//! out of that index's average and counted in [`GlobalIndices::undefined`].
//!
//! # Layers
//!
//! The grid runs the maths of one pose ([`crate::robot`], [`crate::closure`],
//! [`crate::forces`]) over the poses of a grid; nothing below imports it. The force maps'
//! part of the kernels is [`forces`].

pub mod forces;

#[cfg(test)]
use self::forces::ForcePoses;
use self::forces::{ForceBand, LaneColumns};
pub use self::forces::{ForceRows, pose_margin};
use crate::design::Platform;
use crate::forces::ForceSums;
use crate::lanes::{Float, Kernel, LANES, Mask, Real};
use crate::robot::{Indices, PointLanes, RigidLanes, Robot};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Over which poses GDI, GSI and GSM are averaged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AverageOver {
    /// The wrench-closure poses: W of eq. 12 (reproduces Table 1).
    #[default]
    Wcw,
    /// Every pose of the grid.
    Grid,
}

impl AverageOver {
    /// Both, in the order the page lists them.
    pub const ALL: [AverageOver; 2] = [AverageOver::Wcw, AverageOver::Grid];

    /// The name used in files, links, the command line and the page: `wcw` or `grid`.
    pub fn name(self) -> &'static str {
        match self {
            AverageOver::Wcw => "wcw",
            AverageOver::Grid => "grid",
        }
    }
}

impl std::fmt::Display for AverageOver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for AverageOver {
    type Err = crate::error::Error;

    /// `wcw` or `grid`; anything else is an error that lists both.
    fn from_str(s: &str) -> crate::error::Result<AverageOver> {
        AverageOver::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                crate::error::Error::Usage(format!(
                    "unknown averaging set '{s}': use wcw (the wrench-closure poses, as in \
                     Table 1) or grid (every pose of the grid)"
                ))
            })
    }
}

/// The grid: a rectangle, its cell counts and the constant orientation phi.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// [x_min, x_max]
    pub x: [f64; 2],
    /// [y_min, y_max]
    pub y: [f64; 2],
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Orientation of a rigid platform, radians.
    pub phi: f64,
    /// `Some((NX, NY))` when these cells are a sample of a finer grid of NX x NY cells over
    /// the same rectangle ([`Grid::sampled`]): cell (i, r) is then that grid's cell
    /// ([`sample_index`]`(i, nx, NX)`, [`sample_index`]`(r, ny, NY)`), at that cell's own centre,
    /// so that every value computed here has the bits of the finer grid's at that cell.
    /// `None` for a grid of equal cells.
    pub sample_of: Option<(usize, usize)>,
}

/// The cell of a row of `fine` cells under the centre of cell `i` of a row of `coarse` equal
/// cells over the same interval (`coarse` <= `fine`): the one nearest, ((2 i + 1) fine) /
/// (2 coarse), exact in integers.
pub fn sample_index(i: usize, coarse: usize, fine: usize) -> usize {
    ((2 * i + 1) * fine) / (2 * coarse.max(1))
}

impl Grid {
    /// The grid of a design's workspace.
    pub fn of(robot: &Robot) -> Grid {
        let w = &robot.design().workspace;
        Grid {
            x: w.x,
            y: w.y,
            nx: w.nx,
            ny: w.ny,
            phi: w.phi,
            sample_of: None,
        }
    }

    /// The cells of this grid under the centres of a grid of at most `w` x `h` equal cells
    /// over the same rectangle (see [`Grid::sample_of`]): what a plot of `w` x `h` pixels
    /// shows of this grid, one cell a pixel. Itself when it has no more cells than that (or
    /// `w` or `h` is 0). A sample of a sample samples the original grid.
    pub fn sampled(&self, w: usize, h: usize) -> Grid {
        let (nx, ny) = self.sample_of.unwrap_or((self.nx, self.ny));
        let (w, h) = (w.min(nx), h.min(ny));
        if w == 0 || h == 0 || (w, h) == (nx, ny) {
            return Grid {
                nx,
                ny,
                sample_of: None,
                ..*self
            };
        }
        Grid {
            nx: w,
            ny: h,
            sample_of: Some((nx, ny)),
            ..*self
        }
    }

    /// The grid this one samples ([`Grid::sampled`]), or itself.
    pub fn full(&self) -> Grid {
        let (nx, ny) = self.sample_of.unwrap_or((self.nx, self.ny));
        Grid {
            nx,
            ny,
            sample_of: None,
            ..*self
        }
    }

    /// Number of poses.
    pub fn poses(&self) -> usize {
        self.nx * self.ny
    }

    /// x of column `i` (cell centre; for a sample, the centre of the finer grid's cell).
    pub fn x_at(&self, i: usize) -> f64 {
        let (i, n) = match self.sample_of {
            Some((fx, _)) => (sample_index(i, self.nx, fx), fx),
            None => (i, self.nx),
        };
        self.x[0] + (i as f64 + 0.5) * (self.x[1] - self.x[0]) / n as f64
    }

    /// y of row `r` (cell centre; for a sample, the centre of the finer grid's cell).
    pub fn y_at(&self, r: usize) -> f64 {
        let (r, n) = match self.sample_of {
            Some((_, fy)) => (sample_index(r, self.ny, fy), fy),
            None => (r, self.ny),
        };
        self.y[0] + (r as f64 + 0.5) * (self.y[1] - self.y[0]) / n as f64
    }

    /// The grid of rows `rows` of this one (a band): the same columns, the rectangle between
    /// those rows' edges. Its cells are the band's; the kernels evaluate a band on the whole
    /// grid's row ordinates ([`Grid::y_at`] of the rows), so its own `y_at` is only for
    /// showing.
    pub fn rows(&self, rows: Range<usize>) -> Grid {
        let dy = (self.y[1] - self.y[0]) / self.ny as f64;
        Grid {
            y: [
                self.y[0] + rows.start as f64 * dy,
                self.y[0] + rows.end as f64 * dy,
            ],
            ny: rows.len(),
            ..*self
        }
    }

    /// The cell holding (x, y), if inside.
    pub fn cell_of(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let fx = (x - self.x[0]) / (self.x[1] - self.x[0]);
        let fy = (y - self.y[0]) / (self.y[1] - self.y[0]);
        if !(0.0..1.0).contains(&fx) || !(0.0..1.0).contains(&fy) {
            return None;
        }
        Some((
            (fx * self.nx as f64) as usize,
            (fy * self.ny as f64) as usize,
        ))
    }
}

/// Sums for one set of poses.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sums {
    /// Poses in the set.
    pub poses: usize,
    /// (sum, count of defined) for dexterity, stiffness index, stiffness magnitude.
    pub sum: [f64; 3],
    /// Poses of the set at which each index is defined.
    pub defined: [usize; 3],
}

impl Sums {
    /// Adds one pose.
    #[cfg(test)]
    pub(crate) fn add(&mut self, li: &crate::robot::LocalIndices) {
        self.poses += 1;
        for (q, v) in [li.dexterity, li.stiffness_index, li.stiffness_magnitude]
            .into_iter()
            .enumerate()
        {
            if let Some(v) = v {
                self.sum[q] += v;
                self.defined[q] += 1;
            }
        }
    }

    fn merge(&mut self, o: &Sums) {
        self.poses += o.poses;
        for q in 0..3 {
            self.sum[q] += o.sum[q];
            self.defined[q] += o.defined[q];
        }
    }

    fn mean(&self, q: usize) -> Option<f64> {
        (self.defined[q] > 0).then(|| self.sum[q] / self.defined[q] as f64)
    }
}

/// Sums over the whole grid and over its wrench-closure poses, mergeable across row bands.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Accumulator {
    /// Every pose.
    pub grid: Sums,
    /// The wrench-closure poses.
    pub wcw: Sums,
    /// The force maps' sums (zero without forces).
    pub forces: ForceSums,
}

impl Accumulator {
    /// Adds another band's sums.
    pub fn merge(&mut self, o: &Accumulator) {
        self.grid.merge(&o.grid);
        self.wcw.merge(&o.wcw);
        self.forces.merge(&o.forces);
    }

    /// The global indices averaged over `over`.
    pub fn global(&self, over: AverageOver) -> GlobalIndices {
        let s = match over {
            AverageOver::Wcw => &self.wcw,
            AverageOver::Grid => &self.grid,
        };
        GlobalIndices {
            gdi: s.mean(0),
            gsi: s.mean(1),
            gsm: s.mean(2),
            wcw: if self.grid.poses > 0 {
                self.wcw.poses as f64 / self.grid.poses as f64
            } else {
                0.0
            },
            poses: self.grid.poses,
            wrench_closure_poses: self.wcw.poses,
            averaged_over: over,
            undefined: [
                s.poses - s.defined[0],
                s.poses - s.defined[1],
                s.poses - s.defined[2],
            ],
            wfw: self.forces.wfw(),
            capacity: self.forces.capacity(),
        }
    }
}

/// GDI, GSI, GSM and the WCW ratio (Table 1).
///
/// The one shape of the global indices: the explorer keeps a part of them per candidate
/// ([`crate::explore::Global`], `From`), the page prints them ([`crate::report::GlobalView`]),
/// and their `Serialize` is the `global` of `cdpr eval`: `gdi`, `gsi`, `gsm` (`null` where
/// undefined), `wcw`, `averaged_over`, `averaged_poses`, `wrench_closure_poses`, `undefined`
/// (`{dexterity, stiffness_index, stiffness_magnitude}`) and, with forces, `wfw` and
/// `capacity` (`null` when no pose is wrench-feasible).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlobalIndices {
    /// Mean of 1/kappa(J) (eq. 12); `None` when no pose of the set has it defined.
    pub gdi: Option<f64>,
    /// Mean of 1/kappa(K) (eq. 16).
    pub gsi: Option<f64>,
    /// Mean of M (eq. 17), N/m.
    pub gsm: Option<f64>,
    /// Wrench-closure poses / grid poses.
    pub wcw: f64,
    /// Grid poses.
    pub poses: usize,
    /// Wrench-closure poses.
    pub wrench_closure_poses: usize,
    /// The set GDI, GSI and GSM average over.
    pub averaged_over: AverageOver,
    /// Poses of that set left out of GDI, GSI, GSM because the index is undefined there.
    pub undefined: [usize; 3],
    /// Wrench-feasible poses / grid poses; `None` without forces.
    pub wfw: Option<f64>,
    /// Mean capacity margin (N) over the wrench-feasible poses; `None` without forces or
    /// when there are none.
    pub capacity: Option<f64>,
}

impl GlobalIndices {
    /// The poses GDI, GSI and GSM average over: the wrench-closure poses or the grid's.
    pub fn averaged_poses(&self) -> usize {
        match self.averaged_over {
            AverageOver::Wcw => self.wrench_closure_poses,
            AverageOver::Grid => self.poses,
        }
    }
}

impl Serialize for GlobalIndices {
    /// The `global` of `cdpr eval` (see the type's docs); `poses` is the answer's own field.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        #[derive(Serialize)]
        struct Undefined {
            dexterity: usize,
            stiffness_index: usize,
            stiffness_magnitude: usize,
        }
        let [dexterity, stiffness_index, stiffness_magnitude] = self.undefined;
        let mut m = s.serialize_struct("GlobalIndices", if self.wfw.is_some() { 10 } else { 8 })?;
        m.serialize_field("gdi", &self.gdi)?;
        m.serialize_field("gsi", &self.gsi)?;
        m.serialize_field("gsm", &self.gsm)?;
        m.serialize_field("wcw", &self.wcw)?;
        m.serialize_field("averaged_over", &self.averaged_over)?;
        m.serialize_field("averaged_poses", &self.averaged_poses())?;
        m.serialize_field("wrench_closure_poses", &self.wrench_closure_poses)?;
        let undefined = Undefined {
            dexterity,
            stiffness_index,
            stiffness_magnitude,
        };
        m.serialize_field("undefined", &undefined)?;
        if let Some(wfw) = self.wfw {
            m.serialize_field("wfw", &wfw)?;
            m.serialize_field("capacity", &self.capacity)?;
        }
        m.end()
    }
}

/// The four maps, row-major with x fastest, y from y_min. NaN marks an undefined value in the
/// f32 maps; use [`Maps::get`] for an `Option`.
///
/// The one shape of the maps: the grid's kernels write them through [`Maps::rows_mut`], a
/// band of rows is a `Maps` of [`Grid::rows`], and the command line writes them by their
/// `Serialize` (each map by its field name, `null` where undefined, the force maps only when
/// the design has forces; the grid is not written).
#[derive(Debug, Clone, PartialEq)]
pub struct Maps {
    /// The grid the maps were taken on.
    pub grid: Grid,
    /// 1/kappa(J).
    pub dexterity: Vec<f32>,
    /// 1/kappa(K).
    pub stiffness_index: Vec<f32>,
    /// M, N/m.
    pub stiffness_magnitude: Vec<f32>,
    /// 1 where wrench closure.
    pub wrench_closure: Vec<u8>,
    /// 1 where wrench-feasible; empty without forces.
    pub wrench_feasible: Vec<u8>,
    /// Capacity margin, N; NaN where undefined; empty without forces.
    pub capacity_margin: Vec<f32>,
}

/// One of the four maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapKind {
    /// 1/kappa(J)
    Dexterity,
    /// 1/kappa(K)
    StiffnessIndex,
    /// M
    StiffnessMagnitude,
    /// WCW
    WrenchClosure,
}

impl MapKind {
    /// All four, in the order of the paper's figures.
    pub const ALL: [MapKind; 4] = [
        MapKind::Dexterity,
        MapKind::StiffnessIndex,
        MapKind::StiffnessMagnitude,
        MapKind::WrenchClosure,
    ];

    /// The name used in files, links, the command line and the page (`dexterity`, ...).
    pub fn name(self) -> &'static str {
        match self {
            MapKind::Dexterity => "dexterity",
            MapKind::StiffnessIndex => "stiffness_index",
            MapKind::StiffnessMagnitude => "stiffness_magnitude",
            MapKind::WrenchClosure => "wrench_closure",
        }
    }

    /// The map's title in figures, in the paper's symbols (the page, which shows M normalised,
    /// adds "/ max M").
    pub fn title(self) -> &'static str {
        match self {
            MapKind::Dexterity => "Dexterity 1/κ(J)",
            MapKind::StiffnessIndex => "Stiffness index 1/κ(K)",
            MapKind::StiffnessMagnitude => "Stiffness magnitude M",
            MapKind::WrenchClosure => "Wrench-closure workspace",
        }
    }
}

impl std::fmt::Display for MapKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for MapKind {
    type Err = crate::error::Error;

    /// One of the names of [`MapKind::name`].
    fn from_str(s: &str) -> crate::error::Result<MapKind> {
        MapKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                crate::error::Error::Usage(format!(
                    "unknown map '{s}': use dexterity, stiffness_index, stiffness_magnitude \
                     or wrench_closure"
                ))
            })
    }
}

impl Maps {
    /// The maps of `grid` with nothing evaluated yet (undefined, no wrench closure), with the
    /// force maps when `forces` (else they are empty).
    pub fn empty(grid: Grid, forces: bool) -> Maps {
        let n = grid.poses();
        let nf = if forces { n } else { 0 };
        Maps {
            grid,
            dexterity: vec![f32::NAN; n],
            stiffness_index: vec![f32::NAN; n],
            stiffness_magnitude: vec![f32::NAN; n],
            wrench_closure: vec![0; n],
            wrench_feasible: vec![0; nf],
            capacity_margin: vec![f32::NAN; nf],
        }
    }

    /// The maps of rows `rows` of `robot`'s `grid` (a band, on [`Grid::rows`]), empty.
    pub fn band(robot: &Robot, grid: &Grid, rows: Range<usize>) -> Maps {
        Maps::empty(grid.rows(rows), robot.forces().is_some())
    }

    /// Whether the maps have the force maps (the design has a `forces` section).
    pub fn has_forces(&self) -> bool {
        !self.wrench_feasible.is_empty()
    }

    /// All the maps' cells, as the grid's kernels write them ([`evaluate_rows`]).
    pub fn rows_mut(&mut self) -> MapRows<'_> {
        MapRows {
            dexterity: &mut self.dexterity,
            stiffness_index: &mut self.stiffness_index,
            stiffness_magnitude: &mut self.stiffness_magnitude,
            wrench_closure: &mut self.wrench_closure,
            forces: forces::rows(&mut self.wrench_feasible, &mut self.capacity_margin),
        }
    }

    /// Value of a map at cell index `p`; `None` where undefined.
    pub fn get(&self, kind: MapKind, p: usize) -> Option<f64> {
        let v = match kind {
            MapKind::Dexterity => self.dexterity[p],
            MapKind::StiffnessIndex => self.stiffness_index[p],
            MapKind::StiffnessMagnitude => self.stiffness_magnitude[p],
            MapKind::WrenchClosure => return Some(self.wrench_closure[p] as f64),
        };
        (!v.is_nan()).then_some(v as f64)
    }

    /// Largest defined value of a map (0 if none).
    pub fn max(&self, kind: MapKind) -> f64 {
        // over the map's own slice (not `get` per cell): a comparison skips NaN
        let top = |m: &[f32]| f64::from(m.iter().fold(0.0f32, |a, &v| if v > a { v } else { a }));
        match kind {
            MapKind::Dexterity => top(&self.dexterity),
            MapKind::StiffnessIndex => top(&self.stiffness_index),
            MapKind::StiffnessMagnitude => top(&self.stiffness_magnitude),
            MapKind::WrenchClosure => {
                f64::from(self.wrench_closure.iter().copied().max().unwrap_or(0))
            }
        }
    }
}

impl Serialize for Maps {
    /// `{dexterity, stiffness_index, stiffness_magnitude, wrench_closure}` and, with forces,
    /// `wrench_feasible` and `capacity_margin`: row-major, x fastest, `null` where undefined;
    /// the f32 values as f32 (about 7 significant digits).
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        /// An f32 map with `null` for NaN.
        struct Nullable<'a>(&'a [f32]);
        impl Serialize for Nullable<'_> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_seq(self.0.iter().map(|&v| (!v.is_nan()).then_some(v)))
            }
        }
        let forces = self.has_forces();
        let mut m = s.serialize_struct("Maps", if forces { 6 } else { 4 })?;
        m.serialize_field("dexterity", &Nullable(&self.dexterity))?;
        m.serialize_field("stiffness_index", &Nullable(&self.stiffness_index))?;
        m.serialize_field("stiffness_magnitude", &Nullable(&self.stiffness_magnitude))?;
        m.serialize_field("wrench_closure", &self.wrench_closure)?;
        if forces {
            m.serialize_field("wrench_feasible", &self.wrench_feasible)?;
            m.serialize_field("capacity_margin", &Nullable(&self.capacity_margin))?;
        }
        m.end()
    }
}

/// Mutable views of the rows a band writes: [`Maps::rows_mut`].
pub struct MapRows<'a> {
    /// dexterity rows
    pub dexterity: &'a mut [f32],
    /// stiffness index rows
    pub stiffness_index: &'a mut [f32],
    /// stiffness magnitude rows
    pub stiffness_magnitude: &'a mut [f32],
    /// wrench closure rows
    pub wrench_closure: &'a mut [u8],
    /// the force maps' rows, when the design has forces
    pub forces: Option<ForceRows<'a>>,
}

#[cfg(test)]
fn f(v: Option<f64>) -> f32 {
    v.map_or(f32::NAN, |v| v as f32)
}

/// Evaluates rows `rows` of the grid, writing into `out` (indexed from the band's first row)
/// when given, and returns the band's sums: each row's, merged in row order ([`merged`]), so
/// they are the same bits however the rows are split into bands (the page's workers). No
/// allocation per pose.
///
/// Both platforms go through the lane-parallel row kernel (`Robot::point_chunk`,
/// `Robot::rigid_chunk`: the same arithmetic as the per-pose path, so the same bits), in the
/// widest build this machine runs.
pub fn evaluate_rows(
    robot: &Robot,
    grid: &Grid,
    rows: Range<usize>,
    out: Option<MapRows<'_>>,
) -> Accumulator {
    merged(&row_sums(robot, grid, rows, out))
}

/// As [`evaluate_rows`], returning the sums of each row, in order.
pub fn row_sums(
    robot: &Robot,
    grid: &Grid,
    rows: Range<usize>,
    out: Option<MapRows<'_>>,
) -> Vec<Accumulator> {
    evaluate_rows_lanes(robot, grid, rows, out)
}

/// Rows' sums merged in order, from zero: the sums of those rows by [`evaluate_rows`].
pub fn merged(rows: &[Accumulator]) -> Accumulator {
    let mut acc = Accumulator::default();
    for r in rows {
        acc.merge(r);
    }
    acc
}

/// The per-pose path, for any platform ([`Robot::indices_with`]): the reference the lane
/// kernels are tested against.
#[cfg(test)]
pub(crate) fn evaluate_rows_general(
    robot: &Robot,
    grid: &Grid,
    rows: Range<usize>,
    mut out: Option<MapRows<'_>>,
) -> Accumulator {
    let mut acc = Accumulator::default();
    let mut s = crate::robot::Scratch::new();
    let (cos, sin) = (grid.phi.cos(), grid.phi.sin());
    let xs: Vec<f64> = (0..grid.nx).map(|i| grid.x_at(i)).collect();
    let mut forces = ForcePoses::new(robot, grid);
    for (band_row, r) in rows.enumerate() {
        let y = grid.y_at(r);
        for (i, &x) in xs.iter().enumerate() {
            let li = robot.indices_with(x, y, cos, sin, &mut s);
            if let Some(fp) = forces.as_mut() {
                let o = out.as_mut().and_then(|o| o.forces.as_mut());
                fp.pose(robot, x, y, cos, sin, o, band_row * grid.nx + i);
            }
            acc.grid.add(&li);
            if li.wrench_closure {
                acc.wcw.add(&li);
            }
            if let Some(o) = out.as_mut() {
                let p = band_row * grid.nx + i;
                o.dexterity[p] = f(li.dexterity);
                o.stiffness_index[p] = f(li.stiffness_index);
                o.stiffness_magnitude[p] = f(li.stiffness_magnitude);
                o.wrench_closure[p] = li.wrench_closure as u8;
            }
        }
    }
    acc.forces = forces.map_or_else(ForceSums::default, |fp| fp.sums);
    acc
}

/// The lane kernel in the widest build this machine runs ([`Kernel::best`]).
fn evaluate_rows_lanes(
    robot: &Robot,
    grid: &Grid,
    rows: Range<usize>,
    out: Option<MapRows<'_>>,
) -> Vec<Accumulator> {
    evaluate_rows_by(Kernel::best(), robot, grid, rows, out)
}

/// The lane kernel of the robot's platform in build `kernel`: each row's sums, in order.
fn evaluate_rows_by(
    kernel: Kernel,
    robot: &Robot,
    grid: &Grid,
    rows: Range<usize>,
    out: Option<MapRows<'_>>,
) -> Vec<Accumulator> {
    match robot.design().platform {
        Platform::Point => kernel.run(
            #[inline(always)]
            || evaluate_rows_impl(&PointRows(robot), grid, rows, out),
        ),
        Platform::Rigid => {
            let rigid = RigidRows {
                robot,
                cos: grid.phi.cos(),
                sin: grid.phi.sin(),
            };
            kernel.run(
                #[inline(always)]
                || evaluate_rows_impl(&rigid, grid, rows, out),
            )
        }
    }
}

/// A lane kernel over the rows of the grid: per-row terms, then chunks of
/// [`LANES`] poses along x.
trait RowLanes {
    /// Per-band scratch space.
    type Scratch: LaneColumns;
    fn scratch(&self) -> Box<Self::Scratch>;
    /// The robot (for the force maps).
    fn robot(&self) -> &Robot;
    /// Prepares row ordinate `y`.
    fn row(&self, y: f64, s: &mut Self::Scratch);
    /// The indices at the poses (xs, y) of the row prepared last.
    fn chunk(&self, xs: Real, s: &mut Self::Scratch) -> Indices<Real>;
}

/// The point-platform kernel ([`Robot::point_chunk`]).
struct PointRows<'a>(&'a Robot);

impl RowLanes for PointRows<'_> {
    type Scratch = PointLanes;
    fn scratch(&self) -> Box<PointLanes> {
        PointLanes::new()
    }
    fn robot(&self) -> &Robot {
        self.0
    }
    #[inline(always)]
    fn row(&self, y: f64, s: &mut PointLanes) {
        self.0.point_row(y, s);
    }
    #[inline(always)]
    fn chunk(&self, xs: Real, s: &mut PointLanes) -> Indices<Real> {
        self.0.point_chunk(xs, s)
    }
}

/// The rigid-platform kernel ([`Robot::rigid_chunk`]) at the grid's phi.
struct RigidRows<'a> {
    robot: &'a Robot,
    cos: f64,
    sin: f64,
}

impl RowLanes for RigidRows<'_> {
    type Scratch = RigidLanes;
    fn scratch(&self) -> Box<RigidLanes> {
        RigidLanes::new()
    }
    fn robot(&self) -> &Robot {
        self.robot
    }
    #[inline(always)]
    fn row(&self, y: f64, s: &mut RigidLanes) {
        self.robot.rigid_row(y, self.cos, self.sin, s);
    }
    #[inline(always)]
    fn chunk(&self, xs: Real, s: &mut RigidLanes) -> Indices<Real> {
        self.robot.rigid_chunk(xs, s)
    }
}

/// The build of the lane kernel this machine runs: [`Kernel::best`] (for benchmarks'
/// reports).
pub fn point_kernel() -> Kernel {
    Kernel::best()
}

/// Per-lane sums of one set of poses, reduced into [`Sums`] at the end of a row.
struct LaneSums {
    poses: Real,
    sum: [Real; 3],
    defined: [Real; 3],
}

impl LaneSums {
    fn new() -> LaneSums {
        LaneSums {
            poses: Real::ZERO,
            sum: [Real::ZERO; 3],
            defined: [Real::ZERO; 3],
        }
    }

    /// Adds the lanes `take` of the three indices `v` (NaN: undefined, not summed).
    #[inline(always)]
    fn add(&mut self, v: &[Real; 3], take: Mask) {
        let (one, zero) = (Real::splat(1.0), Real::ZERO);
        self.poses += take.select(one, zero);
        for ((v, sum), defined) in v.iter().zip(&mut self.sum).zip(&mut self.defined) {
            let ok = take & !v.is_nan();
            *sum += ok.select(*v, zero);
            *defined += ok.select(one, zero);
        }
    }

    fn reduce(&self, into: &mut Sums) {
        // counts below 2^53 are exact in f64
        let count = |r: Real| r.to_array().iter().map(|&c| c as usize).sum::<usize>();
        into.poses += count(self.poses);
        for q in 0..3 {
            self.sum[q].add_lanes_to(&mut into.sum[q]);
            into.defined[q] += count(self.defined[q]);
        }
    }
}

/// Writes the `valid` first lanes of `src` into `dst` as f32.
#[inline(always)]
fn store(dst: &mut [f32], src: Real, valid: usize) {
    for (d, s) in dst[..valid].iter_mut().zip(src.to_f32()) {
        *d = s;
    }
}

/// The row kernel: chunks of [`LANES`] poses along x, through `kernel` (the same arithmetic
/// as the per-pose path, so the same bits); each row's sums, in order.
#[inline(always)]
fn evaluate_rows_impl<K: RowLanes>(
    kernel: &K,
    grid: &Grid,
    rows: Range<usize>,
    mut out: Option<MapRows<'_>>,
) -> Vec<Accumulator> {
    let mut lanes = kernel.scratch();
    let mut forces = ForceBand::new(kernel.robot(), grid);
    let mut sums = Vec::with_capacity(rows.len());
    let nx = grid.nx;
    // x of every cell, padded to whole chunks with the last x (padding lanes are discarded)
    let chunks = nx.div_ceil(LANES);
    let xs: Vec<Real> = (0..chunks)
        .map(|c| Real::from_fn(|p| grid.x_at((c * LANES + p).min(nx - 1))))
        .collect();
    for (band_row, r) in rows.enumerate() {
        // each row summed from zero alone: the same bits however rows are split into bands
        let (mut all, mut wcw) = (LaneSums::new(), LaneSums::new());
        kernel.row(grid.y_at(r), &mut lanes);
        for (c, &x) in xs.iter().enumerate() {
            let res = kernel.chunk(x, &mut lanes);
            let valid = LANES.min(nx - c * LANES);
            let take = Mask::first(valid);
            let v = [res.dexterity, res.stiffness_index, res.stiffness_magnitude];
            all.add(&v, take);
            wcw.add(&v, take & res.wrench_closure);
            if let Some(fb) = forces.as_mut() {
                let o = out.as_mut().and_then(|o| o.forces.as_mut());
                let q = band_row * nx + c * LANES;
                fb.chunk(&*lanes, x, grid.y_at(r), take, o, q, valid);
            }
            if let Some(o) = out.as_mut() {
                let q = band_row * nx + c * LANES;
                store(&mut o.dexterity[q..], v[0], valid);
                store(&mut o.stiffness_index[q..], v[1], valid);
                store(&mut o.stiffness_magnitude[q..], v[2], valid);
                let closed = res.wrench_closure.to_array();
                for (d, s) in o.wrench_closure[q..q + valid].iter_mut().zip(closed) {
                    *d = s as u8;
                }
            }
        }
        let mut acc = Accumulator::default();
        all.reduce(&mut acc.grid);
        wcw.reduce(&mut acc.wcw);
        if let Some(fb) = forces.as_mut() {
            fb.take_sums(&mut acc.forces);
        }
        sums.push(acc);
    }
    sums
}

/// Maps and sums of the whole grid by one row-band kernel.
fn evaluate_by(
    robot: &Robot,
    grid: &Grid,
    kernel: impl FnOnce(&Robot, &Grid, Range<usize>, Option<MapRows<'_>>) -> Accumulator,
) -> (Maps, Accumulator) {
    let mut maps = Maps::empty(*grid, robot.forces().is_some());
    let acc = kernel(robot, grid, 0..grid.ny, Some(maps.rows_mut()));
    (maps, acc)
}

/// Maps and sums over the whole grid, single-threaded.
pub fn evaluate(robot: &Robot, grid: &Grid) -> (Maps, Accumulator) {
    evaluate_by(robot, grid, evaluate_rows)
}

/// Whether this machine runs build `kernel` of the lane kernel.
pub fn kernel_available(kernel: Kernel) -> bool {
    kernel.available()
}

/// As [`evaluate`] with a chosen build of the lane kernel, for benchmarks and tests; `None` if
/// this machine lacks it.
pub fn evaluate_with_kernel(
    robot: &Robot,
    grid: &Grid,
    kernel: Kernel,
) -> Option<(Maps, Accumulator)> {
    kernel.available().then(|| {
        evaluate_by(robot, grid, |r, g, rows, out| {
            merged(&evaluate_rows_by(kernel, r, g, rows, out))
        })
    })
}

/// The global indices alone (no maps kept), single-threaded.
pub fn global_indices(robot: &Robot, grid: &Grid, over: AverageOver) -> GlobalIndices {
    evaluate_rows(robot, grid, 0..grid.ny, None).global(over)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    type RowKernel = fn(&Robot, &Grid, Range<usize>, Option<MapRows<'_>>) -> Accumulator;

    fn run(robot: &Robot, grid: &Grid, f: RowKernel) -> (Maps, Accumulator) {
        evaluate_by(robot, grid, f)
    }

    /// Every build of the lane kernel this CPU can run (the portable one is what wasm32 and
    /// CPUs without AVX2 run) and the dispatched one give the maps of the per-pose path to
    /// the bit, on three grids per preset (point and rigid): its own square (rows longer than a chunk,
    /// the last chunk partial), a larger square reaching outside the frame (poses that are
    /// not wrench-closure, anchors near cell centres), and the single row y = d, where cables
    /// pull in opposite directions: Fig. 3b's actuator 1 (cables 2 and 3) has a zero column,
    /// the case the m = 4 shortcut leaves to the general test.
    #[test]
    fn portable_and_dispatched_lane_kernels_equal_the_per_pose_path() {
        let mut seen_not_wc = 0;
        for p in presets::all() {
            let r = Robot::new(&p.design).unwrap();
            let grids = [
                Grid {
                    nx: LANES * 3 + 5,
                    ny: 23,
                    ..Grid::of(&r)
                },
                Grid {
                    x: [-0.5, 1.5],
                    y: [-0.5, 1.5],
                    nx: 45,
                    ny: 41,
                    phi: 0.0,
                    sample_of: None,
                },
                Grid {
                    x: [0.0, 1.0],
                    y: [0.5, 1.5],
                    nx: 37,
                    ny: 1,
                    phi: 0.0,
                    sample_of: None,
                },
            ];
            for g in grids {
                let (want, wacc) = run(&r, &g, evaluate_rows_general);
                seen_not_wc += want.wrench_closure.iter().filter(|&&w| w == 0).count();
                let builds = Kernel::ALL
                    .iter()
                    .filter_map(|&k| evaluate_with_kernel(&r, &g, k));
                for (got, acc) in builds.chain([run(&r, &g, evaluate_rows)]) {
                    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    let id = p.id;
                    assert_eq!(bits(&got.dexterity), bits(&want.dexterity), "{id}");
                    assert_eq!(
                        bits(&got.stiffness_index),
                        bits(&want.stiffness_index),
                        "{id}"
                    );
                    assert_eq!(
                        bits(&got.stiffness_magnitude),
                        bits(&want.stiffness_magnitude),
                        "{id}"
                    );
                    assert_eq!(got.wrench_closure, want.wrench_closure, "{id} {g:?}");
                    assert_eq!(acc.grid.defined, wacc.grid.defined);
                    assert_eq!(acc.wcw.poses, wacc.wcw.poses);
                    for q in 0..3 {
                        let (a, b) = (acc.wcw.sum[q], wacc.wcw.sum[q]);
                        assert!((a - b).abs() <= 1e-12 * b.abs(), "{id} {a} {b}");
                    }
                }
            }
        }
        assert!(seen_not_wc > 1000, "{seen_not_wc}");
        // the row y = 1 of Fig. 3b: actuator 1's column is exactly zero there
        let r = Robot::new(&presets::fig3b()).unwrap();
        let a = r.analyse(0.3, 1.0, 0.0).unwrap();
        assert_eq!(
            (a.wrench_matrix[(0, 0)], a.wrench_matrix[(1, 0)]),
            (0.0, 0.0)
        );
    }
}
