//! Cross-check against Larp's own test files (planar): the library's Ω must equal, to 1e-12,
//! an independent implementation of format §3 written here in plain f64 arithmetic (no types
//! of the crate), on a 0.5-step grid. The Larp room's planned route is in
//! `tests/native/route/plan.rs`.
//!
//! Opt-in: Larp's files (GPL-3.0) are not part of this repository. Set `RGEOFIELD_LARP_DIR` to
//! a folder holding Larp's `data.rgj` and `data.geojson` to run these checks; without it each
//! test says on stderr that it was skipped and passes without checking anything. With the
//! variable set, a missing file is a failure naming it. A relative folder is taken from the
//! crate root (where cargo runs the tests).

use rgeofield::{load_str, DVec2, LoadOptions};
use serde_json::Value;
use std::io::Write as _;
use std::path::Path;

/// The variable naming the folder with Larp's files.
pub const LARP_DIR: &str = "RGEOFIELD_LARP_DIR";

/// Larp's file `name` from the folder [`LARP_DIR`] names, or `None` when the variable is not
/// set (or empty): then the skip is written to stderr directly, past the test harness's
/// output capture, so that `cargo test` shows it.
pub fn file(name: &str) -> Option<String> {
    let dir = std::env::var_os(LARP_DIR).filter(|d| !d.is_empty());
    let Some(dir) = dir else {
        let _ = writeln!(
            std::io::stderr(),
            "skipped: {LARP_DIR} is not set, so the Larp cross-check ({name}) did not run; set \
             it to a folder holding Larp's data.rgj and data.geojson to run it"
        );
        return None;
    };
    let path = Path::new(&dir).join(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Some(text),
        Err(e) => panic!(
            "{LARP_DIR} is set, but Larp's {name} cannot be read at {} ({e}); the folder must \
             hold data.rgj and data.geojson",
            path.display()
        ),
    }
}

// ---------------------------------------------------------------------------------------------
// The independent implementation: vectors are [f64; 2], matrices row-major [[f64; 2]; 2].

type V = [f64; 2];
type M = [[f64; 2]; 2];

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1]]
}

fn inv(m: M) -> M {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    [
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ]
}

fn mul(m: M, v: V) -> V {
    [
        m[0][0] * v[0] + m[0][1] * v[1],
        m[1][0] * v[0] + m[1][1] * v[1],
    ]
}

/// gᵀ A⁻¹ g.
fn quad(a_inv: M, g: V) -> f64 {
    let ag = mul(a_inv, g);
    g[0] * ag[0] + g[1] * ag[1]
}

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// format §3, line segment: clamped Euclidean projection; a zero-length segment is a point.
fn segment_g(x: V, p1: V, p2: V) -> V {
    let d = sub(p2, p1);
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((d[0] * (x[0] - p1[0]) + d[1] * (x[1] - p1[1])) / len2).clamp(0.0, 1.0)
    };
    [x[0] - (p1[0] + t * d[0]), x[1] - (p1[1] + t * d[1])]
}

/// format §3, rectangle, exactly as written there: sign(x − x̂1) ⊙ ½(|x − x̂1| + |x − x̂2| − |x̂1 − x̂2|).
fn rect_g(x: V, p1: V, p2: V) -> V {
    let c = |i: usize| {
        sign(x[i] - p1[i])
            * 0.5
            * ((x[i] - p1[i]).abs() + (x[i] - p2[i]).abs() - (p1[i] - p2[i]).abs())
    };
    [c(0), c(1)]
}

/// format §3, ellipse: max(1 − 1/‖B⁻¹(x − x̂)‖, 0)·(x − x̂).
fn ellipse_g(x: V, c: V, b_inv: M) -> V {
    let v = sub(x, c);
    let w = mul(b_inv, v);
    let r = (w[0] * w[0] + w[1] * w[1]).sqrt();
    let s = if r > 1.0 { 1.0 - 1.0 / r } else { 0.0 };
    [s * v[0], s * v[1]]
}

/// Even–odd rule over all rings (a ray towards +x, half-open in y).
fn inside(x: V, rings: &[Vec<V>]) -> bool {
    let mut odd = false;
    for ring in rings {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if (a[1] > x[1]) != (b[1] > x[1]) {
                let cross = a[0] + (x[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                if x[0] < cross {
                    odd = !odd;
                }
            }
        }
    }
    odd
}

/// format §3, polygon: 0 inside, else the smallest q over every edge of every ring.
fn polygon_q(x: V, rings: &[Vec<V>], a_inv: M) -> f64 {
    if inside(x, rings) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for ring in rings {
        let n = ring.len();
        for i in 0..n {
            best = best.min(quad(a_inv, segment_g(x, ring[i], ring[(i + 1) % n])));
        }
    }
    best
}

enum Unit {
    Point(V),
    Line(Vec<V>),
    Rect(V, V),
    Ellipse(V, M),
    Polygons(Vec<Vec<Vec<V>>>),
}

fn v(value: &Value) -> V {
    [value[0].as_f64().unwrap(), value[1].as_f64().unwrap()]
}

fn m(value: &Value) -> M {
    [v(&value[0]), v(&value[1])]
}

fn list(value: &Value) -> Vec<V> {
    value.as_array().unwrap().iter().map(v).collect()
}

/// A polygon's rings; Larp writes one flat ring `[[x, y], …]`.
fn rings(value: &Value) -> Vec<Vec<V>> {
    if value[0][0].is_number() {
        vec![list(value)]
    } else {
        value.as_array().unwrap().iter().map(list).collect()
    }
}

/// Reads every feature of a FeatureCollection as (unit, A⁻¹); missing repulsion is I.
fn reference_units(doc: &Value) -> Vec<(Unit, M)> {
    let mut out = Vec::new();
    for f in doc["features"].as_array().unwrap() {
        let g = &f["geometry"];
        let c = &g["coordinates"];
        let a = if g["repulsion"].is_null() {
            [[1.0, 0.0], [0.0, 1.0]]
        } else {
            m(&g["repulsion"])
        };
        let unit = match g["type"].as_str().unwrap() {
            "Point" => Unit::Point(v(c)),
            "LineString" => Unit::Line(list(c)),
            "Rectangle" => Unit::Rect(v(&c[0]), v(&c[1])),
            "Ellipse" => Unit::Ellipse(v(c), inv(m(&g["shape"]))),
            "Polygon" => Unit::Polygons(vec![rings(c)]),
            "MultiPolygon" => Unit::Polygons(c.as_array().unwrap().iter().map(rings).collect()),
            other => panic!("the reference implementation does not know {other}"),
        };
        out.push((unit, inv(a)));
    }
    out
}

fn reference_q(x: V, unit: &Unit, a_inv: M) -> f64 {
    match unit {
        Unit::Point(c) => quad(a_inv, sub(x, *c)),
        Unit::Line(pts) => pts
            .windows(2)
            .map(|w| quad(a_inv, segment_g(x, w[0], w[1])))
            .fold(f64::INFINITY, f64::min),
        Unit::Rect(p1, p2) => quad(a_inv, rect_g(x, *p1, *p2)),
        Unit::Ellipse(c, b_inv) => quad(a_inv, ellipse_g(x, *c, *b_inv)),
        Unit::Polygons(polys) => polys
            .iter()
            .map(|r| polygon_q(x, r, a_inv))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Ω = max over units of exp(−q).
fn reference_value(x: V, units: &[(Unit, M)]) -> f64 {
    units
        .iter()
        .map(|(u, a)| (-reference_q(x, u, *a)).exp())
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------------

/// Compares the library and the reference on the grid `x0..=x1 × y0..=y1`, step 0.5.
fn crosscheck(text: &str, expected_units: usize, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) {
    let field =
        load_str(text, &LoadOptions::planar()).unwrap_or_else(|e| panic!("does not load: {e}"));
    assert_eq!(field.unit_count(), expected_units);
    assert!(field.issues().is_empty(), "{:?}", field.issues());
    let doc: Value = serde_json::from_str(text).unwrap();
    let units = reference_units(&doc);
    let (nx, ny) = (((x1 - x0) / 0.5) as usize, ((y1 - y0) / 0.5) as usize);
    let mut worst = (0.0f64, [0.0; 2]);
    let mut full = 0;
    for i in 0..=nx {
        for j in 0..=ny {
            let x = [x0 + 0.5 * i as f64, y0 + 0.5 * j as f64];
            let want = reference_value(x, &units);
            let got = field.value_at(DVec2::new(x[0], x[1]));
            let diff = (got - want).abs();
            if diff.is_nan() || diff > worst.0 {
                worst = (diff, x);
            }
            if want == 1.0 {
                full += 1;
            }
        }
    }
    assert!(
        worst.0 <= 1e-12,
        "largest difference {:e} at {:?}",
        worst.0,
        worst.1
    );
    assert!(
        full > 100,
        "the grid should cross restricted areas, found {full} points at Ω = 1"
    );
}

#[test]
fn larp_rgj_matches_the_format_formulas_on_a_grid() {
    let Some(text) = file("data.rgj") else {
        return;
    };
    crosscheck(&text, 7, (0.0, 100.0), (0.0, 100.0));
}

#[test]
fn larp_geojson_loads_polygon_and_multipolygon() {
    let Some(text) = file("data.geojson") else {
        return;
    };
    crosscheck(&text, 6, (0.0, 100.0), (-40.0, 100.0));
    let field = load_str(&text, &LoadOptions::planar()).unwrap();
    let kinds: Vec<&str> = field.units().iter().map(|u| u.kind.as_str()).collect();
    assert_eq!(
        kinds,
        [
            "Point",
            "Point",
            "Point",
            "LineString",
            "Polygon",
            "MultiPolygon"
        ]
    );
    for (x, y) in [(76.0, 10.0), (30.0, -25.0), (22.0, -5.0), (27.5, -15.0)] {
        assert_eq!(
            field.value_at(DVec2::new(x, y)),
            1.0,
            "inside at ({x}, {y})"
        );
    }
}

#[test]
fn reference_implementation_sanity() {
    // The reference itself, on values checked by hand.
    let i = [[1.0, 0.0], [0.0, 1.0]];
    assert_eq!(rect_g([5.0, 1.0], [4.0, 2.0], [0.0, 0.0]), [1.0, 0.0]);
    assert_eq!(rect_g([-1.0, -2.0], [4.0, 2.0], [0.0, 0.0]), [-1.0, -2.0]);
    assert_eq!(rect_g([1.0, 1.0], [4.0, 2.0], [0.0, 0.0]), [0.0, 0.0]);
    assert_eq!(segment_g([1.0, 1.0], [0.0, 0.0], [0.0, 0.0]), [1.0, 1.0]);
    let square = vec![vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]];
    assert!(inside([1.0, 1.0], &square) && !inside([5.0, 1.0], &square));
    assert_eq!(polygon_q([6.0, 2.0], &square, i), 4.0);
    assert_eq!(
        ellipse_g([3.0, 0.0], [0.0, 0.0], inv([[2.0, 0.0], [0.0, 1.0]])),
        [1.0, 0.0]
    );
}
