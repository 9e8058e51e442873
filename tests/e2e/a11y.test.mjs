// End to end, the accessible page (issue 18, part 3): an outside audit (axe-core, run in the page)
// finds 0 violations on the desktop and the phone layouts, with each panel open (the forces, a
// rigid design with its orientation and interference maps, the explorer after a run, compare
// mode, the embed box); the maps' keyboard probe (arrows move a cursor cell by cell, the live
// region reads what the App's hover gives for that pixel, Enter sets the pose as a click does);
// the explorer's scatter and list by keyboard; focus always visible; the maps' labels state
// what they show and the current global value.
//
// Run after `trunk build --release`:  node --test tests/e2e/a11y.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import { log, open, start } from './common.mjs';

const require = createRequire(import.meta.url);
const AXE = fs.readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');
const DESKTOP = { width: 1400, height: 1000 };
const PHONE = { width: 390, height: 844 };
const READY = 60_000;

let env;
before(async () => {
  env = await start();
});
after(async () => {
  await env?.close();
});

async function settle(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 0)))));
  await page.waitForFunction(() => window.cdprReady === true && !window.cdprBusy, null, { timeout: READY });
  // the maps' labels follow the last map within 100 ms (www/a11y.js)
  await page.waitForTimeout(150);
}

/** axe-core's violations on the page as it is: [{id, impact, nodes: [target: summary]}]. The
 * script is evaluated through the DevTools protocol, so the page's CSP (no inline script) stays. */
async function audit(page, label) {
  if (!(await page.evaluate(() => typeof window.axe === 'object'))) await page.evaluate(AXE);
  const found = await page.evaluate(async () => {
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return r.violations.map((v) => ({
      id: v.id,
      impact: v.impact,
      help: v.help,
      nodes: v.nodes.map((n) => `${n.target.join(' ')}: ${n.failureSummary.replace(/\s+/g, ' ')}`),
    }));
  });
  const nodes = found.reduce((s, v) => s + v.nodes.length, 0);
  log(`axe ${label}: ${found.length} kinds of violation on ${nodes} nodes${found.length ? '' : ' (0 violations)'}`);
  for (const v of found) {
    log(`  ${v.id} (${v.impact}): ${v.help}`);
    for (const n of v.nodes.slice(0, 4)) log(`    ${n}`);
  }
  return found;
}

/** The page's states the audit covers, each reached as a user would. */
const STATES = [
  ['fig3a, as opened', async () => {}],
  ['forces on (six maps, the Forces panel, the forces at the pose)', async (page) => {
    await page.selectOption('#preset', 'fig3b');
    await settle(page);
    await page.check('#forces-on');
    await settle(page);
  }],
  ['a rigid design with an orientation range (rigid editors, orientation and interference maps)', async (page) => {
    await page.selectOption('#preset', 'rigid4x');
    await settle(page);
  }],
  ['compare mode (Fig. 5) with the pose inspector and the embed box open', async (page) => {
    await page.click('#pair-fig5');
    await settle(page);
    await page.click('#inspector summary');
    await page.click('#embed');
    await settle(page);
  }],
  ['the explorer after a run (scatter plot and table)', async (page) => {
    await page.selectOption('#preset', 'fig3a');
    await settle(page);
    await page.fill('#ex-actuators', '3');
    await page.selectOption('#ex-grid', '32');
    await page.click('#ex-start');
    await page.waitForFunction(() => /candidates in/.test(document.getElementById('ex-status').textContent), null, { timeout: READY });
    await settle(page);
  }],
];

for (const [layout, viewport] of [['desktop', DESKTOP], ['phone', PHONE]]) {
  test(`axe-core finds 0 violations on the ${layout} layout, with each panel open`, async () => {
    const { page, errors, close } = await open(env.browser, env.app.url, { viewport });
    await settle(page);
    const all = [];
    for (const [label, reach] of STATES) {
      await reach(page);
      for (const v of await audit(page, `${layout}, ${label}`)) all.push(`${label}: ${v.id} on ${v.nodes.length} nodes (${v.nodes[0]})`);
    }
    assert.deepEqual(all, [], `axe violations:\n${all.join('\n')}`);
    assert.deepEqual(errors, [], errors.join('\n'));
    await close();
  });
}

/** The pose the hover text shows: [x, y] (to the millimetre). */
function hoverPose(text) {
  const m = /x = (-?[\d.]+) m, y = (-?[\d.]+) m/.exec(text);
  assert.ok(m, `not a hover readout: ${text}`);
  return [Number(m[1]), Number(m[2])];
}

test('keyboard probe on a map: arrows move a cursor cell by cell, the live region reads the hover there, Enter sets the pose', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  const w = JSON.parse(await page.evaluate(() => window.cdprApp.designJson())).workspace;
  const dx = (w.x[1] - w.x[0]) / w.nx;
  const dy = (w.y[1] - w.y[0]) / w.ny;
  const live = await page.$eval('#hover', (e) => e.getAttribute('aria-live'));
  assert.equal(live, 'polite', 'the hover readout is not a live region');
  // Reached by Tab from the control before the maps, as a keyboard user would.
  await page.focus('#inspector summary');
  let tabs = 0;
  while (tabs < 40 && !(await page.evaluate(() => document.activeElement?.id === 'map-dexterity'))) {
    await page.keyboard.press('Tab');
    tabs++;
  }
  assert.ok(tabs < 40, 'Tab never reaches the dexterity map');
  log(`Tab reached #map-dexterity after ${tabs} presses`);
  const read = () => page.evaluate(() => {
    const c = document.getElementById('map-dexterity');
    const [px, py] = [Number(c.dataset.probePx), Number(c.dataset.probePy)];
    const m = c.parentElement.querySelector('.probe-cursor');
    return { px, py, text: document.getElementById('hover').textContent, want: window.cdprApp.hover(0, px, py), cursor: !!m && !m.hidden };
  });
  // Each step: the readout is the App's hover at the cursor, and the pose moved by whole cells.
  const steps = [['ArrowRight', 1, 0], ['ArrowRight', 1, 0], ['ArrowUp', 0, 1], ['Shift+ArrowLeft', -10, 0], ['ArrowDown', 0, -1], ['Shift+ArrowDown', 0, -10]];
  let prev = await read();
  assert.ok(prev.cursor, 'no cursor drawn on the focused map');
  assert.equal(prev.text, prev.want, 'focusing the map does not read the hover at its cursor');
  let [cx, cy] = hoverPose(prev.text);
  log(`focus: cursor (${prev.px.toFixed(1)}, ${prev.py.toFixed(1)}) px: ${prev.text}`);
  // the pose is in the cell (i, j); dx, dy the cell size; the readout rounds to the millimetre
  const cell = ([x, y]) => [Math.floor((x - w.x[0]) / dx), Math.floor((y - w.y[0]) / dy)];
  let [ci, cj] = cell([cx, cy]);
  for (const [key, di, dj] of steps) {
    await page.keyboard.press(key);
    const now = await read();
    const [x, y] = hoverPose(now.text);
    log(`${key}: cursor (${now.px.toFixed(1)}, ${now.py.toFixed(1)}) px: ${now.text}`);
    assert.equal(now.text, now.want, `${key}: the live region is not the App's hover at the cursor`);
    assert.notEqual(now.text, prev.text, `${key}: the readout did not change`);
    // the readout's pose is in the cell di, dj away (1 mm of rounding either side)
    const near = (v, lo, d) => v >= lo - 0.0011 && v <= lo + d + 0.0011;
    assert.ok(near(x, w.x[0] + (ci + di) * dx, dx), `${key}: x = ${x} is not in cell ${ci + di}`);
    assert.ok(near(y, w.y[0] + (cj + dj) * dy, dy), `${key}: y = ${y} is not in cell ${cj + dj}`);
    [ci, cj] = [ci + di, cj + dj];
    prev = now;
  }
  // At the edge the cursor stops on the last cell.
  for (let k = 0; k < 15; k++) await page.keyboard.press('Shift+ArrowLeft');
  const edge = await read();
  assert.equal(edge.text, edge.want);
  const [ex] = hoverPose(edge.text);
  log(`15 x Shift+ArrowLeft: ${edge.text}`);
  assert.ok(ex >= w.x[0] - 0.0011 && ex <= w.x[0] + dx + 0.0011, `the cursor left the plot or stopped short: x = ${ex}`);
  // Enter sets the pose there, as a click on that pixel does.
  const robot0 = await page.evaluate(() => document.getElementById('robot').toDataURL());
  await page.keyboard.press('Enter');
  await settle(page);
  const { pose, at } = await page.evaluate(() => {
    const c = document.getElementById('map-dexterity');
    return { pose: JSON.parse(window.cdprApp.saveState()).pose, at: window.cdprApp.poseAt(0, Number(c.dataset.probePx), Number(c.dataset.probePy)) };
  });
  log(`Enter: pose (${pose[0].toFixed(4)}, ${pose[1].toFixed(4)}), poseAt the cursor (${at[0].toFixed(4)}, ${at[1].toFixed(4)})`);
  assert.ok(Math.abs(pose[0] - at[0]) < 1e-9 && Math.abs(pose[1] - at[1]) < 1e-9, 'Enter did not set the pose under the cursor');
  assert.notEqual(await page.evaluate(() => document.getElementById('robot').toDataURL()), robot0, 'the robot view did not move');
  // Tab leaves the map and the cursor goes with the focus.
  await page.keyboard.press('Tab');
  assert.ok(!(await read()).cursor, 'the cursor stays on a map without focus');
  assert.deepEqual(errors, [], errors.join('\n'));
  await close();
});

test('in compare mode the probe reads the compared design on its own maps, and their labels name it', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await page.click('#pair-fig5');
  await settle(page);
  await page.focus('#map2-dexterity');
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('ArrowLeft');
  const got = await page.evaluate(() => {
    const c = document.getElementById('map2-dexterity');
    const [px, py] = [Number(c.dataset.probePx), Number(c.dataset.probePy)];
    return {
      text: document.getElementById('hover').textContent,
      want: window.cdprApp.hover(1, px, py),
      label: c.getAttribute('aria-label'),
      name: document.getElementById('g2-name').textContent.trim(),
      gdi: document.getElementById('g2-gdi').textContent.trim(),
    };
  });
  log(`compared design's map: "${got.label}"; probe: ${got.text}`);
  assert.equal(got.text, got.want);
  assert.match(got.text, /^bottom: x = /);
  assert.equal(got.label, `Dexterity map, 1/κ(J), of ${got.name} (compared design): GDI ${got.gdi}`);
  assert.deepEqual(errors, [], errors.join('\n'));
  await close();
});

test('each map canvas is labelled with what it shows, its design and its current global value', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  for (const id of ['fig3a', 'fig4b']) {
    await page.selectOption('#preset', id);
    await settle(page);
    const got = await page.evaluate(() => {
      const t = (id) => document.getElementById(id).textContent.trim();
      const l = (id) => document.getElementById(id).getAttribute('aria-label');
      return {
        name: t('g-name'), gdi: t('g-gdi'), gsi: t('g-gsi'), gsm: t('g-gsm'), wcw: t('g-wcw'),
        labels: ['dexterity', 'stiffness_index', 'stiffness_magnitude', 'wrench_closure'].map((m) => l(`map-${m}`)),
      };
    });
    for (const l of got.labels) log(`${id}: "${l}"`);
    assert.equal(got.labels[0], `Dexterity map, 1/κ(J), of ${got.name}: GDI ${got.gdi}`);
    assert.equal(got.labels[1], `Stiffness index map, 1/κ(K), of ${got.name}: GSI ${got.gsi}`);
    assert.equal(got.labels[2], `Normalised stiffness magnitude map, M / max M, of ${got.name}: GSM ${got.gsm} N/m`);
    assert.equal(got.labels[3], `Wrench-closure workspace map of ${got.name}: WCW ${got.wcw} of the grid`);
    assert.match(got.gdi, /^\d\.\d{4}$/);
  }
  assert.deepEqual(errors, [], errors.join('\n'));
  await close();
});

test('the explorer by keyboard: Tab reaches the scatter plot and the list; arrows step through the candidates, Enter opens one', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await page.selectOption('#preset', 'fig3a');
  await settle(page);
  await page.fill('#ex-actuators', '3');
  await page.selectOption('#ex-grid', '32');
  await page.focus('#ex-start');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /candidates in/.test(document.getElementById('ex-status').textContent), null, { timeout: READY });
  await settle(page);
  await page.focus('#ex-x');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'ex-scatter', 'Tab from the x-axis select does not reach the scatter plot');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  const said = await page.evaluate(() => {
    const tr = document.querySelector('#ex-rows tr.ex-probe');
    return { text: document.getElementById('ex-probe').textContent, row: tr ? [...tr.cells].map((c) => c.textContent.trim()) : null, live: document.getElementById('ex-probe').getAttribute('aria-live') };
  });
  log(`two ArrowDown: "${said.text}"`);
  assert.equal(said.live, 'polite');
  assert.ok(said.row, 'no row marked');
  assert.equal(said.row[0], '2', 'two steps from nothing is the second candidate');
  assert.ok(said.text.startsWith(`Candidate 2 of `) && said.text.includes(`GDI ${said.row[2]}`), said.text);
  await page.keyboard.press('Enter');
  await settle(page);
  const status = await page.textContent('#ex-status');
  log(`Enter: ${status}`);
  assert.match(status, /^Opened candidate \d+ in the editor/);
  // the list: Tab goes on from the plot to the rows' buttons
  await page.focus('#ex-scatter');
  await page.keyboard.press('Tab');
  const next = await page.evaluate(() => ({ text: document.activeElement.textContent, inRows: !!document.activeElement.closest('#ex-rows') }));
  assert.ok(next.inRows && next.text === 'Open', `Tab from the plot goes to ${JSON.stringify(next)}`);
  assert.deepEqual(errors, [], errors.join('\n'));
  await close();
});

test('focus is always visible: every element Tab reaches shows an outline', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await page.check('#forces-on');
  await settle(page);
  const seen = [];
  const bare = [];
  for (let k = 0; k < 120; k++) {
    await page.keyboard.press('Tab');
    const f = await page.evaluate(() => {
      const e = document.activeElement;
      if (!e || e === document.body) return null;
      const s = getComputedStyle(e);
      const name = e.id ? `#${e.id}` : `${e.tagName.toLowerCase()}${e.dataset.field ? `[${e.dataset.field}]` : ''}${e.textContent ? ` "${e.textContent.trim().slice(0, 12)}"` : ''}`;
      return { name, outline: s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) >= 2, visible: e.matches(':focus-visible') };
    });
    if (!f) continue;
    seen.push(f.name);
    if (!f.outline || !f.visible) bare.push(f.name);
  }
  log(`${seen.length} focus stops, ${new Set(seen).size} elements, e.g. ${[...new Set(seen)].slice(0, 12).join(', ')}`);
  assert.ok(new Set(seen).size >= 30, 'Tab reached too few elements');
  assert.deepEqual(bare, [], `focused without a visible outline: ${bare.join(', ')}`);
  assert.deepEqual(errors, [], errors.join('\n'));
  await close();
});
