//! Renders the benchmark tile (or a neighbour) many times, for a profiler:
//! `cargo bench --bench profile_tile -- KIND N RUNS [DX DY]`, KIND one of the scene kinds.
//! `-- Streets 0 RUNS` renders the street scene's z15 viewport instead (every tile once per
//! run), and `-- KIND N RUNS viewport` the 45 tiles of the z14 1920×1080 viewport.
//! `-- KIND N RUNS load` loads the scene's JSON text RUNS times instead (and drops each field).

mod scenes;

use rgeofield::raster::{PixelGrid, Ramp, Scratch};
use rgeofield::{load_str, LoadOptions};
use scenes::{scene, streets, viewport_tiles, viewport_tiles_at, KINDS, STREETS_ZOOM, TILE};

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let name = args.first().map_or("Points", String::as_str);
    let n = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10000);
    let runs = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(200);
    let (text, tiles) = if name == "Streets" {
        (streets(), viewport_tiles_at(STREETS_ZOOM))
    } else {
        let kind = KINDS
            .iter()
            .find(|x| format!("{x:?}") == name)
            .copied()
            .unwrap_or(KINDS[0]);
        let tiles = if args.get(3).is_some_and(|a| a == "viewport") {
            viewport_tiles()
        } else {
            let dx: i64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
            let dy: i64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
            let (z, x, y) = TILE;
            vec![(z, (i64::from(x) + dx) as u32, (i64::from(y) + dy) as u32)]
        };
        (scene(kind, n), tiles)
    };
    let load = || load_str(&text, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    if args.get(3).is_some_and(|a| a == "load") {
        let t = std::time::Instant::now();
        let units: usize = (0..runs).map(|_| load().units().len()).sum();
        let ms = t.elapsed().as_secs_f64() * 1e3 / runs.max(1) as f64;
        println!("{name} N={n}: {units} units loaded in {runs} runs, {ms:.3} ms per load");
        return;
    }
    let field = load();
    let grids: Vec<PixelGrid> = tiles
        .iter()
        .map(|&(z, x, y)| PixelGrid::tile(z, x, y, 256).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    let ramp = Ramp::prototype();
    let mut scratch = Scratch::default();
    let mut out = Vec::new();
    let t = std::time::Instant::now();
    for _ in 0..runs {
        for grid in &grids {
            field.render_grid(grid, &ramp, &mut scratch, &mut out);
        }
    }
    println!(
        "{name} N={n}: {} tiles, {:.3} ms per run",
        grids.len(),
        t.elapsed().as_secs_f64() * 1e3 / runs as f64
    );
}
