//! Motion (issue 16): a path of the platform over time, and along it what every winch reels,
//! how fast, with which tensions, and where the path leaves the feasible workspace.
//!
//! The design file's top-level `trajectory` section ([`Trajectory`]) gives waypoints
//! {t, pose, velocity?, acceleration?} and an [`Interpolation`] (CASPR's convention: each
//! coordinate is a polynomial of its own on each segment, linear from the positions, cubic from
//! positions and velocities at both ends, quintic from positions, velocities and
//! accelerations); `forces.mass` and `forces.gravity` ([`crate::design::Mass`]) make the
//! required wrench the platform's inertia and weight
//! ([`crate::forces::ForceSpec::required_moving`]).
//!
//! - [`Interpolated`]: the polynomials, and the [`State`] (pose, velocity, acceleration) at
//!   any time; [`sample_times`]: the samples t_i = t_0 + i dt for every t_i < t_end, then
//!   t_end; [`validate`]: the section's checks (called by [`crate::Design::validate`]).
//! - [`Motion`]: a design compiled for a path; [`Motion::sample`] evaluates one time into a
//!   [`Sample`] held in a [`Scratchpad`] (no allocation but the tensions' QP), and
//!   [`Motion::run`] the whole path into a [`Path`] with its [`Summary`] and its infeasible
//!   intervals, each boundary located by bisection to [`BOUNDARY_TOL`] of the duration.
//!
//! Pure maths, native and wasm32.

mod csv;
mod path;
mod summary;
mod trajectory;

pub use crate::design::trajectory::{
    Interpolation, MAX_ANGLE, MAX_POINTS, MAX_RATE, MAX_SAMPLES, MAX_TIME, MIN_SEGMENT, Trajectory,
    Waypoint, validate, validate_time_step,
};
pub use path::{BOUNDARY_TOL, Motion, Path, Sample, Scratchpad};
pub use summary::{ActuatorSummary, ColumnSummary, Summary};
pub use trajectory::{Interpolated, State, sample_times};
