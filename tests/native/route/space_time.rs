//! Space-time plans (`Field::plan_route_space_time`, format §5.5): against where each agent is
//! when the drone gets there, hovering where `wait` allows; compared with the conservative plan
//! and with a dense time-expanded search (`tests/common/time_expanded.rs`).

use crate::common::rng::Rng;
use crate::common::time_expanded::{reference_cost, Problem};
use rgeofield::route::{CheckOptions, Plan, PlanOptions, Timing, Wait, When};
use rgeofield::time::parse_rfc3339;
use rgeofield::{load_str, DVec2, Field, LoadOptions};
use serde_json::{json, Value};

/// `2026-06-01T14:00:00Z + s` (s < 3600, whole).
fn clock(s: u32) -> String {
    format!("2026-06-01T14:{:02}:{:02}Z", s / 60, s % 60)
}

fn secs(s: u32) -> f64 {
    parse_rfc3339(&clock(s)).unwrap()
}

/// A field of the `static` document and one agent flying `path` (vertex, second) with
/// repulsion `r` (radius at Ω = ½: √(r·ln 2)).
fn scene(doc: &str, path: &[(f64, f64, u32)], r: f64) -> Field {
    let mut f = load_str(doc, &LoadOptions::planar()).unwrap();
    let coords: Vec<Value> = path.iter().map(|&(x, y, _)| json!([x, y])).collect();
    let times: Vec<String> = path.iter().map(|&(_, _, t)| clock(t)).collect();
    let track = json!({"type": "Feature", "properties": {"times": times},
        "geometry": {"type": "LineString", "coordinates": coords, "repulsion": [[r, 0], [0, r]]}});
    f.upsert("agent", &track, None).unwrap();
    f
}

/// An agent moving along x = `x` from `y0` to `y1` at 10 per second, one vertex every second,
/// leaving at second `t`.
fn north(x: f64, y0: f64, y1: f64, t: u32) -> Vec<(f64, f64, u32)> {
    let n = ((y1 - y0) / 10.0) as u32;
    (0..=n)
        .map(|k| (x, y0 + 10.0 * f64::from(k), t + k))
        .collect()
}

/// The space-time plan from `from` to `to` leaving at `timing`, never hovering, over a
/// search box 1 000 beyond the two.
fn unhurried(f: &Field, from: DVec2, to: DVec2, timing: Timing) -> Plan {
    f.plan_route_space_time(
        from,
        to,
        &mut options(1000.0),
        timing,
        None,
        Wait::default().into(),
    )
    .unwrap()
}

fn options(margin: f64) -> PlanOptions<'static> {
    PlanOptions {
        limit: 0.5,
        lambda: 0.2,
        margin: Some(margin),
        ..PlanOptions::default()
    }
}

/// A plan's flown check: without hovers one `check_route_timed` of its positions, equal to
/// its report; with hovers each leg flown from when its hover ends, and each hover point below
/// the limit at every half second of its hover.
fn assert_flown_compliant(f: &Field, p: &Plan, timing: Timing) {
    let o = CheckOptions {
        limit: 0.5,
        lambda: 0.2,
        ..CheckOptions::default()
    };
    let flown = |route: &[DVec2], departure: f64| {
        let when = When::Flown(Timing {
            departure,
            ..timing
        });
        f.check_route_timed(route, &o, when, None).unwrap()
    };
    if p.waits.is_empty() {
        let r = flown(&p.positions, timing.departure);
        assert!(r.compliant, "{r:?}");
        assert!((r.cost - p.report.cost).abs() <= 1e-9 * r.cost);
        return;
    }
    let (mut first, mut t) = (0, timing.departure);
    let mut length = 0.0;
    for w in p
        .waits
        .iter()
        .map(|w| (w.vertex, w.seconds))
        .chain([(p.positions.len() - 1, 0.0)])
    {
        let leg = &p.positions[first..=w.0];
        if leg.len() >= 2 {
            let r = flown(leg, t);
            assert!(r.compliant, "leg from {first}: {r:?}");
            length += r.length;
            t += r.length / timing.speed;
        }
        let at = p.positions[w.0];
        for k in 0..=(2.0 * w.1) as usize {
            let v = f.at(Some(t + 0.5 * k as f64), None).value_at(at);
            assert!(v < 0.5, "hover at {at} + {k}/2 s: {v}");
        }
        (first, t) = (w.0, t + w.1);
    }
    assert!((length - p.report.length).abs() <= 1e-9 * length);
}

#[test]
fn a_crossing_track_is_crossed_where_the_agent_is_not_instead_of_around_its_future() {
    // A static wall along x = 500 up to y = 300; the agent leaves its end at second 40 and
    // flies north at 10 per second, across the drone's line y = 500 at second 60. The drone
    // (10 per second from x = 0) is there at second 50, 100 ahead of it; the conservative plan
    // counts every place the agent will be while the drone could get there: wall and track
    // together close the line up to y ≈ 1300, and it flies round their end.
    let wall = r#"{"type": "LineString", "coordinates": [[500, -3000], [500, 300]],
                   "repulsion": [[900, 0], [0, 900]]}"#;
    let f = scene(wall, &north(500.0, 300.0, 1500.0, 40), 900.0);
    let (from, to) = (DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0));
    let timing = Timing {
        departure: secs(0),
        speed: 10.0,
    };
    let cons = f
        .plan_route_timed(from, to, &mut options(1000.0), When::Flown(timing), None)
        .unwrap();
    let plan = unhurried(&f, from, to, timing);
    assert!(cons.report.length > 1500.0, "{}", cons.report.length);
    assert!(plan.report.length < 1001.0, "{}", plan.report.length);
    assert!(plan.waits.is_empty());
    assert_flown_compliant(&f, &plan, timing);
    // Leaving 20 s later the drone reaches the line 10 s after the agent: behind it, straight.
    let later = Timing {
        departure: secs(20),
        ..timing
    };
    let behind = unhurried(&f, from, to, later);
    assert!(behind.report.length < 1001.0, "{}", behind.report.length);
    assert_flown_compliant(&f, &behind, later);
    // Flown at the departure the other plan was made for, the straight line meets the agent.
    let o = CheckOptions {
        limit: 0.5,
        ..CheckOptions::default()
    };
    let straight = f
        .check_route_timed(
            &[from, to],
            &o,
            When::Flown(Timing {
                departure: secs(10),
                ..timing
            }),
            None,
        )
        .unwrap();
    assert!(!straight.compliant);
}

/// The total of a plan: its cost and what its hovers cost.
fn total(p: &Plan, wait: Wait) -> f64 {
    p.report.cost + wait.cost_per_second * p.waits.iter().map(|w| w.seconds).sum::<f64>()
}

/// A small seeded scene: two static points and an agent crossing the drone's line near when the
/// drone gets there.
fn small_scene(seed: u64) -> Field {
    let mut rng = Rng::seeded(seed);
    let mut pts = Vec::new();
    for _ in 0..2 {
        let (x, y) = (rng.f(100.0, 300.0), rng.f(120.0, 300.0));
        pts.push(format!(
            r#"{{"type": "Feature", "properties": {{}}, "geometry": {{"type": "Point", "coordinates": [{x}, {y}], "repulsion": [[300, 0], [0, 300]]}}}}"#
        ));
    }
    let doc = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        pts.join(",")
    );
    let x = rng.f(150.0, 250.0);
    let speed = rng.f(4.0, 12.0);
    // At the line y = 205 about when the drone (10 per second from x = 25) is.
    let cross = (x - 25.0) / 10.0 + rng.f(-6.0, 6.0) + 100.0;
    let path: Vec<(f64, f64, u32)> = (0..=60)
        .map(|k| {
            let t = cross - 30.0 + 2.0 * f64::from(k);
            (x, 205.0 + speed * (t - cross), t.round() as u32)
        })
        .collect();
    scene(&doc, &path, 400.0)
}

/// The reference problem of the small scenes: 40 × 40 cells of 10 over [0, 400]².
fn small_problem(wait: Wait) -> Problem {
    Problem {
        lo: DVec2::ZERO,
        n: 40,
        h: 10.0,
        limit: 0.5,
        lambda: 0.2,
        speed: 10.0,
        departure: secs(100),
        steps: 400,
        wait_max: wait.max,
        wait_cost: wait.cost_per_second,
    }
}

fn small_options() -> PlanOptions<'static> {
    PlanOptions {
        resolution: Some(5.0),
        margin: Some(175.0),
        ..options(0.0)
    }
}

#[test]
fn small_scenes_cost_within_one_percent_of_a_dense_time_expanded_search() {
    let (from, to) = (DVec2::new(25.0, 205.0), DVec2::new(375.0, 205.0));
    let timing = Timing {
        departure: secs(100),
        speed: 10.0,
    };
    let waits = [
        Wait::default(),
        Wait {
            max: 600.0,
            cost_per_second: 2.0,
        },
    ];
    for seed in 1..=4 {
        let f = small_scene(seed);
        for wait in waits {
            let p = small_problem(wait);
            let reference = reference_cost(&f, &p, 20 * 40 + 2, 20 * 40 + 37).unwrap();
            let plan = f
                .plan_route_space_time(from, to, &mut small_options(), timing, None, wait.into())
                .unwrap();
            assert_flown_compliant(&f, &plan, timing);
            let mine = total(&plan, wait);
            eprintln!(
                "seed {seed} wait {wait:?}: {mine} vs {reference} ({:+.3} %)",
                100.0 * (mine / reference - 1.0)
            );
            assert!(
                mine <= 1.01 * reference,
                "seed {seed}: {mine} vs {reference}"
            );
        }
    }
}

#[test]
fn space_time_plans_are_never_worse_than_conservative_ones() {
    let (from, to) = (DVec2::new(25.0, 205.0), DVec2::new(375.0, 205.0));
    let timing = Timing {
        departure: secs(100),
        speed: 10.0,
    };
    let mut better = 0;
    for seed in 5..=10 {
        let f = small_scene(seed);
        let cons = f
            .plan_route_timed(from, to, &mut small_options(), When::Flown(timing), None)
            .unwrap();
        let plan = f
            .plan_route_space_time(
                from,
                to,
                &mut small_options(),
                timing,
                None,
                Wait::default().into(),
            )
            .unwrap();
        assert_flown_compliant(&f, &plan, timing);
        assert!(plan.report.cost <= cons.report.cost, "seed {seed}");
        better += usize::from(plan.report.cost < 0.999 * cons.report.cost);
    }
    // The agent is in the conservative plan's way in most of these scenes.
    assert!(better >= 3, "{better}");
}

/// A wall along x = 500 with one opening at 480 … 520, and an agent that flies through the
/// opening and stays in it from second 35 to 75 (the drone, from x = 0 at 10 per second,
/// would pass at second 50).
fn corridor() -> Field {
    let wall = r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "LineString",
         "coordinates": [[500, -3000], [500, 470]], "repulsion": [[100, 0], [0, 100]]}},
        {"type": "Feature", "properties": {}, "geometry": {"type": "LineString",
         "coordinates": [[500, 530], [500, 3000]], "repulsion": [[100, 0], [0, 100]]}}]}"#;
    let mut path = vec![(500.0, 300.0, 15)];
    path.extend((0..=40).map(|k| (500.0, 500.0, 35 + k)));
    path.push((500.0, 700.0, 95));
    scene(wall, &path, 900.0)
}

#[test]
fn a_drone_hovers_while_an_agent_holds_the_only_opening_and_only_when_allowed() {
    let f = corridor();
    let (from, to) = (DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0));
    let timing = Timing {
        departure: secs(0),
        speed: 10.0,
    };
    let wait = Wait {
        max: 60.0,
        cost_per_second: 1.0,
    };
    let plan = f
        .plan_route_space_time(from, to, &mut options(200.0), timing, None, wait.into())
        .unwrap();
    assert_flown_compliant(&f, &plan, timing);
    let hovered: f64 = plan.waits.iter().map(|w| w.seconds).sum();
    assert!(hovered > 10.0, "{:?}", plan.waits);
    assert!(plan.waits.iter().all(|w| w.seconds <= wait.max));
    assert!(plan.report.length < 1100.0, "{}", plan.report.length);
    // A shorter longest wait is kept too.
    let short = Wait { max: 8.0, ..wait };
    if let Ok(p) =
        f.plan_route_space_time(from, to, &mut options(200.0), timing, None, short.into())
    {
        assert!(
            p.waits.iter().all(|w| w.seconds <= 8.0 + 1e-9),
            "{:?}",
            p.waits
        );
        assert_flown_compliant(&f, &p, timing);
    }
    // Without `wait` it never hovers (and the conservative plan finds no way at all).
    let none = f.plan_route_space_time(
        from,
        to,
        &mut options(200.0),
        timing,
        None,
        Wait::default().into(),
    );
    if let Ok(p) = &none {
        assert!(p.waits.is_empty());
        assert_flown_compliant(&f, p, timing);
    }
    assert!(f
        .plan_route_timed(from, to, &mut options(200.0), When::Flown(timing), None)
        .is_err());
}

/// BENCHMARKS.md, the crossing scene: cost and plan time, space-time against conservative
/// (`cargo test --release --test native crossing_timings -- --ignored --nocapture`; prints,
/// asserts nothing about time).
#[test]
#[ignore]
fn crossing_timings() {
    let wall = r#"{"type": "LineString", "coordinates": [[500, -3000], [500, 300]],
                   "repulsion": [[900, 0], [0, 900]]}"#;
    let f = scene(wall, &north(500.0, 300.0, 1500.0, 40), 900.0);
    let (from, to) = (DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0));
    for departure in [0, 20] {
        let timing = Timing {
            departure: secs(departure),
            speed: 10.0,
        };
        let median = |run: &dyn Fn() -> Plan| {
            let mut times = Vec::new();
            let mut plan = run();
            for _ in 0..7 {
                let t = std::time::Instant::now();
                plan = run();
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
            times.sort_by(f64::total_cmp);
            (plan, times[3])
        };
        let (c, tc) = median(&|| {
            f.plan_route_timed(from, to, &mut options(1000.0), When::Flown(timing), None)
                .unwrap()
        });
        let (s, ts) = median(&|| unhurried(&f, from, to, timing));
        eprintln!(
            "departure {departure}: conservative cost {:.1} length {:.1} {tc:.1} ms; space-time cost {:.1} length {:.1} {ts:.1} ms ({} cells, {} expanded, {} flights checked)",
            c.report.cost, c.report.length, s.report.cost, s.report.length, s.cells, s.expanded, s.evaluations
        );
    }
}

#[test]
fn switches_the_drone_cannot_meet_do_not_coarsen_its_epochs() {
    // The crossing scene with an agent whose track has a vertex every 10 s (from y = 300 at
    // second 45, north at 10 per second): the drone, at x = 500 at second 50, passes 100 ahead
    // of the agent's piece of seconds 45–55 (y 300–400). And a crowd of agents in the far
    // corner switching every second up to second 44, before the drone could get there (2 km
    // away: 200 s). Counted, their switches outnumber the epochs the grid allows many times
    // over, and the one epoch left for the rest of the flight holds the agent's whole track.
    let wall = r#"{"type": "LineString", "coordinates": [[500, -3000], [500, 300]],
                   "repulsion": [[900, 0], [0, 900]]}"#;
    let agent: Vec<(f64, f64, u32)> = (0..=12)
        .map(|k| (500.0, 300.0 + 100.0 * f64::from(k), 45 + 10 * k))
        .collect();
    let mut f = scene(wall, &agent, 900.0);
    for a in 0..80u32 {
        let x = 1600.0 + 5.0 * f64::from(a);
        let path: Vec<(f64, f64, u32)> = (0..=38).map(|k| (x, 1300.0 + f64::from(k), k)).collect();
        let coords: Vec<Value> = path.iter().map(|&(x, y, _)| json!([x, y])).collect();
        // Each agent a fraction of a second after the one before: switches at distinct instants.
        let times: Vec<String> = path
            .iter()
            .map(|&(_, _, t)| format!("{}.{:03}Z", clock(t).trim_end_matches('Z'), 12 * a))
            .collect();
        let track = json!({"type": "Feature", "properties": {"times": times},
            "geometry": {"type": "LineString", "coordinates": coords,
                         "repulsion": [[100, 0], [0, 100]]}});
        f.upsert(&format!("crowd{a}"), &track, None).unwrap();
    }
    let (from, to) = (DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0));
    let timing = Timing {
        departure: secs(0),
        speed: 10.0,
    };
    let plan = unhurried(&f, from, to, timing);
    // The search itself flies straight (the grid path joins the cells' centres, 996 long);
    // with the crowd's switches counted, its grid path detoured (1 016) and only the
    // shortening found the straight line.
    eprintln!("grid cost {}, expanded {}", plan.grid_cost, plan.expanded);
    assert!(plan.grid_cost < 1000.0, "{}", plan.grid_cost);
    assert!(plan.report.length < 1001.0, "{}", plan.report.length);
    assert_flown_compliant(&f, &plan, timing);
}
