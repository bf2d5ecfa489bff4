// The npm package itself: what the tarball holds, its package.json, and which build each
// `exports` condition resolves to.
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { installPackage, nodeEval, ROOT, sh } from "./helpers.mjs";

let project;
let installed; // the installed package.json

before(async () => {
  project = await installPackage();
  installed = JSON.parse(await readFile(join(project.dir, "node_modules/rgeofield/package.json"), "utf8"));
});
after(() => project?.cleanup());

test("the tarball holds exactly the two builds, the wasm, the types, the map layers and their core, the tile pool, the controls, sources and timezones modules, the CLI and the README", () => {
  const files = project.packed.files.map((f) => f.path).sort();
  assert.deepEqual(files, [
    "README.md",
    "circles.js",
    "cli/args.js",
    "cli/check.js",
    "cli/load.js",
    "cli/main.js",
    "cli/plan.js",
    "cli/pmtiles.js",
    "cli/png.js",
    "cli/progress.js",
    "cli/render.js",
    "cli/tile-grid.js",
    "cli/tile-pool.js",
    "cli/tile-render.js",
    "cli/tile-worker.js",
    "cli/tiles.js",
    "cli/validate.js",
    "controls-leaflet.js",
    "controls-maplibre.js",
    "controls-openlayers.js",
    "controls.d.ts",
    "controls.js",
    "draw-queue.js",
    "http.js",
    "layer-core-answers.js",
    "layer-core-ops.js",
    "layer-core-workers.js",
    "layer-core.d.ts",
    "layer-core.js",
    "layer-events.js",
    "leaflet.d.ts",
    "leaflet.js",
    "live-batch.js",
    "live-units.js",
    "maplibre.d.ts",
    "maplibre.js",
    "node/index.d.ts",
    "node/index.js",
    "node/rgeofield.d.ts",
    "node/rgeofield.js",
    "ogc-features.js",
    "openlayers.d.ts",
    "openlayers.js",
    "package.json",
    "pool-worker.js",
    "pool.d.ts",
    "pool.js",
    "renderer.js",
    "rgeofield.d.ts",
    "rgeofield.js",
    "rgeofield_bg.wasm",
    "sources.d.ts",
    "sources.js",
    "tile-image.js",
    "tile-scheduler.js",
    "timezones.d.ts",
    "timezones.js",
  ]);
});

test("package.json: name, the crate's version, ESM, optional peers (leaflet, maplibre-gl, ol), no dependencies", async () => {
  const cargo = await readFile(join(ROOT, "Cargo.toml"), "utf8");
  const version = cargo.match(/^\[package\][^[]*?^version\s*=\s*"([^"]+)"/m)?.[1];
  assert.equal(installed.name, "rgeofield");
  assert.equal(installed.version, version);
  assert.equal(installed.type, "module");
  assert.equal(installed.dependencies, undefined);
  assert.match(installed.peerDependencies.leaflet, /^\^1\.9/);
  assert.equal(installed.peerDependenciesMeta.leaflet.optional, true);
  assert.match(installed.peerDependencies["maplibre-gl"], /^\^5\./);
  assert.match(installed.peerDependencies.ol, /^\^10\./);
  assert.equal(installed.peerDependenciesMeta["maplibre-gl"].optional, true);
  assert.equal(installed.peerDependenciesMeta.ol.optional, true);
});

test("exports: browser comes before node, so --conditions=browser wins in Node too", () => {
  const dot = installed.exports["."];
  assert.deepEqual(Object.keys(dot), ["browser", "node", "default"]);
  for (const condition of Object.values(dot)) {
    assert.equal(Object.keys(condition)[0], "types", "types must come first in each condition");
  }
});

test("the bin: `npx rgeofield` in the installed project runs the CLI", async () => {
  assert.deepEqual(installed.bin, { rgeofield: "./cli/main.js" });
  const { stdout } = await sh("npx", ["--offline", "--no-install", "rgeofield", "--help"], { cwd: project.dir });
  assert.match(stdout, /^Usage: rgeofield COMMAND/);
  const { stdout: validated } = await sh("npx", ["--offline", "--no-install", "rgeofield", "validate", join(ROOT, "www/data/lafayette.rgeojson")], { cwd: project.dir });
  assert.match(validated, /lafayette\.rgeojson: \d+ units loaded, 0 errors, 0 warnings/);
});

test("Node resolves the Node build", async () => {
  const url = await nodeEval(project.dir, 'console.log(import.meta.resolve("rgeofield"))');
  assert.match(url, /node_modules\/rgeofield\/node\/index\.js$/);
});

test("the browser condition resolves the web build", async () => {
  const url = await nodeEval(project.dir, 'console.log(import.meta.resolve("rgeofield"))', ["--conditions=browser"]);
  assert.match(url, /node_modules\/rgeofield\/rgeofield\.js$/);
});

test("the web build works once initialised with the wasm bytes", async () => {
  const out = await nodeEval(
    project.dir,
    `import { readFileSync } from "node:fs";
     import init, { initSync, Field } from "rgeofield";
     let before;
     try { Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0] }); before = "no error"; }
     catch (e) { before = "threw"; }
     const wasm = new URL(import.meta.resolve("rgeofield/rgeofield_bg.wasm"));
     initSync({ module: readFileSync(wasm) });
     const f = Field.fromRGeoJSON({ type: "Point", coordinates: [3, 4], repulsion: [[25, 0], [0, 25]] },
                                  { coordinates: "planar" });
     console.log(JSON.stringify({ before, init: typeof init, centre: f.valueAt(3, 4), away: f.valueAt(8, 4) }));`,
    ["--conditions=browser"],
  );
  const r = JSON.parse(out);
  assert.equal(r.init, "function");
  assert.equal(r.before, "threw", "the web build must not work before init");
  assert.equal(r.centre, 1);
  assert.ok(Math.abs(r.away - Math.exp(-1)) < 1e-12);
});

test("both type declarations declare Field.fromRGeoJSON; the web one declares init", async () => {
  const pkg = join(project.dir, "node_modules/rgeofield");
  const web = await readFile(join(pkg, "rgeofield.d.ts"), "utf8");
  const node = await readFile(join(pkg, "node/rgeofield.d.ts"), "utf8");
  const nodeIndex = await readFile(join(pkg, "node/index.d.ts"), "utf8");
  for (const dts of [web, node]) assert.match(dts, /static fromRGeoJSON\(/);
  assert.match(web, /export default function __wbg_init/);
  assert.match(nodeIndex, /export default function init/);
});
