// Fleet simulation in wasm (Node): N delivery requests over one simulated hour in the bundled city
// (www/data/columbus.rgeojson, its depots and destinations in www/data/columbus-sites.json), each
// planned in the live field holding every flight filed before it, checked flown there, then filed
// (www/app/fleet-sim.js). Baselines in the same run, on the same requests: independent planning
// (each plan alone in the static field; how many conflicts) and, when the package plans in space
// and time, the conservative planner (how much longer).
//
// Usage: node benches/fleet.mjs [--n 1000] [--seed 1] [--mode spaceTime|conservative|independent]
//                               [--minutes 60] [--wait SECONDS] [--quick] [--json FILE]
//                               [--no-baselines] [--routes FILE]
//   (build first: bash scripts/build.sh; RGEOFIELD_PKG=DIR runs another build of the package)
//   --mode   the collaborative mode (default: spaceTime when the package has it, else conservative)
//   --wait   spaceTime only: let the drone hover up to this many seconds (costPerSecond 1)
//   --minutes  the span of the departures (default one hour)
//   --quick  40 requests over 10 minutes
//   --no-baselines  the collaborative mode alone (the baselines are the slow part of a long run)
//   --routes  write the collaborative mode's flights (id, departure, route, hovers, cost, or why
//             not flown) to FILE as JSON: two builds fly the same plans when their files are equal
import { readFileSync, writeFileSync } from "node:fs";
import { availableParallelism, loadavg } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { FLEET_DEFAULTS, FleetRun, hasSpaceTime, makeRequests, slotOf, soloPlans } from "../www/app/fleet-sim.js";
import { summarize } from "../www/app/fleet-stats.js";

/** The process's CPU time (user + system), ms: plan times apart from how loaded the machine is. */
const cpuMs = () => {
  const { user, system } = process.cpuUsage();
  return (user + system) / 1000;
};

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const PKG = process.env.RGEOFIELD_PKG ? resolve(process.env.RGEOFIELD_PKG) : join(ROOT, "pkg");

function args(argv) {
  const a = { n: 1000, seed: 1, mode: null, wait: 0, minutes: 60, quick: false, json: null, baselines: true, routes: null };
  for (let i = 2; i < argv.length; i++) {
    const k = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
      return argv[++i];
    };
    if (k === "--quick") a.quick = true;
    else if (k === "--no-baselines") a.baselines = false;
    else if (k === "--n") a.n = Number(value());
    else if (k === "--seed") a.seed = Number(value());
    else if (k === "--mode") a.mode = value();
    else if (k === "--wait") a.wait = Number(value());
    else if (k === "--minutes") a.minutes = Number(value());
    else if (k === "--json") a.json = value();
    else if (k === "--routes") a.routes = value();
    else throw new Error(`unknown argument ${k} (see the usage at the top of benches/fleet.mjs)`);
  }
  if (!(Number.isInteger(a.n) && a.n > 0)) throw new Error("--n must be a positive whole number");
  if (!(Number.isInteger(a.seed) && a.seed >= 0)) throw new Error("--seed must be a whole number ≥ 0");
  if (!(a.wait >= 0)) throw new Error("--wait must be a number of seconds ≥ 0");
  if (!(a.minutes > 0 && a.minutes <= 1440)) throw new Error("--minutes must be a number of minutes in (0, 1440]");
  if (a.quick) a.n = Math.min(a.n, 40);
  return a;
}

const pct = (x) => (Number.isFinite(x) ? `${(100 * x + 0).toFixed(2).replace(/^-0\.00$/, "0.00")} %` : "–");
const ms = (x) => (Number.isFinite(x) ? `${x.toFixed(0)} ms` : "–");

function row(s) {
  return `| ${s.mode} | ${s.flights} of ${s.requests} | ${s.conflicts} (${s.conflictingFlights} flights) | ${s.compliant} of ${s.flights} | ${pct(s.costOverhead.mean)} / ${pct(s.costOverhead.p95)} | ${pct(s.lengthOverhead.mean)} / ${pct(s.lengthOverhead.p95)} | ${ms(s.plannedMs.p50)} / ${ms(s.plannedMs.p95)} | ${ms(s.plannedCpuMs.p50)} / ${ms(s.plannedCpuMs.p95)} (${s.plannedMs.calls}) | ${ms(s.planCpuMs.p50)} / ${ms(s.planCpuMs.p95)} (${s.planMs.calls}) | ${s.delayed} (by ${Number.isFinite(s.delaySeconds.meanOfDelayed) ? s.delaySeconds.meanOfDelayed.toFixed(0) : 0} s on average) |`;
}

/** A conflict of a collaborative mode in words: who, when, where, and the two flights. */
function describeConflict(c, run, start) {
  const flight = (id) => {
    const r = run.results.find((x) => x.id === id);
    return `${id} ${r.request.fromName} → ${r.request.toName}, leaves +${((r.departure - start) / 1000).toFixed(1)} s, lands +${((r.arrival - start) / 1000).toFixed(1)} s`;
  };
  const where = c.positions.map(([x, y]) => `${x.toFixed(5)},${y.toFixed(5)}`).join(" / ");
  return `${c.a} and ${c.b} at +${((c.time - start) / 1000).toFixed(1)} s (${c.aInB ? "a in b's field" : ""}${c.aInB && c.bInA ? ", " : ""}${c.bInA ? "b in a's field" : ""}), Ω ${c.maxValue.toFixed(3)} at ${where}; ${flight(c.a)}; ${flight(c.b)}`;
}

/** The flights of a run as flown (or why not), for comparing builds. */
const routesOf = (run) =>
  run.results.map((r) => ({ id: r.id, flown: r.flown, departure: r.departure, cost: r.cost, route: r.plan?.geometry.coordinates, waits: r.waits, error: r.error }));

function runMode(rg, text, mode, requests, solo, options, start, routes = null) {
  const t0 = performance.now();
  const run = new FleetRun(rg, text, mode, requests, solo, options);
  while (!run.done) {
    const r = run.step();
    if (run.next % 100 === 0) console.error(`  ${mode}: ${run.next} of ${requests.length} requests, ${r.live} flights live, ${((performance.now() - t0) / 1000).toFixed(0)} s`);
  }
  const conflicts = run.conflicts();
  const summary = { ...summarize(run, conflicts, { start }), seconds: (performance.now() - t0) / 1000 };
  if (mode !== "independent") summary.conflictList = conflicts.map((c) => describeConflict(c, run, start));
  if (routes) writeFileSync(routes, `${JSON.stringify(routesOf(run))}\n`);
  run.free();
  return summary;
}

async function main() {
  const a = args(process.argv);
  const rg = await import(pathToFileURL(join(PKG, "node/index.js")).href);
  const text = readFileSync(join(ROOT, "www/data/columbus.rgeojson"), "utf8");
  const sites = JSON.parse(readFileSync(join(ROOT, "www/data/columbus-sites.json"), "utf8"));
  const spaceTime = hasSpaceTime(rg);
  const mode = a.mode ?? (spaceTime ? "spaceTime" : "conservative");
  if (mode === "spaceTime" && !spaceTime) throw new Error("--mode spaceTime: this build of the package has no space-time planning (planRoute does not know spaceTime)");
  const span = a.quick ? 600000 : a.minutes * 60000;
  const start = FLEET_DEFAULTS.start;
  const options = { span, wait: a.wait > 0 ? { max: a.wait, costPerSecond: 1 } : null, cpu: cpuMs };
  const requests = makeRequests(sites, { count: a.n, seed: a.seed, start, span });
  console.log(`Fleet simulation: ${sites.city}, ${a.n} requests over ${span / 60000} min, seed ${a.seed}; ${sites.depots.length} depots, ${sites.destinations.length} destinations; package ${PKG}`);
  console.log(`Space-time planning: ${spaceTime ? "present in this package" : "ABSENT from this package (planRoute does not know spaceTime): the collaborative mode is the conservative planner, and there is no space-time row"}`);
  console.log(`Node ${process.version}, ${availableParallelism()} cores, load average ${loadavg().map((x) => x.toFixed(2)).join(" ")} at start`);
  const t0 = performance.now();
  const solo = soloPlans(rg, text, requests, options);
  const soloFailed = solo.filter((s) => !s.plan).length;
  console.log(`Solo optima: ${requests.length - soloFailed} planned, ${soloFailed} without a route, ${((performance.now() - t0) / 1000).toFixed(0)} s`);
  const modes = [mode, ...(a.baselines ? ["conservative", "independent"].filter((m) => m !== mode) : [])];
  const summaries = [];
  for (const m of modes) {
    const s = runMode(rg, text, m, requests, solo, options, start, m === mode ? a.routes : null);
    summaries.push(s);
    console.log(`  ${m}: ${s.flights} flown, ${s.conflicts} conflicts, ${s.seconds.toFixed(0)} s`);
  }
  console.log(`\nLimit ${FLEET_DEFAULTS.limit} (planned, checked flown and conflicts counted at it), λ ${FLEET_DEFAULTS.lambda}, ${FLEET_DEFAULTS.speed} m/s, filed flights' kernel ${FLEET_DEFAULTS.kernel} m, ground delay ${FLEET_DEFAULTS.delayStep / 1000} s × at most ${FLEET_DEFAULTS.maxDelays}, pad slot ${slotOf(FLEET_DEFAULTS) / 1000} s\n`);
  console.log("| mode | flown | conflicts | flown checks compliant | cost overhead mean / p95 | length overhead mean / p95 | plans made: wall p50 / p95 | CPU p50 / p95 (plans) | every call, failed ones too: CPU p50 / p95 (calls) | delayed on the ground |");
  console.log("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
  for (const s of summaries) console.log(row(s));
  for (const s of summaries) for (const line of s.conflictList ?? []) console.log(`${s.mode} conflict: ${line}`);
  console.log("\nPlans refused, each followed by a ground delay: filed, it would conflict with an earlier flight (space-time) / no route / a pad's slot taken:");
  for (const s of summaries) console.log(`  ${s.mode}: ${s.refusals.conflict} / ${s.refusals.noRoute} / ${s.refusals.slot}`);
  console.log("\nFlights in the live field (the most in each 5 minutes of departures):");
  for (const s of summaries) console.log(`  ${s.mode}: ${s.live.join(" ")}`);
  console.log(`\nLoad average ${loadavg().map((x) => x.toFixed(2)).join(" ")} at the end; total ${((performance.now() - t0) / 1000).toFixed(0)} s`);
  if (a.json) writeFileSync(a.json, `${JSON.stringify({ args: a, spaceTime, summaries }, null, 1)}\n`);
}

main().catch((e) => {
  console.error(`fleet.mjs: ${e.message}`);
  process.exit(1);
});
