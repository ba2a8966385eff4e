//! Lines and elliptical arcs as exact rational Bézier segments.
//!
//! An arc of the ellipse E(θ) = C + a cos θ X + b sin θ Y from θ0 to θ1 = θ0 + Δ is, for Δ < π, the
//! rational quadratic with end points E(θ0), E(θ1), middle point C + (a cos θm X + b sin θm Y) / cos(Δ/2)
//! (θm = θ0 + Δ/2: the intersection of the end tangents) and middle weight cos(Δ/2): on the unit circle
//! that is the standard quarter-circle construction generalised (the tangent lines meet at distance
//! 1/cos(Δ/2) on the bisector, and w = cos(Δ/2) puts the shoulder point on the circle), and an affine map
//! (the ellipse's axes) keeps a rational curve's form, weights and all. Arcs wider than 120° are split into
//! equal pieces of at most 120°, so the middle weight stays ≥ 1/2. Each piece's interval is its angle range
//! [θ_i, θ_i+1]: the document's curve parameter equals the format's angle at every piece end (inside a
//! piece the rational parameter is not the angle, which no polynomial-over-polynomial can be).

use std::f64::consts::PI;

use glam::DVec3;
use ratbez_core::curve::RationalBezier;

use crate::error::{ExchangeError, Result};

/// An ellipse (or circle, a = b) in the plane through `center` spanned by the unit vectors `x`, `y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Centre.
    pub center: DVec3,
    /// Unit direction of the first axis.
    pub x: DVec3,
    /// Unit direction of the second axis (perpendicular to x).
    pub y: DVec3,
    /// Semi-axis along x.
    pub a: f64,
    /// Semi-axis along y.
    pub b: f64,
}

impl Ellipse {
    /// The point at angle θ.
    pub fn at(&self, t: f64) -> DVec3 {
        self.center + self.a * t.cos() * self.x + self.b * t.sin() * self.y
    }

    /// The arc from `t0` to `t1` (> t0, at most one turn) as rational quadratics of at most 120° each.
    pub fn arc(&self, t0: f64, t1: f64, what: &str) -> Result<Vec<RationalBezier>> {
        let sweep = t1 - t0;
        if !(sweep > 0.0 && sweep <= 2.0 * PI * (1.0 + 1e-12) && self.a > 0.0 && self.b > 0.0) {
            return Err(ExchangeError::entity(
                what,
                format!(
                    "an arc needs positive radii and a sweep in (0, 2π], got radii {}, {} and sweep {sweep}",
                    self.a, self.b
                ),
            ));
        }
        let pieces = (sweep / (2.0 * PI / 3.0) - 1e-9).ceil().max(1.0) as usize;
        let step = sweep / pieces as f64;
        let c = (step / 2.0).cos();
        (0..pieces)
            .map(|i| {
                let (a, b) = (t0 + i as f64 * step, if i + 1 == pieces { t1 } else { t0 + (i + 1) as f64 * step });
                let m = 0.5 * (a + b);
                let mid = self.center + (self.a * m.cos() * self.x + self.b * m.sin() * self.y) / c;
                RationalBezier::with_interval(vec![self.at(a), mid, self.at(b)], vec![1.0, c, 1.0], [a, b])
                    .map_err(|e| ExchangeError::entity(what, e.to_string()))
            })
            .collect()
    }
}

/// The end angle of the counter-clockwise arc from `t0` towards `t1`: t0 + d with d in (0, 2π] (equal
/// angles, or a whole turn apart, give the full turn). Constant time for any finite angles (a loop adding
/// 2π would never end at 1e300).
pub fn ccw_end(t0: f64, t1: f64) -> f64 {
    let tau = 2.0 * PI;
    let d = (t1 - t0).rem_euclid(tau);
    let d = if d <= 1e-12 * tau || tau - d <= 1e-12 * tau { tau } else { d };
    t0 + d
}

/// The straight segment from `a` to `b` with the parameter interval `interval`.
pub fn line(a: DVec3, b: DVec3, interval: [f64; 2], what: &str) -> Result<RationalBezier> {
    if a == b {
        return Err(ExchangeError::entity(what, "a line of zero length"));
    }
    RationalBezier::with_interval(vec![a, b], vec![1.0, 1.0], interval)
        .map_err(|e| ExchangeError::entity(what, e.to_string()))
}
