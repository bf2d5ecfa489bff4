//! Golden values, native side: the same computation as `tests/wasm_node.rs` and
//! `tests/wasm_browser.rs`, compared with the same file (see `tests/common/mod.rs`).
//!
//! `RGEOFIELD_BLESS=1 cargo test --test native field::golden` rewrites `tests/golden/values.txt`.
use crate::common;

use std::path::Path;

#[test]
fn golden_values_match() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(common::GOLDEN_PATH);
    let actual =
        common::render().unwrap_or_else(|e| panic!("a golden fixture failed to load: {e}"));
    if std::env::var_os("RGEOFIELD_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &actual)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        eprintln!("RGEOFIELD_BLESS=1: wrote {}", path.display());
        return;
    }
    let golden = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "cannot read {} ({e}); create it with RGEOFIELD_BLESS=1",
            path.display()
        )
    });
    match common::compare(&golden, &actual) {
        Ok(n) => eprintln!("{n} golden entries match"),
        Err(report) => panic!(
            "{report}\nIf the change is intended, regenerate with RGEOFIELD_BLESS=1 cargo test --test native field::golden \
             and check that the wasm tests still match."
        ),
    }
}

#[test]
fn comparison_reports_a_flipped_bit() {
    common::check_comparison_can_fail().unwrap();
}

/// What each fixture is meant to contain, so that a blessed file cannot hide a fixture that
/// stopped loading.
#[test]
fn fixtures_load_as_intended() {
    let counts = common::case_counts().unwrap();
    let expected = [
        ("planar_units", 13, 2),
        ("planar_anisotropic", 5, 0),
        ("planar_anisotropic_union", 5, 0),
        ("ellipse_b", 3, 1),
        ("lonlat_units", 6, 1),
        ("lonlat_units_union", 6, 1),
        ("lar_backend", 4, 1),
    ];
    assert_eq!(
        counts, expected,
        "(name, units loaded, features rejected) per golden case"
    );
}
