//! Behaviour of each unit type and of each accepted container (format §1–3), one behaviour per
//! test. Values are computed by hand from format §3.

use crate::common::rng::Rng;
use rgeofield::{load_str, load_value, Combine, DVec2, Field, LoadOptions};

/// R of format §2, written out here rather than taken from the crate.
const R: f64 = 6_378_137.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

fn planar(doc: &str) -> Field {
    load_str(doc, &LoadOptions::planar()).unwrap_or_else(|e| panic!("does not load: {e}\n{doc}"))
}

fn lonlat(doc: &str) -> Field {
    load_str(doc, &LoadOptions::default()).unwrap_or_else(|e| panic!("does not load: {e}\n{doc}"))
}

fn assert_close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-12,
        "{what}: expected {want}, got {got} (difference {:e})",
        got - want
    );
}

fn e(q: f64) -> f64 {
    (-q).exp()
}

/// A deterministic grid of points covering `[x0, x1] × [y0, y1]`.
fn grid(x0: f64, x1: f64, y0: f64, y1: f64, n: usize) -> Vec<DVec2> {
    let mut out = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let t = i as f64 / n as f64;
            let u = j as f64 / n as f64;
            out.push(DVec2::new(x0 + t * (x1 - x0), y0 + u * (y1 - y0)));
        }
    }
    out
}

/// Asserts that two fields give bit-identical values at every point.
fn assert_same_field(a: &Field, b: &Field, points: &[DVec2], what: &str) {
    for &p in points {
        let (va, vb) = (a.value_at(p), b.value_at(p));
        assert!(va == vb, "{what}: at {p}: {va} vs {vb}");
    }
}

// ---------------------------------------------------------------------------------------------
// Points and lines

#[test]
fn point_inside_and_outside() {
    let f = planar(r#"{"type": "Point", "coordinates": [3, 4], "repulsion": [[4, 0], [0, 9]]}"#);
    assert_eq!(f.value_at(DVec2::new(3.0, 4.0)), 1.0);
    assert_close(
        f.value_at(DVec2::new(5.0, 4.0)),
        e(4.0 / 4.0),
        "2 along x, A11 = 4",
    );
    assert_close(
        f.value_at(DVec2::new(3.0, 1.0)),
        e(9.0 / 9.0),
        "3 along y, A22 = 9",
    );
    assert_close(
        f.value_at(DVec2::new(4.0, 5.0)),
        e(1.0 / 4.0 + 1.0 / 9.0),
        "diagonal",
    );
}

#[test]
fn line_on_beside_and_beyond_its_ends() {
    let f = planar(r#"{"type": "LineString", "coordinates": [[0, 0], [10, 0], [10, 10]]}"#);
    for p in [(0.0, 0.0), (5.0, 0.0), (10.0, 0.0), (10.0, 7.5)] {
        assert_eq!(
            f.value_at(DVec2::new(p.0, p.1)),
            1.0,
            "on the line at {p:?}"
        );
    }
    assert_close(
        f.value_at(DVec2::new(5.0, -1.5)),
        e(2.25),
        "beside the first segment",
    );
    assert_close(
        f.value_at(DVec2::new(-2.0, 1.0)),
        e(5.0),
        "beyond the start: g = (−2, 1)",
    );
    assert_close(
        f.value_at(DVec2::new(11.0, 12.0)),
        e(5.0),
        "beyond the end: g = (1, 2)",
    );
    // Inside the corner both segments are 1 away; the smaller q wins (here they tie).
    assert_close(
        f.value_at(DVec2::new(9.0, 1.0)),
        e(1.0),
        "inside the corner",
    );
}

#[test]
fn line_projection_is_euclidean_even_with_anisotropic_repulsion() {
    // format §3: t is the Euclidean projection parameter, g = x − (x̂1 + t d), q = gᵀA⁻¹g.
    let f = planar(
        r#"{"type": "LineString", "coordinates": [[0, 0], [4, 4]], "repulsion": [[4, 1.5], [1.5, 2]]}"#,
    );
    let x = DVec2::new(3.0, 0.0); // t = 12/32 = 0.375, foot (1.5, 1.5), g = (1.5, −1.5)
    let (gx, gy) = (1.5, -1.5);
    let det = 4.0 * 2.0 - 1.5 * 1.5;
    let q = (2.0 * gx * gx - 2.0 * 1.5 * gx * gy + 4.0 * gy * gy) / det;
    assert_close(f.value_at(x), e(q), "anisotropic line");
}

#[test]
fn zero_length_segments_behave_as_points() {
    let point =
        planar(r#"{"type": "Point", "coordinates": [1, 2], "repulsion": [[2, 0.5], [0.5, 1]]}"#);
    let docs = [
        r#"{"type": "LineString", "coordinates": [[1, 2], [1, 2]], "repulsion": [[2, 0.5], [0.5, 1]]}"#,
        r#"{"type": "MultiLineString", "coordinates": [[[1, 2], [1, 2], [1, 2]]], "repulsion": [[2, 0.5], [0.5, 1]]}"#,
    ];
    for doc in docs {
        let line = planar(doc);
        for p in grid(-3.0, 5.0, -2.0, 6.0, 40) {
            let (v, w) = (line.value_at(p), point.value_at(p));
            assert!(!v.is_nan(), "NaN at {p} for {doc}");
            assert_close(v, w, &format!("{doc} at {p}"));
            let g = line.gradient_at(p);
            assert!(g.is_finite(), "gradient {g} at {p} for {doc}");
            assert!(
                (g - point.gradient_at(p)).length() <= 1e-12,
                "gradient at {p}"
            );
        }
        assert_eq!(line.value_at(DVec2::new(1.0, 2.0)), 1.0);
        assert_eq!(line.gradient_at(DVec2::new(1.0, 2.0)), DVec2::ZERO);
    }
}

#[test]
fn linestring_with_repeated_vertex_has_no_nan() {
    let f = planar(r#"{"type": "LineString", "coordinates": [[0, 0], [2, 0], [2, 0], [2, 3]]}"#);
    for p in grid(-1.0, 4.0, -1.0, 4.0, 25) {
        assert!(
            f.value_at(p).is_finite() && f.gradient_at(p).is_finite(),
            "at {p}"
        );
    }
    assert_close(
        f.value_at(DVec2::new(3.0, 0.0)),
        e(1.0),
        "beside the repeated vertex",
    );
}

// ---------------------------------------------------------------------------------------------
// Rectangles

#[test]
fn rectangle_inside_boundary_and_outside() {
    let f = planar(r#"{"type": "Rectangle", "coordinates": [[0, 0], [4, 2]]}"#);
    for p in [(1.0, 1.0), (0.0, 0.0), (4.0, 2.0), (4.0, 1.0), (2.0, 0.0)] {
        assert_eq!(
            f.value_at(DVec2::new(p.0, p.1)),
            1.0,
            "inside or on the boundary at {p:?}"
        );
    }
    assert_close(f.value_at(DVec2::new(5.0, 1.0)), e(1.0), "right");
    assert_close(f.value_at(DVec2::new(-0.5, 1.0)), e(0.25), "left");
    assert_close(f.value_at(DVec2::new(2.0, 3.5)), e(2.25), "above");
    assert_close(f.value_at(DVec2::new(2.0, -2.0)), e(4.0), "below");
    assert_close(
        f.value_at(DVec2::new(5.0, 4.0)),
        e(5.0),
        "beyond a corner: g = (1, 2)",
    );
    assert_eq!(
        f.gradient_at(DVec2::new(1.0, 1.0)),
        DVec2::ZERO,
        "flat inside"
    );
}

#[test]
fn rectangle_corner_order_does_not_matter() {
    let orders = [
        "[[1, -2], [4, 3]]",
        "[[4, 3], [1, -2]]",
        "[[1, 3], [4, -2]]",
        "[[4, -2], [1, 3]]",
    ];
    let fields: Vec<Field> = orders
        .iter()
        .map(|c| {
            planar(&format!(
                r#"{{"type": "Rectangle", "coordinates": {c}, "repulsion": [[4, 1.5], [1.5, 2]]}}"#
            ))
        })
        .collect();
    let points = grid(-3.0, 8.0, -6.0, 7.0, 44);
    for (k, f) in fields.iter().enumerate().skip(1) {
        assert_same_field(
            &fields[0],
            f,
            &points,
            &format!("corner order {}", orders[k]),
        );
        for &p in &points {
            assert_eq!(
                fields[0].gradient_at(p),
                f.gradient_at(p),
                "gradient at {p}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Ellipses

#[test]
fn ellipse_centre_is_one_with_zero_gradient() {
    let f = planar(
        r#"{"type": "Ellipse", "coordinates": [2, 3], "shape": [[3, 1], [0.5, 2]], "repulsion": [[4, 1.5], [1.5, 2]]}"#,
    );
    assert_eq!(f.value_at(DVec2::new(2.0, 3.0)), 1.0);
    assert_eq!(f.gradient_at(DVec2::new(2.0, 3.0)), DVec2::ZERO);
    assert_eq!(
        f.gradient_at(DVec2::new(2.5, 3.2)),
        DVec2::ZERO,
        "flat inside"
    );
}

#[test]
fn ellipse_with_non_symmetric_shape_follows_its_boundary() {
    // B = [[3, 2], [0, 1]]: boundary x̂ + B·(cos θ, sin θ); at x̂ + 1.5·B·u, r = 1.5 and
    // g = (1 − 1/1.5)·1.5·B·u = 0.5·B·u; A = I, so q = |0.5·B·u|².
    let f = planar(r#"{"type": "Ellipse", "coordinates": [10, -5], "shape": [[3, 2], [0, 1]]}"#);
    let c = DVec2::new(10.0, -5.0);
    for k in 0..24 {
        let th = k as f64 * std::f64::consts::PI / 12.0;
        let bu = DVec2::new(3.0 * th.cos() + 2.0 * th.sin(), th.sin());
        let on = f.value_at(c + bu);
        assert!(on >= 1.0 - 1e-12, "boundary at θ = {th}: {on}");
        assert_eq!(f.value_at(c + 0.99 * bu), 1.0, "just inside at θ = {th}");
        let q = (0.5 * bu).length_squared();
        assert_close(
            f.value_at(c + 1.5 * bu),
            e(q),
            &format!("outside at θ = {th}"),
        );
    }
}

#[test]
fn ellipse_shape_is_not_transposed() {
    // B = [[3, 2], [0, 1]] (row-major). x̂ + B·(0.9, 0) = (2.7, 0) is inside; read as its
    // transpose [[3, 0], [2, 1]] it would map to (0.9, −1.8), outside.
    let f = planar(r#"{"type": "Ellipse", "coordinates": [0, 0], "shape": [[3, 2], [0, 1]]}"#);
    assert_eq!(f.value_at(DVec2::new(2.7, 0.0)), 1.0);
    // And x̂ + (0, 0.9): B⁻¹v = (−0.6, 0.9), r ≈ 1.08 > 1: outside B, g = (1 − 1/r)·v.
    let r = (0.36f64 + 0.81).sqrt();
    assert_close(
        f.value_at(DVec2::new(0.0, 0.9)),
        e(((1.0 - 1.0 / r) * 0.9).powi(2)),
        "outside",
    );
}

// ---------------------------------------------------------------------------------------------
// Polygons

const SQUARE_WITH_HOLE: &str = r#"{"type": "Polygon", "coordinates": [
    [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]],
    [[4, 4], [6, 4], [6, 6], [4, 6], [4, 4]]]}"#;

#[test]
fn polygon_inside_boundary_and_outside() {
    let f = planar(SQUARE_WITH_HOLE);
    for p in [(2.0, 2.0), (8.0, 5.0), (0.0, 5.0), (10.0, 10.0), (5.0, 0.0)] {
        assert_eq!(
            f.value_at(DVec2::new(p.0, p.1)),
            1.0,
            "inside or on the boundary at {p:?}"
        );
    }
    assert_close(
        f.value_at(DVec2::new(12.0, 5.0)),
        e(4.0),
        "outside, 2 from the right edge",
    );
    assert_close(
        f.value_at(DVec2::new(-1.0, -1.0)),
        e(2.0),
        "beyond the corner",
    );
}

#[test]
fn polygon_hole_is_outside_by_the_edge_rule() {
    let f = planar(SQUARE_WITH_HOLE);
    assert_close(
        f.value_at(DVec2::new(5.0, 5.0)),
        e(1.0),
        "hole centre: 1 from each hole edge",
    );
    assert_close(
        f.value_at(DVec2::new(5.0, 4.5)),
        e(0.25),
        "0.5 above the hole's bottom",
    );
    assert_close(
        f.value_at(DVec2::new(4.2, 4.3)),
        e(0.04),
        "nearest: the left hole edge",
    );
    assert_eq!(f.value_at(DVec2::new(4.0, 5.0)), 1.0, "on the hole's edge");
}

#[test]
fn polygon_takes_the_edge_with_the_smallest_q() {
    // A = diag(4, 1): at the hole centre the left/right edges give q = 1/4, top/bottom q = 1.
    let doc = SQUARE_WITH_HOLE.replacen('{', r#"{"repulsion": [[4, 0], [0, 1]], "#, 1);
    let f = planar(&doc);
    assert_close(
        f.value_at(DVec2::new(5.0, 5.0)),
        e(0.25),
        "anisotropic hole centre",
    );
}

#[test]
fn multipolygon_interior_includes_overlaps() {
    // Two overlapping squares: a single even–odd pass over both would call the overlap outside.
    let f = planar(
        r#"{"type": "MultiPolygon", "coordinates": [
            [[[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]],
            [[[2, 2], [6, 2], [6, 6], [2, 6], [2, 2]]]]}"#,
    );
    for p in [(1.0, 1.0), (5.0, 5.0), (3.0, 3.0), (2.5, 3.5)] {
        assert_eq!(f.value_at(DVec2::new(p.0, p.1)), 1.0, "inside at {p:?}");
    }
    assert_close(
        f.value_at(DVec2::new(7.0, 3.0)),
        e(1.0),
        "right of the second square",
    );
    assert_close(
        f.value_at(DVec2::new(1.0, 5.0)),
        e(1.0),
        "above the first, left of the second",
    );
}

#[test]
fn multipolygon_with_a_hole_in_one_part() {
    let f = planar(
        r#"{"type": "MultiPolygon", "coordinates": [
            [[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]], [[4, 4], [6, 4], [6, 6], [4, 6], [4, 4]]],
            [[[20, 0], [22, 0], [22, 2], [20, 2], [20, 0]]]]}"#,
    );
    assert_close(f.value_at(DVec2::new(5.0, 5.0)), e(1.0), "inside the hole");
    assert_eq!(
        f.value_at(DVec2::new(21.0, 1.0)),
        1.0,
        "inside the second part"
    );
    assert_eq!(
        f.value_at(DVec2::new(1.0, 1.0)),
        1.0,
        "inside the first part"
    );
}

#[test]
fn larp_flat_ring_equals_standard_polygon() {
    let flat = planar(
        r#"{"type": "Polygon", "coordinates": [[75, 75], [75, 85], [80, 80], [85, 85], [85, 75]], "repulsion": [[9, 0], [0, 9]]}"#,
    );
    let standard = planar(
        r#"{"type": "Polygon", "coordinates": [[[75, 75], [75, 85], [80, 80], [85, 85], [85, 75], [75, 75]]], "repulsion": [[9, 0], [0, 9]]}"#,
    );
    assert_eq!(flat.unit_count(), 1);
    assert!(flat.issues().is_empty());
    assert_same_field(
        &flat,
        &standard,
        &grid(65.0, 95.0, 65.0, 95.0, 60),
        "flat vs standard",
    );
    assert_eq!(
        flat.value_at(DVec2::new(80.0, 78.0)),
        1.0,
        "inside below the notch"
    );
    assert!(
        flat.value_at(DVec2::new(80.0, 83.0)) < 1.0,
        "in the notch (outside)"
    );
}

#[test]
fn polygon_closing_position_is_optional() {
    let open = planar(r#"{"type": "Polygon", "coordinates": [[[0, 0], [3, 0], [0, 4]]]}"#);
    let closed =
        planar(r#"{"type": "Polygon", "coordinates": [[[0, 0], [3, 0], [0, 4], [0, 0]]]}"#);
    assert_same_field(
        &open,
        &closed,
        &grid(-2.0, 5.0, -2.0, 6.0, 35),
        "open vs closed ring",
    );
}

// ---------------------------------------------------------------------------------------------
// Collections of geometries

#[test]
fn nested_geometry_collections_inner_repulsion_wins() {
    let f = planar(
        r#"{"type": "GeometryCollection", "repulsion": [[100, 0], [0, 100]], "geometries": [
            {"type": "Point", "coordinates": [0, 0]},
            {"type": "GeometryCollection", "geometries": [
                {"type": "Point", "coordinates": [100, 0]},
                {"type": "GeometryCollection", "repulsion": [[4, 0], [0, 4]], "geometries": [
                    {"type": "Point", "coordinates": [200, 0]},
                    {"type": "Point", "coordinates": [300, 0], "repulsion": [[9, 0], [0, 9]]}
                ]}
            ]}
        ]}"#,
    );
    assert_eq!(f.unit_count(), 1);
    assert_close(f.value_at(DVec2::new(0.0, 10.0)), e(1.0), "outer: 100·I");
    assert_close(
        f.value_at(DVec2::new(100.0, 10.0)),
        e(1.0),
        "middle inherits 100·I",
    );
    assert_close(f.value_at(DVec2::new(200.0, 2.0)), e(1.0), "inner: 4·I");
    assert_close(f.value_at(DVec2::new(300.0, 3.0)), e(1.0), "own: 9·I");
}

#[test]
fn multi_geometries_take_the_nearest_part() {
    let f = planar(r#"{"type": "MultiPoint", "coordinates": [[0, 0], [10, 0]]}"#);
    assert_close(
        f.value_at(DVec2::new(8.0, 0.0)),
        e(4.0),
        "nearest is (10, 0)",
    );
    assert_close(
        f.value_at(DVec2::new(1.0, 1.0)),
        e(2.0),
        "nearest is (0, 0)",
    );
}

// ---------------------------------------------------------------------------------------------
// Positions and coordinate modes

#[test]
fn altitude_is_ignored() {
    let pairs = [
        (
            r#"{"type": "Point", "coordinates": [1, 2, 300]}"#,
            r#"{"type": "Point", "coordinates": [1, 2]}"#,
        ),
        (
            r#"{"type": "LineString", "coordinates": [[0, 0, 5], [3, 1, -2.5]]}"#,
            r#"{"type": "LineString", "coordinates": [[0, 0], [3, 1]]}"#,
        ),
        (
            r#"{"type": "Polygon", "coordinates": [[[0, 0, 1], [3, 0, 1], [0, 3, 1], [0, 0, 1]]]}"#,
            r#"{"type": "Polygon", "coordinates": [[[0, 0], [3, 0], [0, 3], [0, 0]]]}"#,
        ),
        (
            r#"{"type": "Ellipse", "coordinates": [1, 1, 99], "shape": [[2, 0], [0, 1]]}"#,
            r#"{"type": "Ellipse", "coordinates": [1, 1], "shape": [[2, 0], [0, 1]]}"#,
        ),
    ];
    for (with, without) in pairs {
        let (a, b) = (planar(with), planar(without));
        assert!(a.issues().is_empty(), "{with}: {:?}", a.issues());
        assert_same_field(&a, &b, &grid(-3.0, 6.0, -3.0, 6.0, 30), with);
    }
}

#[test]
fn lonlat_default_kernel_is_250_m_north_and_east() {
    let (lon, lat) = (-86.92, 40.42);
    let f = lonlat(r#"{"type": "Point", "coordinates": [-86.92, 40.42]}"#);
    let dlat = 250.0 / (R * DEG);
    let dlon = 250.0 / (R * (lat * DEG).cos() * DEG);
    for (what, p) in [
        ("north", DVec2::new(lon, lat + dlat)),
        ("south", DVec2::new(lon, lat - dlat)),
        ("east", DVec2::new(lon + dlon, lat)),
        ("west", DVec2::new(lon - dlon, lat)),
    ] {
        assert!(
            (f.value_at(p) - e(1.0)).abs() < 1e-9,
            "250 m {what}: {}",
            f.value_at(p)
        );
    }
    let ne = DVec2::new(lon + dlon, lat + dlat); // √2·250 m away: q = 2
    assert!(
        (f.value_at(ne) - e(2.0)).abs() < 1e-9,
        "north-east: {}",
        f.value_at(ne)
    );
}

#[test]
fn lonlat_rectangle_is_axis_aligned_in_its_centre_frame() {
    // Frame at the box centre φr = 40.425: a point 250 m beyond the east face (at φr) and one
    // 250 m beyond the north face are both at q = 1 with the default kernel.
    let f = lonlat(r#"{"type": "Rectangle", "coordinates": [[-86.92, 40.42], [-86.91, 40.43]]}"#);
    let phi_r: f64 = 40.425;
    let east = DVec2::new(-86.91 + 250.0 / (R * (phi_r * DEG).cos() * DEG), phi_r);
    let north = DVec2::new(-86.915, 40.43 + 250.0 / (R * DEG));
    assert!(
        (f.value_at(east) - e(1.0)).abs() < 1e-9,
        "east: {}",
        f.value_at(east)
    );
    assert!(
        (f.value_at(north) - e(1.0)).abs() < 1e-9,
        "north: {}",
        f.value_at(north)
    );
    assert_eq!(f.value_at(DVec2::new(-86.915, 40.425)), 1.0, "inside");
}

#[test]
fn lonlat_ellipse_shape_is_in_metres() {
    // B = diag(500, 300) m; 600 m east of the centre: g = 100 m, q = 100²/250².
    let (lon, lat) = (8.5, 47.3);
    let f =
        lonlat(r#"{"type": "Ellipse", "coordinates": [8.5, 47.3], "shape": [[500, 0], [0, 300]]}"#);
    let east = DVec2::new(lon + 600.0 / (R * (lat * DEG).cos() * DEG), lat);
    assert!(
        (f.value_at(east) - e(0.16)).abs() < 1e-9,
        "east: {}",
        f.value_at(east)
    );
    let north_inside = DVec2::new(lon, lat + 290.0 / (R * DEG));
    assert_eq!(f.value_at(north_inside), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Options

#[test]
fn default_repulsion_override_applies_only_without_own_repulsion() {
    let opts = LoadOptions {
        default_repulsion: Some([[4.0, 0.0], [0.0, 4.0]]),
        ..LoadOptions::planar()
    };
    let f = load_str(
        r#"[{"type": "Point", "coordinates": [0, 0]},
            {"type": "Point", "coordinates": [100, 0], "repulsion": [[1, 0], [0, 1]]}]"#,
        &opts,
    )
    .unwrap();
    assert_close(f.value_at(DVec2::new(2.0, 0.0)), e(1.0), "default 4·I");
    assert_close(f.value_at(DVec2::new(101.0, 0.0)), e(1.0), "own I");
}

#[test]
fn planar_default_repulsion_is_identity() {
    let f = planar(r#"{"type": "Point", "coordinates": [0, 0]}"#);
    assert_close(f.value_at(DVec2::new(1.0, 0.0)), e(1.0), "A = I");
}

const BACKEND: &str = r#"{
  "search": {"longitude": -86.9081, "latitude": 40.4259, "radius": 4750.0},
  "dbs": {
    "AVIATIONFACILITIES": [{"geometry": {"type": "Point", "coordinates": [-86.9370, 40.4123]}}],
    "FIRESTATIONS": [
      {"geometry": {"type": "Point", "coordinates": [-86.8950, 40.4190]}},
      {"geometry": {"type": "Point", "coordinates": [-86.8731, 40.4010]}}],
    "HOSPITALS": [{"geometry": {"type": "Point", "coordinates": [-86.8880, 40.4195]},
                   "properties": {"name": "IU Health Arnett"}}]
  }
}"#;

#[test]
fn collection_repulsion_overrides_the_default_for_its_collection() {
    let opts = LoadOptions {
        collection_repulsion: vec![("HOSPITALS".into(), [[1e6, 0.0], [0.0, 1e6]])],
        ..LoadOptions::default()
    };
    let f = load_str(BACKEND, &opts).unwrap();
    let north_1km = |lon: f64, lat: f64| DVec2::new(lon, lat + 1000.0 / (R * DEG));
    let hospital = f.value_at(north_1km(-86.8880, 40.4195));
    assert!(
        (hospital - e(1.0)).abs() < 1e-9,
        "hospital, 1000 m kernel: {hospital}"
    );
    let airport = f.value_at(north_1km(-86.9370, 40.4123));
    assert!(
        (airport - e(16.0)).abs() < 1e-9,
        "airport, 250 m default: {airport}"
    );
}

#[test]
fn combine_union_is_one_minus_product_and_max_is_max() {
    let doc = r#"[{"type": "Point", "coordinates": [0, 0]},
                  {"type": "Point", "coordinates": [2, 0], "repulsion": [[2, 0], [0, 2]]}]"#;
    let max = planar(doc);
    let union = load_str(
        doc,
        &LoadOptions {
            combine: Combine::Union,
            ..LoadOptions::planar()
        },
    )
    .unwrap();
    assert_eq!(union.combine(), Combine::Union);
    for p in grid(-2.0, 4.0, -2.0, 2.0, 24) {
        let s1 = e(p.length_squared());
        let s2 = e((p - DVec2::new(2.0, 0.0)).length_squared() / 2.0);
        assert_close(max.value_at(p), s1.max(s2), &format!("max at {p}"));
        assert_close(
            union.value_at(p),
            1.0 - (1.0 - s1) * (1.0 - s2),
            &format!("union at {p}"),
        );
    }
    let mid = DVec2::new(1.0, 0.0);
    assert!(
        union.value_at(mid) > max.value_at(mid),
        "union reinforces overlaps"
    );
}

// ---------------------------------------------------------------------------------------------
// Containers

#[test]
fn backend_response_keeps_collections_on_units() {
    let located = BACKEND.replace("\"search\"", "\"location\"");
    for (what, doc) in [("search", BACKEND), ("location", located.as_str())] {
        let f = lonlat(doc);
        assert_eq!(f.unit_count(), 4, "{what}");
        assert!(f.issues().is_empty(), "{what}: {:?}", f.issues());
        let mut names: Vec<&str> = f
            .units()
            .iter()
            .map(|u| u.collection.as_deref().unwrap_or("-"))
            .collect();
        names.sort_unstable();
        assert_eq!(
            names,
            [
                "AVIATIONFACILITIES",
                "FIRESTATIONS",
                "FIRESTATIONS",
                "HOSPITALS"
            ],
            "{what}"
        );
        let h = f
            .units()
            .iter()
            .find(|u| u.collection.as_deref() == Some("HOSPITALS"))
            .unwrap();
        assert_eq!(h.path, "dbs.HOSPITALS[0]");
        assert_eq!(h.properties["name"], "IU Health Arnett");
        assert_eq!(
            f.value_at(DVec2::new(-86.8731, 40.4010)),
            1.0,
            "{what}: a fire station"
        );
    }
}

#[test]
fn array_of_features_collections_and_geometries() {
    let f = planar(
        r#"[{"type": "Feature", "properties": {"k": 1}, "geometry": {"type": "Point", "coordinates": [0, 0]}},
            {"type": "Point", "coordinates": [10, 0]},
            {"type": "FeatureCollection", "features": [
               {"type": "Feature", "properties": null, "geometry": {"type": "Point", "coordinates": [20, 0]}},
               {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [30, 0]}}]}]"#,
    );
    assert_eq!(f.unit_count(), 4);
    let paths: Vec<&str> = f.units().iter().map(|u| u.path.as_str()).collect();
    assert_eq!(paths, ["[0]", "[1]", "[2].features[0]", "[2].features[1]"]);
    for x in [0.0, 10.0, 20.0, 30.0] {
        assert_eq!(f.value_at(DVec2::new(x, 0.0)), 1.0, "unit at x = {x}");
    }
}

#[test]
fn bare_geometry_is_one_unit() {
    let f = planar(r#"{"type": "Rectangle", "coordinates": [[0, 0], [1, 1]]}"#);
    assert_eq!(f.unit_count(), 1);
    assert_eq!(f.units()[0].kind, "Rectangle");
    assert_eq!(f.units()[0].path, "");
    assert_eq!(f.value_at(DVec2::new(0.5, 0.5)), 1.0);
}

#[test]
fn feature_keeps_id_and_properties() {
    let f = planar(
        r#"{"type": "Feature", "id": "mast-7", "properties": {"h": 30},
            "geometry": {"type": "Point", "coordinates": [0, 0]}}"#,
    );
    assert_eq!(f.unit_count(), 1);
    let u = &f.units()[0];
    assert_eq!(u.id, Some(serde_json::json!("mast-7")));
    assert_eq!(u.properties["h"], 30);
    assert_eq!(u.kind, "Point");
}

#[test]
fn empty_feature_collection_is_an_empty_field() {
    let f = lonlat(r#"{"type": "FeatureCollection", "features": []}"#);
    assert_eq!(f.unit_count(), 0);
    assert!(f.issues().is_empty());
    for p in grid(-180.0, 180.0, -85.0, 85.0, 12) {
        assert_eq!(f.value_at(p), 0.0, "value at {p}");
        assert_eq!(f.gradient_at(p), DVec2::ZERO, "gradient at {p}");
    }
    assert_eq!(f.sample(&[0.0, 0.0, 10.0, 10.0]), vec![0.0, 0.0]);
}

#[test]
fn load_value_equals_load_str() {
    let text = r#"{"type": "LineString", "coordinates": [[0, 0], [3, 1]], "repulsion": [[2, 0.3], [0.3, 1]]}"#;
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    let a = load_value(&v, &LoadOptions::planar()).unwrap();
    assert_same_field(
        &a,
        &planar(text),
        &grid(-2.0, 5.0, -2.0, 3.0, 20),
        "value vs text",
    );
}

#[test]
fn collection_counts_add_up_to_what_was_received() {
    let doc = r#"{"dbs": {
        "A": [{"geometry": {"type": "Point", "coordinates": [1, 1]}},
              {"geometry": {"type": "Point", "coordinates": [1]}},
              {"geometry": {"type": "Point", "coordinates": [2, 2]}}],
        "B": [{"geometry": null}],
        "C": "not a list",
        "D": [{"geometry": {"type": "Point", "coordinates": [3, 3]}}]}}"#;
    let f = lonlat(doc);
    let received = [("A", 3), ("B", 1), ("C", 1), ("D", 1)];
    for (name, n) in received {
        let c = f
            .collection_counts()
            .iter()
            .find(|c| c.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no count for {name}: {:?}", f.collection_counts()));
        assert_eq!(c.loaded + c.rejected, n, "{name}: {c:?}");
    }
    let loaded: usize = f.collection_counts().iter().map(|c| c.loaded).sum();
    let rejected: usize = f.collection_counts().iter().map(|c| c.rejected).sum();
    assert_eq!((loaded, rejected), (3, 3));
    assert_eq!(loaded, f.unit_count());
    assert_eq!(rejected, f.issues().len());
}

#[test]
fn collection_counts_of_a_feature_collection() {
    let f = planar(
        r#"{"type": "FeatureCollection", "features": [
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}},
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": ["0", 0]}},
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [1, 0]}}]}"#,
    );
    assert_eq!(f.collection_counts().len(), 1);
    let c = &f.collection_counts()[0];
    assert_eq!((c.name.as_deref(), c.loaded, c.rejected), (None, 2, 1));
}

#[test]
fn empty_array_and_empty_backend_response_are_empty_fields() {
    for doc in ["[]", r#"{"search": {}, "dbs": {}}"#] {
        let f = lonlat(doc);
        assert_eq!((f.unit_count(), f.issues().len()), (0, 0), "{doc}");
        assert_eq!(f.value_at(DVec2::new(-86.9, 40.4)), 0.0, "{doc}");
    }
}

// ---------------------------------------------------------------------------------------------
// Evaluation limits

#[test]
fn default_cutoff_is_exact_above_it() {
    // 300 small units and one huge polygon (indexed everywhere), with and without the cut-off.
    let mut r = Rng::seeded(42);
    let mut features = Vec::new();
    for i in 0..300 {
        let (lon, lat) = (r.f(-87.0, -86.8), r.f(40.3, 40.5));
        features.push(match i % 3 {
            0 => format!(r#"{{"type": "Point", "coordinates": [{lon}, {lat}]}}"#),
            1 => format!(
                r#"{{"type": "LineString", "coordinates": [[{lon}, {lat}], [{}, {}]], "repulsion": [[90000, 20000], [20000, 40000]]}}"#,
                lon + 0.01,
                lat - 0.005
            ),
            _ => format!(
                r#"{{"type": "Ellipse", "coordinates": [{lon}, {lat}], "shape": [[300, 100], [0, 200]]}}"#
            ),
        });
    }
    features.push(
        r#"{"type": "Polygon", "coordinates": [[[-100, 30], [-70, 30], [-70, 50], [-100, 50], [-100, 30]], [[-88, 39], [-86, 39], [-86, 41], [-88, 41], [-88, 39]]], "repulsion": [[4e8, 0], [0, 4e8]]}"#.into(),
    );
    let doc = format!("[{}]", features.join(","));
    let cut = lonlat(&doc);
    let exact = load_str(
        &doc,
        &LoadOptions {
            cutoff: 0.0,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(cut.unit_count(), 301);
    for _ in 0..4000 {
        let p = DVec2::new(r.f(-87.05, -86.75), r.f(40.25, 40.55));
        let (c, x) = (cut.value_at(p), exact.value_at(p));
        if x >= rgeofield::DEFAULT_CUTOFF {
            assert_eq!(c, x, "at {p}");
            assert_eq!(cut.gradient_at(p), exact.gradient_at(p), "gradient at {p}");
        } else {
            assert!(c <= x + 1e-300, "at {p}: {c} > {x}");
        }
    }
}

#[test]
fn far_queries_stay_in_range() {
    // format §6 / `Field`: evaluation always returns a value in [0, 1] and never NaN, also in
    // exact mode (cutoff 0) and far from an anisotropic unit, where g·g overflows.
    let doc = r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[4, 1.5], [1.5, 2]]}"#;
    for combine in [Combine::Max, Combine::Union] {
        for cutoff in [0.0, 1e-12] {
            let opts = LoadOptions {
                combine,
                cutoff,
                ..LoadOptions::planar()
            };
            let f = load_str(doc, &opts).unwrap();
            for p in [
                DVec2::new(1e155, 1e155),
                DVec2::new(1e155, -1e155),
                DVec2::new(-1e300, 1e300),
            ] {
                let v = f.value_at(p);
                assert!(
                    (0.0..=1.0).contains(&v),
                    "{combine:?}, cutoff {cutoff}: value {v} at ({:e}, {:e})",
                    p.x,
                    p.y
                );
                let g = f.gradient_at(p);
                assert!(
                    g.is_finite(),
                    "{combine:?}, cutoff {cutoff}: gradient {g} at ({:e}, {:e})",
                    p.x,
                    p.y
                );
            }
        }
    }
}
