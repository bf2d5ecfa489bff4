//! The load options of zone formats (format §9): which format a document is read as, which
//! zone types restrict, the authorizations held, and the repulsion of each zone type.

use crate::error::LoadError;
use crate::field::Metric;
use crate::geo::CoordMode;
use crate::options::UnknownName;
use std::str::FromStr;

/// How a document is read (`format`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// Detected from the document (format §9.1).
    #[default]
    Auto,
    RGeoJson,
    /// EUROCAE ED-318 GeoZone FeatureCollection.
    Ed318,
    /// EUROCAE ED-269 `UASZoneList`.
    Ed269,
}

impl FromStr for Format {
    type Err = UnknownName;

    /// `"auto"`, `"rgeojson"`, `"ed318"` or `"ed269"`.
    fn from_str(name: &str) -> Result<Format, UnknownName> {
        match name {
            "auto" => Ok(Format::Auto),
            "rgeojson" => Ok(Format::RGeoJson),
            "ed318" => Ok(Format::Ed318),
            "ed269" => Ok(Format::Ed269),
            _ => Err(UnknownName::new(
                name,
                "\"auto\", \"rgeojson\", \"ed318\" or \"ed269\"",
            )),
        }
    }
}

/// A zone's restriction (ED-318 `type`, ED-269 `restriction`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZoneType {
    Prohibited,
    ReqAuthorization,
    Conditional,
    NoRestriction,
}

/// Every zone type, in the order of [`ZoneType::name`]s.
pub const ZONE_TYPES: [ZoneType; 4] = [
    ZoneType::Prohibited,
    ZoneType::ReqAuthorization,
    ZoneType::Conditional,
    ZoneType::NoRestriction,
];

impl ZoneType {
    /// The ED-318 name: `PROHIBITED`, `REQ_AUTHORIZATION`, `CONDITIONAL`, `NO_RESTRICTION`.
    pub fn name(self) -> &'static str {
        match self {
            ZoneType::Prohibited => "PROHIBITED",
            ZoneType::ReqAuthorization => "REQ_AUTHORIZATION",
            ZoneType::Conditional => "CONDITIONAL",
            ZoneType::NoRestriction => "NO_RESTRICTION",
        }
    }

    /// The default repulsion's scale in metres (`s²·I`, format §9.4): a prohibited zone is
    /// felt furthest (σ = e⁻¹ at 500 m), one needing authorization like any RGeoJSON unit
    /// (250 m), a conditional one closer (100 m), one without restriction (when `zoneTypes`
    /// includes it) only at its edge (25 m).
    fn default_scale(self) -> f64 {
        match self {
            ZoneType::Prohibited => 500.0,
            ZoneType::ReqAuthorization => 250.0,
            ZoneType::Conditional => 100.0,
            ZoneType::NoRestriction => 25.0,
        }
    }
}

impl FromStr for ZoneType {
    type Err = UnknownName;

    /// An ED-318 name; `REQ_AUTHORISATION` (ED-269's spelling) is `REQ_AUTHORIZATION`.
    fn from_str(name: &str) -> Result<ZoneType, UnknownName> {
        match name {
            "PROHIBITED" => Ok(ZoneType::Prohibited),
            "REQ_AUTHORIZATION" | "REQ_AUTHORISATION" => Ok(ZoneType::ReqAuthorization),
            "CONDITIONAL" => Ok(ZoneType::Conditional),
            "NO_RESTRICTION" => Ok(ZoneType::NoRestriction),
            _ => Err(UnknownName::new(
                name,
                "\"PROHIBITED\", \"REQ_AUTHORIZATION\" (or \"REQ_AUTHORISATION\"), \"CONDITIONAL\" or \"NO_RESTRICTION\"",
            )),
        }
    }
}

/// What zone documents load as restricting units, and with what repulsion.
#[derive(Clone, Debug, PartialEq)]
pub struct ZoneOptions {
    /// The zone types that restrict (default: all but `NO_RESTRICTION`); zones of other types
    /// are excluded.
    pub zone_types: Vec<ZoneType>,
    /// Identifiers of the zones the operator holds an authorization for: excluded.
    pub authorizations: Vec<String>,
    /// Repulsion per zone type (wins over `defaultRepulsion` and the type's default).
    pub zone_repulsion: Vec<(ZoneType, [[f64; 2]; 2])>,
}

impl Default for ZoneOptions {
    fn default() -> Self {
        ZoneOptions {
            zone_types: ZONE_TYPES
                .into_iter()
                .filter(|&t| t != ZoneType::NoRestriction)
                .collect(),
            authorizations: Vec::new(),
            zone_repulsion: Vec::new(),
        }
    }
}

impl ZoneOptions {
    /// The repulsion of each zone type, in [`ZONE_TYPES`] order: `zoneRepulsion`, else
    /// `defaultRepulsion` (`default`, when given), else the type's default (`lonlat`: format
    /// §9.4; `planar`: I).
    pub fn metrics(
        &self,
        default: Option<[[f64; 2]; 2]>,
        mode: CoordMode,
    ) -> Result<[Metric; 4], LoadError> {
        let metric = |t: ZoneType| -> Result<Metric, LoadError> {
            if let Some((_, a)) = self.zone_repulsion.iter().rev().find(|(k, _)| *k == t) {
                return Metric::new(*a)
                    .map_err(|m| LoadError::BadOption(format!("zoneRepulsion.{}: {m}", t.name())));
            }
            match (default, mode) {
                (Some(a), _) => Metric::new(a)
                    .map_err(|m| LoadError::BadOption(format!("defaultRepulsion: {m}"))),
                (None, CoordMode::LonLat) => {
                    Metric::isotropic(t.default_scale()).map_err(LoadError::BadOption)
                }
                (None, CoordMode::Planar) => Metric::isotropic(1.0).map_err(LoadError::BadOption),
            }
        };
        Ok([
            metric(ZONE_TYPES[0])?,
            metric(ZONE_TYPES[1])?,
            metric(ZONE_TYPES[2])?,
            metric(ZONE_TYPES[3])?,
        ])
    }
}

/// The metric of zone type `t` among `metrics` (in [`ZONE_TYPES`] order).
pub fn metric_of(metrics: &[Metric; 4], t: ZoneType) -> Metric {
    let i = ZONE_TYPES.iter().position(|&k| k == t).unwrap_or(0);
    metrics.get(i).copied().unwrap_or(metrics[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_with_both_spellings() {
        assert_eq!("ed318".parse(), Ok(Format::Ed318));
        assert!("geojson".parse::<Format>().is_err());
        assert_eq!("REQ_AUTHORISATION".parse(), Ok(ZoneType::ReqAuthorization));
        assert_eq!("REQ_AUTHORIZATION".parse(), Ok(ZoneType::ReqAuthorization));
        assert!("prohibited".parse::<ZoneType>().is_err());
        for t in ZONE_TYPES {
            assert_eq!(t.name().parse(), Ok(t));
        }
    }

    #[test]
    fn repulsion_per_type_defaults_and_overrides() {
        let o = ZoneOptions::default();
        assert!(!o.zone_types.contains(&ZoneType::NoRestriction));
        let m = o.metrics(None, CoordMode::LonLat).unwrap();
        assert_eq!(m[0], Metric::isotropic(500.0).unwrap());
        assert_eq!(m[2], Metric::isotropic(100.0).unwrap());
        let o = ZoneOptions {
            zone_repulsion: vec![(ZoneType::Conditional, [[4.0, 0.0], [0.0, 4.0]])],
            ..ZoneOptions::default()
        };
        let m = o
            .metrics(Some([[9.0, 0.0], [0.0, 9.0]]), CoordMode::LonLat)
            .unwrap();
        assert_eq!(m[2], Metric::isotropic(2.0).unwrap());
        assert_eq!(m[0], Metric::isotropic(3.0).unwrap());
        let bad = ZoneOptions {
            zone_repulsion: vec![(ZoneType::Prohibited, [[0.0, 0.0], [0.0, 0.0]])],
            ..ZoneOptions::default()
        };
        let e = bad.metrics(None, CoordMode::LonLat).unwrap_err();
        assert!(e.to_string().contains("zoneRepulsion.PROHIBITED"), "{e}");
    }
}
