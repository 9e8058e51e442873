// The app offline: registers the service worker (www/sw.js, scoped to the page's own folder, so
// the page works under any sub-path such as https://USER.github.io/REPO/) and, when a new
// release has been installed beside the running one, offers to reload into it (#update). The
// worker never takes over a running tab by itself: a tab keeps one release's files.
//
// For scripts and tests: window.cdprOffline = {ready: Promise<registration | null>,
// version(): Promise<string | null>} (the active worker's cache name).

const $ = (id) => document.getElementById(id);

function prompt(reg) {
  const box = $("update");
  if (!box || !reg.waiting) return;
  const b = document.createElement("button");
  b.type = "button";
  b.id = "update-reload";
  b.textContent = "Reload";
  b.addEventListener("click", () => {
    b.disabled = true;
    reg.waiting?.postMessage("skip-waiting");
  });
  box.replaceChildren("A new version of this page is ready. ", b);
  box.hidden = false;
}

async function register() {
  if (!("serviceWorker" in navigator) || !window.isSecureContext) return null;
  const sw = navigator.serviceWorker;
  const url = new URL("sw.js", document.baseURI);
  let reg;
  try {
    reg = await sw.register(url, { scope: new URL("./", document.baseURI).pathname });
  } catch (e) {
    // refused (a sandboxed frame, storage off, a host that does not serve sw.js): the page
    // works online as before
    console.warn("offline copy unavailable:", e.message || String(e));
    return null;
  }
  const hadController = !!sw.controller;
  sw.addEventListener("controllerchange", () => {
    if (hadController) location.reload();
  });
  const watch = (w) => w?.addEventListener("statechange", () => {
    if (w.state === "installed" && sw.controller) prompt(reg);
  });
  if (reg.waiting && sw.controller) prompt(reg);
  watch(reg.installing);
  reg.addEventListener("updatefound", () => watch(reg.installing));
  return reg;
}

async function version() {
  const sw = navigator.serviceWorker;
  const w = sw?.controller;
  if (!w) return null;
  return new Promise((resolve) => {
    const t = setTimeout(() => resolve(null), 2000);
    sw.addEventListener("message", function on(ev) {
      if (ev.data?.type !== "version") return;
      sw.removeEventListener("message", on);
      clearTimeout(t);
      resolve(ev.data.cache);
    });
    sw.startMessages();
    w.postMessage("version");
  });
}

window.cdprOffline = { ready: register(), version };
