//! The plan's rudder schedule: no commands for the rounding-level rudders of open-water cells
//! (issue 13: they doubled the schedule and, with a linear lookup, made long routes quadratic).

use cgtc_planner::plan_scenario;
use cgtc_planner::NEGLIGIBLE_RUDDER_DEG;

use crate::{free, lib};

#[test]
fn an_open_water_route_has_no_commands_for_negligible_rudders() {
    let l = lib();
    // Straight north, 30 R: every cell after the first is a straight open-water cell.
    let plan = plan_scenario(
        free(0.0, (0.0, 30.0 * l.settings().radius_m)),
        Some(l),
        "open",
    )
    .expect("plan");
    let schedule = plan.rudder_schedule();
    let steering = plan
        .steps
        .iter()
        .filter(|s| s.rudder_deg.abs() >= NEGLIGIBLE_RUDDER_DEG)
        .count();
    assert!(plan.steps.len() >= 25, "{} steps", plan.steps.len());
    assert!(
        schedule.commands.len() <= 2 * steering,
        "{} commands for {steering} steering steps of {}",
        schedule.commands.len(),
        plan.steps.len()
    );
    assert!(schedule
        .commands
        .iter()
        .all(|c| c.rudder_deg == 0.0 || c.rudder_deg.abs() >= NEGLIGIBLE_RUDDER_DEG));
    assert!(plan.audit.as_ref().is_some_and(|a| a.passed));
}
