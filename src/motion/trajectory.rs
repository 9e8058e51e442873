//! The interpolation of a [`Trajectory`]: on each segment [t_s, t_{s+1}], of duration T, each
//! coordinate is a polynomial in tau = t - t_s, as CASPR builds its joint trajectories:
//!
//! - linear: p0 + h tau / T (h = p1 - p0);
//! - cubic (p, v at both ends): p0 + v0 tau + (3h - (2 v0 + v1) T) tau^2 / T^2
//!   + (-2h + (v0 + v1) T) tau^3 / T^3;
//! - quintic (p, v, a at both ends): p0 + v0 tau + a0 tau^2 / 2
//!   + (20h - (8 v1 + 12 v0) T - (3 a0 - a1) T^2) tau^3 / (2 T^3)
//!   + (-30h + (14 v1 + 16 v0) T + (3 a0 - 2 a1) T^2) tau^4 / (2 T^4)
//!   + (12h - 6 (v1 + v0) T + (a1 - a0) T^2) tau^5 / (2 T^5).
//!
//! Velocities and accelerations not given are zero (rest at the waypoint). A time on an
//! interior waypoint belongs to the segment that starts there; a time past the end, to the
//! last segment (it is the last point at t_end).

use super::{Interpolation, MAX_SAMPLES, Trajectory};

/// Pose, velocity and acceleration of the platform at one time: [x, y, phi] (m, rad) and their
/// first and second derivatives; phi and its derivatives are 0 for a point platform.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// [x, y, phi].
    pub pose: [f64; 3],
    /// [vx, vy, omega].
    pub velocity: [f64; 3],
    /// [ax, ay, alpha].
    pub acceleration: [f64; 3],
}

/// One segment: its start time and, per coordinate, the coefficients c_0..c_5 of the
/// polynomial in tau = t - t_start.
#[derive(Debug, Clone, Copy)]
struct Segment {
    start: f64,
    c: [[f64; 6]; 3],
}

/// The polynomials of a trajectory (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct Interpolated {
    segments: Vec<Segment>,
    end: f64,
}

/// The coefficients of one coordinate on a segment of duration `T` from (p0, v0, a0) to
/// (p1, v1, a1).
fn coefficients(
    kind: Interpolation,
    big_t: f64,
    [p0, v0, a0]: [f64; 3],
    [p1, v1, a1]: [f64; 3],
) -> [f64; 6] {
    let h = p1 - p0;
    let t = big_t;
    match kind {
        Interpolation::Linear => [p0, h / t, 0.0, 0.0, 0.0, 0.0],
        Interpolation::Cubic => [
            p0,
            v0,
            (3.0 * h - (2.0 * v0 + v1) * t) / (t * t),
            (-2.0 * h + (v0 + v1) * t) / (t * t * t),
            0.0,
            0.0,
        ],
        Interpolation::Quintic => {
            let (t2, t3) = (t * t, t * t * t);
            [
                p0,
                v0,
                0.5 * a0,
                (20.0 * h - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t2) / (2.0 * t3),
                (-30.0 * h + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t2)
                    / (2.0 * t3 * t),
                (12.0 * h - 6.0 * (v1 + v0) * t + (a1 - a0) * t2) / (2.0 * t3 * t2),
            ]
        }
    }
}

impl Interpolated {
    /// The polynomials of a validated trajectory (see [`super::validate`]).
    pub fn new(tr: &Trajectory) -> Interpolated {
        let p = &tr.points;
        let coord = |w: &super::Waypoint, a: usize| {
            let get = |v: &Option<Vec<f64>>| v.as_ref().and_then(|v| v.get(a)).copied();
            [
                w.pose.get(a).copied().unwrap_or(0.0),
                get(&w.velocity).unwrap_or(0.0),
                get(&w.acceleration).unwrap_or(0.0),
            ]
        };
        let segments = p
            .windows(2)
            .map(|w| {
                let big_t = w[1].t - w[0].t;
                Segment {
                    start: w[0].t,
                    c: std::array::from_fn(|a| {
                        coefficients(tr.interpolation, big_t, coord(&w[0], a), coord(&w[1], a))
                    }),
                }
            })
            .collect();
        Interpolated {
            segments,
            end: p.last().map_or(0.0, |w| w.t),
        }
    }

    /// The first waypoint's time.
    pub fn start(&self) -> f64 {
        self.segments.first().map_or(self.end, |s| s.start)
    }

    /// The last waypoint's time.
    pub fn end(&self) -> f64 {
        self.end
    }

    /// The index of the segment `t` belongs to: the last one starting at or before `t`
    /// (the first for a time before the start).
    pub fn segment_at(&self, t: f64) -> usize {
        self.segments
            .partition_point(|s| s.start <= t)
            .saturating_sub(1)
    }

    /// Pose, velocity and acceleration at time `t`.
    pub fn state(&self, t: f64) -> State {
        let Some(seg) = self.segments.get(self.segment_at(t)) else {
            return State::default();
        };
        let tau = t - seg.start;
        let mut s = State::default();
        for (a, c) in seg.c.iter().enumerate() {
            s.pose[a] =
                c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
            s.velocity[a] = c[1]
                + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
            s.acceleration[a] =
                2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        }
        s
    }
}

/// The sample times of a path from `t0` to `t_end` with step `dt`: t_i = t0 + i dt for every
/// t_i < t_end, then t_end itself; at most [`MAX_SAMPLES`] (the caller validated the step,
/// [`super::validate_time_step`]). Times that round onto the previous one are skipped.
pub fn sample_times(t0: f64, t_end: f64, dt: f64) -> Vec<f64> {
    let mut out = Vec::new();
    if dt.is_nan() || dt <= 0.0 || t_end.is_nan() || t_end < t0 {
        return vec![t0];
    }
    let mut i = 0usize;
    while out.len() + 1 < MAX_SAMPLES {
        let t = t0 + i as f64 * dt;
        if t >= t_end {
            break;
        }
        if out.last().is_none_or(|&l| t > l) {
            out.push(t);
        }
        i += 1;
    }
    out.push(t_end);
    out
}
