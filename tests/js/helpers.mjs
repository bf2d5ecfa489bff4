// Installs the built npm package (pkg/, from scripts/build.sh) into a fresh consumer project, as a
// user would: `npm pack`, then `npm install <tarball>` into an empty ESM project (offline: the
// package has no runtime dependencies, and its peer dependency leaflet is optional).
import { execFile } from "node:child_process";
import { existsSync } from "node:fs";
import { mkdtemp, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { after, before } from "node:test";
import { fileURLToPath, pathToFileURL } from "node:url";
import { promisify } from "node:util";

const run = promisify(execFile);

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "../..");
export const PKG = process.env.RGEOFIELD_PKG ?? join(ROOT, "pkg");

/** Runs a command; on failure the error carries its stdout and stderr. */
export async function sh(cmd, args, options = {}) {
  try {
    return await run(cmd, args, { maxBuffer: 16 << 20, ...options });
  } catch (e) {
    e.message += `\n--- stdout\n${e.stdout ?? ""}\n--- stderr\n${e.stderr ?? ""}`;
    throw e;
  }
}

/**
 * Packs PKG and installs it into a new temporary project.
 * Returns { dir, tarball, packed, importConsumer, cleanup }: `packed` is `npm pack --json`'s
 * report; `importConsumer()` imports a module of the project that re-exports "rgeofield", so
 * that the import goes through the installed package's `exports` map like a user's would.
 */
export async function installPackage() {
  if (!existsSync(join(PKG, "package.json"))) {
    throw new Error(`${PKG}/package.json is missing: run scripts/build.sh first`);
  }
  const dir = await mkdtemp(join(tmpdir(), "rgeofield-consumer-"));
  const npmEnv = { ...process.env, npm_config_update_notifier: "false" };
  const { stdout } = await sh("npm", ["pack", "--json", "--pack-destination", dir, PKG], { env: npmEnv });
  const packed = JSON.parse(stdout)[0];
  const tarball = join(dir, packed.filename);
  await writeFile(
    join(dir, "package.json"),
    JSON.stringify({ name: "rgeofield-consumer", private: true, type: "module" }, null, 2),
  );
  await sh("npm", ["install", "--no-audit", "--no-fund", "--offline", tarball], { cwd: dir, env: npmEnv });
  await writeFile(
    join(dir, "consumer.mjs"),
    'export * from "rgeofield";\nexport { default } from "rgeofield";\n',
  );
  return {
    dir,
    tarball,
    packed,
    importConsumer: () => import(pathToFileURL(join(dir, "consumer.mjs")).href),
    cleanup: () => rm(dir, { recursive: true, force: true }),
  };
}

/**
 * The installed package for one test file: installs it before the file's tests, removes it after
 * them, and hands "rgeofield" (as the consumer project resolves it) to `use` before any test runs.
 */
export function withInstalledPackage(use) {
  let project;
  before(async () => {
    project = await installPackage();
    use(await project.importConsumer());
  });
  after(() => project?.cleanup());
}

/** Runs ESM `code` with Node in the consumer project (bare imports resolve from there). */
export async function nodeEval(dir, code, nodeArgs = []) {
  const { stdout } = await sh(process.execPath, [...nodeArgs, "--input-type=module", "--eval", code], { cwd: dir });
  return stdout.trim();
}
