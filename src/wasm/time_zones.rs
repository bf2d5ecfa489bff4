//! Time zones (format §7.1 `timeZone`): the zones a field's weekly schedules name, their tables of
//! UTC offsets (which the JavaScript side reads from `Intl`: `rgeofield/timezones`), and the
//! zones still unresolved over a span.

use super::convert::time_arg;
use super::error::ArgError;
use super::Field;
use crate::time::{ZoneRows, ZoneTable};
use wasm_bindgen::prelude::*;

/// `{ NAME: [[fromMs, toMs, offsetMinutes], …] }`, entry by entry and number by number (no map
/// type and no generic reader in the wasm); the message names the entry that is not such rows.
pub(super) fn zone_rows(v: &JsValue, what: &str) -> Result<ZoneRows, String> {
    let Some(map) = v
        .dyn_ref::<js_sys::Object>()
        .filter(|_| !v.is_function() && !js_sys::Array::is_array(v))
    else {
        return Err(format!(
            "{what}: expected an object {{ NAME: [[fromMs, toMs, offsetMinutes], …] }}"
        ));
    };
    let mut out = Vec::new();
    for entry in js_sys::Object::entries(map).iter() {
        let pair = js_sys::Array::from(&entry);
        let name = pair.get(0).as_string().unwrap_or_default();
        let Some(rows) = rows_of(&pair.get(1)) else {
            return Err(format!(
                "{what}.{name}: expected rows [fromMs, toMs, offsetMinutes] of numbers"
            ));
        };
        out.push((name, rows));
    }
    Ok(out)
}

/// An array of arrays of three numbers.
fn rows_of(v: &JsValue) -> Option<Vec<[f64; 3]>> {
    let rows = v.dyn_ref::<js_sys::Array>()?;
    let mut out = Vec::with_capacity(rows.length() as usize);
    for row in rows.iter() {
        let row = row
            .dyn_into::<js_sys::Array>()
            .ok()
            .filter(|r| r.length() == 3)?;
        out.push([
            row.get(0).as_f64()?,
            row.get(1).as_f64()?,
            row.get(2).as_f64()?,
        ]);
    }
    Some(out)
}

#[wasm_bindgen]
impl Field {
    /// The IANA names of the time zones the units' weekly schedules are in, sorted.
    #[wasm_bindgen(getter, js_name = timeZones)]
    pub fn time_zones(&self) -> Vec<String> {
        self.inner
            .time_zones()
            .into_iter()
            .map(String::from)
            .collect()
    }

    /// Gives the field the UTC offsets of time zones: `{ NAME: [[fromMs, toMs, offsetMinutes],
    /// …] }`, contiguous intervals (offset = local time − UTC). Replaces the tables of the zones
    /// named; a zone's schedules are evaluated from its table at instants at least a week inside
    /// it, and count as active elsewhere. Throws (kind "input"), changing nothing, for a table
    /// that is not such rows.
    #[wasm_bindgen(js_name = setTimeZones)]
    pub fn set_time_zones(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ZoneTables")] tables: JsValue,
    ) -> Result<(), JsValue> {
        let checked = zone_rows(&tables, "setTimeZones")
            .and_then(|rows| ZoneTable::by_name(&rows).map_err(|m| format!("setTimeZones: {m}")))
            .map_err(ArgError::Input)?;
        self.inner.set_time_zones(checked);
        Ok(())
    }

    /// The zones of `timeZones` whose schedules are not determined at every instant from `from`
    /// to `to` (RFC 3339 or ms; `to` left out: `from` alone) — no table, or not reaching a week
    /// beyond — and so count as active there.
    #[wasm_bindgen(js_name = unresolvedTimeZones)]
    pub fn unresolved_time_zones(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Time")] from: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "Time")] to: JsValue,
    ) -> Result<Vec<String>, JsValue> {
        let taken = "unresolvedTimeZones takes times: milliseconds since 1970 or RFC 3339 strings";
        let t0 = time_arg(from, "from", taken)?;
        let t1 = if to.is_undefined() {
            t0
        } else {
            time_arg(to, "to", taken)?
        };
        let names = self.inner.unresolved_time_zones(t0, t1);
        Ok(names.into_iter().map(String::from).collect())
    }
}
