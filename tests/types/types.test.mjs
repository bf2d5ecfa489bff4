// The package's types from a consumer's side: the packed package installed into a fresh
// project, and a consumer file per entry point type-checked with `tsc --strict` (the Node build
// with module resolution nodenext; the web build and the Leaflet layer as a bundler resolves
// them, condition "browser"; the MapLibre and OpenLayers layers and the controls with the map
// libraries' own types). The consumers' @ts-expect-error lines are misuses the types must
// refuse: were a type `any`, the directive would be unused and tsc would fail.
import assert from "node:assert/strict";
import { cp, mkdir, symlink } from "node:fs/promises";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { installPackage, ROOT, sh } from "../js/helpers.mjs";

const MODULES = join(ROOT, "www", "node_modules");
const TSC = join(MODULES, "typescript", "bin", "tsc");
let project;

before(async () => {
  project = await installPackage();
  await cp(join(ROOT, "tests", "types", "consumers"), join(project.dir, "consumers"), { recursive: true });
  for (const config of ["tsconfig.node.json", "tsconfig.bundler.json", "tsconfig.maps.json"]) {
    await cp(join(ROOT, "tests", "types", config), join(project.dir, config));
  }
  // Leaflet's types, as a consumer of rgeofield/leaflet installs them; MapLibre GL JS and
  // OpenLayers, which carry their own (tsc follows the links: their dependencies resolve beside them).
  await mkdir(join(project.dir, "node_modules", "@types"), { recursive: true });
  for (const name of ["leaflet", "geojson"]) {
    await symlink(join(MODULES, "@types", name), join(project.dir, "node_modules", "@types", name), "dir");
  }
  for (const name of ["maplibre-gl", "ol"]) {
    await symlink(join(MODULES, name), join(project.dir, "node_modules", name), "dir");
  }
});
after(() => project?.cleanup());

async function tsc(config) {
  try {
    await sh(process.execPath, [TSC, "-p", config, "--pretty", "false"], { cwd: project.dir });
    return "";
  } catch (e) {
    return e.stdout || e.message;
  }
}

test("tsc --strict: the Node build, rgeofield/sources and rgeofield/timezones (nodenext)", async () => {
  assert.equal(await tsc("tsconfig.node.json"), "");
});

test("tsc --strict: the web build and rgeofield/leaflet as a bundler resolves them", async () => {
  assert.equal(await tsc("tsconfig.bundler.json"), "");
});

test("tsc --strict: rgeofield/maplibre, rgeofield/openlayers and rgeofield/controls with their map libraries", async () => {
  assert.equal(await tsc("tsconfig.maps.json"), "");
});
