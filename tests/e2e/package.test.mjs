// The packed package's two extra entry points, as a consumer resolves them: rgeofield/leaflet
// and rgeofield/sources (with their types), and sources working in Node.
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { installPackage, nodeEval } from "../js/helpers.mjs";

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
    `import { parseSearch, mergeDocuments, LAR_COLLECTIONS } from "rgeofield/sources";
     console.log(JSON.stringify([parseSearch("40.4,-86.9,500"), LAR_COLLECTIONS.length, mergeDocuments([{ dbs: { A: [1] } }, { dbs: { A: [1] } }])]));`,
  );
  assert.deepEqual(JSON.parse(out), [{ kind: "circle", lat: 40.4, lon: -86.9, radius: 500 }, 5, { dbs: { A: [1] } }]);
});

test("rgeofield/leaflet imports only leaflet and the package's own modules", async () => {
  const source = await readFile(join(project.dir, "node_modules/rgeofield/leaflet.js"), "utf8");
  const imports = [...source.matchAll(/^import .* from "([^"]+)";$/gm)].map((m) => m[1]);
  assert.deepEqual(imports, ["leaflet", "./rgeofield.js", "./sources.js"]);
  const types = await readFile(join(project.dir, "node_modules/rgeofield/leaflet.d.ts"), "utf8");
  assert.match(types, /export class FieldLayer extends GridLayer/);
  assert.match(types, /export function fieldLayer\(/);
});
