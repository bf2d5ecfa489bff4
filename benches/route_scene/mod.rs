//! The route benchmarks' scenes, shared by `route.rs` and `profile_plan.rs`.

use rgeofield::{load_str, DVec2, Field, LoadOptions};

pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A lonlat field of `n` units (points and short lines, 250 m default kernel) over a square of
/// `km` kilometres near 40° N.
pub fn lonlat_field(n: usize, km: f64, seed: u64) -> (Field, DVec2, DVec2) {
    let mut r = Rng(seed | 1);
    let (lon0, lat0) = (-86.9, 40.4);
    let dlat = km * 1000.0 / 111_319.49;
    let dlon = dlat / 40.4f64.to_radians().cos();
    let mut f = Vec::new();
    for k in 0..n {
        let (x, y) = (
            lon0 + r.range(0.05, 0.95) * dlon,
            lat0 + r.range(0.05, 0.95) * dlat,
        );
        let g = if k % 5 == 0 {
            format!(
                r#"{{"type": "LineString", "coordinates": [[{x}, {y}], [{}, {}]]}}"#,
                x + r.range(-0.003, 0.003),
                y + r.range(-0.003, 0.003)
            )
        } else {
            format!(r#"{{"type": "Point", "coordinates": [{x}, {y}]}}"#)
        };
        f.push(format!(
            r#"{{"type": "Feature", "properties": {{}}, "geometry": {g}}}"#
        ));
    }
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        f.join(",")
    );
    let field = load_str(&text, &LoadOptions::default()).unwrap();
    // Start and goal near two opposite corners, moved until free.
    let mut a = DVec2::new(lon0 + 0.01 * dlon, lat0 + 0.01 * dlat);
    let mut b = DVec2::new(lon0 + 0.99 * dlon, lat0 + 0.99 * dlat);
    while field.value_at(a) > 0.5 {
        a.x += 0.001 * dlon;
    }
    while field.value_at(b) > 0.5 {
        b.x -= 0.001 * dlon;
    }
    (field, a, b)
}
