//! The one error type of `ratbez-core`.

use thiserror::Error;

/// Everything that can go wrong when geometry or a document enters the library.
///
/// Every variant names the element that is wrong, so that a caller (the CLI, the editor) can show the user
/// exactly which point, weight or segment to fix.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CoreError {
    /// A curve needs at least two control points (degree ≥ 1).
    #[error("{what}: degree must be at least {min}, got {got}")]
    DegreeTooLow { what: String, min: usize, got: usize },
    /// Control points and weights must come in equal numbers.
    #[error("{what}: {points} control points but {weights} weights")]
    LengthMismatch { what: String, points: usize, weights: usize },
    /// A coordinate is NaN or infinite.
    #[error("{what}: point {index} has a non-finite coordinate")]
    NonFinitePoint { what: String, index: usize },
    /// A weight is NaN, infinite, zero or negative.
    #[error("{what}: weight {index} is {value}; weights must be finite and > 0")]
    BadWeight { what: String, index: usize, value: f64 },
    /// A parameter interval must be finite with u0 < u1.
    #[error("{what}: interval [{u0}, {u1}] must be finite with u0 < u1")]
    BadInterval { what: String, u0: f64, u1: f64 },
    /// A parameter value outside the domain, or not finite.
    #[error("{what}: parameter {value} is outside [{lo}, {hi}]")]
    ParameterOutOfRange { what: String, value: f64, lo: f64, hi: f64 },
    /// Segments of a composite curve must meet and their intervals must follow each other.
    #[error("{what}: {reason}")]
    BadComposite { what: String, reason: String },
    /// Input that is geometrically degenerate for the requested operation.
    #[error("{what}: {reason}")]
    Degenerate { what: String, reason: String },
    /// An iterative method inside the geometry code did not reach its tolerance.
    #[error("{what}: {reason}")]
    NoConvergence { what: String, reason: String },
    /// The document could not be parsed (syntax, unknown field, wrong type); the message names the field.
    #[error("document: {0}")]
    Parse(String),
    /// The document parsed but a value in it is not acceptable.
    #[error("{path}: {reason}")]
    Invalid { path: String, reason: String },
    /// Reading or writing a file failed.
    #[error("{path}: {reason}")]
    Io { path: String, reason: String },
}

/// Shorthand for results of this crate.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;
