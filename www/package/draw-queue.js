// rgeofield's tile draw queue: tiles wait here and are drawn one after another in short tasks, so
// that a map stays responsive while a view fills. Free of any map library: the tile scheduler
// (tile-scheduler.js, for the three map adapters) gives each job a `tile` (the library's object,
// the job's key) and draws a job when asked.
//
//   const queue = new DrawQueue((job) => drawTile(job));
//   queue.push({ tile, coords, redraw: false });   // drawn in a later task
//   queue.drop(tile);                              // the map let go of the tile: never drawn

/** Milliseconds of tile drawing per task before the queue yields to the browser. */
export const DRAW_BUDGET_MS = 12;

export class DrawQueue {
  /**
   * `draw(job)` draws one job (the queue does not look inside it, except `job.tile`, its key,
   * and `job.redraw`, see hasRedraw); `budget`: ms of drawing per task.
   */
  constructor(draw, { budget = DRAW_BUDGET_MS } = {}) {
    this._drawJob = draw;
    this._budget = budget;
    this._jobs = [];
    this._timer = null;
    this._drain = this._drain.bind(this);
  }

  /** Jobs waiting. */
  get size() {
    return this._jobs.length;
  }

  /** Queues a job; drawing starts in a later task (never within push). */
  push(job) {
    this._jobs.push(job);
    this._timer ??= setTimeout(this._drain, 0);
  }

  /** The tiles of the jobs waiting. */
  tiles() {
    return new Set(this._jobs.map((job) => job.tile));
  }

  /** True while a job marked `redraw` (a re-draw of a change, not a new tile) waits. */
  hasRedraw() {
    return this._jobs.some((job) => job.redraw);
  }

  /** Drops the jobs of `tile` (the map unloaded it). */
  drop(tile) {
    if (this._jobs.length) this._jobs = this._jobs.filter((job) => job.tile !== tile);
  }

  /** Drops every job (the layer left its map). */
  clear() {
    clearTimeout(this._timer);
    this._timer = null;
    this._jobs = [];
  }

  _drain() {
    this._timer = null;
    const start = performance.now();
    while (this._jobs.length && performance.now() - start < this._budget) this._drawJob(this._jobs.shift());
    if (this._jobs.length) this._timer = setTimeout(this._drain, 0);
  }
}
