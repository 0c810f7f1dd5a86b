//! Adaptive integration of a rudder schedule with error control: the Dormand–Prince 5(4) pair.
//!
//! [`Simulator::run_schedule_adaptive`] is what the planner's audit re-simulates a plan with.
//! A plan is mostly straight running between short turns; a fixed step fine enough for the
//! turns wastes thousands of steps on the straights. Here every step's local error is
//! estimated by the embedded fourth-order solution and held below per-component tolerances
//! ([`AdaptiveSettings`]), so the step grows to tens of seconds where nothing happens and
//! shrinks where the ship turns.
//!
//! The tableau is Dormand & Prince (1980), "A family of embedded Runge–Kutta formulae",
//! J. Comp. Appl. Math. 6(1), table 2 (also Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! table 5.2): seven stages, the last at the new point, so its derivative is the next step's
//! first ("first same as last": six evaluations per accepted step).
//!
//! What keeps it exact enough for the audit's geometry, beyond the error control:
//! * steps end at every kink of the right-hand side — each command time, each end of the gear's
//!   ramp — and at every time the caller asks for (the plan's step ends), as
//!   [`Simulator::run_schedule_aligned`] does for RK4;
//! * a step turns the ship by at most [`AdaptiveSettings::max_heading_change_rad`], so the
//!   straight segment between two samples stays within a known sagitta of the arc;
//! * a step is short enough that uniform motion along its chord lies within
//!   [`AdaptiveSettings::max_uniform_deviation_m`] of the true motion (|a| h²/8).
//!
//! Deterministic: the step sequence follows from the inputs alone, so the same inputs give the
//! same bits.

use crate::error::MmgError;
use crate::fast::{rotate, sin_cos_small, Memo};
use crate::sim::{Helm, RudderSchedule, ShipState, Simulator, Vec6};

/// Stage times c_i of the Dormand–Prince pair.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Stage weights a_ij (row i, j < i).
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Fifth-order solution minus the embedded fourth-order one, per stage (b_i − b*_i).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Error control and sampling limits of [`Simulator::run_schedule_adaptive`].
///
/// The tolerances bound each step's local error per component; the defaults were fixed by the
/// convergence study in the planner's `audit_step` test (docs/performance.md): over every
/// bundled plan the re-simulated track stays within a few millimetres of the converged one.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct AdaptiveSettings {
    /// Local error bound on the east and north positions (m).
    pub position_tol_m: f64,
    /// Local error bound on the heading (rad). A heading error displaces all later track in
    /// proportion to the distance sailed after it, so this is much tighter than the position's.
    pub heading_tol_rad: f64,
    /// Local error bound on the surge and sway speeds (m/s).
    pub speed_tol_mps: f64,
    /// Local error bound on the yaw rate (rad/s).
    pub yaw_rate_tol_radps: f64,
    /// Largest heading change within one step (rad): bounds the gap between a sample chord and
    /// the arc it stands for.
    pub max_heading_change_rad: f64,
    /// Largest departure (m) of the true motion from uniform motion along a step's chord,
    /// bounded by |a| h²/8 with |a| the larger of the surge and sway accelerations at its ends.
    pub max_uniform_deviation_m: f64,
    /// Longest step (s).
    pub max_step_s: f64,
}

impl Default for AdaptiveSettings {
    fn default() -> Self {
        AdaptiveSettings {
            position_tol_m: 1e-4,
            heading_tol_rad: 1e-8,
            speed_tol_mps: 1e-6,
            yaw_rate_tol_radps: 1e-9,
            max_heading_change_rad: 2f64.to_radians(),
            max_uniform_deviation_m: 0.01,
            max_step_s: 30.0,
        }
    }
}

impl AdaptiveSettings {
    /// Every field positive and finite.
    pub fn validate(&self) -> Result<(), MmgError> {
        for (field, value) in [
            ("position_tol_m", self.position_tol_m),
            ("heading_tol_rad", self.heading_tol_rad),
            ("speed_tol_mps", self.speed_tol_mps),
            ("yaw_rate_tol_radps", self.yaw_rate_tol_radps),
            ("max_heading_change_rad", self.max_heading_change_rad),
            ("max_uniform_deviation_m", self.max_uniform_deviation_m),
            ("max_step_s", self.max_step_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(MmgError::InvalidArgument {
                    field: format!("adaptive.{field}"),
                    value,
                    requirement: "must be positive and finite".into(),
                });
            }
        }
        Ok(())
    }

    /// Tolerance per component of [x, y, ψ, u, v, r].
    fn scales(&self) -> Vec6 {
        [
            self.position_tol_m,
            self.position_tol_m,
            self.heading_tol_rad,
            self.speed_tol_mps,
            self.speed_tol_mps,
            self.yaw_rate_tol_radps,
        ]
    }
}

/// Counts of one adaptive run, for studies and benchmarks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct AdaptiveStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected step attempts (error or sampling limit exceeded).
    pub rejected: usize,
    /// Evaluations of the equations of motion.
    pub evaluations: usize,
}

/// One trial step: the fifth-order state, the error estimate, the derivative at the new state
/// and the rudder angle there.
struct Trial {
    y: Vec6,
    err: Vec6,
    k_end: Vec6,
    rudder_rad: f64,
}

impl Simulator {
    /// One Dormand–Prince step of length `h` from `y` (derivative `k1`, rudder angle `d0` at
    /// time `t`).
    fn dp_trial(&self, y: &Vec6, k1: &Vec6, t: f64, d0: f64, helm: Helm<'_>, h: f64) -> Trial {
        let (sp, cp) = y[2].sin_cos();
        let mut k: [Vec6; 7] = [*k1; 7];
        let sc0 = sin_cos_small(d0);
        let mut last = (d0, sc0);
        let mut memo = Memo::default();
        for i in 1..7 {
            let yi: Vec6 = std::array::from_fn(|m| {
                let mut acc = 0.0;
                for (j, kj) in k.iter().enumerate().take(i) {
                    acc += A[i][j] * kj[m];
                }
                y[m] + h * acc
            });
            let d = if C[i] == 0.0 {
                d0
            } else {
                self.gear(helm, d0, t, C[i] * h)
            };
            if d != last.0 {
                last = (d, sin_cos_small(d));
            }
            k[i] = self.derivative(&yi, rotate(sp, cp, yi[2] - y[2]), last.1, &mut memo);
        }
        let mut y_new = [0.0; 6];
        let mut err = [0.0; 6];
        for m in 0..6 {
            let mut acc = 0.0;
            let mut e = 0.0;
            for j in 0..7 {
                // Row 7 of A is the fifth-order solution's weights.
                if j < 6 {
                    acc += A[6][j] * k[j][m];
                }
                e += E[j] * k[j][m];
            }
            y_new[m] = y[m] + h * acc;
            err[m] = h * e;
        }
        Trial {
            y: y_new,
            err,
            k_end: k[6],
            rudder_rad: last.0,
        }
    }

    /// The next time after `t` at which the right-hand side has a kink or the caller wants a
    /// sample: a command time, the end of the gear's ramp toward the command in force, a time
    /// of `stops`, or the schedule's end.
    fn next_stop(
        &self,
        s: &ShipState,
        schedule: &RudderSchedule,
        stops: &[f64],
        end: f64,
        min_step: f64,
    ) -> f64 {
        let t = s.t_s;
        let mut stop = end;
        if let Some(ts) = schedule.switches_in(t + min_step, stop).next() {
            stop = ts;
        }
        let k = stops.partition_point(|&x| x <= t + min_step);
        if let Some(&x) = stops.get(k) {
            stop = stop.min(x);
        }
        let target = schedule
            .command_rad(t)
            .clamp(-self.limit_rad(), self.limit_rad());
        let gap = (target - s.rudder_rad).abs();
        if gap > 0.0 && self.rate_radps() > 0.0 {
            let ramp_end = t + gap / self.rate_radps();
            if ramp_end > t + min_step && ramp_end < stop {
                stop = ramp_end;
            }
        }
        stop
    }

    /// Simulates a rudder schedule from `initial` for the schedule's duration with the
    /// Dormand–Prince 5(4) pair and error control (module docs). Steps end at every command
    /// time, every end of the gear's ramp, every time in `stops` (ascending; outside the run
    /// they are ignored) and at the schedule's end. Returns every accepted state, the initial
    /// one first, and the run's counts.
    pub fn run_schedule_adaptive(
        &self,
        initial: ShipState,
        schedule: &RudderSchedule,
        stops: &[f64],
        settings: &AdaptiveSettings,
    ) -> Result<(Vec<ShipState>, AdaptiveStats), MmgError> {
        schedule.validate()?;
        settings.validate()?;
        if let Some(w) = stops
            .windows(2)
            .find(|w| w[0].partial_cmp(&w[1]).is_none_or(|o| o.is_gt()))
        {
            return Err(MmgError::InvalidArgument {
                field: "stops".into(),
                value: w[1],
                requirement: format!("must be in ascending order (after {})", w[0]),
            });
        }
        let end = initial.t_s + schedule.duration_s;
        let min_step = 1e-6 * self.step_s();
        let scales = settings.scales();
        let helm = Helm::Schedule(schedule);
        let mut stats = AdaptiveStats::default();
        let mut s = self.prepare(initial);
        self.check(&s)?;
        let mut track = vec![s];
        let mut y = s.to_vec6();
        let mut k1 = self.derivative(
            &y,
            y[2].sin_cos(),
            sin_cos_small(s.rudder_rad),
            &mut Memo::default(),
        );
        stats.evaluations += 1;
        // The first trial step: the fixed integrator's; the control takes it from there.
        let mut h_next = self.step_s();
        while s.t_s < end - min_step {
            let t = s.t_s;
            let stop = self.next_stop(&s, schedule, stops, end, min_step);
            // The sampling limits from the state at the step's start.
            let h_limit = sampling_limit(&k1, settings);
            let mut h = h_next.min(h_limit).min(settings.max_step_s);
            let mut hits_stop = false;
            if t + h >= stop - min_step {
                h = stop - t;
                hits_stop = true;
            }
            loop {
                if h.is_nan() || h < min_step {
                    return Err(MmgError::Diverged {
                        vessel: self.ship().vessel().name.clone(),
                        t_s: t,
                        what: format!(
                            "the adaptive step fell below {min_step:.1e} s (error control cannot be met)"
                        ),
                    });
                }
                let trial = self.dp_trial(&y, &k1, t, s.rudder_rad, helm, h);
                stats.evaluations += 6;
                let norm = (0..6)
                    .map(|m| (trial.err[m] / scales[m]).abs())
                    .fold(
                        0.0f64,
                        |a, b| if b.is_nan() { f64::INFINITY } else { a.max(b) },
                    );
                // The sampling limits at the step's end as well.
                let end_limit = sampling_limit(&trial.k_end, settings);
                let turned = (trial.y[2] - y[2]).abs();
                let within = norm <= 1.0
                    && turned <= settings.max_heading_change_rad
                    && h <= end_limit * (1.0 + 1e-12);
                // Standard step-size control, exponent 1/5 for the fourth-order estimate.
                let grow = if norm > 0.0 {
                    (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0)
                } else {
                    5.0
                };
                if within {
                    let proposed = h * grow;
                    // A step cut short to meet a stop does not shrink the next one.
                    h_next = if hits_stop {
                        proposed.max(h_next)
                    } else {
                        proposed
                    };
                    let t_new = if hits_stop { stop } else { t + h };
                    s = ShipState::from_vec6(t_new, &trial.y, trial.rudder_rad, self);
                    y = trial.y;
                    k1 = trial.k_end;
                    stats.accepted += 1;
                    break;
                }
                stats.rejected += 1;
                let mut shorter = h * grow.min(0.9);
                if turned > settings.max_heading_change_rad {
                    shorter = shorter.min(0.9 * h * settings.max_heading_change_rad / turned);
                }
                shorter = shorter.min(0.9 * end_limit);
                h = shorter;
                hits_stop = false;
            }
            self.check(&s)?;
            track.push(s);
        }
        Ok((track, stats))
    }
}

/// Longest step the sampling limits allow from a derivative [ẋ, ẏ, ψ̇, u̇, v̇, ṙ]: the heading
/// change |ψ̇| h and the deviation from uniform motion |a| h²/8.
fn sampling_limit(k: &Vec6, settings: &AdaptiveSettings) -> f64 {
    let turn = k[2].abs();
    let by_turn = if turn > 0.0 {
        settings.max_heading_change_rad / turn
    } else {
        f64::INFINITY
    };
    let acc = k[3].abs().max(k[4].abs());
    let by_acc = if acc > 0.0 {
        (8.0 * settings.max_uniform_deviation_m / acc).sqrt()
    } else {
        f64::INFINITY
    };
    by_turn.min(by_acc)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::RudderCommand;
    use crate::{Ship, Vessel};

    fn sim() -> Simulator {
        Simulator::governed(
            Ship::new(Vessel::bundled("paper-usv").expect("bundled")).expect("ship"),
        )
        .expect("sim")
    }

    /// A zig-zag-like schedule: four commands of either sign, then straight running.
    fn schedule() -> RudderSchedule {
        let c = |t_s: f64, rudder_deg: f64| RudderCommand { t_s, rudder_deg };
        RudderSchedule {
            commands: vec![c(10.0, 20.0), c(40.0, -20.0), c(75.0, 35.0), c(95.0, 0.0)],
            duration_s: 600.0,
        }
    }

    #[test]
    fn tableau_satisfies_the_order_conditions() {
        // Row sums of A equal the stage times; both solutions' weights sum to 1 (so the error
        // weights sum to 0); the fifth-order weights satisfy Σ b c = 1/2, Σ b c² = 1/3,
        // Σ b c³ = 1/4, Σ b c⁴ = 1/5 (Hairer, Nørsett & Wanner, table 2.2).
        for i in 0..7 {
            let row: f64 = A[i].iter().sum();
            assert!((row - C[i]).abs() < 1e-14, "row {i}: {row} vs {}", C[i]);
        }
        let b: Vec<f64> = (0..7).map(|j| if j < 6 { A[6][j] } else { 0.0 }).collect();
        assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(E.iter().sum::<f64>().abs() < 1e-15);
        for (q, want) in [(1, 0.5), (2, 1.0 / 3.0), (3, 0.25), (4, 0.2)] {
            let got: f64 = (0..7).map(|j| b[j] * C[j].powi(q)).sum();
            assert!((got - want).abs() < 1e-14, "Σ b c^{q} = {got}, want {want}");
        }
    }

    #[test]
    fn adaptive_track_agrees_with_a_fine_fixed_step() {
        let sim = sim();
        let start = ShipState::straight(0.0, 0.0, 0.3, sim.ship().vessel().service_speed_mps);
        let sched = schedule();
        let (track, stats) = sim
            .run_schedule_adaptive(start, &sched, &[], &AdaptiveSettings::default())
            .expect("adaptive");
        // The reference: RK4 aligned with the kinks at a quarter of the default step. The bound
        // is a tenth of the audit's 0.05 m track tolerance (measured: 0.55 mm, 1.1e-7 rad).
        let fine = sim
            .with_step(0.25 * sim.step_s())
            .expect("fine")
            .run_schedule_aligned(start, &sched)
            .expect("fine");
        let end = track.last().expect("end");
        let f_end = fine.last().expect("end");
        assert!((end.t_s - 600.0).abs() < 1e-9);
        let d = (end.x_east_m - f_end.x_east_m).hypot(end.y_north_m - f_end.y_north_m);
        assert!(d < 5e-3, "end positions {d} m apart");
        assert!((end.heading_rad - f_end.heading_rad).abs() < 1e-6);
        // Under a quarter of the evaluations of RK4 at the default step (4 per step).
        let fixed_evaluations = 4.0 * 600.0 / sim.step_s();
        assert!(
            (stats.evaluations as f64) < fixed_evaluations / 4.0,
            "{stats:?}"
        );
        assert_eq!(stats.accepted + 1, track.len());
    }

    #[test]
    fn steps_end_at_every_command_and_stop() {
        let sim = sim();
        let start = ShipState::straight(0.0, 0.0, 0.0, sim.ship().vessel().service_speed_mps);
        let stops = [5.0, 123.456, 400.0, 9999.0];
        let (track, _) = sim
            .run_schedule_adaptive(start, &schedule(), &stops, &AdaptiveSettings::default())
            .expect("adaptive");
        for t in [10.0, 40.0, 75.0, 95.0, 5.0, 123.456, 400.0, 600.0] {
            assert!(track.iter().any(|s| s.t_s == t), "no sample at t = {t} s");
        }
        // Times increase; no step is longer than the limit, none turns more than allowed.
        let set = AdaptiveSettings::default();
        for w in track.windows(2) {
            assert!(w[1].t_s > w[0].t_s);
            assert!(w[1].t_s - w[0].t_s <= set.max_step_s + 1e-9);
            assert!((w[1].heading_rad - w[0].heading_rad).abs() <= set.max_heading_change_rad);
        }
    }

    #[test]
    fn straight_running_takes_the_longest_steps() {
        let sim = sim();
        let start = ShipState::straight(0.0, 0.0, 1.0, sim.ship().vessel().service_speed_mps);
        let sched = RudderSchedule {
            commands: vec![],
            duration_s: 3000.0,
        };
        let (track, stats) = sim
            .run_schedule_adaptive(start, &sched, &[], &AdaptiveSettings::default())
            .expect("adaptive");
        // 3000 s at 30 s per step once the control has grown the step from its first 0.08 s.
        assert!(track.len() < 3000 / 30 + 10, "{} samples", track.len());
        assert_eq!(stats.rejected, 0);
        let end = track.last().expect("end");
        let u0 = sim.ship().vessel().service_speed_mps;
        // Steady straight running at the service speed: 3000 s × u0 along heading 1 rad, to the
        // rounding of 100 steps (measured 4e-11 m in 15.6 km; bound 1e-9 of the distance).
        let (x, y) = (3000.0 * u0 * 1f64.sin(), 3000.0 * u0 * 1f64.cos());
        assert!(
            (end.x_east_m - x).abs() < 1e-9 * x,
            "{} vs {x}",
            end.x_east_m
        );
        assert!(
            (end.y_north_m - y).abs() < 1e-9 * y,
            "{} vs {y}",
            end.y_north_m
        );
    }

    #[test]
    fn runs_are_bit_identical() {
        let sim = sim();
        let start = ShipState::straight(10.0, -5.0, 2.0, sim.ship().vessel().service_speed_mps);
        let run = || {
            sim.run_schedule_adaptive(start, &schedule(), &[50.0], &AdaptiveSettings::default())
                .expect("adaptive")
                .0
        };
        assert_eq!(run(), run());
    }

    #[test]
    fn bad_settings_and_stops_are_refused_by_name() {
        let sim = sim();
        let start = ShipState::straight(0.0, 0.0, 0.0, sim.ship().vessel().service_speed_mps);
        let set = AdaptiveSettings {
            heading_tol_rad: -1.0,
            ..AdaptiveSettings::default()
        };
        let e = sim
            .run_schedule_adaptive(start, &schedule(), &[], &set)
            .expect_err("negative tolerance");
        assert!(e.to_string().contains("adaptive.heading_tol_rad"), "{e}");
        let set = AdaptiveSettings {
            max_step_s: f64::NAN,
            ..AdaptiveSettings::default()
        };
        let e = sim
            .run_schedule_adaptive(start, &schedule(), &[], &set)
            .expect_err("NaN step");
        assert!(e.to_string().contains("adaptive.max_step_s"), "{e}");
        let e = sim
            .run_schedule_adaptive(
                start,
                &schedule(),
                &[5.0, 3.0],
                &AdaptiveSettings::default(),
            )
            .expect_err("unsorted");
        assert!(e.to_string().contains("stops"), "{e}");
    }
}
