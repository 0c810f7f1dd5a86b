//! Errors of the world layer: a scenario that cannot be read, a field out of range, a scenario
//! inconsistent as a whole. (A planner wraps this error in its own; the messages are the same.)

use std::sync::Arc;

use cgtc_mmg::{Compact, MmgError};

/// A scenario that cannot be read or used.
///
/// An error caused by another one (a RON or JSON parse error) holds it as its
/// [`source`](std::error::Error::source) and says it in its own message too.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum WorldError {
    /// The ship model refused something.
    Mmg(MmgError),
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
    /// The chart a scenario names (`settings.chart`) cannot be used: unreadable, not GeoJSON,
    /// or holding a ring that is no polygon.
    Chart {
        /// The scenario's origin.
        origin: String,
        /// The chart's path as resolved.
        chart: String,
        /// What is wrong, naming the feature.
        message: String,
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
// caller cannot downcast to `serde_json::Error`; `Mmg` is transparent (its message and source
// are the inner error's).
impl std::fmt::Display for WorldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WorldError::Mmg(e) => e.fmt(f),
            WorldError::Parse {
                origin,
                source,
                hint,
            } => write!(f, "{origin}: malformed scenario RON: {source}{hint}"),
            WorldError::Json { origin, source } => {
                write!(f, "{origin}: malformed scenario JSON: {source}")
            }
            WorldError::InvalidField {
                origin,
                field,
                value,
                requirement,
            } => write!(
                f,
                "{origin}: field `{field}` = {}: {requirement}",
                Compact(*value)
            ),
            WorldError::Chart {
                origin,
                chart,
                message,
            } => write!(f, "{origin}: settings.chart {chart}: {message}"),
            WorldError::Infeasible { origin, message } => write!(f, "{origin}: {message}"),
        }
    }
}

impl std::error::Error for WorldError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            WorldError::Mmg(e) => e.source(),
            WorldError::Parse { source, .. } => Some(&**source),
            WorldError::Json { source, .. } => Some(&**source),
            WorldError::InvalidField { .. }
            | WorldError::Chart { .. }
            | WorldError::Infeasible { .. } => None,
        }
    }
}

/// Equal when of the same kind with equal fields; a JSON parse error (which has no
/// `PartialEq`) compares by its position and message.
impl PartialEq for WorldError {
    fn eq(&self, other: &Self) -> bool {
        use WorldError as E;
        match (self, other) {
            (E::Mmg(a), E::Mmg(b)) => a == b,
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
            (
                E::Chart {
                    origin: a,
                    chart: ca,
                    message: ma,
                },
                E::Chart {
                    origin: b,
                    chart: cb,
                    message: mb,
                },
            ) => a == b && ca == cb && ma == mb,
            _ => false,
        }
    }
}

impl From<MmgError> for WorldError {
    fn from(e: MmgError) -> WorldError {
        WorldError::Mmg(e)
    }
}
