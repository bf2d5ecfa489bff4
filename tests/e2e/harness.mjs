// The harness page of the map-layer tests and benchmarks (adapters-page.js): one map of the
// library asked for and its rgeofield layer, served at the dev server's origin (the package under
// /pkg/, the libraries under /vendor/ and /app/) by routes of the page itself. adapters.test.mjs,
// pool.test.mjs and benches/pool.mjs open it.
import { readFileSync } from "node:fs";

const HARNESS = readFileSync(new URL("./adapters-page.js", import.meta.url), "utf8");
const IMPORTS = {
  leaflet: "/vendor/leaflet/leaflet-src.esm.js",
  "maplibre-gl": "/app/maplibre-gl.js",
  "ol/": "/vendor/ol/",
  rbush: "/vendor/rbush/index.js",
  quickselect: "/vendor/quickselect/index.js",
  rgeofield: "/pkg/rgeofield.js",
  "rgeofield/leaflet": "/pkg/leaflet.js",
  "rgeofield/maplibre": "/pkg/maplibre.js",
  "rgeofield/openlayers": "/pkg/openlayers.js",
  "rgeofield/sources": "/pkg/sources.js",
  "rgeofield/pool": "/pkg/pool.js",
};

/** The page, its map `width` × `height` CSS pixels. */
function pageHtml(width, height) {
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>adapters</title>
<link rel="stylesheet" href="/vendor/leaflet/leaflet.css"><link rel="stylesheet" href="/vendor/maplibre-gl/maplibre-gl.css">
<link rel="stylesheet" href="/vendor/ol/ol.css"><script type="importmap">${JSON.stringify({ imports: IMPORTS })}</script>
<style>body { margin: 0 } #map { width: ${width}px; height: ${height}px }</style></head>
<body><div id="map"></div><script type="module" src="/__adapters/page.js"></script></body></html>`;
}

/**
 * Opens the harness in a new page of `context` (a Playwright browser context) at `server`'s
 * origin, its map `width` × `height`; `routes`: more [path, body] served as JavaScript (e.g. a
 * worker script of a test). Resolves once window.start (the harness's) is defined.
 */
export async function openHarness(context, server, { width = 768, height = 768, routes = [] } = {}) {
  const page = await context.newPage();
  await page.route("**/__adapters/index.html", (route) => route.fulfill({ contentType: "text/html", body: pageHtml(width, height) }));
  await page.route("**/__adapters/page.js", (route) => route.fulfill({ contentType: "text/javascript", body: HARNESS }));
  for (const [path, body] of routes) await page.route(`**${path}`, (route) => route.fulfill({ contentType: "text/javascript", body }));
  return page;
}

/** Goes to the harness (after openHarness and whatever listeners the caller adds). */
export async function gotoHarness(page, server) {
  await page.goto(`${server.url}__adapters/index.html`);
  await page.waitForFunction(() => typeof window.start === "function");
}
