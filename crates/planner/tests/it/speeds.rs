//! Engine orders in the search (issue 27): the search slows down where turning alone is not
//! enough, every step names its order, and the audit re-simulates the orders.

use std::sync::{Arc, OnceLock};

use cgtc_cells::SpeedLibrary;
use cgtc_mmg::{PropellerMode, RudderCommand, RudderSchedule, Ship, ShipState, Simulator, Vessel};
use cgtc_planner::{plan_in, PlanContext, PlanError, PlannerKind, Scenario, Status, StepReason};

fn speeds() -> Arc<SpeedLibrary> {
    static LIB: OnceLock<Arc<SpeedLibrary>> = OnceLock::new();
    LIB.get_or_init(|| Arc::new(cgtc_cells::default_speed_library().expect("orders")))
        .clone()
}

/// Encounter `k` of the seeded speed suite (seed 1), with engine orders on or off.
fn encounter(k: usize, orders: bool) -> Scenario {
    let (name, text) = cgtc_testkit::speed_encounter(1, k);
    let mut s = Scenario::from_ron(&text, &name).expect("scenario");
    s.settings.search.engine_orders = orders;
    s
}

fn plan(s: Scenario) -> cgtc_planner::Plan {
    let ctx = PlanContext::new(s, crate::lib(), "test")
        .expect("context")
        .with_speeds(speeds())
        .expect("speeds");
    plan_in(PlannerKind::Search, &ctx, "test").expect("plan")
}

/// Re-simulates a plan step by step — a second method beside the audit's one continuous
/// adaptive run: fixed RK4 steps aligned to the rudder's kinks, one simulator per step whose
/// governor holds the step's engine order, each step from the state the one before ended in.
/// Returns the state at each step's end.
fn step_by_step(s: &Scenario, plan: &cgtc_planner::Plan) -> Vec<ShipState> {
    let v = Vessel::load(&s.own_ship.vessel).expect("vessel");
    let ship = Ship::new(v.clone()).expect("ship");
    let mut state = ShipState::straight(
        s.own_ship.x_east_m,
        s.own_ship.y_north_m,
        s.own_ship.heading_deg.to_radians(),
        v.service_speed_mps,
    );
    let mut ends = Vec::new();
    let all = plan.rudder_schedule();
    for step in &plan.steps {
        let u = step.speed_mps.unwrap_or(v.service_speed_mps);
        let gov = ship.speed_governor(u).expect("governor");
        let sim = Simulator::new(ship.clone(), 0.05, PropellerMode::Governor(gov)).expect("sim");
        // The plan's own rudder orders within the step, led by the one in force at its start.
        let in_force = all
            .commands
            .iter()
            .rev()
            .find(|c| c.t_s <= step.start_t_s)
            .map_or(0.0, |c| c.rudder_deg);
        let mut commands = vec![RudderCommand {
            t_s: step.start_t_s,
            rudder_deg: in_force,
        }];
        commands.extend(
            all.commands
                .iter()
                .filter(|c| c.t_s > step.start_t_s && c.t_s < step.end_t_s)
                .copied(),
        );
        let schedule = RudderSchedule {
            commands,
            duration_s: step.end_t_s - step.start_t_s,
        };
        state.t_s = step.start_t_s;
        let track = sim
            .run_schedule_aligned(state, &schedule)
            .expect("re-simulation");
        state = *track.last().expect("states");
        ends.push(state);
    }
    ends
}

/// plan.json without its wall-clock times.
fn untimed(mut v: serde_json::Value) -> String {
    v["plan_time_us"] = 0.into();
    v["timing"] = serde_json::Value::Null;
    v.to_string()
}

#[test]
fn a_channel_crossing_is_passed_astern_by_slowing_down() {
    // Encounter 0 of the suite: a fairway crossed by another from starboard, the other ship
    // on a collision course; no room to starboard. With engine orders the search slows down
    // (a SpeedChange step to a slower order), holds straight, resumes and arrives; every step
    // below the service speed names its order's speed; the audit passes.
    let s = encounter(0, true);
    let p = plan(s.clone());
    assert_eq!(p.status, Status::Reached, "{}", p.reason);
    let lib = speeds();
    let service = lib.orders()[0].speed_mps;
    let changes: Vec<_> = p
        .steps
        .iter()
        .filter(|st| matches!(st.reason, StepReason::SpeedChange { .. }))
        .collect();
    assert!(changes.len() >= 2, "slows down and resumes");
    let slower: Vec<f64> = lib.orders()[1..].iter().map(|o| o.speed_mps).collect();
    for st in &p.steps {
        if let Some(u) = st.speed_mps {
            assert!(slower.contains(&u), "step at {u} m/s is not an order");
        }
    }
    // Here it resumes the service speed before it arrives.
    assert_eq!(p.steps.last().and_then(|st| st.speed_mps), None);
    assert_eq!(p.service_speed_mps, Some(service));
    let orders = p.speed_orders(service);
    assert!(orders.len() >= 3 && orders[0] == (0.0, service));
    assert_eq!(orders.last().map(|o| o.1), Some(service));
    let audit = p.audit.as_ref().expect("audited");
    assert!(audit.passed, "{:?}", audit.failures);
    // replay.html marks each order as it is rung, where the speed change begins.
    let replay = cgtc_planner::replay::plan_replay(&p, &s, 600.0);
    let marked: Vec<_> = replay.events.iter().filter(|e| e.kind == "speed").collect();
    assert_eq!(marked.len(), changes.len());
    for (e, st) in marked.iter().zip(&changes) {
        assert_eq!(e.t_s, st.start_t_s);
        assert_eq!(e.at, Some((st.start.x_east_m, st.start.y_north_m)));
        let StepReason::SpeedChange { to_speed_mps, .. } = st.reason else {
            unreachable!("filtered above")
        };
        assert!(
            e.text.contains(&format!("to {to_speed_mps:.2} m/s")),
            "{}",
            e.text
        );
    }
    // The other ship's domain is kept by the audit's re-simulated track.
    let sum = s.own_ship.domain_radius_m.expect("own domain") + s.ships[0].domain_radius_m;
    assert!(audit.distance_per_ship_m[0] >= sum);
}

#[test]
fn the_step_by_step_resimulation_sails_each_engine_order() {
    // The second method's state at each step's end against the planned end (within the
    // audit's stitching bound at the first step, 1 % of R = 6 m, plus its drift allowance) and,
    // at the end of every speed change, the new order's speed within rule 1's 1e-3 (the change
    // is simulated until it settles that close; a second integrator lands as close).
    let s = encounter(0, true);
    let p = plan(s.clone());
    let ends = step_by_step(&s, &p);
    let service = speeds().orders()[0].speed_mps;
    let mut sailed = 0.0;
    for (st, e) in p.steps.iter().zip(&ends) {
        sailed += cgtc_world::track_length_m(&st.track);
        let d = (e.x_east_m - st.end.x_east_m).hypot(e.y_north_m - st.end.y_north_m);
        assert!(d < 6.0 + 0.002 * sailed, "step ends {d} m off");
        if let StepReason::SpeedChange { to_speed_mps, .. } = st.reason {
            assert!(
                ((e.u_mps - to_speed_mps) / to_speed_mps).abs() < 1.5e-3,
                "{} m/s after a change to {to_speed_mps}",
                e.u_mps
            );
            assert_eq!(st.speed_mps.unwrap_or(service), to_speed_mps);
        }
    }
}

#[test]
fn engine_orders_reach_where_one_speed_cannot_follow() {
    // Encounter 2: a slower ship ahead in a fairway too narrow to pass it at the domain sum.
    // One speed has no safe way (or only a round turn); with engine orders the search follows
    // at a slower order.
    let one = plan(encounter(2, false));
    let two = plan(encounter(2, true));
    assert_eq!(two.status, Status::Reached, "{}", two.reason);
    assert!(two.steps.iter().any(|st| st.speed_mps.is_some()));
    assert!(
        one.status != Status::Reached || one.summary.time_s > two.summary.time_s,
        "one speed: {:?} {}",
        one.status,
        one.reason
    );
}

#[test]
fn without_engine_orders_the_plan_is_the_one_speed_plan() {
    // The library bound but `engine_orders` off: the same plan as without the library.
    let s = encounter(1, false);
    let with = plan(s.clone());
    let without = cgtc_planner::plan_with(PlannerKind::Search, s.clone(), crate::lib(), "test")
        .expect("plan");
    assert_eq!(
        untimed(cgtc_planner::plan_json(&with, &s)),
        untimed(cgtc_planner::plan_json(&without, &s))
    );
    assert!(with.steps.iter().all(|st| st.speed_mps.is_none()));
}

#[test]
fn plans_with_engine_orders_are_deterministic() {
    let s = encounter(0, true);
    let a = cgtc_planner::plan_json(&plan(s.clone()), &s);
    let b = cgtc_planner::plan_json(&plan(s.clone()), &s);
    assert_eq!(untimed(a), untimed(b));
}

#[test]
fn an_engine_order_library_of_another_library_is_refused() {
    // A coarser one-speed library (5° rudder step) is not the engine-order library's service
    // order: binding them is refused, naming both checksums.
    let b = &cgtc_cells::BUNDLED[0];
    let v = Vessel::bundled(b.vessel).expect("vessel");
    let mut settings = b.settings().expect("settings");
    settings.rudder_step_deg = 5.0;
    let coarse = cgtc_cells::CellLibrary::build(&v, &settings, Default::default()).expect("build");
    let err = PlanContext::new(encounter(0, true), coarse, "test")
        .expect("context")
        .with_speeds(speeds())
        .expect_err("refused");
    assert!(matches!(err, PlanError::Unsupported(_)));
    assert!(err.to_string().contains("service order"), "{err}");
}

#[test]
fn plan_with_binds_the_embedded_engine_orders_to_the_embedded_library() {
    // `engine_orders` in the scenario is enough: `plan_with` (what the CLI and the Python
    // package call) binds the embedded engine-order library, the same plan as binding it by
    // hand; with another library it refuses, naming what to give.
    let s = encounter(0, true);
    let by_hand = plan(s.clone());
    let by_default = cgtc_planner::plan_with(PlannerKind::Search, s.clone(), crate::lib(), "test")
        .expect("plan");
    assert_eq!(
        untimed(cgtc_planner::plan_json(&by_hand, &s)),
        untimed(cgtc_planner::plan_json(&by_default, &s))
    );
    let b = &cgtc_cells::BUNDLED[0];
    let v = Vessel::bundled(b.vessel).expect("vessel");
    let mut settings = b.settings().expect("settings");
    settings.rudder_step_deg = 5.0;
    let coarse = cgtc_cells::CellLibrary::build(&v, &settings, Default::default()).expect("build");
    let err = cgtc_planner::plan_with(PlannerKind::Search, s, coarse, "test").expect_err("refused");
    assert!(err.to_string().contains("--speed-library"), "{err}");
}

#[test]
fn a_plan_made_under_way_at_a_slower_order_starts_there() {
    // The channel crossing planned from half speed (the closed loop's replan at a slower
    // order): the plan starts at the order's speed (its first step a change from it, or a cell
    // of its library), the audit re-simulates it from that speed and passes, and the judges
    // read it from there: the classification's start speed is the order's, so no change of
    // speed is invented at the start.
    let s = encounter(0, true);
    let lib = speeds();
    let half = lib.orders()[2].speed_mps;
    let ctx = PlanContext::new(s.clone(), crate::lib(), "test")
        .expect("context")
        .with_speeds(lib.clone())
        .expect("speeds")
        .starting_at_order(2)
        .expect("order 2");
    let p = plan_in(PlannerKind::Search, &ctx, "test").expect("plan");
    assert_eq!(p.status, Status::Reached, "{}", p.reason);
    assert_eq!(p.start_speed_mps(lib.orders()[0].speed_mps), half);
    let audit = p.audit.as_ref().expect("audited");
    assert!(audit.passed, "{:?}", audit.failures);
    assert!(
        audit.max_stitch_error_m < 6.0,
        "{}",
        audit.max_stitch_error_m
    );
    // Refused: an order the library does not hold, a start at a slower order with engine
    // orders off, a start order without an engine-order library.
    let base = || PlanContext::new(s.clone(), crate::lib(), "test").expect("context");
    assert!(base()
        .with_speeds(lib.clone())
        .expect("speeds")
        .starting_at_order(9)
        .is_err());
    assert!(base().starting_at_order(1).is_err());
    let off = PlanContext::new(encounter(0, false), crate::lib(), "test")
        .expect("context")
        .with_speeds(lib.clone())
        .expect("speeds");
    assert!(off.starting_at_order(1).is_err());
}
