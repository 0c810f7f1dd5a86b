//! [`ExperimentError`]: what can stop an experiment (a planner, the ship model, a fit of the
//! paper's tables) or the writing of its outputs.

use cgtc_cells::CellError;
use cgtc_fit::FitError;
use cgtc_mmg::MmgError;
use cgtc_planner::PlanError;

/// Why an experiment, or writing its outputs, failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// A planner, a scenario or the grid units refused something (the message names the
    /// scenario and the field).
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The ship model refused something (the bundled vessel).
    #[error(transparent)]
    Mmg(#[from] MmgError),
    /// A relational fit failed: the degree selection of the paper's Fig. 13 table, or a cubic
    /// through it or through our cells at its rudder angles.
    #[error("a relational function cannot be fitted (the paper's Fig. 13 table or our cells at its rudder angles): {0}")]
    Fit(#[from] FitError),
    /// The cell library refused a rudder angle or a pose (Table 1's procedure lays cells
    /// itself).
    #[error("the cell library refused Table 1's procedure: {0}")]
    Cells(#[from] CellError),
    /// Table 1 with a lead-in (`cgtc_experiments::lead_in`) was asked for a lead-in that is
    /// not a finite non-negative time, or one of its cells never reached its circle.
    #[error("Table 1 with a lead-in: {0}")]
    LeadIn(String),
    /// A scenario the experiments bundle lacks what an experiment needs (a bug in this crate).
    #[error("{scenario}: {message}")]
    Scenario {
        /// The scenario's name.
        scenario: String,
        /// What is missing.
        message: String,
    },
    /// `results.json` could not be serialised.
    #[error("cannot serialise results.json: {0}")]
    Json(#[from] serde_json::Error),
    /// An output file or folder could not be written; the previous file, if any, is unchanged.
    #[error(
        "cannot write {path}: {what}: {source} (choose another output folder or free the path)"
    )]
    Write {
        /// The file or folder.
        path: String,
        /// The step that failed: `cannot create the folder`, `cannot write a temporary file
        /// beside it` or `cannot rename it into place`.
        what: &'static str,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}
