//! Golden values in wasm under Node.js (the default wasm-bindgen-test environment): the bits
//! must equal the native ones in `tests/golden/values.txt` (see `tests/common/mod.rs`).
//! The renderer's bytes must hash as natively (`tests/golden/render_hashes.txt`, see
//! `tests/common/render.rs`).
//!
//! `CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//!  cargo test --target wasm32-unknown-unknown --tests` (scripts/test.sh does this).
#![cfg(target_arch = "wasm32")]

mod common;

use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn golden_values_match_native() {
    match common::check(common::GOLDEN) {
        Ok(n) => assert!(n > 0, "the golden file has no entries"),
        Err(report) => panic!("wasm (Node) differs from native:\n{report}"),
    }
}

#[wasm_bindgen_test]
fn comparison_reports_a_flipped_bit() {
    common::check_comparison_can_fail().unwrap();
}

/// The fast renderer's bytes for every reference-image case (`tests/common/render.rs`) hash as
/// natively (`tests/golden/render_hashes.txt`).
#[wasm_bindgen_test]
fn render_hashes_match_native() {
    match common::render::check_render_hashes(common::render::HASHES) {
        Ok(n) => assert_eq!(n, common::render::CASES.len(), "one hash per render case"),
        Err(report) => panic!("wasm (Node) renders differ from native:\n{report}"),
    }
}

#[wasm_bindgen_test]
fn render_hash_comparison_reports_a_changed_byte() {
    common::render::check_hash_comparison_can_fail().unwrap();
}
