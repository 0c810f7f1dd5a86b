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

#[test]
fn two_planning_ships_that_start_inside_each_others_domains_open_the_range_instead_of_closing_it() {
    // Two planning ships 15 km east of the own ship's way, both bound north: t1 1000 m astern
    // of t0 and overtaking it at 7 m/s against 4, their domains 900 m each, inside each
    // other's 1800 m sum from the start (as ships placed against the own ship alone may start:
    // the suite's enc-453, 996 m apart). Neither can plan with the full sum (the planners
    // refuse a start inside a domain), and the loop's floor (the sum shrunk to 90 % of the
    // range when the ship is found inside) cannot be met by shrinking the other's domain
    // alone: 900 m is not below the ship's own 900 m. Before the own domain was shrunk for
    // such a plan (and every other ship's grown by as much), each sailed on with no plan and t1
    // ran through t0 (enc-453: 68 m, measured 2026-12-25 on 28c4d05). Now t1 keeps above the
    // floor of its first replans (about 900 m; enc-453: 918 m); checked at 80 % of the start.
    let s = Scenario::from_ron(
        r#"(name: "overtaking planners", own_ship: (vessel: "paper-usv", x_east_m: 0.0,
        y_north_m: 0.0, heading_deg: 0.0, domain_radius_m: Some(600.0)), destination: (x_east_m:
        0.0, y_north_m: 6000.0, arrival_tolerance_m: 300.0), ships: [
          (name: "t0", x_east_m: 15000.0, y_north_m: 0.0, course_deg: 0.0, speed_mps: 4.0,
           domain_radius_m: 900.0, behaviour: Planner(destination: (x_east_m: 15000.0,
           y_north_m: 8000.0, arrival_tolerance_m: 300.0))),
          (name: "t1", x_east_m: 15000.0, y_north_m: -1000.0, course_deg: 0.0, speed_mps: 7.0,
           domain_radius_m: 900.0, behaviour: Planner(destination: (x_east_m: 15000.0,
           y_north_m: 11000.0, arrival_tolerance_m: 300.0)))])"#,
        "t",
    )
    .expect("scenario");
    let run = simulate(&s, None, 0, false, "t").expect("run");
    assert!(run.reached, "{}", run.reason);
    let (t0, t1) = (&run.planners[0], &run.planners[1]);
    assert!(t0.reached && t1.reached, "{:?} {:?}", t0.events, t1.events);
    let between = t0.min_distance_m[2].expect("t1 seen by t0");
    assert!(
        between >= 800.0,
        "t0 and t1 came within {between} m of each other"
    );
    // Inside the sum, as at the start: an entry each, and said to be one from the start.
    assert_eq!(t0.domain_violations, vec![t1.name.clone()]);
    assert_eq!(t0.started_within, t0.domain_violations);
    assert_eq!(t1.started_within, vec![t0.name.clone()]);
}
