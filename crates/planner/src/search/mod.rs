//! The search planner: a best-first search over the circle grid in space and time, with the
//! collision regulations as soft costs and safety as a hard constraint.
//!
//! Why it can be searched: by rule 1 every cell ends in the same steady straight-running state,
//! so a cell-end pose (x, y, ψ) and its time t describe the ship completely; any library cell can
//! be laid at any such pose and the track stays one the ship can sail. A node is such a state,
//! an edge one library cell laid there, timed exactly by its duration.
//!
//! Actions at each expansion: a fan of heading changes (`settings.search.fan_deg`, turned into
//! rudder angles once per plan through the library's own cells), plus the paper's candidates as
//! focused actions: the eq. 8 heading toward the destination, the tangents of the circles that
//! block the way (of the nearest [`FOCUSED_BLOCKING_CIRCLES`] and the extreme ones), the first
//! tangent of the shortest way round the grown discs ([`cgtc_world::bounds::GoalDistances`]), and
//! the headings whose relative motion just clears each risky ship's domain sum (the
//! velocity-obstacle boundary). Fan cells are prepared once per plan and tried by a bounding
//! circle before they are laid.
//!
//! Duplicate detection as in Hybrid A*: states fall into buckets of (x, y) in fractions of R,
//! heading, and (when ships move) time, plus which ships the own ship has acted for; a bucket
//! keeps the first state that closes it, with its exact continuous values.
//!
//! Cost: distance sailed + `turn_penalty_ratio` × R per steering action (|δ| at least the
//! steering threshold; the grid baseline's cost) + `rudder_weight` × R per degree of rudder +
//! the COLREGs penalties of [`cgtc_colregs`] (each weighted in R), judged per cell as the
//! evaluator judges a whole track (`rules.rs`). Heuristic: the larger of the straight distance
//! (plus one turn penalty where a turn is unavoidable) and the tangent graph's lower bound of the
//! way round the grown discs (at most [`GOAL_GRAPH_MAX_DISCS`]), less the arrival tolerance;
//! admissible because every cost term is non-negative and no path is shorter than either bound.
//! It is weighted ([`DEFAULT_STATIC_WEIGHT`], [`DEFAULT_MOVING_WEIGHT`]).
//!
//! Phases: first a search that admits no rule-breaking edge (`compliant_first_share` of the
//! budget), then the rules as weighted costs; each with the settings' weight, then with
//! `fallback_weight`. When all find nothing, [`plan_search`] returns the step rule's audited plan
//! if it reaches, and says so.
//!
//! Analytic expansion: from every expanded state the eq. 8 cell and the straight run from its
//! end to the destination are tried (checked exactly, against obstacles and ships in time); the
//! cheapest completion found is kept, and the search stops when it is within the factor
//! `1 + suboptimality` of the lowest f in the open list (or proves it optimal).
//!
//! Bounds: an expansion budget and a wall-clock budget; "no plan within the budget" is told apart
//! from "the open list ran empty" (the lattice holds no safe way).

use std::collections::{BinaryHeap, HashMap, HashSet};
use std::time::Instant;

use cgtc_cells::{Cell, Pose, TrackPoint, WorldCell};
use cgtc_mmg::frame::{bearing_rad, rad_to_deg, wrap_180_deg};

use crate::attempt::Attempt;
use crate::context::{PlanContext, PLANNING_BUFFER_RATIO, TANGENT_MARGIN_RATIO};
use crate::error::PlanError;
use crate::failure::FailureReason;
use crate::plan::{Plan, Status, Step, StepReason};
use cgtc_colregs::{self as colregs, ColregsSettings, EncounterKind};
use cgtc_world::bounds::GoalDistances;
use cgtc_world::sight::Circle;
use cgtc_world::{track_length_m, World};

mod actions;
mod context;
mod lattice;
mod manoeuvre;
mod method;
mod rules;
mod run;
mod settings;
mod shorten;

use crate::stats::{SearchOutcome, SearchPhase, SearchStats};
use cgtc_world::SearchSettings;
use context::Ctx;
use lattice::{chain_to, FanCell, Key, KeyBuild, Node, Open, Run, ROOT};
use rules::{RuleCost, Rules};
pub(crate) use settings::{
    ALTERATION_PLANNING_MARGIN_DEG, DEFAULT_MOVING_WEIGHT, DEFAULT_STATIC_WEIGHT,
    FOCUSED_BLOCKING_CIRCLES, GOAL_GRAPH_MAX_DISCS, SHORTEN_MAX_DISCS,
};

/// The search planner of one scenario, over a [`PlanContext`]'s library and vessel.
#[derive(Debug)]
pub struct SearchPlanner<'a> {
    planner: &'a PlanContext,
    world: World,
    settings: SearchSettings,
    colregs: ColregsSettings,
}

impl<'a> SearchPlanner<'a> {
    /// A search planner for `planner`'s scenario with the scenario's search and COLREGs settings.
    pub fn new(planner: &'a PlanContext) -> SearchPlanner<'a> {
        let s = planner.scenario();
        let world = World::new(s, planner.domain_m(), planner.radius_m());
        SearchPlanner {
            planner,
            world,
            settings: s.settings.search.clone(),
            colregs: s.settings.colregs.clone(),
        }
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    fn buffer(&self, ctx: &Ctx<'_>, sailed_m: f64) -> f64 {
        ctx.buffer0_m + crate::audit::STITCH_DRIFT_RATIO * (sailed_m + 2.0 * ctx.r_m)
    }

    /// Searches (no audit): the attempt and what the search did.
    pub fn attempt(&self) -> (Attempt, SearchStats) {
        let (mut plan, stats) = self.attempt_plan();
        plan.search = Some(stats.clone());
        (Attempt::new(plan), stats)
    }

    /// [`Self::attempt`] as an unaudited plan.
    fn attempt_plan(&self) -> (Plan, SearchStats) {
        let started = Instant::now();
        let p = self.planner;
        let Some(mut ctx) = self.context() else {
            return (
                p.finish_plan(Vec::new(), Err(FailureReason::NoStraightCell)),
                SearchStats {
                    expansions: 0,
                    cells_checked: 0,
                    outcome: SearchOutcome::Exhausted,
                    cost: None,
                    phase: SearchPhase::Weighted,
                },
            );
        };
        // The seaman's manoeuvre alters course at the service speed: not from a slower order.
        let manoeuvre = (p.start_order() == 0)
            .then(|| self.manoeuvre_plan(&ctx))
            .flatten();
        match manoeuvre {
            Some((plan, stats, None)) => (plan, stats),
            // Met late: the lattice's plan where it does better ([`Self::lattice_does_better`]).
            Some((plan, stats, Some(loud))) => {
                let lattice = self.lattice_plan(&mut ctx, started);
                if lattice.0.status == Status::Reached
                    && self.lattice_does_better(&ctx, &lattice.0.steps, loud)
                {
                    lattice
                } else {
                    (plan, stats)
                }
            }
            None => self.lattice_plan(&mut ctx, started),
        }
    }

    /// The lattice searched in its phases (compliant first, the rules as weighted costs, the
    /// fallback weight) and, in static water, refined and shortened: the plan, unaudited.
    fn lattice_plan(&self, ctx: &mut Ctx<'_>, started: Instant) -> (Plan, SearchStats) {
        let p = self.planner;
        let max_steps = p.scenario().settings.max_steps;
        let weight = ctx.weight;
        // The phases, each a fresh search on what is left of the expansion budget: compliant
        // first (when some ship carries a duty), then the rules as weighted costs, then the
        // same with the fallback weight, which finds some safe plan where the first weight
        // would need more expansions than are left.
        let total = self.settings.max_expansions;
        let strict_budget = if ctx.rules.active() {
            (self.settings.compliant_first_share * total as f64).round() as usize
        } else {
            0
        };
        let rest = total.saturating_sub(strict_budget);
        let mut phases: Vec<(SearchPhase, bool, f64, usize)> = Vec::new();
        let fallback = self.settings.fallback_weight.max(weight);
        // Each kind of search first with the settings' weight, then with the fallback weight
        // on the other half of its share.
        for (strict, share) in [(true, strict_budget), (false, rest)] {
            if share == 0 {
                continue;
            }
            let phase = if strict {
                SearchPhase::CompliantFirst
            } else {
                SearchPhase::Weighted
            };
            if fallback > weight && share >= 2 {
                phases.push((phase, strict, weight, share / 2));
                let last = if strict { phase } else { SearchPhase::Fallback };
                phases.push((last, strict, fallback, share - share / 2));
            } else {
                phases.push((phase, strict, weight, share));
            }
        }
        if phases.is_empty() {
            phases.push((SearchPhase::Weighted, false, weight, 1));
        }
        let (mut expansions, mut checked) = (0usize, 0usize);
        let mut result = None;
        let mut skip_strict = false;
        let mut spare = 0usize;
        for (phase, strict, w, budget) in phases {
            if strict && skip_strict {
                spare += budget;
                continue;
            }
            // What earlier phases left unused (a lattice closed early) goes to this one.
            let budget = budget + spare;
            let r = self.run(ctx, started, strict, w, budget, None, None);
            spare = budget.saturating_sub(r.expansions);
            expansions += r.expansions;
            checked += r.checked;
            let done = r.best.is_some() || (!strict && r.outcome == SearchOutcome::Exhausted);
            // A compliant-first run that closed its whole lattice proves there is no compliant
            // plan on it; another weight would close the same lattice.
            let proven = strict && r.outcome == SearchOutcome::Exhausted;
            result = Some((phase, r));
            if done {
                break;
            }
            if proven {
                skip_strict = true;
            }
        }
        // In static water, a plan far from the heuristic's bound is searched for once more
        // with weight 1, pruned by its cost ([`SearchSettings::refine_above_ratio`]).
        let refine = match (self.settings.refine_above_ratio, result.as_ref()) {
            (Some(ratio), Some((SearchPhase::Weighted, r))) if self.world.ships().is_empty() => {
                let h0 = ctx.heuristic(&ctx.start);
                r.best
                    .as_ref()
                    .filter(|_| r.plan_length_m() > ratio * h0)
                    .map(|b| b.0)
            }
            _ => None,
        };
        let budget = self
            .settings
            .refine_max_expansions
            .min(total.saturating_sub(expansions));
        if let Some(cost) = refine.filter(|_| weight > 1.0 && budget > 0) {
            let again = self.run(ctx, started, false, 1.0, budget, Some(cost), None);
            expansions += again.expansions;
            checked += again.checked;
            // Only a plan better on both counts replaces the first: cheaper, and shorter,
            // which is what the second search was run for (a cheaper plan may trade length
            // for fewer steering actions; the first plan's cost already weighs that trade).
            let first_length = result
                .as_ref()
                .map_or(f64::INFINITY, |(_, r)| r.plan_length_m());
            if again.best.as_ref().is_some_and(|(c, _, _)| *c < cost)
                && again.plan_length_m() < first_length
            {
                result = Some((SearchPhase::Refined, again));
            }
        }
        // Static water: a plan still far longer than the lower bound is searched for once more
        // on distance alone, and its way taken if shorter.
        let budget = self
            .settings
            .refine_max_expansions
            .min(total.saturating_sub(expansions));
        if let Some(again) = self.shorten(ctx, started, result.as_ref(), budget) {
            expansions += again.expansions;
            checked += again.checked;
            let first_length = result
                .as_ref()
                .map_or(f64::INFINITY, |(_, r)| r.plan_length_m());
            if again.best.is_some() && again.plan_length_m() < first_length {
                result = Some((SearchPhase::Shortened, again));
            }
        }
        // `phases` is never empty and its first entry always runs; kept total, not assumed.
        let (phase, result) = result.unwrap_or_else(|| {
            (
                SearchPhase::Weighted,
                Run {
                    nodes: Vec::new(),
                    best: None,
                    expansions: 0,
                    checked: 0,
                    outcome: SearchOutcome::Exhausted,
                    timed_out: false,
                    depth_limited: false,
                },
            )
        });
        let Run {
            nodes,
            best,
            mut outcome,
            timed_out,
            depth_limited,
            ..
        } = result;
        if best.is_some() && outcome == SearchOutcome::Exhausted {
            outcome = SearchOutcome::Found;
        }
        if outcome == SearchOutcome::BudgetExceeded && best.is_some() {
            // The budget ran out with a plan in hand: return it (not proven near-optimal).
            outcome = SearchOutcome::Found;
        }
        let stats = |outcome, cost| SearchStats {
            expansions,
            cells_checked: checked,
            outcome,
            cost,
            phase,
        };
        let Some((cost, last, tail)) = best else {
            let reason = match outcome {
                // The reason names the budget, never a measured time: the same inputs give the
                // same plan text (only the time budget itself depends on the machine).
                SearchOutcome::BudgetExceeded if timed_out => FailureReason::SearchTimeBudget {
                    max_time_ms: self.settings.max_time_ms,
                    expansions,
                },
                SearchOutcome::BudgetExceeded if depth_limited => {
                    FailureReason::SearchExpansionBudgetAtStepLimit {
                        max_steps,
                        expansions,
                    }
                }
                SearchOutcome::BudgetExceeded => {
                    FailureReason::SearchExpansionBudget { expansions }
                }
                _ if depth_limited => FailureReason::SearchStepLimit {
                    max_steps,
                    expansions,
                },
                _ => FailureReason::SearchExhausted { expansions },
            };
            return (p.finish_plan(Vec::new(), Err(reason)), stats(outcome, None));
        };
        let chain = chain_to(&nodes, last);
        let mut steps: Vec<Step> = Vec::new();
        for &n in &chain {
            let node = &nodes[n];
            let parent = &nodes[node.parent];
            if let Some(step) = self.step_of(ctx, node, parent) {
                steps.push(step);
            }
        }
        steps.extend(tail);
        let plan = p.finish_plan(
            steps,
            Ok(format!(
                "arrived (search: {expansions} expansions, cost {cost:.0})"
            )),
        );
        (plan, stats(SearchOutcome::Found, Some(cost)))
    }

    /// The plan's step for the edge from `parent` into `node`: a service-speed cell, a cell of
    /// a slower engine order (its speed named), or a speed change (the new order's speed named
    /// unless it is the service speed).
    fn step_of(&self, ctx: &Ctx<'_>, node: &Node, parent: &Node) -> Option<Step> {
        let p = self.planner;
        let order_speed = |k: u8| ctx.slow(k).map(|o| o.speed_mps);
        let (cell, speed_mps) = if node.change {
            let change = p.speeds()?.change(parent.order.into(), node.order.into())?;
            (change.lay_at(&parent.pose), order_speed(node.order))
        } else if let Some(o) = ctx.slow(node.order) {
            (
                o.library.generate(&parent.pose, node.rudder_deg).ok()?,
                Some(o.speed_mps),
            )
        } else {
            (
                p.library().generate(&parent.pose, node.rudder_deg).ok()?,
                None,
            )
        };
        let mut step = p.step_from(&cell, parent.t_s, node.reason.clone(), false);
        step.speed_mps = speed_mps;
        Some(step)
    }

    fn steer_cost(&self, ctx: &Ctx<'_>, rudder: f64) -> f64 {
        let turn = if rudder.abs() >= ctx.thr_deg {
            ctx.penalty_m
        } else {
            0.0
        };
        turn + ctx.rudder_weight * ctx.r_m * rudder.abs()
    }
}

/// Plans `planner`'s scenario with the search and audits the plan; the encounters are judged on
/// the planned track (`plan.encounters`) and again on the audit's re-simulated one.
pub fn plan_search(planner: &PlanContext) -> Result<Plan, PlanError> {
    let started = Instant::now();
    let sp = SearchPlanner::new(planner);
    let (attempt, stats) = sp.attempt();
    let mut plan = attempt.audit(
        planner.scenario(),
        planner.vessel(),
        planner.domain_m(),
        planner.radius_m(),
    )?;
    let mut attempts = vec![format!(
        "search: {:?}, {} expansions, {} cells checked: {:?} ({})",
        stats.outcome, stats.expansions, stats.cells_checked, plan.status, plan.reason
    )];
    if plan.status != Status::Reached
        && planner.current_mps() == [0.0; 2]
        && planner.scenario().polygons.is_empty()
        && planner.start_order() == 0
    {
        // The step rule's choices are among the search's actions, but a budget can run out
        // before the search finds them: its audited plan, when it reaches, is the answer then,
        // and the plan says so. (It plans in still water among circles at the service speed: in
        // a known current, among polygons or from a slower engine order there is no fallback,
        // and the search's own failure is the answer.)
        let step = crate::step_rule::StepRulePlanner::new(planner).plan()?;
        attempts.extend(step.attempts.iter().map(|a| format!("step rule: {a}")));
        if step.status == Status::Reached {
            let search_reason = std::mem::take(&mut plan.reason);
            plan = step;
            plan.reason = format!(
                "{} (the step rule's plan: the search found none: {search_reason})",
                plan.reason
            );
        } else if let (Some(search), Some(step_rule)) = (&plan.failure, &step.failure) {
            let failure = FailureReason::FallbackFailed {
                search: Box::new(search.clone()),
                step_rule: Box::new(step_rule.clone()),
            };
            plan.fail(failure);
        } else {
            // Not reached without a failure reason: not made by this crate's planners.
            plan.reason = format!(
                "{}; the step rule, tried as a fallback, failed too: {}",
                plan.reason, step.reason
            );
        }
    }
    let track: Vec<TrackPoint> = plan
        .steps
        .iter()
        .flat_map(|s| s.track.iter().copied())
        .collect();
    let settings = &planner.scenario().settings.colregs;
    plan.encounters = colregs::evaluate(
        sp.world(),
        &track,
        plan.start_speed_mps(planner.speed_mps()),
        settings,
    );
    plan.attempts = attempts;
    plan.search = Some(stats);
    plan.plan_time_us = started.elapsed().as_micros();
    Ok(plan)
}
