// End to end, the Motion panel (issue 16): payload3b-move's path in the panel, its plots drawn,
// play advancing the scrubber, a scrub to a time `cdpr motion` calls infeasible shown as such
// (the pose and the forces panel following it), the CSV export equal to `cdpr motion --csv` of
// the same design file, a bad waypoint marked at its field, a waypoint dragged on the robot view
// (prints the compute + redraw time of a 501-sample path a frame, never asserted), the path kept
// by the autosave across a reload and carried by the share link, "Add a path", and CASPR XML
// files imported together. Saves www/assets/screenshot-motion.png.
//
// Run after `trunk build --release` and `cargo build --bin cdpr`:
//   CDPR_BIN=$PWD/target/debug/cdpr node --test tests/e2e/motion.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { CDPR_BIN, SHOTS, canvasStats, fieldError, log, median, open, percentile, settle, start } from './common.mjs';

const AXE = fs.readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

let env;
before(async () => {
  env = await start();
});
after(async () => {
  await env?.close();
});

function cliMotion(json, csv = false) {
  const out = execFileSync(CDPR_BIN, ['motion', '-', ...(csv ? ['--csv'] : [])], { input: json, encoding: 'utf8', maxBuffer: 1 << 28 });
  return csv ? out : JSON.parse(out);
}

async function movingPage() {
  const p = await open(env.browser, env.app.url);
  await p.page.selectOption('#preset', 'payload3b-move');
  await settle(p.page);
  return p;
}

const design = (page) => page.evaluate(() => window.cdprApp.designJson());

async function scrubTo(page, t) {
  await page.evaluate((t) => {
    const s = document.getElementById('motion-scrub');
    s.value = String(t);
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, t);
  await settle(page);
}

test('the panel shows the path, its plots, the player and the summary', async () => {
  const { page, errors, close } = await movingPage();
  const rows = await page.$$eval('#motion-points tbody tr', (r) => r.length);
  assert.equal(rows, 3);
  log(`payload3b-move: ${rows} waypoints in the table`);
  for (const name of ['q', 'qdot', 'tau', 'margin']) {
    const s = await canvasStats(page, `#motion-${name}`);
    log(`plot ${name}: ${s.width} x ${s.height} px, ${s.colours} colours, ${(100 * s.nonBackground).toFixed(1)} % drawn`);
    assert.ok(s.colours > 4 && s.nonBackground > 0.01, `plot ${name} is blank`);
  }
  const intervals = await page.textContent('#motion-intervals');
  const cli = cliMotion(await design(page));
  log(`intervals: ${intervals}; cdpr motion: ${JSON.stringify(cli.infeasible)}`);
  assert.ok(cli.infeasible.length > 0);
  for (const [a, b] of cli.infeasible) assert.ok(intervals.includes(`${a.toFixed(3)}–${b.toFixed(3)} s`), `${a}..${b} not in "${intervals}"`);
  const summary = await page.textContent('#motion-summary');
  assert.match(summary, /201 samples over 2\.00 s/);
  // play at 4x: the scrubber advances
  await page.selectOption('#motion-speed', '4');
  await page.click('#motion-play');
  await page.waitForTimeout(300);
  const t = Number(await page.inputValue('#motion-scrub'));
  log(`after 0.3 s of play at 4x the scrubber is at ${t} s`);
  assert.ok(t > 0.2, `play did not advance: ${t}`);
  await page.click('#motion-play'); // pause (or it has ended)
  // an outside audit of the panel: every input labelled, buttons named, plots labelled
  await page.evaluate(AXE);
  const found = await page.evaluate(async () => {
    const r = await window.axe.run(document.getElementById('motion-panel'), { resultTypes: ['violations'] });
    return r.violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`);
  });
  log(`axe on the Motion panel: ${found.length} violations${found.length ? ': ' + found.join('; ') : ''}`);
  assert.deepEqual(found, []);
  assert.deepEqual(errors, []);
  await close();
});

test('a scrub to a time cdpr motion calls infeasible shows it, and the pose follows', async () => {
  const { page, errors, close } = await movingPage();
  const cli = cliMotion(await design(page));
  const bad = cli.samples.find((s) => s.wrench_feasible === false || s.interference.length > 0);
  const good = cli.samples.find((s) => s.wrench_feasible === true && s.interference.length === 0);
  assert.ok(bad && good);
  await scrubTo(page, bad.t);
  const text = await page.textContent('#motion-time');
  log(`scrubbed to ${bad.t} s: ${text}`);
  assert.match(text, /infeasible/);
  const pose = await page.evaluate(() => JSON.parse(window.cdprApp.saveState()).pose);
  // the session's pose is the interpolation at t, the CLI's sample at the same t: the same
  // polynomial evaluated the same way, to rounding
  assert.ok(Math.abs(pose[0] - bad.pose[0]) < 1e-12 && Math.abs(pose[1] - bad.pose[1]) < 1e-12, `${pose} vs ${bad.pose}`);
  const forces = await page.textContent('#forces-text');
  // the forces panel shows the sample's dynamics: its tensions are cdpr motion's at that t
  log(`forces panel at ${bad.t} s: ${forces.split('\n')[0]}`);
  assert.match(forces, new RegExp(`^at t = ${bad.t.toFixed(3)} s on the path`));
  await scrubTo(page, good.t);
  const goodForces = await page.textContent('#forces-text');
  for (const [i, tau] of good.tensions.entries()) assert.ok(goodForces.includes(`τ${i + 1} = ${tau.toFixed(3)} N`), `τ${i + 1} = ${tau} in ${goodForces}`);
  assert.doesNotMatch(await page.textContent('#motion-time'), /infeasible/);
  assert.notEqual(await page.textContent('#forces-text'), forces, 'the forces panel follows the scrubber');
  assert.deepEqual(errors, []);
  await close();
});

test('a path of more samples than the page computes is refused at the time step and kept; its cost timed', async () => {
  const { page, errors, close } = await movingPage();
  const step = await page.$('#motion-step');
  await step.fill('0.0001'); // 2 s: 20,001 samples, one over the cap of 20,000
  await step.press('Tab');
  await settle(page);
  const note = await fieldError(step);
  log(`time step 0.1 ms: ${note}`);
  assert.match(note || '', /20,001 samples.*20,000.*0\.000101 s.*cdpr motion/);
  assert.equal(JSON.parse(await design(page)).trajectory.time_step, 0.0001, 'the design keeps it');
  assert.equal(await page.$eval('#motion-plots', (e) => getComputedStyle(e).display), 'none');
  // the cost of a path at the cap on the page: a 19,803- and a 2,001-sample path, each edit
  // timed in three parts (the edit with the path computed and the robot view and maps
  // redrawn, the panel's view with the summary, the four plots); never asserted
  const cost = await page.evaluate(() => {
    const a = window.cdprApp;
    document.getElementById('motion-plots').style.display = ''; // hidden while there was no path
    const once = (dt) => {
      const t0 = performance.now();
      a.setPathField('trajectory.time_step', dt);
      const t1 = performance.now();
      const n = a.motionView().samples;
      const t2 = performance.now();
      a.drawMotionPlots();
      const t3 = performance.now();
      return [n, t1 - t0, t2 - t1, t3 - t2];
    };
    const runs = { big: [], small: [] };
    for (let i = 0; i < 3; i++) {
      runs.big.push(once(i % 2 ? '0.000101' : '0.0001005'));
      runs.small.push(once(i % 2 ? '0.001' : '0.0009995'));
    }
    return runs;
  });
  const med = (rs, k) => median(rs.map((r) => r[k]));
  const total = (rs) => median(rs.map((r) => r[1] + r[2] + r[3]));
  const [nb, ns] = [cost.big[0][0], cost.small[0][0]];
  const perSample = (1000 * (total(cost.big) - total(cost.small))) / (nb - ns);
  log(`plots ${JSON.stringify(await canvasStats(page, '#motion-tau'))}`);
  log(`a ${nb}-sample path: the edit (path + robot view + maps) ${med(cost.big, 1).toFixed(1)} ms, the view and summary ` +
    `${med(cost.big, 2).toFixed(1)} ms, the plots ${med(cost.big, 3).toFixed(1)} ms, in all ${total(cost.big).toFixed(1)} ms (median of 3); ` +
    `${ns} samples: ${total(cost.small).toFixed(1)} ms; so ${perSample.toFixed(2)} µs a sample on this page`);
  await page.evaluate(() => window.cdprPage.act(() => {}));
  await settle(page);
  assert.equal(await fieldError(step), null);
  assert.deepEqual(errors, []);
  await close();
});

test('a rigid path scrubbed: the inspector and the forces panel at the sample\'s phi and dynamics', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await page.selectOption('#preset', 'rigid8p-load');
  await settle(page);
  const d = JSON.parse(await design(page));
  d.forces.mass = { mass: 5.0, inertia: 0.02, com: [0.04, 0.0] };
  d.forces.gravity = [0.0, -9.81];
  d.trajectory = { interpolation: 'cubic', time_step: 0.05, points: [
    { t: 0, pose: [0.3, 0.3, 0] }, { t: 1, pose: [0.5, 0.6, 0.2], velocity: [0.1, 0, -0.2] }, { t: 1.5, pose: [0.7, 0.4, 0] }] };
  await page.evaluate((t) => window.cdprPage.loadDesignJson(t), JSON.stringify(d));
  await settle(page);
  const cli = cliMotion(await design(page));
  const s = cli.samples[20]; // t = 1 s, the waypoint at phi = 0.2 rad
  await scrubTo(page, s.t);
  await page.evaluate(() => { document.getElementById('inspector').open = true; });
  await settle(page);
  const inspect = await page.textContent('#inspect');
  log(`rigid, scrubbed to ${s.t} s: inspector "${inspect.split('\n').slice(0, 2).join(' / ')}"`);
  assert.match(inspect, /^at t = 1\.000 s on the path:\npose .*φ = 11\.46°/);
  const forces = await page.textContent('#forces-text');
  for (const [i, tau] of s.tensions.entries()) assert.ok(forces.includes(`τ${i + 1} = ${tau.toFixed(3)} N`), `τ${i + 1} = ${tau} in ${forces}`);
  assert.deepEqual(errors, []);
  await close();
});

test('the CSV export is cdpr motion --csv of the same design', async () => {
  const { page, errors, close } = await movingPage();
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#motion-csv')]);
  const file = await download.path();
  const got = fs.readFileSync(file, 'utf8');
  const want = cliMotion(await design(page), true);
  log(`CSV: ${got.split('\n').length - 1} lines, ${got.length} bytes (${download.suggestedFilename()}); cdpr motion --csv: ${want.length} bytes`);
  assert.equal(got, want);
  assert.deepEqual(errors, []);
  await close();
});

test('a bad waypoint is marked at its field and the path is kept', async () => {
  const { page, errors, close } = await movingPage();
  const before = await design(page);
  const input = await page.$('#motion-panel [data-field="trajectory.points[1].t"]');
  await input.fill('soon');
  await settle(page);
  const msg = await fieldError(input);
  log(`"soon" as a time: ${msg}`);
  assert.match(msg, /not a number/);
  assert.equal(await design(page), before);
  await input.fill('3');
  await settle(page);
  // 3 s is after the next point's 2 s: the core names that point's t
  const next = await page.$('#motion-panel [data-field="trajectory.points[2].t"]');
  const msg2 = await fieldError(next);
  log(`waypoint 2 at 3 s, after waypoint 3's 2 s: ${msg2}`);
  assert.match(msg2 || '', /strictly increasing/);
  assert.equal(await design(page), before);
  await input.fill('1.6');
  await settle(page);
  assert.equal(await fieldError(input), null);
  assert.deepEqual(errors, []);
  await close();
});

test('dragging a waypoint recomputes a 501-sample path a frame; reload and the link keep it', async () => {
  const { page, errors, close } = await movingPage();
  const step = await page.$('#motion-step');
  await step.fill('0.004');
  await step.press('Tab');
  await settle(page);
  const view = await page.evaluate(() => window.cdprApp.motionView());
  assert.equal(view.samples, 501);
  const at = await page.evaluate(() => window.cdprApp.waypointPx(1));
  const box = await page.$eval('#robot', (c) => {
    c.scrollIntoView({ block: 'center' }); // typing in the panel scrolled the page down
    const r = c.getBoundingClientRect();
    return { x: r.left, y: r.top };
  });
  await page.evaluate(() => { window.cdprMotionFrames = []; window.cdprMotionPlotMs = []; });
  await page.mouse.move(box.x + at[0], box.y + at[1]);
  await page.mouse.down();
  const N = 40;
  for (let i = 1; i <= N; i++) {
    await page.mouse.move(box.x + at[0] - i, box.y + at[1] - i * 1.5);
    await page.waitForTimeout(20);
  }
  await page.mouse.up();
  await settle(page);
  const log2 = await page.evaluate(() => window.cdprMotionFrames);
  const plots = await page.evaluate(() => window.cdprMotionPlotMs || []);
  const frames = log2.map((f) => f[0]);
  const calls = log2.map((f) => f[1]);
  const maps = await page.$$eval('.map-row[data-row="0"] canvas', (c) => c.filter((e) => e.offsetParent).length);
  log(`waypoint drag, ${frames.length} frames of a 501-sample path: the path computed with the robot view and ${maps} maps redrawn ` +
    `median ${median(calls).toFixed(2)} ms, p95 ${percentile(calls, 0.95).toFixed(2)} ms; the whole frame (that and the panel's text) ` +
    `median ${median(frames).toFixed(2)} ms, p95 ${percentile(frames, 0.95).toFixed(2)} ms, max ${Math.max(...frames).toFixed(2)} ms ` +
    `(a 60 Hz frame is 16.7 ms); the 4 plots and the summary, drawn at most every 120 ms during the drag (${plots.length} times): ` +
    `median ${plots.length ? median(plots).toFixed(2) : '—'} ms`);
  assert.ok(frames.length > 5, 'the drag drew frames');
  const moved = JSON.parse(await design(page)).trajectory.points[1].pose;
  log(`waypoint 2 moved from [0.85, 0.1] to ${JSON.stringify(moved)}`);
  assert.notDeepEqual(moved, [0.85, 0.1]);
  // one undo step
  await page.click('#undo');
  await settle(page);
  assert.deepEqual(JSON.parse(await design(page)).trajectory.points[1].pose, [0.85, 0.1]);
  await page.click('#redo');
  await settle(page);
  const traj = JSON.parse(await design(page)).trajectory;
  assert.deepEqual(traj.points[1].pose, moved);
  // the autosave keeps it across a reload
  await page.waitForTimeout(500);
  await page.reload();
  await page.waitForFunction(() => window.cdprReady === true);
  await settle(page);
  assert.deepEqual(JSON.parse(await design(page)).trajectory, traj);
  assert.equal(await page.$$eval('#motion-points tbody tr', (r) => r.length), 3);
  // the share link carries it to a fresh page
  const link = await page.evaluate(() => window.cdprApp.shareLink(false, false, false));
  const other = await open(env.browser, env.app.url + '#' + link);
  await settle(other.page);
  assert.deepEqual(JSON.parse(await design(other.page)).trajectory, traj);
  log(`share link: ${link.length} characters, the path round-trips`);
  await other.close();
  assert.deepEqual(errors, []);
  await close();
});

test('Add a path, waypoints by clicking, CASPR files imported together; screenshot', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await page.selectOption('#preset', 'fig3b');
  await settle(page);
  await page.click('#motion-add-path');
  await settle(page);
  assert.equal(await page.$$eval('#motion-points tbody tr', (r) => r.length), 2);
  await page.check('#motion-click');
  const r = await page.$eval('#robot', (c) => {
    c.scrollIntoView({ block: 'center' });
    const b = c.getBoundingClientRect();
    return { x: b.left, y: b.top, w: b.width, h: b.height };
  });
  await page.mouse.click(r.x + r.w * 0.3, r.y + r.h * 0.35);
  await settle(page);
  assert.equal(await page.$$eval('#motion-points tbody tr', (r) => r.length), 3);
  log('Add a path gave 2 waypoints, a click on the robot view a third');
  await page.uncheck('#motion-click');
  // CASPR: bodies, cables, trajectories chosen at once, in any order
  const bodies = `<?xml version="1.0"?><bodies_system><links><link_rigid num="1" name="Point">
    <joint type="P_XY" q_initial="0 0" q_min="-0.5 -0.5" q_max="0.5 0.5"/>
    <physical><mass>1</mass><com_location>0 0 0</com_location><end_location>0 0 0</end_location>
    <inertia ref="com"><Ixx>0</Ixx><Iyy>0</Iyy><Izz>0</Izz><Ixy>0</Ixy><Ixz>0</Ixz><Iyz>0</Iyz></inertia></physical>
    <parent><num>0</num><location>0 0 0</location></parent></link_rigid></links></bodies_system>`;
  const cable = (n, a) => `<cable_ideal name="c${n}" attachment_reference="com"><properties><force_min>1</force_min><force_max>50</force_max></properties>
    <attachments><attachment><link>0</link><location>${a}</location></attachment><attachment><link>1</link><location>0 0 0</location></attachment></attachments></cable_ideal>`;
  const cables = `<cables default_cable_set="s"><cable_set id="s">${cable(1, '-1 -1 0')}${cable(2, '1 -1 0')}${cable(3, '0 1 0')}</cable_set></cables>`;
  const traj = `<trajectories><trajectory id="go" time_step="0.1"><points><point><q>0 0</q></point><point time="1"><q>0.2 0.1</q></point></points></trajectory></trajectories>`;
  const file = (name, text) => ({ name, mimeType: 'text/xml', buffer: Buffer.from(text) });
  await page.setInputFiles('#import-file', [file('trajectories.xml', traj), file('cables.xml', cables), file('bodies.xml', bodies)]);
  await page.waitForFunction(() => window.cdprApp.motionView().samples === 11);
  await settle(page);
  const d = JSON.parse(await design(page));
  log(`CASPR import: "${d.name}", ${d.cables.length} cables, ${d.trajectory.points.length} waypoints; notice: ${await page.textContent('#notice')}`);
  assert.equal(d.cables.length, 3);
  // the preset again, scrubbed into its infeasible part, for the screenshot
  await page.selectOption('#preset', 'payload3b-move');
  await settle(page);
  const cli = cliMotion(await design(page));
  await scrubTo(page, cli.infeasible[0][0] + 0.05);
  await page.evaluate(() => document.getElementById('motion-panel').scrollIntoView());
  await settle(page);
  fs.mkdirSync(SHOTS, { recursive: true });
  const shot = path.join(SHOTS, 'screenshot-motion.png');
  await page.screenshot({ path: shot, fullPage: true });
  log(`saved ${shot}`);
  assert.deepEqual(errors, []);
  await close();
});
