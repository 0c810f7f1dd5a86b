//! Independent lower bounds of a path's length: `cgtc_world::bounds`, with the turning radius of
//! a cell library's ship. A public module, not flattened into the crate root: the bounds judge
//! any planner's paths (`cgtc evaluate` uses them) and take no part in planning, so at the root
//! `lower_bound` or `dubins_to_point` would read as the planner's own steps.

use cgtc_cells::CellLibrary;
use cgtc_mmg::Vessel;

pub use cgtc_world::bounds::*;

use crate::error::PlanError;

/// The ship's tightest turning radius for the bound (m), at the library's largest |δ|
/// ([`cgtc_world::bounds::full_rudder_turn_radius_of`]), for the library's vessel.
pub fn full_rudder_turn_radius_m(library: &CellLibrary) -> Result<f64, PlanError> {
    full_rudder_turn_radius_of_library(&Vessel::load(library.vessel())?, library)
}

/// [`full_rudder_turn_radius_m`] for a vessel in hand (the library's own, not loaded by name).
pub fn full_rudder_turn_radius_of_library(
    vessel: &Vessel,
    library: &CellLibrary,
) -> Result<f64, PlanError> {
    let rudder_deg = library
        .rudder_min_deg()
        .abs()
        .max(library.rudder_max_deg().abs());
    Ok(full_rudder_turn_radius_of(vessel, rudder_deg)?)
}
