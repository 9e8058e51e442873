//! The Synthesis panel on the page, thin bindings (`www/synth.js`, `www/synth-worker.js`):
//!
//! - [`synthesize_design`] (the Web Worker): a run of [`crate::session::synthesis::run`],
//!   the live report handed to a JS callback about ten times a second;
//! - `App` methods forwarding to the session's synthesis methods
//!   ([`crate::session::synthesis`]), then drawing what changed.

use super::{App, internal_js_error, to_js};
use crate::design::Design;
use crate::session::PageResult;
use crate::synthesis::Live;
use wasm_bindgen::prelude::*;

fn from_js<T: serde::de::DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(v)
        .map_err(|e| internal_js_error(&format!("synthesis: {what}: {e}")))
}

/// A whole number from JS (`undefined`, `null` or not a whole number >= 0: none).
fn whole(v: Option<f64>) -> Option<u64> {
    v.filter(|n| n.is_finite() && *n >= 0.0 && n.fract() == 0.0)
        .map(|n| n as u64)
}

/// Runs the synthesis of a design file as `cdpr synth --evaluations N --seed S` does;
/// `progress(live)` hears `{evaluations, budget, best, design}` at most every 100 ms.
/// Returns `{design, objective, certificate, top, evaluations, seconds}`.
#[wasm_bindgen(js_name = synthesizeDesign)]
pub fn synthesize_design(
    design: &str,
    evaluations: Option<f64>,
    seed: Option<f64>,
    progress: &js_sys::Function,
) -> Result<JsValue, JsValue> {
    let d = Design::from_json(design)?;
    let mut last = f64::NEG_INFINITY;
    let mut cb = |l: &Live| {
        let t = js_sys::Date::now();
        if t - last >= 100.0 {
            last = t;
            if let Ok(v) = to_js(l) {
                let _ = progress.call1(&JsValue::NULL, &v);
            }
        }
    };
    let r = crate::session::synthesis::run(
        &d,
        whole(evaluations),
        whole(seed),
        js_sys::Date::now,
        Some(&mut cb),
    )?;
    to_js(&r)
}

#[wasm_bindgen]
impl App {
    /// The `synthesis` section as edited, or `undefined`.
    #[wasm_bindgen(js_name = synthesisSection)]
    pub fn synthesis_section(&self) -> Result<JsValue, JsValue> {
        self.0
            .session
            .synthesis()
            .section()
            .map_or(Ok(JsValue::UNDEFINED), to_js)
    }
    /// The panel's fields as text by design-file path (the text typed that the section
    /// could not take, while its problem is pending), or `undefined`.
    #[wasm_bindgen(js_name = synthesisFields)]
    pub fn synthesis_fields(&self) -> Result<JsValue, JsValue> {
        self.0
            .session
            .synthesis()
            .fields()
            .map_or(Ok(JsValue::UNDEFINED), |f| to_js(&f))
    }
    /// Frees a rigid design's platform points: a small box around each (one undoable edit).
    #[wasm_bindgen(js_name = freeSynthesisPlatform)]
    pub fn free_synthesis_platform(&mut self) -> Result<(), JsValue> {
        let r = self.0.session.synthesis_edit().free_platform();
        Ok(self.0.done(r)?)
    }
    /// Fixes the platform points again: the platform boxes removed (one undoable edit).
    #[wasm_bindgen(js_name = fixSynthesisPlatform)]
    pub fn fix_synthesis_platform(&mut self) -> Result<(), JsValue> {
        let r = self.0.session.synthesis_edit().fix_platform();
        Ok(self.0.done(r)?)
    }
    /// Creates the default requirement from the design (one undoable edit).
    #[wasm_bindgen(js_name = setupSynthesis)]
    pub fn setup_synthesis(&mut self) -> Result<(), JsValue> {
        let r = self.0.session.synthesis_edit().setup();
        Ok(self.0.done(r)?)
    }
    /// Removes the section (one undoable edit).
    #[wasm_bindgen(js_name = removeSynthesis)]
    pub fn remove_synthesis(&mut self) -> Result<(), JsValue> {
        let r = self.0.session.synthesis_edit().remove();
        Ok(self.0.done(r)?)
    }
    /// Sets a field `synthesis.…` to the text typed.
    #[wasm_bindgen(js_name = setSynthesisField)]
    pub fn set_synthesis_field(&mut self, field: &str, text: &str) -> Result<(), JsValue> {
        let r = self.0.session.synthesis_edit().set_field(field, text);
        Ok(self.0.done(r)?)
    }
    /// Sets the region's x and y ranges (metres).
    #[wasm_bindgen(js_name = setSynthesisRegion)]
    pub fn set_synthesis_region(
        &mut self,
        x0: f64,
        x1: f64,
        y0: f64,
        y1: f64,
    ) -> Result<(), JsValue> {
        let r = self
            .0
            .session
            .synthesis_edit()
            .set_region([x0, x1], [y0, y1]);
        Ok(self.0.done(r)?)
    }
    /// The anchor box under device pixel (px, py) of the robot view (within 6 CSS px), or -1.
    #[wasm_bindgen(js_name = synthesisBoxAt)]
    pub fn synthesis_box_at(&self, px: f64, py: f64) -> i32 {
        let pane = self.0.robot_pane();
        let (Some((x, y)), Some(v)) = (pane.to_m(px, py), pane.view()) else {
            return -1;
        };
        let reach = 6.0 * v.scale / v.px_per_m.max(1e-9);
        let j = self.0.session.synthesis().box_at(x, y, reach);
        j.map_or(-1, |j| j as i32)
    }
    /// Grabs anchor box `j` for a drag in the robot view.
    #[wasm_bindgen(js_name = grabSynthesisBox)]
    pub fn grab_synthesis_box(&mut self, j: usize) -> Result<(), JsValue> {
        Ok(self.0.session.synthesis_edit().grab_box(j)?)
    }
    /// Moves the grabbed box by the drag from device pixel (px0, py0), where it was grabbed,
    /// to (px, py) of the robot view.
    #[wasm_bindgen(js_name = moveSynthesisBox)]
    pub fn move_synthesis_box(
        &mut self,
        px0: f64,
        py0: f64,
        px: f64,
        py: f64,
    ) -> Result<(), JsValue> {
        let pane = self.0.robot_pane();
        let (Some(a), Some(b)) = (pane.to_m(px0, py0), pane.to_m(px, py)) else {
            return Ok(());
        };
        let r = (self.0.session)
            .synthesis_edit()
            .move_box(b.0 - a.0, b.1 - a.1);
        Ok(self.0.done(r)?)
    }
    /// Ends a box drag (recorded for undo); whether there was one.
    #[wasm_bindgen(js_name = releaseSynthesisBox)]
    pub fn release_synthesis_box(&mut self) -> Result<bool, JsValue> {
        let r = self.0.session.synthesis_edit().release_box();
        Ok(self.0.done(Ok(r))?)
    }
    /// The design file a run starts from (throws when the design cannot run).
    #[wasm_bindgen(js_name = synthesisJob)]
    pub fn synthesis_job(&self) -> Result<String, JsValue> {
        Ok(self.0.session.synthesis().job()?)
    }
    /// A run started.
    #[wasm_bindgen(js_name = synthesisStarted)]
    pub fn synthesis_started(&mut self) -> Result<(), JsValue> {
        self.0.session.synthesis_edit().started();
        Ok(self.0.done(Ok(()))?)
    }
    /// The worker's live report.
    #[wasm_bindgen(js_name = synthesisProgress)]
    pub fn synthesis_progress(&mut self, live: JsValue) -> Result<(), JsValue> {
        let l: Live = from_js(live, "the live report")?;
        self.0.session.synthesis_edit().progress(l);
        Ok(self.0.done(Ok(()))?)
    }
    /// The worker's result; false when another design was loaded since the run started.
    #[wasm_bindgen(js_name = synthesisDone)]
    pub fn synthesis_done(&mut self, result: JsValue) -> Result<bool, JsValue> {
        let r: PageResult = from_js(result, "the result")?;
        let kept = self.0.session.synthesis_edit().done(r);
        Ok(self.0.done(Ok(kept))?)
    }
    /// The run was cancelled.
    #[wasm_bindgen(js_name = synthesisCancel)]
    pub fn synthesis_cancel(&mut self) -> Result<(), JsValue> {
        self.0.session.synthesis_edit().cancel();
        Ok(self.0.done(Ok(()))?)
    }
    /// The last result's design file, if a run has finished.
    #[wasm_bindgen(js_name = synthesisResultJson)]
    pub fn synthesis_result_json(&self) -> Option<String> {
        let r = self.0.session.synthesis().state().result.as_ref()?;
        Some(r.design.to_json())
    }
    /// Loads top design `i` of the last result into the editor (one undoable edit).
    #[wasm_bindgen(js_name = loadTopDesign)]
    pub fn load_top_design(&mut self, i: usize) -> Result<(), JsValue> {
        let r = self.0.session.synthesis_edit().load_top(i);
        Ok(self.0.done(r)?)
    }
}
