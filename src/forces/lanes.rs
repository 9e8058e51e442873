//! The capacity margin of a point platform written once over [`Float`]: with `T = f64` it is
//! [`super::capacity_margin_2d`] (one pose), with `T = Real` the grid's lane kernel
//! ([`LANES`](crate::lanes::LANES) poses from the columns the kernel already has). The same
//! IEEE operations in the same order, so the same bits per pose and per lane.
//!
//! No branch depends on a pose: the longest column is picked, the zero columns skipped and
//! the minimum over the edges taken with selects, and an undefined margin is NaN. |x| and the
//! minimum are selects on comparisons (not `f64::abs` / `f64::min`), whose results do not
//! depend on how a build lowers them, even for zeros of either sign.

use super::{TOL2, ZERO_COLUMN};
use crate::design::limits::MAX_ACTUATORS;
use crate::lanes::Float;

/// The pose-independent part of the margin: per-actuator half-range and mid tension and the
/// required box. `valid` is false when any of them is not finite (every margin is undefined).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds2 {
    pub m: usize,
    pub mid: [f64; MAX_ACTUATORS],
    pub rad: [f64; MAX_ACTUATORS],
    pub centre: [f64; 2],
    pub half: [f64; 2],
    pub valid: bool,
}

impl Bounds2 {
    /// `None` for mismatched lengths or more than MAX_ACTUATORS actuators.
    pub fn new(tmin: &[f64], tmax: &[f64], centre: [f64; 2], half: [f64; 2]) -> Option<Bounds2> {
        let m = tmin.len();
        if m > MAX_ACTUATORS || tmax.len() != m {
            return None;
        }
        let mut b = Bounds2 {
            m,
            mid: [0.0; MAX_ACTUATORS],
            rad: [0.0; MAX_ACTUATORS],
            centre,
            half,
            valid: centre.iter().chain(&half).all(|v| v.is_finite()),
        };
        for i in 0..m {
            b.mid[i] = 0.5 * (tmin[i] + tmax[i]);
            b.rad[i] = 0.5 * (tmax[i] - tmin[i]);
            b.valid &= b.mid[i].is_finite() & b.rad[i].is_finite();
        }
        Some(b)
    }
}

/// |x| as a select (`-0.0` stays `-0.0`).
#[inline(always)]
fn abs<T: Float>(x: T) -> T {
    T::select(x.lt(T::splat(0.0)), -x, x)
}

/// Scratch for [`margin_2d`]: squared column norms and the edges' support sums.
pub(crate) struct Scratch2<T> {
    pub n2: [T; MAX_ACTUATORS],
    pub r: [T; MAX_ACTUATORS],
}

impl<T: Float> Scratch2<T> {
    pub fn new() -> Scratch2<T> {
        Scratch2 {
            n2: [T::splat(0.0); MAX_ACTUATORS],
            r: [T::splat(0.0); MAX_ACTUATORS],
        }
    }
}

/// The capacity margin (N) of the columns (cx_i, cy_i), i < b.m, NaN where undefined (rank
/// A < 2, a column not finite, every column zero): the arithmetic of the module
/// [`super::margin`]'s docs, branch-free. `cx`, `cy` hold at least `b.m` entries.
#[inline(always)]
pub(crate) fn margin_2d<T: Float>(cx: &[T], cy: &[T], b: &Bounds2, s: &mut Scratch2<T>) -> T {
    let m = b.m;
    let zero = T::splat(0.0);
    let nan = T::splat(f64::NAN);
    if !b.valid || m == 0 {
        return nan;
    }
    let (cx, cy) = (&cx[..m], &cy[..m]);
    // squared norms, the longest column (the first of equal ones) and A mid
    let (mut max2, mut lx, mut ly) = (zero, zero, zero);
    let (mut w0x, mut w0y) = (zero, zero);
    let mut finite = zero.is_finite();
    for i in 0..m {
        let (a, c) = (cx[i], cy[i]);
        let v = a * a + c * c;
        s.n2[i] = v;
        s.r[i] = zero;
        finite = finite & v.is_finite();
        let longer = v.gt(max2);
        max2 = T::select(longer, v, max2);
        lx = T::select(longer, a, lx);
        ly = T::select(longer, c, ly);
        w0x += a * b.mid[i];
        w0y += c * b.mid[i];
    }
    let zero2 = max2 * (ZERO_COLUMN * ZERO_COLUMN);
    // rank 2 unless every non-zero column is parallel to the longest
    let mut full = zero.lt(zero);
    for k in 0..m {
        let x = lx * cy[k] - ly * cx[k];
        full = full | (s.n2[k].gt(zero2) & (x * x).gt(max2 * TOL2 * s.n2[k]));
    }
    // R_i = sum_k |perp(a_i).a_k| rad_k; |a_i x a_k| is symmetric, so each pair once
    for i in 0..m {
        for k in i + 1..m {
            let x = abs(cx[i] * cy[k] - cy[i] * cx[k]);
            s.r[i] += x * b.rad[k];
            s.r[k] += x * b.rad[i];
        }
    }
    let dwx = w0x - b.centre[0];
    let dwy = w0y - b.centre[1];
    let mut margin = T::splat(f64::INFINITY);
    for i in 0..m {
        // the edge normal perp(a_i) = (-cy_i, cx_i), unnormalised
        let (px, py) = (-cy[i], cx[i]);
        let slack = s.r[i] - abs(px) * b.half[0] - abs(py) * b.half[1] - abs(px * dwx + py * dwy);
        let v = slack / s.n2[i].sqrt();
        margin = T::select(s.n2[i].gt(zero2) & v.lt(margin), v, margin);
    }
    T::select(finite & full & max2.gt(zero), margin, nan)
}

/// Wrench-feasible: the margin is defined and >= 0 (NaN compares false).
#[inline(always)]
pub(crate) fn feasible<T: Float>(margin: T) -> T::Mask {
    T::splat(0.0).le(margin)
}
