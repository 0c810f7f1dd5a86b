//! The search behind the [`crate::method::Planner`] trait, and the context's way to it.

use super::*;

impl PlanContext {
    /// The search over this context ([`SearchPlanner::new`]).
    pub fn search(&self) -> SearchPlanner<'_> {
        SearchPlanner::new(self)
    }
}

impl crate::method::Planner for SearchPlanner<'_> {
    fn kind(&self) -> crate::method::PlannerKind {
        crate::method::PlannerKind::Search
    }

    fn plan(&self) -> Result<Plan, PlanError> {
        plan_search(self.planner)
    }

    fn attempt(&self) -> Attempt {
        SearchPlanner::attempt(self).0
    }
}
