//! The explorer on the page, two thin handles (`spec`: `{design, actuators, n, allowUnused}`,
//! see [`RunSpec`]):
//!
//! - [`ExplorerHandle`] (the Web Worker, `www/explore-worker.js`): a [`Explorer`]; evaluates
//!   slices of the enumeration and hands them back as JSON.
//! - [`ExploreResults`] (the panel, `www/explore.js`): an [`ExploreRun`]; counts and times a
//!   run before it starts, filters and ranks the candidates, draws the scatter plot.

use super::view::{area, set_pixels};
use super::{internal_js_error, now, to_js};
use crate::explore::Explorer;
use crate::render::scatter::ScatterLayout;
use crate::session::{ExploreRun, PlotSpec, RunSpec, Selection, evaluate_json};
use serde::de::DeserializeOwned;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

fn from_js<T: DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(v)
        .map_err(|e| internal_js_error(&format!("explore: {what}: {e}")))
}

/// The explorer of one design (worker side).
#[wasm_bindgen]
pub struct ExplorerHandle(Explorer);

#[wasm_bindgen]
impl ExplorerHandle {
    /// The candidates of `spec`.
    #[wasm_bindgen(constructor)]
    pub fn new(spec: JsValue) -> Result<ExplorerHandle, JsValue> {
        let (d, opts) = from_js::<RunSpec>(spec, "the run")?.parse()?;
        Ok(ExplorerHandle(Explorer::new(&d, &opts)?))
    }
    /// Number of candidates.
    pub fn count(&self) -> f64 {
        self.0.count() as f64
    }
    /// Evaluates candidates `start..end` (clipped): JSON `[{index, transmission, global}]`.
    #[wasm_bindgen(js_name = evaluateRange)]
    pub fn evaluate_range(&self, start: f64, end: f64) -> Result<String, JsValue> {
        Ok(evaluate_json(&self.0, start, end)?)
    }
}

/// The evaluated candidates of one run (page side).
#[wasm_bindgen]
pub struct ExploreResults {
    run: ExploreRun,
    /// The layout of the last scatter plot.
    layout: Option<ScatterLayout>,
}

#[wasm_bindgen]
impl ExploreResults {
    /// A run of `spec` (nothing is evaluated here).
    #[wasm_bindgen(constructor)]
    pub fn new(spec: JsValue) -> Result<ExploreResults, JsValue> {
        let run = ExploreRun::of(&from_js(spec, "the run")?)?;
        Ok(ExploreResults { run, layout: None })
    }
    /// Number of candidates of the enumeration.
    pub fn count(&self) -> f64 {
        self.run.count() as f64
    }
    /// `{count, candidates, ms, seconds}`: candidates timed here for about `budget_ms`, and
    /// the seconds the whole run would take on `workers` workers at that rate.
    pub fn estimate(&self, budget_ms: f64, workers: usize) -> Result<JsValue, JsValue> {
        to_js(&self.run.estimate(now, budget_ms, workers)?)
    }
    /// Candidates received so far.
    pub fn received(&self) -> usize {
        self.run.received()
    }
    /// Adds a chunk from the worker; returns the number received so far.
    pub fn push(&mut self, chunk: &str) -> Result<usize, JsValue> {
        Ok(self.run.push_json(chunk)?)
    }
    /// `[{index, label}]` of the named candidates (the paper's designs, the current design).
    pub fn named(&self) -> Result<JsValue, JsValue> {
        to_js(self.run.named())
    }
    /// The best rows `{rank, index, transmission, global, label, pareto}` of a [`Selection`]
    /// (`{rank, minWcw, top, x, y, distinct}`).
    pub fn select(&mut self, selection: JsValue) -> Result<JsValue, JsValue> {
        let s: Selection = from_js(selection, "the selection")?;
        to_js(&self.run.select_by(&s)?)
    }
    /// Candidates that passed the last filter.
    #[wasm_bindgen(js_name = shownCount)]
    pub fn shown_count(&self) -> usize {
        self.run.shown_count()
    }
    /// Draws the last selection on `canvas` (`{x, y, width, height, scale}`), the Pareto front
    /// joined and the named candidates ringed; returns the size of the front.
    #[wasm_bindgen(js_name = drawScatter)]
    pub fn draw_scatter(
        &mut self,
        canvas: &HtmlCanvasElement,
        spec: JsValue,
    ) -> Result<usize, JsValue> {
        let p: PlotSpec = from_js(spec, "the plot")?;
        let (w, h, _) = p.device();
        set_pixels(canvas, (w, h));
        let (layout, front) = self.run.draw_scatter(&area(canvas)?, &p)?;
        self.layout = Some(layout);
        Ok(front)
    }
    /// The candidate index under device pixel (px, py) of the last plot, within 8 CSS px.
    pub fn pick(&self, px: f64, py: f64) -> Option<f64> {
        Some(self.run.pick(self.layout.as_ref()?, px, py, 8.0)? as f64)
    }
    /// The design file of candidate `index`, on the grid of the design the run started from.
    #[wasm_bindgen(js_name = designJson)]
    pub fn design_json(&self, index: f64) -> Result<String, JsValue> {
        Ok(self.run.design_json(index)?)
    }
}
