//! Conversions: a B-spline's exact Bézier segments and a chain of segments as one B-spline; degree
//! elevation, reversal and splitting built on them and on knot insertion and removal.
//!
//! **To segments**: span [U_k, U_k+1] has the Bézier points b_i = f(U_k^{p−i}, U_{k+1}^i), f the span's
//! blossom, evaluated by de Boor's recursion with one argument per level on the homogeneous poles. Only the
//! span's own 2p knots enter, so unclamped knot vectors need no clamping step.
//!
//! **From segments**: segments raised to the highest degree p, segment k's weights scaled by s_k
//! (s_0 = 1, s_{k+1} = s_k ω_{k,p} / ω_{k+1,0}) so a shared end point has one weight, interior knots of
//! multiplicity p (C0 joints) at the segment intervals; [`BSplineCurve::remove_knots`] then removes what
//! the geometry allows.

use glam::DVec4;

use super::BSplineCurve;
use crate::curve::{Aabb, RationalBezier};
use crate::error::{CoreError, Result};
use crate::path::ElementPath;

impl BSplineCurve {
    /// The exact rational Bézier segments, one per non-empty knot span, each on its span as interval.
    pub fn to_segments(&self) -> Result<Vec<RationalBezier>> {
        self.spans().map(|(k, interval)| self.span_segment(k, interval)).collect()
    }

    /// The Bézier segment of span k = [a, b].
    pub fn span_segment(&self, k: usize, [a, b]: [f64; 2]) -> Result<RationalBezier> {
        let p = self.degree;
        let h: Vec<DVec4> = (0..=p).map(|i| self.blossom(k, |r| if r < p - i { a } else { b })).collect();
        let points = h.iter().map(|q| q.truncate() / q.w).collect();
        let weights = h.iter().map(|q| q.w * self.unscale).collect();
        RationalBezier::with_interval(points, weights, [a, b])
    }

    /// The homogeneous blossom of span k at the p arguments `arg(0)`, …, `arg(p − 1)`.
    fn blossom(&self, k: usize, arg: impl Fn(usize) -> f64) -> DVec4 {
        blossom(&self.homog, &self.knots, self.degree, k, arg)
    }

    /// One B-spline through `segments` (consecutive: each starts where the previous ends), exactly, with C0
    /// knots of multiplicity p at the joints (see the module notes). Intervals that do not follow each
    /// other keep their lengths and are placed one after the other from the first one's start. Call
    /// [`BSplineCurve::remove_knots`] on the result for the continuity the geometry has.
    pub fn from_segments(segments: &[RationalBezier]) -> Result<BSplineCurve> {
        let (p, knots, points, weights) = join_segments(segments)?;
        BSplineCurve::named(p, knots, points, weights, &ElementPath::element("B-spline"))
    }

    /// The same curve with degree p + 1 (clamped first): each Bézier segment elevated (MIT 13.472,
    /// lecture 4, (4.8)), joined with knots of multiplicity p + 1, then each interior knot removed back to
    /// its multiplicity + 1, which is exact since the curve is C^(p−k) there.
    pub fn elevate(&self) -> Result<BSplineCurve> {
        let c = self.clamped()?;
        let multiplicities = c.interior_continuity();
        let segs = c.to_segments()?.iter().map(RationalBezier::elevate).collect::<Result<Vec<_>>>()?;
        let joined = BSplineCurve::from_segments(&segs)?;
        let scale = c.points.iter().fold(1.0f64, |m, q| m.max(q.abs().max_element()));
        let mut out = joined;
        for k in multiplicities {
            out = out.remove_knot(k.knot, c.degree - k.multiplicity, 1e-12 * scale).0;
        }
        Ok(out)
    }

    /// The same points traversed backwards: X_rev(u) = X(a + b − u) on the same domain [a, b].
    pub fn reversed(&self) -> BSplineCurve {
        let [a, b] = self.domain();
        // The ends map exactly onto each other, so the reversed domain is the same interval.
        let flip = |u: f64| {
            if u == a {
                b
            } else if u == b {
                a
            } else {
                a + b - u
            }
        };
        let knots = self.knots.iter().rev().map(|&u| flip(u)).collect();
        let points = self.points.iter().rev().copied().collect();
        let weights = self.weights.iter().rev().copied().collect();
        BSplineCurve::unchecked(self.degree, knots, points, weights)
    }

    /// The two clamped pieces on [a, u] and [u, b], u strictly inside the domain: u inserted up to
    /// multiplicity p, which makes X(u) a pole shared by both.
    pub fn split_at(&self, u: f64) -> Result<(BSplineCurve, BSplineCurve)> {
        let c = self.clamped()?;
        let p = c.degree;
        let c = c.insert_knot(u, p - c.multiplicity(u))?;
        let r = c.knots.iter().rposition(|&k| k == u).expect("u was inserted");
        let pole = r - p;
        let mut left_knots = c.knots[..=r].to_vec();
        left_knots.push(u);
        let mut right_knots = vec![u];
        right_knots.extend_from_slice(&c.knots[r + 1 - p..]);
        let left = BSplineCurve::new(p, left_knots, c.points[..=pole].to_vec(), c.weights[..=pole].to_vec())?;
        let right = BSplineCurve::new(p, right_knots, c.points[pole..].to_vec(), c.weights[pole..].to_vec())?;
        Ok((left, right))
    }

    /// The tight box of the curve: the union of its segments' boxes.
    pub fn bounding_box(&self) -> Result<Aabb> {
        let segs = self.to_segments()?;
        Ok(segs.iter().skip(1).fold(segs[0].bounding_box(), |b, s| b.union(&s.bounding_box())))
    }

    /// Arclength over the domain to relative accuracy `rel` (per span; see
    /// [`RationalBezier::arclength`]): (length, estimated absolute error).
    pub fn arclength(&self, rel: f64) -> Result<(f64, f64)> {
        Ok(self.to_segments()?.iter().map(|s| s.arclength(rel)).fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1)))
    }
}

/// The homogeneous blossom of span k of the degree-p spline with homogeneous poles `hom` and `knots`, at
/// the p arguments `arg(0)`, …, `arg(p − 1)` (de Boor's recursion, one argument a level).
fn blossom(hom: &[DVec4], t: &[f64], p: usize, k: usize, arg: impl Fn(usize) -> f64) -> DVec4 {
    let mut d = hom[k - p..=k].to_vec();
    for r in 1..=p {
        let x = arg(r - 1);
        for j in (r..=p).rev() {
            let (lo, hi) = (t[k - p + j], t[k + 1 + j - r]);
            let alpha = (x - lo) / (hi - lo);
            d[j] = d[j - 1] * (1.0 - alpha) + d[j] * alpha;
        }
    }
    d[p]
}

/// The Bézier form of every non-empty span of the degree-p spline with homogeneous poles `hom` (a curve's
/// or a surface's column or row) and a valid knot vector: (span, p + 1 homogeneous Bézier points
/// b_i = f(a^{p−i}, b^i)).
pub fn homogeneous_bezier_spans(hom: &[DVec4], knots: &[f64], p: usize) -> Vec<([f64; 2], Vec<DVec4>)> {
    (p..hom.len())
        .filter(|&k| knots[k + 1] > knots[k])
        .map(|k| {
            let (a, b) = (knots[k], knots[k + 1]);
            ([a, b], (0..=p).map(|i| blossom(hom, knots, p, k, |r| if r < p - i { a } else { b })).collect())
        })
        .collect()
}

/// The degree, knots, poles and weights of one B-spline through `segments`, unvalidated (see
/// [`BSplineCurve::from_segments`]; an exporter writes them whatever a B-spline's own limits say): segments
/// raised to the highest degree, each one's weights scaled so a shared end point keeps the previous
/// segment's (scaled) weight, knots of multiplicity p at the joints.
#[allow(clippy::type_complexity)]
pub fn join_segments(segments: &[RationalBezier]) -> Result<(usize, Vec<f64>, Vec<glam::DVec3>, Vec<f64>)> {
    let Some(first) = segments.first() else {
        return Err(CoreError::DegreeTooLow {
            what: ElementPath::element("B-spline").field("segments"),
            min: 1,
            got: 0,
        });
    };
    let p = segments.iter().map(RationalBezier::degree).max().unwrap_or(1);
    let mut knots = vec![first.interval()[0]; p + 1];
    let (mut points, mut weights) = (Vec::new(), Vec::new());
    let mut u = first.interval()[0];
    for (k, s) in segments.iter().enumerate() {
        let s = elevated_to(s, p)?;
        let w = s.weights();
        let scale = if k > 0 { weights.last().copied().unwrap_or(1.0) / w[0] } else { 1.0 };
        if k > 0 {
            knots.extend(std::iter::repeat_n(u, p));
        }
        let skip = usize::from(k > 0);
        points.extend(s.points()[skip..].iter().copied());
        weights.extend(w[skip..].iter().map(|x| x * scale));
        u += s.span();
    }
    knots.extend(std::iter::repeat_n(u, p + 1));
    Ok((p, knots, points, weights))
}

/// Segment `s` raised to degree `p` (≥ its own).
fn elevated_to(s: &RationalBezier, p: usize) -> Result<RationalBezier> {
    let mut s = s.clone();
    while s.degree() < p {
        s = s.elevate()?;
    }
    Ok(s)
}
