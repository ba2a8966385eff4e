//! Rational B-splines (NURBS) as first-class elements: [`BSplineCurve`], with exact evaluation by de Boor's
//! recursion on homogeneous poles (MIT 13.472, lecture 5), knot insertion and removal, degree elevation,
//! reversal, splitting and the exact conversion to and from rational Bézier segments.
//!
//! A B-spline of degree p with poles P_0 … P_{n−1}, weights ω_i > 0 and knots U_0 ≤ … ≤ U_{n+p} is
//! X(u) = Σ N_{i,p}(u) ω_i P_i / Σ N_{i,p}(u) ω_i on its domain [U_p, U_n]. At a knot of multiplicity k
//! inside the domain X is C^(p−k) whatever the (positive) weights: the homogeneous curve is a spline of
//! that continuity and its last coordinate is positive. The derivation and its checks:
//! [`docs/derivations/bspline.md`](../../../../docs/derivations/bspline.md).

mod basis;
mod convert;
mod knots;
mod surface;

pub use basis::{basis_derivatives, basis_derivatives_into};
pub use convert::{homogeneous_bezier_spans, join_segments};
pub use knots::Continuity;
pub use surface::{BSplineSurface, SurfacePartials};

use glam::{DVec3, DVec4};

use crate::curve::ParamCurve;
use crate::error::{CoreError, Result};
use crate::limits;
use crate::path::ElementPath;

/// A rational B-spline curve of degree p ≥ 1: `points.len() + p + 1` knots, one weight per point.
///
/// Knot vectors may be clamped (end knots of multiplicity p + 1: the curve starts and ends at its end
/// poles) or not (a periodic curve written out with its wrapped poles, as STEP and IGES store them);
/// interior knots have multiplicity ≤ p.
///
/// ```
/// use ratbez_core::{bspline::BSplineCurve, curve::ParamCurve, DVec3};
/// // A clamped cubic with one interior knot: C2 there.
/// let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
/// let c = BSplineCurve::new(
///     3,
///     vec![0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0],
///     vec![p(0.0, 0.0), p(1.0, 2.0), p(2.0, -1.0), p(3.0, 2.0), p(4.0, 0.0)],
///     vec![1.0, 2.0, 0.5, 1.5, 1.0],
/// )?;
/// assert_eq!(c.eval(0.0), p(0.0, 0.0));
/// assert_eq!(c.to_segments()?.len(), 2);
/// # Ok::<(), ratbez_core::CoreError>(())
/// ```
#[derive(Debug, Clone)]
pub struct BSplineCurve {
    degree: usize,
    knots: Vec<f64>,
    points: Vec<DVec3>,
    weights: Vec<f64>,
    /// (cω_i P_i, cω_i) with the exact power-of-two scale c of [`limits::weight_scale`].
    homog: Vec<DVec4>,
    /// 1 / c.
    unscale: f64,
}

/// Equal B-splines have equal degrees, knots, points and weights (the homogeneous poles follow).
impl PartialEq for BSplineCurve {
    fn eq(&self, other: &Self) -> bool {
        self.degree == other.degree
            && self.knots == other.knots
            && self.points == other.points
            && self.weights == other.weights
    }
}

impl BSplineCurve {
    /// Validates degree, counts, knots (finite, non-decreasing, multiplicities, a non-empty domain), points
    /// and weights (finite, > 0).
    pub fn new(degree: usize, knots: Vec<f64>, points: Vec<DVec3>, weights: Vec<f64>) -> Result<Self> {
        Self::named(degree, knots, points, weights, &ElementPath::element("B-spline"))
    }

    /// A polynomial B-spline (all weights 1).
    pub fn polynomial(degree: usize, knots: Vec<f64>, points: Vec<DVec3>) -> Result<Self> {
        let w = vec![1.0; points.len()];
        Self::new(degree, knots, points, w)
    }

    /// The clamped B-spline with uniform interior knots on [0, 1] through `points` (the pen's default).
    pub fn clamped_uniform(degree: usize, points: Vec<DVec3>, weights: Vec<f64>) -> Result<Self> {
        let what = ElementPath::element("B-spline");
        if degree == 0 || points.len() < degree + 1 {
            return Err(CoreError::Invalid {
                path: what.field("points"),
                reason: format!("{} control points for degree {degree}: at least {} needed", points.len(), degree + 1),
            });
        }
        let spans = points.len() - degree;
        let mut knots = vec![0.0; degree + 1];
        knots.extend((1..spans).map(|i| i as f64 / spans as f64));
        knots.extend(std::iter::repeat_n(1.0, degree + 1));
        Self::named(degree, knots, points, weights, &what)
    }

    /// Like [`BSplineCurve::new`], naming the element `what` in errors.
    pub fn named(
        degree: usize,
        knots: Vec<f64>,
        points: Vec<DVec3>,
        weights: Vec<f64>,
        what: &ElementPath,
    ) -> Result<Self> {
        validate(degree, &knots, &points, &weights, what)?;
        Ok(Self::unchecked(degree, knots, points, weights))
    }

    /// A curve from parts known to be valid.
    fn unchecked(degree: usize, knots: Vec<f64>, points: Vec<DVec3>, weights: Vec<f64>) -> Self {
        let scale = limits::weight_scale(&weights);
        let homog = limits::homogeneous(&points, &weights);
        BSplineCurve { degree, knots, points, weights, homog, unscale: 1.0 / scale }
    }

    /// A curve from homogeneous poles scaled by 1/`unscale`, validated (an operation's result).
    fn from_homogeneous(degree: usize, knots: Vec<f64>, h: &[DVec4], unscale: f64) -> Result<Self> {
        let points = h.iter().map(|q| q.truncate() / q.w).collect();
        let weights = h.iter().map(|q| q.w * unscale).collect();
        Self::new(degree, knots, points, weights)
    }

    /// The degree p.
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// The knot vector, multiplicities written out.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
    /// The control points (poles).
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }
    /// Their weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// The homogeneous poles (cω_i P_i, cω_i), c an exact power of two (1 for ordinary weights).
    pub fn homogeneous(&self) -> &[DVec4] {
        &self.homog
    }
    /// The same curve with other weights (validated).
    pub fn with_weights(&self, weights: Vec<f64>) -> Result<Self> {
        Self::new(self.degree, self.knots.clone(), self.points.clone(), weights)
    }
    /// The same weights and knots with other control points (validated).
    pub fn with_points(&self, points: Vec<DVec3>) -> Result<Self> {
        Self::new(self.degree, self.knots.clone(), points, self.weights.clone())
    }

    /// The parameter domain [U_p, U_n].
    pub fn domain(&self) -> [f64; 2] {
        [self.knots[self.degree], self.knots[self.points.len()]]
    }

    /// Whether the end knots have multiplicity p + 1 (the curve starts at its first pole and ends at its
    /// last).
    pub fn is_clamped(&self) -> bool {
        let (p, k) = (self.degree, &self.knots);
        let last = k.len() - 1;
        k[..=p].iter().all(|&u| u == k[p]) && k[last - p..].iter().all(|&u| u == k[last])
    }

    /// The number m of distinct poles of a periodic curve written out with its wrapped poles (as STEP and
    /// IGES store one): not clamped, the last p poles and weights repeat the first p (to 1e-12 of the
    /// curve's size), and the knot intervals repeat with period m. Such a curve closes with C^(p−1) at its
    /// seam for every choice of the m weights of its distinct poles, and only for those: its wrapped
    /// weights must stay equal. `None` for every other curve.
    ///
    /// ```
    /// use ratbez_core::{bspline::BSplineCurve, DVec3};
    /// let square = [DVec3::X, DVec3::Y, -DVec3::X, -DVec3::Y];
    /// let wrapped: Vec<DVec3> = square.iter().chain(&square[..2]).copied().collect();
    /// let knots: Vec<f64> = (0..9).map(f64::from).collect();
    /// let closed = BSplineCurve::polynomial(2, knots, wrapped)?;
    /// assert_eq!(closed.periodic_poles(), Some(4));
    /// # Ok::<(), ratbez_core::CoreError>(())
    /// ```
    pub fn periodic_poles(&self) -> Option<usize> {
        let (p, n1) = (self.degree, self.points.len());
        if self.is_clamped() || n1 <= 2 * p {
            return None;
        }
        let m = n1 - p;
        let size = self.points.iter().fold(0.0f64, |s, q| s.max(q.abs().max_element())).max(f64::MIN_POSITIVE);
        let wrapped = (0..p).all(|i| {
            let (w, v) = (self.weights[i], self.weights[m + i]);
            (self.points[i] - self.points[m + i]).abs().max_element() <= 1e-12 * size
                && (w - v).abs() <= 1e-12 * w.max(v)
        });
        let k = &self.knots;
        let span = (k[k.len() - 1] - k[0]).abs().max(f64::MIN_POSITIVE);
        let repeats =
            (0..k.len() - 1 - m).all(|i| ((k[i + 1] - k[i]) - (k[i + m + 1] - k[i + m])).abs() <= 1e-12 * span);
        (wrapped && repeats).then_some(m)
    }

    /// The non-empty knot spans as (k, [U_k, U_{k+1}]), k = p … n − 1, in order.
    pub fn spans(&self) -> impl Iterator<Item = (usize, [f64; 2])> + '_ {
        (self.degree..self.points.len()).map(|k| (k, [self.knots[k], self.knots[k + 1]])).filter(|(_, [a, b])| b > a)
    }

    /// The index k of the knot span holding u: U_k ≤ u < U_{k+1}, with u clamped to the domain and its end
    /// U_n in the last non-empty span.
    pub fn find_span(&self, u: f64) -> usize {
        let (p, n) = (self.degree, self.points.len());
        let k = &self.knots;
        if u >= k[n] {
            return (p..n).rev().find(|&i| k[i] < k[i + 1]).unwrap_or(p);
        }
        if u.is_nan() || u <= k[p] {
            return (p..n).find(|&i| k[i] < k[i + 1]).unwrap_or(p);
        }
        // The last index in p..=n with U_i ≤ u: U_i ≤ u < U_{i+1} with u inside the domain.
        p + k[p..=n].partition_point(|&x| x <= u) - 1
    }

    /// X(u) by de Boor's recursion on the homogeneous poles of u's span (u clamped to the domain).
    pub fn point(&self, u: f64) -> DVec3 {
        let p = self.degree;
        let k = self.find_span(u);
        let mut d = [DVec4::ZERO; STACK + 1];
        let mut heap;
        let buf: &mut [DVec4] = if p <= STACK {
            d[..=p].copy_from_slice(&self.homog[k - p..=k]);
            &mut d[..=p]
        } else {
            heap = self.homog[k - p..=k].to_vec();
            &mut heap
        };
        let t = &self.knots;
        for r in 1..=p {
            for j in (r..=p).rev() {
                let (lo, hi) = (t[k - p + j], t[k + 1 + j - r]);
                let alpha = (u - lo) / (hi - lo);
                buf[j] = buf[j - 1] * (1.0 - alpha) + buf[j] * alpha;
            }
        }
        buf[p].truncate() / buf[p].w
    }

    /// X(u), X'(u), …, X^(order)(u) with respect to u (the global parameter; u clamped to the domain):
    /// the homogeneous derivatives from the basis derivatives, then X^(d) = (A^(d) − Σ_{i=1}^{d} C(d,i)
    /// w^(i) X^(d−i)) / w. At a knot the derivatives are those of the span on its right (of the last span
    /// at the end of the domain); [`BSplineCurve::derivatives_in_span`] picks the side.
    pub fn derivatives_at(&self, u: f64, order: usize) -> Vec<DVec3> {
        self.derivatives_in_span(self.find_span(u), u, order)
    }

    /// [`BSplineCurve::derivatives_at`] with the polynomial pieces of span k (U_k < U_{k+1}); at a knot
    /// that bounds span k this is the one-sided limit from inside it.
    pub fn derivatives_in_span(&self, k: usize, u: f64, order: usize) -> Vec<DVec3> {
        let p = self.degree;
        let ders = basis_derivatives(&self.knots, k, u, p, order);
        let mut a = vec![DVec4::ZERO; order + 1];
        for (d, row) in ders.chunks_exact(p + 1).enumerate() {
            a[d] = row.iter().zip(&self.homog[k - p..=k]).map(|(n, h)| *h * *n).sum();
        }
        rational_derivatives(&a)
    }

    /// The curve as a composite of its exact Bézier segments (see [`BSplineCurve::to_segments`]).
    pub fn to_composite(&self) -> Result<crate::curve::CompositeCurve> {
        crate::curve::CompositeCurve::new(self.to_segments()?, false)
    }
}

/// Largest degree evaluated without a heap allocation.
const STACK: usize = 16;

/// X, X', … from the homogeneous derivatives A^(d) = (p^(d), w^(d)) (the quotient rule of thesis (3.2)).
pub(crate) fn rational_derivatives(a: &[DVec4]) -> Vec<DVec3> {
    let w = a[0].w;
    let mut out: Vec<DVec3> = Vec::with_capacity(a.len());
    for d in 0..a.len() {
        let mut v = a[d].truncate();
        for i in 1..=d {
            v -= crate::bernstein::binomial(d, i) * a[i].w * out[d - i];
        }
        out.push(v / w);
    }
    out
}

/// The global parameter u runs over [`BSplineCurve::domain`] (not [0, 1]).
impl ParamCurve for BSplineCurve {
    fn derivatives(&self, u: f64, order: usize) -> Vec<DVec3> {
        self.derivatives_at(u, order)
    }
    fn eval(&self, u: f64) -> DVec3 {
        self.point(u)
    }
}

/// Every check of [`BSplineCurve::named`], in order: degree, counts, values, knots.
fn validate(p: usize, knots: &[f64], points: &[DVec3], weights: &[f64], what: &ElementPath) -> Result<()> {
    if p == 0 {
        return Err(CoreError::DegreeTooLow { what: what.clone(), min: 1, got: 0 });
    }
    limits::check_degree(p, limits::MAX_CURVE_DEGREE, "curve", &what.field("degree"))?;
    let n = points.len();
    if n < p + 1 {
        return Err(CoreError::Invalid {
            path: what.field("points"),
            reason: format!("{n} control points for degree {p}: a B-spline of degree {p} needs at least {}", p + 1),
        });
    }
    if weights.len() != n {
        return Err(CoreError::LengthMismatch { what: what.clone(), points: n, weights: weights.len() });
    }
    limits::check_values(points, weights, |k| what.point(k), |k| what.weight(k))?;
    check_knots(p, n, knots, &what.field("knots"))
}

/// The knot vector of a degree-p B-spline with n poles: n + p + 1 finite, non-decreasing numbers within
/// the coordinate limit, a non-empty domain [U_p, U_n], multiplicity ≤ p inside the domain and ≤ p + 1
/// anywhere, and non-empty spans no shorter than [`limits::MIN_SPAN`].
fn check_knots(p: usize, n: usize, knots: &[f64], what: &ElementPath) -> Result<()> {
    let bad = |path: ElementPath, reason: String| Err(CoreError::Invalid { path, reason });
    if knots.len() != n + p + 1 {
        let reason = format!(
            "{} knots for {n} control points of degree {p}: {} expected (points + degree + 1)",
            knots.len(),
            n + p + 1
        );
        return bad(what.clone(), reason);
    }
    if let Some(i) = knots.iter().position(|k| k.is_nan() || k.abs() > limits::MAX_COORDINATE) {
        return bad(what.index(i), format!("knot {} is not a finite number within ±1e100", limits::show(knots[i])));
    }
    if let Some(i) = knots.windows(2).position(|w| w[1] < w[0]) {
        let reason =
            format!("knots must not decrease: {} follows {}", limits::show(knots[i + 1]), limits::show(knots[i]));
        return bad(what.index(i + 1), reason);
    }
    let (a, b) = (knots[p], knots[n]);
    if b <= a {
        return bad(
            what.clone(),
            format!("the domain [U_p, U_n] = [{}, {}] is empty", limits::show(a), limits::show(b)),
        );
    }
    let mut start = 0;
    while start < knots.len() {
        let v = knots[start];
        let m = knots[start..].iter().take_while(|&&x| x == v).count();
        let limit = if v > a && v < b { p } else { p + 1 };
        if m > limit {
            let reason = format!(
                "knot {} has multiplicity {m}; at most {limit} {} for degree {p}",
                limits::show(v),
                if limit == p { "inside the domain (more breaks the curve apart)" } else { "anywhere" }
            );
            return bad(what.index(start), reason);
        }
        if let Some(&next) = knots.get(start + m) {
            if next - v < limits::MIN_SPAN && v >= a && next <= b {
                return bad(what.index(start + m), format!("the knot span [{v}, {next}] is shorter than 1e-100"));
            }
        }
        start += m;
    }
    Ok(())
}
