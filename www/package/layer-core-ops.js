// The temporary changes of a map layer whose field lives in the tile pool's workers only
// (layer-core.js, no Field on the main thread): upserts, removals and expiries are gathered as
// they are made and sent in one message per task, in order, to the pool's first worker
// (WorkerPool.change, pool.js), whose copy passes through every version; each change's promise
// settles with that worker's answer (Field.upsert's `{ bounds }`, remove's, expire's
// `{ ids, bounds }`, or its error). Free of any map library.

export class PendingOps {
  /** `send(ops)` → Promise of `[{ result } | { error }]`, one per op (WorkerPool.change with the layer's field). */
  constructor(send) {
    this._send = send;
    this._batch = null; // [{ op, resolve, reject }] gathered this task
  }

  /** Queues `op` (`["upsert", id, feature, options, version]`, `["remove", id]`, `["expire", time]`): its answer. */
  push(op) {
    return new Promise((resolve, reject) => {
      if (!this._batch) {
        this._batch = [];
        queueMicrotask(() => this.flush());
      }
      this._batch.push({ op, resolve, reject });
    });
  }

  /** Sends what was gathered now (before any other message to the workers: they must see the changes first). */
  flush() {
    const batch = this._batch;
    this._batch = null;
    if (!batch?.length) return;
    this._send(batch.map((b) => b.op)).then(
      (answers) => batch.forEach((b, i) => b.resolve(answers[i] ?? { error: "the worker gave no answer" })),
      (error) => batch.forEach((b) => b.reject(error)),
    );
  }
}
