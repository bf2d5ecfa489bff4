//! `Field::plan_route`: planned routes pass their own check; impossible cases give reasons.
//! The room scene and its reference cost are in `tests/common/room.rs`.

use crate::common::room::{self, Obstacles};
use rgeofield::route::{CheckOptions, Moves, NoRoute, PlanOptions, RouteError, PLAN_SIGMA_CUT};
use rgeofield::{load_str, DVec2, Field, LoadOptions};

/// The plan's numbers are those of checking its positions again.
fn assert_consistent(field: &Field, plan: &rgeofield::route::Plan, limit: f64, lambda: f64) {
    let r = &plan.report;
    assert!(r.compliant, "{r:?}");
    assert!(r.max_value < limit && r.violations.is_empty());
    let again = field
        .check_route(
            &plan.positions,
            &CheckOptions {
                limit,
                lambda,
                ..CheckOptions::default()
            },
        )
        .unwrap();
    assert_eq!(&again, r);
    assert!((r.cost - (r.length + lambda * r.risk)).abs() <= 1e-9 * r.cost);
}

/// The reference grid's step: 0.5 over the 100 × 80 room.
const REFERENCE_STEP: f64 = 0.5;

#[test]
fn the_room_plan_is_within_1_percent_of_an_independent_reference() {
    let field = room::field();
    let (from, to) = room::ends();
    let plan = field
        .plan_route(from, to, &mut PlanOptions::default())
        .unwrap();
    assert_eq!(plan.positions.first(), Some(&from));
    assert_eq!(plan.positions.last(), Some(&to));
    assert_consistent(&field, &plan, 1.0, 1.0);
    let obstacles = Obstacles::of_room();
    for w in plan.positions.windows(2) {
        assert!(!obstacles.crossed_by(w[0], w[1]), "{w:?} crosses a wall");
    }
    // The check's exact cost equals the test's own integral of the same polyline.
    let mine = room::cost_of(&field, &plan.positions, 1.0);
    let cost = plan.report.cost;
    assert!(
        (mine - cost).abs() <= 1e-4 * cost,
        "check {cost}, Simpson {mine}"
    );
    let (reference, path) = room::reference(&field, (from, to), REFERENCE_STEP, 1.0)
        .expect("the reference grid finds a route");
    println!(
        "room: plan cost {cost} ({} waypoints), reference {reference} ({} grid nodes)",
        plan.positions.len(),
        path.len()
    );
    assert!(
        cost <= 1.01 * reference,
        "plan {cost}, reference {reference}"
    );
    // A 16-neighbour grid path is at most 2.75 % longer than the straight one it stands for;
    // a plan cheaper than that allows means the reference (or the check) is wrong.
    assert!(
        cost >= reference / 1.04,
        "plan {cost}, reference {reference}"
    );
    // The 1 % bar tells routes apart: the raw 8-neighbour grid path (about 6 % dearer) fails it.
    let mut raw = PlanOptions {
        moves: Moves::Eight,
        refine: false,
        ..PlanOptions::default()
    };
    let raw = field.plan_route(from, to, &mut raw).unwrap().report.cost;
    assert!(
        raw > 1.01 * reference,
        "raw grid path {raw}, reference {reference}"
    );
}

/// Opt-in (`RGEOFIELD_LARP_DIR`, see `tests/native/field/larp.rs`): Larp's room from (20, 20)
/// to (60, 60). The authors' Larp planner's route costs 73.77 there; a fine 16-neighbour
/// Dijkstra route shortened and refined, 72.91 (the best known).
#[test]
fn larp_room_from_20_20_to_60_60() {
    let Some(text) = crate::field::larp::file("data.rgj") else {
        return;
    };
    let field = load_str(&text, &LoadOptions::planar()).unwrap();
    let (from, to) = (DVec2::new(20.0, 20.0), DVec2::new(60.0, 60.0));
    let plan = field
        .plan_route(from, to, &mut PlanOptions::default())
        .unwrap();
    assert_eq!(plan.positions.first(), Some(&from));
    assert_eq!(plan.positions.last(), Some(&to));
    assert_consistent(&field, &plan, 1.0, 1.0);
    let cost = plan.report.cost;
    assert!(cost < 73.77, "cost {cost}");
    assert!(cost <= 72.91 * 1.001 && cost > 72.0, "cost {cost}");
    println!("larp: cost {cost} with {} waypoints", plan.positions.len());
}

#[test]
fn the_room_reference_sees_every_wall() {
    let field = room::field();
    let (from, to) = room::ends();
    let obstacles = Obstacles::of_room();
    assert_eq!(
        obstacles.count(),
        (6, 3),
        "segments and rectangles of the room"
    );
    // The straight route crosses both partitions: the check and the obstacle test agree.
    assert!(obstacles.crossed_by(from, to));
    let straight = field
        .check_route(&[from, to], &CheckOptions::default())
        .unwrap();
    assert!(!straight.compliant && straight.risk.is_infinite());
    let (reference, path) = room::reference(&field, (from, to), 1.0, 1.0).unwrap();
    for w in path.windows(2) {
        assert!(!obstacles.crossed_by(w[0], w[1]), "{w:?}");
    }
    let check = field.check_route(&path, &CheckOptions::default()).unwrap();
    assert!(check.compliant, "{check:?}");
    assert!(
        (check.cost - reference).abs() <= 1e-4 * reference,
        "{check:?} {reference}"
    );
    // The detour round both partitions is far longer than the straight line.
    assert!(reference > 1.3 * from.distance(to), "{reference}");
}

#[test]
fn lower_limits_and_lambdas_are_respected() {
    let field = room::field();
    let (from, to) = room::ends();
    for (limit, lambda) in [(0.9, 1.0), (0.5, 0.2), (1.0, 5.0), (1.0, 0.0)] {
        let mut o = PlanOptions {
            limit,
            lambda,
            ..PlanOptions::default()
        };
        let plan = field.plan_route(from, to, &mut o).unwrap();
        assert_consistent(&field, &plan, limit, lambda);
    }
}

#[test]
fn a_straight_route_through_empty_space_is_straight() {
    let field = load_str(
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 0], [0, 1]]}"#,
        &LoadOptions::planar(),
    )
    .unwrap();
    let (from, to) = (DVec2::new(100.0, 100.0), DVec2::new(137.0, 121.0));
    let plan = field
        .plan_route(from, to, &mut PlanOptions::default())
        .unwrap();
    assert_eq!(plan.positions, vec![from, to]);
    assert_eq!(plan.report.cost, (to - from).length());
}

#[test]
fn a_thin_wall_is_never_crossed() {
    // A wall from (0, −50) to (0, 50) between start and goal: the plan goes round an end.
    let field = load_str(
        r#"{"type": "LineString", "coordinates": [[0, -50], [0, 50]], "repulsion": [[0.01, 0], [0, 0.01]]}"#,
        &LoadOptions::planar(),
    )
    .unwrap();
    let mut o = PlanOptions {
        margin: Some(60.0),
        ..PlanOptions::default()
    };
    let plan = field
        .plan_route(DVec2::new(-20.0, 0.0), DVec2::new(20.0, 0.0), &mut o)
        .unwrap();
    assert_consistent(&field, &plan, 1.0, 1.0);
    assert!(plan.report.length > 2.0 * (20f64.hypot(50.0)) - 1.0);
}

#[test]
fn start_or_goal_inside_a_restriction() {
    let field = room::field();
    let (from, to) = room::ends();
    let inside = room::inside_the_column();
    let e = field
        .plan_route(inside, to, &mut PlanOptions::default())
        .unwrap_err();
    assert!(
        matches!(e, RouteError::NoRoute(NoRoute::StartRestricted { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("start is inside"), "{e}");
    let e = field
        .plan_route(from, inside, &mut PlanOptions::default())
        .unwrap_err();
    assert!(
        matches!(e, RouteError::NoRoute(NoRoute::GoalRestricted { .. })),
        "{e}"
    );
}

#[test]
fn a_walled_off_goal_has_no_route() {
    // The goal is inside a closed square of walls.
    let field = load_str(
        r#"{"type": "LineString", "coordinates": [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]],
            "repulsion": [[0.25, 0], [0, 0.25]]}"#,
        &LoadOptions::planar(),
    )
    .unwrap();
    let e = field
        .plan_route(
            DVec2::new(-30.0, 0.0),
            DVec2::ZERO,
            &mut PlanOptions::default(),
        )
        .unwrap_err();
    assert!(
        matches!(e, RouteError::NoRoute(NoRoute::Enclosed { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("no compliant route"), "{e}");
}

#[test]
fn cancelling_and_limits() {
    let field = room::field();
    let (from, to) = room::ends();
    let mut calls = 0;
    let mut stop = |_: f64| {
        calls += 1;
        false
    };
    let mut o = PlanOptions {
        resolution: Some(0.02),
        max_cells: 100_000_000,
        progress: Some(&mut stop),
        ..PlanOptions::default()
    };
    let e = field.plan_route(from, to, &mut o).unwrap_err();
    assert_eq!(e, RouteError::Cancelled);
    assert!(calls >= 1);
    let mut small = PlanOptions {
        resolution: Some(0.001),
        ..PlanOptions::default()
    };
    let e = field.plan_route(from, to, &mut small).unwrap_err();
    assert!(matches!(e, RouteError::TooManyCells { .. }), "{e}");
}

#[test]
fn lonlat_plans_are_compliant() {
    let doc = r#"{"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [-86.92, 40.42]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Rectangle",
         "coordinates": [[-86.905, 40.41], [-86.9, 40.43]]}}]}"#;
    let field = load_str(doc, &LoadOptions::default()).unwrap();
    let (from, to) = (DVec2::new(-86.94, 40.42), DVec2::new(-86.88, 40.421));
    let plan = field
        .plan_route(from, to, &mut PlanOptions::default())
        .unwrap();
    assert_consistent(&field, &plan, 1.0, 1.0);
    let straight = field
        .check_route(&[from, to], &CheckOptions::default())
        .unwrap();
    assert!(!straight.compliant && plan.report.cost < 1.2 * straight.length);
}

/// A planar grid of unit cells from the origin (every cell counted as near a blocked one, so
/// every move is tested for crossings).
fn unit_grid(
    nx: usize,
    ny: usize,
    cost: Vec<f32>,
    blocked: Vec<bool>,
) -> rgeofield::route::PlanGrid {
    rgeofield::route::PlanGrid {
        nx,
        ny,
        h: 1.0,
        lo: DVec2::ZERO,
        frame: rgeofield::Frame::at(rgeofield::CoordMode::Planar, DVec2::ZERO),
        cost,
        blocked,
        near_blocked: vec![true; nx * ny],
    }
}

/// A wall with a one-cell gap: every coarse block over the wall holds a blocked cell, so the
/// coarse search finds nothing, and the full grid is searched: the gap is still found.
#[test]
fn a_gap_only_the_fine_grid_sees_is_found() {
    use rgeofield::route::{astar, search, Ends};
    let (nx, ny) = (640, 480);
    let mut blocked = vec![false; nx * ny];
    for j in 0..ny {
        if j != 301 {
            blocked[j * nx + 320] = true;
        }
    }
    let grid = unit_grid(nx, ny, vec![1.0; nx * ny], blocked);
    let moves = Moves::Sixteen.list();
    let (s, g) = (10 * nx + 10, (ny - 10) * nx + nx - 10);
    let found = search(&grid, &moves, &Ends::cells(&grid, s, g), &mut |_| true)
        .unwrap()
        .unwrap();
    let full = astar(&grid, &moves, s, g, &mut |_| true).unwrap().unwrap();
    assert!(found.0.contains(&(301 * nx + 320)), "through the gap");
    assert!((found.1.cost - full.1.cost).abs() <= 1e-9 * full.1.cost);
    // Without a gap there is no path, exactly.
    let mut walled = grid.clone();
    walled.blocked[301 * nx + 320] = true;
    assert!(
        search(&walled, &moves, &Ends::cells(&walled, s, g), &mut |_| true)
            .unwrap()
            .is_none()
    );
}

/// On a large open grid with a few dear regions the corridor search finds the full search's
/// cost.
#[test]
fn the_corridor_search_matches_the_full_search() {
    use rgeofield::route::{astar, search, Ends};
    let (nx, ny) = (600, 600);
    let mut cost = vec![1.0f32; nx * ny];
    for (k, c) in cost.iter_mut().enumerate() {
        let (x, y) = ((k % nx) as f32, (k / nx) as f32);
        for (cx, cy) in [(200.0, 250.0), (380.0, 330.0), (300.0, 120.0)] {
            let d2 = ((x - cx).powi(2) + (y - cy).powi(2)) / 2500.0;
            *c += 4.0 * (-d2).exp();
        }
    }
    let grid = unit_grid(nx, ny, cost, vec![false; nx * ny]);
    let moves = Moves::Sixteen.list();
    let (s, g) = (20 * nx + 20, (ny - 20) * nx + nx - 20);
    let found = search(&grid, &moves, &Ends::cells(&grid, s, g), &mut |_| true)
        .unwrap()
        .unwrap();
    let full = astar(&grid, &moves, s, g, &mut |_| true).unwrap().unwrap();
    assert!(
        found.1.expanded < full.1.expanded,
        "the corridor saves work"
    );
    assert!(
        (found.1.cost - full.1.cost).abs() <= 1e-9 * full.1.cost,
        "{found:?} {full:?}"
    );
}

/// Under the union rule a unit counts once however many parts it has: the planning grid's
/// cost at each cell centre is that of the field's value there (cost = 1 + λ·Ω/(1 − Ω)) — also
/// next to the joints of a many-segment line and among the points of a MultiPoint, where the
/// parts' boxes overlap and the index may report one unit's parts apart.
#[test]
fn union_grid_counts_each_unit_once() {
    let mut o = LoadOptions::planar();
    o.combine = rgeofield::Combine::Union;
    let field = load_str(
        r#"{"type": "FeatureCollection", "features": [
          {"type": "Feature", "properties": {}, "geometry": {"type": "LineString",
           "coordinates": [[10, 10], [20, 14], [30, 10], [40, 16], [50, 10]], "repulsion": [[9, 0], [0, 9]]}},
          {"type": "Feature", "properties": {}, "geometry": {"type": "MultiPoint",
           "coordinates": [[25, 30], [27, 31], [29, 30]], "repulsion": [[16, 0], [0, 16]]}}
        ]}"#,
        &o,
    )
    .unwrap();
    let opts = PlanOptions {
        lambda: 1.0,
        resolution: Some(0.5),
        ..PlanOptions::default()
    };
    let grid = field
        .plan_grid(DVec2::new(0.0, 0.0), DVec2::new(60.0, 40.0), &opts)
        .unwrap();
    let (mut compared, mut wrong) = (0, Vec::new());
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            let x = grid.centre(i, j);
            let v = field.value_at(x);
            if !(1e-3..0.99).contains(&v) {
                continue;
            }
            let c = f64::from(grid.cost[j * grid.nx + i]) - 1.0;
            let from_grid = c / (1.0 + c);
            compared += 1;
            // The fill is f32 and skips a unit where its σ < PLAN_SIGMA_CUT (two units here); a
            // unit counted twice is off by far more.
            if (from_grid - v).abs() > 1e-6 * v + 2.0 * PLAN_SIGMA_CUT {
                wrong.push((x, v, from_grid));
            }
        }
    }
    assert!(compared > 1000, "{compared} cells compared");
    assert!(wrong.is_empty(), "{} of {compared} cells disagree with the field (centre, Ω, Ω of the grid's cost), e.g. {:?}", wrong.len(), &wrong[..wrong.len().min(3)]);
}
