// Areas whose restrictions are unknown: where the last load failed (a source down, an answer
// too large, an OGC area past the source's cap), the map must not look free. The area asked for
// is drawn hatched grey, with the reason as its tooltip, until a load succeeds again.
import { circle } from "leaflet";

const STYLE = { className: "rgeofield-unknown", color: "#555", weight: 1, dashArray: "6 4", fillColor: "#777", fillOpacity: 0.3, interactive: true };

/** Draws `area` ({ lat, lon, radius }) as unknown on `map` after a failed load; `clear()` after a good one. */
export class UnknownAreas {
  constructor(map) {
    this.map = map;
    this.shapes = [];
  }

  add(area, errors) {
    if (!area) return;
    const el = document.createElement("span");
    el.textContent = `Restrictions unknown here: ${errors.map((e) => e?.message ?? String(e)).join("; ")}`;
    this.shapes.push(circle([area.lat, area.lon], { ...STYLE, radius: area.radius }).bindTooltip(el, { sticky: true }).addTo(this.map));
  }

  clear() {
    for (const shape of this.shapes) shape.remove();
    this.shapes = [];
  }
}
