// The packed package through publint (package.json against what the tarball holds) and
// @arethetypeswrong/cli (every entry point's types resolve as Node and bundlers resolve its
// JavaScript). The package is ESM only (Node ≥ 20.3; CommonJS callers use import()), so attw runs
// with its esm-only profile; rgeofield_bg.wasm is an asset fetched by URL, not a module, and has
// no types to resolve.
import assert from "node:assert/strict";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { installPackage, ROOT, sh } from "../js/helpers.mjs";

const MODULES = join(ROOT, "www", "node_modules");
let project;

before(async () => {
  project = await installPackage();
});
after(() => project?.cleanup());

test("publint --strict: nothing to report", async () => {
  const { stdout } = await sh(process.execPath, [join(MODULES, "publint", "src", "cli.js"), "run", project.tarball, "--strict"]);
  assert.match(stdout, /All good!/);
});

test("attw: every entry point's types resolve in Node (ESM) and bundlers", async () => {
  const attw = join(MODULES, "@arethetypeswrong", "cli", "dist", "index.js");
  const args = [attw, project.tarball, "--profile", "esm-only", "--exclude-entrypoints", "./rgeofield_bg.wasm", "--format", "json"];
  let stdout;
  try {
    ({ stdout } = await sh(process.execPath, args));
  } catch (e) {
    assert.fail(`attw found problems:\n${e.stdout}`);
  }
  const { analysis, problems } = JSON.parse(stdout);
  const entrypoints = Object.keys(analysis.entrypoints);
  for (const entry of [".", "./leaflet", "./sources", "./timezones"]) assert.ok(entrypoints.includes(entry), entry);
  // What the esm-only profile leaves out: require() of an ESM package, reported and ignored.
  const left = Object.values(problems).flat().filter((p) => !(p.kind === "CJSResolvesToESM" && p.resolutionKind === "node16-cjs"));
  assert.deepEqual(left, []);
});
