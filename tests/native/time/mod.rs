//! Time windows, weekly schedules and altitude bands of units, the field at an instant and an
//! altitude (`Field::at`), and time-aware route checks; schedules in a named time zone in
//! `zone.rs`.

pub mod almanac;
mod sun;
mod zone;

use rgeofield::altitude::Height;
use rgeofield::route::{CheckOptions, Timing, When};
use rgeofield::time::parse_rfc3339;
use rgeofield::{load_str, DVec2, Field, LoadOptions};

fn t(s: &str) -> f64 {
    parse_rfc3339(s).unwrap()
}

/// Planar points at x = 0, 10, 20, … with the given `properties` members.
fn points(props: &[&str]) -> Field {
    let f: Vec<String> = props
        .iter()
        .enumerate()
        .map(|(k, p)| {
            format!(
                r#"{{"type": "Feature", "properties": {{{p}}}, "geometry": {{"type": "Point", "coordinates": [{}, 0]}}}}"#,
                10 * k
            )
        })
        .collect();
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        f.join(",")
    );
    load_str(&text, &LoadOptions::planar()).unwrap()
}

fn at(f: &Field, when: &str, k: usize) -> f64 {
    f.at(Some(t(when)), None)
        .value_at(DVec2::new(10.0 * k as f64, 0.0))
}

#[test]
fn windows_open_close_and_their_edges() {
    let f = points(&[
        r#""time": {"start": "2026-12-14T09:00:00Z", "end": "2026-12-14T10:00:00Z"}"#,
        r#""name": "always""#,
        r#""time": {"start": "2026-12-14T09:30:00+01:00"}"#,
    ]);
    assert_eq!(f.unit_count(), 3);
    assert_eq!(at(&f, "2026-12-14T08:59:59Z", 0), 0.0);
    assert_eq!(at(&f, "2026-12-14T09:00:00Z", 0), 1.0, "start is inside");
    assert_eq!(at(&f, "2026-12-14T09:59:59.999Z", 0), 1.0);
    assert_eq!(at(&f, "2026-12-14T10:00:00Z", 0), 0.0, "end is outside");
    // No time window: always there; an open end: from its start on (08:30 UTC).
    assert_eq!(at(&f, "1999-01-01T00:00:00Z", 1), 1.0);
    assert_eq!(at(&f, "2026-12-14T08:29:59Z", 2), 0.0);
    assert_eq!(at(&f, "2026-12-14T08:30:00Z", 2), 1.0);
    // Without a time every unit counts.
    assert_eq!(f.at(None, None).value_at(DVec2::ZERO), 1.0);
    assert_eq!(f.value_at(DVec2::ZERO), 1.0);
}

#[test]
fn weekly_schedules_across_midnight_and_in_other_time_zones() {
    // 2026-12-18 is a Friday.
    let f = points(&[
        r#""time": {"weekly": {"days": ["Fri"], "start": "22:00", "end": "02:00", "utcOffset": "-05:00"}}"#,
    ]);
    // Friday 22:00 at −05:00 is Saturday 03:00 UTC; the span ends Saturday 02:00 local.
    assert_eq!(at(&f, "2026-12-19T02:59:59Z", 0), 0.0);
    assert_eq!(at(&f, "2026-12-19T03:00:00Z", 0), 1.0);
    assert_eq!(
        at(&f, "2026-12-19T06:59:59Z", 0),
        1.0,
        "after local midnight, still Friday's span"
    );
    assert_eq!(at(&f, "2026-12-19T07:00:00Z", 0), 0.0);
    // Friday 00:00–02:00 local belongs to Thursday's span, which does not exist.
    assert_eq!(at(&f, "2026-12-18T06:00:00Z", 0), 0.0);
    // The same local hours in UTC are other instants.
    let utc =
        points(&[r#""time": {"weekly": {"days": ["friday"], "start": "22:00", "end": "02:00"}}"#]);
    assert_eq!(at(&utc, "2026-12-18T22:00:00Z", 0), 1.0);
    assert_eq!(at(&utc, "2026-12-19T03:00:00Z", 0), 0.0);
}

#[test]
fn altitude_bands_filter_units() {
    let f = points(&[
        r#""altitude": {"lower": 0, "upper": 120}"#,
        r#""altitude": {"lower": 100}"#,
        r#""name": "every altitude""#,
    ]);
    let v = |alt: f64, k: usize| {
        f.at(None, Some(Height::above_ground(alt)))
            .value_at(DVec2::new(10.0 * k as f64, 0.0))
    };
    assert_eq!((v(50.0, 0), v(50.0, 1), v(50.0, 2)), (1.0, 0.0, 1.0));
    assert_eq!((v(120.0, 0), v(120.0, 1)), (1.0, 1.0), "bands are closed");
    assert_eq!((v(120.5, 0), v(5000.0, 1)), (0.0, 1.0));
    assert_eq!(f.at(None, None).unit_count(), 3);
    assert_eq!(
        f.at(None, Some(Height::above_ground(500.0))).unit_count(),
        2
    );
}

#[test]
fn bad_windows_and_bands_are_issues_with_paths() {
    let f = points(&[
        r#""time": {"start": "tomorrow"}"#,
        r#""time": {"start": "2026-12-14T10:00:00Z", "end": "2026-12-14T09:00:00Z"}"#,
        r#""time": {"weekly": {"days": ["Fri", "Caturday"], "start": "22:00", "end": "02:00"}}"#,
        r#""altitude": {"lower": 200, "upper": 100}"#,
        r#""altitude": {"upper": "high"}"#,
        r#""altitude": {"ceiling": 3}"#,
        r#""name": "fine""#,
    ]);
    assert_eq!(f.unit_count(), 1);
    let issues = f.issues();
    let find = |path: &str| {
        issues
            .iter()
            .find(|i| i.path == path)
            .unwrap_or_else(|| panic!("no issue at {path}: {issues:#?}"))
    };
    assert!(find("features[0].properties.time.start")
        .message
        .contains("tomorrow"));
    assert!(issues
        .iter()
        .any(|i| i.path.starts_with("features[1].properties.time")));
    assert!(find("features[2].properties.time.weekly.days[1]")
        .message
        .contains("Caturday"));
    assert!(find("features[3].properties.altitude")
        .message
        .contains("above upper"));
    assert!(find("features[4].properties.altitude.upper")
        .message
        .contains("\"high\""));
    assert!(find("features[5].properties.altitude.ceiling")
        .message
        .contains("unknown member"));
}

/// An agent flies north along x = 500 from y = 0 at 10 m/s, departing at T; its predicted
/// positions every 100 m are units active ±15 s around their times. A route flown east along
/// y = 500 crosses its track at x = 500.
fn crossing(start: f64) -> (Field, Vec<DVec2>) {
    let mut f = Vec::new();
    for k in 0..=10 {
        let (y, at) = (100.0 * k as f64, start + 10.0 * k as f64);
        f.push(format!(
            r#"{{"type": "Feature", "properties": {{"time": {{"start": "{}", "end": "{}"}}}}, "geometry": {{"type": "Point", "coordinates": [500, {y}], "repulsion": [[900, 0], [0, 900]]}}}}"#,
            rfc3339(at - 15.0),
            rfc3339(at + 15.0)
        ));
    }
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        f.join(",")
    );
    let field = load_str(&text, &LoadOptions::planar()).unwrap();
    (
        field,
        vec![DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0)],
    )
}

/// Seconds since the epoch → RFC 3339 (whole seconds, UTC), for the fixtures.
fn rfc3339(s: f64) -> String {
    let secs = s.round() as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil from days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

#[test]
fn a_route_that_meets_a_predicted_track_is_not_compliant_one_after_it_is() {
    let t0 = t("2026-12-14T12:00:00Z");
    let (field, route) = crossing(t0);
    let opts = CheckOptions {
        limit: 0.5,
        ..CheckOptions::default()
    };
    // Statically the track is everywhere: the route crosses it.
    assert!(!field.check_route(&route, &opts).unwrap().compliant);
    // The agent is at (500, 500) at T + 50 s. Leaving at T + 0 at 10 m/s, the route is there at
    // T + 50 s too: they meet.
    let meet = Timing {
        departure: t0,
        speed: 10.0,
    };
    let r = field
        .check_route_timed(&route, &opts, When::Flown(meet), None)
        .unwrap();
    assert!(!r.compliant, "{r:?}");
    let v = &r.violations[0];
    assert_eq!(field.units()[v.unit].path, "features[5]");
    assert!(v.enter > 400.0 && v.exit < 600.0, "{v:?}");
    // Leaving two minutes later the agent has long passed: compliant, and the length is the same.
    let later = Timing {
        departure: t0 + 120.0,
        speed: 10.0,
    };
    let r2 = field
        .check_route_timed(&route, &opts, When::Flown(later), None)
        .unwrap();
    assert!(r2.compliant && r2.violations.is_empty(), "{r2:?}");
    assert!((r2.length - 1000.0).abs() < 1e-9);
    // At one instant: the snapshot's units only.
    let fixed = field
        .check_route_timed(&route, &opts, When::Fixed(Some(t0 + 50.0)), None)
        .unwrap();
    assert!(!fixed.compliant);
    let gone = field
        .check_route_timed(&route, &opts, When::Fixed(Some(t0 + 500.0)), None)
        .unwrap();
    assert!(gone.compliant && gone.energy == 0.0);
}

/// A flown check against the flight sampled densely (`route_profile`, the units active at the
/// instant the drone is at each sample): 240 vertices of agents' tracks, each active for 4 s,
/// beside and on a 1.5 km route flown at 10 m/s, most of them active while the drone is
/// elsewhere on the same segment and some switching while it is near them. The check's maximum
/// and energy are the samples' to within their spacing.
#[test]
fn a_flown_check_counts_each_unit_while_the_drone_is_near_it() {
    let mut state = 7u64;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let features: Vec<String> = (0..240)
        .map(|_| {
            // Along the first segment (x in 0‥1000) and the second (y in 0‥500 at x = 1000).
            let s = next() * 1500.0;
            let off = (next() - 0.5) * 16.0;
            let (x, y) = if s < 1000.0 { (s, off) } else { (1000.0 + off, s - 1000.0) };
            // Active 4 s, from up to 30 s before to 30 s after the drone passes (t = s / 10).
            let start = (s / 10.0 + (next() - 0.5) * 60.0).max(0.0);
            let iso = |t: f64| {
                let ms = (t * 1000.0).round() as u64;
                format!("1970-01-01T00:{:02}:{:02}.{:03}Z", ms / 60_000, ms / 1000 % 60, ms % 1000)
            };
            format!(
                r#"{{"type": "Feature", "properties": {{"time": {{"start": "{}", "end": "{}"}}}},
                "geometry": {{"type": "Point", "coordinates": [{x}, {y}], "repulsion": [[25, 0], [0, 25]]}}}}"#,
                iso(start),
                iso(start + 4.0)
            )
        })
        .collect();
    let doc = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        features.join(",")
    );
    let field = load_str(&doc, &LoadOptions::planar()).unwrap();
    let route = [
        DVec2::ZERO,
        DVec2::new(1000.0, 0.0),
        DVec2::new(1000.0, 500.0),
    ];
    let flight = When::Flown(Timing {
        departure: 0.0,
        speed: 10.0,
    });
    let opts = CheckOptions {
        limit: 0.999_999,
        ..CheckOptions::default()
    };
    let r = field
        .check_route_timed(&route, &opts, flight, None)
        .unwrap();
    let n = 10_000;
    let p = field.route_profile(&route, n, flight, None).unwrap();
    let sampled_max = p.value.iter().copied().fold(0.0, f64::max);
    let step = 1500.0 / (n - 1) as f64;
    let sampled_energy: f64 = p.value.windows(2).map(|v| 0.5 * (v[0] + v[1]) * step).sum();
    assert!(
        sampled_max > 0.5,
        "the drone meets some of them: {sampled_max}"
    );
    assert!(
        r.max_value >= sampled_max - 1e-12 && r.max_value <= sampled_max + 0.01,
        "max {} against sampled {sampled_max}",
        r.max_value
    );
    assert!(
        (r.energy - sampled_energy).abs() <= 1e-3 * sampled_energy,
        "energy {} against sampled {sampled_energy}",
        r.energy
    );
    // Statically every unit counts: far more energy than flown.
    let all = field.check_route(&route, &opts).unwrap();
    assert!(
        all.energy > 3.0 * r.energy,
        "{} against {}",
        all.energy,
        r.energy
    );
}
