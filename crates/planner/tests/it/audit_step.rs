//! The convergence study that fixes the audit's integration step
//! (`cgtc_planner::audit::AUDIT_STEP_MULTIPLE`): every bundled scenario planned by the step rule
//! (`PlanContext::plan`) and by the search (`plan_search`), each plan re-simulated at steps of
//! 1, 2, 4, … default steps and at half of each; the difference of the two tracks at the coarse
//! track's samples estimates the coarse track's error (RK4: the error at h is 16/15 of it). The
//! table is printed and copied into docs/performance.md:
//!
//! `cargo test -p cgtc-planner --release --test it audit_step -- --ignored --nocapture`
//!
//! Ignored by default: it plans 16 times and re-simulates each plan a dozen times (a study, not a
//! check of behaviour; the verdicts at the adopted step are what the ordinary tests check).

use cgtc_mmg::{Ship, ShipState, Simulator, Vessel};
use cgtc_planner::audit::{
    audit, audit_with_step, resimulate, resimulate_adaptive, resimulate_fixed, AUDIT_STEP_MULTIPLE,
    AUDIT_TRACK_TOLERANCE_M,
};
use cgtc_planner::{plan_search, Plan, PlanContext, Scenario};

use crate::lib;

/// The step multiples studied.
const MULTIPLES: [f64; 7] = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];

/// Largest distance (m) between `track` and the `reference` track, at the samples of `track`,
/// the reference interpolated linearly between its samples (with the reference at 0.04 s
/// steps the interpolation adds at most ~1e-4 m on the tightest turn: chord²/(8 × 64 m)).
fn distance_to_reference_m(track: &[ShipState], reference: &[ShipState]) -> f64 {
    track
        .iter()
        .map(|c| {
            let k = reference
                .partition_point(|f| f.t_s < c.t_s)
                .clamp(1, reference.len() - 1);
            let (a, b) = (&reference[k - 1], &reference[k]);
            let f = if b.t_s > a.t_s {
                ((c.t_s - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let p = a.lerp(b, f);
            (c.x_east_m - p.x_east_m).hypot(c.y_north_m - p.y_north_m)
        })
        .fold(0.0, f64::max)
}

/// Largest distance (m) between the positions of the track at step h and the track at h/2, at
/// the coarse track's samples (the fine track interpolated linearly between its samples, which
/// lie at most h/2 apart; the coarse samples are among the fine ones but for rounding).
fn track_difference_m(coarse: &[ShipState], fine: &[ShipState]) -> f64 {
    coarse
        .iter()
        .filter_map(|c| {
            let k = fine.partition_point(|f| f.t_s < c.t_s - 1e-9);
            let f = fine.get(k)?;
            (f.t_s - c.t_s).abs().lt(&1e-6).then_some((c, f))
        })
        .map(|(c, f)| (c.x_east_m - f.x_east_m).hypot(c.y_north_m - f.y_north_m))
        .fold(0.0, f64::max)
}

fn plans() -> Vec<(String, Scenario, Plan, f64, f64)> {
    let l = lib();
    let mut out = Vec::new();
    for (name, _) in cgtc_planner::BUNDLED_SCENARIOS {
        let s = cgtc_planner::bundled_scenario(name).expect("scenario");
        let planner = PlanContext::new(s.clone(), l.clone(), name).expect("planner");
        let (domain, radius) = (planner.domain_m(), planner.radius_m());
        let step = planner.step_rule().plan().expect("plan");
        let search = plan_search(&planner).expect("plan");
        out.push((
            format!("{name} (step rule)"),
            s.clone(),
            step,
            domain,
            radius,
        ));
        out.push((format!("{name} (search)"), s, search, domain, radius));
    }
    out
}

#[test]
#[ignore = "a study: prints the table of docs/performance.md"]
fn audit_step_convergence_study() {
    let vessel = Vessel::bundled("paper-usv").expect("vessel");
    let h0 = Simulator::default_step_s(&Ship::new(vessel.clone()).expect("ship"));
    let plans = plans();
    let mut worst = vec![0.0f64; MULTIPLES.len()];
    println!(
        "| plan | {} |",
        MULTIPLES.map(|m| format!("{m}×")).join(" | ")
    );
    println!("|---|{}", "---|".repeat(MULTIPLES.len()));
    for (label, s, plan, _, _) in &plans {
        let mut row = Vec::new();
        for (k, m) in MULTIPLES.iter().enumerate() {
            let h = m * h0;
            let coarse = resimulate_fixed(s, &vessel, plan, h).expect("coarse");
            let fine = resimulate_fixed(s, &vessel, plan, 0.5 * h).expect("fine");
            let d = track_difference_m(&coarse, &fine);
            worst[k] = worst[k].max(d);
            row.push(format!("{d:.2e}"));
        }
        println!("| {label} | {} |", row.join(" | "));
    }
    println!(
        "| **largest** | {} |",
        worst
            .iter()
            .map(|d| format!("**{d:.2e}**"))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let chosen = MULTIPLES
        .iter()
        .zip(&worst)
        .filter(|(_, d)| **d <= AUDIT_TRACK_TOLERANCE_M)
        .map(|(m, _)| *m)
        .fold(0.0, f64::max);
    println!("default step {h0:.4} s; largest multiple within {AUDIT_TRACK_TOLERANCE_M} m: {chosen} ({:.3} s); adopted {AUDIT_STEP_MULTIPLE}", chosen * h0);
    assert!(
        AUDIT_STEP_MULTIPLE <= chosen,
        "the adopted multiple {AUDIT_STEP_MULTIPLE} is beyond what the study allows ({chosen})"
    );
    // The verdicts at the adopted step are those at the default step.
    for (label, s, plan, domain, radius) in &plans {
        let at = |h: f64| audit_with_step(s, &vessel, plan, *domain, *radius, h).expect("audit");
        let (a, b) = (at(h0), at(AUDIT_STEP_MULTIPLE * h0));
        assert_eq!(
            a.passed, b.passed,
            "{label}: {:?} vs {:?}",
            a.failures, b.failures
        );
        println!(
            "{label}: passed {} at both; min margin {:?} m vs {:?} m",
            a.passed, a.min_margin_m, b.min_margin_m
        );
    }
    // And on the 20 seeded fields, the step rule's plans.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fields");
    for k in 1..=20 {
        let s = Scenario::load(&root.join(format!("field-{k:02}.ron"))).expect("field");
        let planner = PlanContext::new(s.clone(), lib(), "field").expect("planner");
        let plan = planner.step_rule().plan().expect("plan");
        let (d, r) = (planner.domain_m(), planner.radius_m());
        let at = |h: f64| audit_with_step(&s, &vessel, &plan, d, r, h).expect("audit");
        let (a, b) = (at(h0), at(AUDIT_STEP_MULTIPLE * h0));
        assert_eq!(
            a.passed, b.passed,
            "field-{k:02}: {:?} vs {:?}",
            a.failures, b.failures
        );
        println!(
            "field-{k:02}: passed {} at both; min margin {:?} m vs {:?} m",
            a.passed, a.min_margin_m, b.min_margin_m
        );
    }
}

/// The audit's adaptive re-simulation against the converged track (fixed RK4 steps at half the
/// default step, aligned with the rudder's kinks: within 1e-8–1.5e-3 m of the track at a quarter
/// step by the table above), over every bundled plan by both planners: the table of
/// docs/performance.md, and the verdicts against the fixed 4× step the audit used before.
#[test]
#[ignore = "a study: prints the table of docs/performance.md"]
fn adaptive_audit_study() {
    let vessel = Vessel::bundled("paper-usv").expect("vessel");
    let ship = Ship::new(vessel.clone()).expect("ship");
    let h0 = Simulator::default_step_s(&ship);
    println!("| plan | adaptive steps (rejected) | evaluations | RK4 4× evaluations | largest distance to the converged track (m) |");
    println!("|---|---|---|---|---|");
    let mut worst = 0.0f64;
    for (label, s, plan, domain, radius) in &plans() {
        let reference = resimulate_fixed(s, &vessel, plan, 0.5 * h0).expect("reference");
        let (adaptive, stats) = resimulate_adaptive(s, &vessel, plan).expect("adaptive");
        let fixed4 = resimulate_fixed(s, &vessel, plan, AUDIT_STEP_MULTIPLE * h0).expect("4x");
        let d = distance_to_reference_m(&adaptive, &reference);
        worst = worst.max(d);
        println!(
            "| {label} | {} ({}) | {} | {} | {d:.2e} |",
            stats.accepted,
            stats.rejected,
            stats.evaluations,
            4 * (fixed4.len() - 1)
        );
        let a = audit(s, &vessel, plan, *domain, *radius).expect("audit");
        let b = audit_with_step(s, &vessel, plan, *domain, *radius, AUDIT_STEP_MULTIPLE * h0)
            .expect("audit");
        assert_eq!(
            a.passed, b.passed,
            "{label}: {:?} vs {:?}",
            a.failures, b.failures
        );
        println!(
            "{label}: passed {} at both; min margin {:?} m vs {:?} m (fixed 4×)",
            a.passed, a.min_margin_m, b.min_margin_m
        );
    }
    println!("| **largest** | | | | **{worst:.2e}** |");
    assert!(worst <= AUDIT_TRACK_TOLERANCE_M, "{worst} m");
}

/// The audit's adaptive re-simulation of two bundled plans (a static field and a three-ship
/// encounter, by the step rule) lies within [`AUDIT_TRACK_TOLERANCE_M`] of the fixed-step track
/// at the default step (itself within 2.5e-2 m of the converged one: table in
/// docs/performance.md), and passes the audit as that track does.
#[test]
fn adaptive_audit_track_matches_the_fixed_step_track() {
    let vessel = Vessel::bundled("paper-usv").expect("vessel");
    let h0 = Simulator::default_step_s(&Ship::new(vessel.clone()).expect("ship"));
    for name in ["multi-obstacle", "three-ships"] {
        let s = cgtc_planner::bundled_scenario(name).expect("scenario");
        let planner = PlanContext::new(s.clone(), lib(), name).expect("planner");
        let plan = planner.step_rule().plan().expect("plan");
        let reference = resimulate_fixed(&s, &vessel, &plan, h0).expect("reference");
        let adaptive = resimulate(&s, &vessel, &plan).expect("adaptive");
        let d = distance_to_reference_m(&adaptive, &reference);
        assert!(d <= AUDIT_TRACK_TOLERANCE_M, "{name}: {d} m");
        // Far fewer samples than the fixed step's.
        assert!(
            adaptive.len() * 4 < reference.len(),
            "{name}: {} vs {}",
            adaptive.len(),
            reference.len()
        );
        let (domain, radius) = (planner.domain_m(), planner.radius_m());
        let a = audit(&s, &vessel, &plan, domain, radius).expect("audit");
        let b = audit_with_step(&s, &vessel, &plan, domain, radius, h0).expect("audit");
        assert!(
            a.passed && b.passed,
            "{name}: {:?} / {:?}",
            a.failures,
            b.failures
        );
        let (ma, mb) = (
            a.min_margin_m.expect("margin"),
            b.min_margin_m.expect("margin"),
        );
        assert!(
            (ma - mb).abs() <= AUDIT_TRACK_TOLERANCE_M,
            "{name}: margins {ma} vs {mb}"
        );
    }
}
