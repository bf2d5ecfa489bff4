//! When a geozone applies (format §9.5): periods of date-times, each with daily spans on days
//! of the week whose ends are clock times or solar events at the zone.
//!
//! A zone applies when one of its periods does; a period applies from its start (inclusive)
//! to its end (exclusive) and, when it has daily spans, within one of them. A span starts on a
//! local day of its week and ends at its end time that day, or the next day when that is not
//! after the start (`22:00`–`02:00`, or sunset–sunrise). On a day where a solar end of a span
//! does not occur (polar day or night) the span covers the whole local day: a zone that may
//! apply counts (conservative).

use super::civil::weekday;
use super::sun::{sun_event, SunEvent};
use super::{DAY, LIMIT};
use crate::math;

/// The most local days [`Applicability::changes_between`] looks at (about 55 years).
const MAX_DAYS: i64 = 20_000;

/// One end of a daily span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DayTime {
    /// `seconds` after local midnight, local time = UTC + `offset` seconds.
    Clock { seconds: u32, offset: i32 },
    /// A solar event at the zone's position.
    Sun(SunEvent),
}

/// A daily span on `days` (bit 0 = Monday … bit 6 = Sunday of the local week, local time =
/// UTC + `offset` seconds).
#[derive(Clone, Debug, PartialEq)]
pub struct Daily {
    pub days: u8,
    pub start: DayTime,
    pub end: DayTime,
    pub offset: i32,
}

/// A period: `[start, end)` (seconds since the epoch, `None`: unbounded), within one of the
/// daily spans when there are any.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Period {
    pub start: Option<f64>,
    pub end: Option<f64>,
    pub daily: Vec<Daily>,
}

/// A zone's applicability: its periods, and its position (longitude, latitude in degrees) for
/// solar events.
#[derive(Clone, Debug, PartialEq)]
pub struct Applicability {
    pub periods: Vec<Period>,
    pub lon: f64,
    pub lat: f64,
}

impl Daily {
    fn local_day(&self, t: f64) -> i64 {
        ((t + f64::from(self.offset)) / 86_400.0).floor() as i64
    }

    fn instant(&self, end: DayTime, d: i64, lon: f64, lat: f64) -> Option<f64> {
        match end {
            DayTime::Clock { seconds, offset } => {
                Some((d * DAY + i64::from(seconds.min(86_400)) - i64::from(offset)) as f64)
            }
            DayTime::Sun(event) => sun_event(d, lon, lat, event),
        }
    }

    /// The span `[a, b)` starting on local day `d`, if `d` is one of its days.
    fn interval(&self, d: i64, lon: f64, lat: f64) -> Option<(f64, f64)> {
        if self.days & (1 << weekday(d)) == 0 {
            return None;
        }
        let whole_day = || {
            let a = (d * DAY - i64::from(self.offset)) as f64;
            (a, a + DAY as f64)
        };
        let Some(a) = self.instant(self.start, d, lon, lat) else {
            return Some(whole_day());
        };
        let b = match self.instant(self.end, d, lon, lat) {
            Some(b) if b > a => Some(b),
            _ => self.instant(self.end, d + 1, lon, lat),
        };
        Some(b.filter(|&b| b > a).map_or_else(whole_day, |b| (a, b)))
    }

    fn contains(&self, t: f64, lon: f64, lat: f64) -> bool {
        // A span of local day d lies within local days d − 1 … d + 1 (a solar event east of
        // the offset's meridian falls on the UTC day before).
        let d0 = self.local_day(t);
        (d0 - 1..=d0 + 1).any(|d| {
            self.interval(d, lon, lat)
                .is_some_and(|(a, b)| a <= t && t < b)
        })
    }
}

impl Period {
    fn contains(&self, t: f64, lon: f64, lat: f64) -> bool {
        self.start.is_none_or(|s| s <= t)
            && self.end.is_none_or(|e| t < e)
            && (self.daily.is_empty() || self.daily.iter().any(|d| d.contains(t, lon, lat)))
    }
}

impl Applicability {
    /// Whether the zone applies at `t` (seconds since the epoch; NaN never).
    pub fn contains(&self, t: f64) -> bool {
        !t.is_nan()
            && self
                .periods
                .iter()
                .any(|p| p.contains(t, self.lon, self.lat))
    }

    /// The instants in `[t0, t1]` where [`Applicability::contains`] changes value, sorted, at
    /// most `max`; daily spans are looked at over at most 20 000 local days from `t0` (and
    /// within ±10¹³ s of the epoch).
    pub fn changes_between(&self, t0: f64, t1: f64, max: usize) -> Vec<f64> {
        if max == 0 || t0.is_nan() || t1.is_nan() || t0 > t1 {
            return Vec::new();
        }
        let mut candidates: Vec<f64> = Vec::new();
        let (lo, hi) = (
            math::clamp(t0, -LIMIT, LIMIT),
            math::clamp(t1, -LIMIT, LIMIT),
        );
        for p in &self.periods {
            candidates.extend(p.start.into_iter().chain(p.end));
            for d in &p.daily {
                let first = d.local_day(lo.max(p.start.unwrap_or(lo))) - 1;
                let last = (d.local_day(hi.min(p.end.unwrap_or(hi))) + 1).min(first + MAX_DAYS);
                for day in first..=last {
                    if let Some((a, b)) = d.interval(day, self.lon, self.lat) {
                        candidates.extend([a, b]);
                    }
                }
            }
        }
        candidates.retain(|&c| c.is_finite() && t0 <= c && c <= t1);
        crate::math::sort_f64(&mut candidates);
        candidates.dedup();
        candidates.retain(|&c| self.contains(c) != self.contains(before(c)));
        candidates.truncate(max);
        candidates
    }
}

/// The largest instant below `c` that an `f64` holds.
fn before(c: f64) -> f64 {
    c.next_down()
}

#[cfg(test)]
mod tests {
    use super::super::civil::days_from_civil;
    use super::*;

    fn daylight(lon: f64, lat: f64) -> Applicability {
        let span = Daily {
            days: 0x7f,
            start: DayTime::Sun(SunEvent::Sunrise),
            end: DayTime::Sun(SunEvent::Sunset),
            offset: 0,
        };
        let period = Period {
            daily: vec![span],
            ..Period::default()
        };
        Applicability {
            periods: vec![period],
            lon,
            lat,
        }
    }

    /// East and west of Greenwich the local day's sunrise or sunset falls on another UTC day.
    #[test]
    fn solar_spans_far_from_greenwich() {
        for (lon, lat) in [(151.21, -33.87), (-122.42, 37.77), (6.63, 46.52)] {
            let a = daylight(lon, lat);
            let day = days_from_civil(2026, 3, 10);
            let rise = sun_event(day, lon, lat, SunEvent::Sunrise).unwrap_or(f64::NAN);
            let set = sun_event(day, lon, lat, SunEvent::Sunset).unwrap_or(f64::NAN);
            assert!(a.contains(rise + 60.0) && !a.contains(rise - 60.0), "{lon}");
            assert!(a.contains(set - 60.0) && !a.contains(set + 60.0), "{lon}");
            let changes = a.changes_between(rise - 3600.0, set + 3600.0, 10);
            assert_eq!(changes, [rise, set], "{lon}");
        }
    }

    #[test]
    fn periods_bound_their_spans() {
        let mut a = daylight(6.63, 46.52);
        let day = days_from_civil(2026, 3, 10);
        let noon = (day * DAY) as f64 + 43_200.0;
        a.periods[0].start = Some(noon);
        assert!(!a.contains(noon - 1.0) && a.contains(noon));
        assert_eq!(a.changes_between(noon - 10.0, noon + 10.0, 4), [noon]);
        assert!(!a.contains(f64::NAN));
        assert!(a.changes_between(noon, noon - 1.0, 4).is_empty());
    }
}
