//! Evaluation limits of the field (format §3): the default cut-off is exact above it, and far
//! queries stay in range.

use crate::common::rng::Rng;
use crate::field::units::lonlat;
use rgeofield::{load_str, Combine, DVec2, LoadOptions};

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
