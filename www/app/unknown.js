// Areas whose restrictions are unknown: wherever a source does not hold its data — its load failed
// (down, too large, an OGC area past the source's cap) or has not arrived yet (the first load, a
// pan to a new area, a Retry under way) — the map must not look free. Each source says what it
// holds (`has(circle)`, rgeofield/sources' Source); the view is cut into cells and every cell that
// some source does not hold is drawn hatched grey (rgeofield/controls' paintUnknown, a pattern no
// colour ramp uses) on a canvas above the field (most of the ramp's colour under it is covered),
// below the routes. `at(latlng)` says which sources are missing there and why.
import { DomUtil, point } from "leaflet";
import { paintUnknown } from "rgeofield/controls";
import { sourceName } from "./source-names.js";

const CELL = 10; // px: the grid the view is tested on (a cell partly held counts as unknown)
const PADDING = 0.25; // of the view on each side, drawn ahead of a pan
const PANE = "rgeofield-unknown";
/** The pane the page puts the field layer in (z-index 380): the hatch's pane (390) lies over it, the overlay pane (400: routes, markers) and the outlines (450) over both. */
export const FIELD_PANE = "rgeofield-field";

/** The base URL a source's requests start with (to tell whose error an error is), or null. */
function baseOf(source) {
  const url = source.base ?? source.url;
  return url ? String(url) : null;
}

export class UnknownAreas {
  /** `sources`: the loader's sources (rgeofield/sources), asked what they hold. */
  constructor(map, sources) {
    this.map = map;
    this.sources = sources;
    this.reasons = new Map(); // source → the message of its last failure
    this.unknownCells = 0; // cells drawn hatched at the last redraw (read by the tests)
    map.createPane(PANE).style.zIndex = 390; // above the field (FIELD_PANE, 380), below the routes and the outlines
    map.getPane(PANE).style.pointerEvents = "none";
    this.canvas = DomUtil.create("canvas", "rgeofield-unknown leaflet-zoom-animated", map.getPane(PANE));
    this.canvas.setAttribute("aria-hidden", "true");
    map.on("moveend resize", () => this.redraw());
    map.on("zoomanim", (e) => this._animate(e));
    this.redraw();
  }

  /** A load failed: its errors become the reasons of the sources they came from. */
  failed(errors, area) {
    const missing = this.sources.filter((s) => area && !s.has(area));
    for (const error of errors) {
      const message = error?.message ?? String(error);
      const source = this.sources.find((s) => baseOf(s) && error?.url?.startsWith(baseOf(s))) ?? missing.find((s) => !this.reasons.has(s)) ?? missing[0];
      if (source) this.reasons.set(source, message);
    }
    this.redraw();
    return missing;
  }

  /** A source that now holds data loses its reason once it holds the view. */
  loaded(area) {
    for (const s of this.sources) if (area && s.has(area)) this.reasons.delete(s);
    this.redraw();
  }

  /** The sources missing at `latlng`: [{ source, name, reason }] (reason null: not arrived yet). */
  at(latlng) {
    const circle = { lat: latlng.lat, lon: latlng.lng, radius: 1 };
    return this.sources
      .filter((s) => !s.has(circle))
      .map((source) => ({ source, name: sourceName(source), reason: this.reasons.get(source) ?? null }));
  }

  /** What is unknown at `latlng`, in sentences (none: every source holds its data there). */
  words(latlng) {
    return this.at(latlng).map(({ name, reason }) => `Restrictions unknown here: nothing from ${name} ${reason ? `(${reason})` : "has arrived yet"}`);
  }

  /** Re-draws the hatch over the view (and a margin around it). */
  redraw() {
    const map = this.map;
    const size = map.getSize();
    const pad = size.multiplyBy(PADDING).round();
    const [w, h] = [size.x + 2 * pad.x, size.y + 2 * pad.y];
    const topLeft = map.containerPointToLayerPoint(pad.multiplyBy(-1));
    this.origin = map.layerPointToLatLng(topLeft);
    this.zoom = map.getZoom();
    DomUtil.setPosition(this.canvas, topLeft);
    if (this.canvas.width !== w || this.canvas.height !== h) Object.assign(this.canvas, { width: w, height: h });
    const ctx = this.canvas.getContext("2d");
    ctx.clearRect(0, 0, w, h);
    const path = this._unknownPath(pad, w, h);
    if (path) paintUnknown(ctx, w, h, path);
  }

  /**
   * The cells some source does not hold, as a Path2D (runs of cells per row), or null. On the
   * map's Web Mercator a pixel's longitude depends on its x alone and its latitude on its y alone,
   * so the cells' centres and corners are read from one table per column and per row, and a
   * cell's circle radius (centre to corner) from its row: the circles of asking the map about
   * every cell (up to rounding), without its 2 × 23 000 conversions for a 1 920 × 1 200 view.
   */
  _unknownPath(pad, w, h) {
    const map = this.map;
    const latLngOf = (x, y) => map.containerPointToLatLng(point(x - pad.x, y - pad.y));
    const circleOf = (x0, y0, x1, y1) => {
      const c = latLngOf((x0 + x1) / 2, (y0 + y1) / 2);
      return { lat: c.lat, lon: c.lng, radius: map.distance(c, latLngOf(x0, y0)) + 1 };
    };
    if (this.sources.every((s) => s.has(circleOf(0, 0, w, h)))) {
      this.unknownCells = 0;
      return null;
    }
    const columns = Math.ceil(w / CELL);
    const rows = Math.ceil(h / CELL);
    // A source holding nothing anywhere near the view (sources' optional `meets`) holds none of
    // its cells: every cell is unknown, the whole view one rectangle, without a test per cell.
    // "Near": a tenth past the farthest corner (a cell's circle reaches about a hundredth past it).
    const c = latLngOf(w / 2, h / 2);
    const corners = [[0, 0], [w, 0], [0, h], [w, h]].map(([x, y]) => map.distance(c, latLngOf(x, y)));
    const near = { lat: c.lat, lon: c.lng, radius: 1.1 * Math.max(...corners) + 1 };
    if (near.radius < 5e6 && this.sources.some((s) => typeof s.meets === "function" && !s.meets(near))) {
      const path = new Path2D();
      path.rect(0, 0, columns * CELL, rows * CELL);
      this.unknownCells = columns * rows;
      return path;
    }
    const lons = Array.from({ length: columns }, (_, i) => latLngOf(i * CELL + CELL / 2, 0).lng);
    const west = Array.from({ length: columns }, (_, i) => latLngOf(i * CELL, 0).lng);
    const path = new Path2D();
    let cells = 0;
    for (let y = 0; y < h; y += CELL) {
      const lat = latLngOf(0, y + CELL / 2).lat;
      const top = latLngOf(0, y).lat;
      // Every cell of a row has the same size on the ground: one radius for the row.
      const radius = columns ? map.distance([lat, lons[0]], [top, west[0]]) + 1 : 0;
      let run = null;
      for (let i = 0, x = 0; i <= columns; i++, x += CELL) {
        const circle = i < columns ? { lat, lon: lons[i], radius } : null;
        const unknown = circle !== null && !this.sources.every((s) => s.has(circle));
        if (unknown) {
          cells++;
          run ??= x;
        } else if (run !== null) {
          path.rect(run, y, x - run, CELL);
          run = null;
        }
      }
    }
    this.unknownCells = cells;
    return cells ? path : null;
  }

  /** Follows a zoom animation as Leaflet's own renderers do (scaled about the new centre). */
  _animate({ zoom, center }) {
    if (!this.origin) return;
    const scale = this.map.getZoomScale(zoom, this.zoom);
    DomUtil.setTransform(this.canvas, this.map._latLngToNewLayerPoint(this.origin, zoom, center), scale);
  }
}
