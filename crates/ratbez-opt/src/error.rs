//! The one error type of `ratbez-opt`.

use ratbez_core::CoreError;
use thiserror::Error;

/// Everything that can stop a fairing before it produces a result. A solve that runs but does not converge
/// is *not* an error: it returns a report with `converged: false`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptError {
    /// The geometry or the document was rejected by `ratbez-core`.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The segment's degree leaves no weight for the criterion to move (or is not the degree it needs).
    #[error("{what}: {reason}")]
    DegreeTooLow { what: String, reason: String },
    /// The control polygon is degenerate for the criterion (collinear or coincident points).
    #[error("{what}: {reason}")]
    DegeneratePolygon { what: String, reason: String },
    /// Every weight the criterion could move is fixed.
    #[error("{what}: no free weights (all are fixed or eliminated)")]
    NoFreeWeights { what: String },
    /// More free weights than the exact-derivative evaluator supports.
    #[error("{what}: {count} free weights; at most {max} are supported")]
    TooManyFreeWeights { what: String, count: usize, max: usize },
    /// Settings of the criterion that cannot work (e.g. α = β = 0).
    #[error("{what}: {reason}")]
    BadSettings { what: String, reason: String },
    /// The solver framework failed (not a non-convergence, which is reported, not raised).
    #[error("{what}: solver failed: {reason}")]
    Solver { what: String, reason: String },
}

/// Shorthand for results of this crate.
pub type Result<T, E = OptError> = std::result::Result<T, E>;
