//! The unaudited result of one planning attempt, and the audit as the only way from it to a
//! [`Plan`].

use crate::failure::FailureReason;
use crate::plan::{Plan, Status, Step, Summary};

/// A plan as one planning attempt made it, before its audit.
///
/// It never claims "reached": [`Attempt::arrived`] says only that the planner's own checks
/// brought it to the destination. [`Attempt::audit`], the only way from an attempt to a
/// [`Plan`], re-simulates it independently and returns a reached plan only if that audit
/// passes. (Every planner's `plan` runs its attempts through it.)
#[derive(Debug, Clone, PartialEq)]
pub struct Attempt {
    /// The unaudited plan: `status` Reached means arrived, `audit` is `None`.
    plan: Plan,
}

impl Attempt {
    /// Wraps an unaudited plan.
    pub(crate) fn new(plan: Plan) -> Attempt {
        debug_assert!(plan.audit.is_none());
        Attempt { plan }
    }

    /// True when the planner's own checks brought the attempt to the destination.
    pub fn arrived(&self) -> bool {
        self.plan.status == Status::Reached
    }

    /// Why the attempt ended so.
    pub fn reason(&self) -> &str {
        &self.plan.reason
    }

    /// Why the attempt failed (`None` when it arrived); its `Display` is [`Attempt::reason`].
    pub fn failure(&self) -> Option<&FailureReason> {
        self.plan.failure()
    }

    /// The steps.
    pub fn steps(&self) -> &[Step] {
        &self.plan.steps
    }

    /// Plan-wide figures of the steps.
    pub fn summary(&self) -> &Summary {
        &self.plan.summary
    }

    /// What the search did (search planner only).
    pub fn search_stats(&self) -> Option<&crate::stats::SearchStats> {
        self.plan.search.as_ref()
    }

    /// The attempt's rudder schedule ([`Plan::rudder_schedule`]).
    pub fn rudder_schedule(&self) -> cgtc_mmg::RudderSchedule {
        self.plan.rudder_schedule()
    }

    /// The audit ([`crate::audit::audit`]): the plan, reached only when the attempt arrived and
    /// the re-simulated track passes every check; otherwise failed, with the audit's failures
    /// as the reason. `domain_m` is the own domain radius and `radius_m` the cell radius R.
    pub fn audit(
        self,
        scenario: &cgtc_world::Scenario,
        vessel: &cgtc_mmg::Vessel,
        domain_m: f64,
        radius_m: f64,
    ) -> Result<Plan, crate::error::PlanError> {
        let mut plan = self.plan;
        if plan.steps.is_empty() {
            if plan.status == Status::Reached {
                plan.fail(FailureReason::NothingPlanned);
            }
            return Ok(plan);
        }
        let report = crate::audit::audit(scenario, vessel, &plan, domain_m, radius_m)?;
        if plan.status == Status::Reached && !report.passed {
            plan.fail(FailureReason::AuditFailed {
                failures: report.failures.clone(),
            });
        }
        plan.audit = Some(report);
        Ok(plan)
    }
}
