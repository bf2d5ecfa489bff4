// rgeofield's map-layer core, free of any map library: what the Leaflet, MapLibre and OpenLayers
// layers (leaflet.js, maplibre.js, openlayers.js) share. It holds the data and the Field built
// from it (the collections chosen, the snapshot Field.at of the time and altitude drawn), the
// temporary units (LiveUnits of live-units.js, applied again to the fields of later data), the
// AreaLoader of the layer's sources, and the tile scheduling (TileScheduler of tile-scheduler.js:
// the draw queue, the renderer, the re-draws of only the touched tiles). Each adapter is the thin
// part its library needs: it hands over tiles, says which are on screen, and turns the core's
// events into its library's.
//
// With the tile pool (a renderer that can `ask` and `change`: pool.js) the data goes to the workers
// as it was given and is parsed there: the core holds no Field of it. What was loaded comes back
// as a summary (fieldchange, dataload), the async answers (describe, probe) are asked of a worker,
// and the temporary changes made through upsertAsync, removeUnitAsync and expireAsync go to the
// pool's first worker in order (layer-core-ops.js), which answers where each touched. A caller of
// a synchronous method that needs a Field (getField, getShownField, valueAt, unitsAt, upsert,
// removeUnit, expire) has one built on the main thread on first use (_mainField), kept in step
// with every later change until new data replaces it. A Field given as it is, and `workers: 0`,
// keep the Field on the main thread as before.
//
// Events (emit(type, detail)): fieldchange { field, summary }, shownchange { field, at }, livechange
// { ids, bounds }, redraw { tiles, bounds, start, duration }, tiledraw { tile, coords, start,
// duration }, rampchange { ramp }, dataloading { area }, dataload { field, documents, summary },
// dataerror { errors, error, area? }, dataidle { aborted }, timezones { resolved, unknown, from,
// to }. `field` is null in them while the field lives in the workers only.
import { summaryOf } from "./layer-core-answers.js";
import { PendingOps } from "./layer-core-ops.js";
import { IN_WORKERS } from "./layer-core-workers.js";
import { LiveUnits } from "./live-units.js";
import { canUseWorkers, defaultWorkers, WorkerPool } from "./pool.js";
import { MainThreadRenderer } from "./renderer.js";
import { Field, validateOptions } from "./rgeofield.js";
import { AreaLoader, circleOfBounds } from "./sources.js";
import { TileScheduler } from "./tile-scheduler.js";
import { resolveAround } from "./timezones.js";

/** The options every adapter takes, with their defaults. */
export const CORE_DEFAULTS = Object.freeze({
  opacity: 0.5,
  ramp: "prototype",
  collections: null,
  fieldOptions: null,
  at: null,
  sources: null,
  loaderOptions: null,
  pixelRatio: null,
  liveInterval: 100,
  renderer: null,
  workers: null,
});

/** Checks `bounds` is a list of [west, south, east, north] boxes of finite numbers. */
function checkBounds(bounds) {
  if (!Array.isArray(bounds) || !bounds.every((b) => Array.isArray(b) && b.length === 4 && b.every(Number.isFinite))) {
    throw new TypeError("redrawBounds takes a list of [west, south, east, north] boxes in degrees");
  }
}

/** The search circle of a view `[west, south, east, north]`, its centre's longitude within ±180°. */
export function viewCircle([west, south, east, north]) {
  const c = circleOfBounds(Math.max(south, -85), west, Math.min(north, 85), east);
  return { ...c, lon: ((((c.lon + 180) % 360) + 360) % 360) - 180 };
}

/**
 * The renderer a layer draws with when not given one: a WorkerPool of `workers` (null: the
 * default, min(hardwareConcurrency − 1, 4)), or the main-thread renderer for `workers: 0` and
 * where module workers cannot run.
 */
export function defaultRenderer(workers) {
  if (workers != null && (!Number.isInteger(workers) || workers < 0)) throw new RangeError(`options.workers takes an integer ≥ 0, found ${workers}`);
  if (workers === 0 || !canUseWorkers()) return new MainThreadRenderer();
  return new WorkerPool({ workers: workers ?? defaultWorkers() });
}

/** Canvas pixels per side of a 256-pixel tile at `pixelRatio` (null: the window's). */
export function tilePixels(pixelRatio) {
  return Math.max(1, Math.round(256 * (pixelRatio ?? (globalThis.devicePixelRatio || 1))));
}

export class LayerCore {
  /**
   * `data` as the adapters take it; `options`: the adapter's options object (CORE_DEFAULTS' keys;
   * the core reads and writes ramp, collections and at there); `host`: the adapter — `emit(type,
   * detail)`, `tiles()`, `inView(record)`, optional `refresh(records)` (see tile-scheduler.js),
   * `attached()` (true while on a map) and `viewBounds()` ([west, south, east, north] on screen).
   */
  constructor(data, options, host) {
    this.options = options;
    this._host = host;
    this._data = null;
    this._field = null;
    this._ownsField = false;
    this._shown = null; // Field.at(options.at) of _field, owned by the core; null: _field itself
    this._shownStale = false; // temporary units changed (or the time moved) since _shown was built
    this._version = 0; // grows with every change of what is drawn (the renderer's `version`)
    this._live = new LiveUnits();
    this._ownsRenderer = !options.renderer;
    const renderer = options.renderer ?? defaultRenderer(options.workers);
    // A renderer holding copies of the field that answers about them: the data is parsed there only.
    this._pooled = typeof renderer.ask === "function" && typeof renderer.change === "function";
    this._remote = false; // true while the field of _data lives in the workers only (_field null until asked for)
    this._summary = null; // the summary of what was loaded (layer-core-answers.js)
    this._unanswered = false; // the workers were let go of before they said what the data held
    this._ops = new PendingOps((ops) => renderer.change(ops, { version: this._version, made: this._made() }));
    this.tiles = new TileScheduler({
      host,
      source: () => {
        this._ops.flush(); // a worker sees the changes made before this tile, in order
        const field = this._shown ?? this._field;
        return { field, empty: !field && !this._remote, version: this._version, ramp: this.options.ramp, made: this._made() };
      },
      emit: (type, detail) => host.emit(type, detail),
      renderer,
      interval: () => this.options.liveInterval,
      onBatch: () => this._shownStale && this._refreshShown(),
    });
    this._loader = options.sources ? new AreaLoader(options.sources, options.loaderOptions ?? {}) : null;
    // The loader's events in the order it fires them, even when the workers answer a load later.
    this._afterLoad = null; // while a load of the loader's documents waits for the workers: the events after it
    this._loaderEvents = {
      loading: (e) => this._inOrder(() => host.emit("dataloading", e.detail)),
      data: (e) => this._inOrder(() => this._onLoaderData(e.detail)),
      error: (e) => this._inOrder(() => host.emit("dataerror", { errors: e.detail.errors, error: e.detail.errors[0], area: e.detail.area })),
      idle: (e) => this._inOrder(() => host.emit("dataidle", e.detail)),
    };
    if (data != null) this._setField(data);
  }

  /** The layer was put on a map: the snapshot brought up to date, the sources asked for the view. */
  attach() {
    if (this._shownStale) this._refreshShown();
    if (this._unanswered) {
      this._unanswered = false; // the summary of the data was never answered (the pool was let go of)
      this._setField(this._data);
    }
    if (!this._loader) return;
    for (const [type, fn] of Object.entries(this._loaderEvents)) this._loader.addEventListener(type, fn);
    this._loader.load(viewCircle(this._host.viewBounds()));
  }

  /** The layer left its map: loads aborted, jobs and batches dropped, the workers of its own pool let go (started again when needed). */
  detach() {
    if (this._loader) {
      for (const [type, fn] of Object.entries(this._loaderEvents)) this._loader.removeEventListener(type, fn);
      this._loader.abort();
    }
    this.tiles.clear();
    if (this._ownsRenderer) this.tiles.renderer.dispose?.();
  }

  /** The map stopped moving: the sources are asked for the view (debounced by the loader). */
  viewSettled() {
    this._loader?.request(viewCircle(this._host.viewBounds()));
  }

  setData(data) {
    this._setField(data);
    this.tiles.redrawAll();
  }

  setCollections(names) {
    this.options.collections = names ? [...names] : null;
    if (this._data !== null) this._setField(this._data);
    this.tiles.redrawAll();
  }

  /** Field.at of `at` drawn (null: the whole field); only the tiles of switching units when only the time moves. */
  setAt(at) {
    const next = at && (at.time != null || at.altitude != null) ? { ...at } : null;
    if (next) validateOptions("at", next); // throws what Field.at would: nothing changed yet
    if (this._remote && !this._field) return this._setAtInWorkers(next);
    // New time-zone tables may change the field at any instant: everything is re-drawn then.
    const zoned = this._resolveTimeZones(this._field, next);
    const only = this._host.attached() && this._shown && !zoned ? this._switchedBetween(this.options.at, next) : null;
    if (only === null) {
      this._updateShown(next);
      this._shownStale = false;
      this.options.at = next;
      this.tiles.redrawAll();
      return;
    }
    // Only the time moved: the snapshot is rebuilt with the next batch of changes when a unit
    // switches (nothing switching, the snapshot drawn is the same field).
    this.options.at = next;
    if (only.length) {
      this._shownStale = true;
      this.redrawBounds(only);
    }
  }

  getShownField() {
    this._mainField();
    if (this._shownStale) this._refreshShown();
    return this._shown ?? this._field;
  }

  upsert(id, feature, options) {
    if (typeof id !== "string") throw new TypeError(`FieldLayer.upsert(id, …) takes a string id, found ${typeof id}`);
    const field = this._mainField();
    if (!field) throw new Error(`FieldLayer.upsert("${id}"): the layer has no field yet; give it data first`);
    const result = field.upsert(id, feature, options ?? undefined);
    this._live.set(id, feature, options, result.bounds);
    this._liveChanged([id], result.bounds);
    return result;
  }

  removeUnit(id) {
    if (typeof id !== "string") throw new TypeError(`FieldLayer.removeUnit(id) takes the id of temporary units (a string), found ${typeof id}`);
    const result = this._mainField()?.remove(id) ?? null;
    this._live.delete(id);
    if (result) this._liveChanged([id], result.bounds);
    return result;
  }

  expire(time) {
    if (!this._mainField()) return { ids: [], bounds: [] };
    const result = this._field.expire(time);
    for (const id of result.ids) this._live.delete(id);
    if (result.ids.length) this._liveChanged(result.ids, result.bounds);
    return result;
  }

  getLive() {
    return this._live.entries;
  }

  redrawBounds(bounds) {
    checkBounds(bounds);
    // Off a map there are no tiles: those made later are drawn from the field as it is then.
    if (this._host.attached()) this.tiles.touch(bounds);
  }

  setRamp(ramp) {
    validateOptions("render", { ramp });
    this.options.ramp = ramp;
    this._version++;
    this._host.emit("rampchange", { ramp });
    this.tiles.redrawAll();
  }

  reload() {
    if (this._loader && this._host.attached()) this._loader.reload(viewCircle(this._host.viewBounds()));
  }

  isDrawing() {
    return this.tiles.busy;
  }

  getField() {
    return this._mainField();
  }

  getData() {
    return this._data;
  }

  getLoader() {
    return this._loader;
  }

  /** Ω at lon/lat of the field drawn (0 without a field). */
  valueAt(lon, lat) {
    const field = this.getShownField();
    return field ? field.valueAt(lon, lat) : 0;
  }

  /** `[{ unit, value }]` of the units of the field drawn reaching lon/lat. */
  unitsAt(lon, lat) {
    const field = this.getShownField();
    return field ? field.unitsAt(lon, lat) : [];
  }

  /** Lets go of the field the core owns, its snapshot and the renderer (the layer is done). */
  dispose() {
    this.detach();
    this._shown?.free();
    this._shown = null;
    if (this._ownsField) this._field?.free();
    this._field = null;
    this.tiles.renderer.dispose?.();
  }

  /** Replaces the snapshot drawn by `field.at(at)` (none for null); emits "shownchange". */
  _updateShown(at, field = this._field) {
    const next = field && at ? field.at(at) : null; // may throw: nothing changed yet
    this._shown?.free();
    this._shown = next;
    this._version++;
    this._host.emit("shownchange", { field: next ?? field, at });
  }

  _setField(data) {
    const given = data instanceof Field;
    if (this._pooled && !given) return this._setInWorkers(data);
    let field;
    if (given) {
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
        if (!given) field.free();
        throw e;
      }
    }
    if (this._ownsField && this._field !== field) this._field.free();
    this._field = field;
    this._ownsField = !given;
    this._data = given ? null : data;
    this._remote = false;
    this._shownStale = false;
    this._version++;
    this._summary = summaryOf(field);
    this._host.emit("fieldchange", { field, summary: this._summary });
    if (errors.length) this._host.emit("dataerror", { errors, error: errors[0] });
  }

  /** Offsets of the field's schedules' time zones around `at` (timezones.js); true when new ones were taken. */
  _resolveTimeZones(field, at) {
    const done = field && at ? resolveAround(field, at.time) : null;
    if (done) this._host.emit("timezones", done);
    return done !== null && done.resolved.length > 0;
  }

  /** A new Field of `data` (not a Field), the collections of options.collections only (the core's `collections` load option). */
  _load(data) {
    const options = this._loadOptions();
    if (Array.isArray(data) && data.every((d) => typeof d === "string" || typeof d?.text === "string")) {
      return Field.fromDocuments(data, options);
    }
    return Field.fromRGeoJSON(data, options);
  }

  /** The load options of the field: fieldOptions, and options.collections as the core's `collections`. */
  _loadOptions() {
    const names = this.options.collections;
    return { ...(this.options.fieldOptions ?? {}), ...(names ? { collections: names } : {}) };
  }

  /**
   * What the field drawn is made of, for a renderer that keeps copies of it (workers): the data as
   * given (null for a Field given as it is), its load options, the temporary units held (with
   * their versions) and `at`.
   */
  _made() {
    return { data: this._data, load: this._loadOptions(), live: this._live.entries, at: this.options.at };
  }

  _liveChanged(ids, bounds) {
    if (this.options.at) this._shownStale = true;
    this._version++;
    this._host.emit("livechange", { ids, bounds });
    this.redrawBounds(bounds);
  }

  _refreshShown() {
    this._shownStale = false;
    if (this.options.at && this._field) this._updateShown(this.options.at);
  }

  /**
   * Where the field drawn can change from `at` to `next` (the field's switchedBetween; [] when
   * nowhere), or null (everywhere) when the altitude changes, a side has no time, or too many switch.
   */
  _switchedBetween(at, next) {
    if (!at || !next || (at.altitude ?? null) !== (next.altitude ?? null)) return null;
    if (at.time == null || next.time == null) return null;
    const { all, bounds } = this._field.switchedBetween(at.time, next.time);
    return all ? null : bounds;
  }

  /** The loader's documents as the data; with the workers, the promise of their "dataload". */
  _onLoaderData({ documents }) {
    let loading;
    try {
      loading = this._setField(documents);
      this.tiles.redrawAll();
    } catch (e) {
      return void this._host.emit("dataerror", { errors: [e], error: e });
    }
    if (!loading) return void this._host.emit("dataload", { field: this._field, documents, summary: this._summary });
    // In the workers: "dataload" once they loaded it (a failure was a "dataerror" already).
    return loading.then(
      (summary) => this._data === documents && this._host.emit("dataload", { field: this._field, documents, summary }),
      () => {},
    );
  }

  /**
   * The Field of the data on the main thread: while the field lives in the workers, built here on
   * first use (with the temporary units and the snapshot of `at`), kept in step with every later
   * change until new data replaces it. Throws, the layer unchanged, when the data cannot be loaded.
   */
  _mainField() {
    if (!this._remote || this._field || this._data == null) return this._field;
    const field = this._load(this._data);
    let shown = null;
    try {
      if (field.coordinates !== "lonlat") throw new Error('a map layer needs a lonlat field; remove fieldOptions.coordinates = "planar"');
      this._resolveTimeZones(field, this.options.at);
      shown = this.options.at ? field.at(this.options.at) : null;
    } catch (e) {
      field.free();
      throw e;
    }
    const errors = this._live.applyTo(field);
    if (shown && errors.length) this._shownStale = true;
    Object.assign(this, { _field: field, _ownsField: true, _shown: shown });
    if (errors.length) {
      this._version++;
      this._host.emit("dataerror", { errors, error: errors[0] });
    }
    return field;
  }

  /** Frees the Field of the main thread the core built (new data replaces it: built again when asked for). */
  _dropMainField() {
    this._shown?.free();
    this._shown = null;
    this._shownStale = false;
    if (this._ownsField) this._field?.free();
    this._field = null;
    this._ownsField = false;
  }
}

Object.assign(LayerCore.prototype, IN_WORKERS);

/** Methods of the core an adapter offers as they are: those returning the layer (chained), and those returning the core's answer. */
const CHAINED = ["setData", "setCollections", "setAt", "redrawBounds", "setRamp", "reload"];
const ANSWERING = [
  "getShownField",
  "upsert",
  "removeUnit",
  "expire",
  "upsertAsync",
  "removeUnitAsync",
  "expireAsync",
  "describe",
  "getSummary",
  "getLive",
  "isDrawing",
  "getField",
  "getData",
  "getLoader",
];

/**
 * Gives the prototype of an adapter's layer class (its core in `this._core`) the core's methods it does not define itself:
 * setData, setCollections, setAt, redrawBounds, setRamp and reload return the layer; getAt,
 * getShownField, upsert, removeUnit, expire, getLive, isDrawing, getField, getData and getLoader
 * return what the core answers. `rename`: core name → the adapter's, where its library has a
 * method of that name already (OpenLayers' getData). (leaflet.js spells them out for Leaflet.)
 */
export function addCoreMethods(prototype, { rename = {} } = {}) {
  for (const name of CHAINED) {
    if (Object.hasOwn(prototype, name)) continue; // the adapter's own
    prototype[rename[name] ?? name] = function (...args) {
      this._core[name](...args);
      return this;
    };
  }
  for (const name of ANSWERING) {
    if (Object.hasOwn(prototype, name)) continue;
    prototype[rename[name] ?? name] = function (...args) {
      return this._core[name](...args);
    };
  }
  prototype.getAt ??= function () {
    return this._core.options.at;
  };
}
