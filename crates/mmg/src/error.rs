//! Errors of the MMG layer. Every message names what was wrong, where, and what to do.

/// Everything that can go wrong in the MMG layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MmgError {
    /// A vessel name that is neither bundled nor a file.
    #[error("unknown vessel `{name}`: use one of the bundled vessels ({known}) or the path of a vessel .ron file")]
    UnknownVessel {
        /// The name given.
        name: String,
        /// The bundled names.
        known: String,
    },
    /// A file that could not be read (missing, not a regular file, too large, not UTF-8).
    #[error(transparent)]
    Read(#[from] crate::io::ReadError),
    /// Text that is not a valid description.
    #[error("{origin}: malformed RON: {source}")]
    Parse {
        /// Where the text came from.
        origin: String,
        /// The parser's error (its message has the line and column; boxed, as it is large).
        #[source]
        source: Box<ron::error::SpannedError>,
    },
    /// A numeric field out of its valid range.
    #[error("{origin}: field `{field}` = {}: {requirement}", crate::Compact(*.value))]
    InvalidField {
        /// Where the value came from.
        origin: String,
        /// The field path, e.g. `rudder.area_m2`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the field must satisfy.
        requirement: &'static str,
    },
    /// A text field that is not acceptable.
    #[error("{origin}: field `{field}`: {requirement}")]
    InvalidText {
        /// Where the value came from.
        origin: String,
        /// The field path.
        field: String,
        /// What the field must satisfy.
        requirement: &'static str,
    },
    /// No propeller rate balances the resistance at the requested speed.
    #[error("no self-propulsion point for {vessel} at {} m/s: {reason}", crate::Compact(*.speed_mps))]
    NoSelfPropulsion {
        /// The vessel's name.
        vessel: String,
        /// The speed asked for (m/s).
        speed_mps: f64,
        /// Why no rate balances it (e.g. the resistance exceeds the largest thrust).
        reason: String,
    },
    /// A simulation whose state stopped being finite or physical.
    #[error("simulation of {vessel} diverged at t = {t_s:.2} s: {what}")]
    Diverged {
        /// The vessel's name.
        vessel: String,
        /// The simulation time (s) of the first state that is not finite or physical.
        t_s: f64,
        /// What went wrong.
        what: String,
    },
    /// A manoeuvre that did not reach its end condition within its time limit.
    #[error("{manoeuvre} with {vessel} did not complete within {} s: {what}", crate::Compact(*.limit_s))]
    Incomplete {
        /// Which manoeuvre.
        manoeuvre: String,
        /// The vessel's name.
        vessel: String,
        /// The time limit (s) the manoeuvre ran to.
        limit_s: f64,
        /// What was not reached.
        what: String,
    },
    /// An argument of a simulation or manoeuvre out of range.
    #[error("`{field}` = {}: {requirement}", crate::Compact(*.value))]
    InvalidArgument {
        /// The argument's name, e.g. `duration_s`.
        field: String,
        /// The value given (in the unit the name carries).
        value: f64,
        /// What it must satisfy.
        requirement: String,
    },
}
