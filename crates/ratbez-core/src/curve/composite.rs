//! [`CompositeCurve`]: segments of their own degrees joined end to end over increasing knots
//! u_0 < u_1 < … < u_p (segment i lives on [u_i, u_{i+1}]), open or closed.

use glam::DVec3;

use super::{joints, Joint, JointTolerances, RationalBezier};
use crate::error::{CoreError, Result};
use crate::path::ElementPath;

/// A composite rational Bézier curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CompositeCurve {
    segments: Vec<RationalBezier>,
    closed: bool,
}

/// Relative tolerance for "the segments meet" and "the intervals follow each other".
const MEET_TOL: f64 = 1e-9;

impl CompositeCurve {
    /// Validates: at least one segment; interval i ends where interval i+1 starts; the last control point of
    /// each segment equals the first of the next (and, if `closed`, the last of the curve equals the first).
    pub fn new(segments: Vec<RationalBezier>, closed: bool) -> Result<Self> {
        Self::named(segments, closed, &ElementPath::element("curve"))
    }

    /// Like [`CompositeCurve::new`], naming the curve in errors.
    pub fn named(segments: Vec<RationalBezier>, closed: bool, what: &ElementPath) -> Result<Self> {
        if segments.is_empty() {
            return Err(CoreError::BadComposite { what: what.clone(), reason: "no segments".into() });
        }
        let scale =
            segments.iter().flat_map(|s| s.points().iter()).fold(0.0f64, |m, p| m.max(p.abs().max_element())).max(1.0);
        for i in 0..segments.len() - 1 {
            let (a, b) = (&segments[i], &segments[i + 1]);
            let (ua, ub) = (a.interval()[1], b.interval()[0]);
            if (ua - ub).abs() > MEET_TOL * ua.abs().max(ub.abs()).max(1.0) {
                return Err(CoreError::BadComposite {
                    what: what.segment(i + 1),
                    reason: format!("interval starts at {ub} but the previous segment ends at {ua}"),
                });
            }
            let gap = a.points()[a.degree()].distance(b.points()[0]);
            if gap > MEET_TOL * scale {
                return Err(CoreError::BadComposite {
                    what: what.segment(i + 1),
                    reason: format!("first point is {gap:e} away from the last point of segment {i}"),
                });
            }
        }
        if closed {
            let last = segments.last().expect("non-empty");
            let gap = last.points()[last.degree()].distance(segments[0].points()[0]);
            if gap > MEET_TOL * scale {
                return Err(CoreError::BadComposite {
                    what: what.clone(),
                    reason: format!("closed, but the last point is {gap:e} away from the first point"),
                });
            }
        }
        Ok(CompositeCurve { segments, closed })
    }

    /// The segments.
    pub fn segments(&self) -> &[RationalBezier] {
        &self.segments
    }
    /// Whether the curve is closed.
    pub fn is_closed(&self) -> bool {
        self.closed
    }
    /// Knots u_0 … u_p.
    pub fn knots(&self) -> Vec<f64> {
        let mut k: Vec<f64> = self.segments.iter().map(|s| s.interval()[0]).collect();
        k.push(self.segments.last().expect("non-empty").interval()[1]);
        k
    }
    /// The global parameter domain [u_0, u_p].
    pub fn domain(&self) -> [f64; 2] {
        [self.segments[0].interval()[0], self.segments.last().expect("non-empty").interval()[1]]
    }

    /// The segment index and local parameter t of global parameter u. For a closed curve u is taken
    /// modulo the period; for an open one it must lie in the domain.
    pub fn locate(&self, u: f64) -> Result<(usize, f64)> {
        let [lo, hi] = self.domain();
        let mut u = u;
        if !u.is_finite() {
            return Err(CoreError::ParameterOutOfRange { what: ElementPath::element("curve"), value: u, lo, hi });
        }
        if self.closed {
            u = lo + (u - lo).rem_euclid(hi - lo);
        } else if u < lo || u > hi {
            return Err(CoreError::ParameterOutOfRange { what: ElementPath::element("curve"), value: u, lo, hi });
        }
        let i = self.segments.partition_point(|s| s.interval()[1] <= u).min(self.segments.len() - 1);
        let s = &self.segments[i];
        Ok((i, s.to_local(u).clamp(0.0, 1.0)))
    }

    /// X(u).
    pub fn eval(&self, u: f64) -> Result<DVec3> {
        Ok(self.d3(u)?[0])
    }

    /// [X, X', X'', X'''] at global parameter u, derivatives with respect to u.
    pub fn d3(&self, u: f64) -> Result<[DVec3; 4]> {
        let (i, t) = self.locate(u)?;
        Ok(self.segments[i].eval_d3_u(t))
    }

    /// The continuity report for every junction (p − 1 for an open curve, p for a closed one).
    pub fn joints(&self, tol: &JointTolerances) -> Vec<Joint> {
        let n = self.segments.len();
        let count = if self.closed { n } else { n - 1 };
        (0..count).map(|i| joints::joint(i, &self.segments[i], &self.segments[(i + 1) % n], tol)).collect()
    }

    /// Replace segment `i`'s weights (the points and intervals stay).
    pub fn set_weights(&mut self, i: usize, weights: Vec<f64>) -> Result<()> {
        let s = self.segments.get(i).ok_or_else(|| CoreError::NoSuchElement {
            what: ElementPath::element("curve").segment(i),
            kind: "segment",
        })?;
        self.segments[i] = s.with_weights(weights)?;
        Ok(())
    }
}
