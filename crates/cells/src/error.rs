//! Errors of the cell layer.

use cgtc_mmg::MmgError;

/// Everything that can go wrong building, storing or using a cell library.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CellError {
    /// The ship model refused something.
    #[error(transparent)]
    Mmg(#[from] MmgError),
    /// The fitter refused something.
    #[error("relational function {relation}: {source}")]
    Fit {
        /// Which relational function, e.g. `theta_of_delta` (θ(δ)).
        relation: String,
        /// The fitter's error.
        source: cgtc_fit::FitError,
    },
    /// A generator setting out of range.
    #[error("setting `{field}` = {}: {requirement}", cgtc_mmg::Compact(*.value))]
    InvalidSetting {
        /// The setting's field name in [`crate::CellSettings`], e.g. `radius_m`.
        field: &'static str,
        /// The value given (in the setting's unit).
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A cell that breaks one of the paper's standardisation rules.
    #[error("{vessel}: cell δ0 = {rudder_deg:+.2}° breaks rule {rule}: {what} = {value:.3e}, tolerance {tolerance:.1e}; {hint}")]
    RuleViolation {
        /// The vessel's name.
        vessel: String,
        /// The cell's rudder angle δ₀ (deg, positive to starboard).
        rudder_deg: f64,
        /// Rule number (1: same steady state at both ends; 3: end on the circle).
        rule: u8,
        /// The quantity measured at the cell's end, e.g. `end yaw rate |r| (rad/s)`.
        what: &'static str,
        /// Its measured value (in the unit `what` names).
        value: f64,
        /// The largest value the rule allows (same unit).
        tolerance: f64,
        /// What to do about it.
        hint: String,
    },
    /// The calibration of the hold time (or of the starboard cut) failed.
    #[error("{vessel}: {what}")]
    Calibration {
        /// The vessel's name.
        vessel: String,
        /// What failed.
        what: String,
    },
    /// The root finder of a calibration step (the hold time or the starboard cut) failed.
    #[error("{vessel}: {step}: {source}")]
    CalibrationRoot {
        /// The vessel's name.
        vessel: String,
        /// The step: `hold-time calibration` or `starboard cut`.
        step: &'static str,
        /// The root finder's error.
        #[source]
        source: cgtc_fit::FitError,
    },
    /// The identification of a vessel from the paper's Fig. 13 ([`crate::identify`]) failed.
    #[error("{vessel}: identification: {source}")]
    Identification {
        /// The name of the vessel the identification starts from.
        vessel: String,
        /// The Levenberg–Marquardt solver's error (boxed: it may hold a `CellError` itself).
        #[source]
        source: Box<cgtc_fit::LmError<CellError>>,
    },
    /// The data an identification fits beyond Fig. 13 ([`crate::identify::ExtraData`]) could
    /// not be computed for a candidate vessel.
    #[error("identification: {data}: {message}")]
    IdentificationData {
        /// What the data are.
        data: String,
        /// Why they could not be computed.
        message: String,
    },
    /// A library file that cannot be parsed.
    #[error("{origin}: not a cell library (malformed or truncated RON): {source}")]
    Parse {
        /// Where the text came from (a path, or `bundled library <name>`).
        origin: String,
        /// The parser's error (its message has the line and column; boxed, as it is large).
        #[source]
        source: Box<ron::error::SpannedError>,
    },
    /// A library file whose content does not match its checksum.
    #[error("{origin}: the library's content does not match its checksum (stored {stored}, computed {computed}): the file was edited or corrupted; rebuild it with `cargo xtask regenerate-cells` or `cgtc cells build`")]
    Corrupted {
        /// Where the text came from (a path, or `bundled library <name>`).
        origin: String,
        /// The checksum stored in the file (FNV-1a 64, hexadecimal).
        stored: String,
        /// The checksum of the content as read.
        computed: String,
    },
    /// A library built for another vessel or other settings.
    #[error("cell library built for {built_for} (fingerprint {library_fingerprint}), planning with {planning_with} (fingerprint {vessel_fingerprint}): a library plans only for the very vessel description it was built from; build one from that vessel (`cgtc cells build --vessel <its name or file>`, or `CellLibrary::build`) and plan with it, or, if a committed library is stale, run `cargo xtask regenerate-cells`")]
    Mismatch {
        /// The library's vessel.
        built_for: String,
        /// The vessel in use.
        planning_with: String,
        /// Library's vessel fingerprint.
        library_fingerprint: String,
        /// The vessel's fingerprint.
        vessel_fingerprint: String,
    },
    /// A library of an unsupported format version.
    #[error(
        "{origin}: library format version {found}, this build reads version {expected}: rebuild it"
    )]
    Version {
        /// Where the text came from (a path, or `bundled library <name>`).
        origin: String,
        /// The file's `format_version`.
        found: u32,
        /// The version this build reads ([`crate::FORMAT_VERSION`]).
        expected: u32,
    },
    /// A rudder angle outside the library.
    #[error("rudder angle {}° is outside the library's range [{min_deg}°, {max_deg}°]", cgtc_mmg::Compact(*.rudder_deg))]
    OutOfRange {
        /// The rudder angle asked for (deg).
        rudder_deg: f64,
        /// The library's smallest rudder angle (deg, the port limit).
        min_deg: f64,
        /// The library's largest rudder angle (deg, the starboard cut).
        max_deg: f64,
    },
    /// A rudder step that implies more cells than a library may hold.
    #[error("setting `rudder_step_deg` = {}: implies {} cells over the rudder range of {range_deg}°, more than the {max_cells} a library may hold (MAX_LIBRARY_CELLS, with at most MAX_LIBRARY_SAMPLES track samples in all): use a larger step", cgtc_mmg::Compact(*.rudder_step_deg), cgtc_mmg::Compact(*.cells))]
    TooManyCells {
        /// The step (deg).
        rudder_step_deg: f64,
        /// The rudder range it divides (deg).
        range_deg: f64,
        /// The number of cells it implies.
        cells: f64,
        /// The most allowed with the library's track samples.
        max_cells: usize,
    },
    /// A library whose structure breaks an invariant the generator and the planner rely on
    /// (its checksum may be right: the checksum is easy to recompute after an edit).
    #[error("{origin}: invalid cell library: `{field}` = {value}: {requirement}; rebuild it with `cgtc cells build` or `cargo xtask regenerate-cells`")]
    InvalidLibrary {
        /// Where the text came from (a path, or `bundled library <name>`).
        origin: String,
        /// The field path, with the cell index: `cells[12].track.x_m`.
        field: String,
        /// The offending value, compactly formatted (a number, a length).
        value: String,
        /// What it must satisfy.
        requirement: String,
    },
    /// A library file that could not be read (missing, not a regular file, too large, not
    /// UTF-8).
    #[error(transparent)]
    Read(#[from] cgtc_mmg::ReadError),
}
