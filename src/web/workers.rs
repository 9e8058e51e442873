//! The grid's rows on the page's Web Workers (`www/workers.js`): what a worker runs
//! ([`GridWorker`]) and the [`App`] calls that take its bands back (the logic, and
//! `setWorkers`, `takeJob`, `jobPending`: [`crate::session::workers::Workers`]).

use super::{App, internal_js_error, set};
use crate::session::workers::{self, Band};
use js_sys::{Float32Array, Float64Array, Object, Reflect, Uint8Array};
use wasm_bindgen::prelude::*;

/// One design compiled in a worker, evaluating bands of its grid's rows.
#[wasm_bindgen]
pub struct GridWorker(crate::Robot);

#[wasm_bindgen]
impl GridWorker {
    /// The design file of a job.
    #[wasm_bindgen(constructor)]
    pub fn new(design: &str) -> Result<GridWorker, JsValue> {
        let d = crate::Design::from_json(design)?;
        Ok(GridWorker(crate::Robot::new(&d)?))
    }
    /// Rows `start..end`: `{f32, u8, sums}`, the typed arrays of [`Band::pack`].
    pub fn band(&self, start: usize, end: usize) -> Object {
        let band = workers::evaluate_band(&self.0, start..end);
        let (f, u) = band.maps();
        // each map copied once, straight into its span of the message's array
        let (fs, us) = (spans(&f), spans(&u));
        let fa = Float32Array::new_with_length(fs.last().map_or(0, |s| s.1[1]));
        let ua = Uint8Array::new_with_length(us.last().map_or(0, |s| s.1[1]));
        fs.into_iter()
            .for_each(|(m, [a, e])| fa.subarray(a, e).copy_from(m));
        us.into_iter()
            .for_each(|(m, [a, e])| ua.subarray(a, e).copy_from(m));
        let o = Object::new();
        set(&o, "f32", &fa.into());
        set(&o, "u8", &ua.into());
        set(&o, "sums", &Float64Array::from(&band.sums()[..]).into());
        o
    }
}

/// Each of `maps` with its span `[start, end)` in one array holding them one after another.
fn spans<'a, T>(maps: &[&'a [T]]) -> Vec<(&'a [T], [u32; 2])> {
    let mut at = 0;
    let span = |m: &&'a [T]| {
        let s = [at, at + m.len() as u32];
        at = s[1];
        (*m, s)
    };
    maps.iter().map(span).collect()
}

/// The typed array `o[key]` (of the kind `T` a band holds there).
fn array<T: JsCast>(o: &JsValue, key: &str) -> Result<T, JsValue> {
    let v = Reflect::get(o, &key.into())?;
    v.dyn_into::<T>()
        .map_err(|_| internal_js_error(&format!("a band lacks its {key} array")))
}

#[wasm_bindgen]
impl App {
    /// Rows `start..end` of job `generation`, as `GridWorker::band` gave them.
    #[wasm_bindgen(js_name = putBand)]
    pub fn put_band(
        &mut self,
        generation: u32,
        start: usize,
        end: usize,
        band: JsValue,
    ) -> Result<(), JsValue> {
        // the message's own arrays (`Float32Array::new` of one would copy it first)
        let (f, u) = (
            array::<Float32Array>(&band, "f32")?,
            array::<Uint8Array>(&band, "u8")?,
        );
        let (nf, nu) = Band::map_counts(f.length() as usize, u.length() as usize)?;
        let n = u.length() / nu as u32;
        let fs = (0..nf as u32).map(|k| f.subarray(k * n, (k + 1) * n).to_vec());
        let us = (0..nu as u32).map(|k| u.subarray(k * n, (k + 1) * n).to_vec());
        let sums = array::<Float64Array>(&band, "sums")?.to_vec();
        let w = &mut self.0.session.workers();
        Ok(w.put_maps(
            u64::from(generation),
            start..end,
            fs.collect(),
            us.collect(),
            &sums,
        )?)
    }
    /// Spreads every design over the workers, or (false, the default) only the slow ones.
    #[wasm_bindgen(js_name = setAlwaysWorkers)]
    pub fn set_always_workers(&mut self, always: bool) {
        self.0.session.workers().set_always_workers(always);
    }
    /// Thread `k` (0: this one) computed `rows` rows in `ms` ms (see `Session::band_time`).
    #[wasm_bindgen(js_name = bandTime)]
    pub fn band_time(&mut self, k: usize, rows: usize, ms: f64) {
        self.0.session.workers().band_time(k, rows, ms);
    }
    /// This thread was free to take the workers' bands `ms` after its own band's end
    /// (see `Session::band_lag`).
    #[wasm_bindgen(js_name = bandLag)]
    pub fn band_lag(&mut self, ms: f64) {
        self.0.session.workers().band_lag(ms);
    }
    /// Computes rows `start..end` of job `generation` on this thread (its first band).
    #[wasm_bindgen(js_name = runBand)]
    pub fn run_band(&mut self, generation: u32, start: usize, end: usize) {
        self.0
            .session
            .workers()
            .run_band(u64::from(generation), start, end);
    }
    /// Shows job `generation`'s maps, `ms` after it went out, and draws them.
    #[wasm_bindgen(js_name = finishJob)]
    pub fn finish_job(&mut self, generation: u32, ms: f64) -> Result<(), JsValue> {
        let r = self
            .0
            .session
            .workers()
            .finish_bands(u64::from(generation), ms);
        Ok(self.0.done(r)?)
    }
}
