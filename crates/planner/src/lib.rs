//! # cgtc-planner — CGTC motion planning with static and moving obstacles, audited
//!
//! The top library layer (the paper's Sections 4.3–4.5). A [`Scenario`] (RON) says where the
//! own ship starts, where it goes, which circles to keep out of and which ships move where; the
//! [`Planner`] chooses each step's heading in closed form, turns it into a rudder angle through
//! the relational functions of a `cgtc-cells` library and lays the matching cell; [`audit()`]
//! re-simulates the plan's whole rudder schedule as one continuous MMG run and measures it
//! against every obstacle and ship. A plan is returned as reached only when its audit passes;
//! otherwise the planner tries its alternatives (the other tangent side, larger virtual discs)
//! and, if none passes, returns a failure with the reason. Never a false "safe".
//!
//! Why it is built this way: the heading rules are the paper's, so a plan can be explained step
//! by step (each [`Step`] carries its [`StepReason`]); safety is not left to the rules, but
//! checked twice — per cell against the library track, and per plan against an independent
//! re-simulation that uses only the ship model and the scenario.
//!
//! Dependencies: `cgtc-mmg`, `cgtc-cells`, `cgtc-fit` (root finding), `nalgebra` (geometry),
//! `serde` + `ron` (scenarios), `serde_json` (plan.json, written here so that every front end
//! writes the same bytes), `thiserror`.
#![deny(missing_docs)]

mod attempt;
pub mod audit;
pub mod bounds;
pub mod colregs;
pub mod error;
pub mod geo;
mod geo_scenario;
pub mod geojson;
pub mod grid;
pub mod output;
pub mod plan;
pub mod planner;
pub mod scenario;
pub mod search;
pub mod sight;
pub mod world;

pub use attempt::Attempt;
pub use audit::audit;
pub use colregs::{ColregsSettings, EncounterKind, EncounterReport, Passed, Role, Violation};
pub use error::PlanError;
pub use geo::{GeoFrame, LatLon};
pub use geojson::plan_geojson;
pub use grid::{GridPlanner, GridUnit, GridUnits};
pub use output::{plan_json, plan_with, trajectory_csv, PlannerKind};
pub use plan::{AuditReport, Plan, Side, Status, Step, StepReason, Summary};
pub use planner::{start_margin_m, PlanOptions, Planner, SidePolicy, ALTERNATIVES};
pub use scenario::{
    Destination, HeadingRule, MovingShip, Obstacle, OwnShip, PlannerSettings, Relations, Scenario,
    DEFAULT_TURN_PENALTY_RATIO,
};
pub use search::{
    plan_search, SearchOutcome, SearchPhase, SearchPlanner, SearchSettings, SearchStats,
};
pub use world::World;

/// The bundled scenarios (`crates/planner/scenarios/`, linked from the top-level `scenarios/`),
/// embedded so that the CLI, the tests and the benchmarks use one
/// list and run from anywhere: (name, RON text).
pub const BUNDLED_SCENARIOS: &[(&str, &str)] = &[
    (
        "small-obstacle",
        include_str!("../scenarios/small-obstacle.ron"),
    ),
    (
        "large-obstacle",
        include_str!("../scenarios/large-obstacle.ron"),
    ),
    (
        "multi-obstacle",
        include_str!("../scenarios/multi-obstacle.ron"),
    ),
    ("situation-1", include_str!("../scenarios/situation-1.ron")),
    ("situation-2", include_str!("../scenarios/situation-2.ron")),
    ("situation-3", include_str!("../scenarios/situation-3.ron")),
    ("two-ships", include_str!("../scenarios/two-ships.ron")),
    ("three-ships", include_str!("../scenarios/three-ships.ron")),
];

/// A bundled scenario by name, parsed and validated.
pub fn bundled_scenario(name: &str) -> Result<Scenario, PlanError> {
    let (_, text) = BUNDLED_SCENARIOS
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| PlanError::Parse {
            origin: name.to_string(),
            message: format!(
                "no bundled scenario of that name; bundled: {}",
                BUNDLED_SCENARIOS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?;
    Scenario::from_ron(text, &format!("bundled scenario {name}"))
}

/// Loads the library a scenario names (or the embedded default) and plans.
pub fn plan_scenario(
    scenario: Scenario,
    library: Option<cgtc_cells::CellLibrary>,
    origin: &str,
) -> Result<Plan, PlanError> {
    let library = match library {
        Some(l) => l,
        None => match &scenario.settings.library {
            Some(path) => cgtc_cells::CellLibrary::load(std::path::Path::new(path))?,
            None => cgtc_cells::default_library()?,
        },
    };
    Planner::new(scenario, library, origin)?.plan()
}
