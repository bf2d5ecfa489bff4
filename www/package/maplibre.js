// rgeofield/maplibre: the potential field as a layer of a MapLibre GL JS 5 map.
//
//   import init from "rgeofield";
//   import { fieldLayer } from "rgeofield/maplibre";
//   import { larBackend } from "rgeofield/sources";
//
//   await init();
//   map.on("load", () => fieldLayer(null, { sources: [larBackend("/")] }).addTo(map));
//
// A raster source whose tiles come through a protocol of the layer's own (maplibregl.addProtocol,
// "rgeofield-N://z/x/y"): each request is a tile record of the shared core (layer-core.js,
// tile-scheduler.js), drawn by its renderer into 256·k pixels (k: the map's pixel ratio, HiDPI)
// and handed to MapLibre as an ImageBitmap; a request MapLibre aborts cancels its job. After new
// data, ramp or collections every tile is asked for again (map.refreshTiles); after temporary
// changes only the tiles the changed boxes meet: those in view at once, those MapLibre keeps off
// screen when they come back into view. MapLibre keeps a tile until it reloads it, so the old
// pixels stay on screen until the new ones are there.
//
// maplibre-gl is an optional peer dependency, imported as the module "maplibre-gl".
import { addProtocol, removeProtocol } from "maplibre-gl";
import { addCoreMethods, CORE_DEFAULTS, LayerCore, tilePixels } from "./layer-core.js";
import { LayerEvents, lonLatOf } from "./layer-events.js";

/** Tiles remembered as held by MapLibre (its own cache holds far fewer). */
const HELD_TILES = 4096;

let layers = 0; // numbers the protocols of the layers made

export class FieldLayer {
  /**
   * `data` as rgeofield/leaflet's FieldLayer takes it; `options`: its options (opacity, ramp,
   * collections, fieldOptions, at, sources, loaderOptions, pixelRatio, liveInterval, renderer)
   * and `id` (of the source and the layer, default "rgeofield"), `beforeId` (the layer drawn
   * above this one; default: on top), `maxzoom` (of the tiles, default 22; deeper views
   * over-zoom them).
   */
  constructor(data, options = {}) {
    this.options = { ...CORE_DEFAULTS, id: "rgeofield", beforeId: undefined, maxzoom: 22, ...options };
    this._protocol = `rgeofield-${++layers}`;
    this._events = new LayerEvents(this);
    this._map = null;
    this._held = new Map(); // "z/x/y" → record of a tile MapLibre loaded (newest last)
    this._core = new LayerCore(data, this.options, {
      emit: (type, detail) => this._events.fire(type, detail),
      tiles: () => this._held.values(),
      inView: (record) => this._inView(record.coords),
      refresh: (records, { all = false } = {}) => this._refresh(records, all),
      attached: () => this._map !== null,
      viewBounds: () => this._map.getBounds().toArray().flat(),
    });
    // Touched tiles coming back into view are refreshed after the next frame: only then are they
    // among the tiles MapLibre shows (refreshTiles reaches no other).
    this._awaitingFrame = false;
    this._onRendered = () => {
      this._awaitingFrame = false;
      this._core.tiles.viewChanged();
    };
    this._onMoveEnd = () => {
      this._awaitingFrame = true;
      this._map?.once("render", this._onRendered);
      this._map?.triggerRepaint();
      this._core.viewSettled();
    };
  }

  /** Adds the source and the layer to `map` (after its style loaded) and starts loading. */
  addTo(map) {
    if (this._map) this.remove();
    addProtocol(this._protocol, (params, abort) => this._load(params.url, abort));
    const { id, maxzoom, opacity } = this.options;
    map.addSource(id, { type: "raster", tiles: [`${this._protocol}://{z}/{x}/{y}`], tileSize: 256, maxzoom });
    map.addLayer({ id, type: "raster", source: id, paint: { "raster-opacity": opacity, "raster-fade-duration": 0 } }, this.options.beforeId);
    this._map = map;
    map.on("moveend", this._onMoveEnd);
    this._core.attach();
    this._events.fire("add", {});
    return this;
  }

  /** Takes the layer and its source off the map; the data stays (addTo shows it again). */
  remove() {
    const map = this._map;
    if (!map) return this;
    map.off("moveend", this._onMoveEnd);
    map.off("render", this._onRendered);
    this._awaitingFrame = false;
    this._core.detach();
    if (map.getLayer(this.options.id)) map.removeLayer(this.options.id);
    if (map.getSource(this.options.id)) map.removeSource(this.options.id);
    removeProtocol(this._protocol);
    this._held.clear();
    this._map = null;
    this._events.fire("remove", {});
    return this;
  }

  /** The map the layer is on, or null. */
  getMap() {
    return this._map;
  }

  on(type, handler) {
    this._events.on(type, handler);
    return this;
  }

  off(type, handler) {
    this._events.off(type, handler);
    return this;
  }

  once(type, handler) {
    this._events.once(type, handler);
    return this;
  }

  setOpacity(opacity) {
    this.options.opacity = opacity;
    if (this._map) this._map.setPaintProperty(this.options.id, "raster-opacity", opacity);
    return this;
  }

  getOpacity() {
    return this.options.opacity;
  }

  /** Every tile asked for again. */
  rerender() {
    this._core.tiles.redrawAll();
    return this;
  }

  /**
   * True while tiles wait to be drawn, temporary changes wait, MapLibre still loads tiles of the
   * layer, or a move's touched tiles wait for the next frame.
   */
  isDrawing() {
    const loading = this._map?.getSource(this.options.id) ? !this._map.isSourceLoaded(this.options.id) : false;
    return this._core.isDrawing() || loading || this._awaitingFrame;
  }

  /** `{ value, units: [{ unit, value, info }] }` at a position of the field drawn, as a promise (a worker's answer with the tile pool). */
  probe(position) {
    return this._core.probe(...lonLatOf(position));
  }

  /** Ω at a position ([lon, lat] or a LngLat) of the field drawn (0 without a field). */
  valueAt(position) {
    return this._core.valueAt(...lonLatOf(position));
  }

  /** `[{ unit, value }]` of the units of the field drawn reaching a position. */
  unitsAt(position) {
    return this._core.unitsAt(...lonLatOf(position));
  }

  /** Takes the layer off its map and frees the field it built. */
  dispose() {
    this.remove();
    this._core.dispose();
  }

  /** Tiles drawn since the layer was made. */
  get drawnTiles() {
    return this._core.tiles.drawnTiles;
  }

  /** Tiles asked for again by batches of changes. */
  get redrawnTiles() {
    return this._core.tiles.redrawnTiles;
  }

  /** MapLibre asks for `records` again (with `all`: every tile it holds, its cache of tiles off screen included). */
  _refresh(records, all) {
    if (!this._map?.getSource(this.options.id)) return;
    if (all) this._map.refreshTiles(this.options.id);
    else if (records.length) this._map.refreshTiles(this.options.id, records.map((r) => ({ ...r.coords })));
  }

  /** A request of the protocol: the tile's pixels as an ImageBitmap, or the abort's error. */
  _load(url, abort) {
    const match = /^[^:]+:\/\/(\d+)\/(\d+)\/(\d+)$/.exec(url);
    if (!match) return Promise.reject(new Error(`rgeofield/maplibre: not a tile URL: ${url}`));
    const [z, x, y] = match.slice(1).map(Number);
    const size = tilePixels(this.options.pixelRatio ?? this._map?.getPixelRatio());
    return new Promise((resolve, reject) => {
      let pixels = null;
      const record = {
        coords: { z, x, y },
        size,
        tile: { z, x, y, url },
        bitmap: true, // a worker makes the ImageBitmap MapLibre takes
        put: (rgba) => (pixels = rgba),
        done: (error) => (error ? reject(error) : resolve(this._bitmap(record, pixels))),
      };
      abort.signal.addEventListener("abort", () => {
        this._core.tiles.remove(record);
        reject(abort.signal.reason ?? new DOMException("aborted", "AbortError"));
      });
      this._core.tiles.add(record);
    });
  }

  /**
   * The response of a drawn tile (the ImageBitmap a worker made, or one made here of the pixels);
   * the tile is remembered as held (for re-draws of touched tiles).
   */
  async _bitmap(record, rgba) {
    const { size } = record;
    const key = `${record.coords.z}/${record.coords.x}/${record.coords.y}`;
    this._held.delete(key);
    this._held.set(key, { coords: record.coords, size, tile: key, put: () => {} });
    if (this._held.size > HELD_TILES) this._held.delete(this._held.keys().next().value);
    if (typeof ImageBitmap === "function" && rgba instanceof ImageBitmap) return { data: rgba };
    const image = rgba ? new ImageData(rgba, size, size) : new ImageData(size, size);
    return { data: await createImageBitmap(image) };
  }

  /** True when tile z/x/y is one MapLibre shows now (its zoom: the map's + 1 for 256-pixel tiles, rounded). */
  _inView({ z, x, y }) {
    const map = this._map;
    if (!map) return false;
    const zoom = Math.min(this.options.maxzoom, Math.max(0, Math.round(map.getZoom() + 1)));
    if (z !== zoom) return false;
    const n = 2 ** z;
    const [[west, south], [east, north]] = map.getBounds().toArray();
    const column = (lon) => Math.floor(((lon + 180) / 360) * n);
    const row = (lat) => {
      const s = Math.sin((Math.max(-85.06, Math.min(85.06, lat)) * Math.PI) / 180);
      return Math.floor((0.5 - Math.log((1 + s) / (1 - s)) / (4 * Math.PI)) * n);
    };
    if (y < row(north) || y > row(south)) return false;
    const [x0, x1] = [column(west), column(east)];
    if (x1 - x0 + 1 >= n) return true;
    for (let c = x0; c <= x1; c++) if ((((c % n) + n) % n) === x) return true;
    return false;
  }
}

addCoreMethods(FieldLayer.prototype);

/** The legend and the value under the cursor as controls of this library (see controls.js). */
export { LegendControl, legendControl, ValueControl, valueControl } from "./controls-maplibre.js";

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data, options) {
  return new FieldLayer(data, options);
}
