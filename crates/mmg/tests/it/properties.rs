//! Properties whose expected values follow from physics or symmetry, not from the code.

use cgtc_mmg::frame::deg_to_rad;
use cgtc_mmg::{Helm, RudderCommand, RudderSchedule, Ship, ShipState, Simulator, Vessel};

use crate::sim;

fn all() -> Vec<&'static str> {
    Vessel::bundled_names()
}

#[test]
fn straight_run_at_self_propulsion_keeps_the_speed() {
    for name in all() {
        for governed in [false, true] {
            let ship = Ship::new(Vessel::bundled(name).expect("bundled")).expect("valid");
            let u0 = ship.vessel().service_speed_mps;
            let s = if governed {
                Simulator::governed(ship)
            } else {
                Simulator::constant_rate(ship)
            }
            .expect("simulator");
            let track = s
                .run(
                    ShipState::straight(0.0, 0.0, 0.0, u0),
                    |_| Helm::Hold(0.0),
                    |_| false,
                    200.0,
                )
                .expect("run");
            let worst = track
                .iter()
                .map(|x| (x.u_mps - u0).abs() / u0)
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-3,
                "{name} (governed {governed}): |Δu|/u0 = {worst}"
            );
            // Distance covered is u0·t (an exact equilibrium).
            let last = track.last().expect("track");
            assert!((last.y_north_m - u0 * last.t_s).abs() < 1e-6 * last.y_north_m);
        }
    }
}

#[test]
fn zero_rudder_gives_no_yaw() {
    for name in all() {
        let s = sim(name);
        let u0 = s.ship().vessel().service_speed_mps;
        let track = s
            .run(
                ShipState::straight(0.0, 0.0, 0.7, u0),
                |_| Helm::Hold(0.0),
                |_| false,
                300.0,
            )
            .expect("run");
        for x in &track {
            assert_eq!(x.r_radps, 0.0, "{name}");
            assert_eq!(x.v_mps, 0.0, "{name}");
            assert_eq!(x.heading_rad, 0.7, "{name}");
        }
    }
}

#[test]
fn a_symmetric_vessel_turns_in_mirror_images() {
    for name in all() {
        let v = Vessel::bundled(name).expect("bundled").symmetric();
        let s = Simulator::constant_rate(Ship::new(v).expect("valid")).expect("sim");
        for delta in [10.0, 35.0] {
            let a = s.turning_circle(delta).expect("stbd");
            let b = s.turning_circle(-delta).expect("port");
            for (x, y, what) in [
                (a.advance_m, b.advance_m, "advance"),
                (a.transfer_m, b.transfer_m, "transfer"),
                (a.tactical_diameter_m, b.tactical_diameter_m, "tactical"),
                (
                    a.steady_turning_diameter_m,
                    b.steady_turning_diameter_m,
                    "steady",
                ),
                (a.time_to_90_s, b.time_to_90_s, "t90"),
            ] {
                assert!(
                    (x - y).abs() <= 1e-9 * x.abs(),
                    "{name} {delta}° {what}: {x} vs {y}"
                );
            }
        }
    }
}

#[test]
fn the_real_vessels_are_asymmetric() {
    // The standard method's γ_R⁻ ≠ γ_R⁺ must show: the bundled vessels are not mirror images.
    for name in all() {
        let s = sim(name);
        let a = s.turning_circle(35.0).expect("stbd");
        let b = s.turning_circle(-35.0).expect("port");
        assert!(
            (a.tactical_diameter_m - b.tactical_diameter_m).abs() > 1e-3 * a.tactical_diameter_m,
            "{name}"
        );
    }
}

#[test]
fn the_rudder_never_exceeds_its_rate_or_limit() {
    for name in all() {
        let s = sim(name);
        let v = s.ship().vessel().clone();
        let limit = deg_to_rad(v.steering.limit_deg);
        let max_step = deg_to_rad(v.steering.rate_degps) * s.step_s();
        // Commands beyond the limit, reversals mid-step, and a hard-over to hard-over swing.
        let schedule = RudderSchedule {
            commands: vec![
                RudderCommand {
                    t_s: 0.0,
                    rudder_deg: 60.0,
                },
                RudderCommand {
                    t_s: 7.333,
                    rudder_deg: -50.0,
                },
                RudderCommand {
                    t_s: 40.01,
                    rudder_deg: 3.0,
                },
                RudderCommand {
                    t_s: 41.7,
                    rudder_deg: -35.0,
                },
            ],
            duration_s: 90.0,
        };
        let u0 = v.service_speed_mps;
        let track = s
            .run_schedule(ShipState::straight(0.0, 0.0, 0.0, u0), &schedule)
            .expect("run");
        let mut reached_limit = false;
        for w in track.windows(2) {
            let step = (w[1].rudder_rad - w[0].rudder_rad).abs();
            assert!(
                step <= max_step * (1.0 + 1e-12),
                "{name}: rudder step {step} > {max_step}"
            );
            assert!(
                w[1].rudder_rad.abs() <= limit * (1.0 + 1e-12),
                "{name}: beyond the limit"
            );
            reached_limit |= (w[1].rudder_rad.abs() - limit).abs() < 1e-12;
        }
        assert!(
            reached_limit || v.steering.rate_degps * 7.333 < v.steering.limit_deg,
            "{name}"
        );
    }
}

#[test]
fn halving_the_time_step_changes_the_turning_indices_by_less_than_a_tenth_of_a_percent() {
    for name in all() {
        let s = sim(name);
        let fine = s.with_step(0.5 * s.step_s()).expect("sim");
        let a = s.turning_circle(35.0).expect("coarse");
        let b = fine.turning_circle(35.0).expect("fine");
        for (x, y, what) in [
            (a.advance_m, b.advance_m, "advance"),
            (a.transfer_m, b.transfer_m, "transfer"),
            (a.tactical_diameter_m, b.tactical_diameter_m, "tactical"),
            (
                a.steady_turning_diameter_m,
                b.steady_turning_diameter_m,
                "steady",
            ),
        ] {
            let rel = (x - y).abs() / y.abs();
            assert!(rel < 1e-3, "{name} {what}: {x} vs {y} ({rel:e})");
        }
    }
}

fn pull_out_t1_s(rudder_deg: f64) -> f64 {
    let ship = Ship::new(Vessel::bundled("paper-usv").expect("bundled")).expect("valid");
    let s = Simulator::governed(ship).expect("sim");
    let u0 = s.ship().vessel().service_speed_mps;
    let schedule = RudderSchedule {
        commands: vec![
            RudderCommand {
                t_s: 0.0,
                rudder_deg,
            },
            RudderCommand {
                t_s: 60.0,
                rudder_deg: 0.0,
            },
        ],
        duration_s: 260.0,
    };
    let track = s
        .run_schedule(ShipState::straight(0.0, 0.0, 0.0, u0), &schedule)
        .expect("run");
    let pick = |t: f64| track.iter().find(|x| x.t_s >= t).expect("sample");
    let (a, b) = (pick(160.0), pick(240.0));
    (b.t_s - a.t_s) / (a.r_radps / b.r_radps).ln()
}

#[test]
fn pull_out_decay_agrees_with_the_linear_time_constant_on_each_side() {
    // Second method for T₁: after a gentle turn the rudder returns to zero and the yaw rate of a
    // stable ship decays as exp(−t/T₁) once the faster mode has died out; the slope of ln r
    // measures T₁. The governor keeps the speed at u₀, the linearisation's speed.
    let ship = Ship::new(Vessel::bundled("paper-usv").expect("bundled")).expect("valid");
    let lin = ship
        .linear_stability(ship.vessel().service_speed_mps)
        .expect("stability");
    for (rudder, t1) in [(2.0, lin.starboard.t1_s), (-2.0, lin.port.t1_s)] {
        let measured = pull_out_t1_s(rudder);
        assert!(
            (measured - t1).abs() < 0.01 * t1,
            "{rudder}°: pull-out T1 {measured} s vs linear {t1} s"
        );
    }
}

/// The kink-aligned run (the audit's) ends exactly at the schedule's end, lands a step end on
/// every command time, and agrees with the fixed-step run (both converge to the same track).
#[test]
fn the_aligned_run_ends_on_commands_and_agrees_with_the_fixed_step_run() {
    let s = crate::sim("paper-usv");
    let schedule = RudderSchedule {
        commands: vec![
            RudderCommand {
                t_s: 3.33,
                rudder_deg: 20.0,
            },
            RudderCommand {
                t_s: 17.71,
                rudder_deg: 0.0,
            },
            RudderCommand {
                t_s: 31.05,
                rudder_deg: -12.5,
            },
        ],
        duration_s: 60.01,
    };
    let start = ShipState::straight(0.0, 0.0, 0.0, s.ship().vessel().service_speed_mps);
    let aligned = s.run_schedule_aligned(start, &schedule).expect("aligned");
    let last = aligned.last().expect("states");
    assert!((last.t_s - 60.01).abs() < 1e-9, "ends at {}", last.t_s);
    for c in &schedule.commands {
        assert!(
            aligned.iter().any(|x| (x.t_s - c.t_s).abs() < 1e-9),
            "no step ends at the command time {}",
            c.t_s
        );
    }
    let fixed = s
        .with_step(0.25 * s.step_s())
        .expect("sim")
        .run_schedule(start, &schedule)
        .expect("fixed");
    let f = fixed
        .iter()
        .min_by(|a, b| {
            (a.t_s - last.t_s)
                .abs()
                .total_cmp(&(b.t_s - last.t_s).abs())
        })
        .expect("states");
    // The fixed run's nearest sample may lie up to a quarter step from 60.01 s: compare after
    // moving it along its velocity.
    let dt = last.t_s - f.t_s;
    let (sn, cs) = f.heading_rad.sin_cos();
    let x = f.x_east_m + dt * (f.u_mps * sn + f.v_mps * cs);
    let y = f.y_north_m + dt * (f.u_mps * cs - f.v_mps * sn);
    let d = (x - last.x_east_m).hypot(y - last.y_north_m);
    assert!(d < 0.05, "aligned and fixed-step runs differ by {d} m");
}
