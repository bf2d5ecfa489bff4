//! Routes in wasm (Node): the core check and planner give the native results on the planning
//! room (`tests/fixtures/route/room.rgeojson`, see `tests/common/room.rs`).
#![cfg(target_arch = "wasm32")]

mod common;

use common::room::{self, Obstacles};
use rgeofield::route::{CheckOptions, PlanOptions};
use rgeofield::DVec2;
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn room_plan_is_compliant_and_within_1_percent_of_the_reference() {
    let field = room::field();
    let (from, to) = room::ends();
    let plan = field
        .plan_route(from, to, &mut PlanOptions::default())
        .unwrap();
    assert!(plan.report.compliant);
    let obstacles = Obstacles::of_room();
    for w in plan.positions.windows(2) {
        assert!(!obstacles.crossed_by(w[0], w[1]), "{w:?} crosses a wall");
    }
    let (reference, _) = room::reference(&field, (from, to), 1.0, 1.0).unwrap();
    let cost = plan.report.cost;
    assert!(
        cost <= 1.01 * reference && cost >= reference / 1.04,
        "plan {cost}, reference {reference}"
    );
}

#[wasm_bindgen_test]
fn crossing_a_wall_is_a_violation() {
    let field = room::field();
    // Westwards through the west partition (x = 35).
    let r = field
        .check_route(
            &[DVec2::new(40.0, 20.0), DVec2::new(30.0, 20.0)],
            &CheckOptions::default(),
        )
        .unwrap();
    assert!(!r.compliant && r.risk.is_infinite());
    assert_eq!(r.violations.len(), 1);
}
