// The demo's dev server (www/dev-server.mjs): what it serves, with which MIME types, and that it
// stays inside its folders. Needs pkg/ (scripts/build.sh).
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { request } from "node:http";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { startServer } from "../../www/dev-server.mjs";
import { ROOT } from "./helpers.mjs";

let server;
let base;

before(async () => {
  ({ server, url: base } = await startServer({ port: 0 }));
});
after(() => new Promise((done) => server.close(done)));

/** GET (or another method) with the path sent exactly as written, without URL normalisation. */
function get(path, method = "GET") {
  return new Promise((resolve, reject) => {
    const req = request(new URL(base), { path, method }, (res) => {
      const chunks = [];
      res.on("data", (c) => chunks.push(c));
      res.on("end", () => resolve({ status: res.statusCode, type: res.headers["content-type"], body: Buffer.concat(chunks) }));
    });
    req.on("error", reject);
    req.end();
  });
}

test("binds 127.0.0.1 only", () => {
  assert.equal(server.address().address, "127.0.0.1");
});

test("serves the page, its module and the demo data", async () => {
  const page = await get("/");
  assert.equal(page.status, 200);
  assert.match(page.type, /^text\/html/);
  assert.match(page.body.toString(), /<script type="module" src="main.js">/);
  assert.match((await get("/main.js")).type, /^text\/javascript/);
  const data = await get("/data/demo.rgeojson");
  assert.equal(data.status, 200);
  assert.match(data.type, /^application\/geo\+json/);
  JSON.parse(data.body.toString());
});

test("serves the web build under /pkg/, the wasm as application/wasm", async () => {
  const wasm = await get("/pkg/rgeofield_bg.wasm");
  assert.equal(wasm.status, 200);
  assert.equal(wasm.type, "application/wasm");
  assert.deepEqual(wasm.body, await readFile(join(ROOT, "pkg/rgeofield_bg.wasm")));
  assert.match((await get("/pkg/rgeofield.js")).type, /^text\/javascript/);
  const head = await get("/pkg/rgeofield_bg.wasm", "HEAD");
  assert.equal(head.status, 200);
  assert.equal(head.body.length, 0);
});

test("stays inside its folders", async () => {
  for (const path of ["/..%2fCargo.toml", "/pkg/..%2f..%2fCargo.toml", "/pkg/%2e%2e%2fCargo.toml"]) {
    assert.equal((await get(path)).status, 403, path);
  }
  assert.equal((await get("/%00")).status, 400);
  assert.equal((await get("/no/such/file.js")).status, 404);
  assert.equal((await get("/", "POST")).status, 405);
});

test("the demo data loads with the Node build", async () => {
  const { Field } = await import(new URL("../../pkg/node/index.js", import.meta.url).href);
  const field = Field.fromRGeoJSON(await readFile(join(ROOT, "www/data/demo.rgeojson"), "utf8"));
  assert.ok(field.unitCount > 0);
  assert.equal(field.coordinates, "lonlat");
  field.free();
});
