// A Web Worker (a module worker) of the page's grid pool (www/workers.js): its own instance of
// the wasm module, evaluating bands of rows of a design's grid with the same Rust function as
// one thread (GridWorker.band, i.e. grid::evaluate_rows), so the maps are the same bits.
//
// Messages in:  {type: "init", module}                       (the compiled cdpr_bg.wasm)
//               {type: "band", generation, design, start, end}
// Messages out: {type: "ready"} | {type: "band", generation, start, end, band, ms} (transferred)
//               {type: "error", generation, message}
// (`ms`: how long the band took here, by which the App shares out the next job's rows)

import init, { GridWorker } from "./cdpr.js";

let ready = null;
let cached = { design: null, worker: null };

self.onmessage = async (ev) => {
  const msg = ev.data;
  try {
    if (msg.type === "init") {
      ready = init({ module_or_path: msg.module || new URL("cdpr_bg.wasm", import.meta.url) });
      await ready;
      self.postMessage({ type: "ready" });
      return;
    }
    if (msg.type !== "band") return;
    await ready;
    if (cached.design !== msg.design) {
      cached.worker?.free();
      cached = { design: msg.design, worker: new GridWorker(msg.design) };
    }
    const t0 = performance.now();
    const band = cached.worker.band(msg.start, msg.end);
    const ms = performance.now() - t0;
    const buffers = Object.values(band).map((a) => a.buffer);
    self.postMessage({ type: "band", generation: msg.generation, start: msg.start, end: msg.end, band, ms }, buffers);
  } catch (e) {
    self.postMessage({ type: "error", generation: msg.generation, message: (e && e.message) || String(e) });
  }
};
