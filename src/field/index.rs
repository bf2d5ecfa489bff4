//! A uniform-grid spatial index over boxes in input coordinates.
//!
//! Each part is stored in every cell its cut-off box overlaps (compressed rows); a part whose
//! box spans more than [`MAX_CELLS_PER_ITEM`] cells goes to a short list checked everywhere, so
//! memory stays linear in the number of parts. A point query visits one cell.

use crate::geo::Aabb;
use glam::DVec2;

/// Parts covering more cells than this are kept in the `everywhere` list instead.
const MAX_CELLS_PER_ITEM: usize = 1024;

#[derive(Clone, Debug, Default)]
pub struct GridIndex {
    origin: DVec2,
    inv_cell: DVec2,
    nx: usize,
    ny: usize,
    /// `starts[c]..starts[c + 1]` are the items of cell `c = iy·nx + ix`.
    starts: Vec<u32>,
    items: Vec<u32>,
    everywhere: Vec<u32>,
    /// Per item: the first (lowest) cell it is stored in, so that a box query reports each
    /// item once without sorting (from the first of its cells inside the query).
    first: Vec<(u32, u32)>,
}

/// The median (sorted with the crate's one f64 sort: a selection would be one more routine
/// in the wasm for no measurable gain at index build).
fn median(mut v: Vec<f64>) -> f64 {
    crate::math::sort_f64(&mut v);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

impl GridIndex {
    /// An index that returns every item for every query (exact evaluation without cut-off).
    pub fn everywhere(n: usize) -> GridIndex {
        GridIndex {
            everywhere: (0..n as u32).collect(),
            ..GridIndex::default()
        }
    }

    /// Builds the grid; cells are half the median box so that a query's cell holds little
    /// more than the boxes that contain the query, and the cell count stays within `16·n + 64`.
    pub fn build(boxes: &[Aabb]) -> GridIndex {
        let Some(all) = boxes.iter().copied().reduce(Aabb::union) else {
            return GridIndex::default();
        };
        let size = all.size();
        let tiny = 1e-9 * (1.0 + all.min.abs().max(all.max.abs()).max_element());
        let mut cell = DVec2::new(
            (0.5 * median(boxes.iter().map(|b| b.size().x).collect()))
                .max(size.x / 2048.0)
                .max(tiny),
            (0.5 * median(boxes.iter().map(|b| b.size().y).collect()))
                .max(size.y / 2048.0)
                .max(tiny),
        );
        let max_cells = (16 * boxes.len() + 64) as f64;
        let cells = |c: DVec2| ((size.x / c.x).floor() + 1.0) * ((size.y / c.y).floor() + 1.0);
        if cells(cell) > max_cells {
            cell *= (cells(cell) / max_cells).sqrt();
        }
        let nx = ((size.x / cell.x).floor() as usize + 1).max(1);
        let ny = ((size.y / cell.y).floor() as usize + 1).max(1);
        let mut grid = GridIndex {
            origin: all.min,
            inv_cell: DVec2::ONE / cell,
            nx,
            ny,
            starts: vec![0; nx * ny + 1],
            items: Vec::new(),
            everywhere: Vec::new(),
            first: Vec::with_capacity(boxes.len()),
        };
        // Counting sort into compressed rows: count, prefix-sum, fill.
        let mut spans = Vec::with_capacity(boxes.len());
        for (i, b) in boxes.iter().enumerate() {
            let (x0, y0) = grid.cell_of(b.min);
            let (x1, y1) = grid.cell_of(b.max);
            if (x1 - x0 + 1) * (y1 - y0 + 1) > MAX_CELLS_PER_ITEM {
                grid.everywhere.push(i as u32);
                grid.first.push((u32::MAX, u32::MAX));
                spans.push(None);
                continue;
            }
            for y in y0..=y1 {
                for x in x0..=x1 {
                    grid.starts[y * nx + x + 1] += 1;
                }
            }
            grid.first.push((x0 as u32, y0 as u32));
            spans.push(Some((x0, y0, x1, y1)));
        }
        for c in 0..nx * ny {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut fill = grid.starts.clone();
        grid.items = vec![0; grid.starts[nx * ny] as usize];
        for (i, span) in spans.iter().enumerate() {
            if let Some((x0, y0, x1, y1)) = *span {
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        let slot = &mut fill[y * nx + x];
                        grid.items[*slot as usize] = i as u32;
                        *slot += 1;
                    }
                }
            }
        }
        grid
    }

    /// The (clamped) cell of a position.
    #[inline]
    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let c = ((p - self.origin) * self.inv_cell).floor();
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n.saturating_sub(1));
        (clamp(c.x, self.nx), clamp(c.y, self.ny))
    }

    fn inside(&self, p: DVec2) -> bool {
        if self.nx == 0 {
            return false;
        }
        let c = (p - self.origin) * self.inv_cell;
        c.x >= 0.0 && c.y >= 0.0 && c.x < self.nx as f64 && c.y < self.ny as f64
    }

    /// Every item whose box may contain `p`: those of its cell, then those everywhere.
    #[inline]
    pub fn candidates(&self, p: DVec2) -> impl Iterator<Item = u32> + '_ {
        let cell = if self.inside(p) {
            let (x, y) = self.cell_of(p);
            let c = y * self.nx + x;
            let (s, e) = (self.starts[c] as usize, self.starts[c + 1] as usize);
            &self.items[s..e]
        } else {
            &[]
        };
        cell.iter().chain(&self.everywhere).copied()
    }

    /// Calls `f` once for every item whose box may contain `p`.
    #[inline]
    pub fn for_each_at(&self, p: DVec2, mut f: impl FnMut(u32)) {
        for i in self.candidates(p) {
            f(i);
        }
    }

    /// Every item whose cells meet box `b`, each once (in no particular order), into `out`.
    pub fn query_box(&self, b: Aabb, out: &mut Vec<u32>) {
        out.clear();
        if self.nx > 0 {
            let far = self.origin + DVec2::new(self.nx as f64, self.ny as f64) / self.inv_cell;
            if b.max.x >= self.origin.x
                && b.max.y >= self.origin.y
                && b.min.x <= far.x
                && b.min.y <= far.y
            {
                let (x0, y0) = self.cell_of(b.min);
                let (x1, y1) = self.cell_of(b.max);
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        let c = y * self.nx + x;
                        let (s, e) = (self.starts[c] as usize, self.starts[c + 1] as usize);
                        // An item is reported from the first of its cells inside the query.
                        out.extend(self.items[s..e].iter().copied().filter(|&i| {
                            let (fx, fy) = self.first.get(i as usize).copied().unwrap_or((0, 0));
                            (fx as usize).max(x0) == x && (fy as usize).max(y0) == y
                        }));
                    }
                }
            }
        }
        out.extend_from_slice(&self.everywhere);
    }
}

/// The index value queries consult: the static grid of the loaded parts, and the live grid of
/// temporary parts (updated in place by `Field::upsert` and `Field::remove`).
#[derive(Clone, Debug, Default)]
pub struct Index {
    pub(super) base: GridIndex,
    pub(super) live: super::live_grid::LiveGrid,
}

impl Index {
    /// Calls `f` once for every part whose box may contain `p`: the static grid's, then the
    /// live grid's. `f` is called from one place, in one loop, so the compiler inlines it
    /// there (a closure called from several loops is a call per part otherwise).
    #[inline]
    pub fn for_each_at(&self, p: DVec2, mut f: impl FnMut(u32)) {
        for i in self.base.candidates(p).chain(self.live.candidates(p)) {
            f(i);
        }
    }

    /// Every part whose cells meet box `b`, each once (in no particular order), into `out`.
    pub fn query_box(&self, b: Aabb, out: &mut Vec<u32>) {
        self.base.query_box(b, out);
        self.live.query_box(b, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxes() -> Vec<Aabb> {
        (0..500)
            .map(|i| {
                let c = DVec2::new((i * 37 % 101) as f64, (i * 53 % 97) as f64);
                Aabb::point(c).grow(DVec2::splat(1.0 + (i % 7) as f64))
            })
            .chain([Aabb::point(DVec2::ZERO).grow(DVec2::splat(1e4))])
            .collect()
    }

    #[test]
    fn point_queries_find_exactly_the_containing_boxes() {
        let b = boxes();
        let g = GridIndex::build(&b);
        for k in 0..400 {
            let p = DVec2::new((k * 13 % 120) as f64 - 10.0, (k * 29 % 110) as f64 - 5.0);
            let mut found = Vec::new();
            g.for_each_at(p, |i| found.push(i));
            for (i, bb) in b.iter().enumerate() {
                if bb.contains(p) {
                    assert!(found.contains(&(i as u32)), "box {i} missed at {p}");
                }
            }
            let mut sorted = found.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), found.len(), "repeated item at {p}");
        }
    }

    #[test]
    fn box_queries_are_supersets() {
        let b = boxes();
        let g = GridIndex::build(&b);
        let q = Aabb {
            min: DVec2::new(20.0, 30.0),
            max: DVec2::new(35.0, 41.0),
        };
        let mut out = Vec::new();
        g.query_box(q, &mut out);
        let mut unique = out.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), out.len(), "an item was reported twice");
        for (i, bb) in b.iter().enumerate() {
            if bb.intersects(q) {
                assert!(unique.binary_search(&(i as u32)).is_ok(), "box {i} missed");
            }
        }
    }

    #[test]
    fn empty_index_finds_nothing() {
        let g = GridIndex::build(&[]);
        let mut n = 0;
        g.for_each_at(DVec2::ZERO, |_| n += 1);
        assert_eq!(n, 0);
    }
}
