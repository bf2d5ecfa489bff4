// Helpers of the browser tests: the dev server on a free loopback port, and headless Chromium
// through playwright-core (Chromium from Debian: /usr/bin/chromium, flags that keep it off the
// network, a fresh profile each launch).
import { existsSync } from "node:fs";
import { createRequire } from "node:module";
import { join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

export const ROOT = resolve(fileURLToPath(new URL("../..", import.meta.url)));
export const ARTIFACTS = join(ROOT, "tests", "artifacts");
const require = createRequire(join(ROOT, "www", "package.json"));
const { chromium } = require("playwright-core");

export const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";
const FLAGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];

/** Starts www/dev-server.mjs in this process: { server, url, policy (its CSP), close() }. */
export async function startDevServer(options = {}) {
  if (!existsSync(join(ROOT, "pkg", "leaflet.js"))) throw new Error("pkg/ is missing or old: run scripts/build.sh first");
  const { startServer } = await import(join(ROOT, "www", "dev-server.mjs"));
  const { server, url, policy } = await startServer({ port: 0, ...options });
  const close = () =>
    new Promise((done) => {
      server.close(done);
      server.closeAllConnections();
    });
  return { server, url, policy, close };
}

/** WebGL on the CPU (SwiftShader) instead of --disable-gpu: for MapLibre GL JS. */
const WEBGL_FLAGS = [...FLAGS.filter((f) => f !== "--disable-gpu"), "--use-angle=swiftshader", "--enable-unsafe-swiftshader"];

/**
 * Launches Chromium: { browser, close() }; `webgl: true` gives it software WebGL. Playwright
 * gives every launch a fresh temporary profile (its own --user-data-dir, removed on close), so
 * no state leaks between runs.
 */
export async function launchBrowser({ webgl = false } = {}) {
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: webgl ? WEBGL_FLAGS : FLAGS });
  return { browser, close: () => browser.close() };
}
