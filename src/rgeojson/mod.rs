//! RGeoJSON → [`Field`]: JSON parsing, containers, features, geometries (format §1–3).
//!
//! Parsing is loose (a first pass over `serde_json::Value`, since RGeoJSON adds geometry types
//! that strict GeoJSON readers reject); validation is strict and per feature: a feature is
//! loaded whole or rejected whole with an [`Issue`] naming its path and the reason.

mod container;
mod geometry;
mod options;
mod path;
mod read;
pub(crate) mod strict;

pub use geometry::GEOMETRY_TYPES;
pub use options::{LoadInput, LoadOptions, DEFAULT_CUTOFF, LOAD_OPTIONS};

use crate::error::{Issue, LoadError};
use crate::field::{CollectionCount, Field, Metric, Part, UnitInfo};
use path::Path;
pub(crate) use read::describe;
use serde_json::Value;

/// Parses JSON text (a leading byte-order mark is ignored; an object with a key twice is an
/// error, not "the last one wins") and loads it.
pub fn load_str(text: &str, options: &LoadOptions) -> Result<Field, LoadError> {
    check_size(text.len(), options)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let value = strict::from_str(text).map_err(|e| json_error(text, &e))?;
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
    let (default, per_collection) = options.metrics()?;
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
    let mut field = Field::assemble(
        options.coordinates,
        options.combine,
        options.cutoff,
        parts,
        units,
        issues,
        counts,
    );
    field.live.reader = Some(crate::field::LiveReader {
        mode: options.coordinates,
        metric: default,
        max_depth: options.max_depth,
        max_positions: options.max_positions,
    });
    Ok(field)
}

/// One temporary feature (`Field::upsert`) → its units, each with its parts; `root` names it in
/// paths. A predicted track (`properties.times`) becomes one point unit per vertex.
pub(crate) fn read_live(
    v: &Value,
    root: &str,
    r: &crate::field::LiveReader,
) -> Result<crate::field::live::LiveUnits, Issue> {
    let reader = geometry::Reader {
        mode: r.mode,
        max_depth: r.max_depth,
    };
    let cand = container::Candidate {
        path: root.to_string(),
        value: v,
        collection: None,
    };
    let times = v.get("properties").and_then(|p| p.get("times"));
    let mut parts = Vec::new();
    let (info, _) = feature(&reader, &cand, r.metric, (0, r.max_positions), &mut parts)?;
    let Some(times) = times.filter(|t| !t.is_null()) else {
        return Ok(vec![(info, parts)]);
    };
    let path = Path::root(root);
    let props = path.key("properties");
    let times_path = props.key("times");
    if info.time.is_some() {
        return Err(times_path.issue(
            "a track's vertices carry their own times: give properties.times or properties.time, not both",
        ));
    }
    let geometry = v.get("geometry").unwrap_or(v);
    let coords = match (
        geometry.get("type").and_then(Value::as_str),
        geometry.get("coordinates"),
    ) {
        (Some("LineString"), Some(Value::Array(c))) => c,
        _ => {
            return Err(times_path.issue(format!(
            "properties.times gives the times of a LineString's vertices, but the geometry is a {}",
            info.kind
        )))
        }
    };
    let Value::Array(list) = times else {
        return Err(times_path.issue(format!(
            "expected an array of RFC 3339 times, one per vertex, found {}",
            describe(times)
        )));
    };
    if list.len() != coords.len() {
        return Err(times_path.issue(format!(
            "{} times for {} vertices: give one time per vertex",
            list.len(),
            coords.len()
        )));
    }
    let mut at = Vec::with_capacity(list.len());
    for (i, t) in list.iter().enumerate() {
        let p = times_path.index(i);
        let s = t
            .as_str()
            .ok_or_else(|| p.issue(format!("expected an RFC 3339 time, found {}", describe(t))))?;
        let secs = crate::time::parse_rfc3339(s).map_err(|m| p.issue(m))?;
        if at.last().is_some_and(|&prev| secs <= prev) {
            return Err(p.issue("a track's times must increase from vertex to vertex"));
        }
        at.push(secs);
    }
    // Each vertex's unit keeps the feature's properties but the track's times (ten copies of
    // ten times would be most of an agent's update).
    let mut info = info;
    if let Value::Object(m) = &*info.properties {
        // By insertion (the parser's own map insert; collecting would add a sort to the wasm).
        let mut kept = serde_json::Map::new();
        for (k, v) in m.iter().filter(|(k, _)| k.as_str() != "times") {
            kept.insert(k.clone(), v.clone());
        }
        info.properties = std::sync::Arc::new(Value::Object(kept));
    }
    // Every segment part carries the line's repulsion.
    let metric = parts.first().map_or(r.metric, |p| p.metric);
    let geometry_path = path.key("geometry");
    let coords_path = geometry_path.key("coordinates");
    let mut out = Vec::with_capacity(coords.len());
    for (i, (c, &t)) in coords.iter().zip(&at).enumerate() {
        let vertex = read::position(c, &coords_path.index(i), r.mode)?;
        let vparts = vec![geometry::point_part(vertex, r.mode, metric)];
        // As coords_path.index(i).render(), without walking the path for every vertex.
        let vpath = format!("{root}.geometry.coordinates[{i}]");
        let (prev, next) = (i.checked_sub(1).and_then(|k| at.get(k)), at.get(i + 1));
        // Half-way to the neighbours' times; the ends reach as far out as their one neighbour.
        // The instant half-way between two vertices is computed once, from the earlier one,
        // for both windows: they meet exactly (no instant where neither vertex is active).
        let mid = |a: f64, b: f64| a + 0.5 * (b - a);
        let start = prev.map(|&p| mid(p, t));
        let end = next.map(|&n| mid(t, n));
        let (start, end) = match (start, end) {
            (Some(s), Some(e)) => (s, e),
            (None, Some(e)) => (t - (e - t), e),
            (Some(s), None) => (s, t + (t - s)),
            (None, None) => (t, t),
        };
        let mut vinfo = info.clone();
        vinfo.path = vpath;
        vinfo.kind = "Point".into();
        vinfo.time = Some(crate::time::TimeWindow {
            start: Some(start),
            end: Some(end),
            weekly: None,
        });
        out.push((vinfo, vparts));
    }
    Ok(out)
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
        Some(v) => Some(crate::time::parse_time(v).map_err(|(rel, message)| Issue {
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
