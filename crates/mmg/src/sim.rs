//! Fixed-step RK4 time integration with a rate-limited steering gear.
//!
//! Determinism is a feature: the step size is fixed, the integrator has no adaptive logic and no
//! state outside [`ShipState`], so the same inputs give bit-identical tracks on every run.
//!
//! The steering gear is treated exactly rather than as an ODE with a discontinuous right-hand
//! side: within a step the rudder angle is the analytic rate-limited ramp toward the command
//! (and, for a time-based [`RudderSchedule`], toward each command in turn at its exact switching
//! time), evaluated at the RK4 stage times. The rudder therefore never exceeds its rate or limit,
//! and a schedule's switching times need not fall on step boundaries.
//!
//! [`Simulator::run_schedule_aligned`] (the planner's audit; with a stop condition,
//! [`Simulator::run_schedule_aligned_until`], the cells of `cgtc-cells`) shortens a step so that it ends at
//! each command time and at each end of the gear's ramp: the rudder is then smooth within every
//! step and RK4 keeps its fourth order, so a longer step keeps its accuracy. The step ends are
//! computed from the schedule alone, so this too is deterministic.

use serde::{Deserialize, Serialize};

use crate::error::MmgError;
use crate::fast::{rotate, sin_cos_small, Memo};
use crate::frame::{body_to_world_sc, deg_to_rad};
use crate::model::Ship;
use crate::propulsion::PropellerMode;

/// Default integration step (s) for full-scale ships; [`Simulator::default_step_s`] scales it
/// with the ship's length so model-scale ships get proportionally smaller steps.
pub const DEFAULT_STEP_S: f64 = 0.1;

/// Most integration steps one simulation of a rudder schedule may take when it is checked with
/// [`Simulator::check_schedule`] (the `cgtc mmg simulate` front door). Every step keeps a
/// [`ShipState`] of 72 bytes and becomes a CSV line of ~90 bytes, so 2e6 steps are ~150 MB of
/// states and ~180 MB of text: 44 h of simulated time at paper-usv's 0.08 s step. A longer
/// duration is refused instead of exhausting memory.
pub const MAX_SIMULATION_STEPS: f64 = 2.0e6;

/// Most commands a rudder schedule may hold (8 MB of commands); with the binary-search lookup
/// of [`RudderSchedule::command_rad`] their number costs O(log n) per step.
pub const MAX_SCHEDULE_COMMANDS: usize = 1_000_000;

/// Slack (deg) on the steering limit when schedule commands are checked against it: commands
/// computed by interpolation may sit a rounding error outside the exact limit.
pub const RUDDER_LIMIT_SLACK_DEG: f64 = 1e-9;

/// The complete dynamic state of a ship. Positions and heading are in the world frame (x east,
/// y north, heading clockwise from north, unwrapped: it keeps counting past ±180°).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShipState {
    /// Time (s).
    pub t_s: f64,
    /// Midship position east (m).
    pub x_east_m: f64,
    /// Midship position north (m).
    pub y_north_m: f64,
    /// Heading, clockwise from north (rad, unwrapped).
    pub heading_rad: f64,
    /// Surge speed at midship (m/s).
    pub u_mps: f64,
    /// Sway speed at midship, positive to starboard (m/s).
    pub v_mps: f64,
    /// Yaw rate, positive to starboard (rad/s).
    pub r_radps: f64,
    /// Rudder angle, positive = starboard helm (rad).
    pub rudder_rad: f64,
    /// Propeller rate (rps) set for this state.
    pub propeller_rps: f64,
}

impl ShipState {
    /// Steady straight running at `speed_mps` from a position and heading.
    pub fn straight(x_east_m: f64, y_north_m: f64, heading_rad: f64, speed_mps: f64) -> Self {
        ShipState {
            t_s: 0.0,
            x_east_m,
            y_north_m,
            heading_rad,
            u_mps: speed_mps,
            v_mps: 0.0,
            r_radps: 0.0,
            rudder_rad: 0.0,
            propeller_rps: 0.0,
        }
    }

    /// Linear interpolation between two states (`f` = 0 gives `self`, 1 gives `other`).
    pub fn lerp(&self, other: &ShipState, f: f64) -> ShipState {
        let l = |a: f64, b: f64| a + (b - a) * f;
        ShipState {
            t_s: l(self.t_s, other.t_s),
            x_east_m: l(self.x_east_m, other.x_east_m),
            y_north_m: l(self.y_north_m, other.y_north_m),
            heading_rad: l(self.heading_rad, other.heading_rad),
            u_mps: l(self.u_mps, other.u_mps),
            v_mps: l(self.v_mps, other.v_mps),
            r_radps: l(self.r_radps, other.r_radps),
            rudder_rad: l(self.rudder_rad, other.rudder_rad),
            propeller_rps: l(self.propeller_rps, other.propeller_rps),
        }
    }

    /// Speed over ground U = √(u² + v²).
    pub fn speed_mps(&self) -> f64 {
        (self.u_mps * self.u_mps + self.v_mps * self.v_mps).sqrt()
    }

    /// The integrated part [x_east, y_north, ψ, u, v, r].
    pub(crate) fn to_vec6(self) -> Vec6 {
        [
            self.x_east_m,
            self.y_north_m,
            self.heading_rad,
            self.u_mps,
            self.v_mps,
            self.r_radps,
        ]
    }

    /// The state at `t_s` with the integrated part `y`, the rudder at `rudder_rad` and the
    /// propeller rate `sim`'s mode sets.
    pub(crate) fn from_vec6(t_s: f64, y: &Vec6, rudder_rad: f64, sim: &Simulator) -> Self {
        ShipState {
            t_s,
            x_east_m: y[0],
            y_north_m: y[1],
            heading_rad: y[2],
            u_mps: y[3],
            v_mps: y[4],
            r_radps: y[5],
            rudder_rad,
            propeller_rps: sim.propeller_rps(y[3]),
        }
    }

    fn is_finite(&self) -> bool {
        self.to_vec6().iter().all(|x| x.is_finite()) && self.rudder_rad.is_finite()
    }
}

/// A piecewise-constant rudder command: from each entry's time on, the gear steers toward its
/// angle at its rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RudderSchedule {
    /// Command changes, in increasing time order; before the first the command is 0.
    pub commands: Vec<RudderCommand>,
    /// How long to simulate (s).
    pub duration_s: f64,
}

/// One command of a [`RudderSchedule`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RudderCommand {
    /// Time from which the command holds (s).
    pub t_s: f64,
    /// Commanded rudder angle (deg, positive = starboard).
    pub rudder_deg: f64,
}

impl RudderSchedule {
    /// Checks times (finite, non-negative, increasing) and angles (finite).
    pub fn validate(&self) -> Result<(), MmgError> {
        let bad = |field: String, value: f64, requirement: &str| MmgError::InvalidArgument {
            field,
            value,
            requirement: requirement.to_string(),
        };
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(bad(
                "duration_s".into(),
                self.duration_s,
                "must be positive and finite",
            ));
        }
        if self.commands.len() > MAX_SCHEDULE_COMMANDS {
            return Err(bad(
                "commands".into(),
                self.commands.len() as f64,
                "too many commands: at most 1000000 (MAX_SCHEDULE_COMMANDS)",
            ));
        }
        let mut last = f64::NEG_INFINITY;
        for (i, c) in self.commands.iter().enumerate() {
            if !(c.t_s.is_finite() && c.t_s >= 0.0) {
                return Err(bad(
                    format!("commands[{i}].t_s"),
                    c.t_s,
                    "must be finite and not negative",
                ));
            }
            if c.t_s <= last {
                return Err(bad(
                    format!("commands[{i}].t_s"),
                    c.t_s,
                    "times must increase",
                ));
            }
            if !c.rudder_deg.is_finite() {
                return Err(bad(
                    format!("commands[{i}].rudder_deg"),
                    c.rudder_deg,
                    "must be finite",
                ));
            }
            last = c.t_s;
        }
        Ok(())
    }

    /// Commanded angle (rad) at time `t_s`: the last command whose time is not after `t_s`
    /// (a binary search, O(log n); the times are in increasing order).
    pub fn command_rad(&self, t_s: f64) -> f64 {
        let i = self.commands.partition_point(|c| c.t_s <= t_s);
        i.checked_sub(1)
            .and_then(|k| self.commands.get(k))
            .map_or(0.0, |c| deg_to_rad(c.rudder_deg))
    }

    /// Switching times strictly inside (t0, t1), found by a binary search for the first one
    /// after `t0` (O(log n) plus the switches returned).
    pub(crate) fn switches_in(&self, t0: f64, t1: f64) -> impl Iterator<Item = f64> + '_ {
        let first = self.commands.partition_point(|c| c.t_s <= t0);
        self.commands[first..]
            .iter()
            .map(|c| c.t_s)
            .take_while(move |&t| t < t1)
    }
}

/// How the rudder is commanded during one step.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum Helm<'a> {
    /// A constant command over the step (feedback steering samples once per step).
    Hold(f64),
    /// A time-based schedule, followed exactly within the step.
    Schedule(&'a RudderSchedule),
}

/// The checking-helm law: counter-rudder proportional to the yaw rate, δ = −k r (the gear clamps
/// it to its limit and rate). Used after the release of a cell when a library is built in the
/// checking-helm stabilisation mode, a documented departure from the paper's rule 2 that lets a
/// course-unstable hull settle.
pub fn checking_helm(gain_s: f64, state: &ShipState) -> Helm<'static> {
    Helm::Hold(-gain_s * state.r_radps)
}

/// Fixed-step RK4 simulator of one ship.
///
/// ```
/// use cgtc_mmg::{Helm, Ship, ShipState, Simulator, Vessel};
/// let vessel = Vessel::bundled("paper-usv")?;
/// let u0 = vessel.service_speed_mps;
/// // The speed governor holds the service speed; with the rudder amidships the ship runs
/// // straight: a minute due east covers u₀ metres a second and keeps the heading.
/// let sim = Simulator::governed(Ship::new(vessel)?)?;
/// let east = std::f64::consts::FRAC_PI_2;
/// let start = ShipState::straight(0.0, 0.0, east, u0);
/// let track = sim.run(start, |_| Helm::Hold(0.0), |_| false, 60.0)?;
/// let end = track.last().expect("the initial state at least");
/// assert!((end.t_s - 60.0).abs() <= sim.step_s());
/// assert!((end.x_east_m - end.t_s * u0).abs() < 1e-6 * end.x_east_m);
/// assert!(end.y_north_m.abs() < 1e-6 && (end.heading_rad - east).abs() < 1e-9);
///
/// // 35° of starboard rudder turns the ship to starboard (heading grows clockwise).
/// let turn = sim.run(track[0], |_| Helm::Hold(35f64.to_radians()), |_| false, 60.0)?;
/// assert!(turn.last().expect("states").heading_rad > east + 0.5);
/// # Ok::<(), cgtc_mmg::MmgError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Simulator {
    ship: Ship,
    step_s: f64,
    mode: PropellerMode,
    limit_rad: f64,
    rate_radps: f64,
}

/// The integrated state [x_east, y_north, ψ, u, v, r] (a plain array: fixed indices, no bounds
/// checks left after inlining).
pub(crate) type Vec6 = [f64; 6];

/// y + a x, element by element.
#[inline]
fn axpy(y: &Vec6, a: f64, x: &Vec6) -> Vec6 {
    std::array::from_fn(|i| y[i] + x[i] * a)
}

impl Simulator {
    /// The default step for a ship: [`DEFAULT_STEP_S`] at 100 m length, scaled with √(L/100 m)
    /// (Froude scaling of time).
    pub fn default_step_s(ship: &Ship) -> f64 {
        DEFAULT_STEP_S * (ship.lpp_m() / 100.0).sqrt()
    }

    /// A simulator with a given step and propeller mode.
    pub fn new(ship: Ship, step_s: f64, mode: PropellerMode) -> Result<Simulator, MmgError> {
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(MmgError::InvalidArgument {
                field: "step_s".into(),
                value: step_s,
                requirement: "must be positive and finite".into(),
            });
        }
        if let PropellerMode::Constant { rps } = mode {
            if !(rps.is_finite() && rps >= 0.0) {
                return Err(MmgError::InvalidArgument {
                    field: "propeller rps".into(),
                    value: rps,
                    requirement: "must be finite and not negative".into(),
                });
            }
        }
        let s = &ship.vessel().steering;
        let limit_rad = deg_to_rad(s.limit_deg);
        let rate_radps = deg_to_rad(s.rate_degps);
        Ok(Simulator {
            ship,
            step_s,
            mode,
            limit_rad,
            rate_radps,
        })
    }

    /// A simulator at the vessel's service speed with the self-propulsion rate held constant.
    pub fn constant_rate(ship: Ship) -> Result<Simulator, MmgError> {
        let rps = ship.self_propulsion_rps(ship.vessel().service_speed_mps)?;
        let dt = Self::default_step_s(&ship);
        Self::new(ship, dt, PropellerMode::Constant { rps })
    }

    /// A simulator at the vessel's service speed with the speed governor.
    pub fn governed(ship: Ship) -> Result<Simulator, MmgError> {
        let gov = ship.speed_governor(ship.vessel().service_speed_mps)?;
        let dt = Self::default_step_s(&ship);
        Self::new(ship, dt, PropellerMode::Governor(gov))
    }

    /// The ship model.
    pub fn ship(&self) -> &Ship {
        &self.ship
    }

    /// The integration step (s).
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The propeller mode.
    pub fn mode(&self) -> PropellerMode {
        self.mode
    }

    /// Same simulator with another step (for convergence studies).
    pub fn with_step(&self, step_s: f64) -> Result<Simulator, MmgError> {
        Self::new(self.ship.clone(), step_s, self.mode)
    }

    /// Rudder angle after the gear has followed `helm` from angle `start` at `t0` for `tau` s.
    pub(crate) fn gear(&self, helm: Helm<'_>, start: f64, t0: f64, tau: f64) -> f64 {
        let follow = |from: f64, cmd: f64, dt: f64| -> f64 {
            let target = cmd.clamp(-self.limit_rad, self.limit_rad);
            let max_move = self.rate_radps * dt;
            from + (target - from).clamp(-max_move, max_move)
        };
        match helm {
            Helm::Hold(cmd) => follow(start, cmd, tau),
            Helm::Schedule(s) => {
                let mut delta = start;
                let mut t = t0;
                let t_end = t0 + tau;
                for ts in s.switches_in(t0, t_end) {
                    delta = follow(delta, s.command_rad(t), ts - t);
                    t = ts;
                }
                follow(delta, s.command_rad(t), t_end - t)
            }
        }
    }

    /// Propeller rate the mode sets at surge speed `u`.
    pub fn propeller_rps(&self, u: f64) -> f64 {
        match self.mode {
            PropellerMode::Constant { rps } => rps,
            PropellerMode::Governor(g) => g.rate(u),
        }
    }

    /// dy/dt at y = [x_east, y_north, ψ, u, v, r], given the sine and cosine of the heading
    /// (`psi`) and of the rudder angle (`rudder`).
    #[inline(always)]
    pub(crate) fn derivative(
        &self,
        y: &Vec6,
        psi: (f64, f64),
        rudder: (f64, f64),
        memo: &mut Memo,
    ) -> Vec6 {
        let (u, v, r) = (y[3], y[4], y[5]);
        let n = self.propeller_rps(u);
        let acc = self.ship.accelerations_at(u, v, r, rudder, n, memo);
        let (east, north) = body_to_world_sc(u, v, psi.0, psi.1);
        [east, north, r, acc.u_dot, acc.v_dot, acc.r_dot]
    }

    /// Advances one step.
    pub fn step(&self, s: &ShipState, helm: Helm<'_>) -> ShipState {
        self.step_by(s, helm, self.step_s)
    }

    /// Advances by `h` seconds (one RK4 step of that length).
    ///
    /// Transcendental work per step: one `sin_cos` of the heading at the step's start; the
    /// stage headings' sines and cosines follow by rotation through the stage's small heading
    /// increment, and the rudder angles' by the inlined series ([`crate::fast`]).
    fn step_by(&self, s: &ShipState, helm: Helm<'_>, h: f64) -> ShipState {
        let y = s.to_vec6();
        let d0 = s.rudder_rad;
        let d_half = self.gear(helm, d0, s.t_s, 0.5 * h);
        let d1 = self.gear(helm, d0, s.t_s, h);
        // Three rudder angles at most (stages 2 and 3 share the mid-step one); a rudder at rest
        // is one angle: its sine and cosine are formed once.
        let sc0 = sin_cos_small(d0);
        let sc_half = if d_half == d0 {
            sc0
        } else {
            sin_cos_small(d_half)
        };
        let sc1 = if d1 == d_half {
            sc_half
        } else {
            sin_cos_small(d1)
        };
        let (sp, cp) = y[2].sin_cos();
        let mut memo = Memo::default();
        let k1 = self.derivative(&y, (sp, cp), sc0, &mut memo);
        let k2 = self.derivative(
            &axpy(&y, 0.5 * h, &k1),
            rotate(sp, cp, 0.5 * h * k1[2]),
            sc_half,
            &mut memo,
        );
        let k3 = self.derivative(
            &axpy(&y, 0.5 * h, &k2),
            rotate(sp, cp, 0.5 * h * k2[2]),
            sc_half,
            &mut memo,
        );
        let k4 = self.derivative(&axpy(&y, h, &k3), rotate(sp, cp, h * k3[2]), sc1, &mut memo);
        let w = h / 6.0;
        let y1: Vec6 =
            std::array::from_fn(|i| y[i] + (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * w);
        ShipState::from_vec6(s.t_s + h, &y1, d1, self)
    }

    /// The state with the propeller rate the mode sets for it (for a fresh initial state).
    pub fn prepare(&self, mut s: ShipState) -> ShipState {
        s.propeller_rps = self.propeller_rps(s.u_mps);
        s
    }

    /// The steering limit (rad).
    pub(crate) fn limit_rad(&self) -> f64 {
        self.limit_rad
    }

    /// The steering rate (rad/s).
    pub(crate) fn rate_radps(&self) -> f64 {
        self.rate_radps
    }

    pub(crate) fn check(&self, s: &ShipState) -> Result<(), MmgError> {
        if !s.is_finite() {
            return Err(MmgError::Diverged {
                vessel: self.ship.vessel().name.clone(),
                t_s: s.t_s,
                what: "the state is no longer finite".into(),
            });
        }
        if s.u_mps <= 0.0 {
            return Err(MmgError::Diverged {
                vessel: self.ship.vessel().name.clone(),
                t_s: s.t_s,
                what: format!("the surge speed fell to {} m/s", s.u_mps),
            });
        }
        Ok(())
    }

    /// Runs until `stop` returns true (checked after every step, on the new state) or
    /// `max_time_s` is reached, with the rudder commanded by `helm_at` (sampled each step).
    /// Returns every state, the initial one first.
    pub fn run<'a>(
        &self,
        initial: ShipState,
        mut helm_at: impl FnMut(&ShipState) -> Helm<'a>,
        mut stop: impl FnMut(&ShipState) -> bool,
        max_time_s: f64,
    ) -> Result<Vec<ShipState>, MmgError> {
        let mut s = self.prepare(initial);
        self.check(&s)?;
        let steps = ((max_time_s - s.t_s) / self.step_s).ceil().max(0.0) as usize;
        // A capacity hint only: a long run grows the vector as it goes.
        let mut track = Vec::with_capacity((steps + 1).min(1 << 16));
        track.push(s);
        for _ in 0..steps {
            s = self.step(&s, helm_at(&s));
            self.check(&s)?;
            track.push(s);
            if stop(&s) {
                break;
            }
        }
        Ok(track)
    }

    /// Refuses commands beyond the steering limit (the gear would clamp them silently): in a
    /// user's schedule a 1e9° command is a mistake, not a request for full rudder.
    fn check_commands(&self, schedule: &RudderSchedule) -> Result<(), MmgError> {
        let limit_deg = self.ship.vessel().steering.limit_deg;
        for (i, c) in schedule.commands.iter().enumerate() {
            if c.rudder_deg.abs() > limit_deg + RUDDER_LIMIT_SLACK_DEG {
                return Err(MmgError::InvalidArgument {
                    field: format!("commands[{i}].rudder_deg"),
                    value: c.rudder_deg,
                    requirement: format!(
                        "beyond the steering limit of ±{limit_deg}° of {}: command at most the limit",
                        self.ship.vessel().name
                    ),
                });
            }
        }
        Ok(())
    }

    /// Every check of a user's rudder schedule before [`Self::run_schedule`]: times, angles and
    /// count ([`RudderSchedule::validate`]), commands within the steering limit, and a duration
    /// of at most [`MAX_SIMULATION_STEPS`] steps of this simulator.
    pub fn check_schedule(&self, schedule: &RudderSchedule) -> Result<(), MmgError> {
        schedule.validate()?;
        self.check_commands(schedule)?;
        let steps = schedule.duration_s / self.step_s;
        if steps > MAX_SIMULATION_STEPS {
            return Err(MmgError::InvalidArgument {
                field: "duration_s".into(),
                value: schedule.duration_s,
                requirement: format!(
                    "implies {} integration steps of {} s, more than the {} allowed (MAX_SIMULATION_STEPS, memory): simulate at most {} s",
                    crate::Compact(steps.ceil()),
                    self.step_s,
                    crate::Compact(MAX_SIMULATION_STEPS),
                    crate::Compact((MAX_SIMULATION_STEPS * self.step_s).floor())
                ),
            });
        }
        Ok(())
    }

    /// [`Self::run_schedule`] with steps that end where the right-hand side has a kink: at
    /// each command time and where the gear's ramp toward a command ends (both known in closed
    /// form), and at the schedule's end. Within each step the rudder is then smooth, so RK4
    /// keeps its order and a longer step keeps its accuracy. Steps are at most `step_s`.
    pub fn run_schedule_aligned(
        &self,
        initial: ShipState,
        schedule: &RudderSchedule,
    ) -> Result<Vec<ShipState>, MmgError> {
        let end = initial.t_s + schedule.duration_s;
        self.run_schedule_aligned_until(initial, schedule, end, |_| false)
    }

    /// [`Self::run_schedule_aligned`] until `stop` holds after a step or the time reaches
    /// `end_t_s` (absolute, s), whichever comes first: how a trajectory cell is sailed until it
    /// crosses its circle, with the gear's kinks on step boundaries.
    pub fn run_schedule_aligned_until(
        &self,
        initial: ShipState,
        schedule: &RudderSchedule,
        end_t_s: f64,
        mut stop_after: impl FnMut(&ShipState) -> bool,
    ) -> Result<Vec<ShipState>, MmgError> {
        schedule.validate()?;
        // A kink closer than this to a step's start or end is not worth a step of its own.
        let min_step = 1e-6 * self.step_s;
        let mut s = self.prepare(initial);
        self.check(&s)?;
        let span_s = (end_t_s - s.t_s).max(0.0);
        let mut track = Vec::with_capacity(
            ((span_s / self.step_s).ceil() as usize + 2 * schedule.commands.len() + 2).min(1 << 16),
        );
        track.push(s);
        let helm = Helm::Schedule(schedule);
        while s.t_s < end_t_s - min_step {
            let t = s.t_s;
            let mut stop = (t + self.step_s).min(end_t_s);
            if let Some(ts) = schedule.switches_in(t + min_step, stop).next() {
                stop = ts;
            }
            let target = schedule
                .command_rad(t)
                .clamp(-self.limit_rad, self.limit_rad);
            let gap = (target - s.rudder_rad).abs();
            if gap > 0.0 && self.rate_radps > 0.0 {
                let ramp_end = t + gap / self.rate_radps;
                if ramp_end > t + min_step && ramp_end < stop {
                    stop = ramp_end;
                }
            }
            let mut next = self.step_by(&s, helm, stop - t);
            next.t_s = stop;
            s = next;
            self.check(&s)?;
            track.push(s);
            if stop_after(&s) {
                break;
            }
        }
        Ok(track)
    }

    /// Simulates a rudder schedule from `initial` for the schedule's duration. The schedule is
    /// validated; commands beyond the limit are clamped by the gear, and the duration is not
    /// bounded here (a long plan's audit simulates more): front doors that take a user's
    /// schedule call [`Self::check_schedule`] first.
    pub fn run_schedule(
        &self,
        initial: ShipState,
        schedule: &RudderSchedule,
    ) -> Result<Vec<ShipState>, MmgError> {
        schedule.validate()?;
        let end = initial.t_s + schedule.duration_s;
        // Stop on the step that reaches the end time (to within rounding).
        let eps = 1e-9 * self.step_s;
        self.run(
            initial,
            |_| Helm::Schedule(schedule),
            |s| s.t_s >= end - eps,
            end + self.step_s,
        )
    }
}
