//! Integration tests of the planner: free water, the bundled scenarios, property tests, bad input.

mod bad_input;
mod free_water;

use cgtc_planner::{Destination, OwnShip, PlannerSettings, Scenario};

/// A scenario in free water from the origin.
pub fn free(heading_deg: f64, dest: (f64, f64)) -> Scenario {
    Scenario {
        name: "test".into(),
        description: String::new(),
        own_ship: OwnShip {
            vessel: "paper-usv".into(),
            x_east_m: 0.0,
            y_north_m: 0.0,
            heading_deg,
            speed_mps: None,
            domain_radius_m: None,
        },
        destination: Destination {
            x_east_m: dest.0,
            y_north_m: dest.1,
            arrival_tolerance_m: 300.0,
        },
        obstacles: vec![],
        ships: vec![],
        settings: PlannerSettings::default(),
    }
}

/// The embedded default library.
pub fn lib() -> cgtc_cells::CellLibrary {
    cgtc_cells::default_library().expect("library")
}
