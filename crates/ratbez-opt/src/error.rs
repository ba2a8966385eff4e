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
    /// A value the result would contain is not representable in f64 (it overflows, or is undefined), so
    /// no number can honestly be reported for it.
    #[error("{what}: {reason}")]
    NotFinite { what: String, reason: String },
}

impl OptError {
    /// The same error naming `path` as the element (for errors raised below the level that knows it).
    pub fn located(self, path: &str) -> OptError {
        let pre = |what: String| {
            if what.starts_with(path) {
                what
            } else if what == "fairing" || what.is_empty() {
                path.to_string()
            } else {
                format!("{path}: {what}")
            }
        };
        match self {
            OptError::Core(e) => OptError::Core(e.located(path)),
            OptError::DegreeTooLow { what, reason } => OptError::DegreeTooLow { what: pre(what), reason },
            OptError::DegeneratePolygon { what, reason } => OptError::DegeneratePolygon { what: pre(what), reason },
            OptError::NoFreeWeights { what } => OptError::NoFreeWeights { what: pre(what) },
            OptError::TooManyFreeWeights { what, count, max } => {
                OptError::TooManyFreeWeights { what: pre(what), count, max }
            }
            OptError::BadSettings { what, reason } => OptError::BadSettings { what: pre(what), reason },
            OptError::Solver { what, reason } => OptError::Solver { what: pre(what), reason },
            OptError::NotFinite { what, reason } => OptError::NotFinite { what: pre(what), reason },
        }
    }
}

/// `Err(NotFinite)` naming `quantity` unless every value is finite.
pub(crate) fn check_finite(values: &[f64], quantity: &str, what: &str) -> Result<()> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(OptError::NotFinite {
            what: what.into(),
            reason: format!(
                "{quantity} is {v}: not representable in f64 for these points and weights (refused rather than \
                 printed as null)"
            ),
        });
    }
    Ok(())
}

/// Shorthand for results of this crate.
pub type Result<T, E = OptError> = std::result::Result<T, E>;
