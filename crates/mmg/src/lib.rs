//! # cgtc-mmg — a 3-DOF MMG ship manoeuvring model
//!
//! The bottom layer of cgtc. It knows ships and water, nothing of planning: a vessel
//! description ([`Vessel`], stored as RON and validated field by field), the forces of the MMG
//! standard method (Yasukawa & Yoshimura 2015) in [`Ship`], the self-propulsion point and a speed
//! governor ([`PropellerMode`]), a deterministic fixed-step RK4 [`Simulator`] with a rate-limited
//! steering gear, the standard manoeuvres with their IMO MSC.137(76) verdicts, and the linear
//! course-stability analysis ([`CourseStability`]).
//!
//! ## Why it is built this way
//!
//! * **Physics before convenience.** Forces follow the standard method term by term; the two
//!   published propeller-wake variants are both available ([`WakeModel`]). No propeller rate is
//!   typed in anywhere: the default is always the solved self-propulsion point.
//! * **One frame.** Positions are in the world frame of the whole workspace (x east, y north,
//!   headings clockwise from north); the body frame is MMG's (x forward, y starboard). The
//!   conversion lives in [`frame`] only.
//! * **Determinism.** Fixed steps for the cells, no hidden state: the same inputs give the same
//!   bits, which the cell library's byte-identical regeneration relies on. The adaptive
//!   integrator the planner's audit uses ([`Simulator::run_schedule_adaptive`]) chooses its
//!   steps from the inputs alone, so it is deterministic too.
//!
//! Dependencies: `nalgebra` (state vectors and geometry), `serde` + `ron` (vessel files),
//! `thiserror` (the error enum).
#![deny(missing_docs)]

mod adaptive;
mod display;
mod error;
mod fast;
pub mod frame;
mod io;
mod manoeuvres;
mod model;
mod propulsion;
mod sim;
mod stability;
mod track;
mod vessel;

pub use adaptive::{AdaptiveSettings, AdaptiveStats};
pub use display::Compact;
pub use error::MmgError;
pub use io::{read_text_file, ReadError, MAX_INPUT_FILE_BYTES, MAX_LIBRARY_FILE_BYTES};
pub use manoeuvres::{InitialTurningResult, TurningResult, ZigzagResult, STEADY_TURN_SAMPLE_DEG};
pub use model::{Accelerations, Forces, Ship};
pub use propulsion::{PropellerMode, SpeedGovernor};
pub use sim::{
    checking_helm, Helm, RudderCommand, RudderSchedule, ShipState, Simulator, DEFAULT_STEP_S,
    MAX_SCHEDULE_COMMANDS, MAX_SIMULATION_STEPS,
};
pub use stability::{CourseStability, LinearStability};
pub use track::TrackPoint;
pub use vessel::{
    Engine, Hull, Inertia, Particulars, Propeller, Rudder, SteeringGear, Vessel, WakeModel,
};
