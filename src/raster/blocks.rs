//! Block-bound pruning for the maximum combination — exact because Ω is a max, not a sum.
//!
//! The image is cut into 16×16 blocks. Pass 1 scans every part over its *home* block (the block
//! of its centre) only. After it, `U = max over the block of the running minimum q` bounds the
//! final minimum from above at every pixel of the block. Pass 2 scans each part over the other
//! blocks it reaches, but only where `{q ≤ U}` meets the block, and with `U` as the cut-off: a
//! part with `q > U` across a block can never be the minimum there. The result is identical,
//! bit for bit, to scanning every part over every pixel; dense scenes scan a small fraction.

use super::grid::PixelGrid;
use super::scan::{scan_part_in, Region};
use crate::field::Part;
use crate::geo::Aabb;
use glam::DVec2;

/// Block side in pixels.
pub const BLOCK: usize = 16;

/// Buffers reused between renders.
#[derive(Debug, Default)]
pub struct BlockScratch {
    home: Vec<u32>,
    bound: Vec<f32>,
    touched: Vec<bool>,
    root: Vec<f64>,
    row_root: Vec<f64>,
    boxes: Vec<Aabb>,
}

struct Blocks {
    nx: usize,
    ny: usize,
    w: usize,
    h: usize,
}

impl Blocks {
    fn region(&self, b: usize) -> Region {
        let (bx, by) = (b % self.nx, b / self.nx);
        Region {
            rows: by * BLOCK..((by + 1) * BLOCK).min(self.h),
            cols: bx * BLOCK..((bx + 1) * BLOCK).min(self.w),
        }
    }
}

/// The pixel nearest to input position `p`, if it is in the image.
fn pixel_of(grid: &PixelGrid, p: DVec2) -> Option<(usize, usize)> {
    let col = ((p.x - grid.x0) / grid.dx).round();
    if !(col >= 0.0 && col < grid.width as f64) {
        return None;
    }
    // Rows run north to south; `j` is the first row at or below `p`.
    let j = grid.rows.partition_point(|&y| y > p.y);
    let below = *grid.rows.get(j)?;
    let row = match j.checked_sub(1).and_then(|k| grid.rows.get(k)) {
        Some(&above) if above - p.y < p.y - below => j - 1,
        Some(_) => j,
        None if below == p.y => j,
        None => return None,
    };
    Some((col as usize, row))
}

/// Scans candidate parts `cands` into `q` (prefilled with `q_cut`) with block-bound pruning.
pub fn scan_max(
    parts: &[Part],
    cands: &[u32],
    grid: &PixelGrid,
    q_cut: f64,
    q: &mut [f32],
    xs: &mut Vec<f64>,
    s: &mut BlockScratch,
) {
    let (w, h) = (grid.width, grid.height());
    let blocks = Blocks {
        nx: w.div_ceil(BLOCK),
        ny: h.div_ceil(BLOCK),
        w,
        h,
    };
    let nb = blocks.nx * blocks.ny;
    s.boxes.clear();
    s.boxes.extend((0..nb).map(|b| {
        let r = blocks.region(b);
        let (top, bottom) = (grid.rows[r.rows.start], grid.rows[r.rows.end - 1]);
        Aabb {
            min: DVec2::new(grid.x(r.cols.start), bottom),
            max: DVec2::new(grid.x(r.cols.end - 1), top),
        }
    }));
    // Pass 1: every part over its home block.
    s.home.clear();
    for &i in cands {
        let Some(p) = parts.get(i as usize) else {
            s.home.push(u32::MAX);
            continue;
        };
        let centre = p.frame.to_input(p.shape.bounds().centre());
        let home = pixel_of(grid, centre).map_or(u32::MAX, |(c, r)| {
            ((r / BLOCK) * blocks.nx + c / BLOCK) as u32
        });
        if home != u32::MAX {
            scan_part_in(p, grid, q_cut, &blocks.region(home as usize), q, xs);
        }
        s.home.push(home);
    }
    // Upper bounds of the final minimum per block.
    s.bound.clear();
    s.touched.clear();
    s.touched.resize(nb, false);
    for &home in &s.home {
        if let Some(t) = s.touched.get_mut(home as usize) {
            *t = true;
        }
    }
    s.bound.extend((0..nb).map(|b| {
        if !s.touched[b] {
            return q_cut as f32;
        }
        let r = blocks.region(b);
        r.rows.fold(0.0f32, |m, j| {
            q.get(j * w + r.cols.start..j * w + r.cols.end)
                .unwrap_or(&[])
                .iter()
                .fold(m, |m, &v| if v > m { v } else { m })
        })
    }));
    // Pass 2: every part over the other blocks where it can still be the minimum. Tests use
    // √U per block and the largest √U of each block row, so that most blocks are ruled out
    // with a few multiplications.
    s.root.clear();
    s.root.extend(s.bound.iter().map(|&u| f64::from(u).sqrt()));
    s.row_root.clear();
    s.row_root.extend((0..blocks.ny).map(|by| {
        s.root[by * blocks.nx..(by + 1) * blocks.nx]
            .iter()
            .fold(0.0f64, |m, &r| m.max(r))
    }));
    let col = |x: f64| ((x - grid.x0) / grid.dx).clamp(0.0, w as f64 - 1.0);
    for (&i, &home) in cands.iter().zip(&s.home) {
        let Some(p) = parts.get(i as usize) else {
            continue;
        };
        let reach = p.reach(q_cut);
        let rows = grid.rows_between(reach.min.y, reach.max.y);
        if rows.is_empty() {
            continue;
        }
        for by in rows.start / BLOCK..=(rows.end - 1) / BLOCK {
            let rr = s.row_root[by];
            let row_box = s.boxes[by * blocks.nx].union(s.boxes[by * blocks.nx + blocks.nx - 1]);
            let near = p.bounds.grow(p.grow * rr);
            if rr <= 0.0 || !near.intersects(row_box) {
                continue;
            }
            let c0 = col(near.min.x).ceil() as usize / BLOCK;
            let c1 = col(near.max.x).floor() as usize / BLOCK;
            // Runs of adjacent blocks that the part can still reach are scanned together, with
            // the largest bound of the run as cut-off (never below any block's own bound).
            let mut run: Option<(usize, usize, f64)> = None;
            for bx in c0..=c1 + 1 {
                let b = by * blocks.nx + bx;
                let hit = bx <= c1
                    && ((b as u32 == home && run.is_some())
                        || (b as u32 != home
                            && s.root[b] > 0.0
                            && p.bounds.grow(p.grow * s.root[b]).intersects(s.boxes[b])));
                match (&mut run, hit) {
                    (Some((_, end, cut)), true) => {
                        *end = bx;
                        *cut = cut.max(f64::from(s.bound[b]));
                    }
                    (None, true) => run = Some((bx, bx, f64::from(s.bound[b]))),
                    (Some((start, end, cut)), false) => {
                        let region = Region {
                            rows: by * BLOCK..((by + 1) * BLOCK).min(h),
                            cols: *start * BLOCK..((*end + 1) * BLOCK).min(w),
                        };
                        scan_part_in(p, grid, *cut, &region, q, xs);
                        run = None;
                    }
                    (None, false) => {}
                }
            }
        }
    }
}
