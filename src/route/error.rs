//! Errors of route checks and plans, and the reasons a plan can find no route.

use crate::options::OptionError;
use std::fmt;

/// Why a plan found no compliant route (a value the caller can act on, not a failure).
#[derive(Clone, Debug, PartialEq)]
pub enum NoRoute {
    /// Ω at the start is already at or above the limit.
    StartRestricted { value: f64, limit: f64 },
    /// Ω at the goal is at or above the limit.
    GoalRestricted { value: f64, limit: f64 },
    /// Every path inside the search area meets Ω ≥ limit (the goal is walled off, or the
    /// margin or the resolution is too small to see a way round).
    Enclosed { cells: usize, resolution: f64 },
    /// The best route found still reaches the limit (possible under the union rule only,
    /// whose sum of units can reach it between the grid's centres).
    NotCompliant { max_value: f64, limit: f64 },
    /// Every route found, filed as asked, would conflict with this filed flight (format §8.4:
    /// one of the two in the other's field at the limit).
    Conflict(String),
}

impl fmt::Display for NoRoute {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NoRoute::StartRestricted { value, limit } => write!(
                f,
                "the start is inside a restriction (value {value} is not below the limit {limit})"
            ),
            NoRoute::GoalRestricted { value, limit } => write!(
                f,
                "the goal is inside a restriction (value {value} is not below the limit {limit})"
            ),
            NoRoute::NotCompliant { max_value, limit } => write!(
                f,
                "the best route found reaches {max_value} (limit {limit}) between grid cells; \
                 a finer resolution may find a compliant one"
            ),
            NoRoute::Conflict(id) => write!(
                f,
                "filed as planned, the flight would conflict with filed flight {id:?} (one in \
                 the other's field at the limit); a later departure may find a way"
            ),
            NoRoute::Enclosed { cells, resolution } => write!(
                f,
                "no compliant route within the search area ({cells} cells of {resolution}); \
                 the goal may be walled off — a larger margin or a finer resolution may find one"
            ),
        }
    }
}

/// An error of `check_route` or `plan_route`.
#[derive(Clone, Debug, PartialEq)]
pub enum RouteError {
    /// The route is not a LineString, a Feature holding one or an array of positions.
    NotARoute(String),
    /// A route needs at least two positions.
    TooFewPositions(usize),
    /// Position `index` has a coordinate that is NaN or infinite.
    NotFinite { index: usize },
    /// Position `index` is outside the longitude/latitude range of `lonlat` mode.
    OutOfRange { index: usize, x: f64, y: f64 },
    /// A plane position farther from the origin than `MAX_PLANAR` in some coordinate.
    TooFar { index: usize, x: f64, y: f64 },
    /// An option is invalid (the message names it and the accepted range).
    BadOption(String),
    /// The planning grid would need more cells than allowed.
    TooManyCells { cells: f64, max: usize },
    /// The progress callback asked to stop.
    Cancelled,
    /// No compliant route exists (within the search area).
    NoRoute(NoRoute),
    /// An option cannot be read, is invalid or is combined with one it excludes.
    Options(OptionError),
    /// The text given as `what` (a route, a start or goal position) is not JSON.
    NotJson { what: &'static str, detail: String },
}

impl RouteError {
    /// Option `name` holds `value`, which is not `rule` ("a finite number ≥ 0", …): one writer
    /// of these messages for every numeric option of the route calls.
    #[cold]
    #[inline(never)]
    pub(crate) fn not_a(name: &str, rule: &str, value: f64) -> RouteError {
        RouteError::BadOption(format!(
            "{name} must be {rule}, found {}",
            crate::math::num(value)
        ))
    }

    /// The error's kind (see [`crate::error`]): `"option"`, `"limit"` (`maxCells`), `"json"`,
    /// `"input"` (the route or a position), `"no-route"`, `"not-compliant"` or `"cancelled"`.
    pub fn kind(&self) -> &'static str {
        match self {
            RouteError::NotARoute(_)
            | RouteError::TooFewPositions(_)
            | RouteError::NotFinite { .. }
            | RouteError::OutOfRange { .. }
            | RouteError::TooFar { .. } => "input",
            RouteError::BadOption(_) | RouteError::Options(_) => "option",
            RouteError::TooManyCells { .. } => "limit",
            RouteError::Cancelled => "cancelled",
            RouteError::NoRoute(NoRoute::NotCompliant { .. }) => "not-compliant",
            RouteError::NoRoute(_) => "no-route",
            RouteError::NotJson { .. } => "json",
        }
    }
}

impl From<OptionError> for RouteError {
    fn from(e: OptionError) -> RouteError {
        RouteError::Options(e)
    }
}

use crate::math::num;

impl fmt::Display for RouteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RouteError::NotARoute(m) => write!(
                f,
                "expected a GeoJSON LineString, a Feature holding one or an array of \
                 positions: {m}"
            ),
            RouteError::TooFewPositions(n) => {
                write!(f, "a route needs at least 2 positions, found {n}")
            }
            RouteError::NotFinite { index } => {
                write!(
                    f,
                    "position {index} has a coordinate that is not a finite number"
                )
            }
            RouteError::TooFar { index, x, y } => write!(
                f,
                "position {index} [{}, {}]: plane coordinates are at most {} in magnitude",
                num(*x),
                num(*y),
                num(crate::geo::MAX_PLANAR)
            ),
            RouteError::OutOfRange { index, x, y } => write!(
                f,
                "position {index} [{}, {}] is not a longitude in [-180, 180] and a latitude in \
                 [-{m}, {m}]; for plane coordinates load the field with coordinates: \"planar\"",
                num(*x),
                num(*y),
                m = num(crate::geo::MAX_LATITUDE)
            ),
            RouteError::BadOption(m) => write!(f, "invalid route option: {m}"),
            RouteError::TooManyCells { cells, max } => write!(
                f,
                "the planning grid would have {} cells, more than maxCells = {max}; \
                 use a coarser resolution, a smaller margin or a larger maxCells",
                num(cells.round())
            ),
            RouteError::Cancelled => write!(f, "route planning was cancelled"),
            RouteError::NoRoute(r) => write!(f, "no route: {r}"),
            RouteError::Options(e) => e.fmt(f),
            RouteError::NotJson { what, detail } => write!(f, "{what} is not JSON: {detail}"),
        }
    }
}

impl std::error::Error for RouteError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_error_has_its_kind() {
        let no_route = |r| RouteError::NoRoute(r).kind();
        let cases = [
            (RouteError::NotARoute("x".into()).kind(), "input"),
            (RouteError::TooFewPositions(1).kind(), "input"),
            (RouteError::NotFinite { index: 0 }.kind(), "input"),
            (
                RouteError::OutOfRange {
                    index: 0,
                    x: 0.0,
                    y: 91.0,
                }
                .kind(),
                "input",
            ),
            (
                RouteError::TooFar {
                    index: 0,
                    x: 1e300,
                    y: 0.0,
                }
                .kind(),
                "input",
            ),
            (RouteError::BadOption("limit".into()).kind(), "option"),
            (
                RouteError::Options(OptionError::NotAFunction).kind(),
                "option",
            ),
            (
                RouteError::TooManyCells {
                    cells: 1e9,
                    max: 10,
                }
                .kind(),
                "limit",
            ),
            (RouteError::Cancelled.kind(), "cancelled"),
            (
                RouteError::NotJson {
                    what: "a route",
                    detail: "EOF".into(),
                }
                .kind(),
                "json",
            ),
            (
                no_route(NoRoute::StartRestricted {
                    value: 1.0,
                    limit: 1.0,
                }),
                "no-route",
            ),
            (
                no_route(NoRoute::GoalRestricted {
                    value: 1.0,
                    limit: 1.0,
                }),
                "no-route",
            ),
            (
                no_route(NoRoute::Enclosed {
                    cells: 4,
                    resolution: 1.0,
                }),
                "no-route",
            ),
            (
                no_route(NoRoute::NotCompliant {
                    max_value: 1.0,
                    limit: 0.5,
                }),
                "not-compliant",
            ),
        ];
        for (got, want) in cases {
            assert_eq!(got, want);
        }
    }

    #[test]
    fn wrapped_errors_keep_their_messages() {
        let e = RouteError::from(OptionError::SpeedWithoutDeparture { call: "checkRoute" });
        assert_eq!(e.to_string(), "checkRoute: speed needs departure");
        let e = RouteError::NotJson {
            what: "a route",
            detail: "EOF while parsing".into(),
        };
        assert_eq!(e.to_string(), "a route is not JSON: EOF while parsing");
    }
}
