//! Space-time plans (format §5.5): the flight planned against where each unit is when the drone
//! gets there — behind an agent that has left, hovering where `wait` allows — by the space-time
//! search of `sipp.rs` over the grids of `epochs.rs`, shortened where the flown check stays
//! compliant, and compared with the conservative plan (`timed.rs`): the cheaper of the two is
//! returned, so a space-time plan is never worse than the conservative one.
//!
//! A flight with hovers is flown leg by leg: the first leg leaves at the departure, each later
//! one when its hover ends; every leg has the flown check. A hover point is the centre of a cell
//! the search kept free in every epoch of the hover, and the shortening never moves it: free
//! cells are conservative (`grid.rs`) and an epoch's grid counts every unit active at some
//! instant of it, so Ω stays below the limit there all the hover long.
//!
//! Among filed flights (format §8.4) the flight is also checked as it will be filed: cut into
//! the track `fileFlight` would make with the plan's repulsion, it must have no conflict with
//! any flight in the field by `conflicts()`' own pair test, both ways (`clear_if_filed`). The
//! shortening runs with the flown check alone and its result is checked filed; only when that
//! fails is it run again with every trial checked. The conservative plan is checked when it is
//! the one returned; when neither passes there is no route, naming a flight.

use super::check::{
    add_report, check_timed_with, validate_limit_lambda, validate_positions, FlownMemo,
};
use super::conflicts::Held;
use super::epochs::{self, Layout};
use super::error::RouteError;
use super::segment::{seg_length, Limit};
use super::sipp::{self, Motion, Step};
use super::{CheckOptions, FileRequest, Plan, PlanOptions, RouteReport, Timing, When};
use crate::altitude::Height;
use crate::field::{Field, Metric};
use glam::DVec2;

/// How a space-time plan may hover: `max` seconds at most per hover, `cost_per_second` added to
/// the cost for each second hovered.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wait {
    pub max: f64,
    pub cost_per_second: f64,
}

/// A space-time plan's terms: how it may hover, and the repulsion the flight will be filed with
/// (`None`: the load's `defaultRepulsion`, as [`Field::file_flight`] takes it), so that filed
/// it keeps clear of the flights filed before it both ways (format §5.5).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpaceTime {
    pub wait: Wait,
    pub repulsion: Option<Metric>,
}

impl From<Wait> for SpaceTime {
    fn from(wait: Wait) -> Self {
        SpaceTime {
            wait,
            repulsion: None,
        }
    }
}

/// A hover of a plan: at vertex `vertex`, for `seconds`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Hover {
    pub vertex: usize,
    pub seconds: f64,
}

/// A flight: its waypoints (input coordinates), per hover vertex when the drone leaves it, and
/// per hover since when its cell has been free.
#[derive(Clone)]
struct Flight {
    positions: Vec<DVec2>,
    leaves: Vec<(usize, f64)>,
    free_from: Vec<f64>,
}

/// Shortening passes over the waypoints at most.
const PASSES: usize = 4;

impl Field {
    /// A space-time plan of a flight at `timing` (see the module notes); `st`: how it may
    /// hover (`max` 0: never) and how it will be filed. The plan's report is the flight's flown
    /// check (unit indices are this field's) and its `waits` the hovers. Filed as `st` says, the
    /// plan has no conflict at the plan's limit with a flight filed in this field (either way,
    /// as [`Field::conflicts`] counts them): a plan that would is not returned, and when every
    /// plan found would, the error names a flight it would conflict with.
    #[inline(never)]
    pub fn plan_route_space_time(
        &self,
        from: DVec2,
        to: DVec2,
        opts: &mut PlanOptions,
        timing: Timing,
        alt: Option<Height>,
        st: SpaceTime,
    ) -> Result<Plan, RouteError> {
        validate_positions(self.mode(), &[from, to])?;
        validate_limit_lambda(opts.limit, opts.lambda)?;
        super::validate_when(When::Flown(timing), alt)?;
        let wait = st.wait;
        validate_wait(wait)?;
        let held = self.held_flights(opts.limit);
        let filing = FileRequest {
            timing,
            metric: st.repulsion,
        };
        let limit = opts.limit;
        let conservative = self.plan_route_timed(from, to, opts, When::Flown(timing), alt);
        let spaced = self.space_time(from, to, opts, timing, alt, (wait, &filing, &held))?;
        let total = |p: &Plan| p.report.cost + wait.cost_per_second * hovered(p);
        // The space-time plan is checked filed already; the conservative one when it is taken.
        let filed = |c: Plan| {
            self.clear_if_filed((&c.positions, &c.waits), &filing, &held, limit)?;
            Ok(c)
        };
        match (conservative, spaced) {
            (Ok(c), Some(s)) if total(&s) < total(&c) => Ok(s),
            (Ok(c), Some(s)) => Ok(filed(c).unwrap_or(s)),
            (Ok(c), None) => filed(c),
            (Err(_), Some(s)) => Ok(s),
            (Err(e), None) => Err(e),
        }
    }

    /// The plan `r` asks for: in space and time when it says so, otherwise
    /// [`Field::plan_route_timed`].
    pub fn plan_request(
        &self,
        from: DVec2,
        to: DVec2,
        r: &mut super::PlanRequest,
    ) -> Result<Plan, RouteError> {
        match (r.space_time, r.when) {
            (Some(st), When::Flown(t)) => {
                self.plan_route_space_time(from, to, &mut r.options, t, r.altitude, st)
            }
            _ => self.plan_route_timed(from, to, &mut r.options, r.when, r.altitude),
        }
    }

    /// The space-time plan, `None` when the search finds none within its horizon, or the
    /// flight is not compliant flown, or filed as `filing` says it would conflict with one of
    /// the flights `held`.
    #[inline(never)]
    fn space_time(
        &self,
        from: DVec2,
        to: DVec2,
        opts: &mut PlanOptions,
        timing: Timing,
        alt: Option<Height>,
        (wait, filing, held): (Wait, &FileRequest, &[Held]),
    ) -> Result<Option<Plan>, RouteError> {
        let (frame, lo, nx, ny, h) = super::plan::layout(self, from, to, opts)?;
        let layout = Layout {
            frame,
            lo,
            cells: (nx, ny, h),
            q_lim: Limit::new(opts.limit).q_lim,
            lambda: opts.lambda,
            alt,
            from: frame.to_local(from),
            speed: timing.speed,
        };
        // Long enough to fly twice round the box and hover once.
        let end = timing.departure + 2.0 * (nx + ny) as f64 * h / timing.speed + wait.max;
        if !end.is_finite() {
            return Ok(None);
        }
        let Some(ep) = epochs::build(self, &layout, timing.departure, end) else {
            return Ok(None);
        };
        let Some(grid) = ep.grids.first() else {
            return Ok(None);
        };
        let cell = |p: DVec2| {
            let (i, j) = grid.cell_of(p);
            (j * nx + i, seg_length(self, p, grid.centre(i, j)))
        };
        let ((start, d0), (goal, _)) = (cell(from), cell(to));
        let motion = Motion {
            speed: timing.speed,
            wait_max: wait.max,
            wait_cost: wait.cost_per_second,
        };
        let mut keep_going = |f: f64| opts.progress.as_mut().is_none_or(|p| p(f));
        let found = sipp::search(
            &ep,
            &opts.moves.list(),
            (start, timing.departure + d0 / timing.speed),
            goal,
            motion,
            &mut keep_going,
        )
        .map_err(|_| RouteError::Cancelled)?;
        let Some((steps, grid_cost, expanded)) = found else {
            return Ok(None);
        };
        let centre = |c: usize| grid.centre(c % nx, c / nx);
        let found = waypoints(&steps, (from, to), centre, |c, t| ep.free_since(c, t));
        let check = CheckOptions {
            limit: opts.limit,
            lambda: opts.lambda,
            ..CheckOptions::default()
        };
        // The shortening's trials share their first segments (and the flight checked filed
        // was flown before): each segment flown once.
        let memo = std::cell::RefCell::new(FlownMemo::default());
        let fly = |f: &Flight| fly(self, f, (&check, timing, alt), wait, &mut memo.borrow_mut());
        // Compliant flown, and (`filed`) filed it would conflict with no flight filed before it.
        let limit = opts.limit;
        let accepted = |f: &Flight, filed: bool| {
            fly(f).filter(|(r, h)| {
                r.compliant
                    && (!filed
                        || self
                            .clear_if_filed((&f.positions, h), filing, held, limit)
                            .is_ok())
            })
        };
        let score = |f: &Flight, filed: bool| {
            let (r, hovers) = accepted(f, filed)?;
            Some(r.cost + wait.cost_per_second * hovers.iter().map(|h| h.seconds).sum::<f64>())
        };
        // Shortened with the flown check alone, then checked filed: only when that fails is
        // the shortening run again with every trial checked filed (the check is the costly part,
        // and seldom fails).
        let (mut flight, mut evaluations) = shorten(found.clone(), &|f| score(f, false));
        let mut result = accepted(&flight, true);
        if result.is_none() {
            let (again, more) = shorten(found, &|f| score(f, true));
            (flight, evaluations) = (again, evaluations + more);
            result = accepted(&flight, true);
        }
        let Some((report, waits)) = result else {
            return Ok(None);
        };
        Ok(Some(Plan {
            positions: flight.positions,
            report,
            cells: nx * ny,
            resolution: h,
            expanded,
            grid_cost,
            evaluations,
            waits,
        }))
    }
}

/// Seconds hovered in all.
fn hovered(p: &Plan) -> f64 {
    p.waits.iter().map(|w| w.seconds).sum()
}

/// `max` finite and ≥ 0, `cost_per_second` finite and ≥ 0.
pub fn validate_wait(w: Wait) -> Result<(), RouteError> {
    for (v, name) in [
        (w.max, "wait.max"),
        (w.cost_per_second, "wait.costPerSecond"),
    ] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(RouteError::BadOption(format!(
                "{name} must be a finite number ≥ 0, found {}",
                crate::math::num(v)
            )));
        }
    }
    Ok(())
}

/// The start, the centres where the path turns or hovers, and the goal.
/// `free_since(cell, t)`: since when the cell has been free without a break up to `t`.
fn waypoints(
    steps: &[Step],
    (from, to): (DVec2, DVec2),
    centre: impl Fn(usize) -> DVec2,
    free_since: impl Fn(usize, f64) -> f64,
) -> Flight {
    let mut f = Flight {
        positions: vec![from],
        leaves: Vec::new(),
        free_from: Vec::new(),
    };
    for (k, s) in steps.iter().enumerate() {
        let hover = s.leave > s.arrive;
        let (prev, next) = (
            k.checked_sub(1).and_then(|i| steps.get(i)),
            steps.get(k + 1),
        );
        let straight = match (prev, next) {
            (Some(p), Some(n)) => s.cell as i64 - p.cell as i64 == n.cell as i64 - s.cell as i64,
            _ => false,
        };
        if hover || !straight {
            let p = centre(s.cell);
            if f.positions.last() != Some(&p) {
                f.positions.push(p);
            }
            if hover {
                f.leaves.push((f.positions.len() - 1, s.leave));
                f.free_from.push(free_since(s.cell, s.arrive));
            }
        }
    }
    if f.positions.last() != Some(&to) || f.positions.len() < 2 {
        f.positions.push(to);
    }
    f
}

/// Drops waypoints (hovers and the ends stay) while the flight stays compliant and gets
/// cheaper; `score` is a flight's total cost (`None`: not compliant). Returns it with the
/// number of flights checked.
///
/// The search's path turns at every few cells, and most of its waypoints go: a run of them is
/// dropped at once, twice as long after each run dropped and half as long after each refused,
/// so that a route straightened over `n` waypoints takes about `log₂ n` checks instead of `n`
/// (each check flies the rest of the flight, which starts earlier).
#[inline(never)]
fn shorten(mut f: Flight, score: &dyn Fn(&Flight) -> Option<f64>) -> (Flight, usize) {
    let mut checks = 1;
    let Some(mut best) = score(&f) else {
        return (f, checks);
    };
    for _ in 0..PASSES {
        let mut changed = false;
        let (mut i, mut run) = (1, 1);
        while i + 1 < f.positions.len() {
            // The waypoints from `i` that may go: up to the next hover or the end.
            let free = (i..f.positions.len() - 1)
                .take_while(|&v| !f.leaves.iter().any(|&(h, _)| h == v))
                .count();
            if free == 0 {
                (i, run) = (i + 1, 1);
                continue;
            }
            let n = run.min(free);
            let trial = dropped(&f, i, n);
            checks += 1;
            match score(&trial) {
                Some(c) if c < best => {
                    (f, best, changed) = (trial, c, true);
                    run = 2 * n;
                }
                _ if n > 1 => run = n / 2,
                _ => i += 1,
            }
        }
        if !changed {
            break;
        }
    }
    (f, checks)
}

/// `f` without the `n` waypoints from `i` (not hovers).
fn dropped(f: &Flight, i: usize, n: usize) -> Flight {
    let mut positions = f.positions.clone();
    positions.drain(i..(i + n).min(positions.len()));
    let leaves = f
        .leaves
        .iter()
        .map(|&(v, t)| (if v > i { v - n } else { v }, t))
        .collect();
    Flight {
        positions,
        leaves,
        free_from: f.free_from.clone(),
    }
}

/// The flown check of `f`, leg by leg (segments flown before looked up in `memo`), and its
/// hovers; `None` when a hover would be negative or longer than the longest wait. A flight
/// that reaches the limit is measured up to the segment where it first does (not compliant).
#[inline(never)]
fn fly(
    field: &Field,
    f: &Flight,
    (o, timing, alt): (&CheckOptions, Timing, Option<Height>),
    wait: Wait,
    memo: &mut FlownMemo,
) -> Option<(RouteReport, Vec<Hover>)> {
    let mut total = RouteReport::default();
    let mut hovers = Vec::new();
    let (mut first, mut departure) = (0usize, timing.departure);
    let ends = f
        .leaves
        .iter()
        .copied()
        .chain([(f.positions.len() - 1, f64::NAN)]);
    for (last, leave) in ends {
        let leg = f.positions.get(first..=last)?;
        let length: f64 = leg.windows(2).map(|w| seg_length(field, w[0], w[1])).sum();
        if leg.len() >= 2 {
            let when = When::Flown(Timing {
                departure,
                ..timing
            });
            // Every caller discards a flight that is not compliant: its check ends where it
            // first reaches the limit.
            let r = check_timed_with(field, leg, o, when, alt, (memo, true));
            add_report(&mut total, &r, &|s| s + first);
            if !r.compliant {
                break;
            }
        }
        if leave.is_nan() {
            break;
        }
        let arrive = departure + length / timing.speed;
        let seconds = leave - arrive;
        if !(seconds >= -1e-9 && seconds <= wait.max + 1e-9) {
            return None;
        }
        // Reached earlier than the search planned, the hover must still start where its cell
        // is free.
        if f.free_from.get(hovers.len()).is_none_or(|&t| arrive < t) {
            return None;
        }
        hovers.push(Hover {
            vertex: last,
            seconds: seconds.max(0.0),
        });
        (first, departure) = (last, leave);
    }
    total.cost = super::check::cost_of(total.length, total.risk, o.lambda);
    total.compliant = total.max_value < o.limit;
    Some((total, hovers))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flight(positions: Vec<DVec2>, leaves: Vec<(usize, f64)>) -> Flight {
        let free_from = vec![0.0; leaves.len()];
        Flight {
            positions,
            leaves,
            free_from,
        }
    }

    fn length(f: &Flight) -> f64 {
        f.positions.windows(2).map(|w| (w[1] - w[0]).length()).sum()
    }

    /// A staircase of `n` steps from (0, 0) to (n, n), as the search's path turns.
    fn staircase(n: usize) -> Vec<DVec2> {
        (0..=2 * n)
            .map(|k| DVec2::new(k.div_ceil(2) as f64, (k / 2) as f64))
            .collect()
    }

    /// A straightened staircase loses every waypoint in about `2 log₂ n` checks, not `n`; a
    /// shortcut that is never compliant keeps the waypoint it would cut; a hover stays.
    #[test]
    fn shortening_drops_runs_of_waypoints_and_keeps_what_it_must() {
        let checks = std::cell::Cell::new(0);
        let score = |f: &Flight| {
            checks.set(checks.get() + 1);
            Some(length(f))
        };
        let (f, n) = shorten(flight(staircase(32), Vec::new()), &score);
        assert_eq!(f.positions, vec![DVec2::ZERO, DVec2::splat(32.0)]);
        assert_eq!(n, checks.get());
        assert!(n <= 2 * 7 + 2, "{n} checks for 63 waypoints");

        // Compliant only while the corner (16, 0) remains (a wall the straight line crosses):
        // the path east then north, a little off the straight line at every other waypoint.
        let through = |f: &Flight| f.positions.contains(&DVec2::new(16.0, 0.0));
        let bump = |k: u32| f64::from(k % 2) * 0.25;
        let mut path: Vec<DVec2> = (0..=16)
            .map(|x| DVec2::new(f64::from(x), bump(x)))
            .collect();
        path.extend((1..=16).map(|y| DVec2::new(16.0 + bump(y), f64::from(y))));
        let (f, _) = shorten(flight(path, Vec::new()), &|f| through(f).then(|| length(f)));
        assert_eq!(
            f.positions,
            vec![DVec2::ZERO, DVec2::new(16.0, 0.0), DVec2::splat(16.0)]
        );

        // A hover at waypoint 10 stays, with its index moved to where it now is.
        let (f, _) = shorten(flight(staircase(16), vec![(10, 99.0)]), &score);
        assert_eq!(
            f.positions,
            vec![DVec2::ZERO, DVec2::splat(5.0), DVec2::splat(16.0)]
        );
        assert_eq!(f.leaves, vec![(1, 99.0)]);
    }
}
