//! Zones → a field (format §9.4): each layer of a loaded zone is a unit with its zone type's
//! repulsion; a zone whose type is not in `zoneTypes`, or whose identifier is in
//! `authorizations`, is excluded (read, counted, listed, not loaded); a zone with an invalid
//! member is rejected with an issue naming it. Received = loaded + rejected + excluded.

use super::super::geometry::{count_positions, Reader};
use super::super::path::Path;
use super::super::read::position;
use super::super::repeats;
use super::options::metric_of;
use super::{detect, ed269, ed318, found, Format, Geometry, Members, Zone};
use crate::error::{Issue, LoadError};
use crate::field::shape::{Ellipse, Shape};
use crate::field::{
    cutoff_q, CollectionCount, Contents, Excluded, Field, LiveReader, Metric, Part, UnitInfo,
};
use crate::geo::Frame;
use crate::strict_json::Repeat;
use crate::time::{parse_rfc3339, Activity};
use crate::LoadOptions;
use glam::DVec2;
use serde_json::Value;

/// The field of a zone document, or `None` when `options.format` (or, for `"auto"`, the
/// document) says it is RGeoJSON.
pub fn load(
    root: &Value,
    repeats: &[Repeat],
    options: &LoadOptions,
) -> Option<Result<Field, LoadError>> {
    let format = match options.format {
        Format::Auto => detect(root),
        f => f,
    };
    match format {
        Format::RGeoJson | Format::Auto => None,
        f => Some(load_zones(
            &[ZoneDocument::new(root, f, "")],
            repeats,
            options,
            &mut |_, _| false,
        )),
    }
}

/// One zone document of several (format §1.11): its root, its format, the prefix of its paths
/// and the collection its zones form.
pub struct ZoneDocument<'v> {
    pub root: &'v Value,
    pub format: Format,
    pub prefix: String,
    /// The collection its zones form (`None`: unnamed).
    pub collection: Option<String>,
}

impl<'v> ZoneDocument<'v> {
    pub fn new(root: &'v Value, format: Format, prefix: &str) -> ZoneDocument<'v> {
        ZoneDocument {
            root,
            format,
            prefix: prefix.to_string(),
            collection: None,
        }
    }

    /// `path` inside this document, prefixed.
    fn path(&self, path: &str) -> String {
        if self.prefix.is_empty() {
            path.to_string()
        } else {
            format!("{}.{path}", self.prefix)
        }
    }
}

/// What a load of zones collects.
#[derive(Default)]
struct Loaded {
    parts: Vec<Part>,
    units: Vec<UnitInfo>,
    issues: Vec<Issue>,
    excluded: Vec<Excluded>,
    /// Per collection (one, unnamed, for a single document; format §1.11 names others).
    counts: Vec<CollectionCount>,
    /// The collection of the zones being read.
    collection: Option<String>,
    positions: usize,
}

/// The field of the zones of `docs` (`repeats`: their repeated keys, paths prefixed as the
/// documents'); `is_copy(d, zone)` skips a zone of `docs[d]` that an earlier document held.
pub fn load_zones<'v>(
    docs: &[ZoneDocument<'v>],
    repeats: &[Repeat],
    options: &LoadOptions,
    is_copy: &mut dyn FnMut(usize, &'v Value) -> bool,
) -> Result<Field, LoadError> {
    let metrics = options
        .zones
        .metrics(options.default_repulsion, options.coordinates)?;
    // Temporary features (upsert) take the load's default repulsion, as in RGeoJSON fields.
    let default_metric = options.default_metric()?;
    let all = zones_of(docs)?;
    if all.len() > options.max_features {
        return Err(LoadError::Limit(format!(
            "the document holds {} zones, more than maxFeatures = {}",
            all.len(),
            options.max_features
        )));
    }
    let reader = Reader {
        mode: options.coordinates,
        max_depth: options.max_depth,
    };
    let mut out = Loaded::default();
    // The document's own members describe it, not a zone: what is wrong there is a warning.
    for doc in docs.iter().filter(|doc| doc.format == Format::Ed318) {
        if let Some(issue) = metadata(doc.root) {
            out.issues.push(Issue::warning(
                doc.path(&issue.path),
                format!("{}; the document's metadata is ignored", issue.message),
            ));
        }
    }
    let mut judged = repeats::Judged::new(repeats, all.iter().map(|z| z.3.as_str()));
    out.issues.append(&mut judged.outside);
    for (i, (d, format, v, path)) in all.into_iter().enumerate() {
        if is_copy(d, v) {
            continue;
        }
        out.collection = docs.get(d).and_then(|doc| doc.collection.clone());
        let zone = judged.take(i).and_then(|warnings| {
            let mut z = match format {
                Format::Ed269 => ed269::zone(v, path),
                _ => ed318::zone(v, path),
            }?;
            z.warnings.extend(warnings);
            Ok(z)
        });
        match zone {
            Ok(z) => out.zone(z, &reader, &metrics, options),
            Err(issue) => {
                out.issues.push(issue);
                out.count().rejected += 1;
            }
        }
    }
    if out.units.is_empty() && out.excluded.is_empty() && out.issues.iter().any(Issue::is_error) {
        return Err(LoadError::NothingLoaded(out.issues));
    }
    Ok(Field::assemble(Contents {
        mode: options.coordinates,
        combine: options.combine,
        cutoff_q: cutoff_q(options.cutoff),
        parts: out.parts,
        units: out.units,
        issues: out.issues,
        counts: if out.counts.is_empty() {
            vec![CollectionCount::default()]
        } else {
            out.counts
        },
        excluded: out.excluded,
        reader: Some(LiveReader {
            mode: options.coordinates,
            metric: default_metric,
            max_depth: options.max_depth,
            max_positions: options.max_positions,
        }),
    }))
}

/// Every zone of `docs`: (its document, format, value, path).
fn zones_of<'v>(
    docs: &[ZoneDocument<'v>],
) -> Result<Vec<(usize, Format, &'v Value, String)>, LoadError> {
    let mut all = Vec::new();
    for (d, doc) in docs.iter().enumerate() {
        let (key, entries) = entries(doc.root, doc.format)?;
        for (i, v) in entries.iter().enumerate() {
            all.push((d, doc.format, v, doc.path(&format!("{key}[{i}]"))));
        }
    }
    Ok(all)
}

/// The zones of the document: ED-269 `UASZoneList` (or `features`), ED-318 `features`.
fn entries(root: &Value, format: Format) -> Result<(&'static str, &[Value]), LoadError> {
    let key = match (format, root.get("UASZoneList")) {
        (Format::Ed269, Some(_)) => "UASZoneList",
        _ => "features",
    };
    match root.get(key) {
        Some(Value::Array(list)) => Ok((key, list)),
        other => Err(LoadError::NotRGeoJson(format!(
            "{} documents hold their zones in \"{key}\", an array; found {}",
            if format == Format::Ed269 {
                "ED-269"
            } else {
                "ED-318"
            },
            other.map_or("nothing".into(), found)
        ))),
    }
}

/// The first invalid member of ED-318 `metadata` (an object; its `validFrom`, `validTo` and
/// `issued` RFC 3339 date-times), if any.
fn metadata(root: &Value) -> Option<Issue> {
    let m = match Members::object(root.get("metadata")?, "metadata".into()) {
        Ok(m) => m,
        Err(issue) => return Some(issue),
    };
    ["validFrom", "validTo", "issued"]
        .iter()
        .find_map(|&key| match m.get(key)? {
            Value::String(s) => parse_rfc3339(s).err().map(|e| m.issue(key, e.to_string())),
            Value::Null => None,
            other => Some(m.issue(
                key,
                format!("expected an RFC 3339 date-time, found {}", found(other)),
            )),
        })
}

impl Loaded {
    /// The count of the current collection.
    fn count(&mut self) -> &mut CollectionCount {
        let i = match self.counts.iter().position(|c| c.name == self.collection) {
            Some(i) => i,
            None => {
                self.counts.push(CollectionCount {
                    name: self.collection.clone(),
                    ..CollectionCount::default()
                });
                self.counts.len() - 1
            }
        };
        &mut self.counts[i]
    }

    /// One zone read: excluded, loaded (a unit per layer) or rejected.
    fn zone(&mut self, z: Zone, reader: &Reader, metrics: &[Metric; 4], options: &LoadOptions) {
        let reason = if !options.zones.zone_types.contains(&z.kind) {
            Some(format!("type {} is not in zoneTypes", z.kind.name()))
        } else if options.zones.authorizations.contains(&z.identifier) {
            Some("its identifier is in authorizations".to_string())
        } else {
            None
        };
        if let Some(reason) = reason {
            self.excluded.push(Excluded {
                path: z.path,
                identifier: z.identifier,
                reason,
            });
            self.count().excluded += 1;
            return;
        }
        let (first_part, first_unit, positions) =
            (self.parts.len(), self.units.len(), self.positions);
        let mut warnings = Vec::new();
        match self.layers(
            &z,
            reader,
            metric_of(metrics, z.kind),
            options.max_positions,
            &mut warnings,
        ) {
            Ok(()) => {
                self.count().loaded += 1;
                self.issues.append(&mut warnings);
                self.issues.extend(z.warnings);
            }
            Err(issue) => {
                self.parts.truncate(first_part);
                self.units.truncate(first_unit);
                self.positions = positions;
                self.issues.push(issue);
                self.count().rejected += 1;
            }
        }
    }

    fn layers(
        &mut self,
        z: &Zone,
        reader: &Reader,
        metric: Metric,
        max_positions: usize,
        warnings: &mut Vec<Issue>,
    ) -> Result<(), Issue> {
        for layer in &z.layers {
            let n = match layer.geometry {
                Geometry::Standard(g) => count_positions(g),
                Geometry::Circle { .. } => 1,
            };
            if self.positions.saturating_add(n) > max_positions {
                return Err(Issue {
                severity: crate::error::Severity::Error,
                    path: layer.path.clone(),
                    message: format!(
                        "the layer's {n} positions would take the document past maxPositions = {max_positions} ({} loaded before it)",
                        self.positions
                    ),
                });
            }
            self.positions += n;
            let first = self.parts.len();
            let kind = match &layer.geometry {
                Geometry::Standard(g) => {
                    reader.geometry(
                        g,
                        &Path::root(&layer.path),
                        metric,
                        0,
                        &mut self.parts,
                        warnings,
                    )?;
                    g.get("type")
                        .and_then(Value::as_str)
                        .unwrap_or("")
                        .to_string()
                }
                Geometry::Circle {
                    centre,
                    centre_path,
                    radius,
                } => {
                    self.parts
                        .push(disc(centre, centre_path, *radius, reader, metric)?);
                    "Circle".to_string()
                }
            };
            let unit = self.units.len() as u32;
            for p in self.parts.get_mut(first..).unwrap_or(&mut []) {
                p.unit = unit;
            }
            self.units.push(UnitInfo {
                path: layer.path.clone(),
                kind,
                collection: self.collection.clone(),
                id: Some(Value::String(z.identifier.clone())),
                properties: z.properties.clone(),
                // No RGeoJSON form holds a zone's applicability and vertical references:
                // `to_geojson` refuses a field of zones (format §1.10).
                geometry: None,
                time: z.time.clone().map(Activity::Zone),
                altitude: layer.band,
                expires: None,
                removed: false,
            });
        }
        Ok(())
    }
}

/// A disc of `radius` metres (plane units in `planar` mode) around `centre`: an Ellipse whose
/// shape is B = radius·I, the boundary `{ x̂ + B·u : |u| = 1 }` (format §3).
fn disc(
    centre: &Value,
    centre_path: &str,
    radius: f64,
    reader: &Reader,
    metric: Metric,
) -> Result<Part, Issue> {
    let c: DVec2 = position(centre, &Path::root(centre_path), reader.mode)?;
    let e = Ellipse::new(DVec2::ZERO, [[radius, 0.0], [0.0, radius]]).map_err(|m| Issue {
        severity: crate::error::Severity::Error,
        path: centre_path.to_string(),
        message: m,
    })?;
    Ok(Part::new(
        Frame::at(reader.mode, c),
        Shape::Ellipse(e),
        metric,
    ))
}
