// A heavy moment of the fleet simulation, written out for a profiler: runs the space-time mode
// of benches/fleet.mjs (same requests, same defaults) for its first K requests and keeps the
// slowest planRoute calls (CPU time; first those that made a plan, then those that did not) with the live field as it was at each: the flights filed
// in it, in filing order, and the call's arguments. `cargo bench --bench profile_plan -- fleet
// FILE SCENE RUNS` files them into the city natively and plans the call RUNS times.
//
// Usage: node benches/fleet_scene.mjs [--n 1000] [--seed 1] [--minutes 60] [--requests 150]
//                                     [--keep 3] [--out target/fleet-scene.json]
//   (build first: bash scripts/build.sh; RGEOFIELD_PKG=DIR runs another build of the package)
import { readFileSync, writeFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { FLEET_DEFAULTS, FleetRun, makeRequests } from "../www/app/fleet-sim.js";

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "..");
const PKG = process.env.RGEOFIELD_PKG ? resolve(process.env.RGEOFIELD_PKG) : join(ROOT, "pkg");

function args(argv) {
  const a = { n: 1000, seed: 1, minutes: 60, requests: 150, keep: 3, out: join(ROOT, "target/fleet-scene.json") };
  for (let i = 2; i < argv.length; i++) {
    const k = argv[i];
    if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
    const v = argv[++i];
    if (k === "--out") a.out = v;
    else if (["--n", "--seed", "--minutes", "--requests", "--keep"].includes(k)) a[k.slice(2)] = Number(v);
    else throw new Error(`unknown argument ${k} (see the usage at the top of benches/fleet_scene.mjs)`);
  }
  return a;
}

const cpuMs = () => {
  const { user, system } = process.cpuUsage();
  return (user + system) / 1000;
};

async function main() {
  const a = args(process.argv);
  const rg = await import(pathToFileURL(join(PKG, "node/index.js")).href);
  const text = readFileSync(join(ROOT, "www/data/columbus.rgeojson"), "utf8");
  const sites = JSON.parse(readFileSync(join(ROOT, "www/data/columbus-sites.json"), "utf8"));
  const span = a.minutes * 60000;
  const requests = makeRequests(sites, { count: a.n, seed: a.seed, start: FLEET_DEFAULTS.start, span });
  const run = new FleetRun(rg, text, "spaceTime", requests, [], { span });
  // The live field's flights as filed (a Map keeps the filing order; an upsert is not used).
  const filed = new Map();
  const live = run.live;
  const [file, remove, plan] = [live.fileFlight, live.remove, live.planRoute].map((f) => f.bind(live));
  live.fileFlight = (id, route, flight) => {
    filed.set(id, { id, route, flight });
    return file(id, route, flight);
  };
  live.remove = (id) => {
    filed.delete(id);
    return remove(id);
  };
  // The slowest calls that made a plan, and apart the slowest that did not (refused: start or
  // goal held, or every plan found would conflict filed).
  let slowest = { made: [], failed: [] };
  let calls = 0;
  live.planRoute = (from, to, options) => {
    const c0 = cpuMs();
    let result;
    try {
      result = plan(from, to, options);
      return result;
    } finally {
      const ms = cpuMs() - c0;
      const request = run.requests[run.next - 1].id;
      const outcome = result ? { cost: result.properties.cost, vertices: result.geometry.coordinates.length } : null;
      const list = result ? "made" : "failed";
      const kept = slowest[list];
      if (kept.length < a.keep || ms > kept[kept.length - 1].ms) {
        kept.push({ ms, call: calls, request, from, to, options, outcome, flights: [...filed.values()] });
        slowest[list] = kept.sort((x, y) => y.ms - x.ms).slice(0, a.keep);
      }
      calls++;
    }
  };
  while (!run.done && run.next < a.requests) run.step();
  const scenes = [...slowest.made, ...slowest.failed];
  writeFileSync(a.out, `${JSON.stringify({ args: a, scenes })}\n`);
  for (const [i, s] of scenes.entries())
    console.log(`scene ${i}: ${s.request} (call ${s.call}): ${s.ms.toFixed(0)} ms CPU, ${s.flights.length} flights filed, ${s.outcome ? `cost ${s.outcome.cost}` : "no plan"}`);
  console.log(`${calls} calls over ${run.next} requests; written to ${a.out}`);
  run.free();
}

main().catch((e) => {
  console.error(`fleet_scene.mjs: ${e.message}`);
  process.exit(1);
});
