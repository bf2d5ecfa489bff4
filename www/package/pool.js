// rgeofield's tile pool: a renderer (renderer.js's interface) drawing tiles in module workers
// (pool-worker.js), each holding its own copy of the field a map layer draws, so that the main
// thread neither parses nor renders. The layers use one by default (layer-core.js; `workers: 0`
// keeps the main-thread renderer).
//
// A worker's copy is made from what the layer's field is made of (the renderer's `made`: the data
// as given — texts stay texts, parsed in the worker —, the load options, the temporary units with
// their versions, the `at` drawn). The pool remembers what each worker holds; a tile handed to a
// worker carries, in the same message, the changes that bring its copy up to the field the tile
// was asked for (new data, the units removed and upserted since, a new `at`), applied before the
// tile is drawn: no tile is drawn from a field older than the one it was asked for. Pixel buffers
// come back transferred (or an ImageBitmap of them made in the worker, for a caller asking for
// one: `bitmap`). Tiles wait in the pool's queue until a worker is free; a tile whose signal
// is aborted (the map pruned it) leaves the queue without being drawn. Questions about the field
// (ask: what was loaded, the value at a place, where a move of the time switches units) go to the
// first free worker before the tiles waiting, brought up to date the same way. Temporary changes
// whose results the layer needs (change: the boxes each touched) go to the first worker in the
// order made, in one message per batch, so that its copy passes through every version. A worker
// that crashes rejects its tile and every tile waiting with one Error, and is replaced at the next
// tile (when its script could not run at all, later tiles fail with that Error until dispose());
// one that cannot load the wasm or the data answers its tiles and questions with one Error. The
// layers show such errors as `dataerror` (tile-scheduler.js).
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
function snapshotOf(version, made) {
  return {
    version,
    data: made.data,
    load: made.load,
    loadKey: JSON.stringify(made.load ?? {}),
    live: new Map([...made.live].map(([id, entry]) => [id, entry])),
    at: made.at ? { ...made.at } : null,
    atKey: JSON.stringify(made.at ?? null),
  };
}

/**
 * The changes bringing a worker holding `held` to `want` (both snapshots' shapes); updates `held`.
 * `live: false`: the temporary units left as held (change() sends them itself), unless new data
 * must be loaded (the units then all go with it).
 */
function syncFor(held, want, { live = true } = {}) {
  const sync = { remove: [], upsert: [] };
  const load = held.data !== want.data || held.loadKey !== want.loadKey;
  if (load) {
    sync.load = { data: want.data, options: want.load };
    Object.assign(held, { data: want.data, loadKey: want.loadKey, live: new Map(), atKey: undefined, version: -Infinity });
  } else if (want.version < held.version) {
    // The copy is newer already (changes sent since this tile was asked for): drawn as it is, never taken back.
    return sync;
  }
  held.version = want.version;
  if (load || live) syncLive(held, want, sync);
  if (held.atKey !== want.atKey) {
    sync.at = { at: want.at };
    held.atKey = want.atKey;
  }
  return sync;
}

/** The temporary units removed and upserted between `held` and `want`, into `sync`; `held` takes want's versions. */
function syncLive(held, want, sync) {
  for (const id of held.live.keys()) if (!want.live.has(id)) sync.remove.push(id);
  for (const [id, entry] of want.live) {
    if (held.live.get(id) !== entry.version) sync.upsert.push([id, entry.feature, entry.options ?? null]);
  }
  held.live = new Map([...want.live].map(([id, entry]) => [id, entry.version]));
}

/** What a worker holds before its first message (or after a failure: nothing known). */
function emptyHeld() {
  return { data: undefined, loadKey: null, live: new Map(), atKey: undefined, version: -Infinity };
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
    const { version, ramp, made, signal, bitmap = false } = options;
    if (!made || made.data == null) return this._fallback.render(z, x, y, size, options);
    if (signal?.aborted) return Promise.reject(signal.reason);
    this.stats.requested++;
    if (this._broken) {
      this.stats.failed++;
      return Promise.reject(this._broken);
    }
    const want = this._snapshotAt(version, made);
    return new Promise((resolve, reject) => {
      const job = { z, x, y, size, key: `${z}/${x}/${y}/${size}`, ramp, bitmap, want, resolve, reject, signal, onAbort: null };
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

  /**
   * An answer about the field of `made` at `version` (as render's options): `{ type: "summary",
   * shown?, units? }`, `{ type: "probe", lon, lat }` or `{ type: "switched", from, to }`
   * (pool-worker.js). Asked of the first free worker, before the tiles waiting.
   */
  ask(question, { version, made }) {
    if (!made || made.data == null) return Promise.reject(new Error("the tile pool has no data to answer from"));
    if (this._broken) return Promise.reject(this._broken);
    const want = this._snapshotAt(version, made);
    return new Promise((resolve, reject) => {
      this._queue.unshift({ key: `ask ${this._nextId++}`, ask: question, want, resolve, reject, signal: null, onAbort: null });
      this._pump();
    });
  }

  /**
   * Temporary changes `ops` (`["upsert", id, feature, options, version]`, `["remove", id]`,
   * `["expire", time]`) in the order made, already in `made`: applied by the first worker one
   * after another; resolves to each one's `{ result }` (Field.upsert's, remove's, expire's) or
   * `{ error }` (a message).
   */
  change(ops, { version, made }) {
    if (this._broken) return Promise.reject(this._broken);
    const slot = this._slots[0] ?? this._start();
    // No copy of the units: they are read only when new data must be loaded first (syncFor).
    const want = { version, data: made.data, load: made.load, loadKey: JSON.stringify(made.load ?? {}), live: made.live, at: made.at, atKey: JSON.stringify(made.at ?? null) };
    // The worker's copy takes the changes one by one: what it holds is their versions.
    for (const [kind, id, , , v] of ops) {
      if (kind === "upsert") slot.held.live.set(id, v);
      else if (kind === "remove") slot.held.live.delete(id);
    }
    const id = this._nextId++;
    return new Promise((resolve, reject) => {
      slot.pinned.set(id, { resolve, reject });
      const sync = syncFor(slot.held, want, { live: false });
      slot.worker.postMessage({ id, sync, ops: ops.map(([kind, ...args]) => [kind, ...args.slice(0, 3)]) });
    });
  }

  /** Lets go of the workers (started again by the next tile); tiles waiting are rejected. */
  dispose() {
    const error = new DOMException("the tile pool was disposed", "AbortError");
    for (const slot of this._slots) slot.worker.terminate();
    for (const slot of this._slots) this._settleSlot(slot, error);
    this._slots = [];
    for (const job of this._queue.splice(0)) this._settle(job, error);
    this._broken = null;
  }

  /** One snapshot per version of what is drawn (the version grows with every change of it). */
  _snapshotAt(version, made) {
    const s = this._snapshot;
    // The data and the temporary units by identity too: layers sharing a pool count versions apart.
    if (s.version !== version || s.data !== made.data || s.live !== made.live || version == null) {
      this._snapshot = { version, data: made.data, live: made.live, value: snapshotOf(version, made) };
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
      const sync = syncFor(slot.held, job.want);
      if (job.ask) slot.worker.postMessage({ id: job.id, sync, ask: job.ask });
      else {
        this.stats.started++;
        const { z, x, y, size, ramp, bitmap } = job;
        slot.worker.postMessage({ id: job.id, sync, z, x, y, size, ramp, bitmap });
      }
    }
  }

  _start() {
    const worker = this._workerUrl
      ? new Worker(this._workerUrl, { type: "module", name: "rgeofield tiles" })
      : new Worker(new URL("./pool-worker.js", import.meta.url), { type: "module", name: "rgeofield tiles" });
    // pinned: id → { resolve, reject } of the changes sent to this worker (change()), not answered yet.
    const slot = { worker, held: emptyHeld(), job: null, pinned: new Map(), answered: false };
    worker.postMessage({ type: "init", wasm: this._wasmUrl ? String(this._wasmUrl) : null });
    worker.addEventListener("message", (e) => this._onAnswer(slot, e.data));
    const fail = (e) => this._onFailure(slot, new Error(`a tile worker failed: ${e.message || "its script could not load or run"}`));
    worker.addEventListener("error", fail);
    worker.addEventListener("messageerror", fail);
    this._slots.push(slot);
    return slot;
  }

  _onAnswer(slot, { id, pixels, image, answer, error }) {
    slot.answered = true;
    const pinned = slot.pinned.get(id);
    if (pinned) {
      slot.pinned.delete(id);
      if (error === undefined) return pinned.resolve(answer);
      slot.held = emptyHeld();
      return pinned.reject(this._failureOf(error));
    }
    const job = slot.job;
    if (!job || job.id !== id) return;
    slot.job = null;
    if (error === undefined) {
      if (!job.ask) this.stats.drawn++;
      this._settle(job, null, job.ask ? answer : (image ?? pixels));
    } else {
      // What the worker holds is unknown after a failed change: the next tile loads it afresh.
      slot.held = emptyHeld();
      this._settle(job, this._failureOf(error));
    }
    this._pump();
  }

  /** The Error of a worker's failure `said`: the same failure again (the wasm or the data cannot load: every tile, every worker) is the same Error, one dataerror. */
  _failureOf(said) {
    if (this._failure?.said !== said) this._failure = { said, error: new Error(`a tile worker could not load the data or draw: ${said}`) };
    return this._failure.error;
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
    this._settleSlot(slot, error);
    for (const job of this._queue.splice(0)) this._settle(job, error);
  }

  _settle(job, error, value) {
    job.signal?.removeEventListener("abort", job.onAbort);
    if (error) {
      if (!job.ask) this.stats.failed++;
      job.reject(error);
    } else job.resolve(value);
  }

  /** The tile and the changes a worker was given, rejected with `error` (it failed or was let go of). */
  _settleSlot(slot, error) {
    if (slot.job) this._settle(slot.job, error);
    slot.job = null;
    for (const { reject } of slot.pinned.values()) reject(error);
    slot.pinned.clear();
  }
}
