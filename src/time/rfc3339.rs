//! RFC 3339 date-times → seconds since the epoch, with typed errors.

use super::civil::{days_from_civil, days_in_month, MONTHS};
use super::DAY;
use crate::error::quoted;
use std::fmt;

/// The example quoted in date-time error messages.
pub(crate) const RFC3339_EXAMPLE: &str = "\"2026-12-14T09:00:00Z\"";

/// Why a text is not an RFC 3339 date-time ([`parse_rfc3339`]); each holds the text, and
/// `Display` says what was found and what is expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TimeError {
    /// Not of the shape `YYYY-MM-DDTHH:MM:SS[.fraction](Z|±HH:MM)`.
    Shape(String),
    /// A date without a time.
    DateOnly(String),
    /// A `.` without digits after it.
    EmptyFraction(String),
    /// Neither `Z` nor `±HH:MM` at the end.
    NoOffset(String),
    /// The UTC offset `offset` has hours above 23 or minutes above 59.
    OffsetRange { offset: String, text: String },
    /// The month, hour, minute or second (`field`) is outside `allowed`.
    FieldRange {
        field: &'static str,
        value: u32,
        allowed: &'static str,
        text: String,
    },
    /// The month (1–12) of `year` has no day `day`: it has `days`.
    DayRange {
        day: u32,
        month: u32,
        year: i64,
        days: u32,
        text: String,
    },
}

impl fmt::Display for TimeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimeError::Shape(s) => write!(
                f,
                "expected an RFC 3339 date-time such as {RFC3339_EXAMPLE}, found {}",
                quoted(s)
            ),
            TimeError::DateOnly(s) => write!(
                f,
                "{} is a date without a time; expected an RFC 3339 date-time such as \
                 {RFC3339_EXAMPLE}",
                quoted(s)
            ),
            TimeError::EmptyFraction(s) => write!(
                f,
                "the fraction of a second after '.' has no digits in {}; expected e.g. \
                 \"2026-12-14T09:30:00.250Z\"",
                quoted(s)
            ),
            TimeError::NoOffset(s) => write!(
                f,
                "{} has no UTC offset; expected \"Z\" or \"±HH:MM\" at the end, as in \
                 {RFC3339_EXAMPLE} or \"2026-12-14T11:00:00+02:00\"",
                quoted(s)
            ),
            TimeError::OffsetRange { offset, text } => write!(
                f,
                "the UTC offset {} is out of range (hours 00–23, minutes 00–59) in {}",
                quoted(offset),
                quoted(text)
            ),
            TimeError::FieldRange {
                field,
                value,
                allowed,
                text,
            } => write!(
                f,
                "{field} {value:02} is out of range ({allowed}) in {}",
                quoted(text)
            ),
            TimeError::DayRange {
                day,
                month,
                year,
                days,
                text,
            } => {
                let name = (*month as usize)
                    .checked_sub(1)
                    .and_then(|m| MONTHS.get(m))
                    .copied()
                    .unwrap_or("?");
                write!(
                    f,
                    "day {day:02} is out of range for {name} {year:04} (it has {days} days) in {}",
                    quoted(text)
                )
            }
        }
    }
}

impl std::error::Error for TimeError {}

/// `n` ASCII digits at `b[i..i + n]` as a number.
pub(crate) fn digits(b: &[u8], i: usize, n: usize) -> Option<u32> {
    let s = b.get(i..i + n)?;
    s.iter().try_fold(0u32, |acc, &c| {
        c.is_ascii_digit().then(|| acc * 10 + u32::from(c - b'0'))
    })
}

/// Whether `b[i]` is one of `set`.
pub(crate) fn byte_in(b: &[u8], i: usize, set: &[u8]) -> bool {
    b.get(i).is_some_and(|c| set.contains(c))
}

/// Parses one RFC 3339 date-time ("2026-12-14T09:30:00Z", "2026-12-14T09:30:00.250+02:00",
/// lowercase t/z accepted, a space instead of T accepted) to seconds since the epoch. Validate
/// ranges (month 1–12, day within the month incl. leap years, hour 0–23, minute 0–59, second
/// 0–60 with 60 treated as 59.999…, offset hours ≤ 23). Years 0000–9999.
///
/// A leap second (`:60`, with any fraction) maps to the largest `f64` before the next minute,
/// so it still falls inside a window ending at that minute. `-00:00` is read as UTC. An error
/// says what was found and what is expected ([`TimeError`]'s `Display`).
pub fn parse_rfc3339(s: &str) -> Result<f64, TimeError> {
    let b = s.as_bytes();
    let shape = || TimeError::Shape(s.to_owned());
    // YYYY-MM-DDTHH:MM:SS
    let (Some(year), Some(month), Some(day)) = (digits(b, 0, 4), digits(b, 5, 2), digits(b, 8, 2))
    else {
        return Err(shape());
    };
    if !byte_in(b, 4, b"-") || !byte_in(b, 7, b"-") {
        return Err(shape());
    }
    if b.len() == 10 {
        return Err(TimeError::DateOnly(s.to_owned()));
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
            return Err(TimeError::EmptyFraction(s.to_owned()));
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
        None => return Err(TimeError::NoOffset(s.to_owned())),
        Some(b'Z' | b'z') if b.len() == i + 1 => 0i64,
        Some(&sign @ (b'+' | b'-')) if b.len() == i + 6 && byte_in(b, i + 3, b":") => {
            let (Some(oh), Some(om)) = (digits(b, i + 1, 2), digits(b, i + 4, 2)) else {
                return Err(shape());
            };
            if oh > 23 || om > 59 {
                return Err(TimeError::OffsetRange {
                    offset: s.get(i..).unwrap_or_default().to_owned(),
                    text: s.to_owned(),
                });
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
    let range = |field: &'static str, value: u32, allowed: &'static str| {
        Err(TimeError::FieldRange {
            field,
            value,
            allowed,
            text: s.to_owned(),
        })
    };
    if !(1..=12).contains(&month) {
        return range("month", month, "01–12");
    }
    let year = i64::from(year);
    let dim = days_in_month(year, month);
    if day == 0 || day > dim {
        return Err(TimeError::DayRange {
            day,
            month,
            year,
            days: dim,
            text: s.to_owned(),
        });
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
