//! The Motion panel's bindings (www/motion.js): [`App`] methods that forward to the session's
//! motion part ([`crate::session::motion`]) and draw what changed; the plots on the canvases
//! `#motion-<plot>`.

use super::view::{self, area, set_pixels};
use super::{App, index, to_js};
use crate::render::chart::Rect;
use crate::session::canvas::Surface;
use crate::session::motion::draw::{self, Plot};
use plotters::coord::Shift;
use plotters::prelude::DrawingArea;
use plotters_canvas::CanvasBackend;
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement as Canvas;

/// A plot's canvas: only sizes and a plotters area (no map cells).
struct PlotCanvas(Canvas);

impl PlotCanvas {
    fn connected(&self) -> bool {
        self.0.is_connected()
    }
}

impl Surface for PlotCanvas {
    type Backend = CanvasBackend;
    fn client_width(&self) -> f64 {
        f64::from(self.0.client_width())
    }
    fn parent_width(&self) -> Option<f64> {
        None
    }
    fn device_ratio(&self) -> f64 {
        web_sys::window().map_or(1.0, |w| w.device_pixel_ratio())
    }
    fn pixels(&self) -> (u32, u32) {
        (self.0.width(), self.0.height())
    }
    fn resize(&mut self, _css_w: Option<f64>, css_h: f64, device: (u32, u32)) -> bool {
        let changed = set_pixels(&self.0, device);
        if changed {
            let _ = self.0.style().set_property("height", &format!("{css_h}px"));
        }
        changed
    }
    fn area(&self) -> crate::Result<DrawingArea<CanvasBackend, Shift>> {
        area(&self.0)
    }
    fn put_cells(&mut self, _rgba: &[u8], _cells: (u32, u32)) -> crate::Result<()> {
        Ok(())
    }
    fn show_cells(&mut self, _plot: Rect, _smooth: bool) -> crate::Result<()> {
        Ok(())
    }
}

thread_local! {
    /// The plots' canvases, by id, found once.
    static PLOTS: RefCell<Vec<(String, PlotCanvas)>> = const { RefCell::new(Vec::new()) };
}

#[wasm_bindgen]
impl App {
    /// The waypoint table as text (`{interpolation, time_step, dof, points: [{t, pose,
    /// velocity, acceleration}]}`), or undefined without a trajectory.
    #[wasm_bindgen(js_name = pathText)]
    pub fn path_text(&self) -> Result<JsValue, JsValue> {
        self.0
            .session
            .motion()
            .text()
            .map_or(Ok(JsValue::UNDEFINED), |t| to_js(&t))
    }
    /// What the panel shows (`MotionView`: samples, span, infeasible intervals, summary, the
    /// sample scrubbed to).
    #[wasm_bindgen(js_name = motionView)]
    pub fn motion_view(&self) -> Result<JsValue, JsValue> {
        to_js(&self.0.session.motion().view())
    }
    /// The samples as `cdpr motion --csv` writes them, or undefined without a path.
    #[wasm_bindgen(js_name = motionCsv)]
    pub fn motion_csv(&self) -> Option<String> {
        self.0.session.motion().csv()
    }
    /// Sets one value of the trajectory from its text.
    #[wasm_bindgen(js_name = setPathField)]
    pub fn set_path_field(&mut self, field: &str, text: &str) -> Result<(), JsValue> {
        let r = self.0.session.motion_edit().set_field(field, text);
        Ok(self.0.done(r)?)
    }
    /// Gives the design a two-point path.
    #[wasm_bindgen(js_name = addPath)]
    pub fn add_path(&mut self) -> Result<(), JsValue> {
        let r = self.0.session.motion_edit().add_path();
        Ok(self.0.done(r)?)
    }
    /// Removes the design's path.
    #[wasm_bindgen(js_name = removePath)]
    pub fn remove_path(&mut self) -> Result<(), JsValue> {
        let r = self.0.session.motion_edit().remove_path();
        Ok(self.0.done(r)?)
    }
    /// Appends a waypoint at the platform's pose.
    #[wasm_bindgen(js_name = addWaypoint)]
    pub fn add_waypoint(&mut self) -> Result<(), JsValue> {
        let r = self.0.session.motion_edit().add_waypoint(None);
        Ok(self.0.done(r)?)
    }
    /// Removes waypoint i (from 0).
    #[wasm_bindgen(js_name = removeWaypoint)]
    pub fn remove_waypoint(&mut self, i: usize) -> Result<(), JsValue> {
        let r = self.0.session.motion_edit().remove_waypoint(i);
        Ok(self.0.done(r)?)
    }
    /// Scrubs to time t, s: the pose follows the path.
    #[wasm_bindgen(js_name = scrub)]
    pub fn scrub(&mut self, t: f64) -> Result<(), JsValue> {
        let r = self.0.session.motion_edit().scrub(t);
        Ok(self.0.done(r)?)
    }
    /// The waypoint under pixel (px, py) of the robot view, or -1.
    #[wasm_bindgen(js_name = waypointAt)]
    pub fn waypoint_at(&self, px: f64, py: f64) -> i32 {
        let s = &self.0.session;
        index(draw::hit_waypoint(self.0.robot_pane(), s.motion(), px, py))
    }
    /// Where waypoint i is drawn, CSS px from the robot view's corner.
    #[wasm_bindgen(js_name = waypointPx)]
    pub fn waypoint_px(&self, i: usize) -> Option<Vec<f64>> {
        let p = draw::waypoint_px(self.0.robot_pane(), self.0.session.motion(), i);
        p.map(|(x, y)| vec![x, y])
    }
    /// In the "add by clicking" mode: grabs the waypoint under (px, py) or, elsewhere, adds
    /// one there; returns the waypoint grabbed or -1.
    #[wasm_bindgen(js_name = waypointDown)]
    pub fn waypoint_down(&mut self, px: f64, py: f64, add: bool) -> Result<i32, JsValue> {
        let s = &self.0.session;
        let hit = draw::hit_waypoint(self.0.robot_pane(), s.motion(), px, py);
        if let Some(i) = hit {
            self.0.session.motion_edit().grab_waypoint(i);
            return Ok(self.0.done(Ok(i as i32))?);
        }
        let to = self.0.robot_pane().to_m(px, py);
        match (add, to) {
            (true, Some(at)) => {
                let r = self.0.session.motion_edit().add_waypoint(Some(at));
                self.0.done(r)?;
                Ok(-1)
            }
            _ => Ok(-1),
        }
    }
    /// Moves the grabbed waypoint to the pixel; the path is computed and drawn again.
    #[wasm_bindgen(js_name = waypointMove)]
    pub fn waypoint_move(&mut self, px: f64, py: f64) -> Result<(), JsValue> {
        let Some((x, y)) = self.0.robot_pane().to_m(px, py) else {
            return Ok(());
        };
        let r = self.0.session.motion_edit().drag_waypoint(x, y);
        Ok(self.0.done(r)?)
    }
    /// Ends a waypoint's drag (recorded for undo); whether there was one.
    #[wasm_bindgen(js_name = waypointUp)]
    pub fn waypoint_up(&mut self) -> Result<bool, JsValue> {
        let r = self.0.session.motion_edit().release_waypoint();
        Ok(self.0.done(Ok(r))?)
    }
    /// Draws the panel's plots on `#motion-q`, `#motion-qdot`, `#motion-tau` and
    /// `#motion-margin` (those present; the tau and margin plots only with forces).
    #[wasm_bindgen(js_name = drawMotionPlots)]
    pub fn draw_motion_plots(&self) -> Result<(), JsValue> {
        let m = self.0.session.motion();
        let Some(c) = m.path() else {
            return Ok(());
        };
        PLOTS.with_borrow_mut(|cached| {
            for plot in Plot::ALL {
                let id = format!("motion-{}", plot.name());
                // the panel rebuilds its canvases at times: look again when this one is not
                // the page's any more
                let fresh = (cached.iter()).position(|(i, c)| *i == id && c.connected());
                let k = match fresh {
                    Some(k) => k,
                    None => {
                        cached.retain(|(i, _)| *i != id);
                        let Ok(canvas) = view::canvas_by_id(&id) else {
                            continue;
                        };
                        cached.push((id, PlotCanvas(canvas)));
                        cached.len() - 1
                    }
                };
                draw::draw_plot(&mut cached[k].1, &c, plot, m.time())?;
            }
            Ok(())
        })
    }
    /// Opens CASPR model files (bodies, cables and optionally trajectories, in any order) as
    /// the edited design; returns the importer's warnings.
    #[wasm_bindgen(js_name = importCaspr)]
    pub fn import_caspr(&mut self, files: Vec<String>) -> Result<Vec<String>, JsValue> {
        let r = self.0.session.motion_edit().import_caspr(&files);
        Ok(self.0.done(r)?)
    }
}
