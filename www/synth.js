// The Synthesis panel (issue 17): the design's `synthesis` section (the required region, one
// anchor box per cable, actuators, transmission, objective, budget, seed) edited through the
// App's edit model (every input carries its design-file path in data-field: Undo/Redo,
// autosave, share link, problems marked at their field by app.js); a run in a Web Worker
// (www/synth-worker.js) with a progress bar, the best design so far drawn in the robot view,
// and Cancel; at the end, the top designs (click one to load it: one undoable edit) and the
// certificate drawn on the maps (src/session/synthesis/draw.rs).
//
// Platform boxes (rigid designs): "Free the platform points" gives each a box, "Fix the
// platform points" removes them. The transmission may be a list of matrices typed as text.
// A field's text comes from the App (app.synthesisFields()): what was typed and could not be
// taken stays as typed, its problem marked, until a valid edit or Undo.
//
// "Draw region": while on, a drag on any map sets the region's x and y; Shift + drag on an
// anchor box in the robot view moves it.
// For scripts and tests: window.cdprSynth ({run({evaluations, seed}) -> Promise, cancel(),
// busy}) and window.cdprSynthLast (the last run's figures and design file).
// All text reaches the page through textContent.

const $ = (id) => document.getElementById(id);
const app = () => window.cdprApp;
const act = (fn, opts) => window.cdprPage.act(fn, opts);

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "dataset") Object.assign(e.dataset, v);
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("aria-") || k === "for" || k === "role") e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) e.append(c);
  return e;
}

let ids = 0;
const fmt = (v) => (v == null ? "" : String(v));

function field(label, path, value, hint = "") {
  const id = `syn-${++ids}`;
  return el("div", { className: "field" },
    el("label", { for: id, text: label, title: hint }),
    el("input", { id, value: fmt(value), inputmode: "decimal", dataset: { field: path } }),
    el("span", { className: "field-error" }));
}

function choice(label, path, value, options) {
  const id = `syn-${++ids}`;
  const s = el("select", { id, dataset: { field: path } },
    ...options.map(([v, t]) => el("option", { value: v, text: t })));
  s.value = value;
  return el("div", { className: "field" }, el("label", { for: id, text: label }), s,
    el("span", { className: "field-error" }));
}

function check(label, path, hint = "") {
  const id = `syn-${++ids}`;
  return el("div", { className: "field check" },
    el("label", { for: id, text: label, title: hint }),
    el("input", { id, type: "checkbox", dataset: { field: path } }),
    el("span", { className: "field-error" }));
}

// A box table (anchors or platform points): one row per cable, min and max of x and y, each
// input carrying its design-file path (synthesis.<name>[j].x[0], ...).
function boxTable(name, count, what, caption) {
  const rows = Array.from({ length: count }, (_, j) => el("tr", {}, el("th", { scope: "row", text: String(j + 1) }),
    ...["x[0]", "x[1]", "y[0]", "y[1]"].map((c) => el("td", {}, el("input", {
      inputmode: "decimal", dataset: { field: `synthesis.${name}[${j}].${c}` },
      "aria-label": `cable ${j + 1} ${what} ${c[0]} ${c[2] === "0" ? "min" : "max"} (m)` })))));
  return el("table", { className: `syn-${name}` },
    el("caption", { text: caption }),
    el("thead", {}, el("tr", {}, ...["cable", "x min", "x max", "y min", "y max"].map((t) => el("th", { scope: "col", text: t })))),
    el("tbody", {}, ...rows));
}

// The transmission: any C, the design's, or these matrices (the list's text in a textarea,
// read by the App: src/session/synthesis/matrices.rs). Select and textarea carry the same
// design-file path; the App's text for it is "any", "fixed" or the list's text.
function transmission(isList) {
  const id = `syn-${++ids}`;
  const s = el("select", { id, dataset: { field: "synthesis.transmission" } },
    ...[["any", "any C (searched)"], ["fixed", "the design's C"], ["list", "these matrices"]].map(([v, t]) => el("option", { value: v, text: t })));
  const f = el("div", { className: "field syn-transmission" }, el("label", { for: id, text: "transmission C" }), s);
  if (isList) {
    const tid = `syn-${++ids}`;
    f.append(el("label", { for: tid, text: "matrices: one per paragraph (a blank line between), a row a line (or apart by ;), entries 0/1" }),
      el("textarea", { id: tid, rows: 6, cols: 24, spellcheck: false, dataset: { field: "synthesis.transmission" } }));
  }
  f.append(el("span", { className: "field-error" }));
  return f;
}

const state = { shape: "", drawing: false, worker: null, runId: 0, busy: false, pending: null, module: null, t0: 0 };

function render() {
  const root = $("synthesis");
  if (!root || !app()) return;
  const sec = app().synthesisSection();
  const rigid = document.body.classList.contains("rigid");
  // another design loaded: the App dropped the last result
  if (state.last && app().synthesisResultJson() === undefined) {
    state.last = null;
    $("syn-results")?.replaceChildren();
    setStatus("");
    if ($("syn-bar")) $("syn-bar").value = 0;
  }
  const shape = sec ? `${sec.anchors.length}/${rigid}/${!!sec.platform}/${Array.isArray(sec.transmission)}` : "none";
  if (shape !== state.shape) {
    state.shape = shape;
    build(root, sec, rigid);
  }
  if (!sec) return;
  // the App's text of each field: the section's values, or the text typed that the section
  // could not take while its problem is pending
  for (const [path, v] of Object.entries(app().synthesisFields())) {
    for (const input of root.querySelectorAll(`[data-field="${path}"]`)) {
      if (input.type === "checkbox") input.checked = v === "true";
      else if (input.tagName === "SELECT" && path === "synthesis.transmission") {
        input.value = v === "any" || v === "fixed" ? v : "list";
      } else if (document.activeElement !== input && input.value !== v) input.value = v;
    }
  }
}

function build(root, sec, rigid) {
  const head = el("div", { className: "syn-head" }, el("h2", { text: "Synthesis" }),
    el("p", { className: "hint", text: "From a required region to anchors and a transmission matrix C, with a proof that the design meets the requirement over the whole region." }));
  if (!sec) {
    const b = el("button", { type: "button", id: "syn-setup", text: "Set up a synthesis" });
    b.addEventListener("click", () => act(() => app().setupSynthesis(), { rebuild: true }));
    root.replaceChildren(head, el("p", { className: "hint", text: "This design has no synthesis section yet: set one up from it (the middle of the workspace as the region, each anchor free along the frame edge it sits on)." }), b);
    return;
  }
  const region = el("fieldset", { className: "syn-region" }, el("legend", { text: "Required region" }),
    field("x min (m)", "synthesis.region.x[0]", ""), field("x max (m)", "synthesis.region.x[1]", ""),
    field("y min (m)", "synthesis.region.y[0]", ""), field("y max (m)", "synthesis.region.y[1]", ""));
  if (rigid) {
    region.append(field("φ from (rad)", "synthesis.region.phi_range[0]", ""), field("φ to (rad)", "synthesis.region.phi_range[1]", ""));
  }
  const draw = el("button", { type: "button", id: "syn-draw", text: "Draw region", "aria-pressed": "false",
    title: "Then drag a rectangle on any map" });
  draw.addEventListener("click", () => setDrawing(!state.drawing));
  region.append(draw);
  const table = el("div", { className: "table-wrap", dataset: { group: "synthesis" } },
    boxTable("anchors", sec.anchors.length, "anchor", "Anchor boxes (m): where each cable's base may go (min = max: fixed)"));
  // the platform points (rigid designs): fixed, or a box each in the platform's frame
  if (sec.platform) {
    const fix = el("button", { type: "button", id: "syn-fix-platform", text: "Fix the platform points" });
    fix.addEventListener("click", () => act(() => app().fixSynthesisPlatform(), { rebuild: true }));
    if (rigid) {
      table.append(boxTable("platform", sec.platform.length, "platform point",
        "Platform boxes (m, platform frame): where each cable's platform point may go (min = max: fixed)"));
    }
    table.append(el("div", { className: "syn-buttons" }, fix));
  } else if (rigid) {
    const free = el("button", { type: "button", id: "syn-free-platform", text: "Free the platform points",
      title: "A box around each platform point (a tenth of the farthest point's distance either way) for the search" });
    free.addEventListener("click", () => act(() => app().freeSynthesisPlatform(), { rebuild: true }));
    table.append(el("p", { className: "hint", text: "The platform points are fixed (the design's own)." }),
      el("div", { className: "syn-buttons" }, free));
  }
  const opts = el("div", { className: "syn-opts" },
    field("actuators (or a range 3-5)", "synthesis.actuators", "", "A range gives the Pareto front of actuators used against the objective"),
    transmission(Array.isArray(sec.transmission)),
    choice("objective", "synthesis.objective", "", [["", "default (capacity with forces, else wcw)"], ["capacity", "capacity margin (N)"], ["wcw", "wrench-closure margin (rad)"], ["gdi", "mean dexterity (GDI)"]]),
    field("evaluations", "synthesis.budget.evaluations", ""),
    field("seed", "synthesis.seed", ""),
    field("min anchor spacing (m)", "synthesis.require.min_anchor_spacing", ""),
    check("no cable interference", "synthesis.require.interference_free",
      "Every candidate must be free of cable-cable contacts and platform crossings over the whole region"));
  const run = el("button", { type: "button", id: "syn-run", text: "Run synthesis" });
  const cancel = el("button", { type: "button", id: "syn-cancel", text: "Cancel", disabled: true });
  const remove = el("button", { type: "button", id: "syn-remove", text: "Remove the synthesis section" });
  run.addEventListener("click", () => startRun().catch(() => {}));
  cancel.addEventListener("click", () => cancelRun());
  remove.addEventListener("click", () => { cancelRun(); act(() => app().removeSynthesis(), { rebuild: true }); });
  const progress = el("div", { className: "syn-progress" },
    el("label", { for: "syn-bar", text: "Progress" }),
    el("progress", { id: "syn-bar", max: 1, value: 0 }),
    el("span", { id: "syn-status", role: "status", text: "" }));
  const results = el("div", { id: "syn-results", className: "syn-results" });
  root.replaceChildren(head, el("div", { className: "syn-body", dataset: { group: "synthesis" } },
    el("div", {}, region, opts, el("div", { className: "syn-buttons" }, run, cancel, remove), progress,
      el("span", { className: "field-error", id: "err-synthesis", role: "alert" })),
    table), results);
  if (state.last) showResult(state.last);
}

function setDrawing(on) {
  state.drawing = on;
  const b = $("syn-draw");
  if (b) {
    b.setAttribute("aria-pressed", String(on));
    b.textContent = on ? "Drawing: drag on a map (click to stop)" : "Draw region";
  }
  document.body.classList.toggle("syn-drawing", on);
  // the maps are above the panel: bring the first into view to drag on
  if (on) $("map-dexterity")?.scrollIntoView({ block: "center", behavior: "instant" });
}

function canvasPoint(canvas, ev) {
  const r = canvas.getBoundingClientRect();
  return [(ev.clientX - r.left) * (canvas.width / r.width), (ev.clientY - r.top) * (canvas.height / r.height)];
}

// A drag on a map while drawing: the region's corners (through the map's pixel-to-pose
// mapping, app.poseAt), one edit at the release.
function wireMaps() {
  const maps = $("maps");
  let from = null;
  maps.addEventListener("pointerdown", (ev) => {
    const c = ev.target;
    if (!state.drawing || c.tagName !== "CANVAS") return;
    const [x, y] = canvasPoint(c, ev);
    const p = app().poseAt(+c.dataset.row, x, y);
    if (!p) return;
    ev.preventDefault();
    ev.stopPropagation();
    from = { c, p };
    c.setPointerCapture(ev.pointerId);
  }, true);
  maps.addEventListener("pointerup", (ev) => {
    if (!from) return;
    const { c, p } = from;
    from = null;
    const [x, y] = canvasPoint(c, ev);
    const q = app().poseAt(+c.dataset.row, x, y) || p;
    if (q[0] !== p[0] && q[1] !== p[1]) {
      act(() => app().setSynthesisRegion(p[0], q[0], p[1], q[1]), {});
      render();
    }
    setDrawing(false);
    state.swallowClick = true;
  }, true);
  maps.addEventListener("click", (ev) => {
    if (state.swallowClick) {
      state.swallowClick = false;
      ev.stopPropagation();
    }
  }, true);
}

// Shift + drag on an anchor box in the robot view moves the box (its size kept); one edit at
// the release.
function wireRobot() {
  const robot = $("robot");
  if (!robot) return;
  let from = null;
  robot.addEventListener("pointerdown", (ev) => {
    if (!ev.shiftKey || !app().synthesisSection() || window.cdprPage.readOnly()) return;
    const [x, y] = canvasPoint(robot, ev);
    const j = app().synthesisBoxAt(x, y);
    if (j < 0) return;
    ev.preventDefault();
    ev.stopImmediatePropagation();
    app().grabSynthesisBox(j);
    from = [x, y];
    robot.setPointerCapture(ev.pointerId);
  }, true);
  robot.addEventListener("pointermove", (ev) => {
    if (!from) return;
    ev.stopImmediatePropagation();
    const [x, y] = canvasPoint(robot, ev);
    try {
      app().moveSynthesisBox(from[0], from[1], x, y);
    } catch { /* marked at the release */ }
  }, true);
  const up = (ev) => {
    if (!from) return;
    ev.stopImmediatePropagation();
    from = null;
    act(() => app().releaseSynthesisBox(), {});
    render();
  };
  robot.addEventListener("pointerup", up, true);
  robot.addEventListener("pointercancel", up, true);
}

async function compiled() {
  if (!state.module) state.module = await WebAssembly.compileStreaming(fetch(new URL("cdpr_bg.wasm", document.baseURI)));
  return state.module;
}

function setStatus(t) {
  const s = $("syn-status");
  if (s) s.textContent = t;
}

function busy(on) {
  state.busy = on;
  if ($("syn-run")) $("syn-run").disabled = on;
  if ($("syn-cancel")) $("syn-cancel").disabled = !on;
}

function eta(live) {
  const secs = (performance.now() - state.t0) / 1000;
  const rate = live.evaluations / Math.max(secs, 1e-3);
  const left = (live.budget - live.evaluations) / Math.max(rate, 1e-9);
  return Number.isFinite(left) ? `about ${Math.ceil(left)} s left` : "";
}

// Runs the section's synthesis (or with the given evaluations / seed) in a worker.
async function startRun(opts = {}) {
  if (state.busy) cancelRun();
  let design;
  try {
    design = app().synthesisJob();
  } catch (e) {
    window.cdprPage.act(() => { throw e; });
    throw e;
  }
  const sec = app().synthesisSection();
  const evaluations = opts.evaluations ?? (sec.budget ? sec.budget.evaluations : 20000);
  const seed = opts.seed ?? sec.seed ?? 0;
  const id = ++state.runId;
  busy(true);
  state.last = null;
  $("syn-results")?.replaceChildren();
  app().synthesisStarted();
  $("syn-bar").value = 0;
  setStatus(`Starting: ${evaluations.toLocaleString()} evaluations…`);
  const module = await compiled();
  if (id !== state.runId) return { cancelled: true };
  state.t0 = performance.now();
  const worker = new Worker(new URL("synth-worker.js", document.baseURI), { type: "module" });
  state.worker = worker;
  const promise = new Promise((resolve, reject) => (state.pending = { resolve, reject }));
  worker.onmessage = (ev) => {
    const msg = ev.data;
    if (msg.id !== id || id !== state.runId) return;
    if (msg.type === "progress") {
      const l = msg.live;
      $("syn-bar").value = l.evaluations / Math.max(1, l.budget);
      const best = l.design ? l.design.objective : l.best;
      setStatus(`${l.evaluations.toLocaleString()} / ${l.budget.toLocaleString()} evaluations, best so far ${fmtObj(best)}, ${eta(l)}`);
      try {
        app().synthesisProgress(l);
      } catch (e) {
        setStatus(e.message);
      }
    } else if (msg.type === "done") {
      finish(msg.result, performance.now() - state.t0);
    } else if (msg.type === "error") {
      stop();
      setStatus("The run failed: " + msg.message);
      state.pending?.reject(new Error(msg.message));
    }
  };
  worker.postMessage({ type: "run", id, module, design, evaluations, seed });
  return promise;
}

function fmtObj(v) {
  return Number.isFinite(v) ? v.toFixed(3) : "none yet";
}

function stop() {
  if (state.worker) state.worker.terminate();
  state.worker = null;
  busy(false);
}

function finish(result, ms) {
  stop();
  let kept = false;
  act(() => (kept = app().synthesisDone(result)), {});
  if (!kept) {
    setStatus("Another design was loaded during the run: its result is dropped.");
    state.pending?.resolve({ dropped: true });
    state.pending = null;
    return;
  }
  $("syn-bar").value = 1;
  const c = result.certificate;
  const last = {
    seconds: ms / 1000,
    evaluations: result.evaluations,
    objective: result.objective,
    certificate: c,
    top: result.top,
    pareto: result.pareto,
    designJson: app().synthesisResultJson(),
  };
  state.last = last;
  window.cdprSynthLast = last;
  setStatus(`Done: ${result.evaluations.toLocaleString()} evaluations in ${(ms / 1000).toFixed(1)} s.`);
  showResult(last);
  state.pending?.resolve(last);
  state.pending = null;
}

function cText(c) {
  return c.map((row) => row.join("")).join(" / ");
}

function showResult(last) {
  const box = $("syn-results");
  if (!box) return;
  const c = last.certificate;
  const cert = c.certified
    ? `Certified over the whole region: the margin is at least ${c.lower_bound.toFixed(3)} everywhere (${c.boxes_proved.toLocaleString()} boxes proved). The certificate is of design 1 below: load it to see it on its own maps (the proved region outlined green).`
    : `Not certified: ${c.boxes_failed} boxes failed (red on the maps), ${c.boxes_undecided} undecided (orange); ${c.boxes_proved} proved. The certificate is of design 1 below: load it to see the boxes on its own maps.`;
  const rows = last.top.map((t, i) => {
    const tr = el("tr", { tabIndex: 0, dataset: { top: String(i) } },
      el("td", { text: String(i + 1) }),
      el("td", { text: t.objective.toFixed(3) }),
      el("td", { className: "syn-c", text: cText(t.transmission) }),
      el("td", { text: i === 0 && c.lower_bound != null ? c.lower_bound.toFixed(3) : (i === 0 ? "none" : "—") }),
      el("td", {}, el("button", { type: "button", text: "Load", "aria-label": `Load top design ${i + 1} into the editor` })));
    const load = () => act(() => app().loadTopDesign(i), { rebuild: true });
    tr.addEventListener("click", load);
    tr.addEventListener("keydown", (ev) => { if (ev.key === "Enter") load(); });
    return tr;
  });
  const pareto = last.pareto ? el("p", { id: "syn-pareto", text: "Pareto front (actuators: best objective): " +
    last.pareto.map((p) => `${p.actuators}: ${p.objective.toFixed(3)}`).join(", ") }) : "";
  box.replaceChildren(el("p", { id: "syn-cert", text: cert }), pareto,
    el("div", { className: "table-wrap" }, el("table", { id: "syn-top" },
      el("caption", { text: "Top designs (one per C): click one to load it into the editor (Undo brings your design back)" }),
      el("thead", {}, el("tr", {}, ...["#", "objective", "C (rows)", "certified bound", "editor"].map((t) => el("th", { scope: "col", text: t })))),
      el("tbody", {}, ...rows))));
}

function cancelRun() {
  if (!state.busy) return;
  state.runId++;
  stop();
  try {
    act(() => app().synthesisCancel(), {});
  } catch { /* nothing to undo */ }
  setStatus("Cancelled: your design is unchanged.");
  state.pending?.resolve({ cancelled: true });
  state.pending = null;
}

function wire() {
  const root = $("synthesis");
  if (!root) return;
  root.addEventListener("change", (ev) => {
    const t = ev.target;
    const f = t.dataset?.field;
    if (!f || !f.startsWith("synthesis.")) return;
    const text = t.type === "checkbox" ? String(t.checked) : t.value;
    // "list" (the select's "these matrices"): the App starts the list from the design's C;
    // the panel is built again for the list's textarea (or without it)
    act(() => app().setSynthesisField(f, text), { rebuild: f === "synthesis.transmission" });
    // every field as the App has it now (one field's text kept as typed at a time)
    render();
  });
  wireMaps();
  wireRobot();
  window.cdprSynth = {
    run: (opts) => startRun(opts),
    cancel: () => cancelRun(),
    get busy() { return state.busy; },
  };
}

function mount() {
  wire();
  render();
}

window.addEventListener("cdpr-editors", render);
if (window.cdprReady) mount();
else window.addEventListener("cdpr-ready", mount, { once: true });
