// The page's service worker: the app offline. On install it caches every file of the build
// (ASSETS) in a cache named after the build (VERSION), and answers the page's requests from that
// cache first, so that a second visit needs no network at all (a share link is the page's own
// address with a #fragment or ?query, answered by the cached page). A new release has a new
// VERSION, so the browser installs its worker beside the old one; it waits until the reader
// says so (the page's "Reload" prompt, www/offline.js, posts "skip-waiting") or until every tab
// of the old one is closed, so that one tab never mixes two releases' files (the wasm module and
// the cdpr.js that a worker imports must be the same build). On activation the caches of
// other releases are deleted.
//
// The two constants below are written by the Trunk post_build hook (www/sw-version.sh) into
// dist/sw.js: VERSION, a hash of the build's files, and ASSETS, their paths. Unbuilt (as here,
// or under `trunk serve` without the hook) the worker caches the page alone and the rest as
// it is fetched.
const VERSION = "dev";
const ASSETS = ["./"];

const PREFIX = "cdpr-";
const CACHE = PREFIX + VERSION;

self.addEventListener("install", (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    // no-cache: past the HTTP cache, so that a release never caches another's file
    await cache.addAll(ASSETS.map((a) => new Request(new URL(a, self.registration.scope), { cache: "no-cache" })));
  })());
});

self.addEventListener("activate", (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) {
      if (key.startsWith(PREFIX) && key !== CACHE) await caches.delete(key);
    }
    await self.clients.claim();
  })());
});

self.addEventListener("message", (event) => {
  if (event.data === "skip-waiting") self.skipWaiting();
  else if (event.data === "version") event.source?.postMessage({ type: "version", version: VERSION, cache: CACHE });
});

self.addEventListener("fetch", (event) => {
  const req = event.request;
  if (req.method !== "GET") return;
  const url = new URL(req.url);
  if (url.origin !== self.location.origin || !url.href.startsWith(self.registration.scope)) return;
  event.respondWith(answer(req, url));
});

async function answer(req, url) {
  const cache = await caches.open(CACHE);
  // A page (the app at its address, a share link's ?query): the cached page.
  if (req.mode === "navigate") {
    const hit = (await cache.match(req, { ignoreSearch: true })) || (await cache.match(new URL("./", self.registration.scope)));
    if (hit) return hit;
    return fetch(req);
  }
  const hit = await cache.match(req, { ignoreSearch: true, ignoreVary: true });
  if (hit) return hit;
  const res = await fetch(req);
  // Unbuilt (VERSION "dev"), what the page fetches is cached as it goes.
  if (VERSION === "dev" && res.ok && url.search === "") await cache.put(req, res.clone());
  return res;
}
