//! The one error type of `ratbez-core`.

use std::sync::Arc;

use thiserror::Error;

use crate::path::ElementPath;

/// Everything that can go wrong when geometry or a document enters the library.
///
/// Every variant names the element that is wrong (an [`ElementPath`]), so that a caller (the CLI, the
/// editor) can show the user exactly which point, weight or segment to fix. The same failure is the same
/// variant for curves, tensor patches and triangles.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum CoreError {
    /// Too few control points for the element (a curve needs degree ≥ 1).
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::RationalBezier};
    /// let e = RationalBezier::new(vec![DVec3::ZERO], vec![1.0]).unwrap_err();
    /// assert!(matches!(e, CoreError::DegreeTooLow { min: 1, got: 0, .. }));
    /// assert_eq!(e.to_string(), "segment: degree must be at least 1, got 0");
    /// ```
    #[error("{what}: degree must be at least {min}, got {got}")]
    DegreeTooLow {
        /// The element.
        what: ElementPath,
        /// The least degree accepted.
        min: usize,
        /// The degree given.
        got: usize,
    },
    /// A degree above the largest ratbez accepts ([`crate::limits`]).
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::RationalBezier};
    /// let e = RationalBezier::polynomial(vec![DVec3::ZERO; 42]).unwrap_err();
    /// assert!(matches!(e, CoreError::DegreeTooHigh { max: 40, got: 41, .. }));
    /// ```
    #[error("{what}: degree {got} is above the largest {kind} degree ratbez accepts, {max}")]
    DegreeTooHigh {
        /// The element's points.
        what: ElementPath,
        /// `curve`, `tensor-patch` or `triangle`.
        kind: &'static str,
        /// The largest degree accepted.
        max: usize,
        /// The degree given.
        got: usize,
    },
    /// Control points and weights must come in equal numbers.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::RationalBezier};
    /// let e = RationalBezier::new(vec![DVec3::ZERO, DVec3::X], vec![1.0]).unwrap_err();
    /// assert!(matches!(e, CoreError::LengthMismatch { points: 2, weights: 1, .. }));
    /// ```
    #[error("{what}: {points} control points but {weights} weights")]
    LengthMismatch {
        /// The element.
        what: ElementPath,
        /// How many points.
        points: usize,
        /// How many weights.
        weights: usize,
    },
    /// A coordinate is NaN or infinite.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::RationalBezier};
    /// let e = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::NAN]).unwrap_err();
    /// assert_eq!(e.to_string(), "segment.points[1]: coordinates must be finite");
    /// ```
    #[error("{what}: coordinates must be finite")]
    NonFinitePoint {
        /// The point.
        what: ElementPath,
    },
    /// A coordinate beyond [`crate::limits::MAX_COORDINATE`].
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::RationalBezier};
    /// let e = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::X * 1e200]).unwrap_err();
    /// assert!(matches!(e, CoreError::CoordinateTooLarge { .. }));
    /// ```
    #[error("{what}: coordinate {} is beyond ±{} (the limit of ratbez)", show(*.value), show(*.limit))]
    CoordinateTooLarge {
        /// The point.
        what: ElementPath,
        /// Its largest |coordinate|.
        value: f64,
        /// The limit, [`crate::limits::MAX_COORDINATE`].
        limit: f64,
    },
    /// A weight that is not finite and positive, or weights of one element too far apart to compute with.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::RationalBezier};
    /// let e = RationalBezier::new(vec![DVec3::ZERO, DVec3::X], vec![1.0, 0.0]).unwrap_err();
    /// assert_eq!(e.to_string(), "segment.weights[1]: weight is 0; weights must be finite and > 0");
    /// ```
    #[error("{what}: {reason}")]
    BadWeight {
        /// The weight.
        what: ElementPath,
        /// What is wrong with it.
        reason: String,
    },
    /// A parameter interval [u0, u1] that is not finite and increasing, or beyond the limits.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::RationalBezier};
    /// let e = RationalBezier::with_interval(vec![DVec3::ZERO, DVec3::X], vec![1.0; 2], [1.0, 1.0]).unwrap_err();
    /// assert_eq!(e.to_string(), "segment.interval: [1, 1] must be finite with u0 < u1");
    /// ```
    #[error("{what}: {reason}")]
    BadInterval {
        /// The interval.
        what: ElementPath,
        /// What is wrong with it.
        reason: String,
    },
    /// A parameter value outside the domain, or not finite.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::{CompositeCurve, RationalBezier}};
    /// let s = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::X]).unwrap();
    /// let c = CompositeCurve::new(vec![s], false).unwrap();
    /// assert!(matches!(c.locate(2.0), Err(CoreError::ParameterOutOfRange { .. })));
    /// ```
    #[error("{what}: parameter {value} is outside [{lo}, {hi}]")]
    ParameterOutOfRange {
        /// The element whose domain it is.
        what: ElementPath,
        /// The parameter given.
        value: f64,
        /// Start of the domain.
        lo: f64,
        /// End of the domain.
        hi: f64,
    },
    /// Segments of a composite curve must meet and their intervals must follow each other.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, curve::{CompositeCurve, RationalBezier}};
    /// let a = RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::X]).unwrap();
    /// let b = RationalBezier::with_interval(vec![DVec3::Y, DVec3::ONE], vec![1.0; 2], [1.0, 2.0]).unwrap();
    /// assert!(matches!(CompositeCurve::new(vec![a, b], false), Err(CoreError::BadComposite { .. })));
    /// ```
    #[error("{what}: {reason}")]
    BadComposite {
        /// The segment that does not follow.
        what: ElementPath,
        /// How it fails to.
        reason: String,
    },
    /// Input that is geometrically degenerate for the requested operation.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, DVec3, poly::LagrangeCurve};
    /// let e = LagrangeCurve::new(vec![0.0, 0.0], vec![DVec3::ZERO, DVec3::X]).unwrap_err();
    /// assert!(matches!(e, CoreError::Degenerate { .. }));
    /// ```
    #[error("{what}: {reason}")]
    Degenerate {
        /// The element.
        what: ElementPath,
        /// Why it is degenerate.
        reason: String,
    },
    /// An iterative method inside the geometry code did not reach its tolerance (the two-point
    /// reparametrisation's bracket for ρ, |ln ρ| ≤ 4096: a guard, reached by no input within the limits
    /// of ratbez that the tests or the fuzzer have found).
    ///
    /// ```
    /// # use ratbez_core::{CoreError, ElementPath};
    /// let e = CoreError::NoConvergence { what: ElementPath::element("segment"), reason: "no bracket for ρ".into() };
    /// assert_eq!(e.to_string(), "segment: no bracket for ρ");
    /// ```
    #[error("{what}: {reason}")]
    NoConvergence {
        /// The element.
        what: ElementPath,
        /// What did not converge.
        reason: String,
    },
    /// An index that names no element.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, document::Document};
    /// let doc = Document::from_json(r#"{ "ratbez": 1, "curves": [] }"#).unwrap();
    /// assert_eq!(doc.composite(3).unwrap_err().to_string(), "curves[3]: no such curve");
    /// ```
    #[error("{what}: no such {kind}")]
    NoSuchElement {
        /// The index asked for.
        what: ElementPath,
        /// `curve`, `surface`, `segment`, `patch`.
        kind: &'static str,
    },
    /// The document could not be parsed (syntax, unknown field, wrong type); the message names the field.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, document::Document};
    /// let e = Document::from_json(r#"{ "ratbez": 1, "curvs": [] }"#).unwrap_err();
    /// assert!(matches!(e, CoreError::Parse { .. }));
    /// assert!(std::error::Error::source(&e).is_some());
    /// ```
    #[error("document: {reason}")]
    Parse {
        /// The field and what is wrong there.
        reason: String,
        /// The JSON error, where there is one.
        #[source]
        source: Option<Arc<serde_json::Error>>,
    },
    /// The document parsed but a value in it is not acceptable.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, document::Document};
    /// let e = Document::from_json(r#"{ "ratbez": 1, "curves": [{ "name": "c",
    ///     "segments": [{ "points": [[0, 0, 0, 0]], "weights": [1] }] }] }"#).unwrap_err();
    /// assert!(matches!(e, CoreError::Invalid { .. }));
    /// ```
    #[error("{path}: {reason}")]
    Invalid {
        /// The value.
        path: ElementPath,
        /// What is wrong with it.
        reason: String,
    },
    /// Reading or writing a file failed; `path` is the file that actually failed.
    ///
    /// ```
    /// # use ratbez_core::{CoreError, document::read_document};
    /// let e = read_document(std::path::Path::new("/no/such/file.json")).unwrap_err();
    /// assert!(matches!(e, CoreError::Io { source: Some(_), .. }));
    /// ```
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// What failed.
        reason: String,
        /// The operating system's error, where there is one.
        #[source]
        source: Option<Arc<std::io::Error>>,
    },
    /// Any of the above, in a document read from `file`.
    ///
    /// ```
    /// # use ratbez_core::CoreError;
    /// let e = CoreError::Invalid { path: ratbez_core::ElementPath::curve(0, "c"), reason: "bad".into() };
    /// assert_eq!(e.in_file(std::path::Path::new("a.json")).to_string(), r#"a.json: curves[0] "c": bad"#);
    /// ```
    #[error("{file}: {source}")]
    InFile {
        /// The file the document came from.
        file: String,
        /// The error inside it.
        #[source]
        source: Box<CoreError>,
    },
}

impl CoreError {
    /// The same error, naming the file it came from (I/O errors already name it).
    pub fn in_file(self, file: &std::path::Path) -> CoreError {
        match self {
            e @ (CoreError::Io { .. } | CoreError::InFile { .. }) => e,
            e => CoreError::InFile { file: file.display().to_string(), source: Box::new(e) },
        }
    }

    /// The same error placed under `outer`, for errors raised by operations that do not know where their
    /// input came from (`segment.weights[1]: …` becomes `curves[0] "c".segments[2].weights[1]: …`).
    pub fn located(self, outer: &ElementPath) -> CoreError {
        let mut e = self;
        if let Some(p) = e.path_mut() {
            *p = std::mem::take(p).under(outer);
        }
        e
    }

    fn path_mut(&mut self) -> Option<&mut ElementPath> {
        use CoreError::*;
        match self {
            DegreeTooLow { what, .. }
            | DegreeTooHigh { what, .. }
            | LengthMismatch { what, .. }
            | NonFinitePoint { what }
            | CoordinateTooLarge { what, .. }
            | BadWeight { what, .. }
            | BadInterval { what, .. }
            | ParameterOutOfRange { what, .. }
            | BadComposite { what, .. }
            | Degenerate { what, .. }
            | NoConvergence { what, .. }
            | NoSuchElement { what, .. }
            | Invalid { path: what, .. } => Some(what),
            InFile { .. } | Parse { .. } | Io { .. } => None,
        }
    }

    /// A parse error with no JSON error behind it.
    pub(crate) fn parse(reason: impl Into<String>) -> CoreError {
        CoreError::Parse { reason: reason.into(), source: None }
    }
}

/// A number as a person reads it in a message: plain in the everyday range, with an exponent outside it
/// (Rust's `{}` writes 1e-300 with 300 digits).
pub fn show(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-6..1e15).contains(&a) || !a.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;
