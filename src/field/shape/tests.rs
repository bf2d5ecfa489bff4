//! Unit tests of the shapes, in their local frames.

use super::*;

fn metric(a: [[f64; 2]; 2]) -> Metric {
    Metric::new(a).unwrap()
}

const ANISO: [[f64; 2]; 2] = [[4.0, 1.5], [1.5, 2.0]];

fn grid() -> impl Iterator<Item = DVec2> {
    (0..=24).flat_map(|i| {
        (0..=24).map(move |j| DVec2::new(-6.0 + 0.5 * i as f64, -6.0 + 0.5 * j as f64))
    })
}

#[test]
fn rect_orders_its_corners() {
    let r = Rect::new(DVec2::new(4.0, -2.0), DVec2::new(1.0, 3.0));
    assert_eq!(r.min, DVec2::new(1.0, -2.0));
    assert_eq!(r.max, DVec2::new(4.0, 3.0));
    assert_eq!(
        r.bounds(),
        Aabb {
            min: r.min,
            max: r.max
        }
    );
}

#[test]
fn rect_displacement_is_the_design_sign_abs_formula() {
    let (p, q) = (DVec2::new(-1.0, 2.0), DVec2::new(3.0, -1.0));
    let r = Rect::new(p, q);
    let sign = |v: f64| {
        if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    for x in grid() {
        let axis = |xi: f64, pi: f64, qi: f64| {
            sign(xi - pi) * 0.5 * ((xi - pi).abs() + (xi - qi).abs() - (pi - qi).abs())
        };
        let want = DVec2::new(axis(x.x, p.x, q.x), axis(x.y, p.y, q.y));
        assert!((r.displacement(x) - want).length() <= 1e-15, "at {x}");
    }
}

#[test]
fn rect_gradient_moves_only_along_the_outside_axes() {
    let r = Rect::new(DVec2::ZERO, DVec2::new(2.0, 1.0));
    let m = metric(ANISO);
    // Beside the right face: g = (1, 0); the y component of ∇q must vanish although A couples x, y.
    let (q, g) = r.q_grad(DVec2::new(3.0, 0.5), &m);
    assert!(q > 0.0 && g.x > 0.0);
    assert_eq!(g.y, 0.0);
    assert_eq!(r.q_grad(DVec2::new(1.0, 0.5), &m), (0.0, DVec2::ZERO));
}

#[test]
fn zero_length_segment_is_a_point() {
    let c = DVec2::new(1.0, -2.0);
    let s = Segment::new(c, c);
    assert_eq!(s.inv_len2, 0.0);
    let p = Point { c };
    let m = metric(ANISO);
    for x in grid() {
        assert_eq!(s.displacement(x), x - c);
        assert_eq!(s.q_grad(x, &m), p.q_grad(x, &m), "at {x}");
    }
    assert_eq!(s.bounds(), Aabb::point(c));
}

#[test]
fn segment_interior_gradient_has_no_component_along_the_segment() {
    // Moving along the segment does not change g in the interior, whatever A.
    let s = Segment::new(DVec2::new(-2.0, -1.0), DVec2::new(3.0, 2.0));
    let m = metric(ANISO);
    let x = DVec2::new(1.0, -1.0);
    let t = s.d.dot(x - s.a) * s.inv_len2;
    assert!(t > 0.0 && t < 1.0);
    let (_, g) = s.q_grad(x, &m);
    assert!(
        g.dot(s.d).abs() <= 1e-12 * g.length() * s.d.length(),
        "∇q = {g}"
    );
    assert!(g.length() > 0.0);
}

#[test]
fn segment_ends_clamp() {
    let s = Segment::new(DVec2::ZERO, DVec2::new(2.0, 0.0));
    assert_eq!(s.displacement(DVec2::new(-1.0, 1.0)), DVec2::new(-1.0, 1.0));
    assert_eq!(s.displacement(DVec2::new(5.0, -1.0)), DVec2::new(3.0, -1.0));
    assert_eq!(s.displacement(DVec2::new(1.0, 4.0)), DVec2::new(0.0, 4.0));
}

#[test]
fn point_gradient_is_twice_a_inverse_g() {
    let p = Point {
        c: DVec2::new(1.0, 1.0),
    };
    let m = metric(ANISO);
    let x = DVec2::new(2.0, -1.0);
    let (q, g) = p.q_grad(x, &m);
    let det = 4.0 * 2.0 - 1.5 * 1.5;
    let ag = DVec2::new(2.0 * 1.0 - 1.5 * -2.0, -1.5 * 1.0 + 4.0 * -2.0) / det;
    assert!((g - 2.0 * ag).length() <= 1e-15);
    assert!((q - DVec2::new(1.0, -2.0).dot(ag)).abs() <= 1e-15);
}

#[test]
fn ellipse_rejects_bad_shapes() {
    let c = DVec2::ZERO;
    assert!(Ellipse::new(c, [[1.0, 2.0], [2.0, 4.0]])
        .unwrap_err()
        .contains("singular"));
    assert!(Ellipse::new(c, [[0.0, 0.0], [0.0, 0.0]])
        .unwrap_err()
        .contains("singular"));
    assert!(Ellipse::new(c, [[f64::INFINITY, 0.0], [0.0, 1.0]])
        .unwrap_err()
        .contains("finite"));
    assert!(
        Ellipse::new(c, [[50.0, 50.0], [0.0, 50.0]]).is_ok(),
        "non-symmetric B is valid"
    );
}

#[test]
fn ellipse_bounds_hold_its_boundary_tightly() {
    let e = Ellipse::new(DVec2::new(1.0, 2.0), [[50.0, 50.0], [0.0, 50.0]]).unwrap();
    let b = e.bounds();
    assert_eq!(e.half, DVec2::new(50.0 * 2f64.sqrt(), 50.0));
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for k in 0..3600 {
        let th = k as f64 * std::f64::consts::TAU / 3600.0;
        let p = DVec2::new(
            1.0 + 50.0 * th.cos() + 50.0 * th.sin(),
            2.0 + 50.0 * th.sin(),
        );
        assert!(
            b.grow(DVec2::splat(1e-9)).contains(p),
            "boundary point {p} outside {b:?}"
        );
        lo = lo.min(p);
        hi = hi.max(p);
    }
    assert!(
        (lo - b.min).length() < 1e-3 && (hi - b.max).length() < 1e-3,
        "{lo} {hi} vs {b:?}"
    );
}

#[test]
fn ellipse_displacement_is_zero_inside_and_at_the_centre() {
    let e = Ellipse::new(DVec2::new(1.0, 2.0), [[3.0, 1.0], [-0.5, 2.0]]).unwrap();
    assert_eq!(e.displacement(e.c), DVec2::ZERO);
    assert_eq!(e.q_grad(e.c, &metric(ANISO)), (0.0, DVec2::ZERO));
    // x̂ + B·(0.6, 0.3): inside.
    let inside = e.c + DVec2::new(3.0 * 0.6 + 0.3, -0.5 * 0.6 + 2.0 * 0.3);
    assert_eq!(e.displacement(inside), DVec2::ZERO);
    // x̂ + 2·B·(1, 0): g = (1 − 1/2)·v.
    let v = 2.0 * DVec2::new(3.0, -0.5);
    assert!((e.displacement(e.c + v) - 0.5 * v).length() <= 1e-14);
}

#[test]
fn polygon_skips_zero_length_edges() {
    let closed = Polygon::new(&[vec![DVec2::ZERO, DVec2::X, DVec2::Y, DVec2::ZERO]]).unwrap();
    assert_eq!(closed.edges.len(), 3);
    assert!(closed.edges.iter().all(|e| e.inv_len2 > 0.0));
    assert!(Polygon::new(&[]).is_none());
}

#[test]
fn polygon_contains_uses_even_odd_over_all_rings() {
    let sq = |lo: f64, hi: f64| {
        vec![
            DVec2::new(lo, lo),
            DVec2::new(hi, lo),
            DVec2::new(hi, hi),
            DVec2::new(lo, hi),
        ]
    };
    let p = Polygon::new(&[sq(0.0, 10.0), sq(4.0, 6.0)]).unwrap();
    assert!(p.contains(DVec2::new(2.0, 2.0)));
    assert!(!p.contains(DVec2::new(5.0, 5.0)), "the hole is outside");
    assert!(!p.contains(DVec2::new(11.0, 5.0)));
    assert_eq!(
        p.bounds,
        Aabb {
            min: DVec2::ZERO,
            max: DVec2::splat(10.0)
        }
    );
    let m = metric([[1.0, 0.0], [0.0, 1.0]]);
    assert_eq!(p.q(DVec2::new(2.0, 2.0), &m), 0.0);
    assert!((p.q(DVec2::new(5.0, 5.0), &m) - 1.0).abs() <= 1e-15);
}

#[test]
fn shape_dispatch_matches_the_shapes() {
    let m = metric(ANISO);
    let x = DVec2::new(2.5, -1.5);
    let shapes = [
        Shape::Point(Point { c: DVec2::ZERO }),
        Shape::Segment(Segment::new(DVec2::ZERO, DVec2::new(1.0, 1.0))),
        Shape::Rect(Rect::new(DVec2::ZERO, DVec2::ONE)),
        Shape::Ellipse(Ellipse::new(DVec2::ZERO, [[1.0, 0.5], [0.0, 1.0]]).unwrap()),
        Shape::Polygon(Polygon::new(&[vec![DVec2::ZERO, DVec2::X, DVec2::Y]]).unwrap()),
    ];
    for s in &shapes {
        let (q, _) = s.q_grad(x, &m);
        assert_eq!(q, s.q(x, &m), "{s:?}");
        assert!(s.bounds().contains(DVec2::ZERO), "{s:?}");
    }
}
