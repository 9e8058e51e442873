// The Explore panel (issue 5): every transmission matrix C for the current design's cables and
// m actuators, evaluated in Web Workers (www/explore-worker.js, one slice of the enumeration
// each) with a progress bar and Cancel; a table of the best designs; a scatter plot of any two
// global indices with the Pareto front and the paper's designs ringed. Clicking a candidate (a
// row or a point) opens it in the editor, compared against the design the run started from.
//
// It mounts into <section id="explore"> once the page is ready (window.cdprPage, see app.js).
// All text reaches the page through textContent. For scripts and tests: window.cdprExplore
// ({run(options) -> Promise, cancel(), busy}) and window.cdprExploreLast (the last run's
// figures). Before a run the panel shows its candidate count; a run started with the Explore
// button is timed on a small sample first (window.cdprExploreEstimate) and, when it would take
// more than a few seconds, asks inline (Start / Cancel) before it starts.

import { ExploreResults } from "./cdpr.js";

const INDICES = [
  ["gdi", "GDI"],
  ["gsi", "GSI"],
  ["gsm", "GSM"],
  ["wcw", "WCW"],
];
const RANKS = [
  ["gdi", "GDI"],
  ["gsi", "GSI"],
  ["gsm", "GSM"],
  ["wcw", "WCW ratio"],
  ["gdi+gsi", "GDI + GSI"],
  ["gdi+gsi+wcw", "GDI + GSI + WCW"],
];
/** Most candidates the page evaluates (about 150 bytes each are kept); beyond, the command
 * line (`cdpr explore --shard I/N`, then `cdpr merge`) is the tool. */
const MAX_PAGE_CANDIDATES = 250_000;
const CHUNK = 64;
/** A run estimated to take longer than this (seconds) asks before it starts. */
const ASK_ABOVE_S = 3;
/** How long the page evaluates candidates to time a run before it starts, ms. */
const SAMPLE_MS = 120;

const CSS = `
#explore .ex-head { display: flex; flex-wrap: wrap; align-items: baseline; gap: 6px 16px; }
#explore .ex-head h2 { margin: 10px 0 4px; }
#explore .ex-controls { display: flex; flex-wrap: wrap; align-items: end; gap: 8px 14px; margin: 6px 0; }
#explore .ex-controls label { display: flex; flex-direction: column; font-size: 12px; gap: 2px; }
#explore .ex-controls label.ex-check { flex-direction: row; align-items: center; gap: 4px; }
#explore .ex-controls input[type=number] { width: 5.5em; }
#explore .ex-progress { display: flex; align-items: center; gap: 10px; min-height: 24px; }
#explore progress { width: 220px; }
#explore .ex-body { display: grid; grid-template-columns: minmax(300px, 1fr) minmax(320px, 1.2fr); gap: 14px; align-items: start; }
@media (max-width: 900px) { #explore .ex-body { grid-template-columns: minmax(0, 1fr); } }
#explore .ex-plot canvas { width: 100%; display: block; cursor: crosshair; border: 1px solid #ddd; }
#explore .ex-placeholder { margin: 0; padding: 28px 12px; text-align: center; color: #5b6270; font-size: 13px; border: 1px dashed #ccd2db; border-radius: 4px; background: #fafbfc; }

#explore .ex-axes { display: flex; gap: 10px; font-size: 12px; margin-bottom: 4px; align-items: center; }
#explore table { border-collapse: collapse; width: 100%; font-size: 12px; font-variant-numeric: tabular-nums; }
#explore th, #explore td { padding: 3px 5px; border-bottom: 1px solid #e4e4e4; text-align: right; white-space: nowrap; }
#explore th:nth-child(2), #explore td:nth-child(2) { text-align: left; }
#explore tbody tr { cursor: pointer; }
#explore tbody tr:hover { background: #f3f6fb; }
#explore tbody tr.ex-picked { background: #e6eefc; }
#explore .ex-c { display: inline-flex; gap: 1px; }
#explore .ex-c span { display: inline-block; min-width: 13px; text-align: center; color: #fff; font-size: 10px; line-height: 14px; border-radius: 2px; }
#explore .ex-c span.ex-unused { background: #ccc; color: #555; }
#explore .ex-tag { font-size: 11px; color: #9a3a00; }
#explore .ex-note { font-size: 12px; color: #555; margin: 4px 0; }
#explore .ex-table-wrap { max-height: 460px; overflow: auto; }
#explore .ex-count { font-size: 12px; color: #555; align-self: center; }
#explore .ex-confirm { display: flex; flex-wrap: wrap; align-items: center; gap: 6px 10px; margin: 4px 0; padding: 6px 10px; border: 1px solid #e0c080; border-radius: 4px; background: #fff8e6; font-size: 13px; }
#explore .ex-confirm[hidden] { display: none; }
@media (max-width: 600px) {
  #explore table { font-size: 11px; }
  #explore th, #explore td { padding: 3px 2px; }
  #explore th { white-space: normal; }
  #explore .ex-c span { min-width: 9px; font-size: 9px; }
  #explore .ex-tag { display: block; }
  #explore td:last-child button { display: block; width: 100%; margin: 1px 0; padding: 1px 4px; font-size: 11px; }
  #explore progress { width: 120px; }
}`;

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "text") e.textContent = v;
    else if (k === "dataset") Object.assign(e.dataset, v);
    else if (k.startsWith("aria-") || k === "role" || k === "for") e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) e.append(c);
  return e;
}

function options(select, list, value) {
  for (const [v, t] of list) select.append(el("option", { value: v, text: t, selected: v === value }));
  return select;
}

function fmt(v, digits = 4) {
  return v === null || v === undefined || !Number.isFinite(v) ? "–" : v.toFixed(digits);
}

function addStyles() {
  try {
    const sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
    document.adoptedStyleSheets = [...document.adoptedStyleSheets, sheet];
  } catch {
    // no constructable style sheets: the panel still works, unstyled
  }
}

class ExplorePanel {
  constructor(root, page) {
    this.root = root;
    this.page = page;
    this.workers = [];
    this.results = null;
    this.runId = 0;
    this.module = null;
    this.busy = false;
    this.pending = null;
    this.drawQueued = false;
    this.baseJson = null;
    this.build();
  }

  build() {
    const r = this.root;
    r.replaceChildren();
    this.m = el("input", { type: "number", id: "ex-actuators", min: 1, max: 32, step: 1, value: 4 });
    this.n = options(el("select", { id: "ex-grid" }), [["32", "32 × 32"], ["64", "64 × 64"], ["101", "101 × 101"], ["0", "the design's grid"]], "64");
    this.rank = options(el("select", { id: "ex-rank" }), RANKS, "gdi");
    this.minWcw = el("input", { type: "number", id: "ex-min-wcw", min: 0, max: 1, step: 0.05, placeholder: "none" });
    this.top = el("input", { type: "number", id: "ex-top", min: 1, max: 1000, step: 1, value: 20 });
    this.unused = el("input", { type: "checkbox", id: "ex-unused" });
    this.distinct = el("input", { type: "checkbox", id: "ex-distinct", checked: true, title: "Cables with the same anchors are interchangeable: show one of each design that differs physically" });
    this.start = el("button", { type: "button", id: "ex-start", text: "Explore" });
    this.cancelButton = el("button", { type: "button", id: "ex-cancel", text: "Cancel", disabled: true });
    this.countNote = el("span", { id: "ex-count", className: "ex-count", role: "status" });
    this.confirmText = el("span", { id: "ex-confirm-text" });
    this.confirmStart = el("button", { type: "button", id: "ex-confirm-start", text: "Start" });
    this.confirmCancel = el("button", { type: "button", id: "ex-confirm-cancel", text: "Cancel" });
    this.confirmBox = el("div", { id: "ex-confirm", className: "ex-confirm", hidden: true, role: "alertdialog", "aria-labelledby": "ex-confirm-text" },
      this.confirmText, this.confirmStart, this.confirmCancel);
    this.progress = el("progress", { id: "ex-progress", max: 1, value: 0 });
    this.status = el("span", { id: "ex-status", role: "status" });
    this.x = options(el("select", { id: "ex-x", "aria-label": "x axis" }), INDICES, "gdi");
    this.y = options(el("select", { id: "ex-y", "aria-label": "y axis" }), INDICES, "gsi");
    this.canvas = el("canvas", { id: "ex-scatter", hidden: true, "aria-label": "Scatter plot of the candidates; click a point to open it" });
    this.placeholder = el("p", { id: "ex-placeholder", className: "ex-placeholder", text: "Run the explorer to plot the candidates." });
    this.front = el("span", { id: "ex-front" });
    this.tbody = el("tbody", { id: "ex-rows" });
    const table = el("table", { id: "ex-table" },
      el("thead", {}, el("tr", {},
        el("th", { text: "#" }), el("th", { text: "C (actuator of each cable)" }),
        el("th", { text: "GDI" }), el("th", { text: "GSI" }), el("th", { text: "GSM" }), el("th", { text: "WCW" }),
        el("td", {}))), // above the Open / Compare buttons: not a header
      this.tbody);
    r.append(
      el("div", { className: "ex-head" },
        el("h2", { text: "Design explorer" }),
        el("span", { className: "ex-note", text: "Every C for these cables and m actuators (each cable on one actuator, every actuator on at least one cable, once up to relabelling), evaluated on a grid and ranked." })),
      el("div", { className: "ex-controls" },
        el("label", { for: "ex-actuators" }, "actuators m", this.m),
        el("label", { for: "ex-grid" }, "grid", this.n),
        el("label", { for: "ex-rank" }, "rank by", this.rank),
        el("label", { for: "ex-min-wcw" }, "min WCW", this.minWcw),
        el("label", { for: "ex-top" }, "rows", this.top),
        el("label", { className: "ex-check", for: "ex-unused" }, this.unused, "cables may be left out"),
        el("label", { className: "ex-check", for: "ex-distinct" }, this.distinct, "one of each physically distinct design"),
        this.start, this.cancelButton, this.countNote),
      this.confirmBox,
      el("div", { className: "ex-progress" }, this.progress, this.status),
      el("div", { className: "ex-body" },
        el("div", { className: "ex-plot" },
          el("div", { className: "ex-axes" }, "y:", this.y, "against x:", this.x, this.front),
          this.placeholder, this.canvas),
        el("div", { className: "ex-table-wrap" }, table)),
    );
    this.start.addEventListener("click", () => this.run({ ask: true }).catch((e) => this.fail(e)));
    for (const c of [this.m, this.n, this.unused]) c.addEventListener("input", () => this.queueCount());
    window.addEventListener("cdpr-change", () => this.queueCount());
    this.cancelButton.addEventListener("click", () => this.cancel());
    for (const c of [this.rank, this.minWcw, this.top, this.x, this.y, this.distinct]) c.addEventListener("change", () => this.redraw());
    this.canvas.addEventListener("click", (ev) => this.clickPlot(ev));
    this.tbody.addEventListener("click", (ev) => this.clickRow(ev));
    new ResizeObserver(() => this.queueDraw()).observe(this.canvas);
    this.syncActuators();
    this.setStatus("Choose m and press Explore.");
    this.updateCount();
  }

  queueCount() {
    clearTimeout(this.countTimer);
    this.countTimer = setTimeout(() => this.updateCount(), 200);
  }

  /** Shows how many candidates a run with the panel's settings has, before it starts. */
  updateCount() {
    let text = "";
    try {
      const r = new ExploreResults({ design: this.page.designJson(), actuators: Number(this.m.value), n: Number(this.n.value), allowUnused: this.unused.checked });
      const n = r.count();
      r.free();
      text = `${n.toLocaleString()} candidate${n === 1 ? "" : "s"}`;
    } catch {
      // m out of range or a design the explorer refuses: the run says why
    }
    this.countNote.textContent = text;
  }

  /** Asks inline whether to start a run of `total` candidates estimated at `seconds`. */
  ask(total, seconds) {
    const t = seconds < 60 ? `${Math.ceil(seconds)} s` : `${(seconds / 60).toFixed(1)} min`;
    this.confirmText.textContent = `This run has ${total.toLocaleString()} candidates, about ${t}:`;
    this.confirmBox.hidden = false;
    this.start.disabled = true;
    this.confirmStart.focus();
    return new Promise((resolve) => {
      const answer = (yes) => {
        this.confirmBox.hidden = true;
        this.start.disabled = false;
        this.confirmStart.onclick = this.confirmCancel.onclick = null;
        resolve(yes);
      };
      this.confirmStart.onclick = () => answer(true);
      this.confirmCancel.onclick = () => answer(false);
    });
  }

  /** The current design's m, as the default. */
  syncActuators() {
    try {
      const d = JSON.parse(this.page.designJson());
      if (Array.isArray(d.transmission) && d.transmission.length > 0) this.m.value = String(d.transmission.length);
    } catch {
      // keep the value typed
    }
  }

  setStatus(text) {
    this.status.textContent = text;
  }

  fail(e) {
    this.busy = false;
    this.start.disabled = false;
    this.cancelButton.disabled = true;
    this.setStatus((e && e.message) || String(e));
    this.status.classList.add("field-error");
    if (this.pending) {
      this.pending.reject(e);
      this.pending = null;
    }
  }

  stopWorkers() {
    for (const w of this.workers) w.terminate();
    this.workers = [];
  }

  cancel() {
    if (!this.busy) return;
    this.runId++;
    this.stopWorkers();
    this.busy = false;
    this.start.disabled = false;
    this.cancelButton.disabled = true;
    const got = this.results ? this.results.received() : 0;
    const total = this.results ? this.results.count() : 0;
    this.progress.value = 0;
    this.setStatus(`Cancelled after ${got.toLocaleString()} of ${total.toLocaleString()} candidates; the table shows those.`);
    this.redraw();
    if (this.pending) {
      this.pending.resolve({ cancelled: true, received: got, count: total });
      this.pending = null;
    }
  }

  async compiled() {
    if (!this.module) {
      const url = new URL("cdpr_bg.wasm", document.baseURI);
      this.module = await WebAssembly.compileStreaming(fetch(url));
    }
    return this.module;
  }

  /** Starts a run with the panel's settings (or `opts`); resolves when it ends. */
  async run(opts = {}) {
    if (this.busy) this.cancel();
    this.status.classList.remove("field-error");
    if (opts.actuators) this.m.value = String(opts.actuators);
    if (opts.n !== undefined) this.n.value = String(opts.n);
    if (opts.allowUnused !== undefined) this.unused.checked = !!opts.allowUnused;
    if (opts.distinct !== undefined) this.distinct.checked = !!opts.distinct;
    const m = Number(this.m.value);
    if (!Number.isInteger(m) || m < 1 || m > 32) {
      this.m.classList.add("invalid");
      throw new Error("actuators m: give a whole number from 1 to 32");
    }
    this.m.classList.remove("invalid");
    const n = Number(this.n.value);
    const allowUnused = this.unused.checked;
    const design = this.page.designJson();
    if (this.results) this.results.free();
    this.results = null;
    this.tbody.replaceChildren();
    this.canvas.hidden = true;
    this.placeholder.hidden = false;
    this.placeholder.textContent = "Run the explorer to plot the candidates.";
    const results = new ExploreResults({ design, actuators: m, n, allowUnused });
    const total = results.count();
    if (total > MAX_PAGE_CANDIDATES) {
      results.free();
      throw new Error(`${total.toLocaleString()} candidates is more than the page's cap of ${MAX_PAGE_CANDIDATES.toLocaleString()}: use fewer actuators or cables, or the command line (cdpr explore --shard I/N)`);
    }
    const cores = opts.workers || navigator.hardwareConcurrency || 2;
    const count = Math.max(1, Math.min(cores, 4, Math.ceil(total / CHUNK)));
    if (opts.ask) {
      // time a small sample here, and ask before a long run
      const est = results.estimate(SAMPLE_MS, count);
      window.cdprExploreEstimate = est;
      if (est.seconds > (opts.askAbove ?? ASK_ABOVE_S) && !(await this.ask(total, est.seconds))) {
        results.free();
        this.setStatus("Not started.");
        return { cancelled: true, started: false, count: total };
      }
    }
    this.results = results;
    this.baseJson = design;
    this.placeholder.textContent = "The candidates appear here as they are evaluated.";
    const id = ++this.runId;
    this.busy = true;
    this.start.disabled = true;
    this.cancelButton.disabled = false;
    this.progress.value = 0;
    this.setStatus(`Evaluating ${total.toLocaleString()} candidates…`);
    const t0 = performance.now();
    const module = await this.compiled();
    if (id !== this.runId) return { cancelled: true };
    const done = new Array(count).fill(0);
    let finished = 0;
    const promise = new Promise((resolve, reject) => (this.pending = { resolve, reject }));
    this.stopWorkers();
    for (let w = 0; w < count; w++) {
      const worker = new Worker(new URL("explore-worker.js", document.baseURI), { type: "module" });
      this.workers.push(worker);
      worker.onmessage = (ev) => {
        const msg = ev.data;
        if (msg.id !== id || id !== this.runId) return;
        if (msg.type === "chunk") {
          results.push(msg.json);
          done[w] = msg.done;
          const got = results.received();
          this.progress.value = got / total;
          this.setStatus(`${got.toLocaleString()} of ${total.toLocaleString()} candidates…`);
          this.queueDraw();
        } else if (msg.type === "done") {
          finished++;
          if (finished === count) this.finish(t0, total, count);
        } else if (msg.type === "error") {
          this.stopWorkers();
          this.fail(new Error(msg.message));
        }
      };
      worker.onerror = (ev) => {
        if (id !== this.runId) return;
        this.stopWorkers();
        this.fail(new Error("explore: the worker failed to start" + (ev.message ? `: ${ev.message}` : "")));
      };
      const start = Math.floor((w * total) / count);
      const end = Math.floor(((w + 1) * total) / count);
      worker.postMessage({ type: "run", id, module, design, actuators: m, n, allowUnused, start, end, chunk: CHUNK });
    }
    return promise;
  }

  finish(t0, total, workers) {
    const ms = performance.now() - t0;
    this.stopWorkers();
    this.busy = false;
    this.start.disabled = false;
    this.cancelButton.disabled = true;
    this.progress.value = 1;
    this.redraw();
    const summary = { count: total, ms, workers };
    window.cdprExploreLast = summary;
    this.setStatus(`${total.toLocaleString()} candidates in ${(ms / 1000).toFixed(2)} s (${workers} worker${workers > 1 ? "s" : ""}). Click a row or a point to open it against the design you started from.`);
    if (this.pending) {
      this.pending.resolve(summary);
      this.pending = null;
    }
  }

  queueDraw() {
    if (this.drawQueued) return;
    this.drawQueued = true;
    // while a run goes on, redraw at most every 250 ms, and less often when a redraw is slow
    // (many candidates), so that the page stays responsive
    const wait = this.busy ? Math.max(250, 4 * (this.lastDrawMs || 0)) : 0;
    setTimeout(() => {
      this.drawQueued = false;
      const t0 = performance.now();
      this.redraw();
      this.lastDrawMs = performance.now() - t0;
    }, wait);
  }

  redraw() {
    if (!this.results || this.results.received() === 0) return;
    const minWcw = this.minWcw.value === "" ? NaN : Number(this.minWcw.value);
    const top = Math.max(1, Math.min(1000, Number(this.top.value) || 20));
    let rows;
    try {
      rows = this.results.select({ rank: this.rank.value, minWcw: Number.isFinite(minWcw) ? minWcw : null, top, x: this.x.value, y: this.y.value, distinct: this.distinct.checked });
    } catch (e) {
      this.setStatus(e.message);
      return;
    }
    this.fillTable(rows);
    this.placeholder.hidden = true;
    this.canvas.hidden = false;
    const css = this.canvas.getBoundingClientRect();
    const width = Math.max(200, css.width || 480);
    const height = Math.round(Math.min(420, Math.max(240, width * 0.7)));
    try {
      const front = this.results.drawScatter(this.canvas, { x: this.x.value, y: this.y.value, width, height, scale: window.devicePixelRatio || 1 });
      this.canvas.style.height = `${height}px`;
      this.front.textContent = `${this.results.shownCount().toLocaleString()} shown, ${front} on the Pareto front`;
    } catch (e) {
      this.setStatus(e.message);
    }
  }

  fillTable(rows) {
    const body = [];
    for (const r of rows) {
      const c = el("span", { className: "ex-c" });
      const k = r.transmission[0].length;
      for (let j = 0; j < k; j++) {
        const i = r.transmission.findIndex((row) => row[j] === 1);
        const s = el("span", { text: i < 0 ? "–" : String(i + 1), title: i < 0 ? `cable ${j + 1}: left out` : `cable ${j + 1}: actuator ${i + 1}` });
        if (i < 0) s.className = "ex-unused";
        else s.style.backgroundColor = this.page.actuatorColour(i);
        c.append(s);
      }
      const tags = [];
      if (r.label) tags.push(r.label);
      if (r.pareto) tags.push("Pareto");
      const open = el("button", { type: "button", text: "Open", title: "Open in the editor, compared against the design the run started from" });
      open.dataset.action = "open";
      const cmp = el("button", { type: "button", text: "Compare", title: "Show beside the current design" });
      cmp.dataset.action = "compare";
      const tr = el("tr", { dataset: { index: String(r.index) } },
        el("td", { text: String(r.rank) }),
        el("td", {}, c, " ", el("span", { className: "ex-tag", text: tags.join(", ") })),
        el("td", { text: fmt(r.global.gdi) }),
        el("td", { text: fmt(r.global.gsi) }),
        el("td", { text: fmt(r.global.gsm, 3) }),
        el("td", { text: fmt(r.global.wcw, 3) }),
        el("td", {}, open, " ", cmp));
      if (String(r.index) === this.picked) tr.classList.add("ex-picked");
      body.push(tr);
    }
    this.tbody.replaceChildren(...body);
  }

  clickRow(ev) {
    const tr = ev.target.closest("tr[data-index]");
    if (!tr) return;
    const action = ev.target.dataset.action || "open";
    this.openCandidate(Number(tr.dataset.index), action);
  }

  clickPlot(ev) {
    if (!this.results) return;
    const rect = this.canvas.getBoundingClientRect();
    const sx = this.canvas.width / rect.width;
    const sy = this.canvas.height / rect.height;
    const index = this.results.pick((ev.clientX - rect.left) * sx, (ev.clientY - rect.top) * sy);
    if (index === undefined || index === null) return;
    this.openCandidate(index, "open");
  }

  openCandidate(index, action) {
    if (!this.results) return;
    let json;
    try {
      json = this.results.designJson(index);
    } catch (e) {
      this.setStatus(e.message);
      return;
    }
    this.picked = String(index);
    for (const tr of this.tbody.querySelectorAll("tr")) tr.classList.toggle("ex-picked", tr.dataset.index === this.picked);
    if (action === "compare") {
      this.page.compareWithJson(json);
    } else {
      this.page.loadDesignJson(json);
      if (this.baseJson) this.page.compareWithJson(this.baseJson);
    }
    this.setStatus(`Opened candidate ${index}${action === "compare" ? " beside the current design" : " in the editor, compared against the design the run started from"}.`);
  }
}

function mount() {
  const root = document.getElementById("explore");
  if (!root || !window.cdprPage || root.dataset.mounted) return;
  root.dataset.mounted = "1";
  addStyles();
  const panel = new ExplorePanel(root, window.cdprPage);
  window.cdprExplore = {
    run: (opts) => panel.run(opts),
    cancel: () => panel.cancel(),
    get busy() {
      return panel.busy;
    },
    get received() {
      return panel.results ? panel.results.received() : 0;
    },
  };
}

if (window.cdprReady) mount();
else window.addEventListener("cdpr-ready", mount, { once: true });
