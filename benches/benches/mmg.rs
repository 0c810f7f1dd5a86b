//! One 35° turning-circle simulation per iteration (steps per second follow from the step count),
//! and the bare integrator: 1000 RK4 steps of a turn under way, no track kept.
use cgtc_mmg::{Helm, Ship, ShipState, Simulator, Vessel};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn turning(c: &mut Criterion) {
    let mut g = c.benchmark_group("mmg");
    for name in ["paper-usv", "kvlcc2-l7"] {
        let ship = Ship::new(Vessel::bundled(name).expect("bundled")).expect("valid");
        let sim = Simulator::constant_rate(ship).expect("sim");
        // The test integrates until the heading has changed 540°: count those steps exactly.
        let u0 = sim.ship().vessel().service_speed_mps;
        let stop = cgtc_mmg::STEADY_TURN_SAMPLE_DEG.to_radians();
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

/// Steps per second of [`Simulator::step`] alone: 1000 steps with 35° of rudder held, from a
/// state already turning (the first 1000 steps of the turning test), no track kept.
fn steps(c: &mut Criterion) {
    const STEPS: u64 = 1000;
    let mut g = c.benchmark_group("mmg_rk4");
    g.throughput(Throughput::Elements(STEPS));
    for name in ["paper-usv", "kvlcc2-l7"] {
        let ship = Ship::new(Vessel::bundled(name).expect("bundled")).expect("valid");
        let sim = Simulator::constant_rate(ship).expect("sim");
        let u0 = sim.ship().vessel().service_speed_mps;
        let start = sim.prepare(ShipState::straight(0.0, 0.0, 0.0, u0));
        let helm = Helm::Hold(35f64.to_radians());
        g.bench_function(format!("steps_1000/{name}"), |b| {
            b.iter(|| {
                let mut s = std::hint::black_box(start);
                for _ in 0..STEPS {
                    s = sim.step(&s, helm);
                }
                s
            })
        });
    }
    g.finish();
}

criterion_group!(benches, turning, steps);
criterion_main!(benches);
