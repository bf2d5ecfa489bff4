// Time to all tiles drawn by the three map layers with 0, 1, 2 and 4 tile workers, in headless
// Chromium (playwright-core driving /usr/bin/chromium; the dev server on 127.0.0.1; the harness
// page of the e2e tests, tests/e2e/adapters-page.js, its map 1920×1080 CSS px, devicePixelRatio 1).
//
//   bash scripts/build.sh          # once: pkg/ is what the dev server serves
//   node benches/pool.mjs [--runs 2] [--units 10000] [--workers 0,1,2,4] [--libraries leaflet,maplibre,openlayers]
//
// The field: --units points uniform over the viewport around z14 tile 4236/6177 (viewportScene of
// benches/scenes.mjs, 250 m kernels), given to the layer as JSON text. For each library and
// worker count, a new page: the map centred on that tile at z14 with the layer (`workers: N`; 0
// draws on the main thread), then, once every tile is drawn, `setData` of the same JSON again as a
// new text (a new field: parsed on the main thread with `workers: 0`, in every worker with the
// pool, none on the main thread) timed to the end of the last tile
// drawn ("tiledraw" events), --runs times; and the longest main-thread task of those runs
// (PerformanceObserver "longtask": tasks over 50 ms; 0 when none). "first view": from the call
// making the map to its last tile, workers started and the wasm loaded in each. Prints one table;
// the median of the runs.
import { availableParallelism, loadavg } from "node:os";
import { launchBrowser, startDevServer } from "../tests/e2e/browser.mjs";
import { gotoHarness, openHarness } from "../tests/e2e/harness.mjs";
import { TILE, viewportScene } from "./scenes.mjs";

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const RUNS = Number(arg("runs", 2));
const UNITS = Number(arg("units", 10000));
const WORKERS = arg("workers", "0,1,2,4").split(",").map(Number);
const LIBRARIES = arg("libraries", "leaflet,maplibre,openlayers").split(",");

/** Runs in the page: the first view, then `runs` setData of the same text; the times and the longest task. */
async function measure([lib, view, text, options, runs]) {
  // The end of the last tile drawn, once the layer is idle.
  const lastTile = () => {
    const { layer } = window.harness;
    return new Promise((resolve) => {
      let last = 0;
      let tiles = 0;
      const onTile = (e) => {
        last = Math.max(last, e.start + e.duration);
        tiles++;
      };
      layer.on("tiledraw", onTile);
      let calm = 0;
      const check = () => {
        calm = layer.isDrawing() ? 0 : calm + 1;
        if (calm < 3) return void setTimeout(check, 20);
        (layer.off ?? layer.un).call(layer, "tiledraw", onTile); // OpenLayers: un
        resolve({ last, tiles });
      };
      setTimeout(check, 20);
    });
  };
  const t0 = performance.now();
  await window.start(lib, { ...view, data: text, options });
  const firstDone = performance.now() - t0;
  const times = [];
  const tasks = [];
  const observer = new PerformanceObserver((list) => tasks.push(...list.getEntries().map((e) => e.duration)));
  observer.observe({ type: "longtask" });
  // Where the longest animation frame's time went: its scripts (source, function, invoker).
  let frame = null;
  const frames = new PerformanceObserver((list) => {
    for (const f of list.getEntries()) if (f.duration > (frame?.duration ?? 0)) frame = f;
  });
  frames.observe({ type: "long-animation-frame" });
  let tiles = 0;
  for (let i = 0; i < runs; i++) {
    const done = lastTile();
    const start = performance.now();
    // A new text each run (trailing spaces: the same JSON), so that every renderer parses it anew.
    window.harness.layer.setData(text + " ".repeat(i + 1));
    const { last, tiles: n } = await done;
    times.push(last - start);
    tiles = n;
  }
  observer.disconnect();
  frames.disconnect();
  const scripts = (frame?.scripts ?? []).map((x) => ({ what: `${x.sourceURL.split("/").pop() || "(page)"} ${x.sourceFunctionName} (${x.invoker})`, ms: x.duration }));
  scripts.sort((a, b) => b.ms - a.ms);
  const inScripts = scripts.reduce((sum, x) => sum + x.ms, 0);
  const where = frame
    ? `${frame.duration.toFixed(0)} ms: ${scripts.slice(0, 3).map((x) => `${x.what} ${x.ms.toFixed(0)} ms`).join(", ") || "no script"}; outside scripts ${(frame.duration - inScripts).toFixed(0)} ms`
    : "none";
  return { firstDone, times, tiles, longest: Math.max(0, ...tasks), where };
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor((xs.length - 1) / 2)];

const loadAtStart = loadavg();
const text = JSON.stringify(viewportScene(UNITS));
const view = { z: TILE.z, x: TILE.x + 0.5, y: TILE.y + 0.5 };
const dev = await startDevServer({ tiles: "none" });
const chrome = await launchBrowser({ webgl: true });
const rows = [];
try {
  for (const lib of LIBRARIES) {
    for (const workers of WORKERS) {
      process.stderr.write(`${lib}, ${workers} workers…\n`);
      const context = await chrome.browser.newContext({ viewport: { width: 1920, height: 1080 }, deviceScaleFactor: 1 });
      const page = await openHarness(context, dev, { width: 1920, height: 1080 });
      const problems = [];
      page.on("pageerror", (e) => problems.push(e.message));
      page.on("crash", () => problems.push("the page crashed"));
      page.on("console", (m) => m.type() === "error" && problems.push(m.text()));
      await gotoHarness(page, dev);
      const options = { workers, opacity: 1, liveInterval: 0 };
      const m = await page.evaluate(measure, [lib, view, text, options, RUNS]).catch((e) => {
        throw new Error(`${lib}, ${workers} workers: ${e.message}; the page reported: ${problems.join("; ")}`);
      });
      await context.close();
      if (problems.length) throw new Error(`${lib}: the page reported: ${problems.join("; ")}`);
      rows.push({ lib, workers, ...m, time: median(m.times) });
    }
  }
} finally {
  await chrome.close();
  await dev.close();
}

const base = new Map(rows.filter((r) => r.workers === 0).map((r) => [r.lib, r.time]));
console.log("| library | workers | tiles | all tiles drawn, setData (ms, median) | × workers 0 | runs (ms) | longest main-thread task (ms) | first view (ms) |");
console.log("|---|---:|---:|---:|---:|---|---:|---:|");
for (const r of rows) {
  const ratio = base.has(r.lib) ? (r.time / base.get(r.lib)).toFixed(2) : "–";
  console.log(`| ${r.lib} | ${r.workers} | ${r.tiles} | ${r.time.toFixed(0)} | ${ratio} | ${r.times.map((t) => t.toFixed(0)).join(", ")} | ${r.longest.toFixed(0)} | ${r.firstDone.toFixed(0)} |`);
}
console.log("\nThe longest animation frame of each row's runs (long-animation-frame: its scripts, by time):");
for (const r of rows) console.log(`- ${r.lib}, ${r.workers} workers: ${r.where}`);
console.log(`\n${UNITS} units, 1920×1080 CSS px at z14, devicePixelRatio 1, ${RUNS} runs; ${availableParallelism()} cores; load average at the start ${loadAtStart.map((l) => l.toFixed(2)).join(", ")}, at the end ${loadavg().map((l) => l.toFixed(2)).join(", ")}; ${new Date().toISOString()}.`);
