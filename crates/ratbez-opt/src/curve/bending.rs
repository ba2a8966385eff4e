//! The local bending energy κ²‖X'‖ at segment ends (thesis ch. 2) and its closed-form minimum for composite
//! cubic curves (Prop. 2.5).
//!
//! The derivation and its checks: [`docs/derivations/bending.md`](../../../../docs/derivations/bending.md).

use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;

use crate::error::{OptError, Result};

/// The result for one cubic segment.
#[derive(Debug, Clone, PartialEq)]
pub struct BendingSegment {
    /// Sum of the two end energies with the document's weights.
    pub before: f64,
    /// The same with the optimal weights.
    pub after: f64,
    /// Optimal weights in chain form (c, c, d, d).
    pub weights: [f64; 4],
    /// End energies [at u_i, at u_{i+1}] after fairing (equal, Remark 2.6b).
    pub ends_after: [f64; 2],
}

/// D = ‖(p1 − p0)×(p2 − p0)‖² / ‖p1 − p0‖⁵, with a typed error for coincident or collinear points. `what`
/// is only formatted when there is an error (this runs per segment in a hot loop).
fn end_coefficient(p0: DVec3, p1: DVec3, p2: DVec3, end: &str, what: impl Fn() -> ElementPath) -> Result<f64> {
    curved_end_coefficient(p0, p1, p2, end, &what)?.ok_or_else(|| OptError::DegeneratePolygon {
        what: what(),
        reason: format!(
            "the first three control points at the {end} are collinear: the bending energy there is zero for \
             every weight, so Prop. 2.5 has no positive optimum"
        ),
    })
}

/// D as [`end_coefficient`], `None` where the three points are collinear (κ = 0 at that end, for every
/// weight); coincident first points are still an error (the tangent, and with it κ²‖X'‖, is undefined).
fn curved_end_coefficient(
    p0: DVec3,
    p1: DVec3,
    p2: DVec3,
    end: &str,
    what: impl Fn() -> ElementPath,
) -> Result<Option<f64>> {
    let e = p1 - p0;
    let f = p2 - p0;
    let (el, fl) = (e.length(), f.length());
    let scale = el.max(fl).max(p0.length()).max(1e-300);
    if el <= 1e-12 * scale {
        return Err(OptError::DegeneratePolygon {
            what: what(),
            reason: format!("the first two control points at the {end} coincide: the tangent there is undefined"),
        });
    }
    let c = e.cross(f);
    if c.length() <= 1e-12 * el * fl.max(1e-300) {
        return Ok(None);
    }
    let e2 = el * el;
    Ok(Some(c.length_squared() / (e2 * e2 * el)))
}

/// κ²‖X'‖(u0) + κ²‖X'‖(u1) by Prop. 2.3 for any degree: 0 for a line and at a collinear end (κ = 0 there);
/// an error only where the energy is undefined (coincident first control points).
pub fn bending_energy_sum(seg: &RationalBezier, what: &ElementPath) -> Result<f64> {
    let n = seg.degree();
    if n < 2 {
        return Ok(0.0);
    }
    let b = seg.points();
    let d_plus = curved_end_coefficient(b[0], b[1], b[2], "start", || what.clone())?.unwrap_or(0.0);
    let d_minus = curved_end_coefficient(b[n], b[n - 1], b[n - 2], "end", || what.clone())?.unwrap_or(0.0);
    Ok(end_energies(n, seg.span(), seg.weights(), d_plus, d_minus).iter().sum())
}

/// [κ²‖X'‖(u0), κ²‖X'‖(u1)] by Prop. 2.3 for a segment of degree n ≥ 2 and any positive weights.
pub fn bending_energy_at_ends(seg: &RationalBezier, what: &ElementPath) -> Result<[f64; 2]> {
    let n = seg.degree();
    if n < 2 {
        return Err(OptError::DegreeTooLow {
            what: what.clone(),
            reason: "the bending energy needs degree ≥ 2".into(),
        });
    }
    let b = seg.points();
    let d_plus = end_coefficient(b[0], b[1], b[2], "start", || what.clone())?;
    let d_minus = end_coefficient(b[n], b[n - 1], b[n - 2], "end", || what.clone())?;
    Ok(end_energies(n, seg.span(), seg.weights(), d_plus, d_minus))
}

/// (2.3) for one segment from its D⁺, D⁻.
fn end_energies(n: usize, span: f64, w: &[f64], d_plus: f64, d_minus: f64) -> [f64; 2] {
    let k = ((n - 1) * (n - 1)) as f64 / (n as f64 * span);
    [
        k * d_plus * w[2] * w[2] * w[0] / (w[1] * w[1] * w[1]),
        k * d_minus * w[n - 2] * w[n - 2] * w[n] / (w[n - 1] * w[n - 1] * w[n - 1]),
    ]
}

/// Prop. 2.5 for every segment of a composite cubic curve (the first segment it does not apply to is the
/// error; [`fair_bending_each`] fairs the others).
pub fn fair_bending(curve: &CompositeCurve, what: &ElementPath) -> Result<Vec<BendingSegment>> {
    fair_bending_each(curve, what).into_iter().collect()
}

/// Prop. 2.5 for each segment of a composite curve, or why it does not apply to that segment (not a cubic,
/// coincident or collinear points at an end: [`OptError::not_applicable`]). Such a segment keeps its weights,
/// and the chain c, c, d, d starts again after it with c = 1 (a segment's weights are defined up to a factor,
/// and its neighbours' end derivatives do not depend on it).
pub fn fair_bending_each(curve: &CompositeCurve, what: &ElementPath) -> Vec<Result<BendingSegment>> {
    let mut c = 1.0;
    let mut out = Vec::with_capacity(curve.segments().len());
    for (i, seg) in curve.segments().iter().enumerate() {
        let one = bending_segment(seg, c, || what.segment(i));
        c = one.as_ref().map_or(1.0, |b| b.weights[3]);
        out.push(one);
    }
    out
}

/// Prop. 2.5 on one cubic segment whose chain starts with weight c.
fn bending_segment(seg: &RationalBezier, c: f64, name: impl Fn() -> ElementPath) -> Result<BendingSegment> {
    if seg.degree() != 3 {
        return Err(OptError::DegreeTooLow {
            what: name(),
            reason: format!("\"bending\" has its closed form for cubic segments; this one has degree {}", seg.degree()),
        });
    }
    let b = seg.points();
    let d_plus = end_coefficient(b[0], b[1], b[2], "start", &name)?;
    let d_minus = end_coefficient(b[3], b[2], b[1], "end", &name)?;
    let before = end_energies(3, seg.span(), seg.weights(), d_plus, d_minus).iter().sum();
    let r = (d_minus / d_plus).sqrt().sqrt();
    let d = c * r;
    let e = 4.0 / (3.0 * seg.span()) * (d_plus * d_minus).sqrt();
    Ok(BendingSegment { before, after: 2.0 * e, weights: [c, c, d, d], ends_after: [e, e] })
}
