// The data-source client (www/package/sources.js, shipped as rgeofield/sources) against the dev
// server's LAR backend on loopback: the three endpoints, errors of every kind (with the fault
// switch: 500, cut-off JSON, no answer, the backend down, a partial and a huge answer), the size
// limit, the area cache, reloading, aborting, merging sources; and the dev server's command line.
import assert from "node:assert/strict";
import { execFile, spawn } from "node:child_process";
import { createServer } from "node:net";
import { promisify } from "node:util";
import { after, before, beforeEach, describe, test } from "node:test";
import { HUGE_FEATURES, PARTIAL_FAULTS } from "../../www/server/faults.mjs";
import {
  AreaLoader,
  DEFAULT_MAX_BYTES,
  formatBytes,
  haversine,
  larBackend,
  LAR_COLLECTIONS,
  parseSearch,
  rgeojsonSource,
  SourceError,
} from "../../www/package/sources.js";
import { startDevServer } from "./browser.mjs";
import { failure } from "./failure.mjs";

let dev;
const HOSPITALS = 2;
const ALL = [0, 1, 2, 3, 4, 5, 6, 7, 8];
const PURDUE = { lat: 40.4237, lon: -86.9212 };

before(async () => {
  dev = await startDevServer({ faults: true });
});
after(() => dev.close());
beforeEach(() => fault("none"));

async function fault(mode, extra = "") {
  const response = await fetch(`${dev.url}__fault?mode=${mode}${extra}`, { method: "POST" });
  assert.equal(response.status, 200, await response.text());
}

/** A fetch that counts the requests going through it. */
function countingFetch() {
  const urls = [];
  const f = (url, init) => {
    urls.push(String(url));
    return fetch(url, init);
  };
  return Object.assign(f, { urls });
}

/**
 * The features of a loader's documents by collection (the texts parsed here, for the test's
 * eyes; the core merges them), each feature once per collection as the core counts them.
 */
function collectionsOf(loader) {
  const dbs = {};
  const seen = new Set();
  for (const { text, collection } of loader.documents) {
    const value = JSON.parse(text);
    const entries = value.dbs && !value.type ? Object.entries(value.dbs) : [[collection, value.features ?? [value]]];
    for (const [name, features] of entries) {
      dbs[name] ??= [];
      for (const f of features) {
        const key = `${name} ${JSON.stringify(f)}`;
        if (!seen.has(key)) dbs[name].push(f);
        seen.add(key);
      }
    }
  }
  return dbs;
}

describe("LarBackend against the dev server", () => {
  test("GET /locs: the LAR-backend shape, the requested collections only, in id order", async () => {
    const backend = larBackend(dev.url, { dbs: [2, 0] });
    const body = await backend.locations({ ...PURDUE, radius: 5000 });
    assert.deepEqual(body.search, { longitude: -86.9212, latitude: 40.4237, radius: 5000 });
    assert.deepEqual(Object.keys(body.dbs), ["AVIATIONFACILITIES", "HOSPITALS"]);
    assert.ok(body.dbs.AVIATIONFACILITIES.length >= 2, "KLAF's runways are within 5 km of Purdue");
    for (const entry of body.dbs.HOSPITALS) {
      assert.equal(entry.type, undefined, "entries are features without type, as the prototype's");
      assert.equal(typeof entry.properties.name, "string");
      assert.ok(entry.geometry.repulsion, "the dataset gives every geometry its repulsion");
    }
  });

  test("the radius filter is haversine metres: every point returned is inside, every point left out is outside", async () => {
    const backend = larBackend(dev.url, { dbs: ALL });
    const all = await backend.locations({ ...PURDUE, radius: 200000 });
    const near = await backend.locations({ ...PURDUE, radius: 3000 });
    const points = (doc) =>
      Object.values(doc.dbs).flat().filter((f) => f.geometry.type === "Point").map((f) => f.properties.name);
    const inside = new Set(points(near));
    let checked = 0;
    for (const f of Object.values(all.dbs).flat()) {
      if (f.geometry.type !== "Point") continue;
      const [lon, lat] = f.geometry.coordinates;
      const d = haversine(PURDUE.lat, PURDUE.lon, lat, lon);
      assert.equal(inside.has(f.properties.name), d <= 3000, `${f.properties.name} at ${d.toFixed(0)} m`);
      checked += 1;
    }
    assert.ok(checked > 20 && inside.size > 2 && inside.size < checked);
  });

  test("any part of a geometry within the radius counts: I-65 between its vertices, a campus polygon from inside", async () => {
    const backend = larBackend(dev.url, { dbs: [5, 8] });
    // 400 m east of the middle of I-65's segment (-86.859, 40.494)–(-86.845, 40.435); its
    // vertices are more than 3 km away.
    const mid = { lat: 40.4645, lon: -86.852 + 400 / 84800 };
    const reached = await backend.locations({ ...mid, radius: 500 });
    assert.equal(reached.dbs.MAJORROADS.length, 1);
    const missed = await backend.locations({ ...mid, radius: 250 });
    assert.equal(missed.dbs.MAJORROADS.length, 0);
    const union = await backend.locations({ lat: 40.4247, lon: -86.911, radius: 1 });
    assert.deepEqual(union.dbs.CAMPUSBUILDINGS.map((f) => f.properties.name), ["Purdue Memorial Union"]);
  });

  test("GET /adds geocodes offline (case, punctuation and a state suffix do not matter)", async () => {
    const backend = larBackend(dev.url, { dbs: [HOSPITALS] });
    const body = await backend.address("Purdue University, West Lafayette, IN 47907".replace(", West Lafayette", ""));
    assert.deepEqual(body.search, { longitude: -86.9212, latitude: 40.4237, radius: 2500 });
    const lafayette = await backend.address("lafayette, indiana");
    assert.ok(lafayette.dbs.HOSPITALS.some((f) => f.properties.name === "Franciscan Health Lafayette Central"));
  });

  test("an address the geocoder does not know is a 404 with a clear message", async () => {
    const e = await failure(larBackend(dev.url).address("Atlantis"));
    assert.ok(e instanceof SourceError);
    assert.equal(e.kind, "http");
    assert.equal(e.status, 404);
    assert.match(e.message, /cannot geocode "Atlantis".*"purdue university"/);
  });

  test("GET /test answers and geocodes", async () => {
    const body = await larBackend(dev.url).test("West Lafayette");
    assert.equal(body.message, "It works!");
    assert.equal(body.search.radius, 4000);
  });

  test("bad requests are 400s whose message reaches the caller", async () => {
    const e = await failure(larBackend(dev.url, { dbs: [42] }).locations({ ...PURDUE, radius: 100 }));
    assert.equal(e.status, 400);
    assert.match(e.message, /unknown collection id 42; ids: 0 AVIATIONFACILITIES/);
    const raw = await fetch(`${dev.url}locs/40.4,-86.9/0`);
    assert.equal(raw.status, 400);
    assert.match((await raw.json()).error, /three numbers/);
    assert.equal((await fetch(`${dev.url}locs/40.4,-86.9,100/0`, { method: "POST" })).status, 405);
  });

  test("the client checks its arguments before any request", () => {
    assert.throws(() => larBackend(dev.url, { dbs: [] }), /non-empty array/);
    assert.throws(() => larBackend(dev.url).locations({ lat: 95, lon: 0, radius: 1 }), /latitude 95/);
    assert.throws(() => larBackend(dev.url).locations({ lat: 0, lon: 0, radius: 0 }), /radius 0/);
  });

  test("LAR_COLLECTIONS is the backend's id order", async () => {
    const body = await larBackend(dev.url).locations({ ...PURDUE, radius: 10 });
    assert.deepEqual(Object.keys(body.dbs), [...LAR_COLLECTIONS]);
  });
});

describe("failures become SourceErrors of the right kind", () => {
  const circle = { ...PURDUE, radius: 1000 };

  test("HTTP 500", async () => {
    await fault("500");
    const e = await failure(larBackend(dev.url).locations(circle));
    assert.equal(e.kind, "http");
    assert.equal(e.status, 500);
    assert.match(e.message, /HTTP 500 Internal Server Error: injected fault/);
  });

  test("invalid JSON", async () => {
    await fault("invalid-json");
    const e = await failure(larBackend(dev.url).locations(circle));
    assert.equal(e.kind, "json");
    assert.match(e.message, /not valid JSON/);
  });

  test("no answer in time", async () => {
    await fault("timeout");
    const started = Date.now();
    const e = await failure(larBackend(dev.url, { timeout: 300 }).locations(circle));
    assert.equal(e.kind, "timeout");
    assert.match(e.message, /no answer within 0.3 s/);
    assert.ok(Date.now() - started < 5000);
  });

  test("nobody listening", async () => {
    const closed = await startDevServer();
    await closed.close();
    const e = await failure(larBackend(closed.url).locations(circle));
    assert.equal(e.kind, "network");
  });

  test("JSON of the wrong shape", async () => {
    const e = await failure(larBackend(dev.url, { fetch: async () => new Response('{"dbs": [1]}') }).locations(circle));
    assert.equal(e.kind, "json");
    assert.match(e.message, /expected \{"search"/);
  });

  test("the caller's abort is an AbortError, not a SourceError", async () => {
    await fault("timeout");
    const controller = new AbortController();
    const pending = larBackend(dev.url).locations(circle, { signal: controller.signal });
    setTimeout(() => controller.abort(), 50);
    const e = await failure(pending);
    assert.equal(e.name, "AbortError");
  });

  test("the backend down: the connection is closed without an answer", async () => {
    await fault("drop");
    const e = await failure(larBackend(dev.url).locations(circle));
    assert.ok(e instanceof SourceError);
    assert.equal(e.kind, "network");
    assert.match(e.message, /cannot reach the server/);
  });

  test("an answer over maxBytes is refused while it streams in: nothing much past the limit is read", async () => {
    await fault("huge", "&features=100000"); // about 13 MiB, chunked, no Content-Length
    let read = 0;
    const counting = async (url, init) => {
      const response = await fetch(url, init);
      const counter = new TransformStream({
        transform(chunk, out) {
          read += chunk.byteLength;
          out.enqueue(chunk);
        },
      });
      return new Response(response.body.pipeThrough(counter), { status: response.status, headers: response.headers });
    };
    const e = await failure(larBackend(dev.url, { maxBytes: 2 ** 20, fetch: counting }).locations(circle));
    assert.equal(e.kind, "size");
    assert.match(e.message, /: the answer is over the limit of 1 MiB \(maxBytes\): 1(\.\d)? MiB had arrived when reading stopped; nothing of it was loaded$/);
    assert.ok(read < 1.5 * 2 ** 20, `${read} bytes were read of an answer of about 13 MiB`);
  });

  test("the default limit is 32 MiB: the default huge answer (about 39 MiB) is refused", async () => {
    assert.equal(DEFAULT_MAX_BYTES, 32 * 2 ** 20);
    await fault("huge");
    const e = await failure(larBackend(dev.url).locations(circle));
    assert.equal(e.kind, "size");
    assert.match(e.message, /over the limit of 32 MiB \(maxBytes\)/);
  });

  test("a declared Content-Length over the limit is refused before reading", async () => {
    const e = await failure(larBackend(dev.url, { maxBytes: 100 }).locations(circle));
    assert.equal(e.kind, "size");
    assert.match(e.message, /: the answer is \d+ B \(Content-Length\), over the limit of 100 B \(maxBytes\); nothing of it was loaded$/);
  });

  test("a huge answer under the limit loads whole", async () => {
    await fault("huge", "&features=20000");
    const body = await larBackend(dev.url, { dbs: [0, 2] }).locations(circle);
    assert.ok(HUGE_FEATURES > 20000);
    assert.equal(body.dbs.AVIATIONFACILITIES.filter((f) => /^synthetic \d+$/.test(f.properties.name)).length, 20000);
    assert.ok(Array.isArray(body.dbs.HOSPITALS));
  });

  test("maxBytes must be a positive number", () => {
    assert.throws(() => larBackend(dev.url, { maxBytes: 0 }), /maxBytes must be a positive number of bytes/);
    assert.throws(() => rgeojsonSource(`${dev.url}data/demo.rgeojson`, { maxBytes: "32MB" }), /maxBytes must be a positive number of bytes/);
    assert.equal(larBackend(dev.url, { maxBytes: Infinity }).maxBytes, Infinity);
    assert.deepEqual([97, 2048, 1.5 * 2 ** 20, 32 * 2 ** 20].map(formatBytes), ["97 B", "2 KiB", "1.5 MiB", "32 MiB"]);
  });

  test("a partial answer: valid, with bad features mixed in; the field rejects exactly those, with their reasons", async () => {
    await fault("partial");
    const backend = larBackend(dev.url, { dbs: ALL });
    const body = await backend.locations({ ...PURDUE, radius: 5000 });
    await fault("none");
    const clean = await backend.locations({ ...PURDUE, radius: 5000 });
    const names = Object.keys(body.dbs);
    const { Field } = await import("../../pkg/node/index.js");
    const field = Field.fromRGeoJSON(body);
    try {
      assert.equal(field.issues.length, PARTIAL_FAULTS.length);
      PARTIAL_FAULTS.forEach(({ reason }, i) => {
        const issue = field.issues.find((x) => x.path.startsWith(`dbs.${names[i]}[`));
        assert.match(issue.message, reason, names[i]);
        assert.equal(body.dbs[names[i]].length, clean.dbs[names[i]].length + 1);
      });
      for (const { name, loaded, rejected } of field.collections) {
        assert.equal(loaded + rejected, body.dbs[name].length, `${name}: loaded + rejected = received`);
        assert.equal(loaded, clean.dbs[name].length, `${name}: every good feature loads`);
      }
    } finally {
      field.free();
    }
  });

  test("the fault switch checks its parameters", async () => {
    for (const query of ["mode=flood", "mode=huge&features=-1", "mode=500&count=1.5", "mode=slow&delay=x"]) {
      assert.equal((await fetch(`${dev.url}__fault?${query}`, { method: "POST" })).status, 400, query);
    }
  });

  test("the fault switch counts down", async () => {
    await fault("500", "&count=1");
    const backend = larBackend(dev.url);
    assert.equal((await failure(backend.locations(circle))).status, 500);
    assert.ok((await backend.locations(circle)).dbs);
  });
});

describe("AreaLoader", () => {
  /** Collects a loader's events as [type, detail]. */
  function record(loader) {
    const events = [];
    for (const type of ["loading", "data", "error", "idle"]) {
      loader.addEventListener(type, (e) => events.push([type, e.detail]));
    }
    return events;
  }

  test("loads a view, then answers views inside the fetched circle from its cache", async () => {
    const f = countingFetch();
    const loader = new AreaLoader([larBackend(dev.url, { dbs: ALL, fetch: f })], { margin: 1000, padding: 0.5 });
    const events = record(loader);
    await loader.load({ ...PURDUE, radius: 2000 });
    assert.deepEqual(events.map(([t]) => t), ["loading", "data", "idle"]);
    assert.equal(f.urls.length, 1);
    assert.match(f.urls[0], /\/locs\/40\.423700,-86\.921200,4500\/0,1,2,3,4,5,6,7,8$/, "(2000 + 1000) · 1.5 m");
    assert.ok(collectionsOf(loader).HOSPITALS.length > 0);
    // 1 km away and smaller: inside the 4.5 km circle.
    await loader.load({ lat: PURDUE.lat + 0.009, lon: PURDUE.lon, radius: 1000 });
    assert.equal(f.urls.length, 1, "no request for a cached area");
    assert.equal(events.length, 3, "and no event");
    // 20 km away: a new request; the merged document keeps both areas.
    const before = Object.values(collectionsOf(loader)).flat().length;
    await loader.load({ lat: PURDUE.lat + 0.18, lon: PURDUE.lon, radius: 2000 });
    assert.equal(f.urls.length, 2);
    assert.ok(Object.values(collectionsOf(loader)).flat().length >= before);
  });

  test("request() is debounced: a burst of view changes makes one request", async () => {
    const f = countingFetch();
    const loader = new AreaLoader([larBackend(dev.url, { fetch: f })], { debounce: 50 });
    const idle = new Promise((done) => loader.addEventListener("idle", done, { once: true }));
    for (let i = 0; i < 10; i++) loader.request({ lat: PURDUE.lat, lon: PURDUE.lon + i * 0.01, radius: 1000 });
    await idle;
    assert.equal(f.urls.length, 1);
    assert.match(f.urls[0], /-86\.831200/, "the last view of the burst");
  });

  test("a new load aborts the one in flight; only the new one delivers data", async () => {
    await fault("slow", "&delay=400&count=1");
    const loader = new AreaLoader([larBackend(dev.url)]);
    const events = record(loader);
    const first = loader.load({ lat: 40.0, lon: -86.0, radius: 1000 });
    await new Promise((done) => setTimeout(done, 50));
    const second = loader.load({ ...PURDUE, radius: 1000 });
    await Promise.all([first, second]);
    const idles = events.filter(([t]) => t === "idle").map(([, d]) => d.aborted);
    assert.deepEqual(idles.sort(), [false, true]);
    assert.equal(events.filter(([t]) => t === "data").length, 1);
    assert.equal(collectionsOf(loader).HOSPITALS.length > 0, true);
  });

  test("a failed load reports the error and keeps the last good document", async () => {
    const loader = new AreaLoader([larBackend(dev.url)]);
    const events = record(loader);
    await loader.load({ ...PURDUE, radius: 1000 });
    const good = loader.documents;
    await fault("500");
    await loader.load({ lat: 41.0, lon: -87.0, radius: 1000 });
    const [, detail] = events.find(([t]) => t === "error");
    assert.equal(detail.errors[0].status, 500);
    assert.equal(loader.documents, good);
    assert.equal(loader.loading, false);
  });

  test("merges a plain RGeoJSON file with the backend, fetching the file once", async () => {
    const f = countingFetch();
    const file = rgeojsonSource(`${dev.url}data/demo.rgeojson`, { collection: "TEMPORARY", fetch: f });
    const loader = new AreaLoader([larBackend(dev.url, { fetch: f }), file]);
    await loader.load({ ...PURDUE, radius: 1000 });
    await loader.load({ lat: 41.0, lon: -87.0, radius: 1000 });
    assert.equal(f.urls.filter((u) => u.endsWith("demo.rgeojson")).length, 1);
    assert.equal(collectionsOf(loader).TEMPORARY.length, 6);
    assert.ok(collectionsOf(loader).HOSPITALS);
  });

  test("search(): coordinates are a circle; an address asks the backend and caches its answer", async () => {
    const f = countingFetch();
    const loader = new AreaLoader([larBackend(dev.url, { fetch: f })], { margin: 0 });
    assert.deepEqual(await loader.search("40.5, -86.9, 1200"), { lat: 40.5, lon: -86.9, radius: 1200 });
    assert.equal(f.urls.length, 0);
    const circle = await loader.search("Ross-Ade Stadium");
    assert.deepEqual(circle, { lat: 40.4353, lon: -86.9177, radius: 1000 });
    assert.ok(collectionsOf(loader).EVENTVENUES === undefined, "the default dbs are 0–4");
    assert.ok(collectionsOf(loader).HOSPITALS);
    await loader.load({ ...circle, radius: 100 });
    assert.equal(f.urls.length, 1, "the /adds answer covers the area");
    await assert.rejects(loader.search("Atlantis"), /cannot geocode/);
  });

  test("reload() asks again for the view, forgetting what is cached around it; a failed reload keeps the document", async () => {
    const f = countingFetch();
    const file = rgeojsonSource(`${dev.url}data/demo.rgeojson`, { collection: "TEMPORARY", fetch: f });
    const loader = new AreaLoader([larBackend(dev.url, { fetch: f }), file]);
    const locs = () => f.urls.filter((u) => u.includes("/locs/")).length;
    await loader.load({ ...PURDUE, radius: 1000 });
    await loader.load({ ...PURDUE, radius: 1000 });
    assert.equal(locs(), 1, "the second load is answered from the cache");
    const good = loader.documents;

    await fault("500");
    const events = record(loader);
    await loader.reload();
    assert.equal(locs(), 2, "reload asked again");
    assert.equal(events.find(([t]) => t === "error")[1].errors[0].status, 500);
    assert.equal(loader.documents, good, "the failed reload kept the document");

    await fault("none");
    await loader.reload();
    assert.equal(locs(), 3);
    assert.notEqual(loader.documents, good);
    assert.deepEqual(loader.documents, good, "the same texts, fetched again");
    assert.equal(f.urls.filter((u) => u.endsWith("demo.rgeojson")).length, 1, "the plain file, cached, is not fetched again");
  });

  test("rejects unknown options", () => {
    assert.throws(() => new AreaLoader([], { debounse: 1 }), /unknown AreaLoader option "debounse"/);
  });
});

describe("helpers", () => {
  test("parseSearch: the prototype's lat,lon,radius, or an address", () => {
    assert.deepEqual(parseSearch(" 40.42,-86.92,5000 "), { kind: "circle", lat: 40.42, lon: -86.92, radius: 5000 });
    assert.deepEqual(parseSearch("40.42, -86.92"), { kind: "circle", lat: 40.42, lon: -86.92, radius: 3000 });
    assert.deepEqual(parseSearch("Lafayette, IN"), { kind: "address", address: "Lafayette, IN" });
    assert.deepEqual(parseSearch("1600 Main St, 5"), { kind: "address", address: "1600 Main St, 5" });
    assert.throws(() => parseSearch("95,0,10"), /latitude 95/);
    assert.throws(() => parseSearch("40,-86,-5"), /radius -5/);
    assert.throws(() => parseSearch("  "), /lat,lon,radius or an address/);
  });

  test("haversine: one degree of latitude is about 111.2 km", () => {
    assert.ok(Math.abs(haversine(40, -86, 41, -86) - 111195) < 5);
  });

  test("the fault switch does not exist unless asked for", async () => {
    const plain = await startDevServer();
    try {
      assert.equal((await fetch(`${plain.url}__fault`)).status, 404);
      assert.notEqual((await fetch(`${plain.url}__fault?mode=500`, { method: "POST" })).status, 200);
      assert.equal((await fetch(`${plain.url}locs/40.4,-86.9,100/0`)).status, 200);
    } finally {
      await plain.close();
    }
  });
});

describe("the dev server's command line (what scripts/demo.sh runs)", () => {
  test("serves on the port given, passes --tiles to the page and its CSP, --connect to the CSP, rejects unknown arguments", async () => {
    const script = new URL("../../www/dev-server.mjs", import.meta.url).pathname;
    const port = await new Promise((done) => {
      const probe = createServer().listen(0, "127.0.0.1", () => {
        const { port: free } = probe.address();
        probe.close(() => done(free));
      });
    });
    const tiles = "https://{s}.tiles.example/{z}/{x}/{y}.png";
    const args = [script, "--port", String(port), "--tiles", tiles, "--connect", "https://lar.example:5000"];
    const child = spawn(process.execPath, args, { stdio: ["ignore", "pipe", "inherit"] });
    try {
      const line = await new Promise((done, fail) => {
        child.stdout.once("data", (d) => done(String(d)));
        child.once("exit", (code) => fail(new Error(`dev-server exited with ${code}`)));
      });
      assert.match(line, new RegExp(`serving http://127\\.0\\.0\\.1:${port}/ .*base map: https://\\{s\\}\\.tiles\\.example/.*may also fetch from https://lar\\.example:5000`));
      const config = await fetch(`http://127.0.0.1:${port}/config.json`);
      assert.deepEqual(await config.json(), { tiles });
      const policy = config.headers.get("content-security-policy");
      assert.match(policy, /img-src [^;]* https:\/\/\*\.tiles\.example(;|$)/);
      assert.match(policy, /connect-src [^;]* https:\/\/lar\.example:5000(;|$)/);
      assert.equal((await fetch(`http://127.0.0.1:${port}/__fault`)).status, 404);
    } finally {
      child.kill("SIGTERM");
    }
    const bad = await promisify(execFile)(process.execPath, [script, "--prot", "1"]).catch((e) => e);
    assert.equal(bad.code, 1);
    assert.match(bad.stderr, /unknown argument "--prot"/);
    const badOrigin = await promisify(execFile)(process.execPath, [script, "--connect", "lar.example"]).catch((e) => e);
    assert.equal(badOrigin.code, 1);
    assert.match(badOrigin.stderr, /--connect: expected origins like https:\/\/backend\.example:5000, found "lar\.example"/);
  });
});
