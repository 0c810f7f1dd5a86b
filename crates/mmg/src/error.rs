//! Errors of the MMG layer. Every message names what was wrong, where, and what to do.

/// Everything that can go wrong in the MMG layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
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
    /// A file that could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// Text that is not a valid description.
    #[error("{origin}: malformed RON: {message}")]
    Parse {
        /// Where the text came from.
        origin: String,
        /// The parser's message (with line and column).
        message: String,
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
        /// Vessel name.
        vessel: String,
        /// Requested speed.
        speed_mps: f64,
        /// Why.
        reason: String,
    },
    /// A simulation whose state stopped being finite or physical.
    #[error("simulation of {vessel} diverged at t = {t_s:.2} s: {what}")]
    Diverged {
        /// Vessel name.
        vessel: String,
        /// Simulation time.
        t_s: f64,
        /// What went wrong.
        what: String,
    },
    /// A manoeuvre that did not reach its end condition within its time limit.
    #[error("{manoeuvre} with {vessel} did not complete within {} s: {what}", crate::Compact(*.limit_s))]
    Incomplete {
        /// Which manoeuvre.
        manoeuvre: String,
        /// Vessel name.
        vessel: String,
        /// The time limit.
        limit_s: f64,
        /// What was not reached.
        what: String,
    },
    /// An argument of a simulation or manoeuvre out of range.
    #[error("`{field}` = {}: {requirement}", crate::Compact(*.value))]
    InvalidArgument {
        /// The argument.
        field: String,
        /// The value.
        value: f64,
        /// What it must satisfy.
        requirement: String,
    },
}
