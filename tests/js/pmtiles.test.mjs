// The PMTiles v3 writer of the CLI (pkg/cli/pmtiles.js) read back by the pmtiles npm reader:
// TileIds, leaf directories when the root would pass 16 384 bytes, identical tiles stored once
// and runs of them folded into one entry.
import assert from "node:assert/strict";
import { createRequire } from "node:module";
import { join } from "node:path";
import { test } from "node:test";
import { pathToFileURL } from "node:url";
import { mulberry32 } from "../../www/app/random.js";
import { PKG, ROOT } from "./helpers.mjs";

const require = createRequire(join(ROOT, "www", "package.json"));
const pmtiles = await import(pathToFileURL(require.resolve("pmtiles")).href);
const { tileId, writePmtiles } = await import(pathToFileURL(join(PKG, "cli", "pmtiles.js")).href);

function reader(bytes) {
  return new pmtiles.PMTiles({
    getKey: () => "archive",
    getBytes: async (offset, length) => ({ data: bytes.buffer.slice(bytes.byteOffset + offset, bytes.byteOffset + offset + length) }),
  });
}

const META = { bounds: [-180, -85, 180, 85], metadata: { format: "png" } };

test("tileId agrees with the pmtiles reader's zxyToTileId on every tile to zoom 7 and samples to 20", () => {
  for (let z = 0; z <= 7; z++) {
    for (let x = 0; x < 2 ** z; x++) for (let y = 0; y < 2 ** z; y++) assert.equal(tileId(z, x, y), pmtiles.zxyToTileId(z, x, y));
  }
  const next = mulberry32(7);
  for (let z = 8; z <= 20; z++) {
    for (let i = 0; i < 500; i++) {
      const [x, y] = [Math.floor(next() * 2 ** z), Math.floor(next() * 2 ** z)];
      assert.equal(tileId(z, x, y), pmtiles.zxyToTileId(z, x, y), `${z}/${x}/${y}`);
    }
  }
});

test("a directory too large for the root goes to leaf directories; every tile reads back", async () => {
  const next = mulberry32(42);
  const seen = new Set();
  const tiles = [];
  while (tiles.length < 20000) {
    const [x, y] = [Math.floor(next() * 4096), Math.floor(next() * 4096)];
    if (seen.has(`${x}/${y}`)) continue;
    seen.add(`${x}/${y}`);
    const data = Uint8Array.from({ length: 1 + Math.floor(next() * 300) }, () => Math.floor(next() * 256));
    tiles.push({ z: 12, x, y, data });
  }
  const bytes = writePmtiles(tiles, { ...META, zooms: [12, 12] });
  const archive = reader(bytes);
  const header = await archive.getHeader();
  assert.ok(header.leafDirectoryLength > 0, "leaf directories written");
  assert.ok(header.rootDirectoryOffset + header.rootDirectoryLength <= 16384, "the root lies in the first 16 KiB");
  assert.equal(header.numAddressedTiles, tiles.length);
  for (const t of tiles) {
    const got = await archive.getZxy(t.z, t.x, t.y);
    assert.deepEqual(new Uint8Array(got.data), t.data, `${t.z}/${t.x}/${t.y}`);
  }
});

test("identical tiles are stored once, consecutive ones as one run", async () => {
  const same = Uint8Array.of(1, 2, 3);
  const other = Uint8Array.of(9);
  const tiles = [];
  for (let x = 0; x < 4; x++) for (let y = 0; y < 4; y++) tiles.push({ z: 2, x, y, data: x === 3 && y === 3 ? other : same });
  tiles.push({ z: 1, x: 0, y: 0, data: same });
  const bytes = writePmtiles(tiles, { ...META, zooms: [1, 2] });
  const archive = reader(bytes);
  const header = await archive.getHeader();
  assert.equal(header.numAddressedTiles, 17);
  assert.equal(header.numTileContents, 2);
  assert.ok(header.numTileEntries < 17, `runs fold entries (${header.numTileEntries})`);
  assert.equal(header.tileDataLength, same.length + other.length);
  for (const t of tiles) assert.deepEqual(new Uint8Array((await archive.getZxy(t.z, t.x, t.y)).data), t.data);
  assert.equal(await archive.getZxy(1, 1, 1), undefined);
});

test("an archive of no tiles is refused (the specification asks for non-empty directories)", () => {
  assert.throws(() => writePmtiles([], { ...META, zooms: [0, 0] }), RangeError);
});
