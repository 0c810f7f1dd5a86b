//! Errors of the planner layer (bad input; a plan that fails is not an error but a `Plan` with
//! status `failed` and a reason).

use cgtc_cells::CellError;
use cgtc_mmg::MmgError;

/// Bad input to the planner.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The ship model refused something.
    #[error(transparent)]
    Mmg(#[from] MmgError),
    /// The cell library refused something.
    #[error(transparent)]
    Cells(#[from] CellError),
    /// A scenario file that cannot be read or parsed.
    #[error("{origin}: {message}")]
    Parse {
        /// Where it came from.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// A scenario field out of range.
    #[error("{origin}: field `{field}` = {}: {requirement}", cgtc_mmg::Compact(*.value))]
    InvalidField {
        /// Where it came from.
        origin: String,
        /// Field path.
        field: String,
        /// Value.
        value: f64,
        /// Requirement.
        requirement: String,
    },
    /// A scenario that is inconsistent as a whole (start inside an obstacle, …).
    #[error("{origin}: {message}")]
    Infeasible {
        /// Where it came from.
        origin: String,
        /// What is wrong.
        message: String,
    },
}
