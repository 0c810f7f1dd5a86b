//! Planning ships ([`Behaviour::Planner`]): every such ship runs cgtc itself in the loop.
//!
//! The model: the ship is the own ship's vessel sailed at this ship's speed — its service speed
//! set to the scenario's `speed_mps`, its propeller rate the self-propulsion point's there, its
//! cells built for that speed (the own library's settings, the radius scaled up with the speed
//! where the ship is faster, R·v/v₀, so that a cell still settles on its circle: rule 1 — the
//! paper's ship at 9 m/s breaks it at R = 600 m and keeps it at 875 m). Libraries are built
//! once per vessel and speed and kept for the process (the same bytes on every build). The ship
//! starts in steady straight running on its `course_deg`, plans for its destination with the
//! search planner against the own ship and every other ship (each seen as the own ship sees the
//! others: `settings.simulation.sensing`, its own error stream), and replans as the own ship
//! does. Once arrived it leaves the scene: no other ship sees it, its track ends.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use cgtc_cells::{BuildOptions, CellLibrary};
use cgtc_mmg::frame::deg_to_rad;
use cgtc_mmg::{Ship, ShipState, Simulator, Vessel};
use cgtc_planner::{PlanError, Scenario};
use cgtc_world::{Behaviour, MovingShip, OwnShip, WorldError};
use nalgebra::Vector2;

use crate::in_force::InForce;
use crate::nav::Navigator;
use crate::pilot::Pilot;
use crate::SimError;

/// Built libraries by the own library's fingerprint and the speed's bits.
type Libraries = Mutex<HashMap<(String, u64), Arc<CellLibrary>>>;

/// The libraries built for planning ships.
fn cache() -> &'static Libraries {
    static CACHE: OnceLock<Libraries> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The vessel and library of a planning ship at `speed_mps`: the own `vessel` at that speed,
/// cells built with `own`'s settings (the radius scaled up for a faster ship).
pub(crate) fn vessel_and_library(
    vessel: &Vessel,
    own: &Arc<CellLibrary>,
    speed_mps: f64,
) -> Result<(Vessel, Arc<CellLibrary>), SimError> {
    let mut v = vessel.clone();
    if (speed_mps - own.speed_mps()).abs() <= 1e-9 * own.speed_mps() {
        return Ok((v, own.clone()));
    }
    v.service_speed_mps = speed_mps;
    let key = (own.fingerprint().to_string(), speed_mps.to_bits());
    if let Some(l) = cache().lock().ok().and_then(|c| c.get(&key).cloned()) {
        return Ok((v, l));
    }
    let mut settings = own.settings().clone();
    settings.radius_m = settings
        .radius_m
        .max(settings.radius_m * speed_mps / own.speed_mps());
    let lib = Arc::new(CellLibrary::build(
        &v,
        &settings,
        BuildOptions::default().with_parallel(true),
    )?);
    if let Ok(mut c) = cache().lock() {
        c.insert(key, lib.clone());
    }
    Ok((v, lib))
}

/// The scenario a planning ship `j` plans in: itself as the own ship, its destination, the
/// obstacles and settings of `scenario`, and as its ships the own ship (domain `own_domain_m`)
/// then every other ship in order.
pub(crate) fn template_of(
    scenario: &Scenario,
    j: usize,
    own_domain_m: f64,
    own_speed_mps: f64,
) -> Option<Scenario> {
    let sh = &scenario.ships[j];
    let Behaviour::Planner { destination } = &sh.behaviour else {
        return None;
    };
    let mut s = scenario.clone();
    s.name = format!("{} / {}", scenario.name, ship_label(scenario, j));
    s.own_ship = OwnShip {
        vessel: scenario.own_ship.vessel.clone(),
        x_east_m: sh.x_east_m,
        y_north_m: sh.y_north_m,
        heading_deg: sh.course_deg,
        speed_mps: Some(sh.speed_mps),
        domain_radius_m: Some(sh.domain_radius_m),
    };
    s.destination = destination.clone();
    let o = &scenario.own_ship;
    let mut ships = vec![MovingShip {
        name: "own".into(),
        x_east_m: o.x_east_m,
        y_north_m: o.y_north_m,
        course_deg: o.heading_deg,
        speed_mps: own_speed_mps,
        domain_radius_m: own_domain_m,
        behaviour: Behaviour::Straight,
    }];
    for (k, other) in scenario.ships.iter().enumerate() {
        if k != j {
            let mut other = other.clone();
            other.behaviour = Behaviour::Straight;
            ships.push(other);
        }
    }
    s.ships = ships;
    Some(s)
}

/// Refuses a planning ship that cannot make way (a speed not above 0), by name.
pub(crate) fn check_planners(scenario: &Scenario) -> Result<(), SimError> {
    for (j, sh) in scenario.ships.iter().enumerate() {
        if matches!(sh.behaviour, Behaviour::Planner { .. }) && sh.speed_mps <= 0.0 {
            return Err(SimError::Plan(PlanError::World(WorldError::InvalidField {
                origin: scenario.name.clone(),
                field: format!("ships[{j}].speed_mps"),
                value: sh.speed_mps,
                requirement: "must be above 0 for a ship that plans for itself (behaviour Planner): it must make way".into(),
            })));
        }
    }
    Ok(())
}

/// A ship's name for reports: its name, or `ships[j]`.
pub(crate) fn ship_label(scenario: &Scenario, j: usize) -> String {
    match scenario.ships[j].name.as_str() {
        "" => format!("ships[{j}]"),
        n => n.to_string(),
    }
}

/// The pilot of planning ship `j` before its first plan; `seed` its sensing's.
pub(crate) fn pilot_of(
    scenario: &Scenario,
    j: usize,
    own: (&Vessel, &Arc<CellLibrary>, f64),
    step_s: f64,
    seed: u64,
) -> Result<Option<Pilot>, SimError> {
    let (own_vessel, own_library, own_domain_m) = own;
    let Some(template) = template_of(scenario, j, own_domain_m, own_library.speed_mps()) else {
        return Ok(None);
    };
    let sh = &scenario.ships[j];
    let bad = |message: String| {
        SimError::Plan(PlanError::World(WorldError::Infeasible {
            origin: scenario.name.clone(),
            message,
        }))
    };
    let (vessel, library) =
        vessel_and_library(own_vessel, own_library, sh.speed_mps).map_err(|e| {
            bad(format!(
                "ships[{j}] (behaviour Planner) at {} m/s: {e}",
                sh.speed_mps
            ))
        })?;
    let base = Simulator::governed(Ship::new(vessel.clone())?)?;
    let substeps = (step_s / base.step_s()).ceil().max(1.0) as usize;
    let sim = base.with_step(step_s / substeps as f64)?;
    let start = nalgebra::Point2::new(sh.x_east_m, sh.y_north_m);
    let state = sim.prepare(ShipState::straight(
        start.x,
        start.y,
        deg_to_rad(sh.course_deg),
        sh.speed_mps,
    ));
    let st = &scenario.settings;
    let current = st.current;
    let sums = template
        .ships
        .iter()
        .map(|o| o.domain_radius_m + sh.domain_radius_m)
        .collect();
    Ok(Some(Pilot {
        sim,
        substeps,
        state,
        carried: Vector2::zeros(),
        nav: Navigator::new(
            st.simulation.sensing.own_position_sigma_m,
            st.simulation.sensing.current_window_s,
            current
                .known
                .then_some([current.east_mps, current.north_mps]),
            seed,
            start,
        ),
        in_force: InForce::empty(),
        emergency: false,
        next_check: st.simulation.replan_period_s,
        library,
        speeds: None,
        governed: Vec::new(),
        limit_deg: vessel.steering.limit_deg,
        vessel: Some(vessel),
        template,
        sums,
        domain_m: sh.domain_radius_m,
        floors: Vec::new(),
        arrived: false,
        keepouts: Default::default(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the own ship's speed a planning ship sails the own library; faster, cells of a
    /// radius scaled by the speed (600 m × 9 / 6.1733 = 874.8 m for paper-usv at 9 m/s, where
    /// R = 600 m breaks rule 1); slower, the own radius.
    #[test]
    fn a_planning_ship_gets_cells_for_its_speed() {
        let own = Arc::new(cgtc_cells::default_library().expect("library"));
        let vessel = Vessel::bundled("paper-usv").expect("vessel");
        let (v, same) = vessel_and_library(&vessel, &own, own.speed_mps()).expect("same");
        assert!(Arc::ptr_eq(&same, &own));
        assert_eq!(v.service_speed_mps, vessel.service_speed_mps);
        let (v9, fast) = vessel_and_library(&vessel, &own, 9.0).expect("fast");
        assert_eq!(v9.service_speed_mps, 9.0);
        assert!((fast.settings().radius_m - 600.0 * 9.0 / own.speed_mps()).abs() < 1e-9);
        assert!((fast.speed_mps() - 9.0).abs() < 1e-6);
        let (_, slow) = vessel_and_library(&vessel, &own, 4.0).expect("slow");
        assert_eq!(slow.settings().radius_m, 600.0);
        // Built once: asked again, the same library.
        let (_, again) = vessel_and_library(&vessel, &own, 9.0).expect("fast");
        assert!(Arc::ptr_eq(&again, &fast));
    }
}
