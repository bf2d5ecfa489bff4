//! `Field.fromRGeoJSON`: a document (text or object) and the load options; `field.toGeoJSON`,
//! its way back (format §1.10).

use super::convert::{options_from_js, text_of};
use super::time_zones::zone_rows;
use super::Field;
use crate::options::OptionError;
use crate::time::ZoneRows;
use crate::{ExportInput, LoadInput, LoadOptions, EXPORT_OPTIONS, LOAD_OPTIONS};
use wasm_bindgen::prelude::*;

/// The load options, read and checked.
pub(super) fn load_options(options: JsValue) -> Result<LoadOptions, JsValue> {
    let mut input: LoadInput = options_from_js(options.clone(), "load", LOAD_OPTIONS)?;
    input.collection_repulsion = named_matrices(&options, "collectionRepulsion", "collection")?;
    input.zone_repulsion = named_matrices(&options, "zoneRepulsion", "ZONE_TYPE")?;
    input.time_zones = time_zones(&options)?;
    Ok(input.resolve()?)
}

/// A repulsion matrix `[[a11, a12], [a21, a22]]`.
type Matrix = [[f64; 2]; 2];

/// Option `name: { key: matrix }` (`collectionRepulsion`, `zoneRepulsion`), entry by entry;
/// the core reads the keys.
fn named_matrices(
    options: &JsValue,
    name: &'static str,
    key: &str,
) -> Result<Vec<(String, Matrix)>, OptionError> {
    let Some(obj) = options.dyn_ref::<js_sys::Object>() else {
        return Ok(Vec::new());
    };
    let v = js_sys::Reflect::get(obj, &name.into()).unwrap_or_default();
    if v.is_undefined() || v.is_null() {
        return Ok(Vec::new());
    }
    let Some(map) = v.dyn_ref::<js_sys::Object>() else {
        return Err(OptionError::invalid(
            name,
            format!("expected an object {{ {key}: [[a11, a12], [a21, a22]] }}"),
        ));
    };
    let mut out = Vec::new();
    for entry in js_sys::Object::entries(map).iter() {
        let pair = js_sys::Array::from(&entry);
        let entry = pair.get(0).as_string().unwrap_or_default();
        let m: Matrix = serde_wasm_bindgen::from_value(pair.get(1))
            .map_err(|e| OptionError::invalid(format!("{name}.{entry}"), e))?;
        out.push((entry, m));
    }
    Ok(out)
}

/// `timeZones: { NAME: [[fromMs, toMs, offsetMinutes], …] }`, entry by entry.
fn time_zones(options: &JsValue) -> Result<ZoneRows, OptionError> {
    let Some(obj) = options.dyn_ref::<js_sys::Object>() else {
        return Ok(Vec::new());
    };
    let v = js_sys::Reflect::get(obj, &"timeZones".into()).unwrap_or_default();
    if v.is_undefined() || v.is_null() {
        return Ok(Vec::new());
    }
    zone_rows(&v, "timeZones").map_err(|m| OptionError::invalid("timeZones", m))
}

#[wasm_bindgen]
impl Field {
    /// Loads RGeoJSON, ED-318 or ED-269 text or a parsed object (`format`: format §9).
    /// Throws when nothing can be loaded; rejected features (and warnings of loaded ones) are
    /// listed in `issues`, excluded zones in `excluded`.
    #[wasm_bindgen(js_name = fromRGeoJSON)]
    pub fn from_rgeojson(input: JsValue, options: JsValue) -> Result<Field, JsValue> {
        let options = load_options(options)?;
        let text = text_of(&input, "RGeoJSON text or an object", "the input object")?;
        Ok(Field::new(crate::load_str(&text, &options)?))
    }

    /// The loaded units as the JSON text of a FeatureCollection; `{ encoding: "rgeojson" }`
    /// (default) or `"standard"` (RFC 7946 geometries, format §1.10).
    #[wasm_bindgen(js_name = toGeoJSON)]
    pub fn to_geojson(&self, options: JsValue) -> Result<String, JsValue> {
        let input: ExportInput = options_from_js(options, "toGeoJSON", EXPORT_OPTIONS)?;
        Ok(self.inner.to_geojson(input.resolve()?)?)
    }
}
