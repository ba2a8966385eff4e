//! The one error type of `ratbez-opt`.

use ratbez_core::CoreError;
use ratbez_core::ElementPath;
use thiserror::Error;

/// Everything that can stop a fairing before it produces a result. A solve that runs but does not converge
/// is *not* an error: it returns a report with `converged: false`.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum OptError {
    /// The geometry or the document was rejected by `ratbez-core`.
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3};
    /// # use ratbez_opt::OptError;
    /// let e: OptError = RationalBezier::new(vec![DVec3::ZERO], vec![1.0]).unwrap_err().into();
    /// assert!(matches!(e, OptError::Core(_)));
    /// ```
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The segment's degree leaves no weight for the criterion to move (or is not the degree it needs).
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3, ElementPath};
    /// # use ratbez_opt::{curve::SegmentCriterion, EndFactors, OptError, Stiffness};
    /// let line = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::X]).unwrap();
    /// let e = SegmentCriterion::stiffness_at_ends(&line, Stiffness { alpha: 1.0, beta: 0.0 }, EndFactors::EQUAL, &[],
    ///     &ElementPath::element("segment")).unwrap_err();
    /// assert!(matches!(e, OptError::DegreeTooLow { .. }));
    /// ```
    #[error("{what}: {reason}")]
    DegreeTooLow {
        /// The element.
        what: ElementPath,
        /// What the criterion needs.
        reason: String,
    },
    /// The control polygon is degenerate for the criterion (collinear or coincident points).
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3, ElementPath};
    /// # use ratbez_opt::{curve::SegmentCriterion, OptError};
    /// let flat = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0]).unwrap();
    /// let e = SegmentCriterion::bending_integral(&flat, &[], &ElementPath::element("segment")).unwrap_err();
    /// assert!(matches!(e, OptError::DegeneratePolygon { .. }));
    /// ```
    #[error("{what}: {reason}")]
    DegeneratePolygon {
        /// The element.
        what: ElementPath,
        /// Why the polygon is degenerate.
        reason: String,
    },
    /// Every weight the criterion could move is fixed.
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3, ElementPath};
    /// # use ratbez_opt::{curve::SegmentCriterion, EndFactors, OptError, Stiffness};
    /// let q = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::Y, DVec3::X]).unwrap();
    /// let e = SegmentCriterion::stiffness_at_ends(&q, Stiffness { alpha: 1.0, beta: 0.0 }, EndFactors::EQUAL, &[1],
    ///     &ElementPath::element("segment")).unwrap_err();
    /// assert!(matches!(e, OptError::NoFreeWeights { .. }));
    /// ```
    #[error("{what}: no free weights (all are fixed or eliminated)")]
    NoFreeWeights {
        /// The element.
        what: ElementPath,
    },
    /// More free weights than the exact-derivative evaluator supports ([`crate::objective::MAX_FREE`]).
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3, ElementPath};
    /// # use ratbez_opt::{curve::SegmentCriterion, OptError};
    /// let pts = (0..20).map(|k| DVec3::new(k as f64, (k * k % 7) as f64, 0.0)).collect();
    /// let seg = RationalBezier::polynomial(pts).unwrap();
    /// let e = SegmentCriterion::bending_integral(&seg, &[], &ElementPath::element("segment")).unwrap_err();
    /// assert!(matches!(e, OptError::TooManyFreeWeights { count: 18, max: 16, .. }));
    /// ```
    #[error("{what}: {count} free weights; at most {max} are supported")]
    TooManyFreeWeights {
        /// The element.
        what: ElementPath,
        /// How many weights would be free.
        count: usize,
        /// The most the evaluator supports.
        max: usize,
    },
    /// Settings of the criterion that cannot work (e.g. α = β = 0).
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3, ElementPath};
    /// # use ratbez_opt::{curve::SegmentCriterion, EndFactors, OptError, Stiffness};
    /// let q = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::Y, DVec3::X]).unwrap();
    /// let e = SegmentCriterion::stiffness_at_ends(&q, Stiffness { alpha: 0.0, beta: 0.0 }, EndFactors::EQUAL, &[],
    ///     &ElementPath::element("segment")).unwrap_err();
    /// assert!(matches!(e, OptError::BadSettings { .. }));
    /// ```
    #[error("{what}: {reason}")]
    BadSettings {
        /// The element.
        what: ElementPath,
        /// Which setting and why.
        reason: String,
    },
    /// The solver could not start or failed inside (not a non-convergence, which is reported, not raised).
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3, ElementPath};
    /// # use ratbez_opt::{curve::SegmentCriterion, minimise_from, EndFactors, OptError, SolveOptions, Stiffness};
    /// let q = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::Y, DVec3::X]).unwrap();
    /// let c = SegmentCriterion::stiffness_at_ends(&q, Stiffness { alpha: 1.0, beta: 0.0 }, EndFactors::EQUAL, &[],
    ///     &ElementPath::element("segment")).unwrap();
    /// let e = minimise_from(&c, &[-1.0], &SolveOptions::default()).unwrap_err();
    /// assert!(matches!(e, OptError::Solver { .. }));
    /// ```
    #[error("{what}: solver failed: {reason}")]
    Solver {
        /// The element (`fairing` until a caller locates it).
        what: ElementPath,
        /// What failed.
        reason: String,
    },
    /// A value the result would contain is not representable in f64 (it overflows, or is undefined), so
    /// no number can honestly be reported for it.
    ///
    /// ```
    /// # use ratbez_core::{curve::RationalBezier, DVec3, ElementPath, document::{CriterionName, FairingSpec}};
    /// # use ratbez_opt::{energy_segment_with, OptError};
    /// let pts = vec![DVec3::ZERO, DVec3::new(5e99, 1e99, 0.0), DVec3::new(1e99, 0.0, 0.0)];
    /// let seg = RationalBezier::new(pts, vec![1.0, 1e150, 1.0]).unwrap();
    /// let e = energy_segment_with(&seg, &FairingSpec::new(CriterionName::Stiffness), &ElementPath::element("segment"));
    /// assert!(matches!(e, Err(OptError::NotFinite { .. })));
    /// ```
    #[error("{what}: {reason}")]
    NotFinite {
        /// The element.
        what: ElementPath,
        /// Which value.
        reason: String,
    },
}

impl OptError {
    /// Why the criterion does not apply to the element, when that is what this error says: its degree is too
    /// low, its control polygon is degenerate for the criterion, or it has more free weights than the solver
    /// takes. Such an element is left as it is and reported, and the rest of the document is faired.
    pub fn not_applicable(&self) -> Option<&str> {
        match self {
            OptError::DegreeTooLow { reason, .. } | OptError::DegeneratePolygon { reason, .. } => Some(reason),
            OptError::TooManyFreeWeights { .. } => Some("it has more free weights than the solver takes"),
            _ => None,
        }
    }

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
