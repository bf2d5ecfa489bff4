//! RGeoJSON → [`Field`]: JSON parsing, containers, features, geometries (format §1–3).
//!
//! Parsing is loose (a first pass over `serde_json::Value`, since RGeoJSON adds geometry types
//! that strict GeoJSON readers reject); validation is strict and per feature: a feature is
//! loaded whole or rejected whole with an [`Issue`] naming its path and the reason; one that
//! loads may have warnings (format §1.7). Features in the standard-GeoJSON encoding are read
//! back through their marker, and `Field::to_geojson` writes either form (format §1.10).

mod container;
mod documents;
mod export;
mod feature;
mod geometry;
mod identity;
mod live;
mod options;
mod path;
mod read;
mod repeats;
mod ring;
mod standard;
mod tally;
mod time;
mod zones;

pub use documents::{load_documents, Document};
pub use export::{Encoding, ExportError, ExportInput, EXPORT_OPTIONS};
pub(crate) use geometry::point_part;
pub use geometry::GEOMETRY_TYPES;
pub(crate) use live::filed_track;
pub use options::{LoadInput, LoadOptions, DEFAULT_CUTOFF, LOAD_OPTIONS};
pub use repeats::RESTRICTION_MEMBERS;
pub use standard::MARKER;
pub use zones::{Format, ZoneOptions, ZoneType, ZONE_TYPES};

use crate::error::LoadError;
use crate::field::{cutoff_q, Contents, Field, LiveReader, Metric, Part, UnitInfo};
use crate::strict_json::Repeat;
use feature::feature;
pub(crate) use read::describe;
use serde_json::Value;

/// Parses JSON text (a leading byte-order mark is ignored) and loads it. A key that appears
/// twice in one object keeps its last value; the feature it is in loads with a warning, or is
/// rejected when the key is in a member that defines the restriction (format §1.7).
pub fn load_str(text: &str, options: &LoadOptions) -> Result<Field, LoadError> {
    check_size(text.len(), options)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut parsed = crate::strict_json::parse(text).map_err(|e| json_error(text, &e))?;
    load_parsed(&mut parsed.value, &parsed.repeats, options)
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

/// Loads an already parsed document (a copy of it: the units take their geometries and
/// properties out of the document they are read from).
pub fn load_value(root: &Value, options: &LoadOptions) -> Result<Field, LoadError> {
    load_parsed(&mut root.clone(), &[], options)
}

/// Loads a document whose repeated keys are `repeats`.
fn load_parsed(
    root: &mut Value,
    repeats: &[Repeat],
    options: &LoadOptions,
) -> Result<Field, LoadError> {
    if let Some(zones) = zones::load(root, repeats, options) {
        return zones; // ED-318 or ED-269 (format §9)
    }
    load_contents(container::contents(root)?, repeats, options)
}

/// Loads the features found in one or more RGeoJSON documents (`repeats`: their repeated keys).
fn load_contents(
    mut contents: container::Contents<'_>,
    repeats: &[Repeat],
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
    let mut tally = tally::Tally::default();
    for (issue, collection) in contents.issues {
        if options.reads(&collection) {
            tally.rejected(&collection, issue);
        } else {
            tally.excluded(&collection);
        }
    }
    let paths = contents.candidates.iter().map(|c| c.path.as_str());
    let mut repeats = repeats::Judged::new(repeats, paths);
    tally.issues.append(&mut repeats.outside);
    let metrics = (default, per_collection.as_slice());
    let (parts, units) = read_candidates(
        &mut contents.candidates,
        repeats,
        metrics,
        options,
        &mut tally,
    );
    if units.is_empty() && tally.rejected_count() > 0 {
        return Err(LoadError::NothingLoaded(tally.issues));
    }
    // Weekly schedules in a time zone no table was given for (format §7.1): warnings.
    tally
        .issues
        .extend(time::missing_tables(&units, &options.time_zones));
    let mut field = Field::assemble(Contents {
        mode: options.coordinates,
        combine: options.combine,
        cutoff_q: cutoff_q(options.cutoff),
        parts,
        units,
        issues: tally.issues,
        counts: tally.counts,
        excluded: Vec::new(),
        reader: Some(LiveReader {
            mode: options.coordinates,
            metric: default,
            max_depth: options.max_depth,
            max_positions: options.max_positions,
        }),
    });
    field.set_time_zones(options.time_zones.clone());
    Ok(field)
}

/// Reads each candidate of the collections read into parts and units, counting it in `tally`.
fn read_candidates(
    candidates: &mut [container::Candidate],
    mut repeats: repeats::Judged,
    (default, per_collection): (Metric, &[(&str, Metric)]),
    options: &LoadOptions,
    tally: &mut tally::Tally,
) -> (Vec<Part>, Vec<UnitInfo>) {
    let reader = geometry::Reader {
        mode: options.coordinates,
        max_depth: options.max_depth,
    };
    let mut positions = 0usize;
    let mut parts: Vec<Part> = Vec::new();
    let mut units = Vec::new();
    for (i, cand) in candidates.iter_mut().enumerate() {
        if !options.reads(&cand.collection) {
            tally.excluded(&cand.collection);
            continue;
        }
        let inherited = options.inherited(&cand.collection, default, per_collection);
        let first = parts.len();
        let budget = (positions, options.max_positions);
        let mut warnings = match repeats.take(i) {
            Ok(w) => w,
            Err(e) => {
                tally.rejected(&cand.collection, e);
                continue;
            }
        };
        match feature(&reader, cand, inherited, budget, &mut parts, &mut warnings) {
            Ok((info, n)) => {
                positions += n;
                let unit = units.len() as u32;
                for p in &mut parts[first..] {
                    p.unit = unit;
                }
                units.push(info);
                tally.loaded(&cand.collection, warnings);
            }
            Err(issue) => {
                parts.truncate(first);
                tally.rejected(&cand.collection, issue);
            }
        }
    }
    (parts, units)
}

#[cfg(test)]
mod tests;
