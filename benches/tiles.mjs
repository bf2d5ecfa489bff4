// `rgeofield tiles` benchmark: the bundled Lafayette data rendered over Tippecanoe County,
// Indiana, zooms 8–14, into a PMTiles archive, with 1 and 2 workers; tiles per second of the
// whole command (process start, load, render, PNG encoding, archive), median of RUNS, and the CPU
// seconds the command used (its threads together).
// Usage: node benches/tiles.mjs [--quick]   (build first: bash scripts/build.sh)
import { execFileSync } from "node:child_process";
import { mkdtempSync, rmSync, statSync } from "node:fs";
import { cpus, tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { tilesOf } from "../pkg/cli/tile-grid.js";

const ROOT = fileURLToPath(new URL("..", import.meta.url));
const CLI = join(ROOT, "pkg", "cli", "main.js");
const DATA = join(ROOT, "www", "data", "lafayette.rgeojson");
// Tippecanoe County's extent (US Census county boundary), rounded out to 0.001°.
const BBOX = [-87.096, 40.214, -86.694, 40.563];
const ZOOMS = [8, 14];
const RUNS = process.argv.includes("--quick") ? 1 : 5;

const middle = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/**
 * Runs the command and returns the CPU seconds (user + system) it and its threads used: bash's
 * `times` reports its children's. On a busy machine this, not the wall time, is the work done.
 */
function cpuSeconds(args) {
  const quoted = [process.execPath, ...args].map((a) => `'${a}'`).join(" ");
  const out = execFileSync("bash", ["-c", `${quoted} >/dev/null 2>&1; times`], { encoding: "utf8" });
  const children = out.trim().split("\n").at(-1).split(/\s+/);
  const secs = (t) => {
    const m = /^(\d+)m([\d.]+)s$/.exec(t);
    return m ? Number(m[1]) * 60 + Number(m[2]) : NaN;
  };
  return secs(children[0]) + secs(children[1]);
}

const dir = mkdtempSync(join(tmpdir(), "rgeofield-bench-tiles-"));
const tiles = tilesOf(BBOX, ZOOMS).length;
console.log(`rgeofield tiles: ${tiles} tiles (z${ZOOMS[0]}–${ZOOMS[1]}, bbox ${BBOX.join(",")}), ${cpus().length} cores, Node ${process.version}, median of ${RUNS}`);
try {
  for (const workers of [1, 2]) {
    const out = join(dir, `w${workers}.pmtiles`);
    const args = [CLI, "tiles", DATA, "--bbox", BBOX.join(","), "--zooms", ZOOMS.join("-"), "--out", out, "--workers", String(workers)];
    const seconds = [];
    const cpu = [];
    for (let run = 0; run < RUNS; run++) {
      const start = process.hrtime.bigint();
      cpu.push(cpuSeconds(args));
      seconds.push(Number(process.hrtime.bigint() - start) / 1e9);
    }
    const median = middle(seconds);
    const size = statSync(out).size;
    console.log(
      `  --workers ${workers}: ${median.toFixed(2)} s, ${Math.round(tiles / median)} tiles/s (runs ${seconds.map((s) => s.toFixed(2)).join(", ")} s); CPU ${middle(cpu).toFixed(2)} s; archive ${(size / 1024).toFixed(0)} KiB`,
    );
  }
} finally {
  rmSync(dir, { recursive: true, force: true });
}
