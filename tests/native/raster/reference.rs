//! The fast renderer stays within ±1 per channel of the plain f64 per-pixel reference, for
//! every unit type, ramp, combination and a spread of tiles.

use rgeofield::raster::{PixelGrid, Ramp};
use rgeofield::{load_str, Aabb, Combine, DVec2, LoadOptions};

/// Lafayette, Indiana (z14 tile 4236/6177 is at about -86.92, 40.42).
const MIXED: &str = r#"{"type": "FeatureCollection", "features": [
 {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [-86.915, 40.425]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [-86.905, 40.418],
   "repulsion": [[40000, 25000], [25000, 90000]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "LineString",
   "coordinates": [[-86.93, 40.41], [-86.91, 40.43], [-86.9, 40.431]], "repulsion": [[10000, -6000], [-6000, 20000]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "Rectangle",
   "coordinates": [[-86.925, 40.42], [-86.92, 40.423]], "repulsion": [[3600, 1000], [1000, 8100]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "Ellipse", "coordinates": [-86.91, 40.412],
   "shape": [[300, 150], [0, 120]], "repulsion": [[20000, 0], [0, 5000]]}},
 {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[
   [-86.935, 40.425], [-86.925, 40.428], [-86.928, 40.433], [-86.935, 40.431], [-86.935, 40.425]],
   [[-86.932, 40.427], [-86.929, 40.428], [-86.931, 40.430], [-86.932, 40.427]]]}}
]}"#;

fn max_diff(a: &[u8], b: &[u8]) -> (u8, usize) {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(k, (x, y))| (x.abs_diff(*y), k))
        .max()
        .unwrap_or((0, 0))
}

fn check(field: &rgeofield::Field, grid: &PixelGrid, ramp: &Ramp, what: &str) {
    let mut fast = Vec::new();
    field.render_grid(grid, ramp, &mut Default::default(), &mut fast);
    let slow = field.render_reference(grid, ramp);
    let (d, k) = max_diff(&fast, &slow);
    let px = k / 4;
    assert!(
        d <= 1,
        "{what}: pixel ({}, {}) channel {} differs by {d}: fast {:?} reference {:?}",
        px % grid.width,
        px / grid.width,
        k % 4,
        &fast[px * 4..px * 4 + 4],
        &slow[px * 4..px * 4 + 4]
    );
}

#[test]
fn mixed_units_on_lafayette_tiles() {
    let field = load_str(MIXED, &LoadOptions::default()).unwrap();
    for ramp in [Ramp::prototype(), Ramp::heat(), Ramp::viridis()] {
        for (z, x, y) in [
            (14, 4236, 6177),
            (15, 8472, 12354),
            (16, 16945, 24709),
            (13, 2118, 3088),
        ] {
            for size in [256, 512] {
                let grid = PixelGrid::tile(z, x, y, size).unwrap();
                check(&field, &grid, &ramp, &format!("tile {z}/{x}/{y}@{size}"));
            }
        }
    }
}

#[test]
fn union_rendering_matches_reference() {
    let opts = LoadOptions {
        combine: Combine::Union,
        ..LoadOptions::default()
    };
    let field = load_str(MIXED, &opts).unwrap();
    let grid = PixelGrid::tile(15, 8472, 12354, 256).unwrap();
    check(&field, &grid, &Ramp::prototype(), "union tile");
}

#[test]
fn planar_area_matches_reference() {
    let doc = r#"[{"type": "Point", "coordinates": [50, 50], "repulsion": [[36, 0], [0, 25]]},
      {"type": "LineString", "coordinates": [[10, 10], [80, 10], [80, 80]], "repulsion": [[9, 0], [0, 9]]},
      {"type": "Rectangle", "coordinates": [[68, 22], [85, 0]], "repulsion": [[4, 0], [0, 4]]},
      {"type": "Ellipse", "coordinates": [10, 80], "shape": [[4, 0], [0, 4]], "repulsion": [[9, 0], [0, 9]]},
      {"type": "Polygon", "coordinates": [[75, 75], [75, 85], [80, 80], [85, 85], [85, 75]]}]"#;
    let field = load_str(doc, &LoadOptions::planar()).unwrap();
    let area = Aabb {
        min: DVec2::new(0.0, 0.0),
        max: DVec2::new(100.0, 100.0),
    };
    for (w, h) in [(200, 200), (333, 127)] {
        let grid = PixelGrid::area(area, w, h).unwrap();
        check(&field, &grid, &Ramp::prototype(), &format!("area {w}×{h}"));
    }
}
