// Distance on the sphere from a search centre to an RGeoJSON geometry, for the dev server's
// `radius` filter: "any part of the geometry within radius".
//
// The nearest point of the geometry is found in a local east–north plane at the search centre
// (exact for points and vertices, a close approximation for points inside long segments), and its
// distance is then measured with the haversine formula. Areas (Rectangle, Ellipse, Polygon) are 0
// from a centre inside them. Positions are [longitude, latitude] in degrees; results in metres.
import { haversine } from "../package/sources.js";

const RAD = Math.PI / 180;
const R = 6371008.8;
/** Vertices of the polygon an ellipse is measured as. */
const ELLIPSE_VERTICES = 72;

/** Plane coordinates (m) of [lon, lat] around the centre; longitudes wrap to the nearer side. */
function projector(centre) {
  const k = R * Math.cos(centre.lat * RAD) * RAD;
  return ([lon, lat]) => {
    let dlon = lon - centre.lon;
    dlon -= 360 * Math.round(dlon / 360);
    return [k * dlon, R * RAD * (lat - centre.lat)];
  };
}

/** The point of segment a→b nearest to the origin (plane coordinates). */
function nearestOnSegment(a, b) {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.min(1, Math.max(0, -(a[0] * dx + a[1] * dy) / len2)) : 0;
  return [a[0] + t * dx, a[1] + t * dy];
}

/** Even–odd test of the origin against rings of plane points. */
function originInside(rings) {
  let inside = false;
  for (const ring of rings) {
    for (let i = 0, j = ring.length - 1; i < ring.length; j = i++) {
      const [xi, yi] = ring[i];
      const [xj, yj] = ring[j];
      if (yi > 0 !== yj > 0 && 0 < xi + ((xj - xi) * (0 - yi)) / (yj - yi)) inside = !inside;
    }
  }
  return inside;
}

/** Rings of an RGeoJSON Polygon's coordinates (Larp's flat single ring too). */
function polygonRings(coordinates) {
  return typeof coordinates?.[0]?.[0] === "number" ? [coordinates] : coordinates;
}

/** The ring of an ellipse x̂ + B·u (B in metres, east–north at x̂), in [lon, lat]. */
function ellipseRing([lon, lat], shape) {
  const [[b11, b12], [b21, b22]] = shape;
  const kx = R * Math.cos(lat * RAD) * RAD;
  const ky = R * RAD;
  const ring = [];
  for (let i = 0; i <= ELLIPSE_VERTICES; i++) {
    const a = (2 * Math.PI * i) / ELLIPSE_VERTICES;
    const [u, v] = [Math.cos(a), Math.sin(a)];
    ring.push([lon + (b11 * u + b12 * v) / kx, lat + (b21 * u + b22 * v) / ky]);
  }
  return ring;
}

/** The ring of a Rectangle given by two opposite corners. */
function rectangleRing([[x1, y1], [x2, y2]]) {
  return [[x1, y1], [x2, y1], [x2, y2], [x1, y2], [x1, y1]];
}

/** The point of the geometry nearest to the centre, in plane coordinates ([0, 0] inside an area). */
function nearest(geometry, project) {
  const best = { d2: Infinity, p: null };
  const consider = (p) => {
    const d2 = p[0] * p[0] + p[1] * p[1];
    if (d2 < best.d2) Object.assign(best, { d2, p });
  };
  const line = (positions) => {
    const pts = positions.map(project);
    if (pts.length === 1) consider(pts[0]);
    for (let i = 1; i < pts.length; i++) consider(nearestOnSegment(pts[i - 1], pts[i]));
  };
  const area = (rings) => {
    const projected = rings.map((ring) => ring.map(project));
    if (originInside(projected)) consider([0, 0]);
    for (const ring of rings) line(ring);
  };
  const walk = (g) => {
    const c = g.coordinates;
    switch (g.type) {
      case "Point": return consider(project(c));
      case "MultiPoint": return c.forEach((p) => consider(project(p)));
      case "LineString": return line(c);
      case "MultiLineString": return c.forEach(line);
      case "Rectangle": return area([rectangleRing(c)]);
      case "MultiRectangle": return c.forEach((r) => area([rectangleRing(r)]));
      case "Ellipse": return area([ellipseRing(c, g.shape)]);
      case "MultiEllipse": return c.forEach((centre, i) => area([ellipseRing(centre, g.shape[i])]));
      case "Polygon": return area(polygonRings(c));
      case "MultiPolygon": return c.forEach((p) => area(polygonRings(p)));
      case "GeometryCollection": return g.geometries.forEach(walk);
      default: throw new TypeError(`unknown geometry type ${g.type}`);
    }
  };
  walk(geometry);
  return best.p;
}

/**
 * Metres from `centre` ({lat, lon}) to the nearest part of `geometry` (0 inside an area); NaN for
 * a geometry that cannot be read (the caller decides: the dev server keeps such features, so
 * that the client reports them).
 */
export function distanceTo(centre, geometry) {
  try {
    const project = projector(centre);
    const p = nearest(geometry, project);
    if (!p) return NaN;
    if (p[0] === 0 && p[1] === 0) return 0;
    const k = R * Math.cos(centre.lat * RAD) * RAD;
    return haversine(centre.lat, centre.lon, centre.lat + p[1] / (R * RAD), centre.lon + p[0] / k);
  } catch {
    return NaN;
  }
}
