// The page's grid workers (www/workers.js) wired to the App: started once at boot, kicked after
// every edit. ?workers=N (0 or 1: one thread) overrides navigator.hardwareConcurrency.

import { GridPool } from "./workers.js";

let pool = null;
let theApp = null;

function wanted() {
  const q = new URLSearchParams(location.search).get("workers");
  if (q !== null && /^\d+$/.test(q)) return Math.min(16, Number(q));
  return Math.min(16, navigator.hardwareConcurrency || 1);
}

/** Starts one worker per core for `app`; on failure the App keeps computing on this thread. */
export async function startGridPool(app, module, { refresh, notice }) {
  theApp = app;
  pool = await GridPool.create(wanted(), module);
  if (!pool) return;
  app.setWorkers(pool.size);
  pool.onDone = (err) => {
    if (err) notice(err.message || String(err));
    refresh();
  };
  pool.onError = (err) => {
    pool.terminate();
    pool = null;
    app.setWorkers(0);
    notice("The grid workers failed (" + err.message + "): the maps are computed on one thread.");
    refresh();
  };
  refresh();
}

/** Sends pending maps to the workers (nothing without a pool, or while a job is out). */
export function kickGrid() {
  if (pool && theApp) pool.kick(theApp);
}
