// rgeofield/openlayers: the potential field as an OpenLayers 10 tile layer.
//
//   import init from "rgeofield";
//   import { FieldLayer } from "rgeofield/openlayers";
//   import { larBackend } from "rgeofield/sources";
//
//   await init();
//   map.addLayer(new FieldLayer(null, { sources: [larBackend("/")] }));
//
// An ol/layer/Tile over an ol/source/DataTile whose loader hands each tile to the shared core
// (layer-core.js, tile-scheduler.js) as a record: a canvas of 256·k pixels (k: the map's pixel
// ratio, HiDPI), drawn by the core's renderer; OpenLayers aborts the loader's signal when it lets
// go of the tile, which cancels its job and forgets the record. Re-draws (new data, ramp,
// collections; temporary changes: only the tiles the changed boxes meet, those off screen when
// they come into view) put new pixels on the same canvases and ask the layer to render again
// (layer.changed(): not source.changed(), which would make OpenLayers load every tile anew), so
// the old pixels stay until the new ones are there.
//
// ol is an optional peer dependency, imported as the modules "ol/…".
import BaseEvent from "ol/events/Event.js";
import TileLayer from "ol/layer/Tile.js";
import { transformExtent } from "ol/proj.js";
import DataTileSource from "ol/source/DataTile.js";
import { addCoreMethods, CORE_DEFAULTS, LayerCore, tilePixels } from "./layer-core.js";
import { lonLatOf } from "./layer-events.js";
import { showTileImage } from "./tile-image.js";

/** An OpenLayers event carrying the core's detail as its properties. */
class FieldEvent extends BaseEvent {
  constructor(type, detail) {
    super(type);
    Object.assign(this, detail);
  }
}

export class FieldLayer extends TileLayer {
  /**
   * `data` as rgeofield/leaflet's FieldLayer takes it; `options`: its options (opacity, ramp,
   * collections, fieldOptions, at, sources, loaderOptions, pixelRatio, liveInterval, renderer),
   * and those of ol/layer/Tile (zIndex, minZoom, maxZoom, visible, className, …).
   */
  constructor(data, options = {}) {
    const fieldOptions = { ...CORE_DEFAULTS };
    const layerOptions = {};
    for (const [key, value] of Object.entries(options)) {
      if (Object.hasOwn(CORE_DEFAULTS, key)) fieldOptions[key] = value;
      else layerOptions[key] = value;
    }
    super({ className: "rgeofield-layer", ...layerOptions, opacity: fieldOptions.opacity });
    /** The layer's field options (CORE_DEFAULTS' keys); opacity lives in the OpenLayers layer. */
    this.fieldOptions = fieldOptions;
    this._records = new Set(); // records of the tiles OpenLayers holds
    this._frameRatio = 1; // the map's pixel ratio at the last render
    this._core = new LayerCore(data, fieldOptions, {
      emit: (type, detail) => this.dispatchEvent(new FieldEvent(type, detail)),
      tiles: () => this._records.values(),
      inView: (record) => this._inView(record.coords),
      attached: () => Boolean(this.getMapInternal()?.getSize()),
      viewBounds: () => this._viewBounds(),
    });
    this.setSource(this._source());
    this._onMoveEnd = () => {
      if (!this._attached) {
        this._attached = true;
        this._core.attach();
      } else this._core.viewSettled();
      this._core.tiles.viewChanged();
    };
    this._attached = false;
    this.on("prerender", (e) => (this._frameRatio = e.frameState?.pixelRatio ?? 1));
  }

  /** OpenLayers' hook when the layer joins or leaves a map: the core starts at the map's first settled view. */
  setMapInternal(map) {
    const old = this.getMapInternal();
    if (old && old !== map) {
      old.un("moveend", this._onMoveEnd);
      if (this._attached) this._core.detach();
      this._attached = false;
    }
    super.setMapInternal(map);
    if (map && map !== old) {
      map.on("moveend", this._onMoveEnd);
      if (map.getSize() && map.getView().isDef()) this._onMoveEnd();
    }
  }

  /** Re-draws every tile held in place. */
  rerender() {
    this._core.tiles.redrawAll();
    return this;
  }

  /** `{ value, units: [{ unit, value, info }] }` at a position of the field drawn, as a promise (a worker's answer with the tile pool). */
  probe(position) {
    return this._core.probe(...lonLatOf(position));
  }

  /** Ω at [lon, lat] (toLonLat of a map coordinate) of the field drawn (0 without a field). */
  valueAt(position) {
    return this._core.valueAt(...lonLatOf(position));
  }

  /** `[{ unit, value }]` of the units of the field drawn reaching [lon, lat]. */
  unitsAt(position) {
    return this._core.unitsAt(...lonLatOf(position));
  }

  /** Tiles drawn since the layer was made. */
  get drawnTiles() {
    return this._core.tiles.drawnTiles;
  }

  /** Tiles queued again by batches of changes. */
  get redrawnTiles() {
    return this._core.tiles.redrawnTiles;
  }

  /** OpenLayers' disposal: off the map, the field the layer built freed. */
  disposeInternal() {
    this._core.dispose();
    super.disposeInternal();
  }

  /** The DataTile source: its loader makes a canvas per tile and hands it to the core. */
  _source() {
    const loader = (z, x, y, { signal }) => {
      const size = tilePixels(this.fieldOptions.pixelRatio ?? this._frameRatio);
      const canvas = document.createElement("canvas");
      canvas.width = size;
      canvas.height = size;
      return new Promise((resolve, reject) => {
        let shown = false; // OpenLayers has the canvas: later draws ask the layer to render again
        const record = {
          coords: { z, x, y },
          size,
          tile: canvas,
          // A worker's ImageBitmap goes to the canvas as it is (tile-image.js).
          bitmap: true,
          put: (image) => {
            const showing = showTileImage(canvas, image);
            // Pixels that become a bitmap first are shown later: OpenLayers is told then.
            if (showing) showing.then(() => shown && this.changed());
            else if (shown) this.changed();
          },
          done: (error) => {
            shown = true;
            if (error) reject(error);
            else resolve(canvas);
          },
        };
        signal.addEventListener("abort", () => {
          this._records.delete(record);
          this._core.tiles.remove(record);
          canvas.width = 0;
          canvas.height = 0;
          reject(signal.reason);
        });
        this._records.add(record);
        this._core.tiles.add(record);
      });
    };
    return new DataTileSource({ loader, tileSize: 256, wrapX: true, transition: 0, interpolate: true });
  }

  /** [west, south, east, north] on screen, in degrees. */
  _viewBounds() {
    const map = this.getMapInternal();
    const view = map.getView();
    const extent = view.calculateExtent(map.getSize());
    const [west, south, east, north] = transformExtent(extent, view.getProjection(), "EPSG:4326");
    return [west, south, east, north];
  }

  /** True when tile z/x/y is one OpenLayers shows now (the source grid's zoom and tile range of the view). */
  _inView({ z, x, y }) {
    const map = this.getMapInternal();
    if (!map?.getSize()) return false;
    const view = map.getView();
    const grid = this.getSource().getTileGrid();
    if (z !== grid.getZForResolution(view.getResolution())) return false;
    const range = grid.getTileRangeForExtentAndZ(view.calculateExtent(map.getSize()), z);
    const n = 2 ** z;
    if (y < range.minY || y > range.maxY) return false;
    if (range.maxX - range.minX + 1 >= n) return true;
    for (let c = range.minX; c <= range.maxX; c++) if ((((c % n) + n) % n) === x) return true;
    return false;
  }
}

// OpenLayers' layers have a getData (the pixels at a position): the data given is getFieldData.
addCoreMethods(FieldLayer.prototype, { rename: { getData: "getFieldData" } });

/** The legend and the value under the cursor as controls of this library (see controls.js). */
export { LegendControl, legendControl, ValueControl, valueControl } from "./controls-openlayers.js";

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data, options) {
  return new FieldLayer(data, options);
}
