//! The field of a flight in epochs: between two instants where a unit near the search box
//! switches on or off, the field is constant, so one planning grid per epoch holds, for every
//! cell, whether it is free *then* and what it costs then. The epochs start at the departure and
//! end at a horizon; past a number of switches that shrinks as the grid grows (at most 1 024;
//! a grid allowing fewer than two is not planned in time),
//! neighbouring ones are merged and a merged
//! epoch counts every unit active at some instant of it (conservative, never optimistic).
//!
//! Only switches the drone can meet cut: the drone cannot be within a unit's reach before it
//! has flown there, so a switch before then cuts no epoch, and an epoch ending before then does
//! not count the unit. When they are merged, the first epochs are short (the drone is near the
//! start, where other flights leave and land) and the others share the switches evenly.
//!
//! Under the max rule the units that never change are filled once and each epoch's grid is
//! that grid combined with the grid of its own changing units (Ω is a maximum, the cell cost
//! `1 + λT(Ω)` grows with Ω, and a cell is blocked when either blocks it); under the union
//! rule each epoch's grid is built from all its units.

use super::grid::{self, PlanGrid};
use crate::altitude::Height;
use crate::field::Field;
use crate::geo::{Aabb, Frame};
use glam::DVec2;

/// Grid cells of all epochs together at most (each epoch holds one grid of 6 bytes a cell),
/// and the most epochs whatever the grid.
const EPOCH_CELLS: usize = 1 << 22;
const MAX_EPOCHS: usize = 1024;

/// The grids of a flight's epochs: epoch `k` runs from `starts[k]` to `starts[k + 1]` (the
/// last to `end`).
pub struct Epochs {
    pub starts: Vec<f64>,
    pub end: f64,
    pub grids: Vec<PlanGrid>,
}

impl Epochs {
    /// The epoch holding instant `t`; `None` before the departure or at the horizon and after.
    pub fn of(&self, t: f64) -> Option<usize> {
        if t.is_nan() || t >= self.end {
            return None;
        }
        self.starts.partition_point(|&s| s <= t).checked_sub(1)
    }

    /// [`Epochs::of`] for an instant `t` no earlier than the start of epoch `k`: the epochs
    /// from `k` on, in order (a move seldom spans more than one or two).
    pub fn of_from(&self, t: f64, k: usize) -> Option<usize> {
        if t.is_nan() || t >= self.end || !self.starts.get(k).is_some_and(|&s| s <= t) {
            return self.of(t);
        }
        let later = self.starts.get(k + 1..).unwrap_or(&[]);
        Some(k + later.iter().take_while(|&&s| s <= t).count())
    }

    /// The start of the run of epochs up to the one of `t` in which cell `c` is free (`t`
    /// itself when it is not free then).
    pub fn free_since(&self, c: usize, t: f64) -> f64 {
        let Some(mut k) = self.of(t).filter(|&k| self.free(c, k, k)) else {
            return t;
        };
        while k > 0 && self.free(c, k - 1, k - 1) {
            k -= 1;
        }
        self.starts.get(k).copied().unwrap_or(t)
    }

    /// Whether cell `c` is free in every epoch from `a` to `b` (inclusive).
    pub fn free(&self, c: usize, a: usize, b: usize) -> bool {
        (a..=b).all(|k| {
            self.grids
                .get(k)
                .is_some_and(|g| !g.blocked.get(c).copied().unwrap_or(true))
        })
    }
}

/// Where the grid lies, and what the flight is planned for.
pub struct Layout {
    pub frame: Frame,
    pub lo: DVec2,
    pub cells: (usize, usize, f64),
    pub q_lim: f64,
    pub lambda: f64,
    pub alt: Option<Height>,
    /// The departure point (local) and the ground speed.
    pub from: DVec2,
    pub speed: f64,
}

/// The epochs of `field` from `t0` to `end` over the grid of `l`; `None` for a grid too large
/// for two epochs.
#[inline(never)]
pub fn build(field: &Field, l: &Layout, t0: f64, end: f64) -> Option<Epochs> {
    let (nx, ny, h) = l.cells;
    let most = (EPOCH_CELLS / (nx * ny).max(1)).min(MAX_EPOCHS);
    if most < 2 {
        return None;
    }
    let area = search_box(l, nx, ny, h);
    let q = field.cutoff_q();
    let units = field.units();
    let changing = |u: usize| {
        units.get(u).is_some_and(|i| {
            (i.time.is_some() || i.expires.is_some())
                && i.active(None, l.alt)
                && field
                    .unit_parts(u)
                    .iter()
                    .any(|p| p.reach(q).intersects(area))
        })
    };
    let dynamic: Vec<usize> = (0..units.len()).filter(|&u| changing(u)).collect();
    // Each changing unit's switches over the flight, listed once for the cuts and the epochs.
    let switches: Vec<Vec<f64>> = dynamic
        .iter()
        .map(|&u| {
            units
                .get(u)
                .map_or_else(Vec::new, |i| i.changes_between(t0, end, SWITCHES))
        })
        .collect();
    // The drone is at a cell no earlier than `t0` plus the cell's distance from the departure
    // point over the speed (the search's moves join cell centres; the start lies within a cell
    // of its cell's centre): a unit matters only from when the drone can first be within its
    // reach, two cells spared. Before that its switches cut no epoch and it is on in none.
    let first: Vec<f64> = dynamic
        .iter()
        .map(|&u| first_met(field, l, u, t0))
        .collect();
    let mut cuts = Vec::new();
    for (s, &f) in switches.iter().zip(&first) {
        cuts.extend(s.iter().copied().filter(|&c| c > f && c > t0 && c < end));
    }
    crate::math::sort_f64(&mut cuts);
    cuts.dedup();
    let mut starts = vec![t0];
    if cuts.len() < most {
        starts.extend(cuts);
    } else {
        // The drone is near the start at first: the first epochs short (a cell's crossing,
        // doubling), the others splitting evenly the switches it can meet.
        let early = EARLY.min(most / 2);
        let n = cuts.len();
        let rest = most - early;
        let early = (0..early).map(|i| t0 + (1u64 << i) as f64 * h / l.speed);
        starts.extend(early.filter(|&t| t < end));
        starts.extend((1..rest).filter_map(|k| cuts.get(k * n / rest).copied()));
        crate::math::sort_f64(&mut starts);
        starts.dedup();
    }
    let max_rule = field.combine() == crate::Combine::Max;
    let fixed = |i: &crate::field::UnitInfo| {
        i.time.is_none() && i.expires.is_none() && i.active(None, l.alt)
    };
    let grid_of = |keep: &[bool]| {
        let f = field.filtered(keep).0;
        PlanGrid::build(&f, l.frame, l.lo, l.cells, l.q_lim, l.lambda)
    };
    let fixed_keep: Vec<bool> = units.iter().map(fixed).collect();
    let base = max_rule.then(|| grid_of(&fixed_keep));
    // The changing units of each epoch: active at its start, or switching inside it (active
    // at some instant of it).
    let mut on: Vec<Vec<usize>> = vec![Vec::new(); starts.len()];
    let mut ks = Vec::new();
    for ((&u, switches), &first) in dynamic.iter().zip(&switches).zip(&first) {
        let Some(i) = units.get(u) else { continue };
        let active = |t: f64| i.active(Some(t), l.alt);
        // Between its switches a unit's activity is constant: with all of them listed, asked
        // only from when it may be active to when it may be; with perhaps not all listed, at
        // every start, and each epoch's own switches listed anew.
        let listed = |a: f64, b: f64| switches.iter().any(|&c| c > a && c < b);
        let anew = |a: f64, b: f64| {
            i.changes_between(a, b, SWITCHES)
                .iter()
                .any(|&c| c > a && c < b)
        };
        let all = (f64::NEG_INFINITY, f64::INFINITY);
        match (
            switches.len() < SWITCHES,
            i.active_span(t0, switches, SWITCHES, l.alt),
        ) {
            (true, None) => ks.clear(),
            (true, Some(span)) => epochs_on((&starts, end), span, &active, &listed, &mut ks),
            (false, _) => epochs_on((&starts, end), all, &active, &anew, &mut ks),
        }
        for &k in &ks {
            let ends = starts.get(k + 1).copied().unwrap_or(end);
            if let Some(list) = on.get_mut(k).filter(|_| ends > first) {
                list.push(u);
            }
        }
    }
    let mut grids = Vec::with_capacity(starts.len());
    for units_on in &on {
        let grid = match &base {
            Some(base) if units_on.is_empty() => base.clone(),
            Some(base) => with_units(base, &field.of_units(units_on), l),
            None => {
                let mut keep = fixed_keep.clone();
                for &u in units_on {
                    if let Some(slot) = keep.get_mut(u) {
                        *slot = true;
                    }
                }
                grid_of(&keep)
            }
        };
        grids.push(grid);
    }
    Some(Epochs { starts, end, grids })
}

/// When the drone, leaving `l.from` at `t0`, can first be within the reach of unit `u`
/// (two cells spared).
#[inline(never)]
fn first_met(field: &Field, l: &Layout, u: usize, t0: f64) -> f64 {
    let q = field.cutoff_q();
    let near = field.unit_parts(u).iter().fold(f64::INFINITY, |d, p| {
        let b = p.reach(q);
        let (a, z) = (l.frame.to_local(b.min), l.frame.to_local(b.max));
        d.min((a - l.from).max(l.from - z).max(DVec2::ZERO).length())
    });
    t0 + (near - 2.0 * l.cells.2).max(0.0) / l.speed
}

/// Epochs of the start: the first as long as a cell's crossing, each next one twice as long.
const EARLY: usize = 6;

/// A unit's switches are listed up to this many from the departure.
const SWITCHES: usize = 4096;

/// The epochs (`starts`, the last up to `end`) in which a unit is active at the epoch's start
/// (`active`, asked only within `span`: from when to when it may be active, every switch
/// within it) or switches strictly inside it (`inside`), pushed to `out`.
#[inline(never)]
fn epochs_on(
    (starts, end): (&[f64], f64),
    (lo, hi): (f64, f64),
    active: &dyn Fn(f64) -> bool,
    inside: &dyn Fn(f64, f64) -> bool,
    out: &mut Vec<usize>,
) {
    out.clear();
    // Outside its span the unit is off and does not switch: only the epochs meeting the span.
    let first = starts.partition_point(|&s| s <= lo).saturating_sub(1);
    let last = starts.partition_point(|&s| s <= hi);
    for (k, &a) in starts.iter().enumerate().take(last).skip(first) {
        let b = starts.get(k + 1).copied().unwrap_or(end);
        if (a >= lo && a <= hi && active(a)) || inside(a, b) {
            out.push(k);
        }
    }
}

/// Cells kept round the reach of an epoch's units when its grid is built: the blocked mask
/// reaches half a cell past it and its dilation two cells more.
const WINDOW_MARGIN: f64 = 4.0;

/// The grid of the max of `base`'s field and `units` (a field of the epoch's units) under the
/// max rule: the larger cost, blocked where either is. `units` is gridded only over windows
/// holding its parts' reach at [`grid::cell_reach_q`] (and [`WINDOW_MARGIN`]): elsewhere it
/// adds nothing to the cost and blocks nothing. The window's cells are those of the whole
/// grid, their centres computed from the window's corner (equal to within rounding).
fn with_units(base: &PlanGrid, units: &Field, l: &Layout) -> PlanGrid {
    let q = grid::cell_reach_q(units, l.q_lim);
    let mut g = base.clone();
    for w in windows(units.parts().iter().map(|p| p.reach(q)), l) {
        add_window(&mut g, units, l, w);
    }
    g
}

/// Cells `i0..i1` by `j0..j1` of the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Window {
    i0: usize,
    i1: usize,
    j0: usize,
    j1: usize,
}

impl Window {
    fn cells(self) -> usize {
        (self.i1 - self.i0) * (self.j1 - self.j0)
    }

    fn union(self, o: Window) -> Window {
        Window {
            i0: self.i0.min(o.i0),
            i1: self.i1.max(o.i1),
            j0: self.j0.min(o.j0),
            j1: self.j1.max(o.j1),
        }
    }
}

/// Windows of grid `l` covering the cells of `reaches` (input coordinates) and
/// [`WINDOW_MARGIN`] round them: the parts of a flight in an epoch lie close together, the
/// flights apart, so a window is grown over another where the two together are no larger than
/// both apart, and the epoch's units are gridded only near them, not over the box of them all.
/// At most [`WINDOWS`] windows (past that, the last takes every further one).
fn windows(reaches: impl Iterator<Item = Aabb>, l: &Layout) -> Vec<Window> {
    let (nx, ny, h) = l.cells;
    // Cells (first..last) of the grid, clamped to it.
    let cells = |lo: f64, hi: f64, origin: f64, n: usize| {
        let first = ((lo - origin) / h - WINDOW_MARGIN).floor().max(0.0);
        let last = ((hi - origin) / h + WINDOW_MARGIN).ceil().min(n as f64);
        (first < last).then_some((first as usize, last as usize))
    };
    let mut out: Vec<Window> = Vec::new();
    for reach in reaches {
        let (a, b) = (l.frame.to_local(reach.min), l.frame.to_local(reach.max));
        let (Some((i0, i1)), Some((j0, j1))) = (
            cells(a.x.min(b.x), a.x.max(b.x), l.lo.x, nx),
            cells(a.y.min(b.y), a.y.max(b.y), l.lo.y, ny),
        ) else {
            continue;
        };
        let mut w = Window { i0, i1, j0, j1 };
        // Grown over every window it pays to join, and those the grown one then pays to join.
        while let Some(k) = out
            .iter()
            .position(|&o| o.union(w).cells() <= o.cells() + w.cells())
            .or((out.len() >= WINDOWS).then(|| out.len() - 1))
        {
            w = w.union(out.swap_remove(k));
        }
        out.push(w);
    }
    out
}

/// Windows of an epoch at most.
const WINDOWS: usize = 32;

/// `units` gridded over window `w` of `g` and added to it: the larger cost, blocked where
/// either is.
fn add_window(g: &mut PlanGrid, units: &Field, l: &Layout, w: Window) {
    let (nx, _, h) = l.cells;
    let corner = l.lo + DVec2::new(w.i0 as f64, w.j0 as f64) * h;
    let width = w.i1 - w.i0;
    let sub = PlanGrid::build(
        units,
        l.frame,
        corner,
        (width, w.j1 - w.j0, h),
        l.q_lim,
        l.lambda,
    );
    for (r, j) in (w.j0..w.j1).enumerate() {
        let own = r * width..(r + 1) * width;
        let (Some(cost), Some(blocked), Some(near)) = (
            sub.cost.get(own.clone()),
            sub.blocked.get(own.clone()),
            sub.near_blocked.get(own),
        ) else {
            continue;
        };
        let row = j * nx + w.i0..j * nx + w.i1;
        let (Some(x), Some(y), Some(z)) = (
            g.cost.get_mut(row.clone()),
            g.blocked.get_mut(row.clone()),
            g.near_blocked.get_mut(row),
        ) else {
            continue;
        };
        for (x, &c) in x.iter_mut().zip(cost) {
            *x = x.max(c);
        }
        for (y, &b) in y.iter_mut().zip(blocked) {
            *y |= b;
        }
        // Dilation distributes over the union of masks.
        for (z, &n) in z.iter_mut().zip(near) {
            *z |= n;
        }
    }
}

/// The search box of `l` in input coordinates.
fn search_box(l: &Layout, nx: usize, ny: usize, h: f64) -> Aabb {
    let far = l.lo + DVec2::new(nx as f64, ny as f64) * h;
    let corners = [
        l.lo,
        far,
        DVec2::new(l.lo.x, far.y),
        DVec2::new(far.x, l.lo.y),
    ];
    Aabb::of_points(corners.map(|p| l.frame.to_input(p)))
        .unwrap_or_else(|| Aabb::point(l.frame.to_input(l.lo)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::segment::Limit;
    use crate::{load_str, LoadOptions};

    /// Planar points at `(x, y)` with kernel `k` (repulsion `k²·I`).
    fn points(p: &[(f64, f64, f64)]) -> Field {
        let features: Vec<String> = p
            .iter()
            .map(|&(x, y, k)| {
                format!(
                    r#"{{"type": "Feature", "geometry": {{"type": "Point", "coordinates": [{x}, {y}],
                    "repulsion": [[{r}, 0], [0, {r}]]}}}}"#,
                    r = k * k
                )
            })
            .collect();
        let doc = format!(
            r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
            features.join(",")
        );
        load_str(&doc, &LoadOptions::planar()).unwrap()
    }

    /// An epoch's units gridded over their windows and added to the fixed units' grid give the
    /// grid of all of them together: the same blocked cells and the same cells near one, the
    /// costs equal to within the rounding of the window's cell centres; with the window at the
    /// grid's edge, with units outside the grid, and with a limit below the field's cut-off
    /// (the blocked cells then reach past the parts' reach into the window's margin).
    #[test]
    fn an_epochs_units_gridded_in_their_window_match_the_whole_grid() {
        let fixed = [(20.0, 30.0, 6.0), (140.0, 90.0, 10.0), (75.0, 60.0, 3.0)];
        // Two units close together (one window), three apart (three), one outside the grid,
        // and more units apart than an epoch has windows (the last window takes the rest).
        let scattered: Vec<(f64, f64, f64)> = (0..48)
            .map(|k| {
                (
                    f64::from(k % 8) * 20.0 + 5.0,
                    f64::from(k / 8) * 16.0 + 6.0,
                    0.5,
                )
            })
            .collect();
        let epoch_sets: [&[(f64, f64, f64)]; 4] = [
            &[(60.0, 20.0, 4.0), (66.0, 25.0, 2.0)],
            &[(1.0, 99.0, 5.0), (158.0, 2.0, 3.0), (90.0, 64.0, 8.0)],
            &[(400.0, 400.0, 3.0)],
            &scattered,
        ];
        let (nx, ny, h) = (320usize, 200usize, 0.5);
        let frame = Frame::at(crate::CoordMode::Planar, DVec2::ZERO);
        for limit in [0.5, 1e-13] {
            let l = Layout {
                frame,
                lo: DVec2::ZERO,
                cells: (nx, ny, h),
                q_lim: Limit::new(limit).q_lim,
                lambda: 1.0,
                alt: None,
                from: DVec2::ZERO,
                speed: 1.0,
            };
            let grid = |f: &Field| PlanGrid::build(f, frame, l.lo, l.cells, l.q_lim, l.lambda);
            let base = grid(&points(&fixed));
            for (k, set) in epoch_sets.into_iter().enumerate() {
                let all: Vec<_> = fixed.iter().chain(set).copied().collect();
                let whole = grid(&points(&all));
                let units = points(set);
                let q = grid::cell_reach_q(&units, l.q_lim);
                let count = windows(units.parts().iter().map(|p| p.reach(q)), &l).len();
                assert_eq!(count, [1, 3, 0, WINDOWS][k], "windows of set {k}");
                let windowed = with_units(&base, &units, &l);
                assert_eq!(windowed.blocked, whole.blocked, "limit {limit}");
                assert_eq!(windowed.near_blocked, whole.near_blocked, "limit {limit}");
                for (a, b) in windowed.cost.iter().zip(&whole.cost) {
                    assert!(a == b || (a - b).abs() <= 1e-5 * b, "cost {a} against {b}");
                }
                assert!(whole.blocked.contains(&true));
                assert!(windowed.cost != base.cost || set[0].0 > 300.0);
            }
        }
    }
}
