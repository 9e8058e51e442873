//! The `synthesis` section of the design file ([`Synthesis`]) and its validation
//! ([`validate`]), which [`crate::Design::validate`] calls: every message names the field
//! (`synthesis.region.x`, `synthesis.anchors[3].y`, ...) and says what to change.

use crate::design::limits::{MAX_ACTUATORS, MAX_COORDINATE, MAX_PHI_RANGE};
use crate::design::{Design, PerActuator, Platform};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Most design evaluations a run may be given (about ten minutes on one core at the
/// measured speed of the point kernel; more is a budget that would not end).
pub const MAX_EVALUATIONS: u64 = 50_000_000;

/// The evaluations of a run whose section gives no `budget`.
pub const DEFAULT_EVALUATIONS: u64 = 20_000;

/// A per-coordinate box: `x` = [min, max], `y` = [min, max], metres (a point or a segment is
/// a box of zero width).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Box2 {
    /// [min, max] of x, metres.
    pub x: [f64; 2],
    /// [min, max] of y, metres.
    pub y: [f64; 2],
}

impl Box2 {
    /// The box of one point.
    pub fn point(p: [f64; 2]) -> Box2 {
        Box2 {
            x: [p[0], p[0]],
            y: [p[1], p[1]],
        }
    }

    /// The point of the box nearest `p`.
    pub fn clamp(&self, p: [f64; 2]) -> [f64; 2] {
        [
            p[0].clamp(self.x[0], self.x[1]),
            p[1].clamp(self.y[0], self.y[1]),
        ]
    }
}

/// The required workspace: a rectangle and, for a rigid platform, a range of orientations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// [x_min, x_max], metres.
    pub x: [f64; 2],
    /// [y_min, y_max], metres.
    pub y: [f64; 2],
    /// [lo, hi], radians (rigid platforms only; default the workspace's phi alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi_range: Option<[f64; 2]>,
}

/// The number of actuators: one value, or a range [lo, hi] (a Pareto front of actuators
/// against the objective).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Actuators {
    /// Exactly this many.
    Count(usize),
    /// Every count from lo to hi.
    Range([usize; 2]),
}

impl Actuators {
    /// [lo, hi].
    pub fn range(self) -> [usize; 2] {
        match self {
            Actuators::Count(m) => [m, m],
            Actuators::Range(r) => r,
        }
    }
}

/// `"any"` or `"fixed"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TransmissionKind {
    /// Every C of the explorer for k cables and the actuators, up to relabelling.
    Any,
    /// The design's own C.
    Fixed,
}

/// Which transmission matrices the search may return.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TransmissionChoice {
    /// `"any"` or `"fixed"`.
    Kind(TransmissionKind),
    /// These matrices (each m x k, entries 0 or 1).
    List(Vec<Vec<Vec<u8>>>),
}

impl Default for TransmissionChoice {
    fn default() -> Self {
        TransmissionChoice::Kind(TransmissionKind::Any)
    }
}

/// What the search maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// The smallest capacity margin over the region, N (needs `forces`).
    Capacity,
    /// The smallest wrench-closure margin over the region, radians (scale-free).
    Wcw,
    /// The mean dexterity over the region, subject to the region being feasible.
    Gdi,
}

/// Constraints every candidate must meet.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Require {
    /// No two cables touch at the sampled poses of the region.
    #[serde(default)]
    pub interference_free: bool,
    /// Least distance between two anchors, metres.
    #[serde(default)]
    pub min_anchor_spacing: f64,
}

impl Require {
    fn is_default(&self) -> bool {
        *self == Require::default()
    }
}

/// How much work a run may do.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// Most designs evaluated on the region's sample.
    pub evaluations: u64,
}

/// The optional `synthesis` section: the requirement a design is synthesised for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Synthesis {
    /// The required workspace.
    pub region: Region,
    /// Where each cable's base anchor may go, one box per cable.
    pub anchors: Vec<Box2>,
    /// Where each cable's platform point may go (rigid platforms; default: fixed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platform: Option<Vec<Box2>>,
    /// Actuators of the returned C (default: the design's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuators: Option<Actuators>,
    /// `"any"` (default), `"fixed"` or a list of matrices.
    #[serde(default)]
    pub transmission: TransmissionChoice,
    /// Default: `capacity` when the design has `forces`, else `wcw`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<Objective>,
    /// Constraints.
    #[serde(default, skip_serializing_if = "Require::is_default")]
    pub require: Require,
    /// Default [`DEFAULT_EVALUATIONS`] evaluations.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<Budget>,
    /// The seed of the search's random numbers.
    #[serde(default)]
    pub seed: u64,
}

impl Synthesis {
    /// The objective, its default filled in.
    pub fn objective_for(&self, design: &Design) -> Objective {
        self.objective.unwrap_or(if design.forces.is_some() {
            Objective::Capacity
        } else {
            Objective::Wcw
        })
    }

    /// [lo, hi] actuators, the default filled in.
    pub fn actuator_range(&self, design: &Design) -> [usize; 2] {
        match (&self.transmission, self.actuators) {
            (TransmissionChoice::Kind(TransmissionKind::Fixed), _) | (_, None) => {
                let m = design.actuator_count();
                [m, m]
            }
            (_, Some(a)) => a.range(),
        }
    }

    /// The budget, the default filled in.
    pub fn evaluations(&self) -> u64 {
        self.budget.map_or(DEFAULT_EVALUATIONS, |b| b.evaluations)
    }

    /// [lo, hi] of the orientations of the region (the workspace's phi alone by default, and
    /// 0 for a point platform).
    pub fn phi_range(&self, design: &Design) -> [f64; 2] {
        match design.platform {
            Platform::Point => [0.0, 0.0],
            Platform::Rigid => self
                .region
                .phi_range
                .unwrap_or([design.workspace.phi, design.workspace.phi]),
        }
    }
}

fn bad(field: impl Into<String>, message: impl Into<String>) -> Error {
    Error::field(field, message)
}

fn check_interval(field: &str, r: [f64; 2], unit: &str) -> Result<()> {
    for (a, v) in r.iter().enumerate() {
        if !v.is_finite() || v.abs() > MAX_COORDINATE {
            return Err(bad(
                format!("{field}[{a}]"),
                format!("is not a usable number: give {unit} within {MAX_COORDINATE:e}"),
            ));
        }
    }
    if r[0] > r[1] {
        return Err(bad(
            field,
            format!(
                "[{}, {}] has min > max: put the smaller bound first",
                r[0], r[1]
            ),
        ));
    }
    Ok(())
}

fn check_boxes(field: &str, boxes: &[Box2], k: usize) -> Result<()> {
    if boxes.len() != k {
        return Err(bad(
            field,
            format!(
                "has {} boxes but there are {k} cables: give one box per cable",
                boxes.len()
            ),
        ));
    }
    for (j, b) in boxes.iter().enumerate() {
        check_interval(&format!("{field}[{j}].x"), b.x, "metres")?;
        check_interval(&format!("{field}[{j}].y"), b.y, "metres")?;
    }
    Ok(())
}

/// Checks a `synthesis` section against its design (which has passed its own checks).
pub fn validate(design: &Design, s: &Synthesis) -> Result<()> {
    validate_region(design, s)?;
    let k = design.cable_count();
    check_boxes("synthesis.anchors", &s.anchors, k)?;
    if let Some(p) = &s.platform {
        if design.platform == Platform::Point {
            return Err(bad(
                "synthesis.platform",
                "a point platform has no platform points: remove it, or set platform to \"rigid\"",
            ));
        }
        check_boxes("synthesis.platform", p, k)?;
    }
    validate_transmission(design, s)?;
    let objective = s.objective_for(design);
    if objective == Objective::Capacity && design.forces.is_none() {
        return Err(bad(
            "synthesis.objective",
            "capacity needs a forces section (tension bounds and the load): add one, or use \
             \"wcw\" or \"gdi\"",
        ));
    }
    let sp = s.require.min_anchor_spacing;
    if !sp.is_finite() || !(0.0..=MAX_COORDINATE).contains(&sp) {
        return Err(bad(
            "synthesis.require.min_anchor_spacing",
            "is not a usable distance: give metres, 0 or more",
        ));
    }
    let e = s.evaluations();
    if e == 0 || e > MAX_EVALUATIONS {
        return Err(bad(
            "synthesis.budget.evaluations",
            format!("is {e}: give between 1 and {MAX_EVALUATIONS} design evaluations"),
        ));
    }
    Ok(())
}

fn validate_region(design: &Design, s: &Synthesis) -> Result<()> {
    let w = &design.workspace;
    for (name, r, ws) in [("x", s.region.x, w.x), ("y", s.region.y, w.y)] {
        let field = format!("synthesis.region.{name}");
        check_interval(&field, r, "metres")?;
        if r[0] >= r[1] {
            return Err(bad(
                field,
                format!(
                    "[{}, {}] is empty: the first bound must be smaller than the second",
                    r[0], r[1]
                ),
            ));
        }
        if r[0] < ws[0] || r[1] > ws[1] {
            return Err(bad(
                field,
                format!(
                    "[{}, {}] is outside the workspace's [{}, {}]: shrink the region or widen \
                     workspace.{name}",
                    r[0], r[1], ws[0], ws[1]
                ),
            ));
        }
    }
    if let Some(r) = s.region.phi_range {
        let field = "synthesis.region.phi_range";
        if design.platform == Platform::Point {
            return Err(bad(
                field,
                "a point platform has no orientation: remove it, or set platform to \"rigid\"",
            ));
        }
        for (a, v) in r.iter().enumerate() {
            if !v.is_finite() || v.abs() > MAX_PHI_RANGE {
                return Err(bad(
                    format!("{field}[{a}]"),
                    "is not a usable angle: give radians between -2 pi and 2 pi",
                ));
            }
        }
        if r[0] > r[1] {
            return Err(bad(
                field,
                format!("[{}, {}] has min > max: put the smaller first", r[0], r[1]),
            ));
        }
    }
    Ok(())
}

fn validate_transmission(design: &Design, s: &Synthesis) -> Result<()> {
    let k = design.cable_count();
    let top = k.min(MAX_ACTUATORS);
    if let Some(a) = s.actuators {
        let [lo, hi] = a.range();
        if lo < 1 || hi > top || lo > hi {
            return Err(bad(
                "synthesis.actuators",
                format!(
                    "{a:?} is not within 1..={top}: give a count of actuators from 1 to the \
                     {k} cables, or a range [lo, hi] with lo <= hi"
                ),
            ));
        }
    }
    if let TransmissionChoice::List(list) = &s.transmission {
        if list.is_empty() || list.len() > 10_000 {
            return Err(bad(
                "synthesis.transmission",
                "give between 1 and 10000 matrices, or \"any\" or \"fixed\"",
            ));
        }
        for (q, c) in list.iter().enumerate() {
            let mut d = design.clone();
            d.transmission = c.clone();
            d.forces = None;
            d.axial_stiffness = crate::design::AxialStiffness::Uniform(1.0);
            d.synthesis = None;
            // the matrix's own field: `transmission[2][5]` of the design is
            // `synthesis.transmission[q][2][5]` of the section
            d.validate().map_err(|e| match e {
                Error::Field { field, message, .. } => {
                    let rest = field.strip_prefix("transmission").unwrap_or("");
                    bad(format!("synthesis.transmission[{q}]{rest}"), message)
                }
                other => other,
            })?;
            if let Some(a) = s.actuators {
                let [lo, hi] = a.range();
                if !(lo..=hi).contains(&c.len()) {
                    let want = if lo == hi {
                        format!("{lo}")
                    } else {
                        format!("{lo} to {hi}")
                    };
                    return Err(bad(
                        format!("synthesis.transmission[{q}]"),
                        format!(
                            "has {} rows but synthesis.actuators asks for {want}: give {want} \
                             rows (one per actuator), or change actuators",
                            c.len()
                        ),
                    ));
                }
            }
        }
    }
    let [lo, hi] = s.actuator_range(design);
    let m = design.actuator_count();
    if let Some(f) = &design.forces {
        for (name, b) in [("min", &f.tension.min), ("max", &f.tension.max)] {
            if matches!(b, PerActuator::List(_)) && (lo != m || hi != m) {
                return Err(bad(
                    format!("forces.tension.{name}"),
                    "is a list per actuator but synthesis.actuators asks for another count: \
                     give one number for every actuator",
                ));
            }
        }
        let listed = [&f.tension.min, &f.tension.max]
            .iter()
            .any(|b| matches!(b, PerActuator::List(_)));
        if let TransmissionChoice::List(list) = &s.transmission
            && listed
            && list.iter().any(|c| c.len() != m)
        {
            return Err(bad(
                "forces.tension",
                "is a list per actuator but a matrix of synthesis.transmission has another \
                 count of actuators: give one number for every actuator",
            ));
        }
    }
    Ok(())
}
