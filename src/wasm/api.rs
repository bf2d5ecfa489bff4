//! Free functions: touched tiles, option validation, the Earth's radius, wasm memory.

use super::error::ArgError;
use super::live::at_options;
use super::load::load_options;
use super::render::render_options;
use super::route::{check_options, plan_options};
use crate::field::touched_tiles;
use wasm_bindgen::prelude::*;

/// The Web Mercator tiles at `zoom` (0–30; deeper reads as 30) that lon/lat boxes
/// `[[west, south, east, north], …]` meet, as a Uint32Array `[x0, y0, x1, y1, …]`, each tile
/// once, in row order (positions beyond the world clamp to its edge tiles); undefined when they
/// meet more than 4096 tiles (re-draw everything then).
#[wasm_bindgen(js_name = touchedTiles)]
pub fn touched_tiles_js(
    #[wasm_bindgen(unchecked_param_type = "LonLatBox[]")] bounds: JsValue,
    zoom: u32,
) -> Result<Option<Vec<u32>>, JsValue> {
    let boxes: Vec<[f64; 4]> = serde_wasm_bindgen::from_value(bounds).map_err(|_| {
        ArgError::Input(
            "touchedTiles takes a list of [west, south, east, north] boxes in degrees".into(),
        )
    })?;
    Ok(touched_tiles(&boxes, zoom))
}

/// Throws the Error that the call `kind` ("load", "render", "check", "plan" or "at") would
/// throw for `options`, and returns undefined when it would throw none for them.
#[wasm_bindgen(js_name = validateOptions)]
pub fn validate_options(
    #[wasm_bindgen(unchecked_param_type = "OptionsKind")] kind: &str,
    #[wasm_bindgen(unchecked_param_type = "unknown")] options: JsValue,
) -> Result<(), JsValue> {
    match kind {
        "load" => load_options(options).map(drop),
        "render" => Ok(render_options(options)?.validate()?),
        "check" => check_options(options).map(drop),
        "plan" => plan_options(options).map(drop),
        "at" => at_options(options).map(drop),
        _ => Err(ArgError::Input(format!(
            "validateOptions: unknown kind \"{kind}\"; expected \"load\", \"render\", \"check\", \"plan\" or \"at\""
        ))
        .into()),
    }
}

/// The radius of the sphere the core measures on, in metres (6 378 137, WGS 84's equatorial
/// radius): distances in JavaScript agree with `checkRoute`'s when they use it.
#[wasm_bindgen(js_name = earthRadius)]
pub fn earth_radius() -> f64 {
    crate::EARTH_RADIUS
}

/// The size of this instance's WebAssembly memory in bytes (it grows, never shrinks): what a
/// long session watches to see that memory stays flat.
#[wasm_bindgen(js_name = memoryBytes)]
pub fn memory_bytes() -> f64 {
    core::arch::wasm32::memory_size(0) as f64 * 65_536.0
}
