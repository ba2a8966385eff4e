//! Rational B-spline curves as the formats store them, and their exact conversion to and from rational
//! Bézier segments ([derivation](../../../docs/derivations/interchange.md)).
//!
//! **Import**: span [U_k, U_k+1] of a degree-p B-spline has the Bézier points b_i = f(U_k^{p−i}, U_{k+1}^i),
//! f the span's blossom, evaluated by de Boor's recursion with one argument per level on the homogeneous
//! poles (w P, w). Only the span's own 2p knots enter, so unclamped knot vectors need no clamping step.
//!
//! **Export**: segments raised to the highest degree p, segment k's weights scaled by s_k
//! (s_0 = 1, s_{k+1} = s_k w_{k,p} / w_{k+1,0}) so a shared end point has one weight, interior knots of
//! multiplicity p (C0 joints) at the segment intervals.

use glam::{DVec3, DVec4};
use ratbez_core::curve::RationalBezier;

use crate::error::{ExchangeError, Result};

/// A rational B-spline curve: `poles.len() + degree + 1` knots, one weight per pole.
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsCurve {
    /// The degree p ≥ 1.
    pub degree: usize,
    /// The knot vector, non-decreasing, with multiplicities written out.
    pub knots: Vec<f64>,
    /// The control points.
    pub poles: Vec<DVec3>,
    /// Their weights, finite and > 0.
    pub weights: Vec<f64>,
}

impl NurbsCurve {
    /// Checks the counts, the knot order, finiteness and the signs of the weights; `what` names the entity.
    pub fn validate(&self, what: &str) -> Result<()> {
        let bad = |reason: String| Err(ExchangeError::entity(what, reason));
        let (p, n) = (self.degree, self.poles.len());
        if p == 0 {
            return bad("degree 0 (a curve needs degree ≥ 1)".into());
        }
        if p > ratbez_core::limits::MAX_CURVE_DEGREE {
            return bad(format!(
                "degree {p} is above the largest ratbez accepts, {}",
                ratbez_core::limits::MAX_CURVE_DEGREE
            ));
        }
        if n < p + 1 {
            return bad(format!("{n} control points for degree {p} (at least {} needed)", p + 1));
        }
        if self.weights.len() != n {
            return bad(format!("{n} control points but {} weights", self.weights.len()));
        }
        if self.knots.len() != n + p + 1 {
            return bad(format!(
                "{} knots for {n} control points of degree {p} ({} expected)",
                self.knots.len(),
                n + p + 1
            ));
        }
        if let Some(i) = self.knots.iter().position(|k| !k.is_finite()) {
            return bad(format!("knot {i} is not a finite number"));
        }
        if let Some(i) = self.knots.windows(2).position(|w| w[1] < w[0]) {
            return bad(format!(
                "the knots decrease at index {}: {} after {}",
                i + 1,
                self.knots[i + 1],
                self.knots[i]
            ));
        }
        if let Some(i) = self.poles.iter().position(|q| !q.is_finite()) {
            return bad(format!("control point {i} is not finite"));
        }
        if let Some(i) = self.weights.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
            return bad(format!("weight {i} is {} (weights must be finite and > 0)", self.weights[i]));
        }
        if self.knots[n] <= self.knots[p] {
            return bad(format!("the domain [{}, {}] is empty", self.knots[p], self.knots[n]));
        }
        Ok(())
    }

    /// The parameter domain [U_p, U_n].
    pub fn domain(&self) -> [f64; 2] {
        [self.knots[self.degree], self.knots[self.poles.len()]]
    }

    /// The exact rational Bézier segments, one per non-empty knot span, each with its span as interval
    /// (see the module notes). Call [`NurbsCurve::validate`] first.
    pub fn to_segments(&self, what: &str) -> Result<Vec<RationalBezier>> {
        self.validate(what)?;
        let hom: Vec<DVec4> = self.poles.iter().zip(&self.weights).map(|(q, &w)| (*q * w).extend(w)).collect();
        bezier_spans(&hom, &self.knots, self.degree)
            .into_iter()
            .map(|(interval, bez)| segment_from_homogeneous(&bez, interval, what))
            .collect()
    }

    /// One B-spline through `segments` (consecutive, each starting where the previous ends), exactly (see
    /// the module notes). Segments whose intervals do not follow each other keep their lengths and are
    /// placed one after the other from the first segment's start.
    pub fn from_segments(segments: &[RationalBezier]) -> Result<NurbsCurve> {
        let (degree, knots, poles, weights) = ratbez_core::bspline::join_segments(segments)
            .map_err(|e| ExchangeError::export("a curve", e.to_string()))?;
        Ok(NurbsCurve { degree, knots, poles, weights })
    }
}

/// Segment `s` raised to degree `p` (≥ its own).
pub fn elevate_to(s: &RationalBezier, p: usize) -> Result<RationalBezier> {
    let mut s = s.clone();
    while s.degree() < p {
        s = s.elevate().map_err(|e| ExchangeError::export("a segment", e.to_string()))?;
    }
    Ok(s)
}

/// The Bézier form of every non-empty span of the B-spline with homogeneous poles `hom`, `knots` and
/// degree `p` (validated): (span, p + 1 homogeneous Bézier points).
pub(crate) fn bezier_spans(hom: &[DVec4], knots: &[f64], p: usize) -> Vec<([f64; 2], Vec<DVec4>)> {
    ratbez_core::bspline::homogeneous_bezier_spans(hom, knots, p)
}

/// A segment from homogeneous points (w·P, w).
pub(crate) fn segment_from_homogeneous(h: &[DVec4], interval: [f64; 2], what: &str) -> Result<RationalBezier> {
    let weights: Vec<f64> = h.iter().map(|q| q.w).collect();
    if let Some(i) = weights.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(ExchangeError::entity(
            what,
            format!("a Bézier weight of the span {interval:?} is {} (index {i})", weights[i]),
        ));
    }
    let points = h.iter().map(|q| q.truncate() / q.w).collect();
    RationalBezier::with_interval(points, weights, interval).map_err(|e| ExchangeError::entity(what, e.to_string()))
}

/// Evaluate a B-spline at `u` by de Boor (for tests: independent of the Bézier conversion).
pub fn de_boor(c: &NurbsCurve, u: f64) -> DVec3 {
    let p = c.degree;
    let n = c.poles.len();
    let k = (p..n).rev().find(|&k| c.knots[k] <= u && c.knots[k + 1] > c.knots[k]).unwrap_or(p);
    let mut d: Vec<DVec4> =
        c.poles[k - p..=k].iter().zip(&c.weights[k - p..=k]).map(|(q, &w)| (*q * w).extend(w)).collect();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let (lo, hi) = (c.knots[k - p + j], c.knots[k + 1 + j - r]);
            let alpha = (u - lo) / (hi - lo);
            d[j] = d[j - 1] * (1.0 - alpha) + d[j] * alpha;
        }
    }
    d[p].truncate() / d[p].w
}
