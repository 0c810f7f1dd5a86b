//! The fewest-turns look-ahead (`HeadingRule::LookAhead`) against geometry derived here, not
//! taken from the planner.

use std::f64::consts::PI;

use cgtc_planner::{
    audit, bundled_scenario, HeadingRule, Obstacle, Scenario, Status, StepReason,
    TANGENT_MARGIN_RATIO,
};

use crate::{free, independent_check, lib};

/// One obstacle of radius `r` centred on the straight line from the start (heading north) to a
/// destination `2 d` north.
fn one_obstacle(d: f64, r: f64) -> Scenario {
    let mut s = free(0.0, (0.0, 2.0 * d));
    s.obstacles.push(Obstacle {
        name: "disc".into(),
        x_east_m: 0.0,
        y_north_m: d,
        radius_m: r,
    });
    s
}

#[test]
fn a_hold_is_the_straight_zero_rudder_cell() {
    for relations in [
        cgtc_planner::Relations::Cells,
        cgtc_planner::Relations::Fitted,
    ] {
        let mut s = bundled_scenario("multi-obstacle").expect("bundled");
        s.settings.relations = relations;
        let plan = crate::plan_step(s, Some(lib()), "multi-obstacle").expect("plan");
        assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
        let holds: Vec<_> = plan
            .steps
            .iter()
            .filter(|st| matches!(st.reason, StepReason::LookAhead { hold: true, .. }))
            .collect();
        assert!(!holds.is_empty(), "{relations:?}: no hold step");
        for st in holds {
            assert_eq!(st.rudder_deg, 0.0);
            // Rule 1: the δ = 0 cell from steady running ends straight on the same heading;
            // laid from the state a turning cell ended in, it turns by that cell's residual
            // only (below 0.05°: a decaying end yaw rate |r| ≤ 1e-3 U/L, splice.rs).
            assert!(st.heading_change_deg.abs() < 0.05, "{st:?}");
        }
    }
}

/// Around one disc across the way the look-ahead makes the fewest turns a safe plan can make
/// (leave the line, come back to the destination: two), and its length lies between two
/// bounds derived from the geometry alone:
/// - below: the taut string around the disc grown by the clearance (no plan keeping the
///   clearance can be shorter), less the arrival tolerance;
/// - above: the two-leg polygon through the vertex where the tangents from the start and from
///   the destination to the disc grown by the planner's full tangent margin meet, plus the
///   overshoot of turning at the first cell end after the vertex instead of at it (at most one
///   cell radius R run on past the vertex, which lengthens the way by at most R (1 − cos φ),
///   φ the turn at the vertex, plus R² / (2 · leg)).
#[test]
fn around_one_disc_two_turns_and_a_length_between_the_geometric_bounds() {
    let (d, r) = (6000.0, 1200.0);
    let s = one_obstacle(d, r);
    let clearance = s.settings.clearance_m;
    let radius = lib().settings().radius_m;
    let plan = crate::plan_step(s.clone(), Some(lib()), "one disc").expect("plan");
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert!(independent_check(&s, &plan, radius).is_empty());
    assert_eq!(plan.summary.steering_count, 2, "{:#?}", plan.summary);
    let rho = r + clearance;
    let taut = 2.0 * (d * d - rho * rho).sqrt() + rho * (PI - 2.0 * (rho / d).acos());
    let tol = s.destination.arrival_tolerance_m;
    // The full margin: clearance, the buffer for the whole route (1 % R + 0.2 % of 1.5 × the
    // straight distance, the audit's stitching bound) and the tangent margin (0.1 R).
    let margin = clearance
        + audit::MAX_STITCH_ERROR_RATIO * radius
        + audit::STITCH_DRIFT_RATIO * 1.5 * 2.0 * d
        + TANGENT_MARGIN_RATIO * radius;
    let half_turn = ((r + margin) / d).asin();
    let leg = d / half_turn.cos();
    let polygon = 2.0 * leg;
    let overshoot = radius * (1.0 - (2.0 * half_turn).cos()) + radius * radius / (2.0 * leg);
    let len = plan.summary.distance_m;
    assert!(
        len >= taut - tol,
        "{len:.1} m shorter than the taut string {taut:.1} m"
    );
    assert!(
        len <= polygon + overshoot,
        "{len:.1} m longer than the two-leg bound {:.1} m",
        polygon + overshoot
    );
}

/// On the paper-like field the look-ahead needs fewer steering actions than the paper's tangent
/// rule, on a path at most one turn penalty per saved turn longer (what its cost allows).
#[test]
fn on_the_paper_like_field_fewer_turns_than_the_tangent_rule() {
    let s = bundled_scenario("multi-obstacle").expect("bundled");
    let radius = lib().settings().radius_m;
    let mut t = s.clone();
    t.settings.heading_rule = HeadingRule::Tangent;
    let la = crate::plan_step(s.clone(), Some(lib()), "look-ahead").expect("plan");
    let tr = crate::plan_step(t, Some(lib()), "tangent").expect("plan");
    assert_eq!(la.status, Status::Reached);
    assert_eq!(tr.status, Status::Reached);
    let domain = s.own_ship.domain_radius_m.unwrap_or(radius);
    assert!(independent_check(&s, &la, domain).is_empty());
    let saved = tr.summary.steering_count as f64 - la.summary.steering_count as f64;
    assert!(saved >= 1.0, "{:?} vs {:?}", la.summary, tr.summary);
    let allowed = saved * s.settings.turn_penalty_ratio * radius;
    assert!(
        la.summary.distance_m <= tr.summary.distance_m + allowed,
        "{:.0} m vs {:.0} m + {allowed:.0} m",
        la.summary.distance_m,
        tr.summary.distance_m
    );
}
