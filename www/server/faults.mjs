// A test-only fault switch for the LAR-backend routes. The dev server mounts it only when started
// with --faults (or RGEOFIELD_DEV_FAULTS=1); otherwise /__fault does not exist.
//
//   POST /__fault?mode=MODE[&count=N][&delay=MS][&features=N]
//                                     the next N backend requests (default: all, until mode=none)
//                                     fail as MODE says
//   GET  /__fault                     the current setting, as JSON
//
// MODE:
//   none          no fault
//   500           HTTP 500 with a JSON error
//   invalid-json  HTTP 200, a body cut off in the middle (not JSON)
//   timeout       never answers; the connection stays open until the client gives up
//   slow          answers normally after `delay` ms (default 1500)
//   drop          the connection is destroyed without an answer (the backend is down)
//   partial       the real answer with PARTIAL_FAULTS (features the client must reject) mixed in
//   huge          the real answer plus `features` (default 300 000, about 39 MiB) synthetic points
//                 in its first collection, generated while it is sent (chunked, no Content-Length)
import { sendJSON } from "./lar-backend.mjs";

const MODES = ["none", "500", "invalid-json", "timeout", "slow", "drop", "partial", "huge"];

/** Synthetic features of a `huge` answer when `features` is not given. */
export const HUGE_FEATURES = 300000;

/**
 * The bad features of a `partial` answer, each with the reason the client gives (a RegExp); the
 * i-th goes into the (i mod n)-th collection of the answer, in the middle of its features, at the
 * search centre. Their names say what is wrong with them.
 */
export const PARTIAL_FAULTS = [
  {
    reason: /a position has 2 or 3 numbers/,
    feature: () => ({ properties: { name: "injected fault: a Point with one coordinate" }, geometry: { type: "Point", coordinates: [-86.9] } }),
  },
  {
    reason: /unknown geometry type "Hexagon"/,
    feature: ([lon, lat]) => ({ properties: { name: "injected fault: an unknown geometry type" }, geometry: { type: "Hexagon", coordinates: [lon, lat] } }),
  },
  {
    reason: /is not positive definite/,
    feature: ([lon, lat]) => ({
      properties: { name: "injected fault: a repulsion matrix that is not positive definite" },
      geometry: { type: "Point", coordinates: [lon, lat], repulsion: [[40000, 80000], [80000, 40000]] },
    }),
  },
  {
    reason: /repulsion must be symmetric/,
    feature: ([lon, lat]) => ({
      properties: { name: "injected fault: a repulsion matrix that is not symmetric" },
      geometry: { type: "Point", coordinates: [lon, lat], repulsion: [[40000, 1000], [0, 40000]] },
    }),
  },
];

/** `body` (a LAR-backend answer) with PARTIAL_FAULTS mixed into its collections. */
function partialAnswer(body) {
  const names = Object.keys(body.dbs);
  if (names.length === 0) return body;
  const centre = [body.search.longitude, body.search.latitude];
  const dbs = Object.fromEntries(names.map((name) => [name, [...body.dbs[name]]]));
  PARTIAL_FAULTS.forEach(({ feature }, i) => {
    const list = dbs[names[i % names.length]];
    list.splice(Math.floor(list.length / 2), 0, feature(centre));
  });
  return { ...body, dbs };
}

/** The i-th synthetic point of a huge answer: a sunflower spiral filling 2 km around the centre. */
function syntheticFeature(i, n, [lon, lat]) {
  const r = 2000 * Math.sqrt((i + 0.5) / n);
  const a = i * 2.399963229728653; // the golden angle
  const dlat = (r * Math.sin(a)) / 111195;
  const dlon = (r * Math.cos(a)) / (111195 * Math.cos((lat * Math.PI) / 180));
  return `{"properties":{"name":"synthetic ${i}"},"geometry":{"type":"Point","coordinates":[${(lon + dlon).toFixed(6)},${(lat + dlat).toFixed(6)}],"repulsion":[[100,0],[0,100]]}}`;
}

/**
 * Sends `body` with `n` synthetic features appended to its first collection, a chunk at a time
 * (waiting for the socket to drain; stopping when the client goes away).
 */
async function sendHuge(res, body, n) {
  res.writeHead(200, {
    "content-type": "application/json; charset=utf-8",
    "cache-control": "no-store",
    "access-control-allow-origin": "*",
  });
  // Resolves to false once the client has gone away.
  const write = (text) => {
    if (res.destroyed) return false;
    if (res.write(text)) return true;
    return new Promise((done) => {
      const drained = () => finish(true);
      const closed = () => finish(false);
      const finish = (ok) => {
        res.off("drain", drained);
        res.off("close", closed);
        done(ok);
      };
      res.on("drain", drained);
      res.on("close", closed);
    });
  };
  const centre = [body.search.longitude, body.search.latitude];
  const entries = Object.entries(body.dbs);
  let out = `{"search":${JSON.stringify(body.search)},"dbs":{`;
  for (const [k, [name, features]] of entries.entries()) {
    out += `${k ? "," : ""}${JSON.stringify(name)}:[${features.map((f) => JSON.stringify(f)).join(",")}`;
    if (k === 0) {
      for (let i = 0; i < n; i += 2000) {
        const chunk = [];
        for (let j = i; j < Math.min(n, i + 2000); j++) chunk.push(syntheticFeature(j, n, centre));
        out += `${features.length || i ? "," : ""}${chunk.join(",")}`;
        if (!(await write(out))) return;
        out = "";
      }
    }
    out += "]";
  }
  if (await write(`${out}}}`)) res.end();
}

export function faultSwitch() {
  let setting = { mode: "none", count: null, delay: 1500, features: HUGE_FEATURES };

  /** The /__fault route. */
  const control = (req, res) => {
    const query = new URL(req.url, "http://localhost").searchParams;
    if (req.method === "GET") return sendJSON(res, 200, setting);
    if (req.method !== "POST") {
      res.setHeader("allow", "GET, POST");
      return sendJSON(res, 405, { error: "GET shows the fault setting, POST ?mode=… changes it" });
    }
    const mode = query.get("mode") ?? "none";
    const count = query.has("count") ? Number(query.get("count")) : null;
    const delay = query.has("delay") ? Number(query.get("delay")) : 1500;
    const features = query.has("features") ? Number(query.get("features")) : HUGE_FEATURES;
    if (!MODES.includes(mode)) return sendJSON(res, 400, { error: `mode must be one of ${MODES.join(", ")}` });
    if (count !== null && !(Number.isInteger(count) && count >= 0)) return sendJSON(res, 400, { error: "count must be an integer >= 0" });
    if (!(Number.isFinite(delay) && delay >= 0)) return sendJSON(res, 400, { error: "delay must be a number of ms >= 0" });
    if (!(Number.isInteger(features) && features >= 0 && features <= 5e6)) return sendJSON(res, 400, { error: "features must be an integer in 0..5000000" });
    setting = { mode, count, delay, features };
    sendJSON(res, 200, setting);
  };

  /** `handler` with the current fault applied first. */
  const wrap = (handler) => async (req, res, rest) => {
    const { mode, count, delay, features } = setting;
    if (mode === "none" || count === 0) return handler(req, res, rest);
    if (count !== null) setting = { ...setting, count: count - 1 };
    switch (mode) {
      case "500":
        return sendJSON(res, 500, { error: "injected fault: internal server error" });
      case "invalid-json":
        res.writeHead(200, { "content-type": "application/json; charset=utf-8", "cache-control": "no-store" });
        return res.end('{"search": {"longitude": -86.9, "latitude": 40.4, "radius": 10');
      case "timeout":
        return new Promise((done) => req.socket.once("close", done)); // never answers
      case "slow":
        await new Promise((done) => setTimeout(done, delay));
        return res.destroyed ? undefined : handler(req, res, rest);
      case "drop":
        return req.socket.destroy();
      case "partial":
      case "huge": {
        if (req.method !== "GET") return handler(req, res, rest);
        let body;
        try {
          body = handler.answer(rest);
        } catch {
          return handler(req, res, rest); // a bad request stays one
        }
        if (!body?.dbs) return sendJSON(res, 200, body); // /test/: nothing to alter
        return mode === "partial" ? sendJSON(res, 200, partialAnswer(body)) : sendHuge(res, body, features);
      }
    }
  };

  return { control, wrap };
}
