//! 3-D routes and altitude layers (format §5.4, §5.5 `layers`): exact cuts where a route's
//! height crosses a unit's band, plans that climb over a low restriction when that pays.

use rgeofield::altitude::Height;
use rgeofield::route::{
    CheckInput, CheckOptions, ClimbInput, Heights, LayerInput, PlanInput, PlanOptions, Timing, When,
};
use rgeofield::{load_str, DVec2, Field, LoadOptions};

fn planar(text: &str) -> Field {
    load_str(text, &LoadOptions::planar()).unwrap()
}

/// A point unit at (0, 3) restricting 40 … 60 m, and a 2-D unit far away (every height).
fn banded() -> Field {
    planar(
        r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 3],
         "repulsion": [[9, 0], [0, 9]]}, "properties": {"altitude": {"lower": 40, "upper": 60}}},
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 40]}, "properties": {}}]}"#,
    )
}

fn heights(alts: &[f64]) -> Heights<'_> {
    Heights {
        alts,
        ground: None,
        rate: f64::INFINITY,
    }
}

/// The check of `x` ∈ [−10, 10] at y = 0 climbing 0 → 100 m against a dense sampling written
/// here: Ω at each sample in the field at that sample's height.
#[test]
fn a_band_crossed_mid_segment_counts_exactly_where_the_height_is_in_it() {
    let field = banded();
    let route = [DVec2::new(-10.0, 0.0), DVec2::new(10.0, 0.0)];
    let alts = [0.0, 100.0];
    let limit = 0.1;
    let o = CheckOptions {
        limit,
        ..CheckOptions::default()
    };
    let r = field
        .check_route_3d(&route, heights(&alts), &o, When::Fixed(None))
        .unwrap();
    // Dense sampling: 200 001 points, Ω in the field at each point's height.
    let n = 200_000;
    let (mut energy, mut max, mut inside) = (0.0, 0.0f64, Vec::new());
    for k in 0..=n {
        let f = k as f64 / n as f64;
        let p = route[0] + (route[1] - route[0]) * f;
        let at = field.at(None, Some(Height::above_ground(100.0 * f)));
        let v = at.value_at(p);
        let w = if k == 0 || k == n { 0.5 } else { 1.0 };
        energy += w * v * 20.0 / n as f64;
        max = max.max(v);
        if v >= limit {
            inside.push(20.0 * f);
        }
    }
    assert!(
        (r.energy - energy).abs() <= 1e-4 * energy,
        "{} vs {energy}",
        r.energy
    );
    assert!(r.max_value >= max && r.max_value - max < 1e-6, "{r:?}");
    // The unit reaches the limit on a wider stretch in the plane; the height cuts it at
    // x = −2 and 2 (40 m and 60 m): exactly 8 and 12 along the segment.
    assert_eq!(r.violations.len(), 1, "{r:?}");
    let v = &r.violations[0];
    assert!(
        (v.enter - 8.0).abs() < 1e-9 && (v.exit - 12.0).abs() < 1e-9,
        "{v:?}"
    );
    let (first, last) = (inside[0], inside[inside.len() - 1]);
    assert!((first - 8.0).abs() < 1e-3 && (last - 12.0).abs() < 1e-3);
    // The 2-D check counts the unit all along: a longer stretch.
    let flat = field.check_route(&route, &o).unwrap();
    assert!(flat.violations[0].enter < 7.0 && flat.energy > r.energy);
    // Above the band all along: no violation; touching it at the start only: that point.
    let high = field
        .check_route_3d(&route, heights(&[61.0, 100.0]), &o, When::Fixed(None))
        .unwrap();
    assert!(high.compliant && high.max_value < 0.01, "{high:?}");
    let touch = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0)];
    let t = field
        .check_route_3d(&touch, heights(&[60.0, 100.0]), &o, When::Fixed(None))
        .unwrap();
    let at0 = field
        .at(None, Some(Height::above_ground(60.0)))
        .value_at(touch[0]);
    assert!(
        !t.compliant && t.max_value == at0 && t.energy < 1e-3,
        "{t:?}"
    );
}

/// Flown, a vertical climb takes its height over the rate: inside a unit active from t = 10 s,
/// a climb through its band at 1 m/s meets it, at 10 m/s it is over before.
#[test]
fn climbs_take_time_flown() {
    let field = planar(
        r#"{"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]},
        "properties": {"altitude": {"lower": 5, "upper": 6},
                       "time": {"start": "1970-01-01T00:00:10Z"}}}"#,
    );
    let route = [DVec2::ZERO, DVec2::ZERO, DVec2::new(5.0, 0.0)];
    let alts = [0.0, 20.0, 20.0];
    let flown = When::Flown(Timing {
        departure: 0.0,
        speed: 1.0,
    });
    let o = CheckOptions::default();
    let check = |rate| {
        let z = Heights {
            rate,
            ..heights(&alts)
        };
        field.check_route_3d(&route, z, &o, flown).unwrap()
    };
    // At 1 m/s the drone is in 5 … 6 m from t = 5 to 6 s: before the unit; at 0.5 m/s from 10
    // to 12 s: inside it.
    assert!(check(1.0).compliant, "{:?}", check(1.0));
    let slow = check(0.5);
    assert!(
        !slow.compliant && slow.violations[0].segment == 0,
        "{slow:?}"
    );
}

/// A wall 0 … 40 m high between start and goal; the bands 0–50 m and 50–150 m.
fn walled() -> Field {
    planar(
        r#"{"type": "Feature", "geometry": {"type": "Rectangle", "coordinates": [[45, -30], [55, 30]],
        "repulsion": [[4, 0], [0, 4]]}, "properties": {"altitude": {"lower": 0, "upper": 40}}}"#,
    )
}

fn layers() -> Vec<LayerInput> {
    vec![
        LayerInput {
            lower: 0.0,
            upper: 50.0,
        },
        LayerInput {
            lower: 50.0,
            upper: 150.0,
        },
    ]
}

/// The total of a plan: its cost and its climbing at `cost` per metre.
fn layered_plan(field: &Field, cost: f64) -> rgeofield::route::LayeredPlan {
    let input = PlanInput {
        margin: Some(60.0),
        resolution: Some(1.0),
        layers: Some(layers()),
        climb: Some(ClimbInput {
            rate: Some(2.0),
            cost: Some(cost),
        }),
        ..PlanInput::default()
    };
    let mut r = input.resolve().unwrap();
    let ends = (DVec2::new(0.0, 0.0), DVec2::new(100.0, 0.0));
    field
        .plan_asked((ends.0, None), (ends.1, None), &mut r)
        .unwrap()
}

/// The same plan in the lower band alone (the field at 25 m).
fn low_plan(field: &Field) -> f64 {
    let mut o = PlanOptions {
        margin: Some(60.0),
        resolution: Some(1.0),
        ..PlanOptions::default()
    };
    let p = field
        .plan_route_timed(
            DVec2::ZERO,
            DVec2::new(100.0, 0.0),
            &mut o,
            When::Fixed(None),
            Some(Height::above_ground(25.0)),
        )
        .unwrap();
    assert!(p.report.length > 110.0, "the detour round the wall");
    p.report.cost
}

fn total(p: &rgeofield::route::LayeredPlan, cost: f64) -> f64 {
    p.plan.report.cost + cost * p.climbed
}

#[test]
fn a_plan_climbs_over_a_low_wall_when_that_pays_and_checks_compliant_in_3d() {
    let field = walled();
    let detour = low_plan(&field);
    let p = layered_plan(&field, 0.05);
    let alts = &p.altitudes;
    assert_eq!(alts.len(), p.plan.positions.len());
    assert_eq!(alts.first(), Some(&25.0));
    assert!(alts.contains(&100.0), "climbed: {alts:?}");
    assert_eq!(p.climbed, 150.0, "up 75 m and down 75 m");
    // Climbs are vertical: a position repeated with the new height.
    let climbs = p
        .plan
        .positions
        .windows(2)
        .zip(alts.windows(2))
        .filter(|(w, z)| w[0] == w[1] && z[0] != z[1])
        .count();
    assert_eq!(climbs, 2);
    assert!(p.plan.report.length < 101.0, "{:?}", p.plan.report);
    assert!(total(&p, 0.05) < detour, "{} vs {detour}", total(&p, 0.05));
    // Its own 3-D check is compliant and is the report, flown too.
    let z = Heights {
        alts,
        ground: None,
        rate: 2.0,
    };
    let again = field
        .check_route_3d(
            &p.plan.positions,
            z,
            &CheckOptions::default(),
            When::Fixed(None),
        )
        .unwrap();
    assert!(again.compliant);
    assert_eq!(again, p.plan.report);
    // The same route flat at 25 m crosses the wall.
    let flat = field
        .check_route_timed(
            &p.plan.positions,
            &CheckOptions::default(),
            When::Fixed(None),
            Some(Height::above_ground(25.0)),
        )
        .unwrap();
    assert!(!flat.compliant);
}

#[test]
fn a_plan_stays_low_when_climbing_costs_more_than_the_detour() {
    let field = walled();
    let detour = low_plan(&field);
    let p = layered_plan(&field, 1.0);
    assert!(p.altitudes.iter().all(|&z| z == 25.0), "{:?}", p.altitudes);
    assert_eq!(p.climbed, 0.0);
    assert!(p.plan.report.compliant);
    assert!(
        (total(&p, 1.0) - detour).abs() <= 1e-3 * detour,
        "{} vs {detour}",
        total(&p, 1.0)
    );
}

#[test]
fn layers_climb_and_3d_routes_refuse_bad_input_saying_where_and_why() {
    let plan_err = |layers: Vec<(f64, f64)>, climb: Option<ClimbInput>| {
        let input = PlanInput {
            layers: Some(
                layers
                    .into_iter()
                    .map(|(lower, upper)| LayerInput { lower, upper })
                    .collect(),
            ),
            climb,
            ..PlanInput::default()
        };
        refusal(input.resolve())
    };
    assert!(plan_err(vec![], None).contains("layers must hold at least one band"));
    assert!(plan_err(vec![(0.0, 50.0), (60.0, 55.0)], None).contains(
        "layers[1]: lower and upper must be finite metres with lower below upper, found 60 and 55"
    ));
    assert!(plan_err(vec![(0.0, 50.0), (40.0, 90.0)], None)
        .contains("layers[1]: lower must not be below the upper of the band before it (bands go upwards without overlapping), found 40 and 50"));
    let climb = |rate, cost| {
        Some(ClimbInput {
            rate: Some(rate),
            cost: Some(cost),
        })
    };
    assert!(plan_err(vec![(0.0, 50.0)], climb(0.0, 1.0)).contains("climb.rate must be"));
    assert!(plan_err(vec![(0.0, 50.0)], climb(1.0, -1.0))
        .contains("climb.cost must be a finite number ≥ 0, found -1"));
    let no_layers = PlanInput {
        climb: climb(1.0, 1.0),
        ..PlanInput::default()
    };
    assert!(refusal(no_layers.resolve()).contains("climb needs layers"));
    let with_altitude = PlanInput {
        layers: Some(layers()),
        altitude: Some(10.0),
        ..PlanInput::default()
    };
    assert_eq!(with_altitude.resolve().unwrap_err().kind(), "option");
    // A start outside every band.
    let mut r = PlanInput {
        layers: Some(layers()),
        ..PlanInput::default()
    }
    .resolve()
    .unwrap();
    let e = walled()
        .plan_asked((DVec2::ZERO, Some(200.0)), (DVec2::X * 100.0, None), &mut r)
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid route option: the start's altitude 200 is in none of the layers"
    );
    // 3-D routes: one height per position, finite; no `altitude` beside them.
    let field = banded();
    let route = [DVec2::ZERO, DVec2::X];
    let o = CheckOptions::default();
    let e = field
        .check_route_3d(&route, heights(&[1.0]), &o, When::Fixed(None))
        .unwrap_err();
    assert_eq!(e.kind(), "input");
    let e = field
        .check_route_3d(&route, heights(&[1.0, f64::NAN]), &o, When::Fixed(None))
        .unwrap_err();
    assert!(e.to_string().contains("position 1"), "{e}");
    let req = CheckInput {
        altitude: Some(5.0),
        ..CheckInput::default()
    }
    .resolve()
    .unwrap();
    assert!(refusal(req.heights(Some(&[1.0, 2.0])))
        .contains("give altitude only with [x, y] positions"));
    let ground = CheckInput {
        ground: Some(400.0),
        ..CheckInput::default()
    }
    .resolve()
    .unwrap();
    assert!(refusal(ground.heights(None)).contains("ground needs altitude"));
    assert_eq!(
        ground.heights(Some(&[1.0, 2.0])).unwrap().unwrap().ground,
        Some(400.0)
    );
    let cost = CheckInput {
        climb: Some(ClimbInput {
            rate: None,
            cost: Some(1.0),
        }),
        ..CheckInput::default()
    };
    assert!(refusal(cost.resolve()).contains("climb.cost is planRoute's"));
    // Routes mixing [x, y] and [x, y, z].
    let mixed = serde_json::json!([[0, 0, 1], [1, 1]]);
    let e = rgeofield::route::read_route_3d(&mixed).unwrap_err();
    assert!(
        e.to_string()
            .contains("position 1 has no altitude and position 0 has one"),
        "{e}"
    );
    let (_, alts) =
        rgeofield::route::read_route_3d(&serde_json::json!([[0, 0, 1], [1, 1, 2]])).unwrap();
    assert_eq!(alts, Some(vec![1.0, 2.0]));
}

/// Bands 0–20 m and 80–120 m with a unit in the gap (30–60 m) over all the way up to the
/// wall: a climb passes through the gap, so it is made outside that unit, never through it
/// (climbing at the start would be cheapest, and not compliant).
#[test]
fn climbs_keep_clear_of_units_between_bands() {
    let field = planar(
        r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "geometry": {"type": "Rectangle", "coordinates": [[45, -30], [55, 30]],
         "repulsion": [[4, 0], [0, 4]]}, "properties": {"altitude": {"lower": 0, "upper": 20}}},
        {"type": "Feature", "geometry": {"type": "Rectangle", "coordinates": [[-100, -30], [46, 30]],
         "repulsion": [[4, 0], [0, 4]]}, "properties": {"altitude": {"lower": 30, "upper": 60}}}]}"#,
    );
    let input = PlanInput {
        margin: Some(60.0),
        resolution: Some(1.0),
        layers: Some(vec![
            LayerInput {
                lower: 0.0,
                upper: 20.0,
            },
            LayerInput {
                lower: 80.0,
                upper: 120.0,
            },
        ]),
        climb: Some(ClimbInput {
            rate: None,
            cost: Some(0.01),
        }),
        ..PlanInput::default()
    };
    let mut r = input.resolve().unwrap();
    let p = field
        .plan_asked((DVec2::ZERO, None), (DVec2::new(100.0, 0.0), None), &mut r)
        .unwrap();
    assert!(
        p.plan.report.compliant && p.altitudes.contains(&100.0),
        "{p:?}"
    );
    let climbs: Vec<DVec2> = p
        .plan
        .positions
        .windows(2)
        .zip(p.altitudes.windows(2))
        .filter(|(w, z)| w[0] == w[1] && z[0] != z[1])
        .map(|(w, _)| w[0])
        .collect();
    assert!(!climbs.is_empty());
    for c in &climbs {
        assert!(
            c.x > 46.0 || c.y.abs() > 30.0,
            "a climb through the gap's unit: {climbs:?}"
        );
    }
}

/// The message of an error expected from `r`.
fn refusal<T: std::fmt::Debug>(r: Result<T, rgeofield::route::RouteError>) -> String {
    r.unwrap_err().to_string()
}
