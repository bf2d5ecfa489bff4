// rgeofield/leaflet: the potential field as a Leaflet 1.9 layer.
//
//   import init from "rgeofield";
//   import { fieldLayer } from "rgeofield/leaflet";
//   import { larBackend } from "rgeofield/sources";
//
//   await init();                                           // the web build needs it once
//   fieldLayer(rgeojson).addTo(map);                         // fixed data, or:
//   fieldLayer(null, { sources: [larBackend("/")] }).addTo(map);   // what the view needs
//
// A GridLayer: each tile is a canvas of 256·k pixels (k = devicePixelRatio) shown at 256 CSS
// pixels, filled with Field.renderTile. Tiles are drawn one after another in short tasks, so that
// panning stays smooth; new data re-draws the tiles on screen in place (no blank flash). A tile
// Leaflet prunes (tileunload) gives its pixels back at once: its canvas shrinks to 0×0 and the
// draw queue lets go of it, so a long session keeps only the tiles on screen and Leaflet's
// keepBuffer around them.
//
// Temporary units (upsert, remove, expire) re-draw only the tiles they touch: the boxes the field
// returns are collected, and at most once per `liveInterval` ms (and not before the re-draws of
// the last batch are done) the snapshot drawn (setAt) is rebuilt once and the tiles on screen
// meeting any box are queued; touched tiles off screen (Leaflet's keepBuffer) are re-drawn when
// they come into view. Moving the time of `at` re-draws only where a unit switches on or off
// (a temporary unit's own windows, or everywhere when the data's windows change in between).
//
// Leaflet is a peer dependency, imported as the module "leaflet": bundlers resolve it; a page
// without a bundler maps it with an import map to Leaflet's dist/leaflet-src.esm.js.
import { DomUtil, GridLayer, Util } from "leaflet";
import { Field } from "./rgeofield.js";
import { AreaLoader, circleOfBounds } from "./sources.js";

/** Milliseconds of tile drawing per task before the layer yields to the browser. */
const DRAW_BUDGET_MS = 12;

/** Batches of temporary changes are re-drawn at most once per this many times their cost. */
const LIVE_COST_FACTOR = 4;

/** Boxes spanning more tiles than this are tested against each loaded tile instead. */
const BOX_TILES_MAX = 64;

/** ms since 1970 of an instant (ms or RFC 3339 text), or null when it cannot be read. */
function instantMs(t) {
  const ms = typeof t === "number" ? t : typeof t === "string" ? Date.parse(t) : NaN;
  return Number.isFinite(ms) ? ms : null;
}

/** The tile column of a longitude at zoom z (not wrapped) and the row of a latitude (clamped). */
function tileX(lon, n) {
  return Math.floor(((lon + 180) / 360) * n);
}
function tileY(lat, n) {
  const s = Math.sin((Math.max(-85.0511287798, Math.min(85.0511287798, lat)) * Math.PI) / 180);
  return Math.min(n - 1, Math.max(0, Math.floor((0.5 - Math.log((1 + s) / (1 - s)) / (4 * Math.PI)) * n)));
}

/**
 * Which tiles at zoom z meet lon/lat boxes `[west, south, east, north]`: `has(x, y)` for a tile
 * (x wrapped into 0…2^z − 1, so every world copy of a tile answers alike).
 */
function tileTest(boxes, z) {
  const n = 2 ** z;
  const keys = new Set();
  const big = [];
  for (const [w, s, e, nth] of boxes) {
    const [x0, x1, y0, y1] = [tileX(w, n), tileX(e, n), tileY(nth, n), tileY(s, n)];
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > BOX_TILES_MAX) {
      big.push([x0, x1, y0, y1]);
      continue;
    }
    for (let y = y0; y <= y1; y++) for (let x = x0; x <= x1; x++) keys.add(`${((x % n) + n) % n}:${y}`);
  }
  const wrap = (x) => ((x % n) + n) % n;
  return (x, y) =>
    keys.has(`${wrap(x)}:${y}`) ||
    big.some(([x0, x1, y0, y1]) => y >= y0 && y <= y1 && (x1 - x0 + 1 >= n || ((wrap(x) - wrap(x0) + n) % n) <= x1 - x0));
}

/** Checks `bounds` is a list of [west, south, east, north] boxes of finite numbers. */
function checkBounds(bounds) {
  if (!Array.isArray(bounds) || !bounds.every((b) => Array.isArray(b) && b.length === 4 && b.every(Number.isFinite))) {
    throw new TypeError("redrawBounds takes a list of [west, south, east, north] boxes in degrees");
  }
}

/**
 * The instants (ms) at which the units of an RGeoJSON document switch on or off (its features'
 * `properties.time` start and end), and `always` when they may switch at any time (a weekly
 * window, or a time this cannot read).
 */
export function timeEdges(doc) {
  const out = { edges: [], always: false };
  const visit = (v) => {
    if (Array.isArray(v)) return v.forEach(visit);
    if (!v || typeof v !== "object") return;
    if (v.type === "FeatureCollection") return Array.isArray(v.features) && v.features.forEach(visit);
    if (v.dbs && typeof v.dbs === "object" && !v.type) return Object.values(v.dbs).forEach(visit);
    windowEdges(v.properties?.time, out);
  };
  visit(doc);
  out.edges.sort((a, b) => a - b);
  return out;
}

/** Adds the edges of one `properties.time` to `out` ({ edges, always }). */
function windowEdges(time, out) {
  if (time == null) return;
  if (typeof time !== "object" || time.weekly != null) {
    out.always = true;
    return;
  }
  for (const key of ["start", "end"]) {
    if (time[key] == null) continue;
    const ms = instantMs(time[key]);
    if (ms === null) out.always = true;
    else out.edges.push(ms);
  }
}

/**
 * What the layer keeps of one temporary id: the feature and options (applied again to a new
 * field), the boxes of its last change, and the instants its units switch on or off.
 */
function liveEntry(feature, options, bounds, version) {
  let parsed = feature;
  if (typeof feature === "string") {
    try {
      parsed = JSON.parse(feature);
    } catch {
      parsed = null; // the field read it (it is JSON with a repeated key?): treat as always switching
    }
  }
  const out = { edges: [], always: parsed === null };
  const times = parsed?.properties?.times;
  if (Array.isArray(times)) {
    // A predicted track: vertex i is on from half-way to the previous time to half-way to the next.
    const ms = times.map(instantMs);
    if (ms.some((t) => t === null)) out.always = true;
    else {
      for (let i = 0; i < ms.length; i++) {
        const before = i > 0 ? ms[i] - ms[i - 1] : ms.length > 1 ? ms[1] - ms[0] : 0;
        const after = i + 1 < ms.length ? ms[i + 1] - ms[i] : before;
        out.edges.push(ms[i] - before / 2, ms[i] + after / 2);
      }
    }
  }
  windowEdges(parsed?.properties?.time, out);
  if (options?.expires != null) {
    const ms = instantMs(options.expires);
    if (ms === null) out.always = true;
    else out.edges.push(ms);
  }
  return { feature, options, bounds, version, edges: out.edges, always: out.always };
}

/** True when some edge lies in [lo, hi]. */
const edgeIn = (edges, lo, hi) => edges.some((e) => e >= lo && e <= hi);

/**
 * Keeps the collections of a LAR-backend-shaped document named in `names` (all when null).
 * Documents without collections (plain RGeoJSON) are kept whole.
 */
export function filterCollections(doc, names) {
  if (!names || !doc || typeof doc !== "object" || Array.isArray(doc) || !doc.dbs || doc.type) return doc;
  const keep = new Set(names);
  return { ...doc, dbs: Object.fromEntries(Object.entries(doc.dbs).filter(([name]) => keep.has(name))) };
}

export const FieldLayer = GridLayer.extend({
  // @section Options: every default in one place.
  options: {
    /** Opacity of the layer, 0–1 (format §4: 0.5). */
    opacity: 0.5,
    /** Colour ramp: "prototype" | "heat" | "viridis" | [[value, [r, g, b, a]], …]. */
    ramp: "prototype",
    /** Names of the collections drawn (LAR-backend `dbs` keys); null draws every collection. */
    collections: null,
    /** Options of Field.fromRGeoJSON (defaultRepulsion, collectionRepulsion, combine, cutoff). */
    fieldOptions: null,
    /**
     * `{ time, altitude }`: draw Field.at of it (the units active then and there; see setAt);
     * null draws the whole field.
     */
    at: null,
    /** Sources (rgeofield/sources) to fetch the visible area from when the map stops moving. */
    sources: null,
    /** AreaLoader options for `sources`: debounce, margin, padding, maxRadius. */
    loaderOptions: null,
    /** Canvas pixels per CSS pixel; null follows window.devicePixelRatio. */
    pixelRatio: null,
    /** Above base maps, below markers. */
    pane: "overlayPane",
    /**
     * ms at least between two re-draws of what temporary units changed (upsert, remove, expire,
     * redrawBounds): changes in between are drawn together, the snapshot of `at` rebuilt once.
     */
    liveInterval: 100,
    /** Tiles are re-drawn when zooming ends, not at every step of the animation. */
    updateWhenZooming: false,
    className: "rgeofield-layer",
  },

  /**
   * `data`: RGeoJSON text or object (any container Field.fromRGeoJSON accepts), a Field (drawn as
   * it is; not freed by the layer), or null (nothing yet; e.g. with `sources`).
   */
  initialize(data, options) {
    Util.setOptions(this, options);
    if (this.options.tileSize !== 256) throw new Error("FieldLayer draws 256-pixel Web Mercator tiles: leave tileSize at 256");
    this._data = null;
    this._field = null;
    this._ownsField = false;
    this._shown = null; // Field.at(options.at) of _field, owned by the layer; null: _field itself
    this._queue = [];
    this._drainTimer = null;
    this._drain = this._drain.bind(this);
    this._live = new Map(); // id → liveEntry(): the temporary features, applied to every new field
    this._liveVersion = 0;
    this._shownStale = false; // temporary units changed since _shown was built
    this._dirty = []; // boxes changed since the last re-draw of temporary changes
    this._flushTimer = null;
    this._lastFlush = -Infinity;
    this._batchCost = 0; // ms of the last batch: its rebuild and its tiles
    this._scratch = null; // an empty Field: checks the `at` of a time move before the rebuild
    this._flush = this._flush.bind(this);
    this._stale = new Map(); // canvas → coords: touched while off screen, re-drawn once in view
    this._staticEdges = null; // timeEdges(_data), computed when the time of `at` first moves
    /** Tiles drawn since the layer was made (created, re-drawn, refreshed: every renderTile). */
    this.drawnTiles = 0;
    /** Tiles queued again by redrawBounds and its callers (upsert, remove, expire, a time move). */
    this.redrawnTiles = 0;
    this.on("tileunload", this._releaseTile, this);
    this._loader = this.options.sources ? new AreaLoader(this.options.sources, this.options.loaderOptions ?? {}) : null;
    this._loaderEvents = {
      loading: (e) => this.fire("dataloading", e.detail),
      data: (e) => this._onLoaderData(e.detail),
      error: (e) => this.fire("dataerror", { errors: e.detail.errors, error: e.detail.errors[0], area: e.detail.area }),
      idle: (e) => this.fire("dataidle", e.detail),
    };
    if (data != null) this._setField(data);
  },

  onAdd(map) {
    if (this._shownStale) this._refreshShown();
    GridLayer.prototype.onAdd.call(this, map);
    if (this._loader) {
      for (const [type, fn] of Object.entries(this._loaderEvents)) this._loader.addEventListener(type, fn);
      map.on("moveend", this._requestView, this);
      this._loader.load(this._viewCircle());
    }
  },

  onRemove(map) {
    if (this._loader) {
      map.off("moveend", this._requestView, this);
      for (const [type, fn] of Object.entries(this._loaderEvents)) this._loader.removeEventListener(type, fn);
      this._loader.abort();
    }
    clearTimeout(this._drainTimer);
    this._drainTimer = null;
    this._queue = [];
    clearTimeout(this._flushTimer);
    this._flushTimer = null;
    this._dirty = [];
    this._stale.clear();
    GridLayer.prototype.onRemove.call(this, map);
  },

  createTile(coords, done) {
    const tile = DomUtil.create("canvas", "rgeofield-tile");
    const size = Math.max(1, Math.round(this.getTileSize().x * (this.options.pixelRatio ?? (window.devicePixelRatio || 1))));
    tile.width = size;
    tile.height = size;
    this._enqueue({ tile, coords, done }); // done() must come after createTile returns
    return tile;
  },

  /** Replaces the data (as in the constructor) and re-draws; throws, keeping the old field, when it cannot be loaded. */
  setData(data) {
    this._setField(data);
    return this.rerender();
  },

  /** Draws only the collections named (null: all); re-builds the field from the current data. */
  setCollections(names) {
    this.options.collections = names ? [...names] : null;
    if (this._data !== null) this._setField(this._data);
    return this.rerender();
  },

  /**
   * Draws the field at `{ time, altitude }` (Field.at: times as RFC 3339 text or ms since 1970,
   * altitude in metres; either may be left out), or the whole field with null. Re-draws in place
   * from the data held (nothing is fetched); later data is shown at the same `at`. Throws, keeping
   * what is shown, when Field.at rejects it.
   */
  setAt(at) {
    const next = at && (at.time != null || at.altitude != null) ? { ...at } : null;
    const only = this._map && this._shown ? this._switchedBetween(this.options.at, next) : null;
    if (only === null) {
      this._updateShown(next);
      this._shownStale = false;
      this.options.at = next;
      return this.rerender();
    }
    // Only the time moved: checked now, the snapshot rebuilt with the next batch of changes (when
    // a unit switches in between; nothing switching, the snapshot drawn is the same field).
    (this._scratch ??= Field.fromRGeoJSON({ type: "FeatureCollection", features: [] })).at(next).free();
    this.options.at = next;
    if (only.length) {
      this._shownStale = true;
      this.redrawBounds(only);
    }
    return this;
  },

  /** The `{ time, altitude }` drawn (see setAt), or null. */
  getAt() {
    return this.options.at;
  },

  /**
   * The Field drawn: getField().at(getAt()), or getField() itself without `at` (null without
   * data). Rebuilt first when temporary units changed since (the tiles follow within liveInterval).
   */
  getShownField() {
    if (this._shownStale) this._refreshShown();
    return this._shown ?? this._field;
  },

  /**
   * Adds or replaces the temporary unit(s) `id` from one RGeoJSON Feature (object or text;
   * Field.upsert), `options.expires` (ms or RFC 3339) ending them; re-draws only the tiles on
   * screen meeting the boxes it returns. Returns Field.upsert's `{ bounds }`. Throws, changing
   * nothing, for a feature the field rejects or when the layer has no field yet. The layer keeps
   * the feature and applies it again to the fields of later data (setData, setCollections,
   * sources), until remove or expire drops it.
   */
  upsert(id, feature, options) {
    if (typeof id !== "string") throw new TypeError(`FieldLayer.upsert(id, …) takes a string id, found ${typeof id}`);
    const field = this._field;
    if (!field) throw new Error(`FieldLayer.upsert("${id}"): the layer has no field yet; give it data first`);
    const result = field.upsert(id, feature, options ?? undefined);
    this._live.set(id, liveEntry(feature, options, result.bounds, ++this._liveVersion));
    this._liveChanged([id], result.bounds);
    return result;
  },

  /**
   * Removes the temporary unit(s) `id` (Field.remove): `{ bounds }`, or null when not held.
   * (Not `remove`: that is Leaflet's, taking the layer off its map.)
   */
  removeUnit(id) {
    if (typeof id !== "string") throw new TypeError(`FieldLayer.removeUnit(id) takes the id of temporary units (a string), found ${typeof id}`);
    const result = this._field?.remove(id) ?? null;
    this._live.delete(id);
    if (result) this._liveChanged([id], result.bounds);
    return result;
  },

  /** Drops the temporary units expired at `time` (ms or RFC 3339; Field.expire): `{ ids, bounds }`. */
  expire(time) {
    if (!this._field) return { ids: [], bounds: [] };
    const result = this._field.expire(time);
    for (const id of result.ids) this._live.delete(id);
    if (result.ids.length) this._liveChanged(result.ids, result.bounds);
    return result;
  },

  /** The temporary features held: id → { feature, options, version } (version grows with each change). */
  getLive() {
    return this._live;
  },

  /**
   * Re-draws the tiles meeting lon/lat boxes `[[west, south, east, north], …]` (world copies
   * included), together with any other change made within liveInterval ms, after rebuilding the
   * snapshot of `at` if temporary units changed. Touched tiles off screen are re-drawn when they
   * come into view. Fires "redraw" { tiles, bounds, start, duration } when the tiles are
   * queued (`tiles`: how many; `duration`: ms of the snapshot's rebuild and the queueing).
   */
  redrawBounds(bounds) {
    checkBounds(bounds);
    if (!this._map) return this; // no tiles: those made on onAdd are drawn from the field as it is then
    for (const b of bounds) this._dirty.push(b);
    this._scheduleFlush();
    return this;
  },

  /** Changes the colour ramp (see options.ramp); throws for a ramp the renderer rejects. */
  setRamp(ramp) {
    this._field?.renderTile(0, 0, 0, { size: 1, ramp });
    this.options.ramp = ramp;
    return this.rerender();
  },

  /** Re-draws every tile on screen in place. */
  rerender() {
    this._stale.clear();
    if (!this._map) return this;
    // A tile still queued will be drawn with the new field anyway.
    const queued = new Set(this._queue.map((job) => job.tile));
    for (const { el, coords } of Object.values(this._tiles)) {
      if (!queued.has(el)) this._enqueue({ tile: el, coords: this._wrapCoords(coords), done: null });
    }
    return this;
  },

  /**
   * With `sources`: asks them again for the view (what they cached around it is dropped first;
   * the current field stays until an answer replaces it). What a Retry button calls.
   */
  reload() {
    if (this._loader && this._map) this._loader.reload(this._viewCircle());
    return this;
  },

  /**
   * True while tiles wait to be drawn (after createTile, setData, setCollections, setRamp) or
   * temporary changes wait for their re-draw.
   */
  isDrawing() {
    return this._queue.length > 0 || this._flushTimer !== null;
  },

  /** The current Field, or null. */
  getField() {
    return this._field;
  },

  /** The data the field was built from (parsed), or null. */
  getData() {
    return this._data;
  },

  /** The AreaLoader of options.sources, or null. */
  getLoader() {
    return this._loader;
  },

  /** Ω at a LatLng of the field drawn (getShownField(); 0 without a field). */
  valueAt(latlng) {
    const { lat, lng } = latlng.wrap();
    const field = this.getShownField();
    return field ? field.valueAt(lng, lat) : 0;
  },

  /**
   * `[{ unit, value }]` of the units of the field drawn reaching a LatLng, `unit` indexing
   * getShownField().units (getField().units without `at`).
   */
  unitsAt(latlng) {
    const { lat, lng } = latlng.wrap();
    const field = this.getShownField();
    return field ? field.unitsAt(lng, lat) : [];
  },

  /** Replaces the snapshot drawn by `_field.at(at)` (none for null); fires "shownchange". */
  _updateShown(at, field = this._field) {
    const next = field && at ? field.at(at) : null; // may throw: nothing changed yet
    this._shown?.free();
    this._shown = next;
    this.fire("shownchange", { field: next ?? field, at });
  },

  _setField(data) {
    let field;
    let parsed = data;
    if (data instanceof Field) {
      if (this.options.collections) throw new Error("options.collections needs RGeoJSON data, not a Field");
      field = data;
    } else {
      parsed = typeof data === "string" ? JSON.parse(data) : data;
      field = Field.fromRGeoJSON(filterCollections(parsed, this.options.collections), this.options.fieldOptions ?? undefined);
      if (field.coordinates !== "lonlat") {
        field.free();
        throw new Error('a map layer needs a lonlat field; remove fieldOptions.coordinates = "planar"');
      }
    }
    const errors = field === this._field ? [] : this._applyLive(field);
    if (this.options.at) {
      try {
        this._updateShown(this.options.at, field);
      } catch (e) {
        if (!(data instanceof Field)) field.free();
        throw e;
      }
    }
    if (this._ownsField && this._field !== field) this._field.free();
    this._field = field;
    this._ownsField = !(data instanceof Field);
    this._data = data instanceof Field ? null : parsed;
    this._staticEdges = null;
    this._shownStale = false;
    this.fire("fieldchange", { field });
    if (errors.length) this.fire("dataerror", { errors, error: errors[0] });
  },

  /** Upserts the temporary features held into a new field; those it rejects are dropped (returned). */
  _applyLive(field) {
    const errors = [];
    for (const [id, { feature, options }] of this._live) {
      try {
        field.upsert(id, feature, options ?? undefined);
      } catch (e) {
        this._live.delete(id);
        errors.push(new Error(`temporary unit "${id}" dropped: ${e.message}`));
      }
    }
    return errors;
  },

  _liveChanged(ids, bounds) {
    if (this.options.at) this._shownStale = true;
    this.fire("livechange", { ids, bounds });
    this.redrawBounds(bounds);
  },

  _refreshShown() {
    this._shownStale = false;
    if (this.options.at && this._field) this._updateShown(this.options.at);
  },

  _scheduleFlush() {
    if (this._flushTimer !== null || !this._map) return;
    const wait = Math.max(0, this._lastFlush + this.options.liveInterval - performance.now());
    this._flushTimer = setTimeout(this._flush, wait);
  },

  /**
   * The batch of temporary changes: the snapshot rebuilt once, the union of touched tiles queued.
   * Not before the last batch is drawn, nor before LIVE_COST_FACTOR times its cost (rebuild and
   * tiles) has passed since it began: changes gather meanwhile, so a busy layer re-draws less
   * often rather than falling behind.
   */
  _flush() {
    this._flushTimer = null;
    if (!this._map) return;
    const now = performance.now();
    const due = this._queue.some((job) => job.redraw) ? now + 8 : this._lastFlush + Math.max(this.options.liveInterval, LIVE_COST_FACTOR * this._batchCost);
    if (due > now) {
      this._flushTimer = setTimeout(this._flush, Math.max(4, due - now));
      return;
    }
    this._lastFlush = now;
    if (this._shownStale) this._refreshShown();
    this._batchCost = performance.now() - now;
    const boxes = this._dirty;
    this._dirty = [];
    this._queueTouched(boxes, now);
  },

  /** Queues the tiles on screen meeting `boxes`; marks those off screen stale. Fires "redraw". */
  _queueTouched(boxes, start) {
    const queued = new Set(this._queue.map((job) => job.tile));
    const view = this._viewTiles();
    const tests = new Map();
    let tiles = 0;
    for (const { el, coords } of Object.values(this._tiles)) {
      if (!tests.has(coords.z)) tests.set(coords.z, tileTest(boxes, coords.z));
      if (!tests.get(coords.z)(coords.x, coords.y)) continue;
      if (view && coords.z === view.z && view.range.contains(coords)) {
        this._stale.delete(el);
        if (!queued.has(el)) {
          this._enqueue({ tile: el, coords: this._wrapCoords(coords), done: null, redraw: true });
          tiles++;
        }
      } else {
        this._stale.set(el, coords);
      }
    }
    this.redrawnTiles += tiles;
    this.fire("redraw", { tiles, bounds: boxes, start, duration: performance.now() - start });
  },

  /** The tile range on screen at the tile zoom, or null before the first view. */
  _viewTiles() {
    if (!this._map || this._tileZoom === undefined) return null;
    return { z: this._tileZoom, range: this._pxBoundsToTileRange(this._getTiledPixelBounds(this._map.getCenter())) };
  },

  /** GridLayer's own, then the stale tiles that came into view are queued. */
  _update(center) {
    GridLayer.prototype._update.call(this, center);
    if (!this._stale.size) return;
    const view = this._viewTiles();
    if (!view) return;
    const queued = new Set(this._queue.map((job) => job.tile));
    for (const [el, coords] of this._stale) {
      if (coords.z === view.z && view.range.contains(coords)) {
        this._stale.delete(el);
        if (!queued.has(el)) {
          this._enqueue({ tile: el, coords: this._wrapCoords(coords), done: null, redraw: true });
          this.redrawnTiles++;
        }
      }
    }
  },

  /**
   * The boxes where the field drawn can change from `at` to `next`: [] when nothing switches on
   * or off in between, the boxes of the temporary ids whose windows begin or end in between, or
   * null (everything) when the altitude changes, either side has no time, or a window of the
   * data itself begins or ends in between.
   */
  _switchedBetween(at, next) {
    if (!at || !next || (at.altitude ?? null) !== (next.altitude ?? null)) return null;
    const [t0, t1] = [instantMs(at.time), instantMs(next.time)];
    if (t0 === null || t1 === null) return null;
    if (t0 === t1) return [];
    // 1 ms either side: the field counts in seconds as f64, this in ms.
    const [lo, hi] = [Math.min(t0, t1) - 1, Math.max(t0, t1) + 1];
    if (this._data === null) return null; // a Field given: its windows are not known here
    this._staticEdges ??= timeEdges(this._data);
    if (this._staticEdges.always || edgeIn(this._staticEdges.edges, lo, hi)) return null;
    const boxes = [];
    for (const entry of this._live.values()) {
      if (entry.always || edgeIn(entry.edges, lo, hi)) boxes.push(...entry.bounds);
    }
    return boxes;
  },

  _onLoaderData({ document }) {
    try {
      this.setData(document);
      this.fire("dataload", { field: this._field, document });
    } catch (e) {
      this.fire("dataerror", { errors: [e], error: e });
    }
  },

  _viewCircle() {
    const b = this._map.getBounds();
    const c = circleOfBounds(Math.max(b.getSouth(), -85), b.getWest(), Math.min(b.getNorth(), 85), b.getEast());
    return { ...c, lon: ((((c.lon + 180) % 360) + 360) % 360) - 180 };
  },

  _requestView() {
    this._loader.request(this._viewCircle());
  },

  /** tileunload: the canvas's backing store is freed now (not when the element is collected). */
  _releaseTile({ tile }) {
    tile.width = 0;
    tile.height = 0;
    this._stale.delete(tile);
    if (this._queue.length) this._queue = this._queue.filter((job) => job.tile !== tile);
  },

  _enqueue(job) {
    this._queue.push(job);
    this._drainTimer ??= setTimeout(this._drain, 0);
  },

  _drain() {
    this._drainTimer = null;
    const start = performance.now();
    while (this._queue.length && performance.now() - start < DRAW_BUDGET_MS) this._draw(this._queue.shift());
    if (this._queue.length) this._drainTimer = setTimeout(this._drain, 0);
  },

  _draw({ tile, coords, done, redraw }) {
    let error = null;
    // A tile Leaflet pruned before its turn is not drawn; a tile still waiting for createTile's
    // done() is connected already (Leaflet appends it right after createTile).
    if (this._field && tile.isConnected) {
      const start = performance.now();
      try {
        const size = tile.width;
        // Not getShownField(): a snapshot waiting for its rebuild is rebuilt by the next batch,
        // which re-draws this tile too if the change reaches it.
        const rgba = (this._shown ?? this._field).renderTile(coords.z, coords.x, coords.y, { size, ramp: this.options.ramp });
        tile.getContext("2d").putImageData(new ImageData(rgba, size, size), 0, 0);
        this.drawnTiles++;
        if (redraw) this._batchCost += performance.now() - start;
        this.fire("tiledraw", { tile, coords, start, duration: performance.now() - start });
      } catch (e) {
        error = e;
      }
    } else if (!this._field) {
      tile.getContext("2d").clearRect(0, 0, tile.width, tile.height);
    }
    done?.(error, tile);
  },
});

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data, options) {
  return new FieldLayer(data, options);
}
