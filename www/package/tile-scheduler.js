// rgeofield's tile scheduling, free of any map library: which tiles a map layer draws, when, and
// which it draws again. The adapter (leaflet.js, maplibre.js, openlayers.js) hands over the tiles
// its library asks for as records, and says which tiles it holds and which of those are on
// screen; the scheduler queues their drawing (the DrawQueue of draw-queue.js, short tasks), hands
// each job to the renderer (renderer.js), cancels the jobs of the tiles the library lets go of,
// and after a batch of changes (the LiveBatch of live-batch.js) re-draws only the tiles the
// changed boxes meet: on screen at once, off screen when they come into view.
//
// A tile record (made by the adapter):
//   { coords: { z, x, y },  x as the library counts it (world copies past 0…2^z − 1 allowed)
//     size,                 pixels per side (256 · devicePixelRatio)
//     tile,                 the library's own object, given back in "tiledraw" events and the draw
//                           queue's key (a Leaflet canvas, an OpenLayers canvas, a MapLibre request)
//     put(rgba),            shows the pixels (null: clear the tile, there is no field; an
//                           ImageBitmap of them when `bitmap` and the renderer made one)
//     bitmap?,              true: an ImageBitmap of the pixels is welcome (MapLibre takes one)
//     done?(error),         called once, after the first draw or its failure
//     alive?() }            false: the library let go of the tile already; it is not drawn
import { DrawQueue } from "./draw-queue.js";
import { LiveBatch, tileBox, tileTest } from "./live-batch.js";

export class TileScheduler {
  /**
   * `host`: the adapter: `tiles()` (the records it holds), `inView(record)` (on screen now),
   * optional `refresh(records, { all })` (the library asks for these tiles again, e.g. MapLibre's
   * refreshTiles, instead of the scheduler drawing them in place; `all`: every tile it holds, in
   * view or not); `source()` → { field, empty, version, ramp, made } to draw (renderer.js; `empty`:
   * nothing to draw, the tile cleared — default: no field); `emit(type, detail)`; `renderer`; `interval()` (ms between batches); `onBatch()`
   * runs first in each batch (the layer rebuilds its snapshot there).
   */
  constructor({ host, source, emit, renderer, interval, onBatch }) {
    this._host = host;
    this._source = source;
    this._emit = emit;
    this.renderer = renderer;
    this._onBatch = onBatch;
    this.queue = new DrawQueue((job) => this._draw(job));
    this._reported = new WeakSet(); // render Errors emitted as "dataerror" already
    this._running = new Map(); // tile → { controller, redraw }: handed to the renderer, not back yet
    this._stale = new Map(); // tile → record: touched while off screen, re-drawn once in view
    this.batch = new LiveBatch((boxes, start) => this._runBatch(boxes, start), {
      interval,
      drawing: () => this.queue.hasRedraw() || [...this._running.values()].some((r) => r.redraw),
    });
    /** Tiles drawn (every render that reached its tile). */
    this.drawnTiles = 0;
    /** Tiles queued again by a batch of changes or by coming into view after one. */
    this.redrawnTiles = 0;
  }

  /** True while tiles wait to be drawn, are being drawn, or a batch of changes waits. */
  get busy() {
    return this.queue.size > 0 || this._running.size > 0 || this.batch.pending;
  }

  /** A new tile of the library: drawn in a later task. */
  add(record) {
    this.queue.push({ record, tile: record.tile, redraw: false });
  }

  /** The library let go of the tile: its job is dropped, its render cancelled. */
  remove(record) {
    this._stale.delete(record.tile);
    this.queue.drop(record.tile);
    this._running.get(record.tile)?.controller.abort(new DOMException("the map let go of the tile", "AbortError"));
    this._running.delete(record.tile);
  }

  /** Every tile held is drawn again in place (new data, ramp, collections). */
  redrawAll() {
    this._stale.clear();
    const records = [...this._host.tiles()];
    if (this._host.refresh) return void this._host.refresh(records, { all: true });
    const queued = this.queue.tiles();
    for (const record of records) if (!queued.has(record.tile)) this.queue.push({ record, tile: record.tile, redraw: false });
  }

  /** Adds boxes `[west, south, east, north]` to the next batch of re-draws. */
  touch(boxes) {
    this.batch.add(boxes);
  }

  /** The view moved: the stale tiles that came into view are drawn again. */
  viewChanged() {
    if (!this._stale.size) return;
    const due = [];
    for (const [tile, record] of this._stale) {
      if (this._host.inView(record)) {
        this._stale.delete(tile);
        due.push(record);
      }
    }
    this.redrawnTiles += this._redraw(due);
  }

  /** Drops every job, the batch waiting and the stale marks (the layer left its map). */
  clear() {
    this.queue.clear();
    this.batch.cancel();
    this._stale.clear();
    for (const { controller } of this._running.values()) controller.abort(new DOMException("the layer left its map", "AbortError"));
    this._running.clear();
  }

  /** Queues (or has the library ask again for) `records`; how many were queued. */
  _redraw(records) {
    if (!records.length) return 0;
    if (this._host.refresh) {
      this._host.refresh(records);
      return records.length;
    }
    const queued = this.queue.tiles();
    let n = 0;
    for (const record of records) {
      if (queued.has(record.tile)) continue;
      this.queue.push({ record, tile: record.tile, redraw: true });
      n++;
    }
    return n;
  }

  /** A batch of changes: the layer's onBatch, then the tiles meeting `boxes`. Fires "redraw". */
  _runBatch(boxes, start) {
    this._onBatch();
    const records = [...this._host.tiles()];
    const tests = zoomTests(records, boxes);
    const due = [];
    for (const record of records) {
      const { z, x, y } = record.coords;
      if (!tests.get(z)(x, y)) continue;
      if (this._host.inView(record)) {
        this._stale.delete(record.tile);
        due.push(record);
      } else {
        this._stale.set(record.tile, record);
      }
    }
    const tiles = this._redraw(due);
    this.redrawnTiles += tiles;
    this._emit("redraw", { tiles, bounds: boxes, start, duration: performance.now() - start });
  }

  /** One job of the queue: the renderer's pixels put on the tile. */
  _draw({ record, redraw }) {
    const source = this._source();
    const done = record.done; // once: the first draw's
    record.done = null;
    if (source.empty ?? !source.field) {
      record.put(null);
      done?.(null);
      return;
    }
    // A tile the library let go of before its turn is not drawn.
    if (record.alive && !record.alive()) return void done?.(null);
    const controller = new AbortController();
    const entry = { controller, redraw };
    this._running.set(record.tile, entry);
    const { z, y } = record.coords;
    const n = 2 ** z;
    const x = ((record.coords.x % n) + n) % n;
    const start = performance.now();
    const settle = (error) => {
      if (this._running.get(record.tile) === entry) this._running.delete(record.tile);
      done?.(error);
    };
    const { field, version, ramp, made } = source;
    const rendering = this.renderer.render(z, x, y, record.size, { field, version, ramp, made, signal: controller.signal, bitmap: record.bitmap === true });
    // What a re-draw costs the batches is this thread's time: the call (the whole render on the
    // main thread; a message to a worker) and putting the pixels, not the wait for a worker.
    const called = performance.now() - start;
    rendering
      .then((rgba) => {
        if (controller.signal.aborted) {
          rgba?.close?.(); // an ImageBitmap not wanted: its memory now
          return settle(null);
        }
        const putting = performance.now();
        record.put(rgba);
        this.drawnTiles++;
        const duration = performance.now() - start;
        if (redraw) this.batch.addCost(called + performance.now() - putting);
        this._emit("tiledraw", { tile: record.tile, coords: { z, x, y }, start, duration });
        settle(null);
      })
      .catch((error) => {
        if (!controller.signal.aborted) this.failed(error);
        settle(controller.signal.aborted ? null : error);
      });
  }

  /**
   * A tile the renderer could not draw stays empty (unknown, never drawn as free) and its Error is
   * a "dataerror", once per Error (a failed worker rejects all its tiles with one).
   */
  failed(error) {
    if (error !== null && typeof error === "object") {
      if (this._reported.has(error)) return;
      this._reported.add(error);
    }
    this._emit("dataerror", { errors: [error], error });
  }
}

/**
 * zoom → has(x, y) for the tiles of `records`: which meet `boxes`, the boxes first cut to the
 * area those tiles cover at that zoom (world copies included).
 */
function zoomTests(records, boxes) {
  const areas = new Map();
  for (const { coords } of records) {
    const [w, s, e, n] = tileBox(coords.z, coords.x, coords.y);
    const a = areas.get(coords.z);
    areas.set(coords.z, a ? [Math.min(a[0], w), Math.min(a[1], s), Math.max(a[2], e), Math.max(a[3], n)] : [w, s, e, n]);
  }
  return new Map([...areas].map(([z, area]) => [z, tileTest(boxes, z, area)]));
}
