// The page's grid workers (www/workers.js) wired to the App: started once at boot, kicked after
// every edit. One thread per core: this page's and navigator.hardwareConcurrency - 1 workers,
// for the designs slow enough to gain from them; ?workers=N (0: this thread alone) sets the
// count of workers and sends every design to them.

import { GridPool } from "./workers.js";

let pool = null;
let theApp = null;

// ?workers=N: that many workers, for every design; by default one per core but this one,
// used for the designs that would take this thread 20 ms or more (WORKERS_FROM_MS)
function asked() {
  const q = new URLSearchParams(location.search).get("workers");
  return q !== null && /^\d+$/.test(q) ? Math.min(15, Number(q)) : null;
}

function wanted() {
  return asked() ?? Math.min(15, (navigator.hardwareConcurrency || 1) - 1);
}

/** Starts a worker for each core but one for `app`; on failure the App keeps computing on this thread. */
export async function startGridPool(app, module, { refresh, notice }) {
  theApp = app;
  pool = await GridPool.create(wanted(), module);
  if (!pool) return;
  app.setAlwaysWorkers(asked() !== null);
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
