// The page without a mouse, and for a screen reader:
//
// - Keyboard probe on every map: a map canvas takes focus (Tab); the arrow keys move a cursor
//   over its plot one cell at a time (Shift: ten; Home: the centre), and the readout the mouse
//   gives on hover (the App's hover(row, px, py), in the canvas's device pixels) is written to
//   the live region #hover, so a screen reader reads it; Enter or Space sets the platform's
//   pose there, as a click does. The cursor is an outline drawn over the canvas while it has
//   focus. The plot's rectangle is found from the App's poseAt (undefined outside the plot),
//   so no drawing geometry is copied here.
// - Text alternatives: each map canvas's accessible name says what it shows, for which design,
//   and its current global value ("Dexterity map of Fig. 3a: GDI 0.7590"), rewritten with every
//   new map (the page's "cdpr-change" event).
// - The explorer's scatter plot takes focus once drawn: the arrow keys step through the
//   candidates listed in its table (the row is marked and its values announced), Enter opens
//   the candidate as a click on its point does.
//
// Hooks: window.cdprApp, window.cdprPage.act (app.js), the events "cdpr-ready" and
// "cdpr-change". For tests: each probed canvas carries data-probe-px / data-probe-py, the
// cursor in device pixels.

const $ = (id) => document.getElementById(id);
const app = () => window.cdprApp;

/** What each map shows and the global value(s) that go with it: [title, [[label, key, unit]]]. */
const MAP_TEXT = {
  dexterity: ["Dexterity map, 1/κ(J),", [["GDI", "gdi", ""]]],
  stiffness_index: ["Stiffness index map, 1/κ(K),", [["GSI", "gsi", ""]]],
  stiffness_magnitude: ["Normalised stiffness magnitude map, M / max M,", [["GSM", "gsm", " N/m"]]],
  wrench_closure: ["Wrench-closure workspace map", [["WCW", "wcw", " of the grid"]]],
  wrench_feasible: ["Wrench-feasible workspace map", [["WFW", "wfw", " of the grid"]]],
  capacity_margin: ["Capacity margin map", [["mean capacity margin", "capacity", " N"]]],
  orientation_fraction: ["Orientation fraction map", [["φ-total", "orientation_total", ""], ["φ-maximal", "orientation_maximal", ""]]],
  orientation_fraction_wrench_feasible: ["Wrench-feasible orientation fraction map",
    [["WFW φ-total", "orientation_wfw_total", ""], ["WFW φ-maximal", "orientation_wfw_maximal", ""]]],
  interference_free: ["Interference-free workspace map", [["interference-free", "interference_free", " of the grid"]]],
};

/** Most probe cells along a side: a finer grid is probed in steps of several of its cells. */
const MAX_STEPS = 128;

function mapCanvases() {
  return [...document.querySelectorAll("#maps canvas[data-row]")];
}

function kindOf(canvas) {
  return canvas.id.replace(/^map2?-/, "");
}

// ---------------------------------------------------------------- labels

function mapLabel(canvas, s) {
  const row = +canvas.dataset.row;
  const [title, values] = MAP_TEXT[kindOf(canvas)] || ["Map", []];
  const g = row === 0 ? s.global : s.partner;
  const name = (row === 0 ? s.name : s.partner_name) || "(unnamed design)";
  const read = values.map(([label, key, unit]) => {
    const v = g ? g[key] : undefined;
    return v === undefined || v === null || v === "" || v === "—" ? `${label} not defined` : `${label} ${v}${unit}`;
  });
  return `${title} of ${name}${row === 1 ? " (compared design)" : ""}: ${read.join(", ")}`;
}

function updateLabels() {
  if (!app()) return;
  let s;
  try {
    s = app().summary();
  } catch {
    return;
  }
  for (const c of mapCanvases()) {
    const t = mapLabel(c, s);
    if (c.getAttribute("aria-label") !== t) c.setAttribute("aria-label", t);
  }
}

// ---------------------------------------------------------------- the keyboard probe

/** The plot's rectangle in device pixels [x0, y0, x1, y1] (inside pixels), or null. */
function plotRect(canvas, row) {
  const a = app();
  const inside = (x, y) => a.poseAt(row, x, y) !== undefined;
  const [w, h] = [canvas.width, canvas.height];
  if (!w || !h) return null;
  let p = null;
  for (let k = 0; k <= 8 && !p; k++) {
    for (let l = 0; l <= 8 && !p; l++) {
      const x = (w * (1 + ((k + 4) % 9))) / 10; // from the centre outwards
      const y = (h * (1 + ((l + 4) % 9))) / 10;
      if (inside(x, y)) p = [Math.floor(x), Math.floor(y)];
    }
  }
  if (!p) return null;
  // The last inside pixel from p towards `to` along one axis.
  const edge = (from, to, at) => {
    let [i, o] = [from, to];
    if (at(o)) return o;
    while (Math.abs(o - i) > 1) {
      const m = Math.floor((i + o) / 2);
      if (at(m)) i = m;
      else o = m;
    }
    return i;
  };
  const atX = (x) => inside(x + 0.5, p[1] + 0.5);
  const atY = (y) => inside(p[0] + 0.5, y + 0.5);
  return [edge(p[0], 0, atX), edge(p[1], 0, atY), edge(p[0], w - 1, atX), edge(p[1], h - 1, atY)];
}

/** The probe's cells along x and y for row `row`: the grid's, at most MAX_STEPS. */
function probeCells(row) {
  let d = null;
  try {
    d = JSON.parse(row === 0 ? app().designJson() : app().partnerJson() || "null");
  } catch {
    // fall back below
  }
  const nx = d?.workspace?.nx | 0 || MAX_STEPS;
  const ny = d?.workspace?.ny | 0 || MAX_STEPS;
  return [Math.min(nx, MAX_STEPS), Math.min(ny, MAX_STEPS)];
}

const probes = new WeakMap(); // canvas -> {u, v}: the cursor as a share of the plot (0..1)

/** The probe of `canvas` placed on its plot: {px, py, rect, cells, i, j}, or null. */
function place(canvas) {
  const row = +canvas.dataset.row;
  const rect = plotRect(canvas, row);
  if (!rect) return null;
  const [nx, ny] = probeCells(row);
  const st = probes.get(canvas) || { u: 0.5, v: 0.5 };
  const i = Math.min(nx - 1, Math.max(0, Math.floor(st.u * nx)));
  const j = Math.min(ny - 1, Math.max(0, Math.floor(st.v * ny)));
  const [x0, y0, x1, y1] = rect;
  const px = x0 + ((i + 0.5) * (x1 - x0 + 1)) / nx;
  const py = y0 + ((j + 0.5) * (y1 - y0 + 1)) / ny;
  return { row, px, py, rect, cells: [nx, ny], i, j };
}

function showCursor(canvas, p) {
  let mark = canvas.parentElement.querySelector(".probe-cursor");
  if (!mark) {
    mark = document.createElement("span");
    mark.className = "probe-cursor";
    mark.setAttribute("aria-hidden", "true");
    canvas.parentElement.append(mark);
  }
  const fig = canvas.parentElement.getBoundingClientRect();
  const r = canvas.getBoundingClientRect();
  const sx = r.width / canvas.width;
  const sy = r.height / canvas.height;
  mark.style.left = `${r.left - fig.left + p.px * sx}px`;
  mark.style.top = `${r.top - fig.top + p.py * sy}px`;
  mark.hidden = false;
}

function hideCursor(canvas) {
  const mark = canvas.parentElement.querySelector(".probe-cursor");
  if (mark) mark.hidden = true;
}

/** Moves the probe of `canvas` by (di, dj) cells and announces the readout there. */
function probe(canvas, di = 0, dj = 0) {
  const p0 = place(canvas);
  if (!p0) return;
  const [nx, ny] = p0.cells;
  const i = Math.min(nx - 1, Math.max(0, p0.i + di));
  const j = Math.min(ny - 1, Math.max(0, p0.j + dj));
  probes.set(canvas, { u: (i + 0.5) / nx, v: (j + 0.5) / ny });
  const p = place(canvas);
  canvas.dataset.probePx = String(p.px);
  canvas.dataset.probePy = String(p.py);
  showCursor(canvas, p);
  const text = app().hover(p.row, p.px, p.py);
  if (text && $("hover").textContent !== text) $("hover").textContent = text;
}

function onKey(ev) {
  const c = ev.target;
  if (!(c instanceof HTMLCanvasElement) || c.dataset.row === undefined || !app()) return;
  const big = ev.shiftKey ? 10 : 1;
  const moves = { ArrowLeft: [-big, 0], ArrowRight: [big, 0], ArrowUp: [0, -big], ArrowDown: [0, big] };
  if (moves[ev.key]) {
    ev.preventDefault();
    probe(c, ...moves[ev.key]);
  } else if (ev.key === "Home") {
    ev.preventDefault();
    probes.delete(c);
    probe(c);
  } else if (ev.key === "Enter" || ev.key === " ") {
    ev.preventDefault();
    const p = place(c);
    if (!p) return;
    window.cdprPage.act(() => app().clickMap(p.row, p.px, p.py));
    probe(c); // the readout again: the page's act may have written its own text
  }
}

function wireMaps() {
  const help = $("map-probe-help");
  for (const c of mapCanvases()) {
    c.tabIndex = 0;
    c.setAttribute("role", "application");
    if (help) c.setAttribute("aria-describedby", help.id);
  }
  const maps = $("maps");
  maps.addEventListener("keydown", onKey);
  // from the keyboard only: a click focuses the canvas too, and its own readout stays
  maps.addEventListener("focusin", (ev) => {
    const c = ev.target;
    if (c.dataset?.row !== undefined && c.tagName === "CANVAS" && c.matches(":focus-visible")) probe(c);
  });
  // the keys go on from where the mouse last pressed
  maps.addEventListener("pointerdown", (ev) => {
    const c = ev.target;
    if (!(c instanceof HTMLCanvasElement) || c.dataset.row === undefined || !app()) return;
    const rect = plotRect(c, +c.dataset.row);
    if (!rect) return;
    const r = c.getBoundingClientRect();
    const px = ((ev.clientX - r.left) * c.width) / r.width;
    const py = ((ev.clientY - r.top) * c.height) / r.height;
    const [x0, y0, x1, y1] = rect;
    const u = (px - x0) / (x1 - x0 + 1);
    const v = (py - y0) / (y1 - y0 + 1);
    if (u >= 0 && u < 1 && v >= 0 && v < 1) probes.set(c, { u, v });
  });
  maps.addEventListener("focusout", (ev) => {
    if (ev.target.tagName === "CANVAS") hideCursor(ev.target);
  });
  // the canvas may have been laid out again: keep the cursor on the same cell
  window.addEventListener("cdpr-change", () => {
    const c = document.activeElement;
    if (c instanceof HTMLCanvasElement && c.dataset.row !== undefined && maps.contains(c)) {
      const p = place(c);
      if (p) {
        c.dataset.probePx = String(p.px);
        c.dataset.probePy = String(p.py);
        showCursor(c, p);
      }
    }
  });
}

// ---------------------------------------------------------------- the explorer's scatter plot

function wireExplorer() {
  const root = $("explore");
  if (!root) return;
  const live = document.createElement("p");
  live.id = "ex-probe";
  live.className = "ex-note";
  live.setAttribute("aria-live", "polite");
  let at = -1;
  const scatter = () => $("ex-scatter");
  const decorate = () => {
    const c = scatter();
    if (!c || c.dataset.keys) return;
    c.dataset.keys = "1";
    c.tabIndex = 0;
    c.setAttribute("role", "application");
    c.setAttribute("aria-label", "Scatter plot of the candidates, the Pareto front joined: arrow keys step through the candidates listed beside it, Enter opens one (or click a point)");
    c.after(live);
  };
  const rows = () => [...root.querySelectorAll("#ex-rows tr[data-index]")];
  const mark = (k) => {
    const list = rows();
    for (const tr of list) tr.classList.remove("ex-probe");
    if (!list.length) {
      live.textContent = "No candidates listed.";
      return;
    }
    at = Math.min(list.length - 1, Math.max(0, k));
    const tr = list[at];
    tr.classList.add("ex-probe");
    tr.scrollIntoView({ block: "nearest" });
    const heads = [...root.querySelectorAll("#ex-table thead th")].map((th) => th.textContent.trim());
    const cells = [...tr.cells].map((td) => td.textContent.trim());
    const parts = cells.slice(2, 6).map((v, n) => `${heads[n + 2]} ${v}`);
    live.textContent = `Candidate ${cells[0]} of ${list.length}: C ${cells[1]}; ${parts.join(", ")}. Enter opens it.`;
  };
  root.addEventListener("keydown", (ev) => {
    if (ev.target !== scatter()) return;
    const step = { ArrowDown: 1, ArrowRight: 1, ArrowUp: -1, ArrowLeft: -1, PageDown: 10, PageUp: -10 }[ev.key];
    if (step) {
      ev.preventDefault();
      mark(at < 0 ? 0 : at + step);
    } else if (ev.key === "Home" || ev.key === "End") {
      ev.preventDefault();
      mark(ev.key === "Home" ? 0 : rows().length - 1);
    } else if (ev.key === "Enter" || ev.key === " ") {
      ev.preventDefault();
      const tr = rows()[at < 0 ? 0 : at];
      tr?.querySelector('button[data-action="open"]')?.click();
    }
  });
  root.addEventListener("focusout", (ev) => {
    if (ev.target === scatter()) for (const tr of rows()) tr.classList.remove("ex-probe");
  });
  new MutationObserver(decorate).observe(root, { childList: true, subtree: true });
  decorate();
}

function start() {
  wireMaps();
  wireExplorer();
  updateLabels();
  // at most every 100 ms: a drag refreshes the page at every frame
  let timer = 0;
  window.addEventListener("cdpr-change", () => {
    clearTimeout(timer);
    timer = setTimeout(updateLabels, 100);
  });
}

if (window.cdprReady || window.cdprPage) start();
else window.addEventListener("cdpr-ready", start, { once: true });
