//! Reference images of the renderer: the fast path (`Field::render_tile` / `render_area`) must
//! match stored PNGs (`tests/images/`) to ±1 per channel. The PNGs are written from the exact
//! f64 reference path (`Field::render_reference`) by
//! `RGEOFIELD_BLESS=1 cargo test --release --test native raster::images`, which also rewrites the
//! fast-path hashes in `tests/golden/render_hashes.txt` that the wasm tests compare with.
//!
//! The cases are listed in `tests/common/render.rs`. Besides the images: what each image must
//! show (probes of Ω at chosen places, so a wrong image cannot be blessed unnoticed); seams,
//! latitude and resolution are in `tiles.rs`.
//! On a mismatch the fast image and a diff are written to `$CARGO_TARGET_TMPDIR/render_images/`.
use crate::common;

use common::render::{self as cases, case_named, probes, RenderCase, CASES};
use rgeofield::raster::PixelGrid;
use rgeofield::{DVec2, Field};
use std::path::{Path, PathBuf};

/// Largest accepted difference per channel between the fast path and the stored reference.
pub(super) const TOLERANCE: u8 = 1;

fn blessing() -> bool {
    std::env::var_os("RGEOFIELD_BLESS").is_some_and(|v| v == "1")
}

pub(super) fn image_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/images")
        .join(format!("{name}.png"))
}

/// A straight RGBA8 image, row-major.
pub(super) struct Image {
    pub(super) width: usize,
    pub(super) height: usize,
    pub(super) rgba: Vec<u8>,
}

pub(super) fn read_png(path: &Path) -> Result<Image, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let info = reader.info();
    if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
        return Err(format!(
            "{}: expected 8-bit RGBA, found {:?} {:?}",
            path.display(),
            info.color_type,
            info.bit_depth
        ));
    }
    let (width, height) = (info.width as usize, info.height as usize);
    let mut rgba = vec![0; 4 * width * height];
    reader
        .next_frame(&mut rgba)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Image {
        width,
        height,
        rgba,
    })
}

fn write_png(path: &Path, width: usize, height: usize, rgba: &[u8]) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width as u32, height as u32);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::High);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgba).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}

/// Compares `actual` (`width × height` RGBA) with `expected`: `Err` names the first pixel (in
/// row-major order) where a channel differs by more than `tol`, with both RGBA values, and how
/// many pixels differ so.
pub(super) fn compare(
    expected: &Image,
    actual: &[u8],
    width: usize,
    height: usize,
    tol: u8,
) -> Result<(), String> {
    if (expected.width, expected.height) != (width, height) || actual.len() != 4 * width * height {
        return Err(format!(
            "size differs: expected {}×{}, rendered {width}×{height} ({} bytes)",
            expected.width,
            expected.height,
            actual.len()
        ));
    }
    let mut first = None;
    let (mut count, mut worst) = (0usize, 0u8);
    for (k, (e, a)) in expected
        .rgba
        .chunks_exact(4)
        .zip(actual.chunks_exact(4))
        .enumerate()
    {
        let d = e
            .iter()
            .zip(a)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        if d > tol {
            count += 1;
            worst = worst.max(d);
            first.get_or_insert((
                k % width,
                k / width,
                [e[0], e[1], e[2], e[3]],
                [a[0], a[1], a[2], a[3]],
            ));
        }
    }
    match first {
        None => Ok(()),
        Some((x, y, e, a)) => Err(format!(
            "first differing pixel (x {x}, y {y}): expected RGBA {e:?}, rendered {a:?}; \
             {count} pixels differ by more than {tol} (at most {worst})"
        )),
    }
}

/// Writes the rendered image and a diff (magenta where a channel is off by more than
/// [`TOLERANCE`], grey elsewhere) for a person to look at; returns where.
fn save_failure(name: &str, expected: &Image, actual: &[u8]) -> String {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("render_images");
    let (w, h) = (expected.width, expected.height);
    let diff: Vec<u8> = expected
        .rgba
        .chunks_exact(4)
        .zip(actual.chunks_exact(4))
        .flat_map(|(e, a)| {
            let off = e.iter().zip(a).any(|(x, y)| x.abs_diff(*y) > TOLERANCE);
            let g = e[1] / 3;
            if off {
                [255, 0, 255, 255]
            } else {
                [g, g, g, 255]
            }
        })
        .collect();
    let got = dir.join(format!("{name}.rendered.png"));
    let dif = dir.join(format!("{name}.diff.png"));
    match write_png(&got, w, h, actual).and_then(|()| write_png(&dif, w, h, &diff)) {
        Ok(()) => format!("wrote {} and {}", got.display(), dif.display()),
        Err(e) => format!("could not write the failure images: {e}"),
    }
}

/// The stored image of `case`; under `RGEOFIELD_BLESS=1`, first rewritten from the reference.
fn stored_image(case: &RenderCase, field: &Field) -> Image {
    let path = image_path(case.name);
    if blessing() {
        let (w, h) = case.size();
        write_png(&path, w, h, &case.render_reference(field)).unwrap_or_else(|e| panic!("{e}"));
        eprintln!("RGEOFIELD_BLESS=1: wrote {}", path.display());
    }
    read_png(&path).unwrap_or_else(|e| {
        panic!(
            "{}: cannot read the reference image ({e}); create it with \
             RGEOFIELD_BLESS=1 cargo test --release --test native raster::images",
            case.name
        )
    })
}

/// The fast path of `name` against its stored reference image.
fn check_case(name: &str) {
    let case = case_named(name);
    assert!(case.png, "{name} has no stored image");
    let field = case.field().unwrap();
    let expected = stored_image(case, &field);
    let fast = case.render_fast(&field).unwrap();
    let (w, h) = case.size();
    if let Err(report) = compare(&expected, &fast, w, h, TOLERANCE) {
        panic!(
            "{name}: the fast renderer differs from tests/images/{name}.png: {report}\n{}\n\
             If the reference changed on purpose, regenerate with RGEOFIELD_BLESS=1 cargo test \
             --release --test render_images (and check the wasm tests).",
            save_failure(name, &expected, &fast)
        );
    }
    probe(case, &field, &fast);
}

macro_rules! image_tests {
    ($($name:ident),* $(,)?) => {
        $(#[test] fn $name() { check_case(stringify!($name)); })*
        /// The cases that have an image test above.
        const IMAGE_TESTS: &[&str] = &[$(stringify!($name)),*];
    };
}

image_tests!(
    unit_point,
    unit_point_anisotropic,
    unit_line,
    unit_rectangle,
    unit_ellipse,
    unit_polygon_hole,
    unit_multipolygon,
    planar_room,
    ramp_prototype,
    ramp_heat,
    ramp_viridis,
    ramp_custom,
    combine_union,
    mixed_z15_8472_12354,
    mixed_z15_8473_12354,
    mixed_z15_8472_12355,
    mixed_z15_8473_12355,
    kernel_70n_z13,
    kernel_equator_z13,
    world_z0,
    rooftop_z20,
);

#[test]
fn every_stored_image_has_a_case_and_a_test() {
    if blessing() {
        return; // the image tests are writing the files right now
    }
    let with_png: Vec<&str> = CASES.iter().filter(|c| c.png).map(|c| c.name).collect();
    assert_eq!(with_png, IMAGE_TESTS, "cases with a PNG vs image tests");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/images");
    let mut stored: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .collect();
    stored.sort();
    let mut wanted: Vec<String> = with_png.iter().map(|n| format!("{n}.png")).collect();
    wanted.sort();
    assert_eq!(stored, wanted, "files in tests/images/");
}

#[test]
fn comparison_reports_the_first_pixel_off_by_two() {
    let case = case_named("unit_point");
    let field = case.field().unwrap();
    let (w, h) = case.size();
    let reference = Image {
        width: w,
        height: h,
        rgba: case.render_reference(&field),
    };
    let mut off = reference.rgba.clone();
    assert!(compare(&reference, &off, w, h, TOLERANCE).is_ok());
    // One channel off by 1 passes; by 2 fails, naming that pixel and both colours.
    let k = 4 * (w * 42 + 17) + 1;
    off[k] = off[k].wrapping_add(if off[k] < 128 { 1 } else { 255 });
    assert!(compare(&reference, &off, w, h, TOLERANCE).is_ok());
    off[k] = off[k].wrapping_add(if off[k] < 128 { 1 } else { 255 });
    let report = compare(&reference, &off, w, h, TOLERANCE).unwrap_err();
    let (e, a) = (&reference.rgba[k - 1..k + 3], &off[k - 1..k + 3]);
    assert!(
        report.contains("(x 17, y 42)")
            && report.contains(&format!("{e:?}"))
            && report.contains(&format!("{a:?}"))
            && report.contains("1 pixels differ"),
        "{report}"
    );
    assert!(compare(&reference, &off[4..], w, h, TOLERANCE).is_err());
}

#[test]
fn render_hashes_match_golden() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(cases::HASHES_PATH);
    let actual = cases::render_hashes().unwrap();
    if blessing() {
        std::fs::write(&path, &actual).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        eprintln!("RGEOFIELD_BLESS=1: wrote {}", path.display());
    }
    let golden =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    match cases::compare_hashes(&golden, &actual) {
        Ok(n) => assert_eq!(n, CASES.len(), "one hash per case"),
        Err(report) => panic!("{report}If intended, regenerate with RGEOFIELD_BLESS=1 cargo test --release --test native raster::images"),
    }
}

#[test]
fn hash_comparison_reports_a_changed_byte() {
    cases::check_hash_comparison_can_fail().unwrap();
}

// ---------------------------------------------------------------------------------------------
// What the images show.

/// The pixel whose centre is nearest to `p` (input coordinates), if `p` is in the image.
pub(super) fn pixel_near(grid: &PixelGrid, p: DVec2) -> Option<(usize, usize)> {
    let i = ((p.x - grid.x0) / grid.dx).round();
    let j = grid
        .rows
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - p.y).abs().total_cmp(&(b.1 - p.y).abs()))?
        .0;
    (i >= 0.0 && (i as usize) < grid.width).then_some((i as usize, j))
}

pub(super) fn rgba_at(img: &[u8], width: usize, i: usize, j: usize) -> [u8; 4] {
    let k = 4 * (j * width + i);
    [img[k], img[k + 1], img[k + 2], img[k + 3]]
}

/// Ω read back from a prototype-ramp pixel (`R = 255Ω`, to ±0.5/255).
pub(super) fn omega_of(px: [u8; 4]) -> f64 {
    f64::from(px[0]) / 255.0
}

/// Checks the probes of `case` on its fast image.
fn probe(case: &RenderCase, field: &Field, fast: &[u8]) {
    let grid = case.grid();
    for (p, lo, hi) in probes(case.name) {
        let (i, j) = pixel_near(&grid, p)
            .unwrap_or_else(|| panic!("{}: probe {p} is off the image", case.name));
        let omega = omega_of(rgba_at(fast, grid.width, i, j));
        let exact = field.value_at(DVec2::new(grid.x(i), grid.rows[j]));
        assert!(
            omega >= lo - 0.6 / 255.0 && omega <= hi + 0.6 / 255.0,
            "{}: at {p} (pixel {i}, {j}) the image shows Ω ≈ {omega:.3} (field {exact:.4}), expected {lo}…{hi}",
            case.name
        );
    }
}
