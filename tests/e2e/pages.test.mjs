// The GitHub Pages workflow (.github/workflows/pages.yml) cannot run here: this parses it (the
// `yaml` package) and checks what it must do: build on a push to main with the tools .ci/setup
// pins (the same versions, read from both files), with the build command .ci/test runs and
// the project page's sub-path as the public URL, cache cargo and the tools, and publish dist/
// with the standard Pages actions in that order, with the permissions they need. And the
// Trunk.toml that the build reads: a relative public URL and the post_build hook that stamps
// the service worker (www/sw-version.sh).
//
//   node --test tests/e2e/pages.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import YAML from 'yaml';
import { ROOT, log } from './common.mjs';

const read = (f) => fs.readFileSync(path.join(ROOT, f), 'utf8');

/** VAR=value lines of .ci/setup. */
function setupVersions() {
  const out = {};
  for (const m of read('.ci/setup').matchAll(/^([A-Z_]+_VERSION)=(\S+)$/gm)) out[m[1]] = m[2];
  return out;
}

function workflow() {
  const doc = YAML.parseDocument(read('.github/workflows/pages.yml'));
  assert.deepEqual(doc.errors, [], `pages.yml does not parse: ${doc.errors.join('; ')}`);
  return doc.toJS();
}

const uses = (steps, action) => steps.findIndex((s) => typeof s.uses === 'string' && s.uses.startsWith(action + '@'));

test('pages.yml parses, runs on a push to main, and has the permissions Pages needs', () => {
  const wf = workflow();
  // YAML 1.1 readers take a bare `on` for true; the yaml package (1.2) keeps the key
  const on = wf.on;
  assert.ok(on && on.push, 'no push trigger');
  assert.deepEqual(on.push.branches, ['main']);
  assert.equal(wf.permissions.pages, 'write');
  assert.equal(wf.permissions['id-token'], 'write');
  assert.equal(wf.permissions.contents, 'read');
  assert.deepEqual(Object.keys(wf.jobs).sort(), ['build', 'deploy']);
  assert.deepEqual([].concat(wf.jobs.deploy.needs), ['build']);
  assert.equal(wf.jobs.deploy.environment.name, 'github-pages');
});

test('pages.yml builds with the tool versions .ci/setup pins, as .ci/test builds, and deploys dist/', () => {
  const wf = workflow();
  const pinned = setupVersions();
  log(`.ci/setup pins ${JSON.stringify(pinned)}; pages.yml env ${JSON.stringify(wf.env)}`);
  for (const k of ['TRUNK_VERSION', 'WASM_BINDGEN_VERSION']) {
    assert.ok(pinned[k], `.ci/setup has no ${k}`);
    assert.equal(String(wf.env[k]), pinned[k], `pages.yml ${k} ${wf.env[k]}, .ci/setup ${pinned[k]}`);
  }
  const steps = wf.jobs.build.steps;
  const runs = steps.map((s) => s.run || '').join('\n');
  // the tools, at those versions (through the env above)
  assert.match(runs, /cargo install --locked trunk --version "\$TRUNK_VERSION"/);
  assert.match(runs, /cargo install wasm-bindgen-cli --version "\$WASM_BINDGEN_VERSION"/);
  assert.match(runs, /--target wasm32-unknown-unknown/);
  // the build .ci/test runs, with the project page's sub-path
  assert.match(read('.ci/test'), /trunk build --release/);
  const build = steps.find((s) => /trunk build/.test(s.run || ''));
  assert.ok(build, 'no trunk build step');
  assert.equal(build.run.trim(), 'trunk build --release --public-url "/${{ github.event.repository.name }}/"');
  // caches: cargo's registry and target/, and the installed tools keyed by their versions
  const caches = steps.filter((s) => uses([s], 'actions/cache') === 0);
  const paths = caches.map((s) => s.with.path).join('\n');
  for (const p of ['~/.cargo/registry', 'target', '~/.cargo/bin/trunk', '~/.cargo/bin/wasm-bindgen']) {
    assert.ok(paths.includes(p), `nothing caches ${p}`);
  }
  const toolCache = caches.find((s) => s.with.path.includes('trunk'));
  assert.match(toolCache.with.key, /TRUNK_VERSION/);
  assert.match(toolCache.with.key, /WASM_BINDGEN_VERSION/);
  // the standard Pages actions, in order
  const order = ['actions/checkout', 'actions/configure-pages', 'actions/upload-pages-artifact'].map((a) => uses(steps, a));
  log(`build steps: ${steps.map((s) => s.name).join(' | ')}`);
  assert.ok(order.every((i) => i >= 0), `missing one of the actions: ${order}`);
  assert.ok(order[0] < order[1] && order[1] < steps.indexOf(build) && steps.indexOf(build) < order[2], 'steps out of order');
  assert.equal(steps[order[2]].with.path, 'dist');
  assert.ok(uses(wf.jobs.deploy.steps, 'actions/deploy-pages') >= 0, 'no deploy-pages step');
});

test('Trunk.toml: a relative public URL, and the post_build hook that stamps sw.js', () => {
  const t = read('Trunk.toml');
  assert.match(t, /^public_url = "\.\/"$/m);
  assert.match(t, /\[\[hooks\]\]\s*\nstage = "post_build"\s*\ncommand = "sh"\s*\ncommand_arguments = \["www\/sw-version\.sh"\]/);
  assert.ok(fs.existsSync(path.join(ROOT, 'www/sw-version.sh')));
  assert.match(read('www/index.html'), /<link data-trunk rel="copy-file" href="sw.js">/);
});
