// The page's grid pool: the page's own thread and one module worker per other core
// (navigator.hardwareConcurrency - 1), each worker with its own instance of the wasm module,
// computing bands of the grid's rows (www/grid-worker.js). The App (src/session/workers.rs)
// says what to compute (takeJob: band 0 for this thread, one band per worker), computes band 0
// itself (runBand) while the workers compute theirs, and assembles the bands; one job is out
// at a time, and edits made meanwhile wait as one pending design (the latest), so a drag never
// queues work. Without workers (or on one core) the App computes on this thread alone.

export class GridPool {
  /** A pool of `n` workers sharing the compiled `module`; null if workers are not available. */
  static async create(n, module) {
    if (typeof Worker === "undefined" || !(n >= 1)) return null;
    const workers = [];
    try {
      for (let k = 0; k < n; k++) workers.push(new Worker(new URL("grid-worker.js", document.baseURI), { type: "module" }));
      await Promise.all(workers.map((w) => new Promise((resolve, reject) => {
        w.onmessage = (ev) => (ev.data.type === "ready" ? resolve() : reject(new Error(ev.data.message)));
        w.onerror = (e) => reject(new Error(e.message || "the grid worker did not start"));
        w.postMessage({ type: "init", module });
      })));
    } catch (e) {
      for (const w of workers) w.terminate();
      console.warn("grid workers unavailable, computing on one thread:", e.message);
      return null;
    }
    return new GridPool(workers);
  }

  constructor(workers) {
    this.workers = workers;
    this.job = null;
    this.onDone = () => {};
    this.onError = () => {};
    ({ port1: this.ping, port2: this.pong } = new MessageChannel());
    for (const w of workers) w.onmessage = (ev) => this.receive(ev.data);
  }

  get size() {
    return this.workers.length;
  }

  /** Sends the App's next job out, if one is due and none is out. */
  kick(app) {
    if (this.job) return;
    const job = app.takeJob();
    if (!job) return;
    this.app = app;
    const t0 = performance.now();
    this.job = { generation: job.generation, left: job.bands.length - 1, t0, starts: job.bands.map((b) => b[0]) };
    job.bands.slice(1).forEach(([start, end], k) =>
      this.workers[k].postMessage({ type: "band", generation: job.generation, design: job.design, start, end }));
    // this thread's band, while the workers compute theirs; each thread's time shares out
    // the next job's rows. After its band this thread has the frame to render (and whatever
    // else is queued), and a worker's band that came back meanwhile would wait: a message to
    // itself tells when it is free again (bandLag), and the next split gives it that much
    // less to compute.
    const [start, end] = job.bands[0];
    try {
      const t1 = performance.now();
      app.runBand(job.generation, start, end);
      const t2 = performance.now();
      app.bandTime(0, end - start, t2 - t1);
      this.ping.onmessage = () => app.bandLag(performance.now() - t2);
      this.pong.postMessage(null);
    } catch (e) {
      this.job = null;
      this.onError(e);
      return;
    }
    if (this.job.left === 0) this.finish(); // a grid too small for the workers
  }

  receive(msg) {
    const job = this.job;
    if (!job || msg.generation !== job.generation) return;
    if (msg.type === "error") {
      this.job = null;
      this.onError(new Error(msg.message));
      return;
    }
    this.app.putBand(job.generation, msg.start, msg.end, msg.band);
    this.app.bandTime(job.starts.indexOf(msg.start), msg.end - msg.start, msg.ms);
    if (--job.left === 0) this.finish();
  }

  /** Shows the job's maps once every band is back, then sends out the next job. */
  finish() {
    const job = this.job;
    this.job = null;
    let err = null;
    try {
      this.app.finishJob(job.generation, performance.now() - job.t0);
    } catch (e) {
      err = e;
    }
    this.onDone(err);
    this.kick(this.app);
  }

  terminate() {
    for (const w of this.workers) w.terminate();
    this.workers = [];
  }
}
