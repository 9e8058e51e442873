//! The wrench-closure margin: how far, as an angle, the columns of A are from failing to
//! span R^n positively. Scale-free (it sees only the directions a_i / |a_i|), so it needs no
//! `forces` section.
//!
//! With the unit directions e_i of the non-zero columns (shorter than
//! [`ZERO_COLUMN`](crate::closure::ZERO_COLUMN) times the longest count as zero),
//!
//! wcw = 2 min over unit c of max_i (pi/2 - angle(c, e_i)) = 2 asin(min_c max_i c.e_i).
//!
//! It is positive exactly when every closed half-space misses some e_i, i.e. the columns
//! positively span (wrench closure).
//!
//! - n = 2: with the directions sorted by angle and G the widest angular gap between
//!   neighbours (around the circle), wcw = pi - G, exact for every G ([`wcw_2d`]).
//! - n = 3: when the origin is inside the convex hull of the e_i, min_c max_i c.e_i is the
//!   distance from the origin to the nearest facet of that hull (the largest ball about the
//!   origin inside a polytope touches its nearest facet), so wcw = 2 asin(r), r the smallest
//!   facet distance; the facets are the planes through three e_i with every e_l on one side
//!   ([`wcw_3d`], O(m^4)). Outside closure the value returned is the smallest signed facet
//!   distance, which is <= 0 (an upper bound of the true negative value: only its sign is
//!   exact there).
//!
//! Lipschitz: if every direction e_i turns by at most delta, each pi/2 - angle(c, e_i) moves
//! by at most delta for every c, so wcw moves by at most 2 delta (the certificate uses this).

use crate::closure::ZERO_COLUMN;
use std::f64::consts::PI;

/// The directions of the non-zero columns, normalised.
fn directions<const N: usize>(cols: &[[f64; N]]) -> Option<Vec<[f64; N]>> {
    let n2: Vec<f64> = cols.iter().map(|a| a.iter().map(|v| v * v).sum()).collect();
    let max2 = n2.iter().copied().fold(0.0, f64::max);
    if !(max2.is_finite() && max2 > 0.0) || n2.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let zero2 = ZERO_COLUMN * ZERO_COLUMN * max2;
    Some(
        cols.iter()
            .zip(&n2)
            .filter(|(_, v)| **v > zero2)
            .map(|(a, v)| {
                let inv = 1.0 / v.sqrt();
                a.map(|x| x * inv)
            })
            .collect(),
    )
}

/// The wrench-closure margin of a point platform's columns, radians in [-pi, pi]: pi minus
/// the widest angular gap between the column directions; -pi when no column is usable.
pub fn wcw_2d(cols: &[[f64; 2]]) -> f64 {
    let Some(e) = directions(cols) else {
        return -PI;
    };
    if e.is_empty() {
        return -PI;
    }
    let mut ang: Vec<f64> = e.iter().map(|d| d[1].atan2(d[0])).collect();
    ang.sort_by(f64::total_cmp);
    let mut gap = ang[0] + 2.0 * PI - ang[ang.len() - 1];
    for w in ang.windows(2) {
        gap = gap.max(w[1] - w[0]);
    }
    PI - gap
}

/// The wrench-closure margin of a rigid platform's columns (moment row over L), radians:
/// 2 asin(r) with r the distance from the origin to the nearest facet of the hull of the
/// directions when the origin is inside it, else <= 0 (see the module docs); -pi when fewer
/// than three columns are usable.
pub fn wcw_3d(cols: &[[f64; 3]]) -> f64 {
    let Some(e) = directions(cols) else {
        return -PI;
    };
    let m = e.len();
    let sub = |a: &[f64; 3], b: &[f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let mut best = f64::INFINITY;
    for i in 0..m {
        for j in i + 1..m {
            for k in j + 1..m {
                let c = crate::forces::cross3(&sub(&e[j], &e[i]), &sub(&e[k], &e[i]));
                let c2 = dot(&c, &c);
                if c2 <= 1e-24 {
                    continue; // three (nearly) collinear directions: no plane
                }
                let inv = 1.0 / c2.sqrt();
                let c = c.map(|v| v * inv);
                let d = dot(&c, &e[i]);
                let tol = 1e-12;
                let (mut below, mut above) = (true, true);
                for (l, el) in e.iter().enumerate() {
                    if l == i || l == j || l == k {
                        continue;
                    }
                    let s = dot(&c, el) - d;
                    below &= s <= tol;
                    above &= s >= -tol;
                }
                if below {
                    best = best.min(d);
                }
                if above {
                    best = best.min(-d);
                }
            }
        }
    }
    if best.is_infinite() {
        return -PI;
    }
    2.0 * best.clamp(-1.0, 1.0).asin()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_2d_margin_is_pi_less_the_widest_gap() {
        // four directions at 0, 90, 180, 270 degrees: gap pi/2, margin pi/2
        let sq = [[1.0, 0.0], [0.0, 2.0], [-3.0, 0.0], [0.0, -1.0]];
        assert!((wcw_2d(&sq) - PI / 2.0).abs() < 1e-15);
        // three at 0, 90, 180: gap pi, margin 0 (on the boundary)
        assert!(wcw_2d(&sq[..3]).abs() < 1e-15);
        assert_eq!(wcw_2d(&[[0.0, 0.0]]), -PI);
    }

    #[test]
    fn the_3d_margin_of_the_octahedron_is_known() {
        // the six axis directions: the hull is the octahedron, facet distance 1/sqrt(3)
        let cols = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        let want = 2.0 * (1.0 / 3f64.sqrt()).asin();
        assert!((wcw_3d(&cols) - want).abs() < 1e-12);
        // a tetrahedron's vertices: facet distance 1/3
        let s = 1.0 / 3f64.sqrt();
        let tet = [[s, s, s], [s, -s, -s], [-s, s, -s], [-s, -s, s]];
        assert!((wcw_3d(&tet) - 2.0 * (1.0f64 / 3.0).asin()).abs() < 1e-12);
        // dropping one vertex leaves the origin on no side: not in closure
        assert!(wcw_3d(&tet[..3]) <= 0.0);
        // brute force over directions c: min_c max_i c.e_i is >= r for every sampled c
        let r = (wcw_3d(&tet) / 2.0).sin();
        for a in 0..60 {
            for b in 0..30 {
                let (th, ph) = (a as f64 * PI / 30.0, b as f64 * PI / 29.0);
                let c = [ph.sin() * th.cos(), ph.sin() * th.sin(), ph.cos()];
                let mx = tet
                    .iter()
                    .map(|e| c[0] * e[0] + c[1] * e[1] + c[2] * e[2])
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!(mx >= r - 1e-12);
            }
        }
    }
}
