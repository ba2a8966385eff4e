//! The polynomial toolkit of MIT 13.472 (lectures 4–5): monomial (Ferguson), Hermite–Coons and
//! Bézier forms and their conversions, uniform cubic B-splines, the natural interpolating cubic spline and
//! Lagrange interpolation.

mod bases;
mod bspline;
mod lagrange;
mod natural;

pub use bases::{bezier_matrix, bezier_to_monomial, monomial_to_bezier, HermiteCubic, MonomialCurve, HERMITE_MATRIX};
pub use bspline::UniformCubicBSpline;
pub use lagrange::LagrangeCurve;
pub use natural::natural_cubic_spline;
