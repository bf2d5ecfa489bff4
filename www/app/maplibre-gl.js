// MapLibre GL JS as an ES module for the demo page, which has no bundler: MapLibre ships a UMD
// build only, so this module loads its CSP build from the dev server (/vendor/maplibre-gl/: its
// worker is a file there, not a blob, as the page's Content-Security-Policy wants) and exports
// the members of its global. The import map maps "maplibre-gl" here; bundlers use the package.
const BASE = "/vendor/maplibre-gl/";

await new Promise((resolve, reject) => {
  const script = document.createElement("script");
  script.src = `${BASE}maplibre-gl-csp.js`;
  script.onload = resolve;
  script.onerror = () => reject(new Error(`MapLibre GL JS could not be loaded from ${script.src}`));
  document.head.append(script);
});

const maplibregl = globalThis.maplibregl;
maplibregl.setWorkerUrl(`${BASE}maplibre-gl-csp-worker.js`);

export default maplibregl;
export const { Map, LngLat, NavigationControl, addProtocol, removeProtocol } = maplibregl;
