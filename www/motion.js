// The Motion panel (issue 16): the design's path as a table of waypoints (t, pose, optional
// velocity and acceleration), its interpolation and time step, play / pause / scrub at 0.25x,
// 1x and 4x, the plots against time (drawn in Rust, src/session/motion/draw.rs), the summary and
// the infeasible intervals, the CSV of the samples; waypoints added by clicking the robot view
// and dragged there. Everything is computed in Rust (src/session/motion): this file builds the
// inputs from the App's `pathText()` and `motionView()`, forwards edits as (field, text) through
// window.cdprPage.act (so undo, the autosave and the problems at their fields work as for every
// other input) and runs the clock of the player.
//
// Hooks: the events "cdpr-editors" (rebuild) and "cdpr-change" (refresh) from app.js;
// importCaspr() for app.js's Import of CASPR XML files.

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

const PLOTS = [
  ["q", "Actuator lengths q = C l against time, one line per actuator in its colour"],
  ["qdot", "Actuator speeds q̇ = C l̇ against time, one line per actuator"],
  ["tau", "Tensions against time, one line per actuator, the tension bounds dashed"],
  ["margin", "Capacity margin against time; below zero the load cannot be held"],
];

let shape = ""; // what the table was built for: points x dof, or "" without a path
let clickMode = false;
let player = { on: false, speed: 1, last: 0, t: 0 };
const readOnly = () => window.cdprPage?.readOnly();

function numberInput(field, value, label) {
  return el("input", { value, inputmode: "decimal", dataset: { field }, "aria-label": label, className: "num" });
}

function table(text) {
  const coords = text.dof === 3 ? ["x", "y", "φ"] : ["x", "y"];
  const rates = text.dof === 3 ? ["x", "y", "ω"] : ["x", "y"];
  const head = el("tr", {}, el("th", { scope: "col", text: "#" }), el("th", { scope: "col", text: "t (s)" }));
  for (const c of coords) head.append(el("th", { scope: "col", text: c === "φ" ? "φ (rad)" : `${c} (m)` }));
  for (const c of rates) head.append(el("th", { scope: "col", className: "rate", text: c === "ω" ? "ω" : "v" + c, title: "velocity (empty: 0)" }));
  for (const c of rates) head.append(el("th", { scope: "col", className: "rate", text: c === "ω" ? "α" : "a" + c, title: "acceleration (empty: 0)" }));
  head.append(el("th", { scope: "col" }, el("span", { className: "sr-only", text: "Remove" })));
  const rows = text.points.map((p, i) => {
    const n = i + 1;
    const f = (part) => `trajectory.points[${i}].${part}`;
    const tr = el("tr", {}, el("th", { scope: "row", text: String(n) }),
      el("td", {}, numberInput(f("t"), p.t, `waypoint ${n} time (s)`)));
    coords.forEach((c, a) => tr.append(el("td", {}, numberInput(f(`pose[${a}]`), p.pose[a], `waypoint ${n} ${c}`))));
    rates.forEach((c, a) => tr.append(el("td", { className: "rate" }, numberInput(f(`velocity[${a}]`), p.velocity[a], `waypoint ${n} velocity ${c} (empty: 0)`))));
    rates.forEach((c, a) => tr.append(el("td", { className: "rate" }, numberInput(f(`acceleration[${a}]`), p.acceleration[a], `waypoint ${n} acceleration ${c} (empty: 0)`))));
    tr.append(el("td", {}, el("button", {
      type: "button", className: "remove", text: "×", title: `Remove waypoint ${n}`,
      "aria-label": `Remove waypoint ${n}`, dataset: { removeWaypoint: i },
    })));
    return tr;
  });
  return el("table", { id: "motion-points", className: "motion-points", dataset: { field: "trajectory.points" } },
    el("thead", {}, head), el("tbody", {}, ...rows));
}

function render() {
  const box = $("motion-panel");
  if (!box || !app()) return;
  const text = app().pathText();
  shape = text ? `${text.points.length}x${text.dof}` : "";
  const head = el("h2", { text: "Motion" });
  if (!text) {
    stop();
    box.replaceChildren(head,
      el("p", { className: "hint", text: "A path of the platform over time: what each winch reels, how fast, with which tensions, and where the path leaves the feasible workspace." }),
      el("button", { type: "button", id: "motion-add-path", text: "Add a path" }));
    lock(box);
    return;
  }
  const interp = el("select", { id: "motion-interp", dataset: { field: "trajectory.interpolation" } },
    ...["linear", "cubic", "quintic"].map((v) => el("option", { value: v, text: v })));
  interp.value = text.interpolation;
  const speed = el("select", { id: "motion-speed" },
    ...[["0.25", "0.25×"], ["1", "1× (real time)"], ["4", "4×"]].map(([v, t]) => el("option", { value: v, text: t })));
  speed.value = String(player.speed);
  box.replaceChildren(
    head,
    el("div", { className: "motion-settings" },
      el("div", { className: "field" }, el("label", { for: "motion-interp", text: "Interpolation" }), interp),
      el("div", { className: "field" }, el("label", { for: "motion-step", text: "Time step (s)" }),
        el("input", { id: "motion-step", value: text.time_step, inputmode: "decimal", dataset: { field: "trajectory.time_step" } })),
      // a path of more samples than the page computes (PAGE_SAMPLES in src/session/motion): why
      // there is no path, what to change (kept apart from app.js's field errors, which it clears)
      el("p", { id: "motion-step-note", className: "motion-cap", role: "alert" }),
      el("button", { type: "button", id: "motion-remove-path", text: "Remove the path" })),
    el("div", { className: "table-wrap" }, table(text)),
    el("span", { className: "field-error", id: "err-trajectory", role: "alert" }),
    el("div", { className: "motion-tools" },
      el("button", { type: "button", id: "motion-add-point", text: "+ Add waypoint (at the platform's pose)" }),
      el("label", { className: "switch", title: "Click the robot view to add a waypoint there; drag a waypoint's marker to move it" },
        el("input", { type: "checkbox", id: "motion-click", checked: clickMode }), " Add by clicking the robot view")),
    el("div", { className: "motion-player" },
      el("button", { type: "button", id: "motion-play", text: player.on ? "Pause" : "Play" }),
      el("label", { for: "motion-speed", className: "sr-only", text: "Playback speed" }), speed,
      el("label", { for: "motion-scrub", className: "sr-only", text: "Time along the path (s)" }),
      el("input", { type: "range", id: "motion-scrub", min: "0", max: "1", step: "0.01", value: "0" }),
      el("output", { id: "motion-time", for: "motion-scrub", "aria-live": "polite" })),
    el("div", { className: "motion-plots", id: "motion-plots" },
      ...PLOTS.map(([name, label]) => el("figure", { className: `motion-plot${name === "tau" || name === "margin" ? " forces-only" : ""}` },
        el("canvas", { id: `motion-${name}`, role: "img", "aria-label": label })))),
    el("p", { id: "motion-intervals", className: "motion-intervals", "aria-live": "polite" }),
    el("div", { className: "table-wrap" }, el("table", { id: "motion-summary", className: "motion-summary" })),
    el("button", { type: "button", id: "motion-csv", text: "Export the samples (CSV)" }));
  lock(box);
  // the plots again when their box changes: a window resized, or the tau and margin plots
  // shown once the design has forces (their canvases had no width while hidden)
  plotsSeen.disconnect();
  const plots = $("motion-plots");
  if (plots) plotsSeen.observe(plots);
}

let plotsWidth = -1;
const plotsSeen = new ResizeObserver((entries) => {
  const box = entries[entries.length - 1].contentRect;
  const key = box.width * 1e4 + box.height;
  if (key === plotsWidth || !app()) return;
  plotsWidth = key;
  heavyAt = 0;
  heavy(app().motionView());
});

function lock(box) {
  if (readOnly()) for (const e of box.querySelectorAll("input, select, button")) e.disabled = true;
}

const fmt = (v, d = 3) => (v == null || !Number.isFinite(v) ? "—" : Number(v).toFixed(d));

function summaryRows(view) {
  const s = view.summary;
  const head = el("tr", {}, el("th", { scope: "col" }, el("span", { className: "sr-only", text: "column" })),
    ...["min", "max", "mean"].map((t) => el("th", { scope: "col", text: t })));
  const wanted = /^(q\d+|qdot\d+|tau\d+|tension_margin|capacity_margin)$/;
  const rows = s.columns.filter((c) => wanted.test(c.name) && c.defined > 0).map((c) =>
    el("tr", {}, el("th", { scope: "row", text: c.name }), el("td", { text: fmt(c.min) }), el("td", { text: fmt(c.max) }), el("td", { text: fmt(c.mean) })));
  const ext = s.actuators.map((a) => el("tr", {},
    el("th", { scope: "row", text: `A${a.actuator}` }),
    el("td", { colSpan: 3, text: `greatest |q̇| ${fmt(a.max_speed)} m/s at ${fmt(a.max_speed_t, 2)} s; greatest τ ${a.max_tension == null ? "—" : fmt(a.max_tension, 1) + " N at " + fmt(a.max_tension_t, 2) + " s"}` })));
  return [el("caption", { text: `Along the path: ${view.samples} samples over ${fmt(view.end - view.start, 2)} s` }),
    el("thead", {}, head), el("tbody", {}, ...rows, ...ext)];
}

function intervalsText(view) {
  if (!view.infeasible.length) return "Feasible all along the path.";
  const list = view.infeasible.map(([a, b]) => `${fmt(a)}–${fmt(b)} s`).join(", ");
  return `Infeasible (not wrench-feasible, or a cable interferes): ${list}.`;
}

function timeText(view) {
  const at = view.at;
  if (!at) return `t = ${fmt(view.start, 2)} s (scrub or play to follow the path)`;
  const tau = at.tensions ? "τ = " + at.tensions.map((v) => fmt(v, 1)).join(", ") + " N" : "no tensions hold it";
  return `t = ${fmt(at.t, 2)} s: (${fmt(at.pose[0])}, ${fmt(at.pose[1])}) m; ${tau}${at.infeasible ? " — infeasible" : ""}`;
}

// Keeps the inputs' text and the outputs in step with the App, except the input being typed in.
function sync() {
  if (!app() || !$("motion-panel")) return;
  const text = app().pathText();
  const now = text ? `${text.points.length}x${text.dof}` : "";
  if (now !== shape) render();
  if (!text) return;
  const set = (field, v) => {
    const input = document.querySelector(`#motion-panel [data-field="${field}"]`);
    if (input && document.activeElement !== input && input.value !== v) input.value = v;
  };
  set("trajectory.interpolation", text.interpolation);
  set("trajectory.time_step", text.time_step);
  text.points.forEach((p, i) => {
    set(`trajectory.points[${i}].t`, p.t);
    p.pose.forEach((v, a) => set(`trajectory.points[${i}].pose[${a}]`, v));
    p.velocity.forEach((v, a) => set(`trajectory.points[${i}].velocity[${a}]`, v));
    p.acceleration.forEach((v, a) => set(`trajectory.points[${i}].acceleration[${a}]`, v));
  });
  const view = app().motionView();
  const out = $("motion-time");
  const atStep = view.problem_field === "trajectory.time_step" ? view.problem : "";
  const note = $("motion-step-note");
  if (note.textContent !== atStep) note.textContent = atStep;
  // not app.js's "invalid" class: its marking of the session's problems clears those
  const stepInput = $("motion-step");
  stepInput.classList.toggle("over-cap", !!atStep);
  if (atStep) {
    stepInput.setAttribute("aria-describedby", "motion-step-note");
    stepInput.setAttribute("aria-invalid", "true");
  } else if (stepInput.getAttribute("aria-describedby") === "motion-step-note") {
    stepInput.removeAttribute("aria-describedby");
    stepInput.removeAttribute("aria-invalid");
  }
  // no path: no stale plots, summary or intervals of the path before
  $("motion-plots").style.display = view.summary ? "" : "none";
  if (view.problem || !view.summary) {
    stop();
    out.textContent = view.problem ? (atStep ? "No path computed: see the time step." : view.problem) : "";
    $("motion-intervals").textContent = "";
    $("motion-summary").replaceChildren();
    return;
  }
  const scrub = $("motion-scrub");
  scrub.min = String(view.start);
  scrub.max = String(view.end);
  scrub.step = String(view.time_step);
  const t = view.at ? view.at.t : view.start;
  if (document.activeElement !== scrub || player.on) scrub.value = String(t);
  scrub.setAttribute("aria-valuetext", `${fmt(t, 2)} s`);
  out.textContent = timeText(view);
  out.classList.toggle("bad", !!view.at?.infeasible);
  $("motion-intervals").textContent = intervalsText(view);
  heavy(view);
  player.end = view.end;
  player.start = view.start;
}

// The summary table and the plots: at most every PLOT_MS while a waypoint is dragged (the
// path, the robot view and the maps follow every frame; the plots cost about as much again),
// always at once otherwise.
const PLOT_MS = 120;
let heavyAt = 0;
let heavyTimer = 0;
let dragging = false;
function heavy(view) {
  clearTimeout(heavyTimer);
  const wait = heavyAt + PLOT_MS - performance.now();
  if (dragging && wait > 0) {
    heavyTimer = setTimeout(() => heavy(app().motionView()), wait);
    return;
  }
  heavyAt = performance.now();
  if (!view.summary) return;
  $("motion-summary").replaceChildren(...summaryRows(view));
  for (const [name, label] of PLOTS) {
    const c = $(`motion-${name}`);
    if (c) c.setAttribute("aria-label", `${label}. ${intervalsText(view)}`);
  }
  const t0 = performance.now();
  try {
    app().drawMotionPlots();
  } catch (e) {
    $("motion-time").textContent = e.message || String(e);
  }
  if (dragging) (window.cdprMotionPlotMs ||= []).push(performance.now() - t0);
}

// ---------------------------------------------------------------- the player

function frame(now) {
  if (!player.on) return;
  const dt = Math.min(0.1, (now - player.last) / 1000);
  player.last = now;
  player.t = Math.min(player.end, player.t + dt * player.speed);
  act(() => app().scrub(player.t));
  if (player.t >= player.end) {
    stop();
    return;
  }
  requestAnimationFrame(frame);
}

function play() {
  const view = app().motionView();
  if (!view.summary) return;
  player.on = true;
  player.end = view.end;
  const t = view.at ? view.at.t : view.start;
  player.t = t >= view.end ? view.start : t;
  player.last = performance.now();
  const b = $("motion-play");
  if (b) b.textContent = "Pause";
  requestAnimationFrame(frame);
}

function stop() {
  player.on = false;
  const b = $("motion-play");
  if (b) b.textContent = "Play";
}

// ---------------------------------------------------------------- waypoints on the robot view

function canvasPoint(canvas, ev) {
  const r = canvas.getBoundingClientRect();
  return [(ev.clientX - r.left) * (canvas.width / r.width), (ev.clientY - r.top) * (canvas.height / r.height)];
}

// Each frame of a waypoint's drag: [the whole frame (compute the path, redraw the robot view,
// the maps, the plots and the panel's text), the App's call alone (the path and the robot view
// and maps)], ms; the last 1,000, for the end-to-end test's figure.
function logDrag(total, call) {
  const log = (window.cdprMotionFrames ||= []);
  log.push([total, call]);
  if (log.length > 1000) log.shift();
}

function wireRobot() {
  const robot = $("robot");
  let pending = null;
  // capture: runs before app.js's anchor drag, which it stops when a waypoint is hit or
  // waypoints are added by clicking
  robot.addEventListener("pointerdown", (ev) => {
    if (readOnly() || !app().pathText()) return;
    const [x, y] = canvasPoint(robot, ev);
    const hit = app().waypointAt(x, y);
    if (hit < 0 && !clickMode) return;
    ev.stopImmediatePropagation();
    ev.preventDefault();
    let grabbed = -1;
    act(() => (grabbed = app().waypointDown(x, y, clickMode)));
    if (grabbed >= 0) {
      dragging = true;
      robot.setPointerCapture(ev.pointerId);
      robot.classList.add("dragging");
    }
  }, { capture: true });
  robot.addEventListener("pointermove", (ev) => {
    if (!dragging) return;
    ev.stopImmediatePropagation();
    const first = pending === null;
    pending = canvasPoint(robot, ev);
    if (!first) return;
    requestAnimationFrame(() => {
      const [x, y] = pending;
      pending = null;
      const t0 = performance.now();
      let call = NaN;
      act(() => {
        app().waypointMove(x, y);
        call = performance.now() - t0;
      });
      logDrag(performance.now() - t0, call);
    });
  }, { capture: true });
  const end = (ev) => {
    if (!dragging) return;
    ev.stopImmediatePropagation();
    dragging = false;
    robot.classList.remove("dragging");
    act(() => app().waypointUp()); // the plots drawn at once, for the path let go
  };
  robot.addEventListener("pointerup", end, { capture: true });
  robot.addEventListener("pointercancel", end, { capture: true });
}

// ---------------------------------------------------------------- wiring

function download(name, text) {
  const url = URL.createObjectURL(new Blob([text], { type: "text/csv" }));
  const a = el("a", { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

function fileStem() {
  const n = (app().summary().name || "design").replace(/[^A-Za-z0-9._-]+/g, "-").replace(/^-+|-+$/g, "");
  return n.slice(0, 60) || "design";
}

function wire() {
  const box = $("motion-panel");
  box.addEventListener("input", (ev) => {
    const t = ev.target;
    if (t.id === "motion-scrub") {
      stop();
      act(() => app().scrub(Number(t.value)));
      return;
    }
    const field = t.dataset?.field;
    if (!field || t.tagName === "SELECT") return;
    act(() => app().setPathField(field, t.value));
  });
  box.addEventListener("change", (ev) => {
    const t = ev.target;
    if (t.id === "motion-speed") {
      player.speed = Number(t.value);
    } else if (t.id === "motion-click") {
      clickMode = t.checked;
      $("robot").classList.toggle("adding", clickMode);
    } else if (t.dataset?.field === "trajectory.interpolation") {
      act(() => app().setPathField("trajectory.interpolation", t.value));
      app().checkpoint();
      act(() => {});
    } else if (t.dataset?.field) {
      app().checkpoint();
      act(() => {});
    }
  });
  box.addEventListener("click", (ev) => {
    const b = ev.target.closest("button");
    if (!b) return;
    if (b.id === "motion-add-path") act(() => app().addPath());
    else if (b.id === "motion-remove-path") act(() => app().removePath());
    else if (b.id === "motion-add-point") act(() => app().addWaypoint());
    else if (b.dataset.removeWaypoint !== undefined) act(() => app().removeWaypoint(+b.dataset.removeWaypoint));
    else if (b.id === "motion-play") (player.on ? stop() : play());
    else if (b.id === "motion-csv") {
      const csv = app().motionCsv();
      if (csv) download(fileStem() + "-motion.csv", csv);
    }
  });
  wireRobot();
}

/** Opens CASPR model files (their texts: bodies, cables, optionally trajectories, in any
 * order) as the design; the importer's warnings are shown with `notice`. */
export function importCaspr(texts, notice) {
  let warnings = [];
  try {
    warnings = app().importCaspr(texts);
  } catch (e) {
    notice("The CASPR model was not opened (your design is unchanged): " + (e.message || String(e)));
    return false;
  }
  act(() => {}, { rebuild: true, layout: true });
  notice(warnings.length ? "CASPR model opened. " + warnings.map((w) => "Warning: " + w + ".").join(" ") : "CASPR model opened.",
    warnings.length ? "error" : "info");
  return true;
}

function startUp() {
  wire();
  render();
  sync();
}

window.addEventListener("cdpr-editors", () => {
  if (app()) sync();
});
window.addEventListener("cdpr-change", sync);
if (window.cdprReady) startUp();
else window.addEventListener("cdpr-ready", startUp, { once: true });
