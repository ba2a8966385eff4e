//! # ratbez-opt
//!
//! Fairing by weights: the control points stay where the designer put them, the weights move to minimise a
//! fairness criterion of Bonneau 1993 (bending, stiffness, their integrals; the plate and twist criteria of
//! patches).
//!
//! ```
//! use ratbez_opt::prelude::*;
//!
//! let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
//! let segment = RationalBezier::new(vec![p(0.0, 0.0), p(1.0, 2.0), p(3.0, 2.0), p(4.0, 0.0)], vec![1.0, 3.0, 0.2, 1.0])?;
//! let (faired, report) = fair_segment(&segment, Criterion::stiffness())?;
//! println!("{} → {} in {} iterations: weights {:?}", report.before, report.after, report.iterations, faired.weights());
//! assert!(report.is_verified_minimum() && report.after < report.before);
//! # Ok::<(), OptError>(())
//! ```
//!
//! [`fair_segment`] and [`fair_curve`] take a typed [`Criterion`] or [`Fairing`] (bounds, fixed weights,
//! G2 joints); [`fair_segment_with`] and [`fair_curve_with`] take the document's [`FairingSpec`], solve
//! options and the element's location for errors; [`document::DocumentFairing`] fairs a whole document.
//! Patches are faired by [`surface::fair_patch`] and [`surface::fair_surface`].
//!
//! Underneath, criteria are exact functions of the free weights ([`objective::Objective`]) with gradients
//! and Hessians from second-order forward differentiation ([`jet`]); closed forms where the thesis has them
//! ([`curve::fair_bending`]); the solver is a trust-region Newton method in log-weights run by argmin
//! ([`solve`]), within bounds on the weights ([`bounds`]).
//!
//! Segments are faired independently: G1 continuity at a junction depends only on the control points, so
//! it survives any weights; C1 (equal derivative vectors) generally does not, since the end derivative
//! X'(u0) = (n/h)(ω1/ω0)(b1 − b0) changes with the weights — except for `bending`, whose chain form keeps
//! a C1 polygon C1.
//!
//! [`FairingSpec`]: ratbez_core::document::FairingSpec

// The numeric kernels index several arrays with one loop variable (points[i][q], dp[k][j][q]); iterator
// chains would hide the formulas they implement.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod basis;
pub mod bounds;
pub mod bspline;
pub mod curve;
pub mod document;
pub mod error;
mod factor;
mod fair;
pub mod jet;
pub mod objective;
pub mod params;
pub mod report;
pub mod solve;
pub mod surface;
mod trust_step;
mod typed;

pub use curve::CurveReport;
pub use error::{OptError, Result};
pub use fair::{
    energy_curve_each, energy_curve_with, energy_segment_with, fair_curve_observed, fair_curve_with, fair_segment_with,
    refair_segment, segment_criterion,
};
pub use params::{EndFactors, Stiffness, TwoParameters};
pub use ratbez_core::document::{At, Continuity, Criterion, Fairing};
pub use report::{ActiveBound, FairingReport, Outcome};
pub use solve::{minimise, minimise_from, Side, SolveOptions, WeightBounds};
pub use typed::{energy_curve, energy_segment, fair_curve, fair_segment};

/// The common types: `use ratbez_opt::prelude::*;` to build curves and patches and fair them.
pub mod prelude {
    pub use crate::document::DocumentFairing;
    pub use crate::surface::{fair_patch, fair_surface};
    pub use crate::{
        energy_curve, energy_segment, fair_curve, fair_segment, At, Continuity, Criterion, CurveReport, Fairing,
        FairingReport, OptError, Outcome, SolveOptions,
    };
    pub use ratbez_core::curve::{CompositeCurve, ParamCurve, RationalBezier};
    pub use ratbez_core::document::Document;
    pub use ratbez_core::patch::{TensorPatch, TrianglePatch};
    pub use ratbez_core::DVec3;
}
