//! The continuity report at a junction of two segments (MIT 13.472, lecture 4, §4.4.3-4.4.4).
//!
//! With A the left segment at its end and B the right one at its start, derivatives with respect to the
//! global parameter u (so that the knot spacing h_i enters exactly as in (4.6) and (4.7)):
//! - G0: A(1) = B(0);
//! - G1: G0 and the unit tangents agree (A' = λB' with λ > 0);
//! - G2: G1 and the curvature vectors κN agree. This is MIT 13.472's B'' = (α2/α1)² A'' + μ A': projecting
//!   out the tangent, (X'×X'')×X'/‖X'‖⁴ = κN is the same for both sides exactly when that relation holds;
//! - C1: A'(u_i) = B'(u_i); C2: C1 and A''(u_i) = B''(u_i). For polynomial segments of degree n these are
//!   (4.6) and (4.7) in terms of the control points.

use glam::DVec3;

use super::RationalBezier;

/// Tolerances of the joint report (relative quantities are relative to the larger side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTolerances {
    /// Largest accepted gap between the end points, absolute.
    pub position: f64,
    /// Largest accepted angle between the tangents, radians.
    pub angle: f64,
    /// Largest accepted relative difference of derivatives (C1, C2) and curvature vectors (G2).
    pub relative: f64,
}

impl Default for JointTolerances {
    fn default() -> Self {
        JointTolerances { position: 1e-9, angle: 1e-7, relative: 1e-7 }
    }
}

/// The report at one junction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Junction between segment `index` and the next (the first, at the seam of a closed curve).
    pub index: usize,
    /// Global parameter of the junction (the end of segment `index`).
    pub knot: f64,
    /// ‖A(1) − B(0)‖.
    pub position_gap: f64,
    /// Angle between the tangents, radians.
    pub tangent_angle: f64,
    /// ‖A' − B'‖ / max(‖A'‖, ‖B'‖).
    pub first_derivative_gap: f64,
    /// ‖A'' − B''‖ / max(‖A''‖, ‖B''‖) (0 when both vanish).
    pub second_derivative_gap: f64,
    /// ‖κN_A − κN_B‖ / max(κ_A, κ_B) (0 when both curvatures vanish).
    pub curvature_gap: f64,
    /// Curvatures on both sides.
    pub curvature: [f64; 2],
    /// The segments meet (position gap within tolerance).
    pub g0: bool,
    /// The tangent directions agree.
    pub g1: bool,
    /// G1, and the curvature vectors agree.
    pub g2: bool,
    /// The first derivatives agree (with respect to the global parameter).
    pub c1: bool,
    /// C1, and the second derivatives agree.
    pub c2: bool,
}

fn rel_gap(a: DVec3, b: DVec3) -> f64 {
    let m = a.length().max(b.length());
    if m == 0.0 {
        0.0
    } else {
        (a - b).length() / m
    }
}

/// κN = (X'×X'')×X' / ‖X'‖⁴.
fn curvature_vector(d1: DVec3, d2: DVec3) -> DVec3 {
    let s2 = d1.length_squared();
    d1.cross(d2).cross(d1) / (s2 * s2)
}

impl Joint {
    /// The report at the junction of `a`'s end and `b`'s start, numbered `index`.
    pub fn between(index: usize, a: &RationalBezier, b: &RationalBezier, tol: &JointTolerances) -> Joint {
        joint(index, a, b, tol)
    }
}

pub(crate) fn joint(index: usize, a: &RationalBezier, b: &RationalBezier, tol: &JointTolerances) -> Joint {
    let da = a.eval_d3_u(1.0);
    let db = b.eval_d3_u(0.0);
    let position_gap = da[0].distance(db[0]);
    // atan2(|a×b|, a·b) keeps full precision for nearly parallel tangents (acos does not).
    let tangent_angle = da[1].cross(db[1]).length().atan2(da[1].dot(db[1]));
    let tangent_angle = if tangent_angle.is_finite() { tangent_angle } else { std::f64::consts::PI };
    let first_derivative_gap = rel_gap(da[1], db[1]);
    let second_derivative_gap = rel_gap(da[2], db[2]);
    let (ka, kb) = (curvature_vector(da[1], da[2]), curvature_vector(db[1], db[2]));
    let curvature_gap = rel_gap(ka, kb);
    let g0 = position_gap <= tol.position;
    let g1 = g0 && tangent_angle <= tol.angle;
    let g2 = g1 && curvature_gap <= tol.relative;
    let c1 = g0 && first_derivative_gap <= tol.relative;
    let c2 = c1 && second_derivative_gap <= tol.relative;
    Joint {
        index,
        knot: a.interval()[1],
        position_gap,
        tangent_angle,
        first_derivative_gap,
        second_derivative_gap,
        curvature_gap,
        curvature: [ka.length(), kb.length()],
        g0,
        g1,
        g2,
        c1,
        c2,
    }
}
