//! Native renderer benchmark: median time of the benchmark tile per scene, against the plain
//! f64 per-pixel reference in the same process.
//!
//! `cargo bench --bench render_native`

mod scenes;

use rgeofield::raster::{PixelGrid, Ramp, Scratch};
use rgeofield::{load_str, LoadOptions};
use scenes::{scene, streets, viewport_tiles_at, Kind, KINDS, STREETS_ZOOM, TILE};
use std::time::Instant;

fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let ramp = Ramp::prototype();
    let (z, x, y) = TILE;
    let grid = PixelGrid::tile(z, x, y, 256).unwrap_or_else(|e| panic!("{e}"));
    println!("| scene | N | rgeofield ms | reference ms | ratio | max diff |");
    println!("|---|---|---|---|---|---|");
    for kind in KINDS {
        for n in [10, 100, 1000, 10000] {
            if kind != Kind::Points && n < 1000 {
                continue;
            }
            let field = load_str(&scene(kind, n), &LoadOptions::default())
                .unwrap_or_else(|e| panic!("{e}"));
            let mut scratch = Scratch::default();
            let mut out = Vec::new();
            let fast = median_ms(21, || {
                field.render_grid(&grid, &ramp, &mut scratch, &mut out)
            });
            let mut reference = Vec::new();
            let slow = median_ms(if n >= 10000 { 1 } else { 3 }, || {
                reference = field.render_reference(&grid, &ramp)
            });
            let diff = out
                .iter()
                .zip(&reference)
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap_or(0);
            println!(
                "| {kind:?} | {n} | {fast:.3} | {slow:.1} | {:.0}× | {diff} |",
                slow / fast
            );
        }
    }
    // The street scene: every tile of its z15 viewport, against the reference tile by tile.
    let field = load_str(&streets(), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let grids: Vec<PixelGrid> = viewport_tiles_at(STREETS_ZOOM)
        .into_iter()
        .map(|(z, x, y)| PixelGrid::tile(z, x, y, 256).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    let mut scratch = Scratch::default();
    let mut out = Vec::new();
    let fast = median_ms(11, || {
        for g in &grids {
            field.render_grid(g, &ramp, &mut scratch, &mut out);
        }
    });
    let mut diff = 0;
    for g in &grids {
        field.render_grid(g, &ramp, &mut scratch, &mut out);
        let reference = field.render_reference(g, &ramp);
        diff = out
            .iter()
            .zip(&reference)
            .map(|(a, b)| a.abs_diff(*b))
            .fold(diff, u8::max);
    }
    println!(
        "| Streets (z15 viewport, {} tiles; ms per tile) | 1600 | {:.3} | – | – | {diff} |",
        grids.len(),
        fast / grids.len() as f64
    );
}
