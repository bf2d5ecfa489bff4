//! A spatial hash over boxes that is updated in place: the index of temporary units' parts.
//!
//! The static [`super::GridIndex`] is a compressed grid built once over the loaded parts; it
//! cannot take an insertion. Temporary parts go here instead: each is stored in the buckets of
//! the cells its box covers (cells hashed into a power-of-two table), so an insertion or a
//! removal touches only those cells. A part's cell span is kept, so that queries skip hash
//! collisions exactly and a box query reports each part once. A part covering more than
//! [`MAX_CELLS`] cells (or an unbounded box) is kept in a short `wide` list checked everywhere.

use crate::geo::Aabb;
use crate::math;
use glam::DVec2;

/// Parts spanning more cells than this go to the `wide` list.
const MAX_CELLS: i64 = 64;

/// The cells `x0..=x1 × y0..=y1` of one part (`x0 > x1`: in the wide list).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Span {
    x0: i64,
    y0: i64,
    x1: i64,
    y1: i64,
}

const WIDE: Span = Span {
    x0: 1,
    y0: 0,
    x1: 0,
    y1: 0,
};

impl Span {
    fn contains(&self, x: i64, y: i64) -> bool {
        self.x0 <= x && x <= self.x1 && self.y0 <= y && y <= self.y1
    }
}

#[derive(Clone, Debug, Default)]
pub struct LiveGrid {
    /// Items are numbered from `base` (the first temporary part); `spans[i − base]`.
    base: u32,
    /// Cell size; zero until the first bounded box sets it.
    cell: DVec2,
    buckets: Vec<Vec<u32>>,
    spans: Vec<Option<Span>>,
    /// Per item: `(bucket, position)` of each of its entries, and its box.
    slots: Vec<Vec<(u32, u32)>>,
    boxes: Vec<Aabb>,
    /// Bounded items in the wide list (cells too small for them), items held at the last
    /// tuning of the cells, and insertions since.
    wide_bounded: usize,
    tuned_items: usize,
    inserts_since_tuning: usize,
    /// Set while `build` inserts (no tuning from within a tuning).
    building: bool,
    wide: Vec<u32>,
    /// Items held, and bucket entries held (the table doubles when entries pass 2 per bucket).
    items: usize,
    entries: usize,
}

fn bounded(b: Aabb) -> bool {
    b.min.is_finite() && b.max.is_finite()
}

fn bucket_of(x: i64, y: i64, mask: usize) -> usize {
    let h = (x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    ((h ^ (h >> 31)) as usize) & mask
}

impl LiveGrid {
    /// An empty grid for items numbered from `base`, with cells of `cell` (zero: chosen from
    /// the first box).
    pub fn new(base: u32, cell: DVec2) -> LiveGrid {
        LiveGrid {
            base,
            cell,
            ..LiveGrid::default()
        }
    }

    /// A grid holding `items` with cells of half their median box (as the static index).
    pub fn build(base: u32, items: &[(u32, Aabb)]) -> LiveGrid {
        // Half the median size per axis (the crate's one f64 sort, shared in the wasm).
        let half_median = |axis: fn(DVec2) -> f64| {
            let mut v: Vec<f64> = items
                .iter()
                .map(|(_, b)| axis(b.size()))
                .filter(|s| s.is_finite())
                .collect();
            crate::math::sort_f64(&mut v);
            0.5 * v.get(v.len() / 2).copied().unwrap_or(0.0)
        };
        let cell = DVec2::new(half_median(|s| s.x), half_median(|s| s.y));
        let mut g = LiveGrid::new(base, cell);
        g.tuned_items = items.len();
        g.building = true;
        for &(i, b) in items {
            g.insert(i, b);
        }
        g.building = false;
        g.inserts_since_tuning = 0;
        g
    }

    /// Items held.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.items
    }

    #[inline]
    fn cell_of(&self, p: DVec2) -> (i64, i64) {
        let c = (p / self.cell).floor();
        // Saturating casts; the ±2⁵⁰ clamp keeps spans' areas from overflowing.
        let lim = (1i64 << 50) as f64;
        (
            math::clamp(c.x, -lim, lim) as i64,
            math::clamp(c.y, -lim, lim) as i64,
        )
    }

    fn span_of(&mut self, b: Aabb) -> Span {
        if !(b.min.is_finite() && b.max.is_finite()) {
            return WIDE;
        }
        if !(self.cell.x > 0.0 && self.cell.y > 0.0) {
            // The first bounded box sets the cell: half its size (a point: a small cell).
            let tiny = 1e-9 * (1.0 + b.min.abs().max(b.max.abs()).max_element());
            self.cell = (0.5 * b.size()).max(DVec2::splat(tiny));
        }
        let (x0, y0) = self.cell_of(b.min);
        let (x1, y1) = self.cell_of(b.max);
        if (x1 - x0 + 1).saturating_mul(y1 - y0 + 1) > MAX_CELLS {
            return WIDE;
        }
        Span { x0, y0, x1, y1 }
    }

    /// Adds item `i` (≥ `base`) with box `b` (replacing its box if held).
    pub fn insert(&mut self, i: u32, b: Aabb) {
        let Some(k) = i.checked_sub(self.base).map(|k| k as usize) else {
            return;
        };
        if self.spans.len() <= k {
            self.spans.resize(k + 1, None);
            self.slots.resize_with(k + 1, Vec::new);
            self.boxes.resize(k + 1, Aabb::point(DVec2::ZERO));
        }
        if self.spans.get(k).copied().flatten().is_some() {
            self.remove(i);
        }
        let span = self.span_of(b);
        if span != WIDE {
            // Grown before the item is held: growing re-places what is held.
            let cells = ((span.x1 - span.x0 + 1) * (span.y1 - span.y0 + 1)) as usize;
            if self.buckets.is_empty() || self.entries + cells > 2 * self.buckets.len() {
                self.grow(self.entries + cells);
            }
        }
        if let Some(slot) = self.spans.get_mut(k) {
            *slot = Some(span);
        }
        if let Some(slot) = self.boxes.get_mut(k) {
            *slot = b;
        }
        self.items += 1;
        if span == WIDE {
            self.wide.push(i);
            self.wide_bounded += usize::from(bounded(b));
        } else {
            self.place(i, span);
        }
        self.inserts_since_tuning += 1;
        // The cells were set by the first box: tuned again to the median box held whenever the
        // items have doubled, or many bounded items are too wide for them (once per as many
        // insertions as items held, so the cost stays amortised).
        let doubled = self.items >= 64 && self.items >= 2 * self.tuned_items;
        let too_wide = self.wide_bounded > 32
            && 4 * self.wide_bounded > self.items
            && self.inserts_since_tuning >= self.items;
        if (doubled || too_wide) && !self.building {
            self.retune();
        }
    }

    /// Cells of half the median box held, everything placed again.
    #[inline(never)]
    fn retune(&mut self) {
        let items: Vec<(u32, Aabb)> = self
            .held()
            .filter_map(|(i, _)| Some((i, *self.boxes.get((i - self.base) as usize)?)))
            .collect();
        *self = LiveGrid::build(self.base, &items);
    }

    /// Puts item `i` in the buckets of `span`'s cells, once per bucket (two cells of one item
    /// may share a bucket), recording where.
    fn place(&mut self, i: u32, span: Span) {
        let k = (i - self.base) as usize;
        let mask = self.buckets.len() - 1;
        let Some(slots) = self.slots.get_mut(k) else {
            return;
        };
        slots.clear();
        for y in span.y0..=span.y1 {
            for x in span.x0..=span.x1 {
                let b = bucket_of(x, y, mask) as u32;
                if slots.iter().any(|&(sb, _)| sb == b) {
                    continue;
                }
                if let Some(bucket) = self.buckets.get_mut(b as usize) {
                    slots.push((b, bucket.len() as u32));
                    bucket.push(i);
                    self.entries += 1;
                }
            }
        }
    }

    /// Removes item `i`; false when it is not held. O(buckets of the item): each entry is
    /// swap-removed at its recorded place, and the entry moved into it re-pointed.
    pub fn remove(&mut self, i: u32) -> bool {
        let Some(k) = i.checked_sub(self.base).map(|k| k as usize) else {
            return false;
        };
        let Some(span) = self.spans.get_mut(k).and_then(Option::take) else {
            return false;
        };
        self.items -= 1;
        if span == WIDE {
            if let Some(pos) = self.wide.iter().position(|&j| j == i) {
                self.wide.swap_remove(pos);
            }
            let b = self.boxes.get(k).copied();
            self.wide_bounded -= usize::from(b.is_some_and(bounded));
            return true;
        }
        let slots = self
            .slots
            .get_mut(k)
            .map(std::mem::take)
            .unwrap_or_default();
        for &(b, pos) in &slots {
            let Some(bucket) = self.buckets.get_mut(b as usize) else {
                continue;
            };
            if bucket.get(pos as usize) != Some(&i) {
                continue;
            }
            bucket.swap_remove(pos as usize);
            self.entries -= 1;
            if let Some(&moved) = bucket.get(pos as usize) {
                let m = (moved - self.base) as usize;
                if let Some(s) = self
                    .slots
                    .get_mut(m)
                    .and_then(|s| s.iter_mut().find(|s| s.0 == b))
                {
                    s.1 = pos;
                }
            }
        }
        // Keep the allocation for the next item placed in this slot list.
        if let Some(s) = self.slots.get_mut(k) {
            *s = slots;
            s.clear();
        }
        true
    }

    /// Doubles the table until `entries` fit at two per bucket, re-placing what is held.
    fn grow(&mut self, entries: usize) {
        let mut n = self.buckets.len().max(64);
        while entries > 2 * n {
            n *= 2;
        }
        if n == self.buckets.len() {
            return;
        }
        self.buckets = vec![Vec::new(); n];
        self.entries = 0;
        let held: Vec<(u32, Span)> = self.held().filter(|&(_, s)| s != WIDE).collect();
        for (i, span) in held {
            self.place(i, span);
        }
    }

    /// Every item whose box may contain `p`: those of its bucket whose span holds its cell,
    /// then the wide ones.
    #[inline]
    pub fn candidates(&self, p: DVec2) -> impl Iterator<Item = u32> + '_ {
        let (x, y) = if p.is_finite() {
            self.cell_of(p)
        } else {
            (0, 0)
        };
        let bucket = if self.items > 0 && !self.buckets.is_empty() && p.is_finite() {
            self.buckets
                .get(bucket_of(x, y, self.buckets.len() - 1))
                .map_or(&[][..], Vec::as_slice)
        } else {
            &[]
        };
        let wide = if self.items > 0 { &self.wide[..] } else { &[] };
        bucket
            .iter()
            .copied()
            .filter(move |&i| self.span(i).is_some_and(|s| s.contains(x, y)))
            .chain(wide.iter().copied())
    }

    fn span(&self, i: u32) -> Option<Span> {
        self.spans
            .get(i.checked_sub(self.base)? as usize)
            .copied()
            .flatten()
    }

    /// Appends every item whose cells meet box `b`, each once, to `out`.
    pub fn query_box(&self, b: Aabb, out: &mut Vec<u32>) {
        if self.items == 0 {
            return;
        }
        out.extend_from_slice(&self.wide);
        if self.buckets.is_empty() || !(b.min.is_finite() && b.max.is_finite()) {
            // An unbounded query meets everything held.
            if !(b.min.is_finite() && b.max.is_finite()) {
                out.extend(self.held().filter(|&(_, s)| s != WIDE).map(|(i, _)| i));
            }
            return;
        }
        let (x0, y0) = self.cell_of(b.min);
        let (x1, y1) = self.cell_of(b.max);
        let cells = (x1 - x0 + 1).saturating_mul(y1 - y0 + 1);
        if cells > self.entries as i64 {
            // A query larger than what is held: test every span instead of every cell.
            out.extend(
                self.held()
                    .filter(|&(_, s)| {
                        s != WIDE && s.x0 <= x1 && x0 <= s.x1 && s.y0 <= y1 && y0 <= s.y1
                    })
                    .map(|(i, _)| i),
            );
            return;
        }
        let mask = self.buckets.len() - 1;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let Some(bucket) = self.buckets.get(bucket_of(x, y, mask)) else {
                    continue;
                };
                // Reported from the first of its cells inside the query.
                out.extend(bucket.iter().copied().filter(|&i| {
                    self.span(i)
                        .is_some_and(|s| s.contains(x, y) && s.x0.max(x0) == x && s.y0.max(y0) == y)
                }));
            }
        }
    }

    /// Items held with their spans.
    fn held(&self) -> impl Iterator<Item = (u32, Span)> + '_ {
        self.spans
            .iter()
            .enumerate()
            .filter_map(|(k, s)| s.map(|s| (self.base + k as u32, s)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxes(n: u32) -> Vec<(u32, Aabb)> {
        (0..n)
            .map(|i| {
                let c = DVec2::new(f64::from(i * 37 % 101), f64::from(i * 53 % 97));
                let half = DVec2::new(1.0 + f64::from(i % 7), 0.5 + f64::from(i % 3));
                (100 + i, Aabb::point(c).grow(half))
            })
            .chain([(100 + n, Aabb::point(DVec2::ZERO).grow(DVec2::splat(1e4)))])
            .collect()
    }

    fn found_at(g: &LiveGrid, p: DVec2) -> Vec<u32> {
        let mut v = Vec::new();
        v.extend(g.candidates(p));
        v
    }

    /// After every change, point and box queries find exactly what a plain scan finds.
    #[test]
    fn queries_match_a_scan_through_insertions_and_removals() {
        let all = boxes(300);
        let mut g = LiveGrid::new(100, DVec2::ZERO);
        let mut held: Vec<(u32, Aabb)> = Vec::new();
        for (step, &(i, b)) in all.iter().enumerate() {
            g.insert(i, b);
            held.push((i, b));
            if step % 3 == 2 {
                let (j, _) = held.remove(step % held.len());
                assert!(g.remove(j));
                assert!(!g.remove(j), "removed twice");
            }
            if step % 25 != 0 {
                continue;
            }
            for k in 0..60u32 {
                let p = DVec2::new(
                    f64::from(k * 13 % 120) - 10.0,
                    f64::from(k * 29 % 110) - 5.0,
                );
                let mut f = found_at(&g, p);
                let n = f.len();
                f.sort_unstable();
                f.dedup();
                assert_eq!(f.len(), n, "an item twice at {p}");
                for &(i, b) in &held {
                    if b.contains(p) {
                        assert!(f.contains(&i), "item {i} missed at {p}");
                    }
                }
                let q = Aabb::point(p).grow(DVec2::new(7.0, 3.0));
                let mut out = Vec::new();
                g.query_box(q, &mut out);
                let n = out.len();
                out.sort_unstable();
                out.dedup();
                assert_eq!(out.len(), n, "an item twice in {q:?}");
                for &(i, b) in &held {
                    if b.intersects(q) {
                        assert!(out.binary_search(&i).is_ok(), "item {i} missed in {q:?}");
                    }
                }
                assert!(
                    out.iter().all(|i| held.iter().any(|h| h.0 == *i)),
                    "a removed item reported"
                );
            }
        }
        assert_eq!(g.len(), held.len());
    }

    /// A tiny first box sets tiny cells; the items that follow are tuned for (not all left in
    /// the list checked everywhere), and queries stay exact throughout.
    #[test]
    fn cells_follow_the_boxes_held() {
        let mut g = LiveGrid::new(0, DVec2::ZERO);
        g.insert(0, Aabb::point(DVec2::ZERO).grow(DVec2::splat(1e-6)));
        let boxes: Vec<(u32, Aabb)> = (1..2000u32)
            .map(|i| {
                let c = DVec2::new(f64::from(i % 50) * 10.0, f64::from(i / 50) * 10.0);
                (i, Aabb::point(c).grow(DVec2::splat(6.0)))
            })
            .collect();
        for &(i, b) in &boxes {
            g.insert(i, b);
        }
        assert!(
            g.wide.len() < 100,
            "{} of {} items checked everywhere",
            g.wide.len(),
            g.items
        );
        for &(i, b) in boxes.iter().step_by(37) {
            let found = found_at(&g, b.centre());
            assert!(found.contains(&i), "item {i} missed");
            assert!(found.len() < 40, "{} candidates at one point", found.len());
        }
        // Huge boxes first, then small ones: tuned as well.
        let mut h = LiveGrid::new(0, DVec2::ZERO);
        h.insert(0, Aabb::point(DVec2::ZERO).grow(DVec2::splat(1e6)));
        for &(i, b) in &boxes {
            h.insert(i, b);
        }
        let found = found_at(&h, DVec2::new(250.0, 200.0));
        assert!(found.len() < 40, "{} candidates at one point", found.len());
        // Unbounded boxes (an exact field) all stay in the list, without tuning forever.
        let mut u = LiveGrid::new(0, DVec2::ZERO);
        for i in 0..500u32 {
            u.insert(
                i,
                Aabb::point(DVec2::ZERO).grow(DVec2::splat(f64::INFINITY)),
            );
        }
        assert_eq!(found_at(&u, DVec2::new(3.0, 4.0)).len(), 500);
    }

    #[test]
    fn unbounded_boxes_and_queries() {
        let mut g = LiveGrid::new(0, DVec2::ZERO);
        g.insert(
            0,
            Aabb::point(DVec2::ZERO).grow(DVec2::splat(f64::INFINITY)),
        );
        g.insert(1, Aabb::point(DVec2::new(5.0, 5.0)).grow(DVec2::ONE));
        assert_eq!(found_at(&g, DVec2::new(-1e9, 3.0)), vec![0]);
        let mut out = Vec::new();
        g.query_box(
            Aabb::point(DVec2::ZERO).grow(DVec2::splat(f64::INFINITY)),
            &mut out,
        );
        out.sort_unstable();
        assert_eq!(out, vec![0, 1]);
        assert!(g.remove(0));
        assert!(found_at(&g, DVec2::new(-1e9, 3.0)).is_empty());
        assert!(!g.remove(7), "an item never held");
    }
}
