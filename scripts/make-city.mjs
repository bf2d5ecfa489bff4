// Derives the fleet simulation's city (www/data/columbus.rgeojson and www/data/columbus-sites.json)
// from public-domain facility points (HIFLD hospitals and law enforcement, OurAirports airports and
// heliports; see www/data/columbus.md for the sources and their licences):
//
//   node scripts/make-city.mjs DIR     DIR holds us_hospitals_hifld.geojson,
//                                      us_facilities_combined.geojson and
//                                      us_airports_ourairports_2026.geojson
//
// The restrictions are the aviation facilities around the city (airports and heliports, one point
// unit each, the kernel by kind). The sites are the open hospitals (depots) and the
// law-enforcement locations (destinations; apart from the depots, so no flight lands where
// others leave) within RADIUS of the centre that lie at least two
// kernel widths from every restriction (there Ω ≤ e⁻⁴ ≈ 0.018), so a flight can leave and land.
// The output is the same for the same input: sorted, rounded to 1e-6°.
import { readFileSync, writeFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const OUT = join(ROOT, "www/data");

const CITY = "Columbus, Ohio";
const CENTRE = [-82.999, 39.961]; // downtown Columbus (lon, lat)
const RADIUS = 10000; // m: the sites
const REACH = 16000; // m: the restrictions (a large airport's kernel reaches past the sites)
/** Kernel widths (m; the repulsion matrix is width² · I): how far each kind of facility keeps drones. */
const KERNEL = { heliport: 250, small_airport: 500, medium_airport: 1000, large_airport: 1500 };

const R = 6378137;
const RAD = Math.PI / 180;
/** Metres between two lon/lat points (east–north frame at their midpoint). */
function metres([lon1, lat1], [lon2, lat2]) {
  const x = (lon2 - lon1) * RAD * Math.cos(((lat1 + lat2) / 2) * RAD);
  return R * Math.hypot(x, (lat2 - lat1) * RAD);
}
const round = (x) => Math.round(x * 1e6) / 1e6;
const point = (f) => f.geometry.coordinates.slice(0, 2).map(round);
const titleCase = (s) => s.toLowerCase().replace(/\b[a-z]/g, (c) => c.toUpperCase());
const byName = (a, b) => (a.name < b.name ? -1 : a.name > b.name ? 1 : 0);

function read(dir, name) {
  return JSON.parse(readFileSync(join(dir, name), "utf8")).features.filter((f) => f.geometry?.type === "Point");
}

function restrictions(dir) {
  const airports = read(dir, "us_airports_ourairports_2026.geojson")
    .filter((f) => KERNEL[f.properties.type] && metres(point(f), CENTRE) < REACH)
    .map((f) => ({ name: `${f.properties.name} (${f.properties.ident})`, kind: f.properties.type, at: point(f) }));
  const heliports = read(dir, "us_facilities_combined.geojson")
    .filter((f) => f.properties.category === "heliport" && metres(point(f), CENTRE) < REACH)
    .map((f) => ({ name: f.properties.name, kind: "heliport", at: point(f) }));
  return [...airports, ...heliports].sort(byName);
}

function sites(dir, restricted) {
  const clear = (at) => restricted.every((r) => metres(r.at, at) >= 2 * KERNEL[r.kind]);
  const near = (f) => metres(point(f), CENTRE) < RADIUS && clear(point(f));
  const hospitals = read(dir, "us_hospitals_hifld.geojson")
    .filter((f) => f.properties.status === "OPEN" && near(f))
    .map((f) => ({ name: titleCase(f.properties.name), kind: "hospital", at: point(f) }));
  const police = read(dir, "us_facilities_combined.geojson")
    .filter((f) => f.properties.category === "law_enforcement" && near(f))
    .map((f) => ({ name: titleCase(f.properties.name), kind: "law_enforcement", at: point(f) }));
  return { depots: hospitals.sort(byName), destinations: police.sort(byName) };
}

function featureOf(r) {
  const w2 = KERNEL[r.kind] ** 2;
  return {
    type: "Feature",
    properties: { collection: "AVIATIONFACILITIES", name: r.name, kind: r.kind },
    geometry: { type: "Point", coordinates: r.at, repulsion: [[w2, 0], [0, w2]] },
  };
}

function main() {
  const dir = process.argv[2];
  if (!dir) {
    console.error("usage: node scripts/make-city.mjs DIR   (DIR: the facility GeoJSON files, see www/data/columbus.md)");
    process.exit(2);
  }
  const restricted = restrictions(dir);
  const { depots, destinations } = sites(dir, restricted);
  const doc = {
    type: "FeatureCollection",
    name: `${CITY}: the aviation facilities around the city (the fleet simulation's static field)`,
    description:
      "Derived by scripts/make-city.mjs from OurAirports airports (2026 extract) and heliports (2020 extract), public domain; not an official restriction map. One point unit per facility; repulsion in square metres (kernel width: heliport 250 m, small airport 500 m, medium 1000 m, large 1500 m).",
    collections: ["AVIATIONFACILITIES"],
    features: restricted.map(featureOf),
  };
  const text = JSON.stringify(doc).replace(/\{"type":"Feature"/g, '\n{"type":"Feature"').replace(/\]\}$/, "\n]}");
  writeFileSync(join(OUT, "columbus.rgeojson"), `${text}\n`);
  const site = ({ name, kind, at }) => ({ name, kind, at });
  const out = {
    city: CITY,
    centre: CENTRE,
    radius: RADIUS,
    note: "Depots: open hospitals (HIFLD). Destinations: law-enforcement locations (HIFLD). All within radius m of the centre and at least two kernel widths from every restriction of columbus.rgeojson. Derived by scripts/make-city.mjs.",
    depots: depots.map(site),
    destinations: destinations.map(site),
  };
  writeFileSync(join(OUT, "columbus-sites.json"), `${JSON.stringify(out, null, 1)}\n`);
  console.log(`${restricted.length} restrictions, ${depots.length} depots, ${destinations.length} destinations`);
}

main();
