// The LAR-backend REST API over a bundled dataset, for the dev server (format §1):
//
//   GET /locs/:lat,:lon,:radius/:dbs   features of collections :dbs (comma-separated ids) with any
//                                      part within :radius metres (haversine) of :lat,:lon
//   GET /adds/:address/:dbs            the same around an address of the offline geocoder
//   GET /test/:address                 "It works!" and what the address geocodes to
//
// Answers: {"search": {"longitude", "latitude", "radius"}, "dbs": {NAME: [{properties, geometry}]}},
// every requested collection present (maybe empty), in id order. Errors: {"error": "…"} with 400
// (bad request), 404 (unknown address) or 405. The radius is clipped to MAX_RADIUS_M, as the
// prototype clips it; `search` echoes the radius used.
import { readFile } from "node:fs/promises";
import { distanceTo } from "./distance.mjs";

export const MAX_RADIUS_M = 200000;

/** Sends JSON. */
export function sendJSON(res, status, body) {
  const text = JSON.stringify(body);
  res.writeHead(status, {
    "content-type": "application/json; charset=utf-8",
    "content-length": Buffer.byteLength(text),
    "cache-control": "no-store",
    "access-control-allow-origin": "*",
  });
  res.end(text);
}

export class RequestError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

/**
 * Reads a dataset: a FeatureCollection whose member `collections` lists the collection names by
 * id and whose features name theirs in `properties.collection`. Throws when a feature names no
 * listed collection.
 */
export async function loadDataset(file) {
  const doc = JSON.parse(await readFile(file, "utf8"));
  const names = doc.collections;
  if (!Array.isArray(names) || !names.every((n) => typeof n === "string")) {
    throw new Error(`${file}: "collections" must list the collection names by id`);
  }
  const byName = new Map(names.map((n) => [n, []]));
  doc.features.forEach((feature, i) => {
    const name = feature.properties?.collection;
    if (!byName.has(name)) throw new Error(`${file}: features[${i}] names collection ${JSON.stringify(name)}, not one of ${names.join(", ")}`);
    // Entries look like the prototype's: no "type", the collection is the key they sit under.
    const { collection, ...properties } = feature.properties;
    byName.get(name).push({ properties, geometry: feature.geometry });
  });
  return { names, byName };
}

/** Lower case, no accents or punctuation, no trailing state, country or ZIP code. */
export function normaliseAddress(text) {
  let s = text.normalize("NFKD").replace(/[\u0300-\u036f]/g, "").toLowerCase();
  s = s.replace(/[^a-z0-9]+/g, " ").trim();
  const suffix = /\s+(\d{5}(\s\d{4})?|usa|us|united states|in|indiana)$/;
  while (suffix.test(s)) s = s.replace(suffix, "");
  return s;
}

/** A geocoder over `places.json`: address → {longitude, latitude, radius} or null. */
export async function loadGeocoder(file) {
  const { places } = JSON.parse(await readFile(file, "utf8"));
  const table = new Map();
  for (const place of places) {
    for (const name of place.names) table.set(normaliseAddress(name), place);
  }
  const known = places.map((p) => p.names[0]);
  return {
    known,
    lookup(address) {
      const place = table.get(normaliseAddress(address));
      return place ? { longitude: place.longitude, latitude: place.latitude, radius: place.radius } : null;
    },
  };
}

function parseDbs(text, names) {
  const ids = text.split(",").map((s) => s.trim());
  const list = names.map((n, id) => `${id} ${n}`).join(", ");
  if (ids.length === 0 || ids.some((s) => !/^\d+$/.test(s))) {
    throw new RequestError(400, `:dbs must be comma-separated collection ids, found "${text}"; ids: ${list}`);
  }
  const unknown = ids.filter((s) => Number(s) >= names.length);
  if (unknown.length) throw new RequestError(400, `unknown collection id ${unknown.join(", ")}; ids: ${list}`);
  return [...new Set(ids.map(Number))].sort((a, b) => a - b);
}

function parseCircle(text) {
  const parts = text.split(",");
  const numbers = parts.map((p) => (/^\s*[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?\s*$/i.test(p) ? Number(p) : NaN));
  if (parts.length !== 3 || numbers.some((n) => !Number.isFinite(n))) {
    throw new RequestError(400, `expected /locs/:lat,:lon,:radius/:dbs with three numbers, found "${text}"`);
  }
  const [lat, lon, radius] = numbers;
  if (Math.abs(lat) > 90) throw new RequestError(400, `latitude ${lat} is outside -90..90`);
  if (Math.abs(lon) > 180) throw new RequestError(400, `longitude ${lon} is outside -180..180`);
  if (!(radius > 0)) throw new RequestError(400, `radius ${radius} must be a positive number of metres`);
  return { longitude: lon, latitude: lat, radius: Math.min(radius, MAX_RADIUS_M) };
}

/** Splits "A/B" at its last slash (an address may hold slashes; ids never do). */
function splitLast(rest, usage) {
  const i = rest.lastIndexOf("/");
  if (i <= 0 || i === rest.length - 1) throw new RequestError(400, `expected ${usage}`);
  return [rest.slice(0, i), rest.slice(i + 1)];
}

/** The answer of a search: the features of each collection `dbs` reaching the circle. */
function search(dataset, circle, dbs) {
  const centre = { lat: circle.latitude, lon: circle.longitude };
  const out = {};
  for (const id of dbs) {
    const name = dataset.names[id];
    // A geometry that cannot be measured is sent anyway: the client reports what is wrong with it.
    out[name] = dataset.byName.get(name).filter((f) => !(distanceTo(centre, f.geometry) > circle.radius));
  }
  return { search: circle, dbs: out };
}

/**
 * Route handlers `{ locs, adds, test }` (each `(req, res, rest)`, rest = the decoded path after
 * the prefix) over a dataset and a geocoder. Each has `answer(rest)` too: the body it would send
 * (the fault switch alters it), throwing a RequestError (`status`, `message`) for a bad request.
 */
export function larBackend(dataset, geocoder) {
  const geocode = (address) => {
    const place = geocoder.lookup(address);
    if (!place) {
      throw new RequestError(404, `cannot geocode "${address}": this offline geocoder knows ${geocoder.known.map((k) => `"${k}"`).join(", ")}; or search lat,lon,radius`);
    }
    return place;
  };
  const handler = (answer) => {
    const handle = async (req, res, rest) => {
      if (req.method !== "GET" && req.method !== "HEAD") {
        res.setHeader("allow", "GET, HEAD");
        return sendJSON(res, 405, { error: "method not allowed: use GET" });
      }
      try {
        sendJSON(res, 200, answer(rest));
      } catch (e) {
        if (!(e instanceof RequestError)) throw e;
        sendJSON(res, e.status, { error: e.message });
      }
    };
    return Object.assign(handle, { answer });
  };
  return {
    locs: handler((rest) => {
      const [circle, dbs] = splitLast(rest, "/locs/:lat,:lon,:radius/:dbs");
      return search(dataset, parseCircle(circle), parseDbs(dbs, dataset.names));
    }),
    adds: handler((rest) => {
      const [address, dbs] = splitLast(rest, "/adds/:address/:dbs");
      const ids = parseDbs(dbs, dataset.names);
      const place = geocode(address);
      return search(dataset, { ...place, radius: Math.min(place.radius, MAX_RADIUS_M) }, ids);
    }),
    test: handler((rest) => {
      if (!rest) throw new RequestError(400, "expected /test/:address");
      return { message: "It works!", address: rest, search: geocode(rest) };
    }),
  };
}
