// The "Route" panel section: plan a route between a start and a goal, or check a route of one's
// own (drawn on the map or loaded from a GeoJSON file), against the field the map shows.
// Planning and checking run in a worker (app/route-worker.js), so the page never blocks; Cancel
// terminates the worker and starts a fresh one. Everything from the data is set with textContent.
// The worker holds its own Field: the layer's document, and before each request the layer's
// temporary units changed since the last one (so a plan is made in the live field).
import { circleMarker, latLng, latLngBounds, layerGroup, polyline } from "leaflet";
import { earthRadius, validateOptions } from "rgeofield";

import { RouteChart } from "./chart.js";
import { PointPicker } from "./pick.js";
import { planFailureWords } from "./readable.js";
import { addDownloadButton, resultRows, saveRoute, unknownAlong, violationText } from "./route-result.js";

const $ = (id) => document.getElementById(id);
const COLOURS = { plan: "#1f5fa8", own: "#7b2cbf", violation: "#d00000" };

/**
 * Metres between two [lon, lat] positions as the core measures a route's segment: in the
 * east–north frame at their middle, on the core's sphere (earthRadius(); format §2, §5).
 */
function distance([x0, y0], [x1, y1]) {
  const k = Math.PI / 180;
  return earthRadius() * Math.hypot((x1 - x0) * k * Math.cos(((y0 + y1) / 2) * k), (y1 - y0) * k);
}

/** The [lon, lat] position `s` metres along `route` (distance's metres; the end past its length). */
function pointAlong(route, s) {
  let left = s;
  for (let i = 1; i < route.length; i++) {
    const length = distance(route[i - 1], route[i]);
    if (left <= length && length > 0) {
      const t = left / length;
      return [0, 1].map((k) => route[i - 1][k] + t * (route[i][k] - route[i - 1][k]));
    }
    left -= length;
  }
  return route.at(-1);
}

/** "lat,lon" → LatLng; throws with a reason. */
export function parseLatLon(text, what) {
  const m = /^\s*(-?\d+(?:\.\d*)?)\s*[,\s]\s*(-?\d+(?:\.\d*)?)\s*$/.exec(text);
  const [lat, lon] = m ? [Number(m[1]), Number(m[2])] : [NaN, NaN];
  if (!(Math.abs(lat) <= 90 && Math.abs(lon) <= 180)) throw new Error(`${what}: expected "lat,lon" in degrees, found "${text}"`);
  return latLng(lat, lon);
}

/** The [lon, lat] positions of a GeoJSON LineString, a Feature or FeatureCollection holding one, or an array. */
export function positionsOf(json) {
  const line =
    json?.type === "FeatureCollection"
      ? json.features?.find((f) => f?.geometry?.type === "LineString")?.geometry
      : json?.type === "Feature"
        ? json.geometry
        : json;
  const coords = Array.isArray(line) ? line : line?.type === "LineString" ? line.coordinates : null;
  if (!Array.isArray(coords) || coords.length < 2) throw new Error("expected a GeoJSON LineString (or a Feature holding one) with two or more positions");
  return coords.map((p) => [Number(p[0]), Number(p[1])]);
}

/** The worker, restartable: request() → Promise of its answer; cancel() rejects what is pending. */
class RouteWorker {
  constructor() {
    this.doc = null;
    this.collections = null;
    this.sent = new Map(); // temporary id → the layer's version of it the worker holds
    this.pending = new Map();
    this.nextId = 1;
    this._start();
  }

  _start() {
    this.worker = new Worker(new URL("./route-worker.js", import.meta.url), { type: "module" });
    this.worker.onmessage = ({ data }) => {
      if (data.violation) return console.error(`route worker: Content-Security-Policy violation: ${data.violation}`);
      if (data.progress != null) return this.onProgress?.(data.progress); // search under way
      const p = this.pending.get(data.id);
      this.pending.delete(data.id);
      if (p) data.ok ? p.resolve(data) : p.reject(new Error(data.error));
    };
    this.worker.onerror = (e) => {
      e.preventDefault();
      this._rejectAll(new Error(`the route worker failed: ${e.message ?? "could not start"}`));
    };
    this.sent.clear();
    if (this.doc) this.worker.postMessage({ type: "data", doc: this.doc, collections: this.collections });
  }

  /** Sends the temporary features of `live` (FieldLayer.getLive()) changed since the last call. */
  syncLive(live) {
    const upserts = [];
    for (const [id, { feature, options, version }] of live) {
      if (this.sent.get(id) !== version) {
        upserts.push([id, feature, options ?? null]);
        this.sent.set(id, version);
      }
    }
    const removes = [...this.sent.keys()].filter((id) => !live.has(id));
    for (const id of removes) this.sent.delete(id);
    if (upserts.length || removes.length) this.worker.postMessage({ type: "live", upserts, removes });
  }

  _rejectAll(error) {
    for (const p of this.pending.values()) p.reject(error);
    this.pending.clear();
  }

  /** The data and the collections drawn (null: all), which the worker's core filters. */
  setData(doc, collections = null) {
    this.doc = doc;
    this.collections = collections;
    this.worker.postMessage({ type: "data", doc, collections });
  }

  request(message) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ ...message, id });
    });
  }

  get busy() {
    return this.pending.size > 0;
  }

  cancel() {
    this.worker.terminate();
    this._rejectAll(Object.assign(new Error("cancelled"), { name: "AbortError" }));
    this._start();
  }
}

export class RoutePanel {
  /**
   * `time`: the TimeControl (when() → { time, altitude }), or null; `unknown`: the UnknownAreas
   * (app/unknown.js: where restrictions are unknown), or null.
   */
  constructor(map, layer, time = null, unknown = null) {
    this.map = map;
    this.layer = layer;
    this.time = time;
    this.unknown = unknown;
    this.worker = new RouteWorker();
    this.routeGroup = layerGroup().addTo(map);
    this.markerGroup = layerGroup().addTo(map);
    this.mode = null; // null | "pick" | "draw"
    this.drawn = []; // LatLngs of the route being drawn
    this.shown = null; // { kind: "plan" | "own", route, report, ms, limit, when } on the map now
    this.failed = null; // the request that failed last ({ plan: true } | { route }), re-run by new options
    this.generation = 0; // answers of older requests are ignored
    this.picker = new PointPicker(map, layer, this);
    this.chart = new RouteChart($("route-chart"), $("route-readout"), (i) => this._markSample(i));
    this._wire();
    // Results are for the time and altitude they were made at: a move of either makes them stale.
    time?.onChange((when) => {
      const was = this.shown?.when;
      if (was && (was.time !== when.time || was.altitude !== when.altitude)) this._markStale("Out of date: the time or the altitude changed since; Plan or Check again.");
    });
    this._syncData();
    layer.on("fieldchange", () => this._syncData());
  }

  /**
   * The worker gets what the map's field is built from, the collections shown: the sources'
   * documents as texts (or the layer's own data).
   */
  _syncData() {
    const data = this.layer.getData();
    if (data) this.worker.setData(data, this.layer.options.collections);
  }

  _wire() {
    // A button pressed with the keyboard (a click of detail 0) gives the map the focus: its arrow keys
    // move it under the crosshair, Enter sets the point (app/pick.js).
    $("route-pick").addEventListener("click", (e) => this.setMode(this.mode === "pick" ? null : "pick", e.detail === 0));
    $("route-draw").addEventListener("click", (e) => this.setMode(this.mode === "draw" ? null : "draw", e.detail === 0));
    $("route-finish").addEventListener("click", () => this.finishDrawing());
    $("route-plan").addEventListener("click", () => this.plan());
    $("route-check").addEventListener("click", () => (this.mode === "draw" ? this.finishDrawing() : this.check()));
    $("route-cancel").addEventListener("click", () => this.cancel());
    $("route-clear").addEventListener("click", () => this.clear());
    addDownloadButton($("route-clear"), () => this.download());
    $("route-file").addEventListener("change", (e) => this.load(e.target.files[0]));
    for (const id of ["route-start", "route-goal"]) {
      $(id).addEventListener("keydown", (e) => e.key === "Enter" && this.plan());
      $(id).addEventListener("change", () => this._markEnds());
    }
    let timer = null;
    for (const id of ["route-lambda", "route-limit", "route-speed"]) {
      $(id).addEventListener("input", () => {
        clearTimeout(timer);
        timer = setTimeout(() => this._optionsChanged(), 300);
      });
    }
    this.map.on("dblclick", () => this.mode === "draw" && this.finishDrawing());
  }

  /** Pick, draw or neither (null); `focusMap`: give the map the focus (the mode was asked for by keyboard). */
  setMode(mode, focusMap = false) {
    this.mode = mode;
    this.picked = false;
    this.map.getContainer().classList.toggle("route-picking", mode !== null);
    $("route-pick").setAttribute("aria-pressed", String(mode === "pick"));
    $("route-draw").setAttribute("aria-pressed", String(mode === "draw"));
    $("route-finish").hidden = mode !== "draw";
    if (mode === "draw") {
      this.map.doubleClickZoom.disable();
      this.drawn = [];
      this.routeGroup.clearLayers();
      this.drawLine = polyline([], { color: COLOURS.own, weight: 3, dashArray: "6 4", className: "route-drawing" }).addTo(this.routeGroup);
    } else {
      this.map.doubleClickZoom.enable();
    }
    const keys = "Keyboard: on the map, the arrow keys move it under the crosshair; Enter sets the point there; Escape leaves.";
    const hints = {
      pick: `Click the start, then the goal. ${keys}`,
      draw: `Click to add points; double-click or Finish to check the route. ${keys}`,
    };
    $("route-hint").textContent = hints[mode] ?? "";
    if (mode && focusMap) this.map.getContainer().focus();
  }

  /** A point of the mode under way (app/pick.js calls this: a click, or Enter at the crosshair). */
  pointAt(latlng) {
    if (this.mode === "pick") {
      const text = `${latlng.lat.toFixed(5)},${latlng.lng.toFixed(5)}`;
      if (!this.picked) {
        $("route-start").value = text;
        $("route-goal").value = "";
        this.picked = true;
        $("route-hint").textContent = `${this.picker.insideText(latlng, "start")}Start set; now the goal (click it, or Enter at the crosshair).`;
      } else {
        $("route-goal").value = text;
        const inside = this.picker.insideText(latlng, "goal");
        this.setMode(null);
        $("route-hint").textContent = inside;
        this.plan();
      }
      this._markEnds();
    } else if (this.mode === "draw") {
      const last = this.drawn.at(-1);
      // The two clicks of a double-click land on the same spot: one vertex.
      if (last && this.map.latLngToContainerPoint(last).distanceTo(this.map.latLngToContainerPoint(latlng)) < 4) return;
      this.drawn.push(latlng);
      this.drawLine.setLatLngs(this.drawn);
    }
  }

  /** Markers at the start and goal typed or clicked (when they parse). */
  _markEnds() {
    this.markerGroup.clearLayers();
    for (const [id, colour] of [["route-start", "#2b9348"], ["route-goal", "#222"]]) {
      try {
        const at = parseLatLon($(id).value, id);
        // 24 px across (WCAG 2.2 target size); not a target of their own: clicks go to the map.
        circleMarker(at, { radius: 12, color: "#fff", weight: 3, fillColor: colour, fillOpacity: 0.9, interactive: false, className: id }).addTo(this.markerGroup);
      } catch {
        // not (yet) a position
      }
    }
  }

  finishDrawing() {
    const points = this.drawn.map((p) => [p.lng, p.lat]);
    this.setMode(null);
    if (points.length < 2) return this._status("error", "A route needs two points or more: click Draw route and add them on the map.");
    this.check(points);
  }

  /** The panel's options for `kind` ("plan" | "check"); throws what the core would refuse. */
  _options(kind) {
    const number = (id) => Number($(id).value);
    const options = { lambda: number("route-lambda"), limit: number("route-limit") };
    const { time, altitude } = this.time?.when() ?? {};
    if (altitude != null) options.altitude = altitude;
    if (time != null) {
      // Planned and checked stretch by stretch in the field of the moment the drone flies it.
      options.departure = time;
      options.speed = number("route-speed");
    }
    validateOptions(kind, options);
    $("route-when").textContent =
      time == null && altitude == null
        ? ""
        : `${time == null ? "at any time" : `departing ${new Date(time).toISOString().replace(/\.\d+Z$/, "Z")} at ${options.speed} m/s`}, ${altitude == null ? "all altitudes" : `at ${altitude} m`}`;
    return options;
  }

  _optionsChanged() {
    if (this.shown?.kind === "plan" || this.pendingKind === "plan" || this.failed?.plan) this.plan();
    else if (this.shown?.kind === "own") this.check();
    else if (this.failed?.route) this.check(this.failed.route); // a check that failed: tried again with the new options
  }

  plan() {
    let from, to, options;
    try {
      from = parseLatLon($("route-start").value, "start");
      to = parseLatLon($("route-goal").value, "goal");
      options = this._options("plan");
    } catch (e) {
      return this._status("error", e.message);
    }
    this._markEnds();
    return this._run("plan", { type: "plan", from: [from.lng, from.lat], to: [to.lng, to.lat], options });
  }

  /** Checks `route` ([lon, lat] positions), or the route on the map. */
  check(route = this.shown?.route) {
    if (!route) return this._status("error", "Nothing to check: draw a route, load one, or plan one first.");
    let options;
    try {
      options = this._options("check");
    } catch (e) {
      return this._status("error", e.message);
    }
    return this._run(route === this.shown?.route ? this.shown.kind : "own", { type: "check", route, options });
  }

  async _run(kind, message) {
    if (this.worker.busy) this.worker.cancel(); // a newer question replaces the one being worked on
    this.worker.syncLive(this.layer.getLive());
    const generation = ++this.generation;
    this.pendingKind = kind;
    const began = performance.now();
    const verb = kind === "plan" && message.type === "plan" ? "Planning" : "Checking";
    this._status("busy", `${verb}…`);
    this._markStale(`Out of date: ${verb.toLowerCase()} again with the settings now in the panel.`);
    $("route-cancel").hidden = false;
    let searched = "";
    this.worker.onProgress = (f) => { searched = f < 1 ? ` · ${Math.round(100 * f)} % of the grid searched` : ""; };
    const ticker = setInterval(() => this._status("busy", `${verb}… ${((performance.now() - began) / 1000).toFixed(1)} s${searched}`), 250);
    try {
      const reply = await this.worker.request(message);
      if (generation !== this.generation) return;
      const { departure = null, altitude = null } = message.options;
      this.show(kind, reply, message.options.limit, { time: departure, altitude });
      this._status("ready", `${verb === "Planning" ? "Planned" : "Checked"} in ${Math.round(reply.ms)} ms (worker), ${Math.round(performance.now() - began)} ms in all.`);
    } catch (e) {
      if (generation !== this.generation) return;
      if (e.name === "AbortError") {
        this._status("cancelled", "Cancelled.");
        this._markStale("Out of date: the new request was cancelled; these results are for the settings before it.");
      } else {
        const was = this.shown ? " The previous results were removed: they do not answer the settings now in the panel." : "";
        this._clearResults();
        this.failed = message.type === "plan" ? { plan: true } : { route: message.route }; // what new options re-run
        this._status("error", `${verb} failed: ${planFailureWords(e.message)}${was}`);
      }
    } finally {
      clearInterval(ticker);
      if (generation === this.generation) {
        $("route-cancel").hidden = true;
        this.pendingKind = null;
      }
    }
  }

  cancel() {
    this.generation++;
    this.worker.cancel();
    this.pendingKind = null;
    $("route-cancel").hidden = true;
    this._status("cancelled", "Cancelled.");
    this._markStale("Out of date: the new request was cancelled; these results are for the settings before it.");
  }

  clear() {
    this.generation++;
    if (this.worker.busy) this.worker.cancel();
    this.setMode(null);
    this._clearResults();
    this.failed = null;
    this.markerGroup.clearLayers(); // the start and goal go with the route
    this.picked = false;
    $("route-start").value = "";
    $("route-goal").value = "";
    $("route-cancel").hidden = true;
    this._status("idle", "");
  }

  /** Removes the route shown, its results, violations and chart. */
  _clearResults() {
    this.shown = null;
    this.routeGroup.clearLayers();
    $("route-results").replaceChildren();
    $("route-violations").replaceChildren();
    $("route-chart").hidden = true;
    $("route-readout").textContent = "";
    $("route-download").hidden = true;
  }

  /** Marks the results shown (if any) as out of date, in words, and dims their route and chart. */
  _markStale(words) {
    if (!this.shown) return;
    const results = $("route-results");
    results.dataset.stale = "true";
    let note = results.querySelector("li.route-stale");
    if (!note) {
      note = document.createElement("li");
      note.className = "route-stale";
      note.dataset.key = "stale";
      results.prepend(note);
    }
    note.textContent = words;
    this.routeGroup.eachLayer((l) => l.setStyle?.({ opacity: 0.35, dashArray: "4 6" }));
    $("route-chart").style.opacity = "0.35";
  }

  async load(file) {
    if (!file) return;
    try {
      const route = positionsOf(JSON.parse(await file.text()));
      this.map.fitBounds(latLngBounds(route.map(([lon, lat]) => [lat, lon])), { padding: [30, 30] });
      await this.check(route);
    } catch (e) {
      this._status("error", `${file.name}: ${e.message}`);
    } finally {
      $("route-file").value = "";
    }
  }

  /** Draws the route, its violations in red, the numbers and the chart. */
  show(kind, { route, report, ms }, limit, when = { time: null, altitude: null }) {
    this.shown = { kind, route, report, ms, limit, when };
    this.failed = null;
    this.routeGroup.clearLayers();
    const ll = (p) => [p[1], p[0]];
    polyline(route.map(ll), { color: COLOURS[kind], weight: 4, opacity: 0.9, className: `route-line route-${kind}` }).addTo(this.routeGroup);
    for (const v of report.violations) {
      const [a, b] = [route[v.segment], route[v.segment + 1]];
      const length = distance(a, b) || 1;
      const at = (s) => {
        const t = Math.min(1, Math.max(0, s / length));
        return [a[1] + t * (b[1] - a[1]), a[0] + t * (b[0] - a[0])];
      };
      polyline([at(v.enter), at(v.exit)], { color: COLOURS.violation, weight: 7, className: "route-violation" }).addTo(this.routeGroup);
    }
    const unknown = this.unknown ? unknownAlong(this.unknown, route, distance) : [];
    const rows = resultRows(kind, report, limit, unknown);
    const results = $("route-results");
    delete results.dataset.stale;
    results.replaceChildren(
      ...rows.map(([key, label, value]) => {
        const li = document.createElement("li");
        const b = document.createElement("b");
        b.textContent = value;
        b.dataset.key = key;
        li.append(`${label}: `, b);
        li.dataset.key = key;
        if (key === "compliant") li.dataset.state = report.compliant ? (unknown.length ? "partial" : "yes") : "no";
        return li;
      }),
    );
    $("route-violations").replaceChildren(
      ...report.violations.map((v) => {
        const li = document.createElement("li");
        li.textContent = violationText(v, limit);
        return li;
      }),
    );
    $("route-download").hidden = false;
    $("route-chart").style.opacity = "";
    if (kind === "plan") this._fit(route);
    $("route-chart").hidden = false;
    this.chart.show(report.profile, limit);
  }

  /** Marks the place of the chart's sample `i` on the route shown (null: no mark). */
  _markSample(i) {
    this.sampleMarker?.remove();
    this.sampleMarker = null;
    const { route, report } = this.shown ?? {};
    if (i == null || !route) return;
    const [lon, lat] = pointAlong(route, report.profile.distance[i]);
    const style = { radius: 9, color: "#111", weight: 3, fillColor: "#fff", fillOpacity: 1, interactive: false, className: "route-sample" };
    this.sampleMarker = circleMarker([lat, lon], style).addTo(this.routeGroup);
  }

  /** Pans and zooms the map to `route` unless it is in view already. */
  _fit(route) {
    const bounds = latLngBounds(route.map(([lon, lat]) => [lat, lon]));
    if (!this.map.getBounds().contains(bounds)) this.map.fitBounds(bounds, { padding: [30, 30], maxZoom: this.map.getZoom() });
  }

  /** Saves the route shown as a GeoJSON file (app/route-result.js). */
  download() {
    if (this.shown) saveRoute(this.shown, this.shown.when);
  }

  _status(state, message) {
    $("route-status").dataset.state = state;
    $("route-status").textContent = message;
  }
}
