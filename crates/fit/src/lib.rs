//! # cgtc-fit — polynomial least squares, degree selection, inversion, root finding
//!
//! The relational functions of the CGTC method (rudder angle ↔ end heading ↔ central angle) are
//! polynomials fitted by least squares. This crate does that and nothing else: it knows nothing
//! of ships. It exists as its own layer so the fitting can be tested against published data (the
//! paper's Fig. 13 table) independently of any ship model, and reused elsewhere.
//!
//! * [`fit`] solves the least-squares problem through a QR factorisation (faer) of the
//!   Vandermonde matrix on **centred and scaled** abscissae t = (x − c)/s ∈ [−1, 1], which keeps
//!   the matrix well conditioned at the degrees used here (normal equations on raw degrees would
//!   square a condition number that already grows like 10^degree).
//! * [`fit_degrees`] and [`select_degree`] make the paper's Fig. 14 criterion ("after the third
//!   power the change of standard deviation is small") precise: see [`LEVEL_OFF_FRACTION`].
//! * [`levenberg_marquardt`] is the non-linear least squares behind the identification of a
//!   ship from the paper's data (box bounds, central-difference Jacobian, covariance s²(JᵀJ)⁻¹).
//! * [`pearson`] is eq. 2; [`find_root`] is a bracketed root finder (eq. 8 of the paper and any
//!   monotone inversion); [`Polynomial::invert`] inverts a monotone fit on its domain.
//! * [`find_root_batched`] is the root finder for functions that cost a simulation: a fixed
//!   number of points per iteration ([`BATCH_POINTS`]), evaluated at the same time on rayon
//!   ([`Evaluation::Parallel`], [`find_root_parallel`]) with the `parallel` feature, and the
//!   same bits whatever the thread count.
//!
//! Dependencies: `faer` (QR; `default-features = false, features = ["std", "linalg"]` keeps the
//! build lean), `thiserror`; `serde` behind the `serde` feature for storing fits, `rayon`
//! behind the `parallel` feature (its tests run with `cargo test -p cgtc-fit --features
//! parallel`, and in `cargo test --workspace`, where `cgtc-cells` turns the feature on).
#![deny(missing_docs)]

mod batch;
mod lm;
mod poly;
mod root;

pub use lm::{covariance, levenberg_marquardt, LmError, LmOptions, LmProblem, LmSolution, LmStop};

#[cfg(feature = "parallel")]
pub use batch::find_root_parallel;
pub use batch::{find_root_batched, Evaluation, BATCH_POINTS};
pub use poly::{
    fit, fit_degrees, pearson, select_degree, DegreeSelection, Fit, Polynomial, LEVEL_OFF_FRACTION,
};
pub use root::{find_root, ROOT_MAX_ITERATIONS};

/// Errors of the fitter.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FitError {
    /// Not enough points for the requested degree.
    #[error("{points} points cannot determine a degree-{degree} polynomial with a residual estimate (need at least {needed})")]
    TooFewPoints {
        /// The number of (x, y) points given.
        points: usize,
        /// The polynomial degree asked for.
        degree: usize,
        /// The fewest points that determine that degree and leave a residual: degree + 2.
        needed: usize,
    },
    /// x and y of different lengths.
    #[error("x has {x} values but y has {y}")]
    LengthMismatch {
        /// The number of abscissae.
        x: usize,
        /// The number of ordinates.
        y: usize,
    },
    /// A NaN or infinite input.
    #[error("input {which}[{index}] = {value} is not finite")]
    NotFinite {
        /// `x` or `y`.
        which: &'static str,
        /// Its index (0-based) in that input.
        index: usize,
        /// The offending value: NaN or ±∞.
        value: f64,
    },
    /// All abscissae equal, or all ordinates equal where a correlation is asked for.
    #[error("the {which} values do not vary")]
    Degenerate {
        /// The input that does not vary: `x`, or `y` for a correlation.
        which: &'static str,
    },
    /// The root finder's bracket does not contain a sign change.
    #[error("no sign change in [{lo}, {hi}]: f(lo) = {f_lo}, f(hi) = {f_hi}")]
    NoBracket {
        /// The bracket's lower end (in the function's argument).
        lo: f64,
        /// The bracket's upper end.
        hi: f64,
        /// f at the lower end.
        f_lo: f64,
        /// f at the upper end.
        f_hi: f64,
    },
    /// A function value that is not finite inside the bracket.
    #[error("the function is not finite at x = {x}")]
    NotFiniteValue {
        /// The argument at which the function was evaluated.
        x: f64,
    },
}
