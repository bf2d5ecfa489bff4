//! Renders the benchmark tile (or a neighbour) many times, for a profiler:
//! `cargo bench --bench profile_tile -- KIND N RUNS [DX DY]`.

mod scenes;

use rgeofield::raster::{PixelGrid, Ramp, Scratch};
use rgeofield::{load_str, LoadOptions};
use scenes::{scene, KINDS, TILE};

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let kind = args
        .first()
        .and_then(|k| KINDS.iter().find(|x| format!("{x:?}") == *k))
        .copied()
        .unwrap_or(KINDS[0]);
    let n = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10000);
    let runs = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(200);
    let field =
        load_str(&scene(kind, n), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let dx: i64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
    let dy: i64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
    let (z, x, y) = TILE;
    let (x, y) = ((i64::from(x) + dx) as u32, (i64::from(y) + dy) as u32);
    let grid = PixelGrid::tile(z, x, y, 256).unwrap_or_else(|e| panic!("{e}"));
    let ramp = Ramp::prototype();
    let mut scratch = Scratch::default();
    let mut out = Vec::new();
    let t = std::time::Instant::now();
    for _ in 0..runs {
        field.render_grid(&grid, &ramp, &mut scratch, &mut out);
    }
    println!(
        "{kind:?} N={n}: {:.3} ms per tile",
        t.elapsed().as_secs_f64() * 1e3 / runs as f64
    );
}
