// End-to-end checks of the rigid-platform work on the page (issue 10): the grid's rows on Web
// Workers (the worker count on the status line, the same bits as one thread, drag timings), the
// orientation-range control and the cable layers. Serves `dist/` (trunk build --release) and
// drives Debian's headless Chromium, as e2e.mjs does. Timing figures are printed, never asserted.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serveDir } from './server.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const DIST = process.env.CDPR_DIST || path.join(ROOT, 'dist');
const CDPR_BIN = process.env.CDPR_BIN || path.join(ROOT, 'target/debug/cdpr');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const ARGS = ['--no-sandbox', '--headless', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'];
const log = (...a) => console.log('   ', ...a);

let browser;
let server;

before(async () => {
  assert.ok(fs.existsSync(path.join(DIST, 'index.html')), `${DIST}/index.html missing: run trunk build --release`);
  server = await serveDir(DIST);
  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
});

after(async () => {
  await browser?.close();
  await server?.close();
});

async function open(query = '') {
  const ctx = await browser.newContext({ viewport: { width: 1400, height: 1000 }, acceptDownloads: true });
  const page = await ctx.newPage();
  const errors = [];
  page.on('console', (m) => m.type() === 'error' && errors.push(`console.error: ${m.text()}`));
  page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
  await page.goto(server.url + query);
  await page.waitForFunction(() => window.cdprReady === true, null, { timeout: 30_000 });
  return { page, errors, close: () => ctx.close() };
}

/** Waits until the maps of the last edit are drawn (the workers' job is back). */
async function settle(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 0)))));
  await page.waitForFunction(() => window.cdprReady === true && !window.cdprBusy, null, { timeout: 30_000 });
}

const status = async (page) => (await page.textContent('#status')).trim();

async function preset(page, id, n) {
  await page.selectOption('#preset', id);
  await settle(page);
  if (n) {
    for (const f of ['#ws-nx', '#ws-ny']) {
      await page.fill(f, String(n));
      await page.press(f, 'Enter');
    }
    await settle(page);
  }
}

function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor((s.length - 1) / 2)];
}
function p90(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.ceil(0.9 * s.length) - 1)];
}

/** Drags cable 1's base anchor right by `dx` CSS px in `steps` moves; the page's frame times. */
async function drag(page, dx, steps) {
  // an anchor off the viewport (the page scrolled to a field) would take no mouse event
  await page.$eval('#robot', (e) => e.scrollIntoView({ block: 'center' }));
  await settle(page);
  const box = await (await page.$('#robot')).boundingBox();
  const [ax, ay] = await page.evaluate(() => window.cdprApp.anchorPx(0));
  const before = await page.evaluate(() => window.cdprApp.designJson());
  const frames = [];
  let moved = 0;
  await page.mouse.move(box.x + ax, box.y + ay);
  await page.mouse.down();
  for (let k = 1; k <= steps; k++) {
    const last = await page.evaluate(() => window.cdprApp.designJson());
    await page.mouse.move(box.x + ax + (dx * k) / steps, box.y + ay);
    await settle(page);
    frames.push(await page.evaluate(() => window.cdprLastFrameMs));
    if ((await page.evaluate(() => window.cdprApp.designJson())) !== last) moved++;
  }
  await page.mouse.up();
  await settle(page);
  assert.notEqual(await page.evaluate(() => window.cdprApp.designJson()), before, 'the drag moved no anchor');
  // every timed move must have changed the design, or its frame time is an old one
  assert.ok(moved >= steps - 1, `only ${moved} of ${steps} moves changed the design`);
  return frames;
}

const STATUS = /in ([\d.]+) ms, drawn in ([\d.]+) ms \((maps by this thread and (\d+) workers?|maps on one thread)\)/;

test('the status line says how many threads computed the maps: this one and a worker per other core for slow designs, this one alone for quick ones', async () => {
  const cores = await (async () => {
    const { page, errors, close } = await open();
    const n = await page.evaluate(() => navigator.hardwareConcurrency);
    await preset(page, 'rigid8p', 512);
    await drag(page, 6, 3);
    const slow = await status(page);
    await preset(page, 'fig3a');
    await drag(page, 6, 3);
    const quick = await status(page);
    log(`hardwareConcurrency ${n}; rigid8p 512 x 512: ${slow}; fig3a 101 x 101: ${quick}`);
    const m = STATUS.exec(slow);
    assert.ok(m, `the status line lacks "in X ms, drawn in Y ms (...)": ${slow}`);
    // the router picks the path measured faster for this size (issue 15): either is right,
    // but the workers, when used, are one per core but this one
    if (n >= 2 && m[4] !== undefined) assert.equal(Number(m[4]), n - 1, 'not one thread per core (the page\'s and n - 1 workers)');
    if (n < 2) assert.equal(m[3], 'maps on one thread');
    // fig3a's 10,201 poses take this thread a few ms: no worker is worth its fixed cost
    assert.match(quick, /\(maps on one thread\)/);
    assert.deepEqual(errors, []);
    await close();
    return n;
  })();
  const one = await open('?workers=1');
  await preset(one.page, 'fig3b');
  await drag(one.page, 6, 3);
  assert.match(await status(one.page), /\(maps by this thread and 1 worker\)/, '?workers=1 sends every design to the worker');
  assert.deepEqual(one.errors, []);
  await one.close();
  const { page, errors, close } = await open('?workers=0');
  await preset(page, 'fig3b');
  const s = await status(page);
  log(`?workers=0: ${s}`);
  assert.match(s, /\(maps on one thread\)/);
  assert.deepEqual(errors, []);
  await close();
  log(`(${cores} cores)`);
});

test('maps computed by workers are the bits of one thread: the CSV export and the globals', async () => {
  const shown = {};
  for (const q of ['?workers=0', '?workers=1', '?workers=3']) {
    const { page, errors, close } = await open(q);
    shown[q] = {};
    for (const id of ['fig3a', 'rigid8p', 'rigid4x']) {
      await preset(page, id, 120);
      // a drag, so that the maps shown are the workers' (not the start-up's)
      await drag(page, 12, 3);
      const csv = await page.evaluate(() => window.cdprApp.csv());
      const g = await page.evaluate(() => ['gdi', 'gsi', 'gsm', 'wcw'].map((k) => document.getElementById('g-' + k).textContent));
      shown[q][id] = { csv, g, design: await page.evaluate(() => window.cdprApp.designJson()) };
      log(`${q} ${id}: ${csv.length} CSV bytes, globals ${g.join(' ')}; ${await status(page)}`);
    }
    assert.deepEqual(errors, []);
    await close();
  }
  for (const id of ['fig3a', 'rigid8p', 'rigid4x']) {
    const one = shown['?workers=0'][id];
    for (const q of ['?workers=1', '?workers=3']) {
      assert.equal(shown[q][id].design, one.design, `${id}: the drags differ, nothing to compare`);
      assert.ok(shown[q][id].csv === one.csv, `${id} ${q}: the CSV differs from one thread's`);
      assert.deepEqual(shown[q][id].g, one.g, `${id} ${q}: the printed globals differ`);
    }
    // and the maps are those of the CLI on the same design
    const cli = JSON.parse(execFileSync(CDPR_BIN, ['eval', '-'], { input: one.design, encoding: 'utf8' })).global;
    log(`${id}: cdpr eval gdi ${cli.gdi} wcw ${cli.wcw}; page ${one.g.join(' ')}`);
    assert.equal(one.g[0], cli.gdi === null ? '—' : cli.gdi.toFixed(4));
    assert.equal(one.g[3], cli.wcw.toFixed(4));
  }
});

test('performance (printed, not asserted): drag frames at 256 and 512, point and rigid, workers and one thread', async () => {
  for (const q of ['', '?workers=1', '?workers=0']) {
    const { page, close } = await open(q);
    for (const id of ['fig3a', 'rigid8p']) {
      for (const n of [256, 512]) {
        await preset(page, id, n);
        const frames = await drag(page, 30, 30);
        const m = STATUS.exec(await status(page));
        log(`PERF ${id} ${n}x${n} drag ${q || '(default: workers for slow designs)'}: recompute+redraw over ${frames.length} moves: ` +
          `median ${median(frames).toFixed(1)} ms, p90 ${p90(frames).toFixed(1)} ms; last: compute ${m?.[1]} ms, draw ${m?.[2]} ms, ${m?.[3]}`);
      }
    }
    await close();
  }
});

test('a layer edit in the anchors table removes the interference the robot view warns of', async () => {
  const { page, errors, close } = await open();
  await preset(page, 'rigid4x');
  for (let j = 0; j < 4; j++) {
    await page.fill(`[data-field="cables[${j}].layer"]`, '0');
  }
  await settle(page);
  const warned = async () => [...(await page.evaluate(() => window.cdprApp.cableWarnings()))];
  const design = await page.evaluate(() => window.cdprApp.designJson());
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['pose', '-', '0.5', '0.5'], { input: design, encoding: 'utf8' }));
  log(`rigid4x on one layer at (0.5, 0.5): page warns ${JSON.stringify(await warned())}; cdpr pose interference ${JSON.stringify(cli.interference)}`);
  assert.deepEqual(await warned(), [1, 1, 1, 1]);
  assert.deepEqual(cli.interference, [[1, 2], [3, 4]]);
  const red = () => page.evaluate(() => {
    const c = document.getElementById('robot');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] === 244 && d[i + 1] === 150 && d[i + 2] === 150) n++;
    return n;
  });
  const halo0 = await red();
  await page.fill('[data-field="cables[1].layer"]', '1');
  await settle(page);
  const halo1 = await red();
  log(`cable 2 on layer 1: warns ${JSON.stringify(await warned())}; halo pixels ${halo0} -> ${halo1}`);
  assert.deepEqual(await warned(), [0, 0, 1, 1]);
  assert.ok(halo0 > 0 && halo1 > 0 && halo1 < halo0, 'the halo did not shrink');
  await page.fill('[data-field="cables[3].layer"]', '1');
  await settle(page);
  assert.deepEqual(await warned(), [0, 0, 0, 0]);
  assert.equal(await red(), 0, 'a halo is left with nothing interfering');
  const after = JSON.parse(await page.evaluate(() => window.cdprApp.designJson()));
  assert.deepEqual(after.cables.map((c) => c.layer ?? 0), [0, 1, 0, 1]);
  // a layer that is not a whole number is marked at its input
  await page.fill('[data-field="cables[2].layer"]', 'two');
  await settle(page);
  assert.ok(await page.$eval('[data-field="cables[2].layer"]', (e) => e.classList.contains('invalid')));
  assert.deepEqual(errors, []);
  await close();
});

test('the orientation range control sets phi_range and nphi (degrees on the page, radians in the file)', async () => {
  const { page, errors, close } = await open();
  await preset(page, 'rigid8p');
  assert.ok(await page.isVisible('#ws-phi-lo'), 'no range control for a rigid platform');
  await page.fill('#ws-phi-lo', '-20');
  await page.fill('#ws-phi-hi', '20');
  await page.fill('#ws-nphi', '5');
  await settle(page);
  const w = JSON.parse(await page.evaluate(() => window.cdprApp.designJson())).workspace;
  log(`range typed -20..20 deg, 5 samples: workspace ${JSON.stringify(w)}`);
  assert.equal(w.nphi, 5);
  assert.ok(Math.abs(w.phi_range[0] + (20 * Math.PI) / 180) < 1e-15 && Math.abs(w.phi_range[1] - (20 * Math.PI) / 180) < 1e-15);
  // the CLI reads the page's design file
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['eval', '-'], { input: JSON.stringify({ ...JSON.parse(await page.evaluate(() => window.cdprApp.designJson())) }), encoding: 'utf8' }));
  log(`cdpr eval on it: ${JSON.stringify(cli.global)}`);
  await page.fill('#ws-nphi', '1');
  await settle(page);
  assert.ok(await page.$eval('#ws-nphi', (e) => e.classList.contains('invalid')), 'nphi 1 is not marked');
  await page.fill('#ws-nphi', '5');
  await settle(page);
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  assert.ok(!(await page.isVisible('#ws-phi-lo')), 'a point platform shows the range control');
  assert.deepEqual(errors, []);
  await close();
});

/** The table's orientation and interference cells, and `cdpr eval` on the page's design. */
async function rigidCells(page) {
  const cells = await page.evaluate(() => ['orientation_total', 'orientation_maximal', 'interference_free'].map((k) => document.getElementById('g-' + k).textContent));
  const design = await page.evaluate(() => window.cdprApp.designJson());
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['eval', '-'], { input: design, encoding: 'utf8' })).global;
  return { cells, cli };
}

/** Distinct colours inside a canvas (a blank or one-colour panel has 1 or 2). */
const colours = (page, id) => page.$eval(id, (c) => {
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const seen = new Set();
  for (let i = 0; i < d.length; i += 4 * 7) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
  return seen.size;
});

test('rigid4x: the orientation-fraction and interference panels, their ratios as cdpr eval, the range control', async () => {
  const { page, errors, close } = await open();
  await preset(page, 'rigid4x');
  for (const id of ['#map-orientation_fraction', '#map-interference_free']) {
    assert.ok(await page.isVisible(id), `${id} is not shown for rigid4x`);
    const n = await colours(page, id);
    log(`${id}: ${n} colours`);
    assert.ok(n > 20, `${id} looks blank (${n} colours)`);
  }
  const { cells, cli } = await rigidCells(page);
  log(`table ${cells.join(' ')}; cdpr eval ${JSON.stringify(cli.orientation)} interference_free ${cli.interference_free}`);
  assert.equal(cells[0], cli.orientation.total.toFixed(4));
  assert.equal(cells[1], cli.orientation.maximal.toFixed(4));
  assert.equal(cells[2], cli.interference_free.toFixed(4));
  assert.ok(cli.orientation.total < cli.orientation.maximal, 'rigid4x: no band between total and maximal');
  // the hover reads both maps
  const box = await (await page.$('#map-orientation_fraction')).boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  const hover = await page.textContent('#hover');
  assert.match(hover, /orientation fraction [\d.]+/);
  assert.match(hover, /interference-free|cables interfere/);
  // a narrower range: the total workspace grows, as cdpr eval predicts
  for (const [f, v] of [['#ws-phi-lo', '-5'], ['#ws-phi-hi', '5']]) {
    await page.fill(f, v);
    await page.press(f, 'Enter');
  }
  await settle(page);
  const after = await rigidCells(page);
  log(`range -5..5 deg: table ${after.cells.join(' ')}; cdpr eval ${JSON.stringify(after.cli.orientation)}`);
  assert.equal(after.cells[0], after.cli.orientation.total.toFixed(4));
  assert.equal(after.cells[1], after.cli.orientation.maximal.toFixed(4));
  assert.notEqual(after.cells[0], cells[0], 'the range changed but the total ratio did not');
  assert.ok(after.cli.orientation.total > cli.orientation.total, 'a narrower range gives a larger total workspace');
  // a point design: neither panel
  await preset(page, 'fig3a');
  assert.ok(!(await page.isVisible('#map-orientation_fraction')) && !(await page.isVisible('#map-interference_free')));
  assert.deepEqual(errors, []);
  await close();
});

test('rigid8p-load with a range: the wrench-feasible orientation panel and its ratios as cdpr eval', async () => {
  const { page, errors, close } = await open();
  await preset(page, 'rigid8p-load');
  assert.ok(!(await page.isVisible('#map-orientation_fraction_wrench_feasible')), 'shown without a range');
  for (const [f, v] of [['#ws-phi-lo', '-20'], ['#ws-phi-hi', '20'], ['#ws-nphi', '5']]) {
    await page.fill(f, v);
    await page.press(f, 'Enter');
  }
  await settle(page);
  for (const id of ['#map-orientation_fraction', '#map-orientation_fraction_wrench_feasible']) {
    assert.ok(await page.isVisible(id), `${id} is not shown`);
    const n = await colours(page, id);
    log(`${id}: ${n} colours`);
    assert.ok(n > 20, `${id} looks blank (${n} colours)`);
  }
  const cells = await page.evaluate(() => ['orientation_wfw_total', 'orientation_wfw_maximal'].map((k) => document.getElementById('g-' + k).textContent));
  const design = await page.evaluate(() => window.cdprApp.designJson());
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['eval', '-'], { input: design, encoding: 'utf8' })).global;
  log(`table ${cells.join(' ')}; cdpr eval orientation ${JSON.stringify(cli.orientation)}`);
  assert.equal(cells[0], cli.orientation.wrench_feasible.total.toFixed(4));
  assert.equal(cells[1], cli.orientation.wrench_feasible.maximal.toFixed(4));
  assert.ok(cli.orientation.wrench_feasible.total < cli.orientation.wrench_feasible.maximal, 'no band between total and maximal');
  await page.$eval('#map-orientation_fraction_wrench_feasible', (e) => e.scrollIntoView({ block: 'center' }));
  const box = await (await page.$('#map-orientation_fraction_wrench_feasible')).boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  assert.match(await page.textContent('#hover'), /wrench-feasible [\d.]+/);
  assert.deepEqual(errors, []);
  await close();
});

test('on a phone a rigid design with forces shows one map a row, as any design does', async () => {
  const ctx = await browser.newContext({ viewport: { width: 390, height: 844 } });
  const page = await ctx.newPage();
  await page.goto(server.url);
  await page.waitForFunction(() => window.cdprReady === true, null, { timeout: 30_000 });
  await preset(page, 'rigid8p-load');
  const widths = await page.$$eval('#maps .map-row:first-of-type figure.map', (fs) =>
    fs.filter((f) => f.offsetParent !== null).map((f) => [f.getBoundingClientRect().width, f.parentElement.getBoundingClientRect().width]));
  log(`phone, rigid8p-load: ${widths.length} panels, widths ${widths.map((w) => w[0].toFixed(0)).join(' ')} of ${widths[0]?.[1].toFixed(0)} px`);
  assert.ok(widths.length >= 7, 'the force and interference panels are shown');
  for (const [w, row] of widths) assert.ok(w > 0.8 * row, `a panel ${w} px wide in a row of ${row} px`);
  await ctx.close();
});

test('screenshot of a rigid design with an orientation range (www/assets/screenshot-rigid.png)', async () => {
  const { page, close } = await open();
  await preset(page, 'rigid4x');
  for (const [f, v] of [['#ws-phi-lo', '-15'], ['#ws-phi-hi', '15'], ['#ws-nphi', '7']]) await page.fill(f, v);
  await page.fill('[data-field="cables[1].layer"]', '1');
  await settle(page);
  await page.evaluate(() => {
    window.cdprApp.setPose(0.5, 0.5);
    document.activeElement?.blur();
    window.scrollTo(0, 0);
  });
  await settle(page);
  const out = path.join(ROOT, 'www/assets/screenshot-rigid.png');
  await page.screenshot({ path: out, fullPage: false });
  log(`wrote ${out}`);
  await close();
});
