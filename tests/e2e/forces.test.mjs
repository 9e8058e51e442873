// End to end, the forces (issue 9): enter a payload on the Forces panel and see the
// wrench-feasible workspace (its cells checked against `cdpr eval --maps` of the same design
// file), the WFW and capacity in the global table (against `cdpr eval`), the bar chart and the
// wrench polygon at the pose; share the link (v2) and reopen it in a fresh page; bad force
// input marked at its field; forces off returns to the four maps. Prints the recompute+redraw
// time of all six maps of a point design at 256 x 256 while an anchor is dragged (never
// asserted), and saves www/assets/screenshot-forces.png.
//
// Run after `trunk build --release` and `cargo build --bin cdpr`:
//   CDPR_BIN=$PWD/target/debug/cdpr node --test tests/e2e/forces.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { CDPR_BIN, SHOTS, canvasStats, fieldError, log, median, open, percentile, settle, start } from './common.mjs';

const SIX = ['dexterity', 'stiffness_index', 'stiffness_magnitude', 'wrench_closure', 'wrench_feasible', 'capacity_margin'];
// The WFW map's two colours (src/render/colormap.rs WFW_IN / WFW_OUT).
const WFW_IN = [33, 102, 172];
const WFW_OUT = [240, 228, 228];

let env;
before(async () => {
  env = await start();
});
after(async () => {
  await env?.close();
});

const field = (page, path) => page.$(`#forces-panel [data-field="${path}"]`);

async function type(page, path, text) {
  const input = await field(page, path);
  assert.ok(input, `no input for ${path}`);
  await input.fill(text);
  await input.press('Tab'); // change: recorded for undo
  await settle(page);
  return input;
}

/** Fig. 3b with forces switched on and a payload of `kg` typed into the shortcut. */
async function payloadPage(kg) {
  const p = await open(env.browser, env.app.url);
  await p.page.selectOption('#preset', 'fig3b');
  await settle(p.page);
  await p.page.check('#forces-on');
  await settle(p.page);
  await type(p.page, 'forces.payload', String(kg));
  return p;
}

function cliEval(json, maps = false) {
  const args = ['eval', '-', ...(maps ? ['--maps'] : [])];
  return JSON.parse(execFileSync(CDPR_BIN, args, { input: json, encoding: 'utf8', maxBuffer: 1 << 28 }));
}

/** Compares the drawn WFW map's cells with `cdpr eval --maps` (cells away from the boundary
 * and the pose marker, whose dashes cover them); returns the cells compared. */
async function assertWfwMapMatches(page, cli) {
  const { nx, ny, x, y } = JSON.parse(await page.evaluate(() => window.cdprApp.designJson())).workspace;
  const wfw = cli.maps.wrench_feasible;
  const pose = await page.evaluate(() => JSON.parse(window.cdprApp.saveState()).pose);
  const cells = [];
  for (let r = 1; r < ny - 1; r += 3) {
    for (let i = 1; i < nx - 1; i += 3) {
      const p = r * nx + i;
      const around = [p - 1, p + 1, p - nx, p + nx, p - nx - 1, p - nx + 1, p + nx - 1, p + nx + 1];
      if (around.some((q) => wfw[q] !== wfw[p])) continue;
      const cx = x[0] + ((i + 0.5) * (x[1] - x[0])) / nx;
      const cy = y[0] + ((r + 0.5) * (y[1] - y[0])) / ny;
      if (Math.hypot(cx - pose[0], cy - pose[1]) < 0.08 * (x[1] - x[0])) continue;
      cells.push([cx, cy, wfw[p]]);
    }
  }
  const seen = await page.evaluate((cells) => {
    const c = document.getElementById('map-wrench_feasible');
    const a = window.cdprApp;
    const [w, h] = [c.width / 2, c.height / 2];
    const p1 = a.poseAt(0, w, h);
    const p2 = a.poseAt(0, w + 20, h + 20);
    const kx = 20 / (p2[0] - p1[0]);
    const ky = 20 / (p2[1] - p1[1]);
    const g = c.getContext('2d');
    return cells.map(([x, y]) => {
      const px = Math.round(w + (x - p1[0]) * kx);
      const py = Math.round(h + (y - p1[1]) * ky);
      return [...g.getImageData(px, py, 1, 1).data.slice(0, 3)];
    });
  }, cells);
  const near = (c, want) => c.every((v, k) => Math.abs(v - want[k]) <= 2);
  let inside = 0;
  cells.forEach(([cx, cy, want], k) => {
    const colour = want ? WFW_IN : WFW_OUT;
    assert.ok(near(seen[k], colour), `WFW cell at (${cx.toFixed(3)}, ${cy.toFixed(3)}): drawn ${seen[k]}, cdpr eval says ${want}`);
    inside += want;
  });
  assert.ok(inside > 10 && inside < cells.length - 10, `both colours compared: ${inside} of ${cells.length} inside`);
  return cells.length;
}

test('a payload typed on the Forces panel gives the WFW map, the table, the bars and W that cdpr gives', async () => {
  const { page, errors, close } = await payloadPage(5);
  const json = await page.evaluate(() => window.cdprApp.designJson());
  const d = JSON.parse(json);
  assert.deepEqual(d.forces.load.force, [0, -49.05], 'the payload shortcut fills the weight');
  assert.ok(await page.evaluate(() => document.body.classList.contains('forces')));
  // six maps drawn
  for (const m of SIX) {
    const s = await canvasStats(page, `#map-${m}`);
    log(`#map-${m}: ${s.width}x${s.height}, ${s.colours} colours, ${(100 * s.nonBackground).toFixed(1)}% drawn`);
    assert.ok(s.colours >= 4 && s.nonBackground > 0.1, `#map-${m} looks blank`);
  }
  // the cells of the WFW map and the table, against the command
  const cli = cliEval(json, true);
  const compared = await assertWfwMapMatches(page, cli);
  const shown = await page.evaluate(() => ({
    wfw: document.getElementById('g-wfw').textContent,
    capacity: document.getElementById('g-capacity').textContent,
  }));
  log(`WFW cells compared with cdpr eval --maps: ${compared}; table ${JSON.stringify(shown)}; cdpr eval wfw=${cli.global.wfw} capacity=${cli.global.capacity}`);
  assert.ok(Math.abs(Number(shown.wfw) - cli.global.wfw) <= 1.5e-4);
  assert.ok(Math.abs(Number(shown.capacity) - cli.global.capacity) <= 1.5e-4 * Math.max(1, Math.abs(cli.global.capacity)));
  // at the pose: the bars, W and the tension polygon drawn, the text saying so
  const f = await canvasStats(page, '#forces-canvas');
  log(`#forces-canvas: ${f.width}x${f.height}, ${f.colours} colours, ${(100 * f.nonBackground).toFixed(1)}% drawn`);
  assert.ok(f.colours > 20 && f.nonBackground > 0.05, 'the forces at the pose look blank');
  const text = await page.textContent('#forces-text');
  log(`forces at the pose:\n${text}`);
  assert.match(text, /^wrench-feasible: capacity margin [\d.]+ N/);
  assert.equal((text.match(/τ\d = /g) || []).length, d.transmission.length);
  // clicking an infeasible corner of the map says so plainly
  const corner0 = await page.evaluate(() => {
    const c = document.getElementById('map-wrench_feasible');
    for (let px = 0; px < c.width; px += 1) if (window.cdprApp.poseAt(0, px, 40)) return px;
    return null;
  });
  const mbox = await (await page.$('#map-wrench_feasible')).boundingBox();
  const scale = await page.evaluate(() => document.getElementById('map-wrench_feasible').width) / mbox.width;
  await page.mouse.click(mbox.x + (corner0 + 3) / scale, mbox.y + 43 / scale);
  await settle(page);
  const corner = await page.textContent('#forces-text');
  log(`at a corner: ${corner.split('\n')[0]}`);
  assert.match(corner, /NOT wrench-feasible/);
  assert.deepEqual(errors, []);
  await close();
});

test('the share link (v2) carries the forces: a fresh page shows the same state', async () => {
  const { page, close } = await payloadPage(3);
  await type(page, 'forces.tolerance.force[0]', '1.5');
  const link = await page.evaluate(() => window.cdprApp.shareLink(false, false, false));
  log(`link: ${link.length} characters, ${link.slice(0, 16)}…`);
  assert.match(link, /^v2\./);
  const before = await page.evaluate(() => ({
    design: window.cdprApp.designJson(),
    text: document.getElementById('forces-text').textContent,
    wfw: document.getElementById('g-wfw').textContent,
  }));
  await close();
  const fresh = await open(env.browser, env.app.url + '#' + link);
  await settle(fresh.page);
  const after = await fresh.page.evaluate(() => ({
    design: window.cdprApp.designJson(),
    text: document.getElementById('forces-text').textContent,
    wfw: document.getElementById('g-wfw').textContent,
  }));
  assert.deepEqual(JSON.parse(after.design), JSON.parse(before.design));
  assert.equal(after.text, before.text);
  assert.equal(after.wfw, before.wfw);
  assert.ok(await fresh.page.isChecked('#forces-on'));
  assert.equal(await (await field(fresh.page, 'forces.tolerance.force[0]')).inputValue(), '1.5');
  assert.ok(await fresh.page.isVisible('#map-capacity_margin'));
  assert.deepEqual(fresh.errors, []);
  await fresh.close();
});

test('bad force input is marked at its field with what to change; forces off is the four maps', async () => {
  const { page, errors, close } = await payloadPage(5);
  const wfwBefore = await page.textContent('#g-wfw');
  const max = await type(page, 'forces.tension.max', '3');
  const msg = await fieldError(max);
  log(`max 3 N: ${msg}`);
  assert.ok(await max.evaluate((e) => e.classList.contains('invalid')));
  assert.match(msg, /max 3 N is not above min 5 N/);
  assert.equal(await page.textContent('#g-wfw'), wfwBefore, 'the maps keep the last valid design');
  await type(page, 'forces.tension.max', '60');
  const kg = await type(page, 'forces.payload', 'five');
  log(`payload "five": ${await fieldError(kg)}`);
  assert.match(await fieldError(kg), /not a number: type a mass in kilograms/);
  await type(page, 'forces.payload', '5');
  const tol = await type(page, 'forces.tolerance.force[1]', '-1');
  log(`tolerance -1: ${await fieldError(tol)}`);
  assert.ok(await tol.evaluate((e) => e.classList.contains('invalid')));
  await type(page, 'forces.tolerance.force[1]', '0');
  assert.equal(await page.$$eval('#forces-panel .invalid', (es) => es.length), 0);
  // per actuator: an entry of its own
  await page.check('#forces-per');
  await settle(page);
  const m = JSON.parse(await page.evaluate(() => window.cdprApp.designJson())).transmission.length;
  assert.equal(await page.$$eval('#forces-panel [data-field^="forces.tension.min["]', (es) => es.length), m);
  // off: the design has no forces section, the page is the four maps again
  await page.uncheck('#forces-on');
  await settle(page);
  const d = JSON.parse(await page.evaluate(() => window.cdprApp.designJson()));
  assert.equal(d.forces, undefined);
  for (const m of SIX.slice(4)) assert.ok(!(await page.isVisible(`#map-${m}`)), `#map-${m} still shown`);
  for (const m of SIX.slice(0, 4)) assert.ok(await page.isVisible(`#map-${m}`));
  assert.ok(!(await page.isVisible('#forces-pose')) && !(await page.isVisible('#g-wfw')));
  // and undo brings the forces back
  await page.click('#undo');
  await settle(page);
  assert.ok(await page.isVisible('#map-wrench_feasible'));
  assert.deepEqual(errors, []);
  await close();
});

test('performance (printed, not asserted): six maps at 256 x 256 recomputed and redrawn while dragging', async () => {
  const { page, close } = await payloadPage(5);
  for (const id of ['#ws-nx', '#ws-ny']) {
    await page.fill(id, '256');
    await page.press(id, 'Enter');
  }
  await settle(page);
  await page.$eval('#robot', (e) => e.scrollIntoView({ block: 'center' }));
  await settle(page);
  const box = await (await page.$('#robot')).boundingBox();
  const a = await page.evaluate(() => window.cdprApp.anchorPx(4));
  const [x0, y0] = [box.x + a[0], box.y + a[1]];
  const frames = [];
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  assert.equal(await page.evaluate(() => window.cdprApp.selected), 4, 'the drag grabbed anchor 5');
  const before = await page.evaluate(() => window.cdprApp.designJson());
  for (let k = 1; k <= 30; k++) {
    await page.mouse.move(x0 - k, y0 + k / 2);
    await settle(page);
    frames.push(await page.evaluate(() => window.cdprLastFrameMs));
  }
  await page.mouse.up();
  assert.notEqual(await page.evaluate(() => window.cdprApp.designJson()), before, 'the drag moved the anchor');
  log(
    `PERF payload, six maps 256x256 drag, recompute+redraw (cdprLastFrameMs) over ${frames.length} moves: ` +
      `median ${median(frames).toFixed(1)} ms, p90 ${percentile(frames, 0.9).toFixed(1)} ms (one 60 Hz frame: 16.7 ms)`,
  );
  log(`PERF   status: ${(await page.textContent('#status')).trim()}`);
  await close();
});

test('screenshot of the page with a force preset', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url + '?preset=payload3b');
  await settle(page);
  fs.mkdirSync(SHOTS, { recursive: true });
  const file = path.join(SHOTS, 'screenshot-forces.png');
  await page.screenshot({ path: file, fullPage: true });
  log(`saved ${file}`);
  assert.deepEqual(errors, []);
  await close();
});
