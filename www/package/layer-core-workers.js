// The methods of rgeofield's map-layer core (layer-core.js, given to LayerCore's prototype) for
// a field that lives in the tile pool's workers only: new data handed to them as given and parsed
// there, the summary of what was loaded asked of one, the async answers (describe, probe), a move
// of the time (a worker says where units switch), and the temporary changes without a Field on
// the main thread (upsertAsync, removeUnitAsync, expireAsync: sent in order to the pool's first
// worker, layer-core-ops.js, which answers where each touched). With a Field on the main thread
// (`workers: 0`, a Field given, or one built on demand) the async methods answer from it. The
// loader's events keep their order although a load's "dataload" waits for a worker (_inOrder).
import { probeOf, summaryOf } from "./layer-core-answers.js";

/** A worker's summary without its `refused` (the units it left out, for the core only). */
function withoutRefused({ refused, ...summary }) {
  return summary;
}

/** A promise of what `fn` returns (or of its throw). */
function attempt(fn) {
  try {
    return Promise.resolve(fn());
  } catch (e) {
    return Promise.reject(e);
  }
}

export const IN_WORKERS = {
  /**
   * upsert without a Field on the main thread while the field lives in the workers: the feature
   * is drawn from the next tile on, and the pool's first worker answers Field.upsert's result
   * (the promise rejects, the unit dropped, when it refuses the feature). With a Field on the main
   * thread: upsert's answer.
   */
  upsertAsync(id, feature, options) {
    if (!this._remote || this._field) return attempt(() => this.upsert(id, feature, options));
    if (typeof id !== "string") return Promise.reject(new TypeError(`FieldLayer.upsertAsync(id, …) takes a string id, found ${typeof id}`));
    this._live.set(id, feature, options, []);
    const { version } = this._live.entries.get(id);
    this._version++;
    return this._ops.push(["upsert", id, feature, options ?? null, version]).then(({ result, error }) => {
      const entry = this._live.entries.get(id);
      if (error !== undefined) {
        if (entry?.version === version) {
          this._live.delete(id);
          this._version++;
        }
        throw new Error(error);
      }
      if (entry?.version === version) entry.bounds = result.bounds;
      this._liveChanged([id], result.bounds);
      return result;
    });
  },

  /** removeUnit without a Field on the main thread (see upsertAsync): `{ bounds }` or null, as the worker answers. */
  removeUnitAsync(id) {
    if (!this._remote || this._field) return attempt(() => this.removeUnit(id));
    if (typeof id !== "string") return Promise.reject(new TypeError(`FieldLayer.removeUnitAsync(id) takes a string id, found ${typeof id}`));
    this._live.delete(id);
    this._version++;
    return this._ops.push(["remove", id]).then(({ result, error }) => {
      if (error !== undefined) throw new Error(error);
      if (result) this._liveChanged([id], result.bounds);
      return result;
    });
  },

  /** expire without a Field on the main thread (see upsertAsync): `{ ids, bounds }` as the worker answers. */
  expireAsync(time) {
    if (!this._remote || this._field) return attempt(() => this.expire(time));
    const before = this._live.version; // units upserted after this call are not expired by it
    return this._ops.push(["expire", time]).then(({ result, error }) => {
      if (error !== undefined) throw new Error(error);
      for (const id of result.ids) if ((this._live.entries.get(id)?.version ?? Infinity) <= before) this._live.delete(id);
      if (result.ids.length) this._liveChanged(result.ids, result.bounds);
      return result;
    });
  },

  /**
   * What was loaded (layer-core-answers.js summaryOf; null without data): of the field, or with
   * `shown` of the field drawn; `units` adds Field.units ("loaded": Field.loadedUnits). Asked of a worker while the field lives
   * there.
   */
  describe({ shown = false, units = false } = {}) {
    if (this._remote && !this._field) {
      return this._ask({ type: "summary", shown, units }).then((answer) => answer && withoutRefused(answer));
    }
    const field = shown ? this.getShownField() : this._field;
    return Promise.resolve(field ? summaryOf(field, units) : null);
  },

  /** `{ value, units: [{ unit, value, info }] }` at lon/lat of the field drawn, asked of a worker while the field lives there. */
  probe(lon, lat) {
    if (this._remote && !this._field) return this._ask({ type: "probe", lon, lat }).then((answer) => answer ?? { value: 0, units: [] });
    const field = this.getShownField();
    return Promise.resolve(field ? probeOf(field, lon, lat) : { value: 0, units: [] });
  },

  /** The summary of what was loaded last (fieldchange's), or null. */
  getSummary() {
    return this._summary;
  },

  /**
   * New data for the workers only: parsed there, the summary asked of one. Until it answers the
   * tiles are drawn from it already; when it cannot be loaded (a "dataerror", once for it and its
   * tiles) the data before is drawn again. The promise: the summary, or the load's error.
   */
  _setInWorkers(data) {
    if (data == null) throw new TypeError("a map layer takes RGeoJSON, documents or a Field; found nothing");
    const before = { data: this._data, remote: this._remote, summary: this._summary, given: this._ownsField ? null : this._field };
    this._dropMainField();
    Object.assign(this, { _data: data, _remote: true });
    this._version++;
    const loading = this._ask({ type: "summary" }).then((answer) => {
      const summary = withoutRefused(answer);
      if (this._data !== data) return summary;
      if (summary.coordinates !== "lonlat") throw new Error('a map layer needs a lonlat field; remove fieldOptions.coordinates = "planar"');
      const errors = this._dropRefused(answer.refused);
      this._summary = summary;
      this._host.emit("fieldchange", { field: this._field, summary });
      if (errors.length) this._host.emit("dataerror", { errors, error: errors[0] });
      return summary;
    });
    loading.catch((error) => {
      // The layer left its map and its pool was let go of: asked again when it is back (attach).
      if (error?.name === "AbortError") return void (this._data === data && (this._unanswered = true));
      if (this._data === data) {
        Object.assign(this, { _data: before.data, _remote: before.remote && before.data != null, _summary: before.summary, _field: before.given });
        this._version++;
        this.tiles.redrawAll();
      }
      this.tiles.failed(error);
    });
    return loading;
  },

  /** The temporary units a worker's copy refused (`[id, message]`) dropped: their Errors. */
  _dropRefused(refused) {
    const errors = [];
    for (const [id, message] of refused) {
      if (!this._live.entries.has(id)) continue;
      this._live.delete(id);
      errors.push(new Error(`temporary unit "${id}" dropped: ${message}`));
    }
    if (errors.length) this._version++;
    return errors;
  },

  /** setAt while the field lives in the workers: when only the time moves, a worker says where units switch. */
  _setAtInWorkers(next) {
    const before = this.options.at;
    this.options.at = next;
    this._version++;
    this._host.emit("shownchange", { field: null, at: next });
    const onlyTime = this._host.attached() && before?.time != null && next?.time != null && (before.altitude ?? null) === (next.altitude ?? null);
    if (!onlyTime) return this.tiles.redrawAll();
    this._ask({ type: "switched", from: before.time, to: next.time }).then(
      ({ all, bounds }) => (all ? this.tiles.redrawAll() : bounds.length && this.redrawBounds(bounds)),
      (error) => this.tiles.failed(error),
    );
  },

  /**
   * Runs `emit` (one loader event's) now, or after the load the workers are answering and the
   * events waiting behind it; an `emit` returning a promise (a load) holds the later ones back.
   */
  _inOrder(emit) {
    const run = () => {
      try {
        return emit();
      } catch (e) {
        (globalThis.reportError ?? console.error)(e); // a handler's error, as the browser reports one
      }
    };
    if (this._afterLoad) this._afterLoad = this._afterLoad.then(run);
    else {
      const waiting = run();
      if (!(waiting instanceof Promise)) return; // an adapter's emit answers with the layer (Leaflet's fire)
      this._afterLoad = waiting;
    }
    const chain = this._afterLoad;
    chain.then(() => this._afterLoad === chain && (this._afterLoad = null));
  },

  /** An answer of the pool about the field drawn (pool.js ask), the changes made so far sent first. */
  _ask(question) {
    if (this._data == null) return Promise.resolve(null);
    this._ops.flush();
    return this.tiles.renderer.ask(question, { version: this._version, made: this._made() });
  },
};
