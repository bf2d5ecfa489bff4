//! RGeoJSON → [`Field`]: JSON parsing, containers, features, geometries (DESIGN §1–3).
//!
//! Parsing is loose (a first pass over `serde_json::Value`, since RGeoJSON adds geometry types
//! that strict GeoJSON readers reject); validation is strict and per feature: a feature is
//! loaded whole or rejected whole with an [`Issue`] naming its path and the reason.

mod container;
mod geometry;
mod path;
mod read;

pub use geometry::GEOMETRY_TYPES;

use crate::error::{Issue, LoadError};
use crate::field::{CollectionCount, Combine, Field, Metric, Part, UnitInfo};
use crate::geo::CoordMode;
use path::Path;
use read::describe;
use serde_json::Value;

/// Default value cut-off: value queries ignore a unit where its σ is below this.
pub const DEFAULT_CUTOFF: f64 = 1e-12;
/// Default deepest GeometryCollection nesting.
pub const DEFAULT_MAX_DEPTH: usize = 32;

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

/// Parses JSON text (a leading byte-order mark is ignored) and loads it.
pub fn load_str(text: &str, options: &LoadOptions) -> Result<Field, LoadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let value: Value = serde_json::from_str(text).map_err(|e| json_error(text, &e))?;
    load_value(&value, options)
}

/// Loads bytes, which must be UTF-8 JSON.
pub fn load_bytes(bytes: &[u8], options: &LoadOptions) -> Result<Field, LoadError> {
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
            options.cutoff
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
        match feature(&reader, cand, inherited, &mut parts) {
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
    Ok(Field::assemble(
        options.coordinates,
        options.combine,
        options.cutoff,
        parts,
        units,
        issues,
        counts,
    ))
}

/// One candidate → its parts (appended) and its description.
fn feature(
    reader: &geometry::Reader,
    cand: &container::Candidate,
    inherited: Metric,
    parts: &mut Vec<Part>,
) -> Result<UnitInfo, Issue> {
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
    reader.geometry(geometry, &geometry_path, inherited, 0, parts)?;
    let kind = geometry
        .get("type")
        .and_then(Value::as_str)
        .unwrap_or("")
        .to_string();
    Ok(UnitInfo {
        path: cand.path.clone(),
        kind,
        collection: cand.collection.clone(),
        id: if is_feature {
            obj.get("id").cloned()
        } else {
            None
        },
        properties: if is_feature {
            obj.get("properties").cloned().unwrap_or(Value::Null)
        } else {
            Value::Null
        },
    })
}

#[cfg(test)]
mod tests;
