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
// Leaflet is a peer dependency, imported as the module "leaflet": bundlers resolve it; a page
// without a bundler maps it with an import map to Leaflet's dist/leaflet-src.esm.js.
import { DomUtil, GridLayer, Util } from "leaflet";
import { Field } from "./rgeofield.js";
import { AreaLoader, circleOfBounds } from "./sources.js";

/** Milliseconds of tile drawing per task before the layer yields to the browser. */
const DRAW_BUDGET_MS = 12;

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
    /** Opacity of the layer, 0–1 (DESIGN §4: 0.5). */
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
    this._updateShown(next);
    this.options.at = next;
    return this.rerender();
  },

  /** The `{ time, altitude }` drawn (see setAt), or null. */
  getAt() {
    return this.options.at;
  },

  /** The Field drawn: getField().at(getAt()), or getField() itself without `at` (null without data). */
  getShownField() {
    return this._shown ?? this._field;
  },

  /** Changes the colour ramp (see options.ramp); throws for a ramp the renderer rejects. */
  setRamp(ramp) {
    this._field?.renderTile(0, 0, 0, { size: 1, ramp });
    this.options.ramp = ramp;
    return this.rerender();
  },

  /** Re-draws every tile on screen in place. */
  rerender() {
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

  /** True while tiles wait to be drawn (after createTile, setData, setCollections, setRamp). */
  isDrawing() {
    return this._queue.length > 0;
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
    if (this.options.at) {
      try {
        this._updateShown(this.options.at, field);
      } catch (e) {
        if (!(data instanceof Field)) field.free();
        throw e;
      }
    }
    if (this._ownsField) this._field.free();
    this._field = field;
    this._ownsField = !(data instanceof Field);
    this._data = data instanceof Field ? null : parsed;
    this.fire("fieldchange", { field });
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

  _draw({ tile, coords, done }) {
    let error = null;
    // A tile Leaflet pruned before its turn is not drawn; a tile still waiting for createTile's
    // done() is connected already (Leaflet appends it right after createTile).
    if (this._field && tile.isConnected) {
      const start = performance.now();
      try {
        const size = tile.width;
        const rgba = this.getShownField().renderTile(coords.z, coords.x, coords.y, { size, ramp: this.options.ramp });
        tile.getContext("2d").putImageData(new ImageData(rgba, size, size), 0, 0);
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
