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
// pixels. Everything but Leaflet's part lives in the shared core (layer-core.js: data, collections,
// `at`, temporary units, sources; tile-scheduler.js: the draw queue, the renderer, re-drawing only
// the touched tiles), as in the MapLibre and OpenLayers layers. Here: the canvases, which tiles
// are on screen (Leaflet's tile range at the tile zoom; touched tiles off screen, in Leaflet's
// keepBuffer, are re-drawn when they come into view), and Leaflet's events. New data re-draws the
// tiles on screen in place (no blank flash). A tile Leaflet prunes (tileunload) gives its pixels
// back at once: its canvas shrinks to 0×0 and its job is dropped.
//
// Leaflet is a peer dependency, imported as the module "leaflet": bundlers resolve it; a page
// without a bundler maps it with an import map to Leaflet's dist/leaflet-src.esm.js.
import { DomUtil, GridLayer, Util } from "leaflet";
import { CORE_DEFAULTS, LayerCore, tilePixels } from "./layer-core.js";
import { lonLatOf } from "./layer-events.js";
import { filterCollections } from "./sources.js";
import { showTileImage } from "./tile-image.js";

/** rgeofield/sources' collection filter, which the layer applies: exported here too, as before. */
export { filterCollections };

export const FieldLayer = GridLayer.extend({
  // @section Options: every default in one place (the core's, layer-core.js, and Leaflet's).
  options: {
    ...CORE_DEFAULTS,
    /** Above base maps, below markers. */
    pane: "overlayPane",
    /** Tiles are re-drawn when zooming ends, not at every step of the animation. */
    updateWhenZooming: false,
    className: "rgeofield-layer",
  },

  /**
   * `data`: RGeoJSON text or object, documents (texts or `{ text, collection }`: what `sources`
   * give), a Field (drawn as it is; not freed by the layer), or null (nothing yet).
   */
  initialize(data, options) {
    Util.setOptions(this, options);
    if (this.options.tileSize !== 256) throw new Error("FieldLayer draws 256-pixel Web Mercator tiles: leave tileSize at 256");
    this._records = new Map(); // canvas → the core's tile record
    this._core = new LayerCore(data, this.options, {
      emit: (type, detail) => this.fire(type, detail),
      tiles: () => this._records.values(),
      inView: (record) => this._inView(record.coords),
      attached: () => Boolean(this._map),
      viewBounds: () => {
        const b = this._map.getBounds();
        return [b.getWest(), b.getSouth(), b.getEast(), b.getNorth()];
      },
    });
    this.on("tileunload", this._releaseTile, this);
  },

  onAdd(map) {
    GridLayer.prototype.onAdd.call(this, map);
    this._core.attach();
    if (this._core.getLoader()) map.on("moveend", this._viewSettled, this);
  },

  onRemove(map) {
    map.off("moveend", this._viewSettled, this);
    this._core.detach();
    GridLayer.prototype.onRemove.call(this, map);
  },

  createTile(coords, done) {
    const tile = DomUtil.create("canvas", "rgeofield-tile");
    const size = tilePixels(this.options.pixelRatio);
    tile.width = size;
    tile.height = size;
    const record = {
      coords: { z: coords.z, x: coords.x, y: coords.y },
      size,
      tile,
      // done() must come after createTile returns: the first draw is in a later task.
      done: (error) => done(error, tile),
      // A tile still waiting for done() is connected already (Leaflet appends it after createTile).
      alive: () => tile.isConnected,
      // A worker's ImageBitmap goes to the canvas as it is (tile-image.js).
      bitmap: true,
      put: (image) => showTileImage(tile, image),
    };
    this._records.set(tile, record);
    this._core.tiles.add(record);
    return tile;
  },

  /** Replaces the data (as in the constructor) and re-draws; throws, keeping the old field, when it cannot be loaded. */
  setData(data) {
    this._core.setData(data);
    return this;
  },

  /** Draws only the collections named (null: all); re-builds the field from the current data. */
  setCollections(names) {
    this._core.setCollections(names);
    return this;
  },

  /**
   * Draws the field at `{ time, altitude }` (Field.at), or the whole field with null; moving only
   * the time re-draws only where a unit switches on or off. Throws, keeping what is shown, when
   * Field.at rejects it.
   */
  setAt(at) {
    this._core.setAt(at);
    return this;
  },

  /** The `{ time, altitude }` drawn (see setAt), or null. */
  getAt() {
    return this.options.at;
  },

  /** The Field drawn: getField().at(getAt()) (rebuilt first when temporary units changed since), or getField(). */
  getShownField() {
    return this._core.getShownField();
  },

  /** Adds or replaces the temporary unit(s) `id` (Field.upsert); re-draws only the tiles it touches. */
  upsert(id, feature, options) {
    return this._core.upsert(id, feature, options);
  },

  /** Removes the temporary unit(s) `id` (not `remove`: that is Leaflet's, taking the layer off its map). */
  removeUnit(id) {
    return this._core.removeUnit(id);
  },

  /** Drops the temporary units expired at `time` (Field.expire): `{ ids, bounds }`. */
  expire(time) {
    return this._core.expire(time);
  },

  /**
   * upsert, removeUnit and expire as promises of their results: with the field in the workers
   * (the tile pool, the default) no Field is built on the main thread for them (upsert and the
   * others build one there on first use).
   */
  upsertAsync(id, feature, options) {
    return this._core.upsertAsync(id, feature, options);
  },

  removeUnitAsync(id) {
    return this._core.removeUnitAsync(id);
  },

  expireAsync(time) {
    return this._core.expireAsync(time);
  },

  /** What was loaded, as a promise (`{ shown, units }`: of the field drawn, with Field.units); answered by a worker with the tile pool. */
  describe(options) {
    return this._core.describe(options);
  },

  /** The summary of what was loaded last (as fieldchange gave it), or null. */
  getSummary() {
    return this._core.getSummary();
  },

  /** `{ value, units: [{ unit, value, info }] }` at a LatLng (or [lon, lat]) of the field drawn, as a promise (a worker's answer with the tile pool). */
  probe(position) {
    return this._core.probe(...lonLatOf(position));
  },

  /** The temporary features held: id → { feature, options, bounds, version }. */
  getLive() {
    return this._core.getLive();
  },

  /** Re-draws the tiles meeting lon/lat boxes, batched with the other changes of liveInterval ms; fires "redraw". */
  redrawBounds(bounds) {
    this._core.redrawBounds(bounds);
    return this;
  },

  /** Changes the colour ramp (see options.ramp); throws for a ramp the renderer rejects. */
  setRamp(ramp) {
    this._core.setRamp(ramp);
    return this;
  },

  /** Re-draws every tile on screen in place. */
  rerender() {
    if (this._map) this._core.tiles.redrawAll();
    return this;
  },

  /** With `sources`: asks them again for the view (what they cached around it is dropped first). */
  reload() {
    this._core.reload();
    return this;
  },

  /** True while tiles wait to be drawn or temporary changes wait for their re-draw. */
  isDrawing() {
    return this._core.isDrawing();
  },

  /** The current Field, or null (with the tile pool: calling getField builds a Field on the main thread). */
  getField() {
    return this._core.getField();
  },

  /** The data the field was built from, as given, or null. */
  getData() {
    return this._core.getData();
  },

  /** The AreaLoader of options.sources, or null. */
  getLoader() {
    return this._core.getLoader();
  },

  /** Ω at a LatLng of the field drawn (0 without a field). */
  valueAt(latlng) {
    const { lat, lng } = latlng.wrap();
    return this._core.valueAt(lng, lat);
  },

  /** `[{ unit, value }]` of the units of the field drawn reaching a LatLng. */
  unitsAt(latlng) {
    const { lat, lng } = latlng.wrap();
    return this._core.unitsAt(lng, lat);
  },

  /** The tile range on screen at the tile zoom, or null before the first view. */
  _viewTiles() {
    if (!this._map || this._tileZoom === undefined) return null;
    return { z: this._tileZoom, range: this._pxBoundsToTileRange(this._getTiledPixelBounds(this._map.getCenter())) };
  },

  _inView(coords) {
    const view = this._viewTiles();
    if (!view || coords.z !== view.z) return false;
    const { min, max } = view.range;
    return coords.x >= min.x && coords.x <= max.x && coords.y >= min.y && coords.y <= max.y;
  },

  /**
   * GridLayer's own; then the tile's record takes Leaflet's own coordinates of it (createTile is
   * given them wrapped into the world; the tile's place on screen counts world copies).
   */
  _addTile(coords, container) {
    GridLayer.prototype._addTile.call(this, coords, container);
    const record = this._records.get(this._tiles[this._tileCoordsToKey(coords)]?.el);
    if (record) record.coords = { z: coords.z, x: coords.x, y: coords.y };
  },

  /** GridLayer's own, then the stale tiles that came into view are queued. */
  _update(center) {
    GridLayer.prototype._update.call(this, center);
    this._core?.tiles.viewChanged();
  },

  _viewSettled() {
    this._core.viewSettled();
  },

  /** tileunload: the canvas's backing store is freed now (not when the element is collected). */
  _releaseTile({ tile }) {
    tile.width = 0;
    tile.height = 0;
    const record = this._records.get(tile);
    this._records.delete(tile);
    if (record) this._core.tiles.remove(record);
  },
});

for (const name of ["drawnTiles", "redrawnTiles"]) {
  Object.defineProperty(FieldLayer.prototype, name, {
    get() {
      return this._core.tiles[name];
    },
  });
}
/** The draw queue (the browser tests look at it). */
Object.defineProperty(FieldLayer.prototype, "_drawQueue", {
  get() {
    return this._core.tiles.queue;
  },
});

/** The legend and the value under the cursor as controls of this library (see controls.js). */
export { LegendControl, legendControl, ValueControl, valueControl } from "./controls-leaflet.js";

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data, options) {
  return new FieldLayer(data, options);
}
