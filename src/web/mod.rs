//! The wasm-bindgen shell of the page: thin handles that forward to the core and draw.
//!
//! - [`App`]: a [`Session`] (all of the page's state and logic, tested natively) and the
//!   canvases it is drawn on. JS sends edits as field paths and text and gets small results.
//! - [`DesignHandle`]: one design built from a JS object or a design file, for scripts and tests.
//! - `ExplorerHandle`, `ExploreResults`: the explorer in a worker and on the panel.
//!
//! Every failing call throws a JS `Error` ([`From<Error> for JsValue`](error_value)) with the
//! message and, as data, `field` (the design-file path, "" when none), `cable` and `actuator`
//! (from 0, when the error names one) and `problems` (every `{field, message, cable?,
//! actuator?}`), so the page marks fields without reading the message.

mod explore;
mod view;
mod workers;

use crate::error::Error;
use crate::grid::{self, AverageOver, MapKind};
use crate::link::Embed;
use crate::presets;
use crate::robot::Robot;
use crate::session::{ErrorData, Problem, Redraw, Session};
use serde::Serialize;
use view::{MapCanvas, MapRow, RobotCanvas};
use wasm_bindgen::prelude::*;

/// Installs the panic hook; nothing else happens at start-up.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

fn set(target: &JsValue, key: &str, v: &JsValue) {
    let _ = js_sys::Reflect::set(target, &key.into(), v);
}

/// A JS `Error` with the message and no field.
pub(crate) fn js_error(message: &str) -> JsValue {
    error_value(&Error::Usage(message.into()))
}

/// The core's error as a JS `Error` carrying its data ([`ErrorData`]).
fn error_value(e: &Error) -> JsValue {
    let v = js_sys::Error::new(&e.to_string());
    if let Ok(data) = to_js(&ErrorData::of(e)) {
        js_sys::Object::assign(&v, &data.into());
    }
    v.into()
}

impl From<Error> for JsValue {
    fn from(e: Error) -> JsValue {
        error_value(&e)
    }
}

fn to_js<T: Serialize + ?Sized>(v: &T) -> Result<JsValue, JsValue> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| js_error(&format!("internal: {e}")))
}

fn now() -> f64 {
    let p = web_sys::window().and_then(|w| w.performance());
    p.map_or(0.0, |p| p.now())
}

/// `{id, name}` of every preset, the paper's first.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsValue> {
    to_js(&crate::session::preset_names())
}

/// The colour of actuator i as "#rrggbb" (the robot view's and the C editor's).
#[wasm_bindgen(js_name = actuatorColour)]
pub fn actuator_colour(i: usize) -> String {
    crate::render::palette::actuator_css(i)
}

/// The page: its [`Session`] and the canvases it draws on (`#robot`, `#map-<kind>` and, for
/// compare mode, `#map2-<kind>`).
#[wasm_bindgen]
pub struct App {
    s: Session,
    robot: RobotCanvas,
    rows: [MapRow; 2],
    /// Whether row 1 was sized for the partner.
    partner_fitted: bool,
    /// The tallest a map canvas may be (CSS px), from the last [`App::layout`].
    map_max_h: Option<f64>,
    draw_ms: f64,
    total_ms: f64,
}

#[wasm_bindgen]
impl App {
    /// The page editing preset `preset`.
    #[wasm_bindgen(constructor)]
    pub fn new(preset: &str) -> Result<App, JsValue> {
        Ok(App {
            s: Session::with_clock(preset, now)?,
            robot: RobotCanvas::by_id("robot")?,
            rows: [MapRow::by_prefix("map-")?, MapRow::by_prefix("map2-")?],
            partner_fitted: false,
            map_max_h: None,
            draw_ms: 0.0,
            total_ms: 0.0,
        })
    }

    /// Sizes every canvas to its box and redraws everything; with `max_map_h` (CSS px) no map
    /// canvas is taller than that.
    pub fn layout(&mut self, max_map_h: Option<f64>) -> Result<(), JsValue> {
        self.map_max_h = max_map_h.filter(|h| h.is_finite() && *h > 0.0);
        self.robot.fit();
        self.rows[0].fit(&self.s.primary().maps.grid, self.map_max_h, false);
        if let Some(p) = self.s.partner() {
            self.rows[1].fit(&p.maps.grid, self.map_max_h, false);
        }
        self.s.take_redraw();
        self.redraw(true)
    }
}

impl App {
    /// Draws what the last call changed, then passes its result on.
    fn done<T>(&mut self, r: crate::Result<T>) -> Result<T, JsValue> {
        match self.s.take_redraw() {
            Redraw::None => {}
            Redraw::Robot => self.draw_robot()?,
            Redraw::All => self.redraw(false)?,
        }
        Ok(r?)
    }

    fn draw_robot(&mut self) -> Result<(), JsValue> {
        let ((x, y), phi) = (self.s.pose(), self.s.design().workspace.phi);
        let (f, warn) = (self.s.forces_at_pose(), self.s.cable_warnings());
        let pose = (x, y, phi);
        (self.robot).draw(self.s.design(), pose, self.s.selected(), f.as_ref(), &warn)?;
        f.map_or(Ok(()), |v| view::draw_forces_canvas(&v))
    }

    /// Redraws the robot view and the maps (frames only where their key changed, or all when
    /// `frames`), and records the time taken.
    fn redraw(&mut self, frames: bool) -> Result<(), JsValue> {
        let t0 = now();
        if let (Some(p), false) = (self.s.partner(), self.partner_fitted) {
            self.rows[1].fit(&p.maps.grid, self.map_max_h, true);
            self.partner_fitted = true;
        }
        self.draw_robot()?;
        let (norm, pose) = (self.s.norm(), self.s.pose());
        for row in 0..2 {
            if let Some(slot) = self.s.slot(row) {
                self.rows[row].draw(slot, norm, pose, frames)?;
            }
        }
        self.draw_ms = now() - t0;
        self.total_ms = self.draw_ms + self.s.primary().compute_ms;
        if let Some(w) = web_sys::window() {
            set(&w, "cdprLastFrameMs", &self.total_ms.into());
        }
        Ok(())
    }
}

/// `#[wasm_bindgen]` methods of [`App`] that call the [`Session`] method of the same name and
/// then draw what it changed.
macro_rules! forward {
    ($($(#[$doc:meta])* $js:ident fn $name:ident($($a:ident: $t:ty),*) -> $r:ty;)*) => {
        #[wasm_bindgen]
        impl App {
            $($(#[$doc])* #[wasm_bindgen(js_name = $js)]
            pub fn $name(&mut self, $($a: $t),*) -> Result<$r, JsValue> {
                let r = self.s.$name($($a),*);
                self.done(r)
            })*
        }
    };
}

/// `#[wasm_bindgen]` methods of [`App`] taking `&self`, one attribute line and body each.
macro_rules! reads {
    ($($(#[$doc:meta])* [$($wb:tt)*] fn $n:ident($s:ident $(, $a:ident: $t:ty)*) -> $r:ty $body:block)*) => {
        #[wasm_bindgen]
        impl App {
            $($(#[$doc])* #[wasm_bindgen($($wb)*)]
            pub fn $n(&$s $(, $a: $t)*) -> $r $body)*
        }
    };
}

/// As `reads!`, taking `&mut self`.
macro_rules! writes {
    ($($(#[$doc:meta])* [$($wb:tt)*] fn $n:ident($s:ident $(, $a:ident: $t:ty)*) -> $r:ty $body:block)*) => {
        #[wasm_bindgen]
        impl App {
            $($(#[$doc])* #[wasm_bindgen($($wb)*)]
            pub fn $n(&mut $s $(, $a: $t)*) -> $r $body)*
        }
    };
}

forward! {
    /// Sets one field (a design-file path such as `cables[2].base[0]`) to the text typed; an
    /// invalid design throws its problems, and the maps keep the last valid one.
    setField fn set_field(field: &str, text: &str) -> ();
    /// Flips c_ij of C.
    toggle fn toggle(actuator: usize, cable: usize) -> ();
    /// Adds a cable (a copy of the last one).
    addCable fn add_cable() -> ();
    /// Removes cable j (from 0) and its column of C.
    removeCable fn remove_cable(j: usize) -> ();
    /// Adds an actuator (an empty row of C).
    addActuator fn add_actuator() -> ();
    /// Removes actuator i (from 0).
    removeActuator fn remove_actuator(i: usize) -> ();
    /// Loads a preset into the editor.
    loadPreset fn load_preset(id: &str) -> ();
    /// Loads a design file; a bad one throws and changes nothing.
    importJson fn import_json(text: &str) -> ();
    /// Turns compare mode on (with the partner chosen last) or off.
    setCompare fn set_compare(on: bool) -> ();
    /// Sets the compare partner: a preset id, or "current" for a copy of the design.
    setPartner fn set_partner(source: &str) -> ();
    /// Sets the compare partner from a design file.
    setPartnerJson fn set_partner_json(text: &str) -> ();
    /// Loads preset `a` and compares it with preset `b`.
    openPair fn open_pair(a: &str, b: &str) -> ();
    /// Swaps the edited design and the compare partner.
    swap fn swap() -> ();
    /// Sets the pose of the robot view, metres.
    setPose fn set_pose(x: f64, y: f64) -> ();
    /// Moves the picked anchor (and those sharing it) by (dx, dy) m; returns the cables moved.
    nudge fn nudge(dx: f64, dy: f64) -> Vec<usize>;
    /// Goes back one edit; false when there is none.
    undo fn undo() -> bool;
    /// Goes forward one edit; false when there is none.
    redo fn redo() -> bool;
    /// Restores a state of `saveState` (an invalid edit is restored as typed, and throws).
    restoreState fn restore_state(text: &str) -> ();
    /// Switches the design's forces section on or off.
    setForces fn set_forces(on: bool) -> ();
}

reads! {
    /// `"wcw"` or `"grid"`.
    [js_name = averageOver] fn average_over(self) -> String { self.s.average_over().to_string() }
    /// Every input's raw text (see `crate::session::Edit`).
    [js_name = editState] fn edit_state(self) -> Result<JsValue, JsValue> { to_js(self.s.edit()) }
    /// `[{field, message, cable?, actuator?}]` of the edit (empty when valid).
    [js_name = problems] fn problems(self) -> Result<JsValue, JsValue> {
        to_js(&self.s.problems().iter().map(Problem::from).collect::<Vec<_>>())
    }
    /// The last valid design as a design file.
    [js_name = designJson] fn design_json(self) -> String { self.s.design().to_json() }
    /// The compare partner's design file, once there is one.
    [js_name = partnerJson] fn partner_json(self) -> Option<String> { self.s.partner().map(|p| p.design.to_json()) }
    /// The id of the preset last loaded ("" after an import or a link).
    [getter] fn preset(self) -> String { self.s.preset().into() }
    /// Whether compare mode is on.
    [getter] fn comparing(self) -> bool { self.s.comparing() }
    /// A preset id, "current" or "" (see `Session::partner_source`).
    [getter, js_name = partnerSource] fn partner_source(self) -> String { self.s.partner_source().into() }
    /// The anchor picked, by cable, or -1.
    [getter] fn selected(self) -> i32 { self.s.selected().map_or(-1, |s| s as i32) }
    /// The pose under pixel (px, py) of a map canvas of row `row`, if inside its plot.
    [js_name = poseAt] fn pose_at(self, row: usize, px: f64, py: f64) -> Option<Vec<f64>> {
        let (slot, c) = (self.s.slot(row)?, self.rows.get(row)?.0.first()?);
        c.to_pose(px, py, &slot.maps.grid).map(|(x, y)| vec![x, y])
    }
    /// The readout for pixel (px, py) of a map of row `row` ("" outside the plot).
    [js_name = hover] fn hover(self, row: usize, px: f64, py: f64) -> String {
        let p = self.pose_at(row, px, py);
        p.map_or_else(String::new, |p| self.s.hover(row, p[0], p[1]))
    }
    /// Where cable j's base anchor is drawn, CSS px from the robot view's corner.
    [js_name = anchorPx] fn anchor_px(self, j: usize) -> Option<Vec<f64>> {
        let b = self.s.design().cables.get(j)?.base;
        self.robot.css_px(b[0], b[1]).map(|(x, y)| vec![x, y])
    }
    /// Whether pixel (px, py) of the robot view is on an anchor.
    [js_name = robotHit] fn robot_hit(self, px: f64, py: f64) -> bool { self.robot.hit(px, py).is_some() }
    /// `[canUndo, canRedo]` as 0/1.
    [js_name = historyState] fn history_state(self) -> Vec<u8> { self.s.history_state().map(u8::from).to_vec() }
    /// The text beside the maps (see `crate::report::Summary`).
    [js_name = summary] fn summary(self) -> Result<JsValue, JsValue> { to_js(&self.s.summary(self.draw_ms, self.total_ms)) }
    /// The whole page state as JSON text, for the browser's storage.
    [js_name = saveState] fn save_state(self) -> String { self.s.save_state() }
    /// The share link's fragment text `v1.…` with the given embed flags.
    [js_name = shareLink] fn share_link(self, enabled: bool, editors: bool, editable: bool) -> String {
        self.s.share_link(Embed { enabled, editors, editable })
    }
    /// Per cable: whether it interferes or crosses the platform at the pose (drawn in warning).
    [js_name = cableWarnings] fn cable_warnings(self) -> Vec<u8> { self.s.cable_warnings().into_iter().map(u8::from).collect() }
    /// The inspector's text at the pose.
    [js_name = inspect] fn inspect(self) -> String { self.s.inspect() }
    /// The forces at the pose as text ("" without a forces section).
    [js_name = forcesText] fn forces_text(self) -> String { self.s.forces_text() }
    /// Whether the design has a forces section.
    [getter, js_name = hasForces] fn has_forces(self) -> bool { self.s.has_forces() }
    /// The figure as SVG (both designs in compare mode).
    [js_name = figureSvg] fn figure_svg(self) -> String { self.s.figure_svg() }
    /// The edited design's maps as CSV.
    [js_name = csv] fn csv(self) -> String { self.s.csv() }
}

writes! {
    /// `"wcw"` or `"grid"`: the poses GDI, GSI and GSM average over.
    [js_name = setAverageOver] fn set_average_over(self, over: &str) -> Result<(), JsValue> {
        self.s.set_average_over(over.parse::<AverageOver>()?);
        Ok(())
    }
    /// Sets the pose to the one under the pixel; returns whether it was inside the plot.
    [js_name = clickMap] fn click_map(self, row: usize, px: f64, py: f64) -> Result<bool, JsValue> {
        let Some(p) = self.pose_at(row, px, py) else { return Ok(false) };
        self.set_pose(p[0], p[1]).map(|_| true)
    }
    /// Grabs the anchor under (px, py), with the cables sharing it; its cable or -1.
    [js_name = robotDown] fn robot_down(self, px: f64, py: f64) -> Result<i32, JsValue> {
        let Some(j) = self.robot.hit(px, py) else { return Ok(-1) };
        self.s.grab(j);
        self.robot.frozen = true;
        self.done(Ok(j as i32))
    }
    /// Moves the grabbed anchor to the pixel (to the millimetre); returns the cables moved.
    [js_name = robotMove] fn robot_move(self, px: f64, py: f64) -> Result<Vec<usize>, JsValue> {
        let to = self.robot.to_m(px, py).filter(|_| self.s.dragging());
        let r = to.map_or(Ok(Vec::new()), |(x, y)| self.s.drag_to(x, y));
        self.done(r)
    }
    /// Ends a drag and records it for undo.
    [js_name = robotUp] fn robot_up(self) -> Result<(), JsValue> {
        if self.s.release() {
            self.robot.frozen = false;
        }
        self.done(Ok(()))
    }
    /// Picks the next (1) or previous (-1) anchor; returns its cable or -1.
    [js_name = selectAnchor] fn select_anchor(self, delta: i32) -> Result<i32, JsValue> {
        let j = self.s.select_anchor(delta);
        self.done(Ok(j.map_or(-1, |j| j as i32)))
    }
    /// Records the edit for undo, if it changed.
    [js_name = checkpoint] fn checkpoint(self) -> () { self.s.checkpoint() }
    /// Opens a share link; returns `{maps, embed: {enabled, editors, editable}}`.
    [js_name = openLink] fn open_link(self, text: &str) -> Result<JsValue, JsValue> {
        let r = self.s.open_link(text);
        to_js(&self.done(r)?)
    }
}

/// One design, built from a JS object or a design file, evaluated on its grid.
#[wasm_bindgen]
pub struct DesignHandle(Robot);

#[wasm_bindgen]
impl DesignHandle {
    /// A design from a plain JS object with the design file's fields.
    #[wasm_bindgen(constructor)]
    pub fn new(object: JsValue) -> Result<DesignHandle, JsValue> {
        let text = js_sys::JSON::stringify(&object)
            .map_err(|_| js_error("design: the object cannot be turned into JSON"))?;
        DesignHandle::from_json(&String::from(text))
    }
    /// A design from design-file text.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(text: &str) -> Result<DesignHandle, JsValue> {
        Ok(DesignHandle(Robot::new(&crate::Design::from_json(text)?)?))
    }
    /// A preset by id.
    pub fn preset(id: &str) -> Result<DesignHandle, JsValue> {
        let d = presets::get(id)
            .ok_or_else(|| js_error(&format!("preset: there is no preset \"{id}\"")))?;
        Ok(DesignHandle(Robot::new(&d)?))
    }
    /// The design file.
    #[wasm_bindgen(js_name = toJson)]
    pub fn to_json(&self) -> String {
        self.0.design().to_json()
    }
    /// Global indices over the design's grid, averaged over the wrench-closure poses.
    pub fn global(&self) -> Result<JsValue, JsValue> {
        let g = grid::Grid::of(&self.0);
        to_js(&grid::global_indices(&self.0, &g, AverageOver::Wcw))
    }
    /// `{dexterity, stiffness_index, stiffness_magnitude, wrench_closure}` at a pose.
    #[wasm_bindgen(js_name = indicesAt)]
    pub fn indices_at(&self, x: f64, y: f64, phi: f64) -> Result<JsValue, JsValue> {
        to_js(&crate::report::Local::from(self.0.indices_at(x, y, phi)))
    }
    /// Draws one map (`dexterity`, ...) with its frame onto a canvas.
    #[wasm_bindgen(js_name = drawMap)]
    pub fn draw_map(&self, canvas: web_sys::HtmlCanvasElement, kind: &str) -> Result<(), JsValue> {
        let kind = crate::session::panel::Panel::Index(kind.parse::<MapKind>()?);
        let (maps, _) = grid::evaluate(&self.0, &grid::Grid::of(&self.0));
        let mut c = MapCanvas::new(canvas)?;
        c.fit(&maps.grid, None);
        let wcw = crate::render::contour::wcw_boundary(&maps.wrench_closure, &maps.grid);
        let norm = maps.max(MapKind::StiffnessMagnitude);
        let src = crate::session::panel::Source::of_maps(&maps, &wcw);
        c.draw(kind, src, &kind.overlays(src), norm, None, true, 0)
    }
}
