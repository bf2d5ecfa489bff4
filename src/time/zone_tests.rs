//! Schedules in a zone across daylight-saving changes: the readings of skipped and repeated
//! local times, the conservative rule outside the table, and the changes between instants.

use super::super::{parse_rfc3339, TimeWindow, Weekly};
use super::{Zone, ZoneTable, ZONE_MARGIN};
use std::sync::Arc;

fn at(s: &str) -> f64 {
    parse_rfc3339(s).unwrap()
}

/// America/Indiana/Indianapolis in 2026: EST, EDT from 8 March 07:00 UTC, EST from 1 November
/// 06:00 UTC.
fn indianapolis() -> ZoneTable {
    let (spring, fall) = (at("2026-03-08T07:00:00Z"), at("2026-11-01T06:00:00Z"));
    ZoneTable::new(&[
        (at("2026-01-01T00:00:00Z"), spring, -5 * 3600),
        (spring, fall, -4 * 3600),
        (fall, at("2027-01-01T00:00:00Z"), -5 * 3600),
    ])
    .unwrap()
}

/// `days`, `start`–`end` (local seconds) in `zone`, with or without its table.
fn zoned(days: u8, start: u32, end: u32, table: Option<ZoneTable>) -> TimeWindow {
    let zone = Zone {
        name: Arc::from("America/Indiana/Indianapolis"),
        table: table.map(Arc::new),
    };
    TimeWindow {
        start: None,
        end: None,
        weekly: Some(Weekly {
            days,
            start,
            end,
            offset: 0,
            zone: Some(zone),
        }),
    }
}

const SAT: u8 = 1 << 5;
const SUN: u8 = 1 << 6;

fn hm(h: u32, m: u32) -> u32 {
    h * 3600 + m * 60
}

#[test]
fn tables_are_checked() {
    let ok = ZoneTable::from_millis(&[[0.0, 3.6e6, 60.0], [3.6e6, 7.2e6, 120.0]]).unwrap();
    assert_eq!(ok.span(), (0.0, 7200.0));
    assert_eq!(
        (ok.offset_at(0.0), ok.offset_at(3599.9)),
        (Some(3600), Some(3600))
    );
    assert_eq!(
        (ok.offset_at(3600.0), ok.offset_at(7200.0)),
        (Some(7200), None)
    );
    assert_eq!(ok.offset_at(-1.0), None);
    let err = |rows: &[[f64; 3]]| ZoneTable::from_millis(rows).unwrap_err();
    assert!(err(&[]).contains("at least one interval"));
    assert_eq!(
        err(&[[1.0, 1.0, 0.0]]),
        "interval 0: expected finite times, from before to"
    );
    assert!(err(&[[0.0, f64::NAN, 0.0]]).contains("from before to"));
    let gap = err(&[[0.0, 1000.0, 0.0], [2000.0, 3000.0, 0.0]]);
    assert_eq!(
        gap,
        "interval 1: it does not start where the interval before it ends (they \
         must follow each other)"
    );
    for bad in [1440.0, -1440.0, f64::INFINITY, f64::NAN] {
        assert!(err(&[[0.0, 1000.0, bad]]).contains("below a day"), "{bad}");
    }
    let named = ZoneTable::by_name(&[("A".into(), vec![[0.0, 1.0, 0.0]]), ("B".into(), vec![])]);
    assert_eq!(
        named.unwrap_err(),
        "B: expected at least one interval [fromMs, toMs, offsetMinutes]"
    );
}

#[test]
fn a_table_determines_a_week_inside_its_ends() {
    let t = indianapolis();
    let (from, to) = t.span();
    assert!(!t.determines(from + ZONE_MARGIN - 1.0));
    assert!(t.determines(from + ZONE_MARGIN));
    assert!(t.determines(to - ZONE_MARGIN - 1.0));
    assert!(!t.determines(to - ZONE_MARGIN));
}

#[test]
fn saturday_night_across_the_fall_back_is_an_hour_longer() {
    let w = zoned(SAT, hm(10, 0), hm(2, 0), Some(indianapolis()));
    // Sat 31 Oct: 10:00 EDT = 14:00 UTC; Sun 1 Nov 02:00 EST = 07:00 UTC.
    assert!(!w.contains(at("2026-10-31T13:59:59Z")));
    assert!(w.contains(at("2026-10-31T14:00:00Z")));
    assert!(w.contains(at("2026-11-01T05:30:00Z")), "01:30 EDT");
    assert!(
        w.contains(at("2026-11-01T06:30:00Z")),
        "01:30 EST, the second time"
    );
    assert!(w.contains(at("2026-11-01T06:59:59Z")));
    assert!(!w.contains(at("2026-11-01T07:00:00Z")));
    // Sat 7 Nov: 10:00 EST = 15:00 UTC to Sun 02:00 EST = 07:00 UTC.
    assert!(!w.contains(at("2026-11-07T14:30:00Z")), "09:30 EST");
    assert!(w.contains(at("2026-11-07T15:00:00Z")));
    assert!(w.contains(at("2026-11-08T06:59:59Z")));
    assert!(!w.contains(at("2026-11-08T07:00:00Z")));
    // Sat 24 Oct, all summer time: 14:00 to 06:00 UTC.
    assert!(w.contains(at("2026-10-25T05:59:59Z")));
    assert!(!w.contains(at("2026-10-25T06:00:00Z")));
}

#[test]
fn repeated_and_skipped_local_times_are_read_inclusively() {
    let table = indianapolis();
    // An end in the repeated hour: at its second occurrence (01:30 EST = 06:30 UTC), with no
    // pause at the first one.
    let w = zoned(SAT, hm(22, 0), hm(1, 30), Some(table.clone()));
    assert!(w.contains(at("2026-11-01T05:45:00Z")), "01:45 EDT");
    assert!(w.contains(at("2026-11-01T06:29:59Z")));
    assert!(!w.contains(at("2026-11-01T06:30:00Z")));
    // A start in the repeated hour: at its first occurrence (01:30 EDT = 05:30 UTC).
    let w = zoned(SUN, hm(1, 30), hm(3, 0), Some(table.clone()));
    assert!(!w.contains(at("2026-11-01T05:29:59Z")));
    assert!(w.contains(at("2026-11-01T05:30:00Z")));
    assert!(w.contains(at("2026-11-01T07:59:59Z")), "02:59:59 EST");
    assert!(!w.contains(at("2026-11-01T08:00:00Z")));
    // A start in the skipped hour (8 March, 02:00 EST → 03:00 EDT at 07:00 UTC): at the change.
    let w = zoned(SUN, hm(2, 30), hm(4, 0), Some(table.clone()));
    assert!(!w.contains(at("2026-03-08T06:59:59Z")), "01:59:59 EST");
    assert!(w.contains(at("2026-03-08T07:00:00Z")), "03:00 EDT");
    assert!(w.contains(at("2026-03-08T07:59:59Z")));
    assert!(!w.contains(at("2026-03-08T08:00:00Z")), "04:00 EDT");
    // An end in the skipped hour: 02:30 read with the offset before, 02:30 EST = 03:30 EDT.
    let w = zoned(SUN, hm(1, 0), hm(2, 30), Some(table));
    assert!(!w.contains(at("2026-03-08T05:59:59Z")));
    assert!(w.contains(at("2026-03-08T06:00:00Z")), "01:00 EST");
    assert!(w.contains(at("2026-03-08T07:29:59Z")));
    assert!(!w.contains(at("2026-03-08T07:30:00Z")));
}

#[test]
fn without_a_table_or_outside_it_the_schedule_counts_as_active() {
    let sunday_noon = at("2026-11-01T17:00:00Z"); // 12:00 EST: not a Saturday
    assert!(zoned(SAT, hm(10, 0), hm(2, 0), None).contains(sunday_noon));
    let w = zoned(SAT, hm(10, 0), hm(2, 0), Some(indianapolis()));
    assert!(!w.contains(sunday_noon));
    assert!(
        w.contains(at("2026-01-04T17:00:00Z")),
        "within a week of the table's start"
    );
    assert!(w.contains(at("2025-06-01T17:00:00Z")), "before the table");
    assert!(
        w.contains(at("2026-12-27T17:00:00Z")),
        "within a week of its end"
    );
    assert!(!w.contains(f64::NAN));
    // start and end of the window still hold.
    let mut bounded = zoned(SAT, hm(10, 0), hm(2, 0), None);
    bounded.end = Some(at("2026-06-01T00:00:00Z"));
    assert!(bounded.contains(at("2026-05-31T23:59:59Z")));
    assert!(!bounded.contains(at("2026-06-01T00:00:00Z")));
}

/// Every change is a real one, and the value is the same at every sampled instant between two
/// changes.
fn check_changes(w: &TimeWindow, t0: f64, t1: f64) {
    let changes = w.changes_between(t0, t1, usize::MAX);
    assert!(changes.windows(2).all(|p| p[0] < p[1]), "sorted");
    for &c in &changes {
        assert_ne!(w.contains(c), w.contains(c.next_down()), "{c}");
    }
    let mut edges = vec![t0];
    edges.extend(&changes);
    edges.push(t1);
    for pair in edges.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let value = w.contains(a);
        let mut t = a;
        while t < b {
            assert_eq!(w.contains(t), value, "{t} between {a} and {b}");
            t += 600.0;
        }
    }
    let first = w.changes_between(t0, t1, 3);
    assert_eq!(first, changes.iter().copied().take(3).collect::<Vec<_>>());
}

#[test]
fn changes_between_are_exact_across_both_changes_and_the_table_ends() {
    let table = indianapolis();
    for (days, s, e) in [
        (SAT, hm(10, 0), hm(2, 0)),
        (SUN, hm(1, 30), hm(3, 0)),
        (SUN, hm(2, 30), hm(4, 0)),
        (SAT | SUN, hm(22, 0), hm(1, 30)),
        (0x7f, hm(9, 0), hm(17, 0)),
    ] {
        let w = zoned(days, s, e, Some(table.clone()));
        check_changes(&w, at("2025-12-20T00:00:00Z"), at("2026-03-20T00:00:00Z"));
        check_changes(&w, at("2026-10-20T00:00:00Z"), at("2027-01-10T00:00:00Z"));
        let mut bounded = w.clone();
        bounded.start = Some(at("2026-10-31T15:00:00Z"));
        bounded.end = Some(at("2026-11-15T00:00:00Z"));
        check_changes(
            &bounded,
            at("2026-10-20T00:00:00Z"),
            at("2026-11-20T00:00:00Z"),
        );
    }
    let w = zoned(SAT, hm(10, 0), hm(2, 0), Some(table));
    let c = w.changes_between(at("2026-10-31T00:00:00Z"), at("2026-11-09T00:00:00Z"), 10);
    let expect = [
        "2026-10-31T14:00:00Z",
        "2026-11-01T07:00:00Z",
        "2026-11-07T15:00:00Z",
        "2026-11-08T07:00:00Z",
    ];
    assert_eq!(c, expect.map(at));
    // Unbounded: the ends of the determined part and the spans inside it.
    let all = w.changes_between(f64::NEG_INFINITY, f64::INFINITY, usize::MAX);
    assert_eq!(
        all.first(),
        Some(&(at("2026-01-08T00:00:00Z"))),
        "active before"
    );
    assert!(all.len() > 90, "{}", all.len());
    // No table: always active, nothing changes.
    let none = zoned(SAT, hm(10, 0), hm(2, 0), None);
    assert!(none.changes_between(0.0, 1e10, 10).is_empty());
    assert!(none.changes_between(1.0, 0.0, 10).is_empty());
}
