//! One reader for the options of every call, the load's included: the members of all their
//! inputs in one struct, so that the wasm holds one copy of a reader instead of one per input.
//! Each call's own list of names refuses the members it does not take before the read, and the
//! struct hands each call its own input.
//!
//! The reader is written out rather than derived: serde's derived one holds each member in a
//! local of its own until the end, so that every way out (an error at any member) drops all of
//! them, and with thirty members that code was most of its 9.7 KB of wasm. This one fills the
//! struct in place, as derived code would read it (unknown names skipped, a member twice an
//! error, every member optional).

use crate::options::{AtInput, Instant, UpsertInput};
use crate::raster::{RampSpec, RenderInput};
use crate::route::{CheckInput, ClimbInput, LayerInput, PlanInput, WaitInput};
use crate::{ExportInput, LoadInput};
use serde::de::{self, Deserialize, Deserializer, MapAccess, Visitor};
use std::fmt;

/// Every member of the inputs of the loads, `Field.at`, `upsert`, `toGeoJSON`, the renders,
/// `checkRoute` and `planRoute` (so of `fileFlight`'s and `conflicts`' options too). The load's
/// `collectionRepulsion`, `zoneRepulsion` and `timeZones` are no members: the caller reads them
/// entry by entry (see [`LoadInput`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CallOptionsInput {
    pub limit: Option<f64>,
    pub lambda: Option<f64>,
    pub tolerance: Option<f64>,
    pub resolution: Option<f64>,
    pub margin: Option<f64>,
    pub max_cells: Option<f64>,
    pub time: Option<Instant>,
    pub departure: Option<Instant>,
    pub speed: Option<f64>,
    pub altitude: Option<f64>,
    pub ground: Option<f64>,
    pub profile: Option<f64>,
    pub space_time: Option<bool>,
    pub wait: Option<WaitInput>,
    pub layers: Option<Vec<LayerInput>>,
    pub climb: Option<ClimbInput>,
    pub expires: Option<Instant>,
    pub encoding: Option<String>,
    pub size: Option<usize>,
    pub ramp: Option<RampSpec>,
    pub coordinates: Option<String>,
    pub default_repulsion: Option<[[f64; 2]; 2]>,
    pub combine: Option<String>,
    pub cutoff: Option<f64>,
    pub max_depth: Option<usize>,
    pub max_bytes: Option<usize>,
    pub max_features: Option<usize>,
    pub max_positions: Option<usize>,
    pub format: Option<String>,
    pub zone_types: Option<Vec<String>>,
    pub authorizations: Option<Vec<String>>,
    pub collections: Option<Vec<String>>,
}

/// The members' names as callers write them (camelCase), in the order of the struct; at most 32
/// (the reader marks those it has read in the bits of a `u32`).
const MEMBERS: &[&str] = &[
    "limit",
    "lambda",
    "tolerance",
    "resolution",
    "margin",
    "maxCells",
    "time",
    "departure",
    "speed",
    "altitude",
    "ground",
    "profile",
    "spaceTime",
    "wait",
    "layers",
    "climb",
    "expires",
    "encoding",
    "size",
    "ramp",
    "coordinates",
    "defaultRepulsion",
    "combine",
    "cutoff",
    "maxDepth",
    "maxBytes",
    "maxFeatures",
    "maxPositions",
    "format",
    "zoneTypes",
    "authorizations",
    "collections",
];

impl<'de> Deserialize<'de> for CallOptionsInput {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<CallOptionsInput, D::Error> {
        d.deserialize_struct("CallOptionsInput", MEMBERS, Reader)
    }
}

/// Reads an options object member by member into [`CallOptionsInput`].
struct Reader;

impl<'de> Visitor<'de> for Reader {
    type Value = CallOptionsInput;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("struct CallOptionsInput")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<CallOptionsInput, A::Error> {
        let mut o = CallOptionsInput::default();
        let mut read = 0u32;
        while let Some(key) = map.next_key::<String>()? {
            let Some(i) = MEMBERS.iter().position(|m| *m == key) else {
                map.next_value::<de::IgnoredAny>()?;
                continue;
            };
            let name = MEMBERS[i];
            if read & (1 << i) != 0 {
                return Err(de::Error::duplicate_field(name));
            }
            read |= 1 << i;
            // One read per type of member (each read is a copy of the reader of its type).
            if let Some(m) = o.number(name) {
                *m = map.next_value()?;
            } else if let Some(m) = o.count(name) {
                *m = map.next_value()?;
            } else if let Some(m) = o.instant(name) {
                *m = map.next_value()?;
            } else if let Some(m) = o.text(name) {
                *m = map.next_value()?;
            } else if let Some(m) = o.names(name) {
                *m = map.next_value()?;
            } else {
                match name {
                    "spaceTime" => o.space_time = map.next_value()?,
                    "wait" => o.wait = map.next_value()?,
                    "layers" => o.layers = map.next_value()?,
                    "climb" => o.climb = map.next_value()?,
                    "ramp" => o.ramp = map.next_value()?,
                    "defaultRepulsion" => o.default_repulsion = map.next_value()?,
                    // Every name of MEMBERS has its member (the tests read each).
                    _ => {
                        map.next_value::<de::IgnoredAny>()?;
                    }
                }
            }
        }
        Ok(o)
    }
}

impl CallOptionsInput {
    /// The number member called `name`, if it is one.
    fn number(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "limit" => &mut self.limit,
            "lambda" => &mut self.lambda,
            "tolerance" => &mut self.tolerance,
            "resolution" => &mut self.resolution,
            "margin" => &mut self.margin,
            "maxCells" => &mut self.max_cells,
            "speed" => &mut self.speed,
            "altitude" => &mut self.altitude,
            "ground" => &mut self.ground,
            "profile" => &mut self.profile,
            "cutoff" => &mut self.cutoff,
            _ => return None,
        })
    }

    /// The count member (a non-negative integer) called `name`, if it is one.
    fn count(&mut self, name: &str) -> Option<&mut Option<usize>> {
        Some(match name {
            "size" => &mut self.size,
            "maxDepth" => &mut self.max_depth,
            "maxBytes" => &mut self.max_bytes,
            "maxFeatures" => &mut self.max_features,
            "maxPositions" => &mut self.max_positions,
            _ => return None,
        })
    }

    /// The time member called `name`, if it is one.
    fn instant(&mut self, name: &str) -> Option<&mut Option<Instant>> {
        Some(match name {
            "time" => &mut self.time,
            "departure" => &mut self.departure,
            "expires" => &mut self.expires,
            _ => return None,
        })
    }

    /// The text member called `name`, if it is one.
    fn text(&mut self, name: &str) -> Option<&mut Option<String>> {
        Some(match name {
            "encoding" => &mut self.encoding,
            "coordinates" => &mut self.coordinates,
            "combine" => &mut self.combine,
            "format" => &mut self.format,
            _ => return None,
        })
    }

    /// The member called `name` that lists names, if it is one.
    fn names(&mut self, name: &str) -> Option<&mut Option<Vec<String>>> {
        Some(match name {
            "zoneTypes" => &mut self.zone_types,
            "authorizations" => &mut self.authorizations,
            "collections" => &mut self.collections,
            _ => return None,
        })
    }

    /// The members a load reads (the caller fills in those read entry by entry).
    pub fn load(self) -> LoadInput {
        LoadInput {
            coordinates: self.coordinates,
            default_repulsion: self.default_repulsion,
            combine: self.combine,
            cutoff: self.cutoff,
            max_depth: self.max_depth,
            max_bytes: self.max_bytes,
            max_features: self.max_features,
            max_positions: self.max_positions,
            format: self.format,
            zone_types: self.zone_types,
            authorizations: self.authorizations,
            collections: self.collections,
            ..LoadInput::default()
        }
    }

    /// The members `Field.at` reads.
    pub fn at(self) -> AtInput {
        AtInput {
            time: self.time,
            altitude: self.altitude,
            ground: self.ground,
        }
    }

    /// The members `upsert` reads.
    pub fn upsert(self) -> UpsertInput {
        UpsertInput {
            expires: self.expires,
        }
    }

    /// The members `toGeoJSON` reads.
    pub fn export(self) -> ExportInput {
        ExportInput {
            encoding: self.encoding,
        }
    }

    /// The members the renders read.
    pub fn render(self) -> RenderInput {
        RenderInput {
            size: self.size,
            ramp: self.ramp,
        }
    }

    /// The members `checkRoute` reads.
    pub fn check(self) -> CheckInput {
        CheckInput {
            limit: self.limit,
            lambda: self.lambda,
            tolerance: self.tolerance,
            time: self.time,
            departure: self.departure,
            speed: self.speed,
            altitude: self.altitude,
            ground: self.ground,
            profile: self.profile,
            climb: self.climb,
        }
    }

    /// The members `planRoute` reads.
    pub fn plan(self) -> PlanInput {
        PlanInput {
            limit: self.limit,
            lambda: self.lambda,
            resolution: self.resolution,
            margin: self.margin,
            max_cells: self.max_cells,
            time: self.time,
            departure: self.departure,
            speed: self.speed,
            altitude: self.altitude,
            ground: self.ground,
            space_time: self.space_time,
            wait: self.wait,
            // Read by the load's matrix reader (the binding's `repulsion_of`).
            repulsion: None,
            layers: self.layers,
            climb: self.climb,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::{AT_OPTIONS, UPSERT_OPTIONS};
    use crate::raster::RENDER_OPTIONS;
    use crate::route::{CHECK_OPTIONS, PLAN_OPTIONS};
    use crate::{EXPORT_OPTIONS, LOAD_OPTIONS};

    /// Every name of every call's list is a member (a value of no option's type is refused);
    /// `onProgress` (a function, taken out first) is none, nor are the load options read entry
    /// by entry.
    #[test]
    fn every_name_is_a_member_and_each_call_gets_its_own() {
        let refused = |name: &str| serde_json::json!({ name: [[[]]] });
        let lists = [
            CHECK_OPTIONS,
            PLAN_OPTIONS,
            AT_OPTIONS,
            UPSERT_OPTIONS,
            EXPORT_OPTIONS,
            RENDER_OPTIONS,
            LOAD_OPTIONS,
        ];
        let no_members = [
            "onProgress",
            "collectionRepulsion",
            "zoneRepulsion",
            "timeZones",
            "repulsion", // read by the load's matrix reader (the binding's `repulsion_of`)
        ];
        for name in lists.iter().flat_map(|l| l.iter()) {
            let read = serde_json::from_value::<CallOptionsInput>(refused(name));
            assert_eq!(read.is_err(), !no_members.contains(name), "{name}");
        }
        let all = serde_json::json!({
            "limit": 0.5, "lambda": 2, "tolerance": 1e-3, "resolution": 10, "margin": 0.1,
            "maxCells": 1e4, "time": 1000, "departure": "2024-01-01T00:00:00Z", "speed": 10,
            "altitude": 50, "ground": 400, "profile": 8, "spaceTime": true, "wait": {"max": 60},
            "expires": "2024-01-02T00:00:00Z", "encoding": "geojson", "size": 512,
            "ramp": [[0, [0, 0, 0, 0]], [1, [255, 0, 0, 255]]],
            "coordinates": "planar", "defaultRepulsion": [[2, 0], [0, 3]], "combine": "union",
            "cutoff": 1e-6, "maxDepth": 4, "maxBytes": 1000, "maxFeatures": 20,
            "maxPositions": 300, "format": "ed318", "zoneTypes": ["PROHIBITED"],
            "authorizations": ["Z1"], "collections": ["HOSPITALS"],
            "collectionRepulsion": {"HOSPITALS": [[1, 0], [0, 1]]},
        });
        let one: CallOptionsInput = serde_json::from_value(all.clone()).unwrap();
        assert_eq!(
            one.clone().check(),
            serde_json::from_value(all.clone()).unwrap()
        );
        assert_eq!(
            one.clone().plan(),
            serde_json::from_value(all.clone()).unwrap()
        );
        assert_eq!(
            one.clone().at(),
            serde_json::from_value(all.clone()).unwrap()
        );
        assert_eq!(
            one.clone().upsert(),
            serde_json::from_value(all.clone()).unwrap()
        );
        assert_eq!(
            one.clone().export(),
            serde_json::from_value(all.clone()).unwrap()
        );
        assert_eq!(
            one.clone().render(),
            serde_json::from_value(all.clone()).unwrap()
        );
        // LoadInput's own reader skips the members read entry by entry, as `load` leaves them.
        assert_eq!(one.load(), serde_json::from_value(all).unwrap());
    }

    /// Each member of the reader's list is read (a value of no option's type is refused), at
    /// most 32 of them; a member twice is an error, as in derived readers; an unknown name is
    /// skipped (the binding refuses it before).
    #[test]
    fn the_reader_reads_every_member_once() {
        assert!(MEMBERS.len() <= 32);
        for &name in MEMBERS {
            let read =
                serde_json::from_value::<CallOptionsInput>(serde_json::json!({ name: [[[]]] }));
            assert!(read.is_err(), "{name}");
        }
        let text = r#"{"limit": 0.5, "limit": 0.6}"#;
        let twice = serde_json::from_str::<CallOptionsInput>(text).unwrap_err();
        let derived = serde_json::from_str::<CheckInput>(text).unwrap_err();
        assert_eq!(twice.to_string(), derived.to_string());
        assert!(twice.to_string().starts_with("duplicate field `limit`"));
        let o: CallOptionsInput =
            serde_json::from_str(r#"{"other": {"a": [1]}, "size": 256, "wait": null}"#).unwrap();
        assert_eq!(
            o,
            CallOptionsInput {
                size: Some(256),
                ..CallOptionsInput::default()
            }
        );
    }
}
