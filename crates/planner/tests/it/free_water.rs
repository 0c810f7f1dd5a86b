//! Free water: every initial heading reaches a destination 8 R away.

use cgtc_planner::{Status, StepReason};

use crate::{free, lib};

/// Largest heading change a cell's carried end state adds to the next cell (deg).
const CARRIED_TURN_DEG: f64 = 0.05;

#[test]
fn every_initial_heading_reaches_a_destination_8r_away() {
    let l = lib();
    let r = l.settings().radius_m;
    // Destination at bearing 37° (the paper's Table 1 geometry), 8 R away.
    let b = 37f64.to_radians();
    let dest = (8.0 * r * b.sin(), 8.0 * r * b.cos());
    for k in 0..36 {
        let h = 10.0 * k as f64;
        let plan = crate::plan_step(free(h, dest), Some(l.clone()), "free").expect("plan");
        let audit = plan.audit.as_ref().expect("audited");
        assert_eq!(
            plan.status,
            Status::Reached,
            "heading {h}: {} / {:?}",
            plan.reason,
            plan.attempts
        );
        assert!(audit.passed, "heading {h}: {:?}", audit.failures);
        for s in &plan.steps {
            // A library cell turns at most 90°; laid from the state the previous cell ended in,
            // it turns by that cell's residual more (rule 1 keeps it below 0.05°: a decaying
            // end yaw rate |r| ≤ 1e-3 U/L turns the ship by at most ≈ 0.047°, splice.rs).
            assert!(
                s.heading_change_deg.abs() <= 90.0 + CARRIED_TURN_DEG,
                "heading {h}: a cell beyond 90° (by more than a carried residual): {}",
                s.heading_change_deg
            );
            assert!(
                s.rudder_deg >= l.rudder_min_deg() - 1e-9
                    && s.rudder_deg <= l.rudder_max_deg() + 1e-9
            );
        }
        // Arrival within the tolerance, and a sane number of steps (8 R needs about 8 cells,
        // plus at most two 90° turns to face the destination).
        assert!(plan.summary.final_distance_m <= 300.0);
        assert!(
            plan.steps.len() <= 12,
            "heading {h}: {} steps",
            plan.steps.len()
        );
        let turns = plan
            .steps
            .iter()
            .filter(|s| matches!(s.reason, StepReason::MaxTurn { .. }))
            .count();
        let rel = ((37.0 - h + 540.0) % 360.0) - 180.0;
        if rel.abs() < 80.0 {
            assert_eq!(turns, 0, "heading {h}: no maximum turn needed");
        }
        eprintln!(
            "h {h:5.0}: {} steps, {:.0} m, steering {} ({:.1}°), audit margin {:?} stitch {:.2} m",
            plan.steps.len(),
            plan.summary.distance_m,
            plan.summary.steering_count,
            plan.summary.steering_cost_deg,
            audit.min_margin_m,
            audit.max_stitch_error_m
        );
    }
}

#[test]
fn a_checking_helm_library_plans_for_a_course_unstable_hull() {
    let v = cgtc_mmg::Vessel::bundled("kvlcc2-l7").expect("bundled");
    let ship = cgtc_mmg::Ship::new(v.clone()).expect("valid");
    let mut s = cgtc_cells::CellSettings::new(100.0, cgtc_mmg::Simulator::default_step_s(&ship))
        .with_checking_helm(10.0);
    s.rudder_step_deg = 1.0;
    let l = cgtc_cells::CellLibrary::build(&v, &s, Default::default()).expect("library");
    let mut sc = free(60.0, (300.0, 700.0));
    sc.own_ship.vessel = "kvlcc2-l7".into();
    sc.destination.arrival_tolerance_m = 30.0;
    let plan = crate::plan_step(sc.clone(), Some(l), "kvlcc2").expect("plan");
    assert_eq!(
        plan.status,
        Status::Reached,
        "{} {:?}",
        plan.reason,
        plan.attempts
    );
    assert_eq!(plan.checking_helm_gain_s, Some(10.0));
    let bad = crate::independent_check(&sc, &plan, 100.0);
    assert!(
        bad.is_empty(),
        "{bad:?} {} steps, end t {:?}, audit {:?}",
        plan.steps.len(),
        plan.steps.last().map(|s| (s.end_t_s, s.end)),
        plan.audit
    );
}
