// The packed package's extra entry points, as a consumer resolves them: rgeofield/leaflet
// and rgeofield/sources (with their types), and sources working in Node; the modules the map
// layers are split into; one Earth radius; and the demo page importing only what the package
// exports.
import assert from "node:assert/strict";
import { readdir, readFile } from "node:fs/promises";
import { dirname, join, resolve, sep } from "node:path";
import { after, before, test } from "node:test";
import { installPackage, nodeEval, ROOT } from "../js/helpers.mjs";

let project;
before(async () => {
  project = await installPackage();
});
after(() => project?.cleanup());

test("exports ./leaflet and ./sources, types first", async () => {
  const installed = JSON.parse(await readFile(join(project.dir, "node_modules/rgeofield/package.json"), "utf8"));
  assert.deepEqual(installed.exports["./leaflet"], { types: "./leaflet.d.ts", default: "./leaflet.js" });
  assert.deepEqual(installed.exports["./sources"], { types: "./sources.d.ts", default: "./sources.js" });
  const urls = await nodeEval(project.dir, 'console.log(import.meta.resolve("rgeofield/leaflet"), import.meta.resolve("rgeofield/sources"))');
  assert.match(urls, /node_modules\/rgeofield\/leaflet\.js \S*node_modules\/rgeofield\/sources\.js$/);
});

test("rgeofield/sources works in Node without Leaflet", async () => {
  const out = await nodeEval(
    project.dir,
    `import { parseSearch, filterCollections, LAR_COLLECTIONS, OGC_DEFAULTS } from "rgeofield/sources";
     console.log(JSON.stringify([parseSearch("40.4,-86.9,500"), LAR_COLLECTIONS.length, filterCollections({ dbs: { A: [1], B: [2] } }, ["B"]), OGC_DEFAULTS.maxPages]));`,
  );
  assert.deepEqual(JSON.parse(out), [{ kind: "circle", lat: 40.4, lon: -86.9, radius: 500 }, 5, { dbs: { B: [2] } }, 20]);
});

test("each map module imports only its library and the shared core; the core knows no map library", async () => {
  const pkg = join(project.dir, "node_modules/rgeofield");
  const importsOf = async (file) => [...(await readFile(join(pkg, file), "utf8")).matchAll(/^import .* from "([^"]+)";$/gm)].map((m) => m[1]);
  assert.deepEqual(await importsOf("leaflet.js"), ["leaflet", "./layer-core.js", "./layer-events.js", "./sources.js", "./tile-image.js"]);
  assert.deepEqual(await importsOf("maplibre.js"), ["maplibre-gl", "./layer-core.js", "./layer-events.js"]);
  assert.deepEqual(await importsOf("openlayers.js"), ["ol/events/Event.js", "ol/layer/Tile.js", "ol/proj.js", "ol/source/DataTile.js", "./layer-core.js", "./layer-events.js", "./tile-image.js"]);
  assert.deepEqual(await importsOf("controls-leaflet.js"), ["leaflet", "./controls.js"]);
  assert.deepEqual(await importsOf("controls-maplibre.js"), ["./controls.js"]);
  assert.deepEqual(await importsOf("controls-openlayers.js"), ["ol/control/Control.js", "ol/Observable.js", "ol/proj.js", "./controls.js"]);
  // The core (data, temporary units, tile scheduling, the renderer), the draw queue, the live
  // batching, the record of temporary units, the time zones and the controls' parts serve any
  // map library.
  assert.deepEqual(await importsOf("layer-core.js"), ["./layer-core-answers.js", "./layer-core-ops.js", "./layer-core-workers.js", "./live-units.js", "./pool.js", "./renderer.js", "./rgeofield.js", "./sources.js", "./tile-scheduler.js", "./timezones.js"]);
  // The tile pool and its workers: the renderer's interface, the wasm and the time zones.
  assert.deepEqual(await importsOf("pool.js"), ["./renderer.js"]);
  assert.deepEqual(await importsOf("pool-worker.js"), ["./layer-core-answers.js", "./rgeofield.js", "./timezones.js"]);
  assert.deepEqual(await importsOf("tile-scheduler.js"), ["./draw-queue.js", "./live-batch.js"]);
  assert.deepEqual(await importsOf("renderer.js"), []);
  assert.deepEqual(await importsOf("tile-image.js"), []);
  assert.deepEqual(await importsOf("draw-queue.js"), []);
  assert.deepEqual(await importsOf("live-batch.js"), ["./rgeofield.js"]);
  assert.deepEqual(await importsOf("live-units.js"), []);
  assert.deepEqual(await importsOf("timezones.js"), []);
  assert.deepEqual(await importsOf("controls.js"), ["./rgeofield.js"]);
  const free = ["layer-core.js", "layer-core-answers.js", "layer-core-ops.js", "layer-core-workers.js", "tile-scheduler.js", "renderer.js", "pool.js", "pool-worker.js", "layer-events.js", "draw-queue.js", "live-batch.js", "live-units.js", "timezones.js", "controls.js", "tile-image.js"];
  for (const file of free) {
    assert.doesNotMatch(await readFile(join(pkg, file), "utf8"), /\bL\.|from "(leaflet|maplibre-gl|ol\/[^"]*)"/, `${file} is free of any map library`);
  }
  const types = await readFile(join(pkg, "leaflet.d.ts"), "utf8");
  assert.match(types, /export class FieldLayer extends GridLayer/);
  assert.match(types, /export function fieldLayer\(/);
  assert.match(await readFile(join(pkg, "openlayers.d.ts"), "utf8"), /export class FieldLayer extends TileLayer<DataTileSource>/);
  assert.match(await readFile(join(pkg, "maplibre.d.ts"), "utf8"), /export function fieldLayer\(/);
});

test("one Earth radius: rgeofield/sources measures search circles on the core's sphere", async () => {
  const out = await nodeEval(
    project.dir,
    `import { earthRadius } from "rgeofield";
     import { EARTH_RADIUS_M, circleOfBounds } from "rgeofield/sources";
     console.log(JSON.stringify({ core: earthRadius(), sources: EARTH_RADIUS_M, circle: circleOfBounds(0, 0, 1, 0).radius }));`,
  );
  const { core, sources, circle } = JSON.parse(out);
  assert.equal(core, 6378137);
  assert.equal(sources, core);
  // Half a degree of latitude on that sphere.
  assert.ok(Math.abs(circle - (core * Math.PI) / 360) < 1e-6, `${circle}`);
});

/** The export targets of a package.json's `exports` (every condition), as "./file" paths. */
function exportTargets(exports) {
  const targets = (v) => (typeof v === "string" ? [v] : Object.values(v).flatMap(targets));
  return new Set(targets(exports));
}

/** The module specifiers a page script imports statically (`import … from "x"`, `import "x"`). */
function specifiersOf(source) {
  return [...source.matchAll(/^\s*import\s+(?:[^'"]*?\sfrom\s+)?"([^"]+)";/gms)].map((m) => m[1]);
}

test("the demo imports only what the package exports (through the page's import map, or /pkg/ by URL)", async () => {
  const www = join(ROOT, "www");
  const exports = exportTargets(JSON.parse(await readFile(join(www, "package", "package.json"), "utf8")).exports);
  const html = await readFile(join(www, "index.html"), "utf8");
  const map = JSON.parse(/<script type="importmap">([\s\S]*?)<\/script>/.exec(html)[1]).imports;
  // The dev server serves the built package (pkg/, assembled from www/package/) under /pkg/.
  const viaPkg = (url) => {
    assert.match(url, /^\/pkg\//, `${url}: the package is reached under /pkg/`);
    assert.ok(exports.has(`./${url.slice("/pkg/".length)}`), `${url} is an export of the package`);
  };
  // The peer dependencies: the map libraries' own files (MapLibre's UMD build through the demo's
  // module app/maplibre-gl.js; OpenLayers with the two modules it imports).
  const libraries = { leaflet: /^\/vendor\/leaflet\//, "maplibre-gl": /^\/app\/maplibre-gl\.js$/, "ol/": /^\/vendor\/ol\/$/, rbush: /^\/vendor\/rbush\//, quickselect: /^\/vendor\/quickselect\// };
  for (const [name, url] of Object.entries(map)) {
    if (name in libraries) assert.match(url, libraries[name], `${name}: the peer dependency's own file`);
    else viaPkg(url);
  }
  const files = ["main.js", ...(await readdir(join(www, "app"))).filter((f) => f.endsWith(".js")).map((f) => `app/${f}`)];
  const seen = new Set();
  for (const file of files) {
    for (const spec of specifiersOf(await readFile(join(www, file), "utf8"))) {
      seen.add(spec);
      if (spec.startsWith(".")) {
        const target = resolve(dirname(join(www, file)), spec);
        assert.ok(target.startsWith(join(www, "app")) && !target.includes(`${sep}package${sep}`), `${file}: ${spec} is one of the demo's own modules`);
      } else if (spec.startsWith("/")) {
        viaPkg(spec); // a worker: import maps do not reach it
      } else {
        assert.ok(spec in map, `${file}: "${spec}" is in the page's import map`);
      }
    }
  }
  for (const spec of ["rgeofield", "rgeofield/leaflet", "rgeofield/sources", "rgeofield/controls", "leaflet", "/pkg/rgeofield.js"]) assert.ok(seen.has(spec), `the demo imports ${spec}`);
});
