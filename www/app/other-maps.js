// The demo page on MapLibre GL JS or OpenLayers (?map=maplibre | ?map=openlayers): the same field
// of the same sources through rgeofield/maplibre or rgeofield/openlayers, with the panel's
// collections, opacity, colours, legend and value under the cursor (the package's Legend and
// ValueReadout, rgeofield/controls), time and altitude, the status and the banner. What is built
// on Leaflet (the route panel, outlines, zone details) stays on the Leaflet map (?map=leaflet,
// the default), and the panel says so. Areas whose data failed or has not arrived yet (the area of
// a load under way) are drawn with the unknown hatch here too (rgeofield/controls' paintUnknown,
// keyed by the legend): unknown, never free.
import { paintUnknown, readoutFollower, UNKNOWN_HATCH, ValueReadout } from "rgeofield/controls";
import { AgentSimulation } from "./agents.js";
import { CollectionToggles, hideBanner, labelOf, loadFailureText, setStatus, showBanner, showCounts, wireBanner } from "./panel.js";
import { receivedOf } from "./received.js";
import { sourceName } from "./source-names.js";
import { wireLook, wireSearch } from "./panel-controls.js";
import { OSM_ATTRIBUTION } from "./settings.js";
import { TimeControl } from "./time.js";

const $ = (id) => document.getElementById(id);

/** A unit named as the Leaflet page's probe names it: "Name (Hospitals)". */
const unitName = (u) => `${typeof u?.properties?.name === "string" ? u.properties.name : u?.path} (${labelOf(u?.collection)})`;

/** A stylesheet of the dev server, added to the page. */
function addStyle(href) {
  const link = document.createElement("link");
  link.rel = "stylesheet";
  link.href = href;
  document.head.append(link);
}

/** The ring of a circle ({ lat, lon, radius } in metres) as [lon, lat] pairs, for the unknown areas. */
function ringOf({ lat, lon, radius }) {
  const dLat = radius / 111320;
  const dLon = dLat / Math.max(0.01, Math.cos((lat * Math.PI) / 180));
  return Array.from({ length: 65 }, (_, i) => {
    const a = (2 * Math.PI * (i % 64)) / 64;
    return [lon + dLon * Math.cos(a), lat + dLat * Math.sin(a)];
  });
}

/** A square canvas of the unknown hatch that tiles seamlessly (two stripe spacings across). */
function hatchTile() {
  const canvas = document.createElement("canvas");
  canvas.width = canvas.height = 2 * UNKNOWN_HATCH.spacing;
  paintUnknown(canvas.getContext("2d"), canvas.width, canvas.height);
  return canvas;
}

/** The base map as the Leaflet page shows it (`tiles`: URL template or "none"). */
const baseText = (tiles) => (tiles === "none" ? "No base map (tiles=none)." : `Base map: ${new URL(tiles.replace(/\{[^}]*\}/g, "0"), location.href).host}`);

/** The MapLibre map and field layer: { map, layer, fit(circle), centre(), unknown(areas) }. */
async function makeMapLibre(settings, sources) {
  addStyle("/vendor/maplibre-gl/maplibre-gl.css");
  const { Map, NavigationControl } = await import("maplibre-gl");
  const { fieldLayer } = await import("rgeofield/maplibre");
  const base = settings.tiles === "none" ? {} : { base: { type: "raster", tiles: [settings.tiles], tileSize: 256, attribution: OSM_ATTRIBUTION } };
  const style = { version: 8, sources: base, layers: settings.tiles === "none" ? [] : [{ id: "base", type: "raster", source: "base" }] };
  const { lat, lon, zoom } = settings.view;
  const map = new Map({ container: "map", style, center: [lon, lat], zoom: zoom - 1 });
  map.addControl(new NavigationControl(), "top-left");
  await new Promise((resolve) => map.once("load", resolve));
  const tile = hatchTile();
  map.addImage("rgeofield-unknown", tile.getContext("2d").getImageData(0, 0, tile.width, tile.height));
  map.addSource("unknown", { type: "geojson", data: { type: "FeatureCollection", features: [] } });
  map.addLayer({ id: "unknown", type: "fill", source: "unknown", paint: { "fill-pattern": "rgeofield-unknown" } });
  const layer = fieldLayer(null, { sources, ramp: settings.ramp, beforeId: "unknown" }).addTo(map); // (under the hatch)
  return {
    map,
    layer,
    fit: (c) => map.fitBounds([[c.lon - c.radius / 111320, c.lat - c.radius / 111320], [c.lon + c.radius / 111320, c.lat + c.radius / 111320]]),
    centre: () => map.getCenter().wrap().toArray(),
    onPointer: (move, leave, settled) => {
      map.on("mousemove", (e) => move(e.lngLat.wrap().lng, e.lngLat.lat));
      map.on("mouseout", leave);
      map.on("moveend", settled);
    },
    unknown: (areas) =>
      map.getSource("unknown").setData({ type: "FeatureCollection", features: areas.map((a) => ({ type: "Feature", properties: {}, geometry: { type: "Polygon", coordinates: [ringOf(a)] } })) }),
  };
}

/** The OpenLayers map and field layer, as makeMapLibre's. */
async function makeOpenLayers(settings, sources) {
  addStyle("/vendor/ol/ol.css");
  const modules = ["Map", "View", "proj", "layer/Tile", "source/XYZ", "layer/Vector", "source/Vector", "Feature", "geom/Polygon", "style/Style", "style/Fill"];
  const [{ default: OlMap }, { default: View }, { fromLonLat, toLonLat, transformExtent }, { default: TileLayer }, { default: XYZ }, { default: VectorLayer }, { default: VectorSource }, { default: Feature }, { default: Polygon }, { default: Style }, { default: Fill }] =
    await Promise.all(modules.map((m) => import(`ol/${m}.js`)));
  const { FieldLayer } = await import("rgeofield/openlayers");
  const { lat, lon, zoom } = settings.view;
  const layers = settings.tiles === "none" ? [] : [new TileLayer({ source: new XYZ({ url: settings.tiles, attributions: OSM_ATTRIBUTION }) })];
  const unknownSource = new VectorSource();
  const layer = new FieldLayer(null, { sources, ramp: settings.ramp });
  const hatch = document.createElement("canvas").getContext("2d").createPattern(hatchTile(), "repeat");
  layers.push(layer, new VectorLayer({ source: unknownSource, style: new Style({ fill: new Fill({ color: hatch }) }) }));
  const map = new OlMap({ target: "map", layers, view: new View({ center: fromLonLat([lon, lat]), zoom }) });
  const wrap = ([x, y]) => [((((x + 180) % 360) + 360) % 360) - 180, y];
  return {
    map,
    layer,
    fit: (c) => {
      const d = c.radius / 111320;
      map.getView().fit(transformExtent([c.lon - d, c.lat - d, c.lon + d, c.lat + d], "EPSG:4326", "EPSG:3857"));
    },
    centre: () => wrap(toLonLat(map.getView().getCenter())),
    onPointer: (move, leave, settled) => {
      map.on("pointermove", (e) => !e.dragging && move(...wrap(toLonLat(e.coordinate))));
      map.getViewport().addEventListener("pointerleave", leave);
      map.on("moveend", settled);
    },
    unknown: (areas) => {
      unknownSource.clear();
      unknownSource.addFeatures(areas.map((a) => new Feature(new Polygon([ringOf(a).map((p) => fromLonLat(p))]))));
    },
  };
}

/** The panel's controls of the field on `made`'s map; `unknownAt(lon, lat)`: wireData's. */
function wirePanel(made, settings, unknownAt) {
  const { layer } = made;
  const { opacity } = wireLook(layer, settings);
  $("overlay").addEventListener("change", (e) => layer.setOpacity(e.target.checked ? opacity() : 0));
  const readout = new ValueReadout(layer, { value: $("probe-value"), units: $("probe-units"), label: unitName, unknown: unknownAt });
  const follower = readoutFollower(readout, made.centre);
  made.onPointer(follower.move, follower.leave, follower.settled);
  wireSearch(layer, made.fit);
  for (const id of ["route", "zone-details"]) $(id).hidden = true;
  $("outlines").disabled = true;
  $("outlines-note").textContent = "(on the Leaflet map only)";
  wireBanner();
}

/** Whether [lon, lat] lies in `circle` ({ lat, lon, radius } in metres; as ringOf, locally flat). */
function inside([lon, lat], c) {
  const dy = (lat - c.lat) * 111320;
  const dx = (lon - c.lon) * 111320 * Math.cos((c.lat * Math.PI) / 180);
  return Math.hypot(dx, dy) <= c.radius;
}

/**
 * The layer's data events on the panel: status, counts, collections, banner, unknown areas (those
 * whose load failed, and the area of the load under way until it ends). Returns `unknownAt(lon,
 * lat)`: the sentences saying which sources hold nothing there, for the readout.
 */
function wireData(made) {
  const { layer } = made;
  const unknown = [];
  let pending = null;
  const drawUnknown = () => made.unknown(pending ? [...unknown, pending] : unknown);
  const toggles = new CollectionToggles($("collection-list"), (hidden) => layer.setCollections(hidden.size ? toggles.shown() : null));
  const retry = () => layer.reload();
  layer.on("dataloading", ({ area }) => {
    pending = area ?? null;
    drawUnknown();
    setStatus("loading", "Loading restrictions for this area…");
  });
  layer.on("dataload", async ({ documents }) => {
    unknown.length = 0;
    drawUnknown();
    // What was loaded, a worker's answer with the tile pool (no Field on the main thread); its
    // loaded units only (the live agents' temporary ones are not received data).
    const field = await layer.describe({ units: "loaded" });
    const received = receivedOf(documents, field);
    toggles.update(Object.fromEntries([...received.collections].map(([name, c]) => [name, c.entries.length - c.copies])));
    showCounts(field, received, layer.fieldOptions?.collections ?? layer.options?.collections ?? null);
    hideBanner();
  });
  layer.on("dataerror", ({ errors, area }) => {
    if (area) unknown.push(area);
    drawUnknown();
    showBanner(loadFailureText(errors), { retry });
    setStatus("error", "The last load failed (see the banner).");
  });
  layer.on("dataidle", ({ aborted }) => {
    if (aborted) return; // a newer load is under way: its area stays unknown
    pending = null;
    drawUnknown();
    if ($("status").dataset.state === "loading") setStatus("ready", "Up to date.");
  });
  return (lon, lat) => {
    const failed = unknown.some((area) => inside([lon, lat], area));
    return (layer.getLoader()?.sources ?? [])
      .filter((s) => !s.has({ lat, lon, radius: 1 }))
      .map((s) => `Restrictions unknown here: nothing from ${sourceName(s)} ${failed ? "(its load failed)" : "has arrived yet"}`);
  };
}

/** Starts the demo on `kind` ("maplibre" | "openlayers") with the page's settings and sources. */
export async function startOtherMap(kind, settings, sources) {
  setStatus("loading", "Loading restrictions…");
  const made = await (kind === "maplibre" ? makeMapLibre : makeOpenLayers)(settings, sources);
  $("basemap").textContent = `${baseText(settings.tiles)} Map library: ${kind === "maplibre" ? "MapLibre GL JS" : "OpenLayers"}.`;
  const unknownAt = wireData(made);
  wirePanel(made, settings, unknownAt);
  const sim = settings.demo ? new AgentSimulation(made.layer, { count: settings.agents, start: settings.start }) : null;
  const time = new TimeControl(made.layer, { start: settings.demo ? settings.start : null, clock: sim });
  if (sim) {
    const first = async () => {
      made.layer.un?.("fieldchange", first);
      made.layer.off?.("fieldchange", first);
      await sim.reportAllInTasks(settings.start);
      if (settings.play) time.play();
    };
    made.layer.on("fieldchange", first);
  }
  window.rgeofieldDemo = { kind, map: made.map, layer: made.layer, loader: made.layer.getLoader(), settings, time, sim };
}
