//! Temporary units (`Field::upsert`, `remove`, `expire`): the incrementally updated field equals
//! a field loaded whole from the same units, tracks, expiry and rejected updates.

use rgeofield::raster::Ramp;
use rgeofield::route::CheckOptions;
use rgeofield::time::parse_rfc3339;
use rgeofield::{load_str, Aabb, DVec2, Field, LoadOptions};
use serde_json::{json, Value};

/// Seconds since the epoch of `2026-06-01T14:00:00Z + s` (s < 3600, whole).
fn clock(s: u32) -> String {
    format!("2026-06-01T14:{:02}:{:02}Z", s / 60, s % 60)
}

fn secs(s: u32) -> f64 {
    parse_rfc3339(&clock(s)).unwrap()
}

use crate::common::rng::Rng;

/// In `[lo, hi)`, a multiple of 1/64: its JSON text reads back exactly, so that the whole load
/// sees the same numbers.
fn real(r: &mut Rng, lo: f64, hi: f64) -> f64 {
    (64.0 * r.f(lo, hi)).floor() / 64.0
}

/// A temporary feature as upserted, and the plain features (time windows spelled out) a whole
/// load needs for the same units.
struct Update {
    feature: Value,
    expires: Option<u32>,
    plain: Vec<Value>,
}

fn window(start: Option<u32>, end: Option<u32>) -> Value {
    let mut w = serde_json::Map::new();
    if let Some(s) = start {
        w.insert("start".into(), json!(clock(s)));
    }
    if let Some(e) = end {
        w.insert("end".into(), json!(clock(e)));
    }
    Value::Object(w)
}

/// A random temporary feature; `lines_only`: a three-vertex LineString (a unit of two parts,
/// whose dead slots a later one cannot take: the churn that needs compactions).
fn random_update(r: &mut Rng, lines_only: bool) -> Update {
    let (x, y) = (real(r, 0.0, 100.0), real(r, 0.0, 100.0));
    let a = real(r, 1.0, 30.0);
    let half_a = a / 2.0; // exact
    let expires = (r.below(3) == 0).then(|| 2 * r.below(1500) as u32 + 2);
    let repulsion = json!([[a, 0], [0, half_a]]);
    let kind = if lines_only { 2 } else { r.below(4) };
    if kind == 3 {
        // A predicted track: vertices every 2·k s.
        let n = 2 + r.below(9);
        let step = 2 * (1 + r.below(20) as u32);
        let half = step / 2;
        // Windows start half a step before the first vertex: t0 ≥ half keeps them after 14:00.
        let t0 = half + 2 * r.below(600) as u32;
        let coords: Vec<Value> = (0..n)
            .map(|i| json!([x + 3.0 * i as f64, y - 2.0 * i as f64]))
            .collect();
        let times: Vec<u32> = (0..n as u32).map(|i| t0 + step * i).collect();
        // An expiry after every vertex's window has opened (it may still cut the last ones):
        // a whole load cannot hold a window that closes before it opens.
        let last_open = t0 + step * (n as u32 - 1) - half;
        let expires = expires.map(|e| e.max(last_open + 2));
        let plain = coords
            .iter()
            .zip(&times)
            .map(|(c, &t)| {
                let end = expires.map_or(t + half, |e| e.min(t + half));
                json!({"type": "Feature", "properties": {"time": window(Some(t - half), Some(end))},
                       "geometry": {"type": "Point", "coordinates": c, "repulsion": repulsion}})
            })
            .collect();
        let feature = json!({"type": "Feature",
            "properties": {"times": times.iter().map(|&t| clock(t)).collect::<Vec<_>>()},
            "geometry": {"type": "LineString", "coordinates": coords, "repulsion": repulsion}});
        return Update {
            feature,
            expires,
            plain,
        };
    }
    let geometry = match kind {
        0 => json!({"type": "Point", "coordinates": [x, y], "repulsion": repulsion}),
        1 => {
            json!({"type": "Ellipse", "coordinates": [x, y], "shape": [[4, 1], [1, 2]], "repulsion": repulsion})
        }
        _ => {
            json!({"type": "LineString", "coordinates": [[x, y], [x + 8.0, y + 3.0], [x + 9.0, y - 4.0]], "repulsion": repulsion})
        }
    };
    let mut props = serde_json::Map::new();
    if let Some(e) = expires {
        props.insert("time".into(), window(None, Some(e)));
    }
    Update {
        feature: json!({"type": "Feature", "properties": {}, "geometry": geometry}),
        expires,
        plain: vec![json!({"type": "Feature", "properties": props, "geometry": geometry})],
    }
}

const STATIC: &str = r#"[
  {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [20, 30], "repulsion": [[40, 0], [0, 40]]}},
  {"type": "Feature", "properties": {}, "geometry": {"type": "Rectangle", "coordinates": [[56, 57], [64, 63]], "repulsion": [[9, 0], [0, 9]]}},
  {"type": "Feature", "properties": {"time": {"start": "2026-06-01T14:05:00Z"}}, "geometry": {"type": "Point", "coordinates": [80, 10], "repulsion": [[25, 0], [0, 25]]}}
]"#;

fn options(combine: &str) -> LoadOptions {
    let mut o = LoadOptions::planar();
    o.combine = rgeofield::Combine::parse(combine).unwrap();
    o
}

fn whole(held: &[(String, Update)], combine: &str) -> Field {
    let mut features: Vec<Value> = serde_json::from_str(STATIC).unwrap();
    for (_, u) in held {
        features.extend(u.plain.iter().cloned());
    }
    let doc = json!({"type": "FeatureCollection", "features": features});
    load_str(&doc.to_string(), &options(combine)).unwrap()
}

/// The two fields agree: values (and at three instants), gradients, an image, a route check.
fn assert_same(live: &Field, full: &Field, what: &str) {
    assert_eq!(live.unit_count(), full.unit_count(), "{what}: unit count");
    let union = live.combine() == rgeofield::Combine::Union;
    let close = |a: f64, b: f64| {
        if union {
            (a - b).abs() <= 1e-12
        } else {
            a == b
        }
    };
    let instants = [None, Some(secs(100)), Some(secs(301)), Some(secs(2000))];
    for t in instants {
        let (l, f) = (live.at(t, None), full.at(t, None));
        for k in 0..441 {
            let p = DVec2::new(f64::from(k % 21) * 6.0 - 5.0, f64::from(k / 21) * 6.0 - 5.0);
            let (a, b) = (l.value_at(p), f.value_at(p));
            assert!(close(a, b), "{what} at {t:?}, {p}: {a} ≠ {b}");
        }
    }
    for k in 0..60 {
        let p = DVec2::new(
            f64::from(k % 10) * 11.3 - 3.0,
            f64::from(k / 10) * 17.1 - 2.0,
        );
        let (a, b) = (live.gradient_at(p), full.gradient_at(p));
        assert!(
            (a - b).length() <= 1e-12 * (1.0 + b.length()),
            "{what}: ∇ at {p}: {a} ≠ {b}"
        );
    }
    let ramp = Ramp::named("prototype").unwrap();
    let area = Aabb {
        min: DVec2::new(-10.0, -10.0),
        max: DVec2::new(120.0, 120.0),
    };
    let (a, b) = (
        live.render_area(area, 64, 64, &ramp).unwrap(),
        full.render_area(area, 64, 64, &ramp).unwrap(),
    );
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0);
    assert!(worst <= u8::from(union), "{what}: image differs by {worst}");
    let route: Vec<DVec2> = (0..12)
        .map(|i| DVec2::new(f64::from(i) * 9.0, 50.0 + 30.0 * (f64::from(i) * 0.7).sin()))
        .collect();
    let o = CheckOptions::default();
    let (ra, rb) = (
        live.check_route(&route, &o).unwrap(),
        full.check_route(&route, &o).unwrap(),
    );
    assert!(
        (ra.energy - rb.energy).abs() <= 1e-9 * (1.0 + rb.energy),
        "{what}: energy"
    );
    assert!(close(ra.max_value, rb.max_value), "{what}: max");
    assert_eq!(
        ra.violations.len(),
        rb.violations.len(),
        "{what}: violations"
    );
}

/// Property: after any sequence of upserts (new ids and moves), removals and expiries, the
/// incrementally indexed field answers as the field loaded whole from the units it holds.
#[test]
fn incremental_updates_equal_a_whole_load() {
    for (seed, combine, steps, lines_only) in [
        (7u64, "max", 300, false),
        (99, "union", 200, false),
        (12345, "max", 3000, false),
        (4242, "max", 3000, true),
    ] {
        let mut r = Rng::seeded(seed);
        let mut live = load_str(
            &format!(r#"{{"type": "FeatureCollection", "features": {STATIC}}}"#),
            &options(combine),
        )
        .unwrap();
        let mut held: Vec<(String, Update)> = Vec::new();
        for step in 0..steps {
            match r.below(10) {
                0 if !held.is_empty() => {
                    let (id, _) = held.remove(r.below(held.len()));
                    assert!(live.remove(&id).is_some(), "{id} was held");
                }
                1 => {
                    let now = 2 * r.below(1500) as u32;
                    let (gone, _) = live.expire(secs(now));
                    let mut expected: Vec<String> = held
                        .iter()
                        .filter(|(_, u)| u.expires.is_some_and(|e| e <= now))
                        .map(|(id, _)| id.clone())
                        .collect();
                    expected.sort();
                    assert_eq!(gone, expected, "seed {seed} step {step}: expired ids");
                    held.retain(|(_, u)| u.expires.is_none_or(|e| e > now));
                }
                _ => {
                    // Mostly moves of the agents already there.
                    let id = format!("agent-{}", r.below(40));
                    let u = random_update(&mut r, lines_only);
                    live.upsert(&id, &u.feature, u.expires.map(secs)).unwrap();
                    held.retain(|(h, _)| *h != id);
                    held.push((id, u));
                }
            }
            if step % 50 == 49 || step + 1 == steps {
                let what = format!("seed {seed} ({combine}) after {} steps", step + 1);
                assert_same(&live, &whole(&held, combine), &what);
            }
        }
    }
}

#[test]
fn a_track_holds_a_unit_around_each_vertex_at_its_time() {
    let mut f = load_str(
        r#"{"type": "Point", "coordinates": [500, 500]}"#,
        &LoadOptions::planar(),
    )
    .unwrap();
    let track = json!({"type": "Feature", "properties": {"agent": "A",
        "times": [clock(100), clock(110), clock(130)]},
        "geometry": {"type": "LineString", "coordinates": [[0, 0], [10, 0], [30, 0]], "repulsion": [[1, 0], [0, 1]]}});
    let t = f.upsert("A", &track, None).unwrap();
    assert_eq!(f.unit_count(), 4, "one unit per vertex");
    let units: Vec<_> = f
        .units()
        .iter()
        .filter(|u| u.path.starts_with("upsert"))
        .collect();
    assert_eq!(units[1].path, "upsert[\"A\"].geometry.coordinates[1]");
    assert_eq!(units[1].properties["agent"], "A");
    let v = |s: u32, x: f64| f.at(Some(secs(s)), None).value_at(DVec2::new(x, 0.0));
    // Vertex 1 (t = 110) is there from 105 (half-way to 100) to 120 (half-way to 130).
    assert_eq!(v(104, 10.0), 0.0);
    assert_eq!(v(105, 10.0), 1.0);
    assert_eq!(v(119, 10.0), 1.0);
    assert_eq!(v(120, 10.0), 0.0);
    // The ends reach as far out as their one neighbour: vertex 0 from 95, vertex 2 to 140.
    assert_eq!(v(95, 0.0), 1.0);
    assert_eq!(v(94, 0.0), 0.0);
    assert_eq!(v(139, 30.0), 1.0);
    assert_eq!(v(140, 30.0), 0.0);
    assert!(t.boxes.len() == 3 && t.boxes[2].contains(DVec2::new(30.0, 0.0)));
}

#[test]
fn bad_tracks_and_ids_are_reported_and_change_nothing() {
    let mut f = load_str(
        r#"{"type": "Point", "coordinates": [500, 500]}"#,
        &LoadOptions::planar(),
    )
    .unwrap();
    let geometry = json!({"type": "LineString", "coordinates": [[0, 0], [10, 0]]});
    let cases = [
        (
            json!(["2026-06-01T14:00:00Z"]),
            "properties.times",
            "1 times for 2 vertices",
        ),
        (
            json!(["2026-06-01T14:00:10Z", "2026-06-01T14:00:00Z"]),
            "properties.times[1]",
            "must increase",
        ),
        (
            json!(["2026-06-01T14:00:00Z", 5]),
            "properties.times[1]",
            "expected an RFC 3339 time",
        ),
        (
            json!(["2026-06-01T14:00:00Z", "yesterday"]),
            "properties.times[1]",
            "",
        ),
        (
            json!("2026-06-01T14:00:00Z"),
            "properties.times",
            "expected an array",
        ),
    ];
    for (times, path, says) in cases {
        let feature =
            json!({"type": "Feature", "properties": {"times": times}, "geometry": geometry});
        let e = f.upsert("x", &feature, None).unwrap_err();
        assert_eq!(e.path, format!("upsert[\"x\"].{path}"), "{times}");
        assert!(e.message.contains(says), "{times}: {}", e.message);
    }
    let point = json!({"type": "Feature", "properties": {"times": [clock(1)]},
                       "geometry": {"type": "Point", "coordinates": [0, 0]}});
    let e = f.upsert("x", &point, None).unwrap_err();
    assert!(e.message.contains("LineString"), "{}", e.message);
    let e = f.upsert(
        "x",
        &json!({"type": "Feature", "properties": {}, "geometry": geometry}),
        Some(f64::NAN),
    );
    assert!(e.unwrap_err().message.contains("expires"));
    assert_eq!(f.unit_count(), 1);
    assert!(f.is_static());
    assert!(f.remove("never").is_none());
}

/// Removing everything that was upserted gives back the loaded field, even after compactions.
#[test]
fn churn_leaves_nothing_behind() {
    let base = load_str(
        &format!(r#"{{"type": "FeatureCollection", "features": {STATIC}}}"#),
        &LoadOptions::planar(),
    )
    .unwrap();
    let mut f = base.clone();
    let mut r = Rng(3);
    for k in 0..6000 {
        let u = random_update(&mut r, k % 2 == 0);
        f.upsert(&format!("a{}", k % 25), &u.feature, None).unwrap();
    }
    for k in 0..25 {
        assert!(f.remove(&format!("a{k}")).is_some());
    }
    assert!(f.is_static());
    assert_eq!(f.unit_count(), base.unit_count());
    assert_same(&f, &base, "after churn");
}

/// An agent reports a predicted track north along x = 500 (10 m/s, a vertex every 100 m);
/// a drone flies east along y = 500 at 10 m/s and crosses the track at x = 500.
fn crossing_agent() -> Field {
    let mut f = load_str(
        r#"{"type": "Point", "coordinates": [5000, 5000]}"#,
        &LoadOptions::planar(),
    )
    .unwrap();
    let coords: Vec<Value> = (0..=10).map(|k| json!([500, 100 * k])).collect();
    let times: Vec<String> = (0..=10).map(|k| clock(100 + 10 * k)).collect();
    let track = json!({"type": "Feature", "properties": {"times": times},
        "geometry": {"type": "LineString", "coordinates": coords, "repulsion": [[900, 0], [0, 900]]}});
    f.upsert("agent", &track, Some(secs(400))).unwrap();
    f
}

#[test]
fn a_flight_meeting_a_live_track_fails_one_after_it_passes() {
    use rgeofield::route::{Timing, When};
    let f = crossing_agent();
    let route = [DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0)];
    let o = CheckOptions {
        limit: 0.5,
        ..CheckOptions::default()
    };
    let flown = |departure: u32| {
        let when = When::Flown(Timing {
            departure: secs(departure),
            speed: 10.0,
        });
        f.check_route_timed(&route, &o, when, None).unwrap()
    };
    // The agent is at (500, 500) at 14:02:30; leaving at 14:01:40 the drone is there then too.
    let met = flown(100);
    assert!(!met.compliant, "{met:?}");
    assert!(
        met.violations
            .iter()
            .all(|v| v.enter > 400.0 && v.exit < 600.0),
        "{met:?}"
    );
    // Two minutes later the agent has passed; two minutes earlier it is not there yet.
    assert!(flown(220).compliant);
    assert!(flown(0).compliant);
    assert!(flown(220).violations.is_empty());
}

#[test]
fn flights_are_planned_around_a_live_track_only_when_they_would_meet_it() {
    use rgeofield::route::{PlanOptions, Timing, When};
    let f = crossing_agent();
    let (from, to) = (DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0));
    let plan = |departure: u32| {
        let mut o = PlanOptions {
            limit: 0.5,
            lambda: 0.0,
            ..PlanOptions::default()
        };
        let when = When::Flown(Timing {
            departure: secs(departure),
            speed: 10.0,
        });
        f.plan_route_timed(from, to, &mut o, when, None).unwrap()
    };
    // Leaving to meet the agent: a detour (around the unit, ≈ 25 m in radius at the limit),
    // compliant flown, where the straight route is not.
    let around = plan(100);
    assert!(around.report.compliant, "{:?}", around.report);
    assert!(
        around.report.length > 1001.0,
        "length {}",
        around.report.length
    );
    // Leaving after it has passed: straight through its track.
    let after = plan(220);
    assert!(after.report.compliant);
    assert!(
        after.report.length < 1000.01,
        "length {}",
        after.report.length
    );
    // At an instant the agent is away from the route: straight too; at the crossing instant it
    // is in the way.
    let mut o = PlanOptions {
        limit: 0.5,
        lambda: 0.0,
        ..PlanOptions::default()
    };
    let still = f
        .plan_route_timed(from, to, &mut o, When::Fixed(Some(secs(400))), None)
        .unwrap();
    assert!(still.report.length < 1000.01);
    let mut o = PlanOptions {
        limit: 0.5,
        lambda: 0.0,
        ..PlanOptions::default()
    };
    let blocked = f
        .plan_route_timed(from, to, &mut o, When::Fixed(Some(secs(150))), None)
        .unwrap();
    assert!(blocked.report.length > 1001.0 && blocked.report.compliant);
}

/// With a coarse load cutoff the renderer reads every part slot: removed ones must not show.
#[test]
fn removed_units_are_not_drawn_whatever_the_cutoff() {
    let ramp = Ramp::named("prototype").unwrap();
    let area = Aabb {
        min: DVec2::new(-20.0, -20.0),
        max: DVec2::new(20.0, 20.0),
    };
    for combine in ["max", "union"] {
        let mut o = options(combine);
        o.cutoff = 0.01;
        let doc = r#"{"type": "Point", "coordinates": [100, 100]}"#;
        let empty = load_str(doc, &o).unwrap();
        let mut f = load_str(doc, &o).unwrap();
        let point = json!({"type": "Feature", "properties": {},
            "geometry": {"type": "Point", "coordinates": [0, 0], "repulsion": [[25, 0], [0, 25]]}});
        f.upsert("a", &point, None).unwrap();
        assert_ne!(
            f.render_area(area, 32, 32, &ramp).unwrap(),
            empty.render_area(area, 32, 32, &ramp).unwrap()
        );
        f.remove("a").unwrap();
        assert_eq!(
            f.render_area(area, 32, 32, &ramp).unwrap(),
            empty.render_area(area, 32, 32, &ramp).unwrap(),
            "{combine}: a removed unit is still drawn"
        );
    }
}

#[test]
fn a_flight_that_would_never_arrive_is_an_error() {
    use rgeofield::route::{Timing, When};
    let f = crossing_agent();
    let when = When::Flown(Timing {
        departure: secs(100),
        speed: 1e-310,
    });
    let e = f
        .check_route_timed(
            &[DVec2::ZERO, DVec2::new(1000.0, 0.0)],
            &CheckOptions::default(),
            when,
            None,
        )
        .unwrap_err();
    assert!(e.to_string().contains("larger speed"), "{e}");
}
