//! Time windows of restriction units: when a unit is active (format §7).
//!
//! A unit may have an absolute window (`start`, `end`) and/or a weekly schedule (days of the
//! week, a daily span in local time and the UTC offset of that local time). When both are
//! given, both must hold. The loader reads them from a feature's `properties.time`; here they
//! are evaluated, and RFC 3339 date-times read.
//!
//! Instants are seconds since 1970-01-01T00:00:00Z (`f64`, fractional and negative allowed),
//! leap seconds not counted (as in POSIX time). Windows are half-open: `start ≤ t < end`. A daily
//! span whose end is not after its start crosses midnight, and the part after midnight belongs to
//! the day the span started on: `["Fri"]`, `22:00`–`02:00` is active from Friday 22:00 to
//! Saturday 02:00 local time.
//!
//! Civil dates are converted by hand (Howard Hinnant's `days_from_civil`); no date library.

mod applicability;
mod civil;
mod rfc3339;
pub mod sun;
#[cfg(test)]
mod tests;
mod zone;

pub use applicability::{Applicability, Daily, DayTime, Period};
pub(crate) use rfc3339::{byte_in, digits, RFC3339_EXAMPLE};
pub use rfc3339::{parse_rfc3339, TimeError};
pub use zone::{Zone, ZoneRows, ZoneTable, ZONE_MARGIN};

use crate::math;
use civil::weekday;

/// Seconds in a civil day.
const DAY: i64 = 86_400;

/// Schedule boundaries are only produced for instants within ±`LIMIT` seconds of the epoch
/// (about ±317 000 years), which bounds the work of [`TimeWindow::changes_between`] on
/// unbounded intervals.
const LIMIT: f64 = 1e13;

/// When a unit is active: an RGeoJSON time window (`properties.time`), or a geozone's
/// applicability (format §9.5).
#[derive(Clone, Debug, PartialEq)]
pub enum Activity {
    Window(TimeWindow),
    Zone(Applicability),
}

impl Activity {
    /// Whether the unit is active at `t` (seconds since the epoch).
    pub fn contains(&self, t: f64) -> bool {
        match self {
            Activity::Window(w) => w.contains(t),
            Activity::Zone(z) => z.contains(t),
        }
    }

    /// The bounds of its absolute windows (a window's start and end, each zone period's), in no
    /// particular order; schedules repeat within them and are not listed.
    pub fn bounds(&self) -> Vec<f64> {
        match self {
            Activity::Window(w) => w.start.into_iter().chain(w.end).collect(),
            Activity::Zone(z) => z
                .periods
                .iter()
                .flat_map(|p| p.start.into_iter().chain(p.end))
                .collect(),
        }
    }

    /// The instants in `[t0, t1]` where [`Activity::contains`] changes, sorted, at most `max`.
    pub fn changes_between(&self, t0: f64, t1: f64, max: usize) -> Vec<f64> {
        match self {
            Activity::Window(w) => w.changes_between(t0, t1, max),
            Activity::Zone(z) => z.changes_between(t0, t1, max),
        }
    }
}

impl From<TimeWindow> for Activity {
    fn from(w: TimeWindow) -> Activity {
        Activity::Window(w)
    }
}

/// A unit's active times: an absolute window and/or a weekly schedule (both must hold when both
/// are given).
///
/// `start` and `end` are seconds since 1970-01-01T00:00:00Z; a missing bound is unbounded. The
/// window is half-open: active for `start ≤ t < end`.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeWindow {
    /// First active instant (inclusive), if bounded.
    pub start: Option<f64>,
    /// First inactive instant after the window (exclusive), if bounded.
    pub end: Option<f64>,
    /// A weekly schedule that must hold as well, if any.
    pub weekly: Option<Weekly>,
}

/// Weekly schedule: on `days` (bit 0 = Monday … bit 6 = Sunday, of the local week), from `start`
/// to `end` local time (seconds after local midnight, end may be ≤ start: the span crosses
/// midnight into the next day), local time = UTC + `offset` seconds — or, with a `zone`, the
/// zone's local time (its offsets from a [`ZoneTable`]; `offset` is then not used).
///
/// `start` should be below 86 400 and `end` at most 86 400; larger values are clamped. Bit 7 of
/// `days` is ignored. `start == end` (which the loader rejects) means a 24-hour span from
/// `start` to `start` of the next day.
#[derive(Clone, Debug, PartialEq)]
pub struct Weekly {
    /// Days the span starts on: bit 0 = Monday … bit 6 = Sunday.
    pub days: u8,
    /// Start of the daily span, seconds after local midnight (inclusive).
    pub start: u32,
    /// End of the daily span, seconds after local midnight (exclusive); ≤ `start` crosses
    /// midnight.
    pub end: u32,
    /// Local time minus UTC, in seconds (e.g. 7200 for `+02:00`).
    pub offset: i32,
    /// The time zone local time is in, if named (`timeZone`): without its table, or where the
    /// table does not determine it, the schedule counts as active (format §7.1).
    pub zone: Option<Zone>,
}

impl TimeWindow {
    /// Whether the unit is active at `t` (seconds since 1970-01-01T00:00:00Z, may be fractional
    /// or negative): start ≤ t < end (half-open), and inside the weekly schedule.
    ///
    /// NaN is never active; ±∞ are active only without a weekly schedule and with the window
    /// unbounded on that side (−∞ never satisfies a bounded start, +∞ never a bounded end).
    pub fn contains(&self, t: f64) -> bool {
        if t.is_nan() {
            return false;
        }
        if let Some(s) = self.start {
            if s.is_nan() || t < s {
                return false;
            }
        }
        if let Some(e) = self.end {
            if e.is_nan() || t >= e {
                return false;
            }
        }
        match &self.weekly {
            Some(w) => w.contains(t),
            None => true,
        }
    }

    /// The time zone of the weekly schedule, if it names one.
    pub fn zone(&self) -> Option<&Zone> {
        self.weekly.as_ref()?.zone.as_ref()
    }

    /// The time zone of the weekly schedule, if it names one, to give it its table.
    pub fn zone_mut(&mut self) -> Option<&mut Zone> {
        self.weekly.as_mut()?.zone.as_mut()
    }

    /// The instants in [t0, t1] where `contains` may change value (window ends, schedule
    /// boundaries), sorted; at most `max` of them (for splitting routes by time).
    ///
    /// Only instants where the value really changes are returned: a window end outside the
    /// schedule, or the midnight between two touching daily spans, is not a change. Each
    /// returned instant `c` is the first instant of the new value (intervals are half-open), so
    /// `contains(c)` differs from `contains` just before `c`. Empty when `t0 > t1`, either is
    /// NaN, or `max == 0`. Schedule boundaries beyond ±10¹³ s are not produced.
    pub fn changes_between(&self, t0: f64, t1: f64, max: usize) -> Vec<f64> {
        let mut out = Vec::new();
        if max == 0 || t0.is_nan() || t1.is_nan() || t0 > t1 {
            return out;
        }
        let ws = self.start.unwrap_or(f64::NEG_INFINITY);
        let we = self.end.unwrap_or(f64::INFINITY);
        if ws.is_nan() || we.is_nan() || ws >= we {
            // Never active: nothing ever changes.
            return out;
        }
        if let Some((w, zone)) = self
            .weekly
            .as_ref()
            .and_then(|w| Some((w, w.zone.as_ref()?)))
        {
            return zone::changes_between(self, w, zone, (t0, t1), max);
        }
        let mut sink = Sink {
            out: &mut out,
            t0,
            t1,
            max,
        };
        let weekly = match &self.weekly {
            Some(w) if w.days & 0x7f == 0 => return out, // never active
            Some(w) if w.days & 0x7f == 0x7f && w.span_len() == DAY => None, // always active
            other => other.as_ref(),
        };
        let Some(w) = weekly else {
            if !sink.push(ws) {
                sink.push(we);
            }
            return out;
        };
        // The schedule's active intervals overlapping [max(t0, ws), min(t1, we)], merged where
        // they touch, then clipped to the window. Two days of margin on each side keep the
        // first and last generated intervals' artificial ends (where an interval not generated
        // would have touched them) outside the range.
        let lo = math::clamp(t0.max(ws), -LIMIT, LIMIT);
        let hi = math::clamp(t1.min(we), -LIMIT, LIMIT);
        if lo > hi {
            return out;
        }
        let d_lo = w.local_day(lo) - 2;
        let d_hi = w.local_day(hi) + 2;
        let mut current: Option<(f64, f64)> = None;
        let mut d = d_lo;
        while d <= d_hi {
            if let Some((a, b)) = w.interval(d) {
                current = match current {
                    Some((ca, cb)) if a <= cb => Some((ca, cb.max(b))),
                    Some(done) => {
                        if sink.clipped(done, ws, we) {
                            return out;
                        }
                        Some((a, b))
                    }
                    None => Some((a, b)),
                };
            }
            d += 1;
        }
        if let Some(done) = current {
            sink.clipped(done, ws, we);
        }
        out
    }
}

/// Collects change instants within [t0, t1] (and within ±`LIMIT`), up to `max`.
struct Sink<'a> {
    out: &'a mut Vec<f64>,
    t0: f64,
    t1: f64,
    max: usize,
}

impl Sink<'_> {
    /// Records `x` if it lies in range; returns whether the output is full.
    fn push(&mut self, x: f64) -> bool {
        if x.is_finite() && x >= self.t0 && x <= self.t1 {
            self.out.push(x);
        }
        self.out.len() >= self.max
    }

    /// Records the ends of the interval [a, b) clipped to the window [ws, we); returns whether
    /// the output is full.
    fn clipped(&mut self, (a, b): (f64, f64), ws: f64, we: f64) -> bool {
        let (a, b) = (a.max(ws), b.min(we));
        if a >= b {
            return false;
        }
        // Schedule boundaries (not window ends) are only trusted within ±LIMIT.
        let inside = |x: f64, bound: f64| x == bound || x.abs() <= LIMIT;
        if inside(a, ws) && self.push(a) {
            return true;
        }
        inside(b, we) && self.push(b)
    }
}

impl Weekly {
    /// Start of the daily span in seconds, clamped below 86 400.
    fn start_s(&self) -> i64 {
        i64::from(self.start.min(86_399))
    }

    /// Length of each active span in seconds, in 1..=86 400.
    fn span_len(&self) -> i64 {
        let start = self.start_s();
        let end = i64::from(self.end.min(86_400));
        if end > start {
            end - start
        } else {
            end + DAY - start
        }
    }

    /// The local day number (days since 1970-01-01 in local time) of the instant `t` (finite).
    fn local_day(&self, t: f64) -> i64 {
        // Saturating float-to-int conversion; callers keep |t| modest.
        ((t + f64::from(self.offset)) / 86_400.0).floor() as i64
    }

    /// The active interval [a, b) (UTC seconds) of the span starting on local day `d`, if the
    /// schedule includes that day's weekday.
    fn interval(&self, d: i64) -> Option<(f64, f64)> {
        if self.days & (1 << weekday(d)) == 0 {
            return None;
        }
        let a = d * DAY + self.start_s() - i64::from(self.offset);
        let b = a + self.span_len();
        Some((a as f64, b as f64))
    }

    /// Whether the schedule is active at the finite instant `t`.
    fn contains(&self, t: f64) -> bool {
        if !t.is_finite() {
            return false;
        }
        if let Some(zone) = &self.zone {
            return self.zoned_contains(zone, t);
        }
        // A span starting on local day d lies within [d, d + 2) days; check the candidates (with
        // one extra day each side against rounding in the day computation).
        let d0 = self.local_day(t);
        (d0 - 2..=d0 + 1).any(|d| match self.interval(d) {
            Some((a, b)) => a <= t && t < b,
            None => false,
        })
    }
}
