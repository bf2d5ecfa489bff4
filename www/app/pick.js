// How the Route panel's pick and draw modes get their points: a click sets the point where the
// pointer is (never the centre of a restriction's dot the click landed on: Leaflet gives small
// circle markers' centres as their events' positions), and with the map focused the arrow keys
// move the map under the crosshair at its centre, Enter sets the point there and Escape leaves the
// mode. A point inside a restriction (Ω at or above the limit) is said at once, in words.
const $ = (id) => document.getElementById(id);

/** "40.42720° N, 86.88070° W" */
export function placeText({ lat, lng }) {
  return `${Math.abs(lat).toFixed(5)}° ${lat >= 0 ? "N" : "S"}, ${Math.abs(lng).toFixed(5)}° ${lng >= 0 ? "E" : "W"}`;
}

export class PointPicker {
  /** `panel`: the RoutePanel (its `mode`, setMode(mode), pointAt(latlng)). */
  constructor(map, layer, panel) {
    this.map = map;
    this.layer = layer;
    this.panel = panel;
    const container = map.getContainer();
    map.on("click", (e) => panel.mode && panel.pointAt(this._pointerAt(e)));
    container.addEventListener("keydown", (e) => {
      if (e.key !== "Enter" || e.target !== container || !panel.mode) return;
      e.preventDefault();
      panel.pointAt(map.getCenter());
    });
    document.addEventListener("keydown", (e) => {
      if (e.key !== "Escape" || !panel.mode) return;
      panel.setMode(null);
      $("route-hint").textContent = "Left the mode: map clicks and Enter show zone details again.";
    });
    // Keyboard users hear where the crosshair is after each move (once per move, not per frame).
    map.on("moveend", () => panel.mode && document.activeElement === container && this._sayCrosshair());
  }

  /** The position under the pointer of a map click (Leaflet's `latlng` is a small marker's centre). */
  _pointerAt(e) {
    const o = e.originalEvent;
    return o && Number.isFinite(o.clientX) ? this.map.mouseEventToLatLng(o) : e.latlng;
  }

  /** Ω of the field shown at `latlng`, or null when it is not known there. */
  omegaAt(latlng) {
    const v = this.layer.valueAt(latlng);
    return Number.isFinite(v) ? v : null;
  }

  /** The limit the panel plans with. */
  _limit() {
    const limit = Number($("route-limit").value);
    return Number.isFinite(limit) && limit > 0 ? limit : 1;
  }

  /** A warning when `latlng` (the `what`: "start", "goal") is inside a restriction, else "". */
  insideText(latlng, what) {
    const v = this.omegaAt(latlng);
    const limit = this._limit();
    if (v == null || v < limit) return "";
    return `The ${what} is inside a restriction (Ω ${(Math.floor(v * 1000) / 1000).toFixed(3)} there; the limit is ${limit}): a route cannot ${what === "goal" ? "end" : "start"} there. `;
  }

  _sayCrosshair() {
    const at = this.map.getCenter();
    const v = this.omegaAt(at);
    const omega = v == null ? "Ω unknown" : `Ω ${(Math.floor(v * 1000) / 1000).toFixed(3)}${v >= this._limit() ? ", inside a restriction" : ""}`;
    const action = this.panel.mode === "draw" ? "Enter adds a point, Finish (in the panel) checks the route" : `Enter sets the ${this.panel.picked ? "goal" : "start"}`;
    $("route-hint").textContent = `Crosshair at ${placeText(at)}: ${omega}. ${action}; Escape leaves.`;
  }
}
