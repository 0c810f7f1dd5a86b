//! Plans a scenario built in code with a vessel and a cell library built in memory: no file is
//! read or written. The vessel is the bundled `paper-usv` with a larger rudder (a ship of the
//! user's own), its library is generated for it, and the plan comes back audited.
//!
//!     cargo run --release -p cgtc-planner --example plan_in_memory

use cgtc_cells::{BuildOptions, CellLibrary, CellSettings};
use cgtc_mmg::{Ship, Simulator, Vessel};
use cgtc_planner::{
    plan_search, Destination, MovingShip, Obstacle, OwnShip, PlanContext, PlannerSettings,
    Scenario, Status,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut vessel = Vessel::bundled("paper-usv")?;
    vessel.name = "my-usv".into();
    vessel.rudder.area_m2 *= 1.2;
    let step_s = Simulator::default_step_s(&Ship::new(vessel.clone())?);
    let library = CellLibrary::build(
        &vessel,
        &CellSettings::new(600.0, step_s),
        BuildOptions::default(),
    )?;
    let scenario = Scenario {
        name: "in memory".into(),
        description: "a rock ahead and a ship crossing from starboard".into(),
        origin: None,
        own_ship: OwnShip {
            vessel: vessel.name.clone(),
            x_east_m: 0.0,
            y_north_m: 0.0,
            heading_deg: 0.0,
            speed_mps: None,
            domain_radius_m: Some(600.0),
        },
        destination: Destination {
            x_east_m: 0.0,
            y_north_m: 12_000.0,
            arrival_tolerance_m: 300.0,
        },
        obstacles: vec![Obstacle {
            name: "rock".into(),
            x_east_m: 150.0,
            y_north_m: 3_000.0,
            radius_m: 300.0,
        }],
        polygons: Vec::new(),
        ships: vec![MovingShip {
            name: "crosser".into(),
            x_east_m: 4_860.0,
            y_north_m: 6_000.0,
            course_deg: 270.0,
            speed_mps: 5.0,
            domain_radius_m: 900.0,
            behaviour: Default::default(),
        }],
        settings: PlannerSettings::default(),
    };
    let planner = PlanContext::with_vessel(scenario, library, vessel, "in memory")?;
    let plan = plan_search(&planner)?;
    println!("{}: {:?} ({})", plan.scenario, plan.status, plan.reason);
    for (k, s) in plan.steps.iter().enumerate() {
        println!(
            "  step {k:2} at {:7.1} s: rudder {:+7.2}°, heading {:6.1}° → {:6.1}°",
            s.start_t_s, s.rudder_deg, s.start.heading_deg, s.end.heading_deg
        );
    }
    if let Some(a) = &plan.audit {
        println!(
            "  audit passed: {}, min margin {:?} m",
            a.passed, a.min_margin_m
        );
    }
    assert_eq!(plan.status, Status::Reached);
    Ok(())
}
