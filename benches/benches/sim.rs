//! The closed loop: a whole run of `three-ships` with every ship keeping its course (one plan,
//! the MMG steps and the checks of the loop) and with every ship altering once unannounced
//! (surprise seed 1: the same steps plus the replans); and one replan as the loop makes it.
//!
//! A replan: the scenarios the loop handed the planner in surprise runs (seeds 1–5) are
//! recorded (`cgtc_sim::simulate_recording`), each planned once to rank them, and the one at
//! the median and the one at the 99th percentile of that ranking are benchmarked by criterion
//! (`replan/<sea>/median`, `replan/<sea>/p99`). The seas: `three-ships`, and the crowded seas
//! of 1, 2, 5, 10 and 20 ships crossing the own ship's route (`cgtc_sim::variation::crowded`).
//! The ranking's distribution is printed too (docs/closed-loop.md has the table).
use std::time::Instant;

use cgtc_planner::{plan_with, PlannerKind, Scenario};
use criterion::{criterion_group, criterion_main, Criterion};

fn closed_loop(c: &mut Criterion) {
    let lib = cgtc_cells::default_library().expect("library");
    let s = cgtc_planner::bundled_scenario("three-ships").expect("scenario");
    let speed = cgtc_mmg::Vessel::bundled("paper-usv")
        .expect("vessel")
        .service_speed_mps;
    let surprised = cgtc_sim::with_surprises(&s, speed, 1);
    let mut g = c.benchmark_group("sim");
    g.sample_size(10);
    for (label, scenario) in [("straight", &s), ("surprise_1", &surprised)] {
        let run = cgtc_sim::simulate(scenario, Some(lib.clone()), 0, false, label).expect("run");
        eprintln!(
            "sim/three_ships/{label}: {} plans, {} events, {}",
            run.plan_times_us.len(),
            run.events.len(),
            run.reason
        );
        g.bench_function(format!("three_ships/{label}"), |b| {
            b.iter(|| {
                cgtc_sim::simulate(scenario, Some(lib.clone()), 0, false, label).expect("run")
            })
        });
    }
    g.finish();
}

/// The replans of surprise runs of `base` (seeds 1–5), each planned once: (time µs, scenario)
/// sorted by time.
fn ranked_replans(
    base: &Scenario,
    speed: f64,
    lib: &cgtc_cells::CellLibrary,
) -> Vec<(u128, Scenario)> {
    let mut out = Vec::new();
    for seed in 1..=5 {
        let s = cgtc_sim::with_surprises(base, speed, seed);
        let (_, replans) =
            cgtc_sim::simulate_recording(&s, Some(lib.clone()), 0, "bench").expect("run");
        for r in replans {
            let t0 = Instant::now();
            let _ = plan_with(PlannerKind::Search, r.clone(), lib.clone(), "bench");
            out.push((t0.elapsed().as_micros(), r));
        }
    }
    out.sort_by_key(|(t, _)| *t);
    out
}

fn replan(c: &mut Criterion) {
    let lib = cgtc_cells::default_library().expect("library");
    let speed = lib.speed_mps();
    let mut seas: Vec<(String, Scenario)> = vec![(
        "three_ships".into(),
        cgtc_planner::bundled_scenario("three-ships").expect("scenario"),
    )];
    for n in [1usize, 2, 5, 10, 20] {
        seas.push((
            format!("{n}_ships"),
            cgtc_sim::variation::crowded(n, speed, 1),
        ));
    }
    let mut g = c.benchmark_group("replan");
    g.sample_size(10);
    for (label, base) in &seas {
        let ranked = ranked_replans(base, speed, &lib);
        if ranked.is_empty() {
            eprintln!("replan/{label}: no replans");
            continue;
        }
        let at = |q: f64| ((q * ranked.len() as f64).ceil() as usize).clamp(1, ranked.len()) - 1;
        eprintln!(
            "replan/{label}: {} replans, single-shot median {} µs, p99 {} µs, max {} µs",
            ranked.len(),
            ranked[at(0.5)].0,
            ranked[at(0.99)].0,
            ranked[ranked.len() - 1].0
        );
        for (q, name) in [(0.5, "median"), (0.99, "p99")] {
            let scenario = ranked[at(q)].1.clone();
            g.bench_function(format!("{label}/{name}"), |b| {
                b.iter(|| plan_with(PlannerKind::Search, scenario.clone(), lib.clone(), "bench"))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, closed_loop, replan);
criterion_main!(benches);
