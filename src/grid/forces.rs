//! The force maps of a grid (wrench-feasible poses and the capacity margin) and their sums,
//! computed by the grid's kernels beside the paper's four maps when the design has forces. The
//! maths at one pose is [`crate::forces`]'s (which knows nothing of grids); this module runs it
//! over the poses of a band:
//!
//! - the point-platform lane kernel hands [`ForceLanes::chunk`] the columns of A it has just
//!   built (the forces' lane margin over [`Real`], the bits of
//!   [`crate::forces::capacity_margin_2d`]);
//! - the per-pose path (rigid platforms) calls [`ForcePoses::pose`], which builds the columns
//!   again and calls [`crate::forces::capacity_margin_3d`] (or the 2-D margin).
//!
//! Either way a map cell holds, as f32, the bits of [`pose_margin`] at that pose.

use super::Grid;
use crate::forces::{
    Bounds2, ForceSpec, ForceSums, Required, Scratch2, capacity_margin_3d, feasible, margin_2d,
    wrench_feasible,
};
use crate::lanes::{LANES, Mask, Real};
use crate::robot::{Robot, Scratch};

/// Mutable views of the rows of the force maps a band writes.
pub struct ForceRows<'a> {
    /// 1 where wrench-feasible.
    pub wrench_feasible: &'a mut [u8],
    /// The capacity margin, N; NaN where undefined.
    pub capacity_margin: &'a mut [f32],
}

/// Empty maps for a design without forces, else a map of zeros and one of NaNs for `grid`.
pub(crate) fn new_maps(robot: &Robot, grid: &Grid) -> (Vec<u8>, Vec<f32>) {
    match robot.forces() {
        None => (Vec::new(), Vec::new()),
        Some(_) => (vec![0; grid.poses()], vec![f32::NAN; grid.poses()]),
    }
}

/// Rows of the force maps, `None` when they are empty (a design without forces).
pub(crate) fn rows<'a>(feasible: &'a mut [u8], margin: &'a mut [f32]) -> Option<ForceRows<'a>> {
    (!feasible.is_empty()).then_some(ForceRows {
        wrench_feasible: feasible,
        capacity_margin: margin,
    })
}

/// The capacity margin (N) at one pose through the columns the grid's kernels use (moment row
/// over L for a rigid platform): the value the force maps hold. `None` where undefined (a
/// cable of zero length, rank A < n) or when the design has no forces.
pub fn pose_margin(robot: &Robot, x: f64, y: f64, phi: f64) -> Option<f64> {
    let spec = robot.forces()?;
    let mut s = Scratch::new();
    margin_with(
        robot,
        spec,
        &spec.required(phi),
        x,
        y,
        phi.cos(),
        phi.sin(),
        &mut s,
    )
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn margin_with(
    robot: &Robot,
    spec: &ForceSpec,
    req: &Required,
    x: f64,
    y: f64,
    cos: f64,
    sin: f64,
    s: &mut Scratch,
) -> Option<f64> {
    let m = robot.actuators();
    if spec.dof == 2 {
        robot.columns2(x, y, s).then_some(())?;
        spec.margin_2d(&s.c2[..m])
    } else {
        robot.columns3(x, y, cos, sin, s).then_some(())?;
        capacity_margin_3d(&s.c3[..m], &spec.tmin, &spec.tmax, req.centre, req.half)
    }
}

/// The force maps of the per-pose path, for one band.
pub(crate) struct ForcePoses {
    spec: ForceSpec,
    req: Required,
    scratch: Box<Scratch>,
    pub sums: ForceSums,
}

impl ForcePoses {
    /// `None` for a design without forces.
    pub fn new(robot: &Robot, grid: &Grid) -> Option<ForcePoses> {
        let spec = robot.forces()?.clone();
        Some(ForcePoses {
            req: spec.required(grid.phi),
            spec,
            scratch: Box::new(Scratch::new()),
            sums: ForceSums::default(),
        })
    }

    /// Evaluates pose (x, y) at the grid's orientation (cos, sin), writing cell `p` of `out`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn pose(
        &mut self,
        robot: &Robot,
        x: f64,
        y: f64,
        cos: f64,
        sin: f64,
        out: Option<&mut ForceRows<'_>>,
        p: usize,
    ) {
        let margin = margin_with(
            robot,
            &self.spec,
            &self.req,
            x,
            y,
            cos,
            sin,
            &mut self.scratch,
        );
        self.sums.add(margin);
        if let Some(o) = out {
            o.wrench_feasible[p] = wrench_feasible(margin) as u8;
            o.capacity_margin[p] = margin.map_or(f32::NAN, |v| v as f32);
        }
    }
}

/// The force maps of the point-platform lane kernel, for one band.
pub(crate) struct ForceLanes {
    bounds: Bounds2,
    scratch: Scratch2<Real>,
    poses: Real,
    feasible: Real,
    sum: Real,
}

impl ForceLanes {
    /// `None` for a design without forces (or with a rigid platform).
    pub fn new(robot: &Robot) -> Option<Box<ForceLanes>> {
        let spec = robot.forces().filter(|s| s.dof == 2)?;
        let r = spec.required(0.0);
        Some(Box::new(ForceLanes {
            bounds: Bounds2::new(&spec.tmin, &spec.tmax, r.centre2(), r.half2())?,
            scratch: Scratch2::new(),
            poses: Real::ZERO,
            feasible: Real::ZERO,
            sum: Real::ZERO,
        }))
    }

    /// One chunk of poses from its columns (cx, cy) and `bad` (a cable of zero length);
    /// `take`: the lanes that are poses of the grid (the first `valid`), written from cell `q`.
    #[inline(always)]
    pub fn chunk(
        &mut self,
        (cx, cy, bad): (&[Real], &[Real], Mask),
        take: Mask,
        out: Option<&mut ForceRows<'_>>,
        q: usize,
        valid: usize,
    ) {
        let (one, zero) = (Real::splat(1.0), Real::ZERO);
        let margin = bad.select(
            Real::splat(f64::NAN),
            margin_2d(cx, cy, &self.bounds, &mut self.scratch),
        );
        let ok = take & feasible(margin);
        self.poses += take.select(one, zero);
        self.feasible += ok.select(one, zero);
        self.sum += ok.select(margin, zero);
        if let Some(o) = out {
            let ok = ok.to_array();
            let v = margin.to_f32();
            for p in 0..valid.min(LANES) {
                o.wrench_feasible[q + p] = ok[p] as u8;
                o.capacity_margin[q + p] = v[p];
            }
        }
    }

    /// Adds the band's lanes to `into`.
    pub fn reduce(&self, into: &mut ForceSums) {
        // counts below 2^53 are exact in f64
        let count = |r: Real| r.to_array().iter().map(|&c| c as usize).sum::<usize>();
        into.poses += count(self.poses);
        into.feasible += count(self.feasible);
        self.sum.add_lanes_to(&mut into.margin_sum);
    }
}

/// What the grid's lane kernels hand the force maps: a point platform's scratch gives the
/// columns of its last chunk; a rigid platform's none (its margin is taken per pose).
pub(crate) trait LaneColumns {
    /// (cx, cy, a cable of zero length) of the first `m` actuators, point platforms only.
    fn point_columns(&self, m: usize) -> Option<(&[Real], &[Real], Mask)>;
}

impl LaneColumns for crate::robot::PointLanes {
    #[inline(always)]
    fn point_columns(&self, m: usize) -> Option<(&[Real], &[Real], Mask)> {
        Some(self.columns(m))
    }
}

impl LaneColumns for crate::robot::RigidLanes {
    #[inline(always)]
    fn point_columns(&self, _: usize) -> Option<(&[Real], &[Real], Mask)> {
        None
    }
}

/// The force maps of one band of a lane kernel: in lanes from the kernel's columns (point
/// platform) or per pose (rigid platform, [`ForcePoses`]).
pub(crate) enum ForceBand<'a> {
    Lanes(&'a Robot, Box<ForceLanes>),
    Poses(&'a Robot, Box<ForcePoses>, [f64; 2]),
}

impl<'a> ForceBand<'a> {
    /// `None` for a design without forces.
    pub fn new(robot: &'a Robot, grid: &Grid) -> Option<ForceBand<'a>> {
        match robot.forces()?.dof {
            2 => Some(ForceBand::Lanes(robot, ForceLanes::new(robot)?)),
            _ => {
                let poses = Box::new(ForcePoses::new(robot, grid)?);
                Some(ForceBand::Poses(
                    robot,
                    poses,
                    [grid.phi.cos(), grid.phi.sin()],
                ))
            }
        }
    }

    /// The chunk of poses (xs, y) the kernel has just evaluated with scratch `s`: `take` its
    /// first `valid` lanes, written from cell `q` of `out`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn chunk<S: LaneColumns>(
        &mut self,
        s: &S,
        xs: Real,
        y: f64,
        take: Mask,
        mut out: Option<&mut ForceRows<'_>>,
        q: usize,
        valid: usize,
    ) {
        match self {
            ForceBand::Lanes(robot, f) => {
                if let Some(cols) = s.point_columns(robot.actuators()) {
                    f.chunk(cols, take, out, q, valid);
                }
            }
            ForceBand::Poses(robot, f, [cos, sin]) => {
                for p in 0..valid.min(LANES) {
                    let o = out.as_deref_mut();
                    f.pose(robot, xs.lane(p), y, *cos, *sin, o, q + p);
                }
            }
        }
    }

    /// Adds the band's sums to `into`.
    pub fn reduce(&self, into: &mut ForceSums) {
        match self {
            ForceBand::Lanes(_, f) => f.reduce(into),
            ForceBand::Poses(_, f, _) => into.merge(&f.sums),
        }
    }

    /// Adds the sums so far to `into` and starts them again from zero (a row's sums alone).
    pub fn take_sums(&mut self, into: &mut ForceSums) {
        self.reduce(into);
        match self {
            ForceBand::Lanes(_, f) => {
                (f.poses, f.feasible, f.sum) = (Real::ZERO, Real::ZERO, Real::ZERO)
            }
            ForceBand::Poses(_, f, _) => f.sums = ForceSums::default(),
        }
    }
}
