//! `Field::plan_route`: grid A*, shortening, refinement, exact check.

use super::astar::astar;
use super::check::{check, validate_limit_lambda, validate_positions};
use super::error::{NoRoute, RouteError};
use super::grid::PlanGrid;
use super::refine::{drop_vertices, refine, shorten, subdivide, Coster};
use super::segment::{Limit, Scratch};
use super::{CheckOptions, Plan, PlanOptions};
use crate::field::Field;
use crate::geo::Frame;
use glam::DVec2;

/// Cells along the longer side of the box when no resolution is given.
const DEFAULT_CELLS: f64 = 256.0;

/// The grid of a plan: frame, corner, cell counts and size (validated options).
pub fn layout(
    field: &Field,
    from: DVec2,
    to: DVec2,
    o: &PlanOptions,
) -> Result<(Frame, DVec2, usize, usize, f64), RouteError> {
    let frame = Frame::at(field.mode, 0.5 * (from + to));
    let (a, b) = (frame.to_local(from), frame.to_local(to));
    let d = (b - a).length();
    let size = (b - a).abs();
    let positive = |v: Option<f64>, name: &str| match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => Err(RouteError::BadOption(format!(
            "{name} must be a finite number > 0, found {x}"
        ))),
        _ => Ok(v),
    };
    let res = positive(o.resolution, "resolution")?;
    let margin = match o.margin {
        Some(m) if !(m >= 0.0 && m.is_finite()) => {
            return Err(RouteError::BadOption(format!(
                "margin must be a finite number ≥ 0, found {m}"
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
    validate_positions(field.mode, &[from, to])?;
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
    let mut grid = PlanGrid::build(field, frame, lo, (nx, ny, h), lim.q_lim, o.lambda);
    let (s, g) = (grid.cell_of(from), grid.cell_of(to));
    let (s, g) = (s.1 * nx + s.0, g.1 * nx + g.0);
    for c in [s, g] {
        if let Some(b) = grid.blocked.get_mut(c) {
            *b = false;
        }
    }
    let mut keep_going = |f: f64| o.progress.as_mut().is_none_or(|p| p(f));
    let found =
        astar(&grid, &o.moves.list(), s, g, &mut keep_going).map_err(|_| RouteError::Cancelled)?;
    let Some((cells, stats)) = found else {
        return Err(RouteError::NoRoute(NoRoute::Enclosed {
            cells: nx * ny,
            resolution: h,
        }));
    };
    let mut coster = Coster {
        field,
        frame,
        lim,
        lambda: o.lambda,
        scratch: Scratch::default(),
        evaluations: 0,
    };
    let local = |p: DVec2| frame.to_local(p);
    let mut pts = corners(&grid, &cells, local(from), local(to));
    repair(&mut coster, &grid, &cells, &mut pts);
    if o.refine {
        pts = shorten(&mut coster, &pts);
        let total: f64 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        pts = subdivide(&pts, (total / 96.0).max(h));
        refine(&mut coster, &mut pts, 0.5 * h, 40);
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
    Ok(Plan {
        positions,
        report,
        cells: nx * ny,
        resolution: h,
        expanded: stats.expanded,
        grid_cost: stats.cost,
        evaluations: coster.evaluations,
    })
}

/// The path's turning points (local coordinates), with the true start and goal at the ends.
fn corners(grid: &PlanGrid, cells: &[usize], from: DVec2, to: DVec2) -> Vec<DVec2> {
    let centre = |c: usize| grid.frame.to_local(grid.centre(c % grid.nx, c / grid.nx));
    let mut pts = vec![from];
    for k in 1..cells.len().saturating_sub(1) {
        let (a, b, c) = (cells[k - 1] as i64, cells[k] as i64, cells[k + 1] as i64);
        if b - a != c - b {
            pts.push(centre(cells[k]));
        }
    }
    pts.push(to);
    pts
}

/// Replaces any non-compliant segment of `pts` by the cell centres of the path it stands for
/// (the start and goal cells are free whatever they hold, so their first and last legs may
/// need the centres).
fn repair(c: &mut Coster, grid: &PlanGrid, cells: &[usize], pts: &mut Vec<DVec2>) {
    let ok = pts.windows(2).all(|w| c.seg(w[0], w[1]).is_some());
    if ok {
        return;
    }
    let centre = |k: usize| grid.frame.to_local(grid.centre(k % grid.nx, k / grid.nx));
    let (from, to) = (pts[0], pts[pts.len() - 1]);
    let mut all = vec![from];
    all.extend(cells.iter().map(|&k| centre(k)));
    all.push(to);
    all.dedup();
    *pts = all;
}
