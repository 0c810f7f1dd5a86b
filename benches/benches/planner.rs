//! Planning time of each bundled scenario: the whole `plan()` (rules, cells, safety checks, the
//! audit's MMG re-simulation, any alternatives) and one planning attempt without the audit.
use cgtc_planner::{Planner, Scenario, ALTERNATIVES};
use criterion::{criterion_group, criterion_main, Criterion};

fn planning(c: &mut Criterion) {
    let lib = cgtc_cells::default_library().expect("library");
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    for (name, _) in cgtc_planner::BUNDLED_SCENARIOS {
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

/// Grid baseline against the circle grid on the same fields (both with their audit), and the
/// one-off cost of shooting the grid's trajectory units.
fn grid_vs_cgtc(c: &mut Criterion) {
    let lib = cgtc_cells::default_library().expect("library");
    let vessel = cgtc_mmg::Vessel::bundled("paper-usv").expect("vessel");
    let mut g = c.benchmark_group("grid_vs_cgtc");
    g.sample_size(10);
    g.bench_function("grid_units_build", |b| {
        b.iter(|| cgtc_planner::GridUnits::build(&vessel, &lib).expect("units"))
    });
    let units = cgtc_planner::GridUnits::build(&vessel, &lib).expect("units");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    for name in [
        "multi-obstacle",
        "fields/field-01",
        "fields/field-05",
        "fields/field-10",
        "fields/field-15",
        "fields/field-20",
    ] {
        let s = Scenario::load(&root.join(format!("{name}.ron"))).expect("scenario");
        let mut t = s.clone();
        t.settings.heading_rule = cgtc_planner::HeadingRule::Tangent;
        let tangent = Planner::new(t, lib.clone(), name).expect("planner");
        let planner = Planner::new(s, lib.clone(), name).expect("planner");
        let label = name.trim_start_matches("fields/");
        g.bench_function(format!("{label}/cgtc_with_audit"), |b| {
            b.iter(|| planner.plan().expect("plan"))
        });
        g.bench_function(format!("{label}/grid_with_audit"), |b| {
            b.iter(|| planner.plan_grid(&units).expect("plan"))
        });
        g.bench_function(format!("{label}/cgtc_search"), |b| {
            b.iter(|| planner.attempt(ALTERNATIVES[0]))
        });
        g.bench_function(format!("{label}/cgtc_tangent_rule_search"), |b| {
            b.iter(|| tangent.attempt(ALTERNATIVES[0]))
        });
        g.bench_function(format!("{label}/grid_search"), |b| {
            b.iter(|| planner.attempt_grid(&units))
        });
    }
    g.finish();
}

criterion_group!(benches, planning, grid_vs_cgtc);
criterion_main!(benches);
