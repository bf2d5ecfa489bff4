//! [`Field`] → GeoJSON text (format §1.10): a FeatureCollection of the field's loaded units, each
//! with its `id`, `properties` (time window and altitude band included, as read) and geometry —
//! in RGeoJSON form, or in the standard encoding that RFC 7946 stores hold. Either loads back
//! as the same field (with the same `coordinates` option). Temporary units are not written.

use super::standard::{to_standard, MARKER};
use crate::field::{Field, UnitInfo};
use crate::options::{OptionError, UnknownName};
use serde_json::{Map, Value};
use std::str::FromStr;

/// How an export writes geometries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// RGeoJSON as the paper defines it: `Rectangle`, `Ellipse`, `repulsion` on the geometry.
    #[default]
    RGeoJson,
    /// Every geometry valid RFC 7946; the rest under `properties["rgeojson:geometry"]`.
    Standard,
}

impl FromStr for Encoding {
    type Err = UnknownName;

    /// `"rgeojson"` or `"standard"`.
    fn from_str(name: &str) -> Result<Encoding, UnknownName> {
        match name {
            "rgeojson" => Ok(Encoding::RGeoJson),
            "standard" => Ok(Encoding::Standard),
            _ => Err(UnknownName::new(name, "\"standard\" or \"rgeojson\"")),
        }
    }
}

/// The option names of `field.toGeoJSON`.
pub const EXPORT_OPTIONS: &[&str] = &["encoding"];

/// The options of `field.toGeoJSON` as callers give them.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ExportInput {
    pub encoding: Option<String>,
}

impl ExportInput {
    /// The encoding (default `rgeojson`), checked.
    pub fn resolve(&self) -> Result<Encoding, OptionError> {
        self.encoding
            .as_deref()
            .map_or(Ok(Encoding::default()), |e| {
                e.parse().map_err(|e| OptionError::invalid("encoding", e))
            })
    }
}

impl Field {
    /// The field's loaded units as the JSON text of a FeatureCollection (see the
    /// [module notes](self)).
    ///
    /// Fails for a field holding zones read from ED-318 or ED-269 (format §9): no RGeoJSON
    /// form holds their applicability and vertical references, and a file that dropped or
    /// changed them would restrict at other times and heights than the zones do.
    pub fn to_geojson(&self, encoding: Encoding) -> Result<String, ExportError> {
        let zones = self
            .loaded_units()
            .iter()
            .filter(|u| u.geometry.is_none())
            .count();
        if zones > 0 {
            return Err(ExportError { zones });
        }
        let features: Vec<Value> = self
            .units()
            .iter()
            .filter(|u| !u.removed)
            .filter_map(|u| Some(feature_of(u, u.geometry.as_deref()?, encoding)))
            .collect();
        let mut fc = Map::new();
        fc.insert("type".into(), "FeatureCollection".into());
        fc.insert("features".into(), Value::Array(features));
        // `to_string`, not `Value`'s `Display`: that one also links the pretty printer (for
        // `{:#}`) into the wasm. A `Value` always serializes (its keys are strings), so the
        // empty default is never taken.
        Ok(serde_json::to_string(&Value::Object(fc)).unwrap_or_default())
    }
}

/// A field [`Field::to_geojson`] cannot write: it holds `zones` units read from zone formats.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportError {
    pub zones: usize,
}

impl ExportError {
    /// `"input"`: the field asked to write is one no GeoJSON can hold (see [`crate::error`]).
    pub fn kind(&self) -> &'static str {
        "input"
    }
}

impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the field holds {} unit(s) read from ED-318 or ED-269 zones, whose applicability and \
             vertical references no RGeoJSON form holds; keep the zones' own document instead",
            self.zones
        )
    }
}

impl std::error::Error for ExportError {}

/// One unit as a Feature.
fn feature_of(u: &UnitInfo, geometry: &Value, encoding: Encoding) -> Value {
    let mut f = Map::new();
    f.insert("type".into(), "Feature".into());
    if let Some(id) = &u.id {
        f.insert("id".into(), id.clone());
    }
    let properties = u.properties.as_ref();
    let (geometry, marker) = match encoding {
        Encoding::RGeoJson => (geometry.clone(), None),
        // Properties that are no object cannot hold the marker: that feature stays RGeoJSON.
        Encoding::Standard if !matches!(properties, Value::Object(_) | Value::Null) => {
            (geometry.clone(), None)
        }
        Encoding::Standard => to_standard(geometry),
    };
    let properties = match (marker, properties) {
        (None, p) => p.clone(),
        (Some(m), p) => {
            let mut obj = match p {
                Value::Object(obj) => obj.clone(),
                _ => Map::new(),
            };
            obj.insert(MARKER.into(), m);
            Value::Object(obj)
        }
    };
    f.insert("geometry".into(), geometry);
    f.insert("properties".into(), properties);
    Value::Object(f)
}
