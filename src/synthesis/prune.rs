//! Cheap necessary conditions that discard a C before any evaluation ([`hopeless`]).
//!
//! At the centre p0 of the region, every cable's unit vector lies in the arc of directions of
//! the box {a - p0 - R(phi) b}: anchors a in their box, |R b| within the largest |b| of the
//! platform box (a square around it bounds R(phi) b for every phi). For a direction c (64 of
//! them around the circle) each cable's c.u_j is at most the largest c.u over its arc, so
//! c.a_i <= hi_i = the sum over the cables of actuator i. Then, whatever the anchors:
//!
//! - with forces (tau_min >= 0), h_W(c) <= sum_i max(hi_i tau_min_i, hi_i tau_max_i); if that
//!   is below h_B(c) for some c, the required box cannot lie in W at p0: no margin >= 0;
//! - for wrench closure, if hi_i <= 0 for every i, all columns lie in a closed half-plane (of
//!   the force plane: for a rigid platform the projections of columns that span R^3
//!   positively span R^2): no closure at p0.

use super::eval::{Cand, Problem};
use super::spec::Objective;
use std::f64::consts::PI;

/// Directions tested.
const DIRECTIONS: usize = 64;

/// The largest c.u over the directions u of the box `[x0, x1] x [y0, y1]` of vectors; 1 when
/// the box holds the origin (every direction).
fn max_dot(b: [[f64; 2]; 2], c: [f64; 2]) -> f64 {
    let [[x0, x1], [y0, y1]] = b;
    if x0 <= 0.0 && x1 >= 0.0 && y0 <= 0.0 && y1 >= 0.0 {
        return 1.0;
    }
    let mid = (0.5 * (y0 + y1)).atan2(0.5 * (x0 + x1));
    let rel = |x: f64, y: f64| {
        let mut a = y.atan2(x) - mid;
        while a > PI {
            a -= 2.0 * PI;
        }
        while a < -PI {
            a += 2.0 * PI;
        }
        a
    };
    let corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (x, y) in corners {
        let a = rel(x, y);
        lo = lo.min(a);
        hi = hi.max(a);
    }
    let ca = rel(c[0], c[1]);
    if ca >= lo && ca <= hi {
        return 1.0;
    }
    let dot = |a: f64| (a + mid).cos() * c[0] + (a + mid).sin() * c[1];
    dot(lo).max(dot(hi))
}

/// Whether no choice of anchors in the boxes can meet the requirement at the region's
/// centre for C `c` (see the module docs).
pub fn hopeless(p: &Problem, c: &Cand) -> bool {
    let x0 = 0.5 * (p.region[0][0] + p.region[0][1]);
    let y0 = 0.5 * (p.region[1][0] + p.region[1][1]);
    let phi0 = 0.5 * (p.region[2][0] + p.region[2][1]);
    let boxes: Vec<[[f64; 2]; 2]> = (0..p.k)
        .map(|j| {
            let (a, b) = (&p.anchors[j], &p.platform[j]);
            let r = if p.dof == 3 {
                [b.x[0], b.x[1]]
                    .iter()
                    .flat_map(|&x| [b.y[0], b.y[1]].map(|y| x.hypot(y)))
                    .fold(0.0, f64::max)
            } else {
                0.0
            };
            [
                [a.x[0] - x0 - r, a.x[1] - x0 + r],
                [a.y[0] - y0 - r, a.y[1] - y0 + r],
            ]
        })
        .collect();
    let capacity = p.objective != Objective::Wcw && c.spec.is_some();
    for t in 0..DIRECTIONS {
        let ang = 2.0 * PI * t as f64 / DIRECTIONS as f64;
        let dir = [ang.cos(), ang.sin()];
        let hi: Vec<f64> = c
            .drive
            .iter()
            .map(|cab| cab.iter().map(|&j| max_dot(boxes[j], dir)).sum())
            .collect();
        if capacity {
            let Some(s) = &c.spec else { continue };
            if s.tmin.iter().any(|&v| v < 0.0) {
                return false;
            }
            let r = s.required(phi0);
            let hw: f64 = (0..c.m())
                .map(|i| (hi[i] * s.tmin[i]).max(hi[i] * s.tmax[i]))
                .sum();
            let hb = dir[0] * r.centre[0]
                + dir[1] * r.centre[1]
                + dir[0].abs() * r.half[0]
                + dir[1].abs() * r.half[1];
            let scale: f64 = s.tmax.iter().sum::<f64>() * p.k as f64 + hb.abs();
            if hw < hb - 1e-9 * scale {
                return true;
            }
        } else if hi.iter().all(|&v| v <= 0.0) {
            return true;
        }
    }
    false
}
