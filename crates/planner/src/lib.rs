//! # cgtc-planner — CGTC motion planning with static and moving obstacles, audited
//!
//! The planning layer (the paper's Sections 4.3–4.5 and beyond). A [`PlanContext`] binds a
//! scenario (`cgtc-world`'s [`Scenario`]) to a vessel and a cell library (`cgtc-cells`), checked
//! on construction; the planning methods stand behind one trait, [`Planner`]:
//!
//! - [`SearchPlanner`] (`search/`, the default everywhere: [`plan_scenario`], `cgtc plan`, the
//!   Python `cgtc.plan`): a best-first search over cell-end states in space and time, with the
//!   collision regulations (`cgtc-colregs`) as costs and safety as a hard constraint;
//! - [`StepRulePlanner`] (`step_rule/`): the paper's step rule, a heading in closed form at
//!   every step (what the experiments reproduce);
//! - [`GridPlanner`] (`grid/`): the grid-based trajectory-unit baseline.
//!
//! [`audit()`] re-simulates a plan's whole rudder schedule as one continuous MMG run and measures
//! it against every obstacle and ship. A plan is returned as reached only when its audit passes;
//! otherwise the method tries its alternatives and, if none passes, returns a failure with the
//! reason. Never a false "safe".
//!
//! Why it is built this way: the heading rules are the paper's, so a plan can be explained step
//! by step (each [`Step`] carries its [`StepReason`]); safety is not left to the rules, but
//! checked twice — per cell against the library track, and per plan against an independent
//! re-simulation that uses only the ship model and the scenario.
//!
//! The crate's API is what this page lists: the modules are private and their public items
//! re-exported here, except the output formats a front end writes ([`geojson`], [`replay`]) and three toolkits a user reaches into, each a public module whose doc
//! says why: [`colregs`] (`cgtc-colregs`, the rules' classifier and judge), [`bounds`]
//! (independent lower bounds of a path's length) and [`audit`](mod@audit) (the re-simulation and
//! its tolerances). The scenario types are `cgtc-world`'s, re-exported here so that a planner's
//! user needs one import. A failed plan says why as a [`FailureReason`] ([`Plan::failure`]); its
//! text is the plan's `reason`.
//!
//! Dependencies: `cgtc-mmg`, `cgtc-cells`, `cgtc-fit` (root finding), `cgtc-world` (scenarios,
//! exact checks, bounds), `cgtc-colregs` (the judge), `nalgebra` (geometry), `serde` + `ron`,
//! `serde_json` (plan.json, written here so that every front end writes the same bytes),
//! `cgtc-plot` (dependency-free: the page of [`replay`], `replay.html`).
#![deny(missing_docs)]

mod attempt;
pub mod audit;
pub mod bounds;
mod context;
mod error;
mod failure;
pub mod geojson;
mod grid;
mod method;
mod output;
mod plan;
pub mod replay;
mod search;
mod stats;
mod step_rule;
mod unavoidable;

pub use attempt::Attempt;
pub use audit::audit;
pub use cgtc_colregs as colregs;
pub use cgtc_colregs::{EncounterKind, EncounterReport, Passed, Role, Violation};
pub use cgtc_world::{
    Circle, ColregsSettings, Destination, Disc, Ellipsoid, GeoError, GeoFrame, HeadingRule, LatLon,
    Margins, MovingShip, Obstacle, OwnShip, PlannerSettings, Relations, Scenario, SearchSettings,
    Target, TrackPoint, World, WorldError, DEFAULT_TURN_PENALTY_RATIO,
    SAMPLE_ALONG_TRACK_ALLOWANCE_M,
};
pub use context::{start_margin_m, PlanContext, TANGENT_MARGIN_RATIO};
pub use error::PlanError;
pub use failure::FailureReason;
pub use geojson::plan_geojson;
pub use grid::{GridPlanner, GridUnit, GridUnits};
pub use method::{Planner, PlannerKind};
pub use output::{
    embedded_speeds_for, encounters_json, plan_in, plan_json, plan_with, trajectory_csv,
};
pub use plan::{AuditReport, Plan, Side, Status, Step, StepReason, Summary, NEGLIGIBLE_RUDDER_DEG};
pub use search::{plan_search, SearchPlanner};
pub use stats::{SearchOutcome, SearchPhase, SearchStats};
pub use step_rule::{
    LookAheadRule, PlanOptions, RuleMemory, SidePolicy, StepInput, StepRule, StepRulePlanner,
    TangentRule, ALTERNATIVES,
};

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
        .ok_or_else(|| PlanError::UnknownScenario {
            name: name.to_string(),
            known: BUNDLED_SCENARIOS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    Ok(Scenario::from_ron(
        text,
        &format!("bundled scenario {name}"),
    )?)
}

/// Loads the library a scenario names (or the embedded default) and plans with the default
/// method, the search ([`plan_with`] with [`PlannerKind::Search`]: what `cgtc plan` and the
/// Python `cgtc.plan` do, the same plan for the same scenario): the main entry point. The plan comes back audited; it is
/// [`Status::Reached`] only when the independent re-simulation passed, and otherwise says why
/// ([`Plan::failure`]).
///
/// A scenario built in code, with the bundled vessel `paper-usv` and the embedded default
/// library (`library: None`):
///
/// ```
/// use cgtc_planner::{plan_scenario, Destination, Obstacle, OwnShip, PlannerSettings, Scenario, Status};
///
/// let scenario = Scenario {
///     name: "a rock ahead".into(),
///     description: String::new(),
///     origin: None,
///     own_ship: OwnShip {
///         vessel: "paper-usv".into(),
///         x_east_m: 0.0,
///         y_north_m: 0.0,
///         heading_deg: 0.0,
///         speed_mps: None,
///         domain_radius_m: None,
///     },
///     destination: Destination { x_east_m: 0.0, y_north_m: 8_000.0, arrival_tolerance_m: 300.0 },
///     obstacles: vec![Obstacle {
///         name: "rock".into(),
///         x_east_m: 100.0,
///         y_north_m: 3_000.0,
///         radius_m: 300.0,
///     }],
///     polygons: Vec::new(),
///     ships: Vec::new(),
///     settings: PlannerSettings::default(),
/// };
/// let plan = plan_scenario(scenario, None, "in code")?;
/// assert_eq!(plan.status, Status::Reached, "{}", plan.reason);
/// assert!(plan.failure().is_none());
/// // Reached means audited: one continuous MMG re-simulation kept clear of the rock.
/// let audit = plan.audit.as_ref().expect("a reached plan is audited");
/// assert!(audit.passed);
/// assert!(audit.clearance_per_obstacle_m[0] > 0.0);
/// # Ok::<(), cgtc_planner::PlanError>(())
/// ```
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
    plan_with(PlannerKind::default(), scenario, library, origin)
}
