//! `properties.time` → [`TimeWindow`]: the grammar of a feature's time window and weekly
//! schedule (format §7). What the windows mean, and RFC 3339 date-times, are `crate::time`'s.
//!
//! ```json
//! "time": { "start": "2026-12-14T00:00:00Z", "end": "2027-01-10T00:00:00Z",
//!           "weekly": { "days": ["Mon", "Tue", "Fri"], "start": "22:00", "end": "02:00",
//!                       "utcOffset": "+01:00" } }
//! ```

use crate::error::quoted;
use crate::time::{byte_in, digits, parse_rfc3339, TimeWindow, Weekly, RFC3339_EXAMPLE};
use serde_json::Value;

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

    fn time_err(v: Value) -> (String, String) {
        match parse_time(&v) {
            Ok(w) => panic!("{v} parsed as {w:?}"),
            Err(e) => e,
        }
    }

    #[test]
    fn windows_and_schedules_read_as_their_instants() {
        let w =
            parse_time(&json!({"start": "2026-12-14T09:00:00Z", "end": "2026-12-14T17:00:00Z"}))
                .unwrap();
        let (s, e) = (MON_2026_12_14 + 9.0 * H, MON_2026_12_14 + 17.0 * H);
        assert_eq!((w.start, w.end, w.weekly.clone()), (Some(s), Some(e), None));
        let from = parse_time(&json!({"start": "2026-12-14T09:00:00Z"})).unwrap();
        assert_eq!((from.start, from.end), (Some(s), None));
        let w = parse_time(&json!({"weekly": {"days": ["Fri"], "start": "22:00", "end": "02:00"}}))
            .unwrap();
        let fri_22_to_02 = Weekly {
            days: 0b1_0000,
            start: 79_200,
            end: 7200,
            offset: 0,
        };
        assert_eq!(
            w,
            TimeWindow {
                start: None,
                end: None,
                weekly: Some(fri_22_to_02)
            }
        );
        let w = parse_time(
            &json!({"weekly": {"days": ["Mon"], "start": "09:00", "end": "17:00",
                                              "utcOffset": "-05:30"}}),
        )
        .unwrap();
        assert_eq!(w.weekly.map(|w| w.offset), Some(-19_800));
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
}
