// A real OGC API – Features server for the tests: pygeoapi (installed by scripts/setup.sh into
// target/pygeoapi-venv) serving GeoJSON files, one collection each, on a free loopback port. The
// configuration and the OpenAPI document are written into a temporary directory; the server is
// Flask's, started with the venv's python (no reloader) and stopped by close().
import { spawn, execFile } from "node:child_process";
import { mkdtemp, rm, writeFile } from "node:fs/promises";
import { createServer } from "node:net";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { promisify } from "node:util";

const ROOT = resolve(import.meta.dirname, "../..");
export const VENV = join(ROOT, "target/pygeoapi-venv");
const PYTHON = join(VENV, "bin/python");
const PYGEOAPI = join(VENV, "bin/pygeoapi");

/** A free TCP port on 127.0.0.1 (asked of the system, then released for pygeoapi to take). */
function freePort() {
  return new Promise((ok, fail) => {
    const server = createServer().once("error", fail);
    server.listen(0, "127.0.0.1", () => {
      const { port } = server.address();
      server.close(() => ok(port));
    });
  });
}

/** pygeoapi's configuration (YAML is a superset of JSON: written as JSON). */
function config(port, collections, maxItems) {
  const resources = Object.fromEntries(
    Object.entries(collections).map(([id, file]) => [
      id,
      {
        type: "collection",
        title: id,
        description: `${id}, served for rgeofield's tests`,
        keywords: ["rgeofield"],
        extents: { spatial: { bbox: [-180, -90, 180, 90], crs: "http://www.opengis.net/def/crs/OGC/1.3/CRS84" } },
        providers: [{ type: "feature", name: "GeoJSON", data: resolve(file), id_field: "id" }],
      },
    ]),
  );
  return {
    server: {
      bind: { host: "127.0.0.1", port },
      url: `http://127.0.0.1:${port}`,
      mimetype: "application/json; charset=UTF-8",
      encoding: "utf-8",
      languages: ["en-US"],
      cors: true,
      pretty_print: false,
      limits: { default_items: 10, max_items: maxItems },
      map: { url: "https://tile.openstreetmap.org/{z}/{x}/{y}.png", attribution: "OpenStreetMap" },
    },
    logging: { level: "ERROR" },
    metadata: {
      identification: { title: "rgeofield tests", description: "test data", keywords: ["test"], keywords_type: "theme", terms_of_service: "https://example.org", url: "https://example.org" },
      license: { name: "CC0", url: "https://creativecommons.org/publicdomain/zero/1.0/" },
      provider: { name: "rgeofield", url: "https://example.org" },
      contact: { name: "rgeofield", email: "nobody@example.org", url: "https://example.org" },
    },
    resources,
  };
}

/** Waits until `url` answers 200 (or the process exits, or `ms` pass). */
async function waitFor(url, child, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (child.exitCode !== null) throw new Error(`pygeoapi exited with status ${child.exitCode}`);
    try {
      const response = await fetch(url);
      if (response.ok) return;
    } catch {
      // not listening yet
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error(`pygeoapi did not answer ${url} within ${ms / 1000} s`);
}

/**
 * Starts pygeoapi serving `collections` ({ id: path of a GeoJSON file }); `maxItems` is its
 * largest page. Resolves to `{ url, close }` (`url` ends with "/").
 */
export async function startPygeoapi(collections, { maxItems = 10000 } = {}) {
  const dir = await mkdtemp(join(tmpdir(), "rgeofield-pygeoapi-"));
  const port = await freePort();
  const configFile = join(dir, "config.yml");
  const openapiFile = join(dir, "openapi.yml");
  await writeFile(configFile, JSON.stringify(config(port, collections, maxItems), null, 1));
  const env = { ...process.env, PYGEOAPI_CONFIG: configFile, PYGEOAPI_OPENAPI: openapiFile };
  await promisify(execFile)(PYGEOAPI, ["openapi", "generate", configFile, "--output-file", openapiFile], { env });
  const code = "from pygeoapi.flask_app import APP; import sys; APP.run(host='127.0.0.1', port=int(sys.argv[1]))";
  const child = spawn(PYTHON, ["-c", code, String(port)], { env, stdio: ["ignore", "ignore", "pipe"] });
  let stderr = "";
  child.stderr.on("data", (d) => (stderr = (stderr + d).slice(-4000)));
  const url = `http://127.0.0.1:${port}/`;
  try {
    await waitFor(`${url}collections?f=json`, child, 60000);
  } catch (e) {
    child.kill();
    await rm(dir, { recursive: true, force: true });
    throw new Error(`${e.message}; its last output:\n${stderr}`);
  }
  const close = async () => {
    if (child.exitCode === null) {
      const exited = new Promise((r) => child.once("exit", r));
      child.kill();
      await exited;
    }
    await rm(dir, { recursive: true, force: true });
  };
  return { url, close, port };
}
