// The explorer's Web Worker (a module worker): evaluates one slice of the enumeration with the
// core's ExplorerHandle and posts the candidates back in chunks, so that the page stays
// responsive. The page cancels a run by terminating the worker.
//
// Messages in:  {type: "run", id, module, design, actuators, n, allowUnused, start, end, chunk}
//               (module: the compiled cdpr_bg.wasm, shared by the page so it is compiled once)
// Messages out: {type: "chunk", id, json, done}   json: candidates start..start+done so far
//               {type: "done", id, ms, setupMs}
//               {type: "error", id, message}

import init, { ExplorerHandle } from "./cdpr.js";

let ready = null;

self.onmessage = async (ev) => {
  const msg = ev.data;
  if (!msg || msg.type !== "run") return;
  const id = msg.id;
  try {
    if (!ready) {
      ready = init({ module_or_path: msg.module || new URL("cdpr_bg.wasm", import.meta.url) });
    }
    await ready;
    const t0 = performance.now();
    const ex = new ExplorerHandle({ design: msg.design, actuators: msg.actuators, n: msg.n, allowUnused: msg.allowUnused });
    const setupMs = performance.now() - t0;
    const chunk = Math.max(1, msg.chunk | 0 || 64);
    try {
      for (let i = msg.start; i < msg.end; i += chunk) {
        const to = Math.min(msg.end, i + chunk);
        const json = ex.evaluateRange(i, to);
        self.postMessage({ type: "chunk", id, json, done: to - msg.start });
      }
    } finally {
      ex.free();
    }
    self.postMessage({ type: "done", id, ms: performance.now() - t0, setupMs });
  } catch (e) {
    self.postMessage({ type: "error", id, message: (e && e.message) || String(e) });
  }
};
