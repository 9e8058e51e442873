// End-to-end checks of the page during a drag or a key-move (issue 15 §1): the maps are a
// preview on the cells the plots show, the global table says it is updating, and when the
// interaction stops the whole grid's maps and globals replace it (the CLI's numbers). Then the
// figures, printed and never asserted: for every preset at 512² and 1024², the frames while an
// anchor moves by mouse and by keyboard (the page's own compute+draw, cdprLastFrameMs, and the
// time from the input event to its frame's maps drawn, cdprInputMs), and the time from the end
// of the interaction to the whole grid's maps and globals on screen; beside them, the native
// `cdpr bench` of this machine in the same run (CDPR_BENCH_BIN, a release build).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import { CDPR_BIN, log, median, open, percentile, settle, start } from './common.mjs';

let env;
before(async () => {
  env = await start();
});
after(async () => {
  await env?.close();
});

const status = async (page) => (await page.textContent('#status')).trim();

/** Waits until no job is out and no preview is shown: the whole grid's maps and globals. */
async function settled(page) {
  await settle(page);
  await page.waitForFunction(() => window.cdprReady === true && !window.cdprBusy && !window.cdprPreview, null, { timeout: 60_000 });
  await settle(page);
}

/** ms from the end of the interaction (pointer up, or the last key) to the first frame with the
 * whole grid's maps and globals. */
async function settleMs(page) {
  return page.evaluate(() => new Promise((resolve) => {
    const tick = () => {
      const done = !window.cdprBusy && !window.cdprPreview && !document.getElementById('global').classList.contains('updating');
      if (done) resolve(performance.now() - window.cdprStopAt);
      else requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }));
}

/** Opens preset `id` on an `n` x `n` grid; the grid it has (a design's caps may refuse it). */
async function preset(page, id, n) {
  await page.selectOption('#preset', id);
  await settled(page);
  for (const f of ['#ws-nx', '#ws-ny']) {
    await page.fill(f, String(n));
    await page.press(f, 'Enter');
    await settled(page);
  }
  // a grid over the design's caps (rigid4x's 21 orientations) is refused: keep the last valid
  const w = await page.evaluate(() => JSON.parse(window.cdprApp.designJson()).workspace);
  for (const [f, v] of [['#ws-nx', w.nx], ['#ws-ny', w.ny]]) {
    await page.fill(f, String(v));
    await page.press(f, 'Enter');
    await settled(page);
  }
  return `${w.nx}x${w.ny}`;
}

/** The page's frame log (see app.js logFrame) from now on. */
async function frameLog(page, run) {
  await page.evaluate(() => (window.cdprFrameLog = []));
  await run();
  const log = await page.evaluate(() => window.cdprFrameLog);
  return { frames: log.map((f) => f[0]), input: log.map((f) => f[1]), previews: log.filter((f) => f[2]).length };
}

/** Presses the pointer on cable 1's base anchor (scrolled into view); its page position. */
async function grabAnchor(page) {
  await page.$eval('#robot', (e) => e.scrollIntoView({ block: 'center' }));
  await settled(page);
  const box = await (await page.$('#robot')).boundingBox();
  const [ax, ay] = await page.evaluate(() => window.cdprApp.anchorPx(0));
  await page.mouse.move(box.x + ax, box.y + ay);
  await page.mouse.down();
  return [box.x + ax, box.y + ay];
}

/** A continuous drag as a hand makes one: `steps` pointer moves with nothing waited for
 * between them (the page coalesces them into its animation frames), then the release. */
async function handDrag(page, dx, steps) {
  const [x0, y0] = await grabAnchor(page);
  const out = await frameLog(page, async () => {
    for (let k = 1; k <= steps; k++) {
      await page.mouse.move(x0 + (dx * k) / steps, y0 + 3 * Math.sin(k / 3));
    }
  });
  await page.mouse.up();
  return out;
}

/** Keys held down as a hand does: `steps` arrow presses, nothing waited for between them. */
async function handKeys(page, steps) {
  await page.focus('#robot');
  await page.keyboard.press('n');
  await settled(page);
  return frameLog(page, async () => {
    for (let k = 0; k < steps; k++) await page.keyboard.press(k % 2 ? 'ArrowUp' : 'ArrowRight');
  });
}

const stats = (xs) => `median ${median(xs).toFixed(1)} ms, p90 ${percentile(xs, 0.9).toFixed(1)} ms`;

test('a drag shows a preview on the plots\' cells, the table updating; the release brings the whole grid and the CLI\'s globals', async () => {
  const { page, errors, close } = await open(env.browser, env.app.url);
  await preset(page, 'fig3a', 700);
  const [x0, y0] = await grabAnchor(page);
  await page.mouse.move(x0 + 8, y0 + 3);
  await settle(page);
  const during = await status(page);
  log(`during the drag: ${during}`);
  assert.match(during, /^preview: [\d,]+ poses \(\d+ × \d+ of the 700 × 700 grid/);
  assert.ok(await page.evaluate(() => window.cdprPreview), 'the page says it previews');
  assert.ok(await page.$eval('#global', (t) => t.classList.contains('updating') && t.getAttribute('aria-busy') === 'true'),
    'the global table is not marked updating');
  await page.mouse.up();
  await settled(page);
  const after = await status(page);
  log(`after the release: ${after}`);
  assert.match(after, /^490,000 poses \(700 × 700\)/);
  assert.ok(!(await page.$eval('#global', (t) => t.classList.contains('updating'))));
  const design = await page.evaluate(() => window.cdprApp.designJson());
  const cli = JSON.parse(execFileSync(CDPR_BIN, ['eval', '-'], { input: design, encoding: 'utf8' })).global;
  const shown = await page.evaluate(() => ['gdi', 'gsi', 'gsm', 'wcw'].map((k) => document.getElementById('g-' + k).textContent));
  assert.deepEqual(shown, [cli.gdi, cli.gsi, cli.gsm, cli.wcw].map((v) => v.toFixed(4)), 'the page\'s globals are not the CLI\'s');
  // a key held down previews too, and its release brings the whole grid
  await page.focus('#robot');
  await page.keyboard.down('ArrowRight');
  await settle(page);
  const key = await status(page);
  await page.keyboard.up('ArrowRight');
  await settled(page);
  log(`a key held: ${key}; after its release: ${await status(page)}`);
  assert.match(key, /^preview: /);
  assert.match(await status(page), /^490,000 poses/);
  assert.deepEqual(errors, []);
  await close();
});

test('performance (printed, not asserted): the native cdpr bench of this machine, beside the page\'s figures', () => {
  const bench = process.env.CDPR_BENCH_BIN;
  if (!(bench && fs.existsSync(bench))) {
    log('PERF native cdpr bench: not run (set CDPR_BENCH_BIN to a release build of cdpr)');
    return;
  }
  for (const id of ['fig3a', 'rigid8p', 'payload3b', 'rigid8p-load']) {
    const out = execFileSync(bench, ['bench', '--n', '512', '--preset', id], { encoding: 'utf8' }).trim().split('\n');
    log(`PERF native cdpr bench --n 512 --preset ${id}: ${out.join(' | ')}`);
  }
});

// One test a preset (each within the runner's time-out): its frames at 512² and 1024².
const PRESETS = ['fig3a', 'fig3b', 'fig4a', 'fig4b', 'rigid8p', 'rigid4x', 'payload3b', 'rigid8p-load'];
for (const id of PRESETS) {
  test(`performance (printed, not asserted): ${id}, frames by mouse and keyboard at 512² and 1024², and the time to the whole grid`, async () => {
    const { page, close } = await open(env.browser, env.app.url);
    for (const n of [512, 1024]) {
      const grid = await preset(page, id, n);
      const m = await handDrag(page, 40, 60);
      const mouseSettle = await settleMs(page);
      const mouseStatus = await status(page);
      await settled(page);
      const k = await handKeys(page, 40);
      const keySettle = await settleMs(page);
      await settled(page);
      log(`PERF ${id} ${grid} mouse: frame ${stats(m.frames)}; input to frame ${stats(m.input)}; ` +
        `${m.previews}/${m.frames.length} previews; whole grid ${mouseSettle.toFixed(0)} ms after the release (${mouseStatus.replace(/ in .*/, '')})`);
      log(`PERF ${id} ${grid} keys:  frame ${stats(k.frames)}; input to frame ${stats(k.input)}; ` +
        `${k.previews}/${k.frames.length} previews; whole grid ${keySettle.toFixed(0)} ms after the last key's release (40 ms of it the wait for another)`);
    }
    await close();
  });
}
