//! The page's Motion panel (issue 16): the edited design's `trajectory` as waypoints typed in a
//! table, its path computed by the core ([`crate::motion::Motion::run`]) whenever the design
//! changes, a time scrubbed along it, and the overlays and plots drawn from it ([`draw`]).
//!
//! - [`MotionState`]: what a [`Session`] holds for the panel (the path computed for the last
//!   valid design, the time scrubbed, the waypoint dragged, a value typed that is not a
//!   number); [`Session::motion`] reads it as a [`MotionPart`].
//! - Editing, through the session's edit model (so undo, redo, the autosave and the share link
//!   cover it): [`MotionEdit::set_field`] (`trajectory.interpolation`,
//!   `trajectory.time_step`, `trajectory.points[i].t`, `.pose[a]`, `.velocity[a]`,
//!   `.acceleration[a]`), [`MotionEdit::add_path`], [`MotionEdit::remove_path`],
//!   [`MotionEdit::add_waypoint`], [`MotionEdit::remove_waypoint`], and the drag of a waypoint on
//!   the robot view ([`MotionEdit::grab_waypoint`], [`MotionEdit::drag_waypoint`],
//!   [`MotionEdit::release_waypoint`]). A value the core refuses is a problem at its field
//!   ([`Session::problems`]) and the design keeps the last valid path.
//! - [`MotionEdit::scrub`]: the time shown; the session's pose follows the path's, so the robot
//!   view, the inspector and the forces panel show that sample: at its phi
//!   ([`MotionPart::phi`]) and, in the forces panel, with its required wrench
//!   ([`MotionPart::wrench`]: inertia and gravity).
//! - [`PAGE_SAMPLES`]: the most samples the page computes; a longer path is a problem at
//!   the time step ([`too_many_samples`]), not computed, and kept in the design.
//! - [`MotionEdit::import_caspr`]: CASPR model files as the edited design ([`crate::caspr`]).

pub mod draw;

use super::forces::PathWrench;
use super::{Problem, Redraw, Session, num};
use crate::design::{Design, Platform};
use crate::error::{Error, Result};
use crate::motion::{Interpolation, Motion, Path, Scratchpad, Trajectory, Waypoint};
use serde::Serialize;
use std::cell::RefCell;
use std::sync::Arc;

/// A path computed for one design.
#[derive(Debug)]
pub struct Computed {
    /// The design compiled for its path.
    pub motion: Motion,
    /// Every sample, the summary and the infeasible intervals.
    pub path: Path,
}

type Outcome = std::result::Result<Arc<Computed>, Problem>;

/// The most samples the page computes a path of, on its one thread, on every edit. On the
/// page (release wasm in headless Chromium, the shared 2-core machine at a load average of 4.5),
/// a payload3b-move path of 19,902 samples costs 37 ms for the path (each sample's pose,
/// lengths, q, q̇, QP tensions, capacity margin and interference test) with the robot view and
/// maps redrawn, 2.4 ms for the summary and 17 ms for the four plots: 56 ms an edit, about
/// 2.6 µs a sample (`tests/e2e/motion.test.mjs` prints the figures). 20,000 samples keep an
/// edit near 60 ms, under 100 ms with room for a busier machine. A longer path is not
/// computed: the panel says so at the time step ([`too_many_samples`]) and the design keeps it.
pub const PAGE_SAMPLES: usize = 20_000;

/// The problem, at `trajectory.time_step`, of a path of more than [`PAGE_SAMPLES`] samples:
/// how many it gives, the cap, the smallest time step the page computes (rounded up to three
/// figures) and `cdpr motion` for the full table.
pub fn too_many_samples(motion: &Motion) -> Option<Error> {
    let n = motion.times().len();
    if n <= PAGE_SAMPLES {
        return None;
    }
    let p = motion.interpolation();
    let least = (p.end() - p.start()) / (PAGE_SAMPLES - 1) as f64;
    let unit = 10f64.powf(least.log10().floor() - 2.0);
    let least = (least / unit).ceil() * unit;
    Some(Error::field(
        "trajectory.time_step",
        format!(
            "gives {} samples, more than the {} the page computes: make the time step at \
             least {} s, or run `cdpr motion` on the design for the full table (the path is \
             kept in the design)",
            crate::report::group_thousands(n),
            crate::report::group_thousands(PAGE_SAMPLES),
            num(least)
        ),
    ))
}

/// What a [`Session`] holds for its Motion panel.
#[derive(Debug, Clone, Default)]
pub struct MotionState {
    /// The design the path was last computed for, and the path (or why there is none).
    cache: RefCell<Option<(Design, Outcome)>>,
    /// The time scrubbed to, s, and the pose it gave the session: once the pose is another
    /// (a click on a map, another design) no sample is shown.
    scrub: Option<(f64, (f64, f64))>,
    /// The waypoint dragged on the robot view.
    grabbed: Option<usize>,
    /// A field whose text is not a number (kept to show it as typed).
    typed: Option<(String, String)>,
}

/// The Motion panel's view of a session (from [`Session::motion`]).
#[derive(Debug, Clone, Copy)]
pub struct MotionPart<'a> {
    session: &'a Session,
}

/// The waypoint table as the page shows it: every value as text.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathText {
    /// `linear`, `cubic` or `quintic`.
    pub interpolation: String,
    /// The time step, s.
    pub time_step: String,
    /// Coordinates a pose has: 2 (point) or 3 (rigid).
    pub dof: usize,
    /// One row a waypoint.
    pub points: Vec<PointText>,
}

/// One waypoint's values as text ("" for a velocity or acceleration not given).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointText {
    /// t, s.
    pub t: String,
    /// The pose's coordinates.
    pub pose: Vec<String>,
    /// The velocity's, or empty strings.
    pub velocity: Vec<String>,
    /// The acceleration's, or empty strings.
    pub acceleration: Vec<String>,
}

/// The state of one scrubbed sample, for the panel's readout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleView {
    /// t, s.
    pub t: f64,
    /// [x, y, phi].
    pub pose: [f64; 3],
    /// q_i, m.
    pub actuator_lengths: Vec<f64>,
    /// q̇_i, m/s (NaN as null).
    pub actuator_speeds: Vec<Option<f64>>,
    /// tau_i, N, or none.
    pub tensions: Option<Vec<f64>>,
    /// The capacity margin, N.
    pub capacity_margin: Option<f64>,
    /// Whether the sample is infeasible ([`crate::motion::Sample::infeasible`]).
    pub infeasible: bool,
}

/// What the panel shows of the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionView {
    /// Whether the design has a trajectory.
    pub on: bool,
    /// Why there is no path (the design's trajectory cannot be run, or gives more than
    /// [`PAGE_SAMPLES`] samples).
    pub problem: Option<String>,
    /// The design-file path of the field the problem is at ("" when none).
    pub problem_field: String,
    /// Samples.
    pub samples: usize,
    /// First and last sample times, s.
    pub start: f64,
    /// The end, s.
    pub end: f64,
    /// The time step, s.
    pub time_step: f64,
    /// The infeasible intervals, s.
    pub infeasible: Vec<[f64; 2]>,
    /// The path's summary (min, max, mean of every column; each actuator's extremes).
    pub summary: Option<crate::motion::Summary>,
    /// The time scrubbed to and its sample.
    pub at: Option<SampleView>,
}

impl<'a> MotionPart<'a> {
    /// Whether the last valid design has a trajectory.
    pub fn on(&self) -> bool {
        self.session.primary.design.trajectory.is_some()
    }

    /// The path of the last valid design (computed once for each design), or why there is
    /// none; `None` without a trajectory.
    pub fn computed(&self) -> Option<Outcome> {
        let d = &self.session.primary.design;
        d.trajectory.as_ref()?;
        let mut cache = self.session.motion.cache.borrow_mut();
        if let Some((key, out)) = cache.as_ref()
            && key == d
        {
            return Some(out.clone());
        }
        let out = match Motion::new(d, None) {
            Ok(motion) => match too_many_samples(&motion) {
                Some(e) => Err(Problem::from(&e)),
                None => {
                    let path = motion.run();
                    Ok(Arc::new(Computed { motion, path }))
                }
            },
            Err(e) => Err(Problem::from(&e)),
        };
        *cache = Some((d.clone(), out.clone()));
        Some(out)
    }

    /// The path, when there is one.
    pub fn path(&self) -> Option<Arc<Computed>> {
        self.computed().and_then(|r| r.ok())
    }

    /// The time scrubbed to, within the path.
    pub fn time(&self) -> Option<f64> {
        let c = self.path()?;
        let (t, pose) = self.session.motion.scrub?;
        if pose != self.session.pose {
            return None;
        }
        let (a, b) = (c.path.t[0], *c.path.t.last()?);
        Some(t.clamp(a, b))
    }

    /// The state (pose, velocity, acceleration) of the path at the time scrubbed to.
    pub fn state(&self) -> Option<(f64, crate::motion::State)> {
        let (c, t) = (self.path()?, self.time()?);
        Some((t, c.motion.interpolation().state(t)))
    }

    /// The orientation the robot view, the inspector and the forces panel show: the scrubbed
    /// sample's phi for a rigid platform, else the workspace's.
    pub fn phi(&self) -> f64 {
        let d = &self.session.primary.design;
        match (d.platform, self.state()) {
            (Platform::Rigid, Some((_, st))) => st.pose[2],
            _ => d.workspace.phi,
        }
    }

    /// The scrubbed sample's required wrench with its inertia and gravity
    /// ([`crate::forces::ForceSpec::required_moving`], as [`Motion::sample`] computes it),
    /// for the forces panel; `None` without a sample shown or without forces.
    pub fn wrench(&self) -> Option<PathWrench> {
        let c = self.path()?;
        let (t, st) = self.state()?;
        let spec = c.motion.forces()?;
        let [ax, ay, alpha] = st.acceleration;
        let required = spec.required_moving(st.pose[2], st.velocity[2], [ax, ay], alpha);
        Some(PathWrench {
            t,
            phi: self.phi(),
            required,
        })
    }

    /// The inspector's text at the session's pose and [`MotionPart::phi`], headed by the
    /// path's time while a sample is shown.
    pub fn inspect(&self) -> String {
        let s = self.session;
        let (x, y) = s.pose;
        let text = crate::report::inspect_at(&s.primary.robot, x, y, self.phi());
        match self.state() {
            Some((t, _)) => format!("at t = {t:.3} s on the path:\n{text}"),
            None => text,
        }
    }

    /// The waypoint being dragged.
    pub fn grabbed(&self) -> Option<usize> {
        self.session.motion.grabbed
    }

    /// The sample at the time scrubbed to ([`Motion::sample`]).
    pub fn at(&self) -> Option<SampleView> {
        let (c, t) = (self.path()?, self.time()?);
        let mut w = Scratchpad::new();
        c.motion.sample(t, &mut w);
        let s = &w.sample;
        let m = c.motion.actuators();
        let def = |v: f64| (!v.is_nan()).then_some(v);
        Some(SampleView {
            t,
            pose: s.state.pose,
            actuator_lengths: s.actuator_lengths[..m].to_vec(),
            actuator_speeds: s.actuator_speeds[..m].iter().map(|&v| def(v)).collect(),
            tensions: s.tensions.map(|t| t[..m].to_vec()),
            capacity_margin: s.capacity_margin,
            infeasible: s.infeasible(),
        })
    }

    /// What the panel shows.
    pub fn view(&self) -> MotionView {
        let mut v = MotionView {
            on: self.on(),
            problem: None,
            problem_field: String::new(),
            samples: 0,
            start: 0.0,
            end: 0.0,
            time_step: 0.0,
            infeasible: Vec::new(),
            summary: None,
            at: None,
        };
        match self.computed() {
            Some(Ok(c)) => {
                let p = &c.path;
                v.samples = p.len();
                (v.start, v.end) = (p.t[0], p.t[p.len() - 1]);
                v.time_step =
                    (self.session.primary.design.trajectory.as_ref()).map_or(0.0, |t| t.time_step);
                v.infeasible = p.infeasible.clone();
                v.summary = Some(crate::motion::Summary::of(p));
                v.at = self.at();
            }
            Some(Err(p)) => (v.problem, v.problem_field) = (Some(p.message), p.field),
            None => {}
        }
        v
    }

    /// The samples as CSV (`cdpr motion --csv` of the design), when there is a path.
    pub fn csv(&self) -> Option<String> {
        self.path().map(|c| c.path.csv())
    }

    /// The waypoint table as typed: the edit's trajectory, with the value typed that is not a
    /// number shown as typed.
    pub fn text(&self) -> Option<PathText> {
        let s = self.session;
        let tr = s.edit.kept.trajectory.as_ref()?;
        let dof = dof(s.edit.platform);
        let list = |v: &[f64]| -> Vec<String> {
            (0..dof)
                .map(|a| v.get(a).map_or_else(String::new, |&x| num(x)))
                .collect()
        };
        let opt = |v: &Option<Vec<f64>>| match v {
            Some(v) => list(v),
            None => vec![String::new(); dof],
        };
        let mut out = PathText {
            interpolation: interpolation_name(tr.interpolation).into(),
            time_step: num(tr.time_step),
            dof,
            points: (tr.points.iter())
                .map(|p| PointText {
                    t: num(p.t),
                    pose: list(&p.pose),
                    velocity: opt(&p.velocity),
                    acceleration: opt(&p.acceleration),
                })
                .collect(),
        };
        if let Some((field, text)) = &s.motion.typed
            && let Some(slot) = text_slot(&mut out, field)
        {
            *slot = text.clone();
        }
        Some(out)
    }
}

/// The name of an interpolation in the design file.
pub fn interpolation_name(i: Interpolation) -> &'static str {
    match i {
        Interpolation::Linear => "linear",
        Interpolation::Cubic => "cubic",
        Interpolation::Quintic => "quintic",
    }
}

fn dof(p: Platform) -> usize {
    match p {
        Platform::Point => 2,
        Platform::Rigid => 3,
    }
}

/// A field of a waypoint: (point, part, coordinate); part is "t" (coordinate 0), "pose",
/// "velocity" or "acceleration".
fn point_field(field: &str) -> Option<(usize, &str, usize)> {
    let rest = field.strip_prefix("trajectory.points[")?;
    let (i, rest) = rest.split_once("].")?;
    let i = i.parse().ok()?;
    if rest == "t" {
        return Some((i, "t", 0));
    }
    let (part, a) = rest.strip_suffix(']')?.split_once('[')?;
    let a: usize = a.parse().ok()?;
    matches!(part, "pose" | "velocity" | "acceleration")
        .then_some((i, part, a))
        .filter(|_| a < 3)
}

fn text_slot<'t>(t: &'t mut PathText, field: &str) -> Option<&'t mut String> {
    if field == "trajectory.time_step" {
        return Some(&mut t.time_step);
    }
    let (i, part, a) = point_field(field)?;
    let p = t.points.get_mut(i)?;
    match part {
        "t" => Some(&mut p.t),
        "pose" => p.pose.get_mut(a),
        "velocity" => p.velocity.get_mut(a),
        _ => p.acceleration.get_mut(a),
    }
}

fn unknown(field: &str) -> Error {
    Error::internal(format!(
        "the page sent an edit of an unknown field \"{}\"",
        super::edit::short(field)
    ))
}

/// Sets one value of `tr` from its text; a text that is not a number is the field's error.
fn set_value(tr: &mut Trajectory, field: &str, text: &str, dof: usize) -> Result<()> {
    let t = text.trim();
    if field == "trajectory.interpolation" {
        tr.interpolation = match t {
            "linear" => Interpolation::Linear,
            "cubic" => Interpolation::Cubic,
            "quintic" => Interpolation::Quintic,
            _ => return Err(unknown(field)),
        };
        return Ok(());
    }
    let parse = |what: &str| -> Result<f64> {
        t.parse::<f64>().map_err(|_| {
            let shown = super::edit::short(t);
            let msg = match t.is_empty() {
                true => format!("is empty: type {what}"),
                false => format!("\"{shown}\" is not a number: type {what}"),
            };
            Error::field(field, msg)
        })
    };
    if field == "trajectory.time_step" {
        tr.time_step = parse("the time between samples in seconds")?;
        return Ok(());
    }
    let (i, part, a) = point_field(field).ok_or_else(|| unknown(field))?;
    let p = tr.points.get_mut(i).ok_or_else(|| unknown(field))?;
    if a >= dof {
        return Err(unknown(field));
    }
    match part {
        "t" => p.t = parse("the waypoint's time in seconds")?,
        "pose" => {
            let v = parse("a coordinate (m, or rad for phi)")?;
            p.pose.resize(p.pose.len().max(dof), 0.0);
            p.pose[a] = v;
        }
        _ => {
            let slot = if part == "velocity" {
                &mut p.velocity
            } else {
                &mut p.acceleration
            };
            // empty: zero, the default; a rate of all zeros is the default, left out
            let v = if t.is_empty() {
                0.0
            } else {
                parse("a rate (per second), or leave it empty for zero")?
            };
            let mut r = slot.take().unwrap_or_default();
            r.resize(r.len().max(dof), 0.0);
            r[a] = v;
            *slot = r.iter().any(|&x| x != 0.0).then_some(r);
        }
    }
    Ok(())
}

impl Session {
    /// The Motion panel's reads ([`MotionPart`]).
    pub fn motion(&self) -> MotionPart<'_> {
        MotionPart { session: self }
    }

    /// The Motion panel's edits: the path, its waypoints, the time shown, a CASPR import
    /// ([`MotionEdit`]).
    pub fn motion_edit(&mut self) -> MotionEdit<'_> {
        MotionEdit { s: self }
    }
}

/// The Motion panel's edits, as [`Session::motion_edit`] lends them.
pub struct MotionEdit<'a> {
    s: &'a mut Session,
}

impl<'a> MotionEdit<'a> {
    /// Sets one value of the trajectory (a design-file path such as
    /// `trajectory.points[1].pose[0]`, or `trajectory.interpolation` with `linear`, `cubic`
    /// or `quintic`) from its text; when the core refuses it, the problem is at its field
    /// ([`Error::Invalid`]) and the path stays the last valid one.
    pub fn set_field(&mut self, field: &str, text: &str) -> Result<()> {
        let mut tr = (self.s.edit.kept.trajectory.clone())
            .ok_or_else(|| Error::internal("the page edited a path the design does not have"))?;
        self.s.motion.typed = None;
        if let Err(e) = set_value(&mut tr, field, text, dof(self.s.edit.platform)) {
            if let Error::Field { .. } = e {
                self.s.motion.typed = Some((field.into(), text.into()));
                self.s.problems = vec![e.clone()];
                self.s.mark(Redraw::Robot);
                return Err(Error::Invalid(vec![e]));
            }
            return Err(e);
        }
        self.s.edit.kept.trajectory = Some(tr);
        self.apply_path()
    }

    /// Rebuilds the design after an edit of the trajectory alone: the maps are kept (they do
    /// not depend on the path), the path is computed again.
    fn apply_path(&mut self) -> Result<()> {
        match self.s.edit.design() {
            Ok(d) => {
                let mut same = d.clone();
                same.trajectory = self.s.primary.design.trajectory.clone();
                if same == self.s.primary.design {
                    self.s.problems.clear();
                    self.s.primary.design.trajectory = d.trajectory;
                    self.s.mark(Redraw::All);
                    Ok(())
                } else {
                    self.s.apply()
                }
            }
            Err(e) => {
                self.s.problems = e.problems().to_vec();
                self.s.mark(Redraw::All);
                Err(e)
            }
        }
    }

    fn edit_path(&mut self, f: impl FnOnce(&mut Trajectory, usize) -> Result<()>) -> Result<()> {
        let mut tr = (self.s.edit.kept.trajectory.clone())
            .ok_or_else(|| Error::internal("the page edited a path the design does not have"))?;
        f(&mut tr, dof(self.s.edit.platform))?;
        self.s.motion.typed = None;
        self.s.edit.kept.trajectory = Some(tr);
        let r = self.apply_path();
        self.s.checkpoint();
        r
    }

    /// The pose (x, y[, phi]) of the platform at (x, y), rounded to the millimetre.
    fn waypoint_pose(&self, x: f64, y: f64) -> Vec<f64> {
        let r = |v: f64| (v * 1000.0).round() / 1000.0;
        let mut pose = vec![r(x), r(y)];
        if self.s.edit.platform == Platform::Rigid {
            pose.push(self.s.primary.design.workspace.phi);
        }
        pose
    }

    /// Gives a design without a trajectory a two-point quintic path, 2 s from the pose to
    /// the point a quarter of the workspace's width to its right (or left, near the right
    /// edge), sampled every 10 ms; recorded for undo.
    pub fn add_path(&mut self) -> Result<()> {
        if self.s.edit.kept.trajectory.is_some() {
            return Ok(());
        }
        let ws = &self.s.primary.design.workspace;
        let (x, y) = self.s.pose;
        let w = ws.x[1] - ws.x[0];
        let to = if x + 0.25 * w <= ws.x[1] {
            x + 0.25 * w
        } else {
            x - 0.25 * w
        };
        let point = |t: f64, pose: Vec<f64>| Waypoint {
            t,
            pose,
            velocity: None,
            acceleration: None,
        };
        self.s.edit.kept.trajectory = Some(Trajectory {
            interpolation: Interpolation::Quintic,
            time_step: 0.01,
            points: vec![
                point(0.0, self.waypoint_pose(x, y)),
                point(2.0, self.waypoint_pose(to, y)),
            ],
        });
        self.s.motion.scrub = None;
        let r = self.apply_path();
        self.s.checkpoint();
        r
    }

    /// Removes the design's trajectory (recorded for undo).
    pub fn remove_path(&mut self) -> Result<()> {
        self.s.edit.kept.trajectory = None;
        (
            self.s.motion.scrub,
            self.s.motion.grabbed,
            self.s.motion.typed,
        ) = (None, None, None);
        let r = self.apply_path();
        self.s.checkpoint();
        r
    }

    /// Appends a waypoint at (x, y) (the platform's pose when `None`), 1 s after the last.
    pub fn add_waypoint(&mut self, at: Option<(f64, f64)>) -> Result<()> {
        let (x, y) = at.unwrap_or(self.s.pose);
        if !x.is_finite() || !y.is_finite() {
            return Err(Error::internal(
                "the page added a waypoint at a pose that is not a number",
            ));
        }
        let pose = self.waypoint_pose(x, y);
        self.edit_path(|tr, _| {
            if tr.points.len() >= crate::motion::MAX_POINTS {
                return Err(Error::field(
                    "trajectory.points",
                    format!(
                        "already has the cap of {} points: remove one first",
                        crate::motion::MAX_POINTS
                    ),
                ));
            }
            let t = tr.points.last().map_or(0.0, |p| p.t + 1.0);
            tr.points.push(Waypoint {
                t,
                pose,
                velocity: None,
                acceleration: None,
            });
            Ok(())
        })
    }

    /// Removes waypoint `i` (a path keeps at least two).
    pub fn remove_waypoint(&mut self, i: usize) -> Result<()> {
        self.edit_path(|tr, _| {
            if i >= tr.points.len() {
                return Err(Error::internal(format!(
                    "the page removed waypoint {}, which is not there",
                    i + 1
                )));
            }
            if tr.points.len() <= 2 {
                return Err(Error::field(
                    "trajectory.points",
                    "has only two points: a path needs a start and an end (remove the path \
                     instead)",
                ));
            }
            tr.points.remove(i);
            Ok(())
        })
    }

    /// Scrubs to time `t` (clamped to the path): the pose of the robot view, the inspector
    /// and the forces panel becomes the path's at `t`.
    pub fn scrub(&mut self, t: f64) -> Result<()> {
        if !t.is_finite() {
            return Err(Error::internal(
                "the page scrubbed to a time that is not a number",
            ));
        }
        let Some(c) = self.s.motion().path() else {
            return Ok(());
        };
        let (a, b) = (c.path.t[0], c.path.t[c.path.len() - 1]);
        let t = t.clamp(a, b);
        let p = c.motion.interpolation().state(t).pose;
        self.s.set_pose(p[0], p[1])?;
        self.s.motion.scrub = Some((t, self.s.pose));
        Ok(())
    }

    /// Leaves the scrubbed time (the path is drawn without a sample).
    pub fn unscrub(&mut self) {
        self.s.motion.scrub = None;
        self.s.mark(Redraw::All);
    }

    /// Grabs waypoint `i` for a drag on the robot view.
    pub fn grab_waypoint(&mut self, i: usize) -> bool {
        let n = self
            .s
            .edit
            .kept
            .trajectory
            .as_ref()
            .map_or(0, |t| t.points.len());
        self.s.motion.grabbed = (i < n).then_some(i);
        self.s.motion.grabbed.is_some()
    }

    /// Moves the grabbed waypoint to (x, y) metres (to the millimetre); the path is computed
    /// again. Not recorded for undo until [`MotionEdit::release_waypoint`].
    pub fn drag_waypoint(&mut self, x: f64, y: f64) -> Result<()> {
        let Some(i) = self.s.motion.grabbed else {
            return Ok(());
        };
        if !x.is_finite() || !y.is_finite() {
            return Ok(());
        }
        let r = |v: f64| (v * 1000.0).round() / 1000.0;
        let mut tr = (self.s.edit.kept.trajectory.clone())
            .ok_or_else(|| Error::internal("the page dragged a path the design does not have"))?;
        let Some(p) = tr.points.get_mut(i) else {
            return Ok(());
        };
        (p.pose[0], p.pose[1]) = (r(x), r(y));
        self.s.edit.kept.trajectory = Some(tr);
        self.apply_path()
    }

    /// Ends a waypoint's drag and records it for undo; whether there was one.
    pub fn release_waypoint(&mut self) -> bool {
        if self.s.motion.grabbed.take().is_none() {
            return false;
        }
        self.s.checkpoint();
        true
    }

    /// Opens CASPR model files (a bodies file, a cables file and optionally a trajectories
    /// file, told apart by their root elements, in any order) as the edited design; returns
    /// the importer's warnings. Bad files are the core's error and change nothing.
    pub fn import_caspr(&mut self, files: &[String]) -> Result<Vec<String>> {
        let (mut bodies, mut cables, mut trajectories) = (None, None, None);
        for f in files {
            let root = root_element(f);
            let slot = match root.as_str() {
                "bodies_system" | "bodies" => &mut bodies,
                "cables" => &mut cables,
                "trajectories" | "joint_trajectories" => &mut trajectories,
                _ => {
                    return Err(Error::parse(format!(
                        "CASPR import: a file's root element is <{}>, not <bodies_system>, <cables> \
                         or <trajectories> (<joint_trajectories>): pick CASPR's bodies.xml, cables.xml and (optionally) \
                         trajectories.xml",
                        super::edit::short(&root)
                    )));
                }
            };
            if slot.is_some() {
                return Err(Error::parse(format!(
                    "CASPR import: two <{root}> files: pick one of each"
                )));
            }
            *slot = Some(f.as_str());
        }
        let (Some(b), Some(c)) = (bodies, cables) else {
            return Err(Error::parse(
                "CASPR import: pick a bodies file and a cables file together (and optionally \
                 a trajectories file)",
            ));
        };
        let imported = crate::caspr::import(b, c, trajectories, None, None)?;
        self.s.preset = String::new();
        self.s.load_design(imported.design)?;
        self.s.motion = MotionState::default();
        Ok(imported.warnings)
    }
}

/// The name of the first element of an XML text ("" when there is none).
fn root_element(text: &str) -> String {
    let mut rest = text;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        if rest.starts_with('?') || rest.starts_with('!') {
            continue;
        }
        let end = rest
            .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
            .unwrap_or(rest.len());
        return rest[..end].to_string();
    }
    String::new()
}
