// The Forces panel (issue 9): a switch (off = the design has no `forces` section = the page
// without forces), the tension bounds (one pair for every actuator, or one per actuator), the
// load with a "vertical plane, payload of m kg" shortcut, `at` and `moment` for a rigid
// platform, and the tolerance box. Every input carries its design-file path in data-field, so
// app.js forwards it as (field, text) and marks problems at it; this file only builds the
// inputs from the App's edit state and keeps their text in step.
//
// The "Forces at the pose" box (the canvas drawn in Rust, src/render/forces.rs) gets its text
// here. Hooks from app.js: the events "cdpr-editors" (rebuild) and "cdpr-change" (refresh),
// and window.cdprPage.act (an App call with the page's bookkeeping).

const $ = (id) => document.getElementById(id);

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "dataset") Object.assign(e.dataset, v);
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("aria-") || k === "for") e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) e.append(c);
  return e;
}

const app = () => window.cdprApp;
let ids = 0;

// A labelled input for one field, with its error slot.
function field(label, path, value, hint = "") {
  const id = `force-${++ids}`;
  return el("div", { className: "field" },
    el("label", { for: id, text: label, title: hint }),
    el("input", { id, value, inputmode: "decimal", dataset: { field: path } }),
    el("span", { className: "field-error" }));
}

function check(id, label, checked, title) {
  return el("label", { className: "switch", title },
    el("input", { type: "checkbox", id, checked }), " " + label);
}

function tensionRows(f) {
  if (!f.per_actuator) {
    return [el("div", { className: "pair" },
      field("min τ (N)", "forces.tension.min", f.min[0] ?? "", "every actuator's least tension"),
      field("max τ (N)", "forces.tension.max", f.max[0] ?? "", "every actuator's largest tension"))];
  }
  return f.min.map((v, i) => el("div", { className: "pair" },
    field(`A${i + 1} min (N)`, `forces.tension.min[${i}]`, v),
    field(`A${i + 1} max (N)`, `forces.tension.max[${i}]`, f.max[i] ?? "")));
}

function render() {
  const box = $("forces-panel");
  if (!box || !app()) return;
  const s = app().editState();
  const f = s.forces;
  const rigid = s.platform === "rigid";
  const head = el("h2", {}, "Forces ", check("forces-on", "on", f.on,
    "Tension bounds, a load and its tolerance: the wrench-feasible workspace, the capacity margin and the tensions"));
  const parts = [head];
  if (f.on) {
    parts.push(
      el("div", { className: "pair" },
        field("Vertical plane, payload (kg)", "forces.payload", f.payload, "fills the load with the weight [0, -9.81 m] N"),
        el("span")),
      el("h3", {}, "Tension bounds ", check("forces-per", "per actuator", f.per_actuator, "one pair of bounds per actuator")),
      ...tensionRows(f),
      el("h3", { text: "Load on the platform" }),
      el("div", { className: "pair" },
        field("force x (N)", "forces.load.force[0]", f.force[0]),
        field("force y (N)", "forces.load.force[1]", f.force[1])));
    if (rigid) {
      parts.push(el("div", { className: "pair" },
        field("acts at x (m, platform frame)", "forces.load.at[0]", f.at[0]),
        field("acts at y (m)", "forces.load.at[1]", f.at[1])),
      el("div", { className: "pair" }, field("extra moment (N m)", "forces.load.moment", f.moment), el("span")));
    }
    parts.push(el("h3", { text: "Tolerance box ± around the load" }),
      el("div", { className: "pair" },
        field("± force x (N)", "forces.tolerance.force[0]", f.tolerance[0]),
        field("± force y (N)", "forces.tolerance.force[1]", f.tolerance[1])));
    if (rigid) {
      parts.push(el("div", { className: "pair" },
        field("± moment (N m)", "forces.tolerance.moment", f.tolerance_moment), el("span")));
    }
  }
  box.replaceChildren(...parts);
  if (window.cdprPage?.readOnly()) for (const e of box.querySelectorAll("input")) e.disabled = true;
}

// Keeps the inputs' text in step with the edit state (the payload fills the force), except
// the one being typed in.
function sync() {
  if (!app()) return;
  const f = app().editState().forces;
  const values = {
    "forces.payload": f.payload,
    "forces.load.force[0]": f.force[0],
    "forces.load.force[1]": f.force[1],
  };
  for (const [path, v] of Object.entries(values)) {
    const input = document.querySelector(`#forces-panel [data-field="${path}"]`);
    if (input && document.activeElement !== input && input.value !== v) input.value = v;
  }
  const on = app().hasForces;
  const was = document.body.classList.contains("forces");
  document.body.classList.toggle("forces", on);
  // the maps' grid and the forces box changed: size the canvases again (at start-up, once
  // the page is ready)
  if (was !== on) {
    if (window.cdprPage) window.cdprPage.layout();
    else pendingLayout = true;
  }
  const text = $("forces-text");
  if (text) text.textContent = on ? app().forcesText() : "";
}

let pendingLayout = false;

function wire() {
  const box = $("forces-panel");
  box.addEventListener("change", (ev) => {
    const t = ev.target;
    const act = window.cdprPage.act;
    if (t.id === "forces-on") {
      act(() => app().setForces(t.checked), { rebuild: true, layout: true });
    } else if (t.id === "forces-per") {
      act(() => app().setField("forces.tension.per_actuator", String(t.checked)), { rebuild: true });
      app().checkpoint();
    }
  });
}

window.addEventListener("cdpr-editors", render);
window.addEventListener("cdpr-change", sync);
if (window.cdprReady) {
  wire();
  render();
  sync();
} else {
  window.addEventListener("cdpr-ready", () => {
    wire();
    render();
    sync();
    if (pendingLayout) window.cdprPage.layout();
  }, { once: true });
}
