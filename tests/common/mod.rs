//! Helpers shared by the native test binary (`tests/native/`) and the wasm ones
//! (`tests/wasm_node.rs`, `tests/wasm_browser.rs`, `tests/route_wasm.rs`): the golden values
//! (this file), the reference-image cases ([`render`]), the one generator ([`rng`]) and the
//! planning room with its reference cost ([`room`]).
//!
//! Golden values: a fixed set of documents is evaluated on fixed grids with the public core
//! API (`load_str`, `Field::value_at`, `Field::gradient_at`). The f64 bit patterns are written
//! one entry a line and compared with `tests/golden/values.txt`: when the native run
//! (`tests/native/field/golden.rs`) and both wasm runs all match the same file, native and
//! wasm give identical bits.
//!
//! Regenerate the file (native only) with
//! `RGEOFIELD_BLESS=1 cargo test --test native field::golden`.
//!
//! The reference-image cases and their render hashes (`tests/golden/render_hashes.txt`) are in
//! [`render`].
#![allow(dead_code)] // each test crate uses a different part of this module

pub mod render;
pub mod rng;
pub mod room;
pub mod time_expanded;

use rgeofield::{load_str, Combine, DVec2, LoadOptions};
use std::fmt::Write as _;

/// A plane field whose only loaded unit is far away (at −5000, −5000): the empty field the
/// filed-flight tests file their flights into.
pub fn far_field() -> rgeofield::Field {
    load_str(
        r#"{"type": "Point", "coordinates": [-5000, -5000], "repulsion": [[1, 0], [0, 1]]}"#,
        &LoadOptions::planar(),
    )
    .unwrap()
}

/// The golden file, as compiled into the test (the native test reads it from disk instead).
pub const GOLDEN: &str = include_str!("../golden/values.txt");
/// Where the golden file lives, relative to the crate root.
pub const GOLDEN_PATH: &str = "tests/golden/values.txt";

/// `n` evenly spaced values from `from` to `to` (both included).
#[derive(Clone, Copy)]
struct Axis {
    from: f64,
    to: f64,
    n: usize,
}

impl Axis {
    fn at(self, i: usize) -> f64 {
        self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64
    }
}

/// One document, how it is loaded, and where it is evaluated.
struct Case {
    name: &'static str,
    doc: &'static str,
    options: fn() -> LoadOptions,
    x: Axis,
    y: Axis,
}

fn planar_union() -> LoadOptions {
    LoadOptions {
        combine: Combine::Union,
        ..LoadOptions::planar()
    }
}

fn lonlat_union() -> LoadOptions {
    LoadOptions {
        combine: Combine::Union,
        ..LoadOptions::default()
    }
}

/// Planar grids avoid round steps so that most samples are not at special points.
const PLANAR_X: Axis = Axis {
    from: -103.5,
    to: 101.3,
    n: 13,
};
const PLANAR_Y: Axis = Axis {
    from: -99.0,
    to: 104.0,
    n: 13,
};
/// Around Lafayette, Indiana: about 2.5 km × 2.9 km.
const LAFAYETTE_X: Axis = Axis {
    from: -86.9330,
    to: -86.8930,
    n: 13,
};
const LAFAYETTE_Y: Axis = Axis {
    from: 40.4080,
    to: 40.4340,
    n: 13,
};

const CASES: &[Case] = &[
    Case {
        name: "planar_units",
        doc: include_str!("../golden/fixtures/planar_units.rgeojson"),
        options: LoadOptions::planar,
        x: PLANAR_X,
        y: PLANAR_Y,
    },
    Case {
        name: "planar_anisotropic",
        doc: include_str!("../golden/fixtures/planar_anisotropic.rgeojson"),
        options: LoadOptions::planar,
        x: PLANAR_X,
        y: PLANAR_Y,
    },
    Case {
        name: "planar_anisotropic_union",
        doc: include_str!("../golden/fixtures/planar_anisotropic.rgeojson"),
        options: planar_union,
        x: PLANAR_X,
        y: PLANAR_Y,
    },
    Case {
        name: "ellipse_b",
        doc: include_str!("../golden/fixtures/ellipse_b.rgeojson"),
        options: LoadOptions::planar,
        x: PLANAR_X,
        y: PLANAR_Y,
    },
    Case {
        name: "lonlat_units",
        doc: include_str!("../golden/fixtures/lonlat_units.rgeojson"),
        options: LoadOptions::default,
        x: LAFAYETTE_X,
        y: LAFAYETTE_Y,
    },
    Case {
        name: "lonlat_units_union",
        doc: include_str!("../golden/fixtures/lonlat_units.rgeojson"),
        options: lonlat_union,
        x: LAFAYETTE_X,
        y: LAFAYETTE_Y,
    },
    Case {
        name: "lar_backend",
        doc: include_str!("../golden/fixtures/lar_backend.json"),
        options: LoadOptions::default,
        x: LAFAYETTE_X,
        y: LAFAYETTE_Y,
    },
];

/// Names of the cases and `(units loaded, features rejected)` for each, for sanity checks.
pub fn case_counts() -> Result<Vec<(&'static str, usize, usize)>, String> {
    CASES
        .iter()
        .map(|c| {
            let field = load_str(c.doc, &(c.options)()).map_err(|e| format!("{}: {e}", c.name))?;
            Ok((c.name, field.unit_count(), field.issues().len()))
        })
        .collect()
}

/// Evaluates every case and renders the golden text.
///
/// Format: `case NAME units=N issues=N` opens each case; then one entry a line,
/// `NAME I J XBITS YBITS VALUEBITS GXBITS GYBITS # decimals`, bits as 16 hex digits. Only the
/// part before `#` is compared.
pub fn render() -> Result<String, String> {
    let mut out = String::new();
    out.push_str(
        "# rgeofield golden values: bit patterns of Field::value_at and Field::gradient_at.\n",
    );
    out.push_str("# Written by `RGEOFIELD_BLESS=1 cargo test --test native field::golden`; checked natively and in wasm.\n");
    out.push_str("# name i j x y value dvalue/dx dvalue/dy (f64 bits, hex) # (x, y) value in decimal, for people\n");
    for case in CASES {
        let field =
            load_str(case.doc, &(case.options)()).map_err(|e| format!("{}: {e}", case.name))?;
        let _ = writeln!(
            out,
            "case {} units={} issues={}",
            case.name,
            field.unit_count(),
            field.issues().len()
        );
        for j in 0..case.y.n {
            for i in 0..case.x.n {
                let p = DVec2::new(case.x.at(i), case.y.at(j));
                let v = field.value_at(p);
                let g = field.gradient_at(p);
                let _ = writeln!(
                    out,
                    "{} {i} {j} {:016x} {:016x} {:016x} {:016x} {:016x} # ({:?}, {:?}) {:?}",
                    case.name,
                    p.x.to_bits(),
                    p.y.to_bits(),
                    v.to_bits(),
                    g.x.to_bits(),
                    g.y.to_bits(),
                    p.x,
                    p.y,
                    v
                );
            }
        }
    }
    Ok(out)
}

/// The compared part of each line: comments and decimals dropped.
pub fn data_lines(text: &str) -> Vec<&str> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .collect()
}

const FIELDS: [&str; 5] = ["x", "y", "value", "d/dx", "d/dy"];

/// Explains how two entry lines differ, field by field, with decimals and the ULP distance.
fn explain(expected: &str, actual: &str) -> String {
    let e: Vec<&str> = expected.split_whitespace().collect();
    let a: Vec<&str> = actual.split_whitespace().collect();
    let mut out = format!("  expected: {expected}\n  actual:   {actual}\n");
    if e.len() != 8 || a.len() != 8 || e[..3] != a[..3] {
        return out;
    }
    for (k, name) in FIELDS.iter().enumerate() {
        let (Ok(eb), Ok(ab)) = (
            u64::from_str_radix(e[3 + k], 16),
            u64::from_str_radix(a[3 + k], 16),
        ) else {
            continue;
        };
        if eb != ab {
            let (ef, af) = (f64::from_bits(eb), f64::from_bits(ab));
            let ulps = (eb as i64).wrapping_sub(ab as i64).unsigned_abs();
            let _ = writeln!(
                out,
                "  {name}: expected {ef:?} ({eb:016x}), found {af:?} ({ab:016x}), {ulps} ulp apart"
            );
        }
    }
    out
}

/// Compares a rendering with the golden text; returns the number of entries compared, or a
/// report naming the first differing entry and how many differ.
pub fn compare(golden: &str, actual: &str) -> Result<usize, String> {
    let (want, got) = (data_lines(golden), data_lines(actual));
    let differing: Vec<usize> = (0..want.len().max(got.len()))
        .filter(|&k| want.get(k) != got.get(k))
        .collect();
    let Some(&first) = differing.first() else {
        return Ok(want.iter().filter(|l| !l.starts_with("case ")).count());
    };
    let mut report = format!(
        "golden values differ: {} of {} lines (golden has {}, this run has {}); first at line {} of the data:\n",
        differing.len(),
        want.len().max(got.len()),
        want.len(),
        got.len(),
        first + 1
    );
    report.push_str(&explain(
        want.get(first).unwrap_or(&"<missing>"),
        got.get(first).unwrap_or(&"<missing>"),
    ));
    Err(report)
}

/// Computes the values and compares them with `golden`.
pub fn check(golden: &str) -> Result<usize, String> {
    compare(golden, &render()?)
}

/// The comparison must be able to fail: flips the last bit of one value in a fresh rendering
/// and checks that `compare` names exactly that entry.
pub fn check_comparison_can_fail() -> Result<(), String> {
    let actual = render()?;
    let lines: Vec<&str> = actual.lines().collect();
    let victim = lines
        .iter()
        .position(|l| l.starts_with("planar_units 6 6 "))
        .ok_or("no entry planar_units 6 6 in the rendering")?;
    let mut fields: Vec<String> = lines[victim]
        .split_whitespace()
        .map(str::to_string)
        .collect();
    let bits = u64::from_str_radix(&fields[5], 16).map_err(|e| e.to_string())? ^ 1;
    fields[5] = format!("{bits:016x}");
    let mut tampered: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    tampered[victim] = fields.join(" ");
    match compare(&tampered.join("\n"), &actual) {
        Ok(_) => Err("compare accepted a value with one flipped bit".into()),
        Err(report)
            if report.contains("1 of")
                && report.contains("planar_units 6 6")
                && report.contains("1 ulp") =>
        {
            Ok(())
        }
        Err(report) => Err(format!(
            "compare caught the flipped bit but reported it badly:\n{report}"
        )),
    }
}

/// The wasm tests of the golden files, written once for both wasm test binaries
/// (`tests/wasm_node.rs`, `tests/wasm_browser.rs`); `$env` names the environment in messages.
#[cfg(target_arch = "wasm32")]
#[macro_export]
macro_rules! wasm_golden_tests {
    ($env:literal) => {
        #[wasm_bindgen_test::wasm_bindgen_test]
        fn golden_values_match_native() {
            match common::check(common::GOLDEN) {
                Ok(n) => assert!(n > 0, "the golden file has no entries"),
                Err(report) => panic!("wasm ({}) differs from native:\n{report}", $env),
            }
        }

        #[wasm_bindgen_test::wasm_bindgen_test]
        fn comparison_reports_a_flipped_bit() {
            common::check_comparison_can_fail().unwrap();
        }

        /// The fast renderer's bytes for every reference-image case hash as natively.
        #[wasm_bindgen_test::wasm_bindgen_test]
        fn render_hashes_match_native() {
            match common::render::check_render_hashes(common::render::HASHES) {
                Ok(n) => assert_eq!(n, common::render::CASES.len(), "one hash per render case"),
                Err(report) => panic!("wasm ({}) renders differ from native:\n{report}", $env),
            }
        }

        #[wasm_bindgen_test::wasm_bindgen_test]
        fn render_hash_comparison_reports_a_changed_byte() {
            common::render::check_hash_comparison_can_fail().unwrap();
        }
    };
}
