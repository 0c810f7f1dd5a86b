//! One 35° turning-circle simulation per iteration; steps per second follow from the step count.
use cgtc_mmg::{Helm, Ship, ShipState, Simulator, Vessel};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn turning(c: &mut Criterion) {
    let mut g = c.benchmark_group("mmg");
    for name in ["paper-usv", "kvlcc2-l7"] {
        let ship = Ship::new(Vessel::bundled(name).expect("bundled")).expect("valid");
        let sim = Simulator::constant_rate(ship).expect("sim");
        // The test integrates until the heading has changed 540°: count those steps exactly.
        let u0 = sim.ship().vessel().service_speed_mps;
        let stop = cgtc_mmg::manoeuvres::STEADY_TURN_SAMPLE_DEG.to_radians();
        let track = sim
            .run(
                ShipState::straight(0.0, 0.0, 0.0, u0),
                |_| Helm::Hold(35f64.to_radians()),
                |s| s.heading_rad.abs() >= stop,
                1e6,
            )
            .expect("run");
        let steps = (track.len() - 1) as u64;
        println!(
            "{name}: {steps} steps of {} s per turning test",
            sim.step_s()
        );
        g.throughput(Throughput::Elements(steps));
        g.bench_function(format!("turning_circle_35deg/{name}"), |b| {
            b.iter(|| {
                sim.turning_circle(std::hint::black_box(35.0))
                    .expect("turn")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, turning);
criterion_main!(benches);
