//! The closed loop of the CGTC planner: a plan is not made once and trusted, it is sailed.
//!
//! [`simulate`] runs a scenario in time steps of at most 1 s
//! (`settings.simulation.step_s`): the own ship follows the rudder orders of the plan in force
//! through its MMG model (the same governed RK4 model the cells were built with); the other
//! ships move on their [`cgtc_world::Behaviour`] (kinematic, see [`traffic`]); the own ship
//! observes them every `sensing.period_s`, with seeded Gaussian errors if set
//! ([`sense`]), and predicts them on at constant velocity. Every `replan_period_s` the loop
//! asks whether to plan again ([`Trigger`]): a ship off its prediction, the own ship off its
//! plan, the plan in force coming within a domain sum on the latest prediction, the plan
//! ended short of the destination. A new plan (the search planner, audited as every plan is)
//! starts where the cell being sailed ends, a steady straight-running state, and takes over
//! from there; when none is found the plan in force is kept while it stays safe on the
//! prediction, else an emergency manoeuvre is sailed — of a few rudder programmes sailed ahead
//! on the ship's model, the one keeping the largest least margin to the predicted ships, the
//! obstacles and the polygons (`evasive`; logged)
//! until a plan is found. Nothing panics; every such turn is an [`Event`].
//!
//! A replan with unchanged inputs would make the same plan (the planners are deterministic),
//! so a period with no trigger plans nothing: with exact sensing and ships that keep their
//! course the run is the first plan sailed, the audit's re-simulation in effect.
//!
//! A ship may plan for itself ([`cgtc_world::Behaviour::Planner`], [`agents`]): it sails by its
//! own model and plans and replans as the own ship does. The current (`settings.current`) sets
//! every hull the loop sails; where it is unknown the loop estimates it from the own ship's fixes
//! ([`nav`]). The executed run is drawn ([`run_svg`]) and written as GeoJSON ([`run_geojson`]).
//!
//! Not yet here (issue 26): a prediction of the rule-following ships' response (the loop sees
//! their alterations as prediction errors and replans); an MMG
//! model of the kinematic ships; a current that varies in space or time; a new plan from a
//! state that is not steady (a new plan always starts at a cell's end or in steady running).
//!
//! Dependencies: the planner layers below (`cgtc-planner` and what it builds on), `cgtc-plot`
//! for the executed run's figure, `serde` and `serde_json` for the outputs, `thiserror` for the error type. No random-number crate: the
//! sensor's SplitMix64 is a few lines and gives the same bytes everywhere.

pub mod agents;
pub mod chart;
mod evasive;
pub mod events;
mod in_force;
pub mod nav;
pub mod output;
mod pilot;
pub mod run;
pub mod sense;
pub mod surprise;
pub mod traffic;
pub mod variation;

pub use chart::{run_geojson, run_replay, run_replay_html, run_svg};
pub use events::{Event, Trigger};
pub use output::{colregs_json, events_jsonl, summary_json, tracks_csv};
pub use run::{judge_executed, simulate, simulate_recording, PlanInForce, PlannerShip, Run};
pub use surprise::with_surprises;
pub use variation::{with_current, with_planners};

use cgtc_cells::CellError;
use cgtc_mmg::MmgError;
use cgtc_planner::PlanError;

/// Why a closed-loop run could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The scenario, the library or the first plan's inputs were refused.
    #[error("{0}")]
    Plan(#[from] PlanError),
    /// The ship model refused something.
    #[error("{0}")]
    Mmg(#[from] MmgError),
    /// The cell library refused something.
    #[error("{0}")]
    Cells(#[from] CellError),
    /// The own ship's simulation diverged (a state no longer finite or the ship stopped).
    #[error("the own ship's simulation diverged at {t_s} s")]
    Diverged {
        /// When (s).
        t_s: f64,
    },
    /// The run would record more samples than the loop holds in memory.
    #[error("the run would record {samples} track samples ({steps} steps × {tracks} ships), more than {max}: shorten settings.simulation.max_time_s or lengthen step_s")]
    TooLong {
        /// Samples the run would record.
        samples: u64,
        /// Loop steps.
        steps: u64,
        /// Tracks (the own ship and every other).
        tracks: u64,
        /// The most the loop records.
        max: u64,
    },
    /// The library steers with the checking helm, which the loop does not follow yet.
    #[error("the cell library is built with the checking helm, which the closed loop does not follow yet")]
    CheckingHelm,
}
