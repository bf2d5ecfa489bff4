// The demo page: a Leaflet map with the potential field of the restrictions in view, fetched from
// the LAR backend (the dev server's bundled Lafayette dataset by default) and from plain RGeoJSON
// files, merged into one field. Settings: app/settings.js (query string, /config.json).
import { latLng, map as leafletMap, tileLayer } from "leaflet";
import init from "rgeofield";
import { fieldLayer } from "rgeofield/leaflet";
import { larBackend, rgeojsonSource } from "rgeofield/sources";
import { drawLegend } from "./app/legend.js";
import { addOutlinePane, outlinesOf } from "./app/outlines.js";
import {
  CollectionToggles,
  hideBanner,
  setStatus,
  showBanner,
  showBaseMap,
  showCounts,
  showProbe,
} from "./app/panel.js";
import { RoutePanel } from "./app/route.js";
import { OSM_ATTRIBUTION, readSettings } from "./app/settings.js";

const $ = (id) => document.getElementById(id);

/** Performance marks and measures (read by the browser tests; visible in devtools). */
const perf = {
  firstData: false,
  firstTile: false,
  tile({ coords, start, duration, tile }) {
    performance.measure("rgeofield:tile", { start, duration, detail: { ...coords, size: tile.width } });
    if (!this.firstTile) {
      this.firstTile = true;
      performance.mark("rgeofield:first-overlay-tile");
    }
  },
};

function sourcesOf(settings) {
  const sources = [];
  if (settings.backend !== "none") {
    sources.push(larBackend(settings.backend, { dbs: settings.dbs, timeout: settings.timeout }));
  }
  for (const url of settings.data) {
    sources.push(rgeojsonSource(url, { collection: "TEMPORARY", timeout: settings.timeout }));
  }
  return sources;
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

/** The outlines of what the field shows, re-drawn whenever the field changes. */
function wireOutlines(map, layer, toggles) {
  addOutlinePane(map);
  let group = null;
  const redraw = () => {
    group?.remove();
    group = null;
    if ($("outlines").checked && map.hasLayer(layer)) {
      const shown = toggles.hidden.size ? toggles.shown() : null;
      group = outlinesOf(layer.getData(), shown, layer.getField()?.issues ?? []).addTo(map);
    }
  };
  layer.on("fieldchange add remove", redraw);
  $("outlines").addEventListener("change", redraw);
}

function wireLayer(map, layer, toggles) {
  let units = [];
  const refresh = () => {
    const field = layer.getField();
    units = field ? field.units : [];
    if (field) showCounts(field, layer.getData());
  };
  layer.on("fieldchange", refresh);
  layer.on("tiledraw", (e) => perf.tile(e));
  layer.on("dataloading", () => setStatus("loading", "Loading restrictions for this area…"));
  layer.on("dataload", ({ document }) => {
    if (!perf.firstData) {
      perf.firstData = true;
      performance.mark("rgeofield:first-data");
    }
    hideBanner();
    const counts = Object.fromEntries(Object.entries(document.dbs).map(([name, list]) => [name, list.length]));
    const before = toggles.boxes.size;
    toggles.update(counts);
    if (toggles.hidden.size && toggles.boxes.size !== before) layer.setCollections(toggles.shown());
  });
  layer.on("dataerror", ({ errors }) => {
    const reasons = errors.map((e) => e.message ?? String(e)).join("\n");
    showBanner(`Loading restrictions failed; the map keeps the last field.\n${reasons}`);
    setStatus("error", "The last load failed (see the banner).");
  });
  layer.on("dataidle", ({ aborted }) => {
    if (!aborted && $("status").dataset.state === "loading") setStatus("ready", "Up to date.");
  });
  let latest = null;
  let pending = null;
  map.on("mousemove", (e) => {
    latest = e.latlng;
    pending ??= requestAnimationFrame(() => {
      pending = null;
      showProbe(latest, layer.valueAt(latest), layer.unitsAt(latest), units);
    });
  });
}

function wireControls(map, layer, settings) {
  $("overlay").addEventListener("change", (e) => (e.target.checked ? layer.addTo(map) : layer.remove()));
  const opacity = $("opacity");
  const setOpacity = () => {
    layer.setOpacity(Number(opacity.value));
    $("opacity-value").textContent = Number(opacity.value).toFixed(2);
    $("legend-bar").style.opacity = opacity.value;
  };
  opacity.addEventListener("input", setOpacity);
  setOpacity();
  const ramp = $("ramp");
  ramp.value = settings.ramp;
  const setRamp = () => {
    layer.setRamp(ramp.value);
    drawLegend($("legend-bar"), $("legend-ticks"), ramp.value);
  };
  ramp.addEventListener("change", setRamp);
  setRamp();
  $("banner-close").addEventListener("click", hideBanner);
  $("search").addEventListener("submit", async (e) => {
    e.preventDefault();
    const text = $("search-text").value;
    try {
      setStatus("loading", `Searching for ${text}…`);
      const { lat, lon, radius } = await layer.getLoader().search(text);
      map.fitBounds(latLng(lat, lon).toBounds(2 * radius));
      setStatus("ready", `Showing ${lat.toFixed(5)}, ${lon.toFixed(5)} within ${Math.round(radius)} m.`);
    } catch (error) {
      showBanner(`Search failed: ${error.message}`);
      setStatus("error", "The search failed (see the banner).");
    }
  });
}

async function main() {
  const wasm = init().then(() => performance.mark("rgeofield:wasm-ready"));
  const [settings] = await Promise.all([readSettings(), wasm]);
  setStatus("loading", "Loading restrictions…");
  const map = leafletMap("map", { zoomControl: true }).setView([settings.view.lat, settings.view.lon], settings.view.zoom);
  addBaseMap(map, settings.tiles);
  const layer = fieldLayer(null, { sources: sourcesOf(settings), ramp: settings.ramp });
  const toggles = new CollectionToggles($("collection-list"), (hidden) =>
    layer.setCollections(hidden.size ? toggles.shown() : null),
  );
  wireLayer(map, layer, toggles);
  wireOutlines(map, layer, toggles);
  wireControls(map, layer, settings);
  layer.addTo(map);
  const route = new RoutePanel(map, layer);
  // For the browser tests (and the console): the live objects.
  window.rgeofieldDemo = { map, layer, loader: layer.getLoader(), settings, route };
}

main().catch((e) => {
  setStatus("error", `The demo failed to start: ${e.message ?? e}`);
  showBanner(`The demo failed to start: ${e.message ?? e}`);
  console.error(e);
});
