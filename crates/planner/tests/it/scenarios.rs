//! The bundled scenarios: reached, audited, checked independently; the paper's three moving-ship
//! situations; reviewed snapshots of the plan summaries.

use cgtc_planner::{Scenario, Status};

use crate::{independent_check, lib};

fn load(name: &str) -> Scenario {
    cgtc_planner::bundled_scenario(name).expect("bundled scenario")
}

fn rounded(v: f64, digits: i32) -> f64 {
    let f = 10f64.powi(digits);
    // `+ 0.0` turns −0 into 0: a command of −1e-15° is no different from one of +1e-15°.
    (v * f).round() / f + 0.0
}

#[test]
fn bundled_scenarios_are_reached_and_audited() {
    let l = lib();
    for (name, _) in cgtc_planner::BUNDLED_SCENARIOS {
        let s = load(name);
        let plan = crate::plan_step(s.clone(), Some(l.clone()), name).expect("plan");
        assert_eq!(plan.status, Status::Reached, "{name}: {}", plan.reason);
        let a = plan.audit.as_ref().expect("audit");
        assert!(a.passed, "{name}: {:?}", a.failures);
        let bad = independent_check(&s, &plan, s.own_ship.domain_radius_m.unwrap_or(600.0));
        assert!(bad.is_empty(), "{name}: {bad:?}");
        // Reviewed snapshot of the summary (rounded so that it pins behaviour, not bits).
        let sm = &plan.summary;
        let summary = serde_json::json!({
            "cells": plan.steps.len(),
            "distance_m": rounded(sm.distance_m, 0),
            "steering_count": sm.steering_count,
            "steering_cost_deg": rounded(sm.steering_cost_deg, 1),
            "total_heading_change_deg": rounded(sm.total_heading_change_deg, 1),
            "min_clearance_per_obstacle_m": sm.min_clearance_per_obstacle_m.iter().map(|v| rounded(*v, 0)).collect::<Vec<_>>(),
            "min_distance_per_ship_m": sm.min_distance_per_ship_m.iter().map(|v| rounded(*v, 0)).collect::<Vec<_>>(),
            "audit_min_margin_m": a.min_margin_m.map(|m| rounded(m, 0)),
            "reasons": plan.steps.iter().map(|s| s.reason.label()).collect::<Vec<_>>(),
            "rudders_deg": plan.steps.iter().map(|s| rounded(s.rudder_deg, 2)).collect::<Vec<_>>(),
        });
        insta::assert_json_snapshot!(*name, summary);
    }
}

#[test]
fn paper_situations_keep_1500_m_and_only_situation_3_steers() {
    let l = lib();
    for (name, steers) in [
        ("situation-1", false),
        ("situation-2", false),
        ("situation-3", true),
    ] {
        let plan = crate::plan_step(load(name), Some(l.clone()), name).expect("plan");
        assert_eq!(plan.status, Status::Reached, "{name}");
        let a = plan.audit.as_ref().expect("audit");
        let real = a.distance_per_ship_m[0];
        assert!(
            real > 1500.0,
            "{name}: re-simulated minimum distance {real:.0} m"
        );
        assert!(plan.summary.min_distance_per_ship_m[0] > 1500.0);
        assert_eq!(
            plan.summary.steering_count > 0,
            steers,
            "{name}: steering count {}",
            plan.summary.steering_count
        );
        eprintln!(
            "{name}: minimum distance {real:.0} m (planned {:.0} m), steering {}",
            plan.summary.min_distance_per_ship_m[0], plan.summary.steering_count
        );
    }
}

#[test]
fn plans_are_deterministic() {
    let l = lib();
    let a = crate::plan_step(load("two-ships"), Some(l.clone()), "a").expect("plan");
    let b = crate::plan_step(load("two-ships"), Some(l), "b").expect("plan");
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.audit, b.audit);
}

#[test]
fn the_cells_stitch_within_2_m_on_every_bundled_scenario() {
    // Issue 11's target for exact splicing: the audit re-simulates the whole plan as one
    // continuous run of its rudder orders and measures how far the laid cells are from it
    // (`max_stitch_error_m`). Both circle-grid planners lay each cell at the previous cell's
    // end with its end state carried, so the gap stays at the audit's integration level.
    let l = lib();
    for (name, _) in cgtc_planner::BUNDLED_SCENARIOS {
        let s = load(name);
        let planner = cgtc_planner::PlanContext::new(s.clone(), l.clone(), name).expect("planner");
        let step = crate::plan_step(s, Some(l.clone()), name).expect("step rule");
        let search = cgtc_planner::plan_search(&planner).expect("search");
        for (which, plan) in [("step rule", step), ("search", search)] {
            let a = plan.audit.as_ref().expect("audit");
            assert!(
                a.max_stitch_error_m <= 2.0,
                "{name}, {which}: {} m",
                a.max_stitch_error_m
            );
        }
    }
}
