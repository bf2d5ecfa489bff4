//! The options of a load (format §1, §2, §6): how positions are read, default repulsions, the
//! combination rule, the cut-off and the resource limits; their names, defaults and checks.

use super::zones::{Format, ZoneOptions, ZoneType};
use crate::error::LoadError;
use crate::field::{Combine, Metric};
use crate::geo::CoordMode;
use crate::options::{OptionError, UnknownName};
use std::str::FromStr;

/// The default repulsion, and the repulsion of each named collection.
pub(super) type Metrics<'a> = (Metric, Vec<(&'a str, Metric)>);

/// The option names of a load (`Field.fromRGeoJSON`).
pub const LOAD_OPTIONS: &[&str] = &[
    "coordinates",
    "defaultRepulsion",
    "collectionRepulsion",
    "combine",
    "cutoff",
    "maxDepth",
    "maxBytes",
    "maxFeatures",
    "maxPositions",
    "format",
    "zoneTypes",
    "authorizations",
    "zoneRepulsion",
    "collections",
];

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
    /// How the document is read (default: detected, format §9.1).
    pub format: Format,
    /// Zone types, authorizations and repulsions of zone formats (format §9.4).
    pub zones: ZoneOptions,
    /// The LAR-backend collections to load (`None`: all). The features of the others are
    /// counted as excluded — neither loaded nor rejected — and not read (format §6.3);
    /// features outside any collection (plain RGeoJSON) always load.
    pub collections: Option<Vec<String>>,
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
            format: Format::Auto,
            zones: ZoneOptions::default(),
            collections: None,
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

    pub(super) fn default_metric(&self) -> Result<Metric, LoadError> {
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

    /// The options checked (`cutoff` in [0, 1), repulsions symmetric positive-definite): the
    /// default repulsion and those per collection.
    pub(super) fn metrics(&self) -> Result<Metrics<'_>, LoadError> {
        if !(self.cutoff >= 0.0 && self.cutoff < 1.0) {
            return Err(LoadError::BadOption(format!(
                "cutoff must be in [0, 1), found {}",
                crate::math::num(self.cutoff)
            )));
        }
        let default = self.default_metric()?;
        let mut per_collection = Vec::new();
        for (name, a) in &self.collection_repulsion {
            let m = Metric::new(*a)
                .map_err(|m| LoadError::BadOption(format!("collectionRepulsion.{name}: {m}")))?;
            per_collection.push((name.as_str(), m));
        }
        Ok((default, per_collection))
    }

    /// The repulsion of a geometry of `collection` without its own: the collection's, or the
    /// default (`metrics` are [`LoadOptions::metrics`]).
    pub(super) fn inherited(
        &self,
        collection: &Option<String>,
        default: Metric,
        per_collection: &[(&str, Metric)],
    ) -> super::feature::Inherited {
        let named = collection.as_deref().and_then(|c| {
            let metric = per_collection.iter().find(|(n, _)| *n == c)?.1;
            let matrix = self.collection_repulsion.iter().find(|(n, _)| n == c)?.1;
            Some((metric, matrix))
        });
        match named {
            Some((metric, matrix)) => super::feature::Inherited {
                metric,
                matrix: Some(matrix),
            },
            None => super::feature::Inherited {
                metric: default,
                matrix: self.default_repulsion,
            },
        }
    }

    /// Whether the features of `collection` are read (see [`LoadOptions::collections`]).
    pub(super) fn reads(&self, collection: &Option<String>) -> bool {
        match (&self.collections, collection) {
            (Some(names), Some(c)) => names.iter().any(|n| n == c),
            _ => true,
        }
    }

    /// Every check a load makes of its options before it reads the document.
    pub fn validate(&self) -> Result<(), LoadError> {
        self.metrics()?;
        self.zones
            .metrics(self.default_repulsion, self.coordinates)
            .map(drop)
    }
}

impl FromStr for CoordMode {
    type Err = UnknownName;

    /// `"lonlat"` or `"planar"`.
    fn from_str(name: &str) -> Result<CoordMode, UnknownName> {
        match name {
            "lonlat" => Ok(CoordMode::LonLat),
            "planar" => Ok(CoordMode::Planar),
            _ => Err(UnknownName::new(name, "\"lonlat\" or \"planar\"")),
        }
    }
}

impl FromStr for Combine {
    type Err = UnknownName;

    /// `"max"` or `"union"`.
    fn from_str(name: &str) -> Result<Combine, UnknownName> {
        match name {
            "max" => Ok(Combine::Max),
            "union" => Ok(Combine::Union),
            _ => Err(UnknownName::new(name, "\"max\" or \"union\"")),
        }
    }
}

/// The options of a load as callers give them (every member optional; names in camelCase).
/// `collectionRepulsion` and `zoneRepulsion` are not read by serde (a map type would add a
/// B-tree to the wasm): the caller fills [`LoadInput::collection_repulsion`] and
/// [`LoadInput::zone_repulsion`] entry by entry.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct LoadInput {
    pub coordinates: Option<String>,
    pub default_repulsion: Option<[[f64; 2]; 2]>,
    #[serde(skip)]
    pub collection_repulsion: Vec<(String, [[f64; 2]; 2])>,
    pub combine: Option<String>,
    pub cutoff: Option<f64>,
    pub max_depth: Option<usize>,
    pub max_bytes: Option<usize>,
    pub max_features: Option<usize>,
    pub max_positions: Option<usize>,
    pub format: Option<String>,
    pub zone_types: Option<Vec<String>>,
    pub authorizations: Option<Vec<String>>,
    #[serde(skip)]
    pub zone_repulsion: Vec<(String, [[f64; 2]; 2])>,
    pub collections: Option<Vec<String>>,
}

impl LoadInput {
    /// The load options: defaults for what is not given, every option checked.
    pub fn resolve(self) -> Result<LoadOptions, LoadError> {
        let d = LoadOptions::default();
        let coordinates: Option<CoordMode> = parse("coordinates", &self.coordinates)?;
        let combine: Option<Combine> = parse("combine", &self.combine)?;
        let format: Option<Format> = parse("format", &self.format)?;
        let zones = self.zone_options()?;
        let o = LoadOptions {
            coordinates: coordinates.unwrap_or(d.coordinates),
            default_repulsion: self.default_repulsion,
            collection_repulsion: self.collection_repulsion,
            combine: combine.unwrap_or(d.combine),
            cutoff: self.cutoff.unwrap_or(d.cutoff),
            max_depth: self.max_depth.unwrap_or(d.max_depth),
            max_bytes: self.max_bytes.unwrap_or(d.max_bytes),
            max_features: self.max_features.unwrap_or(d.max_features),
            max_positions: self.max_positions.unwrap_or(d.max_positions),
            format: format.unwrap_or(d.format),
            zones,
            collections: self.collections,
        };
        o.validate()?;
        Ok(o)
    }

    /// `zoneTypes`, `authorizations` and `zoneRepulsion`, names parsed.
    fn zone_options(&self) -> Result<ZoneOptions, OptionError> {
        let d = ZoneOptions::default();
        let zone_types = match &self.zone_types {
            Some(names) => names
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    n.parse::<ZoneType>()
                        .map_err(|e| OptionError::invalid(format!("zoneTypes[{i}]"), e))
                })
                .collect::<Result<Vec<_>, _>>()?,
            None => d.zone_types,
        };
        let zone_repulsion = self
            .zone_repulsion
            .iter()
            .map(|(name, a)| {
                name.parse::<ZoneType>()
                    .map(|t| (t, *a))
                    .map_err(|e| OptionError::invalid(format!("zoneRepulsion.{name}"), e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(ZoneOptions {
            zone_types,
            authorizations: self.authorizations.clone().unwrap_or_default(),
            zone_repulsion,
        })
    }
}

/// An optional name parsed; `option` names it in errors.
fn parse<T: FromStr<Err = UnknownName>>(
    option: &str,
    v: &Option<String>,
) -> Result<Option<T>, OptionError> {
    v.as_deref()
        .map(|text| text.parse().map_err(|e| OptionError::invalid(option, e)))
        .transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse() {
        assert_eq!("planar".parse(), Ok(CoordMode::Planar));
        assert_eq!("lonlat".parse(), Ok(CoordMode::LonLat));
        assert_eq!("union".parse(), Ok(Combine::Union));
        assert_eq!("max".parse(), Ok(Combine::Max));
        let e = "flat".parse::<CoordMode>().unwrap_err();
        assert_eq!(e.to_string(), "\"flat\"; expected \"lonlat\" or \"planar\"");
        assert!("min".parse::<Combine>().is_err());
    }

    #[test]
    fn input_resolves_with_defaults_and_checks() {
        assert_eq!(LoadInput::default().resolve(), Ok(LoadOptions::default()));
        let o = LoadInput {
            coordinates: Some("planar".into()),
            cutoff: Some(0.0),
            ..LoadInput::default()
        };
        let o = o.resolve().unwrap();
        assert_eq!((o.coordinates, o.cutoff), (CoordMode::Planar, 0.0));
        let bad = LoadInput {
            combine: Some("min".into()),
            ..LoadInput::default()
        };
        let e = bad.resolve().unwrap_err();
        assert_eq!(e.kind(), "option");
        assert_eq!(
            e.to_string(),
            "invalid option combine: \"min\"; expected \"max\" or \"union\""
        );
        let bad = LoadInput {
            cutoff: Some(1.0),
            ..LoadInput::default()
        };
        assert_eq!(
            bad.clone().resolve().unwrap_err().to_string(),
            "invalid option: cutoff must be in [0, 1), found 1"
        );
        assert_eq!(bad.resolve().unwrap_err().kind(), "option");
    }

    /// Every name of the list is a member the input reads (a value of no option's type is
    /// refused), and a name outside it is ignored (the binding refuses it).
    #[test]
    fn every_name_is_a_member() {
        let refused = |name: &str| serde_json::json!({ name: [[[]]] });
        // collectionRepulsion and zoneRepulsion are read entry by entry by the caller.
        let by_entry = ["collectionRepulsion", "zoneRepulsion"];
        for name in LOAD_OPTIONS.iter().filter(|n| !by_entry.contains(n)) {
            assert!(
                serde_json::from_value::<LoadInput>(refused(name)).is_err(),
                "{name}"
            );
        }
        for name in by_entry {
            assert!(serde_json::from_value::<LoadInput>(refused(name)).is_ok());
        }
    }
}
