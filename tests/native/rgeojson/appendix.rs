//! The nine RGeoJSON examples of the paper's appendix (typed in as `tests/fixtures/appendix/`),
//! loaded in `planar` mode, against values computed by hand from format §3.
//!
//! Every example has repulsion A = 25·I (a 5-unit kernel), so `q = |g|²/25`, except the
//! GeometryCollection's line, which has its own A = 10·I.

use rgeofield::{load_str, DVec2, Field, LoadOptions};
use std::path::PathBuf;

fn fixture(name: &str) -> String {
    let path: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "tests",
        "fixtures",
        "appendix",
        name,
    ]
    .iter()
    .collect();
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read fixture {}: {e}", path.display()))
}

fn load(name: &str) -> Field {
    load_str(&fixture(name), &LoadOptions::planar())
        .unwrap_or_else(|e| panic!("{name} does not load: {e}"))
}

/// `exp(−q)`.
fn s(q: f64) -> f64 {
    (-q).exp()
}

/// (fixture, geometry type, [(x, y, v)]) with v = 1.0 where Ω = 1, else v = −q where Ω = e^(−q).
type Case = (&'static str, &'static str, &'static [(f64, f64, f64)]);

const CASES: &[Case] = &[
    (
        "a1_point.json",
        "Point",
        &[
            (100.0, 0.0, 1.0),    // the centre
            (105.0, 0.0, -1.0),   // 5 along x: q = 25/25
            (100.0, -3.0, -0.36), // q = 9/25
            (103.0, 4.0, -1.0),   // |g| = 5 diagonally
        ],
    ),
    (
        "a2_linestring.json",
        "LineString",
        &[
            (100.5, 0.5, 1.0),    // on the line
            (101.0, 1.0, 1.0),    // its end
            (100.0, -5.0, -1.0),  // t clamps to 0: g = (0, −5)
            (103.0, 0.0, -0.2),   // t clamps to 1: g = (2, −1), q = 5/25
            (103.5, -2.5, -0.72), // foot (100.5, 0.5): g = (3, −3), q = 18/25
        ],
    ),
    (
        "a3_rectangle.json",
        "Rectangle",
        &[
            (100.5, 0.5, 1.0),    // inside
            (101.0, 0.5, 1.0),    // on a face
            (104.0, 5.0, -1.0),   // beyond the corner (101, 1): g = (3, 4)
            (100.5, -2.0, -0.16), // below: g = (0, −2)
            (97.0, 0.3, -0.36),   // left: g = (−3, 0)
        ],
    ),
    (
        "a4_ellipse.json",
        "Ellipse",
        &[
            (100.0, 0.0, 1.0),    // the centre
            (130.0, 30.0, 1.0),   // inside (|v| = 42.4 < 50)
            (140.0, 30.0, 1.0),   // on the boundary (|v| = 50)
            (155.0, 0.0, -1.0),   // 5 beyond the boundary
            (100.0, -60.0, -4.0), // 10 beyond: q = 100/25
        ],
    ),
    (
        "a5_multipoint.json",
        "MultiPoint",
        &[
            (100.0, 0.0, 1.0),
            (101.0, 1.0, 1.0),
            (101.0, 6.0, -1.0),  // 5 above the second point
            (100.5, 0.5, -0.02), // halfway: q = 0.5/25 for both
        ],
    ),
    (
        "a6_multilinestring.json",
        "MultiLineString",
        &[
            (100.5, 0.5, 1.0),   // on the first line
            (102.5, 2.5, 1.0),   // on the second line
            (103.0, 8.0, -1.0),  // 5 above the end (103, 3)
            (101.5, 1.5, -0.02), // between the lines: g = ±(0.5, 0.5)
        ],
    ),
    (
        "a7_multirectangle.json",
        "MultiRectangle",
        &[
            (100.5, 0.5, 1.0),    // inside the first
            (102.5, 2.5, 1.0),    // inside the second
            (103.0, 8.0, -1.0),   // g = (0, 5) from the second
            (101.5, 1.5, -0.02),  // between the corners (101, 1) and (102, 2)
            (100.5, -4.0, -0.64), // g = (0, −4) from the first
        ],
    ),
    (
        "a8_multiellipse.json",
        "MultiEllipse",
        &[
            (100.0, 0.0, 1.0),    // first centre
            (101.0, 1.0, 1.0),    // second centre
            (100.0, -55.0, -1.0), // 5 below the first (radius 50) ellipse
            // x̂₂ + 1.2·B₂·(1, 0) = (101, 1) + (60, 0): B₂⁻¹v = (1.2, 0), g = (1 − 1/1.2)·v =
            // (10, 0), q = 100/25; the first ellipse gives q = (√3722 − 50)²/25 ≈ 4.85.
            (161.0, 1.0, -4.0),
        ],
    ),
    (
        "a9_geometrycollection.json",
        "GeometryCollection",
        &[
            (100.0, 0.0, 1.0),  // the point
            (101.5, 0.5, 1.0),  // on the line
            (95.0, 0.0, -1.0),  // the point with its own 25·I: q = 25/25 (line: 36/10)
            (103.0, 1.0, -0.1), // the line with its own 10·I: g = (1, 0), q = 1/10
        ],
    ),
];

/// Expected values are written as 1.0 (a full restriction) or as −q (Ω = e^(−q)).
fn expected(v: f64) -> f64 {
    if v == 1.0 {
        1.0
    } else {
        s(-v)
    }
}

#[test]
fn each_example_loads_as_one_unit_without_issues() {
    for &(name, kind, _) in CASES {
        let f = load(name);
        assert_eq!(f.unit_count(), 1, "{name}: unit count");
        assert!(f.issues().is_empty(), "{name}: issues {:?}", f.issues());
        assert_eq!(f.units()[0].kind, kind, "{name}: kind");
        assert_eq!(f.units()[0].path, "features[0]", "{name}: path");
    }
}

#[test]
fn each_example_matches_hand_computed_values() {
    for &(name, _, points) in CASES {
        let f = load(name);
        for &(x, y, v) in points {
            let want = expected(v);
            let got = f.value_at(DVec2::new(x, y));
            assert!(
                (got - want).abs() <= 1e-12,
                "{name} at ({x}, {y}): expected {want}, got {got}"
            );
        }
    }
}

#[test]
fn point_centre_is_exactly_one() {
    assert_eq!(load("a1_point.json").value_at(DVec2::new(100.0, 0.0)), 1.0);
}

#[test]
fn multiellipse_shape_is_read_row_major() {
    // x̂₂ + B₂·u with u = 0.9·(1, 1)/√2 is inside the ellipse B₂ = [[50, 50], [0, 50]] (|u| < 1)
    // but outside the one of its transpose, and outside the first ellipse.
    let f = load("a8_multiellipse.json");
    let u = 0.9 * DVec2::new(1.0, 1.0) / 2f64.sqrt();
    let inside = DVec2::new(101.0 + 50.0 * u.x + 50.0 * u.y, 1.0 + 50.0 * u.y);
    assert_eq!(f.value_at(inside), 1.0, "at {inside}");
}

#[test]
fn geometry_collection_children_keep_their_own_repulsion() {
    // Just outside the line's end, the line's A = 10·I decides, not the point's 25·I.
    let f = load("a9_geometrycollection.json");
    let got = f.value_at(DVec2::new(102.0, 3.0)); // g = (0, 2) from (102, 1)
    assert!((got - s(4.0 / 10.0)).abs() <= 1e-12, "got {got}");
}
