// Checks that Cargo.toml's `rust-version` is true for the locked dependency tree: no package in
// Cargo.lock (as resolved for every target) declares a newer `rust-version` than the crate does.
// The crate's own use of newer standard-library items is caught by clippy's `incompatible_msrv`
// lint, which reads the same field (the lint stage of scripts/test.sh runs clippy).
//
// Usage: node scripts/check-msrv.mjs   (exit 1, naming the packages, when the field is too low)
import { execFileSync } from "node:child_process";

const meta = JSON.parse(
  execFileSync("cargo", ["metadata", "--format-version", "1", "--locked"], {
    encoding: "utf8",
    maxBuffer: 64 << 20,
  }),
);
const parse = (v) => v.split(".").map(Number).concat([0, 0, 0]).slice(0, 3);
const newer = (a, b) => {
  const [x, y] = [parse(a), parse(b)];
  for (let i = 0; i < 3; i++) if (x[i] !== y[i]) return x[i] > y[i];
  return false;
};
const root = meta.packages.find((p) => p.id === meta.resolve.root);
if (!root?.rust_version) {
  console.error("check-msrv: Cargo.toml has no rust-version");
  process.exit(1);
}
const ids = new Set(meta.resolve.nodes.map((n) => n.id));
const tooNew = meta.packages.filter(
  (p) => p.id !== root.id && ids.has(p.id) && p.rust_version && newer(p.rust_version, root.rust_version),
);
if (tooNew.length > 0) {
  for (const p of tooNew) {
    console.error(`check-msrv: ${p.name} ${p.version} needs Rust ${p.rust_version}, above rust-version ${root.rust_version}`);
  }
  process.exit(1);
}
const highest = meta.packages
  .filter((p) => p.id !== root.id && p.rust_version)
  .reduce((a, p) => (newer(p.rust_version, a.rust_version) ? p : a));
console.log(
  `check-msrv: rust-version ${root.rust_version} covers all ${ids.size - 1} locked packages ` +
    `(highest: ${highest.name} ${highest.version}, ${highest.rust_version})`,
);
