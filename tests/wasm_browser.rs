//! Golden values in wasm in a headless browser: the bits must equal the native ones in
//! `tests/golden/values.txt` (see `tests/common/mod.rs`).
//! The renderer's bytes must hash as natively (`tests/golden/render_hashes.txt`, see
//! `tests/common/render.rs`).
//!
//! Needs a WebDriver: `CHROMEDRIVER=/usr/bin/chromedriver` (Chromium's flags are in
//! `webdriver.json`); scripts/test.sh runs it with `WASM_BINDGEN_TEST_ONLY_WEB=1`, and skips it
//! in the Node pass with `WASM_BINDGEN_TEST_ONLY_NODE=1`.
#![cfg(target_arch = "wasm32")]

mod common;

wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

wasm_golden_tests!("browser");
