// End to end, the Synthesis panel (issue 17): load synth3b, see its requirement in the panel,
// run with a small budget and compare the design found with `cdpr synth --evaluations N --seed
// S` (the command line as the independent path: the same search natively); a run with the full
// budget shows its progress and the best design so far in the robot view, and Cancel leaves the
// design untouched; a top design loads with one click and Undo brings the design back; the
// certificate is drawn on the maps (pixels of its outline colour); bad input is marked at its
// field. Prints the page's time for synth3b's full budget (never asserted), and saves
// www/assets/screenshot-synthesis.png.
//
// Run after `trunk build --release` and `cargo build --bin cdpr`:
//   CDPR_BIN=$PWD/target/debug/cdpr node --test tests/e2e/synthesis.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { CDPR_BIN, SHOTS, fieldError, log, open, settle, start } from './common.mjs';

// src/session/synthesis/draw.rs: the proved region's outline, failed boxes, the live design.
const GREEN = [0x1a, 0x8f, 0x3c];
const RED = [0xd6, 0x27, 0x28];
const ORANGE = [0xf2, 0x8c, 0x1c];

const AXE = fs.readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

/** axe-core's violations in the Synthesis panel and the maps (as tests/e2e/a11y.test.mjs). */
async function audit(page) {
  await page.evaluate(AXE);
  return page.evaluate(async () => {
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return r.violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`);
  });
}

let env;
before(async () => {
  env = await start();
});
after(async () => {
  await env?.close();
});

/** Pixels of `sel` within 3 of `rgb` in every channel (the colour drawn opaque). */
async function countColour(page, sel, rgb) {
  return page.evaluate(([s, c]) => {
    const cv = document.querySelector(s);
    const d = cv.getContext('2d').getImageData(0, 0, cv.width, cv.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - c[0]) <= 3 && Math.abs(d[i + 1] - c[1]) <= 3 && Math.abs(d[i + 2] - c[2]) <= 3) n++;
    }
    return n;
  }, [sel, rgb]);
}

async function synth3b() {
  const p = await open(env.browser, env.app.url);
  await p.page.selectOption('#preset', 'synth3b');
  await settle(p.page);
  return p;
}

const designOf = (page) => page.evaluate(() => JSON.parse(window.cdprApp.designJson()));

function cliSynth(evaluations, seed) {
  const preset = execFileSync(CDPR_BIN, ['preset', 'synth3b'], { encoding: 'utf8' });
  const out = execFileSync(CDPR_BIN, ['synth', '-', '--evaluations', String(evaluations), '--seed', String(seed), '--quiet'],
    { input: preset, encoding: 'utf8', maxBuffer: 1 << 26 });
  return JSON.parse(out);
}

test('synth3b: the requirement in the panel; a small run gives the design cdpr synth gives', async () => {
  const { page, errors, close } = await synth3b();
  const x0 = await page.inputValue('#synthesis [data-field="synthesis.region.x[0]"]');
  const box = await page.inputValue('#synthesis [data-field="synthesis.anchors[0].x[1]"]');
  log(`region x min ${x0}, cable 1's box x max ${box}`);
  assert.equal(Number(x0), 0.3);
  assert.equal(Number(box), 1);
  const before = await designOf(page);
  const [N, S] = [3000, 2];
  const last = await page.evaluate(([n, s]) => window.cdprSynth.run({ evaluations: n, seed: s }), [N, S]);
  const cli = cliSynth(N, S);
  const mine = JSON.parse(last.designJson);
  log(`page: ${last.evaluations} evaluations in ${last.seconds.toFixed(2)} s, objective ${last.objective.toFixed(4)}; ` +
    `cdpr synth: ${cli.evaluations} evaluations, objective ${cli.objective.toFixed(4)}`);
  // the same search on the same numbers: the same design, bit for bit (JSON numbers are the
  // shortest round-trip text of each f64)
  assert.deepEqual(mine, cli.design);
  assert.equal(last.objective, cli.objective);
  assert.equal(last.evaluations, cli.evaluations);
  assert.deepEqual(last.certificate.lower_bound, cli.certificate.lower_bound);
  // the run did not touch the design
  assert.deepEqual(await designOf(page), before);
  // the certificate on the maps: the region outlined green (certified) or red boxes, on the
  // found design's own maps only (before it is loaded the maps are the preset's)
  await settle(page);
  const colour = last.certificate.certified ? GREEN : RED;
  const n0 = await countColour(page, '#map-dexterity', colour);
  await (await page.$$('#syn-top tbody tr'))[0].click();
  await settle(page);
  const n = await countColour(page, '#map-dexterity', colour);
  log(`certificate ${last.certificate.certified ? 'certified' : 'not certified'}: ${n0} outline pixels on the preset's dexterity map, ${n} once design 1 is loaded`);
  assert.ok(n0 < 10, `${n0} pixels of the certificate's colour on another design's maps`);
  assert.ok(n > 50, `only ${n} pixels of the certificate's colour`);
  const found = await audit(page);
  log(`axe with the panel, its results and the certificate shown: ${found.length} kinds of violation`);
  assert.deepEqual(found, []);
  if (process.env.CDPR_SYNTH_SHOT) {
    await page.screenshot({ path: process.env.CDPR_SYNTH_SHOT, fullPage: true });
  }
  // the README's picture: the maps with the certificate, then the panel with its results
  const maps = await (await page.$('#maps')).boundingBox();
  const panel = await (await page.$('#synthesis')).boundingBox();
  const top = maps.y;
  await page.screenshot({
    path: path.join(SHOTS, 'screenshot-synthesis.png'),
    fullPage: true,
    clip: { x: 0, y: top, width: 1400, height: panel.y + panel.height - top },
  });
  // a top design loads with one click; Undo brings the design back (design 1 first)
  await page.click('#undo');
  await settle(page);
  assert.deepEqual((await designOf(page)).cables, before.cables);
  const rows = await page.$$('#syn-top tbody tr');
  assert.ok(rows.length >= 2, `${rows.length} top designs`);
  await rows[1].click();
  await settle(page);
  const loaded = await designOf(page);
  assert.deepEqual(loaded.transmission, last.top[1].transmission);
  assert.ok(Math.abs(loaded.cables[0].base[0] - last.top[1].anchors[0][0]) < 1e-9);
  await page.click('#undo');
  await settle(page);
  assert.deepEqual((await designOf(page)).cables, before.cables);
  assert.deepEqual((await designOf(page)).transmission, before.transmission);
  assert.deepEqual(errors, []);
  await close();
});

test('a full run shows its progress and the best design so far; Cancel leaves the design', async () => {
  const { page, errors, close } = await synth3b();
  const before = await designOf(page);
  const orange0 = await countColour(page, '#robot', ORANGE);
  await page.click('#syn-run');
  await page.waitForFunction(() => document.getElementById('syn-bar').value > 0.02, null, { timeout: 120_000 });
  await page.waitForTimeout(300);
  const status = await page.textContent('#syn-status');
  const value = await page.evaluate(() => document.getElementById('syn-bar').value);
  const orange = await countColour(page, '#robot', ORANGE);
  log(`progress ${(100 * value).toFixed(1)} %: "${status}"; orange pixels in the robot view ${orange0} -> ${orange}`);
  if (process.env.CDPR_SYNTH_SHOT) {
    await (await page.$('#robot')).screenshot({ path: process.env.CDPR_SYNTH_SHOT.replace(/\.png$/, '-live.png') });
  }
  assert.match(status, /evaluations, best so far/);
  assert.ok(orange > orange0 + 50, 'the best design so far is drawn');
  assert.equal(await page.evaluate(() => window.cdprSynth.busy), true);
  await page.click('#syn-cancel');
  await settle(page);
  assert.equal(await page.evaluate(() => window.cdprSynth.busy), false);
  assert.match(await page.textContent('#syn-status'), /Cancelled/);
  assert.deepEqual(await designOf(page), before);
  assert.equal(await countColour(page, '#robot', ORANGE), orange0);
  assert.deepEqual(errors, []);
  await close();
});

test('bad input is marked at its field; a dragged rectangle on a map sets the region', async () => {
  const { page, close } = await synth3b();
  const sel = '#synthesis [data-field="synthesis.region.x[0]"]';
  const seed = '#synthesis [data-field="synthesis.seed"]';
  const evals = '#synthesis [data-field="synthesis.budget.evaluations"]';
  const type = async (s, text) => {
    await page.fill(s, text);
    await page.press(s, 'Tab');
    await settle(page);
  };
  // text the section cannot take stays as typed, in the App and through a redraw of the panel,
  // until another edit; Undo forgets it
  await type(seed, '5');
  await type(sel, '0.3 m');
  const kept = await page.evaluate(() => window.cdprApp.synthesisFields()['synthesis.region.x[0]']);
  await page.evaluate(() => window.dispatchEvent(new Event('cdpr-editors')));
  await settle(page);
  log(`"0.3 m" as x min: the App keeps "${kept}", the field shows "${await page.inputValue(sel)}": ${await fieldError(await page.$(sel))}`);
  assert.equal(kept, '0.3 m');
  assert.equal(await page.inputValue(sel), '0.3 m');
  assert.match(await fieldError(await page.$(sel)) || '', /not a number/);
  await type(evals, 'many');
  log(`then "many" as evaluations: x min shows "${await page.inputValue(sel)}", evaluations "${await page.inputValue(evals)}"`);
  assert.equal(await page.inputValue(sel), '0.3');
  assert.equal(await fieldError(await page.$(sel)), null);
  assert.equal(await page.inputValue(evals), 'many');
  assert.match(await fieldError(await page.$(evals)) || '', /not a whole number/);
  await page.click('#undo');
  await settle(page);
  log(`Undo: seed "${await page.inputValue(seed)}", evaluations "${await page.inputValue(evals)}"`);
  assert.equal(await page.inputValue(seed), '1');
  assert.equal(await page.inputValue(evals), '200000');
  assert.equal(await fieldError(await page.$(evals)), null);
  await page.fill(sel, 'abc');
  await page.press(sel, 'Tab');
  await settle(page);
  const msg = await fieldError(await page.$(sel));
  log(`"abc" as x min: ${msg}`);
  assert.match(msg || '', /not a number/);
  await page.fill(sel, '0.8');
  await page.press(sel, 'Tab');
  await settle(page);
  const msg2 = await fieldError(await page.$(sel));
  log(`0.8 as x min: ${msg2}`);
  assert.match(msg2 || '', /min > max/);
  await page.fill(sel, '0.3');
  await page.press(sel, 'Tab');
  await settle(page);
  assert.equal(await fieldError(await page.$(sel)), null);
  // draw a region: from the pose of one pixel to another's (app.poseAt, the map's mapping)
  await page.click('#syn-draw');
  const c = await page.$('#map-dexterity');
  await c.scrollIntoViewIfNeeded();
  const b = await c.boundingBox();
  const [ax, ay, bx, by] = [b.x + 0.35 * b.width, b.y + 0.35 * b.height, b.x + 0.55 * b.width, b.y + 0.6 * b.height];
  await page.mouse.move(ax, ay);
  await page.mouse.down();
  await page.mouse.move(bx, by, { steps: 4 });
  await page.mouse.up();
  await settle(page);
  const want = await page.evaluate(([ax, ay, bx, by]) => {
    const cv = document.getElementById('map-dexterity');
    const r = cv.getBoundingClientRect();
    const px = (x, y) => [(x - r.left) * (cv.width / r.width), (y - r.top) * (cv.height / r.height)];
    return [window.cdprApp.poseAt(0, ...px(ax, ay)), window.cdprApp.poseAt(0, ...px(bx, by))];
  }, [ax, ay, bx, by]);
  const region = (await page.evaluate(() => window.cdprApp.synthesisSection())).region;
  log(`dragged region x ${region.x}, y ${region.y}`);
  const mm = (v) => Math.round(v * 1000) / 1000;
  assert.deepEqual(region.x, [mm(Math.min(want[0][0], want[1][0])), mm(Math.max(want[0][0], want[1][0]))]);
  assert.deepEqual(region.y, [mm(Math.min(want[0][1], want[1][1])), mm(Math.max(want[0][1], want[1][1]))]);
  await page.click('#undo');
  await settle(page);
  assert.deepEqual((await page.evaluate(() => window.cdprApp.synthesisSection())).region.x, [0.3, 0.7]);
  await close();
});

test('a design without a synthesis section gets "Set up a synthesis"', async () => {
  const p = await open(env.browser, env.app.url);
  await p.page.selectOption('#preset', 'fig3b');
  await settle(p.page);
  await p.page.click('#syn-setup');
  await settle(p.page);
  const sec = await p.page.evaluate(() => window.cdprApp.synthesisSection());
  log(`set up: region x ${sec.region.x}, y ${sec.region.y}, ${sec.anchors.length} anchor boxes`);
  assert.equal(sec.anchors.length, 8);
  assert.ok(await p.page.$('#synthesis [data-field="synthesis.anchors[7].y[1]"]'));
  await p.page.click('#undo');
  await settle(p.page);
  assert.ok(await p.page.$('#syn-setup'));
  await p.close();
});

test("synth3b's full budget in the page (figure printed, not asserted)", async () => {
  const { page, close } = await synth3b();
  const last = await page.evaluate(() => window.cdprSynth.run());
  const c = last.certificate;
  log(`synth3b on the page: ${last.evaluations} evaluations in ${last.seconds.toFixed(1)} s (one worker), objective ` +
    `${last.objective.toFixed(3)} N, certified ${c.certified}, bound ${c.lower_bound?.toFixed(3)} N`);
  await close();
});

test('a range of actuators shows the Pareto front cdpr synth gives', async () => {
  const { page, errors, close } = await synth3b();
  const sel = '#synthesis [data-field="synthesis.actuators"]';
  await page.fill(sel, '3-4');
  await page.press(sel, 'Tab');
  await settle(page);
  const design = await page.evaluate(() => window.cdprApp.synthesisJob());
  const last = await page.evaluate(() => window.cdprSynth.run({ evaluations: 3000, seed: 1 }));
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['synth', '-', '--evaluations', '3000', '--seed', '1', '--quiet'],
    { input: design, encoding: 'utf8', maxBuffer: 1 << 26 }));
  const text = await page.textContent('#syn-pareto');
  log(`${text}; cdpr synth: ${cli.pareto.map((p) => `${p.actuators}: ${p.objective.toFixed(3)}`).join(', ')}`);
  assert.deepEqual(last.pareto, cli.pareto);
  assert.deepEqual(JSON.parse(last.designJson), cli.design);
  assert.deepEqual(errors, []);
  await close();
});

test('Shift + drag on an anchor box in the robot view moves it; Undo puts it back', async () => {
  const { page, errors, close } = await synth3b();
  const robot = await page.$('#robot');
  await robot.scrollIntoViewIfNeeded();
  const b = await robot.boundingBox();
  // CSS px of cables 2 (0, 1), 3 (1, 1) and 7 (0, 0): the left edge's middle is (0, 0.5) m
  const [p2, p3, p7] = await page.evaluate(() => [1, 2, 6].map((j) => window.cdprApp.anchorPx(j)));
  const perM = p3[0] - p2[0];
  const [sx, sy] = [b.x + p2[0], b.y + (p2[1] + p7[1]) / 2];
  const anchors0 = (await designOf(page)).cables;
  await page.keyboard.down('Shift');
  await page.mouse.move(sx, sy);
  await page.mouse.down();
  await page.mouse.move(sx + 20, sy, { steps: 3 });
  await page.mouse.move(sx + 40, sy, { steps: 3 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  await settle(page);
  const box = (await page.evaluate(() => window.cdprApp.synthesisSection())).anchors[1];
  const want = 40 / perM;
  log(`box of cable 2 dragged 40 px (${want.toFixed(4)} m at ${perM.toFixed(1)} px/m): x ${box.x}, y ${box.y}`);
  // to a pixel and a half millimetre: the pointer may land on whole CSS pixels (half a pixel
  // off at each end of the drag), and the box is rounded to the millimetre
  const tol = 1 / perM + 0.0005;
  assert.ok(Math.abs(box.x[0] - want) < tol && box.x[0] === box.x[1], `x ${box.x} (tolerance ${tol})`);
  assert.deepEqual(box.y, [0, 1]);
  assert.deepEqual((await designOf(page)).cables, anchors0, 'the anchors themselves stay');
  assert.equal(await page.inputValue('#synthesis [data-field="synthesis.anchors[1].x[0]"]'), String(box.x[0]));
  await page.click('#undo');
  await settle(page);
  assert.deepEqual((await page.evaluate(() => window.cdprApp.synthesisSection())).anchors[1].x, [0, 0]);
  assert.deepEqual(errors, []);
  await close();
});

test('a rigid design frees its platform points into boxes, edits them and fixes them again', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await page.selectOption('#preset', 'rigid8p');
  await settle(page);
  await page.click('#syn-setup');
  await settle(page);
  assert.equal(await page.$('#synthesis [data-field="synthesis.platform[0].x[0]"]'), null);
  await page.click('#syn-free-platform');
  await settle(page);
  const sec = await page.evaluate(() => window.cdprApp.synthesisSection());
  log(`freed: ${sec.platform.length} platform boxes, cable 1's x ${sec.platform[0].x}, y ${sec.platform[0].y}`);
  // rigid8p's farthest point is 0.158 m from the centre: boxes a tenth of it either way
  assert.equal(sec.platform.length, 8);
  assert.deepEqual(sec.platform[0], { x: [0.034, 0.066], y: [0.034, 0.066] });
  const cell = (j, c) => `#synthesis [data-field="synthesis.platform[${j}].${c}"]`;
  assert.equal(await page.inputValue(cell(3, 'x[0]')), '-0.166');
  await page.fill(cell(0, 'x[1]'), '0.08');
  await page.press(cell(0, 'x[1]'), 'Tab');
  await settle(page);
  assert.deepEqual((await page.evaluate(() => window.cdprApp.synthesisSection())).platform[0].x, [0.034, 0.08]);
  await page.fill(cell(0, 'y[0]'), '0.07');
  await page.press(cell(0, 'y[0]'), 'Tab');
  await settle(page);
  const msg = await fieldError(await page.$(cell(0, 'y[0]')));
  log(`0.07 as cable 1's platform y min: ${msg}`);
  assert.match(msg || '', /min > max/);
  await page.click('#undo');
  await settle(page);
  assert.equal(await fieldError(await page.$(cell(0, 'y[0]'))), null);
  assert.equal(await page.inputValue(cell(0, 'y[0]')), '0.034');
  await page.click('#syn-fix-platform');
  await settle(page);
  assert.equal((await page.evaluate(() => window.cdprApp.synthesisSection())).platform, undefined);
  assert.ok(await page.$('#syn-free-platform'));
  await page.click('#undo');
  await settle(page);
  assert.deepEqual((await page.evaluate(() => window.cdprApp.synthesisSection())).platform[0].x, [0.034, 0.08]);
  assert.equal(await page.inputValue(cell(0, 'x[1]')), '0.08');
  // a point design has no platform points to free
  await page.selectOption('#preset', 'synth3b');
  await settle(page);
  assert.equal(await page.$('#syn-free-platform'), null);
  assert.deepEqual(errors, []);
  await close();
});

test('the transmission as these matrices: typed as text, checked at the field, run as cdpr synth runs it', async () => {
  const { page, errors, close } = await synth3b();
  const sel = '#synthesis select[data-field="synthesis.transmission"]';
  const area = '#synthesis textarea[data-field="synthesis.transmission"]';
  assert.equal(await page.$(area), null);
  await page.selectOption(sel, 'list');
  await settle(page);
  const own = (await designOf(page)).transmission;
  const shown = await page.inputValue(area);
  log(`"these matrices" starts from the design's C:\n${shown}`);
  assert.equal(shown, own.map((r) => r.join(' ')).join('\n'));
  assert.deepEqual((await page.evaluate(() => window.cdprApp.synthesisSection())).transmission, [own]);
  const type = async (text) => {
    await page.fill(area, text);
    await page.press(area, 'Tab');
    await settle(page);
  };
  // two matrices, the second as the top designs show C
  await type(`${own.map((r) => r.join(' ')).join('\n')}\n\n11000000 / 00110000 / 00001100 / 00000011`);
  const pairs = [0, 1, 2, 3].map((i) => [0, 1, 2, 3, 4, 5, 6, 7].map((j) => (Math.floor(j / 2) === i ? 1 : 0)));
  assert.deepEqual((await page.evaluate(() => window.cdprApp.synthesisSection())).transmission, [own, pairs]);
  assert.equal(await page.inputValue(area), [own, pairs].map((c) => c.map((r) => r.join(' ')).join('\n')).join('\n\n'));
  assert.equal(await fieldError(await page.$(area)), null);
  // not 0/1: kept as typed, the problem names the matrix and the row
  await type('1 1 0 0 0 0 0 0\n0 0 1 1 0 0 0 0\n0 0 0 0 1 1 0 0\n0 0 0 0 0 0 1 2');
  const bad = await fieldError(await page.$(area));
  log(`an entry 2: ${bad}`);
  assert.match(bad || '', /matrix 1, row 4: "2" is not 0 or 1/);
  assert.match(await page.inputValue(area), /1 2$/);
  // a column with no 1: the core's check, at the matrix
  await type('11000000\n00110000\n00001100\n00000010');
  const col = await fieldError(await page.$(area));
  log(`no 1 in column 8: ${col}`);
  assert.match(col || '', /matrix 1: cable 8 is driven by no actuator/);
  await type('11000000\n00110000\n00001100\n00000011');
  assert.equal(await fieldError(await page.$(area)), null);
  const design = await page.evaluate(() => window.cdprApp.synthesisJob());
  const last = await page.evaluate(() => window.cdprSynth.run({ evaluations: 600, seed: 1 }));
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['synth', '-', '--evaluations', '600', '--seed', '1', '--quiet'],
    { input: design, encoding: 'utf8', maxBuffer: 1 << 26 }));
  log(`a run on the list: objective ${last.objective.toFixed(3)} (cdpr synth ${cli.objective.toFixed(3)}), C ${JSON.stringify(last.top[0].transmission)}`);
  assert.ok(last.top.every((t) => JSON.stringify(t.transmission) === JSON.stringify(pairs)));
  assert.deepEqual(JSON.parse(last.designJson), cli.design);
  // back to any C: no matrices shown
  await page.selectOption(sel, 'any');
  await settle(page);
  assert.equal(await page.$(area), null);
  assert.equal((await page.evaluate(() => window.cdprApp.synthesisSection())).transmission, 'any');
  assert.deepEqual(errors, []);
  await close();
});
