// The demo page: a Leaflet map with the potential field of the restrictions in view, fetched from
// the LAR backend (the dev server's bundled Lafayette dataset by default) and from plain RGeoJSON
// files, merged into one field. Settings: app/settings.js (query string, /config.json).
// ?map=maplibre or ?map=openlayers shows the field on that library instead (app/other-maps.js).
import { latLng, layerGroup, map as leafletMap, tileLayer } from "leaflet";
import init from "rgeofield";
import { fieldLayer } from "rgeofield/leaflet";
import { LarBackend, larBackend, ogcFeatures, rgeojsonSource } from "rgeofield/sources";
import { ValueReadout } from "rgeofield/controls";
import { addOutlinePane, outlineShapes } from "./app/outlines.js";
import {
  CollectionToggles,
  hideBanner,
  labelOf,
  loadFailureStatus,
  loadFailureText,
  rejectedText,
  setStatus,
  showBanner,
  showMissing,
  showBaseMap,
  showCounts,
  wireBanner,
} from "./app/panel.js";
import { AgentSimulation } from "./app/agents.js";
import { receivedOf } from "./app/received.js";
import { sourceName } from "./app/source-names.js";
import { FIELD_PANE, UnknownAreas } from "./app/unknown.js";
import { ZoneDetails } from "./app/zones.js";
import { wireLook, wireSearch } from "./app/panel-controls.js";
import { RoutePanel } from "./app/route.js";
import { startOtherMap } from "./app/other-maps.js";
import { syntheticSource } from "./app/scene.js";
import { DEMO, OSM_ATTRIBUTION, readSettings } from "./app/settings.js";
import { TimeControl } from "./app/time.js";
import { startFleet } from "./app/fleet-page.js";
import { inTasks, nextTask } from "./app/tasks.js";

const $ = (id) => document.getElementById(id);

/** Tile measures kept: the first ones (a long session would otherwise grow the timeline forever). */
const TILE_MEASURES = 2000;

/** Performance marks and measures (read by the browser tests; visible in devtools). */
const perf = {
  firstData: false,
  firstTile: false,
  tiles: 0,
  tile({ coords, start, duration, tile }) {
    if (this.tiles++ < TILE_MEASURES) performance.measure("rgeofield:tile", { start, duration, detail: { ...coords, size: tile.width } });
    if (!this.firstTile) {
      this.firstTile = true;
      performance.mark("rgeofield:first-overlay-tile");
    }
  },
};

function sourcesOf(settings) {
  const sources = [];
  const { timeout, maxBytes } = settings;
  if (settings.backend !== "none") {
    sources.push(larBackend(settings.backend, { dbs: settings.dbs, timeout, maxBytes }));
  }
  for (const url of settings.data) {
    sources.push(rgeojsonSource(url, { collection: "TEMPORARY", timeout, maxBytes }));
  }
  for (const collection of settings.ogc?.collections ?? []) {
    sources.push(ogcFeatures(settings.ogc.url, { collection, limit: settings.ogc.limit, timeout, maxBytes }));
  }
  if (settings.demo) sources.push(rgeojsonSource(DEMO.data, { collection: DEMO.collection, timeout, maxBytes }));
  if (settings.static) sources.push(syntheticSource(settings.static, settings.view));
  return sources;
}

/**
 * The issues of `field` whose features came from the LAR backend's answers (the documents the
 * layer got are the sources' own texts, so identity says where each came from). The plain files'
 * rejected features (data/demo.rgeojson has two on purpose) are listed in the Data section only.
 */
function backendIssues(backend, field, received) {
  const rejected = field.issues.filter((i) => i.severity === "error");
  if (!backend || rejected.length === 0) return [];
  const texts = new Set(backend.documents().map((d) => d.text));
  return rejected.filter(({ path }) => texts.has(received.documentAt(path)?.text));
}

function addBaseMap(map, tiles) {
  if (tiles === "none") return showBaseMap("none", "No base map (tiles=none).");
  let failed = 0;
  const host = (() => {
    try {
      return new URL(tiles.replace(/\{[^}]*\}/g, "0"), location.href).host;
    } catch {
      return tiles;
    }
  })();
  showBaseMap("ok", `Base map: ${host}`);
  tileLayer(tiles, { attribution: OSM_ATTRIBUTION, maxZoom: 19 })
    .on("tileerror", () => {
      failed += 1;
      showBaseMap("error", `Base map tiles from ${host} failed to load (${failed} so far); the overlay still works.`);
    })
    .addTo(map);
}

/** More features than this are not outlined (one SVG path each would make the map crawl). */
const OUTLINE_LIMIT = 5000;

/**
 * The outlines of what the field shows, re-drawn whenever the field changes: added in tasks
 * (app/tasks.js: hundreds of SVG paths at once would be a long task), a later change stopping an
 * earlier one. `busy` is true until the outlines of the last change are all on the map.
 */
function wireOutlines(map, layer, toggles, about) {
  addOutlinePane(map);
  let group = null;
  let asked = 0;
  const state = { busy: false };
  const redraw = async () => {
    const mine = ++asked;
    state.busy = true;
    const loaded = $("outlines").checked && map.hasLayer(layer) ? await about() : null;
    if (mine !== asked) return; // a later change redraws
    group?.remove();
    group = null;
    $("outlines-note").textContent = "";
    if (loaded) {
      const shown = toggles.hidden.size ? toggles.shown() : null;
      const received = receivedOf(layer.getData(), loaded);
      const n = [...received.collections].reduce((sum, [name, c]) => sum + (!shown || shown.includes(name) ? c.entries.length - c.copies : 0), 0);
      if (n > OUTLINE_LIMIT) {
        $("outlines-note").textContent = `(not drawn: ${n} features, more than ${OUTLINE_LIMIT})`;
      } else {
        const mineGroup = (group = layerGroup().addTo(map));
        if (!(await inTasks(outlineShapes(received, shown), (shape) => mineGroup.addLayer(shape), () => mine === asked))) return;
      }
    }
    state.busy = false;
  };
  layer.on("fieldchange add remove", redraw);
  $("outlines").addEventListener("change", redraw);
  return state;
}

/**
 * The unknown areas follow the loads (app/unknown.js): re-drawn when one starts (a Retry forgets
 * what it asks again: unknown until it arrives), ends or fails; a failure's banner and status name
 * the sources missing, and say the last field stays only when theirs was drawn.
 */
function wireUnknown(map, layer, unknown, retry) {
  const loader = layer.getLoader();
  let drawnFrom = new Set(); // the sources whose data the field drawn holds
  layer.on("dataloading dataidle", () => unknown.redraw());
  layer.on("dataload", () => {
    unknown.loaded(loader.lastView);
    showMissing(unknown.at(map.getCenter()).filter((u) => u.reason).map((u) => u.name));
    drawnFrom = new Set(loader.sources.filter((s) => s.documents().length > 0));
  });
  layer.on("dataerror", ({ errors, area }) => {
    const missing = area ? unknown.failed(errors, area) : [];
    const kept = missing.length > 0 && missing.every((s) => drawnFrom.has(s));
    const names = missing.map(sourceName);
    showBanner(loadFailureText(errors, { missing: names, kept }), { retry });
    setStatus("error", loadFailureStatus(names));
    if (area) showMissing(names);
  });
}

function wireLayer(map, layer, toggles, zones, unknown, about) {
  const refresh = async () => {
    const loaded = await about();
    if (loaded) showCounts(loaded, receivedOf(layer.getData(), loaded), layer.options.collections);
  };
  const retry = () => layer.reload();
  const loader = layer.getLoader();
  layer.on("fieldchange", refresh);
  layer.on("tiledraw", (e) => perf.tile(e));
  layer.on("dataloading", () => setStatus("loading", "Loading restrictions for this area…"));
  wireUnknown(map, layer, unknown, retry);
  layer.on("dataload", async ({ documents }) => {
    if (!perf.firstData) {
      perf.firstData = true;
      performance.mark("rgeofield:first-data");
    }
    const loaded = await about();
    if (layer.getData() !== documents) return; // newer data came meanwhile
    const received = receivedOf(documents, loaded);
    const counts = Object.fromEntries([...received.collections].map(([name, c]) => [name, c.entries.length - c.copies]));
    const before = toggles.boxes.size;
    toggles.update(counts);
    if (toggles.hidden.size && toggles.boxes.size !== before) layer.setCollections(toggles.shown());
    const rejected = backendIssues(loader.sources.find((s) => s instanceof LarBackend), loaded, received);
    if (rejected.length) showBanner(rejectedText(rejected, received), { kind: "warning", retry });
    else hideBanner();
  });
  layer.on("dataidle", ({ aborted }) => {
    if (!aborted && $("status").dataset.state === "loading") setStatus("ready", "Up to date.");
  });
  // The package's readout (rgeofield/controls) in the panel's probe: the units of the field drawn
  // (the snapshot at the time and altitude chosen), read when first needed after a change.
  const unitName = (u) => `${typeof u?.properties?.name === "string" ? u.properties.name : u?.path} (${labelOf(u?.collection)})`;
  // Where a source holds no data, the readout says so first (app/unknown.js).
  const unknownHere = (lon, lat) => unknown.words(latLng(lat, lon));
  const readout = new ValueReadout(layer, { value: $("probe-value"), units: $("probe-units"), label: unitName, unknown: unknownHere });
  let latest = null;
  let pending = null;
  // The readout asks the layer (a worker with the tile pool: no Field on the main thread).
  const showLatest = async () => {
    pending = null;
    const at = latest;
    const { lat, lng } = at.wrap();
    const shown = await readout.update(lng, lat).catch(() => null);
    if (shown) zones.hover(at, shown.units);
  };
  map.on("mousemove", (e) => {
    latest = e.latlng;
    pending ??= requestAnimationFrame(showLatest);
  });
  // What arrived or failed changes what is known where the pointer last was: said again.
  layer.on("dataload dataerror", () => latest && (pending ??= requestAnimationFrame(showLatest)));
}

function wireControls(map, layer, settings) {
  $("overlay").addEventListener("change", (e) => (e.target.checked ? layer.addTo(map) : layer.remove()));
  wireLook(layer, settings);
  wireBanner();
  wireSearch(layer, ({ lat, lon, radius }) => map.fitBounds(latLng(lat, lon).toBounds(2 * radius)));
}

async function main() {
  if (new URLSearchParams(location.search).get("demo") === "fleet") return startFleet(); // app/fleet-page.js
  const wasm = init().then(() => performance.mark("rgeofield:wasm-ready"));
  const [settings] = await Promise.all([readSettings(), wasm]);
  // ?map=maplibre | openlayers: the same field on another map library (app/other-maps.js).
  const library = new URLSearchParams(location.search).get("map") ?? "leaflet";
  if (library === "maplibre" || library === "openlayers") return startOtherMap(library, settings, sourcesOf(settings));
  setStatus("loading", "Loading restrictions…");
  const map = leafletMap("map", { zoomControl: true }).setView([settings.view.lat, settings.view.lon], settings.view.zoom);
  addBaseMap(map, settings.tiles);
  // The field in a pane of its own below the overlay pane, so that the hatch of the unknown areas
  // (app/unknown.js) lies over the field but under the routes and their markers.
  map.createPane(FIELD_PANE).style.zIndex = 380;
  await nextTask();
  const layer = fieldLayer(null, { sources: sourcesOf(settings), ramp: settings.ramp, pane: FIELD_PANE, workers: settings.workers });
  const toggles = new CollectionToggles($("collection-list"), (hidden) =>
    layer.setCollections(hidden.size ? toggles.shown() : null),
  );
  let route = null; // the RoutePanel, made below: map clicks pick its points while it asks
  const zones = new ZoneDetails(map, layer, { busy: () => route?.mode != null });
  await nextTask();
  const unknown = new UnknownAreas(map, layer.getLoader()?.sources ?? []);
  // What was loaded, with its units (the counts, the outlines, the rejected), asked once per field:
  // a worker answers with the tile pool, no Field is built on the main thread.
  let loaded = null;
  layer.on("fieldchange", () => (loaded = null));
  // The loaded units only: the live agents' temporary ones (thousands) are not received data.
  const about = () => (loaded ??= layer.describe({ units: "loaded" }).catch(() => null));
  // The start-up goes on in tasks of its own (app/tasks.js: the map, the layer, the unknown areas,
  // the panel's controls, the time and route panels each in one), so that no long task holds the
  // page while it loads. Every listener is on the layer before it goes on the map (its loads start
  // then).
  await nextTask();
  wireLayer(map, layer, toggles, zones, unknown, about);
  const outlines = wireOutlines(map, layer, toggles, about);
  wireControls(map, layer, settings);
  await nextTask();
  const sim = settings.demo ? new AgentSimulation(layer, { count: settings.agents, start: settings.start }) : null;
  const time = new TimeControl(layer, { start: settings.demo ? settings.start : null, clock: sim });
  if (sim) startAgents(layer, sim, time, settings);
  await nextTask();
  route = new RoutePanel(map, layer, time, unknown);
  await nextTask();
  layer.addTo(map);
  // For the browser tests (and the console): the live objects.
  window.rgeofieldDemo = { map, layer, loader: layer.getLoader(), settings, route, time, sim, zones, unknown, outlines };
}

/** The simulated agents report once the first field is there; `?play=1` runs their clock. */
function startAgents(layer, sim, time, settings) {
  let last = { at: performance.now(), upserts: 0 };
  const note = () => {
    const now = performance.now();
    const rate = ((sim.upserts - last.upserts) * 1000) / Math.max(1, now - last.at);
    last = { at: now, upserts: sim.upserts };
    $("agents-note").textContent = `${sim.agents.length} simulated agents, ${layer.getLive().size} reporting; ${sim.running ? `${Math.round(rate)} reports/s` : "clock stopped (Play runs it)"}`;
  };
  const first = async () => {
    layer.off("fieldchange", first);
    await sim.reportAllInTasks(settings.start);
    note();
    if (settings.play) time.play();
  };
  layer.on("fieldchange", first);
  setInterval(note, 1000);
}

main().catch((e) => {
  setStatus("error", `The demo failed to start: ${e.message ?? e}`);
  showBanner(`The demo failed to start: ${e.message ?? e}`);
  console.error(e);
});
