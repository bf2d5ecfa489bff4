// The demo's simulated agents (?demo=agents): drones flying closed loops at constant speed. Once a
// second of simulated time each agent reports its position and a predicted track (a LineString
// of TRACK_VERTICES positions, one every TRACK_STEP s, with `properties.times`) through
// layer.upsert, expiring EXPIRES_AFTER s after its last predicted time; its temporary units move
// with it. The reports of one second are spread over that second (agent i at i/N of it) and done
// REPORT_BUDGET_MS at most per task, so a thousand agents do not stall a frame. The clock runs at
// real speed while started (the time control's Play) and stands still otherwise; a position is a
// function of the time alone, so the clock may jump (the slider).
import { earthRadius } from "rgeofield";
import { mulberry32 } from "./random.js";
import { inTasks } from "./tasks.js";

/** Metres per degree of latitude on the core's sphere (format §2). */
const metresPerDegree = () => (earthRadius() * Math.PI) / 180;

/** Seconds between two predicted positions, and how many a track has. */
export const TRACK_STEP = 10;
export const TRACK_VERTICES = 10;
/** A report's units expire this many seconds after its last predicted time. */
export const EXPIRES_AFTER = 5;
/** Each agent's kernel: 120 m (m²). */
export const AGENT_REPULSION = [[14400, 0], [0, 14400]];
/** ms of reports per task at most, and ms between two tasks. */
const REPORT_BUDGET_MS = 4;
const TICK_MS = 10;

/**
 * The first agents: loops in the demo view, kept clear of the three drones of
 * data/agents.rgeojson (their tracks and the crossings the time test checks).
 */
const FIXED = [
  { lon: -86.995, lat: 40.49, radius: 400, speed: 10 },
  { lon: -86.99, lat: 40.457, radius: 450, speed: 12 },
  { lon: -86.945, lat: 40.458, radius: 500, speed: 15 },
  { lon: -86.945, lat: 40.495, radius: 350, speed: 9 },
  { lon: -86.965, lat: 40.455, radius: 300, speed: 11 },
];
/** Where further agents fly: loop centres uniform in this box around the demo view (degrees). */
const SPREAD = { lon: -86.975, lat: 40.475, dLon: 0.06, dLat: 0.04 };
const NATO = ["Alpha", "Bravo", "Charlie", "Delta", "Echo", "Foxtrot", "Golf", "Hotel", "India", "Juliett"];

const iso = (ms) => new Date(ms).toISOString();

/** `count` agents: the FIXED loops first, then seeded random ones. */
export function makeAgents(count, seed = 1) {
  const rng = mulberry32(seed);
  const agents = [];
  for (let i = 0; i < count; i++) {
    const fixed = FIXED[i];
    const loop = fixed ?? {
      lon: SPREAD.lon + SPREAD.dLon * (2 * rng() - 1),
      lat: SPREAD.lat + SPREAD.dLat * (2 * rng() - 1),
      radius: 300 + 1200 * rng(),
      speed: 8 + 12 * rng(),
    };
    const name = i < NATO.length ? `Live ${NATO[i]}` : `Live ${i + 1}`;
    agents.push({ id: `agent-${i + 1}`, name, ...loop, phase: 2 * Math.PI * (fixed ? i / FIXED.length : rng()), dir: i % 2 ? -1 : 1 });
  }
  return agents;
}

/** [lon, lat] of an agent at `ms` (ms since 1970). */
export function positionAt(agent, ms) {
  const angle = agent.phase + (agent.dir * agent.speed * (ms / 1000)) / agent.radius;
  const east = agent.radius * Math.cos(angle);
  const north = agent.radius * Math.sin(angle);
  const m = metresPerDegree();
  return [agent.lon + east / (m * Math.cos((agent.lat * Math.PI) / 180)), agent.lat + north / m];
}

/** The report of an agent at `ms`: a predicted track from its position then. */
export function trackAt(agent, ms) {
  const coordinates = [];
  const times = [];
  for (let k = 0; k < TRACK_VERTICES; k++) {
    const t = ms + 1000 * TRACK_STEP * k;
    coordinates.push(positionAt(agent, t));
    times.push(iso(t));
  }
  return {
    type: "Feature",
    properties: { name: agent.name, agent: agent.id, times },
    geometry: { type: "LineString", coordinates, repulsion: AGENT_REPULSION },
  };
}

/** When a report made at `ms` expires (ms). */
export const expiresOf = (ms) => ms + 1000 * (TRACK_STEP * (TRACK_VERTICES - 1) + EXPIRES_AFTER);

export class AgentSimulation {
  /** `layer`: the FieldLayer reported to; `count` agents; `start`: the clock's first instant (ms). */
  constructor(layer, { count = 5, start, seed = 1 } = {}) {
    this.layer = layer;
    this.agents = makeAgents(count, seed);
    this.now = start;
    this.running = false;
    /** Reports made, and the ones the layer refused (each logged). */
    this.upserts = 0;
    this.failures = 0;
    this._listeners = new Set();
    this._timer = null;
    this._next = 0; // the agent whose report is due next
    this._round = 0; // ms: the start of the second whose reports are being made
    this._tick = this._tick.bind(this);
  }

  /** Calls fn(ms) whenever the clock moves. */
  onTick(fn) {
    this._listeners.add(fn);
  }

  /** Every agent reports at `ms` (now, in one go); the clock goes there. */
  reportAll(ms = this.now) {
    this.now = ms;
    for (const agent of this.agents) this._report(agent, ms);
    this._expire(ms);
    this._emit();
  }

  /**
   * Every agent reports at `ms`, in tasks (app/tasks.js: a thousand reports at once would be a
   * long task); the clock goes there. Resolves when all have reported.
   */
  async reportAllInTasks(ms = this.now) {
    this.now = ms;
    await inTasks(this.agents, (agent) => this._report(agent, ms));
    this._expire(ms);
    this._emit();
  }

  /** Moves the stopped clock to `ms` and has every agent report there (tests, the console). */
  advanceTo(ms) {
    if (this.running) this.stop();
    this.reportAll(ms);
  }

  /** Runs the clock at real speed from `ms` (default: where it stands). */
  start(ms = this.now) {
    this.stop();
    this.running = true;
    this.now = ms;
    this._wall = performance.now();
    this._from = ms;
    this._round = ms;
    this._next = 0;
    this._timer = setTimeout(this._tick, 0);
  }

  stop() {
    clearTimeout(this._timer);
    this._timer = null;
    this.running = false;
  }

  /** When agent i reports in the round starting at `round` (ms): i/N of the way through it. */
  _dueAt(i, round) {
    return round + (1000 * i) / this.agents.length;
  }

  _tick() {
    this._timer = null;
    if (!this.running) return;
    this.now = this._from + (performance.now() - this._wall);
    const start = performance.now();
    const n = this.agents.length;
    // Reports fallen more than a round behind are made at their time in the current round.
    if (this.now - this._round >= 2000) this._round = Math.floor((this.now - this._from) / 1000) * 1000 + this._from - 1000;
    while (n && this._dueAt(this._next, this._round) <= this.now && performance.now() - start < REPORT_BUDGET_MS) {
      this._report(this.agents[this._next], this._dueAt(this._next, this._round));
      if (++this._next === n) {
        this._next = 0;
        this._round += 1000;
        this._expire(this.now);
      }
    }
    if (!n && this.now - this._round >= 1000) this._round += 1000;
    this._emit();
    this._timer = setTimeout(this._tick, TICK_MS);
  }

  // The layer's async changes: with the tile pool they go to its workers, no Field on the main thread.
  _report(agent, ms) {
    this.upserts++;
    this.layer.upsertAsync(agent.id, trackAt(agent, ms), { expires: expiresOf(ms) }).catch((e) => {
      if (e.name === "AbortError") return; // the layer left its map: the report is kept, drawn when it is back
      this.upserts--;
      this.failures++;
      console.warn(`agent ${agent.id}: report refused: ${e.message}`);
    });
  }

  _expire(ms) {
    this.layer.expireAsync(ms).catch((e) => e.name !== "AbortError" && console.warn(`agents: expire failed: ${e.message}`));
  }

  _emit() {
    for (const fn of this._listeners) fn(this.now);
  }
}
