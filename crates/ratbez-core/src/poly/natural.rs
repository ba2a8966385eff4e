//! The natural interpolating cubic spline (MIT 13.472, lecture 5, "cardinal or interpolatory splines").
//!
//! Data R_0 … R_{N−1} at uniform parameters; unknown B-spline vertices V_0 … V_{N+1} with
//! V_i + 4V_{i+1} + V_{i+2} = 6R_i (interpolation, i = 0 … N−1) and the natural end conditions
//! V_0 − 2V_1 + V_2 = 0, V_{N−1} − 2V_N + V_{N+1} = 0 (zero second derivative at both ends).
//! Substituting the end conditions into the first and last interpolation rows gives 6V_1 = 6R_0 and
//! 6V_N = 6R_{N−1}, so V_1 and V_N are the end data and the rest is the tridiagonal system
//! V_i + 4V_{i+1} + V_{i+2} = 6R_i, i = 1 … N−2, in V_2 … V_{N−1}, solved by the Thomas algorithm in O(N)
//! (diagonally dominant, so no pivoting is needed).

use glam::DVec3;

use super::UniformCubicBSpline;
use crate::curve::CompositeCurve;
use crate::error::{CoreError, Result};

/// The natural cubic spline through `data` (N ≥ 2 points), as N − 1 cubic Bézier segments on [i, i+1].
pub fn natural_cubic_spline(data: &[DVec3]) -> Result<CompositeCurve> {
    let n = data.len();
    if n < 2 {
        return Err(CoreError::DegreeTooLow {
            what: crate::ElementPath::element("natural spline data"),
            min: 2,
            got: n,
        });
    }
    if let Some(index) = data.iter().position(|p| !p.is_finite()) {
        return Err(CoreError::NonFinitePoint {
            what: crate::ElementPath::element("natural spline data").point(index),
        });
    }
    let mut v = vec![DVec3::ZERO; n + 2];
    v[1] = data[0];
    v[n] = data[n - 1];
    // Unknowns V_2 … V_{N−1}: m = N − 2 of them; row r (0-based) is V_{r+1} + 4V_{r+2} + V_{r+3} = 6R_{r+1}.
    let m = n.saturating_sub(2);
    if m > 0 {
        let mut c = vec![0.0; m];
        let mut d = vec![DVec3::ZERO; m];
        for r in 0..m {
            let mut rhs = 6.0 * data[r + 1];
            if r == 0 {
                rhs -= v[1];
            }
            if r == m - 1 {
                rhs -= v[n];
            }
            let (sub, sup) = (if r > 0 { 1.0 } else { 0.0 }, if r + 1 < m { 1.0 } else { 0.0 });
            let denom = 4.0 - sub * if r > 0 { c[r - 1] } else { 0.0 };
            c[r] = sup / denom;
            d[r] = (rhs - sub * if r > 0 { d[r - 1] } else { DVec3::ZERO }) / denom;
        }
        for r in (0..m).rev() {
            let next = if r + 1 < m { v[r + 3] } else { DVec3::ZERO };
            v[r + 2] = d[r] - c[r] * next;
        }
    }
    v[0] = 2.0 * v[1] - v[2];
    v[n + 1] = 2.0 * v[n] - v[n - 1];
    UniformCubicBSpline::new(v)?.to_composite()
}
