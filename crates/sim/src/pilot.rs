//! A ship that plans for itself in the loop: its MMG model, its navigation, the plan in force,
//! when it plans again and how a new plan takes over. The own ship is one; every
//! [`cgtc_world::Behaviour::Planner`] ship is another ([`crate::agents`]).

use std::sync::Arc;
use std::time::Instant;

use cgtc_cells::{CellLibrary, SpeedLibrary};
use cgtc_mmg::frame::{rad_to_deg, wrap_360_deg};
use cgtc_mmg::{Helm, PropellerMode, RudderCommand, ShipState, Simulator, Vessel};
use cgtc_planner::{plan_search, plan_with, Plan, PlanContext, PlanError, PlannerKind, Scenario};
use cgtc_world::{Current, MovingShip, SimulationSettings};
use nalgebra::{Point2, Vector2};

use crate::events::{Event, Trigger};
use crate::in_force::{first_difference, in_force_of, splice, InForce};
use crate::nav::Navigator;
use crate::sense::Observation;
use crate::SimError;

/// Below this yaw rate (rad/s, 0.006°/s) and sway speed (m/s), rudder amidships, the ship is
/// in steady straight running: a new plan may start at once.
const STEADY_YAW_RADPS: f64 = 1e-4;
const STEADY_SWAY_MPS: f64 = 0.01;
/// Within this fraction of the engine order's speed the ship is steady at it (rule 1's speed
/// tolerance: a speed change ends there).
const STEADY_SPEED_RATIO: f64 = 1e-3;

/// A ship found within the domain sum at a replan is planned against a domain that keeps the
/// range from closing below this fraction of what it was when first found inside.
const GET_CLEAR_FRACTION: f64 = 0.9;

/// A ship that plans for itself.
pub(crate) struct Pilot {
    /// The model at the loop's step split into whole RK4 steps.
    pub(crate) sim: Simulator,
    pub(crate) substeps: usize,
    /// The state: the dynamics through the water, the position over ground.
    pub(crate) state: ShipState,
    /// Where the water has carried the ship since the start (m).
    pub(crate) carried: Vector2<f64>,
    pub(crate) nav: Navigator,
    pub(crate) in_force: InForce,
    pub(crate) emergency: bool,
    pub(crate) next_check: f64,
    pub(crate) library: Arc<CellLibrary>,
    /// The engine-order library, when its plans may change speed (the scenario's
    /// `settings.search.engine_orders`).
    pub(crate) speeds: Option<Arc<SpeedLibrary>>,
    /// The model with its governor at each engine order sailed so far (target m/s, model):
    /// `sim` is the service speed's.
    pub(crate) governed: Vec<(f64, Simulator)>,
    /// The vessel to plan with where it is not the scenario's own (`own_ship.vessel`).
    pub(crate) vessel: Option<Vessel>,
    /// The scenario it plans in: its own ship is this ship; its ships what it sees, in the
    /// order of its observations.
    pub(crate) template: Scenario,
    /// The domain sums with what it sees (m).
    pub(crate) sums: Vec<f64>,
    /// Its own domain radius (m).
    pub(crate) domain_m: f64,
    /// Per ship it sees, the least range its plans allow while the ship is within the domain
    /// sum (m; `None` outside it).
    pub(crate) floors: Vec<Option<f64>>,
    pub(crate) limit_deg: f64,
    /// Arrived (and, for a planning ship, out of the scene).
    pub(crate) arrived: bool,
    /// The template's obstacles and polygons for the emergency manoeuvre (read on first use).
    pub(crate) keepouts: std::cell::OnceCell<crate::evasive::KeepOuts>,
}

/// What one look for a reason to replan did.
pub(crate) struct Look {
    /// The event, if a replan was tried.
    pub(crate) event: Option<Event>,
    /// Its planning time (µs), if one was made.
    pub(crate) plan_us: Option<u128>,
    /// The scenario handed to the planner, if one was.
    pub(crate) asked: Option<Scenario>,
}

impl Pilot {
    /// Plans `template` with the search planner, for this pilot's vessel, starting at the
    /// engine order of steady speed `start_mps` (the service speed, or a slower order of its
    /// engine-order library).
    pub(crate) fn plan(
        &self,
        scenario: Scenario,
        origin: &str,
        start_mps: f64,
    ) -> Result<Plan, PlanError> {
        let speeds = self
            .speeds
            .as_ref()
            .filter(|_| scenario.settings.search.engine_orders);
        match (&self.vessel, speeds) {
            (None, None) => plan_with(PlannerKind::Search, scenario, self.library.clone(), origin),
            (vessel, speeds) => {
                let v = match vessel {
                    Some(v) => v.clone(),
                    None => Vessel::load(&scenario.own_ship.vessel)?,
                };
                let mut ctx = PlanContext::with_vessel(scenario, self.library.clone(), v, origin)?;
                if let Some(speeds) = speeds {
                    let order = speeds
                        .orders()
                        .iter()
                        .position(|o| o.speed_mps == start_mps)
                        .ok_or_else(|| {
                            PlanError::Unsupported(format!(
                                "a replan under way at {start_mps} m/s: no engine order of the library has that speed"
                            ))
                        })?;
                    ctx = ctx.with_speeds(speeds.clone())?.starting_at_order(order)?;
                }
                plan_search(&ctx)
            }
        }
    }

    /// The service speed of its plans (m/s).
    pub(crate) fn service_mps(&self) -> f64 {
        self.library.speed_mps()
    }

    /// The model whose governor holds the order in force at the state's time: `None` for
    /// `sim` (the service speed's), else its index in `governed` (made on first use).
    fn model(&mut self) -> Result<Option<usize>, SimError> {
        let target = self
            .in_force
            .speed_at(self.state.t_s)
            .unwrap_or(self.library.speed_mps());
        if target == self.library.speed_mps() {
            return Ok(None);
        }
        let k = match self.governed.iter().position(|(u, _)| *u == target) {
            Some(k) => k,
            None => {
                let ship = self.sim.ship().clone();
                let gov = ship.speed_governor(target).map_err(PlanError::from)?;
                let sim = Simulator::new(ship, self.sim.step_s(), PropellerMode::Governor(gov))
                    .map_err(PlanError::from)?;
                self.governed.push((target, sim));
                self.governed.len() - 1
            }
        };
        Ok(Some(k))
    }

    /// Where the ship is (m).
    pub(crate) fn point(&self) -> Point2<f64> {
        Point2::new(self.state.x_east_m, self.state.y_north_m)
    }

    /// Advances the ship by one loop step under the orders in force, in the current `c_mps`.
    pub(crate) fn advance(
        &mut self,
        t_next: f64,
        step: f64,
        c_mps: &Vector2<f64>,
        still: bool,
    ) -> Result<(), SimError> {
        for _ in 0..self.substeps {
            let sim = match self.model()? {
                None => &self.sim,
                Some(k) => &self.governed[k].1,
            };
            self.state = sim.step(&self.state, Helm::Schedule(&self.in_force.orders));
        }
        self.state.t_s = t_next;
        if !still {
            self.state.x_east_m += c_mps.x * step;
            self.state.y_north_m += c_mps.y * step;
            self.carried += c_mps * step;
        }
        if !(self.state.x_east_m.is_finite()
            && self.state.y_north_m.is_finite()
            && self.state.u_mps > 0.0)
        {
            return Err(SimError::Diverged { t_s: t_next });
        }
        Ok(())
    }

    /// Takes the position fix of `t_s`.
    pub(crate) fn fix(&mut self, t_s: f64) {
        let p = self.point();
        self.nav.fix(t_s, p, p - self.carried);
    }

    /// At a period's end: the reason to plan again, if any (in the order of [`Trigger`]'s
    /// documentation).
    fn trigger(
        &self,
        t: f64,
        obs: &[Observation],
        settings: &SimulationSettings,
        current: &Current,
    ) -> Option<Trigger> {
        let here = self.nav.position();
        let estimate = self.nav.current_mps();
        let in_force = &self.in_force;
        if self.emergency {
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
            o.seen.present
                && (o.seen.position - (p0 + v * o.t_s)).norm() > settings.prediction_error_m
        }) {
            Some(Trigger::PredictionOff)
        } else if in_force.margin_from(t, obs, &self.sums) < 0.0 {
            Some(Trigger::PlanUnsafe)
        } else {
            None
        }
    }

    /// Looks for a reason to plan again at `t` on the observations `obs`, and plans if there is
    /// one: the new plan starts where the cell being sailed ends, or now in steady straight
    /// running; when none is found the plan in force is kept while it stays safe, else the
    /// emergency manoeuvre of [`crate::evasive`]. `record`: hand back the scenario planned.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn look(
        &mut self,
        t: f64,
        obs: &[Observation],
        settings: &SimulationSettings,
        current: &Current,
        timing: bool,
        origin: &str,
        record: bool,
    ) -> Result<Look, SimError> {
        let mut look = Look {
            event: None,
            plan_us: None,
            asked: None,
        };
        let Some(trigger) = self.trigger(t, obs, settings, current) else {
            return Ok(look);
        };
        let own = self.state;
        let here = self.nav.position();
        let estimate = self.nav.current_mps();
        let in_force = &self.in_force;
        let cell_end = in_force
            .cell_ends
            .iter()
            .copied()
            .find(|&e| e > t + 1e-9)
            .filter(|_| !self.emergency);
        // With engine orders, steady at the order in force too (not within a speed change),
        // since a plan starts in an order's steady state; a one-speed ship as it always was.
        let order_mps = in_force.speed_at(t).unwrap_or(self.service_mps());
        let at_order = self.speeds.is_none()
            || (own.u_mps - order_mps).abs() <= STEADY_SPEED_RATIO * order_mps;
        let steady = own.r_radps.abs() < STEADY_YAW_RADPS
            && own.rudder_rad.abs() < 1e-9
            && own.v_mps.abs() < STEADY_SWAY_MPS
            && at_order;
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
        // The state at the start through the water; the position as the ship knows it,
        // carried on by the current it plans with.
        let mut at_start = own;
        if start_t > t {
            // On the governor of the engine order in force (the order does not change within
            // the cell being sailed: orders change at cell ends).
            let model = match self.model()? {
                None => &self.sim,
                Some(k) => &self.governed[k].1,
            };
            let n = ((start_t - t) / model.step_s()).ceil() as usize;
            let h = (start_t - t) / n as f64;
            let fine = model.with_step(h)?;
            for _ in 0..n {
                at_start = fine.step(&at_start, Helm::Schedule(&self.in_force.orders));
            }
        }
        let planned_current = if current.known {
            *current
        } else {
            Current::known(estimate[0], estimate[1])
        };
        let [pe, pn] = planned_current.planned_mps();
        let c_mps = Vector2::new(current.east_mps, current.north_mps);
        let start_at = if self.nav.exact() {
            let mut p = Point2::new(at_start.x_east_m, at_start.y_north_m);
            if !current.is_still() {
                p += c_mps * (start_t - t);
            }
            p
        } else {
            here + (Point2::new(at_start.x_east_m, at_start.y_north_m) - self.point())
                + Vector2::new(pe, pn) * (start_t - t)
        };
        let mut next = self.template.clone();
        next.settings.current = planned_current;
        next.own_ship.x_east_m = start_at.x;
        next.own_ship.y_north_m = start_at.y;
        next.own_ship.heading_deg = wrap_360_deg(rad_to_deg(at_start.heading_rad));
        // The ships it sees, where the prediction puts them at the start; those gone, left out.
        let mut ships = Vec::with_capacity(obs.len());
        let mut gone = 0;
        self.floors.resize(obs.len(), None);
        for (s, o) in next.ships.iter().zip(obs) {
            if !o.seen.present {
                gone += 1;
                continue;
            }
            let p = o.predict(start_t);
            let mut s = s.clone();
            s.x_east_m = p.x;
            s.y_north_m = p.y;
            s.course_deg = o.seen.course_deg;
            s.speed_mps = o.seen.speed_mps;
            s.behaviour = Default::default();
            // A ship already within the domain sum: planned against a domain shrunk so that the
            // range may not close below GET_CLEAR_FRACTION of what it was when first found
            // inside (the planners refuse a start inside a domain); the full domain again once
            // the range is at the domain sum.
            let range = (p - start_at).norm();
            let k = ships.len() + gone;
            let mut floor_m = None;
            if range < s.domain_radius_m + self.domain_m {
                // The least range allowed: set when the ship is first found inside, lowered only
                // where the range has closed below it (else the planners would refuse).
                let floor = match self.floors[k] {
                    Some(f) if f <= range => f,
                    _ => GET_CLEAR_FRACTION * range,
                };
                self.floors[k] = Some(floor);
                floor_m = Some(floor);
            } else {
                self.floors[k] = None;
            }
            ships.push((s, floor_m));
        }
        // The domain sums the plan keeps: a floor for a ship found inside, the full sum for the
        // rest. A floor below the ship's own domain (two ships closer than it, as planning
        // ships may start) cannot be met by shrinking the other's domain alone: the own domain
        // is shrunk for this plan to half the least floor and every other ship's grown by as
        // much, so that their sums stay what they are.
        let least_floor = ships
            .iter()
            .filter_map(|(_, f)| *f)
            .fold(f64::INFINITY, f64::min);
        let own_m = if least_floor - self.domain_m >= 1.0 {
            self.domain_m
        } else {
            (0.5 * least_floor).max(0.5).min(self.domain_m)
        };
        let grow = self.domain_m - own_m;
        if grow > 0.0 {
            next.own_ship.domain_radius_m = Some(own_m);
        }
        let ships: Vec<MovingShip> = ships
            .into_iter()
            .map(|(mut s, floor)| {
                s.domain_radius_m = match floor {
                    Some(f) if f - own_m >= 1.0 => f - own_m,
                    _ => s.domain_radius_m + grow,
                };
                s
            })
            .collect();
        next.ships = ships;
        if record {
            look.asked = Some(next.clone());
        }
        // The order the ship is steady at when the new plan starts.
        let start_mps = if start_t > t {
            self.in_force.speed_before(start_t)
        } else {
            self.in_force.speed_at(t)
        }
        .unwrap_or(self.service_mps());
        let t1 = Instant::now();
        let outcome = self.plan(next, origin, start_mps);
        let us = if timing { t1.elapsed().as_micros() } else { 0 };
        look.plan_us = Some(us);
        match outcome {
            Ok(p) if p.status == cgtc_planner::Status::Reached => {
                // The plan's ships are those present; its assumptions are kept per observation.
                let mut new = in_force_of(&p, start_t, obs, self.service_mps());
                new.current_mps = [pe, pn];
                let reaction_s = first_difference(
                    &self.in_force.orders.commands,
                    &new.orders.commands,
                    start_t,
                )
                .map(|tc| (tc - t).max(0.0));
                let old = std::mem::replace(&mut self.in_force, InForce::empty());
                self.in_force = splice(old, new, start_t);
                self.emergency = false;
                look.event = Some(Event::Replan {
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
                if !self.emergency && self.in_force.margin_from(t, obs, &self.sums) >= 0.0 {
                    look.event = Some(Event::ReplanFailedKept {
                        t_s: t,
                        trigger,
                        reason,
                        plan_us: us,
                    });
                } else {
                    // The emergency manoeuvre, chosen again at every look while it lasts
                    // (`crate::evasive`): the ship as it knows itself (its fix, its own
                    // motion), the ships as it sees them, the keep-outs, the water's set.
                    let k = self.model()?;
                    let model = match k {
                        None => &self.sim,
                        Some(k) => &self.governed[k].1,
                    };
                    let mut from = self.state;
                    from.x_east_m = here.x;
                    from.y_north_m = here.y;
                    let keepouts = self
                        .keepouts
                        .get_or_init(|| crate::evasive::KeepOuts::of(&self.template));
                    let e = crate::evasive::choose(
                        model,
                        &from,
                        t,
                        obs,
                        &self.sums,
                        keepouts,
                        Vector2::new(pe, pn),
                        self.limit_deg,
                    );
                    if !self.emergency {
                        look.event = Some(Event::Emergency {
                            t_s: t,
                            reason: format!(
                                "{reason}; the emergency manoeuvre: rudder {:+.1}° {}, its least margin on the prediction {:.0} m",
                                e.rudder_deg,
                                e.hold_s.map_or("held".to_string(), |h| format!("for {h:.0} s")),
                                e.margin_m
                            ),
                            plan_us: us,
                        });
                    }
                    self.emergency = true;
                    let f = &mut self.in_force;
                    f.orders.commands.retain(|c| c.t_s < t);
                    f.orders.commands.push(RudderCommand {
                        t_s: t,
                        rudder_deg: e.rudder_deg,
                    });
                    if let Some(h) = e.hold_s.filter(|&h| h > 0.0) {
                        f.orders.commands.push(RudderCommand {
                            t_s: t + h,
                            rudder_deg: 0.0,
                        });
                    }
                    f.cell_ends = vec![t];
                    f.track.retain(|p| p.t_s <= t);
                }
            }
        }
        Ok(look)
    }
}
