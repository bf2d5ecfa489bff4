//! `properties.time` → [`TimeWindow`]: the grammar of a feature's time window and weekly
//! schedule (format §7). What the windows mean, and RFC 3339 date-times, are `crate::time`'s.
//!
//! ```json
//! "time": { "start": "2026-12-14T00:00:00Z", "end": "2027-01-10T00:00:00Z",
//!           "weekly": { "days": ["Mon", "Tue", "Fri"], "start": "22:00", "end": "02:00",
//!                       "utcOffset": "+01:00" } }
//! ```
//!
//! `weekly.timeZone` (an IANA name, instead of `utcOffset`) is read in `zone.rs`.

use crate::error::quoted;
use crate::time::{byte_in, digits, parse_rfc3339, TimeWindow, Weekly, RFC3339_EXAMPLE};
use serde_json::Value;

mod zone;

pub(crate) use zone::missing_tables;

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
            Some(Value::String(s)) => parse_rfc3339(s)
                .map(Some)
                .map_err(|e| (path, e.to_string())),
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
    if let Some(name) = map.keys().find(|k| {
        !matches!(
            k.as_str(),
            "days" | "start" | "end" | "utcOffset" | "timeZone"
        )
    }) {
        return Err((
            format!("time.weekly.{name}"),
            format!(
                "unknown member {}; expected \"days\", \"start\", \"end\", \"utcOffset\" or \
                 \"timeZone\"",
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
        zone: zone::parse_zone(map)?,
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
mod tests;
