//! [`FailureReason`]: why a plan failed, as a value a caller can match on. Its `Display` is the
//! plan's `reason` text (plan.json, the CLI's line), so that the text is written in one place.

use std::fmt;

/// Why a plan (or an attempt) did not reach: the planner that stopped and what stopped it.
///
/// [`crate::Plan::failure`] gives it for a failed plan; its `Display` is the plan's `reason`.
/// Numbers in it are the settings or counts the planner stopped at, never a measured time, so
/// the same inputs give the same reason.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FailureReason {
    /// The step rule ran out of its time budget (`settings.max_plan_time_ms`).
    TimeBudget {
        /// The budget (ms).
        max_plan_time_ms: u64,
    },
    /// The step rule found no rudder angle whose cell stays clear, from this pose.
    NoSafeCell {
        /// Where the ship was, east (m).
        x_east_m: f64,
        /// Where the ship was, north (m).
        y_north_m: f64,
        /// Its heading (deg).
        heading_deg: f64,
        /// The time (s).
        t_s: f64,
    },
    /// The step rule laid `settings.max_steps` cells without arriving.
    StepLimit {
        /// The step limit (cells).
        max_steps: usize,
    },
    /// The step rule's alternatives were not tried (an empty list of alternatives).
    NoAlternativeTried,
    /// The cell library has no δ = 0 cell, which the search's straight runs are made of.
    NoStraightCell,
    /// The search ran out of its time budget (`settings.search.max_time_ms`) without a plan.
    SearchTimeBudget {
        /// The budget (ms).
        max_time_ms: u64,
        /// Nodes expanded by then.
        expansions: usize,
    },
    /// The search ran out of its expansion budget (`settings.search.max_expansions`).
    SearchExpansionBudget {
        /// Nodes expanded.
        expansions: usize,
    },
    /// The search ran out of its expansion budget, and some of its paths had been cut at the
    /// step limit (`settings.max_steps`): the limit, not the budget, may be what keeps every way
    /// out.
    SearchExpansionBudgetAtStepLimit {
        /// The step limit (cells).
        max_steps: usize,
        /// Nodes expanded.
        expansions: usize,
    },
    /// The search's open list ran empty, some paths cut at the step limit
    /// (`settings.max_steps`).
    SearchStepLimit {
        /// The step limit (cells).
        max_steps: usize,
        /// Nodes expanded.
        expansions: usize,
    },
    /// The search's open list ran empty: the lattice holds no safe way.
    SearchExhausted {
        /// Nodes expanded.
        expansions: usize,
    },
    /// The search failed, and the step rule tried after it failed too.
    FallbackFailed {
        /// Why the search failed.
        search: Box<FailureReason>,
        /// Why the step rule failed.
        step_rule: Box<FailureReason>,
    },
    /// The grid baseline starts only on one of its eight headings (multiples of 45°).
    GridStartHeading {
        /// The own ship's start heading (deg).
        heading_deg: f64,
    },
    /// The destination is farther from the nearest grid node than the arrival tolerance.
    GridOffGrid {
        /// Distance from the destination to the nearest grid node (m).
        distance_m: f64,
        /// The destination's arrival tolerance (m).
        arrival_tolerance_m: f64,
    },
    /// The grid baseline's A* found no safe unit sequence: its lattice holds none.
    GridExhausted {
        /// Nodes expanded.
        expansions: usize,
    },
    /// The grid baseline's A* ran out of its expansion budget.
    GridBudget {
        /// The budget (expansions, [`crate::GridPlanner`]'s fixed limit).
        max_expansions: usize,
        /// Nodes expanded.
        expansions: usize,
    },
    /// An attempt without steps: nothing to audit, nothing reached.
    NothingPlanned,
    /// The planner failed, and no planner could have passed: every track the ship can sail
    /// enters one keep-out circle (`cgtc_world::bounds::reach`; [`crate::Plan::failure`]).
    Unavoidable {
        /// Why the planner stopped.
        planner: Box<FailureReason>,
        /// The proof: the circle, the time, how far the ship's reach extends in it.
        proof: cgtc_world::bounds::reach::Unavoidable,
    },
    /// The planner arrived, but the independent re-simulation failed a check.
    AuditFailed {
        /// What failed, one line each ([`crate::AuditReport::failures`]).
        failures: Vec<String>,
    },
}

impl fmt::Display for FailureReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use FailureReason as R;
        match self {
            R::TimeBudget { max_plan_time_ms } => write!(
                f,
                "budget exceeded: no plan within the time budget of {max_plan_time_ms} ms (settings.max_plan_time_ms)"
            ),
            R::NoSafeCell {
                x_east_m,
                y_north_m,
                heading_deg,
                t_s,
            } => write!(
                f,
                "no safe cell from ({x_east_m:.0}, {y_north_m:.0}) heading {heading_deg:.1}° at t = {t_s:.0} s: every rudder angle enters an obstacle or a ship domain"
            ),
            R::StepLimit { max_steps } => write!(
                f,
                "not at the destination after the step limit of {max_steps} cells"
            ),
            R::NoAlternativeTried => f.write_str("no alternative was tried"),
            R::NoStraightCell => f.write_str("the cell library has no δ = 0 cell"),
            R::SearchTimeBudget {
                max_time_ms,
                expansions,
            } => write!(
                f,
                "budget exceeded: no plan within the time budget of {max_time_ms} ms (settings.search.max_time_ms), {expansions} expansions"
            ),
            R::SearchExpansionBudget { expansions } => write!(
                f,
                "budget exceeded: no plan within {expansions} expansions (settings.search.max_expansions)"
            ),
            R::SearchExpansionBudgetAtStepLimit {
                max_steps,
                expansions,
            } => write!(
                f,
                "budget exceeded: no plan within {expansions} expansions (settings.search.max_expansions), with paths cut at the step limit of {max_steps} cells (settings.max_steps): the step limit may be what keeps every way out"
            ),
            R::SearchStepLimit {
                max_steps,
                expansions,
            } => write!(
                f,
                "no safe plan within the step limit of {max_steps} cells (settings.max_steps): the open list ran empty after {expansions} expansions"
            ),
            R::SearchExhausted { expansions } => write!(
                f,
                "the search lattice holds no safe way: the open list ran empty after {expansions} expansions"
            ),
            R::FallbackFailed { search, step_rule } => write!(
                f,
                "{search}; the step rule, tried as a fallback, failed too: {step_rule}"
            ),
            R::GridStartHeading { heading_deg } => write!(
                f,
                "the grid planner starts only on one of its eight headings (multiples of 45°), not {heading_deg}°"
            ),
            R::GridOffGrid {
                distance_m,
                arrival_tolerance_m,
            } => write!(
                f,
                "the destination is {distance_m:.0} m from the nearest grid node (arrival tolerance {arrival_tolerance_m} m): the grid cannot reach it"
            ),
            R::GridExhausted { expansions } => write!(
                f,
                "the A* search found no safe unit sequence to the grid node nearest the destination: the lattice holds none ({expansions} expansions)"
            ),
            R::GridBudget {
                max_expansions,
                expansions,
            } => write!(
                f,
                "the A* search found no safe unit sequence to the grid node nearest the destination within its budget of {max_expansions} expansions ({expansions} expansions)"
            ),
            R::NothingPlanned => {
                f.write_str("nothing was planned: an attempt without steps reaches nothing")
            }
            R::Unavoidable { planner, proof } => write!(f, "{planner}; {proof}"),
            R::AuditFailed { failures } => {
                write!(f, "the audit failed: {}", failures.join("; "))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::FailureReason as R;

    /// The text of each reason, as plan.json and the CLI have always written it.
    fn check(reason: R, expected: &str) {
        assert_eq!(reason.to_string(), expected);
    }

    #[test]
    fn messages() {
        check(
            R::TimeBudget { max_plan_time_ms: 60_000 },
            "budget exceeded: no plan within the time budget of 60000 ms (settings.max_plan_time_ms)",
        );
        check(
            R::NoSafeCell { x_east_m: 12.4, y_north_m: -0.4, heading_deg: 30.04, t_s: 0.0 },
            "no safe cell from (12, -0) heading 30.0° at t = 0 s: every rudder angle enters an obstacle or a ship domain",
        );
        check(
            R::StepLimit { max_steps: 200 },
            "not at the destination after the step limit of 200 cells",
        );
        check(
            R::SearchExpansionBudget { expansions: 7 },
            "budget exceeded: no plan within 7 expansions (settings.search.max_expansions)",
        );
        check(
            R::SearchExpansionBudgetAtStepLimit { max_steps: 13, expansions: 7 },
            "budget exceeded: no plan within 7 expansions (settings.search.max_expansions), with paths cut at the step limit of 13 cells (settings.max_steps): the step limit may be what keeps every way out",
        );
        check(
            R::GridStartHeading { heading_deg: 30.5 },
            "the grid planner starts only on one of its eight headings (multiples of 45°), not 30.5°",
        );
        check(
            R::GridOffGrid { distance_m: 301.6, arrival_tolerance_m: 150.0 },
            "the destination is 302 m from the nearest grid node (arrival tolerance 150 m): the grid cannot reach it",
        );
        check(
            R::AuditFailed {
                failures: vec!["a".into(), "b".into()],
            },
            "the audit failed: a; b",
        );
        check(
            R::FallbackFailed {
                search: Box::new(R::SearchExhausted { expansions: 3 }),
                step_rule: Box::new(R::StepLimit { max_steps: 2 }),
            },
            "the search lattice holds no safe way: the open list ran empty after 3 expansions; the step rule, tried as a fallback, failed too: not at the destination after the step limit of 2 cells",
        );
    }
}
