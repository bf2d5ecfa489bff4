// The demo's dev server (www/dev-server.mjs): what it serves, with which MIME types and which
// Content-Security-Policy, and that it stays inside its folders. Needs pkg/ (scripts/build.sh).
import assert from "node:assert/strict";
import { createHash } from "node:crypto";
import { readFile } from "node:fs/promises";
import { request } from "node:http";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { contentSecurityPolicy, startServer } from "../../www/dev-server.mjs";
import { ROOT } from "./helpers.mjs";

let server;
let base;
let policy;

before(async () => {
  ({ server, url: base, policy } = await startServer({ port: 0 }));
});
after(() => new Promise((done) => server.close(done)));

/** GET (or another method) with the path sent exactly as written, without URL normalisation. */
function get(path, method = "GET") {
  return new Promise((resolve, reject) => {
    const req = request(new URL(base), { path, method }, (res) => {
      const chunks = [];
      res.on("data", (c) => chunks.push(c));
      res.on("end", () => resolve({ status: res.statusCode, type: res.headers["content-type"], headers: res.headers, body: Buffer.concat(chunks) }));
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

/** The directives of a policy: name → [sources]. */
const directives = (text) => Object.fromEntries(text.split(";").map((d) => d.trim().split(/\s+/)).map(([name, ...sources]) => [name, sources]));

test("every answer carries the Content-Security-Policy and nosniff: the page, its modules, the worker, the wasm, the API, errors", async () => {
  for (const path of ["/", "/main.js", "/app/route-worker.js", "/style.css", "/pkg/rgeofield.js", "/pkg/rgeofield_bg.wasm", "/vendor/leaflet/leaflet.css", "/locs/40.4,-86.9,100/0", "/config.json", "/no/such/file.js"]) {
    const { headers } = await get(path);
    assert.equal(headers["content-security-policy"], policy, path);
    assert.equal(headers["x-content-type-options"], "nosniff", path);
  }
});

test("the policy: no eval or inline code but the page's import map (by its hash); WebAssembly; files from this server", async () => {
  const d = directives(policy);
  assert.doesNotMatch(policy, /'unsafe-eval'|'unsafe-inline'|'unsafe-hashes'|(?<!:)\*(?!\.)/, "no unsafe sources, no wildcard but ports and subdomains");
  assert.deepEqual(d["default-src"], ["'self'"]);
  assert.deepEqual(d["style-src"], ["'self'"]);
  assert.deepEqual(d["worker-src"], ["'self'"]);
  assert.deepEqual(d["object-src"], ["'none'"]);
  assert.deepEqual(d["base-uri"], ["'none'"]);
  assert.deepEqual(d["frame-ancestors"], ["'none'"]);
  // The one inline script is the import map; its hash is in script-src, nothing else inline.
  const html = await readFile(join(ROOT, "www/index.html"), "utf8");
  const inline = [...html.matchAll(/<script(?![^>]*\bsrc=)[^>]*>([\s\S]*?)<\/script>/g)].map((m) => m[1]);
  assert.equal(inline.length, 1);
  assert.match(inline[0], /"imports"/);
  const hash = `'sha256-${createHash("sha256").update(inline[0]).digest("base64")}'`;
  assert.deepEqual(d["script-src"], ["'self'", "'wasm-unsafe-eval'", hash]);
  // No style="" attributes or <style> elements in the page for the policy to block.
  assert.doesNotMatch(html, /\sstyle\s*=|<style\b/i);
  // Images: the default base map's origin (OpenStreetMap), data: (the favicon), loopback servers.
  assert.deepEqual(d["img-src"], ["'self'", "data:", "blob:", "http://127.0.0.1:*", "http://localhost:*", "https://tile.openstreetmap.org"]);
  assert.deepEqual(d["connect-src"], ["'self'", "http://127.0.0.1:*", "http://localhost:*"]);
});

test("the policy follows --tiles and --connect", async () => {
  const none = directives(await contentSecurityPolicy({ tiles: "none" }));
  assert.ok(!none["img-src"].some((s) => s.startsWith("https:")), "tiles=none: no tile origin");
  const own = directives(await contentSecurityPolicy({ tiles: "https://{s}.tiles.example:8443/{z}/{x}/{y}.png", connect: ["https://lar.example/api/"] }));
  assert.equal(own["img-src"].at(-1), "https://*.tiles.example:8443");
  assert.equal(own["connect-src"].at(-1), "https://lar.example");
  const relative = directives(await contentSecurityPolicy({ tiles: "/tiles/{z}/{x}/{y}.png" }));
  assert.equal(relative["img-src"].at(-1), "http://localhost:*", "this server's own tiles need no extra source");
});
