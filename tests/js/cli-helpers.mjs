// Helpers of the CLI tests: the built CLI (pkg/cli/main.js) run as a child process, the bundled
// data, the Node build for the values the CLI must agree with, and pngjs to decode what it wrote.
import { execFile } from "node:child_process";
import { mkdtemp, rm } from "node:fs/promises";
import { createRequire } from "node:module";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { PKG, ROOT } from "./helpers.mjs";

export const CLI = join(PKG, "cli", "main.js");
export const LAFAYETTE = join(ROOT, "www", "data", "lafayette.rgeojson");
export const DEMO = join(ROOT, "www", "data", "demo.rgeojson");

const require = createRequire(join(ROOT, "www", "package.json"));
export const { PNG } = require("pngjs");

/** The Node build of pkg/ (what the CLI uses). */
export const rgeofield = () => import(pathToFileURL(join(PKG, "node", "index.js")).href);

/**
 * Runs `rgeofield ...args` (`input`: its standard input): { code, stdout, stderr }, never
 * rejecting for a non-zero exit.
 */
export function cli(args, { input, ...options } = {}) {
  return new Promise((resolve) => {
    const child = execFile(process.execPath, [CLI, ...args], { maxBuffer: 64 << 20, ...options }, (error, stdout, stderr) => {
      resolve({ code: error ? (error.code ?? 1) : 0, stdout, stderr });
    });
    child.stdin.end(input ?? "");
  });
}

/** A temporary folder: { dir, cleanup() }. */
export async function tempDir() {
  const dir = await mkdtemp(join(tmpdir(), "rgeofield-cli-"));
  return { dir, cleanup: () => rm(dir, { recursive: true, force: true }) };
}

/** The RGBA pixels of a PNG file's bytes, and its size. */
export function decodePng(bytes) {
  const png = PNG.sync.read(Buffer.from(bytes));
  return { width: png.width, height: png.height, rgba: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
}
