//! Weekly schedules in a named time zone (format §7.1 `timeZone`): the zone's UTC offsets over a
//! span, as the JavaScript side reads them from `Intl` (there is no time-zone database in the
//! core: decisions.md, *Time zones*), and the schedule evaluated with them.
//!
//! A [`ZoneTable`] is a run of contiguous intervals `[from, to)` with one UTC offset each. A
//! schedule in a zone is *determined* at an instant when the zone's table covers a week either
//! side of it (a daily span and the offsets that place it reach less far than that); anywhere
//! else — no table, or an instant near or past its ends — the schedule counts as active
//! (conservative: what is not known is never free).
//!
//! The span starting on local day `d` runs from the first instant at which the local clock reads
//! its start (or later) to the instant from which the clock stays at or past its end:
//!
//! - a start in the hour the clocks skip (spring forward) begins at the change;
//! - a start in the hour that repeats (fall back) begins at its first occurrence;
//! - an end in the hour that repeats ends at its second occurrence (the night is an hour longer);
//! - an end in the skipped hour ends at that local time read with the offset before the change
//!   (as iCalendar reads a local time that does not exist: `02:30` is `03:30` summer time).
//!
//! So every reading of a local time that the clock shows twice or never is inside the span.

use super::civil::weekday;
use super::{Activity, TimeWindow, Weekly, DAY};
use std::ops::Range;
use std::sync::Arc;

/// How far inside its ends a table determines a schedule: a week, in seconds.
pub const ZONE_MARGIN: f64 = 7.0 * 86_400.0;

/// Offsets must be below a day in magnitude (seconds).
const MAX_OFFSET: i32 = 86_400;

/// Rows `[fromMs, toMs, offsetMinutes]` by zone name, as JavaScript gives tables.
pub type ZoneRows = Vec<(String, Vec<[f64; 3]>)>;

/// The most local days [`changes_between`] looks at (about 55 years).
const MAX_DAYS: i64 = 20_000;

/// The UTC offsets of one time zone over a span: contiguous intervals, each with its offset.
#[derive(Clone, Debug, PartialEq)]
pub struct ZoneTable {
    /// Interval starts (seconds since the epoch), increasing; interval `i` ends where `i + 1`
    /// starts, the last at `end`.
    starts: Vec<f64>,
    /// Local time minus UTC in seconds, per interval.
    offsets: Vec<i32>,
    end: f64,
}

/// The time zone of a weekly schedule: its IANA name and, once given, its table.
#[derive(Clone, Debug, PartialEq)]
pub struct Zone {
    pub name: Arc<str>,
    pub table: Option<Arc<ZoneTable>>,
}

impl Zone {
    /// A zone without a table yet.
    pub fn named(name: &str) -> Zone {
        Zone {
            name: Arc::from(name),
            table: None,
        }
    }

    /// Whether the schedule's value at `t` comes from the table (otherwise it counts as active).
    pub fn determines(&self, t: f64) -> bool {
        self.table.as_ref().is_some_and(|z| z.determines(t))
    }
}

impl Activity {
    /// The time zone of an RGeoJSON weekly schedule, if it names one (zone formats name none).
    pub fn zone(&self) -> Option<&Zone> {
        match self {
            Activity::Window(w) => w.zone(),
            Activity::Zone(_) => None,
        }
    }

    /// [`Activity::zone`], to give it its table.
    pub fn zone_mut(&mut self) -> Option<&mut Zone> {
        match self {
            Activity::Window(w) => w.zone_mut(),
            Activity::Zone(_) => None,
        }
    }
}

impl ZoneTable {
    /// A table from intervals `(from, to, offset)`: seconds since the epoch, and local time
    /// minus UTC in seconds. Each interval must start where the one before it ends, and
    /// `from < to`; offsets are below a day in magnitude. The message says what is wrong.
    pub fn new(intervals: &[(f64, f64, i32)]) -> Result<ZoneTable, String> {
        let Some(&(_, last_end, _)) = intervals.last() else {
            return Err("expected at least one interval [fromMs, toMs, offsetMinutes]".into());
        };
        let mut previous_end = None;
        for (i, &(from, to, offset)) in intervals.iter().enumerate() {
            let wrong = if !(from.is_finite() && to.is_finite() && from < to) {
                "expected finite times, from before to"
            } else if previous_end.is_some_and(|e| e != from) {
                "it does not start where the interval before it ends (they must follow each other)"
            } else if offset.abs() >= MAX_OFFSET {
                "the offset is not below a day (1440 minutes) in magnitude"
            } else {
                previous_end = Some(to);
                continue;
            };
            return Err(format!("interval {i}: {wrong}"));
        }
        Ok(ZoneTable {
            starts: intervals.iter().map(|i| i.0).collect(),
            offsets: intervals.iter().map(|i| i.2).collect(),
            end: last_end,
        })
    }

    /// A table as JavaScript gives it: rows `[fromMs, toMs, offsetMinutes]` (ms since the
    /// epoch; local time minus UTC in minutes, rounded to the second).
    pub fn from_millis(rows: &[[f64; 3]]) -> Result<ZoneTable, String> {
        let intervals: Vec<(f64, f64, i32)> = rows
            .iter()
            .map(|&[from, to, minutes]| {
                // Saturating: an offset beyond a day (or NaN) is refused by `new`.
                let offset = if minutes.is_nan() {
                    i32::MAX
                } else {
                    (minutes * 60.0).round() as i32
                };
                (from / 1000.0, to / 1000.0, offset)
            })
            .collect();
        ZoneTable::new(&intervals)
    }

    /// The tables of zones given as rows by name (the load option `timeZones`,
    /// `Field.setTimeZones`); the first table refused, with its zone's name and why.
    pub fn by_name(rows: &[(String, Vec<[f64; 3]>)]) -> Result<Vec<(String, ZoneTable)>, String> {
        let mut out = Vec::with_capacity(rows.len());
        for (name, rows) in rows {
            match ZoneTable::from_millis(rows) {
                Ok(table) => out.push((name.clone(), table)),
                Err(m) => return Err(format!("{name}: {m}")),
            }
        }
        Ok(out)
    }

    /// `[from, to)`: the span the table covers, in seconds.
    pub fn span(&self) -> (f64, f64) {
        (self.starts.first().copied().unwrap_or(self.end), self.end)
    }

    /// Whether a schedule in this zone is determined at `t`: at least [`ZONE_MARGIN`] inside
    /// both ends of the span.
    pub fn determines(&self, t: f64) -> bool {
        let (from, to) = self.span();
        from + ZONE_MARGIN <= t && t < to - ZONE_MARGIN
    }

    /// The end of interval `i`.
    fn end_of(&self, i: usize) -> f64 {
        self.starts.get(i + 1).copied().unwrap_or(self.end)
    }

    /// The offset in force at `t`, inside the span.
    pub fn offset_at(&self, t: f64) -> Option<i32> {
        if t.is_nan() || t >= self.end {
            return None;
        }
        let i = self.starts.partition_point(|&s| s <= t).checked_sub(1)?;
        self.offsets.get(i).copied()
    }

    /// The intervals meeting the instants `[lo, hi]`.
    fn around(&self, lo: f64, hi: f64) -> Range<usize> {
        let first = self.starts.partition_point(|&s| s <= lo).saturating_sub(1);
        let last = self.starts.partition_point(|&s| s <= hi);
        first..last
    }

    /// `(start, end, offset)` of each interval whose instants lie within a day of `local`
    /// (every interval in which the clock can read `local`, offsets being below a day).
    fn near(&self, local: f64) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let range = self.around(local - DAY as f64, local + DAY as f64);
        range.filter_map(move |i| {
            let offset = f64::from(*self.offsets.get(i)?);
            Some((*self.starts.get(i)?, self.end_of(i), offset))
        })
    }

    /// The first instant at which the local clock reads `local` (seconds of local time since
    /// the local epoch) or later; `None` when the table does not reach that far.
    fn first_reaching(&self, local: f64) -> Option<f64> {
        self.near(local)
            .find(|&(_, end, offset)| end + offset > local)
            .map(|(start, _, offset)| start.max(local - offset))
    }

    /// The instant from which the local clock stays at or past `local` — for a local time the
    /// clock skips, that time read with the offset before the change; `None` when the table does
    /// not reach that far.
    fn last_reaching(&self, local: f64) -> Option<f64> {
        self.near(local)
            .filter(|&(start, _, offset)| start + offset <= local)
            .last()
            .map(|(_, _, offset)| local - offset)
    }
}

impl Weekly {
    /// `[a, b)` of the span starting on local day `d` in the zone of `table`, if `d` is one of
    /// the schedule's days (an end the table does not reach is open: conservative).
    fn zoned_interval(&self, table: &ZoneTable, d: i64) -> Option<(f64, f64)> {
        if self.days & (1 << weekday(d)) == 0 {
            return None;
        }
        let start = (d * DAY + self.start_s()) as f64;
        let end = start + self.span_len() as f64;
        let a = table.first_reaching(start).unwrap_or(f64::NEG_INFINITY);
        let b = table.last_reaching(end).unwrap_or(f64::INFINITY);
        Some((a, b))
    }

    /// Whether the schedule in `zone` is active at the finite instant `t`: from the table where
    /// it determines `t`, and active anywhere else.
    pub(super) fn zoned_contains(&self, zone: &Zone, t: f64) -> bool {
        let Some(table) = zone.table.as_deref().filter(|z| z.determines(t)) else {
            return true;
        };
        let Some(offset) = table.offset_at(t) else {
            return true;
        };
        let d0 = ((t + f64::from(offset)) / DAY as f64).floor() as i64;
        (d0 - 2..=d0 + 1).any(|d| {
            self.zoned_interval(table, d)
                .is_some_and(|(a, b)| a <= t && t < b)
        })
    }
}

/// [`TimeWindow::changes_between`] of a window whose weekly schedule `w` is in `zone`: the
/// candidates (window ends, the ends of the part of the span the table determines, the ends of
/// every daily span within it), kept where the value really changes. Daily spans are looked at
/// over at most [`MAX_DAYS`] local days.
pub(super) fn changes_between(
    window: &TimeWindow,
    w: &Weekly,
    zone: &Zone,
    (t0, t1): (f64, f64),
    max: usize,
) -> Vec<f64> {
    let mut out = Vec::new();
    let mut pending: Vec<f64> = window.start.into_iter().chain(window.end).collect();
    let flush = |pending: &mut Vec<f64>, out: &mut Vec<f64>, below: f64| {
        let mut ready: Vec<f64> = pending.iter().copied().filter(|&c| c < below).collect();
        pending.retain(|&c| c >= below);
        ready.retain(|&c| c.is_finite() && t0 <= c && c <= t1);
        crate::math::sort_f64(&mut ready);
        ready.dedup();
        ready.retain(|&c| window.contains(c) != window.contains(c.next_down()));
        out.extend(ready);
    };
    if let Some(table) = zone.table.as_deref() {
        let (from, to) = table.span();
        let (k0, k1) = (from + ZONE_MARGIN, to - ZONE_MARGIN);
        pending.extend([k0, k1]);
        let lo = t0.max(k0).max(window.start.unwrap_or(k0));
        let hi = t1.min(k1).min(window.end.unwrap_or(k1));
        if lo <= hi {
            // Offsets are below a day: three days of margin reach every span meeting [lo, hi].
            let first = (lo / DAY as f64).floor() as i64 - 3;
            let last = ((hi / DAY as f64).floor() as i64 + 3).min(first + MAX_DAYS);
            for d in first..=last {
                if let Some((a, b)) = w.zoned_interval(table, d) {
                    pending.extend([a, b]);
                }
                // The spans of later days start after local day d + 1 begins: at or after
                // d·DAY in UTC (offsets are below a day).
                if (d - first) % 64 == 63 {
                    flush(&mut pending, &mut out, (d * DAY) as f64);
                    if out.len() >= max {
                        break;
                    }
                }
            }
        }
    }
    flush(&mut pending, &mut out, f64::INFINITY);
    out.truncate(max);
    out
}

#[cfg(test)]
#[path = "zone_tests.rs"]
mod tests;
