//! The JavaScript binding of what the Leaflet layer asks the core: switch instants as boxes,
//! touched tiles, option validation and the Earth's radius (format §6). Translation only.

use crate::field::{touched_tiles, MAX_SWITCHED_BOXES};
use crate::wasm::{at_options, check_render_options, load_options, touched_js, Field, JsTime};
use crate::wasm_route::{check_options, plan_options};
use wasm_bindgen::prelude::*;

/// A time argument as `at` reads it (RFC 3339 text or ms); `what` names it in errors.
fn seconds_of(v: JsValue, what: &str) -> Result<f64, JsError> {
    let t: JsTime = serde_wasm_bindgen::from_value(v).map_err(|_| {
        JsError::new(&format!(
            "{what} must be a time: milliseconds since 1970 or an RFC 3339 string"
        ))
    })?;
    t.seconds(what)
}

#[wasm_bindgen]
impl Field {
    /// `{ all, bounds: [[west, south, east, north], …] }`: the boxes (σ ≥ e⁻⁸, as `upsert`'s
    /// `bounds`) of every unit, loaded or temporary, that is active at one of `t0` and `t1`
    /// (RFC 3339 text or ms) and not at the other (time window, track window, expiry).
    /// `all: true`, with no bounds, when there would be more than 256 boxes: everything may
    /// have changed.
    #[wasm_bindgen(js_name = switchedBetween)]
    pub fn switched_between(&self, t0: JsValue, t1: JsValue) -> Result<JsValue, JsError> {
        let (t0, t1) = (seconds_of(t0, "t0")?, seconds_of(t1, "t1")?);
        let switched = self.inner.switched_between(t0, t1, MAX_SWITCHED_BOXES);
        let out = touched_js(&switched.clone().unwrap_or_default(), None)?;
        js_sys::Reflect::set(&out, &"all".into(), &switched.is_none().into())
            .map_err(|_| JsError::new("cannot build the result"))?;
        Ok(out)
    }
}

/// The Web Mercator tiles at `zoom` (0–30; deeper reads as 30) that lon/lat boxes
/// `[[west, south, east, north], …]` meet, as a Uint32Array `[x0, y0, x1, y1, …]`, each tile
/// once, in row order (positions beyond the world clamp to its edge tiles). At most 4096 tiles
/// are returned, the first rows first: a result of 4096 tiles may be incomplete (re-draw
/// everything then).
#[wasm_bindgen(js_name = touchedTiles)]
pub fn touched_tiles_js(bounds: JsValue, zoom: u32) -> Result<Vec<u32>, JsError> {
    let boxes: Vec<[f64; 4]> = serde_wasm_bindgen::from_value(bounds).map_err(|_| {
        JsError::new("touchedTiles takes a list of [west, south, east, north] boxes in degrees")
    })?;
    Ok(touched_tiles(&boxes, zoom))
}

/// Throws the Error that the call `kind` ("load", "render", "check", "plan" or "at") would
/// throw for `options`, and returns undefined when it would throw none for them.
#[wasm_bindgen(js_name = validateOptions)]
pub fn validate_options(kind: &str, options: JsValue) -> Result<(), JsError> {
    match kind {
        "load" => load_options(options).map(drop),
        "render" => check_render_options(options),
        "check" => check_options(options).map(drop),
        "plan" => plan_options(options).map(drop),
        "at" => at_options(options).map(drop),
        _ => Err(JsError::new(&format!(
            "validateOptions: unknown kind \"{kind}\"; expected \"load\", \"render\", \"check\", \"plan\" or \"at\""
        ))),
    }
}

/// The radius of the sphere the core measures on, in metres (6 378 137, WGS 84's equatorial
/// radius): distances in JavaScript agree with `checkRoute`'s when they use it.
#[wasm_bindgen(js_name = earthRadius)]
pub fn earth_radius() -> f64 {
    crate::EARTH_RADIUS
}
