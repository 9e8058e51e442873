//! The grid's rows on the page's Web Workers (`www/workers.js`): what a worker runs
//! ([`GridWorker`]) and the [`App`] calls that hand out a job and take its bands back
//! (the logic: [`crate::session::workers`]).

use super::{App, js_error, set, to_js};
use crate::session::workers::{self, Band};
use js_sys::{Float32Array, Float64Array, Object, Reflect, Uint8Array};
use wasm_bindgen::prelude::*;

/// The arrays of a band, as a worker posts them.
const ARRAYS: [&str; 7] = [
    "dexterity",
    "stiffness_index",
    "stiffness_magnitude",
    "capacity_margin",
    "wrench_closure",
    "wrench_feasible",
    "sums",
];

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
    /// Rows `start..end`: an object of typed arrays named as in [`Band`], and `sums`.
    pub fn band(&self, start: usize, end: usize) -> Object {
        let b = workers::evaluate_band(&self.0, start..end);
        let o = Object::new();
        let f32s = [
            &b.dexterity,
            &b.stiffness_index,
            &b.stiffness_magnitude,
            &b.capacity_margin,
        ];
        for (k, v) in ARRAYS.iter().zip(f32s) {
            set(&o, k, &Float32Array::from(&v[..]).into());
        }
        for (k, v) in ARRAYS[4..]
            .iter()
            .zip([&b.wrench_closure, &b.wrench_feasible])
        {
            set(&o, k, &Uint8Array::from(&v[..]).into());
        }
        set(&o, "sums", &Float64Array::from(&b.sums()[..]).into());
        o
    }
}

fn array(o: &JsValue, key: &str) -> Result<JsValue, JsValue> {
    let v = Reflect::get(o, &key.into())?;
    (!v.is_undefined())
        .then_some(v)
        .ok_or_else(|| js_error(&format!("internal: a band lacks {key}")))
}

#[wasm_bindgen]
impl App {
    /// Computes the maps on this thread and `n` workers from now on (0: this thread alone).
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
    /// Rows `start..end` of job `generation`, as `GridWorker::band` gave them.
    #[wasm_bindgen(js_name = putBand)]
    pub fn put_band(
        &mut self,
        generation: u32,
        start: usize,
        end: usize,
        band: JsValue,
    ) -> Result<(), JsValue> {
        let f = |k| Ok::<_, JsValue>(Float32Array::new(&array(&band, k)?).to_vec());
        let u = |k| Ok::<_, JsValue>(Uint8Array::new(&array(&band, k)?).to_vec());
        let acc = Band::sums_from(&Float64Array::new(&array(&band, "sums")?).to_vec())?;
        let b = Band {
            rows: start..end,
            dexterity: f("dexterity")?,
            stiffness_index: f("stiffness_index")?,
            stiffness_magnitude: f("stiffness_magnitude")?,
            capacity_margin: f("capacity_margin")?,
            wrench_closure: u("wrench_closure")?,
            wrench_feasible: u("wrench_feasible")?,
            acc,
        };
        self.s.put_band(u64::from(generation), b);
        Ok(())
    }
    /// Computes rows `start..end` of job `generation` on this thread (its first band).
    #[wasm_bindgen(js_name = runBand)]
    pub fn run_band(&mut self, generation: u32, start: usize, end: usize) {
        self.s.run_band(u64::from(generation), start, end);
    }
    /// Shows job `generation`'s maps, `ms` after it went out, and draws them.
    #[wasm_bindgen(js_name = finishJob)]
    pub fn finish_job(&mut self, generation: u32, ms: f64) -> Result<(), JsValue> {
        let r = self.s.finish_bands(u64::from(generation), ms);
        self.done(r)
    }
}
