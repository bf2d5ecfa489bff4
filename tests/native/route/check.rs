//! `Field::check_route`: exact maxima and violations, integrals, lengths, errors.
use rgeofield::route::{CheckOptions, RouteError};
use rgeofield::{load_str, Combine, DVec2, Field, LoadOptions};

fn planar(doc: &str) -> Field {
    load_str(doc, &LoadOptions::planar()).unwrap()
}

fn planar_union(doc: &str) -> Field {
    let o = LoadOptions {
        combine: Combine::Union,
        ..LoadOptions::planar()
    };
    load_str(doc, &o).unwrap()
}

/// One geometry per unit type, anisotropic A, non-symmetric B.
const ALL_TYPES: &str = r#"{"type": "FeatureCollection", "features": [
 {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [0, 0],
   "repulsion": [[9, 2], [2, 4]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "LineString",
   "coordinates": [[10, -5], [14, 3], [20, 2]], "repulsion": [[4, -1.5], [-1.5, 2]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "Rectangle",
   "coordinates": [[-12, 6], [-6, 10]], "repulsion": [[3, 1], [1, 6]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "Ellipse", "coordinates": [5, 14],
   "shape": [[3, 2], [0, 1.5]], "repulsion": [[5, 1.8], [1.8, 2]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
   "coordinates": [[[-20, -20], [-10, -18], [-12, -8], [-16, -12], [-22, -10], [-20, -20]]],
   "repulsion": [[2, 0.5], [0.5, 5]]}}
]}"#;

use crate::common::rng::Rng;

fn dense_max(field: &Field, a: DVec2, b: DVec2, n: usize) -> f64 {
    (0..=n)
        .map(|i| field.value_at(a + (b - a) * (i as f64 / n as f64)))
        .fold(0.0, f64::max)
}

#[test]
fn exact_maxima_bound_dense_sampling_for_every_unit_type() {
    for (name, field) in [
        ("max", planar(ALL_TYPES)),
        ("union", planar_union(ALL_TYPES)),
    ] {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let opts = CheckOptions::default();
        for k in 0..300 {
            let a = DVec2::new(rng.f(-30.0, 30.0), rng.f(-30.0, 30.0));
            let b = DVec2::new(rng.f(-30.0, 30.0), rng.f(-30.0, 30.0));
            let r = field.check_route(&[a, b], &opts).unwrap();
            let sampled = dense_max(&field, a, b, 20_000);
            assert!(
                r.max_value >= sampled - 1e-14,
                "{name} route {k} {a}→{b}: exact {} below sampled {sampled}",
                r.max_value
            );
            // The dense sampling comes close to the exact maximum (it can only be lower).
            assert!(
                r.max_value - sampled < 2e-3,
                "{name} route {k} {a}→{b}: exact {} far above sampled {sampled}",
                r.max_value
            );
        }
    }
}

#[test]
fn exact_maximum_of_a_point_unit_is_the_closed_form() {
    // Passing the anisotropic point at x = 0: q(y) = y²·(A⁻¹)₂₂ minimised over the line.
    let field =
        planar(r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[9, 2], [2, 4]]}"#);
    let (a, b) = (DVec2::new(-10.0, 1.0), DVec2::new(10.0, 1.0));
    let r = field
        .check_route(&[a, b], &CheckOptions::default())
        .unwrap();
    // Along y = 1: q(x) = (4x² − 4x + 9)/32, minimum at x = 1/2: q = 8/32.
    let expected = (-0.25f64).exp();
    assert!((r.max_value - expected).abs() < 1e-15, "{}", r.max_value);
}

#[test]
fn crossings_between_samples_are_violations() {
    let cases = [
        (
            "line",
            r#"{"type": "LineString", "coordinates": [[0, -5], [0, 5]], "repulsion": [[1, 0], [0, 1]]}"#,
            DVec2::new(-1.0, 0.123),
            DVec2::new(1.2, -0.321),
        ),
        (
            "rectangle",
            r#"{"type": "Rectangle", "coordinates": [[0, 0], [0.01, 5]], "repulsion": [[1, 0], [0, 1]]}"#,
            DVec2::new(-1.0, 1.0),
            DVec2::new(1.2, 1.5),
        ),
        (
            "ellipse",
            r#"{"type": "Ellipse", "coordinates": [0, 0], "shape": [[0.02, 0.01], [0, 0.005]], "repulsion": [[1, 0], [0, 1]]}"#,
            DVec2::new(-1.0, 0.001),
            DVec2::new(1.2, 0.001),
        ),
        (
            "polygon",
            r#"{"type": "Polygon", "coordinates": [[[0, 0], [0.01, 0], [0.01, 3], [0, 3], [0, 0]]], "repulsion": [[1, 0], [0, 1]]}"#,
            DVec2::new(-1.0, 1.0),
            DVec2::new(1.2, 1.0),
        ),
    ];
    for (name, doc, a, b) in cases {
        let field = planar(doc);
        // Neither end nor the middle is in the restriction.
        for p in [a, b, 0.5 * (a + b)] {
            assert!(field.value_at(p) < 1.0, "{name}: {p} is inside");
        }
        let r = field
            .check_route(&[a, b], &CheckOptions::default())
            .unwrap();
        assert!(!r.compliant, "{name}: {r:?}");
        assert_eq!(r.max_value, 1.0, "{name}");
        assert_eq!(r.violations.len(), 1, "{name}: {:?}", r.violations);
        let v = &r.violations[0];
        assert_eq!((v.segment, v.unit, v.peak), (0, 0, 1.0), "{name}");
        let mid = (b - a).length() / 2.2; // the restriction is at x ≈ 0
        assert!(
            v.enter <= v.exit && (v.enter - mid).abs() < 0.02,
            "{name}: {v:?}"
        );
        assert!(r.risk.is_infinite() && r.cost.is_infinite(), "{name}");
    }
}

#[test]
fn violation_interval_of_a_lower_limit_is_the_closed_form() {
    // Point with A = I: Ω ≥ 0.5 ⇔ r² ≤ ln 2; along y = 0.5 from x = −3 to 3.
    let field =
        planar(r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 0], [0, 1]]}"#);
    let opts = CheckOptions {
        limit: 0.5,
        ..CheckOptions::default()
    };
    let r = field
        .check_route(&[DVec2::new(-3.0, 0.5), DVec2::new(3.0, 0.5)], &opts)
        .unwrap();
    let half = (2f64.ln() - 0.25).sqrt();
    let v = &r.violations[0];
    assert!((v.enter - (3.0 - half)).abs() < 1e-12 && (v.exit - (3.0 + half)).abs() < 1e-12);
    assert!((v.peak - (-0.25f64).exp()).abs() < 1e-15);
    assert!(!r.compliant && r.risk.is_finite());
}

#[test]
fn ellipse_entry_and_exit_are_exact() {
    // Circle of radius 2 (B = 2I): entered at x = −√3, left at √3 along y = 1.
    let field = planar(
        r#"{"type": "Ellipse", "coordinates": [0, 0], "shape": [[2, 0], [0, 2]], "repulsion": [[1, 0], [0, 1]]}"#,
    );
    let r = field
        .check_route(
            &[DVec2::new(-5.0, 1.0), DVec2::new(5.0, 1.0)],
            &CheckOptions::default(),
        )
        .unwrap();
    let v = &r.violations[0];
    let s3 = 3f64.sqrt();
    assert!(
        (v.enter - (5.0 - s3)).abs() < 1e-12 && (v.exit - (5.0 + s3)).abs() < 1e-12,
        "{v:?}"
    );
}

#[test]
fn empty_space_has_no_energy_and_cost_equals_length() {
    let field =
        planar(r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 0], [0, 1]]}"#);
    let route = [
        DVec2::new(100.0, 100.0),
        DVec2::new(130.0, 140.0),
        DVec2::new(160.0, 100.0),
    ];
    let r = field.check_route(&route, &CheckOptions::default()).unwrap();
    assert_eq!(r.energy, 0.0);
    assert_eq!(r.risk, 0.0);
    assert_eq!(r.length, 100.0);
    assert_eq!(r.cost, r.length);
    assert!(r.compliant && r.violations.is_empty());
}

#[test]
fn lonlat_length_of_a_known_segment() {
    let field = load_str(
        r#"{"type": "Point", "coordinates": [0, 0]}"#,
        &LoadOptions::default(),
    )
    .unwrap();
    // One degree of latitude along a meridian: R·π/180 m.
    let r = field
        .check_route(
            &[DVec2::new(10.0, 40.0), DVec2::new(10.0, 41.0)],
            &CheckOptions::default(),
        )
        .unwrap();
    let m = 6_378_137.0 * std::f64::consts::PI / 180.0;
    assert!((r.length - m).abs() < 1e-6, "{}", r.length);
    // One degree of longitude at 40°: R·cos 40°·π/180 (the midpoint frame).
    let r = field
        .check_route(
            &[DVec2::new(10.0, 40.0), DVec2::new(11.0, 40.0)],
            &CheckOptions::default(),
        )
        .unwrap();
    assert!(
        (r.length - m * 40f64.to_radians().cos()).abs() < 1e-6,
        "{}",
        r.length
    );
}

/// Fine fixed-step composite Simpson reference of ∫Ω and ∫T along a polyline.
fn reference(field: &Field, route: &[DVec2], n: usize) -> (f64, f64) {
    let (mut e, mut r) = (0.0, 0.0);
    for w in route.windows(2) {
        let len = (w[1] - w[0]).length();
        let (mut se, mut sr) = (0.0, 0.0);
        for i in 0..=n {
            let wgt = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let v = field.value_at(w[0] + (w[1] - w[0]) * (i as f64 / n as f64));
            se += wgt * v;
            sr += wgt * v / (1.0 - v);
        }
        e += se * len / (3.0 * n as f64);
        r += sr * len / (3.0 * n as f64);
    }
    (e, r)
}

#[test]
fn integrals_match_a_fine_fixed_step_reference() {
    for field in [planar(ALL_TYPES), planar_union(ALL_TYPES)] {
        let route = [
            DVec2::new(-25.0, -3.0),
            DVec2::new(-8.0, 3.0),
            DVec2::new(4.0, 9.5),
            DVec2::new(12.0, 6.0),
            DVec2::new(24.0, 8.0),
        ];
        let opts = CheckOptions {
            rel_tol: 1e-9,
            ..CheckOptions::default()
        };
        let r = field.check_route(&route, &opts).unwrap();
        assert!(r.compliant, "{r:?}");
        let (e, k) = reference(&field, &route, 400_000);
        assert!(
            (r.energy - e).abs() <= 1e-7 * e,
            "energy {} vs {e}",
            r.energy
        );
        assert!((r.risk - k).abs() <= 1e-7 * k, "risk {} vs {k}", r.risk);
        assert!((r.cost - (r.length + r.risk)).abs() < 1e-9 * r.cost);
        // The default tolerance holds too.
        let d = field.check_route(&route, &CheckOptions::default()).unwrap();
        assert!((d.energy - e).abs() <= 1e-6 * e && (d.risk - k).abs() <= 1e-6 * k);
    }
}

#[test]
fn violations_name_segment_unit_and_collection() {
    let doc = r#"{"search": {"longitude": 0, "latitude": 0, "radius": 5000},
      "dbs": {"HOSPITALS": [{"geometry": {"type": "Rectangle",
                             "coordinates": [[0.001, -0.001], [0.002, 0.001]]}}]}}"#;
    let field = load_str(doc, &LoadOptions::default()).unwrap();
    let route = [
        DVec2::new(-0.01, 0.0),
        DVec2::new(0.0, 0.0),
        DVec2::new(0.01, 0.0),
    ];
    let r = field.check_route(&route, &CheckOptions::default()).unwrap();
    assert_eq!(r.violations.len(), 1);
    let v = &r.violations[0];
    assert_eq!((v.segment, v.unit), (1, 0));
    assert_eq!(v.collection.as_deref(), Some("HOSPITALS"));
    let m = 6_378_137.0 * std::f64::consts::PI / 180.0 * 0.001;
    assert!(
        (v.enter - m).abs() < 1e-6 && (v.exit - 2.0 * m).abs() < 1e-6,
        "{v:?}"
    );
}

#[test]
fn bad_routes_are_typed_errors() {
    let field = planar(r#"{"type": "Point", "coordinates": [0, 0]}"#);
    let o = CheckOptions::default();
    assert_eq!(
        field.check_route(&[DVec2::ZERO], &o),
        Err(RouteError::TooFewPositions(1))
    );
    assert_eq!(
        field.check_route(&[DVec2::ZERO, DVec2::new(f64::NAN, 0.0)], &o),
        Err(RouteError::NotFinite { index: 1 })
    );
    let bad = CheckOptions { limit: 1.5, ..o };
    assert!(matches!(
        field.check_route(&[DVec2::ZERO, DVec2::ONE], &bad),
        Err(RouteError::BadOption(_))
    ));
    let lonlat = load_str(
        r#"{"type": "Point", "coordinates": [0, 0]}"#,
        &LoadOptions::default(),
    )
    .unwrap();
    let e = lonlat
        .check_route(&[DVec2::ZERO, DVec2::new(200.0, 0.0)], &o)
        .unwrap_err();
    assert!(matches!(e, RouteError::OutOfRange { index: 1, .. }));
    assert!(e.to_string().contains("planar"), "{e}");
}

#[test]
fn route_through_a_restricted_point_is_not_compliant() {
    let field =
        planar(r#"{"type": "Point", "coordinates": [1, 1], "repulsion": [[1, 0], [0, 1]]}"#);
    let r = field
        .check_route(
            &[DVec2::new(0.0, 0.0), DVec2::new(2.0, 2.0)],
            &CheckOptions::default(),
        )
        .unwrap();
    assert_eq!(r.max_value, 1.0);
    assert!(!r.compliant && r.risk.is_infinite());
    // λ = 0: cost is the length even though the risk is infinite.
    let r0 = field
        .check_route(
            &[DVec2::new(0.0, 0.0), DVec2::new(2.0, 2.0)],
            &CheckOptions {
                lambda: 0.0,
                ..CheckOptions::default()
            },
        )
        .unwrap();
    assert_eq!(r0.cost, r0.length);
}
