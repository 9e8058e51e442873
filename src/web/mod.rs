//! The wasm-bindgen layer of the page: thin handles over the core and the renderer.
//!
//! - [`App`]: the page. It owns the edit state (every input's raw text, see [`edit`]), the last
//!   valid design of each compared slot, their maps and global indices, and draws the robot view
//!   and the maps onto the page's canvases. JS sends edits as field paths and text and gets small
//!   results back.
//! - [`DesignHandle`]: one design built from a JS object or a design file, for scripts and tests.
//!
//! Every exported function that can fail returns a JS `Error` carrying the core's message, with
//! `field` (the design-file path of the field, when there is one) and `problems` (every
//! `{field, message}` found) attached, so the page can mark the field.

pub mod edit;
mod explore;
mod view;

use crate::design::Design;
use crate::error::Error;
use crate::grid::{self, AverageOver, GlobalIndices, MapKind, Maps};
use crate::link;
use crate::presets;
use crate::robot::Robot;
use edit::{Edit, Problem};
use serde::{Deserialize, Serialize};
use view::{MapCanvas, RobotCanvas};
use wasm_bindgen::prelude::*;

/// Installs the panic hook; nothing else happens at start-up.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// A JS `Error` with the message, and `field` and `problems` attached.
pub(crate) fn js_error(message: &str, problems: &[Problem]) -> JsValue {
    let e = js_sys::Error::new(message);
    let field = problems.first().map(|p| p.field.as_str()).unwrap_or("");
    let _ = js_sys::Reflect::set(&e, &"field".into(), &field.into());
    if let Ok(v) = serde_wasm_bindgen::to_value(problems) {
        let _ = js_sys::Reflect::set(&e, &"problems".into(), &v);
    }
    e.into()
}

/// The core's error as a JS `Error`.
pub(crate) fn core_error(e: &Error) -> JsValue {
    js_error(&e.to_string(), &[Problem::from(e)])
}

fn problems_error(problems: &[Problem]) -> JsValue {
    let mut msg = match problems.first() {
        Some(p) if p.field.is_empty() => p.message.clone(),
        Some(p) => format!("{}: {}", p.field, p.message),
        None => "the design is not valid".into(),
    };
    if problems.len() > 1 {
        msg.push_str(&format!(" (and {} more)", problems.len() - 1));
    }
    js_error(&msg, problems)
}

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsValue> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| js_error(&format!("internal: {e}"), &[]))
}

fn now() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// `{id, name}` of every preset, the paper's first.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct P {
        id: &'static str,
        name: String,
    }
    let list: Vec<P> = presets::all()
        .into_iter()
        .map(|p| P {
            id: p.id,
            name: p.design.name,
        })
        .collect();
    to_js(&list)
}

/// The colour of actuator i as "#rrggbb" (the robot view's and the C editor's).
#[wasm_bindgen(js_name = actuatorColour)]
pub fn actuator_colour(i: usize) -> String {
    crate::render::palette::actuator_css(i)
}

/// Global indices as the page shows them.
#[derive(Debug, Clone, Serialize)]
struct GlobalView {
    gdi: String,
    gsi: String,
    gsm: String,
    wcw: String,
    poses: usize,
    wrench_closure_poses: usize,
}

fn fmt4(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{v:.4}"))
}

impl GlobalView {
    fn of(g: &GlobalIndices) -> GlobalView {
        GlobalView {
            gdi: fmt4(g.gdi),
            gsi: fmt4(g.gsi),
            gsm: fmt4(g.gsm),
            wcw: fmt4(Some(g.wcw)),
            poses: g.poses,
            wrench_closure_poses: g.wrench_closure_poses,
        }
    }

    fn ratio(a: &GlobalIndices, b: &GlobalIndices) -> GlobalView {
        let r = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) if y != 0.0 => Some(x / y),
            _ => None,
        };
        GlobalView {
            gdi: fmt4(r(a.gdi, b.gdi)),
            gsi: fmt4(r(a.gsi, b.gsi)),
            gsm: fmt4(r(a.gsm, b.gsm)),
            wcw: fmt4(r(Some(a.wcw), Some(b.wcw))),
            poses: 0,
            wrench_closure_poses: 0,
        }
    }
}

/// One design on the page: its last valid design, maps and global indices, and its row of maps.
struct Slot {
    design: Design,
    robot: Robot,
    maps: Maps,
    /// Sums over the grid and over its wrench-closure poses, so the averaging set can change
    /// without recomputing.
    acc: grid::Accumulator,
    /// The set GDI, GSI and GSM average over.
    over: AverageOver,
    global: GlobalIndices,
    segments: Vec<[[f64; 2]; 2]>,
    m_max: f64,
    canvases: Vec<MapCanvas>,
    /// Counts the recomputations, so that a panel refills its pixels only for new maps.
    generation: u64,
    compute_ms: f64,
}

impl Slot {
    fn new(design: Design, canvases: Vec<MapCanvas>) -> Result<Slot, Error> {
        let t0 = now();
        let robot = Robot::new(&design)?;
        let g = grid::Grid::of(&robot);
        let (maps, acc) = grid::evaluate(&robot, &g);
        let mut s = Slot {
            design,
            robot,
            acc,
            over: AverageOver::Wcw,
            global: acc.global(AverageOver::Wcw),
            segments: Vec::new(),
            m_max: 0.0,
            maps,
            canvases,
            generation: 1,
            compute_ms: 0.0,
        };
        s.finish();
        s.compute_ms = now() - t0;
        Ok(s)
    }

    /// Averages GDI, GSI and GSM over `over` from now on.
    fn set_over(&mut self, over: AverageOver) {
        self.over = over;
        self.global = self.acc.global(over);
    }

    fn finish(&mut self) {
        self.segments =
            crate::render::contour::wcw_boundary(&self.maps.wrench_closure, &self.maps.grid);
        self.m_max = self.maps.max(MapKind::StiffnessMagnitude);
    }

    /// Recomputes for a new design; reuses the map buffers when the grid size is unchanged.
    fn set_design(&mut self, design: Design) -> Result<(), Error> {
        let t0 = now();
        let robot = Robot::new(&design)?;
        let g = grid::Grid::of(&robot);
        let acc = if g.nx == self.maps.grid.nx && g.ny == self.maps.grid.ny {
            self.maps.grid = g;
            grid::evaluate_rows(
                &robot,
                &g,
                0..g.ny,
                Some(grid::MapRows {
                    dexterity: &mut self.maps.dexterity,
                    stiffness_index: &mut self.maps.stiffness_index,
                    stiffness_magnitude: &mut self.maps.stiffness_magnitude,
                    wrench_closure: &mut self.maps.wrench_closure,
                    forces: None,
                }),
            )
        } else {
            let (maps, acc) = grid::evaluate(&robot, &g);
            self.maps = maps;
            acc
        };
        self.acc = acc;
        self.global = acc.global(self.over);
        self.design = design;
        self.robot = robot;
        self.finish();
        self.generation += 1;
        self.compute_ms = now() - t0;
        Ok(())
    }
}

/// What the page keeps in localStorage and in undo history besides the edit.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Saved {
    edit: Edit,
    /// The last valid design (what the maps showed), for an edit that is not valid yet.
    #[serde(default)]
    design: Option<Design>,
    #[serde(default)]
    preset: String,
    #[serde(default)]
    compare: bool,
    #[serde(default)]
    partner: Option<Design>,
    #[serde(default)]
    partner_source: String,
    #[serde(default)]
    pose: Option<(f64, f64)>,
}

/// The page: the edit state, the compared designs, and the canvases it draws on.
#[wasm_bindgen]
pub struct App {
    edit: Edit,
    preset: String,
    history: Vec<Edit>,
    cursor: usize,
    primary: Slot,
    partner: Option<Slot>,
    partner_source: String,
    partner_canvases: Option<Vec<MapCanvas>>,
    compare: bool,
    pose: Option<(f64, f64)>,
    robot_canvas: RobotCanvas,
    /// Cables moved together by the current drag (those sharing the grabbed base anchor).
    drag: Option<Vec<usize>>,
    selected: Option<usize>,
    last_draw_ms: f64,
    last_total_ms: f64,
    problems: Vec<Problem>,
    /// The tallest a map canvas may be (CSS px), from the last [`App::layout`].
    map_max_h: Option<f64>,
    /// The poses GDI, GSI and GSM average over, for both rows.
    over: AverageOver,
}

const MAP_IDS: [&str; 4] = [
    "dexterity",
    "stiffness_index",
    "stiffness_magnitude",
    "wrench_closure",
];

fn map_canvases(prefix: &str) -> Result<Vec<MapCanvas>, JsValue> {
    MAP_IDS
        .iter()
        .map(|id| MapCanvas::by_id(&format!("{prefix}{id}")))
        .collect()
}

#[wasm_bindgen]
impl App {
    /// Builds the page's state from a preset id and finds its canvases (`#robot`,
    /// `#map-<kind>` and `#map2-<kind>` for compare mode).
    #[wasm_bindgen(constructor)]
    pub fn new(preset: &str) -> Result<App, JsValue> {
        let design = presets::get(preset).ok_or_else(|| {
            js_error(
                &format!("preset: there is no preset \"{preset}\": pick one of the list"),
                &[],
            )
        })?;
        let primary =
            Slot::new(design.clone(), map_canvases("map-")?).map_err(|e| core_error(&e))?;
        let edit = Edit::of(&design);
        let mut app = App {
            history: vec![edit.clone()],
            cursor: 0,
            edit,
            preset: preset.into(),
            primary,
            partner: None,
            partner_source: String::new(),
            partner_canvases: Some(map_canvases("map2-")?),
            compare: false,
            pose: None,
            robot_canvas: RobotCanvas::by_id("robot")?,
            drag: None,
            selected: None,
            last_draw_ms: 0.0,
            last_total_ms: 0.0,
            problems: Vec::new(),
            map_max_h: None,
            over: AverageOver::Wcw,
        };
        app.pose = Some(app.centre());
        Ok(app)
    }

    /// The poses GDI, GSI and GSM average over: `"wcw"` (the wrench-closure poses, W of
    /// eq. 12, as in the paper's Table 1) or `"grid"` (every pose of the grid).
    #[wasm_bindgen(js_name = setAverageOver)]
    pub fn set_average_over(&mut self, over: &str) -> Result<(), JsValue> {
        self.over = match over {
            "wcw" => AverageOver::Wcw,
            "grid" => AverageOver::Grid,
            _ => {
                return Err(js_error(
                    &format!("average over: \"{over}\" is neither \"wcw\" nor \"grid\""),
                    &[],
                ));
            }
        };
        self.primary.set_over(self.over);
        if let Some(p) = self.partner.as_mut() {
            p.set_over(self.over);
        }
        Ok(())
    }

    /// `"wcw"` or `"grid"`: what GDI, GSI and GSM average over.
    #[wasm_bindgen(js_name = averageOver)]
    pub fn average_over(&self) -> String {
        match self.over {
            AverageOver::Wcw => "wcw",
            AverageOver::Grid => "grid",
        }
        .into()
    }

    fn centre(&self) -> (f64, f64) {
        let w = &self.primary.design.workspace;
        (0.5 * (w.x[0] + w.x[1]), 0.5 * (w.y[0] + w.y[1]))
    }

    /// Sizes every canvas to its box on the page and redraws everything. With `max_map_h`
    /// (CSS px) no map canvas is taller than that: the page passes what fits its window (or
    /// its frame, when embedded); without it the maps follow their boxes' widths alone.
    pub fn layout(&mut self, max_map_h: Option<f64>) -> Result<(), JsValue> {
        self.map_max_h = max_map_h.filter(|h| h.is_finite() && *h > 0.0);
        self.robot_canvas.fit();
        view::fit_row(&mut self.primary, self.map_max_h);
        if let Some(p) = self.partner.as_mut() {
            view::fit_row(p, self.map_max_h);
        }
        self.redraw(true)
    }

    /// The edit state, every input's raw text: `{name, platform, cables: [{base: [x, y],
    /// platform: [x, y]}], transmission, stiffness, workspace: {x, y, nx, ny, phi_deg}}`.
    #[wasm_bindgen(js_name = editState)]
    pub fn edit_state(&self) -> Result<JsValue, JsValue> {
        to_js(&self.edit)
    }

    /// The problems of the current edit (empty when the design is valid).
    pub fn problems(&self) -> Result<JsValue, JsValue> {
        to_js(&self.problems)
    }

    /// Sets one field (a design-file path such as `cables[2].base[0]`) to the text typed. The
    /// text is kept whatever it holds; when the design is then invalid this throws an `Error`
    /// naming the field, and the maps keep the last valid design.
    #[wasm_bindgen(js_name = setField)]
    pub fn set_field(&mut self, field: &str, text: &str) -> Result<(), JsValue> {
        self.edit
            .set_field(field, text)
            .map_err(|e| core_error(&e))?;
        self.apply()
    }

    /// Flips c_ij of C.
    pub fn toggle(&mut self, actuator: usize, cable: usize) -> Result<(), JsValue> {
        self.edit
            .toggle(actuator, cable)
            .map_err(|e| core_error(&e))?;
        self.apply_and_checkpoint()
    }

    /// Adds a cable (a copy of the last one, driven by the last actuator).
    #[wasm_bindgen(js_name = addCable)]
    pub fn add_cable(&mut self) -> Result<(), JsValue> {
        self.edit.add_cable().map_err(|e| core_error(&e))?;
        self.apply_and_checkpoint()
    }

    /// Removes cable j (0-based) and its column of C.
    #[wasm_bindgen(js_name = removeCable)]
    pub fn remove_cable(&mut self, j: usize) -> Result<(), JsValue> {
        self.edit.remove_cable(j).map_err(|e| core_error(&e))?;
        self.selected = None;
        self.apply_and_checkpoint()
    }

    /// Adds an actuator (an empty row of C: toggle a cell to drive a cable).
    #[wasm_bindgen(js_name = addActuator)]
    pub fn add_actuator(&mut self) -> Result<(), JsValue> {
        self.edit.add_actuator().map_err(|e| core_error(&e))?;
        self.apply_and_checkpoint()
    }

    /// Removes actuator i (0-based).
    #[wasm_bindgen(js_name = removeActuator)]
    pub fn remove_actuator(&mut self, i: usize) -> Result<(), JsValue> {
        self.edit.remove_actuator(i).map_err(|e| core_error(&e))?;
        self.apply_and_checkpoint()
    }

    /// Loads a preset into the editor.
    #[wasm_bindgen(js_name = loadPreset)]
    pub fn load_preset(&mut self, id: &str) -> Result<(), JsValue> {
        let d = presets::get(id).ok_or_else(|| {
            js_error(
                &format!("preset: there is no preset \"{id}\": pick one of the list"),
                &[],
            )
        })?;
        self.preset = id.into();
        self.load_design(d)
    }

    /// Loads a design file (JSON text) into the editor; a bad file throws the core's message
    /// and changes nothing.
    #[wasm_bindgen(js_name = importJson)]
    pub fn import_json(&mut self, text: &str) -> Result<(), JsValue> {
        let d = Design::from_json(text).map_err(|e| core_error(&e))?;
        self.preset = String::new();
        self.load_design(d)
    }

    fn load_design(&mut self, d: Design) -> Result<(), JsValue> {
        self.edit = Edit::of(&d);
        self.selected = None;
        self.set_primary(d)?;
        self.pose = Some(self.centre());
        self.problems.clear();
        self.checkpoint();
        self.redraw(false)
    }

    /// The last valid design as a design file.
    #[wasm_bindgen(js_name = designJson)]
    pub fn design_json(&self) -> String {
        self.primary.design.to_json()
    }

    /// The compare partner's design file, if comparing.
    #[wasm_bindgen(js_name = partnerJson)]
    pub fn partner_json(&self) -> Option<String> {
        self.partner.as_ref().map(|p| p.design.to_json())
    }

    /// The id of the preset last loaded ("" after an import or a link).
    #[wasm_bindgen(getter)]
    pub fn preset(&self) -> String {
        self.preset.clone()
    }

    /// Whether compare mode is on.
    #[wasm_bindgen(getter)]
    pub fn comparing(&self) -> bool {
        self.compare
    }

    /// The compare partner's source: a preset id, "current" (a copy of the design when compare
    /// was opened) or "" (a design from a link, an import or the explorer).
    #[wasm_bindgen(getter, js_name = partnerSource)]
    pub fn partner_source(&self) -> String {
        self.partner_source.clone()
    }

    /// Turns compare mode on (with the partner chosen last, Fig. 4a by default) or off.
    #[wasm_bindgen(js_name = setCompare)]
    pub fn set_compare(&mut self, on: bool) -> Result<(), JsValue> {
        self.compare = on;
        if on && self.partner.is_none() {
            let source = if self.partner_source.is_empty() {
                "current".to_string()
            } else {
                self.partner_source.clone()
            };
            return self.set_partner(&source);
        }
        self.redraw(false)
    }

    /// Sets the compare partner: a preset id, or "current" for a copy of the current design.
    #[wasm_bindgen(js_name = setPartner)]
    pub fn set_partner(&mut self, source: &str) -> Result<(), JsValue> {
        let d = if source == "current" {
            self.primary.design.clone()
        } else {
            presets::get(source).ok_or_else(|| {
                js_error(
                    &format!("compare: there is no preset \"{source}\": pick one of the list"),
                    &[],
                )
            })?
        };
        self.partner_source = source.into();
        self.set_partner_design(d)
    }

    /// Sets the compare partner from a design file (e.g. a candidate of the explorer).
    #[wasm_bindgen(js_name = setPartnerJson)]
    pub fn set_partner_json(&mut self, text: &str) -> Result<(), JsValue> {
        let d = Design::from_json(text).map_err(|e| core_error(&e))?;
        self.partner_source = String::new();
        self.set_partner_design(d)
    }

    fn set_partner_design(&mut self, d: Design) -> Result<(), JsValue> {
        self.compare = true;
        match self.partner.as_mut() {
            Some(p) => p.set_design(d).map_err(|e| core_error(&e))?,
            None => {
                let mut canvases = match self.partner_canvases.take() {
                    Some(c) => c,
                    None => map_canvases("map2-")?,
                };
                for c in canvases.iter_mut() {
                    c.invalidate();
                }
                let t0 = now();
                let mut slot = Slot::new(d, canvases).map_err(|e| core_error(&e))?;
                slot.set_over(self.over);
                slot.compute_ms = now() - t0;
                view::fit_row(&mut slot, self.map_max_h);
                self.partner = Some(slot);
            }
        }
        self.redraw(false)
    }

    /// One click for the paper's pairs: loads preset `a` into the editor and compares it
    /// with preset `b` (Fig. 5: "fig3a", "fig4a"; Fig. 6: "fig3b", "fig4b").
    #[wasm_bindgen(js_name = openPair)]
    pub fn open_pair(&mut self, a: &str, b: &str) -> Result<(), JsValue> {
        self.load_preset(a)?;
        self.set_partner(b)
    }

    /// Swaps the edited design and the compare partner.
    pub fn swap(&mut self) -> Result<(), JsValue> {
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

    /// Pose of the robot view (set by clicking a map), metres.
    #[wasm_bindgen(js_name = setPose)]
    pub fn set_pose(&mut self, x: f64, y: f64) -> Result<(), JsValue> {
        if !x.is_finite() || !y.is_finite() {
            return Err(js_error("pose: give x and y in metres", &[]));
        }
        self.pose = Some((x, y));
        self.redraw(false)
    }

    /// The pose (x, y) under pixel (px, py) of a map canvas of row `row` (0 or 1), if inside
    /// its plot area.
    #[wasm_bindgen(js_name = poseAt)]
    pub fn pose_at(&self, row: usize, px: f64, py: f64) -> Option<Vec<f64>> {
        let slot = self.slot(row)?;
        let c = slot.canvases.first()?;
        c.to_pose(px, py, &slot.maps.grid).map(|(x, y)| vec![x, y])
    }

    /// Clicking a map: sets the robot pose to the pose under the pixel; returns whether it was
    /// inside the plot area.
    #[wasm_bindgen(js_name = clickMap)]
    pub fn click_map(&mut self, row: usize, px: f64, py: f64) -> Result<bool, JsValue> {
        match self.pose_at(row, px, py) {
            Some(p) => {
                self.set_pose(p[0], p[1])?;
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// The readout for pixel (px, py) of a map of row `row`: pose and the four local values,
    /// or "" outside the plot area.
    pub fn hover(&self, row: usize, px: f64, py: f64) -> String {
        let Some(slot) = self.slot(row) else {
            return String::new();
        };
        let Some(c) = slot.canvases.first() else {
            return String::new();
        };
        let g = &slot.maps.grid;
        let Some((x, y)) = c.to_pose(px, py, g) else {
            return String::new();
        };
        let Some((i, r)) = g.cell_of(x, y) else {
            return String::new();
        };
        let p = r * g.nx + i;
        let m = &slot.maps;
        let v = |k: MapKind| m.get(k, p);
        let f3 = |o: Option<f64>| o.map_or_else(|| "undefined".to_string(), |v| format!("{v:.3}"));
        let norm = self.norm();
        let mag = match v(MapKind::StiffnessMagnitude) {
            Some(mv) if norm > 0.0 => format!("{mv:.3} N/m ({:.3} of max)", mv / norm),
            other => f3(other),
        };
        let name = if self.compare {
            format!("{}: ", if row == 0 { "top" } else { "bottom" })
        } else {
            String::new()
        };
        format!(
            "{name}x = {x:.3} m, y = {y:.3} m · 1/κ(J) = {} · 1/κ(K) = {} · M = {mag} · {}",
            f3(v(MapKind::Dexterity)),
            f3(v(MapKind::StiffnessIndex)),
            if m.wrench_closure[p] == 1 {
                "wrench closure"
            } else {
                "not wrench closure"
            }
        )
    }

    fn slot(&self, row: usize) -> Option<&Slot> {
        match row {
            0 => Some(&self.primary),
            1 => self.partner.as_ref().filter(|_| self.compare),
            _ => None,
        }
    }

    /// Pointer pressed on the robot view at (px, py): grabs the anchor there, if any, with
    /// every cable that shares it. Returns the cable index grabbed or -1.
    #[wasm_bindgen(js_name = robotDown)]
    pub fn robot_down(&mut self, px: f64, py: f64) -> Result<i32, JsValue> {
        let Some(j) = self.robot_canvas.hit(px, py) else {
            return Ok(-1);
        };
        self.selected = Some(j);
        self.drag = Some(self.group_of(j));
        self.robot_canvas.freeze();
        self.redraw_robot()?;
        Ok(j as i32)
    }

    fn group_of(&self, j: usize) -> Vec<usize> {
        let Some(c) = self.edit.cables.get(j) else {
            return Vec::new();
        };
        let base = c.base.clone();
        self.edit
            .cables
            .iter()
            .enumerate()
            .filter(|(_, c)| c.base == base)
            .map(|(k, _)| k)
            .collect()
    }

    /// Where cable j's base anchor is drawn in the robot view, in CSS pixels from the canvas's
    /// top-left corner (for tests and scripts that drag it).
    #[wasm_bindgen(js_name = anchorPx)]
    pub fn anchor_px(&self, j: usize) -> Option<Vec<f64>> {
        let b = self.primary.design.cables.get(j)?.base;
        self.robot_canvas
            .css_px(b[0], b[1])
            .map(|(x, y)| vec![x, y])
    }

    /// Whether pixel (px, py) of the robot view is on an anchor (for the cursor).
    #[wasm_bindgen(js_name = robotHit)]
    pub fn robot_hit(&self, px: f64, py: f64) -> bool {
        self.robot_canvas.hit(px, py).is_some()
    }

    /// Pointer moved while dragging: moves the grabbed anchor (to the millimetre) and
    /// recomputes. Returns the cables moved.
    #[wasm_bindgen(js_name = robotMove)]
    pub fn robot_move(&mut self, px: f64, py: f64) -> Result<Vec<usize>, JsValue> {
        let Some(group) = self.drag.clone() else {
            return Ok(Vec::new());
        };
        let Some((x, y)) = self.robot_canvas.to_m(px, py) else {
            return Ok(Vec::new());
        };
        let (x, y) = ((x * 1000.0).round() / 1000.0, (y * 1000.0).round() / 1000.0);
        self.move_group(&group, x, y)?;
        Ok(group)
    }

    fn move_group(&mut self, group: &[usize], x: f64, y: f64) -> Result<(), JsValue> {
        for &j in group {
            if let Some(c) = self.edit.cables.get_mut(j) {
                c.base = [edit::num(x), edit::num(y)];
            }
        }
        self.apply()
    }

    /// Pointer released: ends the drag and records the edit for undo.
    #[wasm_bindgen(js_name = robotUp)]
    pub fn robot_up(&mut self) -> Result<(), JsValue> {
        if self.drag.take().is_some() {
            self.robot_canvas.unfreeze();
            self.checkpoint();
            self.redraw_robot()?;
        }
        Ok(())
    }

    /// Picks the next (delta = 1) or previous (-1) anchor for the keyboard; returns its cable.
    #[wasm_bindgen(js_name = selectAnchor)]
    pub fn select_anchor(&mut self, delta: i32) -> Result<i32, JsValue> {
        let k = self.edit.cables.len() as i32;
        if k == 0 {
            return Ok(-1);
        }
        // Step over cables sharing the current anchor.
        let mut j = self
            .selected
            .map_or(if delta > 0 { -1 } else { 0 }, |s| s as i32);
        let start = self.selected.map(|s| self.edit.cables[s].base.clone());
        for _ in 0..k {
            j = (j + delta).rem_euclid(k);
            if Some(&self.edit.cables[j as usize].base) != start.as_ref() {
                break;
            }
        }
        self.selected = Some(j as usize);
        self.redraw_robot()?;
        Ok(j)
    }

    /// The anchor picked for the keyboard, or -1.
    #[wasm_bindgen(getter)]
    pub fn selected(&self) -> i32 {
        self.selected.map_or(-1, |s| s as i32)
    }

    /// Moves the picked anchor (and the cables sharing it) by (dx, dy) metres. Returns the
    /// cables moved.
    pub fn nudge(&mut self, dx: f64, dy: f64) -> Result<Vec<usize>, JsValue> {
        let Some(j) = self.selected else {
            return Ok(Vec::new());
        };
        let group = self.group_of(j);
        let base = &self.primary.design.cables.get(j).map(|c| c.base);
        let Some(b) = base else {
            return Ok(Vec::new());
        };
        let r = |v: f64| (v * 1.0e6).round() / 1.0e6;
        let (x, y) = (r(b[0] + dx), r(b[1] + dy));
        let res = self.move_group(&group, x, y);
        self.checkpoint();
        res.map(|_| group)
    }

    /// Records the current edit state for undo, if it changed.
    pub fn checkpoint(&mut self) {
        if self.history.get(self.cursor) == Some(&self.edit) {
            return;
        }
        self.history.truncate(self.cursor + 1);
        self.history.push(self.edit.clone());
        if self.history.len() > 200 {
            self.history.remove(0);
        }
        self.cursor = self.history.len() - 1;
    }

    /// Goes back one edit; returns false when there is none.
    pub fn undo(&mut self) -> Result<bool, JsValue> {
        self.checkpoint();
        if self.cursor == 0 {
            return Ok(false);
        }
        self.cursor -= 1;
        self.edit = self.history[self.cursor].clone();
        self.restore_apply()?;
        Ok(true)
    }

    /// Goes forward one edit; returns false when there is none.
    pub fn redo(&mut self) -> Result<bool, JsValue> {
        if self.cursor + 1 >= self.history.len() {
            return Ok(false);
        }
        self.cursor += 1;
        self.edit = self.history[self.cursor].clone();
        self.restore_apply()?;
        Ok(true)
    }

    /// Whether undo and redo have something to do: `[canUndo, canRedo]`.
    #[wasm_bindgen(js_name = historyState)]
    pub fn history_state(&self) -> Vec<u8> {
        let dirty = self.history.get(self.cursor) != Some(&self.edit);
        vec![
            u8::from(self.cursor > 0 || dirty),
            u8::from(self.cursor + 1 < self.history.len()),
        ]
    }

    fn restore_apply(&mut self) -> Result<(), JsValue> {
        self.selected = None;
        // An undone state may be invalid: keep it (it is what the user typed) and report.
        match self.apply() {
            Ok(()) => Ok(()),
            Err(_) => self.redraw(false),
        }
    }

    fn apply_and_checkpoint(&mut self) -> Result<(), JsValue> {
        let r = self.apply();
        self.checkpoint();
        r
    }

    /// Rebuilds the design from the edit state; recomputes and redraws when it is valid and
    /// differs from the last valid one.
    fn apply(&mut self) -> Result<(), JsValue> {
        match self.edit.design() {
            Ok(d) => {
                self.problems.clear();
                if d != self.primary.design {
                    self.set_primary(d)?;
                    self.redraw(false)?;
                } else {
                    self.redraw_robot()?;
                }
                Ok(())
            }
            Err(p) => {
                self.problems = p;
                Err(problems_error(&self.problems))
            }
        }
    }

    fn set_primary(&mut self, d: Design) -> Result<(), JsValue> {
        let t0 = now();
        let old_ws = self.primary.design.workspace.clone();
        self.primary.set_design(d).map_err(|e| core_error(&e))?;
        let ws = &self.primary.design.workspace;
        if ws.x != old_ws.x || ws.y != old_ws.y {
            // keep the pose inside the new workspace
            if let Some((x, y)) = self.pose
                && (x < ws.x[0] || x > ws.x[1] || y < ws.y[0] || y > ws.y[1])
            {
                self.pose = Some(self.centre());
            }
        }
        self.primary.compute_ms = now() - t0;
        Ok(())
    }

    fn norm(&self) -> f64 {
        let mut n = self.primary.m_max;
        if self.compare
            && let Some(p) = &self.partner
        {
            n = n.max(p.m_max);
        }
        n
    }

    fn redraw_robot(&mut self) -> Result<(), JsValue> {
        let phi = self.primary.design.workspace.phi;
        let (x, y) = self.pose.unwrap_or_else(|| self.centre());
        self.robot_canvas
            .draw(&self.primary.design, (x, y, phi), self.selected)
    }

    /// Redraws the robot view and the maps (frames only where their key changed, or all when
    /// `frames`), and records the time taken.
    fn redraw(&mut self, frames: bool) -> Result<(), JsValue> {
        let t0 = now();
        self.redraw_robot()?;
        let norm = self.norm();
        let pose = self.pose;
        view::draw_row(&mut self.primary, norm, pose, frames)?;
        if self.compare
            && let Some(p) = self.partner.as_mut()
        {
            view::draw_row(p, norm, pose, frames)?;
        }
        self.last_draw_ms = now() - t0;
        self.last_total_ms = self.last_draw_ms + self.primary.compute_ms;
        if let Some(w) = web_sys::window() {
            let _ = js_sys::Reflect::set(
                &w,
                &"cdprLastFrameMs".into(),
                &JsValue::from_f64(self.last_total_ms),
            );
        }
        Ok(())
    }

    /// What the page shows as text: the global indices of each row (and their ratio), the
    /// normalisation of M, the status line, the design name.
    pub fn summary(&self) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct Summary {
            name: String,
            partner_name: Option<String>,
            global: GlobalView,
            partner: Option<GlobalView>,
            ratio: Option<GlobalView>,
            m_max: String,
            status: String,
            compute_ms: f64,
            draw_ms: f64,
            total_ms: f64,
            can_undo: bool,
            can_redo: bool,
            valid: bool,
        }
        let p = &self.primary;
        let partner = self.partner.as_ref().filter(|_| self.compare);
        let g = &p.global;
        let mut status = format!(
            "{} poses ({} × {}) in {:.1} ms, drawn in {:.1} ms",
            group_thousands(g.poses),
            p.maps.grid.nx,
            p.maps.grid.ny,
            p.compute_ms,
            self.last_draw_ms
        );
        if let Some(q) = partner {
            status.push_str(&format!(
                "; compared with {} poses",
                group_thousands(q.global.poses)
            ));
        }
        if !self.problems.is_empty() {
            status.push_str(" — the maps show the last valid design");
        }
        let h = self.history_state();
        let s = Summary {
            name: p.design.name.clone(),
            partner_name: partner.map(|q| q.design.name.clone()),
            global: GlobalView::of(g),
            partner: partner.map(|q| GlobalView::of(&q.global)),
            ratio: partner.map(|q| GlobalView::ratio(g, &q.global)),
            m_max: format!("{:.3}", self.norm()),
            status,
            compute_ms: p.compute_ms,
            draw_ms: self.last_draw_ms,
            total_ms: self.last_total_ms,
            can_undo: h[0] == 1,
            can_redo: h[1] == 1,
            valid: self.problems.is_empty(),
        };
        to_js(&s)
    }

    /// The whole page state as JSON text (for localStorage): the edit as typed, compare mode
    /// and its partner, the pose.
    #[wasm_bindgen(js_name = saveState)]
    pub fn save_state(&self) -> String {
        let s = Saved {
            edit: self.edit.clone(),
            design: Some(self.primary.design.clone()),
            preset: self.preset.clone(),
            compare: self.compare,
            partner: self.partner.as_ref().map(|p| p.design.clone()),
            partner_source: self.partner_source.clone(),
            pose: self.pose,
        };
        serde_json::to_string(&s).unwrap_or_default()
    }

    /// Restores a state saved by [`App::save_state`]. A state that does not parse throws and
    /// changes nothing; an edit that is not a valid design is restored as typed (the maps show
    /// the preset loaded before).
    #[wasm_bindgen(js_name = restoreState)]
    pub fn restore_state(&mut self, text: &str) -> Result<(), JsValue> {
        let s: Saved = serde_json::from_str(text).map_err(|e| {
            js_error(
                &format!("saved state: {e}; it was not restored (it is kept in the browser)"),
                &[],
            )
        })?;
        if s.edit.transmission.len() != s.edit.stiffness.len()
            || s.edit
                .transmission
                .iter()
                .any(|r| r.len() != s.edit.cables.len())
        {
            return Err(js_error(
                "saved state: its C matrix does not match its cables; it was not restored",
                &[],
            ));
        }
        if let Some(d) = s.design
            && d.validate().is_ok()
            && d != self.primary.design
        {
            self.set_primary(d)?;
        }
        self.edit = s.edit;
        self.preset = s.preset;
        self.history = vec![self.edit.clone()];
        self.cursor = 0;
        self.partner_source = s.partner_source;
        let applied = self.apply();
        if let Some(p) = s.pose {
            self.pose = Some(p);
        }
        if let Some(d) = s.partner
            && d.validate().is_ok()
        {
            self.set_partner_design(d)?;
        }
        self.compare = s.compare && self.partner.is_some();
        match applied {
            Ok(()) => self.redraw(false),
            Err(e) => {
                let _ = self.redraw(false);
                Err(e)
            }
        }
    }

    /// The share link of the current state (last valid design, compare partner, pose) as the
    /// fragment text `v1.…` of [`crate::link`], with the given embed flags.
    #[wasm_bindgen(js_name = shareLink)]
    pub fn share_link(&self, embed: bool, editors: bool, editable: bool) -> String {
        let compare = if self.compare {
            self.partner
                .as_ref()
                .map(|p| match presets::get(&self.partner_source) {
                    Some(d) if d == p.design => link::Compare::Preset(self.partner_source.clone()),
                    _ => link::Compare::Design(Box::new(p.design.clone())),
                })
        } else {
            None
        };
        let state = link::LinkState {
            design: self.primary.design.clone(),
            view: link::View {
                maps: MapKind::ALL.to_vec(),
                compare,
                pose: self.pose.map(|(x, y)| [x, y]),
                phi: None,
                embed: link::Embed {
                    enabled: embed,
                    editors,
                    editable,
                },
            },
        };
        link::encode(&state)
    }

    /// Opens a share link (fragment text, with or without `#`, or a whole URL). A bad link
    /// throws its message and changes nothing. Returns the view's `{maps, embed: {enabled,
    /// editors, editable}}` for the page.
    #[wasm_bindgen(js_name = openLink)]
    pub fn open_link(&mut self, text: &str) -> Result<JsValue, JsValue> {
        let st = link::decode(text).map_err(|e| core_error(&e))?;
        // Check the partner before changing anything.
        let partner = match &st.view.compare {
            Some(link::Compare::Preset(id)) => Some((
                id.clone(),
                presets::get(id).ok_or_else(|| {
                    js_error(
                        &format!(
                            "link: it compares with a preset \"{id}\" this page does not have \
                             — ask the sender for a new link"
                        ),
                        &[],
                    )
                })?,
            )),
            Some(link::Compare::Design(d)) => Some((String::new(), (**d).clone())),
            None => None,
        };
        self.preset = presets::all()
            .into_iter()
            .find(|p| p.design == st.design)
            .map(|p| p.id.to_string())
            .unwrap_or_default();
        self.load_design(st.design.clone())?;
        match partner {
            Some((source, d)) => {
                self.partner_source = source;
                self.set_partner_design(d)?;
            }
            None => self.compare = false,
        }
        if let Some([x, y]) = st.view.pose
            && x.is_finite()
            && y.is_finite()
        {
            self.pose = Some((x, y));
        }
        self.history = vec![self.edit.clone()];
        self.cursor = 0;
        self.redraw(false)?;
        #[derive(Serialize)]
        struct Opened {
            maps: Vec<MapKind>,
            embed: link::Embed,
        }
        to_js(&Opened {
            maps: st.view.maps,
            embed: st.view.embed,
        })
    }

    /// The pose inspector: every quantity at the robot view's pose (cable lengths, l_T = C l,
    /// A, J, K and the four local indices), as plain text.
    pub fn inspect(&self) -> String {
        let d = &self.primary.design;
        let (x, y) = self.pose.unwrap_or_else(|| self.centre());
        let phi = d.workspace.phi;
        let a = match self.primary.robot.analyse(x, y, phi) {
            Ok(a) => a,
            Err(e) => return e.to_string(),
        };
        let mut out = format!("pose x = {x:.4} m, y = {y:.4} m");
        if d.platform == crate::design::Platform::Rigid {
            out.push_str(&format!(", φ = {:.2}°", phi.to_degrees()));
        }
        out.push('\n');
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>()
                .join("  ")
        };
        out.push_str(&format!(
            "cable lengths l (m):       {}\n",
            list(&a.lengths)
        ));
        out.push_str(&format!(
            "total lengths l_T = C l (m): {}\n",
            list(&a.total_lengths)
        ));
        let matrix = |name: &str, m: &nalgebra::DMatrix<f64>| {
            let mut s = format!("{name} ({} x {}):\n", m.nrows(), m.ncols());
            for r in 0..m.nrows() {
                let row: Vec<String> = (0..m.ncols())
                    .map(|c| format!("{:>9.4}", m[(r, c)]))
                    .collect();
                s.push_str(&format!("  [{} ]\n", row.join("")));
            }
            s
        };
        out.push_str(&matrix("A = U Cᵀ, eq. 8", &a.wrench_matrix));
        out.push_str(&matrix("J = -Aᵀ, eq. 9", &a.jacobian));
        out.push_str(&matrix("K = Jᵀ Ω J (N/m), eq. 13", &a.stiffness_matrix));
        let f = |v: Option<f64>| v.map_or_else(|| "undefined".to_string(), |v| format!("{v:.4}"));
        let li = a.indices;
        out.push_str(&format!(
            "1/κ(J) = {}   1/κ(K) = {}   M = {} N/m   wrench closure: {}",
            f(li.dexterity),
            f(li.stiffness_index),
            f(li.stiffness_magnitude),
            if li.wrench_closure { "yes" } else { "no" }
        ));
        if let Some(l) = a.characteristic_length {
            out.push_str(&format!(
                "\n(rotation scaled by L = {l:.4} m for the indices)"
            ));
        }
        out
    }

    /// The 2 x 2 figure of the edited design's maps with its global indices, as SVG; in
    /// compare mode both designs, a row each, with the ratios of their global indices.
    #[wasm_bindgen(js_name = figureSvg)]
    pub fn figure_svg(&self) -> String {
        use crate::render::figure::{CompareRow, compare_svg, figure_svg};
        let p = &self.primary;
        fn row(s: &Slot) -> CompareRow<'_> {
            CompareRow {
                design: &s.design,
                maps: &s.maps,
                global: &s.global,
            }
        }
        match self.partner.as_ref().filter(|_| self.compare) {
            // compare mode: both designs in two rows, as in Figs. 5 and 6, with the ratios
            Some(q) => compare_svg(&[row(p), row(q)]),
            None => figure_svg(&p.design, &p.maps, &p.global),
        }
    }

    /// The maps of the edited design as CSV: x, y and every index, one line per pose.
    pub fn csv(&self) -> String {
        let m = &self.primary.maps;
        let g = &m.grid;
        let mut out = String::with_capacity(g.poses() * 48);
        out.push_str("x,y,dexterity,stiffness_index,stiffness_magnitude,wrench_closure\n");
        let cell = |v: f32| {
            if v.is_nan() {
                String::new()
            } else {
                format!("{v}")
            }
        };
        for r in 0..g.ny {
            for i in 0..g.nx {
                let p = r * g.nx + i;
                out.push_str(&format!(
                    "{},{},{},{},{},{}\n",
                    g.x_at(i),
                    g.y_at(r),
                    cell(m.dexterity[p]),
                    cell(m.stiffness_index[p]),
                    cell(m.stiffness_magnitude[p]),
                    m.wrench_closure[p]
                ));
            }
        }
        out
    }
}

fn group_thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// One design, built from a JS object or a design file, evaluated on its grid.
#[wasm_bindgen]
pub struct DesignHandle {
    robot: Robot,
}

#[wasm_bindgen]
impl DesignHandle {
    /// A design from a plain JS object with the design file's fields; throws the core's message
    /// (with `field`) when it is not a valid design.
    #[wasm_bindgen(constructor)]
    pub fn new(object: JsValue) -> Result<DesignHandle, JsValue> {
        let text = js_sys::JSON::stringify(&object)
            .map_err(|_| js_error("design: the object cannot be turned into JSON", &[]))?;
        DesignHandle::from_json(&String::from(text))
    }

    /// A design from design-file text.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(text: &str) -> Result<DesignHandle, JsValue> {
        let d = Design::from_json(text).map_err(|e| core_error(&e))?;
        let robot = Robot::new(&d).map_err(|e| core_error(&e))?;
        Ok(DesignHandle { robot })
    }

    /// A preset by id.
    pub fn preset(id: &str) -> Result<DesignHandle, JsValue> {
        let d = presets::get(id)
            .ok_or_else(|| js_error(&format!("preset: there is no preset \"{id}\""), &[]))?;
        let robot = Robot::new(&d).map_err(|e| core_error(&e))?;
        Ok(DesignHandle { robot })
    }

    /// The design file.
    #[wasm_bindgen(js_name = toJson)]
    pub fn to_json(&self) -> String {
        self.robot.design().to_json()
    }

    /// Global indices over the design's grid (averaged over the wrench-closure poses):
    /// `{gdi, gsi, gsm, wcw, poses, wrench_closure_poses, ...}` (null where undefined).
    pub fn global(&self) -> Result<JsValue, JsValue> {
        let g = grid::Grid::of(&self.robot);
        to_js(&grid::global_indices(&self.robot, &g, AverageOver::Wcw))
    }

    /// The four local indices at a pose: `{dexterity, stiffness_index, stiffness_magnitude,
    /// wrench_closure}`.
    #[wasm_bindgen(js_name = indicesAt)]
    pub fn indices_at(&self, x: f64, y: f64, phi: f64) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct L {
            dexterity: Option<f64>,
            stiffness_index: Option<f64>,
            stiffness_magnitude: Option<f64>,
            wrench_closure: bool,
        }
        let li = self.robot.indices_at(x, y, phi);
        to_js(&L {
            dexterity: li.dexterity,
            stiffness_index: li.stiffness_index,
            stiffness_magnitude: li.stiffness_magnitude,
            wrench_closure: li.wrench_closure,
        })
    }

    /// Draws one map ("dexterity", "stiffness_index", "stiffness_magnitude",
    /// "wrench_closure") with its frame onto a canvas.
    #[wasm_bindgen(js_name = drawMap)]
    pub fn draw_map(&self, canvas: web_sys::HtmlCanvasElement, kind: &str) -> Result<(), JsValue> {
        let k = MAP_IDS
            .iter()
            .position(|&id| id == kind)
            .ok_or_else(|| js_error(&format!("map: there is no map \"{kind}\""), &[]))?;
        let g = grid::Grid::of(&self.robot);
        let (maps, _) = grid::evaluate(&self.robot, &g);
        let mut c = MapCanvas::new(canvas)?;
        c.fit(&maps.grid, None);
        let segments = crate::render::contour::wcw_boundary(&maps.wrench_closure, &maps.grid);
        let norm = maps.max(MapKind::StiffnessMagnitude);
        c.draw(MapKind::ALL[k], &maps, &segments, norm, None, true)
    }
}
