// rgeofield's tile pool: a renderer (renderer.js's interface) drawing tiles in module workers
// (pool-worker.js), each holding its own copy of the field a map layer draws, so that the main
// thread does not render. The layers use one by default (layer-core.js; `workers: 0` keeps the
// main-thread renderer).
//
// A worker's copy is made from what the layer's field is made of (the renderer's `made`: the data
// as given — texts stay texts —, the load options, the temporary units with their versions, the
// `at` drawn). The pool remembers what each worker holds; a tile handed to a worker carries, in
// the same message, the changes that bring its copy up to the field the tile was asked for (new
// data, the units removed and upserted since, a new `at`), applied before the tile is drawn: no
// tile is drawn from a field older than the one it was asked for. Pixel buffers come back
// transferred. Tiles wait in the pool's queue until a worker is free; a tile whose signal is
// aborted (the map pruned it) leaves the queue without being drawn. A worker that crashes rejects
// its tile and every tile waiting with one Error, and is replaced at the next tile (when its script
// could not run at all, later tiles fail with that Error until dispose()); one that cannot load
// the wasm or the data answers its tiles with one Error. The layers show
// such errors as `dataerror` (tile-scheduler.js).
//
// A Field given as it is (no data to copy) is drawn on the calling thread (MainThreadRenderer).
import { MainThreadRenderer } from "./renderer.js";

/** Workers of a pool by default: one core left to the page, at most 4 (at least 1). */
export function defaultWorkers() {
  const cores = globalThis.navigator?.hardwareConcurrency || 2;
  return Math.max(1, Math.min(cores - 1, 4));
}

/** Whether this environment can run the pool (module workers). */
export function canUseWorkers() {
  return typeof Worker === "function" && typeof URL === "function";
}

/** What a worker is to be brought to: a copy of `made` taken when a tile was asked for. */
function snapshotOf(made) {
  return {
    data: made.data,
    load: made.load,
    loadKey: JSON.stringify(made.load ?? {}),
    live: new Map([...made.live].map(([id, entry]) => [id, entry])),
    at: made.at ? { ...made.at } : null,
    atKey: JSON.stringify(made.at ?? null),
  };
}

/** The changes bringing a worker holding `held` to `want` (both snapshots' shapes); updates `held`. */
function syncFor(held, want) {
  const sync = { remove: [], upsert: [] };
  if (held.data !== want.data || held.loadKey !== want.loadKey) {
    sync.load = { data: want.data, options: want.load };
    Object.assign(held, { data: want.data, loadKey: want.loadKey, live: new Map(), atKey: undefined });
  }
  for (const id of held.live.keys()) if (!want.live.has(id)) sync.remove.push(id);
  for (const [id, entry] of want.live) {
    if (held.live.get(id) !== entry.version) sync.upsert.push([id, entry.feature, entry.options ?? null]);
  }
  held.live = new Map([...want.live].map(([id, entry]) => [id, entry.version]));
  if (held.atKey !== want.atKey) {
    sync.at = { at: want.at };
    held.atKey = want.atKey;
  }
  return sync;
}

export class WorkerPool {
  /**
   * `workers`: how many (default defaultWorkers()); `workerUrl`: the worker's script (default
   * pool-worker.js beside this file); `wasmUrl`: the wasm the workers load (default: the
   * package's, beside rgeofield.js).
   */
  constructor({ workers = defaultWorkers(), workerUrl = null, wasmUrl = null } = {}) {
    if (!Number.isInteger(workers) || workers < 1) throw new RangeError(`WorkerPool takes workers ≥ 1, found ${workers}`);
    this.size = workers;
    this._workerUrl = workerUrl;
    this._wasmUrl = wasmUrl;
    this._slots = []; // { worker, held (what its copy is made of), job (the tile it draws), answered }
    this._queue = [];
    this._broken = null; // the Error of a worker that could not start: later tiles fail with it
    this._failure = null; // { said, error }: the last failure a worker answered with
    this._nextId = 1;
    this._snapshot = { version: null, data: undefined, live: null, value: null };
    this._fallback = new MainThreadRenderer();
    /**
     * Tiles asked for, handed to a worker, left the queue before their turn (their signal
     * aborted), drawn, and failed.
     */
    this.stats = { requested: 0, started: 0, cancelled: 0, drawn: 0, failed: 0 };
  }

  render(z, x, y, size, options = {}) {
    const { version, ramp, made, signal } = options;
    if (!made || made.data == null) return this._fallback.render(z, x, y, size, options);
    if (signal?.aborted) return Promise.reject(signal.reason);
    this.stats.requested++;
    if (this._broken) {
      this.stats.failed++;
      return Promise.reject(this._broken);
    }
    const want = this._snapshotAt(version, made);
    return new Promise((resolve, reject) => {
      const job = { z, x, y, size, key: `${z}/${x}/${y}/${size}`, ramp, want, resolve, reject, signal, onAbort: null };
      job.onAbort = () => {
        const i = this._queue.indexOf(job);
        if (i >= 0) {
          this._queue.splice(i, 1);
          this.stats.cancelled++;
        }
        reject(signal.reason); // a tile being drawn: its pixels, when they come, are not wanted
      };
      signal?.addEventListener("abort", job.onAbort, { once: true });
      this._queue.push(job);
      this._pump();
    });
  }

  /** Lets go of the workers (started again by the next tile); tiles waiting are rejected. */
  dispose() {
    const error = new DOMException("the tile pool was disposed", "AbortError");
    for (const slot of this._slots) slot.worker.terminate();
    for (const slot of this._slots) if (slot.job) this._settle(slot.job, error);
    this._slots = [];
    for (const job of this._queue.splice(0)) this._settle(job, error);
    this._broken = null;
  }

  /** One snapshot per version of what is drawn (the version grows with every change of it). */
  _snapshotAt(version, made) {
    const s = this._snapshot;
    // The data and the temporary units by identity too: layers sharing a pool count versions apart.
    if (s.version !== version || s.data !== made.data || s.live !== made.live || version == null) {
      this._snapshot = { version, data: made.data, live: made.live, value: snapshotOf(made) };
    }
    return this._snapshot.value;
  }

  /**
   * Hands waiting tiles to free workers, starting workers up to `size`. A tile asked for again
   * while its earlier render runs waits for it, so that the renders of one tile finish in the
   * order asked (a map showing whichever answer comes last shows the newest).
   */
  _pump() {
    while (this._queue.length) {
      const busy = new Set(this._slots.filter((s) => s.job).map((s) => s.job.key));
      const next = this._queue.findIndex((job) => !busy.has(job.key));
      if (next < 0) return;
      let slot = this._slots.find((s) => !s.job);
      if (!slot && this._slots.length < this.size) slot = this._start();
      if (!slot) return;
      const [job] = this._queue.splice(next, 1);
      slot.job = job;
      job.id = this._nextId++;
      this.stats.started++;
      const { z, x, y, size, ramp } = job;
      slot.worker.postMessage({ id: job.id, sync: syncFor(slot.held, job.want), z, x, y, size, ramp });
    }
  }

  _start() {
    const worker = this._workerUrl
      ? new Worker(this._workerUrl, { type: "module", name: "rgeofield tiles" })
      : new Worker(new URL("./pool-worker.js", import.meta.url), { type: "module", name: "rgeofield tiles" });
    const slot = { worker, held: { data: undefined, loadKey: null, live: new Map(), atKey: undefined }, job: null, answered: false };
    worker.postMessage({ type: "init", wasm: this._wasmUrl ? String(this._wasmUrl) : null });
    worker.addEventListener("message", (e) => this._onAnswer(slot, e.data));
    const fail = (e) => this._onFailure(slot, new Error(`a tile worker failed: ${e.message || "its script could not load or run"}`));
    worker.addEventListener("error", fail);
    worker.addEventListener("messageerror", fail);
    this._slots.push(slot);
    return slot;
  }

  _onAnswer(slot, { id, pixels, error }) {
    slot.answered = true;
    const job = slot.job;
    if (!job || job.id !== id) return;
    slot.job = null;
    if (error === undefined) {
      this.stats.drawn++;
      this._settle(job, null, pixels);
    } else {
      // What the worker holds is unknown after a failed change: the next tile loads it afresh.
      slot.held = { data: undefined, loadKey: null, live: new Map(), atKey: undefined };
      // The same failure again (the wasm cannot load: every tile, every worker) is the same Error: one dataerror.
      if (this._failure?.said !== error) this._failure = { said: error, error: new Error(`a tile worker could not draw a tile: ${error}`) };
      this._settle(job, this._failure.error);
    }
    this._pump();
  }

  /**
   * A worker that failed: terminated; its tile and those waiting rejected with one Error. One that
   * failed before its first answer (its script does not load or run) would fail again: the pool's
   * later tiles are rejected with the same Error until dispose().
   */
  _onFailure(slot, error) {
    slot.worker.terminate();
    if (!slot.answered) {
      error = this._broken ?? error; // the other workers started with it fail alike: one Error
      this._broken = error;
    }
    this._slots = this._slots.filter((s) => s !== slot);
    if (slot.job) this._settle(slot.job, error);
    for (const job of this._queue.splice(0)) this._settle(job, error);
  }

  _settle(job, error, pixels) {
    job.signal?.removeEventListener("abort", job.onAbort);
    if (error) {
      this.stats.failed++;
      job.reject(error);
    } else job.resolve(pixels);
  }
}
