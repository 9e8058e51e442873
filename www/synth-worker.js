// The Synthesis panel's Web Worker (a module worker): one run of the core's synthesis
// (synthesizeDesign, src/web/synthesis.rs) on the design file it is sent, the live report
// posted about ten times a second, the result at the end. The page cancels a run by
// terminating the worker; the search is deterministic, so the result is `cdpr synth`'s for
// the same seed and evaluations.
//
// Messages in:  {type: "run", id, module, design, evaluations, seed}
//               (module: the compiled cdpr_bg.wasm, shared by the page so it is compiled once)
// Messages out: {type: "progress", id, live}   live: {evaluations, budget, best, design}
//               {type: "done", id, result}     result: {design, objective, certificate, top, ...}
//               {type: "error", id, message}

import init, { synthesizeDesign } from "./cdpr.js";

let ready = null;

self.onmessage = async (ev) => {
  const msg = ev.data;
  if (!msg || msg.type !== "run") return;
  const id = msg.id;
  try {
    if (!ready) ready = init({ module_or_path: msg.module || new URL("cdpr_bg.wasm", import.meta.url) });
    await ready;
    const result = synthesizeDesign(msg.design, msg.evaluations, msg.seed,
      (live) => self.postMessage({ type: "progress", id, live }));
    self.postMessage({ type: "done", id, result });
  } catch (e) {
    self.postMessage({ type: "error", id, message: (e && e.message) || String(e) });
  }
};
