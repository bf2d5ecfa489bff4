// A bundler consumer: a page importing rgeofield (the packed package installed from its tarball)
// built by Vite, served by `vite preview` (and by `vite dev`) on a loopback port, loaded in
// headless Chromium: the wasm must arrive and compute what the Node build computes.
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import { cp, readdir } from "node:fs/promises";
import { createServer } from "node:net";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { pathToFileURL } from "node:url";
import { launchBrowser } from "../e2e/browser.mjs";
import { installPackage, PKG, ROOT, sh } from "../js/helpers.mjs";

const VITE = join(ROOT, "www", "node_modules", "vite", "bin", "vite.js");
let project;
let chrome;
let expected;

before(async () => {
  project = await installPackage();
  for (const file of ["index.html", "main.js", "vite.config.js"]) {
    await cp(join(ROOT, "tests", "types", "vite-page", file), join(project.dir, file));
  }
  await sh(process.execPath, [VITE, "build", "--logLevel", "warn"], { cwd: project.dir });
  chrome = await launchBrowser();
  const { Field } = await import(pathToFileURL(join(PKG, "node", "index.js")).href);
  const field = Field.fromRGeoJSON({ type: "Feature", geometry: { type: "Point", coordinates: [-86.9, 40.4] } });
  const tile = field.renderTile(12, 1058, 1539, { size: 256 });
  expected = { value: field.valueAt(-86.9, 40.401), length: tile.length, sum: tile.reduce((s, b) => s + b, 0) };
  field.free();
});
after(async () => {
  await chrome?.close();
  await project?.cleanup();
});

/** A free loopback port. */
function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer().listen(0, "127.0.0.1", () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
    server.on("error", reject);
  });
}

/** Runs `vite MODE` on a free port until stopped: { url, stop() }. */
async function serve(mode) {
  const port = await freePort();
  // No colours: with CI set (as .ci/run does) Vite colours its output even into a pipe, and the
  // address it prints is then split by escape codes.
  const child = spawn(process.execPath, [VITE, mode, "--host", "127.0.0.1", "--port", String(port), "--strictPort"], {
    cwd: project.dir,
    env: { ...process.env, NO_COLOR: "1" },
    stdio: ["ignore", "pipe", "pipe"],
  });
  let output = "";
  await new Promise((resolve, reject) => {
    const listen = (chunk) => {
      output += String(chunk).replace(/\x1b\[[0-9;]*m/g, "");
      if (output.includes(`127.0.0.1:${port}`)) resolve();
    };
    child.stdout.on("data", listen);
    child.stderr.on("data", listen);
    child.on("exit", (code) => reject(new Error(`vite ${mode} exited (${code}):\n${output}`)));
    setTimeout(() => reject(new Error(`vite ${mode} did not say it listens in 30 s:\n${output}`)), 30000).unref();
  }).catch((e) => {
    child.kill(); // a server left running would keep the test file from ending
    throw e;
  });
  const stop = () =>
    new Promise((resolve) => {
      child.removeAllListeners("exit");
      child.on("exit", resolve);
      child.kill();
    });
  return { url: `http://127.0.0.1:${port}/`, stop };
}

/**
 * The page's result in Chromium, and the wasm responses it received. A step that does not finish
 * in time fails with the step's name and what the page printed and requested until then.
 */
async function loadPage(url) {
  const seen = [];
  const step = async (name, work, ms = 30000) => {
    let timer;
    const late = new Promise((_, reject) => {
      timer = setTimeout(() => reject(new Error(`${name} did not finish in ${ms / 1000} s; the page until then:\n${seen.join("\n") || "(nothing)"}`)), ms);
    });
    try {
      return await Promise.race([work(), late]);
    } finally {
      clearTimeout(timer);
    }
  };
  const page = await step("newPage", () => chrome.browser.newPage());
  const wasm = [];
  page.on("console", (m) => seen.push(`console ${m.type()}: ${m.text()}`));
  page.on("pageerror", (e) => seen.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => seen.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on("response", (r) => {
    seen.push(`response ${r.status()} ${r.url()}`);
    if (r.url().endsWith(".wasm")) wasm.push({ url: r.url(), status: r.status(), type: r.headers()["content-type"] });
  });
  try {
    await step("goto", () => page.goto(url));
    await step("the page's result", () => page.waitForFunction(() => window.rgeofieldResult !== undefined, null, { timeout: 0 }));
    const result = await step("reading the result", () => page.evaluate(() => window.rgeofieldResult));
    return { result, status: await step("reading the status", () => page.textContent("#status")), wasm };
  } finally {
    await step("closing the page", () => page.close(), 10000).catch((e) => seen.push(String(e)));
  }
}

test("vite build emits the wasm among the assets", async () => {
  const assets = await readdir(join(project.dir, "dist", "assets"));
  assert.ok(assets.some((f) => /^rgeofield_bg-.+\.wasm$/.test(f)), assets.join(", "));
});

// A browser step that never answers fails its test after TEST_TIMEOUT_MS instead of stopping the
// test command (playwright's newPage and evaluate wait without limit).
const TEST_TIMEOUT_MS = 120000;

test("the built page (vite preview) loads the wasm and computes what the Node build does", { timeout: TEST_TIMEOUT_MS }, async () => {
  const server = await serve("preview");
  try {
    const { result, status, wasm } = await loadPage(server.url);
    assert.deepEqual(result, expected);
    assert.match(status, /^Loaded: Ω = /);
    assert.equal(wasm.length, 1);
    assert.match(wasm[0].url, /\/assets\/rgeofield_bg-.+\.wasm$/);
    assert.equal(wasm[0].status, 200);
    assert.equal(wasm[0].type, "application/wasm");
  } finally {
    await server.stop();
  }
});

test("vite dev with the documented configuration serves the same page", { timeout: TEST_TIMEOUT_MS }, async () => {
  const server = await serve("dev");
  try {
    const { result } = await loadPage(server.url);
    assert.deepEqual(result, expected);
  } finally {
    await server.stop();
  }
});
