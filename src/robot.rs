//! A validated design compiled for evaluation: [`Robot::new`], then [`Robot::indices_at`] for
//! the four local indices at one pose (no allocation), or [`Robot::analyse`] for every matrix
//! at one pose.
//!
//! Cables that share a base anchor and a platform point have the same unit vector and length
//! (a parallelogram pair, eq. 19), so the kernel computes each distinct *leg* once and sums it
//! into the columns of A with its multiplicity in C.
//!
//! Two kernels: the per-pose path (`columns2`/`indices2`, `columns3`/`indices3`), used by
//! [`Robot::indices_at`] and [`Robot::analyse`] and by the grid for a rigid platform, and for
//! a point platform's grid a lane-parallel row kernel (`point_row`, `point_chunk`) that does
//! the same floating-point operations in the same order on 16 poses at once, without
//! branches, so that it gives the same bits. A rigid platform's eigenvalues come from the
//! closed form [`eig3`] (nalgebra's iterative solver where lambda_min is tiny).

use crate::closure;
use crate::design::{Design, Platform, limits};
use crate::error::{Error, Result};
use crate::lanes::{self, Float, Mask, Real};
use nalgebra::{DMatrix, Matrix3};

/// Relative (to the frame's size) cable length below which a cable counts as zero length.
pub const ZERO_LENGTH: f64 = 1.0e-9;
/// A Gram matrix with lambda_min / lambda_max below this counts as rank deficient
/// (sigma_min / sigma_max below 1e-12, the precision of f64 after squaring).
pub const RANK_TOL: f64 = 1.0e-24;

/// The local indices at one pose. `None` where undefined: a zero-length cable (the platform
/// point sits on its anchor, u_j of eq. 2 does not exist) or a rank-deficient J (kappa is
/// infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalIndices {
    /// 1 / kappa(J), 2-norm (eq. 11).
    pub dexterity: Option<f64>,
    /// lambda_min / lambda_max of K (eq. 15).
    pub stiffness_index: Option<f64>,
    /// M of eq. 17, N/m.
    pub stiffness_magnitude: Option<f64>,
    /// Full rank and a strictly positive tau with A tau = 0 (section 4.3).
    pub wrench_closure: bool,
}

impl LocalIndices {
    /// Indices at a pose where U is undefined.
    pub const UNDEFINED: LocalIndices = LocalIndices {
        dexterity: None,
        stiffness_index: None,
        stiffness_magnitude: None,
        wrench_closure: false,
    };
}

/// Every quantity at one pose, in physical units (N, N m, m).
#[derive(Debug, Clone, PartialEq)]
pub struct PoseAnalysis {
    /// l_j, cable lengths (eq. 1-2), m.
    pub lengths: Vec<f64>,
    /// u_j, unit cable vectors from platform to base (eq. 2).
    pub unit_vectors: Vec<[f64; 2]>,
    /// l_T = C l (eq. 10), m.
    pub total_lengths: Vec<f64>,
    /// A = U C^T (eq. 8), n x m; for a rigid platform the last row is in N m per N.
    pub wrench_matrix: DMatrix<f64>,
    /// J = -A^T (eq. 9), m x n.
    pub jacobian: DMatrix<f64>,
    /// K = J^T Omega J (eq. 13-14), n x n.
    pub stiffness_matrix: DMatrix<f64>,
    /// The four local indices (rigid: rotation scaled by L).
    pub indices: LocalIndices,
    /// L, m, for a rigid platform.
    pub characteristic_length: Option<f64>,
}

/// A validated design, compiled for fast evaluation.
#[derive(Debug, Clone)]
pub struct Robot {
    design: Design,
    n: usize,
    m: usize,
    /// Distinct legs: base anchor and platform point.
    leg_base: Vec<[f64; 2]>,
    leg_plat: Vec<[f64; 2]>,
    /// Cable j -> its leg.
    cable_leg: Vec<usize>,
    /// Actuator i drives legs `drive[start[i]..start[i+1]]` with multiplicities.
    drive_start: Vec<usize>,
    drive_leg: Vec<usize>,
    drive_count: Vec<f64>,
    stiffness: Vec<f64>,
    length_scale: f64,
    zero_length2: f64,
    forces: Option<crate::forces::ForceSpec>,
}

/// Scratch space for one pose; on the stack, sized by the design caps.
pub(crate) struct Scratch {
    pub ux: [f64; limits::MAX_CABLES],
    pub uy: [f64; limits::MAX_CABLES],
    pub um: [f64; limits::MAX_CABLES],
    pub len: [f64; limits::MAX_CABLES],
    pub c2: [[f64; 2]; limits::MAX_ACTUATORS],
    pub c3: [[f64; 3]; limits::MAX_ACTUATORS],
    pub lt: [f64; limits::MAX_ACTUATORS],
}

impl Scratch {
    pub fn new() -> Self {
        Scratch {
            ux: [0.0; limits::MAX_CABLES],
            uy: [0.0; limits::MAX_CABLES],
            um: [0.0; limits::MAX_CABLES],
            len: [0.0; limits::MAX_CABLES],
            c2: [[0.0; 2]; limits::MAX_ACTUATORS],
            c3: [[0.0; 3]; limits::MAX_ACTUATORS],
            lt: [0.0; limits::MAX_ACTUATORS],
        }
    }
}

/// The squared length below which a cable of `design` counts as zero: [`ZERO_LENGTH`] times
/// the largest coordinate of its anchors and workspace.
pub(crate) fn zero_length2(design: &Design) -> f64 {
    let extent = design
        .cables
        .iter()
        .flat_map(|c| c.base.into_iter().chain(c.platform_point()))
        .chain(design.workspace.x)
        .chain(design.workspace.y)
        .fold(0.0f64, |a, v| a.max(v.abs()))
        .max(1e-300);
    let zero = ZERO_LENGTH * extent;
    zero * zero
}

/// Eigenvalues (min, max) of the symmetric 2 x 2 matrix [[a, b], [b, c]], closed form.
/// lambda_min comes from det / lambda_max, which keeps its relative accuracy when small.
#[inline]
pub fn eig2(a: f64, b: f64, c: f64) -> (f64, f64) {
    let half = 0.5 * (a - c);
    let r = (half * half + b * b).sqrt();
    let max = 0.5 * (a + c) + r;
    if max <= 0.0 {
        return (0.0, max.max(0.0));
    }
    let min = ((a * c - b * b) / max).max(0.0);
    (min.min(max), max)
}

/// Eigenvalues (min, max) of the symmetric 3 x 3 matrix [[a, d, e], [d, b, f], [e, f, c]]
/// in closed form (the trigonometric solution of the characteristic cubic): with
/// q = tr/3, p = sqrt(|A - qI|_F^2 / 6) and r = det((A - qI)/p)/2, the eigenvalues of
/// (A - qI)/p are the roots of beta^3 - 3 beta = 2r, 2 cos(acos(r)/3 + 2 pi j/3), j = 0, 1, 2,
/// of which [`cubic_extreme_roots`] gives the largest and the smallest without trigonometric
/// functions. Their absolute error is a few ulps of the largest; `(q, q)` when all three are
/// equal, NaN for NaN input.
pub fn eig3(a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) -> (f64, f64) {
    eig3_of(a, b, c, d, e, f)
}

/// [`eig3`] for one pose or [`LANES`](crate::lanes::LANES), without branches (three divisions).
#[inline(always)]
fn eig3_of<T: Float>(a: T, b: T, c: T, d: T, e: T, f: T) -> (T, T) {
    let q = (a + b + c) / 3.0;
    let (aq, bq, cq) = (a - q, b - q, c - q);
    let p2 = aq * aq + bq * bq + cq * cq + (d * d + e * e + f * f) * 2.0;
    let p = (p2 * (1.0 / 6.0)).sqrt();
    let inv = T::splat(1.0) / p;
    let (ba, bb, bc, bd, be, bf) = (aq * inv, bq * inv, cq * inv, d * inv, e * inv, f * inv);
    let det = ba * (bb * bc - bf * bf) - bd * (bd * bc - bf * be) + be * (bd * bf - bb * be);
    let (top, bottom) = cubic_extreme_roots((det * 0.5).clamp(-1.0, 1.0));
    let (max, min) = (q + p * top, q + p * bottom);
    // all three equal (p2 = 0): q; NaN input: NaN
    let (nan, flat) = (p2.is_nan(), p2.le(T::splat(0.0)));
    let pick = |v: T| T::select(nan, T::splat(f64::NAN), T::select(flat, q, v));
    (pick(min.min(max)), pick(max))
}

/// Initial guess of [`cubic_extreme_roots`]: u / w as a polynomial in w - 1 on w in [0, 2]
/// (a degree-5 Chebyshev fit, relative error below 1.6e-6), constant term first.
const CUBIC_GUESS: [f64; 6] = [
    0.532089630440001,
    -0.03727147838295,
    0.006239184562471266,
    -0.0013139736762258353,
    0.00034554484576626576,
    -8.957391385905344e-05,
];

/// The largest and the smallest roots of beta^3 - 3 beta = 2r for r in [-1, 1] (NaN for
/// NaN): 2 cos(acos(r)/3) in [1, 2] and -2 cos(acos(-r)/3) in [-2, -1] (as
/// 2 cos((acos(r) + 2 pi)/3) = -2 cos((pi - acos(r))/3) and pi - acos(r) = acos(-r)),
/// without trigonometric functions or branches, for one value or
/// [`LANES`](crate::lanes::LANES), with one division.
///
/// The largest root of beta^3 - 3 beta = 2s is 1 + u, u in [0, 1] the root of
/// u^2 (3 + u) = t = 2 (1 + s): well conditioned in w = sqrt(t) (u sqrt(3 + u) = w has a
/// derivative of at least sqrt(3)), and t is exact for s <= -1/2, where the root's own
/// conditioning in s is poor. A polynomial in w gives u to 1.6e-6 relative, one Halley step
/// on u^3 + 3u^2 - t (cubic convergence) the rest; s = r and s = -r give the two roots.
/// Relative error at most 1.4e-16 against the exact roots for the rounded r (libm's
/// 2 cos(acos(r)/3): 3.3e-16); tests/core.rs compares with libm.
#[inline(always)]
pub fn cubic_extreme_roots<T: Float>(r: T) -> (T, T) {
    let (u1, num1, den1) = halley_parts(r);
    let (u2, num2, den2) = halley_parts(-r);
    // num1 / den1 and num2 / den2 with one division
    let inv = T::splat(1.0) / (den1 * den2);
    let top = u1 - num1 * den2 * inv + 1.0;
    let bottom = -(u2 - num2 * den1 * inv + 1.0);
    (top, bottom)
}

/// For [`cubic_extreme_roots`] at s: the guess u of the root of u^3 + 3u^2 = 2 (1 + s) and
/// Halley's step num / den from it (den = 1 and num = u = 0 at s = -1, the root).
#[inline(always)]
fn halley_parts<T: Float>(s: T) -> (T, T, T) {
    let t = (s + 1.0) * 2.0;
    let w = t.sqrt();
    let x = w - 1.0;
    let mut g = T::splat(CUBIC_GUESS[5]);
    for c in CUBIC_GUESS[..5].iter().rev() {
        g = g * x + *c;
    }
    let u = w * g;
    // Halley: u - 2 P P' / (2 P'^2 - P P''), P = u^3 + 3u^2 - t
    let p = u * u * (u + 3.0) - t;
    let d1 = u * (u * 3.0 + 6.0);
    let d2 = u * 6.0 + 6.0;
    let den = d1 * d1 * 2.0 - p * d2;
    (
        u,
        p * d1 * 2.0,
        T::select(t.le(T::splat(0.0)), T::splat(1.0), den),
    )
}

/// (lambda_min clamped at 0, lambda_max) of the symmetric 3 x 3 matrix with upper triangle
/// [xx, yy, zz, xy, xz, yz]: the closed form [`eig3`], or nalgebra's iterative solver when
/// lambda_min < 1e-8 lambda_max, where the closed form's absolute error (a few ulps of
/// lambda_max) would be a large part of lambda_min and the rank test needs its best value.
fn eig3_range(m: [f64; 6]) -> (f64, f64) {
    let [xx, yy, zz, xy, xz, yz] = m;
    let (lo, hi) = eig3(xx, yy, zz, xy, xz, yz);
    if lo >= 1e-8 * hi {
        return (lo, hi);
    }
    eig3_iterative(m)
}

/// The iterative branch of [`eig3_range`].
fn eig3_iterative([xx, yy, zz, xy, xz, yz]: [f64; 6]) -> (f64, f64) {
    let e = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz).symmetric_eigenvalues();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in e.iter() {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    (lo.max(0.0), hi)
}

/// [`eig3_range`] at [`LANES`](crate::lanes::LANES) poses: the closed form in lanes, then the
/// iterative solver lane by lane (scalar, as the per-pose path) where lambda_min < 1e-8
/// lambda_max, except in the lanes of `skip` (whose results are discarded).
#[inline(always)]
fn eig3_range_lanes(m: [Real; 6], skip: Mask) -> (Real, Real) {
    let [xx, yy, zz, xy, xz, yz] = m;
    let (mut lo, mut hi) = eig3_of(xx, yy, zz, xy, xz, yz);
    // !(lo >= 1e-8 hi), NaN included
    let iterate = !(hi * 1e-8).le(lo) & !skip;
    iterate.for_each_set(|p| {
        let (l, h) = eig3_iterative(m.map(|v| v.lane(p)));
        lo.set_lane(p, l);
        hi.set_lane(p, h);
    });
    (lo, hi)
}

/// Indices from the eigenvalues (min, max) of G = A A^T and of K, one pose or
/// [`LANES`](crate::lanes::LANES), without branches, NaN where undefined; `bad`: a cable has
/// zero length, `wc`: the wrench-closure test's answer.
#[inline(always)]
pub(crate) fn indices_from_eigen<T: Float>(
    (gmin, gmax): (T, T),
    (kmin, kmax): (T, T),
    bad: T::Mask,
    wc: T::Mask,
) -> Indices<T> {
    let (zero, nan) = (T::splat(0.0), T::splat(f64::NAN));
    let undefined = bad | gmax.is_nan() | gmax.le(zero) | !gmax.is_finite() | !kmax.is_finite();
    // eq. 17, written as b2 / (1 + b2/a2) so that it neither overflows nor underflows early
    let (a2, b2) = (kmax * kmax, kmin * kmin);
    let magnitude = T::select((a2 + b2).gt(zero), b2 / (b2 / a2 + 1.0), zero);
    let none = undefined | gmin.le(gmax * RANK_TOL);
    Indices {
        // eq. 11: singular values of J are the square roots of the eigenvalues of A A^T
        dexterity: T::select(none, nan, (gmin / gmax).sqrt()),
        // eq. 15
        stiffness_index: T::select(none, nan, kmin / kmax),
        stiffness_magnitude: T::select(undefined, nan, magnitude),
        wrench_closure: !none & wc,
    }
}

impl Robot {
    /// Validates and compiles a design.
    pub fn new(design: &Design) -> Result<Robot> {
        design.validate()?;
        let n = design.platform.dof();
        let m = design.actuator_count();
        let mut leg_base: Vec<[f64; 2]> = Vec::new();
        let mut leg_plat: Vec<[f64; 2]> = Vec::new();
        let mut cable_leg = Vec::new();
        for c in &design.cables {
            let (a, b) = (c.base, c.platform_point());
            let g = match (0..leg_base.len()).find(|&g| leg_base[g] == a && leg_plat[g] == b) {
                Some(g) => g,
                None => {
                    leg_base.push(a);
                    leg_plat.push(b);
                    leg_base.len() - 1
                }
            };
            cable_leg.push(g);
        }
        let mut drive_start = vec![0];
        let mut drive_leg = Vec::new();
        let mut drive_count = Vec::new();
        for row in &design.transmission {
            for g in 0..leg_base.len() {
                let count = row
                    .iter()
                    .zip(&cable_leg)
                    .filter(|&(&c, &l)| c == 1 && l == g)
                    .count();
                if count > 0 {
                    drive_leg.push(g);
                    drive_count.push(count as f64);
                }
            }
            drive_start.push(drive_leg.len());
        }
        Ok(Robot {
            design: design.clone(),
            n,
            m,
            leg_base,
            leg_plat,
            cable_leg,
            drive_start,
            drive_leg,
            drive_count,
            stiffness: design.axial_stiffness.values(m),
            length_scale: design.characteristic_length(),
            zero_length2: zero_length2(design),
            forces: crate::forces::ForceSpec::compile(design),
        })
    }

    /// The design's compiled `forces` section, if it has one.
    pub fn forces(&self) -> Option<&crate::forces::ForceSpec> {
        self.forces.as_ref()
    }

    /// The design this robot was compiled from.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// Degrees of freedom n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Actuators m.
    pub fn actuators(&self) -> usize {
        self.m
    }

    /// Number of distinct legs (cables with the same anchor and platform point count once).
    pub fn legs(&self) -> usize {
        self.leg_base.len()
    }

    /// L used for a rigid platform, m.
    pub fn characteristic_length(&self) -> f64 {
        self.length_scale
    }

    /// Unit vectors, lengths and the columns of A at a point-platform pose; `false` if a
    /// cable has zero length.
    #[inline]
    pub(crate) fn columns2(&self, x: f64, y: f64, s: &mut Scratch) -> bool {
        for g in 0..self.leg_base.len() {
            let dx = self.leg_base[g][0] - x;
            let dy = self.leg_base[g][1] - y;
            let l2 = dx * dx + dy * dy;
            if l2 <= self.zero_length2 {
                return false;
            }
            let l = l2.sqrt();
            let inv = 1.0 / l;
            s.ux[g] = dx * inv;
            s.uy[g] = dy * inv;
            s.len[g] = l;
        }
        for i in 0..self.m {
            let (mut cx, mut cy, mut lt) = (0.0, 0.0, 0.0);
            for d in self.drive_start[i]..self.drive_start[i + 1] {
                lanes::per_lane_loop();
                let (g, w) = (self.drive_leg[d], self.drive_count[d]);
                cx += w * s.ux[g];
                cy += w * s.uy[g];
                lt += w * s.len[g];
            }
            s.c2[i] = [cx, cy];
            s.lt[i] = lt;
        }
        true
    }

    /// As [`Robot::columns2`] for a rigid platform at (x, y, phi); the moment row is divided
    /// by L so that all three rows are forces.
    #[inline]
    pub(crate) fn columns3(&self, x: f64, y: f64, cos: f64, sin: f64, s: &mut Scratch) -> bool {
        let inv_l = 1.0 / self.length_scale;
        for g in 0..self.leg_base.len() {
            let b = self.leg_plat[g];
            // R b (eq. 1)
            let rbx = cos * b[0] - sin * b[1];
            let rby = sin * b[0] + cos * b[1];
            let dx = self.leg_base[g][0] - x - rbx;
            let dy = self.leg_base[g][1] - y - rby;
            let l2 = dx * dx + dy * dy;
            if l2 <= self.zero_length2 {
                return false;
            }
            let l = l2.sqrt();
            let inv = 1.0 / l;
            let (ux, uy) = (dx * inv, dy * inv);
            s.ux[g] = ux;
            s.uy[g] = uy;
            // (R b) x u, eq. 4
            s.um[g] = (rbx * uy - rby * ux) * inv_l;
            s.len[g] = l;
        }
        for i in 0..self.m {
            let (mut cx, mut cy, mut cm, mut lt) = (0.0, 0.0, 0.0, 0.0);
            for d in self.drive_start[i]..self.drive_start[i + 1] {
                lanes::per_lane_loop();
                let (g, w) = (self.drive_leg[d], self.drive_count[d]);
                cx += w * s.ux[g];
                cy += w * s.uy[g];
                cm += w * s.um[g];
                lt += w * s.len[g];
            }
            s.c3[i] = [cx, cy, cm];
            s.lt[i] = lt;
        }
        true
    }

    /// The local indices at a point-platform pose, from the columns in `s`.
    #[inline]
    pub(crate) fn indices2(&self, s: &Scratch) -> LocalIndices {
        let (mut gxx, mut gxy, mut gyy) = (0.0, 0.0, 0.0);
        let (mut kxx, mut kxy, mut kyy) = (0.0, 0.0, 0.0);
        for i in 0..self.m {
            let [cx, cy] = s.c2[i];
            gxx += cx * cx;
            gxy += cx * cy;
            gyy += cy * cy;
            // eq. 14: k_i = E_i S_i / l_Ti
            let k = self.stiffness[i] / s.lt[i];
            kxx += k * cx * cx;
            kxy += k * cx * cy;
            kyy += k * cy * cy;
        }
        let cols = &s.c2[..self.m];
        let wc = match self.m {
            0..=2 => false,
            3 => closure::null_space_sign_2d(&[cols[0], cols[1], cols[2]]),
            _ => closure::wrench_closure_2d(cols),
        };
        indices2([gxx, gxy, gyy], [kxx, kxy, kyy], false, wc).local()
    }

    /// The local indices at a rigid-platform pose, from the columns in `s`.
    pub(crate) fn indices3(&self, s: &Scratch) -> LocalIndices {
        // upper triangles of G = A A^T and K = A Omega A^T (eq. 13-14)
        let (mut g, mut k) = ([0.0f64; 6], [0.0f64; 6]);
        for i in 0..self.m {
            let [x, y, z] = s.c3[i];
            let outer = [x * x, y * y, z * z, x * y, x * z, y * z];
            let w = self.stiffness[i] / s.lt[i];
            for q in 0..6 {
                g[q] += outer[q];
                k[q] += w * outer[q];
            }
        }
        let cols = &s.c3[..self.m];
        let wc = match self.m {
            0..=3 => false,
            4 => closure::null_space_sign_3d(&[cols[0], cols[1], cols[2], cols[3]]),
            _ => closure::wrench_closure_3d(cols),
        };
        indices_from_eigen(eig3_range(g), eig3_range(k), false, wc).local()
    }

    /// The four local indices at pose (x, y) and, for a rigid platform, orientation phi.
    pub fn indices_at(&self, x: f64, y: f64, phi: f64) -> LocalIndices {
        let mut s = Scratch::new();
        self.indices_with(x, y, phi.cos(), phi.sin(), &mut s)
    }

    #[inline]
    pub(crate) fn indices_with(
        &self,
        x: f64,
        y: f64,
        cos: f64,
        sin: f64,
        s: &mut Scratch,
    ) -> LocalIndices {
        match self.design.platform {
            Platform::Point => {
                if self.columns2(x, y, s) {
                    self.indices2(s)
                } else {
                    LocalIndices::UNDEFINED
                }
            }
            Platform::Rigid => {
                if self.columns3(x, y, cos, sin, s) {
                    self.indices3(s)
                } else {
                    LocalIndices::UNDEFINED
                }
            }
        }
    }

    /// Every matrix at one pose. An error if a cable has zero length there.
    pub fn analyse(&self, x: f64, y: f64, phi: f64) -> Result<PoseAnalysis> {
        for (name, v) in [("x", x), ("y", y), ("phi", phi)] {
            if !v.is_finite() {
                return Err(Error::Pose(format!(
                    "pose {name} is not a number: give it in metres (phi in radians)"
                )));
            }
        }
        let mut s = Scratch::new();
        let (cos, sin) = (phi.cos(), phi.sin());
        let ok = match self.design.platform {
            Platform::Point => self.columns2(x, y, &mut s),
            Platform::Rigid => self.columns3(x, y, cos, sin, &mut s),
        };
        if !ok {
            let j = (0..self.cable_leg.len())
                .find(|&j| {
                    let g = self.cable_leg[j];
                    let b = self.leg_plat[g];
                    let dx = self.leg_base[g][0] - x - (cos * b[0] - sin * b[1]);
                    let dy = self.leg_base[g][1] - y - (sin * b[0] + cos * b[1]);
                    dx * dx + dy * dy <= self.zero_length2
                })
                .unwrap_or(0);
            return Err(Error::Pose(format!(
                "cable {} has zero length at pose ({x:.3}, {y:.3}): the platform point B{} \
                 sits on anchor A{}; pick another pose",
                j + 1,
                j + 1,
                j + 1
            )));
        }
        let indices = match self.design.platform {
            Platform::Point => self.indices2(&s),
            Platform::Rigid => self.indices3(&s),
        };
        let (n, m) = (self.n, self.m);
        let k = self.cable_leg.len();
        let lengths: Vec<f64> = self.cable_leg.iter().map(|&g| s.len[g]).collect();
        let unit_vectors = self.cable_leg.iter().map(|&g| [s.ux[g], s.uy[g]]).collect();
        let l = self.length_scale;
        let wrench_matrix = DMatrix::from_fn(n, m, |r, i| match (n, r) {
            (2, _) => s.c2[i][r],
            (_, 2) => s.c3[i][2] * l,
            _ => s.c3[i][r],
        });
        let jacobian = -wrench_matrix.transpose(); // eq. 9
        let omega = DMatrix::from_fn(m, m, |a, b| {
            if a == b {
                self.stiffness[a] / s.lt[a]
            } else {
                0.0
            }
        });
        let stiffness_matrix = jacobian.transpose() * omega * &jacobian; // eq. 13
        debug_assert_eq!(lengths.len(), k);
        Ok(PoseAnalysis {
            lengths,
            unit_vectors,
            total_lengths: s.lt[..m].to_vec(),
            wrench_matrix,
            jacobian,
            stiffness_matrix,
            indices,
            characteristic_length: (n == 3).then_some(l),
        })
    }
}

/// Per-lane scratch of the point-platform row kernel: `[leg]` and `[actuator]` of lanes.
/// About 41 KiB (boxed); allocate one per band of rows, never per pose.
pub(crate) struct PointLanes {
    ux: [Real; limits::MAX_CABLES],
    uy: [Real; limits::MAX_CABLES],
    len: [Real; limits::MAX_CABLES],
    cx: [Real; limits::MAX_ACTUATORS],
    cy: [Real; limits::MAX_ACTUATORS],
    lt: [Real; limits::MAX_ACTUATORS],
    /// a_j,y - y of the current row, per leg.
    dy: [f64; limits::MAX_CABLES],
    /// (a_j,y - y)^2 of the current row, per leg.
    dy2: [f64; limits::MAX_CABLES],
    closure: closure::ClosureLanes,
    /// A cable of zero length in the last chunk.
    bad: Mask,
}

impl PointLanes {
    pub fn new() -> Box<PointLanes> {
        Box::new(PointLanes {
            ux: [Real::ZERO; limits::MAX_CABLES],
            uy: [Real::ZERO; limits::MAX_CABLES],
            len: [Real::ZERO; limits::MAX_CABLES],
            cx: [Real::ZERO; limits::MAX_ACTUATORS],
            cy: [Real::ZERO; limits::MAX_ACTUATORS],
            lt: [Real::ZERO; limits::MAX_ACTUATORS],
            dy: [0.0; limits::MAX_CABLES],
            dy2: [0.0; limits::MAX_CABLES],
            closure: closure::ClosureLanes::new(),
            bad: Mask::splat(false),
        })
    }

    /// The columns of A of the last chunk (cx, cy of the first `m` actuators) and whether a
    /// cable had zero length there, for the force maps.
    #[inline(always)]
    pub(crate) fn columns(&self, m: usize) -> (&[Real], &[Real], Mask) {
        (&self.cx[..m], &self.cy[..m], self.bad)
    }
}

impl Robot {
    /// Hoists the per-row terms of the point-platform kernel for row ordinate `y`.
    #[inline(always)]
    pub(crate) fn point_row(&self, y: f64, s: &mut PointLanes) {
        for g in 0..self.leg_base.len() {
            let dy = self.leg_base[g][1] - y;
            s.dy[g] = dy;
            s.dy2[g] = dy * dy;
        }
    }

    /// The local indices at the poses (xs, y) of the row prepared by [`Robot::point_row`],
    /// for a point platform: the arithmetic of [`Robot::columns2`] and [`Robot::indices2`], in
    /// the same order (so the same bits), on [`LANES`](crate::lanes::LANES) poses at once and without branches.
    /// Lanes beyond the row's end may hold any x; their results are junk.
    #[inline(always)]
    pub(crate) fn point_chunk(&self, xs: Real, s: &mut PointLanes) -> Indices<Real> {
        let mut bad = Mask::splat(false);
        let zero2 = Real::splat(self.zero_length2);
        // eq. 1-2, per distinct leg
        for g in 0..self.leg_base.len() {
            lanes::per_lane_loop();
            let dx = self.leg_base[g][0] - xs;
            let (ux, uy, l) = unit_lanes(dx, s.dy[g], s.dy2[g], zero2, &mut bad);
            s.ux[g] = ux;
            s.uy[g] = uy;
            s.len[g] = l;
        }
        // columns of A = U C^T (eq. 8) and l_T = C l (eq. 10)
        for i in 0..self.m {
            let [cx, cy, lt] = self.drive_sums(i, [&s.ux, &s.uy, &s.len]);
            s.cx[i] = cx;
            s.cy[i] = cy;
            s.lt[i] = lt;
        }
        s.bad = bad;
        let m = self.m;
        let cols = [&s.cx[..m], &s.cy[..m], &s.lt[..m]];
        point_indices_lanes(cols, &self.stiffness, bad, &mut s.closure)
    }
}

impl Robot {
    /// Actuator `i`'s sums over its drive of the per-leg lanes `legs[k]`, each weighted by
    /// the leg's count (C times a per-leg quantity, eqs. 8 and 10), the legs in drive order.
    /// The point and rigid kernels share it, so each sum adds in the same order as before.
    #[inline(always)]
    fn drive_sums<const K: usize>(
        &self,
        i: usize,
        legs: [&[Real; limits::MAX_CABLES]; K],
    ) -> [Real; K] {
        let mut sums = [Real::ZERO; K];
        for d in self.drive_start[i]..self.drive_start[i + 1] {
            lanes::per_lane_loop();
            let (g, w) = (self.drive_leg[d], self.drive_count[d]);
            for (sum, leg) in sums.iter_mut().zip(legs) {
                *sum += w * leg[g];
            }
        }
        sums
    }
}

/// The unit vector (ux, uy) and length l of one cable vector (dx, dy) on lanes, given
/// dy^2 (eqs. 1-2); sets `bad` where the squared length is at most `zero2`. The one
/// arithmetic of the point and rigid kernels' leg loops.
#[inline(always)]
fn unit_lanes(dx: Real, dy: f64, dy2: f64, zero2: Real, bad: &mut Mask) -> (Real, Real, Real) {
    let l2 = dx * dx + dy2;
    *bad |= l2.le(zero2);
    let l = l2.sqrt();
    let inv = 1.0 / l;
    (dx * inv, dy * inv, l)
}

/// The local indices of a point platform at [`LANES`](crate::lanes::LANES) poses from the columns `[cx, cy, lt]`
/// (A and l_T) of each actuator (eqs. 11-17, the wrench-closure test of
/// [`closure::wrench_closure_2d_lanes`]), `stiffness[i]` = E_i S_i, `bad`: a cable has zero
/// length. The same arithmetic in the same order as [`Robot::indices2`], so the same bits.
/// The grid's row kernel and the explorer both call this.
#[inline(always)]
pub(crate) fn point_indices_lanes(
    [cx, cy, lt]: [&[Real]; 3],
    stiffness: &[f64],
    bad: Mask,
    scratch: &mut closure::ClosureLanes,
) -> Indices<Real> {
    // G = A A^T and K = A Omega A^T (eq. 13-14)
    let (mut gxx, mut gxy, mut gyy) = (Real::ZERO, Real::ZERO, Real::ZERO);
    let (mut kxx, mut kxy, mut kyy) = (Real::ZERO, Real::ZERO, Real::ZERO);
    for i in 0..cx.len() {
        lanes::per_lane_loop();
        let (a, b) = (cx[i], cy[i]);
        gxx += a * a;
        gxy += a * b;
        gyy += b * b;
        let k = stiffness[i] / lt[i];
        kxx += k * a * a;
        kxy += k * a * b;
        kyy += k * b * b;
    }
    let wc = closure::wrench_closure_2d_lanes(cx, cy, scratch);
    indices2([gxx, gxy, gyy], [kxx, kxy, kyy], bad, wc)
}

/// The four local indices of one pose (`T = f64`) or of [`LANES`](crate::lanes::LANES) poses (`T = Real`); NaN
/// where undefined.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Indices<T: Float> {
    pub dexterity: T,
    pub stiffness_index: T,
    pub stiffness_magnitude: T,
    pub wrench_closure: T::Mask,
}

impl Indices<f64> {
    /// As [`LocalIndices`] (NaN becomes `None`).
    #[inline(always)]
    fn local(self) -> LocalIndices {
        let some = |v: f64| (!v.is_nan()).then_some(v);
        LocalIndices {
            dexterity: some(self.dexterity),
            stiffness_index: some(self.stiffness_index),
            stiffness_magnitude: some(self.stiffness_magnitude),
            wrench_closure: self.wrench_closure,
        }
    }
}

/// The local indices of a point platform from G = A A^T = [[g0, g1], [g1, g2]] and
/// K = [[k0, k1], [k1, k2]], without branches, NaN where undefined; `bad`: a cable has zero
/// length, `wc`: the wrench-closure test's answer. One pose or [`LANES`](crate::lanes::LANES): the per-pose path
/// and the lane kernels (grid and explorer) call this one function, so they give the same
/// bits.
///
/// Written with lambda_max and the determinant alone, which saves three divisions a pose:
/// lambda_min lambda_max = det, so sigma_min / sigma_max = sqrt(det) / lambda_max(G)
/// (eq. 11), lambda_min / lambda_max = det / lambda_max^2 (eq. 15), and, as
/// lambda_min^2 + lambda_max^2 = tr^2 - 2 det, M = det^2 / (tr^2 - 2 det) (eq. 17).
#[inline(always)]
pub(crate) fn indices2<T: Float>(g: [T; 3], k: [T; 3], bad: T::Mask, wc: T::Mask) -> Indices<T> {
    let (gdet, gmax) = det_max2(g);
    let (kdet, kmax) = det_max2(k);
    let zero = T::splat(0.0);
    let nan = T::splat(f64::NAN);
    let one = T::splat(1.0);
    let undefined = bad | gmax.is_nan() | gmax.le(zero) | !gmax.is_finite() | !kmax.is_finite();
    let tr = k[0] + k[2];
    let den = tr * tr - kdet * 2.0;
    let magnitude = T::select(den.gt(zero), kdet * kdet / den, zero);
    // rank deficient: lambda_min / lambda_max = det / lambda_max^2 below RANK_TOL
    let none = undefined | gdet.le(gmax * RANK_TOL * gmax);
    Indices {
        dexterity: T::select(none, nan, (gdet.sqrt() / gmax).min(one)),
        stiffness_index: T::select(none, nan, (kdet / (kmax * kmax)).min(one)),
        stiffness_magnitude: T::select(undefined, nan, magnitude),
        wrench_closure: !none & wc,
    }
}

/// (determinant clamped at 0, lambda_max) of the symmetric 2 x 2 matrix [[a, b], [b, c]].
#[inline(always)]
fn det_max2<T: Float>([a, b, c]: [T; 3]) -> (T, T) {
    let half = (a - c) * 0.5;
    let r = (half * half + b * b).sqrt();
    ((a * c - b * b).max(T::splat(0.0)), (a + c) * 0.5 + r)
}

/// Per-lane scratch of the rigid-platform row kernel, as [`PointLanes`] (about 50 KiB,
/// boxed; one per band of rows).
pub(crate) struct RigidLanes {
    ux: [Real; limits::MAX_CABLES],
    uy: [Real; limits::MAX_CABLES],
    um: [Real; limits::MAX_CABLES],
    len: [Real; limits::MAX_CABLES],
    /// Columns of A (moment row divided by L) and l_T, per actuator.
    c3: [[Real; 3]; limits::MAX_ACTUATORS],
    lt: [Real; limits::MAX_ACTUATORS],
    /// R b of each leg at the grid's phi.
    rb: [[f64; 2]; limits::MAX_CABLES],
    /// a_j,y - y - (R b)_y of the current row, per leg, and its square.
    dy: [f64; limits::MAX_CABLES],
    dy2: [f64; limits::MAX_CABLES],
    closure: closure::ClosureLanes,
}

impl RigidLanes {
    pub fn new() -> Box<RigidLanes> {
        Box::new(RigidLanes {
            ux: [Real::ZERO; limits::MAX_CABLES],
            uy: [Real::ZERO; limits::MAX_CABLES],
            um: [Real::ZERO; limits::MAX_CABLES],
            len: [Real::ZERO; limits::MAX_CABLES],
            c3: [[Real::ZERO; 3]; limits::MAX_ACTUATORS],
            lt: [Real::ZERO; limits::MAX_ACTUATORS],
            rb: [[0.0; 2]; limits::MAX_CABLES],
            dy: [0.0; limits::MAX_CABLES],
            dy2: [0.0; limits::MAX_CABLES],
            closure: closure::ClosureLanes::new(),
        })
    }
}

impl Robot {
    /// Hoists the per-row terms of the rigid-platform kernel for row ordinate `y` and
    /// orientation (cos phi, sin phi): R b (eq. 1) and the y part of each cable vector.
    #[inline(always)]
    pub(crate) fn rigid_row(&self, y: f64, cos: f64, sin: f64, s: &mut RigidLanes) {
        for g in 0..self.leg_base.len() {
            let b = self.leg_plat[g];
            let rbx = cos * b[0] - sin * b[1];
            let rby = sin * b[0] + cos * b[1];
            let dy = self.leg_base[g][1] - y - rby;
            s.rb[g] = [rbx, rby];
            s.dy[g] = dy;
            s.dy2[g] = dy * dy;
        }
    }

    /// The local indices at the poses (xs, y, phi) of the row prepared by
    /// [`Robot::rigid_row`], for a rigid platform: the arithmetic of [`Robot::columns3`] and
    /// [`Robot::indices3`] in the same order (so the same bits), on
    /// [`LANES`](crate::lanes::LANES) poses at once. Lanes beyond the row's end may hold any
    /// x; their results are junk.
    #[inline(always)]
    pub(crate) fn rigid_chunk(&self, xs: Real, s: &mut RigidLanes) -> Indices<Real> {
        let mut bad = Mask::splat(false);
        let zero2 = Real::splat(self.zero_length2);
        let inv_l = 1.0 / self.length_scale;
        // eq. 1-2 and the moment term (R b) x u of eq. 4, per distinct leg
        for g in 0..self.leg_base.len() {
            lanes::per_lane_loop();
            let [rbx, rby] = s.rb[g];
            let dx = self.leg_base[g][0] - xs - rbx;
            let (ux, uy, l) = unit_lanes(dx, s.dy[g], s.dy2[g], zero2, &mut bad);
            s.ux[g] = ux;
            s.uy[g] = uy;
            s.um[g] = (rbx * uy - rby * ux) * inv_l;
            s.len[g] = l;
        }
        // columns of A = U C^T (eq. 8) and l_T = C l (eq. 10)
        for i in 0..self.m {
            let [cx, cy, cm, lt] = self.drive_sums(i, [&s.ux, &s.uy, &s.um, &s.len]);
            s.c3[i] = [cx, cy, cm];
            s.lt[i] = lt;
        }
        let m = self.m;
        rigid_indices_lanes(&s.c3[..m], &s.lt[..m], &self.stiffness, bad, &mut s.closure)
    }
}

/// The local indices of a rigid platform at [`LANES`](crate::lanes::LANES) poses from the
/// columns `cols` of A (moment row divided by L) and l_T of each actuator, `stiffness[i]` =
/// E_i S_i, `bad`: a cable has zero length. The arithmetic of [`Robot::indices3`] in the same
/// order, so the same bits; the grid's row kernel and the explorer both call this.
#[inline(always)]
pub(crate) fn rigid_indices_lanes(
    cols: &[[Real; 3]],
    lt: &[Real],
    stiffness: &[f64],
    bad: Mask,
    scratch: &mut closure::ClosureLanes,
) -> Indices<Real> {
    // upper triangles of G = A A^T and K = A Omega A^T (eq. 13-14)
    let (mut g, mut k) = ([Real::ZERO; 6], [Real::ZERO; 6]);
    for i in 0..cols.len() {
        lanes::per_lane_loop();
        let [x, y, z] = cols[i];
        let outer = [x * x, y * y, z * z, x * y, x * z, y * z];
        let w = stiffness[i] / lt[i];
        for q in 0..6 {
            g[q] += outer[q];
            k[q] += w * outer[q];
        }
    }
    let wc = closure::wrench_closure_3d_lanes(cols, scratch);
    indices_from_eigen(eig3_range_lanes(g, bad), eig3_range_lanes(k, bad), bad, wc)
}
