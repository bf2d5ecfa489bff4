// `rgeofield tiles`: PNG pyramids in folders and PMTiles v3 archives, read back with the pmtiles
// npm reader; every tile must be renderTile's pixels, with one worker or two.
import assert from "node:assert/strict";
import { readdir, readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { pathToFileURL } from "node:url";
import { CLI, cli, decodePng, LAFAYETTE, rgeofield, tempDir } from "./cli-helpers.mjs";
import { ROOT } from "./helpers.mjs";

const require = createRequire(join(ROOT, "www", "package.json"));
const { PMTiles, TileType, Compression } = await import(pathToFileURL(require.resolve("pmtiles")).href);

const BBOX = [-86.95, 40.4, -86.88, 40.43];
const ZOOMS = [10, 13];
let tmp;
let field;

before(async () => {
  tmp = await tempDir();
  const { Field } = await rgeofield();
  field = Field.fromRGeoJSON(await readFile(LAFAYETTE, "utf8"));
});
after(() => {
  field?.free();
  return tmp?.cleanup();
});

/** The tiles meeting BBOX at ZOOMS, computed here from the tile formulas of format §4.2. */
function expectedTiles() {
  const out = [];
  for (let z = ZOOMS[0]; z <= ZOOMS[1]; z++) {
    const n = 2 ** z;
    const x = (lon) => Math.floor(((lon + 180) / 360) * n);
    const y = (lat) => Math.floor((0.5 - Math.asinh(Math.tan((lat * Math.PI) / 180)) / (2 * Math.PI)) * n);
    for (let ty = y(BBOX[3]); ty <= y(BBOX[1]); ty++) for (let tx = x(BBOX[0]); tx <= x(BBOX[2]); tx++) out.push([z, tx, ty]);
  }
  return out;
}

const tilesArgs = (out, workers) => ["tiles", LAFAYETTE, "--bbox", BBOX.join(","), "--zooms", ZOOMS.join("-"), "--out", out, "--workers", String(workers)];
const pixels = ([z, x, y]) => new Uint8Array(field.renderTile(z, x, y, { size: 256 }).buffer);

/** A PMTiles reader over a file's bytes (the pmtiles package's Source interface). */
function archive(bytes) {
  return new PMTiles({
    getKey: () => "archive",
    getBytes: async (offset, length) => ({ data: bytes.buffer.slice(bytes.byteOffset + offset, bytes.byteOffset + offset + length) }),
  });
}

test("tiles --out DIR writes DIR/z/x/y.png for every tile of the box, each renderTile's pixels", async () => {
  const dir = join(tmp.dir, "folder");
  const { code, stderr } = await cli(tilesArgs(dir, 1));
  assert.equal(code, 0, stderr);
  const tiles = expectedTiles();
  const files = [];
  for (const z of await readdir(dir)) for (const x of await readdir(join(dir, z))) for (const y of await readdir(join(dir, z, x))) files.push(`${z}/${x}/${y}`);
  assert.deepEqual(files.sort(), tiles.map(([z, x, y]) => `${z}/${x}/${y}.png`).sort());
  for (const tile of tiles) {
    const png = decodePng(await readFile(join(dir, ...tile.map(String)) + ".png"));
    assert.deepEqual(png.rgba, pixels(tile), tile.join("/"));
  }
  assert.match(stderr, new RegExp(`^${tiles.length} tiles written to `), "no progress bar when standard error is not a terminal");
});

test("tiles --out X.pmtiles: a PMTiles v3 archive the pmtiles reader reads, tiles equal to renderTile", async () => {
  const out = join(tmp.dir, "field.pmtiles");
  const { code, stderr } = await cli(tilesArgs(out, 2));
  assert.equal(code, 0, stderr);
  const bytes = await readFile(out);
  const reader = archive(bytes);
  const header = await reader.getHeader();
  assert.equal(header.specVersion, 3);
  assert.equal(header.tileType, TileType.Png);
  assert.equal(header.tileCompression, Compression.None);
  assert.equal(header.internalCompression, Compression.Gzip);
  assert.deepEqual([header.minZoom, header.maxZoom], ZOOMS);
  assert.deepEqual([header.minLon, header.minLat, header.maxLon, header.maxLat], BBOX);
  const tiles = expectedTiles();
  assert.equal(header.numAddressedTiles, tiles.length);
  const metadata = await reader.getMetadata();
  assert.equal(metadata.format, "png");
  for (const tile of tiles) {
    const got = await reader.getZxy(...tile);
    assert.ok(got, `tile ${tile.join("/")} is in the archive`);
    assert.deepEqual(decodePng(got.data).rgba, pixels(tile), tile.join("/"));
  }
  const [z, x, y] = tiles[0];
  assert.equal(await reader.getZxy(z, x + 5, y), undefined, "a tile outside the box is absent");
});

test("one worker and two write the same archive, byte for byte", async () => {
  const one = join(tmp.dir, "one.pmtiles");
  const two = join(tmp.dir, "two.pmtiles");
  assert.equal((await cli(tilesArgs(one, 1))).code, 0);
  assert.equal((await cli(tilesArgs(two, 2))).code, 0);
  assert.deepEqual(await readFile(one), await readFile(two));
});

test("on a terminal (script(1) gives the CLI one) the progress bar counts up to every tile", async (t) => {
  const { execFile } = await import("node:child_process");
  const hasScript = await new Promise((resolve) => execFile("script", ["--version"], (e) => resolve(!e)));
  if (!hasScript) return t.skip("script(1) from util-linux is not installed");
  const out = join(tmp.dir, "tty.pmtiles");
  const command = [process.execPath, CLI, ...tilesArgs(out, 1)].map((a) => `'${a}'`).join(" ");
  const stdout = await new Promise((resolve, reject) =>
    execFile("script", ["-qec", command, "/dev/null"], (e, so) => (e ? reject(e) : resolve(so))),
  );
  const total = expectedTiles().length;
  const counts = [...stdout.matchAll(/\r\[[#-]+\] (\d+)\/(\d+) tiles (\d+)%/g)].map((m) => [Number(m[1]), Number(m[2])]);
  assert.ok(counts.length >= 2, stdout);
  assert.deepEqual(counts[0], [0, total]);
  assert.deepEqual(counts.at(-1), [total, total]);
});
