//! The JavaScript binding (format §6). Translation only: each method converts its arguments,
//! calls the core and converts the result; the core's typed errors become JS `Error`s with a
//! `kind` (`error.rs`). Option names, defaults and checks are the core's (`*/options.rs`).
//!
//! - `convert.rs`: results to JS data, options against the core's names, JSON text, times
//! - `load.rs`: `Field.fromRGeoJSON`
//! - `query.rs`: what a field holds, values and gradients
//! - `render.rs`: tiles and areas, with the last ramp and scratch kept
//! - `live.rs`: snapshots (`at`), temporary units, switches between instants
//! - `route.rs`: `checkRoute` and `planRoute`
//! - `flights.rs`: filed flights (`fileFlight`) and their `conflicts`
//! - `time_zones.rs`: the zones of weekly schedules and their tables of offsets
//! - `api.rs`: free functions (touched tiles, option validation, constants, memory)
//! - `types.rs`: the TypeScript types of options, results and errors (the `.d.ts` only)

mod api;
mod convert;
mod error;
mod flights;
mod live;
mod load;
mod query;
mod render;
mod route;
mod time_zones;
mod types;

use crate::raster::{Ramp, RampSpec, Scratch};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// The renderer's state kept between calls: the last ramp (its table), scratch buffers and the
/// last image (its buffer is reused: no allocation or zeroing of the pixels per tile).
#[derive(Debug, Default)]
struct RenderCache {
    ramp: Option<(RampSpec, Ramp)>,
    scratch: Scratch,
    out: Vec<u8>,
}

/// A potential field loaded from RGeoJSON.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Field {
    inner: crate::Field,
    cache: RefCell<RenderCache>,
}

impl Field {
    fn new(inner: crate::Field) -> Field {
        Field {
            inner,
            cache: RefCell::default(),
        }
    }
}
