//! A check of one 4 km segment across N tiny segments packed into 1 km² (the worst case the
//! fuzzer found for the envelope integral): `cargo bench --bench dense_parts -- [N…]`.

use rgeofield::route::CheckOptions;
use rgeofield::{load_str, DVec2, LoadOptions};
use std::time::Instant;

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![20_000, 40_000, 1_000_000]
    } else {
        sizes
    };
    println!("| parts | load | check of one segment |\n|---:|---:|---:|");
    for n in sizes {
        let pts: Vec<String> = (0..n)
            .map(|k| {
                format!(
                    "[{}, {}]",
                    -86.9 + (k % 1000) as f64 * 1e-5,
                    40.4 + (k / 1000) as f64 * 1e-5
                )
            })
            .collect();
        let text = format!(
            r#"{{"type": "LineString", "coordinates": [{}]}}"#,
            pts.join(",")
        );
        let t = Instant::now();
        let field = load_str(&text, &LoadOptions::default()).unwrap();
        let load = t.elapsed();
        let route = [DVec2::new(-86.91, 40.39), DVec2::new(-86.88, 40.42)];
        let t = Instant::now();
        let report = field.check_route(&route, &CheckOptions::default()).unwrap();
        let check = t.elapsed();
        assert!(report.length > 0.0);
        println!(
            "| {n} | {:.0} ms | {:.2} s |",
            load.as_secs_f64() * 1e3,
            check.as_secs_f64()
        );
    }
}
