//! Routes planned for an instant, or for a flight (a departure time and a ground speed).
//!
//! A flight is planned on the units the drone could meet: a unit counts when it is active at
//! some instant the drone can be within its reach. From the start at ground speed `v`, the
//! drone is in a box `B` no earlier than `t₀ + d(start, B)/v` and — for a route no longer than a
//! budget `L` — no later than `t₀ + (L − d(B, goal))/v`. Every unit the drone meets flying a
//! route of length ≤ `L` is then in the planning field, so a plan compliant there is compliant
//! flown (the timed check confirms it). The budget starts at twice the straight distance; a
//! longer plan is planned again with its own length (plus a quarter) as the budget.
//!
//! The plan avoids such units wherever they could be met, not only where they are met: it is
//! conservative, never optimistic. A route crossing a track well after the agent has passed is
//! planned straight through (the unit is closed by the time the drone can get there).

use super::check::{check_timed, validate_limit_lambda, validate_positions};
use super::error::{NoRoute, RouteError};
use super::segment::seg_length;
use super::{CheckOptions, Plan, PlanOptions, Timing, When};
use crate::field::Field;
use crate::geo::Aabb;
use glam::DVec2;

/// Re-plans for a longer budget at most this many times.
const ATTEMPTS: usize = 3;

impl Field {
    /// [`Field::plan_route`] at one instant, or for a flight leaving at `departure` at a ground
    /// speed (see the module notes), at operating altitude `alt`. The plan's report is the
    /// time-aware check of the route in this field (unit indices are this field's).
    #[inline(never)]
    pub fn plan_route_timed(
        &self,
        from: DVec2,
        to: DVec2,
        opts: &mut PlanOptions,
        when: When,
        alt: Option<crate::altitude::Height>,
    ) -> Result<Plan, RouteError> {
        validate_positions(self.mode(), &[from, to])?;
        validate_limit_lambda(opts.limit, opts.lambda)?;
        super::validate_when(when, alt)?;
        let check = CheckOptions {
            limit: opts.limit,
            lambda: opts.lambda,
            ..CheckOptions::default()
        };
        let mut plan = match when {
            When::Fixed(None) if alt.is_none() => return self.plan_route(from, to, opts),
            When::Fixed(t) => self.at(t, alt).plan_route(from, to, opts)?,
            When::Flown(timing) => {
                let mut budget = 2.0 * seg_length(self, from, to);
                // Re-planning may grow the budget: leave room for it.
                super::flight_ends(timing, 4.0 * budget)?;
                let mut attempt = 0;
                loop {
                    let plan = self
                        .reachable(from, to, timing, budget, alt)
                        .plan_route(from, to, opts)?;
                    attempt += 1;
                    if plan.report.length <= budget || attempt == ATTEMPTS {
                        break plan;
                    }
                    budget = 1.25 * plan.report.length;
                }
            }
        };
        if let When::Flown(timing) = when {
            let length = plan
                .positions
                .windows(2)
                .map(|w| seg_length(self, w[0], w[1]))
                .sum();
            super::flight_ends(timing, length)?;
        }
        plan.report = check_timed(self, &plan.positions, &check, when, alt);
        if !plan.report.compliant {
            return Err(RouteError::NoRoute(NoRoute::NotCompliant {
                max_value: plan.report.max_value,
                limit: opts.limit,
            }));
        }
        Ok(plan)
    }

    /// The units a drone flying `timing` from `from` to `to` on a route of length ≤ `budget`
    /// could meet (active while it can be within their reach), at altitude `alt`.
    fn reachable(
        &self,
        from: DVec2,
        to: DVec2,
        timing: Timing,
        budget: f64,
        alt: Option<crate::altitude::Height>,
    ) -> Field {
        let (t0, v) = (timing.departure, timing.speed);
        let dist = |p: DVec2, b: &Aabb| seg_length(self, p, p.clamp(b.min, b.max));
        let keep: Vec<bool> = (0..self.units().len())
            .map(|u| {
                let Some(info) = self.units().get(u).filter(|i| i.active(None, alt)) else {
                    return false;
                };
                if info.time.is_none() && info.expires.is_none() {
                    return true;
                }
                self.unit_parts(u).iter().any(|p| {
                    let b = p.reach(self.cutoff_q());
                    let (a, z) = (t0 + dist(from, &b) / v, t0 + (budget - dist(to, &b)) / v);
                    a <= z
                        && (info.active(Some(a), alt) || !info.changes_between(a, z, 1).is_empty())
                })
            })
            .collect();
        self.filtered(&keep).0
    }
}
