// Frames per second while panning the demo page, with and without live agents, in headless
// Chromium (playwright-core driving /usr/bin/chromium; the dev server on 127.0.0.1; no base map).
//
//   bash scripts/build.sh          # once: pkg/ (the wasm, the layer) is what the dev server serves
//   node benches/pan_fps.mjs [--seconds 12] [--agents 1000] [--static 10000] [--workers 0,default] [--pan step|drag]
//
// Each scene opens www/index.html?demo=agents&agents=N&static=S&play=1 (backend and plain files
// off, so the field is the S synthetic units plus the 63 filed demo tracks; with --static 0 the
// dev server's bundled data instead, its LAR backend and data files on; the simulation's clock
// starts at 15:00Z, after those tracks' windows, and runs at real speed; each agent reports a
// 10-vertex track once a second through layer.upsert), waits until every agent has reported,
// then pans the map continuously (map.panBy of 4 px every animation frame, the direction turning
// once every 8 s, so new tiles keep coming in at the edges: every frame a whole move, "moveend"
// included; with --pan drag as a user pans instead, the pointer dragging the map 4 px a frame in
// drags of a second, one "moveend" per drag) for --seconds and measures in the
// page: the timestamps of requestAnimationFrame (frames), the layer's tile counters (drawnTiles:
// every tile drawn, new ones included; redrawnTiles: re-queued by changes), its batches ("redraw"
// events) and snapshot rebuilds ("shownchange"), the simulation's reports, and long animation
// frames (PerformanceObserver, when the browser has it).
// Each scene runs once per --workers value (?workers=N: the layer's tile workers, 0 drawing on the
// main thread; "default": the package's pool). The longest main-thread task (PerformanceObserver
// "longtask", over 50 ms; 0 when none) while the page loads (up to the panning) and while it pans.
// The baseline is the same page with 0 agents, in the same run. Prints one table, whether the
// layer held a Field on the main thread at the end, and (on stderr) the longest long animation
// frame of the loading and of the panning with its top scripts; the load average.
import { loadavg } from "node:os";
import { launchBrowser, startDevServer } from "../tests/e2e/browser.mjs";

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const SECONDS = arg("seconds", 12);
const AGENTS = arg("agents", 1000);
const STATIC = arg("static", 10000);
const START = "2026-06-01T15:00:00Z";
const i = process.argv.indexOf("--workers");
const WORKERS = (i > 0 ? process.argv[i + 1] : "0,default").split(",");
const p = process.argv.indexOf("--pan");
const PAN = p > 0 ? process.argv[p + 1] : "step";
if (PAN !== "step" && PAN !== "drag") throw new Error(`--pan takes step or drag, found ${PAN}`);

/**
 * Runs in the page before its scripts: records its long tasks, and the long animation frames'
 * scripts (where the time went: source, function, how it was invoked).
 */
function recordLongTasks() {
  window.__longTasks = [];
  window.__frames = [];
  new PerformanceObserver((list) => window.__longTasks.push(...list.getEntries().map((e) => e.duration))).observe({ type: "longtask", buffered: true });
  if (!PerformanceObserver.supportedEntryTypes?.includes("long-animation-frame")) return;
  new PerformanceObserver((list) => {
    for (const f of list.getEntries()) {
      const scripts = f.scripts
        .map((x) => ({ what: `${x.sourceURL.split("/").pop() || "(page)"} ${x.sourceFunctionName || ""} (${x.invoker})`.replace("  ", " "), ms: x.duration }))
        .sort((a, b) => b.ms - a.ms);
      window.__frames.push({ duration: f.duration, blocking: f.blockingDuration, scripts: scripts.slice(0, 3), render: f.duration - scripts.reduce((sum, x) => sum + x.ms, 0) });
    }
  }).observe({ type: "long-animation-frame", buffered: true });
}

/** The longest long animation frame of `frames`, in words: its length and its top scripts. */
function longestFrame(frames) {
  const f = frames.reduce((a, b) => (b.duration > (a?.duration ?? 0) ? b : a), null);
  if (!f) return "none";
  const scripts = f.scripts.map((x) => `${x.what} ${x.ms.toFixed(0)} ms`).join(", ") || "no script";
  return `${f.duration.toFixed(0)} ms: ${scripts}; the rest (style, layout, paint, idle waits) ${Math.max(0, f.render).toFixed(0)} ms`;
}

/**
 * Runs in the page: pans for `ms` (`pan` "step": map.panBy every frame; "drag": the pointer drags
 * the map, driven from outside: dragLoop), returns the measures.
 */
function panAndMeasure([ms, pan]) {
  const { map, layer, sim } = window.rgeofieldDemo;
  const frames = [];
  const long = [];
  let observer = null;
  if (PerformanceObserver.supportedEntryTypes?.includes("long-animation-frame")) {
    observer = new PerformanceObserver((list) => long.push(...list.getEntries().map((e) => e.duration)));
    observer.observe({ type: "long-animation-frame" });
  }
  const redraws = [];
  let rebuilds = 0;
  const onRedraw = (e) => redraws.push(e.duration);
  const onShown = () => rebuilds++;
  layer.on("redraw", onRedraw);
  layer.on("shownchange", onShown);
  const before = { drawn: layer.drawnTiles, redrawn: layer.redrawnTiles, upserts: sim.upserts };
  const loadingTasks = window.__longTasks.splice(0);
  const loadingFrames = window.__frames.splice(0);
  return new Promise((done) => {
    const t0 = performance.now();
    const step = (t) => {
      frames.push(t);
      const angle = (2 * Math.PI * (t - t0)) / 8000;
      if (pan === "step") map.panBy([4 * Math.cos(angle), 4 * Math.sin(angle)], { animate: false });
      if (t - t0 < ms) return requestAnimationFrame(step);
      observer?.disconnect();
      layer.off("redraw", onRedraw);
      layer.off("shownchange", onShown);
      const seconds = (frames.at(-1) - frames[0]) / 1000;
      done({
        frames,
        seconds,
        drawn: (layer.drawnTiles - before.drawn) / seconds,
        redrawn: (layer.redrawnTiles - before.redrawn) / seconds,
        upserts: (sim.upserts - before.upserts) / seconds,
        long: observer ? long : null,
        batches: redraws.length / seconds,
        rebuilds: rebuilds / seconds,
        tiles: Object.keys(layer._tiles).length,
        loadingTask: Math.max(0, ...loadingTasks),
        panningTask: Math.max(0, ...window.__longTasks),
        loadingFrame: loadingFrames,
        panningFrame: window.__frames.splice(0),
        // The layer's Field on the main thread: none while its field lives in the workers only.
        mainField: layer._core._field !== null,
      });
    };
    requestAnimationFrame(step);
  });
}

function summary(name, workers, m) {
  const gaps = m.frames.slice(1).map((t, i) => t - m.frames[i]).sort((a, b) => a - b);
  // The worst 1-second window: the fewest frames that begin within any second of the run.
  let worst = Infinity;
  for (let i = 0, j = 0; i < m.frames.length && m.frames[i] + 1000 <= m.frames.at(-1); i++) {
    while (j < m.frames.length && m.frames[j] < m.frames[i] + 1000) j++;
    worst = Math.min(worst, j - i);
  }
  const p95 = gaps[Math.floor(0.95 * (gaps.length - 1))];
  return {
    scene: name,
    workers,
    "mean fps": (gaps.length / m.seconds).toFixed(1),
    "worst 1 s (frames)": String(worst),
    "p95 frame (ms)": p95.toFixed(1),
    "max frame (ms)": gaps.at(-1).toFixed(1),
    "long frames": m.long ? String(m.long.length) : "n/a",
    "tiles drawn/s": m.drawn.toFixed(1),
    "of them re-drawn/s": m.redrawn.toFixed(1),
    "batches/s": m.batches.toFixed(1),
    "snapshots/s": m.rebuilds.toFixed(1),
    "upserts/s": m.upserts.toFixed(0),
    "longest task loading (ms)": m.loadingTask.toFixed(0),
    "longest task panning (ms)": m.panningTask.toFixed(0),
    "Field on the main thread": m.mainField ? "yes" : "no",
  };
}

/**
 * Pans as a user does, for `ms`: the pointer pressed at the map's centre, moved 4 px per frame
 * (the direction turning once every 8 s, as the "step" pan) for a second, released; again. The
 * map moves with every pointer move and ends each move (moveend, the loads) once per drag.
 */
async function dragLoop(page, ms) {
  const [cx, cy] = [640, 400];
  const t0 = Date.now();
  while (Date.now() - t0 < ms) {
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    let [x, y] = [cx, cy];
    const start = Date.now();
    while (Date.now() - start < 1000 && Date.now() - t0 < ms) {
      const angle = (2 * Math.PI * (Date.now() - t0)) / 8000;
      [x, y] = [x - 4 * Math.cos(angle), y - 4 * Math.sin(angle)];
      await page.mouse.move(x, y);
      await page.evaluate(() => new Promise(requestAnimationFrame));
    }
    await page.mouse.up();
  }
}

async function scene(chrome, dev, agents, workers) {
  const context = await chrome.browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  page.on("console", (m) => m.type() === "error" && problems.push(m.text()));
  await page.addInitScript(recordLongTasks);
  const pool = workers === "default" ? "" : `&workers=${workers}`;
  // --static 0: the dev server's bundled data (its LAR backend and data files) instead of synthetic units.
  const data = STATIC > 0 ? `backend=none&data=none&static=${STATIC}` : "";
  const query = `?tiles=none&${data}&demo=agents&agents=${agents}&play=1&start=${START}${pool}`;
  await page.goto(`${dev.url}${query}`);
  // Every agent has reported (at least one full round), and the tiles of the first view are drawn.
  await page.waitForFunction((n) => {
    const d = window.rgeofieldDemo;
    return d?.sim?.running && d.sim.upserts >= 2 * n && !d.layer.isLoading();
  }, agents, { timeout: 120000, polling: 100 });
  await page.waitForTimeout(2000);
  const measured = page.evaluate(panAndMeasure, [SECONDS * 1000, PAN]);
  if (PAN === "drag") await dragLoop(page, SECONDS * 1000);
  const m = await measured;
  await context.close();
  if (problems.length) throw new Error(`the page reported: ${problems.join("; ")}`);
  process.stderr.write(`  longest frame loading ${longestFrame(m.loadingFrame)}\n  longest frame panning ${longestFrame(m.panningFrame)}\n`);
  return m;
}

const loadAtStart = loadavg();
const dev = await startDevServer({ tiles: "none" });
const chrome = await launchBrowser();
try {
  const rows = [];
  for (const workers of WORKERS) {
    for (const agents of [0, AGENTS]) {
      const name = `${agents} agents, ${STATIC > 0 ? `${STATIC} static units` : "the bundled data"}`;
      process.stderr.write(`${name}, workers ${workers}: panning ${SECONDS} s…\n`);
      const m = await scene(chrome, dev, agents, workers);
      rows.push(summary(name, workers, m));
    }
  }
  const keys = Object.keys(rows[0]);
  const width = keys.map((k) => Math.max(k.length, ...rows.map((r) => r[k].length)));
  const line = (cells) => `| ${cells.map((c, i) => (i === 0 ? c.padEnd(width[i]) : c.padStart(width[i]))).join(" | ")} |`;
  console.log(line(keys));
  console.log(`|${width.map((w, i) => (i === 0 ? `${"-".repeat(w + 1)}-` : `${"-".repeat(w + 1)}:`)).join("|")}|`);
  for (const r of rows) console.log(line(keys.map((k) => r[k])));
  console.log(`\nChromium headless (software compositing), 1280×800 CSS px, devicePixelRatio 1; ${SECONDS} s of panning per scene (${PAN === "drag" ? "pointer drags of 1 s" : "map.panBy every frame"}); ${new Date().toISOString()}; load average at the start ${loadAtStart.map((l) => l.toFixed(2)).join(", ")}, at the end ${loadavg().map((l) => l.toFixed(2)).join(", ")}.`);
} finally {
  await chrome.close();
  await dev.close();
}
