//! The design file's `trajectory` section (issue 16): its types ([`Trajectory`], [`Waypoint`],
//! [`Interpolation`]), caps and checks ([`validate`], called by [`crate::Design::validate`]).
//! Part of the file format, below the motion that runs it ([`crate::motion`], which re-exports
//! all of it), so that the design does not import the motion that imports the design.

use super::{Platform, limits};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Most samples a path may have.
pub const MAX_SAMPLES: usize = 1_000_000;
/// Most waypoints a trajectory may have.
pub const MAX_POINTS: usize = 10_000;
/// Largest |t| of a waypoint, seconds (about 30 years).
pub const MAX_TIME: f64 = 1.0e9;
/// Shortest segment, seconds (a quintic's coefficients grow as 1 / T^5).
pub const MIN_SEGMENT: f64 = 1.0e-6;
/// Largest velocity or acceleration component of a waypoint (m/s, rad/s, m/s^2, rad/s^2).
pub const MAX_RATE: f64 = 1.0e6;
/// Largest |phi| of a waypoint, radians (as the workspace's phi).
pub const MAX_ANGLE: f64 = 1.0e3;

/// How each coordinate is interpolated between two waypoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// A straight line from the positions: constant velocity on each segment, no
    /// acceleration (the velocity jumps at the waypoints).
    Linear,
    /// A cubic from the positions and velocities at both ends.
    Cubic,
    /// A quintic from the positions, velocities and accelerations at both ends.
    Quintic,
}

/// One waypoint of a [`Trajectory`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// The time, seconds.
    pub t: f64,
    /// [x, y] (point platform) or [x, y, phi] (rigid), metres and radians.
    pub pose: Vec<f64>,
    /// The velocity there (same length as the pose); default zero. Not for `linear`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// The acceleration there (same length as the pose); default zero. Only for `quintic`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<Vec<f64>>,
}

/// The design file's `trajectory` section: waypoints, their interpolation, the time step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trajectory {
    /// `linear`, `cubic` or `quintic`.
    pub interpolation: Interpolation,
    /// The time between samples, seconds (> 0; at most [`MAX_SAMPLES`] samples).
    pub time_step: f64,
    /// At least two waypoints, strictly increasing in t.
    pub points: Vec<Waypoint>,
}

/// Checks a trajectory for a platform: the first problem found, with its field and a remedy.
pub fn validate(t: &Trajectory, platform: Platform) -> Result<()> {
    let p = &t.points;
    if p.len() < 2 {
        return Err(Error::field(
            "trajectory.points",
            format!(
                "has {} point{}: give at least two (a start and an end)",
                p.len(),
                if p.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    if p.len() > MAX_POINTS {
        return Err(Error::field(
            "trajectory.points",
            format!(
                "has {} points, more than the cap of {MAX_POINTS}: use fewer",
                p.len()
            ),
        ));
    }
    for (i, w) in p.iter().enumerate() {
        validate_point(t.interpolation, i, w, platform)?;
        if i > 0 && w.t <= p[i - 1].t {
            return Err(Error::field(
                format!("trajectory.points[{i}].t"),
                format!(
                    "{} s is not after the previous point's {} s: give strictly increasing times",
                    w.t,
                    p[i - 1].t
                ),
            ));
        }
        if i > 0 && w.t - p[i - 1].t < MIN_SEGMENT {
            return Err(Error::field(
                format!("trajectory.points[{i}].t"),
                format!(
                    "{} s is only {:e} s after the previous point: give points at least \
                     {MIN_SEGMENT:e} s apart",
                    w.t,
                    w.t - p[i - 1].t
                ),
            ));
        }
    }
    validate_time_step(t, t.time_step, "trajectory.time_step")
}

/// Checks that `dt` is a usable time step for `t` (positive, at most [`MAX_SAMPLES`]
/// samples); `field` names it in the message (`trajectory.time_step`, or `--dt`).
pub fn validate_time_step(t: &Trajectory, dt: f64, field: &str) -> Result<()> {
    if !dt.is_finite() || dt <= 0.0 {
        return Err(Error::field(
            field,
            format!("is {dt}: give a positive time step in seconds"),
        ));
    }
    let (t0, t1) = match (t.points.first(), t.points.last()) {
        (Some(a), Some(b)) => (a.t, b.t),
        _ => return Ok(()),
    };
    let steps = ((t1 - t0) / dt).ceil();
    if steps.is_nan() || steps >= MAX_SAMPLES as f64 {
        return Err(Error::field(
            field,
            format!(
                "{dt} s over the path's {} s gives {:.0} samples, more than the cap of \
                 {MAX_SAMPLES}: use a time step of at least {:e} s",
                t1 - t0,
                steps + 1.0,
                (t1 - t0) / (MAX_SAMPLES as f64 - 1.0)
            ),
        ));
    }
    Ok(())
}

fn validate_point(kind: Interpolation, i: usize, w: &Waypoint, platform: Platform) -> Result<()> {
    let at = |f: &str| format!("trajectory.points[{i}].{f}");
    if !w.t.is_finite() || w.t.abs() > MAX_TIME {
        return Err(Error::field(
            at("t"),
            format!("is not a usable time: give seconds within {MAX_TIME:e}"),
        ));
    }
    let n = platform.dof();
    let shape = |f: &str, len: usize| {
        let what = match platform {
            Platform::Point => "a point platform's pose is [x, y]",
            Platform::Rigid => "a rigid platform's pose is [x, y, phi]",
        };
        Error::field(at(f), format!("has {len} numbers but {what}: give {n}"))
    };
    if w.pose.len() != n {
        return Err(shape("pose", w.pose.len()));
    }
    for (a, &v) in w.pose.iter().enumerate() {
        let ok = if a < 2 {
            v.is_finite() && v.abs() <= limits::MAX_COORDINATE
        } else {
            v.is_finite() && v.abs() <= MAX_ANGLE
        };
        if !ok {
            return Err(Error::field(
                format!("trajectory.points[{i}].pose[{a}]"),
                "is not a usable coordinate: give metres (phi in radians) within 1e6",
            ));
        }
    }
    let rates = [
        ("velocity", &w.velocity, kind == Interpolation::Linear),
        (
            "acceleration",
            &w.acceleration,
            kind != Interpolation::Quintic,
        ),
    ];
    for (name, v, refused) in rates {
        let Some(v) = v else { continue };
        if refused {
            let (takes, other) = match kind {
                Interpolation::Linear => ("positions only", "cubic or quintic"),
                _ => ("positions and velocities only", "quintic"),
            };
            return Err(Error::field(
                at(name),
                format!(
                    "a {} path takes {takes}: remove it, or set trajectory.interpolation to \
                     {other}",
                    match kind {
                        Interpolation::Linear => "linear",
                        _ => "cubic",
                    }
                ),
            ));
        }
        if v.len() != n {
            return Err(shape(name, v.len()));
        }
        if let Some(a) = v.iter().position(|x| !x.is_finite() || x.abs() > MAX_RATE) {
            return Err(Error::field(
                format!("trajectory.points[{i}].{name}[{a}]"),
                format!("is not a usable number: give SI units within {MAX_RATE:e}"),
            ));
        }
    }
    Ok(())
}
