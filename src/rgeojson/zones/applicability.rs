//! A zone's applicability → [`Applicability`] (format §9.5): ED-318 `limitedApplicability`,
//! ED-269 `applicability` (`permanent`, `startDateTime`, `endDateTime`, `schedule` or
//! `dailyPeriod` with `day`, `startTime`, `endTime`, and ED-318's `startEvent`, `endEvent`).

use super::{found, Members};
use crate::error::Issue;
use crate::time::sun::SunEvent;
use crate::time::{parse_rfc3339, Applicability, Daily, DayTime, Period};
use serde_json::Value;

const DAYS: [&str; 7] = ["MON", "TUE", "WED", "THU", "FRI", "SAT", "SUN"];

/// The periods of the array at `key` of `m` (absent or `null`: `None`, always applicable) at
/// the zone's position.
pub fn applicability(
    m: &Members,
    key: &str,
    (lon, lat): (f64, f64),
) -> Result<Option<Applicability>, Issue> {
    let Some(list) = m.array(key)? else {
        return Ok(None);
    };
    let mut periods = Vec::with_capacity(list.len());
    for (i, item) in list.iter().enumerate() {
        let p = Members::object(item, format!("{}.{key}[{i}]", m.path))?;
        match period(&p)? {
            Some(period) => periods.push(period),
            None => return Ok(None), // permanent: always applicable
        }
    }
    if periods.is_empty() {
        return Ok(None);
    }
    Ok(Some(Applicability { periods, lon, lat }))
}

/// One period; `None` when it is permanent (`"permanent": "YES"`).
fn period(p: &Members) -> Result<Option<Period>, Issue> {
    match p.get("permanent") {
        None | Some(Value::Null) => {}
        Some(Value::String(s)) if s == "YES" => return Ok(None),
        Some(Value::String(s)) if s == "NO" => {}
        Some(other) => {
            return Err(p.issue(
                "permanent",
                format!("expected \"YES\" or \"NO\", found {}", found(other)),
            ))
        }
    }
    let start = date_time(p, "startDateTime")?;
    let end = date_time(p, "endDateTime")?;
    if let (Some(s), Some(e)) = (start, end) {
        if s >= e {
            return Err(p.issue("endDateTime", "the end is not after the start"));
        }
    }
    let key = if p.get("dailyPeriod").is_some() {
        "dailyPeriod"
    } else {
        "schedule"
    };
    let mut daily = Vec::new();
    for (i, item) in p.array(key)?.unwrap_or(&[]).iter().enumerate() {
        let s = Members::object(item, format!("{}.{key}[{i}]", p.path))?;
        daily.push(span(&s)?);
    }
    Ok(Some(Period { start, end, daily }))
}

fn date_time(p: &Members, key: &str) -> Result<Option<f64>, Issue> {
    match p.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => parse_rfc3339(s)
            .map(Some)
            .map_err(|e| p.issue(key, e.to_string())),
        Some(other) => Err(p.issue(
            key,
            format!("expected an RFC 3339 date-time, found {}", found(other)),
        )),
    }
}

/// One daily span: `day` (`MON` … `SUN`, `ANY`), its start (`startEvent` or `startTime`,
/// default midnight) and end (`endEvent` or `endTime`, default midnight after).
fn span(s: &Members) -> Result<Daily, Issue> {
    let days = days(s)?;
    let start = day_time(s, "startEvent", "startTime", 0)?;
    let end = day_time(s, "endEvent", "endTime", 86_400)?;
    let offset = match (start, end) {
        (DayTime::Clock { offset, .. }, _) | (_, DayTime::Clock { offset, .. }) => offset,
        _ => 0,
    };
    if start == end {
        return Err(s.issue(
            "endTime",
            "the span's end equals its start: it covers no time",
        ));
    }
    Ok(Daily {
        days,
        start,
        end,
        offset,
    })
}

fn days(s: &Members) -> Result<u8, Issue> {
    let list = s
        .array("day")?
        .ok_or_else(|| s.whole("a schedule needs \"day\": [\"MON\" … \"SUN\" or \"ANY\"]"))?;
    if list.is_empty() {
        return Err(s.issue("day", "no day: expected \"MON\" … \"SUN\" or \"ANY\""));
    }
    let mut bits = 0u8;
    for (i, d) in list.iter().enumerate() {
        let bit = match d {
            Value::String(n) if n == "ANY" => 0x7f,
            Value::String(n) => DAYS.iter().position(|k| k == n).map_or(0, |k| 1 << k),
            _ => 0,
        };
        if bit == 0 {
            return Err(Issue {
                severity: crate::error::Severity::Error,
                path: format!("{}.day[{i}]", s.path),
                message: format!(
                    "expected one of {} or \"ANY\", found {}",
                    DAYS.join(", "),
                    found(d)
                ),
            });
        }
        bits |= bit;
    }
    Ok(bits)
}

/// A solar event (`event_key`) or a clock time (`time_key`); neither: `default` seconds UTC.
fn day_time(s: &Members, event_key: &str, time_key: &str, default: u32) -> Result<DayTime, Issue> {
    match s.get(event_key) {
        None | Some(Value::Null) => {}
        Some(Value::String(n)) => {
            return SunEvent::from_name(n).map(DayTime::Sun).ok_or_else(|| {
                s.issue(
                    event_key,
                    format!(
                        "unknown event {}; expected \"BMCT\", \"SR\", \"SS\" or \"EECT\"",
                        found(&Value::String(n.clone()))
                    ),
                )
            })
        }
        Some(other) => {
            return Err(s.issue(
                event_key,
                format!(
                    "expected \"BMCT\", \"SR\", \"SS\" or \"EECT\", found {}",
                    found(other)
                ),
            ))
        }
    }
    match s.get(time_key) {
        None | Some(Value::Null) => Ok(DayTime::Clock { seconds: default, offset: 0 }),
        Some(Value::String(t)) => clock(t).ok_or_else(|| {
            s.issue(time_key, format!("expected a time \"HH:MM:SS\" with \"Z\" or an offset (\"16:00:00Z\", \"08:30:00+01:00\"), found {}", found(&Value::String(t.clone()))))
        }),
        Some(other) => Err(s.issue(time_key, format!("expected a time \"HH:MM:SS\", found {}", found(other)))),
    }
}

/// `HH:MM[:SS[.fff]]` then `Z`, `±HH:MM` or nothing (UTC); `24:00` allowed.
fn clock(text: &str) -> Option<DayTime> {
    let (time, offset) = match text.find(['Z', 'z', '+', '-']) {
        Some(i) => (&text[..i], offset(&text[i..])?),
        None => (text, 0),
    };
    let mut fields = time.split(':');
    let h: u32 = two_digits(fields.next()?)?;
    let m: u32 = two_digits(fields.next()?)?;
    let s: u32 = match fields.next() {
        Some(sec) => two_digits(sec.split('.').next()?)?,
        None => 0,
    };
    let seconds = h * 3600 + m * 60 + s;
    if fields.next().is_some() || m > 59 || s > 59 || seconds > 86_400 {
        return None;
    }
    Some(DayTime::Clock { seconds, offset })
}

fn two_digits(t: &str) -> Option<u32> {
    (t.len() == 2 && t.bytes().all(|b| b.is_ascii_digit())).then(|| t.parse().ok())?
}

/// `Z` → 0; `±HH:MM` → seconds.
fn offset(t: &str) -> Option<i32> {
    if t.eq_ignore_ascii_case("z") {
        return Some(0);
    }
    let sign = if t.starts_with('-') { -1 } else { 1 };
    let (h, m) = t.get(1..)?.split_once(':')?;
    let (h, m) = (two_digits(h)?, two_digits(m)?);
    (h <= 23 && m <= 59).then(|| sign * (h * 3600 + m * 60) as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_times_read_with_offsets() {
        assert_eq!(
            clock("16:00:00Z"),
            Some(DayTime::Clock {
                seconds: 57_600,
                offset: 0
            })
        );
        assert_eq!(
            clock("23:59:59.00Z"),
            Some(DayTime::Clock {
                seconds: 86_399,
                offset: 0
            })
        );
        assert_eq!(
            clock("08:30+01:00"),
            Some(DayTime::Clock {
                seconds: 30_600,
                offset: 3600
            })
        );
        assert_eq!(
            clock("08:30:00-05:00"),
            Some(DayTime::Clock {
                seconds: 30_600,
                offset: -18_000
            })
        );
        assert_eq!(
            clock("24:00"),
            Some(DayTime::Clock {
                seconds: 86_400,
                offset: 0
            })
        );
        for bad in ["8:30", "25:00", "12:60", "noon", "12:00:00+1", "24:01"] {
            assert_eq!(clock(bad), None, "{bad}");
        }
    }
}
