//! The planner settings of a scenario (`settings:`), with their defaults: the planners' own,
//! the search's (`search`), the collision regulations' (`colregs`) and the closed loop's
//! (`simulation`) and the water's current (`current`).

use serde::{Deserialize, Serialize};

mod colregs;
mod current;
mod search;
mod simulation;

pub use colregs::{ColregsSettings, PassageSettings};
pub use current::{Current, MAX_CURRENT_MPS};
pub use search::SearchSettings;
pub use simulation::{SensingSettings, SimulationSettings};

/// The default [`PlannerSettings::max_ship_speed_mps`] (m/s): 40 m/s (78 kn), above the fastest
/// craft in service at sea (fast patrol boats and racing catamarans stay below it); 500 m/s
/// (`MAX_SHIP_SPEED_LIMIT_MPS`) is the most the setting accepts.
pub const DEFAULT_MAX_SHIP_SPEED_MPS: f64 = 40.0;

/// The most [`PlannerSettings::max_ship_speed_mps`] may be (m/s).
pub const MAX_SHIP_SPEED_LIMIT_MPS: f64 = 500.0;

/// Planner settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct PlannerSettings {
    /// Cell library file; `None` for the embedded default.
    pub library: Option<String>,
    /// A GeoJSON chart of land (Polygon and MultiPolygon features, WGS84 longitude/latitude),
    /// read with the scenario into its `polygons` (those whose box meets the route's area) and
    /// then cleared: a scenario read is metric and self-contained. A relative path is taken
    /// from the scenario file's folder (from the working directory for a scenario given as
    /// text). Needs the scenario's `origin`. Not written when `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chart: Option<String>,
    /// Distance the track must keep outside every static obstacle circle (m).
    pub clearance_m: f64,
    /// Largest number of cells.
    pub max_steps: usize,
    /// Wall-clock budget of one step-rule plan, all its alternatives (ms): a safety net that
    /// turns an unbounded run into a `failed` plan, "budget exceeded"; the step limit
    /// (`max_steps`) is the deterministic bound. (The search has its own,
    /// `search.max_time_ms`.)
    pub max_plan_time_ms: u64,
    /// Fastest moving ship a scenario may hold (m/s). The safety checks are exact at any speed;
    /// the bound catches a speed typed in the wrong unit. Default 40 m/s
    /// (`DEFAULT_MAX_SHIP_SPEED_MPS`).
    pub max_ship_speed_mps: f64,
    /// A cell with |δ| at least this counts as a steering action (deg).
    pub steering_threshold_deg: f64,
    /// How headings become rudder angles: through the library's cells themselves (default) or
    /// through the fitted polynomials, as the paper does.
    pub relations: Relations,
    /// How a step's heading is chosen when an obstacle blocks the way: the paper's tangent rule
    /// alone, or (default) with the fewest-turns look-ahead over it.
    pub heading_rule: HeadingRule,
    /// Cost of one steering action in the look-ahead, as a fraction of the cell radius R
    /// (distance the look-ahead will sail further to save one turn). The default is the grid
    /// baseline's penalty, so that both planners weigh a turn the same.
    pub turn_penalty_ratio: f64,
    /// The search planner's settings.
    pub search: SearchSettings,
    /// The collision regulations' settings (search planner and the encounter evaluation).
    pub colregs: ColregsSettings,
    /// The closed loop's settings (`cgtc-sim`, `cgtc simulate`); the planners ignore them.
    pub simulation: SimulationSettings,
    /// The water's current (default still water; not written when so). Known to the planner,
    /// the search lays its cells over ground; the paper's step rule and the grid baseline plan
    /// in still water and refuse a known current that is not still.
    #[serde(skip_serializing_if = "Current::is_default")]
    pub current: Current,
}

/// The default cost of a steering action, as a fraction of R: the grid baseline's A* penalty and
/// the circle grid look-ahead's turn cost (one value, so the two planners weigh a turn alike).
pub const DEFAULT_TURN_PENALTY_RATIO: f64 = 0.5;

/// How the planner picks a heading around static obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum HeadingRule {
    /// The paper's rule (Section 4.4): at every step the extreme tangent of the blocking circles
    /// on the side closer to the destination bearing, recomputed from the new position
    /// (continuous tracking). Each switch from one obstacle's tangent to the next is a turn.
    Tangent,
    /// Holding the present heading or turning onto a tangent of a blocking circle, judged by a
    /// look-ahead of up to three straight legs: on along the cell's end heading, optionally along
    /// a further tangent, then to the destination from the first point where it is in clear
    /// view. The candidate of least distance plus [`PlannerSettings::turn_penalty_ratio`] × R
    /// per turn is taken; when no candidate reaches the destination in three legs, the tangent
    /// rule decides. Moving-ship avoidance is the paper's throughout.
    #[default]
    LookAhead,
}

/// How the planner turns a wanted heading (or eq. 8) into a rudder angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Relations {
    /// Invert the library's cells (interpolated in δ): the cell laid then turns exactly to the
    /// wanted heading, so no later step has to correct a fit error.
    #[default]
    Cells,
    /// The fitted relational functions δ(θ), θ(α), δ(α) (the paper's Section 4.2); their
    /// residuals (≈ 0.3–0.5°) leave small corrections for later steps.
    Fitted,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            library: None,
            chart: None,
            clearance_m: 50.0,
            max_steps: 200,
            max_plan_time_ms: 60_000,
            max_ship_speed_mps: DEFAULT_MAX_SHIP_SPEED_MPS,
            steering_threshold_deg: 1.0,
            relations: Relations::Cells,
            heading_rule: HeadingRule::LookAhead,
            turn_penalty_ratio: DEFAULT_TURN_PENALTY_RATIO,
            search: SearchSettings::default(),
            colregs: ColregsSettings::default(),
            simulation: SimulationSettings::default(),
            current: Current::default(),
        }
    }
}
