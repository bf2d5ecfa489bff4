//! Space-time plans among filed flights (format §5.5, §8.4): two crossing flights planned and
//! filed in order. The second passes behind the first as it is when the drone gets there and,
//! filed, has no conflict with it; hovering, it is filed with its hovers. The conservative plan
//! flies round the first flight's whole track.

use rgeofield::options::Instant;
use rgeofield::route::{FileInput, FileRequest, Plan, PlanOptions, SpaceTime, Timing, Wait, When};
use rgeofield::{DVec2, Field};

/// Departure of the first flight: 2026-06-01T14:00:00Z.
const T: f64 = 1_780_322_400.0;
const SPEED: f64 = 10.0;
const LIMIT: f64 = 0.5;
/// Repulsion `10² I` (radius at Ω = ½: 10·√ln 2 ≈ 8.3).
const REPULSION: [[f64; 2]; 2] = [[100.0, 0.0], [0.0, 100.0]];

use crate::common::far_field as field;

fn timing(departure: f64) -> Timing {
    Timing {
        departure,
        speed: SPEED,
    }
}

fn request(departure: f64) -> FileRequest {
    FileInput {
        departure: Some(Instant::Millis(departure * 1000.0)),
        speed: Some(SPEED),
        repulsion: Some(REPULSION),
    }
    .resolve()
    .unwrap()
}

fn options() -> PlanOptions<'static> {
    PlanOptions {
        limit: LIMIT,
        lambda: 0.2,
        resolution: Some(2.0),
        margin: Some(80.0),
        ..PlanOptions::default()
    }
}

/// The space-time plan of a flight to be filed as [`request`] says.
fn space_time(f: &Field, from: DVec2, to: DVec2, departure: f64, wait: Wait) -> Plan {
    let st = SpaceTime {
        wait,
        repulsion: request(departure).metric,
    };
    f.plan_route_space_time(from, to, &mut options(), timing(departure), None, st)
        .unwrap()
}

/// Flight "a" west to east along y = 0 from x = −40 to 40, leaving at `T`, planned in space
/// and time and filed; "b" south to north along x = 0 from y = −100 would reach y = 0 at
/// `T + 4`, when "a" is there.
fn first_filed() -> (Field, DVec2, DVec2, f64) {
    let mut f = field();
    let (a0, a1) = (DVec2::new(-40.0, 0.0), DVec2::new(40.0, 0.0));
    let a = space_time(&f, a0, a1, T, Wait::default());
    assert!(a.report.length < 80.0 + 1e-6, "{}", a.report.length);
    f.file_flight_hovering("a", &a.positions, &a.waits, &request(T))
        .unwrap();
    (f, DVec2::new(0.0, -100.0), DVec2::new(0.0, 100.0), T - 6.0)
}

/// `plan` filed as "b" leaving at `departure`: the conflicts with "a" at the planning limit
/// and at the default one.
fn conflicts_when_filed(f: &Field, plan: &Plan, hovers: bool, departure: f64) -> usize {
    let mut g = f.clone();
    let waits = if hovers { &plan.waits[..] } else { &[] };
    g.file_flight_hovering("b", &plan.positions, waits, &request(departure))
        .unwrap();
    let at_limit = g.conflicts(LIMIT);
    assert!(g.conflicts(1.0).len() <= at_limit.len());
    at_limit.len()
}

#[test]
fn the_second_of_two_crossing_flights_passes_behind_the_first_and_files_without_conflict() {
    let (f, from, to, departure) = first_filed();
    let cons = f
        .plan_route_timed(
            from,
            to,
            &mut options(),
            When::Flown(timing(departure)),
            None,
        )
        .unwrap();
    let plan = space_time(&f, from, to, departure, Wait::default());
    assert!(plan.report.compliant && plan.waits.is_empty());
    // Round the end of the first flight's track (x = ±(40 + 8.3)) against behind it.
    assert!(cons.report.length > 215.0, "{}", cons.report.length);
    assert!(
        plan.report.length < cons.report.length - 10.0,
        "{} vs {}",
        plan.report.length,
        cons.report.length
    );
    assert_eq!(conflicts_when_filed(&f, &plan, true, departure), 0);
    // Planned as if "a" were not there, the straight line is filed into a conflict.
    let alone = space_time(&field(), from, to, departure, Wait::default());
    assert!(alone.report.length < 200.0 + 1e-6);
    assert_eq!(conflicts_when_filed(&f, &alone, true, departure), 1);
}

/// The held-vertex model is not symmetric (format §8.4): "b", leaving at `T − 5.75`, passes
/// just behind "a", compliant against the vertices the field holds "a" at, while "a", flying
/// on, comes within the limit of a vertex the field would hold "b" at (up to half a spacing
/// from where "b" flies). The plan checks that side too, filed as it will be: it keeps a little
/// wider, and filed, neither is in the other's field at the limit.
#[test]
fn a_flight_planned_just_behind_another_files_without_conflict_either_way() {
    let (f, from, to, _) = first_filed();
    let departure = T - 5.75;
    let plan = space_time(&f, from, to, departure, Wait::default());
    assert!(plan.report.compliant);
    // Behind "a", not round its track (more than 215 long: see the test above).
    assert!(plan.report.length < 205.0, "{}", plan.report.length);
    let mut g = f.clone();
    g.file_flight_hovering("b", &plan.positions, &plan.waits, &request(departure))
        .unwrap();
    assert_eq!(g.conflicts(LIMIT), []);
    // Not vacuous: the two come close.
    let closest = g.conflicts(1e-6);
    assert!(
        closest.first().is_some_and(|c| c.max_value > 0.3),
        "{closest:?}"
    );
}

/// A flight to be filed with a repulsion whose field would reach "a" wherever the plan can go
/// is refused, naming "a"; with the load's default repulsion (tiny here) it is planned.
#[test]
fn a_plan_whose_filed_field_would_reach_an_earlier_flight_is_refused_naming_it() {
    let (f, from, to, departure) = first_filed();
    let wide = SpaceTime {
        wait: Wait::default(),
        repulsion: Some(rgeofield::Metric::new([[1e4, 0.0], [0.0, 1e4]]).unwrap()),
    };
    let timing = timing(departure);
    let e = f
        .plan_route_space_time(from, to, &mut options(), timing, None, wide)
        .unwrap_err();
    assert_eq!(e.kind(), "no-route");
    assert!(e.to_string().contains("filed flight \"a\""), "{e}");
    let default = SpaceTime::from(Wait::default());
    assert!(f
        .plan_route_space_time(from, to, &mut options(), timing, None, default)
        .is_ok());
}

#[test]
fn a_hovering_plan_is_filed_with_its_hovers() {
    let (f, from, to, departure) = first_filed();
    let wait = Wait {
        max: 30.0,
        cost_per_second: 0.0,
    };
    let plan = space_time(&f, from, to, departure, wait);
    // Free hovers: it waits for "a" to pass and flies straight on.
    assert!(!plan.waits.is_empty(), "{:?}", plan.report);
    assert!(plan.report.length < 201.0, "{}", plan.report.length);
    assert_eq!(conflicts_when_filed(&f, &plan, true, departure), 0);
    // Filed without its hovers it would be at the crossing with "a".
    assert_eq!(conflicts_when_filed(&f, &plan, false, departure), 1);
}

#[test]
fn hovers_are_filed_as_a_vertex_held_and_checked() {
    let mut f = field();
    let route = [
        DVec2::new(0.0, 0.0),
        DVec2::new(50.0, 0.0),
        DVec2::new(100.0, 0.0),
    ];
    let hover = rgeofield::route::Hover {
        vertex: 1,
        seconds: 7.0,
    };
    f.file_flight_hovering("h", &route, &[hover], &request(T))
        .unwrap();
    let track = f.flights().next().unwrap().track.clone();
    let at_50: Vec<f64> = track
        .positions
        .iter()
        .zip(&track.times)
        .filter(|(p, _)| p.x == 50.0)
        .map(|(_, &t)| t - T)
        .collect();
    assert_eq!(at_50, [5.0, 12.0]);
    assert_eq!(track.times.last().map(|t| t - T), Some(17.0));
    for bad in [(2, 1.0), (1, -1.0), (1, f64::NAN), (1, f64::INFINITY)] {
        let h = rgeofield::route::Hover {
            vertex: bad.0,
            seconds: bad.1,
        };
        let e = f
            .file_flight_hovering("h", &route, &[h], &request(T))
            .unwrap_err();
        assert_eq!(e.kind(), "input", "{bad:?}: {e}");
    }
}

/// The numbers of BENCHMARKS.md, "Space-time plans": the second flight conservative, in space
/// and time, hovering, and planned as if the first were not there, each filed as "b" — its
/// length and cost, and the pair's closest approach (`conflicts` at a limit below it)
/// (`cargo test --test native crossing_flights_numbers -- --ignored --nocapture`; prints).
#[test]
#[ignore]
fn crossing_flights_numbers() {
    let (f, from, to, departure) = first_filed();
    let hover = Wait {
        max: 30.0,
        cost_per_second: 0.0,
    };
    let plans = [
        (
            "conservative",
            f.plan_route_timed(
                from,
                to,
                &mut options(),
                When::Flown(timing(departure)),
                None,
            )
            .unwrap(),
        ),
        (
            "space-time",
            space_time(&f, from, to, departure, Wait::default()),
        ),
        (
            "space-time, wait 30 s",
            space_time(&f, from, to, departure, hover),
        ),
        (
            "ignoring a",
            space_time(&field(), from, to, departure, Wait::default()),
        ),
    ];
    for (name, p) in &plans {
        let mut g = f.clone();
        g.file_flight_hovering("b", &p.positions, &p.waits, &request(departure))
            .unwrap();
        let closest = g.conflicts(1e-9).first().map_or(0.0, |c| c.max_value);
        let hovered = p.waits.iter().fold(0.0, |s, w| s + w.seconds);
        eprintln!(
            "{name}: length {:.1} cost {:.1} hovered {hovered:.1} s, conflicts at {LIMIT}: {}, closest approach {closest:.3}",
            p.report.length,
            p.report.cost,
            g.conflicts(LIMIT).len()
        );
    }
}
