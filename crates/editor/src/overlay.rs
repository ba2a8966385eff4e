//! The thesis' offset drawings: X(u) + f(u) N(u) with f the curvature (the classic comb), the local bending
//! energy κ²‖X'‖ (ch. 2 figures) or the stiffness density α‖X''‖² + β‖X'''‖² (ch. 3 figures), drawn as teeth
//! plus their envelope. N is the in-plane normal turned towards the centre of curvature, so teeth flip side at
//! inflections like the thesis' figures.

use ratbez_core::curve::{Frame, RationalBezier};
use ratbez_core::DVec3;

/// Which density the teeth show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OffsetMode {
    /// κ (signed: the comb).
    Curvature,
    /// κ²‖X'‖.
    BendingEnergy,
    /// α‖X''‖² + β‖X'''‖².
    Stiffness { alpha: f64, beta: f64 },
}

/// The density f at local t (derivatives with respect to the segment's parameter u).
pub fn density(seg: &RationalBezier, t: f64, plane: DVec3, mode: OffsetMode) -> f64 {
    let d = seg.eval_d3_u(t);
    match mode {
        OffsetMode::Curvature => Frame::signed_curvature(&d, plane).abs(),
        OffsetMode::BendingEnergy => d[1].cross(d[2]).length_squared() / d[1].length().powi(5),
        OffsetMode::Stiffness { alpha, beta } => alpha * d[2].length_squared() + beta * d[3].length_squared(),
    }
}

/// Teeth (base, tip) at `samples + 1` uniform parameters: tip = X + scale · f · N, N towards the centre of
/// curvature in the plane with normal `plane` (the in-plane normal where the curve is straight).
pub fn teeth(seg: &RationalBezier, plane: DVec3, mode: OffsetMode, scale: f64, samples: usize) -> Vec<(DVec3, DVec3)> {
    (0..=samples)
        .map(|k| {
            let t = k as f64 / samples.max(1) as f64;
            let d = seg.eval_d3_u(t);
            let n = Frame::in_plane_normal(&d, plane);
            let side = if Frame::signed_curvature(&d, plane) < 0.0 { -1.0 } else { 1.0 };
            let f = density(seg, t, plane, mode);
            let tip = d[0] + n * (side * scale * f);
            (d[0], if tip.is_finite() { tip } else { d[0] })
        })
        .collect()
}
