//! The thesis' offset drawings: X(u) + f(u) N(u) with f the curvature (the classic comb), the local bending
//! energy κ²‖X'‖ (ch. 2 figures) or the stiffness density α‖X''‖² + β‖X'''‖² (ch. 3 figures), drawn as teeth
//! plus their envelope. N is the principal normal (towards the centre of curvature, in the osculating
//! plane), so teeth flip side at inflections of a planar curve like the thesis' figures; where κ = 0 it is
//! the in-plane normal of the view plane.

use ratbez_core::curve::{Frame, RationalBezier};
use ratbez_core::DVec3;

/// Which density the teeth show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OffsetMode {
    /// κ (the comb).
    Curvature,
    /// κ²‖X'‖.
    BendingEnergy,
    /// α‖X''‖² + β‖X'''‖².
    Stiffness { alpha: f64, beta: f64 },
}

/// The density f at local t (derivatives with respect to the segment's parameter u).
pub fn density(seg: &RationalBezier, t: f64, mode: OffsetMode) -> f64 {
    density_of(&seg.eval_d3_u(t), mode)
}

fn density_of(d: &[DVec3; 4], mode: OffsetMode) -> f64 {
    match mode {
        OffsetMode::Curvature => d[1].cross(d[2]).length() / d[1].length().powi(3),
        OffsetMode::BendingEnergy => d[1].cross(d[2]).length_squared() / d[1].length().powi(5),
        OffsetMode::Stiffness { alpha, beta } => alpha * d[2].length_squared() + beta * d[3].length_squared(),
    }
}

/// The offset direction N at a sample: the principal normal, or the in-plane normal of `plane` where the
/// curve is straight there.
fn offset_normal(d: &[DVec3; 4], plane: DVec3) -> DVec3 {
    let f = Frame::from_derivatives(d);
    if f.normal.is_finite() {
        f.normal
    } else {
        let n = Frame::in_plane_normal(d, plane);
        if n.is_finite() {
            n
        } else {
            DVec3::ZERO
        }
    }
}

/// One segment sampled for drawing at `samples + 1` uniform parameters: the curve points and, at each, the
/// offset vector f·N (a tooth is X → X + scale·f·N, so changing the scale needs no resampling).
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentSamples {
    pub points: Vec<DVec3>,
    pub offsets: Vec<DVec3>,
}

impl SegmentSamples {
    pub fn new(seg: &RationalBezier, plane: DVec3, mode: OffsetMode, samples: usize) -> Self {
        let samples = samples.max(1);
        let mut points = Vec::with_capacity(samples + 1);
        let mut offsets = Vec::with_capacity(samples + 1);
        for k in 0..=samples {
            let d = seg.eval_d3_u(k as f64 / samples as f64);
            let v = offset_normal(&d, plane) * density_of(&d, mode);
            points.push(d[0]);
            offsets.push(if v.is_finite() { v } else { DVec3::ZERO });
        }
        SegmentSamples { points, offsets }
    }

    /// The teeth (base, tip) at `scale`.
    pub fn teeth(&self, scale: f64) -> impl Iterator<Item = (DVec3, DVec3)> + '_ {
        self.points.iter().zip(&self.offsets).map(move |(p, o)| (*p, *p + *o * scale))
    }
}

/// Teeth (base, tip) at `samples + 1` uniform parameters: tip = X + scale · f · N.
pub fn teeth(seg: &RationalBezier, plane: DVec3, mode: OffsetMode, scale: f64, samples: usize) -> Vec<(DVec3, DVec3)> {
    SegmentSamples::new(seg, plane, mode, samples).teeth(scale).collect()
}
