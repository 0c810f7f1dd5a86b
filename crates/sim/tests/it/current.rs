//! The current: known to the planner, the executed track over ground is the plan's; unknown,
//! the loop estimates it from its fixes and replans, and keeps every clearance.

use cgtc_planner::Scenario;
use cgtc_sim::{simulate, Event, Trigger};
use cgtc_world::Current;

fn field() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fields/field-01.ron"
    );
    Scenario::load(std::path::Path::new(path)).expect("scenario")
}

#[test]
fn in_a_known_current_the_ship_sails_the_plans_track_over_ground() {
    // A uniform steady current moves the water's frame at a constant velocity: the hull's
    // forces are those of still water in that frame, so the loop (which steps the MMG model
    // through the water and adds the current to the position every step) and the plan (which
    // lays each cell's track through the water plus the current times the time) describe the
    // same motion. What is left between them is what is left in still water (the cells
    // interpolated in δ against the continuous run): the bound is 5 m. No replan is
    // due: nothing the plan assumed changes.
    for toward_deg in [0.0f64, 90.0, 180.0, 270.0] {
        let mut s = field();
        let (e, n) = (toward_deg.to_radians().sin(), toward_deg.to_radians().cos());
        s.settings.current = Current::known(e, n);
        let run = simulate(&s, None, 0, false, "field-01").expect("run");
        assert!(run.reached, "toward {toward_deg}°: {}", run.reason);
        assert!(
            run.events.is_empty(),
            "toward {toward_deg}°: {:?}",
            run.events
        );
        assert!(
            run.max_off_plan_m <= 5.0,
            "toward {toward_deg}°: {} m off the plan",
            run.max_off_plan_m
        );
        assert!(run.clearance_violations.is_empty());
        assert_eq!(run.current_estimate_mps, [e, n]);
    }
}

#[test]
fn in_an_unknown_current_the_loop_estimates_it_replans_and_keeps_the_clearance() {
    // 0.5 m/s toward 120°, unknown to the planner; the own ship's fixes with 10 m errors. The
    // estimate's standard error over the 120 s window is σ·√(12/(n·T²)) = 0.026 m/s per
    // component (docs: nav.rs): the last estimate is within 4·√2 of them. The loop replans on
    // the estimate (`current_off`), and the track keeps the 50 m clearance.
    let mut s = field();
    let d = 120f64.to_radians();
    let c = [0.5 * d.sin(), 0.5 * d.cos()];
    s.settings.current = Current::known(c[0], c[1]).unknown();
    s.settings.simulation.sensing.own_position_sigma_m = 10.0;
    let run = simulate(&s, None, 0, false, "field-01 unknown").expect("run");
    assert!(run.reached, "{}", run.reason);
    assert!(
        run.clearance_violations.is_empty(),
        "{:?}",
        run.min_clearance_per_obstacle_m
    );
    let on_current = run
        .events
        .iter()
        .filter(|e| {
            matches!(
                e,
                Event::Replan {
                    trigger: Trigger::CurrentOff,
                    ..
                }
            )
        })
        .count();
    assert!(on_current >= 1, "{:?}", run.events);
    let [e, n] = run.current_estimate_mps;
    let err = (e - c[0]).hypot(n - c[1]);
    assert!(
        err < 4.0 * 0.026 * 2f64.sqrt(),
        "estimate {e}, {n} against {c:?}"
    );
    // Planned once in the same current, the ship sails the still-water plan's orders: its
    // track through the water is the plan's, so over ground it is set off the plan by the
    // current times the time, exactly (less the still-water residual, 0.2 m here): at the
    // plan's last sample before its end (the loop's steps are 1 s), |c|·T within 1 m.
    let mut once = s.clone();
    once.settings.simulation.replan = false;
    let open = simulate(&once, None, 0, false, "once").expect("run");
    let lib = cgtc_cells::default_library().expect("library");
    let plan =
        cgtc_planner::plan_with(cgtc_planner::PlannerKind::Search, once, lib, "t").expect("plan");
    let end_s = plan.steps.last().expect("steps").end_t_s;
    let expected = 0.5 * (end_s - 1e-9).floor();
    assert!(
        (open.max_off_plan_m - expected).abs() < 1.0,
        "planned once: {} m off the plan, expected {expected} m",
        open.max_off_plan_m
    );
}

#[test]
fn a_known_current_is_refused_by_the_planners_that_plan_in_still_water_and_when_too_strong() {
    let mut s = field();
    s.settings.current = Current::known(0.5, 0.0);
    let lib = cgtc_cells::default_library().expect("library");
    for kind in [
        cgtc_planner::PlannerKind::Step,
        cgtc_planner::PlannerKind::Grid,
    ] {
        let e = cgtc_planner::plan_with(kind, s.clone(), lib.clone(), "t").expect_err("refused");
        assert_eq!(e.field(), Some("settings.current"), "{e}");
        assert!(e.to_string().contains("still water"), "{e}");
    }
    // Unknown to the planner: it plans in still water, the same bytes as with no current.
    let mut unknown = field();
    unknown.settings.current = Current::known(0.5, 0.0).unknown();
    let a = cgtc_planner::plan_with(cgtc_planner::PlannerKind::Search, unknown, lib.clone(), "t")
        .expect("plan");
    let b = cgtc_planner::plan_with(cgtc_planner::PlannerKind::Search, field(), lib.clone(), "t")
        .expect("plan");
    assert_eq!(a.steps, b.steps);
    // Half the ship's speed through the water or more is refused.
    let mut strong = field();
    let half = 0.5 * lib.speed_mps();
    strong.settings.current = Current::known(0.0, half);
    let e = cgtc_planner::plan_with(cgtc_planner::PlannerKind::Search, strong, lib, "t")
        .expect_err("refused");
    assert_eq!(e.field(), Some("settings.current"), "{e}");
}
