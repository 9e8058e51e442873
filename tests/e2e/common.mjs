// Shared setup of the end-to-end tests in tests/e2e/*.test.mjs (e2e.mjs takes its paths and flags): the
// paths, headless Chromium, a page opened on the served dist/, waiting for the page to settle,
// canvas statistics, the error shown at a field, and the statistics of timings.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serveDir } from './server.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
export const ROOT = path.resolve(HERE, '../..');
export const DIST = process.env.CDPR_DIST || path.join(ROOT, 'dist');
export const CDPR_BIN = process.env.CDPR_BIN || path.join(ROOT, 'target/debug/cdpr');
export const SHOTS = path.join(ROOT, 'www/assets');
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
// No sandbox as root, and no background networking on the closed network (e2e.mjs uses these too).
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--headless',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];
const READY_TIMEOUT = 30_000;

export const log = (...a) => console.log('   ', ...a);

/** Serves dist/ (under `prefix`, '/' by default: see serveDir) and launches Chromium:
 * `{browser, app: {url, close, setRoot}, close()}`. */
export async function start({ prefix = '/' } = {}) {
  if (!fs.existsSync(path.join(DIST, 'index.html'))) {
    throw new Error(`${DIST}/index.html missing: run trunk build --release`);
  }
  const app = await serveDir(DIST, { prefix });
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  log(`serving ${DIST} at ${app.url}; chromium ${browser.version()}`);
  return { browser, app, close: async () => { await browser.close(); await app.close(); } };
}

/** Opens `url` in a fresh context (clipboard allowed); collects console errors. */
export async function open(browser, url, { viewport = { width: 1400, height: 1000 } } = {}) {
  const ctx = await browser.newContext({ viewport, acceptDownloads: true });
  const origin = new URL(url).origin;
  await ctx.grantPermissions(['clipboard-read', 'clipboard-write'], { origin });
  const page = await ctx.newPage();
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.location().url.endsWith('/favicon.ico')) errors.push(`console.error: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
  await page.goto(url);
  await page.waitForFunction(() => window.cdprReady === true, null, { timeout: READY_TIMEOUT });
  return { page, ctx, errors, close: () => ctx.close() };
}

/** Waits until the page has drawn what the last edit changed. */
export async function settle(page) {
  await page.evaluate(
    () => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(resolve, 0)))),
  );
}

/** How many distinct colours a canvas has, and the share of pixels off its commonest colour. */
export async function canvasStats(page, selector) {
  return page.evaluate((sel) => {
    const c = document.querySelector(sel);
    if (!c || !c.width || !c.height) return { missing: !c, colours: 0, nonBackground: 0 };
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = (d[i] << 24) | (d[i + 1] << 16) | (d[i + 2] << 8) | d[i + 3];
      counts.set(k, (counts.get(k) || 0) + 1);
    }
    let top = 0;
    for (const v of counts.values()) top = Math.max(top, v);
    const n = c.width * c.height;
    return { width: c.width, height: c.height, colours: counts.size, nonBackground: (n - top) / n };
  }, selector);
}

/** The message shown at an input (its described-by error slot), or null. */
export async function fieldError(input) {
  return input.evaluate((el) => {
    for (const id of (el.getAttribute('aria-describedby') || '').split(/\s+/).filter(Boolean)) {
      const e = document.getElementById(id);
      if (e && e.textContent.trim()) return e.textContent.trim();
    }
    return null;
  });
}

export function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor((s.length - 1) / 2)];
}

export function percentile(xs, p) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)];
}
