//! The loop: the own ship sails the rudder orders of the plan in force through the MMG model,
//! the other ships move on their behaviours (a planning ship by its own model and plans), the
//! sensors observe them, and at every `replan_period_s` each planning ship asks whether to plan
//! again ([`crate::pilot`]).

use std::sync::Arc;
use std::time::Instant;

use cgtc_cells::{CellLibrary, SpeedLibrary};
use cgtc_mmg::frame::{deg_to_rad, rad_to_deg, wrap_360_deg};
use cgtc_mmg::{Ship, ShipState, Simulator, TrackPoint, Vessel};
use cgtc_planner::{PlanContext, Scenario, Status};
use cgtc_world::{closest_approach, segment_point_distance, World};
use nalgebra::{Point2, Vector2};
use serde::Serialize;

use crate::agents::{pilot_of, ship_label};
use crate::events::Event;
use crate::in_force::in_force_of;
use crate::nav::Navigator;
use crate::pilot::Pilot;
use crate::sense::Sensor;
use crate::traffic::{ShipNow, Traffic};
use crate::SimError;

/// The most track samples a run records (every ship at every step): 2·10⁷, about 0.8 GB.
const MAX_SAMPLES: u64 = 20_000_000;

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
    /// The least distance of the own ship's track from each polygon keep-out (m, exact between
    /// the loop's steps; negative where it entered one).
    pub min_clearance_per_polygon_m: Vec<f64>,
    /// The polygons whose clearance the run did not keep (or that it entered).
    pub polygon_clearance_violations: Vec<usize>,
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
    /// The own ship's plans in force, in time order: the first, then one from each replan or
    /// emergency that replaced the one before (for the replay).
    pub plans: Vec<PlanInForce>,
    /// Every planning time (µs), the first plan's included.
    pub plan_times_us: Vec<u128>,
    /// The own ship's domain radius (m) and speed (m/s) the plans were made with.
    pub own_domain_m: f64,
    /// The own ship's speed (m/s).
    pub own_speed_mps: f64,
    /// Every planning ship ([`cgtc_world::Behaviour::Planner`]), in the order of the ships.
    pub planners: Vec<PlannerShip>,
}

/// A plan of the own ship in force from a time on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanInForce {
    /// When it took over (s): the start, or the replan's or emergency's trigger.
    pub from_t_s: f64,
    /// Its planned track from then on (absolute times; empty for an emergency, which sails
    /// no plan); rudder 0 in every sample.
    pub track: Vec<TrackPoint>,
    /// The ends of its cells from then on (absolute s).
    pub cell_ends_t_s: Vec<f64>,
    /// Its engine orders from then on — (absolute time from which each holds (s), the
    /// governor's target speed (m/s)), the first at `from_t_s` — where some order is not the
    /// service speed; empty (and not written) for a plan at the service speed throughout.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub speed_orders: Vec<(f64, f64)>,
}

impl PlanInForce {
    fn of(in_force: &crate::in_force::InForce, from_t_s: f64, service_mps: f64) -> PlanInForce {
        let mut speed_orders: Vec<(f64, f64)> = in_force
            .speed_at(from_t_s)
            .map(|u| (from_t_s, u))
            .into_iter()
            .chain(
                in_force
                    .speeds
                    .iter()
                    .copied()
                    .filter(|&(t, _)| t > from_t_s),
            )
            .collect();
        if speed_orders.iter().all(|&(_, u)| u == service_mps) {
            speed_orders.clear();
        }
        PlanInForce {
            speed_orders,
            from_t_s,
            track: in_force
                .track
                .iter()
                .filter(|p| p.t_s >= from_t_s)
                .copied()
                .collect(),
            cell_ends_t_s: in_force
                .cell_ends
                .iter()
                .copied()
                .filter(|&e| e > from_t_s)
                .collect(),
        }
    }
}

/// How a planning ship fared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannerShip {
    /// Its index among the scenario's ships.
    pub ship: usize,
    /// Its name (`ships[j]` where it has none).
    pub name: String,
    /// Arrived within its destination's tolerance.
    pub reached: bool,
    /// When it arrived, or the run ended (s).
    pub end_t_s: f64,
    /// The least distance to the own ship and to every other ship, in the order own, ships[0],
    /// ships[1], … (m; `None` for itself and for a pair never in the scene together).
    pub min_distance_m: Vec<Option<f64>>,
    /// The domain sums with them (m).
    pub domain_sum_m: Vec<f64>,
    /// Whom it came within the domain sum of (`own` or a ship's name).
    pub domain_violations: Vec<String>,
    /// Of those, whom it was already within the domain sum of at the start (ships placed
    /// against the own ship alone, as the suite's are, may start so close to each other): an
    /// entry no plan of either could avoid at the start, though the least distance may come
    /// after it, once the pair has opened and closed again.
    pub started_within: Vec<String>,
    /// Its events.
    pub events: Vec<Event>,
    /// Its planning times (µs; 0 with timing off), the first plan's included.
    pub plan_times_us: Vec<u128>,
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
    simulate_inner(scenario, library, seed, timing, origin, None)
}

/// [`simulate`], also returning every scenario the loop handed the own ship's planner when it
/// replanned (the own ship where the new plan starts, the ships where the prediction puts them
/// then), in order: what a benchmark of one replan plans.
pub fn simulate_recording(
    scenario: &Scenario,
    library: Option<CellLibrary>,
    seed: u64,
    origin: &str,
) -> Result<(Run, Vec<Scenario>), SimError> {
    let mut replans = Vec::new();
    let run = simulate_inner(scenario, library, seed, false, origin, Some(&mut replans))?;
    Ok((run, replans))
}

/// A ship as another sees it from its state over the last step: where it is, its course and
/// speed over ground (its heading and `speed_mps` before it has moved).
fn seen_of(
    before: &Point2<f64>,
    s: &ShipState,
    step_s: f64,
    speed_mps: f64,
    present: bool,
) -> ShipNow {
    let now = Point2::new(s.x_east_m, s.y_north_m);
    let d = now - before;
    let (course_deg, speed) = if d.norm_squared() > 0.0 {
        (wrap_360_deg(rad_to_deg(d.x.atan2(d.y))), d.norm() / step_s)
    } else {
        (wrap_360_deg(rad_to_deg(s.heading_rad)), speed_mps)
    };
    ShipNow {
        position: now,
        course_deg,
        speed_mps: speed,
        present,
    }
}

fn simulate_inner(
    scenario: &Scenario,
    library: Option<CellLibrary>,
    seed: u64,
    timing: bool,
    origin: &str,
    mut record: Option<&mut Vec<Scenario>>,
) -> Result<Run, SimError> {
    let library: Arc<CellLibrary> = Arc::new(match library {
        Some(l) => l,
        None => match &scenario.settings.library {
            Some(path) => CellLibrary::load(std::path::Path::new(path))?,
            None => cgtc_cells::default_library()?,
        },
    });
    let ctx = PlanContext::new(scenario.clone(), library.clone(), origin)?;
    // Engine orders: the embedded engine-order library for the embedded library (a library
    // of the scenario's own has none the loop could know).
    let speeds: Option<Arc<SpeedLibrary>> = if scenario.settings.search.engine_orders {
        Some(cgtc_planner::embedded_speeds_for(&library)?)
    } else {
        None
    };
    crate::agents::check_planners(scenario)?;
    let settings = scenario.settings.simulation.clone();
    let vessel: Vessel = ctx.vessel().clone();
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
    // The longest run: three times the straight run at the service speed plus 30 minutes,
    // for the own ship and every planning ship.
    let longest = |from: Point2<f64>, to: &cgtc_world::Destination, v: f64| {
        3.0 * (Point2::new(to.x_east_m, to.y_north_m) - from).norm() / v + 1800.0
    };
    let mut max_time_s = longest(start, &scenario.destination, speed_mps);
    for sh in &scenario.ships {
        if let cgtc_world::Behaviour::Planner { destination } = &sh.behaviour {
            if sh.speed_mps > 0.0 {
                max_time_s = max_time_s.max(longest(
                    Point2::new(sh.x_east_m, sh.y_north_m),
                    destination,
                    sh.speed_mps,
                ));
            }
        }
    }
    let max_time_s = settings.max_time_s.unwrap_or(max_time_s);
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

    // The current on every hull the loop sails: the models sail through the water, the water
    // moves.
    let current = scenario.settings.current;
    let c_mps = Vector2::new(current.east_mps, current.north_mps);
    let still = current.is_still();
    let obstacles: Vec<(Point2<f64>, f64)> = scenario
        .obstacles
        .iter()
        .map(|o| (Point2::new(o.x_east_m, o.y_north_m), o.radius_m))
        .collect();
    let clearance_m = scenario.settings.clearance_m;
    let rings: Vec<_> = scenario
        .polygons
        .iter()
        .map(cgtc_world::Polygon::rings)
        .collect();
    let land = cgtc_world::land::Land::new(&rings, 1000.0);

    // The own ship's model, its RK4 step a whole fraction of the loop's step.
    let base = Simulator::governed(Ship::new(vessel.clone())?)?;
    let substeps = (settings.step_s / base.step_s()).ceil().max(1.0) as usize;
    let sim = base.with_step(settings.step_s / substeps as f64)?;
    let own_state = sim.prepare(ShipState::straight(
        start.x,
        start.y,
        deg_to_rad(scenario.own_ship.heading_deg),
        speed_mps,
    ));
    let mut own = Pilot {
        sim,
        substeps,
        state: own_state,
        carried: Vector2::zeros(),
        nav: Navigator::new(
            settings.sensing.own_position_sigma_m,
            settings.sensing.current_window_s,
            current
                .known
                .then_some([current.east_mps, current.north_mps]),
            seed,
            start,
        ),
        in_force: crate::in_force::InForce::empty(),
        emergency: false,
        next_check: settings.replan_period_s,
        library: library.clone(),
        speeds: speeds.clone(),
        governed: Vec::new(),
        vessel: None,
        template: scenario.clone(),
        sums: sums.clone(),
        domain_m,
        limit_deg: vessel.steering.limit_deg,
        floors: Vec::new(),
        arrived: false,
        keepouts: Default::default(),
    };

    let mut traffic = Traffic::new(&scenario.ships, &settings, domain_m);
    let mut sensor = Sensor::new(&settings.sensing, seed, &traffic);
    let mut events = Vec::new();
    let mut plan_times_us = Vec::new();

    // The first plan, from the scenario as given.
    let t0 = Instant::now();
    let first = own.plan(scenario.clone(), origin, speed_mps)?;
    let us = if timing { t0.elapsed().as_micros() } else { 0 };
    plan_times_us.push(us);
    let names: Vec<String> = scenario.ships.iter().map(|s| s.name.clone()).collect();
    let mut run = Run {
        scenario: scenario.name.clone(),
        reached: false,
        reason: String::new(),
        end_t_s: 0.0,
        own: vec![sample(&own.state)],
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
            .map(|s| (s.position - own.point()).norm())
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
        min_clearance_per_polygon_m: (0..land.len())
            .map(|k| land.polyline_margin(k, &[start], &[]))
            .collect(),
        polygon_clearance_violations: Vec::new(),
        max_off_plan_m: 0.0,
        current_mps: [current.east_mps, current.north_mps],
        current_estimate_mps: own.nav.current_mps(),
        events: Vec::new(),
        plans: Vec::new(),
        plan_times_us: Vec::new(),
        own_domain_m: domain_m,
        own_speed_mps: speed_mps,
        planners: Vec::new(),
    };
    if first.checking_helm_gain_s.is_some() {
        return Err(SimError::CheckingHelm);
    }
    if first.status != Status::Reached {
        run.reason = format!("no plan at the start: {}", first.reason);
        run.plan_times_us = plan_times_us;
        return Ok(run);
    }
    own.in_force = in_force_of(&first, 0.0, sensor.latest(), speed_mps);
    own.in_force.current_mps = scenario.settings.current.planned_mps();
    run.plans
        .push(PlanInForce::of(&own.in_force, 0.0, speed_mps));

    // The planning ships, each with its first plan (a ship with none sails straight and tries
    // again every period).
    let mut agents: Vec<(usize, Pilot, Sensor)> = Vec::new();
    let own_seen = |p: &Pilot, before: &Point2<f64>, step: f64| {
        seen_of(before, &p.state, step, speed_mps, !p.arrived)
    };
    for j in 0..scenario.ships.len() {
        let agent_seed = seed ^ (j as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let Some(mut pilot) = pilot_of(
            scenario,
            j,
            (&vessel, &library, domain_m),
            settings.step_s,
            agent_seed,
        )?
        else {
            continue;
        };
        let view: Vec<ShipNow> = std::iter::once(own_seen(&own, &start, settings.step_s))
            .chain(
                traffic
                    .now()
                    .enumerate()
                    .filter(|(k, _)| *k != j)
                    .map(|(_, s)| s.clone()),
            )
            .collect();
        let agent_sensor = Sensor::of(&settings.sensing, agent_seed, view.iter());
        let t1 = Instant::now();
        let plan = pilot.plan(pilot.template.clone(), origin, pilot.service_mps());
        let us = if timing { t1.elapsed().as_micros() } else { 0 };
        let mut outcome = PlannerShip {
            ship: j,
            name: ship_label(scenario, j),
            reached: false,
            end_t_s: 0.0,
            min_distance_m: (0..=scenario.ships.len()).map(|_| None).collect(),
            domain_sum_m: std::iter::once(domain_m)
                .chain(scenario.ships.iter().map(|s| s.domain_radius_m))
                .map(|d| d + scenario.ships[j].domain_radius_m)
                .collect(),
            domain_violations: Vec::new(),
            started_within: Vec::new(),
            events: Vec::new(),
            plan_times_us: vec![us],
        };
        match plan {
            Ok(p) if p.status == Status::Reached => {
                pilot.in_force = in_force_of(&p, 0.0, agent_sensor.latest(), pilot.service_mps());
                pilot.in_force.current_mps = scenario.settings.current.planned_mps();
            }
            other => outcome.events.push(Event::ReplanFailedKept {
                t_s: 0.0,
                trigger: crate::Trigger::PlanEnded,
                reason: match other {
                    Ok(p) => format!("no first plan: {}", p.reason),
                    Err(e) => format!("no first plan: {e}"),
                },
                plan_us: us,
            }),
        }
        run.planners.push(outcome);
        agents.push((j, pilot, agent_sensor));
    }
    // Every vessel's position at the step's start: the own ship, then the ships.
    let mut t = 0.0f64;
    let step = settings.step_s;
    for k in 1..=nsteps {
        let t_next = k as f64 * step;
        // Advance the own ship and every planning ship under their orders, the other ships on
        // their behaviours.
        let before = own.state;
        // Who is in the scene this step: the own ship and every ship but a planning ship that
        // has arrived.
        let own_moving = !own.arrived;
        let present: Vec<bool> = (0..scenario.ships.len())
            .map(|j| !agents.iter().any(|(a, p, _)| *a == j && p.arrived))
            .collect();
        if !own.arrived {
            own.advance(t_next, step, &c_mps, still)?;
        }
        let prev: Vec<Point2<f64>> = traffic.now().map(|s| s.position).collect();
        let mut agents_before = Vec::with_capacity(agents.len());
        for (_, a, _) in agents.iter_mut() {
            agents_before.push(a.point());
            if !a.arrived {
                a.advance(t_next, step, &c_mps, still)?;
            }
        }
        let own_v = (own.point() - point_of(&before)) / step;
        traffic.advance(t, step, &point_of(&before), &own_v);
        for ((j, a, _), b) in agents.iter().zip(&agents_before) {
            let sh = &scenario.ships[*j];
            traffic.set(*j, seen_of(b, &a.state, step, sh.speed_mps, !a.arrived));
        }
        // The own ship's least distances, exact for the straight motion of both within the step.
        for (j, s) in traffic.now().enumerate() {
            if !present[j] {
                continue;
            }
            let vb = (s.position - prev[j]) / step;
            if own_moving {
                let (d, t_d) = closest_approach(
                    &point_of(&before),
                    &own.point(),
                    t,
                    t_next,
                    &(prev[j] - vb * t),
                    &vb,
                );
                if d < run.min_distance_per_ship_m[j] {
                    run.min_distance_per_ship_m[j] = d;
                    run.min_distance_t_s[j] = t_d;
                }
            }
            // A planning ship's heading and rudder from its model; a kinematic ship heads on
            // its course, rudder amidships.
            let (heading_deg, rudder_deg) = match agents.iter().find(|(a, _, _)| *a == j) {
                Some((_, p, _)) => (
                    wrap_360_deg(rad_to_deg(p.state.heading_rad)),
                    rad_to_deg(p.state.rudder_rad),
                ),
                None => (s.course_deg, 0.0),
            };
            run.ships[j].push(TrackPoint::new(
                t_next,
                s.position.x,
                s.position.y,
                heading_deg,
                rudder_deg,
            ));
        }
        // The planning ships' least distances to the own ship and to every other ship.
        for (i, (j, _, _)) in agents.iter().enumerate() {
            if !present[*j] {
                continue;
            }
            let me = (agents_before[i], traffic.ship(*j).position);
            let mut others: Vec<(usize, Point2<f64>, Point2<f64>, bool)> =
                vec![(0, point_of(&before), own.point(), own_moving)];
            for (k, s) in traffic.now().enumerate() {
                if k != *j {
                    others.push((k + 1, prev[k], s.position, present[k]));
                }
            }
            let outcome = &mut run.planners[i];
            for (slot, b0, b1, in_scene) in others {
                if !in_scene {
                    continue;
                }
                let vb = (b1 - b0) / step;
                let (d, _) = closest_approach(&me.0, &me.1, t, t_next, &(b0 - vb * t), &vb);
                let m = outcome.min_distance_m[slot].map_or(d, |m: f64| m.min(d));
                outcome.min_distance_m[slot] = Some(m);
            }
        }
        if !own.arrived {
            for (k, (c, r)) in obstacles.iter().enumerate() {
                let d = segment_point_distance(&point_of(&before), &own.point(), c).0 - r;
                run.min_clearance_per_obstacle_m[k] = run.min_clearance_per_obstacle_m[k].min(d);
            }
            if let Some(p) = own.in_force.planned_at(t_next) {
                run.max_off_plan_m = run.max_off_plan_m.max((p - own.point()).norm());
            }
            run.own.push(sample(&own.state));
        }
        t = t_next;
        if !own.arrived {
            own.fix(t);
            if (own.point() - dest).norm() <= tolerance_m {
                run.reached = true;
                run.reason = format!("arrived at {t:.0} s");
                run.end_t_s = t;
                own.arrived = true;
            }
        }
        for (i, (_, a, _)) in agents.iter_mut().enumerate() {
            if a.arrived {
                continue;
            }
            a.fix(t);
            let d = &a.template.destination;
            if (a.point() - Point2::new(d.x_east_m, d.y_north_m)).norm() <= d.arrival_tolerance_m {
                a.arrived = true;
                run.planners[i].reached = true;
                run.planners[i].end_t_s = t;
            }
        }
        if own.arrived && agents.iter().all(|(_, a, _)| a.arrived) {
            break;
        }
        // Sensing and, every period, the replans: the own ship's, then each planning ship's.
        if !own.arrived {
            sensor.observe(t, &traffic);
            if settings.replan && t + 1e-9 >= own.next_check {
                own.next_check += settings.replan_period_s;
                let obs = sensor.latest().to_vec();
                let look = own.look(
                    t,
                    &obs,
                    &settings,
                    &current,
                    timing,
                    origin,
                    record.is_some(),
                )?;
                if let (Some(r), Some(s)) = (record.as_deref_mut(), look.asked) {
                    r.push(s);
                }
                if let Some(us) = look.plan_us {
                    plan_times_us.push(us);
                }
                if let Some(e) = look.event {
                    if matches!(e, Event::Replan { .. }) {
                        run.current_estimate_mps = own.in_force.current_mps;
                    }
                    if matches!(e, Event::Replan { .. } | Event::Emergency { .. }) {
                        let mut p = PlanInForce::of(&own.in_force, t, speed_mps);
                        if matches!(e, Event::Emergency { .. }) {
                            p.track.clear();
                            p.cell_ends_t_s.clear();
                        }
                        run.plans.push(p);
                    }
                    events.push(e);
                }
            }
        }
        let own_now = own_seen(&own, &point_of(&before), step);
        for (i, (j, a, s)) in agents.iter_mut().enumerate() {
            if a.arrived {
                continue;
            }
            let view: Vec<ShipNow> = std::iter::once(own_now.clone())
                .chain(
                    traffic
                        .now()
                        .enumerate()
                        .filter(|(k, _)| k != j)
                        .map(|(_, s)| s.clone()),
                )
                .collect();
            s.observe_ships(t, view.iter());
            if settings.replan && t + 1e-9 >= a.next_check {
                a.next_check += settings.replan_period_s;
                let obs = s.latest().to_vec();
                let look = a.look(t, &obs, &settings, &current, timing, origin, false)?;
                if let Some(us) = look.plan_us {
                    run.planners[i].plan_times_us.push(us);
                }
                if let Some(e) = look.event {
                    run.planners[i].events.push(e);
                }
            }
        }
    }
    if !run.reached {
        run.end_t_s = t;
        run.reason = format!("not arrived within {max_time_s:.0} s");
    }
    for (i, (j, _, _)) in agents.iter().enumerate() {
        let o = &mut run.planners[i];
        if !o.reached {
            o.end_t_s = t;
        }
        let label = |slot: usize| {
            if slot == 0 {
                "own".to_string()
            } else {
                ship_label(scenario, slot - 1)
            }
        };
        let entered: Vec<usize> = o
            .min_distance_m
            .iter()
            .zip(&o.domain_sum_m)
            .enumerate()
            .filter(|(slot, (d, s))| *slot != j + 1 && d.is_some_and(|d| d < **s))
            .map(|(slot, _)| slot)
            .collect();
        // Where each vessel was at the start: the own ship, then the ships.
        let at_start = |slot: usize| -> Point2<f64> {
            if slot == 0 {
                start
            } else {
                let sh = &scenario.ships[slot - 1];
                Point2::new(sh.x_east_m, sh.y_north_m)
            }
        };
        o.started_within = entered
            .iter()
            .filter(|&&slot| (at_start(slot) - at_start(j + 1)).norm() < o.domain_sum_m[slot])
            .map(|&slot| label(slot))
            .collect();
        o.domain_violations = entered.into_iter().map(label).collect();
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
    // Each polygon's least distance over the executed track, exact between the loop's steps
    // (negative where it entered one).
    let executed: Vec<Point2<f64>> = run.own.iter().map(TrackPoint::point).collect();
    run.min_clearance_per_polygon_m = (0..land.len())
        .map(|k| land.polyline_margin(k, &executed, &[]))
        .collect();
    run.polygon_clearance_violations = run
        .min_clearance_per_polygon_m
        .iter()
        .enumerate()
        .filter(|(_, &d)| d < clearance_m || d <= 0.0)
        .map(|(k, _)| k)
        .collect();
    run.events = events;
    run.plan_times_us = plan_times_us;
    Ok(run)
}

fn point_of(s: &ShipState) -> Point2<f64> {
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
