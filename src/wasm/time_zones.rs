//! Time zones (format §7.1 `timeZone`): the zones a field's weekly schedules name, their tables of
//! UTC offsets (which the JavaScript side reads from `Intl`: `rgeofield/timezones`), and the
//! zones still unresolved over a span.

use super::convert::time_arg;
use super::error::ArgError;
use super::Field;
use crate::time::ZoneTable;
use wasm_bindgen::prelude::*;

/// Rows `[fromMs, toMs, offsetMinutes]` of each zone, by name.
pub(super) type ZoneRows = Vec<(String, Vec<[f64; 3]>)>;

/// `{ NAME: [[fromMs, toMs, offsetMinutes], …] }`, entry by entry (no map type in the wasm);
/// the message names the entry that is not such rows.
pub(super) fn zone_rows(v: &JsValue, what: &str) -> Result<ZoneRows, String> {
    let expected =
        || format!("{what}: expected an object {{ NAME: [[fromMs, toMs, offsetMinutes], …] }}");
    let Some(map) = v.dyn_ref::<js_sys::Object>().filter(|_| !v.is_function()) else {
        return Err(expected());
    };
    if js_sys::Array::is_array(v) {
        return Err(expected());
    }
    let mut out = Vec::new();
    for entry in js_sys::Object::entries(map).iter() {
        let pair = js_sys::Array::from(&entry);
        let name = pair.get(0).as_string().unwrap_or_default();
        let rows: Vec<[f64; 3]> = serde_wasm_bindgen::from_value(pair.get(1)).map_err(|_| {
            format!("{what}.{name}: expected rows [fromMs, toMs, offsetMinutes] of numbers")
        })?;
        out.push((name, rows));
    }
    Ok(out)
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
    pub fn set_time_zones(&mut self, tables: JsValue) -> Result<(), JsValue> {
        let rows = zone_rows(&tables, "setTimeZones").map_err(ArgError::Input)?;
        let mut checked = Vec::with_capacity(rows.len());
        for (name, rows) in rows {
            let table = ZoneTable::from_millis(&rows)
                .map_err(|m| ArgError::Input(format!("setTimeZones.{name}: {m}")))?;
            checked.push((name, table));
        }
        self.inner.set_time_zones(checked);
        Ok(())
    }

    /// The zones of `timeZones` whose schedules are not determined at every instant from `from`
    /// to `to` (RFC 3339 or ms; `to` left out: `from` alone) — no table, or not reaching a week
    /// beyond — and so count as active there.
    #[wasm_bindgen(js_name = unresolvedTimeZones)]
    pub fn unresolved_time_zones(
        &self,
        from: JsValue,
        to: JsValue,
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
