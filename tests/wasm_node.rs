//! Golden values in wasm under Node.js (the default wasm-bindgen-test environment): the bits
//! must equal the native ones in `tests/golden/values.txt` (see `tests/common/mod.rs`).
//! The renderer's bytes must hash as natively (`tests/golden/render_hashes.txt`, see
//! `tests/common/render.rs`).
//!
//! `CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//!  cargo test --target wasm32-unknown-unknown --tests` (scripts/test.sh does this).
#![cfg(target_arch = "wasm32")]

mod common;

wasm_golden_tests!("Node");
