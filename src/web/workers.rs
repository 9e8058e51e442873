//! The grid's rows on the page's Web Workers (`www/workers.js`): what a worker runs
//! ([`GridWorker`]) and the [`App`] calls that hand out a job and take its bands back
//! (the logic: [`crate::session::workers`]).

use super::{App, to_js};
use crate::session::workers::{self, Band};
use wasm_bindgen::prelude::*;

/// One design compiled in a worker, evaluating bands of its grid's rows.
#[wasm_bindgen]
pub struct GridWorker(crate::robot::Robot);

#[wasm_bindgen]
impl GridWorker {
    /// The design file of a job.
    #[wasm_bindgen(constructor)]
    pub fn new(design: &str) -> Result<GridWorker, JsValue> {
        Ok(GridWorker(crate::Robot::new(&crate::Design::from_json(
            design,
        )?)?))
    }
    /// Rows `start..end`: `{dexterity, stiffness_index, stiffness_magnitude}` (Float32Array),
    /// `wrench_closure` (Uint8Array) and `sums` (Float64Array).
    pub fn band(&self, start: usize, end: usize) -> js_sys::Object {
        let b = workers::evaluate_band(&self.0, start..end);
        let o = js_sys::Object::new();
        let f = |v: &[f32]| JsValue::from(js_sys::Float32Array::from(v));
        super::set(&o, "dexterity", &f(&b.dexterity));
        super::set(&o, "stiffness_index", &f(&b.stiffness_index));
        super::set(&o, "stiffness_magnitude", &f(&b.stiffness_magnitude));
        let wc = js_sys::Uint8Array::from(&b.wrench_closure[..]);
        super::set(&o, "wrench_closure", &wc.into());
        super::set(
            &o,
            "sums",
            &js_sys::Float64Array::from(&b.sums()[..]).into(),
        );
        o
    }
}

#[wasm_bindgen]
impl App {
    /// Computes the maps on `n` workers from now on (0 or 1: on this thread).
    #[wasm_bindgen(js_name = setWorkers)]
    pub fn set_workers(&mut self, n: usize) -> Result<(), JsValue> {
        let r = self.s.set_workers(n);
        self.done(r)
    }
    /// The next job `{generation, design, bands: [[start, end], ...]}` for the workers, if one
    /// is due (see `Session::take_job`).
    #[wasm_bindgen(js_name = takeJob)]
    pub fn take_job(&mut self) -> Result<JsValue, JsValue> {
        self.s
            .take_job()
            .map_or(Ok(JsValue::UNDEFINED), |j| to_js(&j))
    }
    /// Whether maps are pending (a job out, or an edit waiting for one).
    #[wasm_bindgen(getter, js_name = jobPending)]
    pub fn job_pending(&self) -> bool {
        self.s.job_pending()
    }
    /// One band of job `generation` from a worker.
    #[allow(clippy::too_many_arguments)] // the band's arrays as they come from the worker
    #[wasm_bindgen(js_name = putBand)]
    pub fn put_band(
        &mut self,
        generation: u64,
        start: usize,
        end: usize,
        dexterity: Vec<f32>,
        stiffness_index: Vec<f32>,
        stiffness_magnitude: Vec<f32>,
        wrench_closure: Vec<u8>,
        sums: &[f64],
    ) -> Result<(), JsValue> {
        let acc = Band::sums_from(sums)?;
        let band = Band {
            rows: start..end,
            dexterity,
            stiffness_index,
            stiffness_magnitude,
            wrench_closure,
            acc,
        };
        self.s.put_band(generation, band);
        Ok(())
    }
    /// Shows job `generation`'s maps, `ms` after it went out, and draws them.
    #[wasm_bindgen(js_name = finishJob)]
    pub fn finish_job(&mut self, generation: u64, ms: f64) -> Result<(), JsValue> {
        let r = self.s.finish_bands(generation, ms);
        self.done(r)
    }
}
