//! The CGTC planner (the paper's Sections 4.3–4.5), step by step.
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
//! turns (lines of sight from [`crate::sight`]). The heading becomes a rudder angle through the
//! relational functions; the cell of that rudder angle is laid at the pose by the on-line
//! generator and checked against every obstacle and ship before it is accepted.

//!
//! ## Code map
//!
//! - this module: the [`Planner`] (a scenario bound to a vessel and a library, checked on
//!   construction), the alternatives loop of [`Planner::plan`] with the audit, and the
//!   per-attempt loop, generic over the heading rule ([`StepRule`]);
//! - `build`: construction and the start's checks;
//! - `geometry`: bearings, tangents, the heading residual's root, cutting the last cell;
//! - `goal`: eq. 8, the rudder for a heading change;
//! - `moving`: eqs. 12–20, the virtual disc of a moving ship;
//! - `rules`: the [`StepRule`] trait, the paper's tangent rule ([`TangentRule`]) and the
//!   default [`LookAheadRule`] (its look-ahead in `look_ahead`);
//! - `safety`: the per-cell checks, the nearest safe rudder, the arrival cell;
//! - `steps`: steps, summaries and unaudited plans.

use std::time::Instant;

use cgtc_cells::{AngleTable, CellLibrary, Pose};
use cgtc_mmg::Vessel;
use nalgebra::{Point2, Vector2};

use crate::attempt::Attempt;
use crate::error::PlanError;
use crate::failure::FailureReason;
use crate::plan::{Plan, Status, Step};
use crate::scenario::{HeadingRule, Scenario};
use crate::world::{track_length_m, World};

mod build;
mod geometry;
mod goal;
mod look_ahead;
mod moving;
mod rules;
mod safety;
mod steps;

use geometry::dir;
pub(crate) use geometry::{cut_at_closest_approach, tangent_span};
pub use rules::{LookAheadRule, RuleMemory, StepInput, StepRule, TangentRule};

/// Extra distance the planner keeps beyond the clearance and the ship domains in its own checks,
/// so that the difference between library cells and the continuous re-simulation cannot turn a
/// safe plan unsafe: the audit's stitching bound, 1 % of R plus 0.2 % of the distance sailed
/// ([`crate::audit::MAX_STITCH_ERROR_RATIO`], [`crate::audit::STITCH_DRIFT_RATIO`]).
pub(crate) const PLANNING_BUFFER_RATIO: f64 = crate::audit::MAX_STITCH_ERROR_RATIO;

/// How far outside every obstacle's clearance ring the start must lie for a plan to leave it
/// (m), for cells of radius `radius_m`: the buffer both planners keep along their first cell,
/// `PLANNING_BUFFER_RATIO` (the audit's [`crate::audit::MAX_STITCH_ERROR_RATIO`]) × R plus the drift allowance over three cell radii
/// ([`crate::audit::STITCH_DRIFT_RATIO`]). [`Planner::new`] refuses a start inside it, so that a
/// scenario it accepts is never stuck at its first step (9.6 m for R = 600 m).
pub fn start_margin_m(radius_m: f64) -> f64 {
    PLANNING_BUFFER_RATIO * radius_m + crate::audit::STITCH_DRIFT_RATIO * 3.0 * radius_m
}

/// Tangents are taken to the obstacle circle grown by the clearance, the buffer and this
/// fraction of R more than the per-cell safety check uses: a cell's track bulges toward the
/// obstacle while it turns onto the tangent, and aiming exactly at the check's circle makes the
/// check override the next cell and the rule correct it back (a needless steering pair).
pub const TANGENT_MARGIN_RATIO: f64 = 0.1;

/// The look-ahead's three-leg ways turn at most this many cells along the first run (a bound on
/// the work per step in crowded water; 20 R = 12 km with the default library).
pub(crate) const THREE_LEG_MAX_CELLS: usize = 20;

/// The look-ahead searches three-leg ways from at most this many of its candidates (those whose
/// cell ends nearest the destination), another bound on the work per step.
pub(crate) const THREE_LEG_CANDIDATES: usize = 6;

/// The last cell is cut at the destination when its track passes within this fraction of the
/// arrival tolerance (the rest is margin for the re-simulation).
pub(crate) const ARRIVAL_FRACTION: f64 = 0.9;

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

/// A planner bound to one scenario and one library.
#[derive(Debug, Clone)]
pub struct Planner {
    scenario: Scenario,
    /// Shared, never copied: one library serves every plan of a batch or a thread pool.
    library: std::sync::Arc<CellLibrary>,
    vessel: Vessel,
    domain_m: f64,
    radius_m: f64,
    speed_mps: f64,
    buffer_m: f64,
    /// The library's δ → (θ, α), evaluated thousands of times per plan.
    angles: AngleTable,
    /// The scenario's world: the exact per-segment safety checks.
    world: World,
}

impl Planner {
    /// The scenario's world (obstacle index, ships, exact safety checks).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The cell library.
    pub fn library(&self) -> &CellLibrary {
        &self.library
    }

    /// The cells' circle radius R (m).
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// The own ship's speed (m/s), the library's.
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The own ship's domain radius (m).
    pub fn domain_m(&self) -> f64 {
        self.domain_m
    }

    fn destination(&self) -> Point2<f64> {
        Point2::new(
            self.scenario.destination.x_east_m,
            self.scenario.destination.y_north_m,
        )
    }

    fn ship_at(&self, j: usize, t_s: f64) -> (Point2<f64>, Vector2<f64>) {
        let sh = &self.scenario.ships[j];
        let v = dir(sh.course_deg) * sh.speed_mps;
        (Point2::new(sh.x_east_m, sh.y_north_m) + v * t_s, v)
    }

    /// Plans with the alternatives in turn; returns the first plan whose audit passes, or the
    /// first attempt's failure. `plan_time_us` is the whole time, `audit_time_us` its audits.
    pub fn plan(&self) -> Result<Plan, PlanError> {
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
                &self.scenario,
                &self.vessel,
                self.domain_m,
                self.radius_m,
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
            self.finish_plan(Vec::new(), Err(FailureReason::NoAlternativeTried))
        });
        plan.attempts = attempts;
        plan.plan_time_us = started.elapsed().as_micros();
        Ok(plan)
    }

    /// The own vessel.
    pub fn vessel(&self) -> &Vessel {
        &self.vessel
    }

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

    /// [`Planner::attempt`] within `settings.max_plan_time_ms` counted from `started`.
    fn attempt_within(&self, opts: PlanOptions, started: Instant) -> Plan {
        match self.scenario.settings.heading_rule {
            HeadingRule::Tangent => self.attempt_with_rule(&TangentRule, opts, started),
            HeadingRule::LookAhead => self.attempt_with_rule(&LookAheadRule, opts, started),
        }
    }

    /// The per-attempt loop, generic over the heading rule.
    fn attempt_with_rule(&self, rule: &impl StepRule, opts: PlanOptions, started: Instant) -> Plan {
        let budget_ms = u128::from(self.scenario.settings.max_plan_time_ms);
        let o = &self.scenario.own_ship;
        let mut pose = Pose::new(o.x_east_m, o.y_north_m, o.heading_deg);
        let mut t = 0.0;
        let mut steps: Vec<Step> = Vec::new();
        let mut memory = RuleMemory::new(self.scenario.ships.len());
        let mut sailed = 0.0;
        let dest = self.destination();
        let tol = self.scenario.destination.arrival_tolerance_m;
        let finish =
            |steps: Vec<Step>, ended: Result<String, FailureReason>| self.finish_plan(steps, ended);
        for _ in 0..self.scenario.settings.max_steps {
            if started.elapsed().as_millis() > budget_ms {
                return finish(
                    steps,
                    Err(FailureReason::TimeBudget {
                        max_plan_time_ms: self.scenario.settings.max_plan_time_ms,
                    }),
                );
            }
            let here = pose.point();
            if (dest - here).norm() <= ARRIVAL_FRACTION * tol {
                return finish(steps, Ok("at the destination".into()));
            }
            let buffer =
                self.buffer_m + crate::audit::STITCH_DRIFT_RATIO * (sailed + 2.0 * self.radius_m);
            if let Some(step) = self.try_arrival(&pose, t, buffer) {
                steps.push(step);
                return finish(steps, Ok("arrived".into()));
            }
            let input = StepInput {
                pose,
                t_s: t,
                options: opts,
                buffer_m: buffer,
            };
            let (rudder, reason) = rule.choose(self, &input, &mut memory);
            let Some((cell, reason)) = self.choose_safe(&pose, t, rudder, reason, buffer) else {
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
            let step = self.step_from(&cell, t, reason, false);
            sailed += track_length_m(&step.track);
            pose = cell.end;
            t = step.end_t_s;
            steps.push(step);
        }
        finish(
            steps,
            Err(FailureReason::StepLimit {
                max_steps: self.scenario.settings.max_steps,
            }),
        )
    }
}
