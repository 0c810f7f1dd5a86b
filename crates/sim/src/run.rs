//! The loop: the own ship sails the rudder orders of the plan in force through the MMG model,
//! the other ships move on their behaviours, the sensor observes them, and at every
//! `replan_period_s` the loop asks whether to plan again.

use std::sync::Arc;
use std::time::Instant;

use cgtc_cells::CellLibrary;
use cgtc_mmg::frame::{deg_to_rad, rad_to_deg, wrap_360_deg};
use cgtc_mmg::{Helm, RudderCommand, Ship, ShipState, Simulator, TrackPoint};
use cgtc_planner::{plan_with, PlanContext, PlannerKind, Scenario, Status};
use cgtc_world::{closest_approach, World};
use nalgebra::Point2;
use serde::Serialize;

use crate::events::{Event, Trigger};
use crate::in_force::{first_difference, in_force_of, splice};
use crate::sense::Sensor;
use crate::traffic::Traffic;
use crate::SimError;

/// The most track samples a run records (every ship at every step): 2·10⁷, about 0.8 GB.
const MAX_SAMPLES: u64 = 20_000_000;

/// Below this yaw rate (rad/s, 0.006°/s) and sway speed (m/s), rudder amidships, the own ship is
/// in steady straight running: a new plan may start at once.
const STEADY_YAW_RADPS: f64 = 1e-4;
const STEADY_SWAY_MPS: f64 = 0.01;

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
    let nsteps = (max_time_s / settings.step_s).ceil() as usize;
    let tracks = scenario.ships.len() as u64 + 1;
    if (nsteps as u64).saturating_mul(tracks) > MAX_SAMPLES {
        return Err(SimError::TooLong {
            samples: (nsteps as u64).saturating_mul(tracks),
            steps: nsteps as u64,
            tracks,
            max: MAX_SAMPLES,
        });
    }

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

    let mut traffic = Traffic::new(&scenario.ships, &settings, domain_m);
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
    for k in 1..=nsteps {
        let t_next = k as f64 * step;
        // Advance the own ship under the orders in force, the other ships on their behaviours.
        let before = own;
        for _ in 0..substeps {
            own = sim.step(&own, Helm::Schedule(&in_force.orders));
        }
        own.t_s = t_next;
        if !(own.x_east_m.is_finite() && own.y_north_m.is_finite() && own.u_mps > 0.0) {
            return Err(SimError::Diverged { t_s: t_next });
        }
        let prev: Vec<Point2<f64>> = traffic.now().map(|s| s.position).collect();
        let own_v = (own_point(&own) - own_point(&before)) / step;
        traffic.advance(t, step, &own_point(&before), &own_v);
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
        if !settings.replan || t + 1e-9 < next_check {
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
                        .orders
                        .commands
                        .iter()
                        .all(|c| c.t_s <= t || c.t_s >= e || c.rudder_deg == 0.0)
                    && in_force.orders.command_rad(t) == 0.0) =>
            {
                e
            }
            _ => t,
        };
        let mut at_start = own;
        if start_t > t {
            let n = ((start_t - t) / sim.step_s()).ceil() as usize;
            let h = (start_t - t) / n as f64;
            let fine = sim.with_step(h)?;
            for _ in 0..n {
                at_start = fine.step(&at_start, Helm::Schedule(&in_force.orders));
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
                let reaction_s =
                    first_difference(&in_force.orders.commands, &new.orders.commands, start_t)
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
                    in_force.orders.commands.retain(|c| c.t_s < t);
                    in_force.orders.commands.push(RudderCommand {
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
