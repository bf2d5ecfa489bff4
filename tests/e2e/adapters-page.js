// The page of adapters.test.mjs (served by the test at the dev server's origin): one map of the
// library asked for, its rgeofield layer, and what the test reads back — the pixels of a tile as
// the map shows it, and the same tile from Field.renderTile.
import init, * as rgeofield from "rgeofield";

await init();
window.rgeofield = rgeofield;
// Tiles drawn on this thread (by the layer's main-thread renderer, or compareTile).
window.mainThreadRenders = 0;
const renderTile = rgeofield.Field.prototype.renderTile;
rgeofield.Field.prototype.renderTile = function (...args) {
  window.mainThreadRenders++;
  return renderTile.apply(this, args);
};

// Fields built on this thread from data (Field.fromRGeoJSON, Field.fromDocuments: the layer's
// parse, or compareTile's getField): with the tile pool the layer parses in its workers only.
window.mainThreadLoads = 0;
for (const name of ["fromRGeoJSON", "fromDocuments"]) {
  const load = rgeofield.Field[name];
  rgeofield.Field[name] = function (...args) {
    window.mainThreadLoads++;
    return load.apply(this, args);
  };
}

const el = document.getElementById("map");
const state = { lib: null, map: null, layer: null, drawn: [], redraws: [], errors: [], loads: [], canvases: new Set() };
window.harness = state;

/** The lon/lat of the north-west corner of tile z/x/y. */
function corner(z, x, y) {
  const n = 2 ** z;
  return [(x / n) * 360 - 180, (Math.atan(Math.sinh(Math.PI * (1 - (2 * y) / n))) * 180) / Math.PI];
}

const MAKERS = {
  async leaflet([lon, lat], z, data, options) {
    const L = await import("leaflet");
    const { fieldLayer } = await import("rgeofield/leaflet");
    const map = L.map(el, { zoomControl: false, attributionControl: false, fadeAnimation: false, zoomAnimation: false }).setView([lat, lon], z);
    const layer = fieldLayer(data, options).addTo(map);
    const pixelOf = ([lo, la]) => map.latLngToContainerPoint([la, lo]);
    // Leaflet's tiles are the layer's canvases: read the tile's own, through a copy (a tile
    // showing a worker's bitmap has a "bitmaprenderer" context, not a "2d" one).
    const read = (tz, tx, ty) => {
      const canvas = layer._tiles[`${tx}:${ty}:${tz}`]?.el;
      if (!canvas) throw new Error(`tile ${tz}/${tx}/${ty} is not on the map`);
      const copy = Object.assign(document.createElement("canvas"), { width: canvas.width, height: canvas.height });
      const context = copy.getContext("2d");
      context.drawImage(canvas, 0, 0);
      return context.getImageData(0, 0, canvas.width, canvas.height).data;
    };
    const moveTo = ([lo, la]) => map.setView([la, lo], z, { animate: false });
    return { map, layer, pixelOf, read, moveTo, settle: async () => {} };
  },

  async maplibre([lon, lat], z, data, options) {
    const { Map } = await import("maplibre-gl");
    const { fieldLayer } = await import("rgeofield/maplibre");
    const map = new Map({
      container: el,
      style: { version: 8, sources: {}, layers: [] },
      center: [lon, lat],
      zoom: z - 1, // MapLibre counts 512-pixel tiles
      fadeDuration: 0,
      attributionControl: false,
      canvasContextAttributes: { preserveDrawingBuffer: true },
    });
    await new Promise((resolve) => map.once("load", resolve));
    const layer = fieldLayer(data, options).addTo(map);
    const pixelOf = (p) => map.project(p);
    const read = screenReader(() => map.getCanvas(), pixelOf);
    const settle = () =>
      new Promise((resolve) => {
        map.once("idle", resolve);
        map.triggerRepaint();
      });
    const moveTo = (p) => map.jumpTo({ center: p });
    return { map, layer, pixelOf, read, moveTo, settle };
  },

  async openlayers([lon, lat], z, data, options) {
    const [{ default: OlMap }, { default: View }, { fromLonLat }] = await Promise.all([import("ol/Map.js"), import("ol/View.js"), import("ol/proj.js")]);
    const { FieldLayer } = await import("rgeofield/openlayers");
    const layer = new FieldLayer(data, options);
    const map = new OlMap({ target: el, layers: [layer], controls: [], interactions: [], view: new View({ center: fromLonLat([lon, lat]), zoom: z }) });
    const pixelOf = (p) => {
      const [x, y] = map.getPixelFromCoordinate(fromLonLat(p));
      return { x, y };
    };
    const read = screenReader(() => el.querySelector(".rgeofield-layer canvas"), pixelOf);
    const moveTo = (p) => map.getView().setCenter(fromLonLat(p));
    return { map, layer, pixelOf, read, moveTo, settle: async () => map.renderSync() };
  },
};

/** Reads tile z/x/y off a map canvas (device pixels) where the map shows it. */
function screenReader(canvasOf, pixelOf) {
  return (z, x, y) => {
    const ratio = devicePixelRatio;
    const { x: left, y: top } = pixelOf(corner(z, x, y));
    const size = Math.round(256 * ratio);
    const copy = document.createElement("canvas");
    copy.width = size;
    copy.height = size;
    const context = copy.getContext("2d");
    context.drawImage(canvasOf(), Math.round(left * ratio), Math.round(top * ratio), size, size, 0, 0, size, size);
    return context.getImageData(0, 0, size, size).data;
  };
}

/** Centres the map on the north-west corner of tile z/x/y (the zoom kept) and waits until it is drawn. */
window.moveTo = async (z, x, y) => {
  state.moveTo(corner(z, x, y));
  await window.idle();
};

/** Puts the package's legend (with the key of the unknown hatch) and value controls of the layer on the map. */
window.addControls = async () => {
  const { lib, map, layer } = state;
  const { legendControl, valueControl } = await import(`rgeofield/${lib}`);
  if (lib === "leaflet") {
    legendControl(layer, { unknown: true }).addTo(map);
    valueControl(layer).addTo(map);
  } else {
    map.addControl(legendControl(layer, { unknown: true }));
    map.addControl(valueControl(layer));
  }
};

/** Makes the map of `lib` centred on the north-west corner of tile z/x/y, with the layer of `data`. */
window.start = async (lib, { z, x, y, data, options }) => {
  if (options.sources === "missing") {
    const { rgeojsonSource } = await import("rgeofield/sources");
    options = { ...options, sources: [rgeojsonSource("/no-such-file.rgeojson")] };
  }
  if (options.sources === "backend and missing") {
    // The bundled data, and a file that is not there: one source loads, the other fails.
    const { larBackend, rgeojsonSource } = await import("rgeofield/sources");
    options = { ...options, sources: [larBackend("/"), rgeojsonSource("/no-such-file.rgeojson")] };
  }
  if (options.sources === "backend") {
    // The dev server's LAR backend: the bundled data, as the demo page loads it.
    const { larBackend } = await import("rgeofield/sources");
    options = { ...options, sources: [larBackend("/")] };
  }
  if (options.pool) {
    // A tile pool of the test's own (pool.test.mjs), its counters read back.
    const { WorkerPool } = await import("rgeofield/pool");
    state.pool = new WorkerPool(options.pool);
    options = { ...options, renderer: state.pool };
  }
  const made = await MAKERS[lib](corner(z, x, y), z, data, options);
  Object.assign(state, made, { lib });
  made.layer.on("tiledraw", (e) => {
    state.drawn.push(`${e.coords.z}/${e.coords.x}/${e.coords.y}`);
    if (e.tile instanceof HTMLCanvasElement) state.canvases.add(e.tile);
  });
  made.layer.on("redraw", (e) => state.redraws.push(e.tiles));
  made.layer.on("dataerror", (e) => state.errors.push(e.errors.map((error) => error.message)));
  // The loader's events in the order the layer fired them.
  for (const type of ["dataloading", "dataload", "dataerror", "dataidle"]) made.layer.on(type, () => state.loads.push(type));
  await window.idle();
};

/**
 * How the tile canvases drawn so far (Leaflet's and OpenLayers' tiles) show their images: with a
 * "bitmaprenderer" context (a worker's bitmap handed over) or a "2d" one (pixels put in). A
 * drawn canvas has one or the other; asking for "2d" gives null when it has the other.
 */
window.tileContexts = () => {
  const kinds = { bitmaprenderer: 0, "2d": 0 };
  for (const canvas of state.canvases) kinds[canvas.getContext("2d") === null ? "bitmaprenderer" : "2d"]++;
  return kinds;
};

/** Resolves once the layer has nothing left to draw (three checks in a row) and the map has shown it. */
window.idle = async () => {
  for (let calm = 0; calm < 3; ) {
    await new Promise((resolve) => setTimeout(resolve, 50));
    calm = state.layer.isDrawing() ? 0 : calm + 1;
  }
  await state.settle();
};

/**
 * Tile z/x/y as the map shows it against Field.renderTile of the field at the layer's `at`
 * (built here from getField(), not the layer's snapshot): the largest difference of a channel,
 * how many channels differ by more than 1, the tile's size, and the colour at its centre.
 */
window.compareTile = (z, x, y, ramp) => {
  const got = state.read(z, x, y);
  const size = Math.round(256 * devicePixelRatio);
  const at = state.layer.getAt();
  const field = at ? state.layer.getField().at(at) : state.layer.getField();
  let want;
  try {
    want = field.renderTile(z, x, y, { size, ramp });
  } finally {
    if (at) field.free();
  }
  let max = 0;
  let differing = 0;
  for (let i = 0; i < want.length; i++) {
    const d = Math.abs(got[i] - want[i]);
    max = Math.max(max, d);
    if (d > 1) differing++;
  }
  const mid = 4 * (size * (size >> 1) + (size >> 1));
  return { max, differing, size, length: got.length, centre: [...got.slice(mid, mid + 4)] };
};
