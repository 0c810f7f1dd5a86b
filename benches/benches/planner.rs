//! Planning time of each bundled scenario: the whole `plan()` (rules, cells, safety checks, the
//! audit's MMG re-simulation, any alternatives) and one planning attempt without the audit.
use cgtc_planner::{Planner, Scenario, ALTERNATIVES};
use criterion::{criterion_group, criterion_main, Criterion};

const SCENARIOS: [&str; 8] = [
    "small-obstacle",
    "large-obstacle",
    "multi-obstacle",
    "situation-1",
    "situation-2",
    "situation-3",
    "two-ships",
    "three-ships",
];

fn planning(c: &mut Criterion) {
    let lib = cgtc_cells::default_library().expect("library");
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    for name in SCENARIOS {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios")
            .join(format!("{name}.ron"));
        let s = Scenario::load(&path).expect("scenario");
        let planner = Planner::new(s, lib.clone(), name).expect("planner");
        g.bench_function(format!("{name}/with_audit"), |b| {
            b.iter(|| planner.plan().expect("plan"))
        });
        g.bench_function(format!("{name}/without_audit"), |b| {
            b.iter(|| planner.attempt(ALTERNATIVES[0]))
        });
    }
    g.finish();
}

criterion_group!(benches, planning);
criterion_main!(benches);
