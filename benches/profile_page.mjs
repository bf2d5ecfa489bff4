// A CPU profile of the demo page's main thread while it pans with live agents (Chrome DevTools
// Protocol, Profiler domain), in headless Chromium: the functions with the most self time, and
// the scripts they belong to. What benches/pan_fps.mjs's long tasks are made of.
//
//   bash scripts/build.sh
//   node benches/profile_page.mjs [--agents 1000] [--static 0] [--seconds 6] [--workers default|0] [--events]
//
// --static 0 loads the dev server's bundled data (LAR backend and data files); --static N the N
// synthetic units instead. Prints the top 25 functions by self time while panning. --events
// records a trace instead (Tracing domain) and prints the main thread's trace events by self
// time (the browser's own work too: style, layout, paint, canvas, not only scripts).
import { launchBrowser, startDevServer } from "../tests/e2e/browser.mjs";

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const AGENTS = Number(arg("agents", 1000));
const STATIC = Number(arg("static", 0));
const SECONDS = Number(arg("seconds", 6));
const WORKERS = arg("workers", "default");
const EVENTS = process.argv.includes("--events");

const dev = await startDevServer({ tiles: "none" });
const chrome = await launchBrowser();
try {
  const context = await chrome.browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const data = STATIC > 0 ? `backend=none&data=none&static=${STATIC}` : "";
  const pool = WORKERS === "default" ? "" : `&workers=${WORKERS}`;
  await page.goto(`${dev.url}?tiles=none&${data}&demo=agents&agents=${AGENTS}&play=1&start=2026-06-01T15:00:00Z${pool}`);
  await page.waitForFunction((n) => window.rgeofieldDemo?.sim?.running && window.rgeofieldDemo.sim.upserts >= 2 * n, AGENTS, { timeout: 120000, polling: 100 });
  await page.waitForTimeout(1000);
  const cdp = await context.newCDPSession(page);
  const pan = () =>
    page.evaluate(async (ms) => {
      const { map } = window.rgeofieldDemo;
      const t0 = performance.now();
      while (performance.now() - t0 < ms) {
        const a = (2 * Math.PI * (performance.now() - t0)) / 8000;
        map.panBy([4 * Math.cos(a), 4 * Math.sin(a)], { animate: false });
        await new Promise(requestAnimationFrame);
      }
    }, SECONDS * 1000);
  if (EVENTS) {
    const events = [];
    cdp.on("Tracing.dataCollected", (d) => events.push(...d.value));
    const complete = new Promise((resolve) => cdp.once("Tracing.tracingComplete", resolve));
    const categories = ["devtools.timeline", "disabled-by-default-devtools.timeline", "blink", "v8.execute", "toplevel"];
    await cdp.send("Tracing.start", { traceConfig: { includedCategories: categories }, transferMode: "ReportEvents" });
    await pan();
    await cdp.send("Tracing.end");
    await complete;
    printEvents(events);
    await context.close();
    process.exit(0);
  }
  await cdp.send("Profiler.enable");
  await cdp.send("Profiler.setSamplingInterval", { interval: 500 });
  await cdp.send("Profiler.start");
  await pan();
  const { profile } = await cdp.send("Profiler.stop");
  // Self time per node: the samples that fell in it, times the mean interval.
  const counts = new Map();
  for (const id of profile.samples) counts.set(id, (counts.get(id) ?? 0) + 1);
  const interval = (profile.endTime - profile.startTime) / 1000 / profile.samples.length; // ms
  const self = new Map();
  for (const node of profile.nodes) {
    const f = node.callFrame;
    const key = `${f.functionName || "(anonymous)"} ${f.url.split("/").pop()}:${f.lineNumber + 1}`;
    self.set(key, (self.get(key) ?? 0) + (counts.get(node.id) ?? 0) * interval);
  }
  const total = profile.samples.length * interval;
  const top = [...self].sort((a, b) => b[1] - a[1]).slice(0, 25);
  console.log(`${SECONDS} s panning, ${AGENTS} agents, ${STATIC > 0 ? `${STATIC} static units` : "bundled data"}, workers ${WORKERS}: ${total.toFixed(0)} ms profiled`);
  for (const [key, ms] of top) console.log(`${ms.toFixed(0).padStart(7)} ms  ${key}`);
  await context.close();
} finally {
  await chrome.close();
  await dev.close();
}

/**
 * The renderer's main thread's complete events ("X") by self time (an event's duration less that
 * of the events directly inside it), the 25 largest, and the time inside tasks in all.
 */
function printEvents(events) {
  const names = new Map(events.filter((e) => e.name === "thread_name").map((e) => [`${e.pid}:${e.tid}`, e.args.name]));
  const main = new Set([...names].filter(([, n]) => n === "CrRendererMain").map(([k]) => k));
  const mine = events.filter((e) => e.ph === "X" && e.dur > 0 && main.has(`${e.pid}:${e.tid}`)).sort((a, b) => a.ts - b.ts || b.dur - a.dur);
  const self = new Map();
  const open = []; // the events enclosing the current one, outermost first
  let tasks = 0;
  for (const e of mine) {
    while (open.length && open.at(-1).ts + open.at(-1).dur <= e.ts) open.pop();
    const parent = open.at(-1);
    if (parent) parent.inner += e.dur;
    else tasks += e.dur;
    open.push({ ts: e.ts, dur: e.dur, inner: 0, name: e.name });
    e.frame = open.at(-1);
  }
  for (const e of mine) self.set(e.name, (self.get(e.name) ?? 0) + Math.max(0, e.frame.dur - e.frame.inner));
  console.log(`${SECONDS} s panning, ${AGENTS} agents, ${STATIC > 0 ? `${STATIC} static units` : "bundled data"}, workers ${WORKERS}: ${(tasks / 1000).toFixed(0)} ms in the main thread's outermost events`);
  for (const [name, us] of [...self].sort((a, b) => b[1] - a[1]).slice(0, 25)) console.log(`${(us / 1000).toFixed(0).padStart(7)} ms  ${name}`);
}
