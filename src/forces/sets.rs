//! The pictures of the page: the available wrench set W (n = 2), its slice at a moment (n = 3)
//! and, for m = n + 2, the feasible tensions in the 2-D null space of A.

use super::{TOL2, ZERO_COLUMN, cross3, dot, full_rank, qp::solve};

/// The vertices of W = {A tau : tau_min <= tau <= tau_max} in counter-clockwise order, for a
/// point platform: the zonotope with centre A mid and generators rad_i a_i, built by sorting the
/// generators by angle (O(m log m)); parallel and antiparallel generators (sine of their angle
/// below ANGLE_TOL) are merged into one edge, zero columns dropped. A segment (2 vertices) when
/// rank A < 2, the single point A mid when every column is zero; empty for malformed input.
pub fn wrench_polygon_2d(cols: &[[f64; 2]], tmin: &[f64], tmax: &[f64]) -> Vec<[f64; 2]> {
    let m = cols.len();
    if tmin.len() != m || tmax.len() != m {
        return Vec::new();
    }
    let max2 = cols.iter().map(|a| dot(a, a)).fold(0.0, f64::max);
    let zero2 = ZERO_COLUMN * ZERO_COLUMN * max2;
    let mut centre = [0.0; 2];
    let mut gens: Vec<[f64; 2]> = Vec::with_capacity(m);
    for i in 0..m {
        let (a, mid, rad) = (
            cols[i],
            0.5 * (tmin[i] + tmax[i]),
            0.5 * (tmax[i] - tmin[i]),
        );
        centre = [centre[0] + a[0] * mid, centre[1] + a[1] * mid];
        if dot(&a, &a) > zero2 && rad > 0.0 {
            // into the upper half-plane, angle in [0, pi)
            let g = [a[0] * rad, a[1] * rad];
            gens.push(if g[1] < 0.0 || (g[1] == 0.0 && g[0] < 0.0) {
                [-g[0], -g[1]]
            } else {
                g
            });
        }
    }
    if !(centre[0].is_finite() && centre[1].is_finite()) {
        return Vec::new();
    }
    gens.sort_by(|p, q| p[1].atan2(p[0]).total_cmp(&q[1].atan2(q[0])));
    let parallel = |p: &[f64; 2], q: &[f64; 2]| {
        let s = p[0] * q[1] - p[1] * q[0];
        s * s <= TOL2 * dot(p, p) * dot(q, q)
    };
    let mut merged: Vec<[f64; 2]> = Vec::with_capacity(gens.len());
    for g in gens {
        match merged.last_mut() {
            Some(last) if parallel(last, &g) => *last = [last[0] + g[0], last[1] + g[1]],
            _ => merged.push(g),
        }
    }
    // angles near pi and near 0 are antiparallel: fold the last into the first
    if merged.len() > 1 && parallel(&merged[0], &merged[merged.len() - 1]) {
        let last = merged.pop().unwrap_or_default();
        merged[0] = [merged[0][0] - last[0], merged[0][1] - last[1]];
    }
    if merged.is_empty() {
        return vec![centre];
    }
    let mut v = centre;
    for g in &merged {
        v = [v[0] - g[0], v[1] - g[1]];
    }
    let mut out = Vec::with_capacity(2 * merged.len().max(1));
    out.push(v);
    for sign in [2.0, -2.0] {
        for g in &merged {
            v = [v[0] + sign * g[0], v[1] + sign * g[1]];
            out.push(v);
        }
    }
    out.pop(); // back at the start
    if merged.len() == 1 {
        out.truncate(2);
    }
    out
}

/// Keeps the part of a convex polygon where n.p <= b (Sutherland-Hodgman, one edge).
fn clip(poly: &[[f64; 2]], n: [f64; 2], b: f64) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (k, &p) in poly.iter().enumerate() {
        let q = poly[(k + 1) % poly.len()];
        let (fp, fq) = (dot(&n, &p) - b, dot(&n, &q) - b);
        if fp <= 0.0 {
            out.push(p);
        }
        if (fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0) {
            let t = fp / (fp - fq);
            out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
    out
}

/// W cut at the required moment: the polygon {f : (f, `moment`) in W} in force space (N),
/// counter-clockwise, for a rigid platform's columns (moment row over L, `moment` likewise:
/// the centre's third entry of [`super::Required`]). Empty when the moment is beyond W or
/// rank A < 3. The bounding rectangle of W clipped by every facet's half-plane.
pub fn wrench_slice_3d(
    cols: &[[f64; 3]],
    tmin: &[f64],
    tmax: &[f64],
    moment: f64,
) -> Vec<[f64; 2]> {
    let m = cols.len();
    if tmin.len() != m || tmax.len() != m || !moment.is_finite() || !full_rank(cols) {
        return Vec::new();
    }
    let rad: Vec<f64> = (0..m).map(|i| 0.5 * (tmax[i] - tmin[i])).collect();
    let mut w0 = [0.0; 3];
    let mut ext = [0.0; 2];
    for i in 0..m {
        let mid = 0.5 * (tmin[i] + tmax[i]);
        for r in 0..3 {
            w0[r] += cols[i][r] * mid;
        }
        for r in 0..2 {
            ext[r] += cols[i][r].abs() * rad[i];
        }
    }
    let (x0, x1) = (w0[0] - ext[0], w0[0] + ext[0]);
    let (y0, y1) = (w0[1] - ext[1], w0[1] + ext[1]);
    let mut poly = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
    let n2: Vec<f64> = cols.iter().map(|a| dot(a, a)).collect();
    let zero2 = ZERO_COLUMN * ZERO_COLUMN * n2.iter().copied().fold(0.0, f64::max);
    for i in 0..m {
        for j in i + 1..m {
            let c = cross3(&cols[i], &cols[j]);
            let c2 = dot(&c, &c);
            if n2[i] <= zero2 || n2[j] <= zero2 || c2 <= TOL2 * n2[i] * n2[j] {
                continue;
            }
            let r: f64 = (0..m).map(|k| dot(&c, &cols[k]).abs() * rad[k]).sum();
            let cw = dot(&c, &w0);
            // c.x <= h_W(c) and -c.x <= h_W(-c), at x = (f, moment)
            poly = clip(&poly, [c[0], c[1]], cw + r - c[2] * moment);
            poly = clip(&poly, [-c[0], -c[1]], -cw + r + c[2] * moment);
            if poly.is_empty() {
                return poly;
            }
        }
    }
    poly
}

/// The feasible tensions of a pose with m = n + 2 actuators, in the 2-D null space of A:
/// tau = particular + basis z, and the polygon of the z whose tau lies in the bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionPolygon {
    /// Vertices z (N) of the feasible polygon, counter-clockwise; empty when no tau in the
    /// bounds holds the load.
    pub vertices: Vec<[f64; 2]>,
    /// Row i: the i-th entries of the two orthonormal null-space vectors of A.
    pub basis: Vec<[f64; 2]>,
    /// The tau of minimum norm with A tau = w, bounds ignored (A^T (A A^T)^-1 w), N.
    pub particular: Vec<f64>,
}

impl TensionPolygon {
    /// The null-space coordinates z of a tau with A tau = w (e.g. [`super::tensions`]):
    /// z = basis^T (tau - particular).
    pub fn coordinates(&self, tau: &[f64]) -> [f64; 2] {
        let mut z = [0.0; 2];
        for ((b, t), p) in self.basis.iter().zip(tau).zip(&self.particular) {
            z[0] += b[0] * (t - p);
            z[1] += b[1] * (t - p);
        }
        z
    }

    /// The tensions at null-space coordinates z: particular + basis z.
    pub fn tensions_at(&self, z: [f64; 2]) -> Vec<f64> {
        self.basis
            .iter()
            .zip(&self.particular)
            .map(|(b, p)| p + b[0] * z[0] + b[1] * z[1])
            .collect()
    }
}

/// The feasible tension polygon for m = N + 2 actuators and required wrench `w` (-load): a
/// bounding square of radius |particular| + |tau|_max clipped by the 2m half-planes
/// tau_min_i <= particular_i + basis_i.z <= tau_max_i. `None` unless m = N + 2 and rank A = N.
/// The tensions of minimum norm are the polygon's point nearest the origin (|tau|^2 =
/// |particular|^2 + |z|^2).
pub fn tension_polygon<const N: usize>(
    cols: &[[f64; N]],
    tmin: &[f64],
    tmax: &[f64],
    w: [f64; N],
) -> Option<TensionPolygon> {
    let m = cols.len();
    if m != N + 2 || tmin.len() != m || tmax.len() != m || !full_rank(cols) {
        return None;
    }
    let g: [[f64; N]; N] = std::array::from_fn(|r| {
        std::array::from_fn(|c| (0..m).map(|i| cols[i][r] * cols[i][c]).sum())
    });
    let y = solve(g, w)?;
    let particular: Vec<f64> = cols.iter().map(|a| dot(a, &y)).collect();
    let basis = null_basis(cols, g)?;
    let big = (0..m)
        .map(|i| tmin[i].abs().max(tmax[i].abs()).powi(2))
        .sum::<f64>()
        .sqrt();
    let r = big + particular.iter().map(|p| p * p).sum::<f64>().sqrt();
    let mut poly = vec![[-r, -r], [r, -r], [r, r], [-r, r]];
    for i in 0..m {
        poly = clip(&poly, basis[i], tmax[i] - particular[i]);
        poly = clip(&poly, [-basis[i][0], -basis[i][1]], particular[i] - tmin[i]);
        if poly.is_empty() {
            break;
        }
    }
    Some(TensionPolygon {
        vertices: poly,
        basis,
        particular,
    })
}

/// Two orthonormal vectors spanning the null space of A (m = N + 2), as rows: the columns of
/// the projector I - A^T (A A^T)^-1 A of largest norm, Gram-Schmidt twice.
fn null_basis<const N: usize>(cols: &[[f64; N]], g: [[f64; N]; N]) -> Option<Vec<[f64; 2]>> {
    let m = cols.len();
    // column e_k of the projector: e_k - A^T (A A^T)^-1 a_k
    let proj: Vec<Vec<f64>> = (0..m)
        .map(|k| {
            let y = solve(g, cols[k]).unwrap_or([0.0; N]);
            (0..m)
                .map(|i| f64::from(u8::from(i == k)) - dot(&cols[i], &y))
                .collect()
        })
        .collect();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let k1 = (0..m).max_by(|&p, &q| norm(&proj[p]).total_cmp(&norm(&proj[q])))?;
    let n1 = norm(&proj[k1]);
    let e1: Vec<f64> = proj[k1].iter().map(|x| x / n1).collect();
    let orth = |v: &[f64]| -> Vec<f64> {
        let mut v = v.to_vec();
        for _ in 0..2 {
            let d: f64 = v.iter().zip(&e1).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(&e1).for_each(|(a, b)| *a -= d * b);
        }
        v
    };
    let rest: Vec<Vec<f64>> = proj.iter().map(|v| orth(v)).collect();
    let k2 = (0..m).max_by(|&p, &q| norm(&rest[p]).total_cmp(&norm(&rest[q])))?;
    let n2 = norm(&rest[k2]);
    if n2.is_nan() || n2 <= 1.0e-6 {
        return None;
    }
    Some((0..m).map(|i| [e1[i], rest[k2][i] / n2]).collect())
}
