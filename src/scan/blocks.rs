//! Block-bound pruning for the maximum combination — exact because Ω is a max, not a sum.
//!
//! The image is cut into 16×16 blocks. Pass 0 fills the interiors of rectangles and polygons
//! (q = 0, cheap). Pass 1 scans every part over its *home* blocks (those its restricted set
//! touches, or its centre's block for large shapes). `U = max over the block of the running
//! minimum q` bounds the final minimum from above at every pixel of the block (any value in the
//! buffer is some part's q there); in pass 1 it is kept up to date for loose blocks after every
//! part, so that later parts scan with tighter cut-offs. A block still loose after pass 1 gets
//! one exact scan of the part nearest its centre. Pass 2 scans each part over the other blocks
//! it reaches (segments and polygon edges tested against each block, `reach`), but only where
//! `{q ≤ U}` meets the block, and with `U` as the cut-off: a part with `q > U` across a block
//! can never be the minimum there. Pass 2 looks only as far as the largest `U` of the image
//! reaches; a point is scanned block by block with the block's row bounds as cuts (its rows
//! cost little to set up), other parts over runs of adjacent blocks. The result is the minimum
//! over every part at every pixel (to f32); dense scenes scan a small fraction.

use super::part::{fill_interior, floor, scan_part_in, scan_part_rows, Region};
use super::pixels::PixelGrid;
use super::reach::part_meets;
use crate::field::shape::Shape;
use crate::field::{Field, Part};
use crate::geo::Aabb;
use crate::math;
use glam::DVec2;

/// Block side in pixels.
pub const BLOCK: usize = 16;

/// Block bounds above this are worth tightening with an exact scan of the nearest part.
const LOOSE: f64 = 1.0;

/// A part whose restricted set spans at most this many blocks is exact over all of them in
/// pass 1; a larger one over the block of its centre only.
const MAX_HOME_BLOCKS: usize = 4;

/// Buffers reused between renders.
#[derive(Debug, Default)]
pub struct BlockScratch {
    /// Per candidate: its home blocks `(bx0, by0, bx1, by1)`, if any are in the image.
    home: Vec<Option<(usize, usize, usize, usize)>>,
    bound: Vec<f32>,
    /// `row_bound[b·BLOCK + r]`: the largest `q` on row `r` of block `b` (pass 2's row cuts).
    row_bound: Vec<f32>,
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
    /// The pixels of the blocks `(bx0, by0, bx1, by1)`.
    fn span(&self, (bx0, by0, bx1, by1): (usize, usize, usize, usize)) -> Region {
        Region {
            rows: by0 * BLOCK..((by1 + 1) * BLOCK).min(self.h),
            cols: bx0 * BLOCK..((bx1 + 1) * BLOCK).min(self.w),
        }
    }

    fn region(&self, b: usize) -> Region {
        let (bx, by) = (b % self.nx, b / self.nx);
        Region {
            rows: by * BLOCK..((by + 1) * BLOCK).min(self.h),
            cols: bx * BLOCK..((bx + 1) * BLOCK).min(self.w),
        }
    }
}

/// The largest value of `row` (at least 0), four lanes at a time: an ordered `fold` of
/// floats does not vectorise (a NaN, never in the buffer, would be skipped either way).
#[inline]
fn row_max(row: &[f32]) -> f32 {
    let mut m = [0.0f32; 4];
    let chunks = row.chunks_exact(4);
    let tail = chunks.remainder();
    for c in chunks {
        for (m, &v) in m.iter_mut().zip(c) {
            *m = if v > *m { v } else { *m };
        }
    }
    tail.iter()
        .chain(&m)
        .fold(0.0f32, |m, &v| if v > m { v } else { m })
}

/// The nearest whole number to `x` (ties up; the choice of home blocks is not a matter of
/// exactness), without `f64::round`, a libm call natively.
#[inline]
fn round(x: f64) -> f64 {
    floor(x + 0.5)
}

/// The row whose centre is nearest to `y` (rows run north to south), clamped to the image.
#[inline]
fn nearest_row(grid: &PixelGrid, y: f64) -> usize {
    let j = grid.rows.partition_point(|&r| r > y);
    match (
        j.checked_sub(1).and_then(|k| grid.rows.get(k)),
        grid.rows.get(j),
    ) {
        (Some(&above), Some(&below)) if above - y < y - below => j - 1,
        (_, Some(_)) => j,
        _ => grid.rows.len().saturating_sub(1),
    }
}

/// The home blocks of a part, `(bx0, by0, bx1, by1)`: those its restricted set (its bounding
/// box, at least its nearest pixel) touches, when they are few; else the block of its centre.
/// `None` when the set lies outside the image.
fn home_blocks(p: &Part, grid: &PixelGrid) -> Option<(usize, usize, usize, usize)> {
    let (bx0, by0, bx1, by1) = bounds_blocks(p, grid)?;
    if (bx1 - bx0 + 1) * (by1 - by0 + 1) <= MAX_HOME_BLOCKS {
        return Some((bx0, by0, bx1, by1));
    }
    // A large shape: its centre's block only (scanning all of it unpruned would cost more
    // than the tighter bounds save).
    let c = p.bounds.centre();
    let col = math::clamp(
        round((c.x - grid.x0) / grid.dx),
        0.0,
        grid.width as f64 - 1.0,
    ) as usize;
    let (bx, by) = (col / BLOCK, nearest_row(grid, c.y) / BLOCK);
    Some((bx, by, bx, by))
}

/// The blocks of a rectangle's or polygon's bounding box (for filling its interior).
fn area_blocks(p: &Part, grid: &PixelGrid) -> Option<(usize, usize, usize, usize)> {
    match p.shape {
        Shape::Rect(_) | Shape::Polygon(_) => bounds_blocks(p, grid),
        _ => None,
    }
}

/// The blocks that the part's bounding box (at least its nearest pixel) touches, clamped to the
/// image: a part just outside the image gets the nearest blocks inside, where it bounds the
/// minimum as tightly as any part inside does.
fn bounds_blocks(p: &Part, grid: &PixelGrid) -> Option<(usize, usize, usize, usize)> {
    if grid.width == 0 || grid.rows.is_empty() {
        return None;
    }
    let col =
        |x: f64| math::clamp(round((x - grid.x0) / grid.dx), 0.0, grid.width as f64 - 1.0) as usize;
    let (c0, c1) = (col(p.bounds.min.x), col(p.bounds.max.x));
    let r0 = nearest_row(grid, p.bounds.max.y);
    // (A point's box is one row: one search.)
    let r1 = if p.bounds.min.y == p.bounds.max.y {
        r0
    } else {
        nearest_row(grid, p.bounds.min.y)
    };
    Some((c0 / BLOCK, r0 / BLOCK, c1 / BLOCK, r1 / BLOCK))
}

/// Scans candidate parts `cands` into `q` (prefilled with `q_cut`) with block-bound pruning.
pub fn scan_max(
    field: &Field,
    cands: &[u32],
    grid: &PixelGrid,
    q_cut: f64,
    q: &mut [f32],
    xs: &mut Vec<f64>,
    s: &mut BlockScratch,
) {
    let parts = field.parts();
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
    s.touched.clear();
    s.touched.resize(nb, false);
    s.bound.clear();
    s.bound.resize(nb, q_cut as f32);
    // Pass 0: interiors of rectangles and polygons are q = 0, and cheap to fill.
    for p in cands.iter().filter_map(|&i| parts.get(i as usize)) {
        if let Some(area) = area_blocks(p, grid) {
            fill_interior(p, grid, &blocks.span(area), q, xs);
            s.touch(&blocks, area);
        }
    }
    s.update_bounds(&blocks, q);
    // Pass 1: every part over its home blocks, with the bounds so far as cut-off (kept up to
    // date block by block, so that later parts scan less).
    s.home.clear();
    for &i in cands {
        let home = parts
            .get(i as usize)
            .and_then(|p| Some((p, home_blocks(p, grid)?)));
        if let Some((p, hb)) = home {
            let cut = s.max_bound(&blocks, hb);
            if cut > 0.0 {
                scan_part_in(p, grid, cut, &blocks.span(hb), q);
            }
            s.touch(&blocks, hb);
            s.rebound(&blocks, hb, q);
        }
        s.home.push(home.map(|(_, hb)| hb));
    }
    s.update_bounds(&blocks, q);
    s.tighten_loose(field, &blocks, grid, q);
    // Pass 2: every part over the other blocks where it can still be the minimum.
    s.root.clear();
    s.root.extend(s.bound.iter().map(|&u| f64::from(u).sqrt()));
    s.row_root.clear();
    s.row_root.extend((0..blocks.ny).map(|by| {
        s.root[by * blocks.nx..(by + 1) * blocks.nx]
            .iter()
            .fold(0.0f64, |m, &r| m.max(r))
    }));
    // No block's bound is above the largest: a part reaches no farther than at that cut.
    let root_max = s.row_root.iter().fold(0.0f64, |m, &r| m.max(r));
    for (&i, &home) in cands.iter().zip(&s.home) {
        match parts.get(i as usize) {
            Some(p) if matches!(p.shape, Shape::Point(_)) => {
                s.point_rest(p, home, &blocks, grid, root_max, q);
            }
            Some(p) => s.scan_rest(p, home, &blocks, grid, root_max, q),
            None => {}
        }
    }
}

type BlockRange = (usize, usize, usize, usize);

impl BlockScratch {
    #[inline]
    fn touch(&mut self, blocks: &Blocks, (bx0, by0, bx1, by1): BlockRange) {
        for by in by0..=by1 {
            for t in self
                .touched
                .iter_mut()
                .skip(by * blocks.nx + bx0)
                .take(bx1 + 1 - bx0)
            {
                *t = true;
            }
        }
    }

    /// Tightens loose block bounds with one exact scan: the part nearest the block's centre
    /// (usually the minimum over most of the block) is scanned over the block with the bound as
    /// cut-off, and the bound becomes the block's largest `q` again.
    fn tighten_loose(&mut self, field: &Field, blocks: &Blocks, grid: &PixelGrid, q: &mut [f32]) {
        for b in 0..self.bound.len() {
            let u = f64::from(self.bound[b]);
            if u <= LOOSE {
                continue;
            }
            // Only a q below the bound can tighten it: one look-up in the near index.
            let Some(p) = field
                .nearest_within(self.boxes[b].centre(), u)
                .and_then(|(i, _)| field.parts().get(i))
            else {
                continue;
            };
            scan_part_in(p, grid, u, &blocks.region(b), q);
            self.touched[b] = true;
            self.block_bound(blocks, b, q);
        }
    }

    /// `bound[b]` = the largest `q` over block `b`, and `row_bound` per row of it, for every
    /// touched block (untouched ones keep the cut-off).
    fn update_bounds(&mut self, blocks: &Blocks, q: &[f32]) {
        self.row_bound
            .resize(self.bound.len() * BLOCK, f32::INFINITY);
        for b in 0..self.bound.len() {
            self.block_bound(blocks, b, q);
        }
    }

    /// [`Self::block_bound`] for the blocks `(bx0, by0, bx1, by1)` that are still loose (a
    /// tight bound is not worth its re-reading for every part at home there).
    fn rebound(&mut self, blocks: &Blocks, (bx0, by0, bx1, by1): BlockRange, q: &[f32]) {
        for by in by0..=by1 {
            for bx in bx0..=bx1 {
                let b = by * blocks.nx + bx;
                if self.bound.get(b).is_some_and(|&u| f64::from(u) > LOOSE) {
                    self.block_bound(blocks, b, q);
                }
            }
        }
    }

    /// [`Self::update_bounds`] for block `b`.
    fn block_bound(&mut self, blocks: &Blocks, b: usize, q: &[f32]) {
        let (Some(bound), Some(rows)) = (
            self.bound.get_mut(b),
            self.row_bound.get_mut(b * BLOCK..(b + 1) * BLOCK),
        ) else {
            return;
        };
        if !self.touched.get(b).copied().unwrap_or(false) {
            rows.fill(*bound);
            return;
        }
        let r = blocks.region(b);
        let w = blocks.w;
        rows.fill(0.0);
        for (k, j) in r.rows.enumerate() {
            rows[k] = row_max(
                q.get(j * w + r.cols.start..j * w + r.cols.end)
                    .unwrap_or(&[]),
            );
        }
        *bound = rows.iter().fold(0.0f32, |m, &v| m.max(v));
    }

    fn max_bound(&self, blocks: &Blocks, (bx0, by0, bx1, by1): BlockRange) -> f64 {
        let mut m = 0.0f32;
        for by in by0..=by1 {
            for &u in self
                .bound
                .iter()
                .skip(by * blocks.nx + bx0)
                .take(bx1 + 1 - bx0)
            {
                m = m.max(u);
            }
        }
        f64::from(m)
    }

    /// Pass 2 for a point: every block outside its home that its box at the block's bound
    /// meets, scanned alone with the block's row bounds as cuts (a point's rows cost little to
    /// set up: no runs, no row tests of its own).
    fn point_rest(
        &self,
        p: &Part,
        home: Option<BlockRange>,
        blocks: &Blocks,
        grid: &PixelGrid,
        root_max: f64,
        q: &mut [f32],
    ) {
        let reach = p.bounds.grow(p.grow * root_max);
        let w = blocks.w as f64;
        let col = |x: f64| math::clamp((x - grid.x0) / grid.dx, 0.0, w - 1.0) as usize / BLOCK;
        let (bx0, bx1) = (col(reach.min.x), col(reach.max.x));
        // Block rows (north to south) whose box meets the reach in y.
        let rows = self.boxes.iter().step_by(blocks.nx.max(1));
        for (by, row) in rows.enumerate() {
            if row.min.y > reach.max.y {
                continue;
            }
            if row.max.y < reach.min.y {
                break;
            }
            for bx in bx0..=bx1 {
                let at_home = home.is_some_and(|(x0, y0, x1, y1)| {
                    (x0..=x1).contains(&bx) && (y0..=y1).contains(&by)
                });
                let b = by * blocks.nx + bx;
                let (Some(&root), Some(area), Some(cuts)) = (
                    self.root.get(b),
                    self.boxes.get(b),
                    self.row_bound.get(b * BLOCK..(b + 1) * BLOCK),
                ) else {
                    continue;
                };
                if !at_home && root > 0.0 && p.bounds.grow(p.grow * root).intersects(*area) {
                    let region = blocks.span((bx, by, bx, by));
                    scan_part_rows(p, grid, root * root, Some(cuts), &region, q);
                }
            }
        }
    }

    /// Pass 2 for one part: the blocks it reaches outside its home, where `{q ≤ U}` meets the
    /// block. Tests use √U per block and the largest √U of each block row, so most blocks are
    /// ruled out with a few multiplications; adjacent hits are scanned as one run.
    #[allow(clippy::too_many_arguments)]
    fn scan_rest(
        &self,
        p: &Part,
        home: Option<BlockRange>,
        blocks: &Blocks,
        grid: &PixelGrid,
        root_max: f64,
        q: &mut [f32],
    ) {
        let (w, h) = (blocks.w, blocks.h);
        let col = |x: f64| math::clamp((x - grid.x0) / grid.dx, 0.0, w as f64 - 1.0);
        let reach = p.bounds.grow(p.grow * root_max);
        // Block rows run north to south; their boxes give the range without a row search.
        let row_top = |by: usize| self.boxes[by * blocks.nx].max.y;
        let row_bottom = |by: usize| self.boxes[by * blocks.nx].min.y;
        let first = (0..blocks.ny).position(|by| row_bottom(by) <= reach.max.y);
        let Some(first) = first else { return };
        for by in (first..blocks.ny).take_while(|&by| row_top(by) >= reach.min.y) {
            let rr = self.row_root[by];
            let row_box =
                self.boxes[by * blocks.nx].union(self.boxes[by * blocks.nx + blocks.nx - 1]);
            let near = p.bounds.grow(p.grow * rr);
            if rr <= 0.0 || !part_meets(p, row_box, rr) {
                continue;
            }
            let (c0, c1) = (
                col(near.min.x).ceil() as usize / BLOCK,
                col(near.max.x).floor() as usize / BLOCK,
            );
            // A run of adjacent blocks is scanned with its largest bound as cut-off (never below
            // any of its blocks' own bounds); home blocks may continue a run, never start one.
            let mut run: Option<(usize, usize, f64)> = None;
            for bx in c0..=c1 + 1 {
                let b = by * blocks.nx + bx;
                let at_home = home.is_some_and(|(x0, y0, x1, y1)| {
                    (x0..=x1).contains(&bx) && (y0..=y1).contains(&by)
                });
                let hit = bx <= c1
                    && ((at_home && run.is_some())
                        || (!at_home
                            && self.root[b] > 0.0
                            && part_meets(p, self.boxes[b], self.root[b])));
                match (&mut run, hit) {
                    (Some((_, end, cut)), true) => {
                        *end = bx;
                        *cut = cut.max(f64::from(self.bound[b]));
                    }
                    (None, true) => run = Some((bx, bx, f64::from(self.bound[b]))),
                    (Some((start, end, cut)), false) => {
                        let region = Region {
                            rows: by * BLOCK..((by + 1) * BLOCK).min(h),
                            cols: *start * BLOCK..((*end + 1) * BLOCK).min(w),
                        };
                        // Each row's cut is the largest bound of that row over the run.
                        let mut cuts = [0.0f32; BLOCK];
                        for b in by * blocks.nx + *start..=by * blocks.nx + *end {
                            for (c, &u) in cuts
                                .iter_mut()
                                .zip(&self.row_bound[b * BLOCK..(b + 1) * BLOCK])
                            {
                                *c = c.max(u.min(self.bound[b]));
                            }
                        }
                        scan_part_rows(p, grid, *cut, Some(&cuts), &region, q);
                        run = None;
                    }
                    (None, false) => {}
                }
            }
        }
    }
}
