//! # ratbez-core
//!
//! The geometry of ratbez: rational Bézier segments of any degree in 3-D with exact derivatives and their
//! differential geometry, composite curves with a continuity report, the polynomial toolkit (monomial,
//! Hermite, B-spline, natural spline, Lagrange) and the JSON document model.
//!
//! ```
//! use glam::DVec3;
//! use ratbez_core::curve::{ParamCurve, RationalBezier};
//!
//! // A quarter circle of radius 1: weights 1, √2/2, 1.
//! let arc = RationalBezier::new(
//!     vec![DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
//!     vec![1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0],
//! ).unwrap();
//! assert!((arc.curvature(0.3) - 1.0).abs() < 1e-12);
//! ```

// Numeric kernels index several arrays with one loop variable (bu[a][i], homog[i * (n + 1) + j]);
// iterator chains would hide the formulas.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod bernstein;
pub mod bspline;
pub mod curve;
pub mod document;
pub mod error;
pub mod gauss;
pub mod limits;
/// The workspace's per-element parallel loop, shared by its crates; not part of the API.
#[doc(hidden)]
pub mod parallel;
pub mod patch;
pub mod path;
pub mod poly;
/// Test support for the workspace's tests (feature `testing`); not part of the API.
#[cfg(any(test, feature = "testing"))]
#[doc(hidden)]
pub mod testing;
pub mod trim;

pub use error::{CoreError, Result};
pub use glam::{DVec2, DVec3, DVec4};
pub use path::{ElementPath, PathStep};
