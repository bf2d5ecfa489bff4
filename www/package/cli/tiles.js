// `rgeofield tiles FILE --bbox W,S,E,N --zooms Z0-Z1 --out DIR | OUT.pmtiles`: a pyramid of PNG
// tiles of the field, as DIR/z/x/y.png files or as one PMTiles v3 archive.
import { createHash } from "node:crypto";
import { mkdir, writeFile } from "node:fs/promises";
import { availableParallelism } from "node:os";
import { basename, dirname, join } from "node:path";
import { bbox, integer, parseCommand, UsageError, zooms } from "./args.js";
import { loadField, readText } from "./load.js";
import { writePmtiles } from "./pmtiles.js";
import { progressBar } from "./progress.js";
import { TILE_OPTIONS, tileOptions } from "./render.js";
import { renderTiles } from "./tile-pool.js";
import { tilesOf } from "./tile-grid.js";

export const summary = "render a pyramid of PNG tiles into a folder or a PMTiles archive";

export const help = `Usage: rgeofield tiles FILE --bbox W,S,E,N --zooms Z0-Z1 --out DIR|OUT.pmtiles [options]

Renders every Web Mercator tile meeting the box (degrees) at the zooms given, from the
restrictions in FILE, as PNG: into DIR/Z/X/Y.png, or, for an --out ending in .pmtiles, into one
PMTiles v3 archive (identical tiles stored once) that MapLibre GL JS, OpenLayers and Leaflet
read through the pmtiles library. A progress bar is drawn on standard error when it is a
terminal.

Options:
  --bbox W,S,E,N  the box, in degrees (latitudes within ±85.0511)
  --zooms Z0-Z1   the zooms, 0–24 (one zoom: Z)
  --out PATH      a folder, or a file ending in .pmtiles
  --workers N     threads rendering, 1–64 (default: the cores less one, at least 1; 1 renders
                  in this thread)
  --size N        tile side in pixels (default 256)
  --ramp NAME     prototype (default), heat or viridis
  -h, --help      this help

Exit status: 0 written, 1 a file that could not be loaded or written, 2 bad arguments.`;

/** The most tiles one run writes (a PMTiles archive is assembled in memory, each distinct tile once). */
const MAX_TILES = 1_000_000;

export async function run(argv, io) {
  const parsed = parseCommand(argv, {
    options: { ...TILE_OPTIONS, bbox: { type: "string" }, zooms: { type: "string" }, out: { type: "string" }, workers: { type: "string" } },
    positionals: ["FILE"],
  });
  if (!parsed) return io.out(help);
  const { values } = parsed;
  for (const name of ["bbox", "zooms", "out"]) {
    if (values[name] === undefined) throw new UsageError(`--${name} is required`);
  }
  const box = bbox(values.bbox);
  const range = zooms(values.zooms);
  const workers = values.workers === undefined ? Math.max(1, availableParallelism() - 1) : integer(values.workers, "--workers", 1, 64);
  const options = tileOptions(values);
  const tiles = tilesOf(box, range);
  if (tiles.length > MAX_TILES) throw new UsageError(`the box holds ${tiles.length} tiles at these zooms, more than ${MAX_TILES}: ask for fewer zooms or a smaller box`);
  const [file] = parsed.positionals;
  const text = await readText(file);
  (await loadField(file)).free(); // load errors are reported here, before any worker starts
  const archive = values.out.endsWith(".pmtiles");
  const bar = progressBar(tiles.length, { stream: io.stderr });
  const written = archive ? [] : null;
  const contents = new Map(); // SHA-256 of the PNG → the one Buffer kept for it (uniform tiles repeat)
  const writes = [];
  await renderTiles(text, tiles, {
    workers,
    options,
    onTile: ([z, x, y], png) => {
      bar.tick();
      if (archive) written.push({ z, x, y, data: shared(contents, png) });
      else writes.push(writeTile(join(values.out, `${z}`, `${x}`, `${y}.png`), png));
    },
  });
  await Promise.all(writes);
  bar.done();
  if (archive) {
    const metadata = { name: basename(file), description: "rgeofield potential field", type: "overlay", format: "png", tileSize: options.size };
    await mkdir(dirname(values.out), { recursive: true });
    await writeFile(values.out, writePmtiles(written, { bounds: box, zooms: range, metadata }));
  }
  io.err(`${tiles.length} tiles written to ${values.out}`);
  return 0;
}

/** One Buffer per distinct content, so that an archive of repeated tiles holds each once in memory. */
function shared(contents, png) {
  const key = createHash("sha256").update(png).digest("base64");
  const kept = contents.get(key);
  if (kept) return kept;
  contents.set(key, png);
  return png;
}

async function writeTile(path, png) {
  await mkdir(dirname(path), { recursive: true });
  await writeFile(path, png);
}
