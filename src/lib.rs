//! # ratbez
//!
//! Variational design of rational Bézier curves and surfaces (Bonneau 1993): the designer places the control
//! points, ratbez chooses the weights that make the shape fairest.
//!
//! ```
//! use ratbez::prelude::*;
//!
//! let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
//! let segment = RationalBezier::new(vec![p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)], vec![1.0, 3.0, 0.2, 1.0])?;
//! let (faired, report) = fair_segment(&segment, Criterion::stiffness())?;
//! assert!(report.is_verified_minimum() && report.after < report.before);
//! assert_eq!(faired.points(), segment.points()); // the points stay, the weights move
//! # Ok::<(), OptError>(())
//! ```
//!
//! The facade re-exports the three library crates: [`geom`] (`ratbez-core`: curves, patches, their
//! differential geometry, the document), [`fair`] (`ratbez-opt`: criteria, the solver, fairing of segments,
//! curves, patches and documents) and [`exchange`] (`ratbez-exchange`: STEP, IGES, DXF, SVG); [`prelude`]
//! has the common types. With the default `cli` feature the package also builds the `ratbez` command line;
//! `default-features = false` leaves out its dependencies.

pub use ratbez_core as geom;
pub use ratbez_exchange as exchange;
pub use ratbez_opt as fair;

/// The common types: `use ratbez::prelude::*;` to build curves, patches and documents, fair them and read
/// or write CAD files.
pub mod prelude {
    pub use ratbez_exchange::{export, import, Format};
    pub use ratbez_opt::prelude::*;
}

/// The `ratbez` command line, as a library so tests can drive it in-process (feature `cli`).
#[cfg(feature = "cli")]
#[doc(hidden)]
pub mod cli;

/// The README's examples run as doc-tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
