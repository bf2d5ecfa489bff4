//! One feature (or bare geometry) → its parts and its description (format §1.5–1.10): where its
//! geometry is (in the standard encoding, with its marker), its time window and altitude band,
//! then the geometry read.

use super::container::Candidate;
use super::geometry::{self, GEOMETRY_TYPES};
use super::path::Path;
use super::read::describe;
use super::standard::{self, MARKER};
use super::time;
use crate::error::Issue;
use crate::field::{Metric, Part, UnitInfo};
use serde_json::Value;
use std::sync::Arc;

/// The repulsion a geometry without its own gets: its metric, and the matrix an option gave
/// (`None`: the coordinate mode's default), which an export writes out.
#[derive(Clone, Copy)]
pub struct Inherited {
    pub metric: Metric,
    pub matrix: Option<[[f64; 2]; 2]>,
}

/// A candidate's members: whether it is a feature, its geometry (in RGeoJSON form) and the path
/// of the geometry as written.
struct Located<'v> {
    is_feature: bool,
    geometry: std::borrow::Cow<'v, Value>,
    properties: Option<&'v Value>,
}

/// Where the candidate's geometry is; a standard-encoded geometry is read back through its
/// marker (format §1.10).
fn locate<'v>(value: &'v Value, root: &Path) -> Result<Located<'v>, Issue> {
    let Value::Object(obj) = value else {
        return Err(root.issue(format!("expected a Feature, found {}", describe(value))));
    };
    let is_feature = match obj.get("type") {
        Some(Value::String(t)) if t == "Feature" => true,
        Some(Value::String(t)) if GEOMETRY_TYPES.contains(&t.as_str()) => false,
        Some(Value::String(t)) => {
            return Err(root.key("type").issue(format!(
                "unknown type \"{t}\"; expected Feature or one of {}",
                GEOMETRY_TYPES.join(", ")
            )))
        }
        Some(other) => {
            return Err(root.key("type").issue(format!(
                "\"type\" must be a string, found {}",
                describe(other)
            )))
        }
        // LAR-backend entries are features without "type".
        None if obj.contains_key("geometry") => true,
        None => {
            return Err(
                root.issue("expected a Feature: the object has neither \"type\" nor \"geometry\"")
            )
        }
    };
    if !is_feature {
        return Ok(Located {
            is_feature,
            geometry: std::borrow::Cow::Borrowed(value),
            properties: None,
        });
    }
    let gp = root.key("geometry");
    let geometry = match obj.get("geometry") {
        Some(Value::Null) => {
            return Err(gp.issue("geometry is null: a feature without a location restricts nothing"))
        }
        Some(g) => g,
        None => return Err(root.issue("feature has no \"geometry\" member")),
    };
    let properties = obj.get("properties");
    let geometry = match properties.and_then(|p| p.get(MARKER)) {
        None | Some(Value::Null) => std::borrow::Cow::Borrowed(geometry),
        Some(marker) => {
            let pp = root.key("properties");
            let mp = pp.key(MARKER);
            std::borrow::Cow::Owned(standard::from_standard(geometry, &gp, marker, &mp)?)
        }
    };
    Ok(Located {
        is_feature,
        geometry,
        properties,
    })
}

/// One candidate → its parts (appended), its warnings (appended), its description and the
/// positions it holds. `(loaded, max_positions)`: the positions loaded before it, and the limit.
/// A candidate that loads gives its unit its geometry, properties and `id`: they are taken out
/// of the candidate's value.
pub fn feature(
    reader: &geometry::Reader,
    cand: &mut Candidate,
    inherited: Inherited,
    (loaded, max_positions): (usize, usize),
    parts: &mut Vec<Part>,
    warnings: &mut Vec<Issue>,
) -> Result<(UnitInfo, usize), Issue> {
    let root = Path::root(&cand.path);
    let at = locate(cand.value, &root)?;
    let geometry_path = if at.is_feature {
        root.key("geometry")
    } else {
        root
    };
    // Positions are counted before any part is built: nothing is allocated past the limit.
    let n = geometry::count_positions(&at.geometry);
    if loaded.saturating_add(n) > max_positions {
        return Err(geometry_path.issue(format!(
            "the geometry's {n} positions would take the document past maxPositions = {max_positions} ({loaded} loaded before it)"
        )));
    }
    // Time window and altitude band, read before the geometry (nothing to undo on an error).
    let props_path = root.key("properties");
    let time = match at.properties.and_then(|p| p.get("time")) {
        None | Some(Value::Null) => None,
        Some(v) => Some(time::parse_time(v).map_err(|(rel, message)| {
            Issue::error(format!("{}.{rel}", props_path.render()), message)
        })?),
    };
    let altitude = match at.properties.and_then(|p| p.get("altitude")) {
        None | Some(Value::Null) => None,
        Some(v) => Some(altitude_band(v, &props_path.key("altitude"))?),
    };
    let metric = inherited.metric;
    reader.geometry(&at.geometry, &geometry_path, metric, 0, parts, warnings)?;
    let kind = at
        .geometry
        .get("type")
        .and_then(Value::as_str)
        .unwrap_or("")
        .to_string();
    let is_feature = at.is_feature;
    let converted = match at.geometry {
        std::borrow::Cow::Owned(g) => Some(g),
        std::borrow::Cow::Borrowed(_) => None,
    };
    let kept = Kept::take(cand.value, is_feature, converted);
    let info = UnitInfo {
        path: cand.path.clone(),
        kind,
        collection: cand.collection.clone(),
        id: kept.id,
        properties: Arc::new(kept.properties),
        geometry: Some(Arc::new(resolved(kept.geometry, inherited))),
        time: time.map(crate::time::Activity::from),
        altitude: altitude.map(|(lo, hi)| crate::altitude::Band::above_ground(lo, hi)),
        expires: None,
        removed: false,
    };
    Ok((info, n))
}

/// What a unit keeps of its feature: the geometry in RGeoJSON form as read, the properties
/// (without the standard encoding's marker, which is part of the geometry: an export writes it
/// again; properties that held only the marker are `null`, as the export of a feature without
/// properties writes them), and the `id`.
struct Kept {
    geometry: Value,
    properties: Value,
    id: Option<Value>,
}

impl Kept {
    /// Takes them out of a feature's value (or a bare geometry); `converted`: the geometry
    /// read back from the standard encoding, kept instead of the one written.
    fn take(value: &mut Value, is_feature: bool, converted: Option<Value>) -> Kept {
        match value {
            Value::Object(obj) if is_feature => {
                // The feature's value is dropped after: its members are taken, not removed.
                let mut take = |k: &str| obj.get_mut(k).map(Value::take);
                let properties = match take("properties") {
                    Some(Value::Object(p)) if p.contains_key(MARKER) => {
                        let p = super::read::without(&p, &|k| k == MARKER);
                        if p.is_empty() {
                            Value::Null
                        } else {
                            Value::Object(p)
                        }
                    }
                    Some(p) => p,
                    None => Value::Null,
                };
                Kept {
                    geometry: converted.or_else(|| take("geometry")).unwrap_or_default(),
                    properties,
                    id: take("id"),
                }
            }
            bare => Kept {
                geometry: converted.unwrap_or_else(|| std::mem::take(bare)),
                properties: Value::Null,
                id: None,
            },
        }
    }
}

/// The geometry as its unit keeps it for an export: with the repulsion an option gave it
/// written out, so that the export loads the same without the option.
fn resolved(mut g: Value, inherited: Inherited) -> Value {
    if let (Value::Object(obj), Some(a)) = (&mut g, inherited.matrix) {
        if !obj.contains_key("repulsion") {
            obj.insert("repulsion".into(), super::standard::pairs(&a));
        }
    }
    g
}

/// `properties.altitude = { "lower": m, "upper": m }` (metres above ground; a missing bound is
/// open) → `(lower, upper)`.
fn altitude_band(v: &Value, path: &Path) -> Result<(f64, f64), Issue> {
    let Value::Object(obj) = v else {
        return Err(path.issue(format!(
            "expected {{\"lower\": metres, \"upper\": metres}}, found {}",
            describe(v)
        )));
    };
    if let Some(k) = obj.keys().find(|k| *k != "lower" && *k != "upper") {
        return Err(path.key(k).issue(format!(
            "unknown member \"{k}\"; an altitude band has \"lower\" and \"upper\""
        )));
    }
    let bound = |key: &str, open: f64| -> Result<f64, Issue> {
        match obj.get(key) {
            None | Some(Value::Null) => Ok(open),
            Some(Value::Number(n)) if n.as_f64().is_some_and(f64::is_finite) => {
                Ok(n.as_f64().unwrap_or(open))
            }
            Some(other) => Err(path.key(key).issue(format!(
                "expected a number of metres above ground, found {}",
                describe(other)
            ))),
        }
    };
    let (lo, hi) = (
        bound("lower", f64::NEG_INFINITY)?,
        bound("upper", f64::INFINITY)?,
    );
    if obj.is_empty() {
        return Err(path.issue("an altitude band needs \"lower\", \"upper\" or both"));
    }
    if lo > hi {
        return Err(path.issue(format!(
            "lower ({} m) is above upper ({} m)",
            crate::math::num(lo),
            crate::math::num(hi)
        )));
    }
    Ok((lo, hi))
}
