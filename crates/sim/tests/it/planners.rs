//! Ships that plan for themselves (`behaviour: Planner`): each sails by its own model and plans
//! and replans as the own ship does; once arrived it leaves the scene.

use cgtc_planner::Scenario;
use cgtc_sim::simulate;

/// The own ship north from the origin to 12 km; another ship at the own ship's speed from 12 km
/// north, southbound to the origin: head-on, each bound past the other.
fn head_on() -> Scenario {
    Scenario::from_ron(
        r#"(name: "head-on planners", own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0,
        heading_deg: 0.0, domain_radius_m: Some(600.0)), destination: (x_east_m: 0.0,
        y_north_m: 12000.0, arrival_tolerance_m: 300.0), ships: [
          (name: "other", x_east_m: 0.0, y_north_m: 12000.0, course_deg: 180.0, speed_mps: 6.1733,
           domain_radius_m: 600.0, behaviour: Planner(destination: (x_east_m: 0.0, y_north_m: 0.0,
           arrival_tolerance_m: 300.0)))])"#,
        "t",
    )
    .expect("scenario")
}

#[test]
fn two_planning_ships_head_on_both_arrive_and_keep_the_domain_sum() {
    // Each plans against the other as a ship on its course; when the other alters, its
    // prediction is off and it plans again. Both must arrive, and neither come within the
    // 1200 m domain sum of the other.
    let s = head_on();
    let run = simulate(&s, None, 0, false, "t").expect("run");
    assert!(run.reached, "{}", run.reason);
    assert_eq!(run.planners.len(), 1);
    let p = &run.planners[0];
    assert!(p.reached, "{:?}", p.events);
    assert!(p.domain_violations.is_empty(), "{:?}", p.min_distance_m);
    assert!(
        run.domain_violations.is_empty(),
        "{:?}",
        run.min_distance_per_ship_m
    );
    // Both measure the same least distance between them (the same tracks).
    let d_own = run.min_distance_per_ship_m[0];
    let d_other = p.min_distance_m[0].expect("own seen");
    assert!((d_own - d_other).abs() < 1e-6, "{d_own} against {d_other}");
    assert!(d_own >= 1200.0);
    // Its track ends when it arrives, as it leaves the scene; the other ship's track shows its
    // rudder, from its own model.
    let last = run.ships[0].last().expect("track");
    assert!(
        (last.t_s - p.end_t_s).abs() < 1e-9,
        "{} against {}",
        last.t_s,
        p.end_t_s
    );
    assert!(run.ships[0].iter().any(|q| q.rudder_deg != 0.0));
    // Once the own ship alters, the other's prediction of it is off and it plans again: its
    // events are written with its name.
    assert!(!p.events.is_empty());
    let events = cgtc_sim::events_jsonl(&run);
    assert!(events.contains(r#""ship":"other""#), "{events}");
    // The same seed, the same bytes.
    let again = simulate(&s, None, 0, false, "t").expect("run");
    assert_eq!(cgtc_sim::tracks_csv(&run), cgtc_sim::tracks_csv(&again));
}

#[test]
fn a_planning_ship_that_cannot_make_way_is_refused_by_name() {
    let mut s = head_on();
    s.ships[0].speed_mps = 0.0;
    let e = simulate(&s, None, 0, false, "t")
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("ships[0].speed_mps") && e.contains("Planner"),
        "{e}"
    );
}

#[test]
fn with_planners_sends_every_ship_beyond_the_own_route_on_its_course() {
    // three-ships: each ship's destination lies on its course (the cross product of the course
    // and the way to the destination is zero), ahead of it, and 3 km or more beyond the
    // point of its course nearest the own route (the route's x = 0 … 12 km north).
    let s = cgtc_planner::bundled_scenario("three-ships").expect("scenario");
    let p = cgtc_sim::with_planners(&s, 6.1733);
    for (a, b) in s.ships.iter().zip(&p.ships) {
        let cgtc_world::Behaviour::Planner { destination: d } = &b.behaviour else {
            panic!("not a planner: {b:?}");
        };
        let (ux, uy) = (
            a.course_deg.to_radians().sin(),
            a.course_deg.to_radians().cos(),
        );
        let (dx, dy) = (d.x_east_m - a.x_east_m, d.y_north_m - a.y_north_m);
        assert!((ux * dy - uy * dx).abs() < 0.2, "off its course: {d:?}");
        assert!(ux * dx + uy * dy > 3000.0, "not ahead: {d:?}");
    }
    p.validate("t").expect("valid");
}
