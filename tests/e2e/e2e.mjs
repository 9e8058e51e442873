// End-to-end test of the page: serves `dist/` (the output of `trunk build --release`) on a free
// localhost port, drives it in Debian's headless Chromium through playwright-core, and checks what
// a user would see. Run with `node --test tests/e2e/e2e.mjs` after `trunk build --release` and
// `cargo build` (the test calls the `cdpr` command for reference values; CDPR_BIN overrides its path).
//
// Every check prints what it saw. Timing figures are printed, never asserted.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { chromium } from 'playwright-core';
import { serveDir, serveHtml } from './server.mjs';

import { ROOT, DIST, CDPR_BIN, SHOTS, CHROMIUM, CHROMIUM_ARGS, canvasStats } from './common.mjs';
const PRESETS = ['fig3a', 'fig3b', 'fig4a', 'fig4b', 'rigid8p', 'rigid4x'];
const MAPS = ['dexterity', 'stiffness_index', 'stiffness_magnitude', 'wrench_closure'];
const READY_TIMEOUT = 30_000;

let browser;
let app; // { url, close }
let host; // a second origin for the embed check

const log = (...a) => console.log('   ', ...a);

before(async () => {
  assert.ok(fs.existsSync(path.join(DIST, 'index.html')), `${DIST}/index.html missing: run trunk build --release`);
  app = await serveDir(DIST);
  log(`serving ${DIST} at ${app.url}`);
  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  log(`chromium ${browser.version()}`);
});

after(async () => {
  await browser?.close();
  await app?.close();
  await host?.close();
});

// --- helpers -------------------------------------------------------------------------------

/** Opens the page in a fresh context; collects console errors and uncaught exceptions. */
async function open(url = app.url, { viewport = { width: 1400, height: 1000 }, context = null, ready = true } = {}) {
  const ctx = context ?? (await browser.newContext({ viewport, acceptDownloads: true }));
  const page = await ctx.newPage();
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.location().url.endsWith('/favicon.ico')) errors.push(`console.error: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', (r) => {
    // A missing favicon is the browser's own request, not the page's.
    if (r.status() >= 400 && !r.url().endsWith('/favicon.ico')) errors.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  await page.goto(url);
  if (ready) await waitReady(page);
  return { page, ctx, errors, close: () => (context ? page.close() : ctx.close()) };
}

async function waitReady(page) {
  await page.waitForFunction(() => window.cdprReady === true, null, { timeout: READY_TIMEOUT });
}

/** Waits until the page has finished any recompute caused by the last edit. */
async function settle(page) {
  await page.evaluate(
    () =>
      new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(resolve, 0)))),
  );
  await page.waitForFunction(() => window.cdprReady === true && !window.cdprBusy, null, { timeout: READY_TIMEOUT });
}

async function assertMapsDrawn(page, label) {
  for (const m of MAPS) {
    const s = await canvasStats(page, `#map-${m}`);
    assert.ok(!s.missing, `${label}: #map-${m} is missing`);
    log(`${label} #map-${m}: ${s.width}x${s.height}, ${s.colours} colours, ${(100 * s.nonBackground).toFixed(1)}% drawn`);
    // The wrench-closure map has two colours inside plus axes and colour bar; the others a ramp.
    const minColours = m === 'wrench_closure' ? 4 : 24;
    assert.ok(s.colours >= minColours, `${label}: #map-${m} looks blank (${s.colours} colours)`);
    assert.ok(s.nonBackground > 0.1, `${label}: #map-${m} looks blank (${(100 * s.nonBackground).toFixed(1)}% drawn)`);
  }
}

async function globals(page) {
  return page.evaluate(() => {
    const v = (id) => document.getElementById(id)?.textContent.trim();
    return { gdi: v('g-gdi'), gsi: v('g-gsi'), gsm: v('g-gsm'), wcw: v('g-wcw') };
  });
}

/** The design the page currently shows, as a design file (JSON text). */
async function designJson(page) {
  return page.evaluate(() => window.cdprApp.designJson());
}

/** Runs `cdpr eval -` on a design file and returns its global indices. */
function cdprEval(json, extra = []) {
  const out = execFileSync(CDPR_BIN, ['eval', '-', ...extra], { input: json, encoding: 'utf8' });
  return JSON.parse(out).global;
}

function fmt4(x) {
  return x === null || x === undefined || Number.isNaN(x) ? null : Number(x).toFixed(4);
}

/** Checks the page's global indices table against `cdpr eval` (with `extra` arguments, e.g.
 * `['--over', 'grid']`) for the page's own design. */
async function assertGlobalsMatchCli(page, label, extra = []) {
  const json = await designJson(page);
  const cli = cdprEval(json, extra);
  const shown = await globals(page);
  log(`${label}: page ${JSON.stringify(shown)}; cdpr eval gdi=${cli.gdi} gsi=${cli.gsi} gsm=${cli.gsm} wcw=${cli.wcw}`);
  for (const k of ['gdi', 'gsi', 'gsm', 'wcw']) {
    const want = cli[k];
    if (want === null || want === undefined) {
      assert.ok(!/^\d/.test(shown[k] ?? ''), `${label}: ${k} shown as ${shown[k]} but cdpr has none`);
      continue;
    }
    const got = Number(shown[k]);
    assert.ok(Number.isFinite(got), `${label}: #g-${k} shows ${shown[k]}`);
    // 4 decimals on the page; allow one unit in the last place for f32 maps and rounding.
    assert.ok(Math.abs(got - want) <= 1.5e-4, `${label}: ${k} ${got} on the page, ${fmt4(want)} from cdpr eval`);
  }
  return shown;
}

function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor((s.length - 1) / 2)];
}
function percentile(xs, p) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)];
}

// --- checks --------------------------------------------------------------------------------

test('page loads with no console errors and draws its first maps', async () => {
  const t0 = Date.now();
  const { page, errors, close } = await open();
  log(`ready after ${Date.now() - t0} ms (navigation to window.cdprReady)`);
  await assertMapsDrawn(page, 'initial');
  await settle(page);
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('every preset renders non-blank maps and the indices cdpr eval gives', async () => {
  const { page, errors, close } = await open();
  const options = await page.$$eval('#preset option', (os) => os.map((o) => o.value));
  log(`presets offered: ${options.join(', ')}`);
  for (const id of PRESETS) assert.ok(options.includes(id), `#preset lacks ${id}`);
  for (const id of PRESETS) {
    await page.selectOption('#preset', id);
    await settle(page);
    await assertMapsDrawn(page, id);
    await assertGlobalsMatchCli(page, id);
  }
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

/** The anchors table's number inputs, in table order. */
async function anchorInputs(page) {
  return page.$$('#anchors input');
}

test('editing an anchor changes the global indices to what cdpr eval gives', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const before = await globals(page);
  const input = (await anchorInputs(page))[0];
  assert.ok(input, '#anchors has no input');
  const old = Number(await input.inputValue());
  const value = (old + 0.1).toFixed(3);
  await input.fill(value);
  await input.press('Enter');
  await settle(page);
  log(`first anchor field ${old} -> ${value}`);
  const shown = await assertGlobalsMatchCli(page, 'edited anchor');
  assert.notDeepEqual(shown, before, 'the global indices did not change');
  assert.ok(JSON.parse(await designJson(page)).cables.some((c) => c.base.includes(Number(value))), 'design lacks the new value');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('the global indices average over the WCW or over the whole grid, as cdpr eval --over does', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig4a');
  await settle(page);
  const wcw = await assertGlobalsMatchCli(page, 'fig4a over the WCW');
  await page.selectOption('#average-over', 'grid');
  await settle(page);
  const grid = await assertGlobalsMatchCli(page, 'fig4a over the grid', ['--over', 'grid']);
  // Table 1's 0.68 is over the WCW; over the whole square the triangle's GDI is 0.73
  assert.notEqual(grid.gdi, wcw.gdi, 'switching the averaging set changed nothing');
  assert.equal(grid.wcw, wcw.wcw, 'the WCW ratio does not depend on the averaging set');
  await page.selectOption('#average-over', 'wcw');
  await settle(page);
  assert.deepEqual(await globals(page), wcw);
  assert.deepEqual(errors, [], 'console errors');
  await close();
});

test('toggling a C cell changes the global indices to what cdpr eval gives', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const before = await globals(page);
  const c0 = JSON.parse(await designJson(page)).transmission;
  // Switch on a cell that is off: that never empties a row or a column.
  let cell = null;
  for (let i = 0; i < c0.length && !cell; i++) {
    const j = c0[i].findIndex((x) => x === 0);
    if (j >= 0) cell = [i, j];
  }
  assert.ok(cell, 'no zero cell in C');
  const sel = `#transmission [data-actuator="${cell[0]}"][data-cable="${cell[1]}"]`;
  await page.click(sel);
  await settle(page);
  const c1 = JSON.parse(await designJson(page)).transmission;
  log(`C[${cell}] ${c0[cell[0]][cell[1]]} -> ${c1[cell[0]][cell[1]]}`);
  assert.notEqual(c1[cell[0]][cell[1]], 0, 'the cell did not switch on');
  const shown = await assertGlobalsMatchCli(page, 'toggled C cell');
  assert.notDeepEqual(shown, before, 'the global indices did not change');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

/** The `.field-error` message shown for an input (sibling, or linked by aria-describedby). */
async function fieldError(page, input) {
  return input.evaluate((el) => {
    const ids = (el.getAttribute('aria-describedby') || '').split(/\s+/).filter(Boolean);
    for (const id of ids) {
      const e = document.getElementById(id);
      if (e && e.classList.contains('field-error') && e.textContent.trim()) return e.textContent.trim();
    }
    for (let p = el.parentElement, depth = 0; p && depth < 3; p = p.parentElement, depth++) {
      const e = p.querySelector('.field-error');
      if (e && e.textContent.trim()) return e.textContent.trim();
    }
    return null;
  });
}

async function mapsSignature(page) {
  return page.evaluate((maps) => {
    const out = [];
    for (const m of maps) {
      const c = document.getElementById(`map-${m}`);
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let h = 0;
      for (let i = 0; i < d.length; i += 97) h = (h * 31 + d[i]) >>> 0;
      out.push(h);
    }
    return out.join(',');
  }, MAPS);
}

test('an invalid value is marked at its field with the message; the maps keep the last valid design', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const before = await globals(page);
  const maps0 = await mapsSignature(page);

  // Not a number in an anchor field.
  const input = (await anchorInputs(page))[0];
  const old = await input.inputValue();
  await input.fill('abc');
  await input.press('Enter');
  await settle(page);
  assert.equal(await input.inputValue(), 'abc', 'what the user typed was thrown away');
  assert.ok(await input.evaluate((e) => e.classList.contains('invalid')), 'the field lacks class invalid');
  assert.equal(await input.getAttribute('aria-invalid'), 'true');
  const msg = await fieldError(page, input);
  log(`anchor 'abc': ${msg}`);
  assert.ok(msg && msg.length > 10, 'no .field-error message');
  assert.deepEqual(await globals(page), before, 'the global indices changed on an invalid design');
  assert.equal(await mapsSignature(page), maps0, 'the maps changed on an invalid design');
  await assertMapsDrawn(page, 'after invalid anchor');

  // Typing the old value back makes the design valid again and clears the mark.
  await input.fill(old);
  await input.press('Enter');
  await settle(page);
  assert.ok(!(await input.evaluate((e) => e.classList.contains('invalid'))), 'the mark stays on a valid value');
  assert.deepEqual(await globals(page), before);

  // A grid over the cap: the message names the cap.
  const nx = await page.$('#ws-nx');
  await nx.fill('4096');
  await nx.press('Enter');
  await settle(page);
  const nxMsg = await fieldError(page, nx);
  log(`ws-nx 4096: ${nxMsg}`);
  assert.ok(await nx.evaluate((e) => e.classList.contains('invalid')), '#ws-nx lacks class invalid');
  assert.match(nxMsg ?? '', /2048/, 'the message does not say the cap');
  assert.deepEqual(await globals(page), before);
  await nx.fill('101');
  await nx.press('Enter');
  await settle(page);

  // "NaN" typed into a coordinate.
  await input.fill('NaN');
  await input.press('Enter');
  await settle(page);
  const nanMsg = await fieldError(page, input);
  log(`anchor 'NaN': ${nanMsg}`);
  assert.ok(await input.evaluate((e) => e.classList.contains('invalid')), 'NaN is not marked');
  assert.deepEqual(await globals(page), before);
  await input.fill(old);
  await input.press('Enter');
  await settle(page);

  // A column of C left empty: cable 8 is driven by actuator 3 alone in Fig. 3a.
  const cell = '#transmission [data-actuator="2"][data-cable="7"]';
  await page.click(cell);
  await settle(page);
  const cMsg = await page.evaluate(() =>
    [...document.querySelectorAll('.field-error')].map((e) => e.textContent.trim()).filter(Boolean).join(' | '),
  );
  log(`C column 8 emptied: ${cMsg}`);
  assert.match(cMsg, /cable 8/, 'the message does not name the cable left without an actuator');
  assert.ok(await page.$eval(cell, (e) => e.classList.contains('invalid') || e.closest('.invalid') !== null || document.querySelector('#transmission .invalid') !== null), 'C is not marked');
  assert.deepEqual(await globals(page), before, 'the maps changed on an empty C column');
  await page.click(cell);
  await settle(page);
  assert.deepEqual(await globals(page), before);
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

/**
 * Where an anchor is drawn on #robot, in page coordinates: the centre of the pixels that the
 * page's own hit test (`cdprApp.robotHit`, canvas pixels) says grab one, nearest to the point
 * that `pick` chooses among them (default: the top-left-most cluster).
 */
async function anchorPagePx(page, pick = 'first') {
  // an anchor off the viewport (the page scrolled to a field) would take no mouse event
  await page.$eval('#robot', (e) => e.scrollIntoView({ block: 'center' }));
  await settle(page);
  const box = await (await page.$('#robot')).boundingBox();
  const hit = await page.evaluate((how) => {
    const c = document.getElementById('robot');
    const hits = [];
    for (let y = 1; y < c.height; y += 2) for (let x = 1; x < c.width; x += 2) if (window.cdprApp.robotHit(x, y)) hits.push([x, y]);
    if (!hits.length) return null;
    // The cluster around the first hit (scan order) or the last.
    const seed = how === 'last' ? hits[hits.length - 1] : hits[0];
    const near = hits.filter(([x, y]) => Math.hypot(x - seed[0], y - seed[1]) < 16);
    const cx = near.reduce((a, p) => a + p[0], 0) / near.length;
    const cy = near.reduce((a, p) => a + p[1], 0) / near.length;
    const r = c.getBoundingClientRect();
    return { x: (cx * r.width) / c.width, y: (cy * r.height) / c.height, hits: hits.length };
  }, pick);
  assert.ok(hit, 'no pixel of #robot grabs an anchor (cdprApp.robotHit is false everywhere)');
  return { x: box.x + hit.x, y: box.y + hit.y };
}

/** Drags anchor `i` by (dx, dy) CSS px in `steps` moves; returns the page's frame times. */
async function dragAnchor(page, pick, dx, dy, steps) {
  const a = await anchorPagePx(page, pick);
  const frames = [];
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  for (let k = 1; k <= steps; k++) {
    await page.mouse.move(a.x + (dx * k) / steps, a.y + (dy * k) / steps);
    await settle(page);
    frames.push(await page.evaluate(() => window.cdprLastFrameMs));
  }
  await page.mouse.up();
  await settle(page);
  return frames;
}

async function anchorValues(page) {
  return page.$$eval('#anchors input', (is) => is.map((i) => i.value));
}

test('dragging an anchor moves it in the table and updates the indices', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const before = await globals(page);
  const v0 = await anchorValues(page);
  await dragAnchor(page, 'first', 25, 15, 5);
  const v1 = await anchorValues(page);
  const changed = v0.map((v, k) => (v !== v1[k] ? `${k}: ${v} -> ${v1[k]}` : null)).filter(Boolean);
  log(`anchors table after the drag: ${changed.join('; ')}`);
  assert.ok(changed.length > 0, 'the drag did not change the anchors table');
  const shown = await assertGlobalsMatchCli(page, 'dragged anchor');
  assert.notDeepEqual(shown, before, 'the global indices did not change');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('compare mode opens 3a vs 4a in one click with both rows and their ratios', async () => {
  const { page, errors, close } = await open();
  await page.click('#pair-fig5');
  await settle(page);
  const row = async (p) =>
    page.evaluate((pre) => ['name', 'gdi', 'gsi', 'gsm', 'wcw'].map((k) => document.getElementById(`${pre}-${k}`)?.textContent.trim()), p);
  const top = await row('g');
  const bottom = await row('g2');
  const ratio = await page.evaluate(() => ['gdi', 'gsi', 'gsm', 'wcw'].map((k) => document.getElementById(`gr-${k}`)?.textContent.trim()));
  log(`top    ${top.join(' | ')}`);
  log(`bottom ${bottom.join(' | ')}`);
  log(`ratio  ${ratio.join(' | ')}`);
  assert.match(top[0], /3a/, 'top row is not Fig. 3a');
  assert.match(bottom[0], /4a/, 'bottom row is not Fig. 4a');
  // Table 1 (E S = 1, over the wrench-closure poses): 3a 0.759/0.474/4.502/0.663, 4a 0.684/0.308/1.308/0.500.
  const want = [
    [0.759, 0.474, 4.502, 0.663],
    [0.684, 0.308, 1.308, 0.5],
  ];
  [top, bottom].forEach((r, k) =>
    want[k].forEach((v, i) => assert.ok(Math.abs(Number(r[i + 1]) - v) < 6e-4, `${r[0]}: ${r[i + 1]} vs Table 1 ${v}`)),
  );
  ratio.forEach((r, i) => {
    const expected = Number(top[i + 1]) / Number(bottom[i + 1]);
    assert.ok(Math.abs(Number(r) - expected) < 2e-3, `ratio ${r} vs ${expected.toFixed(4)}`);
  });
  // Both rows of maps are on screen and drawn.
  for (const m of MAPS) {
    for (const id of [`#map-${m}`, `#map2-${m}`]) {
      assert.ok(await page.isVisible(id), `${id} is not visible in compare mode`);
      const s = await canvasStats(page, id);
      assert.ok(s.colours >= (m === 'wrench_closure' ? 4 : 24) && s.nonBackground > 0.1, `${id} looks blank`);
    }
  }
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

async function setGrid(page, n) {
  for (const id of ['#ws-nx', '#ws-ny']) {
    await page.fill(id, String(n));
    await page.press(id, 'Enter');
  }
  await settle(page);
}

test('performance (printed, not asserted): first maps, drag frames at 256 and 512, wasm size', async () => {
  const wasm = fs.readdirSync(DIST).filter((f) => f.endsWith('.wasm'));
  for (const f of wasm) {
    const b = fs.readFileSync(path.join(DIST, f));
    log(`PERF wasm ${f}: ${(b.length / 1024).toFixed(0)} KiB raw, ${(zlib.gzipSync(b, { level: 9 }).length / 1024).toFixed(0)} KiB gzipped`);
  }
  const firsts = [];
  for (let k = 0; k < 3; k++) {
    const ctx = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
    // Notes the first animation frame at which the page says its maps are drawn
    // (performance.now() counts from the start of the navigation).
    await ctx.addInitScript(() => {
      const tick = () => {
        if (window.cdprReady === true) window.__e2eReadyAt = performance.now();
        else requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    const { page, close } = await open(app.url, { context: ctx });
    await page.waitForFunction(() => window.__e2eReadyAt !== undefined);
    firsts.push(await page.evaluate(() => window.__e2eReadyAt));
    await close();
    await ctx.close();
  }
  log(`PERF first maps on screen: ${firsts.map((x) => x.toFixed(0)).join(', ')} ms after navigation start (3 loads)`);
  const { page, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  for (const n of [256, 512]) {
    await setGrid(page, n);
    const frames = await dragAnchor(page, 'first', 30, 0, 30);
    log(
      `PERF fig3a ${n}x${n} drag, recompute+redraw (cdprLastFrameMs) over ${frames.length} moves: ` +
        `median ${median(frames).toFixed(1)} ms, p90 ${percentile(frames, 0.9).toFixed(1)} ms, max ${Math.max(...frames).toFixed(1)} ms`,
    );
    log(`PERF   status line after the drag: ${(await page.textContent('#status')).trim()}`);
  }
  await close();
});

test('screenshots at desktop and phone widths', async () => {
  fs.mkdirSync(SHOTS, { recursive: true });
  for (const [name, viewport] of [
    ['desktop', { width: 1400, height: 1000 }],
    ['phone', { width: 390, height: 844 }],
  ]) {
    const { page, close } = await open(app.url, { viewport });
    await settle(page);
    const file = path.join(SHOTS, `screenshot-${name}.png`);
    await page.screenshot({ path: file, fullPage: name === 'phone' });
    const width = await page.evaluate(() => document.documentElement.scrollWidth);
    log(`${file}: page scroll width ${width} px in a ${viewport.width} px viewport`);
    assert.ok(width <= viewport.width + 1, `the page scrolls sideways at ${viewport.width} px (${width} px wide)`);
    await close();
  }
});

/** Boxes (CSS px, page coordinates) of the elements `selectors` picks. */
async function boxes(page, selectors) {
  return page.evaluate((sels) => sels.map((s) => {
    const r = document.querySelector(s).getBoundingClientRect();
    return { s, x: Math.round(r.left), y: Math.round(r.top + window.scrollY), w: Math.round(r.width), h: Math.round(r.height) };
  }), selectors);
}

// The margins of a map panel around its plot (render::chart::MARGINS): 54 + 62 across, 30 + 40 down.
const PLOT = (b) => ({ w: b.w - 116, h: b.h - 70 });

test('desktop layout: the maps are the main thing, 2 x 2 with dexterity first; compare mode has a row of four per design', async () => {
  const { page, errors, close } = await open();
  await settle(page);
  const [a, b, c, d, robot] = await boxes(page, [...MAPS.map((m) => `#map-${m}`), '#robot']);
  log(`maps ${[a, b, c, d].map((m) => `${m.w}x${m.h} at (${m.x}, ${m.y})`).join(', ')}; robot view ${robot.w}x${robot.h}`);
  assert.ok(a.y === b.y && c.y === d.y && c.y > a.y + a.h && a.x < b.x && c.x < d.x, 'the four maps are not a 2 x 2 grid');
  assert.ok(a.x <= c.x + 1 && a.y < c.y, 'the dexterity map is not first (top left)');
  for (const m of [a, b, c, d]) assert.ok(PLOT(m).w >= 220 && PLOT(m).h >= 220, `a plot is ${PLOT(m).w}x${PLOT(m).h} px`);
  assert.ok(a.y < robot.y + robot.h + 120, 'the maps start far below the robot view');
  // The second row of maps is on the first screen (its plot at least).
  assert.ok(c.y + c.h - 40 <= 1000, `the second row of maps ends at ${c.y + c.h} px`);
  // The paper's pairs sit side by side.
  const [p5, p6] = await boxes(page, ['#pair-fig5', '#pair-fig6']);
  assert.equal(p6.y, p5.y, 'the Fig. 6 button wraps onto a line of its own');
  await page.click('#pair-fig6');
  await settle(page);
  const top = await boxes(page, MAPS.map((m) => `#map-${m}`));
  const bottom = await boxes(page, MAPS.map((m) => `#map2-${m}`));
  log(`compare: top row ${top.map((m) => `${m.w}x${m.h}`).join(' ')} at y ${top[0].y}; bottom row at y ${bottom[0].y}`);
  for (const row of [top, bottom]) {
    assert.ok(row.every((m) => m.y === row[0].y), 'a compared design\'s maps are not in one row');
    assert.ok(row.every((m, k) => k === 0 || m.x > row[k - 1].x), 'the maps of a row are out of order');
  }
  assert.ok(bottom[0].y > top[0].y + top[0].h, 'the compared design\'s row is not below');
  assert.ok(bottom[0].y + bottom[0].h <= 1000, `the two rows of maps do not fit the window (end at ${bottom[0].y + bottom[0].h} px)`);
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('phone layout: the compare select shows its text, and the explorer table fits without scrolling sideways', async () => {
  const { page, errors, close } = await open(app.url, { viewport: { width: 390, height: 844 } });
  await settle(page);
  const sel = await page.evaluate(() => {
    const s = document.getElementById('compare-with');
    const g = document.createElement('canvas').getContext('2d');
    g.font = getComputedStyle(s).font;
    return { text: s.selectedOptions[0].textContent, need: Math.ceil(g.measureText(s.selectedOptions[0].textContent).width), width: s.clientWidth };
  });
  log(`compare select ${sel.width} px wide for "${sel.text}" (${sel.need} px of text)`);
  assert.ok(sel.need + 24 <= sel.width, `the compare select cuts its text: ${sel.need} px of text in ${sel.width} px`);
  await page.fill('#ex-actuators', '3');
  await page.selectOption('#ex-grid', '32');
  await page.click('#ex-start');
  await page.waitForFunction(() => /candidates in/.test(document.getElementById('ex-status').textContent), null, { timeout: 60_000 });
  const t = await page.evaluate(() => {
    const table = document.getElementById('ex-table');
    const wcw = table.tHead.rows[0].cells[5].getBoundingClientRect();
    const wrap = table.parentElement.getBoundingClientRect();
    return { table: table.scrollWidth, wrap: table.parentElement.clientWidth, wcwRight: wcw.right, wrapRight: wrap.right, page: document.documentElement.scrollWidth };
  });
  log(`explorer table ${t.table} px in a ${t.wrap} px box; WCW column ends at ${t.wcwRight.toFixed(0)} of ${t.wrapRight.toFixed(0)}; page ${t.page} px wide`);
  assert.ok(t.table <= t.wrap + 1, 'the explorer table scrolls sideways on a phone');
  assert.ok(t.wcwRight <= t.wrapRight + 1, 'the WCW column is clipped');
  assert.ok(t.page <= 391, 'the page scrolls sideways');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

/** Sets the text of the anchors table's input `k` as a user would, committing with Enter. */
async function typeAnchor(page, k, value) {
  const input = (await anchorInputs(page))[k];
  await input.fill(String(value));
  await input.press('Enter');
  await settle(page);
  return input;
}

test('undo and redo of design edits (buttons and Ctrl+Z / Ctrl+Shift+Z)', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const v0 = (await anchorValues(page))[0];
  const g0 = await globals(page);
  await typeAnchor(page, 0, '0.2');
  const g1 = await globals(page);
  await typeAnchor(page, 2, '0.05');
  const g2 = await globals(page);
  assert.notDeepEqual(g1, g0);
  assert.notDeepEqual(g2, g1);
  await page.evaluate(() => document.activeElement?.blur());

  await page.click('#undo');
  await settle(page);
  assert.equal((await anchorValues(page))[2], '0', 'undo did not restore the second edit');
  assert.deepEqual(await globals(page), g1);
  await page.keyboard.press('Control+z');
  await settle(page);
  const afterTwo = await anchorValues(page);
  log(`after two undos: first anchor ${afterTwo[0]} (was ${v0}); indices ${JSON.stringify(await globals(page))}`);
  assert.equal(afterTwo[0], v0, 'Ctrl+Z did not restore the first edit');
  assert.deepEqual(await globals(page), g0);

  await page.keyboard.press('Control+Shift+Z');
  await settle(page);
  assert.equal((await anchorValues(page))[0], '0.2', 'Ctrl+Shift+Z did not redo');
  assert.deepEqual(await globals(page), g1);
  await page.click('#redo');
  await settle(page);
  assert.equal((await anchorValues(page))[2], '0.05', 'the redo button did not redo');
  assert.deepEqual(await globals(page), g2);
  assert.ok(await page.isDisabled('#redo'), 'redo is still enabled at the newest state');
  await assertGlobalsMatchCli(page, 'after undo/redo');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('reload restores the autosaved design, including what was typed but not yet valid', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const first = await open(app.url, { context: ctx });
  const page = first.page;
  await page.selectOption('#preset', 'fig4a');
  await settle(page);
  await typeAnchor(page, 0, '0.125');
  const g = await globals(page);
  const design = await designJson(page);
  await typeAnchor(page, 1, '1..5'); // not a number: kept as typed, marked
  await page.waitForTimeout(700); // the page saves 300 ms after the last edit
  await first.close();

  const again = await open(app.url, { context: ctx });
  const p2 = again.page;
  const values = await anchorValues(p2);
  log(`after reload: anchors ${values.slice(0, 4).join(', ')}; indices ${JSON.stringify(await globals(p2))}`);
  log(`notice: ${await p2.textContent('#notice')}`);
  assert.equal(values[0], '0.125');
  assert.equal(values[1], '1..5', 'the invalid text typed was lost');
  const field = (await anchorInputs(p2))[1];
  assert.ok(await field.evaluate((e) => e.classList.contains('invalid')), 'the restored invalid field is not marked');
  assert.deepEqual(await globals(p2), g, 'the maps are not of the last valid design');
  assert.equal(await designJson(p2), design);
  assert.deepEqual(again.errors, [], `console errors:\n${again.errors.join('\n')}`);
  await again.close();
  await ctx.close();
});

test('exports (design JSON, CSV, SVG, PNG) download, and the design file re-imports', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3b');
  await settle(page);
  await typeAnchor(page, 0, '0.05');
  const want = await designJson(page);
  const g = await globals(page);

  const grab = async (id) => {
    await page.click('#export-menu summary');
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(`#${id}`)]);
    const file = await d.path();
    return { name: d.suggestedFilename(), file, body: fs.readFileSync(file) };
  };

  const json = await grab('export-json');
  log(`${json.name}: ${json.body.length} bytes`);
  assert.match(json.name, /\.json$/);
  assert.deepEqual(JSON.parse(json.body.toString()), JSON.parse(want));

  const csv = await grab('export-csv');
  const lines = csv.body.toString().trim().split('\n');
  const d = JSON.parse(want);
  log(`${csv.name}: ${lines.length} lines, header ${lines[0]}`);
  assert.equal(lines[0], 'x,y,dexterity,stiffness_index,stiffness_magnitude,wrench_closure');
  assert.equal(lines.length, 1 + d.workspace.nx * d.workspace.ny);
  // The CSV holds the maps `cdpr eval --maps` computes for the same design.
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['eval', '-', '--maps'], { input: want, encoding: 'utf8', maxBuffer: 1 << 28 }));
  let compared = 0;
  for (let p = 0; p < lines.length - 1; p += 97) {
    const [x, y, dex, si, , wc] = lines[p + 1].split(',');
    assert.ok(Math.abs(Number(x) - (d.workspace.x[0] + ((p % d.workspace.nx) + 0.5) * ((d.workspace.x[1] - d.workspace.x[0]) / d.workspace.nx))) < 1e-9, `x of row ${p}`);
    const want = cli.maps.dexterity[p];
    if (want === null) assert.equal(dex, '');
    else assert.ok(Math.abs(Number(dex) - want) < 1e-6, `dexterity at ${x},${y}: ${dex} vs ${want}`);
    const wsi = cli.maps.stiffness_index[p];
    if (wsi !== null) assert.ok(Math.abs(Number(si) - wsi) < 1e-6);
    assert.equal(Number(wc), cli.maps.wrench_closure[p]);
    compared++;
  }
  log(`CSV rows compared with cdpr eval --maps: ${compared}`);

  const svg = await grab('export-figure-svg');
  log(`${svg.name}: ${svg.body.length} bytes`);
  assert.match(svg.body.toString().slice(0, 400), /<svg/);
  const png = await grab('export-figure-png');
  log(`${png.name}: ${png.body.length} bytes`);
  assert.deepEqual([...png.body.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);

  // Another design, then the exported file back in through the file picker.
  await page.selectOption('#preset', 'fig4a');
  await settle(page);
  assert.notEqual(await designJson(page), want);
  await page.setInputFiles('#import-file', json.file);
  await settle(page);
  assert.equal(await designJson(page), want, 'the imported design differs from the exported one');
  assert.deepEqual(await globals(page), g);
  assert.equal((await anchorValues(page))[0], '0.05');

  // A bad file: its message is shown and the design stays.
  const bad = JSON.parse(want);
  bad.workspace.nx = 0;
  const badFile = path.join(fs.mkdtempSync(path.join(process.env.TMPDIR || '/tmp', 'cdpr-e2e-')), 'bad.json');
  fs.writeFileSync(badFile, JSON.stringify(bad));
  await page.setInputFiles('#import-file', badFile);
  await settle(page);
  const shown = await page.evaluate(() =>
    [...document.querySelectorAll('.field-error, #notice')].map((e) => e.textContent.trim()).filter(Boolean).join(' | '),
  );
  log(`bad file: ${shown}`);
  assert.match(shown, /nx|cells/, 'the bad file gives no message about workspace.nx');
  assert.deepEqual(await globals(page), g, 'the maps changed on a bad file');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

/** The link the Copy link button gives (from the clipboard; the address bar as a fallback). */
async function copiedLink(page) {
  await page.evaluate(() => navigator.clipboard.writeText(''));
  await page.click('#copy-link');
  await settle(page);
  let link = '';
  for (let k = 0; k < 20 && !link; k++) {
    link = await page.evaluate(() => navigator.clipboard.readText());
    if (!link) await page.waitForTimeout(50);
  }
  if (!link) link = await page.evaluate(() => (location.hash.startsWith('#v') ? location.href : ''));
  return link;
}

async function linkContext() {
  const ctx = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  await ctx.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: app.url.replace(/\/$/, '') });
  return ctx;
}

test('in compare mode the exported SVG figure holds both designs, a row each, with the ratios', async () => {
  const { page, errors, close } = await open();
  await page.click('#pair-fig5');
  await settle(page);
  await page.click('#export-menu summary');
  const [d] = await Promise.all([page.waitForEvent('download'), page.click('#export-figure-svg')]);
  const svg = fs.readFileSync(await d.path()).toString();
  log(`${d.suggestedFilename()}: ${svg.length} bytes`);
  assert.match(svg.slice(0, 400), /<svg/);
  for (const name of ['Parallelogram, 3 actuators (Fig. 3a)', 'Traditional, 3 actuators (Fig. 4a)']) {
    assert.ok(svg.includes(name), `the SVG figure lacks the row of ${name}`);
  }
  // both rows carry their heatmaps: four images each
  const images = (svg.match(/<image/g) || []).length;
  assert.ok(images >= 8, `${images} heatmap images in the compare figure`);
  assert.deepEqual(errors, [], 'console errors');
  await close();
});

test('a share link restores the design and the view; cdpr link makes the same kind of link', async () => {
  // The page's own link: an edited design in compare mode.
  const ctx = await linkContext();
  const a = await open(app.url, { context: ctx });
  await a.page.click('#pair-fig6');
  await settle(a.page);
  await typeAnchor(a.page, 0, '0.04');
  // A pose picked on a map is part of the view the link carries.
  const mbox = await (await a.page.$('#map-dexterity')).boundingBox();
  await a.page.mouse.click(mbox.x + mbox.width * 0.4, mbox.y + mbox.height * 0.5);
  await settle(a.page);
  const want = await designJson(a.page);
  const g = await globals(a.page);
  const partner = await a.page.evaluate(() => document.getElementById('g2-name').textContent);
  const link = await copiedLink(a.page);
  log(`page link (${link.length - app.url.length} characters after the address): ${link.slice(0, 100)}...`);
  assert.ok(link.startsWith(app.url) && /#v\d+\./.test(link), `not a share link: ${link}`);
  await a.close();
  await ctx.close();

  const state = JSON.parse(execFileSync(CDPR_BIN, ['unlink', link, '--state'], { encoding: 'utf8' }));
  log(`cdpr unlink --state: view ${JSON.stringify(state.view)}`);
  assert.ok(state.view.pose, 'the link carries no pose');
  assert.ok(state.view.compare, 'the link carries no compare partner');

  const ctx2 = await linkContext(); // a fresh browser profile: nothing autosaved
  const b = await open(link, { context: ctx2 });
  assert.equal(await designJson(b.page), want, 'the link did not restore the design');
  assert.deepEqual(await globals(b.page), g);
  assert.ok(await b.page.evaluate(() => window.cdprApp.comparing), 'the link did not restore compare mode');
  assert.equal(await b.page.evaluate(() => document.getElementById('g2-name').textContent), partner);
  // The restored page's own link holds the same state: design, maps, partner, pose, phi.
  const again = JSON.parse(execFileSync(CDPR_BIN, ['unlink', await copiedLink(b.page), '--state'], { encoding: 'utf8' }));
  assert.deepEqual(again, state, 'the restored page links to a different state');
  assert.deepEqual(b.errors, [], `console errors:\n${b.errors.join('\n')}`);
  await b.close();
  await ctx2.close();

  // cdpr link: the paper's presets stay short; the page opens what the command encodes.
  for (const id of ['fig3a', 'fig3b', 'fig4a', 'fig4b']) {
    const design = execFileSync(CDPR_BIN, ['preset', id], { encoding: 'utf8' });
    const frag = execFileSync(CDPR_BIN, ['link', '-'], { input: design, encoding: 'utf8' }).trim();
    log(`cdpr link ${id}: ${frag.length} characters`);
    assert.ok(frag.length < 300, `${id}: a ${frag.length}-character link`);
  }
  const d = JSON.parse(execFileSync(CDPR_BIN, ['preset', 'rigid8p'], { encoding: 'utf8' }));
  d.name = 'From a script <b>not bold</b><img src=x onerror="window.__pwned=1">';
  d.cables[3].base = [1.25, 0.875];
  const frag = execFileSync(CDPR_BIN, ['link', '-'], { input: JSON.stringify(d), encoding: 'utf8' }).trim();
  const c = await open(app.url + frag);
  const got = JSON.parse(await designJson(c.page));
  assert.deepEqual(got, JSON.parse(execFileSync(CDPR_BIN, ['unlink', frag], { encoding: 'utf8' })));
  assert.equal(got.name, d.name);
  assert.deepEqual(got.cables[3].base, [1.25, 0.875]);
  // The name is shown as text, never as markup.
  assert.equal(await c.page.textContent('#design-name'), d.name);
  assert.equal(await c.page.$$eval('#design-name b, #design-name img, #g-name img', (bs) => bs.length), 0);
  assert.equal(await c.page.evaluate(() => window.__pwned), undefined, 'markup in a link ran script');
  // A strict Content-Security-Policy: no inline script, no eval.
  const csp = await c.page.$eval('meta[http-equiv="Content-Security-Policy"]', (m) => m.content);
  const scriptSrc = /script-src ([^;]*)/.exec(csp)?.[1] ?? '';
  log(`CSP script-src: ${scriptSrc}`);
  assert.ok(scriptSrc && !/unsafe-inline|unsafe-eval(?!-)/.test(scriptSrc.replace('wasm-unsafe-eval', '')), `script-src allows inline script: ${scriptSrc}`);
  await assertGlobalsMatchCli(c.page, 'opened from cdpr link');
  assert.deepEqual(c.errors, [], `console errors:\n${c.errors.join('\n')}`);
  await c.close();
});

test('a bad link shows its message and keeps the autosaved design', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const a = await open(app.url, { context: ctx });
  await a.page.selectOption('#preset', 'fig4b');
  await settle(a.page);
  await typeAnchor(a.page, 0, '0.03');
  const saved = await designJson(a.page);
  await a.page.waitForTimeout(700);
  await a.close();
  const b = await open(`${app.url}#v1.AAAA-not-a-design`, { context: ctx });
  const notice = (await b.page.textContent('#notice')).trim();
  log(`bad link: ${notice}`);
  assert.match(notice, /link/i, 'no message about the bad link');
  assert.equal(await designJson(b.page), saved, 'the autosaved design was lost');
  assert.deepEqual(b.errors, [], `console errors:\n${b.errors.join('\n')}`);
  await b.close();
  await ctx.close();
});

test('embed mode inside an iframe on a page of another origin', async () => {
  const ctx = await linkContext();
  const a = await open(app.url, { context: ctx });
  await a.page.selectOption('#preset', 'fig4a');
  await settle(a.page);
  const want = await designJson(a.page);
  await a.page.click('#embed');
  await a.page.waitForSelector('#embed-code', { state: 'visible', timeout: 5000 });
  const snippet = await a.page.inputValue('#embed-code');
  log(`embed snippet: ${snippet.slice(0, 160)}...`);
  assert.match(snippet, /^<iframe\b[^>]*\bsrc="[^"]+"[^>]*><\/iframe>$/s, 'not an iframe snippet');
  await a.close();
  await ctx.close();

  host = await serveHtml(`<!doctype html><html><head><meta charset="utf-8"><title>A course page</title></head>
<body><h1>Lecture 7: cable robots</h1><p>Try moving the platform:</p>${snippet}</body></html>`);
  assert.notEqual(new URL(host.url).origin, new URL(app.url).origin);
  const { page, errors, close } = await open(host.url, { ready: false });
  const el = await page.waitForSelector('iframe');
  const frame = await el.contentFrame();
  await frame.waitForFunction(() => window.cdprReady === true, null, { timeout: READY_TIMEOUT });
  log(`iframe ${new URL(frame.url()).origin} inside ${new URL(host.url).origin}`);
  assert.equal(await frame.evaluate(() => window.cdprApp.designJson()), want);
  // The maps and the robot view, drawn; no editors (read-only by default).
  assert.ok(await frame.isVisible('#robot'), 'no robot view in the embed');
  for (const m of MAPS) {
    if (!(await frame.isVisible(`#map-${m}`))) continue;
    const s = await canvasStats(frame, `#map-${m}`);
    log(`embed #map-${m}: ${s.width}x${s.height}, ${s.colours} colours`);
    assert.ok(s.colours >= 4 && s.nonBackground > 0.1, `embed #map-${m} looks blank`);
  }
  assert.ok(await frame.isVisible('#map-dexterity'), 'no dexterity map in the embed');
  assert.ok(!(await frame.isVisible('#anchors')), 'the embed shows the anchors editor');
  assert.ok(!(await frame.isVisible('#transmission')), 'the embed shows the C editor');
  // Read-only: dragging where an anchor is drawn leaves the design as it was.
  const hits = await frame.evaluate(() => {
    const c = document.getElementById('robot');
    for (let y = 1; y < c.height; y += 2) for (let x = 1; x < c.width; x += 2) if (window.cdprApp.robotHit(x, y)) return true;
    return false;
  });
  if (hits) {
    const a = await anchorPagePx(frame, 'first');
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move(a.x + 30, a.y + 20, { steps: 4 });
    await page.mouse.up();
    await settle(frame);
  }
  log(`embed: anchors ${hits ? 'drawn as draggable; dragged one' : 'not draggable'}`);
  assert.equal(await frame.evaluate(() => window.cdprApp.designJson()), want, 'the read-only embed let a drag change the design');
  // Sized to its frame: no scrolling sideways inside the iframe.
  const [sw, cw] = await frame.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]);
  log(`embed document ${sw} px wide in a ${cw} px frame`);
  assert.ok(sw <= cw + 1, 'the embed scrolls sideways in its frame');
  // It fills its frame: the maps, sized from the frame's height as well as its width, reach
  // down to near its bottom, and the frame needs no scrolling.
  const fill = await frame.evaluate(() => {
    const maps = [...document.querySelectorAll('.map')].filter((f) => f.offsetParent !== null);
    const d = document.getElementById('map-dexterity').getBoundingClientRect();
    return {
      bottom: Math.max(...maps.map((f) => f.getBoundingClientRect().bottom)),
      height: document.documentElement.clientHeight,
      scroll: document.documentElement.scrollHeight,
      plot: [Math.round(d.width - 116), Math.round(d.height - 70)],
    };
  });
  log(`embed: maps end at ${fill.bottom.toFixed(0)} px of a ${fill.height} px frame (document ${fill.scroll} px); dexterity plot ${fill.plot.join('x')} px`);
  assert.ok(fill.scroll <= fill.height + 1, 'the embed scrolls in its frame');
  assert.ok(fill.bottom >= 0.85 * fill.height, `the maps leave ${(fill.height - fill.bottom).toFixed(0)} px empty at the bottom of the frame`);
  assert.ok(Math.min(...fill.plot) >= 200, `the embed's plots are small (${fill.plot.join('x')} px)`);
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('hovering a map reads the local indices cdpr pose gives; clicking moves the platform; keys move an anchor', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const d = JSON.parse(await designJson(page));
  const w = d.workspace;
  const cellCentre = (x, y) => {
    const i = Math.floor(((x - w.x[0]) / (w.x[1] - w.x[0])) * w.nx);
    const j = Math.floor(((y - w.y[0]) / (w.y[1] - w.y[0])) * w.ny);
    return [i, j, w.x[0] + ((i + 0.5) * (w.x[1] - w.x[0])) / w.nx, w.y[0] + ((j + 0.5) * (w.y[1] - w.y[0])) / w.ny];
  };
  const box = await (await page.$('#map-dexterity')).boundingBox();
  let compared = 0;
  for (const [fx, fy] of [[0.35, 0.4], [0.5, 0.55], [0.62, 0.3], [0.45, 0.7], [0.3, 0.6]]) {
    await page.mouse.move(box.x + box.width * fx, box.y + box.height * fy);
    await settle(page);
    const text = await page.textContent('#hover');
    const m = /x = (-?[\d.]+) m, y = (-?[\d.]+) m · 1\/κ\(J\) = ([\d.]+|undefined) · 1\/κ\(K\) = ([\d.]+|undefined) · M = ([\d.]+)/.exec(text);
    assert.ok(m, `hover text not understood: ${text}`);
    const [x, y] = [Number(m[1]), Number(m[2])];
    // The pose is shown to the millimetre: use it only when the whole millimetre is in one cell.
    const a = cellCentre(x - 0.0005, y - 0.0005);
    const b = cellCentre(x + 0.0005, y + 0.0005);
    if (a[0] !== b[0] || a[1] !== b[1]) continue;
    const pose = JSON.parse(execFileSync(CDPR_BIN, ['pose', '-', String(a[2]), String(a[3])], { input: JSON.stringify(d), encoding: 'utf8' }));
    log(`hover ${text}`);
    log(`  cdpr pose at the cell centre (${a[2].toFixed(4)}, ${a[3].toFixed(4)}): 1/κ(J) ${pose.dexterity?.toFixed(3)}, 1/κ(K) ${pose.stiffness_index?.toFixed(3)}, M ${pose.stiffness_magnitude?.toFixed(3)}`);
    for (const [shown, want] of [[m[3], pose.dexterity], [m[4], pose.stiffness_index], [m[5], pose.stiffness_magnitude]]) {
      assert.ok(Math.abs(Number(shown) - want) <= 1.5e-3, `hover shows ${shown}, cdpr pose ${want}`);
    }
    compared++;
  }
  assert.ok(compared >= 2, `only ${compared} hover readouts could be compared`);

  const robot0 = await page.evaluate(() => document.getElementById('robot').toDataURL());
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.35);
  await settle(page);
  const robot1 = await page.evaluate(() => document.getElementById('robot').toDataURL());
  assert.notEqual(robot1, robot0, 'clicking a map did not move the platform in the robot view');

  // Keyboard: pick the first anchor and move it 1 cm right.
  const v0 = await anchorValues(page);
  await page.focus('#robot');
  await page.keyboard.press('n');
  await page.keyboard.press('ArrowRight');
  await settle(page);
  // a key-move previews until its pause (150 ms), then the whole grid and its globals
  await page.waitForFunction(() => !window.cdprPreview && !window.cdprBusy, null, { timeout: READY_TIMEOUT });
  const v1 = await anchorValues(page);
  log(`keys n, ArrowRight: cable 1 base x ${v0[0]} -> ${v1[0]}`);
  assert.ok(Math.abs(Number(v1[0]) - Number(v0[0]) - 0.01) < 1e-9, 'the arrow key did not move the anchor 1 cm');
  await assertGlobalsMatchCli(page, 'after the arrow key');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('the orientation slider of a rigid platform, and adding and removing cables and actuators', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'rigid8p');
  await settle(page);
  const g0 = await globals(page);
  assert.ok(await page.isVisible('#ws-phi'), 'no phi slider for a rigid platform');
  await page.$eval('#ws-phi', (e) => {
    e.value = '20';
    e.dispatchEvent(new Event('input', { bubbles: true }));
    e.dispatchEvent(new Event('change', { bubbles: true }));
  });
  await settle(page);
  const phi = JSON.parse(await designJson(page)).workspace.phi;
  log(`phi slider 20° -> design phi ${phi} rad`);
  assert.ok(Math.abs(phi - (20 * Math.PI) / 180) < 1e-9);
  const g1 = await assertGlobalsMatchCli(page, 'rigid8p at 20°');
  assert.notDeepEqual(g1, g0);

  await page.selectOption('#preset', 'fig4a');
  await settle(page);
  const base = await globals(page);
  const k0 = JSON.parse(await designJson(page)).cables.length;
  const m0 = JSON.parse(await designJson(page)).transmission.length;
  await page.click('#add-cable');
  await settle(page);
  const rows = await page.$$eval('#anchors tbody tr', (t) => t.length);
  log(`+ cable: ${rows} rows; problems ${JSON.stringify(await page.evaluate(() => window.cdprApp.problems()))}`);
  assert.equal(rows, k0 + 1);
  await page.click('#add-actuator');
  await settle(page);
  const cells = await page.$$eval(`#transmission [data-actuator="${m0}"]`, (c) => c.length);
  assert.equal(cells, k0 + 1, 'the new actuator has no row of cells');
  // Let the new actuator drive the new cable: a valid design with one more cable.
  await page.click(`#transmission [data-actuator="${m0}"][data-cable="${k0}"]`);
  await settle(page);
  const d = JSON.parse(await designJson(page));
  log(`new design: ${d.cables.length} cables, ${d.transmission.length} actuators`);
  assert.equal(d.cables.length, k0 + 1);
  assert.equal(d.transmission.length, m0 + 1);
  await assertGlobalsMatchCli(page, 'one cable and one actuator more');
  // And back.
  await page.click(`#transmission [data-remove-actuator="${m0}"]`);
  await page.click(`#anchors [data-remove-cable="${k0}"]`);
  await settle(page);
  assert.deepEqual(await globals(page), base, 'removing them did not give the design back');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('the design explorer ranks the candidates cdpr explore ranks, and opens one', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const design = await designJson(page);
  await page.waitForSelector('#ex-start');
  // Before a run the plot is a short note, not an empty box.
  assert.match((await page.textContent('#ex-placeholder')).trim(), /^Run the explorer to plot the candidates/);
  assert.ok(await page.isVisible('#ex-placeholder'), 'no note where the scatter plot goes');
  assert.ok(!(await page.isVisible('#ex-scatter')), 'an empty scatter box before any run');
  await page.fill('#ex-actuators', '3');
  await page.selectOption('#ex-grid', '64');
  await page.fill('#ex-top', '20');
  const t0 = Date.now();
  await page.click('#ex-start');
  await page.waitForFunction(() => /candidates in/.test(document.getElementById('ex-status').textContent), null, { timeout: 120_000 });
  log(`explorer: ${(await page.textContent('#ex-status')).trim()} (${Date.now() - t0} ms from the click)`);
  assert.ok(await page.isVisible('#ex-scatter'), 'no scatter plot after the run');
  assert.ok(!(await page.isVisible('#ex-placeholder')), 'the note still stands in for the scatter plot after the run');
  const rows = await page.$$eval('#ex-rows tr', (trs) => trs.map((tr) => [...tr.cells].slice(2, 6).map((td) => Number(td.textContent))));
  const distinct = await page.isChecked('#ex-distinct');
  const args = ['explore', '-', '--actuators', '3', '--nx', '64', '--ny', '64', '--top', '20', ...(distinct ? ['--distinct'] : [])];
  const cli = JSON.parse(execFileSync(CDPR_BIN, args, { input: design, encoding: 'utf8' }));
  log(`rows: ${rows.length}; best on the page ${rows[0]?.join(' / ')}; best from cdpr ${args.join(' ')}: ${[cli[0].global.gdi, cli[0].global.gsi, cli[0].global.gsm, cli[0].global.wcw].map((v) => v.toFixed(4)).join(' / ')}`);
  assert.equal(rows.length, cli.length, 'a different number of rows');
  rows.forEach((r, k) => {
    assert.ok(Math.abs(r[0] - cli[k].global.gdi) < 6e-5, `row ${k + 1}: GDI ${r[0]} vs ${cli[k].global.gdi}`);
    assert.ok(Math.abs(r[3] - cli[k].global.wcw) < 6e-4, `row ${k + 1}: WCW ${r[3]} vs ${cli[k].global.wcw}`);
  });
  // Open the best candidate: it becomes the edited design; its indices are what cdpr eval gives.
  await page.click('#ex-rows tr:first-child button[data-action="open"]');
  await settle(page);
  const opened = JSON.parse(await designJson(page));
  log(`opened C = ${JSON.stringify(opened.transmission)}, grid ${opened.workspace.nx} x ${opened.workspace.ny}`);
  assert.equal(opened.transmission.length, 3);
  // Only C changes: the candidate keeps the user's workspace grid, not the run's 64 x 64.
  const w0 = JSON.parse(design).workspace;
  assert.deepEqual(opened.workspace, w0, 'opening a candidate replaced the workspace or its grid');
  assert.deepEqual(opened.cables, JSON.parse(design).cables, 'opening a candidate changed the cables');
  await assertGlobalsMatchCli(page, 'opened candidate');
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});

test('cancelling a big explore run leaves the page usable, and the page answers during the run', async () => {
  const { page, errors, close } = await open();
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  // A run long enough to cancel mid-way: m = 4 with cables left out on the design's grid, 201 x 201.
  await setGrid(page, 201);
  const design = await designJson(page);
  const total = JSON.parse(
    execFileSync(CDPR_BIN, ['explore', '-', '--actuators', '4', '--allow-unused', '--count'], { input: design, encoding: 'utf8' }),
  ).candidates;
  await page.waitForSelector('#ex-start');
  await page.fill('#ex-actuators', '4');
  await page.selectOption('#ex-grid', '0');
  await page.check('#ex-unused');
  // Before the run the panel shows the count cdpr counts.
  const countText = `${total.toLocaleString('en-US')} candidates`;
  await page.waitForFunction((t) => document.getElementById('ex-count').textContent === t, countText, { timeout: 5000 });
  // A run asks first when its estimate (timed on a small sample) is over 3 s: Cancel starts nothing,
  // Start starts it. Forced here (askAbove: 0) so that both answers are checked on any machine.
  const asked = page.evaluate(() => window.cdprExplore.run({ ask: true, askAbove: 0 }));
  await page.waitForSelector('#ex-confirm:not([hidden])', { timeout: 30_000 });
  const question = (await page.textContent('#ex-confirm-text')).trim();
  log(`asked: ${question}; estimate ${JSON.stringify(await page.evaluate(() => window.cdprExploreEstimate))}`);
  assert.match(question, new RegExp(`^This run has ${total.toLocaleString('en-US')} candidates, about [\\d.]+ (s|min):$`));
  assert.equal(await page.evaluate(() => window.cdprExploreEstimate.count), total, 'the estimate counts other candidates');
  await page.click('#ex-confirm-cancel');
  assert.deepEqual(await asked, { cancelled: true, started: false, count: total });
  assert.equal(await page.evaluate(() => window.cdprExplore.busy), false, 'Cancel in the question started the run');
  assert.ok(!(await page.isVisible('#ex-confirm')), 'the question stays after Cancel');
  // The button asks only above 3 s: whether it asks follows the estimate.
  await page.evaluate(() => (window.cdprExploreEstimate = null));
  await page.click('#ex-start');
  await page.waitForFunction(() => window.cdprExploreEstimate, null, { timeout: 30_000 });
  const est = await page.evaluate(() => window.cdprExploreEstimate);
  if (est.seconds > 3) {
    await page.waitForSelector('#ex-confirm:not([hidden])', { timeout: 5000 });
    await page.click('#ex-confirm-start');
  } else {
    assert.ok(!(await page.isVisible('#ex-confirm')), `asked for a run estimated at ${est.seconds} s`);
  }
  log(`Explore button: estimate ${est.seconds.toFixed(1)} s from ${est.candidates} candidates in ${est.ms.toFixed(0)} ms, ${est.seconds > 3 ? 'asked, then Start' : 'started without asking'}`);
  await page.waitForFunction(() => window.cdprExplore.busy && window.cdprExplore.received > 0, null, { timeout: 60_000 });
  const status0 = (await page.textContent('#ex-status')).trim();
  log(`running: ${status0} (cdpr explore --count: ${total})`);
  assert.match(status0, new RegExp(`of ${total.toLocaleString('en-US')} candidates`), 'the status does not count the candidates cdpr counts');

  // The page answers while the workers run: a hover is read out, a click moves the platform,
  // and re-ranking the panel's table by WCW sorts what has arrived. (The map is scrolled into
  // view first, as a user would: the panels below the maps may have taken it off the screen.)
  await (await page.$('#map-dexterity')).scrollIntoViewIfNeeded();
  const box = await (await page.$('#map-dexterity')).boundingBox();
  const latencies = [];
  for (const [fx, fy] of [[0.4, 0.45], [0.6, 0.55], [0.45, 0.65]]) {
    const before = await page.textContent('#hover');
    const t = Date.now();
    await page.mouse.move(box.x + box.width * fx, box.y + box.height * fy);
    await page.waitForFunction((b) => document.getElementById('hover').textContent !== b, before, { timeout: 5000 });
    latencies.push(Date.now() - t);
  }
  const hover = (await page.textContent('#hover')).trim();
  assert.match(hover, /^x = -?[\d.]+ m, y = -?[\d.]+ m · 1\/κ\(J\) = /, `hover text during the run: ${hover}`);
  const robot0 = await page.evaluate(() => document.getElementById('robot').toDataURL());
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.35);
  await page.waitForFunction((r) => document.getElementById('robot').toDataURL() !== r, robot0, { timeout: 5000 });
  await page.selectOption('#ex-rank', 'wcw');
  await page.waitForFunction(() => document.querySelectorAll('#ex-rows tr').length > 0, null, { timeout: 10_000 });
  const wcw = await page.$$eval('#ex-rows tr', (trs) => trs.map((tr) => Number(tr.cells[5].textContent)));
  assert.ok(wcw.every((v, k) => k === 0 || v <= wcw[k - 1]), `ranked by WCW during the run, the column is not sorted: ${wcw.join(', ')}`);
  const ticks = [];
  for (let k = 0; k < 5; k++) {
    const t = Date.now();
    await page.evaluate(() => new Promise((r) => setTimeout(r, 0)));
    ticks.push(Date.now() - t);
  }
  const p1 = await page.evaluate(() => document.getElementById('ex-progress').value);
  log(`during the run: hover read out after ${latencies.join(', ')} ms; a round trip to the page ${ticks.join(', ')} ms; progress ${(100 * p1).toFixed(1)}%; ${wcw.length} rows ranked by WCW`);

  // Cancel mid-way.
  const mid = await page.evaluate(() => ({ busy: window.cdprExplore.busy, received: window.cdprExplore.received }));
  assert.ok(mid.busy && mid.received < total, `the run ended before Cancel (${mid.received} of ${total}): nothing to cancel`);
  await page.click('#ex-cancel');
  await settle(page);
  const after = await page.evaluate(() => ({
    busy: window.cdprExplore.busy,
    received: window.cdprExplore.received,
    start: document.getElementById('ex-start').disabled,
    cancel: document.getElementById('ex-cancel').disabled,
    progress: document.getElementById('ex-progress').value,
    status: document.getElementById('ex-status').textContent.trim(),
    rows: document.querySelectorAll('#ex-rows tr').length,
  }));
  log(`after Cancel: ${JSON.stringify(after)}`);
  assert.equal(after.busy, false, 'still busy after Cancel');
  assert.equal(after.start, false, 'Explore stays disabled after Cancel');
  assert.equal(after.cancel, true, 'Cancel stays enabled after Cancel');
  assert.equal(after.progress, 0, 'the progress bar was not reset');
  assert.match(after.status, /^Cancelled after [\d,]+ of [\d,]+ candidates/);
  assert.ok(after.received > 0 && after.received < total);
  await page.waitForTimeout(800);
  assert.equal(await page.evaluate(() => window.cdprExplore.received), after.received, 'candidates still arrive after Cancel');

  // The page still computes: an anchor edit and a preset switch give cdpr eval's indices.
  await setGrid(page, 101);
  await typeAnchor(page, 0, '0.1');
  await assertMapsDrawn(page, 'edited after Cancel');
  await assertGlobalsMatchCli(page, 'anchor edited after Cancel');
  await page.selectOption('#preset', 'fig4b');
  await settle(page);
  await assertMapsDrawn(page, 'fig4b after Cancel');
  await assertGlobalsMatchCli(page, 'fig4b after Cancel');
  // And the explorer runs again to the end.
  await page.fill('#ex-actuators', '3');
  await page.selectOption('#ex-grid', '32');
  await page.uncheck('#ex-unused');
  await page.click('#ex-start');
  await page.waitForFunction(() => /candidates in/.test(document.getElementById('ex-status').textContent), null, { timeout: 60_000 });
  log(`a new run after Cancel: ${(await page.textContent('#ex-status')).trim()}`);
  assert.equal(await page.evaluate(() => document.getElementById('ex-progress').value), 1);
  assert.deepEqual(errors, [], `console errors:\n${errors.join('\n')}`);
  await close();
});
