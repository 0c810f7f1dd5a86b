//! Where a plan fails, whether any plan could have passed: the outer bound of every track the
//! own ship can sail (`cgtc_world::bounds::reach`, measured on its MMG model) against each
//! ship's domain sum about its predicted position and each obstacle grown by the clearance.
//! Where the bound lies wholly inside one of them at some time, the failure is no planner's:
//! the plan's reason says so ([`crate::FailureReason::Unavoidable`]). Not shown is not
//! "avoidable": the bound tests one circle at a time (the module `cgtc_world::bounds::reach`).

use cgtc_world::bounds::reach::{first_unavoidable, KeepOutCircle, ReachEnvelope, Unavoidable};
use cgtc_world::Scenario;
use nalgebra::Point2;

use crate::context::PlanContext;

/// The proof, for the context's scenario, that no track of the own ship keeps out of some
/// ship's domain sum or some grown obstacle; `None` where not shown. The own ship starts in
/// steady straight running at the library's speed (every plan does); a start at a slower
/// engine order is not tried (the ship may speed up, which the envelope does not hold).
///
/// Not tried in a current: the envelope bounds the track through the water, and the ships and
/// obstacles would have to be carried into the water's frame.
pub(crate) fn unavoidable(ctx: &PlanContext) -> Option<Unavoidable> {
    if ctx.start_order() != 0 || !ctx.scenario().settings.current.is_still() {
        return None;
    }
    let env = ReachEnvelope::shared(ctx.vessel(), ctx.speed_mps()).ok()?;
    prove(&env, ctx.scenario(), ctx.world())
}

fn prove(
    env: &ReachEnvelope,
    scenario: &Scenario,
    world: &cgtc_world::World,
) -> Option<Unavoidable> {
    let mut circles: Vec<KeepOutCircle<'_>> = Vec::new();
    for (j, (ship, target)) in scenario.ships.iter().zip(world.ships()).enumerate() {
        circles.push(KeepOutCircle {
            name: format!("the domain of ships[{j}] ({})", ship.name),
            radius_m: world.domain_sum_m(j),
            center_at: Box::new(move |t| target.position_at(t)),
        });
    }
    for (i, (obstacle, disc)) in scenario.obstacles.iter().zip(world.discs()).enumerate() {
        let center = disc.center;
        circles.push(KeepOutCircle {
            name: format!("obstacles[{i}] ({}) grown by the clearance", obstacle.name),
            radius_m: disc.radius_m + world.clearance_m(),
            center_at: Box::new(move |_| center),
        });
    }
    let own = &scenario.own_ship;
    let start = Point2::new(own.x_east_m, own.y_north_m);
    let d = &scenario.destination;
    let horizon = env.seconds_before_arrival(
        &start,
        &Point2::new(d.x_east_m, d.y_north_m),
        d.arrival_tolerance_m,
    );
    first_unavoidable(env, &start, own.heading_deg, horizon, &circles)
}
