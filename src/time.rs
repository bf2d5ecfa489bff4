//! Time windows of restriction units: when a unit is active.
//!
//! A feature may carry `properties.time`, an object with an absolute window (`start`, `end`,
//! RFC 3339 date-times) and/or a weekly schedule (`weekly`: days of the week, a daily span in
//! local time and the UTC offset of that local time). When both are given, both must hold.
//!
//! ```json
//! "time": { "start": "2026-12-14T00:00:00Z", "end": "2027-01-10T00:00:00Z",
//!           "weekly": { "days": ["Mon", "Tue", "Fri"], "start": "22:00", "end": "02:00",
//!                       "utcOffset": "+01:00" } }
//! ```
//!
//! Instants are seconds since 1970-01-01T00:00:00Z (`f64`, fractional and negative allowed),
//! leap seconds not counted (as in POSIX time). Windows are half-open: `start ≤ t < end`. A daily
//! span whose end is not after its start crosses midnight, and the part after midnight belongs to
//! the day the span started on: `["Fri"]`, `22:00`–`02:00` is active from Friday 22:00 to
//! Saturday 02:00 local time.
//!
//! Civil dates are converted by hand (Howard Hinnant's `days_from_civil`); no date library.

use serde_json::Value;

/// Seconds in a civil day.
const DAY: i64 = 86_400;

/// Schedule boundaries are only produced for instants within ±`LIMIT` seconds of the epoch
/// (about ±317 000 years), which bounds the work of [`TimeWindow::changes_between`] on
/// unbounded intervals.
const LIMIT: f64 = 1e13;

/// The example quoted in date-time error messages.
const RFC3339_EXAMPLE: &str = "\"2026-12-14T09:00:00Z\"";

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
/// midnight into the next day), local time = UTC + `offset` seconds.
///
/// `start` should be below 86 400 and `end` at most 86 400; larger values are clamped. Bit 7 of
/// `days` is ignored. `start == end` (which [`parse_time`] rejects) means a 24-hour span from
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
        let lo = t0.max(ws).clamp(-LIMIT, LIMIT);
        let hi = t1.min(we).clamp(-LIMIT, LIMIT);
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
        // A span starting on local day d lies within [d, d + 2) days; check the candidates (with
        // one extra day each side against rounding in the day computation).
        let d0 = self.local_day(t);
        (d0 - 2..=d0 + 1).any(|d| match self.interval(d) {
            Some((a, b)) => a <= t && t < b,
            None => false,
        })
    }
}

/// Weekday of a day number (days since 1970-01-01): 0 = Monday … 6 = Sunday. 1970-01-01 was a
/// Thursday.
fn weekday(days: i64) -> u32 {
    // rem_euclid of a positive modulus is in 0..7.
    (days + 3).rem_euclid(7) as u32
}

/// Days since 1970-01-01 of the proleptic Gregorian date `y-m-d` (Howard Hinnant's
/// `days_from_civil`). `m` in 1..=12, `d` in 1..=31.
fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = if y >= 0 { y } else { y - 399 } / 400;
    let yoe = y - era * 400; // [0, 399]
    let mp = i64::from((m + 9) % 12); // March = 0
    let doy = (153 * mp + 2) / 5 + i64::from(d) - 1; // [0, 365]
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy; // [0, 146096]
    era * 146_097 + doe - 719_468
}

/// The proleptic Gregorian date of a day number (inverse of [`days_from_civil`]).
#[cfg(test)]
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = if z >= 0 { z } else { z - 146_096 } / 146_097;
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

fn is_leap(y: i64) -> bool {
    y % 4 == 0 && (y % 100 != 0 || y % 400 == 0)
}

fn days_in_month(y: i64, m: u32) -> u32 {
    match m {
        2 if is_leap(y) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

const MONTHS: [&str; 12] = [
    "January",
    "February",
    "March",
    "April",
    "May",
    "June",
    "July",
    "August",
    "September",
    "October",
    "November",
    "December",
];

/// `n` ASCII digits at `b[i..i + n]` as a number.
fn digits(b: &[u8], i: usize, n: usize) -> Option<u32> {
    let s = b.get(i..i + n)?;
    s.iter().try_fold(0u32, |acc, &c| {
        c.is_ascii_digit().then(|| acc * 10 + u32::from(c - b'0'))
    })
}

/// Whether `b[i]` is one of `set`.
fn byte_in(b: &[u8], i: usize, set: &[u8]) -> bool {
    b.get(i).is_some_and(|c| set.contains(c))
}

use crate::error::quoted;

/// What a JSON value is, for "found …" in messages.
fn found(v: &Value) -> String {
    match v {
        Value::Null => "null".to_owned(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => quoted(s),
        Value::Array(a) => format!("an array of {} element(s)", a.len()),
        Value::Object(_) => "an object".to_owned(),
    }
}

/// Parses one RFC 3339 date-time ("2026-12-14T09:30:00Z", "2026-12-14T09:30:00.250+02:00",
/// lowercase t/z accepted, a space instead of T accepted) to seconds since the epoch. Validate
/// ranges (month 1–12, day within the month incl. leap years, hour 0–23, minute 0–59, second
/// 0–60 with 60 treated as 59.999…, offset hours ≤ 23). Years 0000–9999.
///
/// A leap second (`:60`, with any fraction) maps to the largest `f64` before the next minute,
/// so it still falls inside a window ending at that minute. `-00:00` is read as UTC. Errors are
/// whole sentences naming what was found and what is expected.
pub fn parse_rfc3339(s: &str) -> Result<f64, String> {
    let b = s.as_bytes();
    let shape = || {
        format!(
            "expected an RFC 3339 date-time such as {RFC3339_EXAMPLE}, found {}",
            quoted(s)
        )
    };
    // YYYY-MM-DDTHH:MM:SS
    let (Some(year), Some(month), Some(day)) = (digits(b, 0, 4), digits(b, 5, 2), digits(b, 8, 2))
    else {
        return Err(shape());
    };
    if !byte_in(b, 4, b"-") || !byte_in(b, 7, b"-") {
        return Err(shape());
    }
    if b.len() == 10 {
        return Err(format!(
            "{} is a date without a time; expected an RFC 3339 date-time such as \
             {RFC3339_EXAMPLE}",
            quoted(s)
        ));
    }
    if !byte_in(b, 10, b"Tt ") || !byte_in(b, 13, b":") || !byte_in(b, 16, b":") {
        return Err(shape());
    }
    let (Some(hour), Some(minute), Some(second)) =
        (digits(b, 11, 2), digits(b, 14, 2), digits(b, 17, 2))
    else {
        return Err(shape());
    };
    // [.fraction]
    let mut i = 19;
    let mut fraction = 0.0;
    if byte_in(b, i, b".") {
        let n = b.get(i + 1..).map_or(0, |rest| {
            rest.iter().take_while(|c| c.is_ascii_digit()).count()
        });
        if n == 0 {
            return Err(format!(
                "the fraction of a second after '.' has no digits in {}; expected e.g. \
                 \"2026-12-14T09:30:00.250Z\"",
                quoted(s)
            ));
        }
        let text = s.get(i..i + 1 + n).ok_or_else(shape)?;
        // Digits after '.', read by hand (no float parser in the wasm for this); digits past
        // the 15th are below an f64's resolution of a second.
        let (mut num, mut den) = (0u64, 1u64);
        for c in text.bytes().skip(1).take(15) {
            if !c.is_ascii_digit() {
                return Err(shape());
            }
            num = num * 10 + u64::from(c - b'0');
            den *= 10;
        }
        fraction = num as f64 / den as f64;
        i += 1 + n;
    }
    // Z | ±HH:MM
    let offset = match b.get(i) {
        None => {
            return Err(format!(
                "{} has no UTC offset; expected \"Z\" or \"±HH:MM\" at the end, as in \
                 {RFC3339_EXAMPLE} or \"2026-12-14T11:00:00+02:00\"",
                quoted(s)
            ))
        }
        Some(b'Z' | b'z') if b.len() == i + 1 => 0i64,
        Some(&sign @ (b'+' | b'-')) if b.len() == i + 6 && byte_in(b, i + 3, b":") => {
            let (Some(oh), Some(om)) = (digits(b, i + 1, 2), digits(b, i + 4, 2)) else {
                return Err(shape());
            };
            if oh > 23 || om > 59 {
                return Err(format!(
                    "the UTC offset {} is out of range (hours 00–23, minutes 00–59) in {}",
                    quoted(s.get(i..).unwrap_or_default()),
                    quoted(s)
                ));
            }
            let magnitude = i64::from(oh * 3600 + om * 60);
            if sign == b'-' {
                -magnitude
            } else {
                magnitude
            }
        }
        Some(_) => return Err(shape()),
    };
    // Ranges.
    let range = |what: &str, value: u32, allowed: &str| {
        Err(format!(
            "{what} {value:02} is out of range ({allowed}) in {}",
            quoted(s)
        ))
    };
    if !(1..=12).contains(&month) {
        return range("month", month, "01–12");
    }
    let year = i64::from(year);
    let dim = days_in_month(year, month);
    if day == 0 || day > dim {
        let name = MONTHS.get(month as usize - 1).copied().unwrap_or("?");
        return Err(format!(
            "day {day:02} is out of range for {name} {year:04} (it has {dim} days) in {}",
            quoted(s)
        ));
    }
    if hour > 23 {
        return range("hour", hour, "00–23");
    }
    if minute > 59 {
        return range("minute", minute, "00–59");
    }
    if second > 60 {
        return range("second", second, "00–60, 60 being a leap second");
    }
    let minute_start =
        days_from_civil(year, month, day) * DAY + i64::from(hour * 3600 + minute * 60) - offset;
    if second == 60 {
        // The leap second: just before the next minute.
        return Ok(prev_f64((minute_start + 60) as f64));
    }
    Ok((minute_start + i64::from(second)) as f64 + fraction)
}

/// The largest `f64` below the finite `x`.
fn prev_f64(x: f64) -> f64 {
    if x > 0.0 {
        f64::from_bits(x.to_bits() - 1)
    } else if x < 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        -f64::from_bits(1)
    }
}

/// Parses `properties.time` of a feature: an object { "start": RFC 3339, "end": RFC 3339,
/// "weekly": {...} } (each member optional but at least one present; start < end when both
/// given), where weekly = { "days": ["Mon", "Tue", ...] (also full names, case-insensitive; or
/// "daily"), "start": "HH:MM" or "HH:MM:SS", "end": "HH:MM[:SS]" ("24:00" allowed as end),
/// "utcOffset": "+02:00" / "-05:30" / "Z" (default "Z") }. Errors are Err((member_path,
/// message)) where member_path is a relative JSON path like "time.start" or
/// "time.weekly.days[2]" and the message says what was found and what is expected. Unknown
/// members are errors (name them). start == end of the daily span is an error (say why).
///
/// `days` may also be a single day name as a string; duplicate days are harmless. `days`,
/// `start` and `end` of `weekly` are required. A start ≥ end error of the absolute window is
/// reported at `time.end`; an empty daily span at `time.weekly.end`.
pub fn parse_time(v: &Value) -> Result<TimeWindow, (String, String)> {
    const EXPECTED: &str = "expected an object with \"start\" and/or \"end\" (RFC 3339 \
                            date-times) and/or \"weekly\" (a weekly schedule)";
    let err = |path: &str, msg: String| Err((path.to_owned(), msg));
    let Value::Object(map) = v else {
        return err("time", format!("{EXPECTED}, found {}", found(v)));
    };
    if let Some(name) = map
        .keys()
        .find(|k| !matches!(k.as_str(), "start" | "end" | "weekly"))
    {
        return err(
            &format!("time.{name}"),
            format!(
                "unknown member {}; expected \"start\", \"end\" or \"weekly\"",
                quoted(name)
            ),
        );
    }
    if map.is_empty() {
        return err("time", format!("{EXPECTED}, found an empty object"));
    }
    let instant = |name: &str| -> Result<Option<f64>, (String, String)> {
        let path = format!("time.{name}");
        match map.get(name) {
            None => Ok(None),
            Some(Value::String(s)) => parse_rfc3339(s).map(Some).map_err(|m| (path, m)),
            Some(other) => Err((
                path,
                format!(
                    "expected an RFC 3339 date-time string such as {RFC3339_EXAMPLE}, found {}",
                    found(other)
                ),
            )),
        }
    };
    let start = instant("start")?;
    let end = instant("end")?;
    if let (Some(s), Some(e)) = (start, end) {
        if s >= e {
            let text = |name: &str| map.get(name).map(found).unwrap_or_default();
            return err(
                "time.end",
                format!(
                    "the window is empty: end {} is {} start {}; expected an end after the start",
                    text("end"),
                    if s == e {
                        "the same instant as"
                    } else {
                        "before"
                    },
                    text("start")
                ),
            );
        }
    }
    let weekly = match map.get("weekly") {
        None => None,
        Some(w) => Some(parse_weekly(w)?),
    };
    Ok(TimeWindow { start, end, weekly })
}

/// Parses `time.weekly`.
fn parse_weekly(v: &Value) -> Result<Weekly, (String, String)> {
    const EXAMPLE: &str = "{\"days\": [\"Mon\", \"Fri\"], \"start\": \"09:00\", \"end\": \
                           \"17:00\", \"utcOffset\": \"+02:00\"}";
    let Value::Object(map) = v else {
        return Err((
            "time.weekly".to_owned(),
            format!(
                "expected a weekly schedule such as {EXAMPLE}, found {}",
                found(v)
            ),
        ));
    };
    if let Some(name) = map
        .keys()
        .find(|k| !matches!(k.as_str(), "days" | "start" | "end" | "utcOffset"))
    {
        return Err((
            format!("time.weekly.{name}"),
            format!(
                "unknown member {}; expected \"days\", \"start\", \"end\" or \"utcOffset\"",
                quoted(name)
            ),
        ));
    }
    let required = |name: &str, what: &str| {
        map.get(name).ok_or_else(|| {
            (
                format!("time.weekly.{name}"),
                format!("missing; expected {what}, as in {EXAMPLE}"),
            )
        })
    };
    let days = parse_days(required("days", "the days of the week")?)?;
    let start = parse_clock(
        required("start", "the local start time \"HH:MM\"")?,
        "time.weekly.start",
        false,
    )?;
    let end = parse_clock(
        required("end", "the local end time \"HH:MM\"")?,
        "time.weekly.end",
        true,
    )?;
    if start == end {
        let text = |name: &str| map.get(name).map(found).unwrap_or_default();
        return Err((
            "time.weekly.end".to_owned(),
            format!(
                "the daily span is empty or ambiguous: end {} is the same time of day as start \
                 {}; use \"00:00\" to \"24:00\" for the whole day, or an end before the start \
                 for a span across midnight",
                text("end"),
                text("start")
            ),
        ));
    }
    let offset = match map.get("utcOffset") {
        None => 0,
        Some(o) => parse_offset(o)?,
    };
    Ok(Weekly {
        days,
        start,
        end,
        offset,
    })
}

/// Parses `time.weekly.days` to a bit set (bit 0 = Monday).
fn parse_days(v: &Value) -> Result<u8, (String, String)> {
    const EXPECTED: &str = "expected a day of the week (\"Mon\" … \"Sun\" or a full name such as \
                            \"Monday\", any case) or \"daily\"";
    let one = |v: &Value, path: String| -> Result<u8, (String, String)> {
        v.as_str()
            .and_then(day_bits)
            .ok_or_else(|| (path, format!("{EXPECTED}, found {}", found(v))))
    };
    match v {
        Value::String(_) => one(v, "time.weekly.days".to_owned()),
        Value::Array(items) if items.is_empty() => Err((
            "time.weekly.days".to_owned(),
            "the list of days is empty; expected at least one day such as [\"Mon\"], or \
             \"daily\""
                .to_owned(),
        )),
        Value::Array(items) => items.iter().enumerate().try_fold(0u8, |acc, (i, item)| {
            Ok(acc | one(item, format!("time.weekly.days[{i}]"))?)
        }),
        other => Err((
            "time.weekly.days".to_owned(),
            format!(
                "expected a list of days such as [\"Mon\", \"Fri\"] or \"daily\", found {}",
                found(other)
            ),
        )),
    }
}

/// The bit(s) of one day name (case-insensitive), or all days for "daily".
fn day_bits(name: &str) -> Option<u8> {
    let bit = match name.to_ascii_lowercase().as_str() {
        "daily" => return Some(0x7f),
        "mon" | "monday" => 0,
        "tue" | "tues" | "tuesday" => 1,
        "wed" | "wednesday" => 2,
        "thu" | "thur" | "thurs" | "thursday" => 3,
        "fri" | "friday" => 4,
        "sat" | "saturday" => 5,
        "sun" | "sunday" => 6,
        _ => return None,
    };
    Some(1 << bit)
}

/// Parses a local time of day "HH:MM" or "HH:MM:SS" to seconds after midnight; "24:00[:00]" is
/// accepted only when `is_end`.
fn parse_clock(v: &Value, path: &str, is_end: bool) -> Result<u32, (String, String)> {
    let fail = |msg: String| Err((path.to_owned(), msg));
    let shape = |v: &Value| {
        format!(
            "expected a local time of day \"HH:MM\" or \"HH:MM:SS\" such as \"09:30\", found {}",
            found(v)
        )
    };
    let Some(s) = v.as_str() else {
        return fail(shape(v));
    };
    let b = s.as_bytes();
    let (h, m, sec) = match (b.len(), digits(b, 0, 2), digits(b, 3, 2)) {
        (5, Some(h), Some(m)) if byte_in(b, 2, b":") => (h, m, 0),
        (8, Some(h), Some(m)) if byte_in(b, 2, b":") && byte_in(b, 5, b":") => {
            match digits(b, 6, 2) {
                Some(sec) => (h, m, sec),
                None => return fail(shape(v)),
            }
        }
        _ => return fail(shape(v)),
    };
    if h == 24 && m == 0 && sec == 0 {
        if is_end {
            return Ok(86_400);
        }
        return fail(format!(
            "found {}, but \"24:00\" is only allowed as the end of the span; expected a start \
             from \"00:00\" to \"23:59:59\"",
            quoted(s)
        ));
    }
    if h > 23 || m > 59 || sec > 59 {
        let allowed = if is_end {
            "\"00:00\" to \"23:59:59\", or \"24:00\""
        } else {
            "\"00:00\" to \"23:59:59\""
        };
        return fail(format!(
            "the time of day {} is out of range; expected {allowed}",
            quoted(s)
        ));
    }
    Ok(h * 3600 + m * 60 + sec)
}

/// Parses `time.weekly.utcOffset` ("Z", "+HH:MM", "-HH:MM") to seconds.
fn parse_offset(v: &Value) -> Result<i32, (String, String)> {
    let path = "time.weekly.utcOffset";
    let shape = || {
        (
            path.to_owned(),
            format!(
                "expected a UTC offset \"Z\" or \"±HH:MM\" such as \"+02:00\" or \"-05:30\", \
                 found {}",
                found(v)
            ),
        )
    };
    let s = v.as_str().ok_or_else(shape)?;
    let b = s.as_bytes();
    if s.eq_ignore_ascii_case("z") {
        return Ok(0);
    }
    let sign = match b.first() {
        Some(b'+') => 1,
        Some(b'-') => -1,
        _ => return Err(shape()),
    };
    let (Some(h), Some(m)) = (digits(b, 1, 2), digits(b, 4, 2)) else {
        return Err(shape());
    };
    if b.len() != 6 || !byte_in(b, 3, b":") {
        return Err(shape());
    }
    if h > 23 || m > 59 {
        return Err((
            path.to_owned(),
            format!(
                "the UTC offset {} is out of range; expected hours 00–23 and minutes 00–59",
                quoted(s)
            ),
        ));
    }
    // h ≤ 23, m ≤ 59: at most 86 340, fits in i32.
    Ok(sign * (h * 3600 + m * 60) as i32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const MON_2026_12_14: f64 = 1_797_206_400.0; // 2026-12-14T00:00:00Z, a Monday
    const H: f64 = 3600.0;
    const D: f64 = 86_400.0;

    fn t(s: &str) -> f64 {
        parse_rfc3339(s).unwrap_or_else(|e| panic!("{s}: {e}"))
    }

    fn err(s: &str) -> String {
        match parse_rfc3339(s) {
            Ok(v) => panic!("{s} parsed as {v}"),
            Err(e) => e,
        }
    }

    fn time_err(v: Value) -> (String, String) {
        match parse_time(&v) {
            Ok(w) => panic!("{v} parsed as {w:?}"),
            Err(e) => e,
        }
    }

    fn weekly(days: u8, start: u32, end: u32, offset: i32) -> TimeWindow {
        TimeWindow {
            start: None,
            end: None,
            weekly: Some(Weekly {
                days,
                start,
                end,
                offset,
            }),
        }
    }

    #[test]
    fn civil_days_known_values_and_round_trip() {
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2000, 3, 1), 11_017);
        assert_eq!(days_from_civil(1969, 12, 31), -1);
        assert_eq!(days_from_civil(0, 1, 1), -719_528);
        assert_eq!(weekday(0), 3); // Thursday
        assert_eq!(weekday(-1), 2); // Wednesday
        assert_eq!(weekday(days_from_civil(2026, 12, 14)), 0); // Monday
        assert_eq!(weekday(days_from_civil(2000, 3, 1)), 2); // Wednesday
        let mut expected = days_from_civil(0, 1, 1);
        for y in 0..=9999 {
            for m in 1..=12 {
                for d in 1..=days_in_month(y, m) {
                    let n = days_from_civil(y, m, d);
                    assert_eq!(n, expected, "{y}-{m}-{d}");
                    assert_eq!(civil_from_days(n), (y, m, d));
                    expected += 1;
                }
            }
        }
        assert_eq!(expected, days_from_civil(10_000, 1, 1));
    }

    #[test]
    fn rfc3339_known_epoch_values() {
        assert_eq!(t("1970-01-01T00:00:00Z"), 0.0);
        assert_eq!(t("2000-03-01T00:00:00Z"), 951_868_800.0);
        assert_eq!(t("2024-02-29T12:00:00Z"), 1_709_208_000.0); // leap day
        assert_eq!(t("2026-12-14T09:30:00Z"), 1_797_240_600.0);
        assert_eq!(t("1969-12-31T23:59:59Z"), -1.0);
        assert_eq!(t("0000-01-01T00:00:00Z"), -62_167_219_200.0);
        assert_eq!(t("0001-01-01T00:00:00Z"), -62_135_596_800.0);
        assert_eq!(t("9999-12-31T23:59:59Z"), 253_402_300_799.0);
        assert_eq!(t("2000-02-29T00:00:00Z"), 951_782_400.0); // divisible by 400: leap
    }

    #[test]
    fn rfc3339_offsets_fractions_and_spellings() {
        let base = 1_797_240_600.0; // 2026-12-14T09:30:00Z
        assert_eq!(t("2026-12-14T11:30:00+02:00"), base);
        assert_eq!(t("2026-12-14T04:00:00-05:30"), base);
        assert_eq!(t("2026-12-14T09:30:00+00:00"), base);
        assert_eq!(t("2026-12-14T09:30:00-00:00"), base);
        assert_eq!(t("2026-12-15T09:29:00+23:59"), base);
        assert_eq!(t("2026-12-14t09:30:00z"), base);
        assert_eq!(t("2026-12-14 09:30:00Z"), base);
        assert_eq!(t("2026-12-14T09:30:00.250+02:00"), base - 2.0 * H + 0.25);
        assert_eq!(t("2026-12-14T09:30:00.5Z"), base + 0.5);
        assert!((t("2026-12-14T09:30:00.123456789Z") - (base + 0.123_456_789)).abs() < 1e-6);
        assert_eq!(t("1969-12-31T23:59:59.75Z"), -0.25);
        // Offsets crossing a day, month and year boundary.
        assert_eq!(t("2027-01-01T01:00:00+02:00"), t("2026-12-31T23:00:00Z"));
    }

    #[test]
    fn rfc3339_leap_second_is_just_before_the_next_minute() {
        let next = t("2017-01-01T00:00:00Z");
        for s in [
            "2016-12-31T23:59:60Z",
            "2016-12-31T23:59:60.999Z",
            "2017-01-01T01:59:60+02:00",
        ] {
            let v = t(s);
            assert!(v < next && v > next - 1e-3, "{s}: {v}");
            assert!(v > t("2016-12-31T23:59:59.999Z"), "{s}");
        }
        // Before the epoch and at it.
        let v = t("1969-12-31T23:59:60Z");
        assert!(v < 0.0 && v > -1e-3);
        let v = t("1969-12-31T23:58:60Z");
        assert!(v < -60.0 && v > -60.001);
    }

    #[test]
    fn rfc3339_rejects_bad_dates_with_messages() {
        let e = err("2023-02-29T00:00:00Z");
        assert!(e.contains("day 29") && e.contains("February 2023") && e.contains("28 days"));
        assert!(e.contains("\"2023-02-29T00:00:00Z\""), "{e}");
        let e = err("1900-02-29T00:00:00Z"); // divisible by 100, not 400
        assert!(e.contains("February 1900"), "{e}");
        assert!(err("2024-02-30T00:00:00Z").contains("29 days"));
        assert!(err("2024-04-31T00:00:00Z").contains("April 2024 (it has 30 days)"));
        assert!(err("2024-01-00T00:00:00Z").contains("day 00"));
        let e = err("2026-13-01T00:00:00Z");
        assert!(e.contains("month 13") && e.contains("01–12"), "{e}");
        assert!(err("2026-00-01T00:00:00Z").contains("month 00"));
        assert!(err("2026-12-14T24:00:00Z").contains("hour 24"));
        assert!(err("2026-12-14T23:60:00Z").contains("minute 60"));
        assert!(err("2026-12-14T23:59:61Z").contains("second 61"));
        let e = err("2026-12-14T09:00:00+24:00");
        assert!(e.contains("UTC offset \"+24:00\" is out of range"), "{e}");
        assert!(err("2026-12-14T09:00:00+02:60").contains("out of range"));
        let e = err("2026-12-14T09:00:00");
        assert!(e.contains("no UTC offset") && e.contains("\"Z\""), "{e}");
        assert!(err("2026-12-14T09:00:00.5").contains("no UTC offset"));
        let e = err("tomorrow");
        assert_eq!(
            e,
            "expected an RFC 3339 date-time such as \"2026-12-14T09:00:00Z\", found \"tomorrow\""
        );
        assert!(err("2026-12-14").contains("a date without a time"));
        for bad in [
            "",
            "2026-12-14T09:00Z",
            "2026-1-14T09:00:00Z",
            "2026/12/14T09:00:00Z",
            "2026-12-14X09:00:00Z",
            "2026-12-14T09:00:00Zjunk",
            "2026-12-14T09:00:00+0200",
            "2026-12-14T09:00:00+02",
            "2026-12-14T09:00:00 Z",
            " 2026-12-14T09:00:00Z",
            "+2026-12-14T09:00:00Z",
            "2026-12-14T09:00:00.+02:00",
            "２０２６-12-14T09:00:00Z",
            "2026-12-14T09:00:00+0é:00",
        ] {
            let e = err(bad);
            assert!(e.contains("expected") || e.contains("digits"), "{bad}: {e}");
        }
        assert!(err("2026-12-14T09:00:00.Z").contains("no digits"));
    }

    #[test]
    fn window_edges_are_half_open() {
        let w =
            parse_time(&json!({"start": "2026-12-14T09:00:00Z", "end": "2026-12-14T17:00:00Z"}))
                .unwrap();
        let (s, e) = (MON_2026_12_14 + 9.0 * H, MON_2026_12_14 + 17.0 * H);
        assert_eq!((w.start, w.end, w.weekly.clone()), (Some(s), Some(e), None));
        assert!(!w.contains(s - 1e-3));
        assert!(w.contains(s));
        assert!(w.contains(s + 4.0 * H));
        assert!(w.contains(e - 1e-3));
        assert!(!w.contains(e));
        assert!(!w.contains(e + D));
        assert!(!w.contains(f64::NAN));
        // Open-ended windows.
        let from = parse_time(&json!({"start": "2026-12-14T09:00:00Z"})).unwrap();
        assert!(!from.contains(s - 1.0) && from.contains(s) && from.contains(1e12));
        let until = parse_time(&json!({"end": "2026-12-14T09:00:00Z"})).unwrap();
        assert!(until.contains(-1e12) && until.contains(s - 1e-3) && !until.contains(s));
        assert!(until.contains(f64::NEG_INFINITY) && !until.contains(f64::INFINITY));
    }

    #[test]
    fn parse_time_errors_name_the_member() {
        let (p, m) = time_err(json!({"start": "2026-12-14T09:00:00Z", "until": "x"}));
        assert_eq!(p, "time.until");
        assert!(m.contains("unknown member \"until\""), "{m}");
        let (p, m) = time_err(json!({"weekly": {"days": "daily", "start": "09:00",
                                                "end": "10:00", "tz": "Europe/Paris"}}));
        assert_eq!(p, "time.weekly.tz");
        assert!(
            m.contains("unknown member \"tz\"") && m.contains("utcOffset"),
            "{m}"
        );
        let (p, m) =
            time_err(json!({"start": "2026-12-14T10:00:00Z", "end": "2026-12-14T09:00:00Z"}));
        assert_eq!(p, "time.end");
        assert!(m.contains("before start \"2026-12-14T10:00:00Z\""), "{m}");
        let (p, m) =
            time_err(json!({"start": "2026-12-14T10:00:00Z", "end": "2026-12-14T12:00:00+02:00"}));
        assert_eq!(p, "time.end");
        assert!(m.contains("same instant"), "{m}");
        let (p, m) = time_err(json!({"start": "tomorrow"}));
        assert_eq!(p, "time.start");
        assert!(
            m.contains("found \"tomorrow\"") && m.contains("2026-12-14T09:00:00Z"),
            "{m}"
        );
        let (p, m) = time_err(json!({"end": 1797206400}));
        assert_eq!(p, "time.end");
        assert!(m.contains("found 1797206400"), "{m}");
        let (p, m) = time_err(json!({}));
        assert_eq!(p, "time");
        assert!(m.contains("empty object"), "{m}");
        let (p, m) = time_err(json!("2026-12-14T09:00:00Z"));
        assert_eq!(p, "time");
        assert!(
            m.contains("expected an object") && m.contains("found \"2026"),
            "{m}"
        );
        let (p, m) = time_err(json!({"weekly": ["Mon"]}));
        assert_eq!(p, "time.weekly");
        assert!(m.contains("found an array"), "{m}");
        let (p, m) = time_err(json!({"weekly": {"days": "daily", "start": "09:00"}}));
        assert_eq!(p, "time.weekly.end");
        assert!(m.contains("missing"), "{m}");
        let (p, _) = time_err(json!({"weekly": {"start": "09:00", "end": "10:00"}}));
        assert_eq!(p, "time.weekly.days");
    }

    #[test]
    fn days_parsing() {
        let days = |d: Value| {
            parse_time(&json!({"weekly": {"days": d, "start": "09:00", "end": "17:00"}}))
                .map(|w| w.weekly.map(|w| w.days))
        };
        assert_eq!(days(json!("daily")), Ok(Some(0x7f)));
        assert_eq!(days(json!("DAILY")), Ok(Some(0x7f)));
        assert_eq!(days(json!(["daily"])), Ok(Some(0x7f)));
        assert_eq!(days(json!(["Mon"])), Ok(Some(0b1)));
        assert_eq!(days(json!(["Sun"])), Ok(Some(0b100_0000)));
        assert_eq!(days(json!("friday")), Ok(Some(0b1_0000)));
        assert_eq!(
            days(json!([
                "Monday", "tUeSdAy", "WED", "thursday", "Fri", "saturday", "SUNDAY"
            ])),
            Ok(Some(0x7f))
        );
        assert_eq!(days(json!(["sat", "Sun", "sat"])), Ok(Some(0b110_0000)));
        let (p, m) = days(json!(["Mon", "Tue", "Funday"])).unwrap_err();
        assert_eq!(p, "time.weekly.days[2]");
        assert!(
            m.contains("found \"Funday\"") && m.contains("\"Mon\""),
            "{m}"
        );
        let (p, m) = days(json!(["Mon", 3])).unwrap_err();
        assert_eq!(p, "time.weekly.days[1]");
        assert!(m.contains("found 3"), "{m}");
        let (p, m) = days(json!([])).unwrap_err();
        assert_eq!(p, "time.weekly.days");
        assert!(m.contains("empty"), "{m}");
        let (p, m) = days(json!("weekdays")).unwrap_err();
        assert_eq!(p, "time.weekly.days");
        assert!(m.contains("found \"weekdays\""), "{m}");
        let (p, _) = days(json!({"Mon": true})).unwrap_err();
        assert_eq!(p, "time.weekly.days");
    }

    #[test]
    fn clock_and_offset_parsing() {
        let w = |start: &str, end: &str, off: Option<&str>| {
            let mut weekly = json!({"days": "daily", "start": start, "end": end});
            if let Some(o) = off {
                weekly["utcOffset"] = json!(o);
            }
            parse_time(&json!({ "weekly": weekly })).map(|w| w.weekly)
        };
        let get = |start: &str, end: &str, off: Option<&str>| {
            w(start, end, off)
                .unwrap()
                .map(|w| (w.start, w.end, w.offset))
        };
        assert_eq!(get("09:30", "17:00:30", None), Some((34_200, 61_230, 0)));
        assert_eq!(get("00:00", "24:00", Some("Z")), Some((0, 86_400, 0)));
        assert_eq!(
            get("22:00", "24:00:00", Some("z")),
            Some((79_200, 86_400, 0))
        );
        assert_eq!(
            get("22:00", "02:00", Some("+02:00")),
            Some((79_200, 7200, 7200))
        );
        assert_eq!(
            get("23:59:59", "00:00", Some("-05:30")),
            Some((86_399, 0, -19_800))
        );
        let (p, m) = w("24:00", "10:00", None).unwrap_err();
        assert_eq!(p, "time.weekly.start");
        assert!(m.contains("only allowed as the end"), "{m}");
        let (p, m) = w("09:00", "25:00", None).unwrap_err();
        assert_eq!(p, "time.weekly.end");
        assert!(m.contains("\"25:00\" is out of range"), "{m}");
        let (p, m) = w("9:00", "10:00", None).unwrap_err();
        assert_eq!(p, "time.weekly.start");
        assert!(
            m.contains("\"HH:MM\"") && m.contains("found \"9:00\""),
            "{m}"
        );
        for bad in [
            "09:60", "09:00:60", "09-00", "09:00:0", "24:01", "0900", "09:00 ",
        ] {
            assert_eq!(
                w("08:00", bad, None).unwrap_err().0,
                "time.weekly.end",
                "{bad}"
            );
        }
        let (p, m) = w("09:00", "09:00:00", None).unwrap_err();
        assert_eq!(p, "time.weekly.end");
        assert!(
            m.contains("same time of day") && m.contains("\"24:00\""),
            "{m}"
        );
        assert_eq!(w("00:00", "00:00", None).unwrap_err().0, "time.weekly.end");
        for bad in [
            "+2",
            "+02",
            "02:00",
            "+24:00",
            "+02:60",
            "UTC",
            "+02:00:00",
            "+0200",
        ] {
            let (p, m) = w("09:00", "10:00", Some(bad)).unwrap_err();
            assert_eq!(p, "time.weekly.utcOffset", "{bad}");
            assert!(m.contains(&format!("\"{bad}\"")), "{bad}: {m}");
        }
    }

    #[test]
    fn schedule_across_midnight_belongs_to_the_starting_day() {
        let w = parse_time(&json!({"weekly": {"days": ["Fri"], "start": "22:00", "end": "02:00"}}))
            .unwrap();
        assert_eq!(w, weekly(0b1_0000, 79_200, 7200, 0));
        let fri = MON_2026_12_14 + 4.0 * D;
        let sat = fri + D;
        assert!(!w.contains(fri + 1.0 * H)); // Friday 01:00: Thursday's span, not scheduled
        assert!(!w.contains(fri + 22.0 * H - 1e-3));
        assert!(w.contains(fri + 22.0 * H)); // start inclusive
        assert!(w.contains(fri + 23.5 * H));
        assert!(w.contains(sat)); // midnight
        assert!(w.contains(sat + 2.0 * H - 1e-3));
        assert!(!w.contains(sat + 2.0 * H)); // end exclusive
        assert!(!w.contains(sat + 22.5 * H)); // Saturday evening
        assert!(!w.contains(sat + D + 1.0 * H)); // Sunday 01:00
                                                 // A week earlier and far in the past.
        assert!(w.contains(fri - 7.0 * D + 23.0 * H));
        let fri_1900 = t("1900-01-05T23:00:00Z"); // a Friday
        assert!(w.contains(fri_1900) && !w.contains(fri_1900 + D));
        // An end at midnight crosses into nothing.
        let to_midnight = weekly(0b1_0000, 79_200, 0, 0);
        assert!(to_midnight.contains(fri + 23.9 * H) && !to_midnight.contains(sat));
        assert!(!w.contains(f64::INFINITY) && !w.contains(f64::NAN));
    }

    #[test]
    fn schedule_in_local_time_depends_on_the_offset() {
        let at = |off: &str| {
            parse_time(
                &json!({"weekly": {"days": ["Mon"], "start": "09:00", "end": "17:00",
                                          "utcOffset": off}}),
            )
            .unwrap()
        };
        let plus2 = at("+02:00");
        let utc = at("Z");
        let minus = at("-05:30");
        // Monday 07:30Z is 09:30 in +02:00, 07:30 in UTC, 02:00 in -05:30.
        let i = MON_2026_12_14 + 7.5 * H;
        assert!(plus2.contains(i) && !utc.contains(i) && !minus.contains(i));
        // Monday 16:00Z: 18:00 in +02:00 (closed), 16:00 UTC (open), 10:30 in -05:30 (open).
        let i = MON_2026_12_14 + 16.0 * H;
        assert!(!plus2.contains(i) && utc.contains(i) && minus.contains(i));
        // Exact edges in +02:00: 07:00Z opens, 15:00Z closes.
        assert!(plus2.contains(MON_2026_12_14 + 7.0 * H));
        assert!(!plus2.contains(MON_2026_12_14 + 7.0 * H - 1e-3));
        assert!(!plus2.contains(MON_2026_12_14 + 15.0 * H));
        // A local Monday that is still Sunday in UTC: 01:00 local in +14:00-ish offsets.
        let east = weekly(0b1, 0, 7200, 13 * 3600);
        assert!(east.contains(MON_2026_12_14 - 12.0 * H)); // Sunday 12:00Z = Monday 01:00 local
        assert!(!east.contains(MON_2026_12_14 + 1.0 * H)); // Monday 01:00Z = Monday 14:00 local
                                                           // And the other way: a local Sunday 23:00 in -05:30 is Monday 04:30Z.
        let west = weekly(0b100_0000, 82_800, 86_400, -19_800);
        assert!(west.contains(MON_2026_12_14 + 4.5 * H));
        assert!(!west.contains(MON_2026_12_14 + 5.5 * H));
    }

    #[test]
    fn window_and_schedule_must_both_hold() {
        let w = parse_time(
            &json!({"start": "2026-12-15T12:00:00Z", "end": "2026-12-17T00:00:00Z",
                                   "weekly": {"days": "daily", "start": "09:00", "end": "17:00"}}),
        )
        .unwrap();
        let tue = MON_2026_12_14 + D;
        assert!(!w.contains(MON_2026_12_14 + 10.0 * H)); // schedule yes, window no
        assert!(!w.contains(tue + 10.0 * H)); // before the window start
        assert!(w.contains(tue + 12.0 * H));
        assert!(!w.contains(tue + 18.0 * H)); // window yes, schedule no
        assert!(w.contains(tue + D + 16.0 * H));
        assert!(!w.contains(tue + 2.0 * D + 10.0 * H)); // after the window end
    }

    #[test]
    fn changes_of_a_window() {
        let w =
            parse_time(&json!({"start": "2026-12-14T09:00:00Z", "end": "2026-12-14T17:00:00Z"}))
                .unwrap();
        let (s, e) = (MON_2026_12_14 + 9.0 * H, MON_2026_12_14 + 17.0 * H);
        assert_eq!(w.changes_between(s - D, e + D, 10), vec![s, e]);
        assert_eq!(w.changes_between(s, e, 10), vec![s, e]); // both ends inclusive
        assert_eq!(w.changes_between(s + 1.0, e, 10), vec![e]);
        assert_eq!(w.changes_between(s + 1.0, e - 1.0, 10), Vec::<f64>::new());
        assert_eq!(w.changes_between(s - D, e + D, 1), vec![s]);
        assert_eq!(w.changes_between(s - D, e + D, 0), Vec::<f64>::new());
        assert_eq!(w.changes_between(e, s, 10), Vec::<f64>::new()); // t0 > t1
        assert_eq!(
            w.changes_between(f64::NEG_INFINITY, f64::INFINITY, 10),
            vec![s, e]
        );
        let open = TimeWindow {
            start: None,
            end: Some(e),
            weekly: None,
        };
        assert_eq!(open.changes_between(0.0, 1e10, 10), vec![e]);
        let always = TimeWindow {
            start: None,
            end: None,
            weekly: None,
        };
        assert!(always
            .changes_between(f64::NEG_INFINITY, f64::INFINITY, 10)
            .is_empty());
    }

    /// Every returned instant really flips `contains`, and nothing flips in between.
    fn check_flips(w: &TimeWindow, t0: f64, t1: f64, changes: &[f64]) {
        for c in changes {
            assert_ne!(w.contains(*c), w.contains(c - 1e-3), "no change at {c}");
        }
        let mut probes = vec![t0];
        let mut x = t0;
        while x < t1 {
            x += 900.0; // every quarter hour
            probes.push(x.min(t1));
        }
        for pair in probes.windows(2) {
            let inside = changes
                .iter()
                .filter(|&&c| c > pair[0] && c <= pair[1])
                .count();
            let flipped = w.contains(pair[0]) != w.contains(pair[1]);
            assert_eq!(
                flipped,
                inside % 2 == 1,
                "between {} and {}",
                pair[0],
                pair[1]
            );
        }
    }

    #[test]
    fn changes_of_a_schedule_over_a_week() {
        // Monday to Friday, 09:00–17:00 in +02:00, over the local week starting Monday 00:00.
        let w = parse_time(
            &json!({"weekly": {"days": ["Mon", "Tue", "Wed", "Thu", "Fri"],
                                              "start": "09:00", "end": "17:00",
                                              "utcOffset": "+02:00"}}),
        )
        .unwrap();
        let t0 = MON_2026_12_14 - 2.0 * H; // Monday 00:00 local
        let t1 = t0 + 7.0 * D;
        let got = w.changes_between(t0, t1, 100);
        let expected: Vec<f64> = (0..5)
            .flat_map(|d| {
                let day = MON_2026_12_14 + f64::from(d) * D;
                [day + 7.0 * H, day + 15.0 * H] // 09:00 and 17:00 local in UTC
            })
            .collect();
        assert_eq!(got, expected);
        check_flips(&w, t0, t1, &got);
        assert_eq!(w.changes_between(t0, t1, 3), expected[..3].to_vec());
        // Boundaries exactly at t0 or t1 are included.
        assert_eq!(
            w.changes_between(expected[0], expected[1], 10),
            expected[..2].to_vec()
        );

        // Across midnight: Friday 22:00 – Saturday 02:00 UTC.
        let w = weekly(0b1_0000, 79_200, 7200, 0);
        let got = w.changes_between(MON_2026_12_14, MON_2026_12_14 + 7.0 * D, 100);
        let fri = MON_2026_12_14 + 4.0 * D;
        assert_eq!(got, vec![fri + 22.0 * H, fri + 26.0 * H]);
        check_flips(&w, MON_2026_12_14, MON_2026_12_14 + 7.0 * D, &got);
        // A range starting after midnight, inside Friday's span, still sees its end.
        let sat = fri + D;
        assert_eq!(
            w.changes_between(sat + H, sat + 3.0 * H, 10),
            vec![sat + 2.0 * H]
        );

        // Touching days merge: Mon and Tue all day change only at Mon 00:00 and Wed 00:00.
        let w = weekly(0b11, 0, 86_400, 0);
        let got = w.changes_between(MON_2026_12_14 - D, MON_2026_12_14 + 6.0 * D, 100);
        assert_eq!(got, vec![MON_2026_12_14, MON_2026_12_14 + 2.0 * D]);
        // The midnight between them is no change, even at the start of the range.
        let tue = MON_2026_12_14 + D;
        assert_eq!(w.changes_between(tue, tue + 3.0 * D, 10), vec![tue + D]);
        assert_eq!(
            w.changes_between(tue - 3.0 * D, tue, 10),
            vec![MON_2026_12_14]
        );
        // Every day, all day: never changes; no day at all: never active.
        let always = weekly(0x7f, 0, 86_400, 3600);
        assert!(always.changes_between(-1e12, 1e12, 100).is_empty());
        let daily_24h = weekly(0x7f, 36_000, 36_000, 0);
        assert!(daily_24h.changes_between(-1e12, 1e12, 100).is_empty());
        assert!(weekly(0, 0, 3600, 0)
            .changes_between(-1e12, 1e12, 100)
            .is_empty());
        // Unbounded ranges are fine when `max` bounds the output.
        let w = weekly(0b1, 0, 3600, 0);
        assert_eq!(
            w.changes_between(f64::NEG_INFINITY, f64::INFINITY, 4).len(),
            4
        );
        let from_now = w.changes_between(MON_2026_12_14 - 1.0, f64::INFINITY, 2);
        assert_eq!(from_now, vec![MON_2026_12_14, MON_2026_12_14 + H]);
    }

    #[test]
    fn changes_of_a_schedule_clipped_by_a_window() {
        // Daily 09:00–17:00 UTC, window from Tuesday 12:00 to Thursday 10:00.
        let w = parse_time(
            &json!({"start": "2026-12-15T12:00:00Z", "end": "2026-12-17T10:00:00Z",
                                   "weekly": {"days": "daily", "start": "09:00", "end": "17:00"}}),
        )
        .unwrap();
        let tue = MON_2026_12_14 + D;
        let t0 = MON_2026_12_14;
        let t1 = MON_2026_12_14 + 7.0 * D;
        let got = w.changes_between(t0, t1, 100);
        let expected = vec![
            tue + 12.0 * H, // window opens inside Tuesday's span
            tue + 17.0 * H,
            tue + D + 9.0 * H,
            tue + D + 17.0 * H,
            tue + 2.0 * D + 9.0 * H,
            tue + 2.0 * D + 10.0 * H, // window closes inside Thursday's span
        ];
        assert_eq!(got, expected);
        check_flips(&w, t0, t1, &got);
        // A window end outside the schedule is not a change.
        let w = parse_time(
            &json!({"start": "2026-12-15T20:00:00Z", "end": "2026-12-16T20:00:00Z",
                                   "weekly": {"days": "daily", "start": "09:00", "end": "17:00"}}),
        )
        .unwrap();
        let got = w.changes_between(t0, t1, 100);
        assert_eq!(got, vec![tue + D + 9.0 * H, tue + D + 17.0 * H]);
        check_flips(&w, t0, t1, &got);
        // Range entirely outside the window: nothing.
        assert!(w.changes_between(t1, t1 + D, 100).is_empty());
    }
}
