// End to end, the published page (issue 18, part 2): dist/ served under a sub-path (/cdpr/, as a
// project page at https://USER.github.io/cdpr/) starts, draws its maps, fetches nothing outside
// its folder, opens a share link and gives an Embed snippet with the sub-path; after a first
// visit it works offline (the service worker's cache: a reload, a share link in a new tab, the
// explorer's workers); the manifest makes it installable (Chromium's own installability check);
// and a new release (a changed file, stamped again by the build's hook, www/sw-version.sh)
// is offered, replaces the cache and deletes the old one.
//
// Run after `trunk build --release`:  node --test tests/e2e/offline.test.mjs
import { test, before, after, beforeEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { CHROMIUM, CHROMIUM_ARGS, DIST, ROOT, canvasStats, log, start } from './common.mjs';

const PREFIX = '/cdpr/';
const MAPS = ['dexterity', 'stiffness_index', 'stiffness_magnitude', 'wrench_closure'];
const READY = 30_000;
const MISSING = 'not-in-the-cache.txt';

let env;
before(async () => {
  env = await start({ prefix: PREFIX });
});
after(async () => {
  await env?.close();
});
beforeEach(() => env.app.setRoot(DIST)); // a test that failed offline leaves the next one served

/** Opens `url` in `ctx` (a new context when null); records console errors, failed requests and
 * every URL the page asked for. */
async function visit(url, ctx = null) {
  const context = ctx ?? (await env.browser.newContext({ viewport: { width: 1400, height: 1000 } }));
  const page = await context.newPage();
  const errors = [];
  const urls = [];
  page.on('console', (m) => {
    // the offline check's own fetch of a file the cache does not hold fails on purpose
    if (m.type() === 'error' && !`${m.text()} ${m.location().url}`.includes(MISSING)) errors.push(`console.error: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
  page.on('request', (r) => urls.push(r.url()));
  page.on('response', (r) => {
    if (r.status() >= 400 && !r.url().includes(MISSING)) errors.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  await page.goto(url);
  await ready(page);
  return { page, ctx: context, errors, urls };
}

async function ready(page) {
  await page.waitForFunction(() => window.cdprReady === true, null, { timeout: READY });
  await page.waitForFunction(() => !window.cdprBusy, null, { timeout: READY });
}

async function assertMapsDrawn(page, label) {
  for (const m of MAPS) {
    const s = await canvasStats(page, `#map-${m}`);
    log(`${label} #map-${m}: ${s.width}x${s.height}, ${s.colours} colours, ${(100 * s.nonBackground).toFixed(1)}% drawn`);
    // as e2e.mjs: the wrench-closure map has its two colours, axes and colour bar; the others a ramp
    assert.ok(s.colours >= (m === 'wrench_closure' ? 4 : 24), `${label}: #map-${m} looks blank (${s.colours} colours)`);
    assert.ok(s.nonBackground > 0.1, `${label}: #map-${m} looks blank`);
  }
}

async function globals(page) {
  return page.evaluate(() => ['g-name', 'g-gdi', 'g-gsi', 'g-gsm', 'g-wcw'].map((id) => document.getElementById(id).textContent.trim()));
}

/** A share link of the page's state, as the Copy link button writes it into the address bar. */
async function shareLink(page) {
  await page.evaluate(() => {
    navigator.clipboard.writeText = () => Promise.reject(new Error('no clipboard in the test'));
  });
  await page.click('#copy-link');
  await page.click('#embed-close');
  return page.url();
}

/** Waits for the service worker to be active and in control; the cache names. */
async function offlineReady(page) {
  return page.evaluate(async () => {
    await navigator.serviceWorker.ready;
    if (!navigator.serviceWorker.controller) {
      await new Promise((r) => navigator.serviceWorker.addEventListener('controllerchange', r, { once: true }));
    }
    return caches.keys();
  });
}

/** The network off for `ctx`; and, should a request get past that (the browser context's
 * offline emulation and a service worker's own fetches), the server answers 404 to all. */
async function goOffline(ctx) {
  await ctx.setOffline(true);
  env.app.setRoot(fs.mkdtempSync(path.join(os.tmpdir(), 'cdpr-nothing-')));
}

/** The VERSION a built sw.js was stamped with. */
function stamped(dir) {
  const m = /^const VERSION = "([0-9a-f]{16})";$/m.exec(fs.readFileSync(path.join(dir, 'sw.js'), 'utf8'));
  assert.ok(m, `${dir}/sw.js is not stamped with a version: was it built by trunk build (the post_build hook)?`);
  return m[1];
}

test('dist/ served under /cdpr/: the page starts, fetches only under /cdpr/, draws its maps, opens a share link; Embed gives the sub-path', async () => {
  const url = env.app.url;
  assert.ok(url.endsWith(PREFIX), url);
  const { page, ctx, errors, urls } = await visit(url);
  await assertMapsDrawn(page, 'under /cdpr/');
  const origin = new URL(url).origin;
  const outside = urls.filter((u) => u.startsWith(origin) && !u.startsWith(url));
  log(`${urls.length} requests, ${outside.length} outside ${PREFIX}`);
  assert.deepEqual(outside, [], 'requests outside the sub-path');
  // The worker scripts and the wasm were fetched from the sub-path (relative URLs all).
  for (const f of ['cdpr.js', 'cdpr_bg.wasm', 'app.js', 'style.css']) {
    assert.ok(urls.includes(url + f), `${f} was not fetched from ${url}`);
  }

  await page.selectOption('#preset', 'fig4a');
  await ready(page);
  const before = await globals(page);
  const link = await shareLink(page);
  log(`share link ${link.slice(0, 80)}… (${link.length} characters)`);
  assert.ok(link.startsWith(url + '#v') || link.startsWith(url + '?'), `the share link leaves the sub-path: ${link}`);

  await page.click('#embed');
  const snippet = await page.inputValue('#embed-code');
  log(`embed snippet: ${snippet.slice(0, 100)}…`);
  const src = /src="([^"]+)"/.exec(snippet)?.[1]?.replace(/&amp;/g, '&');
  assert.ok(src && src.startsWith(url + '?embed#'), `the embed snippet does not point into ${url}: ${src}`);

  const other = await visit(link);
  assert.deepEqual(await globals(other.page), before, 'the share link does not restore the design');
  await assertMapsDrawn(other.page, 'share link under /cdpr/');
  const framed = await visit(src);
  assert.ok(await framed.page.evaluate(() => document.body.classList.contains('embed')), 'the embed link is not in embed mode');
  assert.deepEqual((await globals(framed.page)).slice(1), before.slice(1), 'the embed link shows another design');
  // the folder's address without its slash, as typed, goes to the page (GitHub Pages redirects)
  const bare = await visit(url.slice(0, -1));
  assert.equal(bare.page.url(), url);
  for (const p of [other, framed, bare]) {
    assert.deepEqual(p.errors, [], p.errors.join('\n'));
    await p.ctx.close();
  }
  assert.deepEqual(errors, [], errors.join('\n'));
  await ctx.close();
});

test('offline after one visit: reload, a share link in a new tab, the explorer, all from the service worker cache', async () => {
  const { page, ctx, errors } = await visit(env.app.url);
  const keys = await offlineReady(page);
  const version = stamped(DIST);
  log(`caches ${JSON.stringify(keys)}; dist/sw.js version ${version}`);
  assert.deepEqual(keys, [`cdpr-${version}`]);
  // every file of the build is in the cache
  const cached = await page.evaluate(async (name) => (await (await caches.open(name)).keys()).map((r) => r.url), keys[0]);
  const files = fs.readdirSync(DIST, { recursive: true }).filter((f) => fs.statSync(path.join(DIST, f)).isFile() && f !== 'sw.js');
  for (const f of files) assert.ok(cached.includes(env.app.url + f.split(path.sep).join('/')), `${f} is not cached`);
  log(`${cached.length} entries cached for ${files.length} files of dist/ (sw.js is the browser's own)`);

  await page.selectOption('#preset', 'fig3b');
  await ready(page);
  const want = await globals(page);
  const link = await shareLink(page);

  await goOffline(ctx);
  const probe = await page.evaluate((missing) => fetch(missing).then((r) => `HTTP ${r.status}`, (e) => `failed: ${e.message}`), MISSING);
  log(`offline, a file outside the cache: ${probe}`);
  assert.doesNotMatch(probe, /HTTP 200/);

  await page.reload();
  await ready(page);
  await assertMapsDrawn(page, 'offline reload');

  const tab = await ctx.newPage();
  const tabErrors = [];
  tab.on('pageerror', (e) => tabErrors.push(e.message));
  tab.on('console', (m) => m.type() === 'error' && tabErrors.push(m.text()));
  await tab.goto(link);
  await ready(tab);
  await assertMapsDrawn(tab, 'offline share link');
  const got = await globals(tab);
  log(`offline share link: ${JSON.stringify(got)} (online ${JSON.stringify(want)})`);
  assert.deepEqual(got, want);
  // the explorer's workers start from the cache too
  const run = await tab.evaluate(() => window.cdprExplore.run({ actuators: 3, n: 32 }));
  log(`offline explorer run: ${run.count} candidates in ${run.ms?.toFixed(0)} ms`);
  assert.ok(run.count > 0 && !run.cancelled);
  assert.deepEqual(tabErrors, [], tabErrors.join('\n'));
  assert.deepEqual(errors, [], errors.join('\n'));
  await ctx.close();
});

test('the web app manifest: Chromium finds the page installable; its icons load at their sizes', async () => {
  // A profile of its own: Chromium installs nothing from an incognito context, which a
  // browser.newContext() is.
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'cdpr-profile-'));
  const ctx = await chromium.launchPersistentContext(profile, { executablePath: CHROMIUM, args: CHROMIUM_ARGS, headless: true });
  const { page, errors } = await visit(env.app.url, ctx);
  await offlineReady(page);
  const cdp = await ctx.newCDPSession(page);
  const { installabilityErrors } = await cdp.send('Page.getInstallabilityErrors');
  log(`installability errors: ${JSON.stringify(installabilityErrors)}`);
  assert.deepEqual(installabilityErrors, []);
  const manifest = await page.evaluate(async () => (await fetch(document.querySelector('link[rel=manifest]').href)).json());
  assert.equal(new URL(manifest.start_url, env.app.url).href, env.app.url);
  assert.equal(new URL(manifest.scope, env.app.url).href, env.app.url);
  for (const icon of manifest.icons) {
    const got = await page.evaluate(async (src) => {
      const r = await fetch(src);
      const b = new Uint8Array(await r.arrayBuffer());
      const png = b[1] === 0x50 && b[2] === 0x4e && b[3] === 0x47;
      const be = (o) => ((b[o] << 24) | (b[o + 1] << 16) | (b[o + 2] << 8) | b[o + 3]) >>> 0;
      return { status: r.status, type: r.headers.get('content-type'), png, size: png ? `${be(16)}x${be(20)}` : null, bytes: b.length };
    }, icon.src);
    log(`icon ${icon.src} (${icon.sizes}): ${JSON.stringify(got)}`);
    assert.equal(got.status, 200);
    if (icon.type === 'image/png') {
      assert.ok(got.png, `${icon.src} is not a PNG`);
      assert.equal(got.size, icon.sizes, `${icon.src} is ${got.size}, the manifest says ${icon.sizes}`);
    }
  }
  assert.deepEqual(errors, [], errors.join('\n'));
  await ctx.close();
  fs.rmSync(profile, { recursive: true, force: true });
});

test('a new release replaces the cache: its worker is offered, takes over on Reload, and the old cache is deleted', async () => {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'cdpr-release-'));
  const [one, two, again] = ['one', 'two', 'again'].map((d) => path.join(tmp, d));
  for (const d of [one, two, again]) fs.cpSync(DIST, d, { recursive: true });
  const hook = path.join(ROOT, 'www/sw-version.sh');
  // release two: one file changed, stamped by the build's own hook
  fs.appendFileSync(path.join(two, 'app.js'), '\n// release two (offline.test.mjs)\n');
  execFileSync('sh', [hook, two], { encoding: 'utf8' });
  execFileSync('sh', [hook, again], { encoding: 'utf8' });
  const [v1, v2, v1again] = [one, two, again].map(stamped);
  log(`versions: release one ${v1}, release two ${v2}, release one stamped again ${v1again}`);
  assert.equal(v1again, v1, 'the same files give another version');
  assert.notEqual(v2, v1, 'a changed file keeps the version');

  env.app.setRoot(one);
  const { page, ctx, errors } = await visit(env.app.url);
  try {
    assert.deepEqual(await offlineReady(page), [`cdpr-${v1}`]);
    env.app.setRoot(two);
    // The next visit is answered from release one's cache; the browser checks sw.js, installs
    // release two's worker beside it and the page offers it.
    await page.reload();
    await ready(page);
    await page.waitForSelector('#update-reload', { state: 'visible', timeout: 30_000 });
    log(`offered: "${(await page.textContent('#update')).trim()}"`);
    assert.doesNotMatch(await page.evaluate(async () => (await fetch('app.js')).text()), /release two/, 'release two served before Reload');
    await Promise.all([page.waitForEvent('load'), page.click('#update-reload')]);
    await ready(page);
    const keys = await page.evaluate(() => caches.keys());
    const version = await page.evaluate(() => window.cdprOffline.version());
    const appJs = await page.evaluate(async () => (await fetch('app.js')).text());
    log(`after Reload: caches ${JSON.stringify(keys)}, active worker ${version}`);
    assert.deepEqual(keys, [`cdpr-${v2}`], 'the old cache is kept or the new one missing');
    assert.equal(version, `cdpr-${v2}`);
    assert.match(appJs, /release two/);
    await assertMapsDrawn(page, 'release two');
    // and release two works offline as well
    await goOffline(ctx);
    await page.reload();
    await ready(page);
    await assertMapsDrawn(page, 'release two offline');
    assert.deepEqual(errors, [], errors.join('\n'));
  } finally {
    env.app.setRoot(DIST);
    await ctx.close();
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});
