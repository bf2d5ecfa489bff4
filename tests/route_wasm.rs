//! Routes in wasm (Node): the core check and planner give the native results.
#![cfg(target_arch = "wasm32")]

use rgeofield::route::{CheckOptions, PlanOptions};
use rgeofield::{load_str, DVec2, LoadOptions};
use wasm_bindgen_test::wasm_bindgen_test;

const LARP: &str = include_str!("../../shared/data/larp/data.rgj");

#[wasm_bindgen_test]
fn larp_plan_is_compliant_and_cheap() {
    let field = load_str(LARP, &LoadOptions::planar()).unwrap();
    let plan = field
        .plan_route(
            DVec2::new(20.0, 20.0),
            DVec2::new(60.0, 60.0),
            &mut PlanOptions::default(),
        )
        .unwrap();
    assert!(plan.report.compliant);
    // Larp's own planner reaches 73.77 here; a fine Dijkstra route shortened and refined, 72.91.
    assert!(
        plan.report.cost <= 72.91 * 1.001 && plan.report.cost > 72.0,
        "{}",
        plan.report.cost
    );
}

#[wasm_bindgen_test]
fn crossing_a_wall_is_a_violation() {
    let field = load_str(LARP, &LoadOptions::planar()).unwrap();
    let r = field
        .check_route(
            &[DVec2::new(20.0, 50.0), DVec2::new(5.0, 50.0)],
            &CheckOptions::default(),
        )
        .unwrap();
    assert!(!r.compliant && r.risk.is_infinite());
    assert_eq!(r.violations.len(), 1);
}
