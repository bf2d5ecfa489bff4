//! RGeoJSON → [`Field`]: JSON parsing, containers, features, geometries (format §1–3).
//!
//! Parsing is loose (a first pass over `serde_json::Value`, since RGeoJSON adds geometry types
//! that strict GeoJSON readers reject); validation is strict and per feature: a feature is
//! loaded whole or rejected whole with an [`Issue`] naming its path and the reason.

mod container;
mod geometry;
mod live;
mod path;
mod read;
mod time;

pub use geometry::GEOMETRY_TYPES;

use crate::error::{Issue, LoadError};
use crate::field::{
    cutoff_q, CollectionCount, Combine, Contents, Field, LiveReader, Metric, Part, UnitInfo,
};
use crate::geo::CoordMode;
use path::Path;
pub(crate) use read::describe;
use serde_json::Value;

/// Default value cut-off: value queries ignore a unit where its σ is below this.
pub const DEFAULT_CUTOFF: f64 = 1e-12;
/// Default deepest GeometryCollection nesting.
pub const DEFAULT_MAX_DEPTH: usize = 32;
/// Default largest document, in bytes of JSON text (64 MiB).
pub const DEFAULT_MAX_BYTES: usize = 64 << 20;
/// Default most features (and bare geometries) a document may hold.
pub const DEFAULT_MAX_FEATURES: usize = 1_000_000;
/// Default most positions the loaded features may hold together.
pub const DEFAULT_MAX_POSITIONS: usize = 1_000_000;

/// How a document is loaded.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// How positions are read (default `lonlat`).
    pub coordinates: CoordMode,
    /// Repulsion for geometries without one; `None`: 250²·I m² (`lonlat`) or I (`planar`).
    pub default_repulsion: Option<[[f64; 2]; 2]>,
    /// Repulsion for geometries without one, per LAR-backend collection (wins over the default).
    pub collection_repulsion: Vec<(String, [[f64; 2]; 2])>,
    /// Combination rule (default max).
    pub combine: Combine,
    /// A unit contributes to value and gradient queries only where its σ ≥ `cutoff`: with the
    /// max rule Ω is exact where Ω ≥ `cutoff` and 0 below it. 0 makes every query exact (and
    /// far from all units O(units)). Default [`DEFAULT_CUTOFF`] (1e-12).
    pub cutoff: f64,
    /// Deepest GeometryCollection nesting accepted (default [`DEFAULT_MAX_DEPTH`]).
    pub max_depth: usize,
    /// Largest JSON text accepted, in bytes (default [`DEFAULT_MAX_BYTES`]); a longer document
    /// is refused before it is parsed.
    pub max_bytes: usize,
    /// Most features a document may hold (default [`DEFAULT_MAX_FEATURES`]); a document with
    /// more is refused before any is read.
    pub max_features: usize,
    /// Most positions the loaded features may hold together (default
    /// [`DEFAULT_MAX_POSITIONS`]); a feature that would pass it is rejected with an issue.
    pub max_positions: usize,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            coordinates: CoordMode::LonLat,
            default_repulsion: None,
            collection_repulsion: Vec::new(),
            combine: Combine::Max,
            cutoff: DEFAULT_CUTOFF,
            max_depth: DEFAULT_MAX_DEPTH,
            max_bytes: DEFAULT_MAX_BYTES,
            max_features: DEFAULT_MAX_FEATURES,
            max_positions: DEFAULT_MAX_POSITIONS,
        }
    }
}

impl LoadOptions {
    /// Options for plane coordinates.
    pub fn planar() -> LoadOptions {
        LoadOptions {
            coordinates: CoordMode::Planar,
            ..LoadOptions::default()
        }
    }

    fn default_metric(&self) -> Result<Metric, LoadError> {
        match self.default_repulsion {
            Some(a) => {
                Metric::new(a).map_err(|m| LoadError::BadOption(format!("defaultRepulsion: {m}")))
            }
            None => match self.coordinates {
                CoordMode::LonLat => Metric::isotropic(250.0),
                CoordMode::Planar => Metric::isotropic(1.0),
            }
            .map_err(LoadError::BadOption),
        }
    }
}

/// Parses JSON text (a leading byte-order mark is ignored; an object with a key twice is an
/// error, not "the last one wins") and loads it.
pub fn load_str(text: &str, options: &LoadOptions) -> Result<Field, LoadError> {
    check_size(text.len(), options)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let value = crate::strict_json::from_str(text).map_err(|e| json_error(text, &e))?;
    load_value(&value, options)
}

/// Refuses documents longer than `max_bytes`.
fn check_size(len: usize, options: &LoadOptions) -> Result<(), LoadError> {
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

fn json_error(text: &str, e: &serde_json::Error) -> LoadError {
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
    if !(options.cutoff >= 0.0 && options.cutoff < 1.0) {
        return Err(LoadError::BadOption(format!(
            "cutoff must be in [0, 1), found {}",
            crate::math::num(options.cutoff)
        )));
    }
    let default = options.default_metric()?;
    let mut per_collection = Vec::new();
    for (name, a) in &options.collection_repulsion {
        let m = Metric::new(*a)
            .map_err(|m| LoadError::BadOption(format!("collectionRepulsion.{name}: {m}")))?;
        per_collection.push((name.as_str(), m));
    }
    let contents = container::contents(root)?;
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
        time,
        altitude,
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
