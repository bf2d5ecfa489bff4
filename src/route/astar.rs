//! A* over the planning grid with 16 (or 8) neighbour moves. A free function over the grid;
//! "no path" is `None`.
//!
//! Edge cost = length × Simpson average of the cell cost `1 + λT` at the two ends and the
//! midpoint (the midpoint value is the mean of the 1, 2 or 4 cell centres around it). A move is
//! allowed only when every cell its segment passes through (closed squares) is free, so a path
//! of allowed moves stays in free cells. The heuristic, the Euclidean distance to the goal, is
//! admissible since every cost per unit length is at least 1.

use super::grid::PlanGrid;

/// Neighbourhood of the search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Moves {
    /// Rook and bishop moves.
    Eight,
    /// Plus the eight knight moves (directions within 13.3° of any heading).
    #[default]
    Sixteen,
}

/// One move: offset, length in cells, the cells it crosses and the cells around its midpoint.
#[derive(Clone, Debug)]
pub struct Move {
    pub dx: i32,
    pub dy: i32,
    pub len: f64,
    pub crossed: Vec<(i32, i32)>,
    pub mid: Vec<(i32, i32)>,
}

impl Moves {
    /// The moves of this neighbourhood.
    pub fn list(self) -> Vec<Move> {
        let mut offs = vec![
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ];
        if self == Moves::Sixteen {
            for (a, b) in [(1, 2), (2, 1)] {
                for (sx, sy) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
                    offs.push((a * sx, b * sy));
                }
            }
        }
        offs.into_iter().map(|(dx, dy)| make_move(dx, dy)).collect()
    }
}

fn make_move(dx: i32, dy: i32) -> Move {
    // Cells whose closed square [x−½, x+½]×[y−½, y+½] meets the segment (0,0)→(dx,dy).
    let mut crossed = Vec::new();
    for x in dx.min(0)..=dx.max(0) {
        for y in dy.min(0)..=dy.max(0) {
            let (mut t0, mut t1) = (0.0f64, 1.0f64);
            for (d, c) in [(f64::from(dx), f64::from(x)), (f64::from(dy), f64::from(y))] {
                if d == 0.0 {
                    if c.abs() > 0.5 {
                        t0 = 2.0;
                    }
                } else {
                    let (u, v) = ((c - 0.5) / d, (c + 0.5) / d);
                    t0 = t0.max(u.min(v));
                    t1 = t1.min(u.max(v));
                }
            }
            if t0 <= t1 + 1e-12 {
                crossed.push((x, y));
            }
        }
    }
    let half = |v: i32| {
        if v % 2 == 0 {
            vec![v / 2]
        } else {
            vec![(v - v.signum()) / 2, (v + v.signum()) / 2]
        }
    };
    let mut mid = Vec::new();
    for x in half(dx) {
        for y in half(dy) {
            mid.push((x, y));
        }
    }
    Move {
        dx,
        dy,
        len: f64::from(dx * dx + dy * dy).sqrt(),
        crossed,
        mid,
    }
}

/// The progress callback stopped the search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stopped;

/// What a search reports besides the path.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SearchStats {
    pub expanded: usize,
    /// The grid cost of the path found.
    pub cost: f64,
}

/// The successors of cell `c` with their edge costs.
pub fn successors(g: &PlanGrid, moves: &[Move], c: usize, out: &mut Vec<(usize, f64)>) {
    out.clear();
    let (nx, ny) = (g.nx as i64, g.ny as i64);
    let (x, y) = ((c % g.nx) as i64, (c / g.nx) as i64);
    if x >= 2
        && y >= 2
        && x + 2 < nx
        && y + 2 < ny
        && g.cost.len() == g.nx * g.ny
        && g.blocked.len() == g.nx * g.ny
    {
        return interior_successors(g, moves, c, out);
    }
    let at = |dx: i32, dy: i32| -> Option<usize> {
        let (u, v) = (x + i64::from(dx), y + i64::from(dy));
        (u >= 0 && v >= 0 && u < nx && v < ny).then(|| (v * nx + u) as usize)
    };
    let cost = |k: usize| g.cost.get(k).map_or(f64::INFINITY, |&v| f64::from(v));
    let c0 = cost(c);
    'moves: for m in moves {
        let Some(t) = at(m.dx, m.dy) else { continue };
        for &(a, b) in &m.crossed {
            match at(a, b) {
                Some(k) if !g.blocked.get(k).copied().unwrap_or(true) => {}
                _ => continue 'moves,
            }
        }
        let mut cm = 0.0;
        for &(a, b) in &m.mid {
            cm += at(a, b).map_or(f64::INFINITY, cost);
        }
        cm /= m.mid.len() as f64;
        let w = (c0 + 4.0 * cm + cost(t)) / 6.0;
        out.push((t, m.len * g.h * w));
    }
}

/// [`successors`] of a cell at least two cells from every edge: every offset is in the grid.
#[inline]
fn interior_successors(g: &PlanGrid, moves: &[Move], c: usize, out: &mut Vec<(usize, f64)>) {
    let nx = g.nx as isize;
    let at = |dx: i32, dy: i32| (c as isize + dy as isize * nx + dx as isize) as usize;
    let (cost, blocked) = (&g.cost[..], &g.blocked[..]);
    let c0 = f64::from(cost[c]);
    let check = g.near_blocked.get(c).copied().unwrap_or(true);
    'moves: for m in moves {
        if check {
            for &(a, b) in &m.crossed {
                if blocked[at(a, b)] {
                    continue 'moves;
                }
            }
        }
        let t = at(m.dx, m.dy);
        let cm: f64 = m.mid.iter().map(|&(a, b)| f64::from(cost[at(a, b)])).sum();
        let w = (c0 + 4.0 * cm / m.mid.len() as f64 + f64::from(cost[t])) / 6.0;
        out.push((t, m.len * g.h * w));
    }
}

/// Lowest-cost path of free cells from `start` to `goal` (cell indices), or `None`.
/// `progress` is called now and then with the fraction of the grid expanded; returning
/// `false` stops the search (reported as `Err(Stopped)`).
pub fn astar(
    g: &PlanGrid,
    moves: &[Move],
    start: usize,
    goal: usize,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Option<(Vec<usize>, SearchStats)>, Stopped> {
    let ends = Ends::cells(g, start, goal);
    astar_within(g, moves, &ends, None, progress)
}

/// Where a search starts and ends: cells entered at a cost (from the true start, off the
/// grid's centres) and cells left at a cost (to the true goal), with the goal's position in
/// cell units for the heuristic.
#[derive(Clone, Debug, PartialEq)]
pub struct Ends {
    pub starts: Vec<(usize, f64)>,
    /// Sorted by cell.
    pub goals: Vec<(usize, f64)>,
    /// The true goal in cell units (cell `(i, j)` has its centre at `(i, j)`).
    pub goal_at: (f64, f64),
}

impl Ends {
    /// From cell `start` to cell `goal` at no extra cost.
    pub fn cells(g: &PlanGrid, start: usize, goal: usize) -> Ends {
        Ends {
            starts: vec![(start, 0.0)],
            goals: vec![(goal, 0.0)],
            goal_at: ((goal % g.nx.max(1)) as f64, (goal / g.nx.max(1)) as f64),
        }
    }
}

/// A* over the cells where `allowed` is true (all cells without it) between `ends`. The
/// heuristic, the distance to the true goal, is admissible and consistent because every move
/// and every end connection costs at least its length. The path runs from a start cell to a
/// goal cell; its cost includes both end connections.
pub fn astar_within(
    g: &PlanGrid,
    moves: &[Move],
    ends: &Ends,
    allowed: Option<&[bool]>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Option<(Vec<usize>, SearchStats)>, Stopped> {
    search_stack(g, moves, ends, allowed, None, progress)
}

/// Bands stacked in one grid (format §5.5, `layers`): band k's cell `(i, j)` is the grid's
/// cell `(i, k·rows + j)`, bands apart by blocked rows; `climbs[k]` marks the cells where the
/// drone may climb from band k to band k + 1 (or descend back), at the cost beside it.
#[derive(Clone, Debug, Default)]
pub struct Stack {
    pub rows: usize,
    pub climbs: Vec<(Vec<bool>, f64)>,
}

impl Stack {
    /// The climbs from cell `c` of the stacked grid `g`.
    fn successors(&self, g: &PlanGrid, c: usize, out: &mut Vec<(usize, f64)>) {
        let band = self.rows * g.nx;
        let (k, local) = (c / band.max(1), c % band.max(1));
        let open = |k: usize| {
            self.climbs
                .get(k)
                .filter(|(cells, _)| cells.get(local).copied().unwrap_or(false))
                .map(|e| e.1)
        };
        out.extend(open(k).map(|w| (c + band, w)));
        if let Some(w) = k.checked_sub(1).and_then(open) {
            out.push((c - band, w));
        }
    }
}

/// [`astar_within`] over a stack of bands (`None`: one band), the heuristic the distance in
/// the plane to the goal.
pub fn search_stack(
    g: &PlanGrid,
    moves: &[Move],
    ends: &Ends,
    allowed: Option<&[bool]>,
    stack: Option<&Stack>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Option<(Vec<usize>, SearchStats)>, Stopped> {
    let n = g.nx * g.ny;
    let (gx, gy) = ends.goal_at;
    let rows = stack.map_or(g.ny, |s| s.rows).max(1);
    let heur = |c: usize| {
        let (x, y) = ((c % g.nx) as f64, (c / g.nx % rows) as f64);
        g.h * ((x - gx).powi(2) + (y - gy).powi(2)).sqrt()
    };
    // Node n is the true goal, reached from the goal cells.
    let target = n;
    let mut dist = vec![f64::INFINITY; n + 1];
    let mut parent = vec![u32::MAX; n + 1];
    let mut closed = vec![false; n + 1];
    let mut heap = RadixHeap::default();
    let mut succ = Vec::with_capacity(16);
    let mut stats = SearchStats::default();
    for &(s, cost) in &ends.starts {
        if let Some(d) = dist.get_mut(s).filter(|_| s < n) {
            if cost < *d {
                *d = cost;
                heap.push((cost + heur(s)).to_bits(), s as u32);
            }
        }
    }
    let (goal_lo, goal_hi) = (
        ends.goals.first().map_or(usize::MAX, |e| e.0),
        ends.goals.last().map_or(0, |e| e.0),
    );
    while let Some(c) = heap.pop() {
        let c = c as usize;
        if std::mem::replace(&mut closed[c], true) {
            continue;
        }
        if c == target {
            stats.cost = dist[c];
            let mut path = Vec::new();
            let mut k = parent[c];
            while k != u32::MAX {
                path.push(k as usize);
                k = parent[k as usize];
            }
            path.reverse();
            return Ok(Some((path, stats)));
        }
        stats.expanded += 1;
        if stats.expanded % 65_536 == 0 && !progress(stats.expanded as f64 / n as f64) {
            return Err(Stopped);
        }
        let dc = dist[c];
        if (goal_lo..=goal_hi).contains(&c) {
            if let Ok(k) = ends.goals.binary_search_by(|e| e.0.cmp(&c)) {
                let d = dc + ends.goals[k].1;
                if d < dist[target] {
                    dist[target] = d;
                    parent[target] = c as u32;
                    heap.push(d.to_bits(), target as u32);
                }
            }
        }
        successors(g, moves, c, &mut succ);
        if let Some(s) = stack {
            s.successors(g, c, &mut succ);
        }
        for &(t, w) in &succ {
            if allowed.is_some_and(|a| !a.get(t).copied().unwrap_or(false)) {
                continue;
            }
            let d = dc + w;
            if d < dist[t] && !closed[t] {
                dist[t] = d;
                parent[t] = c as u32;
                heap.push((d + heur(t)).to_bits(), t as u32);
            }
        }
    }
    Ok(None)
}

/// A monotone priority queue of `u64` keys (Ahuja et al.'s radix heap): a key lands in the
/// bucket of the highest bit where it differs from the last key popped, so a push is O(1) and
/// each entry moves down at most 64 times. Keys here are the bits of non-negative `f64`
/// priorities, ordered like the numbers. The heuristic is consistent, so A* pops in
/// non-decreasing priority; a key a rounding error below the last one popped is raised to it.
struct RadixHeap {
    last: u64,
    buckets: [Vec<(u64, u32)>; 65],
}

impl Default for RadixHeap {
    fn default() -> Self {
        RadixHeap {
            last: 0,
            buckets: std::array::from_fn(|_| Vec::new()),
        }
    }
}

impl RadixHeap {
    #[inline]
    fn bucket(&self, key: u64) -> usize {
        (64 - (key ^ self.last).leading_zeros()) as usize
    }

    #[inline]
    fn push(&mut self, key: u64, value: u32) {
        let key = key.max(self.last);
        let b = self.bucket(key);
        if let Some(v) = self.buckets.get_mut(b) {
            v.push((key, value));
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<u32> {
        if self.buckets[0].is_empty() {
            let i = self.buckets.iter().position(|b| !b.is_empty())?;
            let moved = std::mem::take(&mut self.buckets[i]);
            self.last = moved.iter().map(|e| e.0).min()?;
            for &(k, v) in &moved {
                let b = self.bucket(k);
                if let Some(dst) = self.buckets.get_mut(b) {
                    dst.push((k, v));
                }
            }
            // Keep the allocation of the emptied bucket.
            let mut moved = moved;
            moved.clear();
            self.buckets[i] = moved;
        }
        self.buckets[0].pop().map(|e| e.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radix_heap_pops_in_priority_order() {
        let mut h = RadixHeap::default();
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let (mut popped, mut last) = (Vec::new(), 0.0f64);
        let mut pending: Vec<(f64, u32)> = Vec::new();
        for round in 0..200u32 {
            // Push keys at or above the last one popped (as A* does), then pop a few.
            for k in 0..(next() % 8) {
                let key = last + (next() % 1000) as f64 * 0.01;
                h.push(key.to_bits(), round * 8 + k as u32);
                pending.push((key, round * 8 + k as u32));
            }
            for _ in 0..(next() % 6) {
                let Some(v) = h.pop() else { break };
                let i = pending.iter().position(|e| e.1 == v).unwrap();
                let (key, _) = pending.swap_remove(i);
                assert!(pending.iter().all(|e| e.0 >= key), "{key} popped too early");
                assert!(key >= last);
                last = key;
                popped.push(v);
            }
        }
        while let Some(v) = h.pop() {
            let i = pending.iter().position(|e| e.1 == v).unwrap();
            let (key, _) = pending.swap_remove(i);
            assert!(key >= last && pending.iter().all(|e| e.0 >= key));
            last = key;
        }
        assert!(pending.is_empty() && !popped.is_empty());
    }

    #[test]
    fn keys_below_the_last_pop_are_raised_not_lost() {
        let mut h = RadixHeap::default();
        h.push(10.0f64.to_bits(), 1);
        assert_eq!(h.pop(), Some(1));
        h.push(9.999_999_999f64.to_bits(), 2);
        h.push(11.0f64.to_bits(), 3);
        assert_eq!((h.pop(), h.pop(), h.pop()), (Some(2), Some(3), None));
    }
}
