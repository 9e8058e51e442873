// Glue between the page and the Rust App (src/web). The design, its validation, the maps and
// every drawing live in Rust; this file builds the editors from the App's edit state, forwards
// edits as (field, text), and writes the App's small results into the page. User text only ever
// reaches the page through textContent or input values, never as HTML.

import init, * as cdpr from "./cdpr.js";
import { startGridPool, kickGrid } from "./rigid.js";
import { importCaspr } from "./motion.js";

const $ = (id) => document.getElementById(id);
const SAVE_KEY = "cdpr.autosave.v1";
const MAPS = ["dexterity", "stiffness_index", "stiffness_magnitude", "wrench_closure"];

let app = null;
let presetList = [];

// ---------------------------------------------------------------- start-up

function fatal(message) {
  const el = $("startup");
  el.hidden = false;
  el.classList.add("error");
  const m = String(message).trim();
  el.textContent = "The page could not start: " + m + (/[.!?]$/.test(m) ? "" : ".") +
    " Reload the page; if it keeps failing, your browser may not support WebAssembly.";
  document.body.classList.remove("ready");
}

function notice(message, kind = "error") {
  const el = $("notice");
  el.textContent = message;
  el.className = "notice " + kind;
  el.hidden = !message;
  clearTimeout(notice.timer);
  if (message && kind !== "error") notice.timer = setTimeout(() => (el.hidden = true), 4000);
}

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "dataset") Object.assign(e.dataset, v);
    else if (k === "text") e.textContent = v;
    else if (k === "style") for (const [p, val] of Object.entries(v)) e.style.setProperty(p, val);
    else if (k.startsWith("aria-") || k === "role" || k === "for") e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) e.append(c);
  return e;
}

// ---------------------------------------------------------------- editors

function renderEditors() {
  const s = app.editState();
  const name = $("design-name");
  if (document.activeElement !== name) name.textContent = s.name;
  document.title = (s.name ? s.name + " · " : "") + "CDPR designer";
  $("preset").value = app.preset || "";
  $("platform").value = s.platform;
  const rigid = s.platform === "rigid";
  document.body.classList.toggle("rigid", rigid);
  renderAnchors(s, rigid);
  renderTransmission(s);
  renderStiffness(s);
  const w = s.workspace;
  setValue($("ws-x0"), w.x[0]);
  setValue($("ws-x1"), w.x[1]);
  setValue($("ws-y0"), w.y[0]);
  setValue($("ws-y1"), w.y[1]);
  setValue($("ws-nx"), w.nx);
  setValue($("ws-ny"), w.ny);
  setValue($("ws-phi"), w.phi_deg);
  $("ws-phi-value").textContent = phiText(w.phi_deg);
  setValue($("ws-phi-lo"), w.phi_range_deg[0]);
  setValue($("ws-phi-hi"), w.phi_range_deg[1]);
  setValue($("ws-nphi"), w.nphi);
  window.dispatchEvent(new Event("cdpr-editors")); // the Forces panel (forces.js)
}

function phiText(t) {
  const v = Number(t);
  return Number.isFinite(v) ? `${v}°` : String(t);
}

function setValue(input, v) {
  if (input.value !== v) input.value = v;
}

function actuatorOf(s, j) {
  return s.transmission.findIndex((row) => row[j] === 1);
}

function renderAnchors(s, rigid) {
  const table = $("anchors");
  const head = el("tr", {},
    el("th", { scope: "col", text: "Cable" }),
    el("th", { scope: "col", text: "base x" }),
    el("th", { scope: "col", text: "base y" }));
  if (rigid) {
    head.append(el("th", { scope: "col", text: "platform x" }), el("th", { scope: "col", text: "platform y" }),
      el("th", { scope: "col", text: "layer", title: "Cables on different layers run in parallel planes and never interfere" }));
  }
  head.append(el("th", { scope: "col" }, el("span", { className: "sr-only", text: "Remove" })));
  table.tHead.replaceChildren(head);
  const rows = s.cables.map((c, j) => {
    const a = actuatorOf(s, j);
    const label = el("th", { scope: "row", className: "cable-label" },
      el("span", { className: "swatch", style: { "--c": a >= 0 ? cdpr.actuatorColour(a) : "transparent" } }),
      String(j + 1));
    const tr = el("tr", { dataset: { cable: j } }, label);
    const cell = (field, value, what) => el("td", {},
      el("input", { value, inputmode: "decimal", dataset: { field }, "aria-label": `cable ${j + 1} ${what}` }));
    tr.append(cell(`cables[${j}].base[0]`, c.base[0], "base x (m)"), cell(`cables[${j}].base[1]`, c.base[1], "base y (m)"));
    if (rigid) {
      tr.append(cell(`cables[${j}].platform[0]`, c.platform[0], "platform point x (m)"),
        cell(`cables[${j}].platform[1]`, c.platform[1], "platform point y (m)"),
        cell(`cables[${j}].layer`, c.layer, "layer"));
    }
    tr.append(el("td", {}, el("button", {
      type: "button", className: "remove", text: "×", title: `Remove cable ${j + 1}`,
      "aria-label": `Remove cable ${j + 1}`, dataset: { removeCable: j },
    })));
    return tr;
  });
  table.tBodies[0].replaceChildren(...rows);
}

function renderTransmission(s) {
  const grid = $("transmission");
  const k = s.cables.length;
  grid.style.setProperty("--k", k);
  const parts = [el("span", { className: "corner", text: "C" })];
  for (let j = 0; j < k; j++) parts.push(el("span", { className: "col-head", text: String(j + 1), title: `cable ${j + 1}` }));
  parts.push(el("span"));
  s.transmission.forEach((row, i) => {
    const colour = cdpr.actuatorColour(i);
    parts.push(el("span", { className: "row-head", style: { "--c": colour } },
      el("span", { className: "swatch" }), `A${i + 1}`));
    row.forEach((v, j) => {
      parts.push(el("button", {
        type: "button", className: "cell", text: v ? "1" : "0",
        dataset: { actuator: i, cable: j, field: `transmission[${i}][${j}]` },
        style: { "--c": colour },
        "aria-pressed": v ? "true" : "false",
        "aria-label": `${v ? 1 : 0}: actuator ${i + 1} drives cable ${j + 1}`, // the name starts with the 0/1 shown
      }));
    });
    parts.push(el("button", {
      type: "button", className: "remove", text: "×", title: `Remove actuator ${i + 1}`,
      "aria-label": `Remove actuator ${i + 1}`, dataset: { removeActuator: i },
    }));
  });
  grid.replaceChildren(...parts);
}

function renderStiffness(s) {
  const box = $("stiffness");
  box.replaceChildren(...s.stiffness.map((v, i) => {
    const id = `es-${i}`;
    return el("div", { className: "es" },
      el("label", { for: id, style: { "--c": cdpr.actuatorColour(i) } }, el("span", { className: "swatch" }), `A${i + 1}`),
      el("input", { id, value: v, inputmode: "decimal", dataset: { field: `axial_stiffness[${i}]` } }));
  }));
}

// Only the anchors that moved, so that focus and typing elsewhere are kept.
function updateAnchorInputs(cables) {
  const s = app.editState();
  for (const j of cables) {
    for (const [part, a] of [["base", 0], ["base", 1], ["platform", 0], ["platform", 1]]) {
      const input = document.querySelector(`[data-field="cables[${j}].${part}[${a}]"]`);
      if (input && document.activeElement !== input) setValue(input, s.cables[j][part][a]);
    }
  }
}

// ---------------------------------------------------------------- problems at their fields

// A problem's inputs, from its data: the field path, and the cable (from 0) a problem of the
// whole of C is about (a column without a 1).
function fieldsFor({ field, cable }) {
  if (!field) return [];
  if (field === "workspace") return [$("ws-nx"), $("ws-ny")];
  if (field === "transmission" && Number.isInteger(cable)) {
    return [$("transmission"), ...document.querySelectorAll(`#transmission [data-cable="${cable}"]`)];
  }
  const all = [...document.querySelectorAll("[data-field]")];
  const exact = all.filter((e) => e.dataset.field === field);
  if (exact.length) return exact;
  const inside = all.filter((e) => e.dataset.field.startsWith(field + "[") || e.dataset.field.startsWith(field + "."));
  if (inside.length) return inside;
  // a part of a synthesis field that has no input of its own (a row of one of the
  // transmission's matrices, synthesis.transmission[1][2]): the nearest field that has one
  for (let up = field; up.startsWith("synthesis.");) {
    const next = up.replace(/(\[\d+\]|\.[^.[\]]+)$/, "");
    if (next === up) break;
    up = next;
    const at = all.filter((e) => e.dataset.field === up);
    if (at.length) return at;
  }
  return [];
}

function errorSlot(e) {
  const own = e.closest(".field")?.querySelector(".field-error");
  if (own) return own;
  if (e.id === "design-name") return $("err-name");
  const group = e.closest("[data-group]")?.dataset.group;
  return (group && $("err-" + group)) || $("err-name");
}

let slotIds = 0;
function mark(problems) {
  for (const e of document.querySelectorAll(".invalid")) {
    e.classList.remove("invalid");
    e.removeAttribute("aria-invalid");
    e.removeAttribute("aria-describedby");
  }
  for (const s of document.querySelectorAll(".field-error")) s.textContent = "";
  for (const p of problems) {
    const targets = fieldsFor(p);
    if (!targets.length) {
      notice(p.field ? `${p.field}: ${p.message}` : p.message);
      continue;
    }
    const written = new Set();
    for (const t of targets) {
      t.classList.add("invalid");
      t.setAttribute("aria-invalid", "true");
      const slot = errorSlot(t);
      if (!slot.id) slot.id = `field-error-${++slotIds}`;
      t.setAttribute("aria-describedby", slot.id);
      if (!written.has(slot)) {
        written.add(slot);
        const what = describeField(p.field);
        const line = (what ? what + ": " : "") + p.message;
        slot.textContent = slot.textContent ? slot.textContent + " " + line : line;
      }
    }
  }
}

function describeField(f) {
  let m;
  if ((m = /^cables\[(\d+)\]\.(base|platform)\[(\d)\]$/.exec(f))) {
    return `cable ${+m[1] + 1} ${m[2] === "base" ? "base" : "platform point"} ${m[3] === "0" ? "x" : "y"}`;
  }
  if ((m = /^axial_stiffness\[(\d+)\]$/.exec(f))) return `E S of actuator ${+m[1] + 1}`;
  if ((m = /^transmission\[(\d+)\]$/.exec(f))) return `row ${+m[1] + 1} of C`;
  if ((m = /^cables\[(\d+)\]\.layer$/.exec(f))) return `cable ${+m[1] + 1} layer`;
  if ((m = /^synthesis\.transmission\[(\d+)\](?:\[(\d+)\])?(?:\[(\d+)\])?$/.exec(f))) {
    return `matrix ${+m[1] + 1}` + (m[2] ? `, row ${+m[2] + 1}` : "") + (m[3] ? `, entry ${+m[3] + 1}` : "");
  }
  if (f.startsWith("workspace") || f.startsWith("forces")) return "";
  if (f === "cables" || f === "transmission" || f === "axial_stiffness" || f === "name") return "";
  return f;
}

// ---------------------------------------------------------------- actions

// Runs an App call; re-marks the fields, refreshes the text, autosaves.
function act(fn, { rebuild = false, layout = false } = {}) {
  let err = null;
  try {
    fn();
  } catch (e) {
    err = e;
  }
  kickGrid();
  if (rebuild) renderEditors();
  if (layout) relayout();
  const problems = app.problems();
  mark(problems);
  if (err && !problems.length) notice(err.message || String(err));
  else if (!err) notice("");
  refresh();
  scheduleSave();
  return !err;
}

// Text written only when it changes: the same text written again still makes the browser lay
// the page out and paint it anew, which during a drag takes this thread's time between
// computing its band of the maps and taking back the workers' (see www/workers.js).
function setText(e, v) {
  const t = v == null ? "" : String(v);
  if (e.textContent !== t) e.textContent = t;
}

function refresh() {
  const s = app.summary();
  const comparing = app.comparing;
  document.body.classList.toggle("comparing", comparing);
  $("compare").checked = comparing;
  const keys = ["gdi", "gsi", "gsm", "wcw", "wfw", "capacity"];
  const more = ["orientation_total", "orientation_maximal", "orientation_wfw_total", "orientation_wfw_maximal", "interference_free"];
  for (const k of [...keys, ...more]) {
    setText($("g-" + k), s.global[k]);
    setText($("g2-" + k), s.partner ? s.partner[k] : "");
    setText($("gr-" + k), s.ratio ? s.ratio[k] : "");
  }
  showPanels("orient", s.global.orientation_total !== "—");
  showPanels("orientwf", s.global.orientation_wfw_total !== "—");
  showPanels("interf", s.global.interference_free !== "—");
  setText($("g-name"), s.name || "(unnamed design)");
  setText($("g2-name"), s.partner_name || "");
  setText($("row1-label"), comparing ? "Top: " + (s.name || "(unnamed design)") : "");
  setText($("row2-label"), comparing ? "Bottom: " + (s.partner_name || "") : "");
  for (const e of document.querySelectorAll(".m-max")) setText(e, s.m_max);
  for (const e of document.querySelectorAll(".norm-scope")) setText(e, comparing ? "both rows" : "this map");
  setText($("status"), s.status);
  $("undo").disabled = !s.can_undo;
  $("redo").disabled = !s.can_redo;
  const src = app.partnerSource;
  if (src) $("compare-with").value = src;
  $("swap").disabled = !comparing;
  window.cdprLastFrameMs = s.total_ms;
  window.cdprBusy = app.jobPending;
  window.cdprPreview = app.previewing;
  // during a drag or key-move the globals are the last full grid's: shown greyed, "updating"
  const globals = $("global");
  globals.classList.toggle("updating", s.updating);
  if (globals.getAttribute("aria-busy") !== String(s.updating)) globals.setAttribute("aria-busy", String(s.updating));
  if ($("inspector").open) setText($("inspect"), app.inspect());
  if (embed.enabled) $("open-full").href = linkUrl(app.shareLink(false, false, false));
  window.dispatchEvent(new Event("cdpr-change"));
}

// Storage may be refused (a sandboxed iframe, a privacy setting): the page works without it.
function storageGet(key) {
  try {
    return localStorage.getItem(key);
  } catch {
    return null;
  }
}
function storageSet(key, value) {
  try {
    localStorage.setItem(key, value);
  } catch {
    // full or refused: nothing to do
  }
}

let saveTimer = 0;
function scheduleSave() {
  if (embed.enabled) return; // an embedded copy never touches the reader's own autosave
  clearTimeout(saveTimer);
  saveTimer = setTimeout(save, 300);
}
function save() {
  storageSet(SAVE_KEY, app.saveState());
}

// The smallest cap on a map canvas's height on the full page (CSS px: a plot of about 230 px),
// where the page may scroll rather than shrink the maps further.
const MIN_MAP_H = 300;

// The tallest a map canvas may be so that every row of maps fits the window below the maps'
// top (in an embed, the frame: the maps fill it). Undefined when the maps stand in one column
// (a phone, a narrow frame): they follow the width alone and the page scrolls.
function mapHeightCap() {
  const maps = $("maps");
  const figs = [...maps.querySelectorAll(".map-row .map")].filter((f) => f.offsetParent !== null);
  if (!figs.length) return undefined;
  const rows = new Map(); // a row's top -> its canvases' height
  for (const f of figs) {
    const top = Math.round(f.getBoundingClientRect().top);
    const h = f.querySelector("canvas").getBoundingClientRect().height;
    rows.set(top, Math.max(rows.get(top) || 0, h));
  }
  if (rows.size === figs.length && figs.length > 1) return undefined;
  let canvases = 0;
  for (const h of rows.values()) canvases += h;
  const box = maps.getBoundingClientRect();
  const other = box.height - canvases; // captions, gaps and row labels
  const below = embed.enabled ? 14 : 30; // the paddings under the maps
  const free = window.innerHeight - (box.top + window.scrollY) - below - other;
  const cap = Math.floor(free / rows.size);
  return Math.max(embed.enabled ? 100 : MIN_MAP_H, cap);
}

let layoutTimer = 0;
function relayout() {
  try {
    app.layout(mapHeightCap());
  } catch (e) {
    notice(e.message || String(e));
  }
}

// Canvas pixel under a pointer event (the canvas may be scaled by CSS).
function canvasPoint(canvas, ev) {
  const r = canvas.getBoundingClientRect();
  return [(ev.clientX - r.left) * (canvas.width / r.width), (ev.clientY - r.top) * (canvas.height / r.height)];
}

function download(name, blob) {
  const url = URL.createObjectURL(blob);
  const a = el("a", { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

function fileStem() {
  const n = (app.summary().name || "design").replace(/[^A-Za-z0-9._-]+/g, "-").replace(/^-+|-+$/g, "");
  return n.slice(0, 60) || "design";
}

// Shows the panels of class `${cls}-only` (the orientation fraction with a phi range, its
// wrench-feasible twin with forces too, the interference map of a rigid design) and lays the maps out again when that changed.
function showPanels(cls, on) {
  if (document.body.classList.contains(cls) === on) return;
  document.body.classList.toggle(cls, on);
  if (document.body.classList.contains("ready")) relayout();
}

// The maps shown: the paper's four, the two force maps with a forces section, the
// orientation fractions and the interference map.
function shownMaps() {
  const out = app.hasForces ? [...MAPS, "wrench_feasible", "capacity_margin"] : [...MAPS];
  if (document.body.classList.contains("orient")) out.push("orientation_fraction");
  if (document.body.classList.contains("orientwf")) out.push("orientation_fraction_wrench_feasible");
  if (document.body.classList.contains("interf")) out.push("interference_free");
  return out;
}

function mapCanvases() {
  const rows = [shownMaps().map((m) => $("map-" + m))];
  if (app.comparing) rows.push(shownMaps().map((m) => $("map2-" + m)));
  return rows;
}

function figureCanvas() {
  const rows = mapCanvases();
  const w = rows[0][0].width;
  const h = rows[0][0].height;
  const out = el("canvas", { width: w * rows[0].length, height: h * rows.length });
  const ctx = out.getContext("2d");
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, out.width, out.height);
  rows.forEach((row, r) => row.forEach((c, i) => ctx.drawImage(c, i * w, r * h)));
  return out;
}

// CASPR's model files (www/motion.js imports them).
const isXml = (f) => /\.xml$/i.test(f.name) || f.type.includes("xml");

function importText(text) {
  try {
    app.importJson(text);
  } catch (e) {
    notice("The design file was not opened (your design is unchanged): " + (e.message || String(e)));
    return;
  }
  act(() => {}, { rebuild: true, layout: true });
  notice("Design file opened.", "info");
}

// Each frame of a drag or key-move: [compute + draw ms, input event to drawn ms, a preview?],
// the last 1,000, for the end-to-end tests' figures (window.cdprFrameLog).
function logFrame() {
  const log = (window.cdprFrameLog ||= []);
  log.push([window.cdprLastFrameMs, window.cdprInputMs, app.previewing]);
  if (log.length > 1000) log.shift();
}

// ---------------------------------------------------------------- wiring

function wire() {
  const panel = $("design-panel");
  panel.addEventListener("input", (ev) => {
    const t = ev.target;
    const field = t.dataset?.field;
    if (!field || t.tagName === "SELECT") return;
    if (field === "workspace.phi") $("ws-phi-value").textContent = phiText(t.value);
    act(() => app.setField(field, t.value));
  });
  panel.addEventListener("change", (ev) => {
    const t = ev.target;
    if (t.id === "preset") {
      act(() => app.loadPreset(t.value), { rebuild: true });
      return;
    }
    if (t.id === "platform") {
      act(() => app.setField("platform", t.value), { rebuild: true });
      app.checkpoint();
      return;
    }
    if (t.dataset?.field) {
      app.checkpoint();
      refresh();
      scheduleSave();
    }
  });
  panel.addEventListener("click", (ev) => {
    const b = ev.target.closest("button");
    if (!b) return;
    if (b.classList.contains("cell")) {
      const i = +b.dataset.actuator;
      const j = +b.dataset.cable;
      act(() => app.toggle(i, j), { rebuild: true });
      document.querySelector(`#transmission [data-actuator="${i}"][data-cable="${j}"]`)?.focus();
    } else if (b.dataset.removeCable !== undefined) {
      act(() => app.removeCable(+b.dataset.removeCable), { rebuild: true });
    } else if (b.dataset.removeActuator !== undefined) {
      act(() => app.removeActuator(+b.dataset.removeActuator), { rebuild: true });
    } else if (b.id === "add-cable") {
      act(() => app.addCable(), { rebuild: true });
    } else if (b.id === "add-actuator") {
      act(() => app.addActuator(), { rebuild: true });
    } else if (b.dataset.a) {
      document.body.classList.add("comparing");
      act(() => app.openPair(b.dataset.a, b.dataset.b), { rebuild: true, layout: true });
    }
  });

  const name = $("design-name");
  name.addEventListener("input", () => act(() => app.setField("name", name.textContent)));
  name.addEventListener("keydown", (ev) => {
    if (ev.key === "Enter") {
      ev.preventDefault();
      name.blur();
    }
  });
  name.addEventListener("blur", () => {
    app.checkpoint();
    refresh();
  });

  // compare
  $("average-over").addEventListener("change", (ev) => {
    app.setAverageOver(ev.target.value);
    refresh();
  });
  $("compare").addEventListener("change", (ev) => {
    document.body.classList.toggle("comparing", ev.target.checked);
    const on = ev.target.checked;
    // The first time, compare with what the list shows.
    const first = on && app.partnerJson() === undefined;
    act(() => (first ? app.setPartner($("compare-with").value) : app.setCompare(on)), { layout: true });
  });
  $("compare-with").addEventListener("change", (ev) => {
    document.body.classList.add("comparing");
    act(() => app.setPartner(ev.target.value), { layout: true });
  });
  $("inspector").addEventListener("toggle", () => {
    if ($("inspector").open) $("inspect").textContent = app.inspect();
  });
  $("swap").addEventListener("click", () => act(() => app.swap(), { rebuild: true }));

  // robot view: drag with the pointer, keyboard nudges
  const robot = $("robot");
  let dragging = false;
  let pending = null;
  // While an anchor moves (pointer or keys) the App computes the cells the plots show; when
  // the moves pause for PAUSE_MS (or the pointer is released) it computes the whole grid.
  const PAUSE_MS = 150;
  // A key's release ends a key-move as the pointer's release ends a drag: the whole grid
  // follows KEY_UP_MS later, unless another key comes first (a hand tapping the arrows).
  const KEY_UP_MS = 40;
  let pauseTimer = 0;
  const settleLater = (ms = PAUSE_MS) => {
    clearTimeout(pauseTimer);
    pauseTimer = setTimeout(() => act(() => app.settle()), ms);
  };
  robot.addEventListener("pointerdown", (ev) => {
    if (readOnly) return;
    const [x, y] = canvasPoint(robot, ev);
    let j = -1;
    try {
      j = app.robotDown(x, y);
    } catch (e) {
      notice(e.message);
    }
    if (j >= 0) {
      dragging = true;
      robot.focus({ preventScroll: true }); // the arrow keys then move the anchor picked
      robot.setPointerCapture(ev.pointerId);
      robot.classList.add("dragging");
      ev.preventDefault();
    }
  });
  robot.addEventListener("pointermove", (ev) => {
    const p = canvasPoint(robot, ev);
    if (!dragging) {
      robot.classList.toggle("grab", !readOnly && app.robotHit(p[0], p[1]));
      return;
    }
    const first = pending === null;
    pending = p;
    if (first) {
      const at = ev.timeStamp;
      requestAnimationFrame(() => {
        const [x, y] = pending;
        pending = null;
        let moved = [];
        act(() => (moved = app.robotMove(x, y)));
        updateAnchorInputs(moved);
        if (dragging) settleLater();
        // from the pointer's event to this frame's maps drawn (the end-to-end tests print it)
        window.cdprInputMs = performance.now() - at;
        logFrame();
      });
    }
  });
  const end = (ev) => {
    if (!dragging) return;
    dragging = false;
    window.cdprStopAt = ev.timeStamp; // the interaction's end (the tests time what follows)
    clearTimeout(pauseTimer);
    robot.classList.remove("dragging");
    act(() => app.robotUp());
  };
  robot.addEventListener("pointerup", end);
  robot.addEventListener("pointercancel", end);
  const ARROWS = new Set(["ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown"]);
  robot.addEventListener("keyup", (ev) => {
    if (readOnly || !ARROWS.has(ev.key)) return;
    window.cdprStopAt = ev.timeStamp; // the key-move's end (the tests time what follows)
    settleLater(KEY_UP_MS);
  });
  robot.addEventListener("keydown", (ev) => {
    if (readOnly) return;
    const step = ev.shiftKey ? 0.1 : 0.01;
    const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
    if (ev.key === "n" || ev.key === "N" || ev.key === "p" || ev.key === "P") {
      ev.preventDefault();
      act(() => app.selectAnchor(ev.key.toLowerCase() === "n" ? 1 : -1));
      const j = app.selected;
      if (j >= 0) {
        const s = app.editState();
        $("hover").textContent = `Anchor of cable ${j + 1} picked at (${s.cables[j].base[0]}, ${s.cables[j].base[1]}) m: arrows move it.`;
      }
    } else if (moves[ev.key]) {
      ev.preventDefault();
      if (app.selected < 0) act(() => app.selectAnchor(1));
      let moved = [];
      act(() => (moved = app.nudge(...moves[ev.key])));
      updateAnchorInputs(moved);
      settleLater();
      window.cdprInputMs = performance.now() - ev.timeStamp;
      window.cdprStopAt = ev.timeStamp;
      logFrame();
    }
  });

  // maps: hover readout and click to set the pose
  const maps = $("maps");
  maps.addEventListener("mousemove", (ev) => {
    const c = ev.target;
    if (c.tagName !== "CANVAS") return;
    const [x, y] = canvasPoint(c, ev);
    const text = app.hover(+c.dataset.row, x, y);
    if (text) $("hover").textContent = text;
  });
  maps.addEventListener("click", (ev) => {
    const c = ev.target;
    if (c.tagName !== "CANVAS") return;
    const [x, y] = canvasPoint(c, ev);
    act(() => app.clickMap(+c.dataset.row, x, y));
  });

  // undo / redo
  $("undo").addEventListener("click", () => act(() => app.undo(), { rebuild: true }));
  $("redo").addEventListener("click", () => act(() => app.redo(), { rebuild: true }));
  document.addEventListener("keydown", (ev) => {
    if (readOnly || !(ev.ctrlKey || ev.metaKey)) return;
    const k = ev.key.toLowerCase();
    if (k === "z" || k === "y") {
      ev.preventDefault();
      const redo = k === "y" || ev.shiftKey;
      act(() => (redo ? app.redo() : app.undo()), { rebuild: true });
    }
  });

  // export
  const closeMenu = () => $("export-menu").removeAttribute("open");
  document.addEventListener("click", (ev) => {
    if (!ev.target.closest("#export-menu")) closeMenu();
  });
  $("export-csv").addEventListener("click", () => {
    download(fileStem() + "-maps.csv", new Blob([app.csv()], { type: "text/csv" }));
    closeMenu();
  });
  $("export-json").addEventListener("click", () => {
    download(fileStem() + ".json", new Blob([app.designJson()], { type: "application/json" }));
    closeMenu();
  });
  $("export-maps-png").addEventListener("click", () => {
    mapCanvases().forEach((row, r) => row.forEach((c, i) => {
      c.toBlob((b) => b && download(`${fileStem()}${r ? "-compare" : ""}-${shownMaps()[i]}.png`, b), "image/png");
    }));
    closeMenu();
  });
  $("export-figure-png").addEventListener("click", () => {
    figureCanvas().toBlob((b) => b && download(fileStem() + "-figure.png", b), "image/png");
    closeMenu();
  });
  $("export-figure-svg").addEventListener("click", () => {
    try {
      download(fileStem() + "-figure.svg", new Blob([app.figureSvg()], { type: "image/svg+xml" }));
    } catch (e) {
      notice(e.message);
    }
    closeMenu();
  });

  // import: file picker and drag-and-drop
  $("import").addEventListener("click", () => $("import-file").click());
  $("import-file").addEventListener("change", async (ev) => {
    const files = [...ev.target.files];
    const f = files[0];
    ev.target.value = "";
    if (!f) return;
    window.cdprBusy = true; // scripts wait for the file read as for a recompute
    try {
      if (files.some(isXml)) importCaspr(await Promise.all(files.map((x) => x.text())), notice);
      else importText(await f.text());
    } finally {
      window.cdprBusy = app.jobPending;
    }
  });
  document.addEventListener("dragover", (ev) => {
    if ([...(ev.dataTransfer?.types || [])].includes("Files")) {
      ev.preventDefault();
      document.body.classList.add("dropping");
    }
  });
  document.addEventListener("dragleave", (ev) => {
    if (!ev.relatedTarget) document.body.classList.remove("dropping");
  });
  document.addEventListener("drop", async (ev) => {
    document.body.classList.remove("dropping");
    if (readOnly) return;
    const f = ev.dataTransfer?.files?.[0];
    if (!f) return;
    ev.preventDefault();
    if (f.size > 4 * 1024 * 1024) {
      notice("That file is larger than 4 MB: a design file is a few kilobytes. Drop a design JSON file.");
      return;
    }
    const all = [...ev.dataTransfer.files];
    if (all.some(isXml)) return void importCaspr(await Promise.all(all.map((x) => x.text())), notice);
    importText(await f.text());
  });

  const later = () => {
    clearTimeout(layoutTimer);
    layoutTimer = setTimeout(relayout, 60);
  };
  new ResizeObserver(later).observe($("maps"));
  window.addEventListener("resize", later); // a change of height alone resizes no box
}

function fillPresetSelects() {
  $("preset").replaceChildren(...presetList.map((p) => el("option", { value: p.id, text: `${p.id}: ${p.name}` })));
  $("compare-with").replaceChildren(
    el("option", { value: "current", text: "a copy of this design" }),
    ...presetList.map((p) => el("option", { value: p.id, text: `${p.id}: ${p.name}` })));
  $("compare-with").value = "fig4a";
}

// ?embed (or a link made with the Embed button, or #v1.…&embed=1): maps and robot view only;
// &editors=1 shows the editors, &editable=1 lets the reader change the design,
// &maps=dexterity,wrench_closure picks the maps shown; ?preset=fig4a opens a preset.
function parseLocation() {
  const q = new URLSearchParams(location.search);
  let frag = location.hash.slice(1);
  const params = new URLSearchParams();
  const amp = frag.indexOf("&");
  if (amp >= 0) {
    for (const [k, v] of new URLSearchParams(frag.slice(amp + 1))) params.set(k, v);
    frag = frag.slice(0, amp);
  }
  const flag = (k) => q.has(k) && q.get(k) !== "0" || params.get(k) === "1";
  const maps = (q.get("maps") || params.get("maps") || "").split(",").filter((m) => MAPS.includes(m));
  return { frag, embed: flag("embed"), editors: flag("editors"), editable: flag("editable"), preset: q.get("preset"), maps };
}

let embed = { enabled: false, editors: false, editable: false };

function applyEmbed(maps) {
  document.body.classList.toggle("embed", embed.enabled);
  document.body.classList.toggle("editors", embed.enabled && embed.editors);
  $("open-full").hidden = !embed.enabled;
  readOnly = embed.enabled && !embed.editable;
  if (readOnly) {
    for (const e of $("design-panel").querySelectorAll("input, select, button")) e.disabled = true;
    $("design-name").contentEditable = "false";
  }
  if (maps && maps.length) {
    for (const m of MAPS) {
      const show = maps.includes(m);
      for (const id of ["map-" + m, "map2-" + m]) $(id).closest("figure").hidden = !show;
    }
  }
}
let readOnly = false;

function openLinkText(frag) {
  const v = app.openLink(frag);
  if (v.embed && v.embed.enabled) {
    embed.enabled = true;
    embed.editors = embed.editors || v.embed.editors;
    embed.editable = embed.editable || v.embed.editable;
  }
  return v;
}

function linkUrl(fragment, query = "") {
  return location.origin + location.pathname + query + "#" + fragment;
}

function showBox(label, text) {
  $("embed-box").hidden = false;
  $("embed-box").querySelector("label").textContent = label;
  const t = $("embed-code");
  t.value = text;
  t.focus();
  t.select();
}

function attrEscape(t) {
  return t.replace(/&/g, "&amp;").replace(/"/g, "&quot;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
}

function wireShare() {
  $("copy-link").addEventListener("click", async () => {
    const url = linkUrl(app.shareLink(false, false, false), location.search.includes("embed") ? "" : location.search);
    history.replaceState(null, "", url);
    try {
      await navigator.clipboard.writeText(url);
      notice(`Link copied (${url.length} characters): it restores this design, the compared one and the pose.`, "info");
    } catch {
      showBox("Copy this link:", url);
    }
  });
  $("embed").addEventListener("click", () => {
    const src = linkUrl(app.shareLink(true, false, false), "?embed");
    const title = attrEscape((app.summary().name || "Design") + " (CDPR designer)");
    showBox("Paste this into a course page (read-only maps and robot view; add &editable=1 to the address to allow edits):",
      `<iframe src="${attrEscape(src)}" width="960" height="720" style="border:0" title="${title}" loading="lazy"></iframe>`);
  });
  $("embed-close").addEventListener("click", () => ($("embed-box").hidden = true));
  window.addEventListener("hashchange", () => {
    const loc = parseLocation();
    if (!loc.frag) return;
    act(() => openLinkText(loc.frag), { rebuild: true, layout: true });
  });
}

async function boot() {
  const module = await WebAssembly.compileStreaming(fetch(new URL("cdpr_bg.wasm", document.baseURI)));
  await init({ module_or_path: module });
  presetList = cdpr.presets();
  const loc = parseLocation();
  const start = presetList.some((p) => p.id === loc.preset) ? loc.preset : "fig3a";
  app = new cdpr.App(start);
  window.cdprApp = app;
  fillPresetSelects();
  embed = { enabled: loc.embed, editors: loc.editors, editable: loc.editable };
  let opened = null;
  let message = "";
  let kind = "info";
  if (loc.frag) {
    try {
      opened = openLinkText(loc.frag);
    } catch (e) {
      message = (e.message || String(e)) + " Your own design is kept.";
      kind = "error";
    }
  }
  const saved = embed.enabled ? null : storageGet(SAVE_KEY);
  if (opened && saved && !embed.enabled) {
    // Keep the user's own design: a link must never overwrite it for good.
    storageSet(SAVE_KEY + ".before-link", saved);
    message = "Opened the shared link.";
  } else if (!opened && !embed.enabled && !loc.preset && saved) {
    try {
      app.restoreState(saved);
      if (!message) message = "Restored your last design from this browser.";
    } catch (e) {
      message = (message ? message + " " : "") + "Your autosaved design was restored as typed but is not valid yet: " + e.message;
      kind = "error";
    }
  }
  renderEditors();
  wire();
  wireShare();
  applyEmbed(loc.maps.length ? loc.maps : opened?.maps);
  $("startup").hidden = true;
  document.body.classList.add("ready");
  document.body.classList.toggle("comparing", app.comparing);
  relayout();
  mark(app.problems());
  refresh();
  if (message) notice(message, kind);
  if (opened && saved && !embed.enabled) {
    const b = el("button", { type: "button", text: "Back to my own design" });
    b.addEventListener("click", () => {
      act(() => app.restoreState(storageGet(SAVE_KEY + ".before-link") || saved), { rebuild: true, layout: true });
      history.replaceState(null, "", location.pathname + location.search);
    });
    $("notice").append(" ", b);
  }
  // For the explorer panel (www/explore.js) and other scripts on the page.
  window.cdprPage = {
    designJson: () => app.designJson(),
    loadDesignJson: (text) => act(() => app.importJson(text), { rebuild: true }),
    compareWithJson: (text) => {
      document.body.classList.add("comparing");
      return act(() => app.setPartnerJson(text), { layout: true });
    },
    actuatorColour: (i) => cdpr.actuatorColour(i),
    act: (fn, opts) => act(fn, opts),
    readOnly: () => readOnly,
    layout: () => relayout(),
  };
  await startGridPool(app, module, { refresh, notice });
  window.cdprReady = true;
  window.dispatchEvent(new CustomEvent("cdpr-ready"));
}

window.cdprReady = false;
window.cdprLastFrameMs = NaN;
boot().catch((e) => fatal(e && e.message ? e.message : String(e)));
