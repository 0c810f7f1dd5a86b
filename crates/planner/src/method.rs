//! The one trait every planning method stands behind ([`Planner`]), and the methods' names
//! ([`PlannerKind`]). Below the methods, which implement it, and above the plans and the audit,
//! which it returns: a caller picks a method by name or by type and gets the same kind of
//! answer — an audited [`Plan`], reached only when its independent re-simulation passed.

use crate::attempt::Attempt;
use crate::error::PlanError;
use crate::plan::Plan;

/// A planning method bound to one scenario (through a [`crate::PlanContext`] or, for the grid
/// baseline, its own unit set): the search ([`crate::SearchPlanner`], the default everywhere),
/// the paper's step rule ([`crate::StepRulePlanner`]) and the grid baseline
/// ([`crate::GridPlanner`]).
///
/// ```
/// use cgtc_planner::{PlanContext, Planner, PlannerKind, SearchPlanner, Status, StepRulePlanner};
/// let ctx = PlanContext::new(
///     cgtc_planner::bundled_scenario("small-obstacle")?,
///     cgtc_cells::default_library()?,
///     "small obstacle",
/// )?;
/// let methods: [&dyn Planner; 2] = [&SearchPlanner::new(&ctx), &StepRulePlanner::new(&ctx)];
/// for m in methods {
///     let plan = m.plan()?;
///     assert_eq!(plan.status, Status::Reached, "{}: {}", m.kind().name(), plan.reason);
///     // The unaudited attempt claims only that it arrived; the plan was audited.
///     assert!(m.attempt().arrived());
///     assert!(plan.audit.as_ref().is_some_and(|a| a.passed));
/// }
/// assert_eq!(methods[0].kind(), PlannerKind::Search);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Planner {
    /// Which method this is.
    fn kind(&self) -> PlannerKind;

    /// Plans and audits: the plan is [`crate::Status::Reached`] only when the independent
    /// re-simulation of its rudder orders passed; otherwise it says why
    /// ([`Plan::failure`]). `Err` only for bad input.
    fn plan(&self) -> Result<Plan, PlanError>;

    /// One planning attempt with the method's first options, not audited (for benchmarks and
    /// comparisons): [`Attempt::audit`] is the only way from it to a plan.
    fn attempt(&self) -> Attempt;
}

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum PlannerKind {
    /// The paper's step rule on the circle grid (one step at a time).
    Step,
    /// The search over the circle grid in space and time, with COLREGs (the default).
    #[default]
    Search,
    /// The grid-based trajectory-unit baseline.
    Grid,
}

impl PlannerKind {
    /// The planner's name as the CLI and plan files write it.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Step => "step",
            PlannerKind::Search => "search",
            PlannerKind::Grid => "grid",
        }
    }
}

impl std::str::FromStr for PlannerKind {
    type Err = String;
    /// `search`, `step` (alias `cgtc`) or `grid`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "search" => Ok(PlannerKind::Search),
            "step" | "cgtc" => Ok(PlannerKind::Step),
            "grid" => Ok(PlannerKind::Grid),
            other => Err(format!(
                "unknown planner `{}`: one of search, step (alias cgtc), grid",
                other.escape_debug()
            )),
        }
    }
}
