//! [`RationalBezier`]: one rational Bézier segment of any degree n ≥ 1 in 3-D (thesis (1.28)).
//!
//! The derivation and its checks: [`docs/derivations/segment.md`](../../../../docs/derivations/segment.md).

use std::sync::OnceLock;

use glam::{DVec3, DVec4};

use super::ParamCurve;
use crate::bernstein::binomial;
use crate::error::{CoreError, Result};
use crate::limits;
use crate::path::ElementPath;

/// Largest degree evaluated without a heap allocation.
const STACK: usize = 16;

/// Largest degree that gets the centred power-basis cache of the fast path.
pub const CACHE_MAX_DEGREE: usize = 10;

/// A rational Bézier segment on a parameter interval [u0, u1].
#[derive(Debug, Clone)]
pub struct RationalBezier {
    points: Vec<DVec3>,
    weights: Vec<f64>,
    /// The homogeneous control points, computed at the first use (as `power`).
    homog: OnceLock<Vec<DVec4>>,
    /// Centred power coefficients c_0 … c_n of P in x = 2t − 1 (empty above CACHE_MAX_DEGREE or where they
    /// would not be accurate), computed at the first evaluation inside the segment: a segment that is only
    /// validated and faired (`ratbez fair`) never needs them (nor the homogeneous points), and on a large
    /// document they would be much of the memory touched.
    power: OnceLock<Vec<DVec4>>,
    interval: [f64; 2],
}

/// Equal segments have equal control points, weights and interval; the rest is derived from them (the
/// power cache may be computed in one and not yet in the other).
impl PartialEq for RationalBezier {
    fn eq(&self, other: &Self) -> bool {
        self.points == other.points && self.weights == other.weights && self.interval == other.interval
    }
}

impl RationalBezier {
    /// A segment on [0, 1]; validates that there are ≥ 2 points, as many weights, finite points and finite
    /// positive weights.
    pub fn new(points: Vec<DVec3>, weights: Vec<f64>) -> Result<Self> {
        Self::with_interval(points, weights, [0.0, 1.0])
    }

    /// A polynomial Bézier segment (all weights 1) on [0, 1].
    pub fn polynomial(points: Vec<DVec3>) -> Result<Self> {
        let w = vec![1.0; points.len()];
        Self::new(points, w)
    }

    /// A segment on `interval` = [u0, u1], u0 < u1.
    pub fn with_interval(points: Vec<DVec3>, weights: Vec<f64>, interval: [f64; 2]) -> Result<Self> {
        Self::named(points, weights, interval, &ElementPath::element("segment"))
    }

    /// Like [`RationalBezier::with_interval`] but names the element in errors (e.g. `curves[0].segments[2]`).
    pub fn named(points: Vec<DVec3>, weights: Vec<f64>, interval: [f64; 2], what: &ElementPath) -> Result<Self> {
        validate(&points, &weights, interval, what)?;
        Ok(RationalBezier { points, weights, homog: OnceLock::new(), power: OnceLock::new(), interval })
    }

    /// Degree n (number of control points − 1).
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }
    /// Control points b_0 … b_n.
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }
    /// Weights ω_0 … ω_n.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// Homogeneous control points (cω_i b_i, cω_i), c = [`limits::weight_scale`] (1 unless the weights are
    /// extreme; any c > 0 gives the same curve).
    pub fn homogeneous(&self) -> &[DVec4] {
        self.homog.get_or_init(|| limits::homogeneous(&self.points, &self.weights))
    }
    /// Parameter interval [u0, u1].
    pub fn interval(&self) -> [f64; 2] {
        self.interval
    }
    /// u1 − u0: derivatives with respect to u are those with respect to t divided by its powers.
    pub fn span(&self) -> f64 {
        self.interval[1] - self.interval[0]
    }
    /// The global parameter u of the local parameter t.
    pub fn to_global(&self, t: f64) -> f64 {
        self.interval[0] + t * self.span()
    }
    /// The local parameter t of the global parameter u.
    pub fn to_local(&self, u: f64) -> f64 {
        (u - self.interval[0]) / self.span()
    }

    /// The same geometry with other weights (validated).
    pub fn with_weights(&self, weights: Vec<f64>) -> Result<Self> {
        Self::with_interval(self.points.clone(), weights, self.interval)
    }
    /// The same segment on another interval.
    pub fn with_new_interval(&self, interval: [f64; 2]) -> Result<Self> {
        Self::with_interval(self.points.clone(), self.weights.clone(), interval)
    }

    /// The homogeneous derivatives P(t), P'(t), …, P^(order)(t) (with respect to t), written into `out`.
    fn homogeneous_derivatives(&self, t: f64, order: usize, out: &mut [DVec4]) {
        let n = self.degree();
        let k = order.min(n);
        let mut stack = [DVec4::ZERO; STACK + 1];
        let mut heap;
        let buf: &mut [DVec4] = if n <= STACK {
            stack[..=n].copy_from_slice(self.homogeneous());
            &mut stack[..=n]
        } else {
            heap = self.homogeneous().to_vec();
            &mut heap
        };
        // Reduce to level n − k: k + 1 points remain.
        for r in 1..=n - k {
            for i in 0..=n - r {
                buf[i] = buf[i].lerp(buf[i + 1], t);
            }
        }
        // For j = k down to 0: P^(j) = n!/(n−j)! Δ^j of the level n − j points, then step one level.
        for j in (0..=k).rev() {
            let mut falling = 1.0;
            for m in 0..j {
                falling *= (n - m) as f64;
            }
            let mut delta = DVec4::ZERO;
            for (i, q) in buf.iter().take(j + 1).enumerate() {
                let c = binomial(j, i);
                if (j - i) % 2 == 0 {
                    delta += c * *q;
                } else {
                    delta -= c * *q;
                }
            }
            out[j] = falling * delta;
            if j > 0 {
                for i in 0..j {
                    buf[i] = buf[i].lerp(buf[i + 1], t);
                }
            }
        }
        for o in out.iter_mut().take(order + 1).skip(k + 1) {
            *o = DVec4::ZERO;
        }
    }

    /// The power cache (empty where evaluation takes the de Casteljau path), computed at the first call.
    #[inline]
    fn power(&self) -> &[DVec4] {
        self.power.get_or_init(|| {
            let c = self.power_cache();
            if self.power_cache_is_accurate(&c) {
                c
            } else {
                Vec::new()
            }
        })
    }

    /// c_k = P^(k)(½) / (k! 2^k): the Taylor coefficients of P in x = 2t − 1.
    fn power_cache(&self) -> Vec<DVec4> {
        let n = self.degree();
        if n > CACHE_MAX_DEGREE {
            return Vec::new();
        }
        let mut d = vec![DVec4::ZERO; n + 1];
        self.homogeneous_derivatives(0.5, n, &mut d);
        let mut f = 1.0;
        d.iter()
            .enumerate()
            .map(|(k, dk)| {
                if k > 0 {
                    f *= 2.0 * k as f64;
                }
                *dk / f
            })
            .collect()
    }

    /// Whether the power cache meets its a-priori error bound. Horner on Σ c_k x^k, |x| ≤ 1, errs by at most
    /// about 2(n+1)ε Σ|c_k|, and the coefficients themselves carry about (n+1)ε·max|P_i| from their de
    /// Casteljau differences; w(t) ≥ min ω_i (a convex combination of the weights). The cache is kept when
    /// that bound, relative to w for the weight and to the coordinate scale for the point, is below 1e-11;
    /// otherwise (weights far apart, as in [1e-12, 1, 1e-12]) evaluation takes the de Casteljau path,
    /// whose steps are convex combinations of the positive homogeneous weights and so stay accurate.
    fn power_cache_is_accurate(&self, power: &[DVec4]) -> bool {
        if power.is_empty() {
            return true;
        }
        let eps = f64::EPSILON * 4.0 * (self.degree() + 1) as f64;
        let (lo, hi) = self.homogeneous().iter().fold((f64::INFINITY, 0.0f64), |(l, h), q| (l.min(q.w), h.max(q.w)));
        let sum_w: f64 = power.iter().map(|c| c.w.abs()).sum();
        let sum_p: f64 = power.iter().map(|c| c.truncate().abs().max_element()).sum();
        let max_p = self.homogeneous().iter().fold(0.0f64, |m, q| m.max(q.truncate().abs().max_element()));
        let scale = self.points.iter().fold(0.0f64, |m, p| m.max(p.abs().max_element()));
        let weight_ok = eps * (sum_w + hi) / lo <= 1e-11;
        let point_ok = scale == 0.0 || eps * (sum_p + max_p) / lo <= 1e-11 * scale;
        weight_ok && point_ok
    }

    /// The control point at t when t is an end of the segment: the ends of a Bézier segment are its end
    /// control points for every positive weight, so they are returned bit for bit.
    #[inline]
    fn end_point(&self, t: f64) -> Option<DVec3> {
        if t == 0.0 {
            Some(self.points[0])
        } else if t == 1.0 {
            Some(self.points[self.points.len() - 1])
        } else {
            None
        }
    }

    /// [X, X', X'', X'''] with respect to t, without allocating: the hot path of evaluation.
    #[inline]
    pub fn eval_d3(&self, t: f64) -> [DVec3; 4] {
        // t(1 − t) = 0 exactly at the two ends of [0, 1] only: one product instead of two compares here.
        // The ends come first: there the cache is not needed, and is not computed.
        let power = if t * (1.0 - t) != 0.0 { self.power() } else { &[] };
        if !power.is_empty() {
            let x = 2.0 * t - 1.0;
            let (mut p0, mut p1, mut p2, mut p3) = (DVec4::ZERO, DVec4::ZERO, DVec4::ZERO, DVec4::ZERO);
            for c in power.iter().rev() {
                p3 = p3 * x + p2;
                p2 = p2 * x + p1;
                p1 = p1 * x + p0;
                p0 = p0 * x + *c;
            }
            // d/dt = 2 d/dx; p2 = P_xx/2, p3 = P_xxx/6.
            return project3(&[p0, 2.0 * p1, 8.0 * p2, 48.0 * p3]);
        }
        self.eval_d3_casteljau(t)
    }

    /// [X, X', X'', X'''] by de Casteljau (the reference the cache is tested against).
    pub fn eval_d3_casteljau(&self, t: f64) -> [DVec3; 4] {
        let mut d = self.eval_d3_casteljau_raw(t);
        if let Some(p) = self.end_point(t) {
            d[0] = p;
        }
        d
    }

    fn eval_d3_casteljau_raw(&self, t: f64) -> [DVec3; 4] {
        let n = self.degree();
        if !(3..=STACK).contains(&n) {
            let mut h = [DVec4::ZERO; 4];
            self.homogeneous_derivatives(t, 3, &mut h);
            return project3(&h);
        }
        let mut b = [DVec4::ZERO; STACK + 1];
        b[..=n].copy_from_slice(self.homogeneous());
        for r in 1..=n - 3 {
            for i in 0..=n - r {
                b[i] = b[i].lerp(b[i + 1], t);
            }
        }
        let nf = n as f64;
        let d3 = (nf * (nf - 1.0) * (nf - 2.0)) * (b[3] - 3.0 * b[2] + 3.0 * b[1] - b[0]);
        let c0 = b[0].lerp(b[1], t);
        let c1 = b[1].lerp(b[2], t);
        let c2 = b[2].lerp(b[3], t);
        let d2 = (nf * (nf - 1.0)) * (c2 - 2.0 * c1 + c0);
        let e0 = c0.lerp(c1, t);
        let e1 = c1.lerp(c2, t);
        let d1 = nf * (e1 - e0);
        let p = e0.lerp(e1, t);
        project3(&[p, d1, d2, d3])
    }

    /// [X, X', X'', X'''] with respect to the segment's parameter u.
    pub fn eval_d3_u(&self, t: f64) -> [DVec3; 4] {
        let d = self.eval_d3(t);
        let s = 1.0 / self.span();
        [d[0], d[1] * s, d[2] * (s * s), d[3] * (s * s * s)]
    }

    /// Derivatives X … X^(order) with respect to u.
    pub fn derivatives_u(&self, t: f64, order: usize) -> Vec<DVec3> {
        let s = 1.0 / self.span();
        let mut f = 1.0;
        self.derivatives(t, order)
            .into_iter()
            .map(|d| {
                let r = d * f;
                f *= s;
                r
            })
            .collect()
    }

    /// The weight function w(t) = Σ ω_i B_i^n(t).
    pub fn weight_at(&self, t: f64) -> f64 {
        let mut h = [DVec4::ZERO; 1];
        self.homogeneous_derivatives(t, 0, &mut h);
        h[0].w
    }
}

impl ParamCurve for RationalBezier {
    fn derivatives(&self, t: f64, order: usize) -> Vec<DVec3> {
        let mut h = vec![DVec4::ZERO; order + 1];
        self.homogeneous_derivatives(t, order, &mut h);
        let mut d = project(&h);
        if let Some(p) = self.end_point(t) {
            d[0] = p;
        }
        d
    }

    fn eval(&self, t: f64) -> DVec3 {
        if let Some(p) = self.end_point(t) {
            return p;
        }
        let power = self.power();
        if !power.is_empty() {
            let x = 2.0 * t - 1.0;
            let p = power.iter().rev().fold(DVec4::ZERO, |acc, c| acc * x + *c);
            return p.truncate() / p.w;
        }
        let mut h = [DVec4::ZERO; 1];
        self.homogeneous_derivatives(t, 0, &mut h);
        h[0].truncate() / h[0].w
    }

    fn d3(&self, t: f64) -> [DVec3; 4] {
        self.eval_d3(t)
    }
}

/// The recurrence X^(k) = (p^(k) − Σ_{i=1}^k C(k,i) w^(i) X^(k−i)) / w for all orders (also used along
/// lines through patches).
pub(crate) fn project(h: &[DVec4]) -> Vec<DVec3> {
    let w = h[0].w;
    let mut x: Vec<DVec3> = Vec::with_capacity(h.len());
    for k in 0..h.len() {
        let mut acc = h[k].truncate();
        for i in 1..=k {
            acc -= binomial(k, i) * h[i].w * x[k - i];
        }
        x.push(acc / w);
    }
    x
}

#[inline]
fn project3(h: &[DVec4; 4]) -> [DVec3; 4] {
    let inv = 1.0 / h[0].w;
    let (w1, w2, w3) = (h[1].w, h[2].w, h[3].w);
    let x0 = h[0].truncate() * inv;
    let x1 = (h[1].truncate() - w1 * x0) * inv;
    let x2 = (h[2].truncate() - 2.0 * w1 * x1 - w2 * x0) * inv;
    let x3 = (h[3].truncate() - 3.0 * w1 * x2 - 3.0 * w2 * x1 - w3 * x0) * inv;
    [x0, x1, x2, x3]
}

fn validate(points: &[DVec3], weights: &[f64], interval: [f64; 2], what: &ElementPath) -> Result<()> {
    if points.len() < 2 {
        return Err(CoreError::DegreeTooLow { what: what.clone(), min: 1, got: points.len().saturating_sub(1) });
    }
    // The paths are built only for an error: segments are validated on every edit.
    if points.len() - 1 > limits::MAX_CURVE_DEGREE {
        limits::check_degree(points.len() - 1, limits::MAX_CURVE_DEGREE, "curve", &what.field("points"))?;
    }
    if points.len() != weights.len() {
        return Err(CoreError::LengthMismatch { what: what.clone(), points: points.len(), weights: weights.len() });
    }
    limits::check_values(points, weights, |k| what.point(k), |k| what.weight(k))?;
    limits::check_interval(interval, &ElementPath::default())
        .or_else(|_| limits::check_interval(interval, &what.field("interval")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The caches are derived data: validation and the ends do not compute the power cache, the first
    /// evaluation inside does, and a segment equals its copy whether or not its caches are computed.
    #[test]
    fn the_power_cache_waits_for_the_first_evaluation_inside() {
        let p = [(-4.0, 1.0), (-4.0, 3.0), (-1.5, 4.0), (1.5, 4.0), (4.0, 3.0), (4.0, 1.0)];
        let points: Vec<DVec3> = p.iter().map(|&(x, y)| DVec3::new(x, y, 0.5 * x)).collect();
        let s = RationalBezier::new(points.clone(), vec![1.0, 0.7, 0.6, 0.6, 0.7, 1.0]).unwrap();
        let copy = s.clone();
        assert!(s.power.get().is_none() && s.homog.get().is_none());
        assert_eq!(s.eval_d3(0.0)[0], points[0]);
        assert!(s.power.get().is_none());
        let d = s.eval_d3(0.37);
        assert!(s.power.get().is_some_and(|c| c.len() == 6));
        assert_eq!(s, copy);
        assert!(copy.power.get().is_none());
        let reference = copy.eval_d3_casteljau(0.37);
        for (a, b) in d.iter().zip(&reference) {
            assert!((*a - *b).length() <= 1e-12 * b.length().max(1.0), "{a} vs {b}");
        }
    }
}
