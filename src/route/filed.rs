//! Filed flights (format §8.4): a route flown from a departure at a ground speed becomes a
//! predicted track — one point unit per vertex, each active around the instant the drone is
//! there — held under an id like any temporary unit ([`Field::remove`] cancels it).
//!
//! The times come from the route's lengths as a flown check measures them (`seg_length`: each
//! segment in the east–north frame at its midpoint, metres in `lonlat`), positions on a
//! segment linear in input coordinates. The route is cut so that consecutive vertices are no
//! farther apart than the smaller half-axis of the repulsion's `q = 1` box (`√A11`, `√A22`):
//! between two vertex times the field holds the drone at the nearer vertex, never farther than
//! half that from where it is. A hover (a space-time plan's `waits`) holds the drone at its
//! vertex: the vertex comes twice, when the hover starts and when it ends.

use super::check::validate_positions;
use super::conflicts::{conflict, Held};
use super::segment::seg_length;
use super::{flight_ends, validate_when, Hover, NoRoute, RouteError, Timing, When};
use crate::error::Issue;
use crate::field::{Field, LiveReader, Metric, Touched};
use crate::options::{Instant, OptionError};
use crate::rgeojson::{filed_track, point_part};
use glam::DVec2;
use std::fmt;

/// The option names of `fileFlight`.
pub const FILE_OPTIONS: &[&str] = &["departure", "speed", "repulsion"];

/// The options of `fileFlight`, as callers give them.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct FileInput {
    pub departure: Option<Instant>,
    pub speed: Option<f64>,
    /// The track's repulsion matrix (none: the load's `defaultRepulsion`).
    pub repulsion: Option<[[f64; 2]; 2]>,
}

/// A flight to file: when it leaves, how fast it flies, its repulsion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FileRequest {
    pub timing: Timing,
    pub metric: Option<Metric>,
}

impl FileInput {
    /// Every option checked: `departure` and `speed` are required.
    pub fn resolve(&self) -> Result<FileRequest, RouteError> {
        const CALL: &str = "fileFlight";
        let timing = match (&self.departure, self.speed) {
            (Some(d), Some(speed)) => Timing {
                departure: d.seconds("departure")?,
                speed,
            },
            (Some(_), None) => return Err(OptionError::DepartureWithoutSpeed { call: CALL }.into()),
            (None, Some(_)) => return Err(OptionError::SpeedWithoutDeparture { call: CALL }.into()),
            (None, None) => {
                return Err(OptionError::invalid(
                    "departure",
                    "fileFlight needs a departure time and a speed",
                )
                .into())
            }
        };
        validate_when(When::Flown(timing), None)?;
        let metric = super::options::metric_of(self.repulsion)?;
        Ok(FileRequest { timing, metric })
    }
}

/// An error of `fileFlight`: the route or an option ([`RouteError`]), or a field that takes
/// no temporary units ([`Issue`]).
#[derive(Clone, Debug, PartialEq)]
pub enum FlightError {
    Route(RouteError),
    Field(Issue),
}

impl FlightError {
    /// The kind of the error inside (see [`crate::error`]).
    pub fn kind(&self) -> &'static str {
        match self {
            FlightError::Route(e) => e.kind(),
            FlightError::Field(e) => e.kind(),
        }
    }
}

impl fmt::Display for FlightError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FlightError::Route(e) => e.fmt(f),
            FlightError::Field(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for FlightError {}

impl From<RouteError> for FlightError {
    fn from(e: RouteError) -> FlightError {
        FlightError::Route(e)
    }
}

impl Field {
    /// Files flight `id` along `route` (input coordinates) as `req` flies it: its predicted
    /// track replaces what `id` held (an upsert); returns where the field changed.
    pub fn file_flight(
        &mut self,
        id: &str,
        route: &[DVec2],
        req: &FileRequest,
    ) -> Result<Touched, FlightError> {
        self.file_flight_hovering(id, route, &[], req)
    }

    /// [`Field::file_flight`] of a flight that hovers: at each hover's vertex (not the last)
    /// the drone stays for its seconds, as a space-time plan's `waits` say (format §5.5).
    pub fn file_flight_hovering(
        &mut self,
        id: &str,
        route: &[DVec2],
        hovers: &[Hover],
        req: &FileRequest,
    ) -> Result<Touched, FlightError> {
        let Some(&reader) = self.live_reader() else {
            let e = Issue::error(String::new(), "this field takes no temporary units");
            return Err(FlightError::Field(e));
        };
        let (positions, times, metric) = self.flight_track((route, hovers), req, &reader)?;
        Ok(self.file_track(id, (&positions, &times), metric, &reader))
    }

    /// Whether flight `route` (hovering at `hovers`), filed as `req` asks, would keep clear of
    /// the flights `held` at `limit` both ways, as [`Field::conflicts`] counts conflicts: `Err`
    /// naming the first flight it would conflict with, or why it could not be filed.
    pub(crate) fn clear_if_filed(
        &self,
        (route, hovers): (&[DVec2], &[Hover]),
        req: &FileRequest,
        held: &[Held],
        limit: f64,
    ) -> Result<(), RouteError> {
        // A field without a reader takes no flights: none is held.
        let Some(reader) = self.live_reader().filter(|_| !held.is_empty()) else {
            return Ok(());
        };
        let (positions, times, metric) = self.flight_track((route, hovers), req, reader)?;
        let track = filed_track(&positions, &times);
        let parts: Vec<_> = positions
            .iter()
            .map(|&p| point_part(p, self.mode(), metric))
            .collect();
        let new = Held::new("", &track, parts.iter().collect(), limit)
            .ok_or(RouteError::TooFewPositions(positions.len()))?;
        match held.iter().find_map(|a| conflict(a, &new, limit)) {
            Some(c) => Err(RouteError::NoRoute(NoRoute::Conflict(c.a))),
            None => Ok(()),
        }
    }

    /// The vertices of flight `route` (hovering at `hovers`) as filed at `req` in a field read
    /// by `reader`, their times and its repulsion.
    fn flight_track(
        &self,
        (route, hovers): (&[DVec2], &[Hover]),
        req: &FileRequest,
        reader: &LiveReader,
    ) -> Result<(Vec<DVec2>, Vec<f64>, Metric), RouteError> {
        if route.len() < 2 {
            return Err(RouteError::TooFewPositions(route.len()));
        }
        validate_positions(self.mode(), route)?;
        validate_hovers(hovers, route.len())?;
        let lengths: Vec<f64> = route
            .windows(2)
            .map(|w| seg_length(self, w[0], w[1]))
            .collect();
        let total: f64 = lengths.iter().sum();
        if total <= 0.0 {
            return Err(RouteError::NotARoute(
                "a flight's route has no length".into(),
            ));
        }
        let hovered: f64 = hovers.iter().map(|h| h.seconds).sum();
        flight_ends(req.timing, total + hovered * req.timing.speed)?;
        let (max, metric) = (reader.max_positions, req.metric.unwrap_or(reader.metric));
        // Vertices no farther apart than the repulsion's smaller half-axis, and no more of
        // them than the load takes (half of it: the cuts round up).
        let step = metric
            .half
            .min_element()
            .max(total / (max / 2).max(1) as f64);
        let (positions, times) = track_of((route, hovers), &lengths, req.timing, step);
        if positions.len() > max {
            let e = "the track would have more vertices than the load's maxPositions";
            return Err(RouteError::NotARoute(e.into()));
        }
        Ok((positions, times, metric))
    }
}

/// Each hover at a vertex before the last, for a finite number of seconds ≥ 0.
fn validate_hovers(hovers: &[Hover], vertices: usize) -> Result<(), RouteError> {
    match hovers
        .iter()
        .find(|h| h.vertex + 1 >= vertices || !(h.seconds >= 0.0 && h.seconds.is_finite()))
    {
        Some(h) => Err(RouteError::NotARoute(format!(
            "a hover must be at a vertex before the last ({}) for a finite number of seconds ≥ 0, found vertex {} for {} s",
            vertices.saturating_sub(2),
            h.vertex,
            crate::math::num(h.seconds)
        ))),
        None => Ok(()),
    }
}

/// The vertices of a track along `route` (segment lengths `lengths`) flown at `timing`,
/// hovering at the vertices `hovers` name: the route's positions and cuts no more than `step`
/// apart, each with its time, and a hover's vertex again when the hover ends (times
/// increasing: a vertex no later than the one before is left out).
fn track_of(
    (route, hovers): (&[DVec2], &[Hover]),
    lengths: &[f64],
    timing: Timing,
    step: f64,
) -> (Vec<DVec2>, Vec<f64>) {
    let mut positions = Vec::with_capacity(route.len());
    let mut times = Vec::with_capacity(route.len());
    let mut push = |p: DVec2, t: f64| {
        if times.last().is_none_or(|&prev| t > prev) {
            positions.push(p);
            times.push(t);
        }
    };
    let (mut along, mut start) = (0.0, timing.departure);
    for (i, (w, &len)) in route.windows(2).zip(lengths).enumerate() {
        let hover: f64 = hovers
            .iter()
            .filter(|h| h.vertex == i)
            .map(|h| h.seconds)
            .sum();
        if hover > 0.0 {
            push(w[0], start + along / timing.speed);
            start += hover;
        }
        let cuts = (len / step).ceil().max(1.0) as usize;
        for k in 0..cuts {
            let f = k as f64 / cuts as f64;
            push(w[0].lerp(w[1], f), start + (along + f * len) / timing.speed);
        }
        along += len;
    }
    if let Some(&last) = route.last() {
        push(last, start + along / timing.speed);
    }
    (positions, times)
}
