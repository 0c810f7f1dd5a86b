//! The shortening search of static water: a plan still far longer than the provable lower
//! bound ([`cgtc_world::bounds::lower_bound`]) is searched for once more on distance alone.
//!
//! Why: the search's cost pays `turn_penalty_ratio` × R per steering action, so among dense
//! obstacles it may take a way round a whole cluster with three turns where a way through it
//! with nine is 15 % shorter. Past [`SearchSettings::shorten_above_ratio`] × the bound, the
//! distance is what a user notices; the shortening search buys it with turns.

use nalgebra::Point2;

use super::*;
use crate::bounds::{full_rudder_turn_radius_of_library, lower_bound};

impl Run {
    /// The plan's last track sample (where it arrives), if it has a plan.
    pub(super) fn end_point(&self) -> Option<Point2<f64>> {
        let (_, last, tail) = self.best.as_ref()?;
        match tail.last().and_then(|s| s.track.last()) {
            Some(p) => Some(p.point()),
            None => self.nodes.get(*last).map(|n| n.pose.point()),
        }
    }

    /// The rudder angles of the plan's steps, first to last (searched cells, then the
    /// completion's).
    fn rudders(&self) -> Vec<f64> {
        let Some((_, last, tail)) = self.best.as_ref() else {
            return Vec::new();
        };
        chain_to(&self.nodes, *last)
            .into_iter()
            .map(|n| self.nodes[n].rudder_deg)
            .chain(tail.iter().map(|s| s.rudder_deg))
            .collect()
    }
}

impl SearchPlanner<'_> {
    /// The shortening search, when the settings ask for it and the plan in `result` is longer
    /// than their ratio × the lower bound to its end: weight 1, no turn penalty and no rudder
    /// term, pruned by the plan's length, on at most `budget` expansions. Its plan's cost is
    /// given back under the plan's own cost function (distance, turn penalties, rudder term),
    /// so that the plan reports one cost whatever phase found it. `None`: not run.
    pub(super) fn shorten(
        &self,
        ctx: &mut Ctx<'_>,
        started: Instant,
        result: Option<&(SearchPhase, Run)>,
        budget: usize,
    ) -> Option<Run> {
        let ratio = self.settings.shorten_above_ratio?;
        let world = &self.world;
        if !world.ships().is_empty() || budget == 0 || world.discs().len() > SHORTEN_MAX_DISCS {
            return None;
        }
        let (_, first) = result?;
        let length = first.plan_length_m();
        let end = first.end_point()?;
        // The bound is never below the straight distance: a plan within the ratio of that
        // needs no bound (and no turning-circle simulations).
        if !length.is_finite() || length <= ratio * (end - ctx.start.point()).norm() {
            return None;
        }
        let p = self.planner;
        let radius_m = full_rudder_turn_radius_of_library(p.vessel(), p.library()).ok()?;
        let bound = lower_bound(
            world,
            &ctx.start.point(),
            ctx.start.heading_deg,
            &end,
            radius_m,
        )?;
        if length <= ratio * bound.bound_m {
            return None;
        }
        let (penalty_m, rudder_weight) = (ctx.penalty_m, ctx.rudder_weight);
        ctx.penalty_m = 0.0;
        ctx.rudder_weight = 0.0;
        let mut again = self.run(ctx, started, false, 1.0, budget, Some(length), None);
        ctx.penalty_m = penalty_m;
        ctx.rudder_weight = rudder_weight;
        let cost = again.plan_length_m()
            + again
                .rudders()
                .iter()
                .map(|r| self.steer_cost(ctx, *r))
                .sum::<f64>();
        if let Some(best) = again.best.as_mut() {
            best.0 = cost;
        }
        Some(again)
    }
}
