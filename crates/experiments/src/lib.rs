//! # cgtc-experiments — the paper's Section 5, reproduced, as a library
//!
//! Zhu et al.'s *A Circle Grid-based Approach for Obstacle Avoidance Motion Planning of Unmanned
//! Surface Vehicles* evaluates its planner in Section 5: the fits of Figs. 13/14, the rudder
//! commands of Table 1, the free-water paths of Fig. 23, one obstacle (Fig. 24), many obstacles
//! (Fig. 25 and Table 2) and three moving-ship situations (Figs. 26–31). This crate runs each of
//! them with our ship model and our planners and returns a typed result per experiment, from
//! which it writes the report section, its part of `results.json` and its SVG figures.
//!
//! Two ways in:
//!
//! - [`run_all`] runs everything and gives the [`Outputs`] (`report.md`, `results.json`,
//!   `figures/`) that [`write_outputs`] writes; `cgtc experiments` and `cargo xtask experiments`
//!   are this call, and the committed copy in `docs/experiments/` is checked against it byte for
//!   byte.
//! - One experiment at a time: build a [`Context`] (the library, the vessel, the grid baseline's
//!   units) and call [`fits::run`], [`free_water::run`], [`one_obstacle::run`],
//!   [`multi_obstacle::run`], [`seeded_fields::run`], [`sensitivity::run`] or
//!   [`moving_ships::run`]. Each returns a public struct whose documented fields are the
//!   numbers (and the plans) the paper's claim is judged on; [`Section5`] holds them all.
//!
//! Why it is built this way: the report is prose around numbers, and a downstream study wants the
//! numbers, not the prose. So every experiment first computes a plain struct and only then renders
//! it; the rendering is a pure function of the struct, and everything is deterministic (plan
//! timings are zeroed), so the committed report can be checked for staleness. The 20 seeded
//! fields the comparison uses are embedded from `fields/` inside this crate ([`fields::FIELDS`]),
//! so the crate packages on its own; the top-level `scenarios/fields/` links to them.
//!
//! [`plot_svg`] (a plan's `plot.svg`) lives here because the experiments draw it and `cgtc plan`
//! writes it: one definition for both, and the planner stays free of drawing.
//!
//! Dependencies: `cgtc-planner` (the step rule and the grid baseline, the audit), `cgtc-cells`
//! (the cell library), `cgtc-mmg` (the vessel the grid units are shot for), `cgtc-fit` (the
//! degree selection and the root finder applied to the paper's own tables), `cgtc-plot` (the SVG
//! figures), `serde_json` (`results.json`), `thiserror`, `nalgebra` (the points Table 1's
//! procedure takes bearings between, the type every layer below uses).
#![deny(missing_docs)]

// One public module per experiment: each has a `run(&Context)` and its own result types, so
// the modules are the names (`fits::run`, `moving_ships::Situation`); flattened, seven `run`s
// would need seven prefixes. `fields` (the 20 embedded seeded fields) and `paper` (the paper's
// published tables) are data a study reads on its own. The rest is private and re-exported.
pub mod fields;
pub mod fits;
pub mod free_water;
pub mod lead_in;
pub mod moving_ships;
pub mod multi_obstacle;
pub mod one_obstacle;
pub mod paper;
pub mod seeded_fields;
pub mod sensitivity;
pub mod table1;

mod common;
mod error;
mod output;
mod plot_plan;
mod section5;

use std::sync::Arc;

use cgtc_cells::CellLibrary;
use cgtc_mmg::Vessel;
use cgtc_planner::GridUnits;

pub use common::Comparison;
pub use error::ExperimentError;
pub use output::{write_outputs, Outputs};
pub use plot_plan::{draw_obstacles, plot_svg, rudder_color};
pub use section5::{run_all, Section5};

/// This crate's results.
pub type Result<T, E = ExperimentError> = std::result::Result<T, E>;

/// The vessel every experiment plans for (the paper's ship, as estimated in `docs/vessels.md`).
pub const VESSEL: &str = "paper-usv";

/// What every experiment needs: the cell library, the vessel and the grid baseline's
/// trajectory units shot for that vessel. Build it once and pass it to each experiment.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Context {
    /// The cell library the circle grid plans with (shared by every planner built here).
    pub library: Arc<CellLibrary>,
    /// The vessel [`VESSEL`].
    pub vessel: Vessel,
    /// The grid baseline's units, shot for [`Context::vessel`] with the library's spacing R.
    pub units: GridUnits,
}

impl Context {
    /// Loads [`VESSEL`] and shoots the grid units for it and `library` (a fraction of a second).
    pub fn new(library: impl Into<Arc<CellLibrary>>) -> Result<Context> {
        let library = library.into();
        let vessel = Vessel::bundled(VESSEL)?;
        let units = GridUnits::build(&vessel, &library)?;
        Ok(Context {
            library,
            vessel,
            units,
        })
    }

    /// The library's cell radius R (m), the unit of the grid and of the paper's distances.
    pub fn radius_m(&self) -> f64 {
        self.library.settings().radius_m
    }
}
