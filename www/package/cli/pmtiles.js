// A PMTiles v3 writer (https://github.com/protomaps/PMTiles, spec/v3/spec.md): the 127-byte
// header, directories of varint columns compressed with gzip (a root within the archive's first
// 16 384 bytes, leaf directories when the root would not fit), JSON metadata, and the tiles in
// TileId order, identical tiles stored once and consecutive ones as runs.
import { createHash } from "node:crypto";
import { gzipSync } from "node:zlib";

const HEADER_BYTES = 127;
const ROOT_LIMIT = 16384;
const COMPRESSION_NONE = 1;
const COMPRESSION_GZIP = 2;
const TILE_TYPE_PNG = 2;

/** The TileId of z/x/y: the tiles of lower zooms, then the position on zoom z's Hilbert curve. */
export function tileId(z, x, y) {
  let id = (4 ** z - 1) / 3;
  let [tx, ty] = [x, y];
  for (let s = 2 ** (z - 1); s >= 1; s /= 2) {
    const rx = tx >= s ? 1 : 0;
    const ry = ty >= s ? 1 : 0;
    id += s * s * ((3 * rx) ^ ry);
    tx -= rx * s;
    ty -= ry * s;
    if (ry === 0) {
      if (rx === 1) [tx, ty] = [s - 1 - tx, s - 1 - ty];
      [tx, ty] = [ty, tx];
    }
  }
  return id;
}

/** Appends `v` (a non-negative integer below 2^53) as an unsigned LEB128 varint. */
function pushVarint(out, v) {
  while (v >= 0x80) {
    out.push((v % 0x80) | 0x80);
    v = Math.floor(v / 0x80);
  }
  out.push(v);
}

/** A directory's entries ({ tileId, offset, length, runLength }, by TileId), serialised and gzipped. */
export function encodeDirectory(entries) {
  const out = [];
  pushVarint(out, entries.length);
  let last = 0;
  for (const e of entries) {
    pushVarint(out, e.tileId - last);
    last = e.tileId;
  }
  for (const e of entries) pushVarint(out, e.runLength);
  for (const e of entries) pushVarint(out, e.length);
  entries.forEach((e, i) => {
    const prev = entries[i - 1];
    pushVarint(out, i > 0 && e.offset === prev.offset + prev.length ? 0 : e.offset + 1);
  });
  return gzipSync(Uint8Array.from(out));
}

/**
 * Tiles [{ z, x, y, data }] (PNG bytes) as entries and the tile data section: by TileId, each
 * distinct content once, a tile with the content of the one before (and the next TileId) folded
 * into its run.
 */
function layOut(tiles) {
  const sorted = tiles.map((t) => ({ id: tileId(t.z, t.x, t.y), data: t.data })).sort((a, b) => a.id - b.id);
  const offsets = new Map(); // content hash → offset
  const blobs = [];
  let size = 0;
  const entries = [];
  for (const { id, data } of sorted) {
    const hash = createHash("sha256").update(data).digest("hex");
    let offset = offsets.get(hash);
    if (offset === undefined) {
      offset = size;
      offsets.set(hash, offset);
      blobs.push(data);
      size += data.length;
    }
    const prev = entries.at(-1);
    if (prev && prev.offset === offset && prev.tileId + prev.runLength === id) prev.runLength += 1;
    else entries.push({ tileId: id, offset, length: data.length, runLength: 1 });
  }
  return { entries, data: Buffer.concat(blobs), contents: blobs.length };
}

/**
 * The root directory and leaf directories of `entries`: all in the root when it fits in the
 * first 16 384 bytes, otherwise leaves of `leafSize` entries (doubled until the root fits).
 */
function directories(entries) {
  const root = encodeDirectory(entries);
  if (HEADER_BYTES + root.length <= ROOT_LIMIT) return { root, leaves: Buffer.alloc(0) };
  for (let leafSize = 4096; ; leafSize *= 2) {
    const leaves = [];
    const rootEntries = [];
    let offset = 0;
    for (let i = 0; i < entries.length; i += leafSize) {
      const leaf = encodeDirectory(entries.slice(i, i + leafSize));
      rootEntries.push({ tileId: entries[i].tileId, offset, length: leaf.length, runLength: 0 });
      leaves.push(leaf);
      offset += leaf.length;
    }
    const dir = encodeDirectory(rootEntries);
    if (HEADER_BYTES + dir.length <= ROOT_LIMIT) return { root: dir, leaves: Buffer.concat(leaves) };
  }
}

/** Longitude or latitude in the header's 10⁻⁷ degree integers. */
const e7 = (deg) => Math.round(deg * 1e7);

/**
 * The archive of `tiles` ([{ z, x, y, data }], PNG bytes): `bounds` [w, s, e, n], `zooms` [lo, hi],
 * `metadata` an object written as the JSON metadata.
 */
export function writePmtiles(tiles, { bounds, zooms, metadata }) {
  if (tiles.length === 0) throw new RangeError("writePmtiles: a PMTiles archive holds at least one tile");
  const { entries, data, contents } = layOut(tiles);
  const meta = gzipSync(Buffer.from(JSON.stringify(metadata), "utf8"));
  const { root, leaves } = directories(entries);
  const header = Buffer.alloc(HEADER_BYTES);
  header.write("PMTiles", 0, "latin1");
  header.writeUInt8(3, 7);
  const rootOffset = HEADER_BYTES;
  const metaOffset = rootOffset + root.length;
  const leavesOffset = metaOffset + meta.length;
  const dataOffset = leavesOffset + leaves.length;
  const u64 = [rootOffset, root.length, metaOffset, meta.length, leavesOffset, leaves.length, dataOffset, data.length];
  u64.push(tiles.length, entries.length, contents);
  u64.forEach((v, i) => header.writeBigUInt64LE(BigInt(v), 8 + 8 * i));
  header.writeUInt8(1, 96); // clustered: tile contents in TileId order
  header.writeUInt8(COMPRESSION_GZIP, 97);
  header.writeUInt8(COMPRESSION_NONE, 98); // PNG is compressed already
  header.writeUInt8(TILE_TYPE_PNG, 99);
  header.writeUInt8(zooms[0], 100);
  header.writeUInt8(zooms[1], 101);
  const [w, s, e, n] = bounds;
  [w, s, e, n].forEach((v, i) => header.writeInt32LE(e7(v), 102 + 4 * i));
  header.writeUInt8(zooms[0], 118);
  header.writeInt32LE(e7((w + e) / 2), 119);
  header.writeInt32LE(e7((s + n) / 2), 123);
  return Buffer.concat([header, root, meta, leaves, data]);
}
