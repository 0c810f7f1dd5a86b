//! The closed loop against what can be worked out without it: the plan sailed where nothing
//! changes, a surprise that a plan made once cannot survive, determinism, bad input.

mod current;

use cgtc_planner::{bundled_scenario, Scenario, Status};
use cgtc_sim::{simulate, tracks_csv, Event, Trigger};
use cgtc_world::{Behaviour, CourseChange};

fn surprise() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/closed-loop/surprise-turn.ron"
    );
    Scenario::load(std::path::Path::new(path)).expect("scenario")
}

#[test]
fn with_ships_on_their_courses_and_exact_sensing_the_loop_sails_the_first_plan() {
    // Nothing the plan assumed changes, so no replan is due, and the executed track is the
    // plan re-simulated: the audit's re-simulation (adaptive Dormand–Prince) and the loop's
    // (RK4 at 1/13 s, the loop's step split into whole steps) of the same rudder orders
    // agree on the least distances to well within a metre (measured 0.045, 0.050, 0.037 m).
    let s = bundled_scenario("three-ships").expect("bundled");
    let run = simulate(&s, None, 0, false, "three-ships").expect("run");
    assert!(run.reached, "{}", run.reason);
    assert!(run.events.is_empty(), "{:?}", run.events);
    assert!(run.domain_violations.is_empty());
    let plan = cgtc_planner::plan_scenario(s, None, "three-ships").expect("plan");
    assert_eq!(plan.status, Status::Reached);
    let audit = plan.audit.expect("audit");
    for (j, (a, b)) in run
        .min_distance_per_ship_m
        .iter()
        .zip(&audit.distance_per_ship_m)
        .enumerate()
    {
        assert!((a - b).abs() < 1.0, "ship {j}: loop {a} m, audit {b} m");
    }
}

#[test]
fn a_ship_turning_onto_a_collision_course_is_avoided_by_replanning_and_not_by_a_plan_made_once() {
    // surprise-turn.ron: at 300 s the other ship turns from 180° onto 234.8°, the collision
    // course worked out in the file (closest approach 0 for an instant turn). At 1°/s the turn
    // takes 55 s, in which it sails 275 m on an arc instead of the chord: the track is off the
    // straight collision line by well under 275 m, far inside the 1500 m domain sum.
    let s = surprise();
    let sum = 600.0 + 900.0;
    let closed = simulate(&s, None, 0, false, "surprise").expect("run");
    assert!(closed.reached, "{}", closed.reason);
    assert!(
        closed.min_distance_per_ship_m[0] >= sum,
        "closed loop {} m",
        closed.min_distance_per_ship_m[0]
    );
    // The first replan is triggered by the prediction, once the turn has moved the ship
    // 50 m off it (after 300 s, within the next periods), and starts at a cell's end.
    match closed.events.first() {
        Some(Event::Replan {
            t_s,
            trigger: Trigger::PredictionOff,
            start_t_s,
            ..
        }) => {
            assert!(*t_s > 300.0 && *t_s <= 400.0, "first replan at {t_s} s");
            assert!(start_t_s >= t_s);
        }
        other => panic!("expected a replan on the prediction, got {other:?}"),
    }
    // Planned once (no replan): the own ship holds on into it.
    let mut once = s.clone();
    once.settings.simulation.replan = false;
    let open = simulate(&once, None, 0, false, "surprise once").expect("run");
    assert!(open.events.is_empty());
    assert!(
        open.min_distance_per_ship_m[0] < 600.0,
        "planned once {} m",
        open.min_distance_per_ship_m[0]
    );
    assert_eq!(open.domain_violations, vec![0]);
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_another_seed_other_ones() {
    let mut s = surprise();
    s.settings.simulation.sensing.position_sigma_m = 10.0;
    s.settings.simulation.sensing.course_sigma_deg = 1.0;
    s.settings.simulation.sensing.period_s = 5.0;
    let a = simulate(&s, None, 11, false, "a").expect("run");
    let b = simulate(&s, None, 11, false, "b").expect("run");
    let c = simulate(&s, None, 12, false, "c").expect("run");
    assert_eq!(tracks_csv(&a), tracks_csv(&b));
    assert_eq!(cgtc_sim::events_jsonl(&a), cgtc_sim::events_jsonl(&b));
    assert_ne!(cgtc_sim::events_jsonl(&a), cgtc_sim::events_jsonl(&c));
    // With 10 m and 1° of sensing error the loop still keeps the domains.
    for r in [&a, &c] {
        assert!(r.reached, "{}", r.reason);
        assert!(
            r.domain_violations.is_empty(),
            "{:?}",
            r.min_distance_per_ship_m
        );
    }
}

#[test]
fn bad_behaviours_and_settings_are_refused_naming_the_field() {
    let mut s = surprise();
    s.ships[0].behaviour = Behaviour::Course {
        changes: vec![
            CourseChange {
                t_s: 300.0,
                course_deg: 235.0,
                speed_mps: 5.0,
            },
            CourseChange {
                t_s: 200.0,
                course_deg: 180.0,
                speed_mps: 5.0,
            },
        ],
    };
    let e = simulate(&s, None, 0, false, "bad")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("ships[0].behaviour.changes[1].t_s"), "{e}");
    let mut s = surprise();
    s.ships[0].behaviour = Behaviour::Course {
        changes: vec![CourseChange {
            t_s: 300.0,
            course_deg: f64::NAN,
            speed_mps: 5.0,
        }],
    };
    let e = simulate(&s, None, 0, false, "bad")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("changes[0].course_deg"), "{e}");
    let mut s = surprise();
    s.settings.simulation.step_s = 2.0;
    let e = simulate(&s, None, 0, false, "bad")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("settings.simulation.step_s"), "{e}");
}

#[test]
fn behaviours_read_from_ron_and_json_alike() {
    let s = surprise();
    let json = serde_json::to_string(&s).expect("json");
    assert!(
        json.contains(r#""behaviour":{"Course":{"changes":[{"t_s":300.0"#),
        "{json}"
    );
    let back: Scenario = serde_json::from_str(&json).expect("back");
    assert_eq!(back, s);
}

#[test]
fn seeded_surprises_on_the_encounter_suite_never_error_and_repeat_byte_for_byte() {
    // A bounded few in every run; CGTC_SIM_RUNS=n for a longer pass (n runs over the suite's
    // files and seeds). Every run must come back (no error, no panic); the loop's verdicts are
    // measured in docs/closed-loop.md, not asserted here.
    let runs: usize = std::env::var("CGTC_SIM_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(6);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/encounters");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("suite")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    let speed = cgtc_mmg::Vessel::bundled("paper-usv")
        .expect("vessel")
        .service_speed_mps;
    for k in 0..runs {
        let f = &files[(k * 37) % files.len()];
        let s = Scenario::load(f).expect("scenario");
        let s = cgtc_sim::with_surprises(&s, speed, k as u64);
        let a = simulate(&s, None, k as u64, false, "suite").expect("a run");
        if k == 0 {
            let b = simulate(&s, None, k as u64, false, "suite").expect("a run");
            assert_eq!(tracks_csv(&a), tracks_csv(&b));
        }
        assert!(a.end_t_s > 0.0);
    }
}

#[test]
fn a_run_too_long_to_record_is_refused_before_it_starts() {
    // 5000 km north at paper-usv's service speed: the default limit, 3 × the straight run +
    // 30 min, is about 2.5e6 steps of 1 s; with ten ships, 11 tracks: about 2.8e7 samples,
    // over the 2e7 the loop records.
    let mut s = Scenario::free_water("paper-usv", 0.0, (0.0, 5.0e6));
    s.settings.max_steps = 10_000;
    for k in 0..10 {
        s.ships.push(cgtc_world::MovingShip {
            name: format!("far {k}"),
            x_east_m: 1.0e6 + 1.0e4 * k as f64,
            y_north_m: 0.0,
            course_deg: 90.0,
            speed_mps: 5.0,
            domain_radius_m: 500.0,
            behaviour: Behaviour::Straight,
        });
    }
    let e = simulate(&s, None, 0, false, "long")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("max_time_s"), "{e}");
}
