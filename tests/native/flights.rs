//! Filed flights and their conflicts (`Field::file_flight`, `Field::conflicts`,
//! `src/route/filed.rs`, `src/route/conflicts.rs`): a crossing pair conflicts where and when
//! the flown check says, parallel flights apart do not, a re-file and a cancel clear it, and
//! bad options name themselves.

use rgeofield::options::Instant;
use rgeofield::route::{CheckOptions, ConflictInput, FileInput, FileRequest, Timing, When};
use rgeofield::{load_str, DVec2, Field, LoadOptions};

/// Departure of the flights: 2026-06-01T14:00:00Z.
const T: f64 = 1_780_322_400.0;
/// Repulsion `10² I`: the `q = 1` box has half-axes 10 (vertices at most 10 apart).
const REPULSION: [[f64; 2]; 2] = [[100.0, 0.0], [0.0, 100.0]];

use crate::common::far_field as field;

fn request(departure: f64, speed: f64) -> FileRequest {
    FileInput {
        departure: Some(Instant::Millis(departure * 1000.0)),
        speed: Some(speed),
        repulsion: Some(REPULSION),
    }
    .resolve()
    .unwrap()
}

fn route(points: &[[f64; 2]]) -> Vec<DVec2> {
    points.iter().map(|&[x, y]| DVec2::new(x, y)).collect()
}

/// West to east along y = 0, and south to north along x = `x`, both at 10 units/s.
fn west_east() -> Vec<DVec2> {
    route(&[[-100.0, 0.0], [100.0, 0.0]])
}

fn south_north(x: f64) -> Vec<DVec2> {
    route(&[[x, -100.0], [x, 40.0], [x, 100.0]])
}

/// The flown check of `route` leaving at `departure` in a field holding flight `other` alone.
fn flown_against(other: (&[DVec2], f64), route: &[DVec2], departure: f64) -> f64 {
    let mut g = field();
    g.file_flight("other", other.0, &request(other.1, 10.0))
        .unwrap();
    let when = When::Flown(Timing {
        departure,
        speed: 10.0,
    });
    g.check_route_timed(route, &CheckOptions::default(), when, None)
        .unwrap()
        .max_value
}

#[test]
fn a_crossing_pair_conflicts_where_and_when_the_flown_check_says() {
    let (a, b) = (west_east(), south_north(0.0));
    let mut f = field();
    f.file_flight("b", &b, &request(T, 10.0)).unwrap();
    f.file_flight("a", &a, &request(T + 1.0, 10.0)).unwrap();
    let c = f.conflicts(0.5);
    assert_eq!(c.len(), 1, "{c:?}");
    let c = &c[0];
    assert_eq!((c.a.as_str(), c.b.as_str()), ("a", "b"));
    // Each flown against the other alone: the exact flown checks.
    let a_in_b = flown_against((&b, T), &a, T + 1.0);
    let b_in_a = flown_against((&a, T + 1.0), &b, T);
    assert_eq!((c.a_in_b, c.b_in_a), (a_in_b >= 0.5, b_in_a >= 0.5));
    assert!(c.a_in_b || c.b_in_a);
    // To the resolution of the times (f64 seconds since the epoch: ~0.2 µs).
    let best = a_in_b.max(b_in_a);
    assert!(
        (c.max_value - best).abs() < 1e-6,
        "{} vs {best}",
        c.max_value
    );
    // a is at x = 0 at T + 11, b there at T + 10: the closest approach is in between, near
    // the crossing, each flight on its own line.
    assert!(c.time > T + 10.0 && c.time < T + 11.0, "{}", c.time - T);
    let [pa, pb] = c.positions;
    assert!(pa.y == 0.0 && pb.x == 0.0 && pa.x.abs() < 10.0 && pb.y.abs() < 10.0);
    let (lo, hi) = (c.start, c.end);
    assert!(
        lo <= c.time && c.time <= hi && hi - lo < 2.0,
        "{:?}",
        (lo - T, hi - T)
    );
    // Just outside the interval both are below the limit, inside one is at or above it.
    let others = |t: f64| {
        let at = f.at(Some(t), None);
        let a = DVec2::new(-100.0 + 10.0 * (t - T - 1.0), 0.0);
        let b = DVec2::new(0.0, -100.0 + 10.0 * (t - T));
        // A flight's own vertex units give it about 1 wherever it is: the value that counts
        // is the other's.
        let (va, vb) = (value_without(&at, a, "a"), value_without(&at, b, "b"));
        va.max(vb)
    };
    for t in [lo - 1e-5, hi + 1e-5] {
        assert!(others(t) < 0.5, "{}: {}", t - T, others(t));
    }
    assert!(others(0.5 * (lo + hi)) >= 0.5);
    assert!((others(c.time) - c.max_value).abs() < 1e-6);
}

/// The largest value at `x` of the units of `field` that are not flight `own`'s.
fn value_without(field: &Field, x: DVec2, own: &str) -> f64 {
    field
        .unit_values_at(x)
        .into_iter()
        .filter(|&(u, _)| field.units()[u].id.as_ref().and_then(|v| v.as_str()) != Some(own))
        .map(|(_, v)| v)
        .fold(0.0, f64::max)
}

#[test]
fn parallel_flights_apart_do_not_conflict() {
    let mut f = field();
    // 30 apart; at the limit 0.01 a unit's field reaches 10·√(ln 100) ≈ 21.5.
    f.file_flight("a", &west_east(), &request(T, 10.0)).unwrap();
    let b = route(&[[-100.0, 30.0], [100.0, 30.0]]);
    f.file_flight("b", &b, &request(T, 10.0)).unwrap();
    assert!(f.conflicts(0.01).is_empty());
    // Closer than the reach, they do.
    let b = route(&[[-100.0, 15.0], [100.0, 15.0]]);
    f.file_flight("b", &b, &request(T, 10.0)).unwrap();
    assert_eq!(f.conflicts(0.01).len(), 1);
}

#[test]
fn a_delayed_refile_and_a_cancel_clear_the_conflict() {
    let mut f = field();
    f.file_flight("a", &west_east(), &request(T + 1.0, 10.0))
        .unwrap();
    f.file_flight("b", &south_north(0.0), &request(T, 10.0))
        .unwrap();
    assert_eq!(f.conflicts(0.5).len(), 1);
    // b a minute later: a has long passed the crossing.
    let touched = f
        .file_flight("b", &south_north(0.0), &request(T + 60.0, 10.0))
        .unwrap();
    assert!(touched
        .boxes
        .iter()
        .any(|b| b.contains(DVec2::new(0.0, 0.0))));
    assert!(f.conflicts(0.5).is_empty());
    assert_eq!(f.flights().count(), 2);
    // Back on time, then cancelled.
    f.file_flight("b", &south_north(0.0), &request(T, 10.0))
        .unwrap();
    assert_eq!(f.conflicts(0.5).len(), 1);
    assert!(f.remove("b").is_some());
    assert!(f.conflicts(0.5).is_empty());
    let ids: Vec<&str> = f.flights().map(|x| x.id).collect();
    assert_eq!(ids, ["a"]);
    // A plain upsert under a flight's id makes it a temporary unit, no longer a flight.
    let point = serde_json::json!({"type": "Feature", "properties": {},
        "geometry": {"type": "Point", "coordinates": [0, 0]}});
    f.upsert("a", &point, None).unwrap();
    assert_eq!(f.flights().count(), 0);
}

#[test]
fn the_track_is_timed_from_the_route_lengths() {
    let mut f = field();
    f.file_flight("b", &south_north(3.0), &request(T, 4.0))
        .unwrap();
    let b = f.flights().next().unwrap();
    let (p, t) = (&b.track.positions, &b.track.times);
    // 200 long, at most 10 apart: 140 / 10 + 60 / 10 + the last.
    assert_eq!(p.len(), 21);
    assert_eq!((p[0], t[0]), (DVec2::new(3.0, -100.0), T));
    assert_eq!(p[14], DVec2::new(3.0, 40.0));
    assert!((t[14] - (T + 35.0)).abs() < 1e-6);
    assert!((t[20] - (T + 50.0)).abs() < 1e-6);
    // Each vertex unit is active in its window; the field at a vertex's time holds it there.
    assert_eq!(b.units.len(), 21);
    let at = f.at(Some(T + 35.0), None);
    assert_eq!(at.value_at(DVec2::new(3.0, 40.0)), 1.0);
    // Held from the departure to the arrival, not before nor after (format §8.4).
    let w = &b.track.windows;
    assert_eq!((w[0].0, w[20].1), (T, t[20]));
    assert!((w[0].1 - (T + 1.25)).abs() < 1e-6 && w[19].1 == w[20].0);
    let (pad, dest) = (DVec2::new(3.0, -100.0), DVec2::new(3.0, 100.0));
    assert!(f.at(Some(T - 0.1), None).value_at(pad) < 1e-12);
    assert_eq!(f.at(Some(T), None).value_at(pad), 1.0);
    assert_eq!(f.at(Some(t[20] - 0.1), None).value_at(dest), 1.0);
    assert!(f.at(Some(t[20]), None).value_at(dest) < 1e-12);
}

#[test]
fn bad_options_say_which() {
    let named = |input: FileInput, name: &str| {
        let e = input.resolve().unwrap_err();
        assert_eq!(e.kind(), "option");
        assert!(e.to_string().contains(name), "{e}");
    };
    let ok = || FileInput {
        departure: Some(Instant::Text("2026-06-01T14:00:00Z".into())),
        speed: Some(10.0),
        repulsion: None,
    };
    named(
        FileInput {
            speed: Some(0.0),
            ..ok()
        },
        "speed",
    );
    named(
        FileInput {
            speed: None,
            ..ok()
        },
        "speed",
    );
    named(
        FileInput {
            departure: None,
            speed: None,
            ..ok()
        },
        "departure",
    );
    named(
        FileInput {
            departure: Some(Instant::Text("soon".into())),
            ..ok()
        },
        "departure",
    );
    named(
        FileInput {
            repulsion: Some([[1.0, 0.0], [0.0, -1.0]]),
            ..ok()
        },
        "repulsion",
    );
    let e = ConflictInput { limit: Some(2.0) }.resolve().unwrap_err();
    assert!(
        e.kind() == "option" && e.to_string().contains("limit"),
        "{e}"
    );
    assert_eq!(ConflictInput::default().resolve(), Ok(1.0));
    // A route of one position is the route's error, and files nothing.
    let mut f = field();
    let e = f
        .file_flight("a", &route(&[[0.0, 0.0]]), &ok().resolve().unwrap())
        .unwrap_err();
    assert_eq!(e.kind(), "input");
    assert!(f.is_static());
}

#[test]
fn on_the_sphere_the_times_are_the_lengths_a_check_measures() {
    let mut f = load_str(
        r#"{"type": "Point", "coordinates": [10, 10]}"#,
        &LoadOptions::default(),
    )
    .unwrap();
    let r = route(&[[-86.93, 40.42], [-86.90, 40.43], [-86.90, 40.45]]);
    let req = FileInput {
        departure: Some(Instant::Text("2026-06-01T14:00:00Z".into())),
        speed: Some(12.0),
        repulsion: Some([[2500.0, 0.0], [0.0, 2500.0]]),
    }
    .resolve()
    .unwrap();
    f.file_flight("f", &r, &req).unwrap();
    let flight = f.flights().next().unwrap();
    let (p, t) = (&flight.track.positions, &flight.track.times);
    let length = |k: usize| {
        f.check_route(&r[..=k], &CheckOptions::default())
            .unwrap()
            .length
    };
    for (k, &vertex) in r.iter().enumerate().skip(1) {
        let i = p.iter().position(|&q| q == vertex).unwrap();
        assert!((t[i] - (T + length(k) / 12.0)).abs() < 1e-6, "vertex {k}");
    }
    // No two consecutive vertices more than 50 m apart (√2500), measured as the check does.
    for w in p.windows(2) {
        assert!(f.check_route(w, &CheckOptions::default()).unwrap().length <= 50.0 + 1e-9);
    }
}
