//! The capacity margin by hyperplane shifting.
//!
//! With mid_i = (tau_min_i + tau_max_i) / 2 and rad_i = (tau_max_i - tau_min_i) / 2, W is the
//! zonotope A mid + sum_i [-1, 1] rad_i a_i, so for any c
//! h_W(c) = c.(A mid) + sum_i |c.a_i| rad_i (= sum_i max(c.a_i tau_min_i, c.a_i tau_max_i)), and
//! the box B = w + [-d, d] has h_B(c) = c.w + sum_r |c_r| d_r. Each facet normal is taken with
//! both signs at once: min(h_W(c) - h_B(c), h_W(-c) - h_B(-c)) =
//! sum_i |c.a_i| rad_i - sum_r |c_r| d_r - |c.(A mid - w)|. The normals are used unnormalised
//! (c = perp(a_i), or a_i x a_j) and each term divided by |c| once: h is positively homogeneous.
//!
//! Every candidate normal is a facet normal of W: the face of a zonotope in direction c is the
//! sum of the generators orthogonal to c, which is an edge (n = 2) or a 2-D facet (n = 3, two
//! non-parallel generators) for these c; and every facet arises so. Parallel columns give the
//! same normal twice, which leaves the minimum unchanged, so nothing needs merging; a pair of
//! parallel columns (n = 3) has no normal and is skipped. When B lies in W the minimum over
//! facets is the largest r with B + r (unit ball) in W (the facets of a polytope shifted inward
//! by r bound its inner parallel body), the "distance between the box and the facets".

use super::lanes::{Bounds2, Scratch2, margin_2d};
use super::{TOL2, ZERO_COLUMN, cross3, dot};
use crate::design::limits::MAX_ACTUATORS;

/// Whether a pose is wrench-feasible given its capacity margin: the margin is defined (rank A =
/// n, no zero-length cable) and `>= 0`. The boundary counts as feasible (W is closed: tensions
/// may sit at their bounds); margins within rounding of zero (about 1e-15 of
/// sum_i |a_i| (tau_max_i - tau_min_i)) can fall either way.
pub fn wrench_feasible(margin: Option<f64>) -> bool {
    margin.is_some_and(|s| s >= 0.0)
}

/// Squared norms, half-ranges and A mid of the columns; `None` for mismatched lengths, more
/// than MAX_ACTUATORS columns, non-finite entries or all-zero columns.
#[inline]
fn prepare<const N: usize>(
    cols: &[[f64; N]],
    tmin: &[f64],
    tmax: &[f64],
    n2: &mut [f64; MAX_ACTUATORS],
    rad: &mut [f64; MAX_ACTUATORS],
) -> Option<([f64; N], f64)> {
    let m = cols.len();
    if m > MAX_ACTUATORS || tmin.len() != m || tmax.len() != m {
        return None;
    }
    let mut w0 = [0.0; N];
    let mut max2 = 0.0f64;
    let mut finite = true;
    for i in 0..m {
        let a = &cols[i];
        let v = dot(a, a);
        n2[i] = v;
        max2 = max2.max(v);
        let mid = 0.5 * (tmin[i] + tmax[i]);
        rad[i] = 0.5 * (tmax[i] - tmin[i]);
        finite &= v.is_finite() & mid.is_finite() & rad[i].is_finite();
        for r in 0..N {
            w0[r] += a[r] * mid;
        }
    }
    (finite && max2 > 0.0).then_some((w0, max2))
}

/// Capacity margin (N) of a point platform: the smallest, over the edges of W, of
/// h_W(c) - h_B(c) for the edge's unit outward normal c, with B the box of centre `centre` and
/// half-widths `half`. `None` (undefined) when rank A < 2 or the input is not finite;
/// O(m^2), no allocation. The margin is >= 0 exactly when B lies in W.
///
/// The grid's lane kernel computes the same function ([`super::lanes`]), so the maps hold
/// these bits.
pub fn capacity_margin_2d(
    cols: &[[f64; 2]],
    tmin: &[f64],
    tmax: &[f64],
    centre: [f64; 2],
    half: [f64; 2],
) -> Option<f64> {
    let b = Bounds2::new(tmin, tmax, centre, half).filter(|b| b.m == cols.len())?;
    let mut cx = [0.0; MAX_ACTUATORS];
    let mut cy = [0.0; MAX_ACTUATORS];
    for (i, a) in cols.iter().enumerate() {
        (cx[i], cy[i]) = (a[0], a[1]);
    }
    let s = margin_2d(&cx, &cy, &b, &mut Scratch2::new());
    (!s.is_nan()).then_some(s)
}

/// Capacity margin (N) of a rigid platform (columns with the moment row over L): the smallest,
/// over the facets of W, of h_W(c) - h_B(c). The facet normals are the cross products of the
/// pairs of non-zero, non-parallel columns. `None` when rank A < 3 (no such pair, or every
/// column in the plane of the best-conditioned pair) or the input is not finite; O(m^3), no
/// allocation.
pub fn capacity_margin_3d(
    cols: &[[f64; 3]],
    tmin: &[f64],
    tmax: &[f64],
    centre: [f64; 3],
    half: [f64; 3],
) -> Option<f64> {
    let mut n2 = [0.0; MAX_ACTUATORS];
    let mut rad = [0.0; MAX_ACTUATORS];
    let (w0, max2) = prepare(cols, tmin, tmax, &mut n2, &mut rad)?;
    if !(centre.iter().chain(&half).all(|v| v.is_finite())) {
        return None;
    }
    let m = cols.len();
    let zero2 = ZERO_COLUMN * ZERO_COLUMN * max2;
    let dw = [w0[0] - centre[0], w0[1] - centre[1], w0[2] - centre[2]];
    // R_ij = sum_k |det(a_i, a_j, a_k)| rad_k, each triple once when the pairs fit the table
    let mut table = [0.0; TABLE_PAIRS];
    let tabled = m <= TABLE_COLUMNS;
    if tabled {
        fill_pair_table(cols, &rad, &mut table);
    }
    let mut margin = f64::INFINITY;
    // best-conditioned pair so far: its normal and sine^2 = num / den
    let (mut best, mut num, mut den) = ([0.0; 3], 0.0, 1.0);
    let mut pair = 0;
    for i in 0..m {
        for j in i + 1..m {
            let c = cross3(&cols[i], &cols[j]);
            let c2 = dot(&c, &c);
            let d = n2[i] * n2[j];
            pair += 1;
            if (n2[i] <= zero2) | (n2[j] <= zero2) | (c2 <= TOL2 * d) {
                continue; // zero or parallel: no facet
            }
            if c2 * den > num * d {
                (best, num, den) = (c, c2, d);
            }
            let r = if tabled {
                table[pair - 1]
            } else {
                (0..m).map(|k| dot(&c, &cols[k]).abs() * rad[k]).sum()
            };
            let slack = r
                - c[0].abs() * half[0]
                - c[1].abs() * half[1]
                - c[2].abs() * half[2]
                - dot(&c, &dw).abs();
            margin = margin.min(slack / c2.sqrt());
        }
    }
    if num == 0.0 {
        return None; // every pair parallel: the columns lie on a line
    }
    let nb = dot(&best, &best);
    let full = (0..m).any(|k| {
        let s = dot(&best, &cols[k]);
        (n2[k] > zero2) & (s * s > TOL2 * nb * n2[k])
    });
    full.then_some(margin)
}

/// Up to this many columns the n = 3 margin tabulates the pairs' support sums (a small table
/// on the stack, filled from each triple once: m^3 / 6 triple products instead of m^3 / 2).
const TABLE_COLUMNS: usize = 12;
const TABLE_PAIRS: usize = TABLE_COLUMNS * (TABLE_COLUMNS - 1) / 2;

/// table[p(i, j)] = sum_k |det(a_i, a_j, a_k)| rad_k for the pairs i < j in lexicographic
/// order; |det| is the same for every order of a triple, so each triple feeds its three pairs.
#[inline]
fn fill_pair_table(cols: &[[f64; 3]], rad: &[f64], table: &mut [f64; TABLE_PAIRS]) {
    let m = cols.len();
    // index of pair (i, j): start[i] + j - i - 1, start[i] = i m - i (i + 1) / 2
    let start = |i: usize| i * m - i * (i + 1) / 2;
    for i in 0..m {
        for j in i + 1..m {
            let c = cross3(&cols[i], &cols[j]);
            let pij = start(i) + j - i - 1;
            for k in j + 1..m {
                let x = dot(&c, &cols[k]).abs();
                table[pij] += x * rad[k];
                table[start(i) + k - i - 1] += x * rad[j];
                table[start(j) + k - j - 1] += x * rad[i];
            }
        }
    }
}
