// The fleet simulation (benches/fleet.mjs, tests/js/fleet.test.mjs, the page's ?demo=fleet):
// delivery requests from depots to destinations over a simulated hour; each one plans in the live
// field holding every flight filed before it (flights that have landed are removed), is checked
// flown in that field, then files its own flight. Runs wherever the rgeofield module runs (Node,
// the browser): the module is a parameter, so is the planner mode.
//
//   independent   each plan in the static field alone, ignoring the other flights (a baseline:
//                 its flights are filed too, so their conflicts are counted)
//   conservative  planRoute({ departure, speed }): clear of a track wherever the drone could meet it
//   spaceTime     planRoute({ departure, speed, spaceTime: true, repulsion }) when the package has it
//
// A request whose plan fails (a depot or destination held by another flight at the time, no
// compliant route), or whose plan leaves a depot or lands at a destination within `slot` of
// another flight filed there or at a pad nearby (`padReachOf`), is delayed on the ground by `delayStep` and planned again, at most
// `maxDelays` times; after that it is not flown (counted). The slot is the site's rule, not the
// planner's (two drones at one pad seconds apart). A space-time plan is made for the repulsion it
// is filed with and keeps clear of the flights filed before it both ways, at the pads too (format
// §8.4); when it cannot, the planner says so and the request waits (counted in `refusals`).
import { mulberry32 } from "./random.js";

/** The simulation's defaults: the drones, the field's limit, the simulated hour. */
export const FLEET_DEFAULTS = Object.freeze({
  start: Date.parse("2026-06-01T14:00:00Z"),
  span: 3600000, // ms over which the departures are spread
  speed: 15, // m/s over the ground
  limit: 0.5, // planned, checked and conflicts counted at this Ω
  lambda: 1,
  kernel: 50, // m: each filed flight's repulsion is kernel² · I
  delayStep: 10000, // ms of ground delay before planning again
  maxDelays: 30,
  slot: null, // ms between two departures from one depot, or two landings at one destination (null: slotOf)
  wait: null, // spaceTime only: { max, costPerSecond } to let the drone hover
  load: null, // Field.fromRGeoJSON's options (e.g. { coordinates: "planar" })
  cpu: null, // a CPU clock in ms (Node: process.cpuUsage), to time plans apart from the machine's load
});

export const MODES = ["independent", "conservative", "spaceTime"];

/**
 * `count` requests, sorted by departure: each from a depot to a destination of `sites`
 * (`{ depots, destinations }`, each `{ name, at: [lon, lat] }`), departures uniform over the span.
 */
export function makeRequests(sites, { count, seed = 1, start = FLEET_DEFAULTS.start, span = FLEET_DEFAULTS.span }) {
  const rand = mulberry32(seed);
  const pick = (list) => list[Math.min(list.length - 1, Math.floor(rand() * list.length))];
  const out = [];
  for (let i = 0; i < count; i++) {
    const from = pick(sites.depots);
    const to = pick(sites.destinations);
    out.push({ from: from.at, to: to.at, fromName: from.name, toName: to.name, departure: start + Math.floor(rand() * span) });
  }
  out.sort((a, b) => a.departure - b.departure);
  return out.map((r, i) => ({ ...r, id: `F${String(i + 1).padStart(4, "0")}` }));
}

/**
 * Whether this build of the package plans in space and time: a one-cell scene planned with
 * `spaceTime: true`. A package without it names the option as unknown; any other error is real.
 */
export function hasSpaceTime(rg) {
  const field = rg.Field.fromRGeoJSON({ type: "Point", coordinates: [5000, 5000] }, { coordinates: "planar" });
  try {
    field.planRoute([0, 0], [100, 0], { departure: 0, speed: 10, spaceTime: true });
    return true;
  } catch (e) {
    if (e.kind === "option" && /spaceTime/.test(e.message)) return false;
    throw e;
  } finally {
    field.free();
  }
}

const now = () => globalThis.performance.now();

/**
 * The default slot (ms): the time for a flight to get from its pad beyond where the next one's
 * field reaches the limit (kernel·√(−ln limit)), plus two kernel widths for the held vertices.
 */
export function slotOf({ kernel, limit, speed }) {
  return Math.ceil(padReachOf({ kernel, limit }) / speed) * 1000;
}

/** How near two pads share their slots (m): where one's field at the limit and two kernel widths reach. */
export function padReachOf({ kernel, limit }) {
  return kernel * Math.sqrt(-Math.log(limit)) + 2 * kernel;
}

/** The solo optimum of every request: its plan alone in the static field (no time: nothing in it moves). */
export function soloPlans(rg, staticText, requests, options = {}) {
  const o = { ...FLEET_DEFAULTS, ...options };
  const field = rg.Field.fromRGeoJSON(staticText, o.load ?? undefined);
  try {
    const cpu = o.cpu ?? (() => NaN);
    return requests.map((r) => {
      const t0 = now();
      const c0 = cpu();
      try {
        const plan = field.planRoute(r.from, r.to, { limit: o.limit, lambda: o.lambda });
        return { plan, ms: now() - t0, cpuMs: cpu() - c0 };
      } catch (e) {
        return { error: e.message, ms: now() - t0, cpuMs: cpu() - c0 };
      }
    });
  } finally {
    field.free();
  }
}

/** The route's legs as flown: `[{ positions, departure }]`, split at its hovers (`properties.waits`). */
export function legsOf(plan, departure, speed, lengthOf) {
  const positions = plan.geometry.coordinates;
  const waits = new Map((plan.properties.waits ?? []).map((w) => [w.vertex, w.seconds]));
  const legs = [];
  let first = 0;
  let t = departure;
  for (let i = 1; i < positions.length; i++) {
    if (i === positions.length - 1 || waits.has(i)) {
      const leg = positions.slice(first, i + 1);
      legs.push({ positions: leg, departure: t });
      t += (lengthOf(leg) / speed) * 1000 + (waits.get(i) ?? 0) * 1000;
      first = i;
    }
  }
  return { legs, arrival: t };
}

/** One mode's simulation over the requests, step by step (the page runs it a step at a time). */
export class FleetRun {
  /**
   * `rg`: the rgeofield module; `staticText`: the city's RGeoJSON; `solo`: soloPlans' answer (the
   * independent mode flies these); `options`: FLEET_DEFAULTS overrides.
   */
  constructor(rg, staticText, mode, requests, solo, options = {}) {
    if (!MODES.includes(mode)) throw new Error(`mode must be one of ${MODES.join(", ")}, found "${mode}"`);
    this.o = { ...FLEET_DEFAULTS, ...options };
    this.rg = rg;
    this.mode = mode;
    this.requests = requests;
    this.solo = solo;
    const load = (text) => rg.Field.fromRGeoJSON(text, this.o.load ?? undefined);
    this.static = load(staticText);
    this.live = load(staticText); // flights in the air or yet to leave
    this.ledger = load(staticText); // every flight filed, never removed: conflicts
    this.next = 0;
    this.results = [];
    this.landings = []; // { id, arrival } of the flights in the live field
    this.planMs = []; // every planRoute call of this mode (wall time)
    this.planCpuMs = []; // the same calls' CPU time (NaN without a CPU clock)
    this.planOk = []; // whether that call returned a plan (a failed one is often quick: the start is held)
    this.cpu = this.o.cpu ?? (() => NaN);
    this.slot = this.o.slot ?? slotOf(this.o);
    this.padReach = padReachOf(this.o);
    this.padEvents = []; // { at, t }: the departures and landings filed
    // Why plans were refused before each ground delay: the planner's "filed, it would conflict
    // with flight …" (space-time plans), any other no-route, a pad's slot taken.
    this.refusals = { conflict: 0, noRoute: 0, slot: 0 };
  }

  get done() {
    return this.next >= this.requests.length;
  }

  /** The options of this mode's planRoute for a flight leaving at `departure`. */
  planOptions(departure) {
    const { limit, lambda, speed, wait } = this.o;
    const base = { limit, lambda, departure, speed };
    if (this.mode !== "spaceTime") return base;
    // Planned for the repulsion it is filed with: filed, it keeps clear of the earlier flights both ways.
    const st = { ...base, spaceTime: true, repulsion: this.repulsion() };
    return wait ? { ...st, wait } : st;
  }

  /** The repulsion each flight is filed with: kernel² · I. */
  repulsion() {
    const k2 = this.o.kernel ** 2;
    return [[k2, 0], [0, k2]];
  }

  /** Flights landed before `time` leave the live field. */
  expireBefore(time) {
    const keep = [];
    for (const f of this.landings) {
      if (f.arrival < time) this.live.remove(f.id);
      else keep.push(f);
    }
    this.landings = keep;
  }

  /** Metres (plane units in `planar`) between two pads: near enough apart, the core's measure is not needed. */
  padDistance(a, b) {
    if (this.static.coordinates === "planar") return Math.hypot(b[0] - a[0], b[1] - a[1]);
    const rad = Math.PI / 180;
    const x = (b[0] - a[0]) * rad * Math.cos(((a[1] + b[1]) / 2) * rad);
    return this.rg.earthRadius() * Math.hypot(x, (b[1] - a[1]) * rad);
  }

  /**
   * Whether a flight leaving `r.from` at `departure` and landing at `r.to` at `arrival` keeps the
   * slot: no other departure or landing within `slot` ms at a pad within `padReach` of either.
   */
  keepsSlots(r, departure, arrival) {
    const clear = (at, t) => this.padEvents.every((e) => Math.abs(e.t - t) >= this.slot || this.padDistance(e.at, at) >= this.padReach);
    return clear(r.from, departure) && clear(r.to, arrival);
  }

  /** Records a filed flight's departure and landing at their pads. */
  holdPads(r, departure, arrival) {
    this.padEvents.push({ at: r.from, t: departure }, { at: r.to, t: arrival });
  }

  /**
   * Plans request `r`, delaying it on the ground while planning fails or a pad's slot is taken:
   * `{ plan, departure, delays, check }` or `{ error }`. The independent mode flies its solo plan
   * as asked (it knows nothing of the others).
   */
  planWithDelays(r, solo) {
    if (this.mode === "independent") {
      this.planMs.push(solo.ms);
      this.planCpuMs.push(solo.cpuMs);
      this.planOk.push(Boolean(solo.plan));
      if (!solo.plan) return { error: solo.error };
      return { plan: solo.plan, departure: r.departure, delays: 0, check: this.flownCheck(solo.plan, r.departure) };
    }
    let error = null;
    for (let delays = 0; delays <= this.o.maxDelays; delays++) {
      const departure = r.departure + delays * this.o.delayStep;
      const t0 = now();
      const c0 = this.cpu();
      let plan;
      try {
        plan = this.live.planRoute(r.from, r.to, this.planOptions(departure));
      } catch (e) {
        if (e.kind !== "no-route") throw e;
        error = e.message;
        this.refusals[/would conflict with filed flight/.test(e.message) ? "conflict" : "noRoute"]++;
        continue;
      } finally {
        this.planMs.push(now() - t0);
        this.planCpuMs.push(this.cpu() - c0);
        this.planOk.push(plan !== undefined);
      }
      const check = this.flownCheck(plan, departure);
      if (this.keepsSlots(r, departure, check.arrival)) return { plan, departure, delays, check };
      this.refusals.slot++;
      error = `a pad's slot is taken (another flight leaves or lands within ${this.slot / 1000} s)`;
    }
    return { error };
  }

  /** The flown check of a flight in the live field, leg by leg (hovers split it): compliant, max Ω. */
  flownCheck(plan, departure) {
    const { limit, lambda, speed } = this.o;
    const lengthOf = (positions) => this.static.checkRoute(positions, { lambda: 0 }).length;
    const { legs, arrival } = legsOf(plan, departure, speed, lengthOf);
    let maxValue = 0;
    for (const leg of legs) {
      const c = this.live.checkRoute(leg.positions, { limit, lambda, departure: leg.departure, speed });
      maxValue = Math.max(maxValue, c.maxValue);
    }
    return { compliant: maxValue < limit, maxValue, arrival };
  }

  /** The next request: planned, checked flown, filed. Returns its result. */
  step() {
    const r = this.requests[this.next++];
    const solo = this.solo[this.next - 1];
    this.expireBefore(r.departure);
    const t0 = now();
    const planned = this.planWithDelays(r, solo);
    const ms = now() - t0;
    if (planned.error) {
      const result = { id: r.id, request: r, flown: false, error: planned.error, ms, live: this.live.liveIds.length };
      this.results.push(result);
      return result;
    }
    const { plan, departure, delays, check } = planned;
    this.holdPads(r, departure, check.arrival);
    const flight = { departure, speed: this.o.speed, repulsion: this.repulsion() };
    this.live.fileFlight(r.id, plan, flight);
    this.ledger.fileFlight(r.id, plan, flight);
    this.landings.push({ id: r.id, arrival: check.arrival });
    const inStatic = this.static.checkRoute(plan, { limit: this.o.limit, lambda: this.o.lambda });
    const result = {
      id: r.id, request: r, flown: true, plan, departure, delays, arrival: check.arrival, ms,
      compliant: check.compliant, maxValue: check.maxValue,
      length: inStatic.length, cost: inStatic.cost, waits: plan.properties.waits ?? [],
      live: this.live.liveIds.length,
    };
    this.results.push(result);
    return result;
  }

  /** Runs every request left. */
  runAll() {
    while (!this.done) this.step();
    return this;
  }

  /** The pairs of filed flights in each other's field at or above the limit (Field.conflicts). */
  conflicts() {
    return this.ledger.conflicts({ limit: this.o.limit });
  }

  free() {
    for (const f of [this.static, this.live, this.ledger]) f.free();
  }
}
