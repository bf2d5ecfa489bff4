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
// pixels, filled with Field.renderTile. Tiles are drawn one after another in short tasks (the
// DrawQueue of draw-queue.js), so that panning stays smooth; new data re-draws the tiles on
// screen in place (no blank flash). A tile Leaflet prunes (tileunload) gives its pixels back at
// once: its canvas shrinks to 0×0 and the draw queue lets go of it, so a long session keeps only
// the tiles on screen and Leaflet's keepBuffer around them.
//
// Temporary units (upsert, remove, expire) re-draw only the tiles they touch: the boxes the field
// returns are gathered (the LiveBatch of live-batch.js), and at most once per `liveInterval` ms
// (and not before the re-draws of the last batch are done) the snapshot drawn (setAt) is rebuilt
// once and the tiles on screen meeting any box (the core's touchedTiles) are queued; touched
// tiles off screen (Leaflet's keepBuffer) are re-drawn when they come into view. Moving the time
// of `at` re-draws only where a unit switches on or off in between (the field's
// switchedBetween). The temporary features are kept (LiveUnits of live-units.js) and applied
// again to the fields of later data. Only this file knows Leaflet: the draw queue, the batching
// and the record of temporary units serve any map library. Weekly schedules in a named time zone
// get their offsets from Intl (timezones.js' resolveAround) for a month around the time shown,
// when data arrives and when setAt leaves what was resolved (a "timezones" event says so).
//
// Leaflet is a peer dependency, imported as the module "leaflet": bundlers resolve it; a page
// without a bundler maps it with an import map to Leaflet's dist/leaflet-src.esm.js.
import { DomUtil, GridLayer, Util } from "leaflet";
import { DrawQueue } from "./draw-queue.js";
import { LiveBatch, tileTest } from "./live-batch.js";
import { LiveUnits } from "./live-units.js";
import { Field, validateOptions } from "./rgeofield.js";
import { AreaLoader, circleOfBounds, filterCollections } from "./sources.js";
import { resolveAround } from "./timezones.js";

/** rgeofield/sources' collection filter, which the layer applies: exported here too, as before. */
export { filterCollections };

/** Checks `bounds` is a list of [west, south, east, north] boxes of finite numbers. */
function checkBounds(bounds) {
  if (!Array.isArray(bounds) || !bounds.every((b) => Array.isArray(b) && b.length === 4 && b.every(Number.isFinite))) {
    throw new TypeError("redrawBounds takes a list of [west, south, east, north] boxes in degrees");
  }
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
   * `data`: RGeoJSON text or object (any container Field.fromRGeoJSON accepts), documents (an
   * array of texts or `{ text, collection }`, loaded together by Field.fromDocuments: what
   * `sources` give), a Field (drawn as it is; not freed by the layer), or null (nothing yet; e.g.
   * with `sources`). Texts go to the core as they are.
   */
  initialize(data, options) {
    Util.setOptions(this, options);
    if (this.options.tileSize !== 256) throw new Error("FieldLayer draws 256-pixel Web Mercator tiles: leave tileSize at 256");
    this._data = null;
    this._field = null;
    this._ownsField = false;
    this._shown = null; // Field.at(options.at) of _field, owned by the layer; null: _field itself
    this._drawQueue = new DrawQueue((job) => this._draw(job));
    this._live = new LiveUnits(); // the temporary features, applied to every new field
    this._shownStale = false; // temporary units changed (or the time moved) since _shown was built
    this._batch = new LiveBatch((boxes, start) => this._redrawBatch(boxes, start), {
      interval: () => this.options.liveInterval,
      drawing: () => this._drawQueue.hasRedraw(),
    });
    this._stale = new Map(); // canvas → coords: touched while off screen, re-drawn once in view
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
    this._drawQueue.clear();
    this._batch.cancel();
    this._stale.clear();
    GridLayer.prototype.onRemove.call(this, map);
  },

  createTile(coords, done) {
    const tile = DomUtil.create("canvas", "rgeofield-tile");
    const size = Math.max(1, Math.round(this.getTileSize().x * (this.options.pixelRatio ?? (window.devicePixelRatio || 1))));
    tile.width = size;
    tile.height = size;
    this._drawQueue.push({ tile, coords, done }); // done() must come after createTile returns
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
    if (next) validateOptions("at", next); // throws what Field.at would: nothing changed yet
    // New time-zone tables may change the field at any instant: everything is re-drawn then.
    const zoned = this._resolveTimeZones(this._field, next);
    const only = this._map && this._shown && !zoned ? this._switchedBetween(this.options.at, next) : null;
    if (only === null) {
      this._updateShown(next);
      this._shownStale = false;
      this.options.at = next;
      return this.rerender();
    }
    // Only the time moved: the snapshot is rebuilt with the next batch of changes when a unit
    // switches (nothing switching, the snapshot drawn is the same field).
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
    this._live.set(id, feature, options, result.bounds);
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
    return this._live.entries;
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
    this._batch.add(bounds);
    return this;
  },

  /** Changes the colour ramp (see options.ramp); throws for a ramp the renderer rejects. */
  setRamp(ramp) {
    validateOptions("render", { ramp });
    this.options.ramp = ramp;
    return this.rerender();
  },

  /** Re-draws every tile on screen in place. */
  rerender() {
    this._stale.clear();
    if (!this._map) return this;
    // A tile still queued will be drawn with the new field anyway.
    const queued = this._drawQueue.tiles();
    for (const { el, coords } of Object.values(this._tiles)) {
      if (!queued.has(el)) this._drawQueue.push({ tile: el, coords: this._wrapCoords(coords), done: null });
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
    return this._drawQueue.size > 0 || this._batch.pending;
  },

  /** The current Field, or null. */
  getField() {
    return this._field;
  },

  /** The data the field was built from, as given (text, object or documents), or null. */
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
    if (data instanceof Field) {
      if (this.options.collections) throw new Error("options.collections needs RGeoJSON data, not a Field");
      field = data;
    } else {
      field = this._load(data);
      if (field.coordinates !== "lonlat") {
        field.free();
        throw new Error('a map layer needs a lonlat field; remove fieldOptions.coordinates = "planar"');
      }
    }
    const errors = field === this._field ? [] : this._live.applyTo(field);
    this._resolveTimeZones(field, this.options.at);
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
    this._data = data instanceof Field ? null : data;
    this._shownStale = false;
    this.fire("fieldchange", { field });
    if (errors.length) this.fire("dataerror", { errors, error: errors[0] });
  },

  /**
   * Gives `field` the offsets of its schedules' time zones around the time of `at` when they are
   * not resolved there (rgeofield/timezones); fires "timezones" with what was done. True when the
   * field took new tables.
   */
  _resolveTimeZones(field, at) {
    const done = field && at ? resolveAround(field, at.time) : null;
    if (done) this.fire("timezones", done);
    return done !== null && done.resolved.length > 0;
  },

  /**
   * A new Field of `data` (not a Field), the collections of options.collections only: the core
   * filters them (its `collections` load option), texts go to it as they are.
   */
  _load(data) {
    const names = this.options.collections;
    const options = { ...(this.options.fieldOptions ?? {}), ...(names ? { collections: names } : {}) };
    if (Array.isArray(data) && data.every((d) => typeof d === "string" || typeof d?.text === "string")) {
      return Field.fromDocuments(data, options);
    }
    return Field.fromRGeoJSON(data, options);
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

  /** A batch of changes (LiveBatch): the snapshot rebuilt once, the touched tiles queued. */
  _redrawBatch(boxes, start) {
    if (!this._map) return;
    if (this._shownStale) this._refreshShown();
    this._queueTouched(boxes, start);
  },

  /** Queues the tiles on screen meeting `boxes`; marks those off screen stale. Fires "redraw". */
  _queueTouched(boxes, start) {
    const queued = this._drawQueue.tiles();
    const view = this._viewTiles();
    const tests = this._tileTests(boxes);
    let tiles = 0;
    for (const { el, coords } of Object.values(this._tiles)) {
      if (!tests.get(coords.z)(coords.x, coords.y)) continue;
      if (view && coords.z === view.z && view.range.contains(coords)) {
        this._stale.delete(el);
        if (!queued.has(el)) {
          this._drawQueue.push({ tile: el, coords: this._wrapCoords(coords), done: null, redraw: true });
          tiles++;
        }
      } else {
        this._stale.set(el, coords);
      }
    }
    this.redrawnTiles += tiles;
    this.fire("redraw", { tiles, bounds: boxes, start, duration: performance.now() - start });
  },

  /**
   * zoom → has(x, y): which loaded tiles meet `boxes`, for each zoom of the tiles loaded, the
   * boxes first cut to the area those tiles cover (world copies included).
   */
  _tileTests(boxes) {
    const areas = new Map();
    for (const { coords } of Object.values(this._tiles)) {
      const [nw, se] = this._tileCoordsToNwSe(coords);
      const a = areas.get(coords.z);
      areas.set(coords.z, a ? [Math.min(a[0], nw.lng), Math.min(a[1], se.lat), Math.max(a[2], se.lng), Math.max(a[3], nw.lat)] : [nw.lng, se.lat, se.lng, nw.lat]);
    }
    return new Map([...areas].map(([z, area]) => [z, tileTest(boxes, z, area)]));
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
    const queued = this._drawQueue.tiles();
    for (const [el, coords] of this._stale) {
      if (coords.z === view.z && view.range.contains(coords)) {
        this._stale.delete(el);
        if (!queued.has(el)) {
          this._drawQueue.push({ tile: el, coords: this._wrapCoords(coords), done: null, redraw: true });
          this.redrawnTiles++;
        }
      }
    }
  },

  /**
   * The boxes where the field drawn can change from `at` to `next` (the field's switchedBetween:
   * the units whose activity differs; [] when none), or null (everything) when the altitude
   * changes, either side has no time, or too many units switch.
   */
  _switchedBetween(at, next) {
    if (!at || !next || (at.altitude ?? null) !== (next.altitude ?? null)) return null;
    if (at.time == null || next.time == null) return null;
    const { all, bounds } = this._field.switchedBetween(at.time, next.time);
    return all ? null : bounds;
  },

  _onLoaderData({ documents }) {
    try {
      this.setData(documents);
      this.fire("dataload", { field: this._field, documents });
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
    this._drawQueue.drop(tile);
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
        if (redraw) this._batch.addCost(performance.now() - start);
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
