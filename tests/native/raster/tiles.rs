//! Rendered tiles beyond the stored images (cases in `tests/common/render.rs`): seams between
//! adjacent tiles, round kernels at 70° N, 512-px tiles against their quadrants, the world
//! tile, ramps, and two custom-ramp regressions.

use crate::common;

use common::render::{case_named, RenderCase};
use rgeofield::raster::{PixelGrid, Ramp};
use rgeofield::{DVec2, Field};

use super::images::{compare, image_path, omega_of, pixel_near, read_png, rgba_at, TOLERANCE};

// ---------------------------------------------------------------------------------------------
// Seams, latitude, resolution.

fn render(name: &str) -> (RenderCase, Field, Vec<u8>) {
    let case = *case_named(name);
    let field = case.field().unwrap();
    let fast = case.render_fast(&field).unwrap();
    (case, field, fast)
}

/// `a` and `b` (same length) differ by at most [`TOLERANCE`]; returns how many bytes differ.
fn assert_close(a: &[u8], b: &[u8], what: &str) -> usize {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let mut differing = 0;
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        if x != y {
            differing += 1;
        }
        assert!(
            x.abs_diff(*y) <= TOLERANCE,
            "{what}: byte {k} (pixel {}, channel {}) is {x} vs {y}",
            k / 4,
            k % 4
        );
    }
    differing
}

/// Rows `rows` of a `width`-pixel image, columns `cols`.
fn crop(
    img: &[u8],
    width: usize,
    rows: std::ops::Range<usize>,
    cols: std::ops::Range<usize>,
) -> Vec<u8> {
    rows.flat_map(|j| img[4 * (j * width + cols.start)..4 * (j * width + cols.end)].to_vec())
        .collect()
}

/// Column `i` of a square tile, as RGBA pixels.
fn column(img: &[u8], size: usize, i: usize) -> Vec<[u8; 4]> {
    (0..size).map(|j| rgba_at(img, size, i, j)).collect()
}

fn background(case: &RenderCase) -> [u8; 4] {
    case.ramp().colour(0.0)
}

/// Adjacent pixels across a seam: both coloured (a unit reaches over) at some rows, and never
/// further apart than the field's slope allows: |∇σ| ≤ √(2/e)/s for a kernel of s metres, and
/// the narrowest kernel here (s ≈ 56 m) changes R by at most 14 levels over one 3.6 m pixel.
fn assert_seam(a: &[[u8; 4]], b: &[[u8; 4]], bg: [u8; 4], what: &str) -> usize {
    let both = a
        .iter()
        .zip(b)
        .filter(|(x, y)| **x != bg && **y != bg)
        .count();
    assert!(
        both > 20,
        "{what}: only {both} pixel pairs are coloured on both sides"
    );
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let d = x
            .iter()
            .zip(y)
            .map(|(p, q)| p.abs_diff(*q))
            .max()
            .unwrap_or(0);
        assert!(
            d <= 16,
            "{what}: pixel {k} along the seam jumps from {x:?} to {y:?}"
        );
    }
    both
}

#[test]
fn tiles_side_by_side_join_and_equal_the_double_width_strip() {
    let (left, field, l) = render("mixed_z15_8472_12354");
    let (right, _, r) = render("mixed_z15_8473_12354");
    let (lg, rg) = (left.grid(), right.grid());
    assert_eq!(lg.rows, rg.rows, "adjacent tiles share their rows");
    let bg = background(&left);
    assert_seam(
        &column(&l, 256, 255),
        &column(&r, 256, 0),
        bg,
        "vertical edge",
    );
    // The heliport 98 m west of the edge reaches into the right tile on its own row.
    let (_, j) = pixel_near(&lg, DVec2::new(-86.9140, 40.4260)).unwrap();
    assert!(omega_of(rgba_at(&r, 256, 0, j)) > 0.8 && omega_of(rgba_at(&r, 256, 20, j)) > 0.5);
    let strip = PixelGrid {
        width: 512,
        x0: lg.x0,
        dx: lg.dx,
        rows: lg.rows.clone(),
    };
    let ramp = left.ramp();
    let mut whole = Vec::new();
    field.render_grid(&strip, &ramp, &mut Default::default(), &mut whole);
    let coincide = (0..256).all(|i| strip.x(256 + i).to_bits() == rg.x(i).to_bits());
    if coincide {
        let n = assert_close(
            &crop(&whole, 512, 0..256, 256..512),
            &r,
            "strip, right half",
        );
        eprintln!("double-width strip: centres coincide; right half: {n} bytes differ by 1");
    } else {
        // The strip's right half is ulps away from the right tile's centres: compare each
        // tile's two edge columns with the reference at its own centres instead.
        eprintln!("double-width strip: centres differ by ulps; edge columns vs the reference");
        for (case, img) in [(&left, &l), (&right, &r)] {
            let reference = case.render_reference(&field);
            for i in [0, 1, 254, 255] {
                assert_close(
                    &crop(img, 256, 0..256, i..i + 1),
                    &crop(&reference, 256, 0..256, i..i + 1),
                    &format!("{} column {i}", case.name),
                );
            }
        }
    }
    // The left half of the strip has exactly the left tile's centres.
    let n = assert_close(&crop(&whole, 512, 0..256, 0..256), &l, "strip, left half");
    eprintln!("double-width strip: {n} bytes of the left half differ by 1");
}

#[test]
fn tiles_one_above_the_other_join_and_equal_the_double_height_strip() {
    let (top, field, t) = render("mixed_z15_8472_12354");
    let (bottom, _, b) = render("mixed_z15_8472_12355");
    let (tg, bgrid) = (top.grid(), bottom.grid());
    assert_eq!(
        (tg.x0, tg.dx),
        (bgrid.x0, bgrid.dx),
        "tiles one above the other share columns"
    );
    let bg = background(&top);
    let last_row: Vec<[u8; 4]> = (0..256).map(|i| rgba_at(&t, 256, i, 255)).collect();
    let first_row: Vec<[u8; 4]> = (0..256).map(|i| rgba_at(&b, 256, i, 0)).collect();
    assert_seam(&last_row, &first_row, bg, "horizontal edge");
    // The ellipse, centred in the bottom tile, reaches into the top one.
    let (i, _) = pixel_near(&tg, DVec2::new(-86.9180, 40.4175)).unwrap();
    assert!(
        omega_of(rgba_at(&t, 256, i, 255)) > 0.5,
        "the ellipse does not reach the top tile"
    );
    let strip = PixelGrid {
        rows: tg.rows.iter().chain(&bgrid.rows).copied().collect(),
        ..tg.clone()
    };
    let mut whole = Vec::new();
    field.render_grid(&strip, &top.ramp(), &mut Default::default(), &mut whole);
    let n = assert_close(
        &whole,
        &[t, b].concat(),
        "double-height strip vs the two tiles",
    );
    eprintln!("double-height strip: {n} bytes differ by 1");
}

/// Pixels with Ω > `t` along the row and the column through the brightest pixel.
fn extent(img: &[u8], size: usize, t: f64) -> (usize, usize) {
    let (k, _) = img
        .chunks_exact(4)
        .enumerate()
        .max_by_key(|(_, p)| p[0])
        .unwrap();
    let (ci, cj) = (k % size, k / size);
    let above = |i: usize, j: usize| omega_of(rgba_at(img, size, i, j)) > t;
    let x = (0..size).filter(|&i| above(i, cj)).count();
    let y = (0..size).filter(|&j| above(ci, j)).count();
    (x, y)
}

#[test]
fn kernels_stay_round_in_metres_at_70_north() {
    let (north, _, n) = render("kernel_70n_z13");
    let (_, _, e) = render("kernel_equator_z13");
    let t = 25.5 / 255.0; // R ≥ 26
    let (nx, ny) = extent(&n, 256, t);
    let (ex, ey) = extent(&e, 256, t);
    // Diameter where e^(−d²/250²) = t, in metres; Mercator pixels at latitude φ are
    // 2πR·cos φ / (2¹³·256) metres.
    let d = 2.0 * 250.0 * (1.0 / t).ln().sqrt();
    let px = |lat: f64| {
        2.0 * std::f64::consts::PI * rgeofield::EARTH_RADIUS * lat.to_radians().cos()
            / (8192.0 * 256.0)
    };
    let lat = north.grid().rows[128];
    let (want_n, want_e) = (d / px(lat), d / px(0.022));
    for (got, want, what) in [
        (nx, want_n, "70° N, x"),
        (ny, want_n, "70° N, y"),
        (ex, want_e, "equator, x"),
        (ey, want_e, "equator, y"),
    ] {
        assert!(
            (got as f64 - want).abs() <= 1.5,
            "{what}: {got} pixels above Ω = 0.1, expected {want:.1}"
        );
    }
    let round = nx as f64 / ny as f64;
    assert!(
        (round - 1.0).abs() < 0.03,
        "70° N kernel is {nx}×{ny} pixels: not round"
    );
    let stretch = (nx + ny) as f64 / (ex + ey) as f64;
    let sec = 1.0 / lat.to_radians().cos();
    assert!(
        (stretch / sec - 1.0).abs() < 0.05,
        "70° N kernel is {stretch:.3}× the equator's, expected 1/cos φ = {sec:.3}"
    );
}

#[test]
fn tiles_of_512_pixels_are_the_256_pixel_tile_at_double_resolution() {
    let (big, field, fast) = render("mixed_z14_4236_6177_512");
    assert_eq!(fast.len(), 512 * 512 * 4);
    let grid = big.grid();
    // Against the exact reference at the 512 centres.
    let reference = field.render_reference(&grid, &big.ramp());
    assert_close(&fast, &reference, "512-px tile vs its reference");
    // Each quarter is the z15 tile below it, whose stored image shares its rows exactly and
    // its columns to within ulps.
    for (qx, qy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
        let name = format!("mixed_z15_{}_{}", 8472 + qx, 12354 + qy);
        let quarter = case_named(&name);
        let qg = quarter.grid();
        assert_eq!(
            &grid.rows[256 * qy..256 * (qy + 1)],
            &qg.rows[..],
            "{name}: rows"
        );
        assert!((grid.x(256 * qx) - qg.x0).abs() <= 1e-12, "{name}: columns");
        let stored = read_png(&image_path(&name)).unwrap();
        let part = crop(
            &fast,
            512,
            256 * qy..256 * (qy + 1),
            256 * qx..256 * (qx + 1),
        );
        if let Err(report) = compare(&stored, &part, 256, 256, TOLERANCE) {
            panic!("quarter {qx},{qy} of the 512-px tile vs tests/images/{name}.png: {report}");
        }
    }
    // And the 256-px tile samples the same area: every 256 centre is the corner of four
    // 512 pixels, whose colours it lies between to within a few levels (not exactly: Ω, a
    // maximum, has creases where two units meet, and a centre on one can be below all four).
    let (_, _, small) = render("ramp_prototype");
    let mut worst = 0;
    for j in 0..256 {
        for i in 0..256 {
            let s = rgba_at(&small, 256, i, j);
            let quad = [(0, 0), (1, 0), (0, 1), (1, 1)]
                .map(|(a, b)| rgba_at(&fast, 512, 2 * i + a, 2 * j + b));
            for c in 0..4 {
                let lo = quad.iter().map(|p| p[c]).min().unwrap();
                let hi = quad.iter().map(|p| p[c]).max().unwrap();
                let out = (i32::from(lo) - i32::from(s[c])).max(i32::from(s[c]) - i32::from(hi));
                worst = worst.max(out);
                assert!(
                    out <= 3,
                    "256-px pixel ({i}, {j}) channel {c} = {} is outside its four 512-px neighbours {lo}…{hi}",
                    s[c]
                );
            }
        }
    }
    eprintln!("256-px tile vs its 512-px neighbours: at most {worst} levels outside");
}

#[test]
fn world_tile_spans_every_continent() {
    let (case, _, fast) = render("world_z0");
    let bg = background(&case);
    let coloured = fast.chunks_exact(4).filter(|p| *p != bg).count();
    assert!(
        coloured > 2000,
        "only {coloured} coloured pixels in the world tile"
    );
}

/// The ramp of each ramp case is the one named, and the ramps differ on the same field.
#[test]
fn each_ramp_colours_the_same_field_differently() {
    let names = ["ramp_prototype", "ramp_heat", "ramp_viridis", "ramp_custom"];
    let images: Vec<(RenderCase, Vec<u8>)> = names
        .iter()
        .map(|n| {
            let (c, _, img) = render(n);
            (c, img)
        })
        .collect();
    for (k, (case, img)) in images.iter().enumerate() {
        let ramp: Ramp = case.ramp();
        // The north-east corner of the tile is free; the block is fully restricted.
        assert_eq!(
            rgba_at(img, 256, 255, 0),
            ramp.colour(0.0),
            "{}: free corner",
            case.name
        );
        let (i, j) = pixel_near(&case.grid(), DVec2::new(-86.9185, 40.4220)).unwrap();
        assert_eq!(
            rgba_at(img, 256, i, j),
            ramp.colour(1.0),
            "{}: inside the block",
            case.name
        );
        for (other, o) in images.iter().skip(k + 1) {
            assert_ne!(
                img, o,
                "{} and {} are the same image",
                case.name, other.name
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Regression tests of two renderer bugs this suite found (custom ramps), now fixed.

/// Fast against reference on the mixed Lafayette tile with `ramp`: the largest channel
/// difference, and where.
fn worst_against_reference(ramp: &Ramp) -> (u8, String) {
    let case = case_named("ramp_prototype");
    let field = case.field().unwrap();
    let grid = case.grid();
    let mut fast = Vec::new();
    field.render_grid(&grid, ramp, &mut Default::default(), &mut fast);
    let slow = field.render_reference(&grid, ramp);
    let (d, k) = fast
        .iter()
        .zip(&slow)
        .enumerate()
        .map(|(k, (a, b))| (a.abs_diff(*b), k / 4))
        .max()
        .unwrap_or((0, 0));
    let (i, j) = (k % grid.width, k / grid.width);
    let at = format!(
        "pixel (x {i}, y {j}): rendered {:?}, reference {:?}",
        rgba_at(&fast, grid.width, i, j),
        rgba_at(&slow, grid.width, i, j)
    );
    (d, at)
}

/// `Ramp::invisible_below` once looked only at the slope of the first segment; when that
/// segment ended below the cut-off Ω (≈ 1/512) the cut-off landed on a later, visible segment
/// and every pixel far from all units got the colour of Ω ≈ 0.002 instead of Ω = 0.
#[test]
fn custom_ramp_with_a_short_first_segment_keeps_its_background() {
    let ramp = Ramp::from_stops(&[
        (0.0, [0.0, 0.0, 0.0, 0.0]),
        (0.001, [0.0, 0.0, 0.0, 0.0]),
        (0.01, [255.0, 255.0, 255.0, 255.0]),
        (1.0, [255.0, 0.0, 0.0, 255.0]),
    ])
    .unwrap();
    let (d, at) = worst_against_reference(&ramp);
    assert!(d <= TOLERANCE, "off by {d} at {at}");
}

/// The fast path colours through a table over q = −ln Ω; with a fixed 4096 entries a ramp
/// steeper than ≈ 1000 levels per unit Ω missed ±1 and a step (two stops at the same Ω, which
/// `from_stops` accepts) missed by 255. The table is now sized from the ramp's slopes, and
/// ramps too steep for any table are coloured exactly.
#[test]
fn steep_custom_ramps_stay_within_one_of_the_reference() {
    let steep = Ramp::from_stops(&[
        (0.0, [0.0; 4]),
        (0.5, [0.0; 4]),
        (0.52, [255.0; 4]),
        (1.0, [255.0; 4]),
    ])
    .unwrap();
    let step = Ramp::from_stops(&[
        (0.0, [0.0; 4]),
        (0.5, [0.0; 4]),
        (0.5, [255.0; 4]),
        (1.0, [255.0; 4]),
    ])
    .unwrap();
    for (name, ramp) in [("steep", steep), ("step", step)] {
        let (d, at) = worst_against_reference(&ramp);
        assert!(d <= TOLERANCE, "{name} ramp: off by {d} at {at}");
    }
}
