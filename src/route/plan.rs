//! `Field::plan_route`: grid A*, shortening, refinement, exact check.

use super::astar::{astar_within, Ends, Move, SearchStats, Stopped};
use super::check::{check, validate_limit_lambda, validate_positions};
use super::error::{NoRoute, RouteError};
use super::grid::PlanGrid;
use super::refine::{drop_vertices, refine, shorten, subdivide, Coster};
use super::segment::Limit;
use super::{CheckOptions, Plan, PlanOptions};
use crate::field::Field;
use crate::geo::Frame;
use glam::DVec2;

/// Cells along the longer side of the box when no resolution is given.
const DEFAULT_CELLS: f64 = 256.0;
/// Segment spacing of the first and the last refinement level, as divisions of the route.
const COARSEST_DIVISIONS: f64 = 12.0;
const FINEST_DIVISIONS: f64 = 96.0;
/// A refinement level ends when a sweep gains less than this fraction of the cost (coarser
/// levels only prepare the last one). The last level's 10⁻⁴ (it was 10⁻⁵) ends its sweeps a
/// quarter of the segment costs sooner; the benchmark routes cost within 4·10⁻⁵ of what the
/// longer sweeps reached (BENCHMARKS.md, "Cheap short plans").
const LEVEL_GAIN: f64 = 3e-4;
const FINAL_GAIN: f64 = 1e-4;

/// The grid of a plan: frame, corner, cell counts and size (validated options).
pub fn layout(
    field: &Field,
    from: DVec2,
    to: DVec2,
    o: &PlanOptions,
) -> Result<(Frame, DVec2, usize, usize, f64), RouteError> {
    let frame = Frame::at(field.mode(), 0.5 * (from + to));
    let (a, b) = (frame.to_local(from), frame.to_local(to));
    let d = (b - a).length();
    let size = (b - a).abs();
    let positive = |v: Option<f64>, name: &str| match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => Err(RouteError::BadOption(format!(
            "{name} must be a finite number > 0, found {}",
            crate::math::num(x)
        ))),
        _ => Ok(v),
    };
    let res = positive(o.resolution, "resolution")?;
    let margin = match o.margin {
        Some(m) if !(m >= 0.0 && m.is_finite()) => {
            return Err(RouteError::BadOption(format!(
                "margin must be a finite number ≥ 0, found {}",
                crate::math::num(m)
            )))
        }
        m => m,
    };
    let m0 = margin.unwrap_or(0.25 * d);
    let h = res.unwrap_or_else(|| (size.max_element() + 2.0 * m0).max(1e-9) / DEFAULT_CELLS);
    let m = margin.unwrap_or_else(|| m0.max(4.0 * h));
    let span = size + DVec2::splat(2.0 * m);
    let (fx, fy) = ((span.x / h).ceil().max(1.0), (span.y / h).ceil().max(1.0));
    if fx * fy > o.max_cells as f64 {
        return Err(RouteError::TooManyCells {
            cells: fx * fy,
            max: o.max_cells,
        });
    }
    let (nx, ny) = (fx as usize, fy as usize);
    let lo = a.min(b) - DVec2::splat(m) - 0.5 * (DVec2::new(fx, fy) * h - span);
    Ok((frame, lo, nx, ny, h))
}

/// Plans a route (inputs validated here).
pub fn plan(
    field: &Field,
    from: DVec2,
    to: DVec2,
    o: &mut PlanOptions,
) -> Result<Plan, RouteError> {
    validate_positions(field.mode(), &[from, to])?;
    validate_limit_lambda(o.limit, o.lambda)?;
    let lim = Limit::new(o.limit);
    for (p, start) in [(from, true), (to, false)] {
        let value = field.value_at(p);
        if value >= o.limit {
            let (value, limit) = (value, o.limit);
            return Err(RouteError::NoRoute(if start {
                NoRoute::StartRestricted { value, limit }
            } else {
                NoRoute::GoalRestricted { value, limit }
            }));
        }
    }
    let (frame, lo, nx, ny, h) = layout(field, from, to, o)?;
    let grid = PlanGrid::build(field, frame, lo, (nx, ny, h), lim.q_lim, o.lambda);
    let mut coster = Coster::new(field, frame, lim, o.lambda);
    // The true start and goal join the grid through exact, compliant segments to free cells
    // near them: every leg of the path is then compliant by construction.
    let (from_l, to_l) = (frame.to_local(from), frame.to_local(to));
    let starts = connections(&mut coster, &grid, from_l, true);
    let mut goals = connections(&mut coster, &grid, to_l, false);
    crate::math::sort_by_index(&mut goals);
    let enclosed = || {
        RouteError::NoRoute(NoRoute::Enclosed {
            cells: nx * ny,
            resolution: h,
        })
    };
    if starts.is_empty() || goals.is_empty() {
        return Err(enclosed());
    }
    let goal_at = (to_l - lo) / h - 0.5;
    let ends = Ends {
        starts,
        goals,
        goal_at: (goal_at.x, goal_at.y),
    };
    let mut keep_going = |f: f64| o.progress.as_mut().is_none_or(|p| p(f));
    let found = search(&grid, &o.moves.list(), &ends, &mut keep_going)
        .map_err(|_| RouteError::Cancelled)?;
    let Some((cells, stats)) = found else {
        return Err(enclosed());
    };
    let mut pts = corners(&grid, &cells, from_l, to_l);
    if o.refine {
        // Coarse to fine: shorten with shortcuts up to 1/12 of the route, refine at that
        // spacing, then halve the spacing and refine again down to 1/96 (at least a cell).
        let total: f64 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        let finest = (total / FINEST_DIVISIONS).max(h);
        let mut len = (total / COARSEST_DIVISIONS).max(finest);
        pts = shorten(&mut coster, &subdivide(&pts, len), len);
        loop {
            pts = subdivide(&pts, len);
            let gain = if len <= finest {
                FINAL_GAIN
            } else {
                LEVEL_GAIN
            };
            refine(&mut coster, &mut pts, (0.1 * len).max(0.5 * h), 40, gain);
            if len <= finest {
                break;
            }
            len = (0.5 * len).max(finest);
        }
        pts = drop_vertices(&mut coster, pts);
    }
    if !keep_going(1.0) {
        return Err(RouteError::Cancelled);
    }
    let positions: Vec<DVec2> = pts.iter().map(|&p| frame.to_input(p)).collect();
    let opts = CheckOptions {
        limit: o.limit,
        lambda: o.lambda,
        rel_tol: 1e-6,
    };
    let report = check(field, &positions, &opts);
    if !report.compliant {
        // Only under the union rule, whose sum of units can reach the limit between centres.
        return Err(RouteError::NoRoute(NoRoute::NotCompliant {
            max_value: report.max_value,
            limit: o.limit,
        }));
    }
    Ok(Plan {
        positions,
        report,
        cells: nx * ny,
        resolution: h,
        expanded: stats.expanded,
        grid_cost: stats.cost,
        evaluations: coster.evaluations,
        waits: Vec::new(),
    })
}

/// Grids of at least this many cells are searched coarse to fine.
const CORRIDOR_CELLS: usize = 1 << 16;
/// Cells per side of a coarse block, and the corridor's half-width in blocks.
const COARSE: usize = 4;
const CORRIDOR_HALF_WIDTH: usize = 6;

/// The lowest-cost path of free cells between `ends`. On large grids, the search first runs
/// on the grid of `COARSE × COARSE` blocks and then on the full grid within a corridor around
/// the coarse path; when either finds nothing, on the whole grid (so "no path" is exact).
pub fn search(
    grid: &PlanGrid,
    moves: &[Move],
    ends: &Ends,
    keep_going: &mut dyn FnMut(f64) -> bool,
) -> Result<Option<(Vec<usize>, SearchStats)>, Stopped> {
    if grid.nx * grid.ny >= CORRIDOR_CELLS {
        let mut coarse = grid.coarsen(COARSE);
        let block = |c: usize| (c / grid.nx / COARSE) * coarse.nx + (c % grid.nx) / COARSE;
        let blocks = |v: &[(usize, f64)]| {
            let mut b: Vec<(usize, f64)> = v.iter().map(|&(c, _)| (block(c), 0.0)).collect();
            crate::math::sort_by_index(&mut b);
            b.dedup_by_key(|e| e.0);
            b
        };
        let k = COARSE as f64;
        let coarse_ends = Ends {
            starts: blocks(&ends.starts),
            goals: blocks(&ends.goals),
            goal_at: (
                (ends.goal_at.0 + 0.5) / k - 0.5,
                (ends.goal_at.1 + 0.5) / k - 0.5,
            ),
        };
        for &(c, _) in coarse_ends.starts.iter().chain(&coarse_ends.goals) {
            if let Some(b) = coarse.blocked.get_mut(c) {
                *b = false;
            }
        }
        if let Some((path, first)) = astar_within(&coarse, moves, &coarse_ends, None, keep_going)? {
            let allowed = grid.corridor(&coarse, COARSE, &path, CORRIDOR_HALF_WIDTH);
            if let Some((cells, mut stats)) =
                astar_within(grid, moves, ends, Some(&allowed), keep_going)?
            {
                stats.expanded += first.expanded;
                return Ok(Some((cells, stats)));
            }
        }
    }
    astar_within(grid, moves, ends, None, keep_going)
}

/// Free cells within `REACH` cells of `p` (local) joined to it by a compliant segment, with the
/// segment's cost (`p` → centre for the start, centre → `p` for the goal).
fn connections(c: &mut Coster, grid: &PlanGrid, p: DVec2, start: bool) -> Vec<(usize, f64)> {
    const REACH: i64 = 2;
    let (i, j) = grid.cell_of(grid.frame.to_input(p));
    let mut out = Vec::new();
    for dj in -REACH..=REACH {
        for di in -REACH..=REACH {
            let (u, v) = (i as i64 + di, j as i64 + dj);
            if u < 0 || v < 0 || u >= grid.nx as i64 || v >= grid.ny as i64 {
                continue;
            }
            let (u, v) = (u as usize, v as usize);
            let cell = v * grid.nx + u;
            if grid.blocked.get(cell).copied().unwrap_or(true) {
                continue;
            }
            let centre = grid.frame.to_local(grid.centre(u, v));
            let cost = if start {
                c.seg(p, centre)
            } else {
                c.seg(centre, p)
            };
            if let Some(cost) = cost {
                out.push((cell, cost));
            }
        }
    }
    out
}

/// The path's first and last cell centres and its turning points between (local
/// coordinates), with the true start and goal at the ends.
fn corners(grid: &PlanGrid, cells: &[usize], from: DVec2, to: DVec2) -> Vec<DVec2> {
    let centre = |c: usize| grid.frame.to_local(grid.centre(c % grid.nx, c / grid.nx));
    let mut pts = vec![from];
    pts.extend(cells.first().map(|&c| centre(c)));
    for k in 1..cells.len().saturating_sub(1) {
        let (a, b, c) = (cells[k - 1] as i64, cells[k] as i64, cells[k + 1] as i64);
        if b - a != c - b {
            pts.push(centre(cells[k]));
        }
    }
    if cells.len() > 1 {
        pts.extend(cells.last().map(|&c| centre(c)));
    }
    pts.push(to);
    pts.dedup();
    pts
}
