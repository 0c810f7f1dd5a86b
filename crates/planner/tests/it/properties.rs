//! Seeded property tests: random static fields and random moving-ship encounters. Every plan
//! must terminate within the step limit without a panic, and every plan returned as reached must
//! pass an independent re-simulation (a false "safe" is never allowed; a failure is). The
//! success rate and the failure reasons are printed (and recorded in docs/validation.md).
//!
//! Sizes: 2000 static fields and 500 encounters by default; `CGTC_PROPTEST_SCALE=k` multiplies
//! both for a larger run.

use std::collections::BTreeMap;

use cgtc_planner::{plan_search, MovingShip, Obstacle, PlanContext, Scenario, Status};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use crate::{free, independent_check, lib};

fn scale() -> usize {
    std::env::var("CGTC_PROPTEST_SCALE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1)
        .max(1)
}

fn runner(seed: u8) -> TestRunner {
    TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// (start heading, destination bearing, distance in R, obstacles as (along, across, radius)).
fn static_field() -> impl Strategy<Value = (f64, f64, f64, Vec<(f64, f64, f64)>)> {
    (
        0.0..360.0f64,
        0.0..360.0f64,
        4.0..12.0f64,
        prop::collection::vec((0.1..0.9f64, -0.25..0.25f64, 100.0..1500.0f64), 1..=8),
    )
}

fn build_static(h: f64, b: f64, dist_r: f64, obs: &[(f64, f64, f64)]) -> Scenario {
    let r = 600.0;
    let (sb, cb) = b.to_radians().sin_cos();
    let d = dist_r * r;
    let mut s = free(h, (d * sb, d * cb));
    for (k, (along, across, radius)) in obs.iter().enumerate() {
        // Along the route and to either side of it.
        let x = along * d * sb + across * d * cb;
        let y = along * d * cb - across * d * sb;
        s.obstacles.push(Obstacle {
            name: format!("o{k}"),
            x_east_m: x,
            y_north_m: y,
            radius_m: *radius,
        });
    }
    s
}

/// A ship as (range km, bearing, course, speed, domain).
type ShipDraw = (f64, f64, f64, f64, f64);

/// (start heading, ships).
fn encounter() -> impl Strategy<Value = (f64, Vec<ShipDraw>)> {
    (
        -30.0..30.0f64,
        prop::collection::vec(
            (
                3.0..12.0f64,
                -100.0..100.0f64,
                0.0..360.0f64,
                1.0..10.0f64,
                300.0..900.0f64,
            ),
            1..=3,
        ),
    )
}

fn build_encounter(h: f64, ships: &[ShipDraw]) -> Scenario {
    let mut s = free(h, (0.0, 12_000.0));
    for (j, (range_km, bearing, course, speed, domain)) in ships.iter().enumerate() {
        let (sb, cb) = bearing.to_radians().sin_cos();
        s.ships.push(MovingShip {
            name: format!("s{j}"),
            x_east_m: range_km * 1000.0 * sb,
            y_north_m: range_km * 1000.0 * cb,
            course_deg: *course,
            speed_mps: *speed,
            domain_radius_m: *domain,
            behaviour: Default::default(),
        });
    }
    s
}

fn reason_class(reason: &str) -> String {
    if reason.starts_with("no safe cell") && reason.contains("at t = 0 s") {
        // Every first cell from the start runs into a circle: the start itself is a trap.
        "no safe first cell".into()
    } else if reason.starts_with("no safe cell") {
        "no safe cell later".into()
    } else if reason.starts_with("not at the destination") {
        "step limit".into()
    } else if reason.starts_with("the audit failed") {
        "audit failed".into()
    } else {
        reason.chars().take(40).collect()
    }
}

/// Which planner a property run uses.
#[derive(Clone, Copy)]
enum Which {
    Step,
    Search,
}

fn run(label: &str, cases: usize, next: impl FnMut() -> Scenario) {
    run_with(Which::Step, label, cases, next)
}

fn run_with(which: Which, label: &str, cases: usize, mut next: impl FnMut() -> Scenario) {
    let l = lib();
    let (mut reached, mut failed, mut rejected) = (0usize, 0usize, 0usize);
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    let mut planned = 0;
    // Steps by rule, so the output shows which rules the random cases exercised.
    let mut rules: BTreeMap<String, usize> = BTreeMap::new();
    while planned < cases {
        let s = next();
        let max_steps = s.settings.max_steps;
        let planned_result = match which {
            Which::Step => crate::plan_step(s.clone(), Some(l.clone()), label),
            Which::Search => {
                PlanContext::new(s.clone(), l.clone(), label).and_then(|p| plan_search(&p))
            }
        };
        let plan = match planned_result {
            Ok(p) => p,
            Err(_) => {
                // Invalid input (start or destination inside an obstacle, overlapping domains):
                // refused with an error, as it must be; not a plan.
                rejected += 1;
                continue;
            }
        };
        planned += 1;
        for st in &plan.steps {
            let label = st.reason.label();
            let class = label.split(['_', '(']).next().unwrap_or_default();
            *rules.entry(class.to_string()).or_default() += 1;
        }
        assert!(
            plan.steps.len() <= max_steps,
            "{label}: {} steps",
            plan.steps.len()
        );
        match plan.status {
            Status::Reached => {
                reached += 1;
                let a = plan.audit.as_ref().expect("a reached plan is audited");
                assert!(
                    a.passed,
                    "{label}: reached but the audit failed: {:?}",
                    a.failures
                );
                let bad = independent_check(&s, &plan, 600.0);
                assert!(
                    bad.is_empty(),
                    "{label}: FALSE SAFE {bad:?}\n{}",
                    s.to_ron()
                );
            }
            _ => {
                failed += 1;
                *reasons.entry(reason_class(&plan.reason)).or_default() += 1;
            }
        }
    }
    eprintln!(
        "{label}: {planned} planned ({rejected} invalid inputs refused): {reached} reached ({:.1} %), {failed} failed {reasons:?}; steps by rule {rules:?}",
        100.0 * reached as f64 / planned as f64
    );
}

#[test]
fn random_static_fields_never_give_a_false_safe() {
    let mut r = runner(7);
    let strat = static_field();
    run("static fields", 2000 * scale(), || {
        let (h, b, d, obs) = strat.new_tree(&mut r).expect("value").current();
        build_static(h, b, d, &obs)
    });
}

#[test]
fn random_encounters_never_give_a_false_safe() {
    let mut r = runner(11);
    let strat = encounter();
    run("moving-ship encounters", 500 * scale(), || {
        let (h, ships) = strat.new_tree(&mut r).expect("value").current();
        build_encounter(h, &ships)
    });
}

#[test]
fn random_encounters_planned_by_the_search_never_give_a_false_safe() {
    // The default planner on the same kind of random encounters (another seed): every plan it
    // returns as reached passes the audit and the independent closed-form re-check.
    let mut r = runner(13);
    let strat = encounter();
    run_with(
        Which::Search,
        "search: moving-ship encounters",
        150 * scale(),
        || {
            let (h, ships) = strat.new_tree(&mut r).expect("value").current();
            build_encounter(h, &ships)
        },
    );
}

#[test]
fn random_static_fields_planned_by_the_search_never_give_a_false_safe() {
    let mut r = runner(17);
    let strat = static_field();
    run_with(
        Which::Search,
        "search: static fields",
        300 * scale(),
        || {
            let (h, b, d, obs) = strat.new_tree(&mut r).expect("value").current();
            build_static(h, b, d, &obs)
        },
    );
}
