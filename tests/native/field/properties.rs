//! Properties of the field on random documents (fixed seeds, so a failure names its case and
//! repeats): 0 ≤ Ω ≤ 1; Ω is the maximum of its units; adding a unit never lowers Ω; the order
//! of units, of rectangle corners and of polygon vertices changes nothing; rendered pixels are
//! the colours of `sample` at their centres.

use rgeofield::raster::{PixelGrid, Ramp};
use rgeofield::{load_str, Aabb, DVec2, Field, LoadOptions};

use crate::common::rng::Rng;

/// A random symmetric positive definite repulsion, principal lengths in [1, 6].
fn repulsion(r: &mut Rng) -> String {
    let (a, b, th) = (r.f(1.0, 6.0), r.f(1.0, 6.0), r.f(0.0, std::f64::consts::PI));
    let (c, s) = (th.cos(), th.sin());
    let (a2, b2) = (a * a, b * b);
    let m12 = (a2 - b2) * c * s;
    format!(
        "[[{}, {m12}], [{m12}, {}]]",
        a2 * c * c + b2 * s * s,
        a2 * s * s + b2 * c * c
    )
}

/// The geometry of one random unit in [0, 40]² (plane units), in one of several equivalent
/// spellings (`variant`: corner order of rectangles, rotation and direction of polygon rings).
fn unit(r: &mut Rng, variant: usize) -> (String, String) {
    let (x, y) = (r.f(0.0, 40.0), r.f(0.0, 40.0));
    let rep = repulsion(r);
    let (w, h) = (r.f(0.5, 6.0), r.f(0.5, 6.0));
    let kind = r.below(5);
    let spell = |v: usize| match kind {
        0 => format!(r#"{{"type": "Point", "coordinates": [{x}, {y}], "repulsion": {rep}}}"#),
        1 => {
            let (a, b) = ([x, y], [x + w, y - h]);
            let (a, b) = if v.is_multiple_of(2) { (a, b) } else { (b, a) };
            format!(
                r#"{{"type": "LineString", "coordinates": [[{}, {}], [{}, {}]], "repulsion": {rep}}}"#,
                a[0], a[1], b[0], b[1]
            )
        }
        2 => {
            let corners = [
                [[x, y], [x + w, y + h]],
                [[x + w, y + h], [x, y]],
                [[x, y + h], [x + w, y]],
                [[x + w, y], [x, y + h]],
            ][v % 4];
            format!(
                r#"{{"type": "Rectangle", "coordinates": [[{}, {}], [{}, {}]], "repulsion": {rep}}}"#,
                corners[0][0], corners[0][1], corners[1][0], corners[1][1]
            )
        }
        3 => format!(
            r#"{{"type": "Ellipse", "coordinates": [{x}, {y}], "shape": [[{w}, 0.3], [0, {h}]], "repulsion": {rep}}}"#
        ),
        _ => {
            let mut ring = vec![
                [x, y],
                [x + w, y + 0.2 * h],
                [x + 0.6 * w, y + h],
                [x - 0.3 * w, y + 0.7 * h],
            ];
            ring.rotate_left(v % 4);
            if v % 8 >= 4 {
                ring.reverse();
            }
            let first = ring[0];
            ring.push(first);
            let c: Vec<String> = ring
                .iter()
                .map(|p| format!("[{}, {}]", p[0], p[1]))
                .collect();
            format!(
                r#"{{"type": "Polygon", "coordinates": [[{}]], "repulsion": {rep}}}"#,
                c.join(", ")
            )
        }
    };
    (spell(0), spell(variant))
}

fn collection(geometries: &[String]) -> String {
    let f: Vec<String> = geometries
        .iter()
        .map(|g| format!(r#"{{"type": "Feature", "properties": {{}}, "geometry": {g}}}"#))
        .collect();
    format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        f.join(",")
    )
}

fn load(geometries: &[String]) -> Field {
    load_str(&collection(geometries), &LoadOptions::planar()).unwrap_or_else(|e| panic!("{e}"))
}

fn probes(r: &mut Rng, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|_| DVec2::new(r.f(-10.0, 50.0), r.f(-10.0, 50.0)))
        .collect()
}

const CASES: u64 = 40;

#[test]
fn omega_is_in_the_unit_interval_and_the_maximum_of_its_units() {
    for case in 0..CASES {
        let mut r = Rng(0x5eed ^ (case << 17) | 1);
        let units: Vec<String> = (0..1 + r.below(12)).map(|_| unit(&mut r, 0).0).collect();
        let field = load(&units);
        let alone: Vec<Field> = units
            .iter()
            .map(|u| load(std::slice::from_ref(u)))
            .collect();
        for p in probes(&mut r, 200) {
            let v = field.value_at(p);
            assert!((0.0..=1.0).contains(&v), "case {case}: Ω = {v} at {p}");
            let max = alone.iter().map(|f| f.value_at(p)).fold(0.0, f64::max);
            assert_eq!(v, max, "case {case} at {p}");
        }
    }
}

#[test]
fn adding_a_unit_never_lowers_omega() {
    for case in 0..CASES {
        let mut r = Rng(0xadd ^ (case << 17) | 1);
        let mut units: Vec<String> = (0..1 + r.below(10)).map(|_| unit(&mut r, 0).0).collect();
        let before = load(&units);
        units.insert(r.below(units.len() + 1), unit(&mut r, 0).0);
        let after = load(&units);
        for p in probes(&mut r, 200) {
            let (a, b) = (before.value_at(p), after.value_at(p));
            assert!(b >= a, "case {case}: {a} → {b} at {p}");
        }
    }
}

#[test]
fn unit_corner_and_vertex_order_change_nothing() {
    for case in 0..CASES {
        let mut r = Rng(0x0dde ^ (case << 17) | 1);
        let variant = 1 + r.below(7);
        let pairs: Vec<(String, String)> = (0..2 + r.below(10))
            .map(|_| unit(&mut r, variant))
            .collect();
        let plain: Vec<String> = pairs.iter().map(|p| p.0.clone()).collect();
        let mut respelt: Vec<String> = pairs.iter().map(|p| p.1.clone()).collect();
        // Another order of the units too.
        let k = r.below(respelt.len());
        respelt.rotate_left(k);
        respelt.reverse();
        let (a, b) = (load(&plain), load(&respelt));
        for p in probes(&mut r, 200) {
            let (u, v) = (a.value_at(p), b.value_at(p));
            // Reversed edges are the same segments computed from the other end: a few ulps.
            assert!(
                (u - v).abs() <= 1e-12,
                "case {case} (variant {variant}): {u} vs {v} at {p}"
            );
        }
    }
}

#[test]
fn unit_order_changes_no_bit() {
    for case in 0..CASES {
        let mut r = Rng(0x0b17 ^ (case << 17) | 1);
        let units: Vec<String> = (0..2 + r.below(12)).map(|_| unit(&mut r, 0).0).collect();
        let mut shuffled = units.clone();
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, r.below(i + 1));
        }
        let (a, b) = (load(&units), load(&shuffled));
        for p in probes(&mut r, 200) {
            assert_eq!(
                a.value_at(p).to_bits(),
                b.value_at(p).to_bits(),
                "case {case} at {p}"
            );
        }
    }
}

#[test]
fn rendered_pixels_are_the_colours_of_sample_at_their_centres() {
    for case in 0..12 {
        let mut r = Rng(0xc010 ^ (case << 17) | 1);
        let units: Vec<String> = (0..1 + r.below(12)).map(|_| unit(&mut r, 0).0).collect();
        let field = load(&units);
        let (w, h) = (40 + r.below(60), 30 + r.below(50));
        let area = Aabb {
            min: DVec2::new(r.f(-10.0, 10.0), r.f(-10.0, 10.0)),
            max: DVec2::new(r.f(30.0, 50.0), r.f(30.0, 50.0)),
        };
        let ramp = [Ramp::prototype(), Ramp::heat(), Ramp::viridis()][case as usize % 3].clone();
        let img = field.render_area(area, w, h, &ramp).unwrap();
        let grid = PixelGrid::area(area, w, h).unwrap();
        let mut xy = Vec::new();
        for &y in &grid.rows {
            for i in 0..w {
                xy.extend([grid.x(i), y]);
            }
        }
        let values = field.sample(&xy);
        for (k, (&v, px)) in values.iter().zip(img.chunks_exact(4)).enumerate() {
            let want = ramp.colour(v);
            let off = px
                .iter()
                .zip(want)
                .map(|(&a, b)| (i32::from(a) - i32::from(b)).abs())
                .max();
            assert!(
                off <= Some(1),
                "case {case}: pixel ({}, {}) is {px:?}, sample gives Ω = {v} → {want:?}",
                k % w,
                k / w
            );
        }
    }
}
