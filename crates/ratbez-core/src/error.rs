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
    /// Reading or writing a file failed; `path` is the file that actually failed.
    #[error("{path}: {reason}")]
    Io { path: String, reason: String },
    /// Any of the above, in a document read from `file`.
    #[error("{file}: {source}")]
    InFile {
        file: String,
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

    /// The same error with `path` in front of the element it names, for errors raised by operations that
    /// do not know where their input came from (`standard form: …` becomes `curves[0] "c".segments[2]:
    /// standard form: …`).
    pub fn located(self, path: &str) -> CoreError {
        let pre = |what: String| {
            if what.starts_with(path) {
                return what;
            }
            // The default names of unnamed constructors stand for the element itself.
            for generic in ["segment", "patch", "triangle"] {
                if let Some(rest) = what.strip_prefix(generic) {
                    if rest.is_empty() || rest.starts_with(['.', ' ']) {
                        return format!("{path}{rest}");
                    }
                }
            }
            format!("{path}: {what}")
        };
        match self {
            CoreError::DegreeTooLow { what, min, got } => CoreError::DegreeTooLow { what: pre(what), min, got },
            CoreError::LengthMismatch { what, points, weights } => {
                CoreError::LengthMismatch { what: pre(what), points, weights }
            }
            CoreError::NonFinitePoint { what, index } => CoreError::NonFinitePoint { what: pre(what), index },
            CoreError::ParameterOutOfRange { what, value, lo, hi } => {
                CoreError::ParameterOutOfRange { what: pre(what), value, lo, hi }
            }
            CoreError::BadComposite { what, reason } => CoreError::BadComposite { what: pre(what), reason },
            CoreError::Degenerate { what, reason } => CoreError::Degenerate { what: pre(what), reason },
            CoreError::NoConvergence { what, reason } => CoreError::NoConvergence { what: pre(what), reason },
            CoreError::Invalid { path: p, reason } => CoreError::Invalid { path: pre(p), reason },
            e => e,
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;
