//! Polygon keep-outs planned: seeded island fields (convex, star-shaped, bays) reached by the
//! search, every plan audited and checked again by a second method (the re-simulated track
//! against every edge by brute force, `independent_check`), no longer than 1.5 × the polygons'
//! lower bound; the paper's step rule and the grid refuse polygons by name.

use std::sync::Arc;

use cgtc_planner::bounds::{full_rudder_turn_radius_m, lower_bound};
use cgtc_planner::{plan_with, PlannerKind, Scenario, Status, World};

use super::{independent_check, lib};

/// Fields of the suite's seed (1) and of a seed no figure was tuned on (97): 16 and 8, or
/// `CGTC_POLYGON_FIELDS` of each (1000 for the issue's full run, some minutes).
fn fields() -> Vec<(u64, std::ops::Range<usize>)> {
    match std::env::var("CGTC_POLYGON_FIELDS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        Some(n) => vec![(1, 0..n), (97, 0..n)],
        None => vec![(1, 0..16), (97, 0..8)],
    }
}

#[test]
fn seeded_island_fields_are_reached_clear_of_the_land_and_near_the_bound() {
    let library = Arc::new(lib());
    let radius = library.settings().radius_m;
    let turn = full_rudder_turn_radius_m(&library).expect("turn radius");
    let mut worst: f64 = 0.0;
    for (seed, range) in fields() {
        for k in range {
            let (name, text) = cgtc_testkit::polygon_field(seed, k);
            let s = Scenario::from_ron(&text, &name).expect("a valid field");
            let plan = plan_with(PlannerKind::Search, s.clone(), Arc::clone(&library), &name)
                .expect("plan");
            assert_eq!(plan.status, Status::Reached, "{name}: {}", plan.reason);
            let audit = plan.audit.as_ref().expect("audited");
            assert!(audit.passed, "{name}: {:?}", audit.failures);
            assert_eq!(audit.clearance_per_polygon_m.len(), s.polygons.len());
            assert!(audit
                .clearance_per_polygon_m
                .iter()
                .all(|&c| c >= s.settings.clearance_m));
            let domain = s.own_ship.domain_radius_m.unwrap_or(radius);
            let bad = independent_check(&s, &plan, domain);
            assert!(bad.is_empty(), "{name}: {bad:?}");
            let world = World::new(&s, domain, radius);
            let start = nalgebra::Point2::new(s.own_ship.x_east_m, s.own_ship.y_north_m);
            let end = plan.steps.last().expect("steps").end.point();
            let lb =
                lower_bound(&world, &start, s.own_ship.heading_deg, &end, turn).expect("a bound");
            let ratio = plan.summary.distance_m / lb.bound_m;
            // A bound: never above the sailed path; and the path near it.
            assert!(
                ratio >= 1.0 - 1e-9,
                "{name}: the bound {} m exceeds the path",
                lb.bound_m
            );
            assert!(ratio <= 1.5, "{name}: {ratio:.3} × the lower bound");
            worst = worst.max(ratio);
        }
    }
    eprintln!("island fields: worst length ratio {worst:.3}");
}

#[test]
fn the_step_rule_and_the_grid_refuse_polygons_by_name() {
    let (name, text) = cgtc_testkit::polygon_field(1, 0);
    let s = Scenario::from_ron(&text, &name).expect("valid");
    for kind in [PlannerKind::Step, PlannerKind::Grid] {
        let e = plan_with(kind, s.clone(), Arc::new(lib()), &name)
            .expect_err("refused")
            .to_string();
        assert!(e.contains("polygons") && e.contains("search"), "{e}");
    }
}

#[test]
fn a_bay_opening_away_from_the_ship_is_sailed_round_not_into() {
    // A U of land 8 km wide opening north, the ship south of it bound north beyond it: the
    // straight line runs into the bay's floor. The way round one arm is at least
    // |(0,0)→(±4000, 3000)| + 6000 + |(±4000, 9000)→(0, 14000)| = 5000 + 6000 + 6403 m.
    let text = r#"Scenario(
    name: "bay",
    own_ship: OwnShip(vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0),
    destination: Destination(x_east_m: 0.0, y_north_m: 14000.0, arrival_tolerance_m: 300.0),
    polygons: [Polygon(name: "u", points: [(-4000.0, 3000.0), (4000.0, 3000.0), (4000.0, 9000.0), (2500.0, 9000.0), (2500.0, 4500.0), (-2500.0, 4500.0), (-2500.0, 9000.0), (-4000.0, 9000.0)])],
    settings: (clearance_m: 200.0),
)"#;
    let s = Scenario::from_ron(text, "bay").expect("valid");
    let plan = plan_with(PlannerKind::Search, s.clone(), Arc::new(lib()), "bay").expect("plan");
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert!(independent_check(&s, &plan, 900.0).is_empty());
    let round = 5000.0 + 6000.0 + (4000f64.powi(2) + 5000f64.powi(2)).sqrt() - 300.0;
    assert!(
        plan.summary.distance_m >= round,
        "{} m is shorter than the way round the arm",
        plan.summary.distance_m
    );
}

#[test]
fn a_long_coast_of_short_edges_is_sailed_round_its_headland() {
    // The headland rises about 4 km north at x = 0; the ship bound from (−18, 3) km to
    // (18, 3) km must pass north of its tip keeping the clearance: the independent check
    // measures every re-simulated sample against all 2500 edges (16 m apart; the benchmark
    // `polygons/coast_20000` takes 20 000).
    let text = cgtc_testkit::coast_scenario(2500);
    let s = Scenario::from_ron(&text, "coast").expect("valid");
    let plan = plan_with(PlannerKind::Search, s.clone(), Arc::new(lib()), "coast").expect("plan");
    assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
    assert!(plan.audit.as_ref().is_some_and(|a| a.passed));
    let bad = independent_check(&s, &plan, 600.0);
    assert!(bad.is_empty(), "{bad:?}");
}

#[test]
fn a_search_that_fails_among_polygons_says_why_and_does_not_fall_back_to_the_step_rule() {
    // Was: a failed search in still water fell back to the step rule, whose refusal of
    // polygons came back as bad input (exit 2) instead of the search's failure (exit 3).
    let (name, text) = cgtc_testkit::polygon_field(1, 0);
    let mut s = Scenario::from_ron(&text, &name).expect("valid");
    s.settings.search.max_expansions = 2;
    let plan = plan_with(PlannerKind::Search, s, Arc::new(lib()), &name).expect("a plan, failed");
    assert_eq!(plan.status, Status::Failed);
    assert!(plan.reason.contains("search"), "{}", plan.reason);
    assert!(!plan.reason.contains("polygons"), "{}", plan.reason);
}
