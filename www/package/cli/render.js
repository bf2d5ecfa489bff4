// `rgeofield render FILE Z/X/Y OUT.png`: one Web Mercator tile of the field (renderTile) as PNG.
import { writeFile } from "node:fs/promises";
import { integer, parseCommand, tileAddress } from "./args.js";
import { withOptions } from "./check.js";
import { loadField } from "./load.js";
import { encodePng } from "./png.js";

export const summary = "render one tile of the field as PNG";

export const help = `Usage: rgeofield render FILE Z/X/Y OUT.png [options]

Renders the Web Mercator tile Z/X/Y (numbered as OpenStreetMap's) of the restrictions in FILE
and writes it as a PNG with transparency (straight RGBA).

Options:
  --size N     the tile's side in pixels, 1–4096 (default 256; 512 for high-DPI screens)
  --ramp NAME  prototype (default), heat or viridis (format §4.1)
  -h, --help   this help

Exit status: 0 written, 1 a file that could not be loaded or written, 2 bad arguments.`;

/** The render options of render and tiles from the command line's values. */
export function tileOptions(values) {
  const size = values.size === undefined ? 256 : integer(values.size, "--size", 1, 4096);
  return { size, ramp: values.ramp ?? "prototype" };
}

export const TILE_OPTIONS = { size: { type: "string" }, ramp: { type: "string" } };

export async function run(argv, io) {
  const parsed = parseCommand(argv, { options: TILE_OPTIONS, positionals: ["FILE", "Z/X/Y", "OUT.png"] });
  if (!parsed) return io.out(help);
  const [file, address, out] = parsed.positionals;
  const [z, x, y] = tileAddress(address);
  const options = tileOptions(parsed.values);
  const field = await loadField(file);
  try {
    const rgba = withOptions(() => field.renderTile(z, x, y, options));
    await writeFile(out, encodePng(rgba, options.size, options.size));
  } finally {
    field.free();
  }
  return 0;
}
