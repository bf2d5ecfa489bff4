//! One reader for the options of every call: the members of all their inputs in one struct,
//! so that the wasm holds one copy of serde's derived reader instead of one per input. Each
//! call's own list of names refuses the members it does not take before the read, and the
//! struct hands each call its own input.

use crate::options::{AtInput, Instant, UpsertInput};
use crate::raster::{RampSpec, RenderInput};
use crate::route::{CheckInput, ClimbInput, LayerInput, PlanInput, WaitInput};
use crate::ExportInput;

/// Every member of the inputs of `Field.at`, `upsert`, `toGeoJSON`, the renders, `checkRoute`
/// and `planRoute` (so of `fileFlight`'s and `conflicts`' options too; the load's options have
/// their own reader).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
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
}

impl CallOptionsInput {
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
    use crate::EXPORT_OPTIONS;

    /// Every name of every call's list is a member (a value of no option's type is refused);
    /// `onProgress` (a function, taken out first) is none.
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
        ];
        for name in lists.iter().flat_map(|l| l.iter()) {
            let read = serde_json::from_value::<CallOptionsInput>(refused(name));
            assert_eq!(read.is_err(), *name != "onProgress", "{name}");
        }
        let all = serde_json::json!({
            "limit": 0.5, "lambda": 2, "tolerance": 1e-3, "resolution": 10, "margin": 0.1,
            "maxCells": 1e4, "time": 1000, "departure": "2024-01-01T00:00:00Z", "speed": 10,
            "altitude": 50, "ground": 400, "profile": 8, "spaceTime": true, "wait": {"max": 60},
            "expires": "2024-01-02T00:00:00Z", "encoding": "geojson", "size": 512,
            "ramp": [[0, [0, 0, 0, 0]], [1, [255, 0, 0, 255]]],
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
        assert_eq!(one.render(), serde_json::from_value(all).unwrap());
    }
}
