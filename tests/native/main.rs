//! The native test binary: one module per part of the crate, laid out as `src/` is.
//!
//! | test module      | what it tests (source)                                                 |
//! |------------------|------------------------------------------------------------------------|
//! | `field`          | unit types, gradients, evaluation limits, golden values, properties,   |
//! |                  | temporary units, the opt-in Larp cross-check (`src/field/`)            |
//! | `flights`        | filed flights and their conflicts (`src/route/filed.rs`, `conflicts.rs`) |
//! | `rgeojson`       | the appendix examples, containers and options, the bad-input tables,   |
//! |                  | load limits, ED-318 and ED-269 zones and the opt-in shared samples     |
//! |                  | (`src/rgeojson/`)                                                      |
//! | `raster`         | reference images, tiles and ramps, the f64 reference (`src/raster/`)   |
//! | `route`          | route checks and planning, the authored room (`src/route/`)            |
//! | `time`           | time windows, schedules, altitude bands, sun events against an almanac |
//! |                  | and time zones across daylight-saving changes (`src/time/`)            |
//! | `fuzz`           | the whole pipeline on mutated documents (the crate as a whole)         |
//! | `layering`       | imports in `src/` go one way, leaf utilities up to the binding         |
//! | `self_contained` | the repository: no machine-specific paths, nothing outside the crate   |
//!
//! Helpers shared with the wasm test binaries (golden values, render cases, the generator, the
//! planning room) are in `tests/common/`. Run one part with a filter:
//! `cargo test --test native route::`.
#![cfg(not(target_arch = "wasm32"))]
// clippy.toml keeps f64::clamp out of the crate (its panic path links float formatting into
// the wasm); a native test may use it.
#![allow(clippy::disallowed_methods)]

#[path = "../common/mod.rs"]
mod common;

mod field;
mod flights;
mod fuzz;
mod layering;
mod raster;
mod rgeojson;
mod route;
mod self_contained;
mod time;
