//! The forces section of an [`super::Edit`] as typed ([`ForcesEdit`]); the force analysis the
//! page shows is [`crate::session::forces`]'s.
//!
//! Field paths are the design file's: `forces.tension.min` (every actuator) or
//! `forces.tension.min[i]`, `forces.load.force[0]`, `forces.load.at[1]`, `forces.load.moment`,
//! `forces.tolerance.force[0]`, `forces.tolerance.moment`; and three of the page's own:
//! `forces.on` (`true`/`false`: the design has a `forces` section or not),
//! `forces.tension.per_actuator` (`true`/`false`) and `forces.payload` (kg: fills
//! `forces.load.force` with the weight in a vertical plane, [0, -9.81 m]).

use super::parse::{Parser, num, short};
use crate::design::{Forces, PerActuator};
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Standard gravity of the payload shortcut, m/s^2 (the 9.81).
pub const G: f64 = 9.81;

/// The forces inputs as typed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForcesEdit {
    /// Whether the design has a `forces` section.
    pub on: bool,
    /// Whether the bounds are given per actuator (else one value, kept in every entry).
    pub per_actuator: bool,
    /// tau_min per actuator.
    pub min: Vec<String>,
    /// tau_max per actuator.
    pub max: Vec<String>,
    /// Load force x, y (N).
    pub force: [String; 2],
    /// Where it acts, platform frame (m; rigid only; "" for none).
    pub at: [String; 2],
    /// Extra moment (N m; rigid only; "" for none).
    pub moment: String,
    /// Tolerance half-widths x, y (N).
    pub tolerance: [String; 2],
    /// Moment tolerance (N m; rigid only; "" for none).
    pub tolerance_moment: String,
    /// The payload (kg) last typed into the shortcut; cleared when the force is edited.
    #[serde(default)]
    pub payload: String,
}

fn pair(v: Option<[f64; 2]>) -> [String; 2] {
    v.map_or_else(|| [String::new(), String::new()], |p| p.map(num))
}

impl ForcesEdit {
    /// The inputs showing a design's `forces` section (defaults, switched off, without one).
    pub fn of(f: Option<&Forces>, m: usize) -> ForcesEdit {
        let Some(f) = f else {
            return ForcesEdit {
                on: false,
                per_actuator: false,
                min: vec!["5".into(); m],
                max: vec!["50".into(); m],
                force: ["0".into(), "0".into()],
                at: pair(None),
                moment: String::new(),
                tolerance: ["0".into(), "0".into()],
                tolerance_moment: String::new(),
                payload: String::new(),
            };
        };
        let per = |p: &PerActuator| p.values(m).into_iter().map(num).collect();
        ForcesEdit {
            on: true,
            per_actuator: matches!(f.tension.min, PerActuator::List(_))
                || matches!(f.tension.max, PerActuator::List(_)),
            min: per(&f.tension.min),
            max: per(&f.tension.max),
            force: f.load.force.map(num),
            at: pair(f.load.at),
            moment: f.load.moment.map(num).unwrap_or_default(),
            tolerance: f.tolerance.force.map(num),
            tolerance_moment: f.tolerance.moment.map(num).unwrap_or_default(),
            payload: String::new(),
        }
    }

    /// The `forces` section (None when off); parse problems go to `p`. `at` and the moments
    /// are left out of a point platform's section (kept as typed).
    pub(crate) fn section(&self, p: &mut Parser, rigid: bool) -> Option<Forces> {
        if !self.payload.trim().is_empty() {
            let _ = p.number("forces.payload".into(), &self.payload, KG);
        }
        if !self.on {
            return None;
        }
        let bounds = |p: &mut Parser, which: &str, v: &[String]| {
            if self.per_actuator {
                let list = v.iter().enumerate();
                let f = |(i, t): (usize, &String)| {
                    p.number(format!("forces.tension.{which}[{i}]"), t, NEWTONS)
                };
                let list: Vec<f64> = list.map(f).collect();
                // one value for all is written as one number, as the design file allows
                match list.first() {
                    Some(&v0) if list.iter().all(|&v| v == v0) => PerActuator::Uniform(v0),
                    _ => PerActuator::List(list),
                }
            } else {
                let t = v.first().map_or("", String::as_str);
                PerActuator::Uniform(p.number(format!("forces.tension.{which}"), t, NEWTONS))
            }
        };
        let (min, max) = (bounds(p, "min", &self.min), bounds(p, "max", &self.max));
        let xy = |p: &mut Parser, path: &str, t: &[String; 2], what: &str| {
            [0, 1].map(|a| p.number(format!("{path}[{a}]"), &t[a], what))
        };
        let force = xy(p, "forces.load.force", &self.force, NEWTONS);
        let tolerance = xy(p, "forces.tolerance.force", &self.tolerance, NEWTONS);
        let given = |t: &[String; 2]| t.iter().any(|s| !s.trim().is_empty());
        let at = (rigid && given(&self.at)).then(|| xy(p, "forces.load.at", &self.at, METRES));
        let opt = |p: &mut Parser, path: &str, t: &str| {
            (rigid && !t.trim().is_empty()).then(|| p.number(path.into(), t, MOMENT))
        };
        let moment = opt(p, "forces.load.moment", &self.moment);
        let dm = opt(p, "forces.tolerance.moment", &self.tolerance_moment);
        Some(Forces::from_parts(
            (min, max),
            force,
            at,
            moment,
            tolerance,
            dm,
        ))
    }

    /// Sets one field of the section (`rest` is the path after `forces.`); false for an
    /// unknown one.
    pub(crate) fn set(&mut self, rest: &str, text: String) -> bool {
        let flag = |t: &str| t == "true" || t == "on" || t == "1";
        if let Some(which) = rest.strip_prefix("tension.") {
            let (name, index) = match which.split_once('[') {
                Some((n, i)) => (n, i.strip_suffix(']').and_then(|i| i.parse::<usize>().ok())),
                None => (which, None),
            };
            if name == "per_actuator" {
                self.per_actuator = flag(&text);
                return true;
            }
            let v = match name {
                "min" => &mut self.min,
                "max" => &mut self.max,
                _ => return false,
            };
            match index {
                Some(i) => match v.get_mut(i) {
                    Some(s) => *s = text,
                    None => return false,
                },
                None if which.contains('[') => return false,
                None => v.iter_mut().for_each(|s| *s = text.clone()),
            }
            return true;
        }
        let slot = match rest {
            "on" => {
                self.on = flag(&text);
                return true;
            }
            "payload" => return self.set_payload(text),
            "load.force[0]" | "load.force[1]" => {
                self.payload.clear();
                &mut self.force[usize::from(rest.ends_with("[1]"))]
            }
            "load.at[0]" => &mut self.at[0],
            "load.at[1]" => &mut self.at[1],
            "load.moment" => &mut self.moment,
            "tolerance.force[0]" => &mut self.tolerance[0],
            "tolerance.force[1]" => &mut self.tolerance[1],
            "tolerance.moment" => &mut self.tolerance_moment,
            _ => return false,
        };
        *slot = text;
        true
    }

    /// The payload shortcut: a mass in kg that reads fills the force with its weight.
    fn set_payload(&mut self, text: String) -> bool {
        if let Ok(kg) = text.trim().parse::<f64>()
            && kg.is_finite()
        {
            self.force = ["0".into(), num(-G * kg)];
            self.on = true;
        }
        self.payload = text;
        true
    }

    /// Makes the bounds one per actuator of `m` (a saved state of an older page has none).
    pub(crate) fn fit(&mut self, m: usize) {
        for (v, d) in [(&mut self.min, "5"), (&mut self.max, "50")] {
            let fill = v.first().cloned().unwrap_or_else(|| d.into());
            v.resize(m, fill);
        }
    }

    /// One more actuator: its bounds are the last one's.
    pub(crate) fn add_actuator(&mut self) {
        for v in [&mut self.min, &mut self.max] {
            let last = v.last().cloned().unwrap_or_else(|| "0".into());
            v.push(last);
        }
    }

    /// Actuator i removed.
    pub(crate) fn remove_actuator(&mut self, i: usize) {
        for v in [&mut self.min, &mut self.max] {
            if i < v.len() {
                v.remove(i);
            }
        }
    }
}

const NEWTONS: &str = "a force in newtons";
const METRES: &str = "a coordinate in metres";
const MOMENT: &str = "a moment in newton metres";
const KG: &str = "a mass in kilograms";

/// The message of an unknown forces field.
pub(crate) fn unknown(field: &str) -> Error {
    Error::internal(format!(
        "the page sent an edit of an unknown field \"{}\"",
        short(field)
    ))
}
