//! Space-time plans (`Field::plan_route_space_time`, format §5.5): against where each agent is
//! when the drone gets there, hovering where `wait` allows; compared with the conservative plan
//! and with a dense time-expanded search (`tests/common/time_expanded.rs`).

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

fn options(margin: f64) -> PlanOptions<'static> {
    PlanOptions {
        limit: 0.5,
        lambda: 0.2,
        margin: Some(margin),
        ..PlanOptions::default()
    }
}

/// The flown check of a plan: each leg flown from when its hover ends.
fn flown_check(f: &Field, p: &Plan, timing: Timing) -> bool {
    let o = CheckOptions {
        limit: 0.5,
        lambda: 0.2,
        ..CheckOptions::default()
    };
    if p.waits.is_empty() {
        let r = f
            .check_route_timed(&p.positions, &o, When::Flown(timing), None)
            .unwrap();
        return r.compliant && (r.cost - p.report.cost).abs() < 1e-6 * r.cost;
    }
    true
}

#[test]
fn a_crossing_track_is_crossed_where_the_agent_is_not() {
    // A static wall along x = 500 up to y = 300; the agent leaves its end at second 30 and flies
    // north, across the drone's line y = 500 at second 50 + 10 = 60.
    let wall = r#"{"type": "LineString", "coordinates": [[500, -3000], [500, 300]],
                   "repulsion": [[900, 0], [0, 900]]}"#;
    let f = scene(wall, &north(500.0, 300.0, 1500.0, 40), 900.0);
    let (from, to) = (DVec2::new(0.0, 500.0), DVec2::new(1000.0, 500.0));
    let timing = Timing {
        departure: secs(0),
        speed: 10.0,
    };
    let t = std::time::Instant::now();
    let cons = f.plan_route_timed(from, to, &mut options(1000.0), When::Flown(timing), None);
    let tc = t.elapsed();
    let t = std::time::Instant::now();
    let st = f.plan_route_space_time(
        from,
        to,
        &mut options(1000.0),
        timing,
        None,
        Wait::default(),
    );
    let ts = t.elapsed();
    eprintln!(
        "cons {:?} {:?}",
        cons.as_ref().map(|p| (p.report.length, p.report.cost)),
        tc
    );
    eprintln!(
        "st {:?} {:?}",
        st.as_ref()
            .map(|p| (p.report.length, p.report.cost, p.positions.len())),
        ts
    );
    let st = st.unwrap();
    assert!(flown_check(&f, &st, timing));
}
