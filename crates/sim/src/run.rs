//! The loop: the own ship sails the rudder orders of the plan in force through the MMG model,
//! the other ships move on their behaviours, the sensor observes them, and at every
//! `replan_period_s` the loop asks whether to plan again.

use std::sync::Arc;
use std::time::Instant;

use cgtc_cells::CellLibrary;
use cgtc_mmg::frame::{deg_to_rad, rad_to_deg, wrap_360_deg};
use cgtc_mmg::{Helm, RudderCommand, RudderSchedule, Ship, ShipState, Simulator, TrackPoint};
use cgtc_planner::{plan_with, PlanContext, PlannerKind, Scenario, Status};
use cgtc_world::{closest_approach, World};
use nalgebra::Point2;
use serde::Serialize;

use crate::sense::{Observation, Sensor};
use crate::traffic::Traffic;
use crate::SimError;

/// Below this yaw rate (rad/s, 0.006°/s) and sway speed (m/s), rudder amidships, the own ship is
/// in steady straight running: a new plan may start at once.
const STEADY_YAW_RADPS: f64 = 1e-4;
const STEADY_SWAY_MPS: f64 = 0.01;

/// Why the loop planned again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Trigger {
    /// A ship's sensed position lies more than `prediction_error_m` from the prediction the
    /// plan in force was made with.
    PredictionOff,
    /// The own ship lies more than `off_plan_m` from its plan's track.
    OffPlan,
    /// The plan in force, on the latest prediction, comes within a domain sum.
    PlanUnsafe,
    /// The plan in force has ended before the destination.
    PlanEnded,
    /// An emergency manoeuvre is under way: every period, a plan is sought again.
    Emergency,
}

/// What happened in the loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    /// A new plan took over.
    Replan {
        /// When the trigger was seen (s).
        t_s: f64,
        /// What triggered it.
        trigger: Trigger,
        /// Where the new plan starts (s): the end of the cell being sailed.
        start_t_s: f64,
        /// From the trigger to the first rudder order that differs from the old plan's (s);
        /// `None` when the new plan's orders are the old ones.
        reaction_s: Option<f64>,
        /// Planning time (µs, wall clock; 0 with timing off).
        plan_us: u128,
    },
    /// A replan found no plan; the plan in force is kept (it is still safe on the prediction).
    ReplanFailedKept {
        /// When (s).
        t_s: f64,
        /// What triggered it.
        trigger: Trigger,
        /// Why no plan.
        reason: String,
        /// Planning time (µs).
        plan_us: u128,
    },
    /// A replan found no plan and the plan in force is not safe on the prediction: the rudder
    /// hard over to starboard until a plan is found.
    Emergency {
        /// When (s).
        t_s: f64,
        /// Why no plan.
        reason: String,
        /// Planning time (µs).
        plan_us: u128,
    },
}

/// The outcome of one closed-loop run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// The scenario's name.
    pub scenario: String,
    /// Arrived within the destination's tolerance.
    pub reached: bool,
    /// How the run ended, in words.
    pub reason: String,
    /// When it ended (s).
    pub end_t_s: f64,
    /// The own ship's executed track (every loop step).
    pub own: Vec<TrackPoint>,
    /// Every other ship's executed track (every loop step; rudder 0).
    pub ships: Vec<Vec<TrackPoint>>,
    /// The ships' names, in order.
    pub ship_names: Vec<String>,
    /// The least distance to each ship over the run (m; exact between the loop's steps for
    /// the straight-line motion of both in a step).
    pub min_distance_per_ship_m: Vec<f64>,
    /// When each least distance came (s).
    pub min_distance_t_s: Vec<f64>,
    /// The domain sums (m).
    pub domain_sum_per_ship_m: Vec<f64>,
    /// The ships whose domain sum the run came within.
    pub domain_violations: Vec<usize>,
    /// The events, in time order.
    pub events: Vec<Event>,
    /// Every planning time (µs), the first plan's included.
    pub plan_times_us: Vec<u128>,
    /// The own ship's domain radius (m) and speed (m/s) the plans were made with.
    pub own_domain_m: f64,
    /// The own ship's speed (m/s).
    pub own_speed_mps: f64,
}

/// The plan in force, in absolute time.
struct InForce {
    /// Rudder orders.
    commands: Vec<RudderCommand>,
    /// The planned track (absolute times), for the off-plan check and the safety look-ahead.
    track: Vec<TrackPoint>,
    /// The ends of its cells (absolute s).
    cell_ends: Vec<f64>,
    /// The prediction it was made with: per ship, the position at t = 0 and the velocity.
    assumed: Vec<(Point2<f64>, nalgebra::Vector2<f64>)>,
}

impl InForce {
    fn end_t_s(&self) -> f64 {
        self.cell_ends.last().copied().unwrap_or(0.0)
    }

    /// The planned position at `t_s` (linear between samples), `None` after the plan's end.
    fn planned_at(&self, t_s: f64) -> Option<Point2<f64>> {
        let i = self.track.partition_point(|p| p.t_s <= t_s);
        if i == 0 || i >= self.track.len() {
            return None;
        }
        let (a, b) = (&self.track[i - 1], &self.track[i]);
        let f = if b.t_s > a.t_s {
            (t_s - a.t_s) / (b.t_s - a.t_s)
        } else {
            0.0
        };
        Some(a.point() + (b.point() - a.point()) * f)
    }

    /// The least margin (distance − domain sum) of the planned track from `t_s` on against the
    /// observed ships predicted at constant velocity; +∞ with no ships or no track left.
    fn margin_from(&self, t_s: f64, obs: &[Observation], sums: &[f64]) -> f64 {
        let mut m = f64::INFINITY;
        for w in self.track.windows(2) {
            if w[1].t_s <= t_s || w[1].t_s <= w[0].t_s {
                continue;
            }
            for (o, sum) in obs.iter().zip(sums) {
                let (b0, vb) = o.as_line();
                let (d, _) =
                    closest_approach(&w[0].point(), &w[1].point(), w[0].t_s, w[1].t_s, &b0, &vb);
                m = m.min(d - sum);
            }
        }
        m
    }
}

/// The closed loop of `scenario` with `library` (the scenario's own library or the embedded
/// default when `None`), sensing errors seeded by `seed`. `timing`: measure planning times
/// (false writes 0, for byte-identical outputs).
pub fn simulate(
    scenario: &Scenario,
    library: Option<CellLibrary>,
    seed: u64,
    timing: bool,
    origin: &str,
) -> Result<Run, SimError> {
    let library: Arc<CellLibrary> = Arc::new(match library {
        Some(l) => l,
        None => match &scenario.settings.library {
            Some(path) => CellLibrary::load(std::path::Path::new(path))?,
            None => cgtc_cells::default_library()?,
        },
    });
    let ctx = PlanContext::new(scenario.clone(), library.clone(), origin)?;
    let settings = scenario.settings.simulation.clone();
    let vessel = ctx.vessel().clone();
    let speed_mps = ctx.speed_mps();
    let domain_m = ctx.domain_m();
    let sums: Vec<f64> = scenario
        .ships
        .iter()
        .map(|s| s.domain_radius_m + domain_m)
        .collect();
    let dest = Point2::new(
        scenario.destination.x_east_m,
        scenario.destination.y_north_m,
    );
    let tolerance_m = scenario.destination.arrival_tolerance_m;
    let start = Point2::new(scenario.own_ship.x_east_m, scenario.own_ship.y_north_m);
    let max_time_s = settings
        .max_time_s
        .unwrap_or(3.0 * (dest - start).norm() / speed_mps + 1800.0);
    let limit_deg = vessel.steering.limit_deg;

    // The own ship's model, its RK4 step a whole fraction of the loop's step.
    let base = Simulator::governed(Ship::new(vessel.clone())?)?;
    let substeps = (settings.step_s / base.step_s()).ceil().max(1.0) as usize;
    let sim = base.with_step(settings.step_s / substeps as f64)?;
    let mut own = sim.prepare(ShipState::straight(
        start.x,
        start.y,
        deg_to_rad(scenario.own_ship.heading_deg),
        speed_mps,
    ));

    let mut traffic = Traffic::new(&scenario.ships, &settings);
    let mut sensor = Sensor::new(&settings.sensing, seed, &traffic);
    let mut events = Vec::new();
    let mut plan_times_us = Vec::new();

    // The first plan, from the scenario as given.
    let t0 = Instant::now();
    let first = plan_with(
        PlannerKind::Search,
        scenario.clone(),
        library.clone(),
        origin,
    )?;
    let us = if timing { t0.elapsed().as_micros() } else { 0 };
    plan_times_us.push(us);
    let names: Vec<String> = scenario.ships.iter().map(|s| s.name.clone()).collect();
    let mut run = Run {
        scenario: scenario.name.clone(),
        reached: false,
        reason: String::new(),
        end_t_s: 0.0,
        own: vec![sample(&own)],
        ships: traffic
            .now()
            .map(|s| {
                vec![TrackPoint::new(
                    0.0,
                    s.position.x,
                    s.position.y,
                    s.course_deg,
                    0.0,
                )]
            })
            .collect(),
        ship_names: names,
        min_distance_per_ship_m: traffic
            .now()
            .map(|s| (s.position - own_point(&own)).norm())
            .collect(),
        min_distance_t_s: vec![0.0; scenario.ships.len()],
        domain_sum_per_ship_m: sums.clone(),
        domain_violations: Vec::new(),
        events: Vec::new(),
        plan_times_us: Vec::new(),
        own_domain_m: domain_m,
        own_speed_mps: speed_mps,
    };
    if first.checking_helm_gain_s.is_some() {
        return Err(SimError::CheckingHelm);
    }
    if first.status != Status::Reached {
        run.reason = format!("no plan at the start: {}", first.reason);
        run.plan_times_us = plan_times_us;
        return Ok(run);
    }
    let mut in_force = in_force_of(&first, 0.0, sensor.latest());
    let mut emergency = false;
    let mut t = 0.0f64;
    let mut next_check = settings.replan_period_s;
    let step = settings.step_s;
    let nsteps = (max_time_s / step).ceil() as usize;
    for k in 1..=nsteps {
        let t_next = k as f64 * step;
        // Advance the own ship under the orders in force, the other ships on their behaviours.
        let schedule = RudderSchedule {
            commands: in_force.commands.clone(),
            duration_s: t_next.max(1e-9),
        };
        let before = own;
        for _ in 0..substeps {
            own = sim.step(&own, Helm::Schedule(&schedule));
        }
        own.t_s = t_next;
        if !(own.x_east_m.is_finite() && own.y_north_m.is_finite() && own.u_mps > 0.0) {
            return Err(SimError::Diverged { t_s: t_next });
        }
        let prev: Vec<Point2<f64>> = traffic.now().map(|s| s.position).collect();
        traffic.advance(t, step);
        // The least distances, exact for the straight motion of both within the step.
        for (j, s) in traffic.now().enumerate() {
            let vb = (s.position - prev[j]) / step;
            let (d, t_d) = closest_approach(
                &own_point(&before),
                &own_point(&own),
                t,
                t_next,
                &(prev[j] - vb * t),
                &vb,
            );
            if d < run.min_distance_per_ship_m[j] {
                run.min_distance_per_ship_m[j] = d;
                run.min_distance_t_s[j] = t_d;
            }
            run.ships[j].push(TrackPoint::new(
                t_next,
                s.position.x,
                s.position.y,
                s.course_deg,
                0.0,
            ));
        }
        run.own.push(sample(&own));
        t = t_next;
        if (own_point(&own) - dest).norm() <= tolerance_m {
            run.reached = true;
            run.reason = format!("arrived at {t:.0} s");
            break;
        }
        sensor.observe(t, &traffic);
        if t + 1e-9 < next_check {
            continue;
        }
        next_check += settings.replan_period_s;
        let obs = sensor.latest();
        let trigger = if emergency {
            Some(Trigger::Emergency)
        } else if t >= in_force.end_t_s() {
            Some(Trigger::PlanEnded)
        } else if in_force
            .planned_at(t)
            .is_some_and(|p| (p - own_point(&own)).norm() > settings.off_plan_m)
        {
            Some(Trigger::OffPlan)
        } else if obs.iter().zip(&in_force.assumed).any(|(o, (p0, v))| {
            (o.seen.position - (p0 + v * o.t_s)).norm() > settings.prediction_error_m
        }) {
            Some(Trigger::PredictionOff)
        } else if in_force.margin_from(t, obs, &sums) < 0.0 {
            Some(Trigger::PlanUnsafe)
        } else {
            None
        };
        let Some(trigger) = trigger else { continue };
        // The new plan starts where the cell being sailed ends (now if none is under way), or
        // now if the ship is in steady straight running with no order before that end.
        let cell_end = in_force
            .cell_ends
            .iter()
            .copied()
            .find(|&e| e > t + 1e-9)
            .filter(|_| !emergency);
        let steady = own.r_radps.abs() < STEADY_YAW_RADPS
            && own.rudder_rad.abs() < 1e-9
            && own.v_mps.abs() < STEADY_SWAY_MPS;
        let start_t = match cell_end {
            Some(e)
                if !(steady
                    && in_force
                        .commands
                        .iter()
                        .all(|c| c.t_s <= t || c.t_s >= e || c.rudder_deg == 0.0)
                    && schedule.command_rad(t) == 0.0) =>
            {
                e
            }
            _ => t,
        };
        let mut at_start = own;
        if start_t > t {
            let ahead = RudderSchedule {
                commands: in_force.commands.clone(),
                duration_s: start_t,
            };
            let n = ((start_t - t) / sim.step_s()).ceil() as usize;
            let h = (start_t - t) / n as f64;
            let fine = sim.with_step(h)?;
            for _ in 0..n {
                at_start = fine.step(&at_start, Helm::Schedule(&ahead));
            }
        }
        let mut next = scenario.clone();
        next.own_ship.x_east_m = at_start.x_east_m;
        next.own_ship.y_north_m = at_start.y_north_m;
        next.own_ship.heading_deg = wrap_360_deg(rad_to_deg(at_start.heading_rad));
        for (s, o) in next.ships.iter_mut().zip(obs) {
            let p = o.predict(start_t);
            s.x_east_m = p.x;
            s.y_north_m = p.y;
            s.course_deg = o.seen.course_deg;
            s.speed_mps = o.seen.speed_mps;
            s.behaviour = Default::default();
        }
        let t1 = Instant::now();
        let outcome = plan_with(PlannerKind::Search, next, library.clone(), origin);
        let us = if timing { t1.elapsed().as_micros() } else { 0 };
        plan_times_us.push(us);
        match outcome {
            Ok(p) if p.status == Status::Reached => {
                let new = in_force_of(&p, start_t, obs);
                let reaction_s = first_difference(&in_force.commands, &new.commands, start_t)
                    .map(|tc| (tc - t).max(0.0));
                in_force = splice(in_force, new, start_t);
                emergency = false;
                events.push(Event::Replan {
                    t_s: t,
                    trigger,
                    start_t_s: start_t,
                    reaction_s,
                    plan_us: us,
                });
            }
            other => {
                let reason = match other {
                    Ok(p) => p.reason,
                    Err(e) => e.to_string(),
                };
                if !emergency && in_force.margin_from(t, obs, &sums) >= 0.0 {
                    events.push(Event::ReplanFailedKept {
                        t_s: t,
                        trigger,
                        reason,
                        plan_us: us,
                    });
                } else {
                    if !emergency {
                        events.push(Event::Emergency {
                            t_s: t,
                            reason,
                            plan_us: us,
                        });
                    }
                    emergency = true;
                    in_force.commands.retain(|c| c.t_s < t);
                    in_force.commands.push(RudderCommand {
                        t_s: t,
                        rudder_deg: limit_deg,
                    });
                    in_force.cell_ends = vec![t];
                    in_force.track.retain(|p| p.t_s <= t);
                }
            }
        }
    }
    run.end_t_s = t;
    if !run.reached {
        run.reason = format!("not arrived within {max_time_s:.0} s");
    }
    run.domain_violations = run
        .min_distance_per_ship_m
        .iter()
        .zip(&sums)
        .enumerate()
        .filter(|(_, (d, s))| d < s)
        .map(|(j, _)| j)
        .collect();
    run.events = events;
    run.plan_times_us = plan_times_us;
    Ok(run)
}

fn own_point(s: &ShipState) -> Point2<f64> {
    Point2::new(s.x_east_m, s.y_north_m)
}

fn sample(s: &ShipState) -> TrackPoint {
    TrackPoint::new(
        s.t_s,
        s.x_east_m,
        s.y_north_m,
        wrap_360_deg(rad_to_deg(s.heading_rad)),
        rad_to_deg(s.rudder_rad),
    )
}

/// A plan made for a start at absolute `t0_s`, in absolute time.
fn in_force_of(plan: &cgtc_planner::Plan, t0_s: f64, obs: &[Observation]) -> InForce {
    let schedule = plan.rudder_schedule();
    let mut track: Vec<TrackPoint> = Vec::new();
    for s in &plan.steps {
        for p in &s.track {
            let q = TrackPoint::new(p.t_s + t0_s, p.x_east_m, p.y_north_m, p.heading_deg, 0.0);
            if track.last().is_none_or(|l| q.t_s > l.t_s) {
                track.push(q);
            }
        }
    }
    InForce {
        commands: schedule
            .commands
            .iter()
            .map(|c| RudderCommand {
                t_s: c.t_s + t0_s,
                rudder_deg: c.rudder_deg,
            })
            .collect(),
        track,
        cell_ends: plan.steps.iter().map(|s| s.end_t_s + t0_s).collect(),
        assumed: obs.iter().map(|o| o.as_line()).collect(),
    }
}

/// The old plan up to `at_s`, the new one from there.
fn splice(mut old: InForce, new: InForce, at_s: f64) -> InForce {
    old.commands.retain(|c| c.t_s < at_s);
    // The rudder is back at zero at a cell's end; a new plan's silence means zero as well.
    if old.commands.last().is_some_and(|c| c.rudder_deg != 0.0)
        && new.commands.first().is_none_or(|c| c.t_s > at_s)
    {
        old.commands.push(RudderCommand {
            t_s: at_s,
            rudder_deg: 0.0,
        });
    }
    old.commands.extend(new.commands);
    old.track.retain(|p| p.t_s < at_s);
    old.track.extend(new.track);
    old.cell_ends.retain(|&e| e <= at_s);
    old.cell_ends.extend(new.cell_ends);
    InForce {
        commands: old.commands,
        track: old.track,
        cell_ends: old.cell_ends,
        assumed: new.assumed,
    }
}

/// The first time from `from_s` at which the two order lists command different rudders.
fn first_difference(a: &[RudderCommand], b: &[RudderCommand], from_s: f64) -> Option<f64> {
    let at = |cs: &[RudderCommand], t: f64| {
        let i = cs.partition_point(|c| c.t_s <= t);
        i.checked_sub(1).map_or(0.0, |k| cs[k].rudder_deg)
    };
    let mut times: Vec<f64> = a
        .iter()
        .chain(b)
        .map(|c| c.t_s)
        .filter(|&t| t >= from_s)
        .collect();
    times.push(from_s);
    times.sort_by(f64::total_cmp);
    times
        .into_iter()
        .find(|&t| (at(a, t) - at(b, t)).abs() > 1e-9)
}

/// The executed track judged by the project's COLREGs judges, where every ship kept course
/// and speed (the judges take ships on straight lines); `None` otherwise.
pub fn judge_executed(
    scenario: &Scenario,
    run: &Run,
) -> Option<(
    Vec<cgtc_colregs::EncounterReport>,
    Vec<cgtc_colregs::PassageReport>,
)> {
    if scenario.ships.iter().any(|s| !s.behaviour.is_straight()) {
        return None;
    }
    let world = World::new(scenario, run.own_domain_m, run.own_domain_m.max(1.0));
    let c = &scenario.settings.colregs;
    Some((
        cgtc_colregs::evaluate(&world, &run.own, run.own_speed_mps, c),
        cgtc_colregs::judge_passage(&world, &run.own, run.own_speed_mps, c),
    ))
}
