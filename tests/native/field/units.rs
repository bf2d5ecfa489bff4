//! Behaviour of each unit type (format §3), one behaviour per test. Values are computed by hand
//! from format §3. The helpers here serve the container and evaluation tests too
//! (`tests/native/rgeojson/containers.rs`, `tests/native/field/evaluation.rs`).

use rgeofield::{load_str, DVec2, Field, LoadOptions};

/// R of format §2, written out here rather than taken from the crate.
pub(crate) const R: f64 = 6_378_137.0;
pub(crate) const DEG: f64 = std::f64::consts::PI / 180.0;

pub(crate) fn planar(doc: &str) -> Field {
    load_str(doc, &LoadOptions::planar()).unwrap_or_else(|e| panic!("does not load: {e}\n{doc}"))
}

pub(crate) fn lonlat(doc: &str) -> Field {
    load_str(doc, &LoadOptions::default()).unwrap_or_else(|e| panic!("does not load: {e}\n{doc}"))
}

pub(crate) fn assert_close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-12,
        "{what}: expected {want}, got {got} (difference {:e})",
        got - want
    );
}

pub(crate) fn e(q: f64) -> f64 {
    (-q).exp()
}

/// A deterministic grid of points covering `[x0, x1] × [y0, y1]`.
pub(crate) fn grid(x0: f64, x1: f64, y0: f64, y1: f64, n: usize) -> Vec<DVec2> {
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
pub(crate) fn assert_same_field(a: &Field, b: &Field, points: &[DVec2], what: &str) {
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
