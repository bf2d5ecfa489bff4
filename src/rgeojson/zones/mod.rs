//! Zone formats → units (format §9): EUROCAE ED-318 GeoZone FeatureCollections and ED-269
//! `UASZoneList`s, detected or named by the `format` load option.
//!
//! Each reader turns a zone into a [`Zone`]: its identifier, type, layers (a geometry and an
//! altitude band each) and applicability; [`load`] turns zones into units — one per layer —
//! or excludes them (`zoneTypes`, `authorizations`), or rejects them with an issue naming the
//! member. A zone is loaded whole or rejected whole, as an RGeoJSON feature is.

mod applicability;
mod ed269;
mod ed318;
mod load;
mod options;
mod vertical;

pub use load::{load, load_zones, ZoneDocument};
pub use options::{Format, ZoneOptions, ZoneType, ZONE_TYPES};

use super::read::describe;
use crate::altitude::Band;
use crate::error::Issue;
use crate::time::Applicability;
use serde_json::{Map, Value};
use std::sync::Arc;

/// A JSON value for "found …" in messages.
fn found(v: &Value) -> String {
    describe(v)
}

/// The members of a JSON object, and its path for issues.
pub struct Members<'v> {
    pub map: &'v Map<String, Value>,
    pub path: String,
}

impl<'v> Members<'v> {
    /// `v` as an object at `path`, or an issue there.
    pub fn object(v: &'v Value, path: String) -> Result<Members<'v>, Issue> {
        match v {
            Value::Object(map) => Ok(Members { map, path }),
            other => Err(Issue {
                severity: crate::error::Severity::Error,
                message: format!("expected an object, found {}", found(other)),
                path,
            }),
        }
    }

    pub fn get(&self, key: &str) -> Option<&'v Value> {
        self.map.get(key)
    }

    /// The path of member `key`.
    pub fn at(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// An issue at member `key`.
    #[cold]
    pub fn issue(&self, key: &str, message: impl Into<String>) -> Issue {
        Issue {
            severity: crate::error::Severity::Error,
            path: self.at(key),
            message: message.into(),
        }
    }

    /// An issue at the object itself.
    #[cold]
    pub fn whole(&self, message: impl Into<String>) -> Issue {
        Issue {
            severity: crate::error::Severity::Error,
            path: self.path.clone(),
            message: message.into(),
        }
    }

    /// Member `key` as an array (`None` when absent or `null`).
    pub fn array(&self, key: &str) -> Result<Option<&'v [Value]>, Issue> {
        match self.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::Array(a)) => Ok(Some(a)),
            Some(other) => {
                Err(self.issue(key, format!("expected an array, found {}", found(other))))
            }
        }
    }

    /// Member `key` as a string, required.
    pub fn string(&self, key: &str) -> Result<&'v str, Issue> {
        match self.get(key) {
            Some(Value::String(s)) => Ok(s),
            None => Err(self.whole(format!("a zone needs \"{key}\""))),
            Some(other) => {
                Err(self.issue(key, format!("expected a string, found {}", found(other))))
            }
        }
    }

    /// Member `key` as a zone type.
    pub fn zone_type(&self, key: &str) -> Result<ZoneType, Issue> {
        self.string(key)?
            .parse()
            .map_err(|e| self.issue(key, format!("unknown zone type {e}")))
    }
}

/// A layer's horizontal extent.
pub enum Geometry<'v> {
    /// A GeoJSON Polygon or MultiPolygon (read as RGeoJSON reads it).
    Standard(&'v Value),
    /// A disc: its centre `[lon, lat]` (at `centre_path`) and radius in metres.
    Circle {
        centre: &'v Value,
        centre_path: String,
        radius: f64,
    },
}

/// One layer of a zone: its own unit, with its own band.
pub struct Layer<'v> {
    /// JSON path of the layer's geometry.
    pub path: String,
    pub geometry: Geometry<'v>,
    /// `None`: no vertical limits given (every altitude).
    pub band: Option<Band>,
}

/// A zone as a reader found it.
pub struct Zone<'v> {
    pub path: String,
    pub identifier: String,
    pub kind: ZoneType,
    pub layers: Vec<Layer<'v>>,
    pub time: Option<Applicability>,
    /// The zone's own members, kept for the page (the properties of each of its units).
    pub properties: Arc<Value>,
    /// What was repaired or ignored in it (issues of severity `warning`).
    pub warnings: Vec<Issue>,
}

/// A zone's position for solar events: the first position of its first layer (`(0, 0)` when
/// none is readable — the geometry's reader then rejects the zone anyway).
fn position_of(layers: &[Layer]) -> (f64, f64) {
    fn first(v: &Value) -> Option<(f64, f64)> {
        match v {
            Value::Array(a) => match (a.first(), a.get(1)) {
                (Some(Value::Number(x)), Some(Value::Number(y))) => {
                    Some((x.as_f64()?, y.as_f64()?))
                }
                (Some(inner), _) => first(inner),
                _ => None,
            },
            _ => None,
        }
    }
    let point = match layers.first().map(|l| &l.geometry) {
        Some(Geometry::Standard(g)) => g.get("coordinates").and_then(first),
        Some(Geometry::Circle { centre, .. }) => first(centre),
        None => None,
    };
    point.unwrap_or((0.0, 0.0))
}

/// What the document is, for `format: "auto"` (format §9.1): a `UASZoneList`, or `features`
/// whose entries carry ED-269 members (`restriction` and a `geometry` array) → ED-269; a
/// FeatureCollection whose features' `properties` carry an ED-318 `identifier`, zone `type`
/// and one of `zoneAuthority`, `limitedApplicability`, `country`, `variant` → ED-318; else
/// RGeoJSON.
pub fn detect(root: &Value) -> Format {
    if root.get("UASZoneList").is_some() {
        return Format::Ed269;
    }
    let Some(Value::Array(features)) = root.get("features") else {
        return Format::RGeoJson;
    };
    let sample = || features.iter().take(16);
    let ed269 = |f: &Value| {
        f.get("restriction").is_some() && f.get("geometry").is_some_and(Value::is_array)
    };
    if sample().any(ed269) {
        return Format::Ed269;
    }
    let ed318 = |f: &Value| {
        let Some(p) = f.get("properties") else {
            return false;
        };
        let typed = p
            .get("type")
            .or_else(|| p.get("restriction"))
            .and_then(Value::as_str)
            .is_some_and(|t| t.parse::<ZoneType>().is_ok());
        let zone_member = [
            "zoneAuthority",
            "limitedApplicability",
            "country",
            "variant",
        ]
        .iter()
        .any(|k| p.get(k).is_some());
        p.get("identifier").is_some() && typed && zone_member
    };
    if root.get("type").and_then(Value::as_str) == Some("FeatureCollection") && sample().any(ed318)
    {
        return Format::Ed318;
    }
    Format::RGeoJson
}

#[cfg(test)]
mod tests;
