//! RGeoJSON → [`Field`]: JSON parsing, containers, features, geometries (format §1–3).
//!
//! Parsing is loose (a first pass over `serde_json::Value`, since RGeoJSON adds geometry types
//! that strict GeoJSON readers reject); validation is strict and per feature: a feature is
//! loaded whole or rejected whole with an [`Issue`] naming its path and the reason.

mod container;
mod documents;
mod geometry;
mod identity;
mod live;
mod options;
mod path;
mod read;
mod time;
mod zones;

pub use documents::{load_documents, Document};
pub use geometry::GEOMETRY_TYPES;
pub use options::{LoadInput, LoadOptions, DEFAULT_CUTOFF, LOAD_OPTIONS};
pub use zones::{Format, ZoneOptions, ZoneType, ZONE_TYPES};

use crate::error::{Issue, LoadError};
use crate::field::{
    cutoff_q, CollectionCount, Contents, Field, LiveReader, Metric, Part, UnitInfo,
};
use path::Path;
pub(crate) use read::describe;
use serde_json::Value;

/// Parses JSON text (a leading byte-order mark is ignored; an object with a key twice is an
/// error, not "the last one wins") and loads it.
pub fn load_str(text: &str, options: &LoadOptions) -> Result<Field, LoadError> {
    check_size(text.len(), options)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let value = crate::strict_json::from_str(text).map_err(|e| json_error(text, &e))?;
    load_value(&value, options)
}

/// Refuses documents longer than `max_bytes`.
pub(super) fn check_size(len: usize, options: &LoadOptions) -> Result<(), LoadError> {
    if len > options.max_bytes {
        return Err(LoadError::Limit(format!(
            "the document is {len} bytes long, more than maxBytes = {}",
            options.max_bytes
        )));
    }
    Ok(())
}

/// Loads bytes, which must be UTF-8 JSON.
pub fn load_bytes(bytes: &[u8], options: &LoadOptions) -> Result<Field, LoadError> {
    check_size(bytes.len(), options)?;
    match std::str::from_utf8(bytes) {
        Ok(text) => load_str(text, options),
        Err(e) => Err(LoadError::NotJson(format!(
            "the bytes are not UTF-8 (invalid byte at offset {})",
            e.valid_up_to()
        ))),
    }
}

pub(super) fn json_error(text: &str, e: &serde_json::Error) -> LoadError {
    let mut msg = e.to_string();
    if msg.starts_with("recursion limit exceeded") {
        msg = format!(
            "the document nests deeper than 128 levels of arrays and objects ({msg}); no RGeoJSON needs that"
        );
    }
    let line = text.lines().nth(e.line().saturating_sub(1)).unwrap_or("");
    let at = line.get(e.column().saturating_sub(1)..).unwrap_or("");
    let at = at.trim_start_matches('-');
    if at.starts_with("NaN") || at.starts_with("Infinity") {
        msg.push_str(" (NaN and Infinity are not JSON numbers)");
    }
    LoadError::NotJson(msg)
}

/// Loads an already parsed document.
pub fn load_value(root: &Value, options: &LoadOptions) -> Result<Field, LoadError> {
    if let Some(zones) = zones::load(root, options) {
        return zones; // ED-318 or ED-269 (format §9)
    }
    load_contents(container::contents(root)?, options)
}

/// Loads the features found in one or more RGeoJSON documents.
fn load_contents(
    contents: container::Contents<'_>,
    options: &LoadOptions,
) -> Result<Field, LoadError> {
    let (default, per_collection) = options.metrics()?;
    let received = contents.candidates.len() + contents.issues.len();
    if received > options.max_features {
        return Err(LoadError::Limit(format!(
            "the document holds {received} features, more than maxFeatures = {}",
            options.max_features
        )));
    }
    let mut positions = 0usize;
    let reader = geometry::Reader {
        mode: options.coordinates,
        max_depth: options.max_depth,
    };
    let mut parts: Vec<Part> = Vec::new();
    let mut units = Vec::new();
    let mut issues = Vec::new();
    let mut counts: Vec<CollectionCount> = Vec::new();
    let mut count = |name: &Option<String>, loaded: bool| {
        let i = match counts.iter().position(|c| &c.name == name) {
            Some(i) => i,
            None => {
                counts.push(CollectionCount {
                    name: name.clone(),
                    ..CollectionCount::default()
                });
                counts.len() - 1
            }
        };
        if let Some(c) = counts.get_mut(i) {
            if loaded {
                c.loaded += 1;
            } else {
                c.rejected += 1;
            }
        }
    };
    for (issue, collection) in contents.issues {
        count(&collection, false);
        issues.push(issue);
    }
    for cand in &contents.candidates {
        let inherited = cand
            .collection
            .as_deref()
            .and_then(|c| per_collection.iter().find(|(n, _)| *n == c))
            .map_or(default, |(_, m)| *m);
        let first = parts.len();
        let budget = (positions, options.max_positions);
        let loaded = feature(&reader, cand, inherited, budget, &mut parts).map(|(info, n)| {
            positions += n;
            info
        });
        match loaded {
            Ok(info) => {
                let unit = units.len() as u32;
                for p in &mut parts[first..] {
                    p.unit = unit;
                }
                units.push(info);
                count(&cand.collection, true);
            }
            Err(issue) => {
                parts.truncate(first);
                issues.push(issue);
                count(&cand.collection, false);
            }
        }
    }
    if units.is_empty() && !issues.is_empty() {
        return Err(LoadError::NothingLoaded(issues));
    }
    Ok(Field::assemble(Contents {
        mode: options.coordinates,
        combine: options.combine,
        cutoff_q: cutoff_q(options.cutoff),
        parts,
        units,
        issues,
        counts,
        excluded: Vec::new(),
        reader: Some(LiveReader {
            mode: options.coordinates,
            metric: default,
            max_depth: options.max_depth,
            max_positions: options.max_positions,
        }),
    }))
}

/// One candidate → its parts (appended) and its description.
fn feature(
    reader: &geometry::Reader,
    cand: &container::Candidate,
    inherited: Metric,
    (loaded, max_positions): (usize, usize),
    parts: &mut Vec<Part>,
) -> Result<(UnitInfo, usize), Issue> {
    let root = Path::root(&cand.path);
    let Value::Object(obj) = cand.value else {
        return Err(root.issue(format!(
            "expected a Feature, found {}",
            describe(cand.value)
        )));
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
    let (geometry, geometry_path) = if is_feature {
        match obj.get("geometry") {
            Some(Value::Null) => {
                return Err(root
                    .key("geometry")
                    .issue("geometry is null: a feature without a location restricts nothing"))
            }
            Some(g) => (g, root.key("geometry")),
            None => return Err(root.issue("feature has no \"geometry\" member")),
        }
    } else {
        (cand.value, root)
    };
    // Positions are counted before any part is built: nothing is allocated past the limit.
    let n = geometry::count_positions(geometry);
    if loaded.saturating_add(n) > max_positions {
        return Err(geometry_path.issue(format!(
            "the geometry's {n} positions would take the document past maxPositions = {max_positions} ({loaded} loaded before it)"
        )));
    }
    // Time window and altitude band, read before the geometry (nothing to undo on an error).
    let props = if is_feature {
        obj.get("properties")
    } else {
        None
    };
    let props_path = root.key("properties");
    let time = match props.and_then(|p| p.get("time")) {
        None | Some(Value::Null) => None,
        Some(v) => Some(time::parse_time(v).map_err(|(rel, message)| Issue {
            path: format!("{}.{rel}", props_path.render()),
            message,
        })?),
    };
    let altitude = match props.and_then(|p| p.get("altitude")) {
        None | Some(Value::Null) => None,
        Some(v) => Some(altitude_band(v, &props_path.key("altitude"))?),
    };
    reader.geometry(geometry, &geometry_path, inherited, 0, parts)?;
    let kind = geometry
        .get("type")
        .and_then(Value::as_str)
        .unwrap_or("")
        .to_string();
    let info = UnitInfo {
        path: cand.path.clone(),
        kind,
        collection: cand.collection.clone(),
        id: if is_feature {
            obj.get("id").cloned()
        } else {
            None
        },
        properties: std::sync::Arc::new(if is_feature {
            obj.get("properties").cloned().unwrap_or(Value::Null)
        } else {
            Value::Null
        }),
        time: time.map(crate::time::Activity::from),
        altitude: altitude.map(|(lo, hi)| crate::altitude::Band::above_ground(lo, hi)),
        expires: None,
        removed: false,
    };
    Ok((info, n))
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

#[cfg(test)]
mod tests;
