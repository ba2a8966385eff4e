//! # ratbez
//!
//! Variational design of rational Bézier curves and surfaces (after G.-P. Bonneau, 1993): the designer
//! places the control points, ratbez chooses the weights that make the shape fairest.
//!
//! This facade re-exports the geometry crate as [`geom`] and the fairing crate as [`fair`].
//!
//! ```
//! use ratbez::geom::curve::{ParamCurve, RationalBezier};
//! use ratbez::geom::DVec3;
//!
//! let c = RationalBezier::new(
//!     vec![DVec3::ZERO, DVec3::new(1.0, 2.0, 0.0), DVec3::new(3.0, 2.0, 0.0), DVec3::new(4.0, 0.0, 0.0)],
//!     vec![1.0, 1.0, 1.0, 20.0],
//! )
//! .unwrap();
//! // Prop. 3.2: the same points with end weights 1 (thesis Fig. 13: weights 1, 0.37, 0.14, 1).
//! let (s, _) = c.standard_form().unwrap();
//! assert!((s.weights()[1] - 0.368).abs() < 1e-3 && (s.weights()[2] - 0.136).abs() < 1e-3);
//! ```

pub use ratbez_core as geom;

/// The `ratbez` command line, as a library so tests can drive it in-process.
#[doc(hidden)]
pub mod cli;
pub use ratbez_exchange as exchange;
pub use ratbez_opt as fair;

/// The README's examples run as doc-tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
