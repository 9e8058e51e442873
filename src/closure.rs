//! Wrench closure (section 4.3): a pose is in the wrench-closure workspace when A has full rank
//! n and some tau with every entry strictly positive solves A tau = 0. Equivalently the columns
//! a_i of A positively span R^n.
//!
//! Entry points: [`wrench_closure_2d`] and [`wrench_closure_3d`] (exact for every m, by
//! enumerating the candidate facet normals of the cone spanned by the columns), and
//! [`null_space_sign_2d`], [`null_space_sign_3d`] (the null-space sign test of [21] for
//! m = n + 1, which the grid kernels use where it applies).
//!
//! # Tolerance
//!
//! Positive spanning does not change when a column is scaled by a positive number, so every
//! test works on the directions a_i / |a_i|: the tolerance is an angle, not a force, and the
//! result does not depend on units or on E S. A column shorter than [`ZERO_COLUMN`] times the
//! longest counts as zero (an actuator whose cables pull in balance adds nothing). A pose is
//! wrench-closure only if every closed half-space misses at least one direction by more than
//! [`ANGLE_TOL`] radians (sin of it, to be exact): poses within 1e-9 rad of the boundary count
//! as outside, which is the strict reading tau > 0 of ERRATA item 7.

/// Angular tolerance (as a sine) of the positive-spanning tests.
pub const ANGLE_TOL: f64 = 1.0e-9;
/// Relative length below which a column of A counts as zero.
pub const ZERO_COLUMN: f64 = 1.0e-12;

const TOL2: f64 = ANGLE_TOL * ANGLE_TOL;

use crate::design::limits::MAX_ACTUATORS;
use crate::lanes::{Float, Mask, Real};

#[inline]
fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline]
fn norm2_2(a: [f64; 2]) -> f64 {
    a[0] * a[0] + a[1] * a[1]
}

/// `s` is clearly positive relative to `scale2` (a product of squared norms). Without
/// branches, one pose or [`LANES`](crate::lanes::LANES) (the lane kernels of the grid and the explorer).
#[inline(always)]
pub(crate) fn clearly_positive<T: Float>(s: T, scale2: T) -> T::Mask {
    s.gt(T::splat(0.0)) & (s * s).gt(scale2 * TOL2)
}

/// The sign test of [`null_space_sign_2d`] on its null vector `v` = (a2 x a3, a3 x a1,
/// a1 x a2) and the products `scale` of the squared norms of each entry's two columns:
/// every entry clearly of one sign. Without branches, for the lane kernels.
#[inline(always)]
pub(crate) fn null_vector_one_sign3<T: Float>(v: [T; 3], scale: [T; 3]) -> T::Mask {
    let pos = clearly_positive(v[0], scale[0])
        & clearly_positive(v[1], scale[1])
        & clearly_positive(v[2], scale[2]);
    let neg = clearly_positive(-v[0], scale[0])
        & clearly_positive(-v[1], scale[1])
        & clearly_positive(-v[2], scale[2]);
    pos | neg
}

/// Scratch space of the lane forms of the wrench-closure tests, per actuator (about 5 KiB:
/// keep one per band of poses, not one per call).
pub(crate) struct ClosureLanes {
    nrm: [Real; MAX_ACTUATORS],
    nz: [Mask; MAX_ACTUATORS],
    left: [Mask; MAX_ACTUATORS],
    right: [Mask; MAX_ACTUATORS],
}

impl ClosureLanes {
    pub fn new() -> ClosureLanes {
        ClosureLanes {
            nrm: [Real::ZERO; MAX_ACTUATORS],
            nz: [Mask::splat(false); MAX_ACTUATORS],
            left: [Mask::splat(false); MAX_ACTUATORS],
            right: [Mask::splat(false); MAX_ACTUATORS],
        }
    }
}

/// [`null_space_sign_2d`] for m = 3 and [`wrench_closure_2d`] otherwise, at [`LANES`](crate::lanes::LANES) poses:
/// the columns of actuator i are (`cx[i]`, `cy[i]`). The same decisions as the per-pose
/// tests, without branches on the lanes.
#[inline(always)]
pub(crate) fn wrench_closure_2d_lanes(cx: &[Real], cy: &[Real], s: &mut ClosureLanes) -> Mask {
    let m = cx.len();
    if m < 3 {
        return Mask::splat(false);
    }
    let ClosureLanes {
        nrm,
        nz,
        left,
        right,
    } = s;
    for i in 0..m {
        crate::lanes::per_lane_loop();
        nrm[i] = cx[i] * cx[i] + cy[i] * cy[i];
    }
    // lane code calls functions marked #[inline(always)], not closures (which LLVM may leave
    // out of line, compiled without the build's CPU features)
    #[inline(always)]
    fn cross2_lanes(cx: &[Real], cy: &[Real], i: usize, k: usize) -> Real {
        cx[i] * cy[k] - cy[i] * cx[k]
    }
    /// (clearly positive, clearly negative) cross product of columns i and k
    #[inline(always)]
    fn signs(cx: &[Real], cy: &[Real], nrm: &[Real], i: usize, k: usize) -> (Mask, Mask) {
        let (c, scale) = (cross2_lanes(cx, cy, i, k), nrm[i] * nrm[k]);
        (clearly_positive(c, scale), clearly_positive(-c, scale))
    }
    if m == 3 {
        let cross = |i: usize, k: usize| cross2_lanes(cx, cy, i, k);
        let v = [cross(1, 2), cross(2, 0), cross(0, 1)];
        let n = [nrm[0], nrm[1], nrm[2]];
        return null_vector_one_sign3(v, [n[1] * n[2], n[2] * n[0], n[0] * n[1]]);
    }
    let mut max2 = Real::ZERO;
    for n in &nrm[..m] {
        max2 = max2.max(*n);
    }
    let ok = !(max2.is_nan() | max2.le(Real::ZERO) | !max2.is_finite());
    let zero2 = max2 * (ZERO_COLUMN * ZERO_COLUMN);
    // column i is non-zero / has a column clearly on its left / on its right
    let mut all_nz = Mask::splat(true);
    for i in 0..m {
        crate::lanes::per_lane_loop();
        nz[i] = nrm[i].gt(zero2);
        all_nz &= nz[i];
        left[i] = Mask::splat(false);
        right[i] = Mask::splat(false);
    }
    // cross(c_k, c_i) = -cross(c_i, c_k) exactly, so each pair is worked once
    let nrm = &nrm[..m];
    if m == 4 && all_nz.all() {
        // the same test written out for four columns: column i needs a clearly positive
        // and a clearly negative cross product among its three pairs
        let (p01, n01) = signs(cx, cy, nrm, 0, 1);
        let (p02, n02) = signs(cx, cy, nrm, 0, 2);
        let (p03, n03) = signs(cx, cy, nrm, 0, 3);
        let (p12, n12) = signs(cx, cy, nrm, 1, 2);
        let (p13, n13) = signs(cx, cy, nrm, 1, 3);
        let (p23, n23) = signs(cx, cy, nrm, 2, 3);
        let c0 = (p01 | p02 | p03) & (n01 | n02 | n03);
        let c1 = (n01 | p12 | p13) & (p01 | n12 | n13);
        let c2 = (n02 | n12 | p23) & (p02 | p12 | n23);
        let c3 = (n03 | n13 | n23) & (p03 | p13 | p23);
        return ok & c0 & c1 & c2 & c3;
    }
    // zero columns are no witnesses
    for i in 0..m {
        for k in i + 1..m {
            crate::lanes::per_lane_loop();
            let (pos, neg) = signs(cx, cy, nrm, i, k);
            left[i] |= pos & nz[k];
            right[i] |= neg & nz[k];
            left[k] |= neg & nz[i];
            right[k] |= pos & nz[i];
        }
    }
    let mut ok = ok;
    for i in 0..m {
        crate::lanes::per_lane_loop();
        ok &= !nz[i] | (left[i] & right[i]);
    }
    ok
}

/// Exact positive-spanning test for the columns of a 2 x m wrench matrix, any m.
///
/// The columns fail to span R^2 positively exactly when a closed half-plane holds them all;
/// such a half-plane can be turned about the origin until its edge lies along one of the
/// columns, so the normals perp(a_i) are the only candidates to try: O(m^2).
pub fn wrench_closure_2d(cols: &[[f64; 2]]) -> bool {
    let max2 = cols.iter().map(|c| norm2_2(*c)).fold(0.0, f64::max);
    if max2.is_nan() || max2 <= 0.0 || !max2.is_finite() {
        return false;
    }
    let zero2 = ZERO_COLUMN * ZERO_COLUMN * max2;
    for &ci in cols {
        let ni = norm2_2(ci);
        if ni <= zero2 {
            continue;
        }
        // Half-plane with edge along c_i: is some column clearly on each side?
        let mut left = false;
        let mut right = false;
        for &ck in cols {
            let nk = norm2_2(ck);
            if nk <= zero2 {
                continue;
            }
            let s = cross2(ci, ck);
            left |= clearly_positive(s, ni * nk);
            right |= clearly_positive(-s, ni * nk);
        }
        if !(left && right) {
            return false;
        }
    }
    // Every candidate edge has columns clearly on both sides; with at least one non-zero
    // column that also rules out rank < 2 (then all cross products vanish).
    true
}

/// Null-space sign test for a 2 x 3 wrench matrix (m = n + 1): the null space is spanned by
/// (a2 x a3, a3 x a1, a1 x a2); wrench closure iff its entries are all clearly of one sign.
pub fn null_space_sign_2d(cols: &[[f64; 2]; 3]) -> bool {
    let n = [norm2_2(cols[0]), norm2_2(cols[1]), norm2_2(cols[2])];
    let v = [
        cross2(cols[1], cols[2]),
        cross2(cols[2], cols[0]),
        cross2(cols[0], cols[1]),
    ];
    null_vector_one_sign3(v, [n[1] * n[2], n[2] * n[0], n[0] * n[1]])
}

#[inline(always)]
fn cross3<T: Float>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn dot3<T: Float>(a: [T; 3], b: [T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Exact positive-spanning test for the columns of a 3 x m wrench matrix, any m.
///
/// If the cone of the columns is not all of R^3 it lies in a closed half-space whose boundary
/// plane can be chosen through two independent columns (a facet of the cone, or the plane of a
/// cone of rank 2), so the normals a_i x a_j are the only candidates: O(m^3).
pub fn wrench_closure_3d(cols: &[[f64; 3]]) -> bool {
    let max2 = cols.iter().map(|c| dot3(*c, *c)).fold(0.0, f64::max);
    if max2.is_nan() || max2 <= 0.0 || !max2.is_finite() {
        return false;
    }
    let zero2 = ZERO_COLUMN * ZERO_COLUMN * max2;
    let mut any_pair = false;
    for (i, &ci) in cols.iter().enumerate() {
        let ni = dot3(ci, ci);
        if ni <= zero2 {
            continue;
        }
        for &cj in &cols[i + 1..] {
            let nj = dot3(cj, cj);
            if nj <= zero2 {
                continue;
            }
            let w = cross3(ci, cj);
            let nw = dot3(w, w);
            if nw <= TOL2 * ni * nj {
                continue; // parallel: not a facet normal
            }
            any_pair = true;
            let mut above = false;
            let mut below = false;
            for &ck in cols {
                let nk = dot3(ck, ck);
                if nk <= zero2 {
                    continue;
                }
                let s = dot3(w, ck);
                above |= clearly_positive(s, nw * nk);
                below |= clearly_positive(-s, nw * nk);
            }
            if !(above && below) {
                return false;
            }
        }
    }
    any_pair
}

/// Null-space sign test for a 3 x 4 wrench matrix (m = n + 1): the null space is spanned by
/// the signed 3 x 3 minors v_i = (-1)^i det(A without column i).
pub fn null_space_sign_3d(cols: &[[f64; 3]; 4]) -> bool {
    null_space_sign_3d_of(cols)
}

/// [`null_space_sign_3d`] for one pose or [`LANES`](crate::lanes::LANES), without branches.
#[inline(always)]
pub(crate) fn null_space_sign_3d_of<T: Float>(cols: &[[T; 3]; 4]) -> T::Mask {
    let det = |a: [T; 3], b: [T; 3], c: [T; 3]| dot3(a, cross3(b, c));
    let n: [T; 4] = std::array::from_fn(|i| dot3(cols[i], cols[i]));
    let v = [
        det(cols[1], cols[2], cols[3]),
        -det(cols[0], cols[2], cols[3]),
        det(cols[0], cols[1], cols[3]),
        -det(cols[0], cols[1], cols[2]),
    ];
    // the product of the squared norms of the other three columns, in column order
    let scale = [
        n[1] * n[2] * n[3],
        n[0] * n[2] * n[3],
        n[0] * n[1] * n[3],
        n[0] * n[1] * n[2],
    ];
    let pos = clearly_positive(v[0], scale[0])
        & clearly_positive(v[1], scale[1])
        & clearly_positive(v[2], scale[2])
        & clearly_positive(v[3], scale[3]);
    let neg = clearly_positive(-v[0], scale[0])
        & clearly_positive(-v[1], scale[1])
        & clearly_positive(-v[2], scale[2])
        & clearly_positive(-v[3], scale[3]);
    pos | neg
}

/// [`null_space_sign_3d`] for m = 4 and [`wrench_closure_3d`] otherwise, at
/// [`LANES`](crate::lanes::LANES) poses (`cols[i]`: the column of actuator i). The same
/// decisions as the per-pose tests, without branches on the lanes.
#[inline(always)]
pub(crate) fn wrench_closure_3d_lanes(cols: &[[Real; 3]], s: &mut ClosureLanes) -> Mask {
    let m = cols.len();
    if m < 4 {
        return Mask::splat(false);
    }
    if m == 4 {
        return null_space_sign_3d_of(&[cols[0], cols[1], cols[2], cols[3]]);
    }
    let nrm = &mut s.nrm;
    let mut max2 = Real::ZERO;
    for i in 0..m {
        crate::lanes::per_lane_loop();
        nrm[i] = dot3(cols[i], cols[i]);
        max2 = max2.max(nrm[i]);
    }
    let ok = !(max2.is_nan() | max2.le(Real::ZERO) | !max2.is_finite());
    let zero2 = max2 * (ZERO_COLUMN * ZERO_COLUMN);
    let (mut any_pair, mut fail) = (Mask::splat(false), Mask::splat(false));
    for i in 0..m {
        let nz_i = !nrm[i].le(zero2);
        for j in i + 1..m {
            crate::lanes::per_lane_loop();
            let w = cross3(cols[i], cols[j]);
            let nw = dot3(w, w);
            // a facet normal: both columns non-zero and not parallel
            let facet = nz_i & !nrm[j].le(zero2) & !nw.le(nrm[i] * TOL2 * nrm[j]);
            if !facet.any() {
                continue;
            }
            let (mut above, mut below) = (Mask::splat(false), Mask::splat(false));
            for k in 0..m {
                crate::lanes::per_lane_loop();
                let nz_k = !nrm[k].le(zero2);
                let (d, scale) = (dot3(w, cols[k]), nw * nrm[k]);
                above |= nz_k & clearly_positive(d, scale);
                below |= nz_k & clearly_positive(-d, scale);
            }
            any_pair |= facet;
            fail |= facet & !(above & below);
        }
    }
    ok & any_pair & !fail
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(deg: f64) -> [f64; 2] {
        let r = deg.to_radians();
        [r.cos(), r.sin()]
    }

    #[test]
    fn three_directions_at_120_degrees_span() {
        let c = [dir(90.0), dir(210.0), dir(330.0)];
        assert!(wrench_closure_2d(&c));
        assert!(null_space_sign_2d(&c));
    }

    #[test]
    fn directions_in_a_half_plane_do_not_span() {
        let c = [dir(0.0), dir(90.0), dir(179.0)];
        assert!(!wrench_closure_2d(&c));
        assert!(!null_space_sign_2d(&c));
        // exactly on the boundary (0 and 180 degrees): tau > 0 fails, so not wrench-closure
        let c = [dir(0.0), dir(90.0), dir(180.0)];
        assert!(!wrench_closure_2d(&c));
        assert!(!null_space_sign_2d(&c));
    }

    #[test]
    fn scaling_a_column_changes_nothing() {
        let c = [dir(10.0), dir(150.0), dir(260.0), dir(300.0)];
        let s = [
            [c[0][0] * 1e-6, c[0][1] * 1e-6],
            c[1],
            [c[2][0] * 1e6, c[2][1] * 1e6],
            c[3],
        ];
        assert!(wrench_closure_2d(&c));
        assert!(wrench_closure_2d(&s));
    }

    #[test]
    fn zero_column_is_ignored() {
        let c = [dir(90.0), dir(210.0), [0.0, 0.0], dir(330.0)];
        assert!(wrench_closure_2d(&c));
        let c = [dir(90.0), dir(210.0), [0.0, 0.0]];
        assert!(!wrench_closure_2d(&c));
        assert!(!null_space_sign_2d(&c));
    }

    #[test]
    fn rank_deficient_3d_does_not_span() {
        // all in the z = 0 plane, positively spanning that plane only
        let c = [
            [1.0, 0.0, 0.0],
            [-0.5, 0.8, 0.0],
            [-0.5, -0.8, 0.0],
            [0.2, 0.1, 0.0],
        ];
        assert!(!wrench_closure_3d(&c));
        assert!(!null_space_sign_3d(&c));
        // the four vertices of a tetrahedron around the origin span R^3
        let t = [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ];
        assert!(wrench_closure_3d(&t));
        assert!(null_space_sign_3d(&t));
    }

    /// The exact facet test and the null-space sign test agree for m = n + 1 on random
    /// matrices whose outcome is not within the tolerance of the boundary.
    #[test]
    fn facet_and_null_space_tests_agree_for_m_equal_n_plus_1() {
        let mut s = 12345u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut yes2, mut yes3) = (0, 0);
        for _ in 0..20000 {
            let c2 = [[rnd(), rnd()], [rnd(), rnd()], [rnd(), rnd()]];
            let a = wrench_closure_2d(&c2);
            assert_eq!(a, null_space_sign_2d(&c2), "{c2:?}");
            yes2 += a as u32;
            let c3 = [
                [rnd(), rnd(), rnd()],
                [rnd(), rnd(), rnd()],
                [rnd(), rnd(), rnd()],
                [rnd(), rnd(), rnd()],
            ];
            let b = wrench_closure_3d(&c3);
            assert_eq!(b, null_space_sign_3d(&c3), "{c3:?}");
            yes3 += b as u32;
        }
        // three random directions span the plane with probability 1/4; four random
        // directions span space with probability 1/8 (Wendel): both outcomes are exercised
        assert!((4500..5500).contains(&yes2), "{yes2}");
        assert!((2000..3000).contains(&yes3), "{yes3}");
    }

    /// For m > n + 1 the 2-D test agrees with the angular-gap criterion: the directions
    /// positively span the plane iff no gap between consecutive directions reaches pi.
    #[test]
    fn facet_test_matches_angular_gap_for_many_columns() {
        let mut s = 987654321u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for m in 4..9 {
            for _ in 0..2000 {
                let mut ang: Vec<f64> = (0..m).map(|_| rnd() * std::f64::consts::TAU).collect();
                let cols: Vec<[f64; 2]> = ang.iter().map(|a| [a.cos(), a.sin()]).collect();
                ang.sort_by(f64::total_cmp);
                let mut gap = ang[0] + std::f64::consts::TAU - ang[m - 1];
                for w in ang.windows(2) {
                    gap = gap.max(w[1] - w[0]);
                }
                if (gap - std::f64::consts::PI).abs() < 1e-6 {
                    continue;
                }
                assert_eq!(
                    wrench_closure_2d(&cols),
                    gap < std::f64::consts::PI,
                    "{cols:?}"
                );
            }
        }
    }
}
