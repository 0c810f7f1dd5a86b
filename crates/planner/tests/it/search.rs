//! The search planner: the bundled scenarios, the paper's "no steering without a risk", exact
//! checks against a fast ship between samples, budgets, bad settings.

use cgtc_planner::TrackPoint;
use cgtc_planner::{
    plan_search, FailureReason, MovingShip, Obstacle, PlanContext, Scenario, SearchOutcome,
    SearchPhase, SearchPlanner, Status, World,
};

use crate::{free, independent_check, lib};

fn search(s: &Scenario) -> cgtc_planner::Plan {
    let planner = PlanContext::new(s.clone(), lib(), "test").expect("planner");
    plan_search(&planner).expect("plan")
}

#[test]
fn bundled_scenarios_are_reached_audited_and_checked() {
    for (name, _) in cgtc_planner::BUNDLED_SCENARIOS {
        let s = cgtc_planner::bundled_scenario(name).expect("bundled");
        let plan = search(&s);
        assert_eq!(plan.status, Status::Reached, "{name}: {}", plan.reason);
        let a = plan.audit.as_ref().expect("audit");
        assert!(a.passed, "{name}: {:?}", a.failures);
        let bad = independent_check(&s, &plan, s.own_ship.domain_radius_m.unwrap_or(600.0));
        assert!(bad.is_empty(), "{name}: {bad:?}");
        // Every encounter judged on the plan is judged again on the re-simulated track.
        assert_eq!(a.encounters.len(), s.ships.len(), "{name}");
    }
}

#[test]
fn no_steering_where_no_ship_is_a_risk_and_situation_3_steers() {
    // The paper's situations 1 and 2: the crossing ship passes clear of the domains on the
    // straight course, so the optimal plan is the straight line (0 steering actions).
    for (name, steers) in [
        ("situation-1", false),
        ("situation-2", false),
        ("situation-3", true),
    ] {
        let s = cgtc_planner::bundled_scenario(name).expect("bundled");
        let plan = search(&s);
        assert_eq!(plan.status, Status::Reached, "{name}");
        assert_eq!(plan.summary.steering_count > 0, steers, "{name}");
    }
}

#[test]
fn a_fast_ship_between_two_samples_is_seen() {
    // 1 m domains; a 40 m/s ship crosses the own straight course 6 km ahead, timed to pass
    // 1.7 m from the own ship (the distance of the defect report) between two 2-s samples of
    // a cell. Own speed V: the own ship is at (0, 6000) at t = 6000 / V; the ship moves west
    // along y = 6001.7 and is at x = 0 at that time.
    let v = lib().speed_mps();
    let t = 6000.0 / v;
    let mut s = free(0.0, (0.0, 12000.0));
    s.own_ship.domain_radius_m = Some(1.0);
    s.ships.push(MovingShip {
        name: "fast craft".into(),
        x_east_m: 40.0 * t,
        y_north_m: 6001.7,
        course_deg: 270.0,
        speed_mps: 40.0,
        domain_radius_m: 1.0,
        behaviour: Default::default(),
    });
    // The straight track is not clear. By hand: at time t the two are 1.7 m apart across the
    // relative velocity (−40, −V); the closest approach of the relative line is then
    // 1.7 · 40 / √(40² + V²) < 2 m, and the margin reports it less the 0.05 m along-track
    // allowance of the checks.
    let world = World::new(&s, 1.0, 600.0);
    let track = [
        TrackPoint::new(0.0, 0.0, 0.0, 0.0, 0.0),
        TrackPoint::new(2.0 * t, 0.0, 12000.0, 0.0, 0.0),
    ];
    assert!(!world.track_is_clear(&track, 0.0, 0.0));
    let m = world.margins(&track);
    let want =
        1.7 * 40.0 / (40.0f64 * 40.0 + v * v).sqrt() - cgtc_planner::SAMPLE_ALONG_TRACK_ALLOWANCE_M;
    assert!(
        (m.ship_distance_m[0] - want).abs() < 1e-9,
        "{m:?} vs {want}"
    );
    // The search goes round it, and the plan keeps the 2 m by the exact audit and the
    // independent check.
    let plan = search(&s);
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    let a = plan.audit.as_ref().expect("audit");
    assert!(a.distance_per_ship_m[0] >= 2.0, "{a:?}");
    assert!(independent_check(&s, &plan, 1.0).is_empty());
}

#[test]
fn a_tiny_budget_is_told_apart_from_an_empty_lattice() {
    let mut s = cgtc_planner::bundled_scenario("multi-obstacle").expect("bundled");
    s.settings.search.max_expansions = 1;
    let planner = PlanContext::new(s.clone(), lib(), "test").expect("planner");
    let (attempt, stats) = SearchPlanner::new(&planner).attempt();
    assert_eq!(stats.outcome, SearchOutcome::BudgetExceeded);
    assert_eq!(stats.expansions, 1);
    assert!(!attempt.arrived());
    let reason = attempt.reason();
    assert!(reason.contains("budget exceeded"), "{reason}");
    // It names the budget that ran out and carries no measured time, so it is the same text
    // on every run.
    assert!(
        reason.contains("settings.search.max_expansions") && !reason.contains(" ms"),
        "{reason}"
    );
    // Audited, it is a failed plan with the same reason.
    let plan = attempt
        .audit(&s, planner.vessel(), planner.domain_m(), planner.radius_m())
        .expect("audit");
    assert_eq!(plan.status, Status::Failed);
    assert!(plan.reason.contains("budget exceeded"), "{}", plan.reason);
    // The reason as a value: the budget that ran out, and the text is its Display.
    assert_eq!(
        plan.failure(),
        Some(&FailureReason::SearchExpansionBudget { expansions: 1 })
    );
    assert_eq!(
        plan.failure().map(ToString::to_string),
        Some(plan.reason.clone())
    );
}

#[test]
fn when_the_search_runs_out_of_budget_the_step_rules_audited_plan_is_returned() {
    // One expansion cannot reach the multi-obstacle field's destination; the step rule does
    // (it is the paper's planner on a bundled scenario): `plan_search` returns its audited
    // plan and says where it came from and why.
    let mut s = cgtc_planner::bundled_scenario("multi-obstacle").expect("bundled");
    s.settings.search.max_expansions = 1;
    let plan = search(&s);
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert!(
        plan.reason.contains("the step rule's plan") && plan.reason.contains("budget exceeded"),
        "{}",
        plan.reason
    );
    assert!(plan.audit.as_ref().is_some_and(|a| a.passed));
    assert_eq!(
        plan.search.as_ref().map(|x| x.outcome),
        Some(SearchOutcome::BudgetExceeded)
    );
}

#[test]
fn the_three_ship_encounter_is_planned_compliant_first() {
    // Each ship's first-action duty can be kept here (the plan the compliant-first phase finds
    // breaks no such rule on the search's own bookkeeping; the passage's costs rank its plans
    // but refuse none); the evaluator, on the audit's re-simulated track, must agree.
    // The lattice alone: the seaman's manoeuvre off.
    let mut s = cgtc_planner::bundled_scenario("three-ships").expect("bundled");
    s.settings.search.manoeuvre = false;
    let plan = search(&s);
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert_eq!(
        plan.search.as_ref().map(|x| x.phase),
        Some(SearchPhase::CompliantFirst)
    );
    let a = plan.audit.as_ref().expect("audit");
    assert!(
        a.encounters.iter().all(|e| e.compliant),
        "{:?}",
        a.encounters
    );
}

#[test]
fn bad_search_and_colregs_settings_name_the_field() {
    let check = |edit: &dyn Fn(&mut Scenario), field: &str| {
        let mut s = free(0.0, (0.0, 6000.0));
        edit(&mut s);
        let e = s.validate("test").expect_err(field).to_string();
        assert!(e.contains(field), "{field}: {e}");
    };
    check(
        &|s| s.settings.search.max_expansions = 0,
        "settings.search.max_expansions",
    );
    check(
        &|s| s.settings.search.max_time_ms = 0,
        "settings.search.max_time_ms",
    );
    check(
        &|s| s.settings.search.fan_deg = vec![120.0],
        "settings.search.fan_deg[0]",
    );
    check(
        &|s| s.settings.search.fan_deg = vec![],
        "settings.search.fan_deg",
    );
    check(
        &|s| s.settings.search.rudder_weight = -1.0,
        "settings.search.rudder_weight",
    );
    check(
        &|s| s.settings.search.heuristic_weight = Some(0.5),
        "settings.search.heuristic_weight",
    );
    check(
        &|s| s.settings.search.xy_bucket_ratio = f64::NAN,
        "settings.search.xy_bucket_ratio",
    );
    check(
        &|s| s.settings.search.compliant_first_share = 1.5,
        "settings.search.compliant_first_share",
    );
    check(
        &|s| s.settings.search.compliant_first_share = f64::NAN,
        "settings.search.compliant_first_share",
    );
    check(
        &|s| s.settings.search.fallback_weight = 0.5,
        "settings.search.fallback_weight",
    );
    check(
        &|s| s.settings.search.shorten_above_ratio = Some(0.9),
        "settings.search.shorten_above_ratio",
    );
    check(
        &|s| s.settings.search.shorten_above_ratio = Some(f64::INFINITY),
        "settings.search.shorten_above_ratio",
    );
    check(
        &|s| s.settings.search.refine_above_ratio = Some(f64::NAN),
        "settings.search.refine_above_ratio",
    );
    check(
        &|s| s.settings.colregs.stand_on_weight = -2.0,
        "settings.colregs.stand_on_weight",
    );
    check(
        &|s| s.settings.colregs.in_extremis_ratio = 0.5,
        "settings.colregs.in_extremis_ratio",
    );
    check(
        &|s| s.settings.colregs.risk_horizon_s = 0.0,
        "settings.colregs.risk_horizon_s",
    );
    check(
        &|s| s.settings.colregs.action_permitted_ratio = 5.0,
        "settings.colregs.action_distance_ratio",
    );
}

#[test]
fn one_disc_in_the_way_is_passed_with_two_turns() {
    // One disc across the straight way: the search passes it with two steering actions (off
    // the line and back to the destination), as few as any plan can: the start heading points
    // into the disc, and once past it the heading must turn again to the destination.
    let mut s = free(0.0, (0.0, 12000.0));
    s.obstacles.push(Obstacle {
        name: "disc".into(),
        x_east_m: 0.0,
        y_north_m: 6000.0,
        radius_m: 1000.0,
    });
    let plan = search(&s);
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert_eq!(plan.summary.steering_count, 2, "{:?}", plan.summary);
    // Never shorter than the taut string round the clearance-grown disc, less the arrival
    // tolerance the plan may stop short by (a lower bound):
    // 2 √(d² − ρ²) + ρ (π − 2 acos(ρ / d)), d = distance from start to centre, ρ = r + clearance.
    let (d, rho) = (6000.0f64, 1000.0 + s.settings.clearance_m);
    let taut =
        2.0 * (d * d - rho * rho).sqrt() + rho * (std::f64::consts::PI - 2.0 * (rho / d).acos());
    let tol = s.destination.arrival_tolerance_m;
    assert!(
        plan.summary.distance_m >= taut - tol,
        "{} < {taut} − {tol}",
        plan.summary.distance_m
    );
}

#[test]
fn a_start_inside_the_planning_margin_is_refused_and_one_just_outside_is_planned() {
    // An obstacle astern, the start `gap` outside its clearance ring. Inside the planners'
    // first-cell margin (start_margin_m: 1 % of R plus 0.2 % of R three times over, 9.6 m for
    // R = 600 m) the planner refuses the scenario naming the obstacle; 0.5 m beyond it, both
    // planners leave (the way ahead is open water).
    let r = lib().settings().radius_m;
    let margin = cgtc_planner::start_margin_m(r);
    let want = r * (0.01 + 3.0 * 0.002);
    assert!((margin - want).abs() < 1e-9, "{margin} vs {want}");
    let with_gap = |gap: f64| {
        let mut s = free(0.0, (0.0, 8000.0));
        let clearance = s.settings.clearance_m;
        s.obstacles.push(Obstacle {
            name: "astern".into(),
            x_east_m: 0.0,
            y_north_m: -(300.0 + clearance + gap),
            radius_m: 300.0,
        });
        s
    };
    let e = PlanContext::new(with_gap(5.0), lib(), "test").expect_err("inside the margin");
    let text = e.to_string();
    assert!(
        text.contains("obstacles[0] `astern`") && text.contains("5.0 m outside"),
        "{text}"
    );
    let s = with_gap(margin + 0.5);
    let planner = PlanContext::new(s, lib(), "test").expect("outside the margin");
    assert_eq!(plan_search(&planner).expect("plan").status, Status::Reached);
    assert_eq!(
        planner.step_rule().plan().expect("plan").status,
        Status::Reached
    );
}

#[test]
fn the_step_rule_stops_at_its_time_budget() {
    // 3000 km of open water take the step rule 5000 cells, far more than 1 ms of work on any
    // machine: the plan fails, saying which budget ran out. A budget of 0 is bad input.
    let mut s = free(0.0, (0.0, 3_000_000.0));
    s.settings.max_steps = 10_000;
    s.settings.max_plan_time_ms = 1;
    let planner = PlanContext::new(s.clone(), lib(), "test").expect("planner");
    let attempt = planner.step_rule().attempt(cgtc_planner::ALTERNATIVES[0]);
    assert!(!attempt.arrived());
    let reason = attempt.reason();
    assert!(
        reason.contains("budget exceeded") && reason.contains("settings.max_plan_time_ms"),
        "{reason}"
    );
    assert_eq!(
        attempt.failure(),
        Some(&FailureReason::TimeBudget {
            max_plan_time_ms: 1
        })
    );
    s.settings.max_plan_time_ms = 0;
    let e = s.validate("test").expect_err("zero budget").to_string();
    assert!(e.contains("settings.max_plan_time_ms"), "{e}");
}

#[test]
fn a_ship_faster_than_the_bound_is_refused_unless_the_bound_is_raised() {
    // 100 m/s is beyond the default 40 m/s (a speed in km/h typed as m/s, say): refused naming
    // the ship and the setting; with the setting raised the same scenario validates. A bound
    // of 0 or beyond 500 m/s is itself refused.
    let mut s = free(0.0, (0.0, 8000.0));
    s.ships.push(MovingShip {
        name: "quick".into(),
        x_east_m: 5000.0,
        y_north_m: 4000.0,
        course_deg: 270.0,
        speed_mps: 100.0,
        domain_radius_m: 100.0,
        behaviour: Default::default(),
    });
    let e = s.validate("test").expect_err("too fast").to_string();
    assert!(
        e.contains("ships[0].speed_mps") && e.contains("settings.max_ship_speed_mps"),
        "{e}"
    );
    s.settings.max_ship_speed_mps = 120.0;
    s.validate("test").expect("raised bound");
    for bad in [0.0, 501.0, f64::NAN] {
        s.settings.max_ship_speed_mps = bad;
        let e = s.validate("test").expect_err("bad bound").to_string();
        assert!(e.contains("settings.max_ship_speed_mps"), "{bad}: {e}");
    }
}

#[test]
fn a_bare_value_for_an_optional_field_says_how_to_write_it() {
    // `domain_radius_m: 600.0` where the field is an option: the parse error says to write
    // Some(…) or None.
    let text = r#"Scenario(name: "x", own_ship: OwnShip(vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0, domain_radius_m: 600.0), destination: Destination(x_east_m: 0.0, y_north_m: 5000.0, arrival_tolerance_m: 300.0))"#;
    let e = Scenario::from_ron(text, "test")
        .expect_err("bare option")
        .to_string();
    assert!(e.contains("Some(value)") && e.contains("None"), "{e}");
}

#[test]
fn a_plan_far_longer_than_the_bound_is_shortened_with_more_turns() {
    // static-0990 of the committed suite, where the search's cost (0.5 R per steering action)
    // takes the way round the cluster: 1.65 × the lower bound with four steering actions
    // (measured with the identified paper-usv of session 12, `evaluate` on a copy of the suite
    // with `shorten_above_ratio: None`, the largest ratio there; static-0508 played this part
    // for session 10's identification, static-0167 for the empirical estimate). The bound is
    // computed here independently of the search
    // (`bounds::lower_bound` to the plan's end, the full-rudder turning radius). With the
    // shortening search off the plan is above 1.5 × it; with the default (1.5) it is below,
    // shorter, steers more often, is audited and says which phase found it.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/static");
    let s = Scenario::load(&root.join("static-0990.ron")).expect("scenario");
    let radius_m = cgtc_planner::bounds::full_rudder_turn_radius_m(&lib()).expect("radius");
    let ratio = |plan: &cgtc_planner::Plan| {
        let p = PlanContext::new(s.clone(), lib(), "t").expect("planner");
        let world: World = SearchPlanner::new(&p).world().clone();
        let end = plan
            .steps
            .last()
            .and_then(|st| st.track.last())
            .expect("end");
        let own = &s.own_ship;
        let start = cgtc_cells::Pose::new(own.x_east_m, own.y_north_m, own.heading_deg);
        let lb = cgtc_planner::bounds::lower_bound(
            &world,
            &start.point(),
            start.heading_deg,
            &end.point(),
            radius_m,
        )
        .expect("bound");
        plan.summary.distance_m / lb.bound_m
    };
    let mut off = s.clone();
    off.settings.search.shorten_above_ratio = None;
    let long = search(&off);
    let short = search(&s);
    assert_eq!(long.status, Status::Reached, "{}", long.reason);
    assert_eq!(short.status, Status::Reached, "{}", short.reason);
    let (r_long, r_short) = (ratio(&long), ratio(&short));
    assert!(r_long > 1.5 && r_short <= 1.5, "{r_long} -> {r_short}");
    assert!(short.summary.distance_m < long.summary.distance_m);
    assert!(short.summary.steering_count > long.summary.steering_count);
    assert_eq!(
        short.search.as_ref().map(|x| x.phase),
        Some(SearchPhase::Shortened)
    );
    assert!(short.audit.as_ref().is_some_and(|a| a.passed));
}

#[test]
fn both_planners_count_every_cell_the_arrival_included_against_max_steps() {
    // Free water, the destination 8.1 km straight ahead: each planner's plan with a generous
    // limit has n cells (its last the partial arrival cell); with the limit at n it is the same
    // plan, and at n − 1 it fails naming the step limit.
    let base = free(0.0, (0.0, 8100.0));
    for planner_kind in ["search", "step"] {
        let run = |max_steps: usize| {
            let mut s = base.clone();
            s.settings.max_steps = max_steps;
            let planner = PlanContext::new(s, lib(), "test").expect("planner");
            if planner_kind == "search" {
                plan_search(&planner).expect("plan")
            } else {
                planner.step_rule().plan().expect("plan")
            }
        };
        let free_plan = run(200);
        assert_eq!(free_plan.status, Status::Reached, "{planner_kind}");
        let n = free_plan.steps.len();
        assert!(
            free_plan.steps.last().is_some_and(|s| s.partial),
            "{planner_kind}: the last cell is the partial arrival"
        );
        let at_n = run(n);
        assert_eq!(
            at_n.status,
            Status::Reached,
            "{planner_kind}: {}",
            at_n.reason
        );
        assert_eq!(at_n.steps.len(), n, "{planner_kind}");
        let short = run(n - 1);
        assert_eq!(short.status, Status::Failed, "{planner_kind}");
        assert!(
            short
                .reason
                .contains(&format!("step limit of {} cells", n - 1)),
            "{planner_kind}: {}",
            short.reason
        );
    }
}

#[test]
fn a_spent_budget_with_paths_cut_at_the_step_limit_names_the_limit() {
    // A wall of discs across the straight way forces a detour, so the fewest cells a safe way
    // needs is more than the straight distance's; a limit between the two lets the search
    // spend its budget on ways the limit then cuts.
    let mut s = free(0.0, (0.0, 6000.0));
    for k in -6..=6 {
        s.obstacles.push(Obstacle {
            name: format!("w{k}"),
            x_east_m: 300.0 * f64::from(k),
            y_north_m: 3000.0,
            radius_m: 160.0,
        });
    }
    s.settings.max_steps = 10;
    s.settings.search.max_expansions = 300;
    let planner = PlanContext::new(s, lib(), "test").expect("planner");
    let attempt = SearchPlanner::new(&planner).attempt().0;
    assert!(!attempt.arrived());
    let reason = attempt.reason();
    assert!(reason.contains("settings.max_steps"), "{reason}");
    let plan = attempt
        .audit(
            planner.scenario(),
            planner.vessel(),
            planner.domain_m(),
            planner.radius_m(),
        )
        .expect("audit");
    assert_eq!(
        plan.failure(),
        Some(&FailureReason::SearchExpansionBudgetAtStepLimit {
            max_steps: 10,
            expansions: 300
        })
    );
}

#[test]
fn the_three_ship_encounter_is_planned_by_the_seamans_manoeuvre() {
    // Give way to the ship from starboard and the one ahead, stand on for the one from port:
    // one early starboard alteration of at least 20° (the passage's readily apparent), held
    // until every ship is past and clear, passes both judges on the planned track, and the
    // first-action judge again on the audit's re-simulated track.
    let s = cgtc_planner::bundled_scenario("three-ships").expect("bundled");
    let plan = search(&s);
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert_eq!(
        plan.search.as_ref().map(|x| x.phase),
        Some(SearchPhase::Manoeuvre)
    );
    let first_turn = plan
        .steps
        .iter()
        .find(|st| st.rudder_deg.abs() > 0.0)
        .expect("a turn");
    assert!(first_turn.heading_change_deg >= 20.0, "{first_turn:?}");
    let a = plan.audit.as_ref().expect("audit");
    assert!(a.passed, "{:?}", a.failures);
    assert!(
        a.encounters.iter().all(|e| e.compliant),
        "{:?}",
        a.encounters
    );
    let track: Vec<TrackPoint> = plan
        .steps
        .iter()
        .flat_map(|st| st.track.iter().copied())
        .collect();
    let world = World::new(&s, 600.0, 600.0);
    let speed = PlanContext::new(s.clone(), lib(), "test")
        .expect("planner")
        .speed_mps();
    let passage = cgtc_planner::colregs::judge_passage(&world, &track, speed, &s.settings.colregs);
    assert!(passage.iter().all(|r| r.compliant), "{passage:#?}");
    // Planned the same twice, to the byte.
    let again = search(&s);
    assert_eq!(
        serde_json::to_string(&again.steps).expect("json"),
        serde_json::to_string(&plan.steps).expect("json")
    );
}

/// Encounter `name` of the suite (`scenarios/encounters`) and its search plan, which must be
/// reached by the seaman's manoeuvre.
fn suite_manoeuvre(name: &str) -> (Scenario, cgtc_planner::Plan) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/encounters");
    let s = Scenario::load(&root.join(format!("{name}.ron"))).expect("scenario");
    let plan = search(&s);
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert_eq!(
        plan.search.as_ref().map(|x| x.phase),
        Some(SearchPhase::Manoeuvre)
    );
    (s, plan)
}

#[test]
fn a_manoeuvre_the_monitor_would_flag_says_so_in_its_reason() {
    // enc-026: a ship crossing from starboard at 7.8 m/s, 5.9 km off on the starboard beam. The
    // give-way ship's starboard turn sweeps its bow across the ship's present position while
    // the relative speed covers the range within TUM's 420 s, so every candidate that both of
    // cgtc's judges pass is one on which the monitor would see a situation begin: the plan is
    // taken, and its reason says what the monitor would read. The three-ship encounter's plan
    // keeps the reading quiet, and says nothing of it.
    let (_, plan) = suite_manoeuvre("enc-026");
    assert!(
        plan.reason
            .contains("TUM's monitor, as the search reads it, would see a situation with ships[0]"),
        "{}",
        plan.reason
    );
    let quiet = search(&cgtc_planner::bundled_scenario("three-ships").expect("bundled"));
    assert!(
        quiet.reason.contains("seaman's manoeuvre"),
        "{}",
        quiet.reason
    );
    assert!(!quiet.reason.contains("TUM's monitor"), "{}", quiet.reason);
}

#[test]
fn an_encounter_met_late_is_met_by_an_alteration_at_once_that_ends_the_collision_course() {
    // enc-004: two faster ships overtaking from astern, the first already on a collision course
    // at the start (its constant-velocity closest approach within 300 s below the 600 + 900 m
    // domains: asserted below from the test's own projection), so no plan keeps "never on a
    // collision course". The manoeuvre then
    // acts at once: its first step steers from t = 0, and from the end of that alteration on,
    // the projection from both ships' present velocities never again falls below the domain
    // sum — checked here by a brute force of its own (1 s steps along the planned track, each
    // ship's velocity from its course and speed, the closest approach within 300 s in closed
    // form), not by the judge's code. Every other duty of the passage judge holds.
    let (s, plan) = suite_manoeuvre("enc-004");
    assert!(
        plan.reason.contains("the encounter met late"),
        "{}",
        plan.reason
    );
    let first = &plan.steps[0];
    assert!(
        first.rudder_deg != 0.0 && first.start_t_s == 0.0,
        "{first:?}"
    );
    // The alteration: the plan's first fan cell (one, or a side's two) — read from the steps'
    // reasons, whatever the planner took as the window.
    let fans = plan
        .steps
        .iter()
        .take(2)
        .take_while(|st| matches!(st.reason, cgtc_planner::StepReason::SearchFan { .. }))
        .count();
    assert!(fans >= 1, "{:?}", plan.steps[0].reason);
    let acted_s = plan.steps[fans - 1].end_t_s;
    let track: Vec<TrackPoint> = plan
        .steps
        .iter()
        .flat_map(|st| st.track.iter().copied())
        .collect();
    // The own position and velocity at t, linear between samples.
    let own_at = |t: f64| -> ([f64; 2], [f64; 2]) {
        let k = track
            .windows(2)
            .position(|w| w[0].t_s <= t && t <= w[1].t_s && w[1].t_s > w[0].t_s)
            .expect("inside the track");
        let (a, b) = (&track[k], &track[k + 1]);
        let f = (t - a.t_s) / (b.t_s - a.t_s);
        let dt = b.t_s - a.t_s;
        (
            [
                a.x_east_m + f * (b.x_east_m - a.x_east_m),
                a.y_north_m + f * (b.y_north_m - a.y_north_m),
            ],
            [
                (b.x_east_m - a.x_east_m) / dt,
                (b.y_north_m - a.y_north_m) / dt,
            ],
        )
    };
    let own_domain_m = s.own_ship.domain_radius_m.expect("domain");
    let end_s = track.last().expect("track").t_s;
    let mut at_start = f64::INFINITY;
    for ship in &s.ships {
        let c = ship.course_deg.to_radians();
        let v = [ship.speed_mps * c.sin(), ship.speed_mps * c.cos()];
        let sum_m = own_domain_m + ship.domain_radius_m;
        let projection = |t: f64| {
            let (p, u) = own_at(t);
            let r = [
                ship.x_east_m + v[0] * t - p[0],
                ship.y_north_m + v[1] * t - p[1],
            ];
            let w = [v[0] - u[0], v[1] - u[1]];
            let w2 = w[0] * w[0] + w[1] * w[1];
            let tau = if w2 > 0.0 {
                (-(r[0] * w[0] + r[1] * w[1]) / w2).clamp(0.0, 300.0)
            } else {
                0.0
            };
            ((r[0] + w[0] * tau).powi(2) + (r[1] + w[1] * tau).powi(2)).sqrt()
        };
        at_start = at_start.min(projection(0.0) - sum_m);
        let mut t = acted_s;
        while t < end_s {
            let d = projection(t);
            assert!(
                d >= sum_m,
                "{}: {d:.1} m at {t:.0} s < {sum_m} m",
                ship.name
            );
            t += 1.0;
        }
    }
    assert!(
        at_start < 0.0,
        "a collision course at the start: {at_start:.1} m"
    );
    let world = World::new(&s, own_domain_m, 600.0);
    let speed = PlanContext::new(s.clone(), lib(), "test")
        .expect("planner")
        .speed_mps();
    for r in cgtc_planner::colregs::judge_passage(&world, &track, speed, &s.settings.colregs) {
        for d in r.duties.iter().filter(|d| !d.held) {
            assert!(
                d.duty == cgtc_planner::colregs::Duty::NoCollisionCourse
                    && d.t_s.is_some_and(|t| t <= acted_s),
                "ships[{}]: {d:?}",
                r.ship
            );
        }
    }
}
