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

/// The arc of the conic A x² + B xy + C y² + D x + E y + F = 0 (in the plane z = `z`) from `p0` to `p2` that
/// turns by less than π, as one rational quadratic on [0, 1] (parabolas, hyperbolas, ellipse arcs): the
/// middle point is where the tangents at the ends meet (the tangent at P is ∇F(P)·(X − P) = 0), and the
/// middle weight puts the curve's t = ½ point on the conic. That point lies on the segment from the chord's
/// midpoint M to P1 at M + s(P1 − M) with s = w/(1 + w) (for weights 1, w, 1, X(½) = (M + wP1)/(1 + w)), so
/// s is the root in (0, 1) of F(M + s(P1 − M)) = 0 and w = s/(1 − s): w = 1 for a parabola, w > 1 for a
/// hyperbola, w < 1 for an ellipse.
pub fn conic_arc(coef: [f64; 6], p0: glam::DVec2, p2: glam::DVec2, z: f64, what: &str) -> Result<RationalBezier> {
    let [a, b, c, d, e, f] = coef;
    let value = |p: glam::DVec2| a * p.x * p.x + b * p.x * p.y + c * p.y * p.y + d * p.x + e * p.y + f;
    let grad = |p: glam::DVec2| glam::DVec2::new(2.0 * a * p.x + b * p.y + d, b * p.x + 2.0 * c * p.y + e);
    let bad = |r: &str| ExchangeError::entity(what, r);
    let scale = coef.iter().fold(0.0f64, |m, x| m.max(x.abs())) * (1.0 + p0.length_squared().max(p2.length_squared()));
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(bad("a conic with no finite non-zero coefficient"));
    }
    if value(p0).abs() > 1e-9 * scale || value(p2).abs() > 1e-9 * scale {
        return Err(bad("the arc's end points are not on the conic"));
    }
    let (g0, g2) = (grad(p0), grad(p2));
    // Tangent lines g·X = g·P: their intersection.
    let det = g0.x * g2.y - g0.y * g2.x;
    if det.abs() <= 1e-12 * g0.length() * g2.length() || p0 == p2 {
        return Err(bad("the end tangents are parallel (an arc of half a turn or more): not one quadratic"));
    }
    let (r0, r2) = (g0.dot(p0), g2.dot(p2));
    let p1 = glam::DVec2::new((r0 * g2.y - g0.y * r2) / det, (g0.x * r2 - r0 * g2.x) / det);
    let m = (p0 + p2) * 0.5;
    let v = p1 - m;
    // F(M + s v) = q2 s² + q1 s + q0.
    let q2 = a * v.x * v.x + b * v.x * v.y + c * v.y * v.y;
    let q1 = grad(m).dot(v);
    let q0 = value(m);
    let roots: Vec<f64> = if q2.abs() <= 1e-14 * (q1.abs() + q0.abs()) {
        vec![-q0 / q1]
    } else {
        let disc = q1 * q1 - 4.0 * q2 * q0;
        if disc < 0.0 {
            return Err(bad("the conic does not cross the line from the chord to the tangents' meeting point"));
        }
        let r = disc.sqrt();
        // The stable pair of roots.
        let t = -0.5 * (q1 + q1.signum() * r);
        vec![t / q2, q0 / t]
    };
    let s = roots.into_iter().filter(|s| *s > 0.0 && *s < 1.0).fold(f64::NAN, |best: f64, s| {
        if best.is_nan() || s < best {
            s
        } else {
            best
        }
    });
    if !s.is_finite() {
        return Err(bad("no arc of the conic joins the end points within their tangents (different branches?)"));
    }
    let w = s / (1.0 - s);
    let pts = [p0, p1, p2].map(|p| DVec3::new(p.x, p.y, z)).to_vec();
    RationalBezier::with_interval(pts, vec![1.0, w, 1.0], [0.0, 1.0])
        .map_err(|e| ExchangeError::entity(what, e.to_string()))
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
