//! The one error type of the interchange crate.

use ratbez_core::CoreError;

/// Everything an import or export can refuse, each naming the file line or entity it is about.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExchangeError {
    /// The file name's extension is not one of the formats.
    #[error("{path}: unknown file format (expected .step/.stp, .igs/.iges, .dxf or .svg)")]
    UnknownFormat {
        /// The file name as given.
        path: String,
    },
    /// The file is not well-formed where the reader stopped (truncated, binary, bad token).
    #[error("{format} line {line}: {reason}")]
    Syntax {
        /// `STEP`, `IGES`, `DXF` or `SVG`.
        format: &'static str,
        /// 1-based line of the file.
        line: usize,
        /// What was wrong.
        reason: String,
    },
    /// An entity is well-formed but its values are not (a missing reference, a weight ≤ 0, knots that
    /// decrease, a wrong attribute type).
    #[error("{entity}: {reason}")]
    Entity {
        /// The entity, as the format numbers it (`#12 B_SPLINE_CURVE_WITH_KNOTS`, `IGES entity 126 at D5`).
        entity: String,
        /// What was wrong.
        reason: String,
    },
    /// A document element that the format cannot take (or whose conversion failed).
    #[error("export of {what}: {reason}")]
    Export {
        /// The element.
        what: String,
        /// Why.
        reason: String,
    },
    /// The imported geometry does not make a valid ratbez document.
    #[error(transparent)]
    Core(#[from] CoreError),
}

impl ExchangeError {
    /// An [`ExchangeError::Entity`].
    pub fn entity(entity: impl Into<String>, reason: impl Into<String>) -> Self {
        ExchangeError::Entity { entity: entity.into(), reason: reason.into() }
    }
    /// An [`ExchangeError::Export`].
    pub fn export(what: impl Into<String>, reason: impl Into<String>) -> Self {
        ExchangeError::Export { what: what.into(), reason: reason.into() }
    }
    /// An [`ExchangeError::Syntax`].
    pub fn syntax(format: &'static str, line: usize, reason: impl Into<String>) -> Self {
        ExchangeError::Syntax { format, line, reason: reason.into() }
    }
}

/// Results of this crate.
pub type Result<T> = std::result::Result<T, ExchangeError>;
