//! What the option readers of every call share (format §6): the option error, times as callers
//! give them, and the options of `at` (an instant and an operating altitude, format §7).
//!
//! Each call's options are a struct that deserialises from the names JavaScript uses
//! (camelCase, every member optional) and resolves — defaults applied, values checked, members
//! combined — into what the core function takes: [`AtInput`] here, `LoadInput`
//! (`rgeojson/options.rs`), `RenderInput` (`raster/options.rs`), `CheckInput` and `PlanInput`
//! (`route/options.rs`). Each has one list of its option names, which the binding checks keys
//! against (serde reads only the members it knows, so a misspelt option would pass silently).

use crate::altitude::Height;
use crate::math::num;
use std::fmt;

/// An option that cannot be used: unknown, of the wrong type, out of range, or in a
/// combination that means nothing. Its [`OptionError::kind`] is `"option"`.
#[derive(Clone, Debug, PartialEq)]
pub enum OptionError {
    /// `key` is not an option of `call`, whose options are `expected`.
    Unknown {
        call: &'static str,
        key: String,
        expected: &'static [&'static str],
    },
    /// The options of `call` cannot be read as such (a member of the wrong type); `detail` is
    /// the reader's message.
    Unreadable { call: &'static str, detail: String },
    /// Option `name` has a value it cannot take; `reason` says what was expected.
    Invalid { name: String, reason: String },
    /// `time` and `departure` both given to `call`.
    TimeAndFlight { call: &'static str },
    /// `departure` without `speed`.
    DepartureWithoutSpeed { call: &'static str },
    /// `speed` without `departure`.
    SpeedWithoutDeparture { call: &'static str },
    /// `planRoute`'s `maxCells` is not a positive integer.
    MaxCells(f64),
    /// `planRoute`'s `onProgress` is not a function.
    NotAFunction,
}

impl OptionError {
    /// `"option"`; see [`crate::error`] for the list of kinds.
    pub fn kind(&self) -> &'static str {
        "option"
    }

    /// [`OptionError::Invalid`].
    pub fn invalid(name: impl Into<String>, reason: impl fmt::Display) -> OptionError {
        OptionError::Invalid {
            name: name.into(),
            reason: reason.to_string(),
        }
    }
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptionError::Unknown {
                call,
                key,
                expected,
            } => write!(
                f,
                "unknown {call} option \"{key}\"; expected one of {}",
                expected.join(", ")
            ),
            OptionError::Unreadable { call, detail } => {
                write!(f, "invalid {call} options: {detail}")
            }
            OptionError::Invalid { name, reason } => write!(f, "invalid option {name}: {reason}"),
            OptionError::TimeAndFlight { call } => write!(
                f,
                "{call}: give time (one instant) or departure and speed (a flight), not both"
            ),
            OptionError::DepartureWithoutSpeed { call } => write!(
                f,
                "{call}: departure needs speed (metres per second over the ground)"
            ),
            OptionError::SpeedWithoutDeparture { call } => {
                write!(f, "{call}: speed needs departure")
            }
            OptionError::MaxCells(m) => write!(
                f,
                "invalid planRoute option maxCells: expected a positive integer, found {}",
                num(*m)
            ),
            OptionError::NotAFunction => {
                write!(
                    f,
                    "invalid planRoute option onProgress: expected a function"
                )
            }
        }
    }
}

impl std::error::Error for OptionError {}

/// A name that is none of the accepted ones (`FromStr` of `CoordMode`, `Combine`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    pub name: String,
    /// The accepted names, as a message lists them.
    pub expected: &'static str,
}

impl UnknownName {
    pub(crate) fn new(name: &str, expected: &'static str) -> UnknownName {
        UnknownName {
            name: name.to_string(),
            expected,
        }
    }
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "\"{}\"; expected {}", self.name, self.expected)
    }
}

impl std::error::Error for UnknownName {}

/// A time as callers give it: an RFC 3339 string, or milliseconds since the epoch
/// (`Date.now()`, `date.getTime()`).
#[derive(Clone, Debug, PartialEq)]
pub enum Instant {
    Millis(f64),
    Text(String),
}

/// Read by a visitor (a number or a string), not as an untagged enum: that would buffer the
/// value first and bring serde's buffering code into the wasm.
impl<'de> serde::Deserialize<'de> for Instant {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(InstantVisitor)
    }
}

struct InstantVisitor;

impl serde::de::Visitor<'_> for InstantVisitor {
    type Value = Instant;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("milliseconds since 1970 or an RFC 3339 string")
    }

    fn visit_f64<E>(self, ms: f64) -> Result<Instant, E> {
        Ok(Instant::Millis(ms))
    }

    fn visit_i64<E>(self, ms: i64) -> Result<Instant, E> {
        Ok(Instant::Millis(ms as f64))
    }

    fn visit_u64<E>(self, ms: u64) -> Result<Instant, E> {
        Ok(Instant::Millis(ms as f64))
    }

    fn visit_str<E>(self, s: &str) -> Result<Instant, E> {
        Ok(Instant::Text(s.to_string()))
    }

    fn visit_string<E>(self, s: String) -> Result<Instant, E> {
        Ok(Instant::Text(s))
    }
}

impl Instant {
    /// Seconds since the epoch; `name` names the option in errors.
    pub fn seconds(&self, name: &str) -> Result<f64, OptionError> {
        match self {
            Instant::Millis(ms) if ms.is_finite() => Ok(ms / 1000.0),
            Instant::Millis(ms) => Err(OptionError::invalid(
                name,
                format!(
                    "{} is not a time (milliseconds since 1970 or an RFC 3339 string)",
                    num(*ms)
                ),
            )),
            Instant::Text(s) => {
                crate::time::parse_rfc3339(s).map_err(|e| OptionError::invalid(name, e))
            }
        }
    }
}

/// An option that is an object of two numbers — `wait: { max, costPerSecond }`, `climb: { rate,
/// cost }`, each band `{ lower, upper }` of `layers` — read by one visitor for all of them, as
/// derived code reads a struct of two `Option<f64>` (unknown members skipped, a member twice an
/// error, `null` as absent); the caller says which it requires. A derived reader each held its
/// own copy of the member loop and its errors (~0.8 KB of wasm apiece).
pub(crate) fn two_numbers<'de, D: serde::Deserializer<'de>>(
    d: D,
    name: &'static str,
    members: &'static [&'static str; 2],
) -> Result<[Option<f64>; 2], D::Error> {
    d.deserialize_struct(name, members, TwoNumbers { name, members })
}

/// The visitor of [`two_numbers`].
struct TwoNumbers {
    name: &'static str,
    members: &'static [&'static str; 2],
}

impl<'de> serde::de::Visitor<'de> for TwoNumbers {
    type Value = [Option<f64>; 2];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "struct {}", self.name)
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut out = [None, None];
        let mut read = [false, false];
        while let Some(key) = map.next_key::<String>()? {
            let i = self.members.iter().position(|m| *m == key);
            match i.and_then(|i| Some((read.get_mut(i)?, out.get_mut(i)?, self.members.get(i)?))) {
                Some((true, _, m)) => return Err(serde::de::Error::duplicate_field(m)),
                Some((seen, value, _)) => {
                    *seen = true;
                    *value = map.next_value()?;
                }
                None => {
                    map.next_value::<serde::de::IgnoredAny>()?;
                }
            }
        }
        Ok(out)
    }
}

/// A member [`two_numbers`] requires.
pub(crate) fn required<E: serde::de::Error>(v: Option<f64>, name: &'static str) -> Result<f64, E> {
    v.ok_or_else(|| E::missing_field(name))
}

/// An optional instant in seconds.
pub(crate) fn seconds_of(t: &Option<Instant>, name: &str) -> Result<Option<f64>, OptionError> {
    t.as_ref().map(|t| t.seconds(name)).transpose()
}

/// The option names of `Field.at`.
pub const AT_OPTIONS: &[&str] = &["time", "altitude", "ground"];

/// The options of `Field.at`: the instant, the operating altitude (metres above ground) and the
/// ground's height there (metres above mean sea level, for AMSL bands, format §7.2); neither
/// time nor altitude given: every time, every altitude.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct AtInput {
    pub time: Option<Instant>,
    pub altitude: Option<f64>,
    pub ground: Option<f64>,
}

impl AtInput {
    /// `(time in seconds, height)`, checked.
    pub fn resolve(&self) -> Result<(Option<f64>, Option<Height>), OptionError> {
        let t = seconds_of(&self.time, "time")?;
        Ok((t, height_of(self.altitude, self.ground)?))
    }
}

/// `altitude` (metres above ground) and `ground` (metres above mean sea level) as a height,
/// checked: both finite, and `ground` only with `altitude`.
pub fn height_of(
    altitude: Option<f64>,
    ground: Option<f64>,
) -> Result<Option<Height>, OptionError> {
    if let Some(a) = altitude.filter(|a| !a.is_finite()) {
        return Err(OptionError::invalid(
            "altitude",
            format!("expected metres above ground, found {}", num(a)),
        ));
    }
    if let Some(g) = ground.filter(|g| !g.is_finite()) {
        return Err(OptionError::invalid(
            "ground",
            format!("expected metres above mean sea level, found {}", num(g)),
        ));
    }
    match (altitude, ground) {
        (None, Some(_)) => Err(OptionError::invalid(
            "ground",
            "ground (the ground's metres above mean sea level) needs altitude",
        )),
        (a, g) => Ok(a.map(|above_ground| Height {
            above_ground,
            ground: g,
        })),
    }
}

/// The option names of `Field.upsert`.
pub const UPSERT_OPTIONS: &[&str] = &["expires"];

/// The options of `Field.upsert`: when the temporary units end (none: never).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct UpsertInput {
    pub expires: Option<Instant>,
}

impl UpsertInput {
    /// The expiry in seconds since the epoch.
    pub fn resolve(&self) -> Result<Option<f64>, OptionError> {
        seconds_of(&self.expires, "expires")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two-number reader reads as a derived struct of two `Option<f64>` would: members in
    /// any order, unknown ones skipped, `null` as absent, a member twice an error; the caller's
    /// required member missing is an error naming it.
    #[test]
    fn two_number_objects_read_as_derived_structs() {
        use crate::route::{ClimbInput, LayerInput, WaitInput};
        let read = |text: &str| serde_json::from_str::<WaitInput>(text);
        assert_eq!(
            read(r#"{"costPerSecond": 2, "other": [1], "max": 5}"#).unwrap(),
            WaitInput {
                max: 5.0,
                cost_per_second: Some(2.0)
            }
        );
        assert_eq!(
            read(r#"{"max": 5, "costPerSecond": null}"#)
                .unwrap()
                .cost_per_second,
            None
        );
        let twice = read(r#"{"max": 5, "max": 6}"#).unwrap_err().to_string();
        assert!(twice.starts_with("duplicate field `max`"), "{twice}");
        let missing = read(r#"{"costPerSecond": 1}"#).unwrap_err().to_string();
        assert!(missing.starts_with("missing field `max`"), "{missing}");
        assert!(read("[5, 1]").is_err());
        let band = serde_json::from_str::<LayerInput>(r#"{"upper": 60, "lower": 0}"#).unwrap();
        assert_eq!((band.lower, band.upper), (0.0, 60.0));
        let no_upper = serde_json::from_str::<LayerInput>(r#"{"lower": 0}"#).unwrap_err();
        assert!(no_upper.to_string().starts_with("missing field `upper`"));
        let climb = serde_json::from_str::<ClimbInput>("{}").unwrap();
        assert_eq!(climb, ClimbInput::default());
    }

    #[test]
    fn instants_read_as_seconds() {
        assert_eq!(Instant::Millis(1500.0).seconds("time"), Ok(1.5));
        let t = Instant::Text("1970-01-01T00:01:00Z".into()).seconds("time");
        assert_eq!(t, Ok(60.0));
        let e = Instant::Millis(f64::NAN).seconds("expires").unwrap_err();
        assert_eq!(e.kind(), "option");
        assert!(
            e.to_string()
                .starts_with("invalid option expires: NaN is not a time"),
            "{e}"
        );
        let e = Instant::Text("noon".into()).seconds("time").unwrap_err();
        assert!(e.to_string().starts_with("invalid option time: "), "{e}");
    }

    #[test]
    fn at_options_resolve() {
        let o = AtInput {
            time: Some(Instant::Millis(2000.0)),
            altitude: Some(30.0),
            ground: None,
        };
        assert_eq!(
            o.resolve(),
            Ok((Some(2.0), Some(Height::above_ground(30.0))))
        );
        let hill = AtInput {
            altitude: Some(30.0),
            ground: Some(420.0),
            ..AtInput::default()
        };
        let h = Height {
            above_ground: 30.0,
            ground: Some(420.0),
        };
        assert_eq!(hill.resolve(), Ok((None, Some(h))));
        let alone = AtInput {
            ground: Some(420.0),
            ..AtInput::default()
        };
        assert!(alone
            .resolve()
            .unwrap_err()
            .to_string()
            .contains("needs altitude"));
        assert_eq!(AtInput::default().resolve(), Ok((None, None)));
        let high = AtInput {
            altitude: Some(f64::INFINITY),
            ..AtInput::default()
        };
        assert_eq!(
            high.resolve().unwrap_err().to_string(),
            "invalid option altitude: expected metres above ground, found inf"
        );
    }

    /// Every name of the list is a member the input reads (a value of no option's type is
    /// refused), and a name outside it is ignored (the binding refuses it).
    #[test]
    fn every_name_is_a_member() {
        let refused = |name: &str| serde_json::json!({ name: [[[]]] });
        for name in AT_OPTIONS {
            assert!(
                serde_json::from_value::<AtInput>(refused(name)).is_err(),
                "{name}"
            );
        }
        for name in UPSERT_OPTIONS {
            assert!(
                serde_json::from_value::<UpsertInput>(refused(name)).is_err(),
                "{name}"
            );
        }
        assert!(serde_json::from_value::<AtInput>(refused("when")).is_ok());
    }
}
