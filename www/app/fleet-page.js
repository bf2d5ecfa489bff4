// The fleet mode of the page (?demo=fleet): plays the fleet simulation (app/fleet-sim.js) over the
// bundled city (data/columbus.rgeojson, data/columbus-sites.json) on the map. Flights appear as
// they are filed: each one's route, and its predicted track as a temporary field of the layer
// (layer.upsert); the slider moves the time (layer.setAt), and the drones in the air then are
// marked. Then the independent baseline runs on the same requests (its conflicts are reported).
//
//   ?demo=fleet&flights=N   requests (default 40, at most 1 000) over `minutes`
//   &minutes=M              the span of the departures (default 10)
//   &seed=S                 the requests' seed (default 1)
//   &tiles=none | URL       the base map (default OpenStreetMap; the dev server's /config.json)
import { circleMarker, layerGroup, map as leafletMap, polyline, tileLayer } from "leaflet";
import init, * as rg from "rgeofield";
import { fieldLayer } from "rgeofield/leaflet";
import { buildPanel, clockText, progressText, resultLines, showResults } from "./fleet-panel.js";
import { FLEET_DEFAULTS, FleetRun, hasSpaceTime, legsOf, makeRequests, soloPlans } from "./fleet-sim.js";
import { summarize } from "./fleet-stats.js";
import { positionAt, trackFeature, trackOf } from "./fleet-track.js";
import { OSM_ATTRIBUTION, OSM_TILES } from "./settings.js";

const STEP_MS = 10000; // the slider's step
const PLAY_EVERY = 250; // ms between two steps of Play
const VIEW = [39.955, -83.0, 12];

function readQuery() {
  const q = new URLSearchParams(location.search);
  const whole = (key, fallback, max) => {
    if (!q.has(key)) return fallback;
    const n = Number(q.get(key));
    if (!(Number.isInteger(n) && n >= 1 && n <= max)) throw new Error(`?${key} must be a whole number from 1 to ${max}, found "${q.get(key)}"`);
    return n;
  };
  return { flights: whole("flights", 40, 1000), minutes: whole("minutes", 10, 60), seed: whole("seed", 1, 2 ** 31), tiles: q.get("tiles") };
}

async function fetchText(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return response.text();
}

async function tilesSetting(fromQuery) {
  if (fromQuery) return fromQuery;
  try {
    const config = await (await fetch("/config.json")).json();
    return config.tiles ?? OSM_TILES;
  } catch {
    return OSM_TILES;
  }
}

/** The time slider over [start, end], its label and what is in the air then. */
class FleetClock {
  constructor(ui, layer, start, onMove) {
    Object.assign(this, { ui, layer, start, end: start, time: start, onMove, timer: null });
    ui.slider.addEventListener("input", () => this.set(this.start + Number(ui.slider.value) * STEP_MS));
    ui.play.addEventListener("click", () => (this.timer ? this.pause() : this.playOn()));
  }

  extend(end) {
    this.end = Math.max(this.end, end);
    this.ui.slider.max = String(Math.ceil((this.end - this.start) / STEP_MS));
  }

  set(time) {
    this.time = Math.min(Math.max(time, this.start), this.end);
    this.ui.slider.value = String(Math.round((this.time - this.start) / STEP_MS));
    this.ui.slider.setAttribute("aria-valuetext", clockText(this.time));
    this.ui.clock.textContent = clockText(this.time);
    this.layer.setAt({ time: this.time });
    this.onMove(this.time);
  }

  playOn() {
    this.ui.play.textContent = "Pause";
    this.ui.play.setAttribute("aria-pressed", "true");
    this.timer = setInterval(() => (this.time >= this.end ? this.pause() : this.set(this.time + STEP_MS)), PLAY_EVERY);
  }

  pause() {
    clearInterval(this.timer);
    this.timer = null;
    this.ui.play.textContent = "Play";
    this.ui.play.setAttribute("aria-pressed", "false");
  }
}

/** Draws the filed flights: routes, tracks in the layer, the drones in the air at the clock's time. */
class FleetDrawing {
  constructor(map, layer, ui) {
    Object.assign(this, { map, layer, ui, tracks: new Map() });
    this.routes = layerGroup().addTo(map);
    this.drones = layerGroup().addTo(map);
  }

  file(result, track) {
    const { id, request } = result;
    this.tracks.set(id, track);
    this.layer.upsert(id, trackFeature(track, { name: `Flight ${id}: ${request.fromName} to ${request.toName}`, kernel: FLEET_DEFAULTS.kernel }));
    polyline(result.plan.geometry.coordinates.map(([lon, lat]) => [lat, lon]), { color: "#1f4e9c", weight: 1.5, opacity: 0.6, interactive: false }).addTo(this.routes);
  }

  /** Marks the drones in the air at `time`; returns how many. */
  showAt(time) {
    this.drones.clearLayers();
    let n = 0;
    for (const track of this.tracks.values()) {
      const at = positionAt(track, time);
      if (!at) continue;
      n += 1;
      circleMarker([at[1], at[0]], { radius: 4, color: "#000", weight: 1, fillColor: "#ffd400", fillOpacity: 1, interactive: false }).addTo(this.drones);
    }
    this.ui.now.textContent = this.tracks.size ? `At ${clockText(time)}: ${n} drone${n === 1 ? "" : "s"} in the air, ${this.tracks.size} flights filed.` : "No flight filed yet.";
    return n;
  }
}

function addSites(map, sites) {
  const mark = (s, color) => circleMarker([s.at[1], s.at[0]], { radius: 5, color, weight: 2, fillOpacity: 0.2 }).bindTooltip(s.name).addTo(map);
  for (const s of sites.depots) mark(s, "#00664d");
  for (const s of sites.destinations) mark(s, "#7a2e8a");
}

/** Runs the simulation a request per task (the page stays responsive), drawing each flight filed. */
function play(run, drawing, clock, ui, total) {
  const lengthOf = (positions) => run.static.checkRoute(positions, { lambda: 0 }).length;
  return new Promise((resolve, reject) => {
    const next = () => {
      try {
        if (run.done) return resolve();
        const r = run.step();
        if (r.flown) {
          const { legs } = legsOf(r.plan, r.departure, run.o.speed, lengthOf);
          const track = trackOf(legs, run.o.speed, run.o.kernel, lengthOf);
          drawing.file(r, track);
          clock.extend(track.times[track.times.length - 1]);
          clock.set(r.departure);
        }
        ui.status.textContent = progressText(run.next, total, drawing.tracks.size);
        setTimeout(next, 0);
      } catch (e) {
        reject(e);
      }
    };
    next();
  });
}

export async function startFleet() {
  await init();
  const query = readQuery();
  const [text, sitesText, tiles] = await Promise.all([fetchText("data/columbus.rgeojson"), fetchText("data/columbus-sites.json"), tilesSetting(query.tiles)]);
  const sites = JSON.parse(sitesText);
  const ui = buildPanel(document.getElementById("panel"), { city: sites.city, count: query.flights });
  const map = leafletMap("map", { zoomControl: true }).setView(VIEW.slice(0, 2), VIEW[2]);
  if (tiles !== "none") tileLayer(tiles, { attribution: OSM_ATTRIBUTION, maxZoom: 19 }).addTo(map);
  const layer = fieldLayer(text, { ramp: "prototype", opacity: 0.6 }).addTo(map);
  addSites(map, sites);
  const spaceTime = hasSpaceTime(rg);
  const mode = spaceTime ? "spaceTime" : "conservative";
  ui.planner.textContent = spaceTime
    ? "Planner: space-time (a flight may pass behind another where that one has already gone)."
    : "Planner: conservative (space-time planning is not in this build of the package: each flight keeps clear of a track wherever it could meet it).";
  const options = { span: query.minutes * 60000 };
  const requests = makeRequests(sites, { count: query.flights, seed: query.seed, span: options.span });
  const drawing = new FleetDrawing(map, layer, ui);
  const clock = new FleetClock(ui, layer, FLEET_DEFAULTS.start, (t) => drawing.showAt(t));
  const fleet = { mode, requests, summary: null, independent: null };
  window.rgeofieldDemo = { map, layer, fleet, drawing, clock };
  ui.status.dataset.state = "loading";
  ui.status.textContent = "Planning each flight's solo optimum…";
  await new Promise((r) => setTimeout(r, 0));
  const solo = soloPlans(rg, text, requests, options);
  const run = new FleetRun(rg, text, mode, requests, solo, options);
  await play(run, drawing, clock, ui, query.flights);
  fleet.summary = summarize(run, run.conflicts());
  run.free();
  ui.status.textContent = "Planning the same flights independently, for comparison…";
  await new Promise((r) => setTimeout(r, 0));
  const independent = new FleetRun(rg, text, "independent", requests, solo, options).runAll();
  fleet.independent = summarize(independent, independent.conflicts());
  independent.free();
  showResults(ui.results, resultLines(fleet.summary, fleet.independent));
  ui.status.dataset.state = "ready";
  ui.status.textContent = `Done: ${fleet.summary.flights} flights filed, ${fleet.summary.conflicts} conflicts. Move the time slider, or press Play.`;
  clock.set(FLEET_DEFAULTS.start);
  fleet.done = true;
}
