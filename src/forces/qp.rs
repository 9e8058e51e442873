//! The tension distribution of minimum 2-norm: minimise |tau|^2 subject to A tau = w and
//! tau_min <= tau <= tau_max. A strictly convex QP with n <= 3 equality rows and m <= 32
//! bounded variables, solved exactly (finitely many steps, to rounding) in two phases:
//!
//! 1. a bounded-variable simplex (Bland's rule, so it cannot cycle) finds a feasible tau by
//!    minimising the sum of n artificial residuals; a residual left above [`FEASIBILITY_TOL`]
//!    of the problem's scale means no tau in the bounds holds the load;
//! 2. a primal active-set method (Nocedal and Wright, algorithm 16.3) from that vertex: on the
//!    free set F the equality-constrained step is p_F = A_F^T mu - tau_F with
//!    (A_F A_F^T) mu = A_F tau_F; blocking bounds join the working set, and a bound whose
//!    multiplier (tau_j - a_j.mu at a lower bound, a_j.mu - tau_j at an upper one) is
//!    negative leaves it. The free columns keep rank n throughout (a blocking column lies in
//!    the span of the other free columns, since A_F p_F = 0 with p_j != 0), so the n x n
//!    system stays regular. At the end tau_F = A_F^T mu: the KKT conditions hold.

use super::{dot, full_rank};
use crate::design::limits::MAX_ACTUATORS;

/// Relative residual below which the QP's phase 1 counts the load as held; the scale is
/// sum_i |a_i|_1 max(|tau_min_i|, |tau_max_i|) + |w|_1. Loads within this band of the boundary
/// of W may be classified either way (the capacity margin is then within about the same
/// relative distance of 0).
pub const FEASIBILITY_TOL: f64 = 1.0e-10;

/// Pivots and reduced costs below this (on columns normalised to a longest length of 1) count
/// as zero in the simplex.
const EPS: f64 = 1.0e-12;

/// The tension margin (N) of `tau`: min_i min(tau_i - tau_min_i, tau_max_i - tau_i).
/// Infinity for no actuators.
pub fn tension_margin(tau: &[f64], tmin: &[f64], tmax: &[f64]) -> f64 {
    tau.iter()
        .zip(tmin.iter().zip(tmax))
        .map(|(t, (lo, hi))| (t - lo).min(hi - t))
        .fold(f64::INFINITY, f64::min)
}

/// The tensions tau (N, one per actuator) of minimum 2-norm with A tau = `w` within the bounds,
/// for the columns of A (N = 2: point platform; N = 3: rigid, moment row over L, `w` likewise).
/// `w` is the required wrench, -load. `None` when no tau in the bounds holds it, when rank A < N
/// (the pose is undefined, as for the capacity margin), or for malformed input (lengths,
/// non-finite values, tau_min >= tau_max, N not 2 or 3, more than MAX_ACTUATORS columns).
pub fn tensions<const N: usize>(
    cols: &[[f64; N]],
    tmin: &[f64],
    tmax: &[f64],
    w: [f64; N],
) -> Option<Vec<f64>> {
    let m = cols.len();
    let sane = (N == 2 || N == 3)
        && m <= MAX_ACTUATORS
        && tmin.len() == m
        && tmax.len() == m
        && w.iter().all(|v| v.is_finite())
        && (0..m).all(|i| tmin[i].is_finite() && tmax[i].is_finite() && tmin[i] < tmax[i]);
    if !sane || !full_rank(cols) {
        return None;
    }
    // normalise the columns to a longest length of 1 (tau unchanged)
    let amax = cols.iter().map(|a| dot(a, a)).fold(0.0, f64::max).sqrt();
    let a: Vec<[f64; N]> = cols.iter().map(|c| c.map(|v| v / amax)).collect();
    let w = w.map(|v| v / amax);
    let mut state = phase1(&a, tmin, tmax, w)?;
    phase2(&a, tmin, tmax, &mut state)?;
    let Phase { tau, .. } = state;
    Some((0..m).map(|i| tau[i].clamp(tmin[i], tmax[i])).collect())
}

/// Where each variable stands in the working set.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Side {
    Free,
    Lower,
    Upper,
}

struct Phase {
    tau: Vec<f64>,
    side: Vec<Side>,
}

/// Phase 1: a feasible tau with N free (basic) variables, the others at a bound.
fn phase1<const N: usize>(a: &[[f64; N]], lo: &[f64], hi: &[f64], w: [f64; N]) -> Option<Phase> {
    let m = a.len();
    let nv = m + N;
    let mut x: Vec<f64> = lo.to_vec();
    x.extend([0.0; N]);
    let mut r0 = w;
    for i in 0..m {
        for r in 0..N {
            r0[r] -= a[i][r] * lo[i];
        }
    }
    // rows of B^{-1} [A D], D = diag(sign r0); the artificials start basic at |r0|
    let mut t = vec![vec![0.0; nv]; N];
    for r in 0..N {
        let s = if r0[r] < 0.0 { -1.0 } else { 1.0 };
        for i in 0..m {
            t[r][i] = s * a[i][r];
        }
        t[r][m + r] = 1.0;
        x[m + r] = r0[r].abs();
    }
    let mut basis: [usize; N] = std::array::from_fn(|r| m + r);
    let bound = |j: usize| {
        if j < m {
            (lo[j], hi[j])
        } else {
            (0.0, f64::INFINITY)
        }
    };
    let cap = 50 * (nv + 1) * (nv + 1);
    for _ in 0..cap {
        let Some((j, dir)) = entering(&t, &x, &basis, m, lo) else {
            break;
        };
        // ratio test, Bland's rule on ties (smallest leaving index)
        let (mut step, mut leave) = (hi[j] - lo[j], None::<usize>);
        for r in 0..N {
            let g = -dir * t[r][j];
            let b = basis[r];
            let (bl, bh) = bound(b);
            let lim = if g < -EPS {
                (x[b] - bl) / -g
            } else if g > EPS {
                (bh - x[b]) / g
            } else {
                continue;
            };
            let lim = lim.max(0.0);
            let better = match leave {
                _ if lim < step => true,
                Some(q) => lim == step && b < basis[q],
                None => false,
            };
            if better {
                (step, leave) = (lim, Some(r));
            }
        }
        for r in 0..N {
            x[basis[r]] -= dir * t[r][j] * step;
        }
        x[j] += dir * step;
        match leave {
            None => x[j] = if dir > 0.0 { hi[j] } else { lo[j] },
            Some(r) => {
                let b = basis[r];
                let (bl, bh) = bound(b);
                x[b] = if dir * t[r][j] > 0.0 { bl } else { bh };
                pivot(&mut t, r, j);
                basis[r] = j;
            }
        }
    }
    let residual: f64 = basis.iter().filter(|&&b| b >= m).map(|&b| x[b]).sum();
    let scale = (0..m)
        .map(|i| a[i].iter().map(|v| v.abs()).sum::<f64>() * lo[i].abs().max(hi[i].abs()))
        .sum::<f64>()
        + w.iter().map(|v| v.abs()).sum::<f64>();
    if residual > FEASIBILITY_TOL * scale.max(f64::MIN_POSITIVE) {
        return None;
    }
    finish_phase1(a, lo, hi, w, t, x, basis)
}

/// The entering variable of the simplex (smallest index with an improving reduced cost) and
/// its direction; artificials never re-enter.
fn entering<const N: usize>(
    t: &[Vec<f64>],
    x: &[f64],
    basis: &[usize; N],
    m: usize,
    lo: &[f64],
) -> Option<(usize, f64)> {
    (0..m).filter(|j| !basis.contains(j)).find_map(|j| {
        // phase-1 cost: 1 on the artificials, 0 on tau
        let d: f64 = -(0..N)
            .filter(|&r| basis[r] >= m)
            .map(|r| t[r][j])
            .sum::<f64>();
        let at_lower = x[j] == lo[j];
        if at_lower && d < -EPS {
            Some((j, 1.0))
        } else if !at_lower && d > EPS {
            Some((j, -1.0))
        } else {
            None
        }
    })
}

fn pivot(t: &mut [Vec<f64>], r: usize, j: usize) {
    let p = t[r][j];
    for v in t[r].iter_mut() {
        *v /= p;
    }
    let row = t[r].clone();
    for (q, tq) in t.iter_mut().enumerate() {
        let f = tq[j];
        if q != r && f != 0.0 {
            for (v, rv) in tq.iter_mut().zip(&row) {
                *v -= f * rv;
            }
        }
    }
}

/// Drives the artificials left in the basis (at zero) out, then recomputes the basic tensions
/// from B tau_B = w - A_N tau_N.
fn finish_phase1<const N: usize>(
    a: &[[f64; N]],
    lo: &[f64],
    hi: &[f64],
    w: [f64; N],
    mut t: Vec<Vec<f64>>,
    x: Vec<f64>,
    mut basis: [usize; N],
) -> Option<Phase> {
    let m = a.len();
    for r in 0..N {
        if basis[r] < m {
            continue;
        }
        let j = (0..m)
            .filter(|j| !basis.contains(j))
            .max_by(|&p, &q| t[r][p].abs().total_cmp(&t[r][q].abs()))?;
        if t[r][j].abs() <= EPS {
            return None; // a redundant row: rank A < N to rounding
        }
        pivot(&mut t, r, j);
        basis[r] = j;
    }
    let mut side: Vec<Side> = (0..m)
        .map(|i| {
            if x[i] == lo[i] {
                Side::Lower
            } else {
                Side::Upper
            }
        })
        .collect();
    let mut tau = x[..m].to_vec();
    let mut rhs = w;
    for i in 0..m {
        if !basis.contains(&i) {
            for r in 0..N {
                rhs[r] -= a[i][r] * tau[i];
            }
        }
    }
    let b: [[f64; N]; N] = std::array::from_fn(|r| std::array::from_fn(|c| a[basis[c]][r]));
    let xb = solve(b, rhs)?;
    for (c, &i) in basis.iter().enumerate() {
        tau[i] = xb[c].clamp(lo[i], hi[i]);
        side[i] = Side::Free;
    }
    Some(Phase { tau, side })
}

/// Phase 2: the primal active-set method from a feasible tau.
fn phase2<const N: usize>(a: &[[f64; N]], lo: &[f64], hi: &[f64], s: &mut Phase) -> Option<()> {
    let m = a.len();
    let scale = (0..m)
        .map(|i| lo[i].abs().max(hi[i].abs()))
        .fold(0.0, f64::max);
    let tol = 1.0e-11 * scale.max(f64::MIN_POSITIVE);
    let mut p = vec![0.0; m];
    for _ in 0..20 * (m + N) + 100 {
        let mut g = [[0.0; N]; N];
        let mut rhs = [0.0; N];
        for i in (0..m).filter(|&i| s.side[i] == Side::Free) {
            for r in 0..N {
                rhs[r] += a[i][r] * s.tau[i];
                for c in 0..N {
                    g[r][c] += a[i][r] * a[i][c];
                }
            }
        }
        let mu = solve(g, rhs)?;
        let mut pmax = 0.0f64;
        for i in 0..m {
            p[i] = if s.side[i] == Side::Free {
                dot(&a[i], &mu) - s.tau[i]
            } else {
                0.0
            };
            pmax = pmax.max(p[i].abs());
        }
        if pmax <= tol {
            // multipliers of the bounds in the working set; release the most negative
            let release = (0..m)
                .filter_map(|j| match s.side[j] {
                    Side::Free => None,
                    Side::Lower => Some((j, s.tau[j] - dot(&a[j], &mu))),
                    Side::Upper => Some((j, dot(&a[j], &mu) - s.tau[j])),
                })
                .filter(|&(_, nu)| nu < -tol)
                .min_by(|x, y| x.1.total_cmp(&y.1));
            match release {
                None => return Some(()),
                Some((j, _)) => s.side[j] = Side::Free,
            }
            continue;
        }
        let (mut alpha, mut block) = (1.0, None);
        for i in (0..m).filter(|&i| s.side[i] == Side::Free) {
            let lim = if p[i] < 0.0 {
                (lo[i] - s.tau[i]) / p[i]
            } else if p[i] > 0.0 {
                (hi[i] - s.tau[i]) / p[i]
            } else {
                continue;
            };
            if lim < alpha {
                (alpha, block) = (lim.max(0.0), Some(i));
            }
        }
        for (t, pi) in s.tau.iter_mut().zip(&p) {
            *t += alpha * pi;
        }
        if let Some(b) = block {
            (s.tau[b], s.side[b]) = if p[b] < 0.0 {
                (lo[b], Side::Lower)
            } else {
                (hi[b], Side::Upper)
            };
        }
    }
    debug_assert!(false, "active-set QP did not terminate");
    Some(())
}

/// Solves the N x N system g x = b by Gaussian elimination with partial pivoting; `None` when
/// a pivot is negligible against the matrix's largest entry.
#[allow(clippy::needless_range_loop)] // the textbook elimination reads best with indices
pub(crate) fn solve<const N: usize>(mut g: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    let big = g.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    for c in 0..N {
        let p = (c..N).max_by(|&x, &y| g[x][c].abs().total_cmp(&g[y][c].abs()))?;
        if g[p][c].is_nan() || g[p][c].abs() <= 1.0e-14 * big {
            return None;
        }
        g.swap(c, p);
        b.swap(c, p);
        for r in c + 1..N {
            let f = g[r][c] / g[c][c];
            for k in c..N {
                g[r][k] -= f * g[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for c in (0..N).rev() {
        let mut v = b[c];
        for k in c + 1..N {
            v -= g[c][k] * x[k];
        }
        x[c] = v / g[c][c];
    }
    Some(x)
}
