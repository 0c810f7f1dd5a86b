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
use nalgebra::{Point2, Vector2};
use serde::Serialize;

use crate::events::{Event, Trigger};
use crate::in_force::{first_difference, in_force_of, splice};
use crate::nav::Navigator;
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
    /// The least distance of the own ship's track from each static obstacle's circle (m,
    /// exact between the loop's steps).
    pub min_clearance_per_obstacle_m: Vec<f64>,
    /// The scenario's clearance (m).
    pub clearance_m: f64,
    /// The obstacles whose clearance the run did not keep.
    pub clearance_violations: Vec<usize>,
    /// The largest distance of the own ship from the plan in force at the same time over the
    /// run (m, at the loop's steps; the plan's track linear between its samples).
    pub max_off_plan_m: f64,
    /// The current the own ship sailed in (m/s, east and north).
    pub current_mps: [f64; 2],
    /// The last estimate of the current the loop planned with (m/s, east and north): the
    /// current itself where known.
    pub current_estimate_mps: [f64; 2],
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

    // The current on the own hull: the model sails through the water, the water moves.
    let current = scenario.settings.current;
    let c_mps = Vector2::new(current.east_mps, current.north_mps);
    let still = current.is_still();
    // Where the water has carried the own ship since the start (m): the dead reckoning
    // through the water is the position less this.
    let mut carried = Vector2::zeros();
    let mut nav = Navigator::new(
        settings.sensing.own_position_sigma_m,
        settings.sensing.current_window_s,
        current
            .known
            .then_some([current.east_mps, current.north_mps]),
        seed,
        start,
    );
    let obstacles: Vec<(Point2<f64>, f64)> = scenario
        .obstacles
        .iter()
        .map(|o| (Point2::new(o.x_east_m, o.y_north_m), o.radius_m))
        .collect();
    let clearance_m = scenario.settings.clearance_m;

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
        min_clearance_per_obstacle_m: obstacles
            .iter()
            .map(|(c, r)| (start - c).norm() - r)
            .collect(),
        clearance_m,
        clearance_violations: Vec::new(),
        max_off_plan_m: 0.0,
        current_mps: [current.east_mps, current.north_mps],
        current_estimate_mps: nav.current_mps(),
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
    in_force.current_mps = scenario.settings.current.planned_mps();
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
        if !still {
            own.x_east_m += c_mps.x * step;
            own.y_north_m += c_mps.y * step;
            carried += c_mps * step;
        }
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
        for (k, (c, r)) in obstacles.iter().enumerate() {
            let d = segment_distance(&own_point(&before), &own_point(&own), c) - r;
            run.min_clearance_per_obstacle_m[k] = run.min_clearance_per_obstacle_m[k].min(d);
        }
        if let Some(p) = in_force.planned_at(t_next) {
            run.max_off_plan_m = run.max_off_plan_m.max((p - own_point(&own)).norm());
        }
        run.own.push(sample(&own));
        t = t_next;
        nav.fix(t, own_point(&own), own_point(&own) - carried);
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
        let here = nav.position();
        let estimate = nav.current_mps();
        let trigger = if emergency {
            Some(Trigger::Emergency)
        } else if t >= in_force.end_t_s() {
            Some(Trigger::PlanEnded)
        } else if in_force
            .planned_at(t)
            .is_some_and(|p| (p - here).norm() > settings.off_plan_m)
        {
            Some(Trigger::OffPlan)
        } else if !current.known
            && (estimate[0] - in_force.current_mps[0]).hypot(estimate[1] - in_force.current_mps[1])
                > settings.current_error_mps
        {
            Some(Trigger::CurrentOff)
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
        // The state at the start through the water; the position as the own ship knows it,
        // carried on by the current it plans with.
        let mut at_start = own;
        if start_t > t {
            let n = ((start_t - t) / sim.step_s()).ceil() as usize;
            let h = (start_t - t) / n as f64;
            let fine = sim.with_step(h)?;
            for _ in 0..n {
                at_start = fine.step(&at_start, Helm::Schedule(&in_force.orders));
            }
        }
        let planned_current = if current.known {
            scenario.settings.current
        } else {
            cgtc_world::Current::known(estimate[0], estimate[1])
        };
        let [pe, pn] = planned_current.planned_mps();
        let start_at = if nav.exact() {
            let mut p = own_point(&at_start);
            if !still {
                p += c_mps * (start_t - t);
            }
            p
        } else {
            here + (own_point(&at_start) - own_point(&own)) + Vector2::new(pe, pn) * (start_t - t)
        };
        let mut next = scenario.clone();
        next.settings.current = planned_current;
        next.own_ship.x_east_m = start_at.x;
        next.own_ship.y_north_m = start_at.y;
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
                let mut new = in_force_of(&p, start_t, obs);
                new.current_mps = [pe, pn];
                run.current_estimate_mps = [pe, pn];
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
    run.clearance_violations = run
        .min_clearance_per_obstacle_m
        .iter()
        .enumerate()
        .filter(|(_, &d)| d < clearance_m)
        .map(|(k, _)| k)
        .collect();
    run.events = events;
    run.plan_times_us = plan_times_us;
    Ok(run)
}

/// The distance from `c` to the segment `a`–`b` (m).
fn segment_distance(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let f = if l2 > 0.0 {
        ((c - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * f - c).norm()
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
