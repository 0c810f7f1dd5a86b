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
//! tangent of the shortest way round the grown discs ([`crate::bounds::GoalDistances`]), and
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
//! the COLREGs penalties of [`crate::colregs`] (each weighted in R), judged per cell as the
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

use cgtc_cells::{Cell, Pose, WorldCell};
use cgtc_mmg::frame::{bearing_rad, rad_to_deg, wrap_180_deg};

use crate::bounds::GoalDistances;
use crate::colregs::{self, ColregsSettings, EncounterKind};
use crate::error::PlanError;
use crate::plan::{Attempt, Plan, Status, Step, StepReason};
use crate::planner::{Planner, PLANNING_BUFFER_RATIO, TANGENT_MARGIN_RATIO};
use crate::sight::Circle;
use crate::world::{track_length_m, World};

mod actions;
mod lattice;
mod rules;
mod settings;

use lattice::{FanCell, Key, KeyBuild, Node, Open, Run, ROOT};
use rules::Rules;
pub use settings::{
    SearchOutcome, SearchPhase, SearchSettings, SearchStats, ALTERATION_PLANNING_MARGIN_DEG,
    DEFAULT_FALLBACK_WEIGHT, DEFAULT_MOVING_WEIGHT, DEFAULT_STATIC_WEIGHT,
    FOCUSED_BLOCKING_CIRCLES, GOAL_GRAPH_MAX_DISCS,
};

/// The search planner of one scenario, over a [`Planner`]'s library and vessel.
#[derive(Debug)]
pub struct SearchPlanner<'a> {
    planner: &'a Planner,
    world: World,
    settings: SearchSettings,
    colregs: ColregsSettings,
}

struct Ctx<'a> {
    fan: Vec<FanCell>,
    /// The δ = 0 cell, for the straight runs of the completions.
    zero: Cell,
    /// Library cell indices by |δ|, the arrival's order of preference.
    arrival_order: Vec<usize>,
    rules: Rules,
    penalty_m: f64,
    thr_deg: f64,
    r_m: f64,
    speed_mps: f64,
    buffer0_m: f64,
    circles: Vec<Circle>,
    /// The shortest ways to the destination among the discs grown by the clearance and the
    /// least buffer, when there are few enough discs ([`GOAL_GRAPH_MAX_DISCS`]).
    graph: Option<GoalDistances>,
    planner: &'a Planner,
}

impl<'a> SearchPlanner<'a> {
    /// A search planner for `planner`'s scenario with the scenario's search and COLREGs settings.
    pub fn new(planner: &'a Planner) -> SearchPlanner<'a> {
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
        let lib = p.library();
        let sc = p.scenario();
        let r_m = p.radius_m();
        let (lo, hi) = lib.heading_range_deg();
        let mut fan: Vec<FanCell> = Vec::new();
        for &d in &self.settings.fan_deg {
            let rudder = if d == 0.0 {
                0.0
            } else if d <= lo || d >= hi {
                if d < 0.0 {
                    lib.rudder_min_deg
                } else {
                    lib.rudder_max_deg
                }
            } else {
                p.rudder_for_heading(d).0
            };
            if fan.iter().any(|f| (f.rudder_deg - rudder).abs() < 1e-9) {
                continue;
            }
            if let Ok(c) = lib.interpolate(rudder) {
                fan.push(FanCell::new(rudder, c));
            }
        }
        let o = &sc.own_ship;
        let start = Pose {
            x_east_m: o.x_east_m,
            y_north_m: o.y_north_m,
            heading_deg: o.heading_deg,
        };
        let classes: Vec<(EncounterKind, f64, f64)> = (0..self.world.ships().len())
            .map(|j| {
                colregs::classify(
                    &self.world,
                    j,
                    &start.point(),
                    start.heading_deg,
                    p.speed_mps(),
                    &self.colregs,
                )
            })
            .collect();
        let kinds = classes.iter().map(|c| c.0).collect();
        let margin =
            sc.settings.clearance_m + PLANNING_BUFFER_RATIO * r_m + TANGENT_MARGIN_RATIO * r_m;
        let Ok(zero) = lib.interpolate(0.0) else {
            return (
                p.finish_plan(
                    Vec::new(),
                    Status::Failed,
                    "the cell library has no δ = 0 cell".into(),
                ),
                SearchStats {
                    expansions: 0,
                    cells_checked: 0,
                    outcome: SearchOutcome::Exhausted,
                    cost: None,
                    phase: SearchPhase::Weighted,
                },
            );
        };
        let mut arrival_order: Vec<usize> = (0..lib.cells.len()).collect();
        arrival_order.sort_by(|&a, &b| {
            lib.cells[a]
                .rudder_deg
                .abs()
                .total_cmp(&lib.cells[b].rudder_deg.abs())
        });
        let ctx = Ctx {
            fan,
            zero,
            arrival_order,
            rules: Rules {
                enabled: self.colregs.enabled,
                kinds,
                classes,
                start: start.point(),
                psi0_deg: start.heading_deg,
                speed_mps: p.speed_mps(),
                settings: self.colregs.clone(),
                r_m,
            },
            penalty_m: sc.settings.turn_penalty_ratio * r_m,
            thr_deg: sc.settings.steering_threshold_deg,
            r_m,
            speed_mps: p.speed_mps(),
            buffer0_m: PLANNING_BUFFER_RATIO * r_m,
            circles: self
                .world
                .discs()
                .iter()
                .map(|d| Circle {
                    center: d.center,
                    radius_m: d.radius_m + margin,
                })
                .collect(),
            graph: None,
            planner: p,
        };
        let dest = self.world.destination();
        let tol = self.world.arrival_tolerance_m();
        let mut ctx = ctx;
        let grown: Vec<Circle> = self
            .world
            .discs()
            .iter()
            .map(|d| Circle {
                center: d.center,
                radius_m: d.radius_m + sc.settings.clearance_m + ctx.buffer0_m,
            })
            .collect();
        // Subtracting the tolerance from a distance to the destination bounds the way to the
        // tolerance disc only when no grown disc reaches into it.
        let tolerance_clear = grown
            .iter()
            .all(|c| (c.center - dest).norm() >= c.radius_m + tol);
        if self.settings.visibility_graph
            && !grown.is_empty()
            && grown.len() <= GOAL_GRAPH_MAX_DISCS
            && tolerance_clear
        {
            ctx.graph = GoalDistances::new(&dest, &grown);
        }
        let ctx = ctx;
        // Heuristic: the straight distance less the tolerance, plus one turn penalty where the
        // destination cannot be reached without a steering action: the cells below the
        // steering threshold turn by at most `theta_free` each, one per R of the way.
        let moving = !self.world.ships().is_empty();
        let thr = sc.settings.steering_threshold_deg;
        let ctx_penalty = sc.settings.turn_penalty_ratio * r_m;
        let theta_free = [-thr, thr]
            .iter()
            .filter_map(|d| {
                lib.angles(d.clamp(lib.rudder_min_deg, lib.rudder_max_deg))
                    .ok()
            })
            .map(|(t, _)| t.abs())
            .fold(0.0f64, f64::max);
        let weight = self.settings.heuristic_weight.unwrap_or(if moving {
            DEFAULT_MOVING_WEIGHT
        } else {
            DEFAULT_STATIC_WEIGHT
        });
        let h = |pose: &Pose| {
            let q = pose.point();
            let dist = (dest - q).norm();
            if dist <= tol {
                return 0.0;
            }
            let rel = wrap_180_deg(rad_to_deg(bearing_rad(&q, &dest)) - pose.heading_deg).abs();
            let cells = (dist / r_m).ceil() + 1.0;
            let free = cells * theta_free + rad_to_deg((tol / dist).min(1.0).asin());
            let turn = if rel > free { ctx_penalty } else { 0.0 };
            let around = ctx
                .graph
                .as_ref()
                .map_or(0.0, |g| g.lower_bound_m(&q) - tol);
            (dist - tol + turn).max(around)
        };
        let xy = self.settings.xy_bucket_ratio * r_m;
        let key = |n: &Node| {
            let hd = cgtc_mmg::frame::wrap_360_deg(n.pose.heading_deg);
            (
                (n.pose.x_east_m / xy).floor() as i64,
                (n.pose.y_north_m / xy).floor() as i64,
                (hd / self.settings.heading_bucket_deg).floor() as i64,
                if moving {
                    (n.t_s / self.settings.time_bucket_s).floor() as i64
                } else {
                    0
                },
                n.acted,
            )
        };
        let max_steps = sc.settings.max_steps;
        // One search; `strict` prunes every edge and completion that breaks a rule.
        let run = |strict: bool, weight: f64, budget: usize| -> Run {
            let mut nodes: Vec<Node> = vec![Node {
                pose: start,
                t_s: 0.0,
                g: 0.0,
                sailed_m: 0.0,
                parent: ROOT,
                rudder_deg: 0.0,
                reason: StepReason::Goal,
                acted: 0,
                depth: 0,
            }];
            let mut closed: HashSet<Key, KeyBuild> = HashSet::default();
            let mut best_g: HashMap<Key, f64, KeyBuild> = HashMap::default();
            let mut open = BinaryHeap::new();
            open.push(Open {
                f: weight * h(&start),
                g: 0.0,
                id: 0,
            });
            let mut best: Option<(f64, usize, Vec<Step>)> = None;
            let (mut expansions, mut checked) = (0usize, 0usize);
            let mut outcome = SearchOutcome::Exhausted;
            let mut timed_out = false;
            let mut depth_limited = false;
            while let Some(Open { f, id, .. }) = open.pop() {
                if let Some((c, _, _)) = &best {
                    if *c <= (1.0 + self.settings.suboptimality) * f + tol {
                        outcome = SearchOutcome::Found;
                        break;
                    }
                }
                let k = key(&nodes[id]);
                if !closed.insert(k) {
                    continue;
                }
                let out_of_time =
                    started.elapsed().as_millis() > u128::from(self.settings.max_time_ms);
                if expansions >= budget || out_of_time {
                    outcome = SearchOutcome::BudgetExceeded;
                    timed_out = out_of_time;
                    break;
                }
                expansions += 1;
                let node = nodes[id].clone();
                // Analytic expansion.
                let goal = p.goal_choice(&node.pose);
                if let Some((cost, steps, _)) = self
                    .complete(&ctx, &node, &goal, max_steps - node.depth.min(max_steps))
                    .filter(|c| !strict || !c.2)
                {
                    checked += 1;
                    let total = node.g + cost;
                    if best.as_ref().is_none_or(|b| total < b.0) {
                        best = Some((total, id, steps));
                    }
                }
                if node.depth + 1 >= max_steps {
                    depth_limited = true;
                    continue;
                }
                let buffer = self.buffer(&ctx, node.sailed_m + r_m);
                let mut tries: Vec<(f64, Option<WorldCell>, Pose, f64, f64, StepReason)> =
                    Vec::new();
                for fc in &ctx.fan {
                    checked += 1;
                    let c = node.pose.to_world(fc.center_x_m, fc.center_y_m);
                    let t1 = node.t_s + fc.cell.duration_s;
                    // The coarse test first: a fan cell whose circle is clear needs no laying
                    // unless the rules must see its track.
                    let coarse = self
                        .world
                        .circle_is_clear(&c, fc.radius_m, node.t_s, t1, buffer);
                    let laid = (!coarse || ctx.rules.active()).then(|| fc.cell.lay_at(&node.pose));
                    if let Some(w) = laid.as_ref().filter(|_| !coarse) {
                        if !self.world.track_is_clear_with(
                            &w.track,
                            Some(&fc.allow),
                            node.t_s,
                            buffer,
                        ) {
                            continue;
                        }
                    }
                    let end = node.pose.to_world(fc.cell.end_x_m, fc.cell.end_y_m);
                    let end = Pose {
                        x_east_m: end.x,
                        y_north_m: end.y,
                        heading_deg: node.pose.heading_deg + fc.cell.heading_change_deg,
                    };
                    let reason = StepReason::SearchFan {
                        heading_change_deg: fc.cell.heading_change_deg,
                    };
                    tries.push((
                        fc.rudder_deg,
                        laid,
                        end,
                        fc.length_m,
                        fc.cell.duration_s,
                        reason,
                    ));
                }
                for (rudder, cell, reason) in self.actions(&ctx, &node, &goal) {
                    checked += 1;
                    if !self.world.track_is_clear(&cell.track, node.t_s, buffer) {
                        continue;
                    }
                    let len = track_length_m(&cell.track);
                    let (end, dur) = (cell.end, cell.duration_s);
                    tries.push((rudder, Some(cell), end, len, dur, reason));
                }
                for (rudder, cell, end, len, duration_s, reason) in tries {
                    let (rule_cost, acted) = if let Some(cell) = cell.filter(|_| ctx.rules.active())
                    {
                        ctx.rules.cost(
                            &self.world,
                            node.acted,
                            &cell.track,
                            node.t_s,
                            node.pose.heading_deg,
                            end.heading_deg,
                        )
                    } else {
                        (0.0, node.acted)
                    };
                    if strict && rule_cost > 0.0 {
                        continue;
                    }
                    let g = node.g + len + self.steer_cost(&ctx, rudder) + rule_cost;
                    let child = Node {
                        pose: end,
                        t_s: node.t_s + duration_s,
                        g,
                        sailed_m: node.sailed_m + len,
                        parent: id,
                        rudder_deg: rudder,
                        reason,
                        acted,
                        depth: node.depth + 1,
                    };
                    let ck = key(&child);
                    if closed.contains(&ck) || best_g.get(&ck).is_some_and(|b| *b <= g) {
                        continue;
                    }
                    best_g.insert(ck, g);
                    let f = g + weight * h(&child.pose);
                    nodes.push(child);
                    open.push(Open {
                        f,
                        g,
                        id: nodes.len() - 1,
                    });
                }
            }
            Run {
                nodes,
                best,
                expansions,
                checked,
                outcome,
                timed_out,
                depth_limited,
            }
        };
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
            let r = run(strict, w, budget);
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
                SearchOutcome::BudgetExceeded if timed_out => format!(
                    "budget exceeded: no plan within the time budget of {} ms (settings.search.max_time_ms), {expansions} expansions",
                    self.settings.max_time_ms
                ),
                SearchOutcome::BudgetExceeded => format!(
                    "budget exceeded: no plan within {expansions} expansions (settings.search.max_expansions)"
                ),
                _ if depth_limited => format!(
                    "no safe plan within the step limit of {max_steps} cells (settings.max_steps): the open list ran empty after {expansions} expansions"
                ),
                _ => format!(
                    "the search lattice holds no safe way: the open list ran empty after {expansions} expansions"
                ),
            };
            return (
                p.finish_plan(Vec::new(), Status::Failed, reason),
                stats(outcome, None),
            );
        };
        let mut chain = Vec::new();
        let mut cur = last;
        while cur != ROOT && nodes[cur].parent != ROOT {
            chain.push(cur);
            cur = nodes[cur].parent;
        }
        chain.reverse();
        let mut steps: Vec<Step> = Vec::new();
        for &n in &chain {
            let node = &nodes[n];
            let parent = &nodes[node.parent];
            let Ok(cell) = lib.generate(&parent.pose, node.rudder_deg) else {
                continue;
            };
            steps.push(p.step_from(&cell, parent.t_s, node.reason.clone(), false));
        }
        steps.extend(tail);
        let plan = p.finish_plan(
            steps,
            Status::Reached,
            format!("arrived (search: {expansions} expansions, cost {cost:.0})"),
        );
        (plan, stats(SearchOutcome::Found, Some(cost)))
    }

    fn steer_cost(&self, ctx: &Ctx<'_>, rudder: f64) -> f64 {
        let turn = if rudder.abs() >= ctx.thr_deg {
            ctx.penalty_m
        } else {
            0.0
        };
        turn + self.settings.rudder_weight * ctx.r_m * rudder.abs()
    }
}

/// Plans `planner`'s scenario with the search and audits the plan; the encounters are judged on
/// the planned track (`plan.encounters`) and again on the audit's re-simulated one.
pub fn plan_search(planner: &Planner) -> Result<Plan, PlanError> {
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
    if plan.status != Status::Reached {
        // The step rule's choices are among the search's actions, but a budget can run out
        // before the search finds them: its audited plan, when it reaches, is the answer then,
        // and the plan says so.
        let step = planner.plan()?;
        attempts.extend(step.attempts.iter().map(|a| format!("step rule: {a}")));
        if step.status == Status::Reached {
            let search_reason = std::mem::take(&mut plan.reason);
            plan = step;
            plan.reason = format!(
                "{} (the step rule's plan: the search found none: {search_reason})",
                plan.reason
            );
        } else {
            plan.reason = format!(
                "{}; the step rule, tried as a fallback, failed too: {}",
                plan.reason, step.reason
            );
        }
    }
    let track: Vec<[f64; 5]> = plan
        .steps
        .iter()
        .flat_map(|s| s.track.iter().copied())
        .collect();
    let settings = &planner.scenario().settings.colregs;
    plan.encounters = colregs::evaluate(sp.world(), &track, planner.speed_mps(), settings);
    plan.attempts = attempts;
    plan.search = Some(stats);
    plan.plan_time_us = started.elapsed().as_micros();
    Ok(plan)
}
