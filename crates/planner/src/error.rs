//! Errors of the planner layer (bad input; a plan that fails is not an error but a `Plan` with
//! status `failed` and a [`crate::FailureReason`]).

use std::sync::Arc;

use cgtc_cells::CellError;
use cgtc_mmg::{Compact, MmgError};

/// Bad input to the planner.
///
/// An error caused by another one (a RON or JSON parse error) holds it as its
/// [`source`](std::error::Error::source) and says it in its own message too.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum PlanError {
    /// The ship model refused something.
    Mmg(MmgError),
    /// The cell library refused something.
    Cells(CellError),
    /// A scenario text that is not valid scenario RON.
    Parse {
        /// Where the text came from: a path, `bundled scenario <name>`, or the name a caller
        /// gave [`crate::Scenario::from_ron`].
        origin: String,
        /// The parser's error (its message has the line and column; boxed, as it is large).
        source: Box<ron::error::SpannedError>,
        /// What to write instead, when the parser's words do not say it (empty otherwise).
        hint: &'static str,
    },
    /// A scenario text that is not valid scenario JSON ([`crate::Scenario::from_json`]).
    Json {
        /// Where the text came from: the name a caller gave [`crate::Scenario::from_json`].
        origin: String,
        /// The parser's error, shared so that the error stays `Clone` (its message has the
        /// line and column).
        source: Arc<serde_json::Error>,
    },
    /// A bundled scenario name that is not bundled ([`crate::bundled_scenario`]).
    UnknownScenario {
        /// The name asked for.
        name: String,
        /// The bundled names, comma-separated.
        known: String,
    },
    /// A scenario field out of range.
    InvalidField {
        /// The scenario's origin: a path, `bundled scenario <name>`, or the name a caller gave.
        origin: String,
        /// The field path, e.g. `obstacles[2].radius_m` or `settings.search.max_time_ms`.
        field: String,
        /// The value given (in the unit the field's name carries).
        value: f64,
        /// What the field must satisfy.
        requirement: String,
    },
    /// A scenario that is inconsistent as a whole (start inside an obstacle, …).
    Infeasible {
        /// The scenario's origin (or its name, for an output that cannot be written).
        origin: String,
        /// What is inconsistent, naming the obstacles, ships or positions involved.
        message: String,
    },
}

// Written out rather than derived: thiserror's source of `Json` would be the `Arc`, which a
// caller cannot downcast to `serde_json::Error`; `Mmg` and `Cells` are transparent (their
// message and source are the inner error's).
impl std::fmt::Display for PlanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlanError::Mmg(e) => e.fmt(f),
            PlanError::Cells(e) => e.fmt(f),
            PlanError::Parse {
                origin,
                source,
                hint,
            } => write!(f, "{origin}: malformed scenario RON: {source}{hint}"),
            PlanError::Json { origin, source } => {
                write!(f, "{origin}: malformed scenario JSON: {source}")
            }
            PlanError::UnknownScenario { name, known } => {
                write!(
                    f,
                    "{name}: no bundled scenario of that name; bundled: {known}"
                )
            }
            PlanError::InvalidField {
                origin,
                field,
                value,
                requirement,
            } => write!(
                f,
                "{origin}: field `{field}` = {}: {requirement}",
                Compact(*value)
            ),
            PlanError::Infeasible { origin, message } => write!(f, "{origin}: {message}"),
        }
    }
}

impl std::error::Error for PlanError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PlanError::Mmg(e) => e.source(),
            PlanError::Cells(e) => e.source(),
            PlanError::Parse { source, .. } => Some(&**source),
            PlanError::Json { source, .. } => Some(&**source),
            PlanError::UnknownScenario { .. }
            | PlanError::InvalidField { .. }
            | PlanError::Infeasible { .. } => None,
        }
    }
}

/// Equal when of the same kind with equal fields; a JSON parse error (which has no
/// `PartialEq`) compares by its position and message.
impl PartialEq for PlanError {
    fn eq(&self, other: &Self) -> bool {
        use PlanError as E;
        match (self, other) {
            (E::Mmg(a), E::Mmg(b)) => a == b,
            (E::Cells(a), E::Cells(b)) => a == b,
            (
                E::Parse {
                    origin: a,
                    source: sa,
                    hint: ha,
                },
                E::Parse {
                    origin: b,
                    source: sb,
                    hint: hb,
                },
            ) => a == b && sa == sb && ha == hb,
            (
                E::Json {
                    origin: a,
                    source: sa,
                },
                E::Json {
                    origin: b,
                    source: sb,
                },
            ) => {
                a == b
                    && (sa.line(), sa.column(), sa.to_string())
                        == (sb.line(), sb.column(), sb.to_string())
            }
            (
                E::UnknownScenario { name: a, known: ka },
                E::UnknownScenario { name: b, known: kb },
            ) => a == b && ka == kb,
            (
                E::InvalidField {
                    origin: a,
                    field: fa,
                    value: va,
                    requirement: ra,
                },
                E::InvalidField {
                    origin: b,
                    field: fb,
                    value: vb,
                    requirement: rb,
                },
            ) => a == b && fa == fb && va == vb && ra == rb,
            (
                E::Infeasible {
                    origin: a,
                    message: ma,
                },
                E::Infeasible {
                    origin: b,
                    message: mb,
                },
            ) => a == b && ma == mb,
            _ => false,
        }
    }
}

impl From<MmgError> for PlanError {
    fn from(e: MmgError) -> PlanError {
        PlanError::Mmg(e)
    }
}

impl From<CellError> for PlanError {
    fn from(e: CellError) -> PlanError {
        PlanError::Cells(e)
    }
}
