// The Route panel's results for reading: the rows of a check or a plan, each violation in words,
// and the route shown as a GeoJSON file to download. Numbers through app/readable.js.
import { latLng } from "leaflet";
import { labelOf } from "./panel.js";
import { metresText, omegaText } from "./readable.js";

/**
 * The result rows [key, label, value] of a check or plan: distances in m or km, Ω cut so as never
 * to contradict the verdict (app/readable.js), an infinite risk in words; `unknown`: the sources
 * whose restrictions are unknown along the route (the verdict then covers the others only).
 */
export function resultRows(kind, report, limit, unknown) {
  const infinite = "unbounded (the route reaches Ω = 1, the centre of a restriction)";
  let verdict = report.compliant ? "yes" : "no";
  if (report.compliant && unknown.length) verdict = `yes for the restrictions loaded, but unknown where the route crosses hatched areas (nothing from ${unknown.join(", ")})`;
  return [
    ["kind", "route", kind === "plan" ? "planned" : "your route"],
    ["length", "length", metresText(report.length)],
    ["energy", "energy ∫Ω ds", metresText(report.energy, infinite)],
    ["risk", "risk ∫T(Ω) ds", metresText(report.risk, infinite)],
    ["cost", "cost ∫(1+λT) ds", metresText(report.cost, infinite)],
    ["maxValue", "max Ω", omegaText(report.maxValue, limit, report.compliant)],
    ["compliant", `compliant (Ω < ${limit})`, verdict],
    ["violations", "violations", String(report.violations.length)],
  ];
}

/** One violation: where along the route, the unit, its collection and its peak Ω (never read below the limit). */
export function violationText(v, limit) {
  const where = `${metresText(v.enter)} to ${metresText(v.exit)} along it`;
  return `segment ${v.segment + 1}, ${where}: ${v.name} (${labelOf(v.collection)}), peak Ω ${omegaText(v.peak, limit, false)}`;
}

/**
 * The route shown (RoutePanel.shown: { kind, route, report, limit }) as GeoJSON text: a
 * FeatureCollection of one LineString Feature, its verdict and `when` (the departure and the
 * altitude it was planned or checked for) in its properties, the exact numbers.
 */
export function routeGeoJSON({ kind, route, report, limit }, when = { time: null, altitude: null }) {
  const feature = {
    type: "Feature",
    properties: {
      kind: kind === "plan" ? "planned" : "checked",
      limit,
      length: report.length,
      maxValue: report.maxValue,
      compliant: report.compliant,
      violations: report.violations.length,
      departure: when.time == null ? null : new Date(when.time).toISOString(),
      altitude: when.altitude ?? null,
    },
    geometry: { type: "LineString", coordinates: route.map(([lon, lat]) => [lon, lat]) },
  };
  return JSON.stringify({ type: "FeatureCollection", features: [feature] }, null, 1);
}

/** Downloads the route shown as planned-route.geojson (a plan) or route.geojson (a route checked). */
export function saveRoute(shown, when) {
  const url = URL.createObjectURL(new Blob([routeGeoJSON(shown, when)], { type: "application/geo+json" }));
  const a = document.createElement("a");
  Object.assign(a, { href: url, download: shown.kind === "plan" ? "planned-route.geojson" : "route.geojson" });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** The Download button, after `clear` (the Clear button), hidden until a route is shown. */
export function addDownloadButton(clear, onClick) {
  const button = document.createElement("button");
  Object.assign(button, { type: "button", id: "route-download", hidden: true, textContent: "Download GeoJSON" });
  clear.after(" ", button);
  button.addEventListener("click", onClick);
}

/**
 * The names of the sources whose restrictions are unknown somewhere along `route` ([lon, lat]
 * positions, sampled every ~50 m; `unknown`: UnknownAreas, `distance`: metres between two positions).
 */
export function unknownAlong(unknown, route, distance) {
  const names = new Set();
  for (let i = 1; i < route.length; i++) {
    const [a, b] = [route[i - 1], route[i]];
    const n = Math.min(200, Math.max(1, Math.ceil(distance(a, b) / 50)));
    for (let j = 0; j <= n; j++) {
      const t = j / n;
      for (const { name } of unknown.at(latLng(a[1] + t * (b[1] - a[1]), a[0] + t * (b[0] - a[0])))) names.add(name);
    }
  }
  return [...names];
}
