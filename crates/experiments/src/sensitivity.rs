//! How the grid/circle-grid comparison depends on the one free choice both planners share: the
//! cost of a turn. The grid's A* and the look-ahead are given the same penalty and re-run on the
//! seeded fields and the paper-like field; the tangent rule has no penalty (its plans are the
//! seeded fields').
//!
//! Public, as every experiment's module is: its `run` and result types are named through it
//! (`sensitivity::run`, `sensitivity::PenaltyRow`).

use std::fmt::Write as _;

use cgtc_planner::{GridPlanner, HeadingRule, PlanContext, Status, DEFAULT_TURN_PENALTY_RATIO};
use serde_json::{json, Value};

use crate::common::{median, plan_circle, with_rule};
use crate::multi_obstacle::{MultiObstacle, SCENARIO as PAPER_LIKE};
use crate::paper::PAPER_TABLE2;
use crate::seeded_fields::SeededFields;
use crate::{fields, Context, Result};

/// Turn penalties (fractions of R) of the sensitivity table.
pub const TURN_PENALTIES_R: [f64; 4] = [0.0, 0.25, 0.5, 1.0];

/// One turn penalty's results.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PenaltyRow {
    /// The penalty per steering action, a fraction of R (both planners).
    pub penalty_r: f64,
    /// Median look-ahead/grid steering ratio over the fields both reached (the grid steering).
    pub median_steering_ratio: f64,
    /// Median look-ahead/grid distance ratio over the same fields.
    pub median_distance_ratio: f64,
    /// Median tangent-rule/grid steering ratio over the fields the grid (steering) and the
    /// tangent rule reached.
    pub median_steering_ratio_tangent_rule: f64,
    /// The grid's steering count on the paper-like field.
    pub paper_like_grid_steering: usize,
    /// The grid's distance on the paper-like field (units of R).
    pub paper_like_grid_units: f64,
    /// The look-ahead's steering count on the paper-like field.
    pub paper_like_circle_steering: usize,
    /// The look-ahead's distance on the paper-like field (units of R).
    pub paper_like_circle_units: f64,
}

/// The turn-penalty sensitivity table, one row per [`TURN_PENALTIES_R`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TurnPenaltySensitivity {
    /// The rows, in the order of [`TURN_PENALTIES_R`] (the first is penalty 0).
    pub rows: Vec<PenaltyRow>,
}

/// Re-plans `fields` (their scenarios; the tangent rule's plans are taken from them) and the
/// paper-like field with each penalty. The grid's searches are not audited here (its
/// [`cgtc_planner::Attempt`]s), as only counts and distances are compared.
pub fn run(ctx: &Context, fields: &SeededFields) -> Result<TurnPenaltySensitivity> {
    let radius = ctx.radius_m();
    let mut rows = Vec::new();
    for ratio_r in TURN_PENALTIES_R {
        let mut u = ctx.units.clone();
        u.steering_penalty_ratio = ratio_r;
        let (mut st_r, mut di_r, mut ts_r) = (Vec::new(), Vec::new(), Vec::new());
        for f in &fields.fields {
            let (name, s) = (f.name.as_str(), &f.comparison.scenario);
            let p = PlanContext::new(s.clone(), ctx.library.clone(), name)?;
            let ga = GridPlanner::new(p.scenario(), p.vessel(), &u, name)?.attempt();
            let (arrived, gp) = (ga.arrived(), ga.summary());
            let c = plan_circle(ctx, &with_rule(s, HeadingRule::LookAhead, Some(ratio_r)))?;
            let t = &f.comparison.tangent_rule;
            if arrived && gp.steering_count > 0 {
                if c.status == Status::Reached {
                    st_r.push(c.summary.steering_count as f64 / gp.steering_count as f64);
                    di_r.push(c.summary.distance_m / gp.distance_m);
                }
                if t.status == Status::Reached {
                    ts_r.push(t.summary.steering_count as f64 / gp.steering_count as f64);
                }
            }
        }
        let pl_s = fields::scenario(PAPER_LIKE)?;
        let p = PlanContext::new(pl_s.clone(), ctx.library.clone(), PAPER_LIKE)?;
        let pl_attempt = GridPlanner::new(p.scenario(), p.vessel(), &u, PAPER_LIKE)?.attempt();
        let pl = pl_attempt.summary();
        let pc = plan_circle(
            ctx,
            &with_rule(&pl_s, HeadingRule::LookAhead, Some(ratio_r)),
        )?;
        rows.push(PenaltyRow {
            penalty_r: ratio_r,
            median_steering_ratio: median(st_r),
            median_distance_ratio: median(di_r),
            median_steering_ratio_tangent_rule: median(ts_r),
            paper_like_grid_steering: pl.steering_count,
            paper_like_grid_units: pl.distance_m / radius,
            paper_like_circle_steering: pc.summary.steering_count,
            paper_like_circle_units: pc.summary.distance_m / radius,
        });
    }
    Ok(TurnPenaltySensitivity { rows })
}

impl TurnPenaltySensitivity {
    /// The report's subsection "How the comparison depends on the cost of a turn"; its closing
    /// paragraph quotes the seeded fields' medians and the paper-like field's look-ahead plan.
    pub fn report(&self, fields: &SeededFields, multi: &MultiObstacle) -> String {
        let mut r = String::new();
        let _ = writeln!(r, "### How the comparison depends on the cost of a turn\n\nThe baseline minimises distance plus a penalty per steering action, and the look-ahead weighs a turn the same way; the penalty is our choice ({} R above, for both, fixed before the comparison). Both planners re-run with the same penalty; medians over the fields both reached, and the paper-like field:\n\n| turn penalty | median steering look-ahead/grid | median distance look-ahead/grid | median steering tangent rule/grid | paper-like field: grid steering / units | look-ahead steering / units |\n|---|---|---|---|---|---|", DEFAULT_TURN_PENALTY_RATIO);
        for row in &self.rows {
            let _ = writeln!(
                r,
                "| {} R | {:.2} | {:.3} | {:.2} | {} / {:.1} | {} / {:.1} |",
                row.penalty_r,
                row.median_steering_ratio,
                row.median_distance_ratio,
                row.median_steering_ratio_tangent_rule,
                row.paper_like_grid_steering,
                row.paper_like_grid_units,
                row.paper_like_circle_steering,
                row.paper_like_circle_units
            );
        }
        let Some(zero) = self.rows.first() else {
            return r;
        };
        let (ms, mc) = (
            fields.look_ahead.steering_ratio,
            fields.look_ahead.steering_cost_ratio,
        );
        let (tms, tmc) = (
            fields.tangent_rule.steering_ratio,
            fields.tangent_rule.steering_cost_ratio,
        );
        let c = &multi.comparison.look_ahead.summary;
        let _ = writeln!(r, "\nA grid search that minimises distance alone (penalty 0) steers {} times over {:.1} units on the paper-like field — close to the paper's grid ({} steerings, {} units). The more a turn costs, the fewer turns the grid makes for a little more distance, and the harder the paper's \"half\" becomes: the grid, a global search, can trade distance for turns anywhere on its path, while the circle grid decides one step at a time. The tangent rule alone tracks each obstacle's tangent continuously and turns again at every switch from one obstacle to the next: at the default penalty its median steering ratio is {tms:.2} ({}), the look-ahead's {ms:.2} ({}); total rudder Σ|δ| against the grid's: median {mc:.2} (look-ahead) and {tmc:.2} (tangent rule). Paired the other way — our default circle grid (look-ahead at {} R) against the distance-only grid, the one close to the paper's — the paper-like field's count is {} against {} ({:.2}).\n",
            zero.paper_like_grid_steering, zero.paper_like_grid_units, PAPER_TABLE2[0].1, PAPER_TABLE2[0].0,
            if tms > 1.0 { "it steers more often than the grid" } else if tms > 0.5 { "fewer turns than the grid but not half" } else { "half or fewer" },
            if ms > 1.0 { "more often than the grid" } else if ms > 0.5 { "no more often than the grid, but not half" } else { "half or fewer" },
            DEFAULT_TURN_PENALTY_RATIO, c.steering_count, zero.paper_like_grid_steering, c.steering_count as f64 / zero.paper_like_grid_steering as f64);
        r
    }

    /// `results.json`'s `turn_penalty_sensitivity`.
    pub fn to_json(&self) -> Value {
        Value::Array(
            self.rows
                .iter()
                .map(|row| json!({"penalty_r": row.penalty_r, "median_steering_ratio": row.median_steering_ratio, "median_distance_ratio": row.median_distance_ratio, "median_steering_ratio_tangent_rule": row.median_steering_ratio_tangent_rule, "paper_like_grid_steering": row.paper_like_grid_steering, "paper_like_grid_units": row.paper_like_grid_units, "paper_like_circle_steering": row.paper_like_circle_steering, "paper_like_circle_units": row.paper_like_circle_units}))
                .collect(),
        )
    }
}
