//! The explorer on the page, two thin handles:
//!
//! - [`ExplorerHandle`] (the Web Worker, `www/explore-worker.js`): a [`crate::explore::Explorer`];
//!   evaluates slices of the enumeration and hands them back as JSON.
//! - [`ExploreResults`] (the panel, `www/explore.js`): an [`ExploreRun`]; counts and times a
//!   run before it starts, filters and ranks the candidates, draws the scatter plot.

use super::view::{backend, draw_error};
use super::{js_error, now, to_js};
use crate::design::Design;
use crate::explore::{self, Candidate, Explorer, Rank};
use crate::render::scatter::{ScatterLayout, draw_scatter_in};
use crate::session::{ExploreRun, Sample, axis_label, options, parse_index};
use plotters::prelude::*;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

fn index_arg(v: f64, what: &str) -> Result<u64, JsValue> {
    if v.is_finite() && v >= 0.0 && v <= explore::MAX_CANDIDATES as f64 && v.fract() == 0.0 {
        Ok(v as u64)
    } else {
        Err(js_error(&format!(
            "explore: {what} {v} is not a candidate number"
        )))
    }
}

/// The explorer of one design (worker side).
#[wasm_bindgen]
pub struct ExplorerHandle(Explorer);

#[wasm_bindgen]
impl ExplorerHandle {
    /// The candidates of a design file's cables with `actuators` actuators on an n x n grid (0:
    /// the design's own grid); `allow_unused` lets cables be left out.
    #[wasm_bindgen(constructor)]
    pub fn new(
        design_json: &str,
        actuators: usize,
        n: usize,
        allow_unused: bool,
    ) -> Result<ExplorerHandle, JsValue> {
        let d = Design::from_json(design_json)?;
        Ok(ExplorerHandle(Explorer::new(
            &d,
            &options(actuators, n, allow_unused),
        )?))
    }
    pub fn count(&self) -> f64 {
        self.0.count() as f64
    }
    /// `[start, end)` of the `i`-th (from 0) of `n` slices.
    pub fn shard(&self, i: u32, n: u32) -> Vec<f64> {
        let r = self.0.enumeration().shard(i as u64, n as u64);
        vec![r.start as f64, r.end as f64]
    }
    /// Evaluates candidates `start..end` (clipped): JSON `[{index, transmission, global}]`.
    #[wasm_bindgen(js_name = evaluateRange)]
    pub fn evaluate_range(&self, start: f64, end: f64) -> Result<String, JsValue> {
        let (s, e) = (index_arg(start, "start")?, index_arg(end, "end")?);
        serde_json::to_string(&self.0.evaluate_range(s..e))
            .map_err(|e| js_error(&format!("internal: {e}")))
    }
}

/// The evaluated candidates of one run (page side).
#[wasm_bindgen]
pub struct ExploreResults {
    run: ExploreRun,
    /// The layout of the last scatter plot.
    layout: Option<ScatterLayout>,
}

/// A run's size before it starts.
#[derive(Serialize)]
struct Estimate {
    count: u64,
    #[serde(flatten)]
    sample: Sample,
    seconds: f64,
}

#[wasm_bindgen]
impl ExploreResults {
    /// A run over a design file's cables, as [`ExplorerHandle::new`] (no evaluation here).
    #[wasm_bindgen(constructor)]
    pub fn new(
        design_json: &str,
        actuators: usize,
        n: usize,
        allow_unused: bool,
    ) -> Result<ExploreResults, JsValue> {
        let d = Design::from_json(design_json)?;
        let run = ExploreRun::new(&d, actuators, n, allow_unused)?;
        Ok(ExploreResults { run, layout: None })
    }
    pub fn count(&self) -> f64 {
        self.run.count() as f64
    }
    /// `{count, candidates, ms, seconds}`: candidates of a sample timed for about `budget_ms`
    /// here, and the seconds the whole run would take on `workers` workers at that rate.
    pub fn estimate(&self, budget_ms: f64, workers: usize) -> Result<JsValue, JsValue> {
        let sample = Sample::measure(&self.run.explorer()?, now, budget_ms);
        let count = self.run.count();
        let seconds = sample.estimate_seconds(count, workers);
        to_js(&Estimate {
            count,
            sample,
            seconds,
        })
    }
    pub fn received(&self) -> usize {
        self.run.received()
    }
    /// Adds a chunk from the worker; returns the number received so far.
    pub fn push(&mut self, chunk: &str) -> Result<usize, JsValue> {
        let list: Vec<Candidate> = serde_json::from_str(chunk)
            .map_err(|e| js_error(&format!("explore: a chunk from the worker is damaged: {e}")))?;
        Ok(self.run.push(list))
    }
    /// `[{index, label}]` of the named candidates (the paper's designs, the current design).
    pub fn named(&self) -> Result<JsValue, JsValue> {
        to_js(self.run.named())
    }
    /// The best `top` rows `{rank, index, transmission, global, label, pareto}`, see
    /// [`ExploreRun::select`].
    pub fn select(
        &mut self,
        rank: &str,
        min_wcw: f64,
        top: usize,
        x: &str,
        y: &str,
        distinct: bool,
    ) -> Result<JsValue, JsValue> {
        let (rank, axes) = (Rank::parse(rank)?, (parse_index(x)?, parse_index(y)?));
        to_js(&self.run.select(&rank, min_wcw, top, axes, distinct))
    }
    #[wasm_bindgen(js_name = shownCount)]
    pub fn shown_count(&self) -> usize {
        self.run.shown_count()
    }
    /// Draws the last selection as `y` against `x` on `canvas` (`css_width` x `css_height` at
    /// `scale` device pixels each); returns the size of the Pareto front.
    #[wasm_bindgen(js_name = drawScatter)]
    pub fn draw_scatter(
        &mut self,
        canvas: &HtmlCanvasElement,
        x: &str,
        y: &str,
        css_width: f64,
        css_height: f64,
        scale: f64,
    ) -> Result<usize, JsValue> {
        let (xi, yi) = (parse_index(x)?, parse_index(y)?);
        let scale = if scale.is_finite() && scale > 0.0 {
            scale.min(3.0)
        } else {
            1.0
        };
        let px = |v: f64| (v.clamp(100.0, 4000.0) * scale).round() as u32;
        let (w, h) = (px(css_width), px(css_height));
        if canvas.width() != w || canvas.height() != h {
            canvas.set_width(w);
            canvas.set_height(h);
        }
        let plot = self.run.plot((xi, yi));
        let layout = ScatterLayout::new(w, h, scale, plot.points);
        let root = backend(canvas)?.into_drawing_area();
        let (xl, yl) = (axis_label(xi), axis_label(yi));
        draw_scatter_in(
            &root,
            &layout,
            plot.points,
            &plot.front,
            &plot.labels,
            xl,
            yl,
        )
        .map_err(draw_error)?;
        root.present().map_err(draw_error)?;
        self.layout = Some(layout);
        Ok(plot.front.len())
    }
    /// The candidate index under device pixel (px, py) of the last plot, within 8 CSS px.
    pub fn pick(&self, px: f64, py: f64) -> Option<f64> {
        Some(self.run.pick(self.layout.as_ref()?, px, py, 8.0)? as f64)
    }
    /// The design file of candidate `index`, on the grid of the design the run started from.
    #[wasm_bindgen(js_name = designJson)]
    pub fn design_json(&self, index: f64) -> Result<String, JsValue> {
        Ok(self.run.design(index_arg(index, "candidate")?)?.to_json())
    }
}
