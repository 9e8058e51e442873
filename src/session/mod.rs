//! The designer's session: everything the page holds about the designs being edited, in native
//! Rust so that `cargo test` covers it (the wasm layer, `crate::web`, only forwards to it and
//! draws).
//!
//! - [`Session`]: the edit state with every input's raw text ([`Edit`]), its undo/redo history,
//!   the last valid design and its maps ([`Slot`]), the compare partner, the pose, the anchor
//!   picked for dragging, the averaging set, the autosave ([`Session::save_state`],
//!   [`Session::restore_state`]) and the share link ([`Session::share_link`],
//!   [`Session::open_link`], [`crate::link`]).
//! - [`Redraw`]: what a front end has to draw again after a call ([`Session::take_redraw`]).
//! - [`page::Page`]: a session drawn on its canvases ([`canvas`]), for any front end.
//! - [`ExploreRun`]: the candidates of an explorer run, filtered and ranked for the page.
//!
//! The texts shown (summary, hover readout, inspector, CSV) come from [`crate::report`].

pub mod canvas;
pub mod edit;
mod explore;
pub mod forces;
pub mod motion;
pub mod page;
pub mod panel;
mod preview;
pub mod rigid;
mod saved;
mod slot;
pub mod synthesis;
pub mod workers;

pub use edit::{CableEdit, Edit, ForcesEdit, History, WorkspaceEdit, num};
pub use explore::{
    Estimate, ExploreRun, Named, Plot, PlotSpec, Row, RunSpec, Sample, Selection, axis_label,
    candidate_index, evaluate_json, options, parse_index,
};
pub use forces::ForcesPart;
pub use motion::{MotionEdit, MotionPart, MotionState};
pub use preview::{PREVIEW_MS, Preview};
pub use rigid::{OrientationView, RigidGlobal, RigidMaps, RigidPart};
pub use saved::Opened;
pub use slot::{Clock, Slot};
pub use synthesis::{PageResult, SynthState, SynthesisEdit, SynthesisPart};

use crate::design::Design;
use crate::error::{Error, Result};
use crate::grid::AverageOver;
use crate::presets;
use crate::report::{self, GlobalView, Summary};
use serde::Serialize;

/// What has to be drawn again, least to most.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub enum Redraw {
    /// Nothing.
    #[default]
    None,
    /// The robot view (the design's anchors or the anchor picked changed, not its maps).
    Robot,
    /// The robot view and every map (new maps, a new pose, compare mode on or off).
    All,
}

/// One problem of an edit as a front end shows it at its field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Problem {
    /// Design-file path of the field (empty when the problem is not about one field).
    pub field: String,
    /// What is wrong and what to change (without the field's path).
    pub message: String,
    /// The cable (from 0) it is about, when the field alone does not say.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cable: Option<usize>,
    /// The actuator (from 0) it is about.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actuator: Option<usize>,
}

impl From<&Error> for Problem {
    fn from(e: &Error) -> Self {
        let field = match e {
            Error::Field { field, .. } => field.clone(),
            _ => String::new(),
        };
        Problem {
            field,
            message: e.detail(),
            cable: e.cable(),
            actuator: e.actuator(),
        }
    }
}

/// What a front end attaches to an error as data: the field path ("" when none), the cable
/// and actuator it names (from 0) and every problem.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorData {
    /// Design-file path of the field, "" when none.
    pub field: String,
    /// The cable named.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cable: Option<usize>,
    /// The actuator named.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actuator: Option<usize>,
    /// Every problem.
    pub problems: Vec<Problem>,
}

impl ErrorData {
    /// The data of `e`.
    pub fn of(e: &Error) -> ErrorData {
        ErrorData {
            field: e.field_name().unwrap_or("").to_string(),
            cable: e.cable(),
            actuator: e.actuator(),
            problems: e.problems().iter().map(Problem::from).collect(),
        }
    }
}

/// `{id, name}` of a preset, for a front end's list.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresetName {
    /// Its id.
    pub id: &'static str,
    /// The design's name.
    pub name: String,
}

/// Every preset's id and name, the paper's first, then the requirements
/// ([`presets::requirements`], e.g. `synth3b`).
pub fn preset_names() -> Vec<PresetName> {
    let list = presets::all().into_iter().chain(presets::requirements());
    list.map(|p| PresetName {
        id: p.id,
        name: p.design.name,
    })
    .collect()
}

/// Milliseconds since the first call (`Instant`; 0 on wasm, where the page passes its own).
pub fn system_clock() -> f64 {
    #[cfg(not(target_arch = "wasm32"))]
    {
        static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
        START
            .get_or_init(std::time::Instant::now)
            .elapsed()
            .as_secs_f64()
            * 1e3
    }
    #[cfg(target_arch = "wasm32")]
    0.0
}

fn no_preset(what: &str, id: &str) -> Error {
    Error::Usage(format!(
        "{what}: there is no preset \"{id}\": pick one of the list"
    ))
}

/// The designer's state: see the [module docs](self).
#[derive(Debug, Clone)]
pub struct Session {
    edit: Edit,
    preset: String,
    history: History,
    primary: Slot,
    partner: Option<Slot>,
    partner_source: String,
    compare: bool,
    pose: (f64, f64),
    /// The anchor picked (for dragging or the keyboard), by cable.
    selected: Option<usize>,
    /// Cables moved together by the current drag (those sharing the grabbed base anchor).
    drag: Option<Vec<usize>>,
    problems: Vec<Error>,
    over: AverageOver,
    generations: u64,
    clock: Clock,
    redraw: Redraw,
    /// The page's workers, when they compute the maps.
    pool: workers::Pool,
    /// A drag or key-move in progress: the maps computed on the cells the plots show.
    preview: Preview,
    /// The Motion panel's state ([`Session::motion`]).
    motion: MotionState,
    /// The Synthesis panel's run and result ([`synthesis::SynthState`]).
    synth: synthesis::SynthState,
}

impl Session {
    /// A session editing preset `id`, timed by [`system_clock`].
    pub fn new(id: &str) -> Result<Session> {
        Session::with_clock(id, system_clock)
    }

    /// A session editing preset `id`, timed by `clock` (milliseconds).
    pub fn with_clock(id: &str, clock: Clock) -> Result<Session> {
        let design = presets::get(id).ok_or_else(|| no_preset("preset", id))?;
        let primary = Slot::new(design.clone(), AverageOver::Wcw, 1, clock)?;
        let edit = Edit::of(&design);
        Ok(Session {
            history: History::new(edit.clone()),
            edit,
            preset: id.into(),
            pose: primary.centre(),
            primary,
            partner: None,
            partner_source: String::new(),
            compare: false,
            selected: None,
            drag: None,
            problems: Vec::new(),
            over: AverageOver::Wcw,
            generations: 1,
            clock,
            redraw: Redraw::All,
            pool: workers::Pool::default(),
            preview: Preview::default(),
            motion: MotionState::default(),
            synth: synthesis::SynthState::default(),
        })
    }

    /// What has to be drawn since the last call; resets it.
    pub fn take_redraw(&mut self) -> Redraw {
        std::mem::take(&mut self.redraw)
    }

    fn mark(&mut self, r: Redraw) {
        self.redraw = self.redraw.max(r);
    }

    fn generation(&mut self) -> u64 {
        self.generations += 1;
        self.generations
    }

    // ------------------------------------------------------------ reading

    /// Every input's raw text.
    pub fn edit(&self) -> &Edit {
        &self.edit
    }

    /// The problems of the current edit (empty when it is a valid design).
    pub fn problems(&self) -> &[Error] {
        &self.problems
    }

    /// The edited design's slot (its last valid design).
    pub fn primary(&self) -> &Slot {
        &self.primary
    }

    /// The compare partner's slot, once there is one (also while compare mode is off).
    pub fn partner(&self) -> Option<&Slot> {
        self.partner.as_ref()
    }

    /// The slot drawn in row 0 (the edited design) or 1 (the partner, when comparing).
    pub fn slot(&self, row: usize) -> Option<&Slot> {
        match row {
            0 => Some(&self.primary),
            1 => self.partner.as_ref().filter(|_| self.compare),
            _ => None,
        }
    }

    /// The last valid design.
    pub fn design(&self) -> &Design {
        &self.primary.design
    }

    /// The id of the preset last loaded ("" after an import or a link).
    pub fn preset(&self) -> &str {
        &self.preset
    }

    /// Whether compare mode is on.
    pub fn comparing(&self) -> bool {
        self.compare
    }

    /// The partner's source: a preset id, "current" (a copy of the design when compare was
    /// opened) or "" (a design from a link, an import or the explorer).
    pub fn partner_source(&self) -> &str {
        &self.partner_source
    }

    /// The pose of the robot view and the inspector, metres.
    pub fn pose(&self) -> (f64, f64) {
        self.pose
    }

    /// The anchor picked, by cable.
    pub fn selected(&self) -> Option<usize> {
        self.selected
    }

    /// The forces of the last valid design at the pose (the forces panel).
    pub fn forces(&self) -> ForcesPart<'_> {
        ForcesPart::new(&self.primary, self.pose).on_path(self.motion().wrench())
    }

    /// The interaction in progress, if any: while one is, a new design's maps are computed
    /// on the cells the plots show ([`Preview`]); [`Session::settle`] ends it.
    pub fn preview(&mut self) -> &mut Preview {
        &mut self.preview
    }

    /// Ends the interaction: the maps shown, if a preview, are computed again on the whole
    /// grid (on the workers where they are faster), and the global indices with them. Returns
    /// whether there was a preview to replace.
    pub fn settle(&mut self) -> Result<bool> {
        self.preview.end();
        if !self.primary.preview {
            return Ok(false);
        }
        let d = self.primary.design.clone();
        self.set_primary(d)?;
        let pending = self.primary.pending.is_some();
        self.mark(if pending { Redraw::Robot } else { Redraw::All });
        Ok(true)
    }

    /// The page's workers: how many, the routing between them and this thread, and the jobs
    /// they are on ([`workers::Workers`]).
    pub fn workers(&mut self) -> workers::Workers<'_> {
        workers::Workers::new(
            &mut self.pool,
            &mut self.primary,
            &mut self.redraw,
            &mut self.generations,
            self.clock,
        )
    }

    /// The rigid-platform and interference views of the last valid design at the pose.
    pub fn rigid(&self) -> RigidPart<'_> {
        RigidPart::new(&self.primary, self.pose)
    }

    /// What GDI, GSI and GSM average over.
    pub fn average_over(&self) -> AverageOver {
        self.over
    }

    /// The M that the M maps are divided by: the largest over the edited design's map, or over
    /// both rows when comparing.
    pub fn norm(&self) -> f64 {
        let mut n = self.primary.m_max;
        if let Some(p) = self.slot(1) {
            n = n.max(p.m_max);
        }
        n
    }

    // ------------------------------------------------------------ editing

    /// The poses GDI, GSI and GSM average over, for both rows.
    pub fn set_average_over(&mut self, over: AverageOver) {
        self.over = over;
        self.primary.set_over(over);
        if let Some(p) = self.partner.as_mut() {
            p.set_over(over);
        }
    }

    /// Sets one field (a design-file path such as `cables[2].base[0]`) to the text typed. The
    /// text is kept whatever it holds; when the design is then invalid this is
    /// [`Error::Invalid`] with every problem, and the maps keep the last valid design.
    pub fn set_field(&mut self, field: &str, text: &str) -> Result<()> {
        self.edit.set_field(field, text)?;
        self.apply()
    }

    /// Flips c_ij of C.
    pub fn toggle(&mut self, actuator: usize, cable: usize) -> Result<()> {
        self.edit.toggle(actuator, cable)?;
        self.apply_and_checkpoint()
    }

    /// Adds a cable (a copy of the last one, driven by the last actuator).
    pub fn add_cable(&mut self) -> Result<()> {
        self.edit.add_cable()?;
        self.apply_and_checkpoint()
    }

    /// Removes cable j (from 0) and its column of C.
    pub fn remove_cable(&mut self, j: usize) -> Result<()> {
        self.edit.remove_cable(j)?;
        self.selected = None;
        self.apply_and_checkpoint()
    }

    /// Adds an actuator (an empty row of C).
    pub fn add_actuator(&mut self) -> Result<()> {
        self.edit.add_actuator()?;
        self.apply_and_checkpoint()
    }

    /// Removes actuator i (from 0).
    pub fn remove_actuator(&mut self, i: usize) -> Result<()> {
        self.edit.remove_actuator(i)?;
        self.apply_and_checkpoint()
    }

    /// Switches the forces section on or off (recorded for undo).
    pub fn set_forces(&mut self, on: bool) -> Result<()> {
        self.edit.forces.on = on;
        let m = self.edit.transmission.len();
        self.edit.forces.fit(m);
        self.mark(Redraw::All);
        self.apply_and_checkpoint()
    }

    /// Loads a preset into the editor.
    pub fn load_preset(&mut self, id: &str) -> Result<()> {
        let d = presets::get(id).ok_or_else(|| no_preset("preset", id))?;
        self.preset = id.into();
        self.load_design(d)
    }

    /// Loads a design file into the editor; a bad file is the core's error and changes nothing.
    pub fn import_json(&mut self, text: &str) -> Result<()> {
        let d = Design::from_json(text)?;
        self.preset = String::new();
        self.load_design(d)
    }

    fn load_design(&mut self, d: Design) -> Result<()> {
        self.synth = synthesis::SynthState::default(); // a run's result is of the design before
        self.edit = Edit::of(&d);
        self.preview = Preview::default();
        self.selected = None;
        self.set_primary(d)?;
        self.pose = self.primary.centre();
        self.problems.clear();
        self.checkpoint();
        self.mark(Redraw::All);
        Ok(())
    }

    /// Rebuilds the design from the edit state; recomputes when it is valid and differs from
    /// the last valid one.
    fn apply(&mut self) -> Result<()> {
        match self.edit.design() {
            Ok(d) => {
                self.problems.clear();
                if d != self.primary.design {
                    self.set_primary(d)?;
                    // with workers, the maps are drawn when they come back
                    let pending = self.primary.pending.is_some();
                    self.mark(if pending { Redraw::Robot } else { Redraw::All });
                } else {
                    self.mark(Redraw::Robot);
                }
                Ok(())
            }
            Err(e) => {
                self.problems = e.problems().to_vec();
                Err(e)
            }
        }
    }

    fn apply_and_checkpoint(&mut self) -> Result<()> {
        let r = self.apply();
        self.checkpoint();
        r
    }

    fn set_primary(&mut self, d: Design) -> Result<()> {
        let old = self.primary.design.workspace.clone();
        let generation = self.generation();
        // during an interaction, the cells the plots show, on this thread; else the whole
        // grid, here or on the workers
        // (a grid no finer than the plots is computed whole, routed as any edit)
        let (nx, ny) = (d.workspace.nx, d.workspace.ny);
        let cells = (self.preview.cells()).filter(|&(w, h)| w < nx || h < ny);
        match cells {
            Some(_) => self.primary.deferred = false,
            None => (self.pool).route(&mut self.primary, d.workspace.nx * d.workspace.ny),
        }
        self.primary
            .set_design_on(d, generation, self.clock, cells)?;
        if self.primary.preview {
            self.preview.tune(self.primary.compute_ms);
        } else {
            self.pool.routed(&self.primary);
        }
        let ws = &self.primary.design.workspace;
        let (x, y) = self.pose;
        // keep the pose inside the new workspace
        if (ws.x != old.x || ws.y != old.y)
            && (x < ws.x[0] || x > ws.x[1] || y < ws.y[0] || y > ws.y[1])
        {
            self.pose = self.primary.centre();
        }
        Ok(())
    }

    // ------------------------------------------------------------ compare

    /// Turns compare mode on (with the partner chosen last, a copy of the design by default)
    /// or off.
    pub fn set_compare(&mut self, on: bool) -> Result<()> {
        self.compare = on;
        self.mark(Redraw::All);
        if on && self.partner.is_none() {
            let source = match self.partner_source.as_str() {
                "" => "current".to_string(),
                s => s.to_string(),
            };
            return self.set_partner(&source);
        }
        Ok(())
    }

    /// Sets the compare partner: a preset id, or "current" for a copy of the current design.
    pub fn set_partner(&mut self, source: &str) -> Result<()> {
        let d = if source == "current" {
            self.primary.design.clone()
        } else {
            presets::get(source).ok_or_else(|| no_preset("compare", source))?
        };
        self.partner_source = source.into();
        self.set_partner_design(d)
    }

    /// Sets the compare partner from a design file (e.g. a candidate of the explorer).
    pub fn set_partner_json(&mut self, text: &str) -> Result<()> {
        let d = Design::from_json(text)?;
        self.partner_source = String::new();
        self.set_partner_design(d)
    }

    fn set_partner_design(&mut self, d: Design) -> Result<()> {
        self.compare = true;
        self.mark(Redraw::All);
        let (generation, clock) = (self.generation(), self.clock);
        match self.partner.as_mut() {
            Some(p) => p.set_design(d, generation, clock),
            None => {
                self.partner = Some(Slot::new(d, self.over, generation, clock)?);
                Ok(())
            }
        }
    }

    /// One step for the paper's pairs: loads preset `a` and compares it with preset `b`.
    pub fn open_pair(&mut self, a: &str, b: &str) -> Result<()> {
        self.load_preset(a)?;
        self.set_partner(b)
    }

    /// Swaps the edited design and the compare partner (nothing without a partner).
    pub fn swap(&mut self) -> Result<()> {
        let Some(p) = self.partner.as_ref() else {
            return Ok(());
        };
        let other = p.design.clone();
        let mine = self.primary.design.clone();
        let new_partner_source = self.preset.clone();
        let new_preset = if presets::get(&self.partner_source).is_some() {
            self.partner_source.clone()
        } else {
            String::new()
        };
        self.load_design(other)?;
        self.preset = new_preset;
        self.partner_source = new_partner_source;
        self.set_partner_design(mine)
    }

    // ------------------------------------------------------------ pose and anchors

    /// Sets the pose of the robot view, metres.
    pub fn set_pose(&mut self, x: f64, y: f64) -> Result<()> {
        if !x.is_finite() || !y.is_finite() {
            return Err(Error::Usage("pose: give x and y in metres".into()));
        }
        self.pose = (x, y);
        self.mark(Redraw::All);
        Ok(())
    }

    /// The hover readout for pose (x, y) of row `row` ("" outside its grid).
    pub fn hover(&self, row: usize, x: f64, y: f64) -> String {
        let Some(slot) = self.slot(row) else {
            return String::new();
        };
        let label = match (self.compare, row) {
            (false, _) => "",
            (true, 0) => "top: ",
            (true, _) => "bottom: ",
        };
        let mut out = report::hover(&slot.maps, x, y, self.norm(), label);
        rigid::hover_more(&mut out, slot, x, y);
        out
    }

    /// The cables that share cable j's base anchor (as typed), j among them.
    pub fn group_of(&self, j: usize) -> Vec<usize> {
        let Some(c) = self.edit.cables.get(j) else {
            return Vec::new();
        };
        let cables = self.edit.cables.iter().enumerate();
        cables
            .filter(|(_, o)| o.base == c.base)
            .map(|(k, _)| k)
            .collect()
    }

    /// Grabs cable j's base anchor (and the cables sharing it) for a drag.
    pub fn grab(&mut self, j: usize) {
        self.selected = Some(j);
        self.drag = Some(self.group_of(j));
        self.mark(Redraw::Robot);
    }

    /// Whether an anchor is being dragged.
    pub fn dragging(&self) -> bool {
        self.drag.is_some()
    }

    /// Moves the grabbed anchor to (x, y) metres, rounded to the millimetre; returns the
    /// cables moved.
    pub fn drag_to(&mut self, x: f64, y: f64) -> Result<Vec<usize>> {
        let Some(group) = self.drag.clone() else {
            return Ok(Vec::new());
        };
        let (x, y) = ((x * 1000.0).round() / 1000.0, (y * 1000.0).round() / 1000.0);
        self.move_group(&group, x, y)?;
        Ok(group)
    }

    /// Ends a drag and records the edit for undo; returns whether there was one.
    pub fn release(&mut self) -> bool {
        if self.drag.take().is_none() {
            return false;
        }
        self.checkpoint();
        self.mark(Redraw::Robot);
        true
    }

    fn move_group(&mut self, group: &[usize], x: f64, y: f64) -> Result<()> {
        for &j in group {
            if let Some(c) = self.edit.cables.get_mut(j) {
                c.base = [num(x), num(y)];
            }
        }
        self.apply()
    }

    /// Picks the next (delta = 1) or previous (-1) anchor, stepping over the cables that
    /// share the current one; returns its cable.
    pub fn select_anchor(&mut self, delta: i32) -> Option<usize> {
        let k = self.edit.cables.len() as i32;
        if k == 0 {
            return None;
        }
        let mut j = self
            .selected
            .map_or(if delta > 0 { -1 } else { 0 }, |s| s as i32);
        let start = self.selected.and_then(|s| self.edit.cables.get(s));
        let start = start.map(|c| c.base.clone());
        for _ in 0..k {
            j = (j + delta).rem_euclid(k);
            if Some(&self.edit.cables[j as usize].base) != start.as_ref() {
                break;
            }
        }
        self.selected = Some(j as usize);
        self.mark(Redraw::Robot);
        self.selected
    }

    /// Moves the picked anchor (and the cables sharing it) by (dx, dy) metres, records it for
    /// undo and returns the cables moved.
    pub fn nudge(&mut self, dx: f64, dy: f64) -> Result<Vec<usize>> {
        let Some(j) = self.selected else {
            return Ok(Vec::new());
        };
        let group = self.group_of(j);
        let Some(b) = self.primary.design.cables.get(j).map(|c| c.base) else {
            return Ok(Vec::new());
        };
        let r = |v: f64| (v * 1.0e6).round() / 1.0e6;
        let res = self.move_group(&group, r(b[0] + dx), r(b[1] + dy));
        self.checkpoint();
        res.map(|_| group)
    }

    // ------------------------------------------------------------ history

    /// Records the current edit state for undo, if it changed.
    pub fn checkpoint(&mut self) {
        self.history.checkpoint(&self.edit);
    }

    /// Goes back one edit; false when there is none. An undone state that is not a valid
    /// design is kept as typed (see [`Session::problems`]).
    pub fn undo(&mut self) -> Result<bool> {
        self.checkpoint();
        match self.history.undo() {
            Some(e) => self.restore_edit(e).map(|_| true),
            None => Ok(false),
        }
    }

    /// Goes forward one edit; false when there is none.
    pub fn redo(&mut self) -> Result<bool> {
        match self.history.redo() {
            Some(e) => self.restore_edit(e).map(|_| true),
            None => Ok(false),
        }
    }

    fn restore_edit(&mut self, e: Edit) -> Result<()> {
        self.edit = e;
        self.selected = None;
        self.synth.typed = None; // the synthesis text typed was of the edit before
        // An undone state may be invalid: keep it (it is what was typed); the problems say why.
        if self.apply().is_err() {
            self.mark(Redraw::All);
        }
        Ok(())
    }

    /// Whether undo and redo have something to do: `[undo, redo]`.
    pub fn history_state(&self) -> [bool; 2] {
        self.history.state(&self.edit)
    }

    // ------------------------------------------------------------ texts

    /// The text beside the maps; `draw_ms` and `total_ms` are the front end's last drawing
    /// time and drawing plus evaluation.
    pub fn summary(&self, draw_ms: f64, total_ms: f64) -> Summary {
        let p = &self.primary;
        let partner = self.slot(1);
        let g = &p.global;
        let mut status = if p.preview {
            let full = p.maps.grid.full();
            let plot_w = self.preview.plot.map_or(p.maps.grid.nx, |c| c.0);
            let coarse = plot_w as f64 / p.maps.grid.nx as f64;
            let cells = report::group_thousands(p.maps.grid.poses());
            let mut s = format!(
                "preview: {cells} poses ({} × {} of the {} × {} grid: ",
                p.maps.grid.nx, p.maps.grid.ny, full.nx, full.ny
            );
            s.push_str(&if coarse > 1.0 {
                format!("coarser, a cell per {coarse:.1} × {coarse:.1} pixels, to keep up)")
            } else {
                "a cell a pixel)".to_string()
            });
            s.push_str(&format!(
                " in {:.1} ms, drawn in {:.1} ms; the whole grid and the global indices follow \
                 when you pause",
                p.compute_ms, draw_ms
            ));
            s
        } else {
            let mut s = format!(
                "{} poses ({} × {}) in {:.1} ms, drawn in {:.1} ms",
                report::group_thousands(g.poses),
                p.maps.grid.nx,
                p.maps.grid.ny,
                p.compute_ms,
                draw_ms
            );
            s.push_str(&format!(" ({})", self.pool.label()));
            s
        };
        if let Some(q) = partner {
            let n = report::group_thousands(q.global.poses);
            status.push_str(&format!("; compared with {n} poses"));
        }
        if !self.problems.is_empty() {
            status.push_str(" — the maps show the last valid design");
        }
        let [can_undo, can_redo] = self.history_state();
        let view = |s: &Slot| {
            let mut v = GlobalView::of(&s.global);
            rigid::table_cells(&mut v, &s.rigid_global);
            v
        };
        Summary {
            name: p.design.name.clone(),
            partner_name: partner.map(|q| q.design.name.clone()),
            global: view(p),
            partner: partner.map(view),
            ratio: partner.map(|q| {
                let mut v = GlobalView::ratio(g, &q.global);
                rigid::table_ratios(&mut v, &p.rigid_global, &q.rigid_global);
                v
            }),
            m_max: format!("{:.3}", self.norm()),
            status,
            compute_ms: p.compute_ms,
            draw_ms,
            total_ms,
            can_undo,
            can_redo,
            valid: self.problems.is_empty(),
            updating: p.preview || p.pending.is_some(),
        }
    }

    /// The inspector's text at the pose.
    pub fn inspect(&self) -> String {
        self.motion().inspect()
    }

    /// The edited design's maps as CSV, with `interference_free` and, with a phi range,
    /// `orientation_fraction` columns.
    pub fn csv(&self) -> String {
        rigid::csv(&self.primary)
    }

    /// The 2 x 2 figure of the edited design as SVG; in compare mode both designs, a row each,
    /// with the ratios of their global indices.
    pub fn figure_svg(&self) -> String {
        use crate::render::figure::{CompareRow, compare, figure};
        fn row(s: &Slot) -> CompareRow<'_> {
            CompareRow {
                design: &s.design,
                maps: &s.maps,
                global: &s.global,
            }
        }
        let p = &self.primary;
        let (doc, rows) = match self.slot(1) {
            Some(q) => (compare(&[row(p), row(q)]), vec![p, q]),
            None => (figure(&p.design, &p.maps, &p.global), vec![p]),
        };
        forces::with_force_maps(doc, &rows).text
    }
}
