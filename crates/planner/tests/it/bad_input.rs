//! Bad input is an error naming the problem.

use cgtc_planner::{MovingShip, Obstacle, PlanContext, PlanError, Scenario};

use crate::{free, lib};

fn check(s: Scenario, needles: &[&str]) {
    let err = crate::plan_step(s, Some(lib()), "bad.ron").expect_err("refused");
    let text = err.to_string();
    for n in needles {
        assert!(text.contains(n), "`{n}` missing from: {text}");
    }
}

fn ob(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle {
        name: "rock".into(),
        x_east_m: x,
        y_north_m: y,
        radius_m: r,
    }
}

#[test]
fn start_or_destination_inside_an_obstacle() {
    let mut s = free(0.0, (0.0, 5000.0));
    s.obstacles.push(ob(100.0, 0.0, 300.0));
    check(s, &["start", "obstacles[0] `rock`"]);
    let mut s = free(0.0, (0.0, 5000.0));
    s.obstacles.push(ob(0.0, 5100.0, 300.0));
    check(s, &["destination", "inside"]);
}

#[test]
fn a_destination_walled_off_by_overlapping_obstacles() {
    // Ten circles of radius 450 m on a circle of radius 1500 m about the destination: centres
    // 2 · 1500 · sin 18° = 927 m apart, less than 2 · (450 + 50) m with the clearance: closed;
    // the inner edge keeps 1500 − 500 = 1000 m from the destination, more than the 300 m
    // tolerance.
    let mut s = free(0.0, (0.0, 8000.0));
    for k in 0..10 {
        let a = f64::from(k) * std::f64::consts::TAU / 10.0;
        s.obstacles
            .push(ob(1500.0 * a.cos(), 8000.0 + 1500.0 * a.sin(), 450.0));
    }
    check(
        s.clone(),
        &[
            "cannot be reached",
            "10 overlapping obstacles",
            "wall it off",
        ],
    );
    // With one left out the gap is 2 · 1500 · sin 36° − 2 · 500 = 763 m: planned, not refused.
    s.obstacles.remove(4);
    assert!(crate::plan_step(s, Some(lib()), "gap.ron").is_ok());
}

#[test]
fn overlapping_start_domain() {
    let mut s = free(0.0, (0.0, 5000.0));
    s.ships.push(MovingShip {
        name: "x".into(),
        x_east_m: 1000.0,
        y_north_m: 0.0,
        course_deg: 0.0,
        speed_mps: 3.0,
        domain_radius_m: 900.0,
        behaviour: Default::default(),
    });
    check(s, &["overlaps", "ships[0]"]);
}

#[test]
fn nan_zero_and_negative_values_name_the_field() {
    let mut s = free(f64::NAN, (0.0, 5000.0));
    check(s.clone(), &["own_ship.heading_deg", "finite"]);
    s = free(0.0, (0.0, 5000.0));
    s.obstacles.push(ob(3000.0, 3000.0, 0.0));
    check(s.clone(), &["obstacles[0].radius_m", "positive"]);
    s.obstacles[0].radius_m = -5.0;
    check(s.clone(), &["obstacles[0].radius_m"]);
    s = free(0.0, (0.0, 1e12));
    check(s.clone(), &["destination.y_north_m", "10 000 km"]);
    s = free(0.0, (0.0, 5000.0));
    s.destination.arrival_tolerance_m = 0.0;
    check(s.clone(), &["destination.arrival_tolerance_m"]);
    s = free(0.0, (0.0, 5000.0));
    s.own_ship.domain_radius_m = Some(-600.0);
    check(s.clone(), &["own_ship.domain_radius_m"]);
    s = free(0.0, (0.0, 5000.0));
    s.own_ship.speed_mps = Some(9.0);
    check(s.clone(), &["own_ship.speed_mps", "6.1733"]);
    s = free(0.0, (0.0, 5000.0));
    s.ships.push(MovingShip {
        name: String::new(),
        x_east_m: 9000.0,
        y_north_m: 0.0,
        course_deg: 0.0,
        speed_mps: f64::INFINITY,
        domain_radius_m: 900.0,
        behaviour: Default::default(),
    });
    check(s, &["ships[0].speed_mps"]);
    for bad in [f64::NAN, -0.5, 1e6] {
        let mut s = free(0.0, (0.0, 5000.0));
        s.settings.turn_penalty_ratio = bad;
        check(s, &["settings.turn_penalty_ratio"]);
    }
}

#[test]
fn unknown_vessel_and_library_for_another_vessel() {
    let mut s = free(0.0, (0.0, 5000.0));
    s.own_ship.vessel = "titanic".into();
    check(s, &["unknown vessel", "titanic"]);
    let mut s = free(0.0, (0.0, 5000.0));
    s.own_ship.vessel = "kvlcc2".into();
    let err = PlanContext::new(s, lib(), "x").expect_err("mismatch");
    assert!(
        matches!(
            err,
            PlanError::Cells(cgtc_cells::CellError::Mismatch { .. })
        ),
        "{err}"
    );
}

#[test]
fn malformed_scenario_files() {
    for text in ["Scenario(", "Scenario(name: 3)", "", "Scenario(name: \"x\", own_ship: OwnShip(vessel: \"paper-usv\", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0), destination: Destination(x_east_m: 0.0, y_north_m: 1.0, arrival_tolerance_m: 10.0), bogus: 1)"] {
        match Scenario::from_ron(text, "m.ron") {
            Err(e @ cgtc_planner::WorldError::Parse { .. }) => {
                let message = e.to_string();
                assert!(message.starts_with("m.ron: malformed scenario RON: "), "{message}");
                // The parser's error is kept as the source, and the message ends with it.
                let source = std::error::Error::source(&e).expect("a source");
                let ron = source
                    .downcast_ref::<ron::error::SpannedError>()
                    .expect("the RON error itself");
                assert!(message.ends_with(&ron.to_string()), "{message}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }
}

#[test]
fn malformed_scenario_json_keeps_the_parser_error_as_its_source() {
    let e = Scenario::from_json("{\"name\": 3", "m.json").expect_err("malformed");
    let message = e.to_string();
    assert!(
        message.starts_with("m.json: malformed scenario JSON: "),
        "{message}"
    );
    let source = std::error::Error::source(&e).expect("a source");
    let json = source
        .downcast_ref::<serde_json::Error>()
        .expect("the JSON error itself");
    assert!(message.ends_with(&json.to_string()), "{message}");
    // The same failure twice gives equal errors; another origin does not.
    assert_eq!(
        Scenario::from_json("{\"name\": 3", "m.json").err(),
        Some(e.clone())
    );
    assert_ne!(Scenario::from_json("{\"name\": 3", "n.json").err(), Some(e));
}

#[test]
fn an_unknown_bundled_scenario_names_the_bundled_ones() {
    let e = cgtc_planner::bundled_scenario("nowhere").expect_err("not bundled");
    assert!(matches!(e, PlanError::UnknownScenario { .. }), "{e:?}");
    assert!(
        e.to_string()
            .starts_with("nowhere: no bundled scenario of that name; bundled: small-obstacle, "),
        "{e}"
    );
}

#[test]
fn angles_beyond_ten_turns_and_too_many_obstacles_are_refused() {
    // Issue 13: headings of 1e14° failed later; 45·2³¹° was read as 315°.
    check(
        free(1e14, (0.0, 5000.0)),
        &["own_ship.heading_deg", "1e14", "3600"],
    );
    check(
        free(45.0 * 2f64.powi(31), (0.0, 5000.0)),
        &["own_ship.heading_deg", "3600"],
    );
    let mut s = free(0.0, (0.0, 5000.0));
    s.ships.push(MovingShip {
        name: "x".into(),
        x_east_m: 5000.0,
        y_north_m: 0.0,
        course_deg: -1e9,
        speed_mps: 3.0,
        domain_radius_m: 100.0,
        behaviour: Default::default(),
    });
    check(s, &["ships[0].course_deg", "-1e9"]);
    let mut s = free(0.0, (0.0, 5000.0));
    s.obstacles = (0..10_001)
        .map(|k| ob(1e5 + f64::from(k), 1e5, 1.0))
        .collect();
    check(s, &["obstacles", "10001", "at most 10000"]);
    // Within the bounds: accepted (a heading of −720° is −720°, two turns).
    let plan = crate::plan_step(free(-720.0, (0.0, 5000.0)), Some(lib()), "ok").expect("plan");
    assert!(!plan.steps.is_empty());
}
