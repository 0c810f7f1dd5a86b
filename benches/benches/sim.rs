//! The closed loop: a whole run of `three-ships` with every ship keeping its course (one plan,
//! the MMG steps and the checks of the loop) and with every ship altering once unannounced
//! (surprise seed 1: the same steps plus the replans). The difference over the number of
//! replans is the mean cost of a replan in the loop (docs/closed-loop.md).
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

criterion_group!(benches, closed_loop);
criterion_main!(benches);
