//! The closed loop sails engine orders (issue 27): the own ship's MMG model follows each
//! order's governor, and the executed run is the plan's.

use cgtc_planner::Scenario;
use cgtc_sim::simulate;

/// Encounter `k` of the seeded speed suite (seed 1) with engine orders on.
fn encounter(k: usize) -> Scenario {
    let (name, text) = cgtc_testkit::speed_encounter(1, k);
    let mut s = Scenario::from_ron(&text, &name).expect("scenario");
    s.settings.search.engine_orders = true;
    s
}

#[test]
fn the_loop_sails_a_slowing_plan_at_its_orders_speeds() {
    // The channel crossing of the speed suite, ships on their courses, exact sensing: the
    // first plan slows to a slower order and resumes (the planner's test of the same
    // encounter), so the executed track's speed over ground falls below the service speed by
    // more than the detection ratio and comes back, no domain or bank is entered, and the
    // ship arrives. Speed over ground from the executed samples (still water: through the
    // water too), per step of the loop, on straight running.
    let s = encounter(0);
    let run = simulate(&s, None, 0, false, "speed-1-0000").expect("run");
    assert!(run.reached, "{}", run.reason);
    assert!(
        run.domain_violations.is_empty(),
        "{:?}",
        run.min_distance_per_ship_m
    );
    assert!(run.polygon_clearance_violations.is_empty());
    let service = cgtc_cells::default_library().expect("library").speed_mps();
    // Straight running only (helm amidships, heading steady): a turn's own speed loss is no
    // engine order.
    let speeds: Vec<(f64, f64)> = run
        .own
        .windows(2)
        .filter(|w| w[1].t_s > w[0].t_s)
        .filter(|w| {
            w[0].rudder_deg.abs() < 1e-9
                && w[1].rudder_deg.abs() < 1e-9
                && (w[1].heading_deg - w[0].heading_deg).abs() < 1e-3
        })
        .map(|w| {
            let d = (w[1].x_east_m - w[0].x_east_m).hypot(w[1].y_north_m - w[0].y_north_m);
            (w[1].t_s, d / (w[1].t_s - w[0].t_s))
        })
        .collect();
    let slowest = speeds.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    assert!(slowest < 0.8 * service, "slowest {slowest} m/s");
    // The slowest steady speed is an engine order's (within the 1e-3 a change settles to and
    // the sampling): ½ or ¼ of the service speed.
    let orders = [0.5 * service, 0.25 * service];
    assert!(
        orders.iter().any(|u| (slowest - u).abs() < 0.01 * u),
        "slowest {slowest} m/s is no order"
    );
    // replay.html marks the orders as they were rung: a slowing below the service speed, and
    // the return to it, each at a time the plans in force name.
    let replay = cgtc_sim::run_replay(&s, &run);
    let marked: Vec<_> = replay.events.iter().filter(|e| e.kind == "speed").collect();
    assert!(marked.len() >= 2, "{marked:?}");
    assert!(marked[0].text.contains("slowing"), "{}", marked[0].text);
    assert!(
        marked
            .last()
            .is_some_and(|e| e.text.contains("speeding up")
                && e.text.contains(&format!("to {service:.2} m/s"))),
        "{marked:?}"
    );
    let rung: Vec<f64> = run
        .plans
        .iter()
        .flat_map(|p| p.speed_orders.iter().map(|o| o.0))
        .collect();
    assert!(marked.iter().all(|e| rung.contains(&e.t_s)), "{marked:?}");
    let last = speeds.last().expect("speeds").1;
    assert!(
        (last - service).abs() < 0.02 * service,
        "ends at {last} m/s"
    );
}
