//! A design compiled for its path ([`Motion`]), one sample ([`Sample`]) and the whole path
//! ([`Path`]) with its infeasible intervals.
//!
//! At each time t: the [`State`] of the interpolation; the cable lengths, unit vectors and the
//! columns of A from the robot's per-pose kernel (the one `cdpr pose` and the rigid maps use);
//! the actuator lengths q = C l (eq. 10); the actuator speeds q̇ = C l̇, with
//!
//!   l̇_j = -u_j · (v + omega ẑ × (R b_j)),
//!
//! since l_j = |a_j - p - R b_j| and u_j = (a_j - p - R b_j) / l_j, so that
//! l̇_j = u_j · d/dt (a_j - p - R b_j) = -u_j · (ṗ + Ṙ b_j) with Ṙ b_j = omega ẑ × (R b_j):
//! a platform moving towards anchor j shortens cable j. Then the required wrench of
//! [`crate::forces::ForceSpec::required_moving`] (inertia, weight and load), the capacity
//! margin (the bits of the static maps, [`crate::grid::pose_margin`], at rest) and the
//! tensions of minimum 2-norm (the bits of [`crate::statics::pose_forces`], what `cdpr pose`
//! prints, for the same required wrench); the wrench closure; the cable interference.
//!
//! A sample is *infeasible* when it is not wrench-feasible (without a `forces` section: not in
//! wrench closure) or a cable interferes (a contact between cables or a platform crossing).
//! [`Motion::run`] finds the runs of infeasible samples and locates each boundary between a
//! feasible and an infeasible sample by bisection on t to [`BOUNDARY_TOL`] of the duration.

use super::trajectory::{Interpolated, State, sample_times};
use crate::design::{Design, Platform, limits};
use crate::error::{Error, Result};
use crate::forces::{self, ForceSpec};
use crate::interference::{Interference, Report};
use crate::robot::{Robot, Scratch};

/// The bisection of an interval's boundary stops when its bracket is narrower than this
/// fraction of the path's duration.
pub const BOUNDARY_TOL: f64 = 1.0e-9;

/// A design with a `trajectory`, compiled.
#[derive(Debug, Clone)]
pub struct Motion {
    robot: Robot,
    spec: Option<ForceSpec>,
    contacts: Interference,
    path: Interpolated,
    times: Vec<f64>,
    rigid: bool,
    /// Per cable: its leg in the robot's kernel (cables with the same anchor and platform
    /// point share one, in order of first appearance, as [`Robot::new`] numbers them).
    cable_leg: Vec<usize>,
    /// Per leg: the platform point b (platform frame) and the base anchor a.
    leg_plat: Vec<[f64; 2]>,
    leg_base: Vec<[f64; 2]>,
    /// Per actuator: the cables it drives.
    drive: Vec<Vec<usize>>,
    length_scale: f64,
}

/// Everything at one time of the path, in fixed-size storage (only the first k cables and m
/// actuators are meaningful).
#[derive(Debug, Clone)]
pub struct Sample {
    /// The time, s.
    pub t: f64,
    /// Pose, velocity and acceleration.
    pub state: State,
    /// False where a cable has zero length (u_j does not exist): lengths are still given,
    /// speeds are NaN, every force quantity undefined and the pose neither in wrench closure
    /// nor wrench-feasible.
    pub defined: bool,
    /// l_j, m.
    pub lengths: [f64; limits::MAX_CABLES],
    /// q_i = (C l)_i, m.
    pub actuator_lengths: [f64; limits::MAX_ACTUATORS],
    /// q̇_i = (C l̇)_i, m/s.
    pub actuator_speeds: [f64; limits::MAX_ACTUATORS],
    /// The tensions of minimum 2-norm holding the required wrench, N; `None` when none in the
    /// bounds does (or without forces).
    pub tensions: Option<[f64; limits::MAX_ACTUATORS]>,
    /// min_i min(tau_i - tau_min_i, tau_max_i - tau_i), N.
    pub tension_margin: Option<f64>,
    /// The capacity margin of the required box, N; `None` where undefined or without forces.
    pub capacity_margin: Option<f64>,
    /// Whether the required box lies in the available wrench set; `None` without forces.
    pub wrench_feasible: Option<bool>,
    /// Section 4.3's wrench closure at the pose.
    pub wrench_closure: bool,
    /// The interfering pairs and the cables crossing the platform.
    pub contacts: Report,
}

impl Sample {
    fn new() -> Sample {
        Sample {
            t: 0.0,
            state: State::default(),
            defined: false,
            lengths: [0.0; limits::MAX_CABLES],
            actuator_lengths: [0.0; limits::MAX_ACTUATORS],
            actuator_speeds: [0.0; limits::MAX_ACTUATORS],
            tensions: None,
            tension_margin: None,
            capacity_margin: None,
            wrench_feasible: None,
            wrench_closure: false,
            contacts: Report::new(),
        }
    }

    /// Not wrench-feasible (without forces: not in wrench closure), or a cable interferes.
    pub fn infeasible(&self) -> bool {
        !self.wrench_feasible.unwrap_or(self.wrench_closure) || !self.contacts.is_free()
    }
}

/// Reusable storage for [`Motion::sample`]: the kernel's scratch and one sample.
pub struct Scratchpad {
    scratch: Scratch,
    /// The last sample evaluated.
    pub sample: Sample,
}

impl Default for Scratchpad {
    fn default() -> Self {
        Scratchpad::new()
    }
}

impl Scratchpad {
    /// Fresh storage (about 6 KiB).
    pub fn new() -> Scratchpad {
        Scratchpad {
            scratch: Scratch::new(),
            sample: Sample::new(),
        }
    }
}

impl Motion {
    /// Compiles a design with a `trajectory` section; `dt` overrides its time step (the
    /// command's `--dt`, named so in the error).
    pub fn new(design: &Design, dt: Option<f64>) -> Result<Motion> {
        // with --dt, the file's own time step need not be usable
        let mut own = None;
        if let (Some(dt), Some(tr)) = (dt, &design.trajectory) {
            super::validate_time_step(tr, dt, "--dt")?;
            let mut d = design.clone();
            if let Some(t) = &mut d.trajectory {
                t.time_step = dt;
            }
            own = Some(d);
        }
        let design = own.as_ref().unwrap_or(design);
        design.validate()?;
        let Some(tr) = &design.trajectory else {
            return Err(Error::field(
                "trajectory",
                "is missing: add a trajectory section with its interpolation, time_step and \
                 points (see the README's Motion section)",
            ));
        };
        let step = tr.time_step;
        let robot = Robot::new(design)?;
        let (mut leg_base, mut leg_plat, mut cable_leg) =
            (Vec::new(), Vec::<[f64; 2]>::new(), vec![]);
        for c in &design.cables {
            let (a, b) = (c.base, c.platform_point());
            let found = (0..leg_base.len()).find(|&g| leg_base[g] == a && leg_plat[g] == b);
            cable_leg.push(found.unwrap_or_else(|| {
                leg_base.push(a);
                leg_plat.push(b);
                leg_base.len() - 1
            }));
        }
        debug_assert_eq!(leg_base.len(), robot.legs());
        let drive = design
            .transmission
            .iter()
            .map(|row| (0..row.len()).filter(|&j| row[j] == 1).collect())
            .collect();
        let path = Interpolated::new(tr);
        Ok(Motion {
            spec: ForceSpec::new(design)?,
            contacts: Interference::new(design)?,
            times: sample_times(path.start(), path.end(), step),
            path,
            rigid: design.platform == Platform::Rigid,
            cable_leg,
            leg_plat,
            leg_base,
            drive,
            length_scale: robot.characteristic_length(),
            robot,
        })
    }

    /// The sample times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The interpolation.
    pub fn interpolation(&self) -> &Interpolated {
        &self.path
    }

    /// The compiled robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The compiled `forces` section, if any.
    pub fn forces(&self) -> Option<&ForceSpec> {
        self.spec.as_ref()
    }

    /// Number of cables k.
    pub fn cables(&self) -> usize {
        self.cable_leg.len()
    }

    /// Number of actuators m.
    pub fn actuators(&self) -> usize {
        self.drive.len()
    }

    /// Everything at time `t` into `w.sample`.
    pub fn sample(&self, t: f64, w: &mut Scratchpad) {
        let st = self.path.state(t);
        let [x, y, phi] = st.pose;
        let (sin, cos) = if self.rigid {
            phi.sin_cos()
        } else {
            (0.0, 1.0)
        };
        let s = &mut w.scratch;
        let out = &mut w.sample;
        out.t = t;
        out.state = st;
        out.defined = if self.rigid {
            self.robot.columns3(x, y, cos, sin, s)
        } else {
            self.robot.columns2(x, y, s)
        };
        if out.defined {
            self.kinematics(&st, cos, sin, s, out);
            self.statics(&st, s, out);
        } else {
            self.undefined(x, y, cos, sin, out);
        }
        self.contacts.at(x, y, phi, &mut out.contacts);
    }

    /// Whether the path is infeasible at time `t` (see [`Sample::infeasible`]).
    pub fn infeasible_at(&self, t: f64, w: &mut Scratchpad) -> bool {
        self.sample(t, w);
        w.sample.infeasible()
    }

    /// l, q and q̇ from the kernel's legs.
    fn kinematics(&self, st: &State, cos: f64, sin: f64, s: &Scratch, out: &mut Sample) {
        let [vx, vy, omega] = st.velocity;
        let mut ldot = [0.0; limits::MAX_CABLES];
        for (g, b) in self.leg_plat.iter().enumerate() {
            // omega z x (R b) = omega (-(R b)_y, (R b)_x)
            let rbx = cos * b[0] - sin * b[1];
            let rby = sin * b[0] + cos * b[1];
            let (wx, wy) = (vx - omega * rby, vy + omega * rbx);
            ldot[g] = -(s.ux[g] * wx + s.uy[g] * wy);
        }
        for (j, &g) in self.cable_leg.iter().enumerate() {
            out.lengths[j] = s.len[g];
        }
        for (i, cables) in self.drive.iter().enumerate() {
            out.actuator_lengths[i] = s.lt[i];
            out.actuator_speeds[i] = cables.iter().map(|&j| ldot[self.cable_leg[j]]).sum();
        }
    }

    /// Wrench closure, the capacity margin and the tensions from the columns in `s`.
    fn statics(&self, st: &State, s: &Scratch, out: &mut Sample) {
        let m = self.drive.len();
        out.wrench_closure = if self.rigid {
            self.robot.indices3(s).wrench_closure
        } else {
            self.robot.indices2(s).wrench_closure
        };
        let Some(spec) = &self.spec else {
            (out.tensions, out.tension_margin) = (None, None);
            (out.capacity_margin, out.wrench_feasible) = (None, None);
            return;
        };
        let [ax, ay, alpha] = st.acceleration;
        let r = spec.required_moving(st.pose[2], st.velocity[2], [ax, ay], alpha);
        let (margin, tau) = if self.rigid {
            let margin =
                forces::capacity_margin_3d(&s.c3[..m], &spec.tmin, &spec.tmax, r.centre, r.half);
            // the columns as cdpr pose builds them: the moment row in N m, then over L
            let (l, inv_l) = (self.length_scale, 1.0 / self.length_scale);
            let mut cols = [[0.0; 3]; limits::MAX_ACTUATORS];
            for (col, c) in cols.iter_mut().zip(&s.c3[..m]) {
                *col = [c[0], c[1], c[2] * l * inv_l];
            }
            (
                margin,
                forces::tensions(&cols[..m], &spec.tmin, &spec.tmax, r.centre),
            )
        } else {
            let cols = &s.c2[..m];
            let margin =
                forces::capacity_margin_2d(cols, &spec.tmin, &spec.tmax, r.centre2(), r.half2());
            (
                margin,
                forces::tensions(cols, &spec.tmin, &spec.tmax, r.centre2()),
            )
        };
        out.capacity_margin = margin;
        out.wrench_feasible = Some(forces::wrench_feasible(margin));
        out.tension_margin = tau
            .as_deref()
            .map(|t| forces::tension_margin(t, &spec.tmin, &spec.tmax));
        out.tensions = tau.map(|t| {
            let mut a = [0.0; limits::MAX_ACTUATORS];
            a[..m].copy_from_slice(&t);
            a
        });
    }

    /// A pose where a cable has zero length: the lengths directly, nothing else.
    fn undefined(&self, x: f64, y: f64, cos: f64, sin: f64, out: &mut Sample) {
        for (j, &g) in self.cable_leg.iter().enumerate() {
            let (a, b) = (self.leg_base[g], self.leg_plat[g]);
            let dx = a[0] - x - (cos * b[0] - sin * b[1]);
            let dy = a[1] - y - (sin * b[0] + cos * b[1]);
            out.lengths[j] = dx.hypot(dy);
        }
        for (i, cables) in self.drive.iter().enumerate() {
            out.actuator_lengths[i] = cables.iter().map(|&j| out.lengths[j]).sum();
            out.actuator_speeds[i] = f64::NAN;
        }
        out.wrench_closure = false;
        out.tensions = None;
        out.tension_margin = None;
        out.capacity_margin = None;
        out.wrench_feasible = self.spec.as_ref().map(|_| false);
    }

    /// Evaluates every sample and the infeasible intervals (the summary: [`super::Summary::of`]).
    pub fn run(&self) -> Path {
        let mut w = Scratchpad::new();
        let mut path = Path::with_capacity(self, self.times.len());
        for &t in &self.times {
            self.sample(t, &mut w);
            path.push(&w.sample);
        }
        path.infeasible = self.intervals(&path.infeasible_samples, &mut w);
        path
    }

    /// The infeasible intervals from the samples' flags, their boundaries by bisection.
    fn intervals(&self, bad: &[bool], w: &mut Scratchpad) -> Vec<[f64; 2]> {
        let t = &self.times;
        let n = t.len();
        let tol = BOUNDARY_TOL * (self.path.end() - self.path.start());
        let mut out = Vec::new();
        let mut i = 0;
        while i < n {
            if !bad[i] {
                i += 1;
                continue;
            }
            let mut j = i;
            while j + 1 < n && bad[j + 1] {
                j += 1;
            }
            let start = if i == 0 {
                t[0]
            } else {
                self.boundary(t[i - 1], t[i], tol, w)
            };
            let end = if j + 1 == n {
                t[n - 1]
            } else {
                self.boundary(t[j + 1], t[j], tol, w)
            };
            out.push([start, end]);
            i = j + 1;
        }
        out
    }

    /// Bisection between a feasible time `good` and an infeasible time `bad` (in either
    /// order) until they are within `tol`: the infeasible end of the last bracket.
    fn boundary(&self, mut good: f64, mut bad: f64, tol: f64, w: &mut Scratchpad) -> f64 {
        while (bad - good).abs() > tol {
            let mid = 0.5 * (good + bad);
            if mid == good || mid == bad {
                break;
            }
            if self.infeasible_at(mid, w) {
                bad = mid;
            } else {
                good = mid;
            }
        }
        bad
    }
}

/// The samples of a path, column by column, with its infeasible intervals.
#[derive(Debug, Clone)]
pub struct Path {
    /// Cables k.
    pub k: usize,
    /// Actuators m.
    pub m: usize,
    /// Whether the design has a `forces` section.
    pub forces: bool,
    /// t, s.
    pub t: Vec<f64>,
    /// [x, y, phi] per sample.
    pub pose: Vec<[f64; 3]>,
    /// [vx, vy, omega] per sample.
    pub velocity: Vec<[f64; 3]>,
    /// [ax, ay, alpha] per sample.
    pub acceleration: Vec<[f64; 3]>,
    lengths: Vec<f64>,
    actuator_lengths: Vec<f64>,
    actuator_speeds: Vec<f64>,
    tensions: Vec<f64>,
    has_tensions: Vec<bool>,
    /// The tension margin per sample, N.
    pub tension_margin: Vec<Option<f64>>,
    /// The capacity margin per sample, N.
    pub capacity_margin: Vec<Option<f64>>,
    /// Wrench feasibility per sample (`None` without forces).
    pub wrench_feasible: Vec<Option<bool>>,
    /// Wrench closure per sample.
    pub wrench_closure: Vec<bool>,
    pairs: Vec<[usize; 2]>,
    pair_end: Vec<usize>,
    crossing: Vec<Vec<usize>>,
    /// Whether each sample is infeasible ([`Sample::infeasible`]).
    pub infeasible_samples: Vec<bool>,
    /// The infeasible intervals [t_start, t_end], s: both ends are infeasible times, each
    /// (but the path's own ends) within [`BOUNDARY_TOL`] of the duration of a feasible one.
    pub infeasible: Vec<[f64; 2]>,
}

impl Path {
    fn with_capacity(motion: &Motion, n: usize) -> Path {
        let (k, m) = (motion.cables(), motion.actuators());
        Path {
            k,
            m,
            forces: motion.spec.is_some(),
            t: Vec::with_capacity(n),
            pose: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            acceleration: Vec::with_capacity(n),
            lengths: Vec::with_capacity(n * k),
            actuator_lengths: Vec::with_capacity(n * m),
            actuator_speeds: Vec::with_capacity(n * m),
            tensions: Vec::with_capacity(n * m),
            has_tensions: Vec::with_capacity(n),
            tension_margin: Vec::with_capacity(n),
            capacity_margin: Vec::with_capacity(n),
            wrench_feasible: Vec::with_capacity(n),
            wrench_closure: Vec::with_capacity(n),
            pairs: Vec::new(),
            pair_end: Vec::with_capacity(n),
            crossing: Vec::with_capacity(n),
            infeasible_samples: Vec::with_capacity(n),
            infeasible: Vec::new(),
        }
    }

    fn push(&mut self, s: &Sample) {
        let (k, m) = (self.k, self.m);
        self.t.push(s.t);
        self.pose.push(s.state.pose);
        self.velocity.push(s.state.velocity);
        self.acceleration.push(s.state.acceleration);
        self.lengths.extend_from_slice(&s.lengths[..k]);
        self.actuator_lengths
            .extend_from_slice(&s.actuator_lengths[..m]);
        self.actuator_speeds
            .extend_from_slice(&s.actuator_speeds[..m]);
        match &s.tensions {
            Some(t) => self.tensions.extend_from_slice(&t[..m]),
            None => self.tensions.extend(std::iter::repeat_n(f64::NAN, m)),
        }
        self.has_tensions.push(s.tensions.is_some());
        self.tension_margin.push(s.tension_margin);
        self.capacity_margin.push(s.capacity_margin);
        self.wrench_feasible.push(s.wrench_feasible);
        self.wrench_closure.push(s.wrench_closure);
        self.pairs.extend(s.contacts.pairs());
        self.pair_end.push(self.pairs.len());
        let crossing = if s.contacts.is_free() {
            Vec::new()
        } else {
            s.contacts.platform_crossing().collect()
        };
        self.crossing.push(crossing);
        self.infeasible_samples.push(s.infeasible());
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples (never, for a valid trajectory).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The path's duration, s.
    pub fn duration(&self) -> f64 {
        match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Cable lengths l at sample `i`, m.
    pub fn lengths(&self, i: usize) -> &[f64] {
        &self.lengths[i * self.k..(i + 1) * self.k]
    }

    /// Actuator lengths q = C l at sample `i`, m.
    pub fn actuator_lengths(&self, i: usize) -> &[f64] {
        &self.actuator_lengths[i * self.m..(i + 1) * self.m]
    }

    /// Actuator speeds q̇ = C l̇ at sample `i`, m/s (NaN where a cable has zero length).
    pub fn actuator_speeds(&self, i: usize) -> &[f64] {
        &self.actuator_speeds[i * self.m..(i + 1) * self.m]
    }

    /// The tensions at sample `i`, N, or `None`.
    pub fn tensions(&self, i: usize) -> Option<&[f64]> {
        self.has_tensions[i].then(|| &self.tensions[i * self.m..(i + 1) * self.m])
    }

    /// The interfering pairs [i, j] at sample `i` (cables from 1).
    pub fn interference(&self, i: usize) -> &[[usize; 2]] {
        let start = if i == 0 { 0 } else { self.pair_end[i - 1] };
        &self.pairs[start..self.pair_end[i]]
    }

    /// The cables crossing the platform at sample `i` (from 1).
    pub fn platform_crossing(&self, i: usize) -> &[usize] {
        &self.crossing[i]
    }

    /// Whether sample `i` has no interfering pair and no platform crossing.
    pub fn interference_free(&self, i: usize) -> bool {
        self.interference(i).is_empty() && self.crossing[i].is_empty()
    }

    /// The CSV columns: t, x, y, phi, vx, vy, omega, ax, ay, alpha, l1..lk, q1..qm,
    /// qdot1..qdotm, tau1..taum, tension_margin, capacity_margin, wrench_feasible,
    /// interference_free.
    pub fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = [
            "t", "x", "y", "phi", "vx", "vy", "omega", "ax", "ay", "alpha",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        c.extend((1..=self.k).map(|j| format!("l{j}")));
        c.extend((1..=self.m).map(|i| format!("q{i}")));
        c.extend((1..=self.m).map(|i| format!("qdot{i}")));
        c.extend((1..=self.m).map(|i| format!("tau{i}")));
        for s in [
            "tension_margin",
            "capacity_margin",
            "wrench_feasible",
            "interference_free",
        ] {
            c.push(s.to_string());
        }
        c
    }

    /// Sample `i`'s values in the order of [`Path::columns`] (into `row`, cleared first):
    /// `None` where undefined; the flags as 1 or 0.
    pub fn row(&self, i: usize, row: &mut Vec<Option<f64>>) {
        row.clear();
        let def = |v: f64| (!v.is_nan()).then_some(v);
        row.push(Some(self.t[i]));
        row.extend(self.pose[i].iter().map(|&v| Some(v)));
        row.extend(self.velocity[i].iter().map(|&v| Some(v)));
        row.extend(self.acceleration[i].iter().map(|&v| Some(v)));
        row.extend(self.lengths(i).iter().map(|&v| def(v)));
        row.extend(self.actuator_lengths(i).iter().map(|&v| def(v)));
        row.extend(self.actuator_speeds(i).iter().map(|&v| def(v)));
        let tau = &self.tensions[i * self.m..(i + 1) * self.m];
        row.extend(tau.iter().map(|&v| def(v)));
        row.push(self.tension_margin[i]);
        row.push(self.capacity_margin[i]);
        row.push(self.wrench_feasible[i].map(|b| f64::from(u8::from(b))));
        row.push(Some(f64::from(u8::from(self.interference_free(i)))));
    }
}
