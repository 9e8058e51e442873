//! Force analysis (issue 9): the available wrench set W = {A tau : tau_min <= tau <= tau_max},
//! the capacity margin of a required wrench box, wrench feasibility, and the tension
//! distribution of minimum 2-norm.
//!
//! Everything here works on the columns a_i of A (one per actuator, A = U C^T). For a rigid
//! platform the third entry of each column is the moment row divided by the characteristic
//! length L, as the indices use, and so are the load's moment and the moment tolerance: every
//! margin is then in newtons. [`ForceSpec`] compiles a design's `forces` section into the
//! bounds and, at an orientation phi, the [`Required`] box.
//!
//! - [`capacity_margin_2d`], [`capacity_margin_3d`]: hyperplane shifting, O(m^2) / O(m^3),
//!   no allocation; [`wrench_feasible`].
//! - [`tensions`], [`tension_margin`]: an exact active-set QP.
//! - [`ForceSums`]: the sums over a set of poses (WFW ratio, mean capacity margin). The force
//!   maps of a grid, which run this module's maths over poses, are the grid's
//!   ([`crate::grid::forces`]: [`crate::grid::Maps::wrench_feasible`],
//!   [`crate::grid::Maps::capacity_margin`], [`crate::grid::pose_margin`]): this module knows
//!   nothing of grids.
//! - [`wrench_polygon_2d`], [`wrench_slice_3d`], [`tension_polygon`]: the pictures of the page.
//!
//! # Tolerances
//!
//! All of them are relative, so that the results do not depend on units:
//!
//! - a column shorter than [`ZERO_COLUMN`] (1e-12) times the longest counts as zero (an actuator
//!   whose cables pull in balance): it spans no facet;
//! - two columns whose angle has a sine below [`ANGLE_TOL`] (1e-9) are parallel: their pair
//!   spans no facet (n = 3) and their generators are merged in [`wrench_polygon_2d`];
//! - rank A < n ("W is flat") when every non-zero column lies within ANGLE_TOL of the line of
//!   the longest column (n = 2), or of the plane of the best-conditioned pair (n = 3): the margin
//!   is then undefined (`None`), never feasible;
//! - the QP holds the load when its phase 1 leaves a residual below [`FEASIBILITY_TOL`] (1e-10)
//!   of the problem's scale (sum of |a_i| max(|tau_min_i|, |tau_max_i|) plus |load|).
//!
//! The same ANGLE_TOL and ZERO_COLUMN as the wrench-closure tests of [`crate::closure`].

mod lanes;
mod margin;
mod qp;
mod sets;
mod sums;

pub(crate) use lanes::{Bounds2, Scratch2, feasible, margin_2d};
pub use margin::{capacity_margin_2d, capacity_margin_3d, wrench_feasible};
pub use qp::{FEASIBILITY_TOL, tension_margin, tensions};
pub use sets::{TensionPolygon, tension_polygon, wrench_polygon_2d, wrench_slice_3d};
pub use sums::ForceSums;

pub use crate::closure::{ANGLE_TOL, ZERO_COLUMN};

use crate::design::{Design, Platform};
use crate::error::Result;

pub(crate) const TOL2: f64 = ANGLE_TOL * ANGLE_TOL;

/// The wrench box the cables must supply at one pose: centre w = -load and half-widths d, in
/// the units of the columns (for a rigid platform the third entries are moments over L).
/// For a point platform the third entries are zero and unused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Required {
    /// w = -load: [fx, fy, moment / L] with the signs reversed.
    pub centre: [f64; 3],
    /// Half-widths of the tolerance box: [dx, dy, d_moment / L], all >= 0.
    pub half: [f64; 3],
}

impl Required {
    /// The force part of the centre (n = 2).
    pub fn centre2(&self) -> [f64; 2] {
        [self.centre[0], self.centre[1]]
    }

    /// The force part of the half-widths (n = 2).
    pub fn half2(&self) -> [f64; 2] {
        [self.half[0], self.half[1]]
    }
}

/// The platform's mass (issue 16), compiled from `forces.mass` and `forces.gravity`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// m, kg.
    pub mass: f64,
    /// I, kg m^2, about the centre of mass (0 for a point platform).
    pub inertia: f64,
    /// The centre of mass in the platform frame, m ([0, 0] for a point platform).
    pub com: [f64; 2],
    /// g, m/s^2, fixed frame.
    pub gravity: [f64; 2],
}

/// A design's `forces` section, compiled: per-actuator bounds and the load in the units of the
/// columns of A.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceSpec {
    /// n: 2 for a point platform, 3 for a rigid one.
    pub dof: usize,
    /// tau_min_i, N, one per actuator.
    pub tmin: Vec<f64>,
    /// tau_max_i, N, one per actuator.
    pub tmax: Vec<f64>,
    force: [f64; 2],
    at: [f64; 2],
    moment: f64,
    tolerance: [f64; 3],
    inv_l: f64,
    body: Option<Body>,
}

impl ForceSpec {
    /// The compiled `forces` section of a design; `None` when it has none. An error when the
    /// design does not validate.
    pub fn new(design: &Design) -> Result<Option<ForceSpec>> {
        design.validate()?;
        Ok(ForceSpec::compile(design))
    }

    /// As [`ForceSpec::new`] for a design already validated ([`crate::Robot::new`]).
    pub(crate) fn compile(design: &Design) -> Option<ForceSpec> {
        let f = design.forces.as_ref()?;
        let m = design.actuator_count();
        let inv_l = match design.platform {
            Platform::Point => 0.0,
            Platform::Rigid => 1.0 / design.characteristic_length(),
        };
        let dm = f.tolerance.moment.unwrap_or(0.0);
        Some(ForceSpec {
            dof: design.platform.dof(),
            tmin: f.tension.min.values(m),
            tmax: f.tension.max.values(m),
            force: f.load.force,
            at: f.load.at.unwrap_or([0.0, 0.0]),
            moment: f.load.moment.unwrap_or(0.0),
            tolerance: [f.tolerance.force[0], f.tolerance.force[1], dm * inv_l],
            inv_l,
            body: f.mass.as_ref().map(|b| Body {
                mass: b.mass,
                inertia: b.inertia.unwrap_or(0.0),
                com: b.com.unwrap_or([0.0, 0.0]),
                gravity: f.gravity.unwrap_or([0.0, 0.0]),
            }),
        })
    }

    /// The required box at orientation `phi` (ignored for a point platform): the load's moment
    /// about the reference point is (R(phi) at) x force + moment, divided by L. With a mass,
    /// the platform at rest: [`ForceSpec::required_moving`] with no velocity or acceleration,
    /// -(load + m g) and the weight's moment (R com) x m g.
    pub fn required(&self, phi: f64) -> Required {
        if self.body.is_some() {
            return self.required_moving(phi, 0.0, [0.0, 0.0], 0.0);
        }
        let [fx, fy] = self.force;
        if self.dof == 2 {
            return Required {
                centre: [-fx, -fy, 0.0],
                half: [self.tolerance[0], self.tolerance[1], 0.0],
            };
        }
        let (s, c) = phi.sin_cos();
        let rx = c * self.at[0] - s * self.at[1];
        let ry = s * self.at[0] + c * self.at[1];
        let moment = rx * fy - ry * fx + self.moment;
        Required {
            centre: [-fx, -fy, -moment * self.inv_l],
            half: self.tolerance,
        }
    }

    /// The platform's mass, `None` without `forces.mass`.
    pub fn body(&self) -> Option<&Body> {
        self.body.as_ref()
    }

    /// The required box of a platform moving through orientation `phi` with angular velocity
    /// `omega` (rad/s), acceleration `acc` of its reference point (m/s^2, fixed frame) and
    /// angular acceleration `alpha` (rad/s^2): with r = R(phi) com and
    /// a_com = acc + alpha z x r - omega^2 r, the cables must supply
    /// f = m (a_com - g) - load.force and, for a rigid platform, the moment about the reference
    /// point I alpha + r x m (a_com - g) - ((R at) x load.force + load.moment), over L. Without
    /// a mass the path is quasi-static: [`ForceSpec::required`]. Point platforms ignore `phi`,
    /// `omega` and `alpha`.
    pub fn required_moving(&self, phi: f64, omega: f64, acc: [f64; 2], alpha: f64) -> Required {
        let Some(b) = self.body else {
            return self.required(phi);
        };
        let [fx, fy] = self.force;
        let [gx, gy] = b.gravity;
        if self.dof == 2 {
            return Required {
                centre: [
                    b.mass * (acc[0] - gx) - fx,
                    b.mass * (acc[1] - gy) - fy,
                    0.0,
                ],
                half: [self.tolerance[0], self.tolerance[1], 0.0],
            };
        }
        let (s, c) = phi.sin_cos();
        let r = [c * b.com[0] - s * b.com[1], s * b.com[0] + c * b.com[1]];
        let w2 = omega * omega;
        let a_com = [
            acc[0] - alpha * r[1] - w2 * r[0],
            acc[1] + alpha * r[0] - w2 * r[1],
        ];
        // m (a_com - g): the force the platform's inertia and weight ask of everything else
        let mf = [b.mass * (a_com[0] - gx), b.mass * (a_com[1] - gy)];
        let rx = c * self.at[0] - s * self.at[1];
        let ry = s * self.at[0] + c * self.at[1];
        let load_moment = rx * fy - ry * fx + self.moment;
        let moment = b.inertia * alpha + (r[0] * mf[1] - r[1] * mf[0]) - load_moment;
        Required {
            centre: [mf[0] - fx, mf[1] - fy, moment * self.inv_l],
            half: self.tolerance,
        }
    }

    /// The capacity margin (N) of a point platform's columns, `None` where undefined.
    pub fn margin_2d(&self, cols: &[[f64; 2]]) -> Option<f64> {
        let r = self.required(0.0);
        capacity_margin_2d(cols, &self.tmin, &self.tmax, r.centre2(), r.half2())
    }

    /// The capacity margin (N) of a rigid platform's columns at orientation `phi`.
    pub fn margin_3d(&self, cols: &[[f64; 3]], phi: f64) -> Option<f64> {
        let r = self.required(phi);
        capacity_margin_3d(cols, &self.tmin, &self.tmax, r.centre, r.half)
    }
}

#[inline]
pub(crate) fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for r in 0..N {
        s += a[r] * b[r];
    }
    s
}

#[inline]
pub(crate) fn cross3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Whether the columns span R^N (N = 2 or 3) by the rules of the module's tolerances.
pub(crate) fn full_rank<const N: usize>(cols: &[[f64; N]]) -> bool {
    let n2: Vec<f64> = cols.iter().map(|a| dot(a, a)).collect();
    let max2 = n2.iter().copied().fold(0.0, f64::max);
    if !(max2 > 0.0 && max2.is_finite()) || n2.iter().any(|v| !v.is_finite()) {
        return false;
    }
    let zero2 = ZERO_COLUMN * ZERO_COLUMN * max2;
    let live = |k: usize| n2[k] > zero2;
    if N == 2 {
        let l = n2.iter().position(|&v| v == max2).unwrap_or(0);
        let a = &cols[l];
        return (0..cols.len()).any(|k| {
            let s = a[0] * cols[k][1] - a[1] * cols[k][0];
            live(k) && s * s > TOL2 * max2 * n2[k]
        });
    }
    let Some(c) = best_pair_normal(cols, &n2, zero2) else {
        return false;
    };
    let nc = dot(&c, &c);
    (0..cols.len()).any(|k| {
        let s = dot(&c, &pad3(&cols[k]));
        live(k) && s * s > TOL2 * nc * n2[k]
    })
}

/// A column as three entries (zero-padded for N = 2).
#[inline]
pub(crate) fn pad3<const N: usize>(a: &[f64; N]) -> [f64; 3] {
    std::array::from_fn(|r| if r < N { a[r] } else { 0.0 })
}

/// The cross product of the best-conditioned pair of non-zero, non-parallel columns (largest
/// sine of their angle), `None` when there is no such pair. Only for N = 3.
pub(crate) fn best_pair_normal<const N: usize>(
    cols: &[[f64; N]],
    n2: &[f64],
    zero2: f64,
) -> Option<[f64; 3]> {
    let col3 = |k: usize| pad3(&cols[k]);
    let (mut best, mut num, mut den) = (None, 0.0, 1.0);
    for i in 0..cols.len() {
        if n2[i] <= zero2 {
            continue;
        }
        for j in i + 1..cols.len() {
            if n2[j] <= zero2 {
                continue;
            }
            let c = cross3(&col3(i), &col3(j));
            let s2 = dot(&c, &c);
            let d = n2[i] * n2[j];
            if s2 > TOL2 * d && s2 * den > num * d {
                (best, num, den) = (Some(c), s2, d);
            }
        }
    }
    best
}
