//! The options of route checks and plans as callers give them (format §5, §6, §7): names,
//! defaults, checks, and `time` / `departure` + `speed` combined into a [`When`].

use super::along::profile_samples;
use super::layers::{layers_of, ClimbInput, LayerInput, Layers};
use super::{CheckOptions, PlanOptions, RouteError, SpaceTime, Timing, Wait, When};
use crate::altitude::Height;
use crate::field::Metric;
use crate::options::{height_of, required, seconds_of, two_numbers, Instant, OptionError};

/// The option names of `checkRoute`.
pub const CHECK_OPTIONS: &[&str] = &[
    "limit",
    "lambda",
    "tolerance",
    "time",
    "departure",
    "speed",
    "altitude",
    "ground",
    "profile",
    "climb",
];

/// The option names of `planRoute` (`onProgress` is a function, which the caller takes out
/// before the rest is read).
pub const PLAN_OPTIONS: &[&str] = &[
    "limit",
    "lambda",
    "resolution",
    "margin",
    "maxCells",
    "onProgress",
    "time",
    "departure",
    "speed",
    "altitude",
    "ground",
    "spaceTime",
    "wait",
    "repulsion",
    "layers",
    "climb",
];

/// The options of `checkRoute`, as callers give them.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct CheckInput {
    pub limit: Option<f64>,
    pub lambda: Option<f64>,
    pub tolerance: Option<f64>,
    pub time: Option<Instant>,
    pub departure: Option<Instant>,
    pub speed: Option<f64>,
    pub altitude: Option<f64>,
    /// The ground's metres above mean sea level (format §7.2; only with `altitude`).
    pub ground: Option<f64>,
    /// Samples of the route's profile (none: no profile).
    pub profile: Option<f64>,
    /// A 3-D route's climb rate (`cost` is planRoute's).
    pub climb: Option<ClimbInput>,
}

/// A check asked for: its options, when and at what altitude it is flown, and the profile.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckRequest {
    pub options: CheckOptions,
    pub when: When,
    pub altitude: Option<Height>,
    pub profile: Option<usize>,
    /// For a 3-D route: the ground's height (given without `altitude`) and the climb rate
    /// (m/s; ∞ when none).
    pub ground: Option<f64>,
    pub climb_rate: f64,
}

impl CheckInput {
    /// Defaults applied, every option checked.
    pub fn resolve(&self) -> Result<CheckRequest, RouteError> {
        let d = CheckOptions::default();
        let options = CheckOptions {
            limit: self.limit.unwrap_or(d.limit),
            lambda: self.lambda.unwrap_or(d.lambda),
            rel_tol: self.tolerance.unwrap_or(d.rel_tol),
        };
        let when = when_of(&self.time, &self.departure, self.speed, "checkRoute")?;
        options.validate()?;
        // `ground` alone is a 3-D route's (the binding refuses it with a 2-D one).
        let altitude = height_of(self.altitude.or(self.ground.and(Some(0.0))), self.ground)?
            .filter(|_| self.altitude.is_some());
        super::validate_when(when, altitude)?;
        let profile = self.profile.map(profile_samples).transpose()?;
        let climb = self.climb.unwrap_or_default();
        if climb.cost.is_some() {
            return Err(RouteError::BadOption(
                "checkRoute reads climb.rate only (climb.cost is planRoute's)".into(),
            ));
        }
        Ok(CheckRequest {
            options,
            when,
            altitude,
            profile,
            ground: self.ground,
            climb_rate: climb.rate()?,
        })
    }
}

/// The options of `planRoute`, as callers give them (`onProgress` apart).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PlanInput {
    pub limit: Option<f64>,
    pub lambda: Option<f64>,
    pub resolution: Option<f64>,
    pub margin: Option<f64>,
    pub max_cells: Option<f64>,
    pub time: Option<Instant>,
    pub departure: Option<Instant>,
    pub speed: Option<f64>,
    pub altitude: Option<f64>,
    /// The ground's metres above mean sea level (format §7.2; only with `altitude`).
    pub ground: Option<f64>,
    /// Plan in space and time (format §5.5; default: when `wait` is given).
    pub space_time: Option<bool>,
    pub wait: Option<WaitInput>,
    /// With `spaceTime`: the repulsion the flight will be filed with (none: the load's
    /// `defaultRepulsion`).
    pub repulsion: Option<[[f64; 2]; 2]>,
    /// Altitude bands to plan across, and climbing between them (format §5.5).
    pub layers: Option<Vec<LayerInput>>,
    pub climb: Option<ClimbInput>,
}

/// `wait` of `planRoute`: the longest hover (seconds) and its cost per second (default 0).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaitInput {
    pub max: f64,
    pub cost_per_second: Option<f64>,
}

impl<'de> serde::Deserialize<'de> for WaitInput {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let [max, cost_per_second] = two_numbers(d, "WaitInput", &["max", "costPerSecond"])?;
        Ok(WaitInput {
            max: required(max, "max")?,
            cost_per_second,
        })
    }
}

/// A plan asked for: its options (no progress callback yet), when and at what altitude, and
/// whether in space and time (with how it may hover and will be filed).
#[derive(Debug)]
pub struct PlanRequest<'a> {
    pub options: PlanOptions<'a>,
    pub when: When,
    pub altitude: Option<Height>,
    pub space_time: Option<SpaceTime>,
    /// Bands to plan across (then `ground` is in `ground`, `altitude` is none).
    pub layers: Option<Layers>,
    pub ground: Option<f64>,
}

impl PlanInput {
    /// Defaults applied, every option checked.
    pub fn resolve<'a>(&self) -> Result<PlanRequest<'a>, RouteError> {
        let d = PlanOptions::default();
        let max_cells = match self.max_cells {
            Some(m) if !(m >= 1.0 && m.is_finite() && m.fract() == 0.0) => {
                return Err(OptionError::MaxCells(m).into())
            }
            Some(m) => m as usize,
            None => d.max_cells,
        };
        let options = PlanOptions {
            limit: self.limit.unwrap_or(d.limit),
            lambda: self.lambda.unwrap_or(d.lambda),
            resolution: self.resolution,
            margin: self.margin,
            max_cells,
            ..d
        };
        let when = when_of(&self.time, &self.departure, self.speed, "planRoute")?;
        options.validate()?;
        // With layers, `ground` goes alone.
        let alone = self.layers.is_some() && self.altitude.is_none();
        let altitude = height_of(self.altitude.or(self.ground.filter(|_| alone)), self.ground)?
            .filter(|_| self.altitude.is_some());
        super::validate_when(when, altitude)?;
        let wait = self.wait.as_ref().map(|w| Wait {
            max: w.max,
            cost_per_second: w.cost_per_second.unwrap_or(0.0),
        });
        let repulsion = metric_of(self.repulsion)?;
        let space_time = match (self.space_time.unwrap_or(wait.is_some()), when) {
            (false, _) if wait.is_some() || repulsion.is_some() => {
                return Err(RouteError::BadOption(
                    "wait and repulsion need spaceTime (hovers and filed flights are planned in space and time)".into(),
                ))
            }
            (false, _) => None,
            (true, When::Flown(_)) => Some(SpaceTime {
                wait: wait.unwrap_or_default(),
                repulsion,
            }),
            (true, _) => {
                return Err(RouteError::BadOption(
                    "spaceTime and wait need departure and speed (a flight)".into(),
                ))
            }
        };
        if let Some(st) = space_time {
            super::flight::validate_wait(st.wait)?;
        }
        let layers = layers_of(&self.layers, &self.climb)?;
        if layers.is_some() && (altitude.is_some() || space_time.is_some()) {
            return Err(RouteError::BadOption(
                "layers plan across their bands: give them without altitude and spaceTime".into(),
            ));
        }
        Ok(PlanRequest {
            options,
            when,
            altitude,
            space_time,
            layers,
            ground: self.ground,
        })
    }
}

/// A `repulsion` option's matrix, checked (format §1.4).
pub(crate) fn metric_of(a: Option<[[f64; 2]; 2]>) -> Result<Option<Metric>, OptionError> {
    a.map(|a| Metric::new(a).map_err(|m| OptionError::invalid("repulsion", m)))
        .transpose()
}

/// `time` (one instant), or `departure` and `speed` (a flight), or neither; `call` names the
/// method in errors.
fn when_of(
    time: &Option<Instant>,
    departure: &Option<Instant>,
    speed: Option<f64>,
    call: &'static str,
) -> Result<When, OptionError> {
    Ok(match (departure, speed, time) {
        (Some(_), _, Some(_)) => return Err(OptionError::TimeAndFlight { call }),
        (Some(d), Some(speed), None) => When::Flown(Timing {
            departure: d.seconds("departure")?,
            speed,
        }),
        (Some(_), None, None) => return Err(OptionError::DepartureWithoutSpeed { call }),
        (None, Some(_), _) => return Err(OptionError::SpeedWithoutDeparture { call }),
        (None, None, t) => When::Fixed(seconds_of(t, "time")?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_input_resolves_with_defaults() {
        let r = CheckInput::default().resolve().unwrap();
        assert_eq!(r.options, CheckOptions::default());
        assert_eq!(
            (r.when, r.altitude, r.profile),
            (When::Fixed(None), None, None)
        );
        let flown = CheckInput {
            departure: Some(Instant::Millis(5000.0)),
            speed: Some(10.0),
            profile: Some(50.0),
            ..CheckInput::default()
        };
        let r = flown.resolve().unwrap();
        let timing = Timing {
            departure: 5.0,
            speed: 10.0,
        };
        assert_eq!((r.when, r.profile), (When::Flown(timing), Some(50)));
    }

    #[test]
    fn times_combine_or_are_errors_of_kind_option() {
        let both = CheckInput {
            time: Some(Instant::Millis(0.0)),
            departure: Some(Instant::Millis(0.0)),
            speed: Some(1.0),
            ..CheckInput::default()
        };
        let e = both.resolve().unwrap_err();
        assert_eq!(e.kind(), "option");
        assert_eq!(
            e.to_string(),
            "checkRoute: give time (one instant) or departure and speed (a flight), not both"
        );
        let alone = PlanInput {
            departure: Some(Instant::Millis(0.0)),
            ..PlanInput::default()
        };
        let e = alone.resolve().unwrap_err();
        assert_eq!(
            e.to_string(),
            "planRoute: departure needs speed (metres per second over the ground)"
        );
        let slow = PlanInput {
            departure: Some(Instant::Millis(0.0)),
            speed: Some(0.0),
            ..PlanInput::default()
        };
        assert_eq!(slow.resolve().unwrap_err().kind(), "option");
        let limit = CheckInput {
            limit: Some(2.0),
            ..CheckInput::default()
        };
        assert_eq!(
            limit.resolve().unwrap_err().to_string(),
            "invalid route option: limit must be in (0, 1], found 2"
        );
    }

    #[test]
    fn plan_input_checks_max_cells() {
        let r = PlanInput::default().resolve().unwrap();
        assert_eq!(r.options.max_cells, PlanOptions::default().max_cells);
        let half = PlanInput {
            max_cells: Some(0.5),
            ..PlanInput::default()
        };
        let e = half.resolve().unwrap_err();
        assert_eq!(e.kind(), "option");
        assert_eq!(
            e.to_string(),
            "invalid planRoute option maxCells: expected a positive integer, found 0.5"
        );
    }

    #[test]
    fn space_time_needs_a_flight_and_wait_turns_it_on() {
        let flight = |space_time: Option<bool>, wait: Option<WaitInput>| PlanInput {
            departure: Some(Instant::Millis(0.0)),
            speed: Some(10.0),
            space_time,
            wait,
            ..PlanInput::default()
        };
        assert_eq!(flight(None, None).resolve().unwrap().space_time, None);
        assert_eq!(
            flight(Some(true), None).resolve().unwrap().space_time,
            Some(Wait::default().into())
        );
        let hover = WaitInput {
            max: 30.0,
            cost_per_second: Some(2.0),
        };
        let w = Wait {
            max: 30.0,
            cost_per_second: 2.0,
        };
        assert_eq!(
            flight(None, Some(hover.clone()))
                .resolve()
                .unwrap()
                .space_time,
            Some(w.into())
        );
        let e = flight(Some(false), Some(hover.clone()))
            .resolve()
            .unwrap_err();
        assert_eq!(e.kind(), "option");
        let negative = WaitInput {
            max: -1.0,
            cost_per_second: None,
        };
        assert!(flight(None, Some(negative)).resolve().is_err());
        let instant = PlanInput {
            space_time: Some(true),
            ..PlanInput::default()
        };
        assert_eq!(
            instant.resolve().unwrap_err().to_string(),
            "invalid route option: spaceTime and wait need departure and speed (a flight)"
        );
        // The repulsion the flight will be filed with: a space-time plan's, checked.
        let filed = |space_time: Option<bool>, a: [[f64; 2]; 2]| PlanInput {
            repulsion: Some(a),
            ..flight(space_time, None)
        };
        let a = [[100.0, 0.0], [0.0, 100.0]];
        let st = filed(Some(true), a).resolve().unwrap().space_time.unwrap();
        assert_eq!(st.repulsion, Some(Metric::new(a).unwrap()));
        for (space_time, a, name) in [
            (None, a, "spaceTime"),
            (Some(false), a, "spaceTime"),
            (Some(true), [[1.0, 0.0], [0.0, -1.0]], "repulsion"),
        ] {
            let e = filed(space_time, a).resolve().unwrap_err();
            assert_eq!(e.kind(), "option");
            assert!(e.to_string().contains(name), "{e}");
        }
    }

    /// Every name of the list is a member the input reads (a value of no option's type is
    /// refused), and a name outside it is ignored (the binding refuses it).
    #[test]
    fn every_name_is_a_member() {
        let refused = |name: &str| serde_json::json!({ name: [[[]]] });
        for name in CHECK_OPTIONS {
            assert!(
                serde_json::from_value::<CheckInput>(refused(name)).is_err(),
                "{name}"
            );
        }
        // onProgress is a function, taken out before the rest is read.
        for name in PLAN_OPTIONS.iter().filter(|&&n| n != "onProgress") {
            assert!(
                serde_json::from_value::<PlanInput>(refused(name)).is_err(),
                "{name}"
            );
        }
        assert!(serde_json::from_value::<CheckInput>(refused("other")).is_ok());
        assert!(serde_json::from_value::<PlanInput>(refused("onProgress")).is_ok());
    }
}
