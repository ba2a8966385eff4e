//! The one error type of `ratbez-opt`.

use ratbez_core::CoreError;
use ratbez_core::ElementPath;
use thiserror::Error;

/// Everything that can stop a fairing before it produces a result. A solve that runs but does not converge
/// is *not* an error: it returns a report with `converged: false`.
#[derive(Debug, Clone, Error)]
pub enum OptError {
    /// The geometry or the document was rejected by `ratbez-core`.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The segment's degree leaves no weight for the criterion to move (or is not the degree it needs).
    #[error("{what}: {reason}")]
    DegreeTooLow { what: ElementPath, reason: String },
    /// The control polygon is degenerate for the criterion (collinear or coincident points).
    #[error("{what}: {reason}")]
    DegeneratePolygon { what: ElementPath, reason: String },
    /// Every weight the criterion could move is fixed.
    #[error("{what}: no free weights (all are fixed or eliminated)")]
    NoFreeWeights { what: ElementPath },
    /// More free weights than the exact-derivative evaluator supports.
    #[error("{what}: {count} free weights; at most {max} are supported")]
    TooManyFreeWeights { what: ElementPath, count: usize, max: usize },
    /// Settings of the criterion that cannot work (e.g. α = β = 0).
    #[error("{what}: {reason}")]
    BadSettings { what: ElementPath, reason: String },
    /// The solver framework failed (not a non-convergence, which is reported, not raised).
    #[error("{what}: solver failed: {reason}")]
    Solver { what: ElementPath, reason: String },
    /// A value the result would contain is not representable in f64 (it overflows, or is undefined), so
    /// no number can honestly be reported for it.
    #[error("{what}: {reason}")]
    NotFinite { what: ElementPath, reason: String },
}

impl OptError {
    /// The same error placed under `outer` (for errors raised below the level that knows where the
    /// element is): the solver's `fairing` and a constructor's `segment` stand for the element itself.
    pub fn located(self, outer: &ElementPath) -> OptError {
        let mut e = match self {
            OptError::Core(c) => return OptError::Core(c.located(outer)),
            e => e,
        };
        match &mut e {
            OptError::Core(_) => {}
            OptError::DegreeTooLow { what, .. }
            | OptError::DegeneratePolygon { what, .. }
            | OptError::NoFreeWeights { what }
            | OptError::TooManyFreeWeights { what, .. }
            | OptError::BadSettings { what, .. }
            | OptError::Solver { what, .. }
            | OptError::NotFinite { what, .. } => *what = std::mem::take(what).under(outer),
        }
        e
    }
}

/// `Err(NotFinite)` naming `quantity` unless every value is finite.
pub(crate) fn check_finite(values: &[f64], quantity: &str, what: &ElementPath) -> Result<()> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(OptError::NotFinite {
            what: what.clone(),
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
