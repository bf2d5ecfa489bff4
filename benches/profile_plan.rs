//! Plans the route benchmark's 10⁶-cell case many times, for a profiler:
//! `cargo bench --bench profile_plan -- [CELLS] [RUNS]`.

use rgeofield::route::PlanOptions;
use rgeofield::{load_str, DVec2, Field, LoadOptions};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn lonlat_field(n: usize, km: f64, seed: u64) -> (Field, DVec2, DVec2) {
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

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let cells: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1e6);
    let runs: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let (field, a, b) = lonlat_field(2000, 10.0, 7);
    let res = 10_000.0 * 0.98 / cells.sqrt();
    let t = std::time::Instant::now();
    let mut last = None;
    for _ in 0..runs {
        let mut o = PlanOptions {
            resolution: Some(res),
            margin: Some(0.0),
            max_cells: 20_000_000,
            ..PlanOptions::default()
        };
        last = Some(field.plan_route(a, b, &mut o).unwrap());
    }
    let p = last.unwrap();
    println!(
        "{} cells: {:.1} ms per plan; cost {:.1}, expanded {}, evaluations {}, {} waypoints",
        p.cells,
        t.elapsed().as_secs_f64() * 1e3 / runs as f64,
        p.report.cost,
        p.expanded,
        p.evaluations,
        p.positions.len()
    );
}
