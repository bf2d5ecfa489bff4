//! `Field.fromRGeoJSON`: a document (text or object) and the load options; `Field.fromDocuments`:
//! several documents as texts (format §1.11); `field.toGeoJSON`, its way back (format §1.10).

use super::convert::{options_from_js, text_of};
use super::error::ArgError;
use super::time_zones::zone_rows;
use super::Field;
use crate::call_options::CallOptionsInput;
use crate::options::OptionError;
use crate::time::ZoneRows;
use crate::{LoadOptions, EXPORT_OPTIONS, LOAD_OPTIONS};
use wasm_bindgen::prelude::*;

/// The load options, read and checked.
pub(super) fn load_options(options: JsValue) -> Result<LoadOptions, JsValue> {
    // Read by the options' one reader (one copy of it in the wasm), against the load's names.
    let o: CallOptionsInput = options_from_js(options.clone(), "load", LOAD_OPTIONS)?;
    let mut input = o.load();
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
        let m = matrix_of(pair.get(1), &format!("{name}.{entry}"))?;
        out.push((entry, m));
    }
    Ok(out)
}

/// A repulsion matrix given as option `name`.
pub(super) fn matrix_of(v: JsValue, name: &str) -> Result<Matrix, OptionError> {
    serde_wasm_bindgen::from_value(v).map_err(|e| OptionError::invalid(name, e))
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
    pub fn from_rgeojson(
        #[wasm_bindgen(unchecked_param_type = "DocumentInput")] input: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "LoadOptions | null")] options: JsValue,
    ) -> Result<Field, JsValue> {
        let options = load_options(options)?;
        let text = text_of(&input, "RGeoJSON text or an object", "the input object")?;
        Ok(Field::new(crate::load_str(&text, &options)?))
    }

    /// The loaded units as the JSON text of a FeatureCollection; `{ encoding: "rgeojson" }`
    /// (default) or `"standard"` (RFC 7946 geometries, format §1.10).
    #[wasm_bindgen(js_name = toGeoJSON)]
    pub fn to_geojson(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "ExportOptions | null")] options: JsValue,
    ) -> Result<String, JsValue> {
        let input: CallOptionsInput = options_from_js(options, "toGeoJSON", EXPORT_OPTIONS)?;
        Ok(self.inner.to_geojson(input.export().resolve()?)?)
    }
}

/// `documents` as the core takes them: texts, or `{ text, collection }`.
fn documents_of(documents: &JsValue) -> Result<Vec<(String, Option<String>)>, ArgError> {
    const EXPECTED: &str =
        "Field.fromDocuments takes an array of JSON texts or { text, collection } objects";
    let Some(list) = documents.dyn_ref::<js_sys::Array>() else {
        return Err(ArgError::Input(EXPECTED.into()));
    };
    let get = |v: &JsValue, key: &str| js_sys::Reflect::get(v, &key.into()).unwrap_or_default();
    let mut out = Vec::new();
    for (i, item) in list.iter().enumerate() {
        if let Some(text) = item.as_string() {
            out.push((text, None));
            continue;
        }
        let (text, collection) = (get(&item, "text"), get(&item, "collection"));
        let Some(text) = text.as_string().filter(|_| item.is_object()) else {
            return Err(ArgError::Input(format!(
                "{EXPECTED}; documents[{i}] is neither (its text must be a string: parse nothing in JavaScript)"
            )));
        };
        let collection = match collection.as_string() {
            Some(name) => Some(name),
            None if collection.is_undefined() || collection.is_null() => None,
            None => {
                return Err(ArgError::Input(format!(
                    "documents[{i}].collection must be a string (the collection its features form)"
                )))
            }
        };
        out.push((text, collection));
    }
    Ok(out)
}

#[wasm_bindgen]
impl Field {
    /// Loads several documents (texts, or `{ text, collection }`) as one field: paths are
    /// `documents[i].…`, a feature that an earlier document holds too is loaded once (format §1.9).
    #[wasm_bindgen(js_name = fromDocuments)]
    pub fn from_documents(
        #[wasm_bindgen(unchecked_param_type = "DocumentText[]")] documents: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "LoadOptions | null")] options: JsValue,
    ) -> Result<Field, JsValue> {
        let options = load_options(options)?;
        let owned = documents_of(&documents)?;
        let docs: Vec<crate::Document> = owned
            .iter()
            .map(|(text, collection)| crate::Document {
                text,
                collection: collection.as_deref(),
            })
            .collect();
        Ok(Field::new(crate::load_documents(&docs, &options)?))
    }
}
