//! The certificate: a proven lower bound of the certified quantity (the capacity margin, or
//! the wrench-closure margin) over the whole continuous region, by best-first branch and
//! bound over boxes of poses with a Lipschitz bound ([`certify`]).
//!
//! # The bound on one box
//!
//! Let the box have centre p0 = (x0, y0, phi0) and half-widths (hx, hy, hphi). For cable j
//! with d_j(p) = a_j - p - R(phi) b_j:
//!
//! 1. |d_j(p) - d_j(p0)| <= D_j = sqrt(hx^2 + hy^2) + |b_j| hphi (a rotation by hphi moves R b
//!    along a chord shorter than the arc |b_j| hphi). If D_j >= |d_j(p0)| the box may hold a
//!    zero-length cable and is split.
//! 2. The unit vector turns by an angle theta_j with sin theta_j <= s_j = D_j / |d_j(p0)|, so
//!    |u_j(p) - u_j(p0)| <= du_j = sqrt(2 (1 - sqrt(1 - s_j^2))) (the chord of that angle).
//! 3. The moment entry (R b_j x u_j) / L moves by at most (|b_j| hphi + |b_j| du_j) / L, so the
//!    cable's entry of A moves by e_j = sqrt(du_j^2 + dm_j^2), and column i by
//!    eps_i <= sum over its cables of e_j.
//!
//! **Capacity margin.** For any unit c, h_W(c) = sum_i max(c.a_i tau_min_i, c.a_i tau_max_i),
//! and x -> max(x tau_min, x tau_max) is Lipschitz with constant t_i = max(|tau_min_i|,
//! |tau_max_i|); so g(A) = min over all unit c of h_W(c) - h_B(c) moves by at most
//! E = sum_i eps_i t_i + |dw|, where |dw| <= |at| |f| hphi / L is how far the required box's
//! centre moves with phi (rigid platforms). The facet normals need no separate treatment:
//! g is a minimum over *all* directions, and (i) the hyperplane-shifting margin s(A), a
//! minimum over the facet normals only, is never below g; (ii) when s(A) >= 0 the box B lies
//! in W and s(A) = g(A) (B + r ball lies in W exactly when it lies in every facet's
//! half-space, and exactly when h_B + r <= h_W in every direction). Hence, if s(A(p0)) >= 0,
//! for every pose p of the box s(A(p)) >= g(A(p)) >= g(A(p0)) - E = s(A(p0)) - E.
//!
//! **Wrench-closure margin.** Column i turns by at most asin(eps_i / |a_i(p0)|) (split when
//! eps_i >= |a_i(p0)|), and the margin moves by at most twice the largest turn
//! ([`super::wcw`]); the value at p0 is exact when it is positive.
//!
//! A box whose centre has a negative (or undefined) value is **failed**: the requirement does
//! not hold at that pose. A box whose bound is still negative when the work runs out (or
//! that is too small to split) is **undecided**. A small slack (1e-10 of the problem's force
//! scale, 1e-12 rad) covers rounding and the tolerances of [`crate::forces`] (columns shorter
//! than 1e-12 of the longest are skipped; for n = 3 pairs within 1e-9 of parallel are).

use super::eval::{Cand, Geometry, Problem};
use crate::design::limits::MAX_ACTUATORS;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Most boxes a certificate lists in `failed`.
pub const MAX_LISTED: usize = 2000;

/// The outcome of [`certify`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// Every box of the region proved (bound >= 0, no failed or undecided box).
    pub certified: bool,
    /// A proven lower bound of the quantity over the whole region; `None` when a box failed
    /// (no bound is claimed then) or one could not be bounded.
    pub lower_bound: Option<f64>,
    /// The smallest value met at a box centre (an upper bound of the true minimum).
    pub sampled_min: f64,
    /// Boxes proved.
    pub boxes_proved: usize,
    /// Boxes whose centre violates the requirement.
    pub boxes_failed: usize,
    /// Boxes neither proved nor failed.
    pub boxes_undecided: usize,
    /// The failed then the undecided boxes, [x0, x1, y0, y1] (and phi0, phi1 for a rigid
    /// platform), at most [`MAX_LISTED`].
    pub failed: Vec<Vec<f64>>,
    /// Box centres evaluated.
    pub evaluated: usize,
}

/// [lo, hi] per coordinate x, y, phi.
type Ranges = [[f64; 2]; 3];

/// A box of poses: [lo, hi] per coordinate x, y, phi.
#[derive(Debug, Clone, Copy)]
struct PoseBox {
    r: [[f64; 2]; 3],
    bound: f64,
}

impl PartialEq for PoseBox {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for PoseBox {}
impl PartialOrd for PoseBox {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for PoseBox {
    /// The lowest bound first out of the max-heap; ties by position, for determinism.
    fn cmp(&self, o: &Self) -> Ordering {
        o.bound
            .total_cmp(&self.bound)
            .then_with(|| o.r[0][0].total_cmp(&self.r[0][0]))
            .then_with(|| o.r[1][0].total_cmp(&self.r[1][0]))
            .then_with(|| o.r[2][0].total_cmp(&self.r[2][0]))
    }
}

/// What one box gives: its centre's value and its proven bound (-inf when none).
#[allow(clippy::needless_range_loop)]
fn bound_box(p: &Problem, g: &Geometry, c: &Cand, r: &[[f64; 2]; 3]) -> (f64, f64) {
    let mid = |q: usize| 0.5 * (r[q][0] + r[q][1]);
    let half = |q: usize| 0.5 * (r[q][1] - r[q][0]);
    let (x0, y0, f0) = (mid(0), mid(1), mid(2));
    let value = p.pose(g, c, [x0, y0, f0]).certified;
    if value.is_nan() || value < 0.0 {
        return (value, f64::NEG_INFINITY);
    }
    let (hx, hy, hf) = (half(0), half(1), if p.dof == 3 { half(2) } else { 0.0 });
    let dp = hx.hypot(hy);
    let (s, co) = f0.sin_cos();
    let mut e = [0.0f64; crate::design::limits::MAX_CABLES];
    for j in 0..p.k {
        let b = g.platform[j];
        let nb = if p.dof == 3 { b[0].hypot(b[1]) } else { 0.0 };
        let (rbx, rby) = if p.dof == 3 {
            (co * b[0] - s * b[1], s * b[0] + co * b[1])
        } else {
            (0.0, 0.0)
        };
        let d0 = (g.anchors[j][0] - x0 - rbx).hypot(g.anchors[j][1] - y0 - rby);
        let dj = dp + nb * hf;
        let sj = dj / d0;
        if sj.is_nan() || sj >= 1.0 {
            return (value, f64::NEG_INFINITY);
        }
        let du = (2.0 * (1.0 - (1.0 - sj * sj).sqrt())).sqrt();
        let dm = nb * (hf + du) * p.inv_l;
        e[j] = du.hypot(dm);
    }
    let mut cols = [[0.0f64; 3]; MAX_ACTUATORS];
    p.columns(g, c, x0, y0, f0, &mut cols);
    let m = c.m();
    let eps: Vec<f64> = c
        .drive
        .iter()
        .map(|cab| cab.iter().map(|&j| e[j]).sum::<f64>() * (1.0 + 1e-12))
        .collect();
    let norm = |a: &[f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    match (&c.spec, p.objective != super::spec::Objective::Wcw) {
        (Some(spec), true) => {
            let mut lip = 0.0;
            let mut scale = 1e-300f64;
            for i in 0..m {
                let t = spec.tmin[i].abs().max(spec.tmax[i].abs());
                lip += eps[i] * t;
                scale += norm(&cols[i]) * t;
            }
            let req = spec.required(f0);
            scale += req
                .centre
                .iter()
                .chain(&req.half)
                .map(|v| v.abs())
                .sum::<f64>();
            if p.dof == 3 {
                lip += p.arm_force * hf * p.inv_l;
            }
            (value, value - lip - 1e-10 * scale)
        }
        _ => {
            let mut turn = 0.0f64;
            for i in 0..m {
                let n = norm(&cols[i]);
                if eps[i].is_nan() || eps[i] >= n {
                    return (value, f64::NEG_INFINITY);
                }
                turn = turn.max((eps[i] / n).asin());
            }
            (value, value - 2.0 * turn - 1e-12)
        }
    }
}

/// Splits a box in two across its widest side (phi measured by the platform's largest |b_j|
/// plus 1e-3 m, so that an orientation range is split too).
fn split(p: &Problem, g: &Geometry, r: &Ranges) -> Option<(Ranges, Ranges)> {
    let arm = g
        .platform
        .iter()
        .map(|b| b[0].hypot(b[1]))
        .fold(1e-3, f64::max);
    let w = |q: usize| {
        let span = r[q][1] - r[q][0];
        if q == 2 {
            if p.dof == 3 { span * arm } else { 0.0 }
        } else {
            span
        }
    };
    let q = (0..3).max_by(|&a, &b| w(a).total_cmp(&w(b)).then(b.cmp(&a)))?;
    let midv = 0.5 * (r[q][0] + r[q][1]);
    if !(midv > r[q][0] && midv < r[q][1]) {
        return None; // too small to split in floating point
    }
    let (mut a, mut b) = (*r, *r);
    a[q][1] = midv;
    b[q][0] = midv;
    Some((a, b))
}

/// The boxes of a run of [`certify`].
struct State {
    heap: BinaryHeap<PoseBox>,
    failed: Vec<[[f64; 2]; 3]>,
    upper: f64,
    evaluated: usize,
}

impl State {
    /// Bounds box `r` and files it: failed, or into the heap.
    fn add(&mut self, p: &Problem, g: &Geometry, c: &Cand, r: [[f64; 2]; 3]) {
        let (value, bound) = bound_box(p, g, c, &r);
        self.evaluated += 1;
        let v = if value.is_nan() {
            f64::NEG_INFINITY
        } else {
            value
        };
        self.upper = self.upper.min(v);
        if v < 0.0 {
            self.failed.push(r);
        } else {
            self.heap.push(PoseBox { r, bound });
        }
    }
}

/// A box as listed: [x0, x1, y0, y1(, phi0, phi1)].
fn listed(p: &Problem, r: &[[f64; 2]; 3]) -> Vec<f64> {
    let mut v = vec![r[0][0], r[0][1], r[1][0], r[1][1]];
    if p.dof == 3 {
        v.extend([r[2][0], r[2][1]]);
    }
    v
}

/// Certifies a design over the region of `p`: at most `max_boxes` box centres, splitting the
/// box of lowest bound until it is within `rel_gap` (relative) of the smallest value met, or
/// (when a box has failed) until every remaining box is proved.
pub fn certify(p: &Problem, g: &Geometry, c: &Cand, max_boxes: usize, rel_gap: f64) -> Certificate {
    let mut st = State {
        heap: BinaryHeap::new(),
        failed: Vec::new(),
        upper: f64::INFINITY,
        evaluated: 0,
    };
    let mut stuck = Vec::new();
    st.add(p, g, c, p.region);
    while let Some(top) = st.heap.peek().copied() {
        let target = if st.failed.is_empty() {
            st.upper - rel_gap * st.upper.abs() - 1e-12
        } else {
            0.0
        };
        if top.bound >= target || st.evaluated + 2 > max_boxes {
            break;
        }
        st.heap.pop();
        match split(p, g, &top.r) {
            Some((a, b)) => {
                st.add(p, g, c, a);
                st.add(p, g, c, b);
            }
            None => stuck.push(top),
        }
    }
    let State {
        heap,
        failed,
        upper,
        evaluated,
    } = st;
    let leaves: Vec<PoseBox> = heap.into_iter().chain(stuck).collect();
    let (proved, undecided): (Vec<PoseBox>, Vec<PoseBox>) =
        leaves.iter().partition(|b| b.bound >= 0.0);
    let low = leaves.iter().map(|b| b.bound).fold(f64::INFINITY, f64::min);
    let lower_bound = (failed.is_empty() && low.is_finite()).then_some(low);
    let mut listed_boxes: Vec<Vec<f64>> = failed.iter().map(|r| listed(p, r)).collect();
    listed_boxes.extend(undecided.iter().map(|b| listed(p, &b.r)));
    listed_boxes.truncate(MAX_LISTED);
    Certificate {
        certified: failed.is_empty() && undecided.is_empty(),
        lower_bound,
        sampled_min: upper,
        boxes_proved: proved.len(),
        boxes_failed: failed.len(),
        boxes_undecided: undecided.len(),
        failed: listed_boxes,
        evaluated,
    }
}
