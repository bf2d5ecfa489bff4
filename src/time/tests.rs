//! Tests of time windows, the calendar and RFC 3339 date-times.

use super::civil::{civil_from_days, days_from_civil, days_in_month, weekday};
use super::*;

const MON_2026_12_14: f64 = 1_797_206_400.0; // 2026-12-14T00:00:00Z, a Monday
const H: f64 = 3600.0;
const D: f64 = 86_400.0;

fn t(s: &str) -> f64 {
    parse_rfc3339(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn err(s: &str) -> String {
    match parse_rfc3339(s) {
        Ok(v) => panic!("{s} parsed as {v}"),
        Err(e) => e.to_string(),
    }
}

/// The window from `start` to `end` (RFC 3339; `None`: unbounded), within `weekly`.
fn window(start: Option<&str>, end: Option<&str>, weekly: Option<Weekly>) -> TimeWindow {
    TimeWindow {
        start: start.map(t),
        end: end.map(t),
        weekly,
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
            zone: None,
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
    let w = window(
        Some("2026-12-14T09:00:00Z"),
        Some("2026-12-14T17:00:00Z"),
        None,
    );
    let (s, e) = (MON_2026_12_14 + 9.0 * H, MON_2026_12_14 + 17.0 * H);
    assert_eq!((w.start, w.end), (Some(s), Some(e)));
    assert!(!w.contains(s - 1e-3));
    assert!(w.contains(s));
    assert!(w.contains(s + 4.0 * H));
    assert!(w.contains(e - 1e-3));
    assert!(!w.contains(e));
    assert!(!w.contains(e + D));
    assert!(!w.contains(f64::NAN));
    // Open-ended windows.
    let from = window(Some("2026-12-14T09:00:00Z"), None, None);
    assert!(!from.contains(s - 1.0) && from.contains(s) && from.contains(1e12));
    let until = window(None, Some("2026-12-14T09:00:00Z"), None);
    assert!(until.contains(-1e12) && until.contains(s - 1e-3) && !until.contains(s));
    assert!(until.contains(f64::NEG_INFINITY) && !until.contains(f64::INFINITY));
}

#[test]
fn schedule_across_midnight_belongs_to_the_starting_day() {
    // Fridays 22:00–02:00 UTC.
    let w = weekly(0b1_0000, 79_200, 7200, 0);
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
    // Mondays 09:00–17:00 local time.
    let at = |offset: i32| weekly(0b1, 32_400, 61_200, offset);
    let plus2 = at(7200);
    let utc = at(0);
    let minus = at(-19_800);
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
    let w = window(
        Some("2026-12-15T12:00:00Z"),
        Some("2026-12-17T00:00:00Z"),
        weekly(0x7f, 32_400, 61_200, 0).weekly,
    );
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
    let w = window(
        Some("2026-12-14T09:00:00Z"),
        Some("2026-12-14T17:00:00Z"),
        None,
    );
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
    let w = weekly(0b1_1111, 32_400, 61_200, 7200);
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
    let daily = || weekly(0x7f, 32_400, 61_200, 0).weekly;
    let w = window(
        Some("2026-12-15T12:00:00Z"),
        Some("2026-12-17T10:00:00Z"),
        daily(),
    );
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
    let w = window(
        Some("2026-12-15T20:00:00Z"),
        Some("2026-12-16T20:00:00Z"),
        daily(),
    );
    let got = w.changes_between(t0, t1, 100);
    assert_eq!(got, vec![tue + D + 9.0 * H, tue + D + 17.0 * H]);
    check_flips(&w, t0, t1, &got);
    // Range entirely outside the window: nothing.
    assert!(w.changes_between(t1, t1 + D, 100).is_empty());
}
