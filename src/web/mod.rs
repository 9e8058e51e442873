//! The wasm-bindgen shell of the page: thin handles that forward to the core.
//!
//! - [`App`]: a [`Page`] (the page's [`Session`] drawn on its canvases, tested natively) on
//!   the page's canvases ([`WebCanvas`]). JS sends edits as field paths and text.
//! - [`DesignHandle`]: one design built from a JS object or a design file, for scripts and tests.
//! - `GridWorker`, `ExplorerHandle`, `ExploreResults`: the grid's and the explorer's workers.
//!
//! Every failing call throws a JS `Error` ([`From<Error> for JsValue`](error_value)) with the
//! message and, as data, `field`, `cable`, `actuator` and `problems` ([`ErrorData`]), so the
//! page marks fields without reading the message.

mod explore;
mod motion;
mod synthesis;
mod view;
mod workers;

use crate::error::Error;
use crate::grid::{self, AverageOver, MapKind};
use crate::link::Embed;
use crate::presets;
use crate::robot::Robot;
use crate::session::page::{Canvases, Page};
use crate::session::panel::Panel;
use crate::session::{ErrorData, Problem, Session, canvas};
use serde::Serialize;
use view::WebCanvas;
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

/// A JS `Error` for a fault of the program (the page or this module), not of the user's input
/// ([`Error::Internal`]).
pub(crate) fn internal_js_error(what: &str) -> JsValue {
    error_value(&Error::internal(what))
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
        .map_err(|e| internal_js_error(&e.to_string()))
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

/// The page: a [`Page`] (its [`Session`] and its panes, tested natively) on the page's
/// canvases `#robot`, `#map-<panel>`, `#map2-<panel>` (compare mode) and `#forces-canvas`.
#[wasm_bindgen]
pub struct App(Page<WebCanvas>);

fn row(prefix: &str) -> Result<Vec<WebCanvas>, JsValue> {
    let id = |p: Panel| format!("{prefix}{}", p.name());
    Panel::ALL
        .map(|p| WebCanvas::by_id(&id(p)))
        .into_iter()
        .collect()
}

fn frame_ms(ms: f64) {
    if let Some(w) = web_sys::window() {
        set(&w, "cdprLastFrameMs", &ms.into());
    }
}

fn index(j: Option<usize>) -> i32 {
    j.map_or(-1, |j| j as i32)
}

#[wasm_bindgen]
impl App {
    /// The page editing preset `preset`.
    #[wasm_bindgen(constructor)]
    pub fn new(preset: &str) -> Result<App, JsValue> {
        let s = Session::with_clock(preset, now)?;
        let canvases = Canvases {
            robot: WebCanvas::by_id("robot")?,
            rows: [row("map-")?, row("map2-")?],
            forces: WebCanvas::by_id("forces-canvas").ok(),
        };
        Ok(App(Page::new(s, canvases, now, frame_ms)))
    }
}

/// `#[wasm_bindgen]` methods of [`App`] that call the [`Session`] method of the same name,
/// then draw what it changed.
macro_rules! forward {
    ($($js:ident fn $name:ident($($a:ident: $t:ty),*) -> $r:ty;)*) => {
        #[wasm_bindgen]
        impl App {
            $(#[doc = concat!("[`Session::", stringify!($name), "`], then draws what it changed.")]
            #[wasm_bindgen(js_name = $js)]
            pub fn $name(&mut self, $($a: $t),*) -> Result<$r, JsValue> {
                let r = self.0.session.$name($($a),*);
                Ok(self.0.done(r)?)
            })*
        }
    };
}

/// `#[wasm_bindgen]` methods of [`App`] that return what the [`Session`] method of the same
/// name does.
macro_rules! reads {
    ($([$($wb:tt)*] fn $name:ident() -> $r:ty;)*) => {
        #[wasm_bindgen]
        impl App {
            $(#[doc = concat!("[`Session::", stringify!($name), "`].")]
            #[wasm_bindgen($($wb)*)]
            pub fn $name(&self) -> $r {
                self.0.session.$name().into()
            })*
        }
    };
}

/// `#[wasm_bindgen]` methods of [`App`], one attribute line and body each.
macro_rules! methods {
    ($($(#[$doc:meta])* [$($wb:tt)*] fn $n:ident($($a:tt)*) -> $r:ty $body:block)*) => {
        #[wasm_bindgen]
        impl App {
            $($(#[$doc])* #[wasm_bindgen($($wb)*)] pub fn $n($($a)*) -> $r $body)*
        }
    };
}

forward! {
    setField fn set_field(field: &str, text: &str) -> ();
    toggle fn toggle(actuator: usize, cable: usize) -> ();
    addCable fn add_cable() -> ();
    removeCable fn remove_cable(j: usize) -> ();
    addActuator fn add_actuator() -> ();
    removeActuator fn remove_actuator(i: usize) -> ();
    loadPreset fn load_preset(id: &str) -> ();
    importJson fn import_json(text: &str) -> ();
    setCompare fn set_compare(on: bool) -> ();
    setPartner fn set_partner(source: &str) -> ();
    setPartnerJson fn set_partner_json(text: &str) -> ();
    openPair fn open_pair(a: &str, b: &str) -> ();
    swap fn swap() -> ();
    setPose fn set_pose(x: f64, y: f64) -> ();
    undo fn undo() -> bool;
    redo fn redo() -> bool;
    restoreState fn restore_state(text: &str) -> ();
    setForces fn set_forces(on: bool) -> ();
}

reads! {
    [getter] fn preset() -> String;
    [getter] fn comparing() -> bool;
    [getter, js_name = partnerSource] fn partner_source() -> String;
    [js_name = saveState] fn save_state() -> String;
    [js_name = inspect] fn inspect() -> String;
    [js_name = figureSvg] fn figure_svg() -> String;
    [js_name = csv] fn csv() -> String;
}

methods! {
    /// The text of the forces at the pose ("" without a `forces` section).
    [js_name = forcesText] fn forces_text(&self) -> String { self.0.session.forces().text() }
    /// Whether the design has a `forces` section.
    [getter, js_name = hasForces] fn has_forces(&self) -> bool { self.0.session.forces().on() }
    /// `"wcw"` or `"grid"`.
    [js_name = averageOver] fn average_over(&self) -> String {
        self.0.session.average_over().to_string()
    }
    /// Every input's raw text (see `crate::session::Edit`).
    [js_name = editState] fn edit_state(&self) -> Result<JsValue, JsValue> {
        to_js(self.0.session.edit())
    }
    /// `[{field, message, cable?, actuator?}]` of the edit (empty when valid).
    [js_name = problems] fn problems(&self) -> Result<JsValue, JsValue> {
        to_js(&self.0.session.problems().iter().map(Problem::from).collect::<Vec<_>>())
    }
    /// The last valid design as a design file.
    [js_name = designJson] fn design_json(&self) -> String { self.0.session.design().to_json() }
    /// The compare partner's design file, once there is one.
    [js_name = partnerJson] fn partner_json(&self) -> Option<String> {
        self.0.session.partner().map(|p| p.design.to_json())
    }
    /// The anchor picked, by cable, or -1.
    [getter] fn selected(&self) -> i32 { index(self.0.session.selected()) }
    /// `[canUndo, canRedo]` as 0/1.
    [js_name = historyState] fn history_state(&self) -> Vec<u8> {
        self.0.session.history_state().map(u8::from).to_vec()
    }
    /// Per cable: whether it interferes or crosses the platform at the pose (drawn in warning).
    [js_name = cableWarnings] fn cable_warnings(&self) -> Vec<u8> {
        self.0.session.rigid().cable_warnings().into_iter().map(u8::from).collect()
    }
    /// The share link's fragment text `v1.…` with the given embed flags.
    [js_name = shareLink] fn share_link(&self, enabled: bool, editors: bool, editable: bool)
        -> String {
        self.0.session.share_link(Embed { enabled, editors, editable })
    }
    /// The text beside the maps (see `crate::report::Summary`).
    [js_name = summary] fn summary(&self) -> Result<JsValue, JsValue> { to_js(&self.0.summary()) }
    /// Spreads the maps over this thread and `n` workers (see `Workers::set_count`), then
    /// draws what it changed.
    [js_name = setWorkers] fn set_workers(&mut self, n: usize) -> Result<(), JsValue> {
        let r = self.0.session.workers().set_count(n);
        Ok(self.0.done(r)?)
    }
    /// Whether maps are pending (see `Workers::job_pending`).
    [getter, js_name = jobPending] fn job_pending(&mut self) -> bool {
        self.0.session.workers().job_pending()
    }
    /// The next job `{generation, design, bands: [[start, end], ...]}` for the workers, if one
    /// is due (see `Workers::take_job`).
    [js_name = takeJob] fn take_job(&mut self) -> Result<JsValue, JsValue> {
        self.0.session.workers().take_job().map_or(Ok(JsValue::UNDEFINED), |j| to_js(&j))
    }
    /// `"wcw"` or `"grid"`: the poses GDI, GSI and GSM average over.
    [js_name = setAverageOver] fn set_average_over(&mut self, over: &str)
        -> Result<(), JsValue> {
        self.0.session.set_average_over(over.parse::<AverageOver>()?);
        Ok(())
    }
    /// Records the edit for undo, if it changed.
    [js_name = checkpoint] fn checkpoint(&mut self) -> () { self.0.session.checkpoint() }
    /// Opens a share link; returns `{maps, embed: {enabled, editors, editable}}`.
    [js_name = openLink] fn open_link(&mut self, text: &str) -> Result<JsValue, JsValue> {
        let r = self.0.session.open_link(text);
        to_js(&self.0.done(r)?)
    }
}

// Pointer input and layout: the `Page` method of the same name, in JS's types.
methods! {
    /// Sizes every canvas to its box and redraws everything, no map taller than `max_map_h`.
    [js_name = layout] fn layout(&mut self, max_map_h: Option<f64>) -> Result<(), JsValue> {
        Ok(self.0.layout(max_map_h)?)
    }
    /// The pose under pixel (px, py) of a map canvas of row `row`, if inside its plot.
    [js_name = poseAt] fn pose_at(&self, row: usize, px: f64, py: f64) -> Option<Vec<f64>> {
        self.0.pose_at(row, px, py).map(|(x, y)| vec![x, y])
    }
    /// The readout for pixel (px, py) of a map of row `row` ("" outside the plot).
    [js_name = hover] fn hover(&self, row: usize, px: f64, py: f64) -> String {
        self.0.hover(row, px, py)
    }
    /// Sets the pose to the one under the pixel; returns whether it was inside the plot.
    [js_name = clickMap] fn click_map(&mut self, row: usize, px: f64, py: f64)
        -> Result<bool, JsValue> {
        Ok(self.0.click_map(row, px, py)?)
    }
    /// Where cable j's base anchor is drawn, CSS px from the robot view's corner.
    [js_name = anchorPx] fn anchor_px(&self, j: usize) -> Option<Vec<f64>> {
        self.0.anchor_px(j).map(|(x, y)| vec![x, y])
    }
    /// Whether pixel (px, py) of the robot view is on an anchor.
    [js_name = robotHit] fn robot_hit(&self, px: f64, py: f64) -> bool { self.0.robot_hit(px, py) }
    /// Grabs the anchor under (px, py), with the cables sharing it; its cable or -1.
    [js_name = robotDown] fn robot_down(&mut self, px: f64, py: f64) -> Result<i32, JsValue> {
        Ok(index(self.0.robot_down(px, py)?))
    }
    /// Moves the grabbed anchor to the pixel (to the millimetre); returns the cables moved.
    [js_name = robotMove] fn robot_move(&mut self, px: f64, py: f64)
        -> Result<Vec<usize>, JsValue> {
        Ok(self.0.robot_move(px, py)?)
    }
    /// Ends a drag and records it for undo.
    [js_name = robotUp] fn robot_up(&mut self) -> Result<(), JsValue> { Ok(self.0.robot_up()?) }
    /// Moves the picked anchor by (dx, dy) m (the maps a preview until `settle`); the
    /// cables moved.
    [js_name = nudge] fn nudge(&mut self, dx: f64, dy: f64) -> Result<Vec<usize>, JsValue> {
        Ok(self.0.nudge(dx, dy)?)
    }
    /// Ends a drag's pause or a run of key-moves: the whole grid replaces the preview;
    /// whether there was one.
    [js_name = settle] fn settle(&mut self) -> Result<bool, JsValue> { Ok(self.0.settle()?) }
    /// Whether a drag or key-move is in progress (its maps a preview).
    [getter] fn previewing(&mut self) -> bool { self.0.session.preview().active() }
    /// Picks the next (1) or previous (-1) anchor; returns its cable or -1.
    [js_name = selectAnchor] fn select_anchor(&mut self, delta: i32) -> Result<i32, JsValue> {
        Ok(index(self.0.select_anchor(delta)?))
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
            .map_err(|_| internal_js_error("design: the object cannot be turned into JSON"))?;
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
        /// `cdpr eval`'s `global` with its `poses` beside it, as this call always gave.
        #[derive(Serialize)]
        struct WithPoses<'a> {
            poses: usize,
            #[serde(flatten)]
            global: &'a grid::GlobalIndices,
        }
        let g = grid::Grid::of(&self.0);
        let global = grid::global_indices(&self.0, &g, AverageOver::Wcw);
        to_js(&WithPoses {
            poses: global.poses,
            global: &global,
        })
    }
    /// `{dexterity, stiffness_index, stiffness_magnitude, wrench_closure}` at a pose.
    #[wasm_bindgen(js_name = indicesAt)]
    pub fn indices_at(&self, x: f64, y: f64, phi: f64) -> Result<JsValue, JsValue> {
        to_js(&crate::report::Local::from(self.0.indices_at(x, y, phi)))
    }
    /// Draws one map (`dexterity`, ...) with its frame onto a canvas.
    #[wasm_bindgen(js_name = drawMap)]
    pub fn draw_map(&self, canvas: web_sys::HtmlCanvasElement, kind: &str) -> Result<(), JsValue> {
        let c = WebCanvas::new(canvas)?;
        Ok(canvas::draw_design_map(
            c,
            &self.0,
            kind.parse::<MapKind>()?,
        )?)
    }
}
