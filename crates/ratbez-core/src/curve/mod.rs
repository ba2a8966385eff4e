//! Curves: the [`ParamCurve`] trait with its differential geometry, rational Bézier segments, operations on
//! them, reparametrisations and composite curves with their joint report.

mod analysis;
mod composite;
mod extrema;
mod frame;
mod inflection;
mod joints;
mod ops;
mod reparam;
mod segment;

pub use analysis::{curve_analysis, segment_analysis};
pub use composite::CompositeCurve;
pub use extrema::CurvatureExtremum;
pub use frame::{collinear, plane_normal, Frame};
pub use inflection::Inflection;
pub use joints::{Joint, JointTolerances};
pub use ops::Aabb;
pub use reparam::Reparametrisation;
pub(crate) use segment::project;
pub use segment::RationalBezier;

use glam::DVec3;

/// A parametric curve X(t), t in [0, 1], with derivatives of every order.
///
/// Implementors provide [`ParamCurve::derivatives`]; everything else (frame, curvature, torsion) is derived
/// from the first three derivatives, so it holds for any regular parametrisation.
pub trait ParamCurve {
    /// X(t), X'(t), …, X^(order)(t), derivatives with respect to t.
    fn derivatives(&self, t: f64, order: usize) -> Vec<DVec3>;

    /// X(t).
    fn eval(&self, t: f64) -> DVec3 {
        self.derivatives(t, 0)[0]
    }

    /// [X, X', X'', X'''] at t.
    fn d3(&self, t: f64) -> [DVec3; 4] {
        let d = self.derivatives(t, 3);
        [d[0], d[1], d[2], d[3]]
    }

    /// Frenet frame, curvature and torsion at t (see [`Frame`]).
    fn frame(&self, t: f64) -> Frame {
        Frame::from_derivatives(&self.d3(t))
    }

    /// Curvature κ = ‖X'×X''‖ / ‖X'‖³ (thesis §1.1); 0 where X' = 0 is not defined and gives NaN.
    fn curvature(&self, t: f64) -> f64 {
        self.frame(t).curvature
    }

    /// Torsion τ = det(X', X'', X''') / ‖X'×X''‖²; NaN where the curvature vanishes.
    fn torsion(&self, t: f64) -> f64 {
        self.frame(t).torsion
    }
}
