//! # ratbez-opt
//!
//! Fairing by weights: the control points stay where the designer put them, the weights move. Criteria are
//! exact functions of the free weights ([`criterion::Criterion`]) with gradients and Hessians from
//! second-order forward differentiation ([`jet`]); closed forms where the thesis has them
//! ([`curve::fair_bending`]); the solver is a trust-region Newton method in log-weights run by argmin
//! ([`solve`]). [`fair`] ties them to the document's `fairing` settings.
//!
//! Segments are faired independently: G1 continuity at a junction depends only on the control points, so
//! it survives any weights; C1 (equal derivative vectors) generally does not, since the end derivative
//! X'(u0) = (n/h)(ω1/ω0)(b1 − b0) changes with the weights — except for `bending`, whose chain form keeps
//! a C1 polygon C1.

// The numeric kernels index several arrays with one loop variable (points[i][q], dp[k][j][q]); iterator
// chains would hide the formulas they implement.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod basis;
pub mod bounds;
pub mod criterion;
pub mod curve;
pub mod error;
mod factor;
pub mod fair;
pub mod jet;
pub mod params;
pub mod report;
pub mod solve;
pub mod surface;
mod trust_step;

pub use error::{OptError, Result};
pub use fair::{
    energy_curve, energy_curve_each, energy_segment, fair_curve, fair_curve_observed, fair_segment, refair_segment,
};
pub use params::{EndFactors, Stiffness, TwoParameters};
pub use report::{ActiveBound, FairingReport, Outcome};
pub use solve::{minimise, minimise_from, Side, SolveOptions, WeightBounds};
