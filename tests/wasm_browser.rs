//! Golden values in wasm in a headless browser: the bits must equal the native ones in
//! `tests/golden/values.txt` (see `tests/common/mod.rs`).
//!
//! Needs a WebDriver: `CHROMEDRIVER=/usr/bin/chromedriver` (Chromium's flags are in
//! `webdriver.json`); scripts/test.sh runs it with `WASM_BINDGEN_TEST_ONLY_WEB=1`, and skips it
//! in the Node pass with `WASM_BINDGEN_TEST_ONLY_NODE=1`.
#![cfg(target_arch = "wasm32")]

mod common;

use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn golden_values_match_native() {
    match common::check(common::GOLDEN) {
        Ok(n) => assert!(n > 0, "the golden file has no entries"),
        Err(report) => panic!("wasm (browser) differs from native:\n{report}"),
    }
}

#[wasm_bindgen_test]
fn comparison_reports_a_flipped_bit() {
    common::check_comparison_can_fail().unwrap();
}
