// rgeofield's live batching: the lon/lat boxes that changes touched (temporary units upserted,
// removed or expired, a move of the time drawn) are gathered and re-drawn together, at most once
// per `interval` ms, not before the re-draws of the last batch are done, and not more often than
// once per LIVE_COST_FACTOR times the last batch's cost, so a busy map re-draws less often rather
// than falling behind. Free of any map library: the tile scheduler (tile-scheduler.js) runs a
// batch (the layer rebuilds what it draws, the tiles meeting the boxes are queued, see tileTest)
// and reports the cost of its re-draws.
import { touchedTiles } from "./rgeofield.js";

/** Batches are re-drawn at most once per this many times their cost. */
export const LIVE_COST_FACTOR = 4;

/**
 * The boxes of a batch are rounded outwards to 1/BOX_GRID of a degree (about 100 m) and kept once
 * each: units moved again and again (live agents) touch nearly the same boxes, which then cost
 * the batch one box, not one per report.
 */
export const BOX_GRID = 1024;

/**
 * A batch gathering more boxes than this re-draws every tile held instead (the whole world's
 * box): telling which tiles so many boxes meet would be a long task of its own.
 */
export const MAX_BATCH_BOXES = 2048;


export class LiveBatch {
  /**
   * `run(boxes, start)`: re-draws one batch (`start`: performance.now() when it began);
   * `interval()`: ms at least between two batches; `drawing()`: true while re-draws of the last
   * batch wait (the next one waits for them).
   */
  constructor(run, { interval, drawing }) {
    this._run = run;
    this._interval = interval;
    this._drawing = drawing;
    this._boxes = [];
    this._keys = new Set(); // the rounded boxes gathered, as text
    this._timer = null;
    this._last = -Infinity; // performance.now() of the last batch
    this._cost = 0; // ms of the last batch: its run and its re-draws
    this._flush = this._flush.bind(this);
  }

  /** True while a batch is scheduled. */
  get pending() {
    return this._timer !== null;
  }

  /** Adds boxes `[west, south, east, north]` to the next batch (rounded outwards, each once: BOX_GRID) and schedules it. */
  add(boxes) {
    for (const [w, s, e, n] of boxes) {
      if (this._boxes.length > MAX_BATCH_BOXES) break; // every tile, at the flush
      const [gw, gs, ge, gn] = [Math.floor(w * BOX_GRID), Math.floor(s * BOX_GRID), Math.ceil(e * BOX_GRID), Math.ceil(n * BOX_GRID)];
      const key = `${gw},${gs},${ge},${gn}`;
      if (this._keys.has(key)) continue;
      this._keys.add(key);
      this._boxes.push([gw / BOX_GRID, gs / BOX_GRID, ge / BOX_GRID, gn / BOX_GRID]);
    }
    if (this._timer !== null) return;
    const wait = Math.max(0, this._last + this._interval() - performance.now());
    this._timer = setTimeout(this._flush, wait);
  }

  /** Counts `ms` of a re-draw into the cost of the last batch. */
  addCost(ms) {
    this._cost += ms;
  }

  /** Drops the boxes gathered and the batch scheduled. */
  cancel() {
    clearTimeout(this._timer);
    this._timer = null;
    this._boxes = [];
    this._keys.clear();
  }

  _flush() {
    this._timer = null;
    const now = performance.now();
    const due = this._drawing() ? now + 8 : this._last + Math.max(this._interval(), LIVE_COST_FACTOR * this._cost);
    if (due > now) {
      this._timer = setTimeout(this._flush, Math.max(4, due - now));
      return;
    }
    this._last = now;
    const boxes = this._boxes.length > MAX_BATCH_BOXES ? [[-180, -90, 180, 90]] : this._boxes;
    this._boxes = [];
    this._keys.clear();
    this._run(boxes, now);
    this._cost = performance.now() - now;
  }
}

/** A box `[west, south, east, north]` cut at the antimeridian into boxes within −180…180°. */
function withinWorld([w, s, e, n]) {
  if (e - w >= 360) return [[-180, s, 180, n]];
  const shift = 360 * Math.floor((w + 180) / 360);
  const [west, east] = [w - shift, e - shift]; // west in −180…180
  return east <= 180 ? [[west, s, east, n]] : [[west, s, 180, n], [-180, s, east - 360, n]];
}

/** The parts of `boxes` inside `area` (all of them lon/lat boxes), within −180…180°. */
function cut(boxes, area) {
  const frames = withinWorld(area);
  const out = [];
  for (const box of boxes) {
    for (const [w, s, e, n] of withinWorld(box)) {
      for (const [fw, fs, fe, fn] of frames) {
        const part = [Math.max(w, fw), Math.max(s, fs), Math.min(e, fe), Math.min(n, fn)];
        if (part[0] <= part[2] && part[1] <= part[3]) out.push(part);
      }
    }
  }
  return out;
}

/**
 * Which tiles at zoom z meet lon/lat boxes `[west, south, east, north]`: `has(x, y)` for a tile
 * (x wrapped into 0…2^z − 1, so every world copy of a tile answers alike). Only tiles in `area`
 * (`[west, south, east, north]`, longitudes past ±180° for world copies) are asked about: the
 * boxes are cut to it, and the core's touchedTiles lists the tiles the parts meet. When they meet
 * more tiles than it lists (it answers undefined), every tile answers true.
 */
export function tileTest(boxes, z, area) {
  const n = 2 ** z;
  const xy = touchedTiles(cut(boxes, area), z);
  if (xy === undefined) return () => true;
  const keys = new Set();
  for (let i = 0; i + 1 < xy.length; i += 2) keys.add(xy[i] * n + xy[i + 1]);
  return (x, y) => keys.has((((x % n) + n) % n) * n + y);
}

/**
 * The lon/lat box `[west, south, east, north]` of Web Mercator tile z/x/y; x may count world
 * copies (past 0…2^z − 1), its longitudes then past ±180°.
 */
export function tileBox(z, x, y) {
  const n = 2 ** z;
  const lat = (row) => (Math.atan(Math.sinh(Math.PI * (1 - (2 * row) / n))) * 180) / Math.PI;
  return [(x / n) * 360 - 180, lat(y + 1), ((x + 1) / n) * 360 - 180, lat(y)];
}
