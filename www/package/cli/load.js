// Reading the files the CLI is given: restriction documents (RGeoJSON, ED-318, ED-269) as a
// Field of the Node build, and GeoJSON routes as text.
import { readFile } from "node:fs/promises";
import { Field } from "../node/index.js";

/** A file the CLI could not read or load: printed as "rgeofield: FILE: message", exit status 1. */
export class InputError extends Error {
  constructor(file, message, kind) {
    super(`${file}: ${message}`);
    this.name = "InputError";
    this.kind = kind;
  }
}

/** The text of `file` ("-": standard input). */
export async function readText(file) {
  try {
    if (file === "-") return await readStdin();
    return await readFile(file, "utf8");
  } catch (e) {
    throw new InputError(file, e.code === "ENOENT" ? "no such file" : e.message, "file");
  }
}

async function readStdin() {
  const chunks = [];
  for await (const chunk of process.stdin) chunks.push(chunk);
  return Buffer.concat(chunks).toString("utf8");
}

/** `file` loaded as a Field (Field.fromRGeoJSON; `options` its load options). */
export async function loadField(file, options) {
  const text = await readText(file);
  try {
    return Field.fromRGeoJSON(text, options);
  } catch (e) {
    throw new InputError(file, e.message, e.kind);
  }
}
