//! Snapshots (`at`), temporary units (`upsert`, `remove`, `expire`) and the units switching
//! between two instants.

use super::convert::{options_from_js, set, text_of, time_arg, to_js};
use super::Field;
use crate::altitude::Height;
use crate::call_options::CallOptionsInput;
use crate::field::{Touched, MAX_SWITCHED_BOXES};
use crate::options::{AtInput, AT_OPTIONS, UPSERT_OPTIONS};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// `Field.at`'s options: the instant (seconds) and the height, checked.
pub(super) fn at_options(options: JsValue) -> Result<(Option<f64>, Option<Height>), JsValue> {
    // Read by the options' one reader (one copy of it in the wasm), against at's own names.
    let o: CallOptionsInput = options_from_js(options, "at", AT_OPTIONS)?;
    let o = AtInput {
        time: o.time,
        altitude: o.altitude,
        ground: o.ground,
    };
    Ok(o.resolve()?)
}

/// What a change touched: `{ ids, bounds: [[west, south, east, north], …] }` (input
/// coordinates; `ids` only from `expire`).
#[derive(Serialize)]
struct JsTouched {
    #[serde(skip_serializing_if = "Option::is_none")]
    ids: Option<Vec<String>>,
    bounds: Vec<[f64; 4]>,
}

pub(super) fn touched_js(t: &Touched, ids: Option<Vec<String>>) -> Result<JsValue, JsValue> {
    let bounds = t
        .boxes
        .iter()
        .map(|b| [b.min.x, b.min.y, b.max.x, b.max.y])
        .collect();
    Ok(to_js(&JsTouched { ids, bounds })?)
}

#[wasm_bindgen]
impl Field {
    /// The field at `{ time, altitude, ground }`: only the units active at that time
    /// (`properties.time`, a zone's applicability) and altitude (metres above ground; `ground`,
    /// the ground's metres above mean sea level, for AMSL bands: format §7.2). Time and altitude
    /// may be left out (every time, every altitude). A new Field (free it too).
    pub fn at(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "AtOptions | null")] options: JsValue,
    ) -> Result<Field, JsValue> {
        let (t, altitude) = at_options(options)?;
        Ok(Field::new(self.inner.at(t, altitude)))
    }

    /// Adds or replaces temporary unit(s) `id` from one RGeoJSON feature (text or object);
    /// `{ expires }` (RFC 3339 or ms) ends them. Returns `{ bounds }`: where the field changed.
    /// Throws, changing nothing, for a feature that cannot be loaded.
    #[wasm_bindgen(unchecked_return_type = "Touched")]
    pub fn upsert(
        &mut self,
        id: &str,
        #[wasm_bindgen(unchecked_param_type = "string | object")] feature: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "UpsertOptions | null")] options: JsValue,
    ) -> Result<JsValue, JsValue> {
        let o: CallOptionsInput = options_from_js(options, "upsert", UPSERT_OPTIONS)?;
        let expires = o.upsert().resolve()?;
        let text = text_of(
            &feature,
            "an RGeoJSON feature (text or object)",
            "the feature",
        )?;
        let touched = self.inner.upsert_text(id, &text, expires)?;
        touched_js(&touched, None)
    }

    /// Removes temporary unit(s) `id`: `{ bounds }` where the field changed, or null when `id`
    /// is not held.
    #[wasm_bindgen(unchecked_return_type = "Touched | null")]
    pub fn remove(&mut self, id: &str) -> Result<JsValue, JsValue> {
        match self.inner.remove(id) {
            Some(t) => touched_js(&t, None),
            None => Ok(JsValue::NULL),
        }
    }

    /// Drops the temporary units expired at `time` (RFC 3339 or ms): `{ ids, bounds }`.
    #[wasm_bindgen(unchecked_return_type = "Expired")]
    pub fn expire(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Time")] time: JsValue,
    ) -> Result<JsValue, JsValue> {
        let t = time_arg(
            time,
            "time",
            "expire takes a time: milliseconds since 1970 or an RFC 3339 string",
        )?;
        let (ids, touched) = self.inner.expire(t);
        touched_js(&touched, Some(ids))
    }

    /// The ids of the temporary units held, sorted.
    #[wasm_bindgen(getter, js_name = liveIds)]
    pub fn live_ids(&self) -> Vec<String> {
        self.inner.live_ids().map(String::from).collect()
    }

    /// `{ all, bounds: [[west, south, east, north], …] }`: the boxes (σ ≥ e⁻⁸, as `upsert`'s
    /// `bounds`) of every unit, loaded or temporary, that is active at one of `t0` and `t1`
    /// (RFC 3339 text or ms) and not at the other (time window, track window, expiry).
    /// `all: true`, with no bounds, when there would be more than 256 boxes: everything may
    /// have changed.
    #[wasm_bindgen(js_name = switchedBetween, unchecked_return_type = "Switched")]
    pub fn switched_between(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Time")] t0: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Time")] t1: JsValue,
    ) -> Result<JsValue, JsValue> {
        let taken =
            |what| format!("{what} must be a time: milliseconds since 1970 or an RFC 3339 string");
        let t0 = time_arg(t0, "t0", &taken("t0"))?;
        let t1 = time_arg(t1, "t1", &taken("t1"))?;
        let switched = self.inner.switched_between(t0, t1, MAX_SWITCHED_BOXES);
        let out = touched_js(&switched.clone().unwrap_or_default(), None)?;
        set(&out, "all", &switched.is_none().into())?;
        Ok(out)
    }

    /// `[first, last]` in ms since 1970: the span in which the loaded units' time windows begin
    /// and end (weekly schedules repeat outside it; temporary units are left out); undefined
    /// when no loaded unit has a bounded window.
    #[wasm_bindgen(getter, js_name = timeSpan)]
    pub fn time_span(&self) -> Option<Vec<f64>> {
        let (first, last) = self.inner.time_span()?;
        Some(vec![first * 1000.0, last * 1000.0])
    }
}
