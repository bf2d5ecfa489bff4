//! Analytic gradients against central finite differences, for every unit type with an
//! anisotropic repulsion A = [[4, 1.5], [1.5, 2]] and anisotropic, non-symmetric ellipse shapes,
//! in `planar` and `lonlat` modes, at deterministic pseudo-random points away from the kinks of
//! the field (segment-end projections, rectangle faces, ellipse boundaries, polygon edges and
//! the switches between parts).
//!
//! In `lonlat` the gradient is per metre east/north at the evaluated point:
//! `dΩ/de = (∂Ω/∂λ)/(R·cos φ·π/180)`, `dΩ/dn = (∂Ω/∂φ)/(R·π/180)`.

use crate::common::rng::Rng;
use rgeofield::field::shape::{Segment, Shape};
use rgeofield::field::Part;
use rgeofield::{load_value, Combine, DVec2, Field, LoadOptions};
use serde_json::{json, Value};

const R: f64 = 6_378_137.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
const LON0: f64 = -86.92;
const LAT0: f64 = 40.42;
/// One plane unit of the test geometries is this many metres in `lonlat` mode.
const METRES: f64 = 100.0;

#[derive(Clone, Copy, PartialEq)]
enum Mode {
    Planar,
    LonLat,
}

impl Mode {
    /// Plane test coordinates → input coordinates.
    fn to_input(self, x: f64, y: f64) -> DVec2 {
        match self {
            Mode::Planar => DVec2::new(x, y),
            Mode::LonLat => DVec2::new(
                LON0 + x * METRES / (R * (LAT0 * DEG).cos() * DEG),
                LAT0 + y * METRES / (R * DEG),
            ),
        }
    }
    fn pos(self, x: f64, y: f64) -> Value {
        let p = self.to_input(x, y);
        json!([p.x, p.y])
    }
    fn ring(self, pts: &[(f64, f64)]) -> Value {
        Value::Array(pts.iter().map(|&(x, y)| self.pos(x, y)).collect())
    }
    /// A repulsion given in plane units² (m² in `lonlat`).
    fn a(self, m: [[f64; 2]; 2]) -> Value {
        let k = if self == Mode::LonLat {
            METRES * METRES
        } else {
            1.0
        };
        json!([[m[0][0] * k, m[0][1] * k], [m[1][0] * k, m[1][1] * k]])
    }
    /// A shape given in plane units (m in `lonlat`).
    fn b(self, m: [[f64; 2]; 2]) -> Value {
        let k = if self == Mode::LonLat { METRES } else { 1.0 };
        json!([[m[0][0] * k, m[0][1] * k], [m[1][0] * k, m[1][1] * k]])
    }
    /// Local length scale of the kernels (plane units or metres).
    fn scale(self) -> f64 {
        if self == Mode::LonLat {
            METRES
        } else {
            1.0
        }
    }
    fn options(self, combine: Combine) -> LoadOptions {
        let base = match self {
            Mode::Planar => LoadOptions::planar(),
            Mode::LonLat => LoadOptions::default(),
        };
        // Cut-off 0: every unit is evaluated everywhere, so values and gradients are exact.
        LoadOptions {
            combine,
            cutoff: 0.0,
            ..base
        }
    }
}

const A: [[f64; 2]; 2] = [[4.0, 1.5], [1.5, 2.0]];

/// One geometry of every type, each with the anisotropic A.
fn geometries(m: Mode) -> Vec<(&'static str, Value)> {
    let a = m.a(A);
    vec![
        (
            "Point",
            json!({"type": "Point", "coordinates": m.pos(0.5, -0.5), "repulsion": a}),
        ),
        (
            "LineString",
            json!({"type": "LineString", "repulsion": a,
                   "coordinates": m.ring(&[(0.0, 0.0), (6.0, 1.0), (4.0, 5.0), (-2.0, 3.0)])}),
        ),
        (
            "Rectangle",
            json!({"type": "Rectangle", "repulsion": a, "coordinates": m.ring(&[(5.0, 2.0), (1.0, -1.0)])}),
        ),
        (
            "Ellipse",
            json!({"type": "Ellipse", "repulsion": a, "coordinates": m.pos(1.0, 1.0),
                   "shape": m.b([[3.0, 1.0], [-0.5, 2.0]])}),
        ),
        (
            "Polygon",
            json!({"type": "Polygon", "repulsion": a, "coordinates": [
                m.ring(&[(-4.0, -3.0), (5.0, -4.0), (6.0, 4.0), (0.0, 6.0), (-5.0, 2.0), (-4.0, -3.0)]),
                m.ring(&[(-1.0, -1.0), (2.0, -1.0), (1.0, 2.0), (-1.0, -1.0)])]}),
        ),
        (
            "MultiPoint",
            json!({"type": "MultiPoint", "repulsion": a,
                   "coordinates": m.ring(&[(0.0, 0.0), (3.0, 1.0), (1.0, 4.0)])}),
        ),
        (
            "MultiLineString",
            json!({"type": "MultiLineString", "repulsion": a, "coordinates": [
                m.ring(&[(0.0, 0.0), (4.0, 1.0)]),
                m.ring(&[(1.0, 3.0), (5.0, 5.0), (6.0, 2.0)])]}),
        ),
        (
            "MultiRectangle",
            json!({"type": "MultiRectangle", "repulsion": a, "coordinates": [
                m.ring(&[(0.0, 0.0), (2.0, 1.0)]),
                m.ring(&[(5.0, 5.0), (3.0, 2.0)])]}),
        ),
        (
            "MultiEllipse",
            json!({"type": "MultiEllipse", "repulsion": a,
                   "coordinates": m.ring(&[(0.0, 0.0), (6.0, 3.0)]),
                   "shape": [m.b([[2.0, 1.0], [0.0, 1.5]]), m.b([[2.5, 2.5], [0.0, 2.5]])]}),
        ),
        (
            "MultiPolygon",
            json!({"type": "MultiPolygon", "repulsion": a, "coordinates": [
                [m.ring(&[(0.0, 0.0), (4.0, 0.0), (2.0, 3.0), (0.0, 0.0)])],
                [m.ring(&[(5.0, 1.0), (8.0, 1.0), (8.0, 4.0), (5.0, 4.0), (5.0, 1.0)])]]}),
        ),
        (
            "GeometryCollection",
            json!({"type": "GeometryCollection", "repulsion": a, "geometries": [
                {"type": "Point", "coordinates": m.pos(0.0, 0.0), "repulsion": m.a([[2.0, -0.5], [-0.5, 1.0]])},
                {"type": "Ellipse", "coordinates": m.pos(5.0, 0.0), "shape": m.b([[1.0, 0.4], [0.2, 1.5]])},
                {"type": "LineString", "coordinates": m.ring(&[(0.0, 4.0), (5.0, 5.0)]),
                 "repulsion": m.a([[1.0, 0.3], [0.3, 3.0]])}]}),
        ),
    ]
}

fn load(doc: &Value, m: Mode, combine: Combine) -> Field {
    let f = load_value(doc, &m.options(combine)).unwrap_or_else(|e| panic!("does not load: {e}"));
    assert!(f.issues().is_empty(), "{:?}", f.issues());
    f
}

/// Whether the local position `l` of a part is within `margin` (local units) of a kink of the
/// part's own shape, or of a switch between two of a polygon's edges.
fn near_shape_kink(part: &Part, x: DVec2, margin: f64) -> bool {
    let l = part.frame.to_local(x);
    let seg_kink = |s: &Segment| {
        let len = s.d.length();
        if len == 0.0 {
            return false;
        }
        let along = s.d.dot(l - s.a) / len;
        along.abs() < margin || (along - len).abs() < margin
    };
    match &part.shape {
        Shape::Point(_) => false,
        Shape::Segment(s) => seg_kink(s),
        Shape::Rect(r) => {
            (l.x - r.min.x).abs() < margin
                || (l.x - r.max.x).abs() < margin
                || (l.y - r.min.y).abs() < margin
                || (l.y - r.max.y).abs() < margin
        }
        Shape::Ellipse(e) => {
            let r = (e.b_inv * (l - e.c)).length();
            (r - 1.0).abs() * e.half.min_element() < margin
        }
        Shape::Polygon(p) => {
            if p.edges.iter().any(seg_kink) {
                return true;
            }
            let mut edges: Vec<(f64, DVec2)> = p
                .edges
                .iter()
                .map(|e| (e.q(l, &part.metric), l - e.displacement(l)))
                .collect();
            edges.sort_by(|a, b| a.0.total_cmp(&b.0));
            // Near an edge (inside or out), or where two edges with different nearest points are
            // about equally near (edges sharing the nearest vertex agree: no kink there).
            let near_boundary =
                edges[0].0 < (margin * 10.0 / part.metric.half.max_element()).powi(2);
            let switch = near_tie(edges[0].0, edges[1].0)
                && (edges[0].1 - edges[1].1).length() > 1e-9 * part.metric.half.max_element();
            near_boundary || switch
        }
    }
}

/// Whether two parts' q are close enough that the minimum may switch within the FD step.
fn near_tie(q0: f64, q1: f64) -> bool {
    (q1 - q0).abs() < 0.03 * q0.sqrt() + 1e-12
}

/// The nearest restricted point of a part to `x`, in input coordinates.
fn foot(part: &Part, x: DVec2) -> DVec2 {
    let l = part.frame.to_local(x);
    let local = match &part.shape {
        Shape::Point(p) => p.c,
        Shape::Segment(s) => l - s.displacement(l),
        Shape::Rect(r) => l - r.displacement(l),
        Shape::Ellipse(e) => l - e.displacement(l),
        Shape::Polygon(p) if p.contains(l) => l,
        Shape::Polygon(p) => p
            .edges
            .iter()
            .map(|e| (e.q(l, &part.metric), l - e.displacement(l)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(l, |e| e.1),
    };
    part.frame.to_input(local)
}

/// Per unit, its parts at `x` as (q, nearest point, part), sorted by q.
fn unit_candidates(f: &Field, x: DVec2) -> Vec<Vec<(f64, DVec2, &Part)>> {
    let mut per_unit = vec![Vec::new(); f.unit_count()];
    for p in f.parts() {
        per_unit[p.unit as usize].push((p.q_at(x), foot(p, x), p));
    }
    for c in &mut per_unit {
        c.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    per_unit
}

/// A switch between two candidates is a kink unless both have the same nearest point and the
/// same repulsion (then their q and gradient agree).
fn is_switch(a: &(f64, DVec2, &Part), b: &(f64, DVec2, &Part), same_point: f64) -> bool {
    near_tie(a.0, b.0) && ((a.1 - b.1).length() > same_point || a.2.metric != b.2.metric)
}

fn skip(f: &Field, x: DVec2, m: Mode, margin: f64) -> bool {
    if f.parts().iter().any(|p| near_shape_kink(p, x, margin)) {
        return true;
    }
    let same_point = 1e-9 * (m.to_input(1.0, 1.0) - m.to_input(0.0, 0.0)).length();
    let per_unit = unit_candidates(f, x);
    if per_unit
        .iter()
        .any(|c| c.len() > 1 && is_switch(&c[0], &c[1], same_point))
    {
        return true;
    }
    if f.combine() == Combine::Max {
        let mut best: Vec<_> = per_unit.iter().map(|c| c[0]).collect();
        best.sort_by(|a, b| a.0.total_cmp(&b.0));
        if best.len() > 1 && is_switch(&best[0], &best[1], same_point) {
            return true;
        }
    }
    false
}

/// Finite-difference step, relative to the kernel length.
const H: f64 = 1e-5;

/// Central finite differences of Ω, converted as the API reports gradients.
fn fd_gradient(f: &Field, x: DVec2, m: Mode) -> DVec2 {
    let h_local = H * m.scale();
    let per_input = match m {
        Mode::Planar => DVec2::ONE,
        Mode::LonLat => DVec2::new(R * (x.y * DEG).cos() * DEG, R * DEG),
    };
    let h = DVec2::splat(h_local) / per_input;
    let diff = |dx: DVec2| {
        // Divide by the step actually represented, not the one asked for.
        let (p, q) = (x + dx, x - dx);
        let step = (p - q).dot(dx.normalize());
        (f.value_at(p) - f.value_at(q)) / step
    };
    let d_input = DVec2::new(diff(DVec2::new(h.x, 0.0)), diff(DVec2::new(0.0, h.y)));
    d_input / per_input
}

/// Compares analytic and FD gradients at `n` random points around the field's restrictions;
/// returns how many points were compared.
fn check(name: &str, f: &Field, m: Mode, seed: u64, n: usize) -> usize {
    let mut rng = Rng::seeded(seed);
    let margin = 2e-3 * m.scale();
    // The restricted sets' box, grown by 4 plane units (where Ω is still well above 1e-8).
    let boxes = f
        .parts()
        .iter()
        .map(|p| p.frame.box_to_input(p.shape.bounds()));
    let all = boxes.reduce(|a, b| a.union(b)).expect("a field with parts");
    let (lo, hi) = (
        m.to_input(-4.0, -4.0) - m.to_input(0.0, 0.0),
        m.to_input(4.0, 4.0) - m.to_input(0.0, 0.0),
    );
    let (min, max) = (all.min + lo, all.max + hi);
    let mut compared = 0;
    for _ in 0..n {
        let x = DVec2::new(rng.f(min.x, max.x), rng.f(min.y, max.y));
        // Union evaluates Ω = 1 − ∏(1 − σ), which is accurate to ~1e-16 absolute, not relative:
        // finite differences of a tiny Ω would measure that rounding, not the gradient.
        let floor = if f.combine() == Combine::Union {
            1e-4
        } else {
            1e-8
        };
        if f.value_at(x) < floor || skip(f, x, m, margin) {
            continue;
        }
        let analytic = f.gradient_at(x);
        let numeric = fd_gradient(f, x, m);
        let err = (analytic - numeric).length();
        // Relative 1e-5, plus the rounding of Ω itself (a few ulps) over the FD step.
        let tol = 1e-5 * numeric.length() + 10.0 * f64::EPSILON * f.value_at(x) / (H * m.scale());
        assert!(
            err <= tol,
            "{name} ({}) at {x}: analytic {analytic}, finite differences {numeric}, Ω = {}, error {err:e} > {tol:e}",
            if m == Mode::Planar { "planar" } else { "lonlat" },
            f.value_at(x)
        );
        compared += 1;
    }
    compared
}

fn check_every_type(m: Mode) {
    for (k, (name, g)) in geometries(m).into_iter().enumerate() {
        let f = load(&g, m, Combine::Max);
        let n = 400;
        let compared = check(name, &f, m, 1000 + k as u64, n);
        assert!(
            compared >= n / 3,
            "{name}: only {compared} of {n} points compared"
        );
    }
}

#[test]
fn every_unit_type_planar() {
    check_every_type(Mode::Planar);
}

#[test]
fn every_unit_type_lonlat() {
    check_every_type(Mode::LonLat);
}

fn all_features(m: Mode) -> Value {
    let features: Vec<Value> = geometries(m)
        .into_iter()
        .map(|(_, g)| json!({"type": "Feature", "properties": {}, "geometry": g}))
        .collect();
    json!({"type": "FeatureCollection", "features": features})
}

#[test]
fn max_of_many_units() {
    for (m, seed) in [(Mode::Planar, 7), (Mode::LonLat, 8)] {
        let f = load(&all_features(m), m, Combine::Max);
        let compared = check("all units, max", &f, m, seed, 600);
        assert!(compared >= 100, "only {compared} points compared");
    }
}

#[test]
fn union_of_many_units() {
    for (m, seed) in [(Mode::Planar, 9), (Mode::LonLat, 10)] {
        let f = load(&all_features(m), m, Combine::Union);
        let compared = check("all units, union", &f, m, seed, 600);
        assert!(compared >= 100, "only {compared} points compared");
    }
}

#[test]
fn union_of_two_points_matches_the_product_rule() {
    // Ω = 1 − (1 − σ1)(1 − σ2): ∇Ω = (1 − σ2)∇σ1 + (1 − σ1)∇σ2, ∇σ = −2σA⁻¹g.
    let doc = json!([
        {"type": "Point", "coordinates": [0, 0], "repulsion": A},
        {"type": "Point", "coordinates": [1, 0.5], "repulsion": [[1, 0], [0, 3]]}
    ]);
    let f = load(&doc, Mode::Planar, Combine::Union);
    let x = DVec2::new(0.7, -0.4);
    let det = 4.0 * 2.0 - 1.5 * 1.5;
    let g1 = x;
    let ag1 = DVec2::new(2.0 * g1.x - 1.5 * g1.y, -1.5 * g1.x + 4.0 * g1.y) / det;
    let s1 = (-g1.dot(ag1)).exp();
    let g2 = x - DVec2::new(1.0, 0.5);
    let ag2 = DVec2::new(g2.x, g2.y / 3.0);
    let s2 = (-g2.dot(ag2)).exp();
    let want = (1.0 - s2) * (-2.0 * s1 * ag1) + (1.0 - s1) * (-2.0 * s2 * ag2);
    let got = f.gradient_at(x);
    assert!((got - want).length() <= 1e-12, "got {got}, want {want}");
}

#[test]
fn max_gradient_is_that_of_the_largest_unit() {
    let doc = json!([
        {"type": "Point", "coordinates": [0, 0]},
        {"type": "Point", "coordinates": [3, 0]}
    ]);
    let f = load(&doc, Mode::Planar, Combine::Max);
    let x = DVec2::new(1.0, 0.5); // nearer the first point: ∇σ1 = −2σ1·x
    let want = -2.0 * (-x.length_squared()).exp() * x;
    assert!(
        (f.gradient_at(x) - want).length() <= 1e-12,
        "{}",
        f.gradient_at(x)
    );
}

#[test]
fn gradient_is_zero_inside_restrictions() {
    let m = Mode::Planar;
    let cases = [
        ("Rectangle", DVec2::new(3.0, 0.5)),
        ("Ellipse", DVec2::new(1.5, 1.2)),
        ("Polygon", DVec2::new(4.0, 2.0)),
        ("MultiPolygon", DVec2::new(6.0, 2.0)),
    ];
    let geoms = geometries(m);
    for (name, x) in cases {
        let g = &geoms.iter().find(|(n, _)| *n == name).unwrap().1;
        let f = load(g, m, Combine::Max);
        assert_eq!(f.value_at(x), 1.0, "{name}: not inside at {x}");
        assert_eq!(f.gradient_at(x), DVec2::ZERO, "{name} at {x}");
    }
}
