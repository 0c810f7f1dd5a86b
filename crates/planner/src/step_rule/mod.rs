//! The paper's step rule (Sections 4.3–4.5): a plan made one step at a time.
//!
//! Each step starts at the end pose of the last one. The heading is chosen in closed form:
//! toward the destination by solving eq. 8 for the central angle (the largest cell on that side
//! first when more than 90° is needed); along the tangent of an obstacle circle when the way to
//! the destination is blocked — the side closer to the destination bearing, kept while the same
//! obstacle stays in focus (continuous tracking), the extreme tangent over every blocking circle,
//! obstacles dropped once they no longer block; and for a moving ship on a conflicting course
//! (eqs. 12–13 fail, or its closest approach on the current courses would break the domains), a
//! virtual static disc at the crossing point M of minimal radius R_x (eqs. 14–20, solved
//! numerically), passed astern of the ship. Beyond the paper, and the default
//! ([`HeadingRule::LookAhead`]): around static obstacles the tangent candidates, and holding the
//! heading, are judged by a look-ahead of up to three straight legs that weighs distance against
//! turns (lines of sight from [`cgtc_world::sight`]). The heading becomes a rudder angle through the
//! relational functions; the cell of that rudder angle is laid at the pose by the on-line
//! generator and checked against every obstacle and ship before it is accepted.
//!
//! ## Code map
//!
//! - this module: the [`StepRulePlanner`], the alternatives loop of [`StepRulePlanner::plan`]
//!   with the audit, and the per-attempt loop, generic over the heading rule ([`StepRule`]);
//! - `moving`: eqs. 12–20, the virtual disc of a moving ship;
//! - `rules`: the [`StepRule`] trait, the paper's tangent rule ([`TangentRule`]) and the
//!   default [`LookAheadRule`] (its look-ahead in `look_ahead`).

use std::time::Instant;

use cgtc_cells::Pose;

use crate::attempt::Attempt;
use crate::context::{PlanContext, ARRIVAL_FRACTION};
use crate::error::PlanError;
use crate::failure::FailureReason;
use crate::method::{Planner, PlannerKind};
use crate::plan::{Plan, Status, Step};
use cgtc_world::track_length_m;
use cgtc_world::HeadingRule;

mod look_ahead;
mod moving;
mod rules;

pub use rules::{LookAheadRule, RuleMemory, StepInput, StepRule, TangentRule};

/// The look-ahead's three-leg ways turn at most this many cells along the first run (a bound on
/// the work per step in crowded water; 20 R = 12 km with the default library).
pub(crate) const THREE_LEG_MAX_CELLS: usize = 20;

/// The look-ahead searches three-leg ways from at most this many of its candidates (those whose
/// cell ends nearest the destination), another bound on the work per step.
pub(crate) const THREE_LEG_CANDIDATES: usize = 6;

/// Which side tangents take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SidePolicy {
    /// The paper's rule: the side closer to the destination bearing, kept while in focus.
    Auto,
    /// Always pass static obstacles to port.
    Port,
    /// Always pass static obstacles to starboard.
    Starboard,
}

/// One planning alternative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// Tangent side policy.
    pub side: SidePolicy,
    /// Factor on the virtual discs' radii.
    pub virtual_scale: f64,
}

/// The alternatives tried in order until one plan passes its audit.
pub const ALTERNATIVES: [PlanOptions; 5] = [
    PlanOptions {
        side: SidePolicy::Auto,
        virtual_scale: 1.0,
    },
    PlanOptions {
        side: SidePolicy::Auto,
        virtual_scale: 1.25,
    },
    PlanOptions {
        side: SidePolicy::Port,
        virtual_scale: 1.0,
    },
    PlanOptions {
        side: SidePolicy::Starboard,
        virtual_scale: 1.0,
    },
    PlanOptions {
        side: SidePolicy::Auto,
        virtual_scale: 1.6,
    },
];

/// The paper's step rule over a [`PlanContext`]: the alternatives in turn
/// ([`ALTERNATIVES`]), each one step at a time, until one plan passes its audit.
#[derive(Debug, Clone, Copy)]
pub struct StepRulePlanner<'a> {
    ctx: &'a PlanContext,
}

impl<'a> StepRulePlanner<'a> {
    /// The step rule over `ctx`'s scenario, library and vessel.
    pub fn new(ctx: &'a PlanContext) -> StepRulePlanner<'a> {
        StepRulePlanner { ctx }
    }

    /// Plans with the alternatives in turn; returns the first plan whose audit passes, or the
    /// first attempt's failure. `plan_time_us` is the whole time, `audit_time_us` its audits.
    pub fn plan(&self) -> Result<Plan, PlanError> {
        self.ctx.still_water_only("paper's step rule")?;
        let (plan, audit_us) = crate::audit::measure_audits(|| self.plan_unmeasured());
        plan.map(|mut p| {
            p.audit_time_us = audit_us;
            p
        })
    }

    fn plan_unmeasured(&self) -> Result<Plan, PlanError> {
        let started = Instant::now();
        let mut attempts = Vec::new();
        let mut first: Option<Plan> = None;
        for opts in ALTERNATIVES {
            let mut plan = Attempt::new(self.attempt_within(opts, started)).audit(
                &self.ctx.scenario,
                &self.ctx.vessel,
                self.ctx.domain_m,
                self.ctx.radius_m,
            )?;
            let label = format!(
                "side {:?}, virtual disc × {}",
                opts.side, opts.virtual_scale
            );
            attempts.push(format!("{label}: {:?} ({})", plan.status, plan.reason));
            if plan.status == Status::Reached {
                plan.attempts = attempts;
                plan.plan_time_us = started.elapsed().as_micros();
                return Ok(plan);
            }
            // A plan that could not even start is the same for every alternative.
            let stop = plan.steps.is_empty();
            first.get_or_insert(plan);
            if stop {
                break;
            }
        }
        let mut plan = first.unwrap_or_else(|| {
            self.ctx
                .finish_plan(Vec::new(), Err(FailureReason::NoAlternativeTried))
        });
        plan.attempts = attempts;
        plan.plan_time_us = started.elapsed().as_micros();
        Ok(plan)
    }
}

impl PlanContext {
    /// The paper's step rule over this context ([`StepRulePlanner::new`]).
    pub fn step_rule(&self) -> StepRulePlanner<'_> {
        StepRulePlanner::new(self)
    }
}

impl Planner for StepRulePlanner<'_> {
    fn kind(&self) -> PlannerKind {
        PlannerKind::Step
    }

    fn plan(&self) -> Result<Plan, PlanError> {
        StepRulePlanner::plan(self)
    }

    fn attempt(&self) -> Attempt {
        StepRulePlanner::attempt(self, ALTERNATIVES[0])
    }
}

impl StepRulePlanner<'_> {
    /// One planning run with fixed options and the built-in heading rule the scenario's
    /// `settings.heading_rule` selects (no audit).
    pub fn attempt(&self, opts: PlanOptions) -> Attempt {
        Attempt::new(self.attempt_within(opts, Instant::now()))
    }

    /// One planning run with fixed options and a given heading rule (no audit): the rule
    /// proposes each cell's rudder angle, the planner checks it (the nearest safe rudder that
    /// leaves an escape), lays the cell and moves on.
    pub fn attempt_with(&self, rule: &impl StepRule, opts: PlanOptions) -> Attempt {
        Attempt::new(self.attempt_with_rule(rule, opts, Instant::now()))
    }

    /// [`PlanContext::attempt`] within `settings.max_plan_time_ms` counted from `started`.
    fn attempt_within(&self, opts: PlanOptions, started: Instant) -> Plan {
        match self.ctx.scenario.settings.heading_rule {
            HeadingRule::Tangent => self.attempt_with_rule(&TangentRule, opts, started),
            HeadingRule::LookAhead => self.attempt_with_rule(&LookAheadRule, opts, started),
        }
    }

    /// The per-attempt loop, generic over the heading rule.
    fn attempt_with_rule(&self, rule: &impl StepRule, opts: PlanOptions, started: Instant) -> Plan {
        let budget_ms = u128::from(self.ctx.scenario.settings.max_plan_time_ms);
        let o = &self.ctx.scenario.own_ship;
        let mut pose = Pose::new(o.x_east_m, o.y_north_m, o.heading_deg);
        let mut t = 0.0;
        let mut steps: Vec<Step> = Vec::new();
        let mut memory = RuleMemory::new(self.ctx.scenario.ships.len());
        let mut sailed = 0.0;
        let dest = self.ctx.destination();
        let tol = self.ctx.scenario.destination.arrival_tolerance_m;
        let finish = |steps: Vec<Step>, ended: Result<String, FailureReason>| {
            self.ctx.finish_plan(steps, ended)
        };
        for _ in 0..self.ctx.scenario.settings.max_steps {
            if started.elapsed().as_millis() > budget_ms {
                return finish(
                    steps,
                    Err(FailureReason::TimeBudget {
                        max_plan_time_ms: self.ctx.scenario.settings.max_plan_time_ms,
                    }),
                );
            }
            let here = pose.point();
            if (dest - here).norm() <= ARRIVAL_FRACTION * tol {
                return finish(steps, Ok("at the destination".into()));
            }
            let buffer = self.ctx.buffer_m
                + crate::audit::STITCH_DRIFT_RATIO * (sailed + 2.0 * self.ctx.radius_m);
            if let Some(step) = self.ctx.try_arrival(&pose, t, buffer) {
                steps.push(step);
                return finish(steps, Ok("arrived".into()));
            }
            let input = StepInput {
                pose,
                t_s: t,
                options: opts,
                buffer_m: buffer,
            };
            let (rudder, reason) = rule.choose(self.ctx, &input, &mut memory);
            let Some((cell, reason)) = self.ctx.choose_safe(&pose, t, rudder, reason, buffer)
            else {
                return finish(
                    steps,
                    Err(FailureReason::NoSafeCell {
                        x_east_m: pose.x_east_m,
                        y_north_m: pose.y_north_m,
                        heading_deg: pose.heading_deg,
                        t_s: t,
                    }),
                );
            };
            let step = self.ctx.step_from(&cell, t, reason, false);
            sailed += track_length_m(&step.track);
            pose = cell.end;
            t = step.end_t_s;
            steps.push(step);
        }
        finish(
            steps,
            Err(FailureReason::StepLimit {
                max_steps: self.ctx.scenario.settings.max_steps,
            }),
        )
    }
}
