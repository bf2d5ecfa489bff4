//! Space-time A* over the epochs' grids, after Safe Interval Path Planning (Phillips &
//! Likhachev 2011). A state is a cell and the epoch the drone reaches it in: inside an epoch
//! the field is constant, so a cell's safe intervals are runs of epochs where it is free. From
//! a state the drone leaves at once or — when waiting is allowed — hovers until the start of a
//! later epoch (no longer than the longest wait, the cell free all along), then makes one of
//! the grid moves. A move must be allowed (every cell it crosses free) in each epoch it spans;
//! it costs what the grid of its departure epoch says, plus the hover's cost per second. The
//! heuristic is the distance to the goal (every cost per unit length is at least 1).
//!
//! Per state the lowest cost is kept (the earliest arrival among equals): a later, costlier
//! arrival in the same epoch is dropped, as SIPP keeps the earliest arrival per interval.

use super::astar::{successors, Move, Stopped};
use super::epochs::Epochs;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The drone's ground speed and how it may hover.
#[derive(Clone, Copy, Debug)]
pub struct Motion {
    pub speed: f64,
    /// The longest hover, seconds (0: never).
    pub wait_max: f64,
    pub wait_cost: f64,
}

/// One cell of a space-time path: when the drone reaches it and when it leaves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub cell: usize,
    pub arrive: f64,
    pub leave: f64,
}

struct Node {
    g: f64,
    arrive: f64,
    /// The state before, and when the drone left it.
    parent: Option<(u64, f64)>,
    closed: bool,
}

struct Open {
    f: f64,
    key: u64,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    /// Reversed: the heap pops the lowest `f`.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(o.key.cmp(&self.key))
    }
}

/// Expansions at most, per cell of the grid.
const EXPANSIONS_PER_CELL: usize = 8;

/// The lowest-cost space-time path from cell `start` (reached at `t`) to cell `goal`, its
/// cost and the states expanded; `None` when there is none within the horizon.
#[inline(never)]
pub fn search(
    ep: &Epochs,
    moves: &[Move],
    (start, t): (usize, f64),
    goal: usize,
    m: Motion,
    keep_going: &mut dyn FnMut(f64) -> bool,
) -> Result<Option<(Vec<Step>, f64, usize)>, Stopped> {
    let Some(g0) = ep.grids.first() else {
        return Ok(None);
    };
    let (nx, h) = (g0.nx, g0.h);
    let epochs = ep.grids.len() as u64;
    let xy = |c: usize| ((c % nx) as f64, (c / nx) as f64);
    let (gx, gy) = xy(goal);
    let heuristic = |c: usize| {
        let (x, y) = xy(c);
        ((x - gx) * (x - gx) + (y - gy) * (y - gy)).sqrt() * h
    };
    let Some(k0) = ep.of(t).filter(|&k| ep.free(start, k, k)) else {
        return Ok(None);
    };
    let mut nodes = Nodes {
        slot: vec![u32::MAX; g0.nx * g0.ny * ep.grids.len()],
        list: Vec::new(),
    };
    let mut open = BinaryHeap::new();
    let key0 = start as u64 * epochs + k0 as u64;
    nodes.insert(
        key0,
        Node {
            g: 0.0,
            arrive: t,
            parent: None,
            closed: false,
        },
    );
    open.push(Open {
        f: heuristic(start),
        key: key0,
    });
    let cap = EXPANSIONS_PER_CELL * g0.nx * g0.ny;
    // Per move offset (within `reach` cells either way): the move and its length in cells,
    // as the offset between the cells gives them.
    let reach = moves
        .iter()
        .map(|v| v.dx.unsigned_abs().max(v.dy.unsigned_abs()) as usize)
        .max()
        .unwrap_or(0);
    let side = 2 * reach + 1;
    let mut by_offset: Vec<Option<(&Move, f64)>> = vec![None; side * side];
    for v in moves {
        let (dx, dy) = (f64::from(v.dx), f64::from(v.dy));
        let at = (v.dy as isize + reach as isize) as usize * side
            + (v.dx as isize + reach as isize) as usize;
        if let Some(slot) = by_offset.get_mut(at) {
            slot.get_or_insert((v, (dx * dx + dy * dy).sqrt()));
        }
    }
    let r = reach as i64;
    let offset = |dx: i64, dy: i64| {
        (dx.abs() <= r && dy.abs() <= r).then(|| ((dy + r) * side as i64 + dx + r) as usize)
    };
    let cell_xy = |c: usize| ((c % nx) as i64, (c / nx) as i64);
    let (mut expanded, mut out, mut leaves) = (0usize, Vec::new(), Vec::new());
    while let Some(Open { key, .. }) = open.pop() {
        let Some(node) = nodes.get_mut(&key).filter(|n| !n.closed) else {
            continue;
        };
        node.closed = true;
        let (g, arrive) = (node.g, node.arrive);
        let (c, k) = ((key / epochs) as usize, (key % epochs) as usize);
        if c == goal {
            return Ok(Some((path(&nodes, key, epochs), g, expanded)));
        }
        expanded += 1;
        if expanded % 4096 == 0 && !keep_going((expanded as f64 / cap as f64).min(1.0)) {
            return Err(Stopped);
        }
        if expanded > cap {
            return Ok(None);
        }
        departures(ep, (c, k, arrive), m, &mut leaves);
        for &(leave, kd) in &leaves {
            let Some(grid) = ep.grids.get(kd) else {
                continue;
            };
            successors(grid, moves, c, &mut out);
            let (x0, y0) = cell_xy(c);
            for &(to, cost) in &out {
                let (x1, y1) = cell_xy(to);
                let (dx, dy) = (x1 - x0, y1 - y0);
                let (mv, cells) = match offset(dx, dy).and_then(|i| by_offset.get(i).copied()) {
                    Some(Some((v, cells))) => (Some(v), cells),
                    _ => (None, ((dx * dx + dy * dy) as f64).sqrt()),
                };
                let reach = leave + cells * h / m.speed;
                let Some(ka) = ep.of_from(reach, kd) else {
                    continue;
                };
                let spans = ka == kd
                    || mv.is_some_and(|v| {
                        v.crossed.iter().all(|&(a, b)| {
                            let cell = (y0 + i64::from(b)) * nx as i64 + x0 + i64::from(a);
                            ep.free(cell as usize, kd + 1, ka)
                        })
                    });
                if !spans {
                    continue;
                }
                let g1 = g + cost + m.wait_cost * (leave - arrive);
                let key1 = to as u64 * epochs + ka as u64;
                if nodes.get(&key1).is_some_and(|n| n.closed || n.g <= g1) {
                    continue;
                }
                let parent = Some((key, leave));
                nodes.insert(
                    key1,
                    Node {
                        g: g1,
                        arrive: reach,
                        parent,
                        closed: false,
                    },
                );
                open.push(Open {
                    f: g1 + heuristic(to),
                    key: key1,
                });
            }
        }
    }
    Ok(None)
}

/// When the drone may leave cell `c` reached at `arrive` in epoch `k`, with the epoch of each
/// departure: at once, or at the start of a later epoch within the longest wait while the cell
/// stays free.
fn departures(
    ep: &Epochs,
    (c, k, arrive): (usize, usize, f64),
    m: Motion,
    out: &mut Vec<(f64, usize)>,
) {
    out.clear();
    out.push((arrive, k));
    for j in k + 1..ep.starts.len() {
        let Some(&s) = ep.starts.get(j) else { break };
        if s - arrive > m.wait_max || !ep.free(c, j, j) {
            break;
        }
        out.push((s, j));
    }
}

/// The states reached: an index per state into a list of nodes.
struct Nodes {
    slot: Vec<u32>,
    list: Vec<Node>,
}

impl Nodes {
    fn get(&self, key: &u64) -> Option<&Node> {
        let i = *self.slot.get(*key as usize)?;
        self.list.get(i as usize)
    }

    fn get_mut(&mut self, key: &u64) -> Option<&mut Node> {
        let i = *self.slot.get(*key as usize)?;
        self.list.get_mut(i as usize)
    }

    fn insert(&mut self, key: u64, node: Node) {
        let Some(slot) = self.slot.get_mut(key as usize) else {
            return;
        };
        match self.list.get_mut(*slot as usize) {
            Some(n) => *n = node,
            None => {
                *slot = self.list.len() as u32;
                self.list.push(node);
            }
        }
    }
}

/// The steps from the start to the state `key`.
fn path(nodes: &Nodes, mut key: u64, epochs: u64) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut leave = nodes.get(&key).map_or(0.0, |n| n.arrive);
    while let Some(n) = nodes.get(&key) {
        steps.push(Step {
            cell: (key / epochs) as usize,
            arrive: n.arrive,
            leave,
        });
        let Some((p, l)) = n.parent else { break };
        key = p;
        leave = l;
    }
    steps.reverse();
    steps
}
