//! Evaluation throughput (native): `Field::sample` over 100 000 random positions for fields of
//! 1 000 and 100 000 units at constant density, against a brute-force maximum over all parts
//! in the same process (which also checks the values).
//!
//! `cargo bench --bench eval_native`

mod scenes;

use rgeofield::{load_str, LoadOptions};
use scenes::{spread_queries, spread_scene, Kind};
use std::time::Instant;

fn main() {
    println!(
        "| units | kind | cutoff | queries | ms | Mpoints/s | brute force Mpoints/s | speed-up |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for n in [1_000, 100_000] {
        for kind in [Kind::Points, Kind::Mixed] {
            let doc = spread_scene(kind, n);
            let field = load_str(&doc, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
            let q = spread_queries(n, 100_000);
            let t = Instant::now();
            let v = field.sample(&q);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            // The brute-force baseline on a subset (it is O(units) per query).
            let sub = &q[..(2 * 200_000_000 / n).min(q.len())];
            let t = Instant::now();
            let e: Vec<f64> = sub
                .chunks_exact(2)
                .map(|c| {
                    let x = rgeofield::DVec2::new(c[0], c[1]);
                    let q = field
                        .parts()
                        .iter()
                        .map(|p| p.q_at(x))
                        .fold(f64::INFINITY, f64::min);
                    if q <= 27.631021115928547 {
                        (-q).exp()
                    } else {
                        0.0
                    }
                })
                .collect();
            let ems = t.elapsed().as_secs_f64() * 1e3;
            let worst = v
                .iter()
                .zip(&e)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-15,
                "indexed and brute-force values differ by {worst}"
            );
            let (rate, erate) = (1e5 / ms / 1e3, (sub.len() / 2) as f64 / ems / 1e3);
            println!(
                "| {n} | {kind:?} | 1e-12 | 100000 | {ms:.1} | {rate:.2} | {erate:.4} | {:.0}× |",
                rate / erate
            );
        }
    }
}
