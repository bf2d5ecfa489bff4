// Thin outlines of the restrictions the field is made of, above the overlay, each with its name
// as a tooltip (a DOM node with textContent: names are never parsed as HTML) and as its accessible
// name. They are no tab stops (the map is one; the panel lists the zones: app/zones.js), and clicks
// on them reach the map at the pointer's position (app/pick.js). Features the field
// rejected are drawn dashed in red, with the reason; geometries that cannot be drawn at all are
// skipped (the panel lists them).
import { circleMarker, latLngBounds, polygon, polyline, rectangle } from "leaflet";
import { earthRadius } from "rgeofield";
import { labelOf } from "./panel.js";

const PANE = "rgeofield-outlines";
const STYLE = { pane: PANE, color: "#1d1d1d", weight: 1, opacity: 0.7, fill: false };
const REJECTED = { ...STYLE, color: "#a4161a", opacity: 1, dashArray: "4 3" };
const RAD = Math.PI / 180;

const ll = ([lon, lat]) => [lat, lon];

/**
 * The boundary x̂ + B·u of an RGeoJSON ellipse (B in metres, east–north, converted to degrees on
 * the core's sphere as the core does: format §2), as LatLngs.
 */
function ellipseRing([lon, lat], [[b11, b12], [b21, b22]], n = 48) {
  const perDegree = earthRadius() * RAD; // metres per degree of latitude
  const kx = perDegree * Math.cos(lat * RAD);
  const ring = [];
  for (let i = 0; i < n; i++) {
    const [u, v] = [Math.cos((2 * Math.PI * i) / n), Math.sin((2 * Math.PI * i) / n)];
    ring.push([lat + (b21 * u + b22 * v) / perDegree, lon + (b11 * u + b12 * v) / kx]);
  }
  return ring;
}

/** Rings of a Polygon's coordinates, Larp's flat single ring too. */
const rings = (c) => (typeof c[0][0] === "number" ? [c] : c).map((ring) => ring.map(ll));

/** Leaflet layers drawing one RGeoJSON geometry. */
function shapesOf(g, style) {
  const c = g.coordinates;
  switch (g.type) {
    case "Point": return [circleMarker(ll(c), { ...style, radius: 3, fill: true, fillOpacity: 0.8 })];
    case "MultiPoint": return c.flatMap((p) => shapesOf({ type: "Point", coordinates: p }, style));
    case "LineString": return [polyline(c.map(ll), style)];
    case "MultiLineString": return [polyline(c.map((line) => line.map(ll)), style)];
    case "Rectangle": return [rectangle([ll(c[0]), ll(c[1])], style)];
    case "MultiRectangle": return c.map((r) => rectangle([ll(r[0]), ll(r[1])], style));
    case "Ellipse": return [polygon(ellipseRing(c, g.shape), style)];
    case "MultiEllipse": return c.map((centre, i) => polygon(ellipseRing(centre, g.shape[i]), style));
    case "Polygon": return [polygon(rings(c), style)];
    case "MultiPolygon": return c.map((p) => polygon(rings(p), style));
    case "GeometryCollection": return g.geometries.flatMap((child) => shapesOf(child, style));
    default: return [];
  }
}

function tooltip(feature, collection, reason) {
  const el = document.createElement("span");
  const name = feature?.properties?.name;
  el.textContent = `${typeof name === "string" ? name : "(unnamed)"} · ${labelOf(collection)}${reason ? ` · rejected: ${reason}` : ""}`;
  return el;
}

/**
 * An outline's SVG element: named, and out of the tab order (Chromium puts an SVG element with
 * focus listeners, which a Leaflet tooltip adds, in the tab order).
 */
function nameShape(shape, name) {
  const el = shape.getElement?.();
  if (!el) return;
  el.setAttribute("tabindex", "-1");
  el.setAttribute("role", "img");
  el.setAttribute("aria-label", name);
}

/** The LatLngBounds of an RGeoJSON feature's outline, or null when it cannot be drawn. */
export function boundsOf(feature) {
  let bounds = null;
  try {
    for (const shape of shapesOf(feature?.geometry ?? feature, STYLE)) {
      const b = shape.getBounds ? shape.getBounds() : latLngBounds([shape.getLatLng()]);
      bounds = bounds ? bounds.extend(b) : b;
    }
  } catch {
    return null;
  }
  return bounds?.isValid() ? bounds : null;
}

/** Creates the outlines' pane (above the overlay pane, below markers). */
export function addOutlinePane(map) {
  map.createPane(PANE).style.zIndex = 450;
}

/**
 * The outlines of the features received (`received`, receivedOf of the data: app/received.js) in
 * the collections `shown` (null: all), copies of a feature already outlined left out, as Leaflet
 * layers (a page adds them to a group); the rejected ones are marked with their reason.
 */
export function outlineShapes(received, shown) {
  const out = [];
  for (const [collection, { entries }] of received.collections) {
    if (shown && !shown.includes(collection)) continue;
    for (const { path, feature, copy } of entries) {
      if (copy) continue;
      const reason = received.issueOf(path);
      let shapes;
      try {
        shapes = shapesOf(feature.geometry ?? feature, reason ? REJECTED : STYLE);
      } catch {
        continue; // not drawable; the panel lists it
      }
      for (const shape of shapes) {
        const tip = tooltip(feature, collection, reason);
        shape.bindTooltip(tip, { sticky: true }).on("add", () => nameShape(shape, tip.textContent));
        out.push(shape);
      }
    }
  }
  return out;
}
