//! What a field holds (units, issues, collections, mode) and its values and gradients.

use super::convert::{to_js, to_js_via_json};
use super::error::ArgError;
use super::Field;
use crate::geo::CoordMode;
use glam::DVec2;
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Field {
    /// Features loaded (a Multi* or GeometryCollection feature counts once).
    #[wasm_bindgen(getter, js_name = unitCount)]
    pub fn unit_count(&self) -> u32 {
        self.inner.unit_count() as u32
    }

    /// `[{ path, message, severity }]`: one `"error"` per rejected feature, and the
    /// `"warning"`s of features that loaded (format §1.7).
    #[wasm_bindgen(getter, unchecked_return_type = "Issue[]")]
    pub fn issues(&self) -> Result<JsValue, JsValue> {
        Ok(to_js(self.inner.issues())?)
    }

    /// `[{ path, kind, collection, id, properties }]`, one per unit (loaded, then temporary;
    /// `null` in the slot of a temporary unit removed since).
    #[wasm_bindgen(getter, unchecked_return_type = "Array<UnitInfo | null>")]
    pub fn units(&self) -> Result<JsValue, JsValue> {
        let units: Vec<Option<&crate::UnitInfo>> = self
            .inner
            .units()
            .iter()
            .map(|u| (!u.removed).then_some(u))
            .collect();
        Ok(to_js_via_json(&units)?)
    }

    /// The loaded units alone, `[{ path, kind, collection, id, properties }]` in input order:
    /// the first entries of `units`, without the temporary ones (a field with live agents holds
    /// thousands of those).
    #[wasm_bindgen(getter, js_name = loadedUnits, unchecked_return_type = "UnitInfo[]")]
    pub fn loaded_units(&self) -> Result<JsValue, JsValue> {
        let units: Vec<Option<&crate::UnitInfo>> =
            self.inner.loaded_units().iter().map(Some).collect();
        Ok(to_js_via_json(&units)?)
    }

    /// `[{ path, identifier, reason }]`, one per zone read but not loaded (`zoneTypes`,
    /// `authorizations`; format §9.4).
    #[wasm_bindgen(getter, unchecked_return_type = "ExcludedZone[]")]
    pub fn excluded(&self) -> Result<JsValue, JsValue> {
        Ok(to_js(self.inner.excluded())?)
    }

    /// `[{ name, loaded, rejected, excluded }]` per collection (`name` null outside LAR-backend
    /// input; `excluded`: zones left out, format §9.4, and features of collections the load
    /// option `collections` leaves out).
    #[wasm_bindgen(getter, unchecked_return_type = "CollectionCount[]")]
    pub fn collections(&self) -> Result<JsValue, JsValue> {
        Ok(to_js(self.inner.collection_counts())?)
    }

    /// `"lonlat"` or `"planar"`.
    #[wasm_bindgen(getter, unchecked_return_type = "\"lonlat\" | \"planar\"")]
    pub fn coordinates(&self) -> String {
        match self.inner.mode() {
            CoordMode::LonLat => "lonlat".into(),
            CoordMode::Planar => "planar".into(),
        }
    }

    /// Ω at one position.
    #[wasm_bindgen(js_name = valueAt)]
    pub fn value_at(&self, x: f64, y: f64) -> f64 {
        self.inner.value_at(DVec2::new(x, y))
    }

    /// Ω at `[x0, y0, x1, y1, …]`.
    pub fn sample(&self, xy: &[f64]) -> Result<Vec<f64>, JsValue> {
        if !xy.len().is_multiple_of(2) {
            return Err(ArgError::Input(format!(
                "sample takes [x0, y0, x1, y1, …]: an even number of coordinates, found {}",
                xy.len()
            ))
            .into());
        }
        Ok(self.inner.sample(xy))
    }

    /// `[dΩ/dx, dΩ/dy]` per metre (per plane unit).
    #[wasm_bindgen(js_name = gradientAt, unchecked_return_type = "[number, number]")]
    pub fn gradient_at(&self, x: f64, y: f64) -> Result<JsValue, JsValue> {
        let g = self.inner.gradient_at(DVec2::new(x, y));
        Ok(to_js(&[g.x, g.y])?)
    }

    /// `[{ unit, value }]`: σ of each unit reaching this position.
    #[wasm_bindgen(js_name = unitsAt, unchecked_return_type = "UnitValue[]")]
    pub fn units_at(&self, x: f64, y: f64) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct UnitValue {
            unit: usize,
            value: f64,
        }
        let v: Vec<UnitValue> = self
            .inner
            .unit_values_at(DVec2::new(x, y))
            .into_iter()
            .map(|(unit, value)| UnitValue { unit, value })
            .collect();
        Ok(to_js(&v)?)
    }
}
