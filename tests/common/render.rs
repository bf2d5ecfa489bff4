//! The reference-image cases, shared by the native image test (`tests/native/raster/images.rs`) and
//! the wasm tests (`tests/wasm_node.rs`, `tests/wasm_browser.rs`).
//!
//! Each case is a fixture document (`tests/fixtures/render/`), how it is loaded, what is
//! rendered (a Web Mercator tile or a rectangle) and with which ramp. Natively every case has a
//! stored PNG, `tests/images/NAME.png`, written from the exact f64 reference path
//! (`Field::render_reference`); the test compares the fast path (`Field::render_tile` /
//! `Field::render_area`) with it to ±1 per channel. The fast-path bytes themselves are hashed
//! (FNV-1a 64) into `tests/golden/render_hashes.txt`; the native test and both wasm tests
//! compare their hashes with that file, so native and wasm produce identical bytes.
//!
//! Regenerate the PNGs and the hashes (native only) with
//! `RGEOFIELD_BLESS=1 cargo test --release --test native raster::images`.
//!
//! This module does not use the `png` crate (native-only): the wasm tests compile it too.

use rgeofield::raster::{PixelGrid, Ramp};
use rgeofield::{load_str, Aabb, Combine, DVec2, Field, LoadOptions};
use std::fmt::Write as _;

/// The hash file, as compiled into the test (the native test reads it from disk instead).
pub const HASHES: &str = include_str!("../golden/render_hashes.txt");
/// Where the hash file lives, relative to the crate root.
pub const HASHES_PATH: &str = "tests/golden/render_hashes.txt";

/// How a fixture is loaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Load {
    LonLat,
    LonLatUnion,
    Planar,
}

/// What is rendered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// Web Mercator tile `z/x/y`, `size` pixels square (`Field::render_tile`).
    Tile { z: u32, x: u32, y: u32, size: usize },
    /// Rectangle `[min_x, min_y, max_x, max_y]` as `width × height` (`Field::render_area`).
    Area {
        bounds: [f64; 4],
        width: usize,
        height: usize,
    },
}

/// The ramps under test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RampName {
    Prototype,
    Heat,
    Viridis,
    /// [`custom_ramp`], through `Ramp::from_stops`.
    Custom,
}

/// A custom ramp: transparent blue through cyan and amber to opaque purple.
pub fn custom_ramp() -> Ramp {
    Ramp::from_stops(&[
        (0.0, [0.0, 0.0, 255.0, 0.0]),
        (0.3, [0.0, 160.0, 255.0, 90.0]),
        (0.7, [255.0, 200.0, 0.0, 180.0]),
        (1.0, [160.0, 0.0, 120.0, 255.0]),
    ])
    .unwrap_or_else(|e| panic!("the custom test ramp is invalid: {e}"))
}

impl RampName {
    pub fn ramp(self) -> Ramp {
        match self {
            RampName::Prototype => Ramp::prototype(),
            RampName::Heat => Ramp::heat(),
            RampName::Viridis => Ramp::viridis(),
            RampName::Custom => custom_ramp(),
        }
    }
}

/// One reference image.
#[derive(Clone, Copy, Debug)]
pub struct RenderCase {
    /// Also the file name: `tests/images/NAME.png`.
    pub name: &'static str,
    pub doc: &'static str,
    pub load: Load,
    pub view: View,
    pub ramp: RampName,
    /// Whether a PNG is stored (the 512-px tile is checked against its four z+1 quadrants
    /// and the live reference instead, to keep the stored images at 256 px or less).
    pub png: bool,
}

const POINT: &str = include_str!("../fixtures/render/point.rgeojson");
const POINT_ANISOTROPIC: &str = include_str!("../fixtures/render/point_anisotropic.rgeojson");
const LINE: &str = include_str!("../fixtures/render/line.rgeojson");
const RECTANGLE: &str = include_str!("../fixtures/render/rectangle.rgeojson");
const ELLIPSE: &str = include_str!("../fixtures/render/ellipse.rgeojson");
const POLYGON_HOLE: &str = include_str!("../fixtures/render/polygon_hole.rgeojson");
const MULTIPOLYGON: &str = include_str!("../fixtures/render/multipolygon.rgeojson");
const ROOM: &str = include_str!("../fixtures/render/room.rgeojson");
pub const MIXED: &str = include_str!("../fixtures/render/lafayette_mixed.rgeojson");
const HIGH_LATITUDE: &str = include_str!("../fixtures/render/high_latitude.rgeojson");
const EQUATOR: &str = include_str!("../fixtures/render/equator.rgeojson");
const WORLD: &str = include_str!("../fixtures/render/world.rgeojson");
const Z20: &str = include_str!("../fixtures/render/z20.rgeojson");

/// Lafayette, Indiana: z14 tile 4236/6177 (≈ −86.92, 40.42; 1.86 km, 7.3 m per pixel).
pub const LAFAYETTE: View = tile(14, 4236, 6177);

/// A 256-px tile.
pub const fn tile(z: u32, x: u32, y: u32) -> View {
    View::Tile { z, x, y, size: 256 }
}

const fn case(name: &'static str, doc: &'static str, view: View) -> RenderCase {
    RenderCase {
        name,
        doc,
        load: Load::LonLat,
        view,
        ramp: RampName::Prototype,
        png: true,
    }
}

const fn with_ramp(name: &'static str, ramp: RampName) -> RenderCase {
    RenderCase {
        ramp,
        ..case(name, MIXED, LAFAYETTE)
    }
}

pub const CASES: &[RenderCase] = &[
    // One unit type each, prototype ramp, on the Lafayette z14 tile.
    case("unit_point", POINT, LAFAYETTE),
    case("unit_point_anisotropic", POINT_ANISOTROPIC, LAFAYETTE),
    case("unit_line", LINE, LAFAYETTE),
    case("unit_rectangle", RECTANGLE, LAFAYETTE),
    case("unit_ellipse", ELLIPSE, LAFAYETTE),
    case("unit_polygon_hole", POLYGON_HOLE, LAFAYETTE),
    case("unit_multipolygon", MULTIPOLYGON, LAFAYETTE),
    // A planar room through render_area.
    RenderCase {
        load: Load::Planar,
        ..case(
            "planar_room",
            ROOM,
            View::Area {
                bounds: [0.0, 0.0, 100.0, 100.0],
                width: 200,
                height: 200,
            },
        )
    },
    // Every ramp on the same mixed tile.
    with_ramp("ramp_prototype", RampName::Prototype),
    with_ramp("ramp_heat", RampName::Heat),
    with_ramp("ramp_viridis", RampName::Viridis),
    with_ramp("ramp_custom", RampName::Custom),
    // The probabilistic union (its own render path).
    RenderCase {
        load: Load::LonLatUnion,
        ..case("combine_union", MIXED, LAFAYETTE)
    },
    // The four z15 quadrants of the Lafayette tile: seams (units straddle the shared edges)
    // and the four quarters of the 512-px z14 tile.
    case("mixed_z15_8472_12354", MIXED, tile(15, 8472, 12354)),
    case("mixed_z15_8473_12354", MIXED, tile(15, 8473, 12354)),
    case("mixed_z15_8472_12355", MIXED, tile(15, 8472, 12355)),
    case("mixed_z15_8473_12355", MIXED, tile(15, 8473, 12355)),
    RenderCase {
        png: false,
        ..case(
            "mixed_z14_4236_6177_512",
            MIXED,
            View::Tile {
                z: 14,
                x: 4236,
                y: 6177,
                size: 512,
            },
        )
    },
    // 250 m kernels at 70° N and on the equator, same zoom: round, 1/cos φ larger at 70° N.
    case("kernel_70n_z13", HIGH_LATITUDE, tile(13, 4551, 1833)),
    case("kernel_equator_z13", EQUATOR, tile(13, 4551, 4095)),
    // The whole world, and a tile 29 m wide.
    case("world_z0", WORLD, tile(0, 0, 0)),
    case("rooftop_z20", Z20, tile(20, 271111, 395352)),
];

/// The case called `name`.
pub fn case_named(name: &str) -> &'static RenderCase {
    CASES
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no render case {name:?}"))
}

impl RenderCase {
    pub fn options(&self) -> LoadOptions {
        match self.load {
            Load::LonLat => LoadOptions::default(),
            Load::LonLatUnion => LoadOptions {
                combine: Combine::Union,
                ..LoadOptions::default()
            },
            Load::Planar => LoadOptions::planar(),
        }
    }

    /// The field; every feature of a render fixture must load.
    pub fn field(&self) -> Result<Field, String> {
        let field =
            load_str(self.doc, &self.options()).map_err(|e| format!("{}: {e}", self.name))?;
        if let Some(issue) = field.issues().first() {
            return Err(format!(
                "{}: a fixture feature was rejected: {issue}",
                self.name
            ));
        }
        Ok(field)
    }

    pub fn ramp(&self) -> Ramp {
        self.ramp.ramp()
    }

    pub fn size(&self) -> (usize, usize) {
        match self.view {
            View::Tile { size, .. } => (size, size),
            View::Area { width, height, .. } => (width, height),
        }
    }

    /// The pixel centres of the image.
    pub fn grid(&self) -> PixelGrid {
        match self.view {
            View::Tile { z, x, y, size } => PixelGrid::tile(z, x, y, size),
            View::Area {
                bounds,
                width,
                height,
            } => PixelGrid::area(area(bounds), width, height),
        }
        .unwrap_or_else(|e| panic!("{}: {e}", self.name))
    }

    /// The fast path, through the public entry points (`render_tile` / `render_area`).
    pub fn render_fast(&self, field: &Field) -> Result<Vec<u8>, String> {
        let ramp = self.ramp();
        match self.view {
            View::Tile { z, x, y, size } => field.render_tile(z, x, y, size, &ramp),
            View::Area {
                bounds,
                width,
                height,
            } => field.render_area(area(bounds), width, height, &ramp),
        }
        .map_err(|e| format!("{}: {e}", self.name))
    }

    /// The exact f64 reference (`Field::render_reference`) on the same pixel centres.
    pub fn render_reference(&self, field: &Field) -> Vec<u8> {
        field.render_reference(&self.grid(), &self.ramp())
    }
}

/// Metres east and north of `(lon, lat)` as `(lon, lat)`.
pub fn offset(lon: f64, lat: f64, east: f64, north: f64) -> DVec2 {
    let r = rgeofield::EARTH_RADIUS;
    DVec2::new(
        lon + (east / (r * lat.to_radians().cos())).to_degrees(),
        lat + (north / r).to_degrees(),
    )
}

/// `(where, lowest Ω, highest Ω)` that each prototype-ramp image must show.
pub fn probes(name: &str) -> Vec<(DVec2, f64, f64)> {
    let ll = DVec2::new;
    let full = (1.0, 1.0);
    let free = (0.0, 0.0);
    let with = |p: DVec2, (lo, hi): (f64, f64)| (p, lo, hi);
    match name {
        "unit_point" => vec![
            with(ll(-86.9150, 40.4240), (0.99, 1.0)),
            with(offset(-86.9150, 40.4240, 250.0, 0.0), (0.33, 0.41)), // e⁻¹ at one kernel
            with(offset(-86.9150, 40.4240, 0.0, -250.0), (0.33, 0.41)),
            with(offset(-86.9150, 40.4240, 700.0, 0.0), free),
        ],
        "unit_point_anisotropic" => vec![
            // Elongated along the correlated diagonal (south-west to north-east).
            with(offset(-86.9110, 40.4195, 200.0, 150.0), (0.5, 1.0)),
            with(offset(-86.9110, 40.4195, -200.0, 150.0), (0.0, 0.05)),
        ],
        "unit_line" => vec![
            with(ll(-86.9150, 40.4270), (0.99, 1.0)),
            with(ll(-86.9180, 40.4215), (0.99, 1.0)), // on the first segment
            with(ll(-86.9100, 40.4160), free),
        ],
        "unit_rectangle" => vec![
            with(ll(-86.9125, 40.4215), full),
            with(ll(-86.9165, 40.4185), full),
            with(offset(-86.9080, 40.4215, 150.0, 0.0), (0.33, 0.41)), // one kernel east
            with(offset(-86.9125, 40.4250, 0.0, 80.0), (0.33, 0.41)),  // one kernel north
        ],
        "unit_ellipse" => {
            let c = (-86.9128, 40.4219);
            vec![
                with(ll(c.0, c.1), full),
                // x̂ + B·(0, 1) = (+200 m, +150 m) is on the boundary; its mirror is not.
                with(offset(c.0, c.1, 195.0, 146.0), full),
                with(offset(c.0, c.1, -200.0, 150.0), (0.1, 0.25)),
                with(offset(c.0, c.1, 340.0, 0.0), full),
            ]
        }
        "unit_polygon_hole" => vec![
            with(ll(-86.9180, 40.4200), full),        // in the ring
            with(ll(-86.9128, 40.4218), (0.0, 0.02)), // the courtyard is outside
            with(ll(-86.9060, 40.4180), full),
            with(ll(-86.9225, 40.4140), (0.0, 0.02)),
        ],
        "unit_multipolygon" => vec![
            with(ll(-86.9205, 40.4200), full),       // ring
            with(ll(-86.9160, 40.4203), full),       // island in the hole
            with(ll(-86.9140, 40.4188), (0.0, 0.3)), // hole, between ring and island
            with(ll(-86.9105, 40.4220), full),       // ring and overlapping polygon
            with(ll(-86.9060, 40.4210), full),       // overlapping polygon
        ],
        "planar_room" => vec![
            with(ll(30.0, 5.0), (0.95, 1.0)),  // south wall
            with(ll(5.0, 50.0), free),         // the doorway
            with(ll(66.0, 26.0), full),        // column
            with(ll(30.0, 70.0), full),        // table
            with(ll(75.0, 73.0), full),        // counter, flat ring
            with(ll(77.0, 84.0), (0.0, 0.2)),  // the counter's notch is outside
            with(ll(52.0, 55.0), (0.95, 1.0)), // a person
        ],
        "world_z0" => vec![
            with(ll(-86.92, 40.42), (0.9, 1.0)),
            with(ll(-70.0, -20.0), (0.9, 1.0)),
            with(ll(10.0, 50.0), full),
            with(ll(15.0, 0.0), full),
            with(ll(100.0, 60.0), (0.9, 1.0)),
            with(ll(134.0, -25.0), full),
            with(ll(-150.0, -50.0), free), // the Pacific
        ],
        "rooftop_z20" => vec![
            with(ll(-86.92110, 40.42395), full), // on the roof
            // 32 m from the antenna: e^(−(32/60)²) ≈ 0.75 at the tile's west edge.
            with(ll(-86.921424, 40.42375), (0.72, 0.78)),
            with(ll(-86.92125, 40.423833), (0.99, 1.0)), // on the cable
        ],
        _ => vec![],
    }
}

pub fn area(b: [f64; 4]) -> Aabb {
    Aabb {
        min: DVec2::new(b[0], b[1]),
        max: DVec2::new(b[2], b[3]),
    }
}

/// FNV-1a, 64 bits.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The hash text of every case: `NAME WIDTH HEIGHT FNV1A64` one case a line.
pub fn render_hashes() -> Result<String, String> {
    let mut out = String::new();
    out.push_str(
        "# rgeofield render hashes: FNV-1a 64 of the fast-path RGBA8 bytes of each case in\n",
    );
    out.push_str("# tests/common/render.rs. Written by `RGEOFIELD_BLESS=1 cargo test --release --test native raster::images`;\n");
    out.push_str("# checked natively (tests/native/raster/images.rs) and in wasm (tests/wasm_node.rs, tests/wasm_browser.rs).\n");
    out.push_str("# name width height fnv1a64\n");
    for case in CASES {
        let field = case.field()?;
        let rgba = case.render_fast(&field)?;
        let (w, h) = case.size();
        let _ = writeln!(out, "{} {w} {h} {:016x}", case.name, fnv1a64(&rgba));
    }
    Ok(out)
}

/// Compares hash texts; returns the number of cases, or a report naming every differing case.
pub fn compare_hashes(golden: &str, actual: &str) -> Result<usize, String> {
    let (want, got) = (super::data_lines(golden), super::data_lines(actual));
    let mut report = String::new();
    for k in 0..want.len().max(got.len()) {
        let (w, g) = (want.get(k), got.get(k));
        if w != g {
            let _ = writeln!(
                report,
                "  expected {}\n  found    {}",
                w.unwrap_or(&"<missing>"),
                g.unwrap_or(&"<missing>")
            );
        }
    }
    if report.is_empty() {
        Ok(want.len())
    } else {
        Err(format!(
            "render hashes differ from {HASHES_PATH}:\n{report}"
        ))
    }
}

/// Renders every case and compares the hashes with `golden`.
pub fn check_render_hashes(golden: &str) -> Result<usize, String> {
    compare_hashes(golden, &render_hashes()?)
}

/// The comparison must be able to fail: one changed byte in one case's image is reported,
/// and only that case.
pub fn check_hash_comparison_can_fail() -> Result<(), String> {
    let case = case_named("unit_point");
    let field = case.field()?;
    let mut rgba = case.render_fast(&field)?;
    let (w, h) = case.size();
    let good = format!("{} {w} {h} {:016x}\n", case.name, fnv1a64(&rgba));
    if let Some(b) = rgba.get_mut(4 * (w * 100 + 100)) {
        *b ^= 1;
    }
    let bad = format!("{} {w} {h} {:016x}\n", case.name, fnv1a64(&rgba));
    match compare_hashes(&good, &bad) {
        Ok(_) => Err("compare_hashes accepted an image with one changed byte".into()),
        Err(report) if report.matches("expected").count() == 1 && report.contains("unit_point") => {
            Ok(())
        }
        Err(report) => Err(format!("the changed byte was reported badly:\n{report}")),
    }
}
