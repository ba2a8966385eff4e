//! Operations on a [`RationalBezier`]: subdivision, degree elevation, reversal, bounding boxes, arclength.
//! All work on the homogeneous control points, where they are the polynomial algorithms of MIT 13.472, lecture 4, §4.3.

use glam::{DVec3, DVec4};

use super::{ParamCurve, RationalBezier};
use crate::bernstein::{bernstein_product, bernstein_roots};
use crate::error::{CoreError, Result};
use crate::gauss::integrate_adaptive;
use crate::limits::weight_scale;

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// The smallest corner.
    pub min: DVec3,
    /// The largest corner.
    pub max: DVec3,
}

impl Aabb {
    /// The smallest box holding `points` (which must not be empty).
    pub fn of(points: impl IntoIterator<Item = DVec3>) -> Aabb {
        let mut b = Aabb { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };
        for p in points {
            b.min = b.min.min(p);
            b.max = b.max.max(p);
        }
        b
    }
    /// The box holding both.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }
    /// Whether `p` lies in the box grown by `tol`.
    pub fn contains(&self, p: DVec3, tol: f64) -> bool {
        p.cmpge(self.min - tol).all() && p.cmple(self.max + tol).all()
    }
}

/// The segment of homogeneous points `h`. Lerps of positive weights stay between the smallest and the
/// largest, so the weight checks pass for a valid input; the degree bound or a sub-interval below the
/// smallest length can still refuse.
/// `unscale` undoes the power-of-two scale of the homogeneous points, so the weights keep the caller's scale.
fn from_homog(h: &[DVec4], interval: [f64; 2], unscale: f64) -> Result<RationalBezier> {
    let points = h.iter().map(|q| q.truncate() / q.w).collect();
    let weights = h.iter().map(|q| q.w * unscale).collect();
    RationalBezier::with_interval(points, weights, interval)
}

impl RationalBezier {
    /// Split at local parameter t in (0, 1) by de Casteljau (MIT 13.472, lecture 4, (4.5)): the left piece covers
    /// [u0, u(t)], the right one [u(t), u1]; together they trace the same points.
    pub fn subdivide(&self, t: f64) -> Result<(RationalBezier, RationalBezier)> {
        if !(t > 0.0 && t < 1.0) {
            return Err(CoreError::ParameterOutOfRange {
                what: crate::path::ElementPath::element("segment"),
                value: t,
                lo: 0.0,
                hi: 1.0,
            });
        }
        let n = self.degree();
        let mut b = self.homogeneous().to_vec();
        let mut left = Vec::with_capacity(n + 1);
        let mut right = vec![DVec4::ZERO; n + 1];
        left.push(b[0]);
        right[n] = b[n];
        for r in 1..=n {
            for i in 0..=n - r {
                b[i] = b[i].lerp(b[i + 1], t);
            }
            left.push(b[0]);
            right[n - r] = b[n - r];
        }
        let um = self.to_global(t);
        let [u0, u1] = self.interval();
        let k = 1.0 / weight_scale(self.weights());
        Ok((from_homog(&left, [u0, um], k)?, from_homog(&right, [um, u1], k)?))
    }

    /// The same curve as a segment of degree n + 1 (MIT 13.472, lecture 4, (4.8) on homogeneous points):
    /// P̄_i = i/(n+1) P_{i−1} + (1 − i/(n+1)) P_i.
    /// Fails only above [`crate::limits::MAX_CURVE_DEGREE`].
    pub fn elevate(&self) -> Result<RationalBezier> {
        let h = self.homogeneous();
        let n = self.degree();
        let m = (n + 1) as f64;
        let mut out = Vec::with_capacity(n + 2);
        for i in 0..=n + 1 {
            let a = i as f64 / m;
            let prev = if i > 0 { h[i - 1] } else { DVec4::ZERO };
            let cur = if i <= n { h[i] } else { DVec4::ZERO };
            out.push(a * prev + (1.0 - a) * cur);
        }
        from_homog(&out, self.interval(), 1.0 / weight_scale(self.weights()))
    }

    /// The same points traversed backwards: X_rev(t) = X(1 − t), on the same interval.
    pub fn reversed(&self) -> RationalBezier {
        RationalBezier::with_interval(
            self.points().iter().rev().copied().collect(),
            self.weights().iter().rev().copied().collect(),
            self.interval(),
        )
        .expect("the reversed points and weights of a valid segment are valid")
    }

    /// The box of the control polygon (contains the curve: convex hull property, weights > 0).
    pub fn control_box(&self) -> Aabb {
        Aabb::of(self.points().iter().copied())
    }

    /// The tight box of the curve: the ends plus every interior extremum of a coordinate.
    ///
    /// x_c(t) = p_c(t)/w(t) has x_c' = (p_c' w − p_c w')/w², and w > 0, so the extrema are the roots of the
    /// polynomial p_c' w − p_c w' (degree ≤ 2n − 2, written here in the Bernstein basis of degree 2n − 1 by
    /// products of the hodograph and the weight function), found by [`bernstein_roots`].
    pub fn bounding_box(&self) -> Aabb {
        let n = self.degree();
        let h = self.homogeneous();
        let w: Vec<f64> = h.iter().map(|q| q.w).collect();
        let dw: Vec<f64> = (0..n).map(|i| n as f64 * (w[i + 1] - w[i])).collect();
        let mut params = vec![0.0, 1.0];
        for c in 0..3 {
            let p: Vec<f64> = h.iter().map(|q| q[c]).collect();
            let dp: Vec<f64> = (0..n).map(|i| n as f64 * (p[i + 1] - p[i])).collect();
            let a = bernstein_product(&dp, &w);
            let b = bernstein_product(&p, &dw);
            let num: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
            let scale = a.iter().chain(&b).fold(0.0f64, |m, x| m.max(x.abs()));
            params.extend(bernstein_roots(&num, 1e-14 * scale));
        }
        Aabb::of(params.into_iter().map(|t| self.eval(t)))
    }

    /// Arclength ∫_0^1 ‖X'(t)‖ dt to relative accuracy `rel`; returns (length, estimated absolute error).
    ///
    /// The speed is analytic on [0, 1] (w > 0), so adaptive Gauss–Legendre with the halving error estimate
    /// converges geometrically (see [`crate::gauss::integrate_adaptive`]). A parametrisation that stops
    /// (X' = 0 at a cusp) makes the speed merely continuous there; the adaptive split then concentrates
    /// nodes at the cusp and still meets the tolerance, more slowly.
    pub fn arclength(&self, rel: f64) -> (f64, f64) {
        self.arclength_between(0.0, 1.0, rel)
    }

    /// Arclength between local parameters t0 ≤ t1.
    pub fn arclength_between(&self, t0: f64, t1: f64, rel: f64) -> (f64, f64) {
        integrate_adaptive(|t| self.eval_d3(t)[1].length(), t0, t1, rel, 1e-300)
    }
}
