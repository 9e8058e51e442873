//! The page's Synthesis panel (issue 17): the design's `synthesis` section edited as part of
//! the session's edit model (undo, autosave, share link), a run's live progress and its
//! result (the top designs, the certificate), and loading a top design into the editor.
//!
//! - [`SynthState`]: what the panel holds beside the edit (from [`Session::synth`]);
//! - [`default_requirement`]: the section "Set up a synthesis" creates from a design;
//! - [`PageResult`], [`run`]: a run as the page's worker does it and hands back;
//! - [`draw`]: the overlays on the maps (region, certificate) and on the robot view (anchor
//!   boxes, the best design so far).
//! - [`matrices`]: the section's `transmission` as a list of matrices, as text and back;
//! - [`SynthesisPart::fields`]: every field's text as the panel shows it (the text typed
//!   that the section could not take kept while its problem is pending).
//!
//! The [`Session`] methods (`setup_synthesis`, `set_synthesis_field`, `set_synthesis_region`,
//! `synthesis_job`, `synthesis_progress`, `synthesis_done`, `synthesis_cancel`,
//! `load_top_design`) are defined here.

pub mod draw;
pub mod matrices;

use super::edit::short;
use super::{Redraw, Session, num};
use crate::design::Design;
use crate::error::{Error, Result};
use crate::synthesis::spec::{
    Actuators, Box2, Budget, Objective, Region, Require, Synthesis, TransmissionChoice,
    TransmissionKind,
};
use crate::synthesis::{
    Certificate, Live, LiveReport, Options, ParetoPoint, TopDesign, synthesize_live,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What the page shows of a finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PageResult {
    /// The design found (a complete design file, its `synthesis` section kept).
    pub design: Design,
    /// Its objective on the search's finest sample.
    pub objective: f64,
    /// The proof over the whole region.
    pub certificate: Certificate,
    /// The best designs, one per C, best first.
    pub top: Vec<TopDesign>,
    /// Designs evaluated.
    pub evaluations: u64,
    /// Seconds the run took (the front end's clock).
    pub seconds: f64,
    /// With a range of actuators: the best objective per count that beats every smaller one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto: Option<Vec<ParetoPoint>>,
}

/// Runs the synthesis of `design` (its `synthesis` section) as `cdpr synth --evaluations N
/// --seed S` does (same options, same result), timed by `clock` (ms), `progress` hearing
/// the live report.
pub fn run(
    design: &Design,
    evaluations: Option<u64>,
    seed: Option<u64>,
    clock: fn() -> f64,
    progress: Option<LiveReport<'_>>,
) -> Result<PageResult> {
    let opts = Options {
        seed,
        evaluations,
        ..Options::default()
    };
    let t0 = clock();
    let out = synthesize_live(design, &opts, progress)?;
    Ok(PageResult {
        design: out.design,
        objective: out.objective,
        certificate: out.certificate,
        top: out.top,
        evaluations: out.evaluations,
        seconds: (clock() - t0) / 1e3,
        pareto: out.pareto,
    })
}

/// The panel's state beside the edit: a run's live report and its result.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SynthState {
    /// The last live report of the run in progress.
    pub live: Option<Live>,
    /// Whether a run is in progress.
    pub running: bool,
    /// The last run's result.
    pub result: Option<PageResult>,
    /// The anchor box being dragged in the robot view, and where it was at the grab.
    pub grabbed: Option<(usize, Box2)>,
    /// A field whose text the section could not take (not a number, not 0/1, ...), kept to
    /// show it as typed while its problem is pending ([`SynthesisPart::fields`]); a valid
    /// edit, undo and redo forget it.
    pub typed: Option<(String, String)>,
}

fn mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// The requirement "Set up a synthesis" creates for `d`: the middle 40 % of the workspace
/// along x and y, each anchor free along the edge of the anchors' bounding frame it sits on
/// (at a corner, the first cable there along the top or bottom edge, the next along the side;
/// an anchor inside the frame stays where it is), the design's actuators, any C, the default
/// objective and budget, seed 1.
pub fn default_requirement(d: &Design) -> Synthesis {
    let w = &d.workspace;
    let mid = |r: [f64; 2]| {
        let (c, h) = (0.5 * (r[0] + r[1]), 0.2 * (r[1] - r[0]));
        [mm(c - h), mm(c + h)]
    };
    let bases: Vec<[f64; 2]> = d.cables.iter().map(|c| c.base).collect();
    let lo = |a: usize| bases.iter().map(|b| b[a]).fold(f64::INFINITY, f64::min);
    let hi = |a: usize| bases.iter().map(|b| b[a]).fold(f64::NEG_INFINITY, f64::max);
    let (x, y) = ([lo(0), hi(0)], [lo(1), hi(1)]);
    let mut seen: Vec<[f64; 2]> = Vec::new();
    let anchors = bases
        .iter()
        .map(|&b| {
            let on_x = b[1] == y[0] || b[1] == y[1]; // on the bottom or top edge
            let on_y = b[0] == x[0] || b[0] == x[1]; // on a side
            let earlier = seen.iter().filter(|&&s| s == b).count();
            seen.push(b);
            let along_x = on_x && (!on_y || earlier % 2 == 0);
            if along_x && x[1] > x[0] {
                Box2 { x, y: [b[1]; 2] }
            } else if on_y && y[1] > y[0] {
                Box2 { x: [b[0]; 2], y }
            } else {
                Box2::point(b)
            }
        })
        .collect();
    Synthesis {
        region: Region {
            x: mid(w.x),
            y: mid(w.y),
            phi_range: None,
        },
        anchors,
        platform: None,
        actuators: Some(Actuators::Count(d.actuator_count())),
        transmission: TransmissionChoice::Kind(TransmissionKind::Any),
        objective: None,
        require: Require::default(),
        budget: Some(Budget {
            evaluations: crate::synthesis::spec::DEFAULT_EVALUATIONS,
        }),
        seed: 1,
    }
}

fn parse_f64(field: &str, text: &str) -> Result<f64> {
    let t = text.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(Error::field(
            field,
            format!(
                "\"{}\" is not a number: give metres (or radians for φ)",
                short(t)
            ),
        )),
    }
}

fn parse_u64(field: &str, text: &str, what: &str) -> Result<u64> {
    let t = text.trim();
    t.parse::<u64>().map_err(|_| {
        Error::field(
            field,
            format!("\"{}\" is not a whole number: give {what}", short(t)),
        )
    })
}

/// A count of actuators (`4`) or a range (`3-5`, `3..5`, `[3, 5]`).
fn parse_actuators(field: &str, text: &str) -> Result<Actuators> {
    let what = "a number of actuators (4) or a range (3-5)";
    let t = text.trim().trim_start_matches('[').trim_end_matches(']');
    let t = t.replace("..", "-");
    let bad = || Error::field(field, format!("\"{}\" is not {what}", short(text.trim())));
    if t.trim_start().starts_with('-') {
        return Err(bad());
    }
    let parts: Vec<&str> = t
        .split(['-', ','])
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .collect();
    let n = |p: &str| parse_u64(field, p, what).map(|v| v.min(usize::MAX as u64) as usize);
    match parts[..] {
        [m] => Ok(Actuators::Count(n(m)?)),
        [lo, hi] => Ok(Actuators::Range([n(lo)?, n(hi)?])),
        _ => Err(bad()),
    }
}

fn unknown(field: &str) -> Error {
    Error::internal(format!(
        "the page sent an edit of an unknown synthesis field \"{}\"",
        short(field)
    ))
}

/// `[i]` at the start of `s` and what follows.
fn index_of(s: &str) -> Option<(usize, &str)> {
    let (i, rest) = s.strip_prefix('[')?.split_once(']')?;
    Some((i.parse().ok()?, rest))
}

/// The bound `[0]` or `[1]` of `rest`.
fn bound(rest: &str) -> Option<usize> {
    match rest {
        "[0]" => Some(0),
        "[1]" => Some(1),
        _ => None,
    }
}

/// Sets the field of `s` at `path` (after `synthesis.`) to `text`.
fn set_in(s: &mut Synthesis, path: &str, text: &str) -> Result<()> {
    let field = format!("synthesis.{path}");
    let f = field.as_str();
    let blank = text.trim().is_empty();
    if let Some(rest) = path.strip_prefix("region.") {
        let (name, b) = rest.split_at(rest.find('[').ok_or_else(|| unknown(f))?);
        let b = bound(b).ok_or_else(|| unknown(f))?;
        match name {
            "x" => s.region.x[b] = parse_f64(f, text)?,
            "y" => s.region.y[b] = parse_f64(f, text)?,
            "phi_range" if blank => s.region.phi_range = None,
            "phi_range" => {
                let v = parse_f64(f, text)?;
                let mut r = s.region.phi_range.unwrap_or([v, v]);
                r[b] = v;
                s.region.phi_range = Some(r);
            }
            _ => return Err(unknown(f)),
        }
        return Ok(());
    }
    let boxes = match path.split_at(path.find('[').unwrap_or(0)) {
        ("anchors", rest) => Some((Some(&mut s.anchors), rest)),
        ("platform", rest) => Some((s.platform.as_mut(), rest)),
        _ => None,
    };
    if let Some((list, rest)) = boxes {
        let (j, rest) = index_of(rest).ok_or_else(|| unknown(f))?;
        let bx = (list.and_then(|l| l.get_mut(j))).ok_or_else(|| unknown(f))?;
        let (name, b) = rest.split_at(rest.find('[').ok_or_else(|| unknown(f))?);
        let b = bound(b).ok_or_else(|| unknown(f))?;
        match name {
            ".x" => bx.x[b] = parse_f64(f, text)?,
            ".y" => bx.y[b] = parse_f64(f, text)?,
            _ => return Err(unknown(f)),
        }
        return Ok(());
    }
    match path {
        "actuators" => s.actuators = Some(parse_actuators(f, text)?),
        "transmission" => {
            s.transmission = match text {
                "any" => TransmissionChoice::Kind(TransmissionKind::Any),
                "fixed" => TransmissionChoice::Kind(TransmissionKind::Fixed),
                _ => TransmissionChoice::List(matrices::parse(f, text)?),
            }
        }
        "objective" => {
            s.objective = match text {
                "" => None,
                "capacity" => Some(Objective::Capacity),
                "wcw" => Some(Objective::Wcw),
                "gdi" => Some(Objective::Gdi),
                _ => return Err(unknown(f)),
            }
        }
        "budget.evaluations" => {
            let n = parse_u64(f, text, "the design evaluations the run may spend")?;
            s.budget = Some(Budget { evaluations: n });
        }
        "seed" => s.seed = parse_u64(f, text, "the seed, a whole number 0 or more")?,
        "require.min_anchor_spacing" => {
            s.require.min_anchor_spacing = if blank { 0.0 } else { parse_f64(f, text)? }
        }
        "require.interference_free" => {
            s.require.interference_free = match text {
                "true" => true,
                "false" => false,
                _ => return Err(unknown(f)),
            }
        }
        _ => return Err(unknown(f)),
    }
    Ok(())
}

impl Session {
    /// The Synthesis panel's reads (the section as edited, a run's state, the job to run).
    pub fn synthesis(&self) -> SynthesisPart<'_> {
        SynthesisPart { s: self }
    }

    /// The Synthesis panel's edits and a run's reports.
    pub fn synthesis_edit(&mut self) -> SynthesisEdit<'_> {
        SynthesisEdit { s: self }
    }
}

/// The Synthesis panel's reads (the section as edited, a run's state, the job to run), as
/// [`Session::synthesis`] lends them.
pub struct SynthesisPart<'a> {
    s: &'a Session,
}

impl<'a> SynthesisPart<'a> {
    /// The Synthesis panel's state (a run's live report and result).
    pub fn state(&self) -> &'a SynthState {
        &self.s.synth
    }

    /// The `synthesis` section as edited (`None` when the design has none).
    pub fn section(&self) -> Option<&'a Synthesis> {
        self.s.edit.kept.synthesis.as_ref()
    }

    /// The panel's fields as text, by design-file path (`synthesis.region.x[0]`,
    /// `synthesis.anchors[3].y[1]`, `synthesis.platform[0].x[0]` when the platform points
    /// are free, `synthesis.transmission`: `any`, `fixed` or the list's text
    /// ([`matrices::text`]), `synthesis.require.interference_free`: `true` or `false`, ...);
    /// the text typed that the section could not take in place of its field's value while
    /// its problem is pending. `None` without a section.
    pub fn fields(&self) -> Option<BTreeMap<String, String>> {
        let sec = self.section()?;
        let mut f = BTreeMap::new();
        let mut put = |k: String, v: String| {
            f.insert(format!("synthesis.{k}"), v);
        };
        let r = &sec.region;
        for b in 0..2 {
            put(format!("region.x[{b}]"), num(r.x[b]));
            put(format!("region.y[{b}]"), num(r.y[b]));
            put(
                format!("region.phi_range[{b}]"),
                r.phi_range.map_or_else(String::new, |p| num(p[b])),
            );
        }
        let no_boxes = Vec::new();
        let lists = [
            ("anchors", &sec.anchors),
            ("platform", sec.platform.as_ref().unwrap_or(&no_boxes)),
        ];
        for (name, boxes) in lists {
            for (j, bx) in boxes.iter().enumerate() {
                for b in 0..2 {
                    put(format!("{name}[{j}].x[{b}]"), num(bx.x[b]));
                    put(format!("{name}[{j}].y[{b}]"), num(bx.y[b]));
                }
            }
        }
        put(
            "actuators".into(),
            match sec.actuators {
                None => String::new(),
                Some(Actuators::Count(m)) => m.to_string(),
                Some(Actuators::Range([lo, hi])) => format!("{lo}-{hi}"),
            },
        );
        put(
            "transmission".into(),
            match &sec.transmission {
                TransmissionChoice::Kind(TransmissionKind::Any) => "any".into(),
                TransmissionChoice::Kind(TransmissionKind::Fixed) => "fixed".into(),
                TransmissionChoice::List(l) => matrices::text(l),
            },
        );
        put(
            "objective".into(),
            match sec.objective {
                None => "",
                Some(Objective::Capacity) => "capacity",
                Some(Objective::Wcw) => "wcw",
                Some(Objective::Gdi) => "gdi",
            }
            .into(),
        );
        put("budget.evaluations".into(), sec.evaluations().to_string());
        put("seed".into(), sec.seed.to_string());
        put(
            "require.min_anchor_spacing".into(),
            num(sec.require.min_anchor_spacing),
        );
        put(
            "require.interference_free".into(),
            sec.require.interference_free.to_string(),
        );
        if let Some((field, text)) = &self.s.synth.typed
            && let Some(v) = f.get_mut(field)
            && self
                .s
                .problems
                .iter()
                .any(|p| p.field_name() == Some(field))
        {
            *v = text.clone();
        }
        Some(f)
    }

    /// The anchor box whose drawn rectangle (grown by `reach` metres) holds (x, y) metres,
    /// the smallest such box first (a point box inside a segment's wins).
    pub fn box_at(&self, x: f64, y: f64, reach: f64) -> Option<usize> {
        let sec = self.s.synthesis().section()?;
        let area = |b: &Box2| (b.x[1] - b.x[0]) + (b.y[1] - b.y[0]);
        (sec.anchors.iter().enumerate())
            .filter(|(_, b)| {
                (b.x[0] - reach..=b.x[1] + reach).contains(&x)
                    && (b.y[0] - reach..=b.y[1] + reach).contains(&y)
            })
            .min_by(|a, b| area(a.1).total_cmp(&area(b.1)))
            .map(|(j, _)| j)
    }

    /// The design file a run starts from: the last valid design, which must have a
    /// `synthesis` section and no problem pending.
    pub fn job(&self) -> Result<String> {
        if !self.s.problems.is_empty() {
            return Err(Error::Usage(
                "synthesis: the design has problems (marked at their fields): fix them first"
                    .into(),
            ));
        }
        let d = &self.s.primary.design;
        if d.synthesis.is_none() {
            return Err(Error::field(
                "synthesis",
                "is missing: set up a synthesis first",
            ));
        }
        Ok(d.to_json())
    }
}

/// The Synthesis panel's edits and a run's reports, as [`Session::synthesis_edit`] lends them.
pub struct SynthesisEdit<'a> {
    s: &'a mut Session,
}

impl<'a> SynthesisEdit<'a> {
    /// "Set up a synthesis": gives the design the [`default_requirement`] of its last valid
    /// design (one undoable edit); nothing when it has a section already.
    pub fn setup(&mut self) -> Result<()> {
        if self.s.edit.kept.synthesis.is_some() {
            return Ok(());
        }
        self.s.edit.kept.synthesis = Some(default_requirement(&self.s.primary.design));
        self.s.synth.typed = None;
        self.s.mark(Redraw::All);
        self.s.apply_and_checkpoint()
    }

    /// Removes the `synthesis` section (one undoable edit).
    pub fn remove(&mut self) -> Result<()> {
        self.s.edit.kept.synthesis = None;
        self.s.synth.typed = None;
        self.s.mark(Redraw::All);
        self.s.apply_and_checkpoint()
    }

    /// Sets one field of the section (a design-file path such as `synthesis.region.x[0]`,
    /// `synthesis.anchors[3].y[1]`, `synthesis.platform[0].x[1]`, `synthesis.objective`) to
    /// the text typed, recorded for undo. Text the section cannot take (not a number, a
    /// matrix entry other than 0 or 1, ...) changes nothing, is the field's problem and is
    /// kept as typed ([`SynthesisPart::fields`]) until a valid edit, undo or redo; a value
    /// the requirement refuses (min > max, a region outside the workspace, a matrix without
    /// a 1 in a column, ...) is kept and the core's problem is shown at its field, as for any
    /// other field.
    ///
    /// `synthesis.transmission` takes `any`, `fixed`, the text of a list of matrices
    /// ([`matrices::parse`]) or `list`: the list of the design's own C, when the section's
    /// transmission is not a list already.
    pub fn set_field(&mut self, field: &str, text: &str) -> Result<()> {
        let path = field
            .strip_prefix("synthesis.")
            .ok_or_else(|| unknown(field))?;
        let Some(mut s) = self.s.edit.kept.synthesis.clone() else {
            return Err(Error::field(
                "synthesis",
                "is missing: set up a synthesis first",
            ));
        };
        let own;
        let text = match (path, &s.transmission) {
            ("transmission", TransmissionChoice::List(l)) if text == "list" => {
                own = matrices::text(l);
                own.as_str()
            }
            ("transmission", _) if text == "list" => {
                own = matrices::text(std::slice::from_ref(&self.s.primary.design.transmission));
                own.as_str()
            }
            _ => text,
        };
        self.s.synth.typed = None;
        if let Err(e) = set_in(&mut s, path, text) {
            if let Error::Field { .. } = e {
                self.s.synth.typed = Some((field.into(), text.into()));
                self.s.problems = vec![e.clone()];
                self.s.mark(Redraw::Robot);
                return Err(Error::Invalid(vec![e]));
            }
            return Err(e);
        }
        self.s.edit.kept.synthesis = Some(s);
        self.s.mark(Redraw::All);
        self.s.apply_and_checkpoint()
    }

    /// Frees the platform points of a rigid design (one undoable edit): each a box around
    /// the design's point, a tenth of the largest platform point's distance from the
    /// reference point (at least 1 mm) either way, the corners rounded to the millimetre.
    /// Nothing when the section has platform boxes already; refused for a point platform.
    pub fn free_platform(&mut self) -> Result<()> {
        let d = &self.s.primary.design;
        if d.platform != crate::design::Platform::Rigid {
            return Err(Error::internal(
                "the page freed the platform points of a point platform, which has none",
            ));
        }
        let points: Vec<[f64; 2]> = d.cables.iter().map(|c| c.platform_point()).collect();
        let reach = points.iter().map(|b| b[0].hypot(b[1])).fold(0.0, f64::max);
        let h = mm(0.1 * reach).max(0.001);
        let Some(s) = self.s.edit.kept.synthesis.as_mut() else {
            return Err(Error::field(
                "synthesis",
                "is missing: set up a synthesis first",
            ));
        };
        if s.platform.is_some() {
            return Ok(());
        }
        let around = |v: f64| [mm(v - h), mm(v + h)];
        s.platform = Some(
            (points.iter())
                .map(|b| Box2 {
                    x: around(b[0]),
                    y: around(b[1]),
                })
                .collect(),
        );
        self.s.synth.typed = None;
        self.s.mark(Redraw::All);
        self.s.apply_and_checkpoint()
    }

    /// Removes the platform boxes: the platform points fixed again (one undoable edit).
    pub fn fix_platform(&mut self) -> Result<()> {
        let Some(s) = self.s.edit.kept.synthesis.as_mut() else {
            return Ok(());
        };
        if s.platform.take().is_none() {
            return Ok(());
        }
        self.s.synth.typed = None;
        self.s.mark(Redraw::All);
        self.s.apply_and_checkpoint()
    }

    /// Sets the region's x and y ranges (metres, rounded to the millimetre; the order of the
    /// corners does not matter), one undoable edit: a rectangle dragged on a map.
    pub fn set_region(&mut self, x: [f64; 2], y: [f64; 2]) -> Result<()> {
        if !(x.iter().chain(&y)).all(|v| v.is_finite()) {
            return Err(Error::internal(
                "the page drew a region whose corners are not numbers",
            ));
        }
        let Some(s) = self.s.edit.kept.synthesis.as_mut() else {
            return Err(Error::field(
                "synthesis",
                "is missing: set up a synthesis first",
            ));
        };
        let sorted = |r: [f64; 2]| [mm(r[0].min(r[1])), mm(r[0].max(r[1]))];
        (s.region.x, s.region.y) = (sorted(x), sorted(y));
        self.s.synth.typed = None;
        self.s.mark(Redraw::All);
        self.s.apply_and_checkpoint()
    }

    /// Grabs anchor box `j` for a drag ([`Session::move_synthesis_box`]).
    pub fn grab_box(&mut self, j: usize) -> Result<()> {
        let Some(b) = self.s.synthesis().section().and_then(|s| s.anchors.get(j)) else {
            return Err(Error::internal(format!(
                "the page grabbed anchor box {}, which is not there",
                j + 1
            )));
        };
        self.s.synth.grabbed = Some((j, *b));
        Ok(())
    }

    /// Moves the grabbed anchor box to where it was at the grab plus (dx, dy) metres (its
    /// size kept, the corners rounded to the millimetre); recorded for undo at
    /// [`Session::release_synthesis_box`].
    pub fn move_box(&mut self, dx: f64, dy: f64) -> Result<()> {
        let Some((j, b0)) = self.s.synth.grabbed else {
            return Ok(());
        };
        if !dx.is_finite() || !dy.is_finite() {
            return Err(Error::internal(
                "the page moved an anchor box by a distance that is not a number",
            ));
        }
        let Some(b) = (self.s.edit.kept.synthesis.as_mut()).and_then(|s| s.anchors.get_mut(j))
        else {
            return Ok(());
        };
        b.x = b0.x.map(|v| mm(v + dx));
        b.y = b0.y.map(|v| mm(v + dy));
        self.s.synth.typed = None;
        self.s.mark(Redraw::Robot);
        self.s.apply()
    }

    /// Ends a box drag, recorded for undo; whether there was one.
    pub fn release_box(&mut self) -> bool {
        if self.s.synth.grabbed.take().is_none() {
            return false;
        }
        self.s.checkpoint();
        self.s.mark(Redraw::All);
        true
    }

    /// A run started: forgets the last result.
    pub fn started(&mut self) {
        self.s.synth = SynthState {
            running: true,
            typed: self.s.synth.typed.take(),
            ..SynthState::default()
        };
        self.s.mark(Redraw::All);
    }

    /// The run's live report (the best design so far is drawn in the robot view; nothing
    /// when no run is in progress).
    pub fn progress(&mut self, live: Live) {
        if self.s.synth.running {
            self.s.synth.live = Some(live);
            self.s.mark(Redraw::Robot);
        }
    }

    /// The run's result (the certificate is drawn on the maps); false, and nothing kept, when
    /// no run is in progress (another design was loaded since it started).
    pub fn done(&mut self, r: PageResult) -> bool {
        if !self.s.synth.running {
            return false;
        }
        self.s.synth = SynthState {
            result: Some(r),
            typed: self.s.synth.typed.take(),
            ..SynthState::default()
        };
        self.s.mark(Redraw::All);
        true
    }

    /// The run was cancelled: nothing of it is kept, the design is untouched.
    pub fn cancel(&mut self) {
        self.s.synth = SynthState {
            typed: self.s.synth.typed.take(),
            ..SynthState::default()
        };
        self.s.mark(Redraw::All);
    }

    /// Loads top design `i` of the last result into the editor, one undoable edit (undo
    /// brings back the design before it). The pose is kept when it stays inside.
    pub fn load_top(&mut self, i: usize) -> Result<()> {
        let Some(r) = self.s.synth.result.as_ref() else {
            return Err(Error::internal(
                "the page loaded a top design before a run finished",
            ));
        };
        let Some(t) = r.top.get(i) else {
            return Err(Error::internal(format!(
                "the page loaded top design {}, which the run does not have",
                i + 1
            )));
        };
        let mut d = r.design.clone();
        for (j, c) in d.cables.iter_mut().enumerate() {
            if let Some(a) = t.anchors.get(j) {
                c.base = *a;
            }
            if let Some(b) = t.platform.as_ref().and_then(|p| p.get(j)) {
                c.platform = Some(*b);
            }
        }
        d.transmission = t.transmission.clone();
        self.s.edit = super::Edit::of(&d);
        self.s.synth.typed = None;
        self.s.selected = None;
        self.s.mark(Redraw::All);
        self.s.apply_and_checkpoint()
    }
}

/// The text of a number as the panel's inputs show it.
pub fn text(v: f64) -> String {
    num(v)
}
