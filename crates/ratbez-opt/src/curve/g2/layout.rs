//! The joints' linear constraints in log-weights and the layout of every segment's free weights in the
//! global vector z (derivation in the parent module).

use nalgebra::DVector;
use ratbez_core::curve::{CompositeCurve, JointTolerances, ParamCurve, RationalBezier};
use ratbez_core::document::FairingSpec;
use ratbez_core::DVec3;
use ratbez_core::ElementPath;

use super::JointReport;
use crate::criterion::Criterion;
use crate::error::{OptError, Result};
use crate::fair::segment_criterion;

/// K = (n−1)/n·‖Δ×Δ‖/‖Δ‖³ and the binormal at the start (`end` false) or the end of a segment.
pub(super) fn end_constant(seg: &RationalBezier, end: bool) -> (f64, DVec3, f64) {
    let b = seg.points();
    let n = seg.degree();
    if n < 2 {
        let t = b[1] - b[0];
        return (0.0, DVec3::ZERO, t.length());
    }
    let f = (n - 1) as f64 / n as f64;
    let (t, nx) = if end { (b[n] - b[n - 1], b[n - 1] - b[n - 2]) } else { (b[1] - b[0], b[2] - b[1]) };
    let binormal = if end { nx.cross(t) } else { t.cross(nx) };
    let l = t.length();
    (f * binormal.length() / (l * l * l), binormal, l)
}

/// Why the joint after segment `l` cannot be made G2 by weights, or `None` when it can (or already is,
/// with zero curvature on both sides: `Some(None)`-like cases are returned as `Ok(false)`).
pub(super) fn reachability(l: &RationalBezier, r: &RationalBezier, g1: bool) -> std::result::Result<bool, String> {
    if !g1 {
        return Err("the joint is not G1 (the points decide tangent continuity; weights cannot make it)".into());
    }
    let (kl, bl, tl) = end_constant(l, true);
    let (kr, br, tr) = end_constant(r, false);
    if tl == 0.0 || tr == 0.0 {
        return Err("coincident control points at the joint: the tangent is not defined by the polygon".into());
    }
    let scale = bl.length().max(br.length());
    let zero = |b: DVec3| b.length() <= 1e-12 * scale.max(f64::MIN_POSITIVE);
    match (kl == 0.0 || zero(bl), kr == 0.0 || zero(br)) {
        (true, true) => return Ok(false),
        (true, false) | (false, true) => {
            return Err(
                "the curvature is zero on one side only (its first three points are collinear, or it is a line) \
                 and no positive weight makes the other side's zero"
                    .into(),
            )
        }
        _ => {}
    }
    let (ul, ur) = (bl.normalize(), br.normalize());
    if ul.cross(ur).length() > 1e-7 {
        return Err("the osculating planes of the two sides differ (the points decide them)".into());
    }
    if ul.dot(ur) < 0.0 {
        return Err("the curvature has opposite signs on the two sides (an inflection at the joint)".into());
    }
    Ok(true)
}

/// One linear constraint Σ coef·z = rhs over the global variable vector.
#[derive(Debug, Clone)]
pub(super) struct Row {
    /// (segment, local variable, coefficient).
    pub(super) terms: Vec<(usize, usize, f64)>,
    pub(super) rhs: f64,
}

/// The per-segment criteria and where their variables sit in z. A held segment keeps its criterion (for
/// its value) but no variables; its `normal` weights are the held ones.
#[derive(Default)]
pub(super) struct Layout {
    pub(super) held: Vec<bool>,
    pub(super) criteria: Vec<Option<crate::curve::SegmentCriterion>>,
    /// Normal-form weights at the start, per segment.
    pub(super) normal: Vec<Vec<f64>>,
    /// Free weight indices per segment.
    pub(super) free: Vec<Vec<usize>>,
    pub(super) offset: Vec<usize>,
    pub(super) dim: usize,
}

pub(super) fn build_layout(
    segs: &[RationalBezier],
    spec: &FairingSpec,
    what: &ElementPath,
    held: &[Option<Vec<f64>>],
) -> Result<Layout> {
    let mut layout = Layout::default();
    for (s, seg) in segs.iter().enumerate() {
        let at = what.segment(s);
        let movable = seg.degree() >= 2 && (1..seg.degree()).any(|i| !spec.fixed().contains(&i));
        let (c, normal, free) = if movable {
            let c = segment_criterion(seg, spec, &at).map_err(|e| e.located(&at))?;
            match &held[s] {
                Some(w) => (Some(c), w.clone(), Vec::new()),
                None => {
                    let normal = c.weights(&c.start());
                    let free = c.free_indices().to_vec();
                    (Some(c), normal, free)
                }
            }
        } else {
            let normal = seg.standard_weights().map_err(|e| OptError::from(e).located(&at))?.0;
            (None, normal, Vec::new())
        };
        layout.offset.push(layout.dim);
        layout.dim += free.len();
        layout.held.push(held[s].is_some());
        layout.criteria.push(c);
        layout.normal.push(normal);
        layout.free.push(free);
    }
    Ok(layout)
}

/// The joints and the rows of A z = b for the reachable ones.
/// Joint `j`'s report from the points alone (reachable or why not, the curvatures on both sides), and
/// whether its G2 condition is an equation on the weights (`Ok(true)`).
pub(super) fn joint_report(
    curve: &CompositeCurve,
    j: usize,
    g1: bool,
) -> (JointReport, std::result::Result<bool, String>) {
    let segs = curve.segments();
    let (l, r) = (j, (j + 1) % segs.len());
    let before = [segs[l].curvature(1.0), segs[r].curvature(0.0)];
    let mut report =
        JointReport { index: j, reachable: true, reason: None, curvature_before: before, curvature_after: before };
    let reach = reachability(&segs[l], &segs[r], g1);
    match &reach {
        Err(why) => {
            report.reachable = false;
            report.reason = Some(why.clone());
        }
        Ok(false) => report.reason = Some("G2 by the points: zero curvature on both sides".into()),
        Ok(true) => {}
    }
    (report, reach)
}

pub(super) fn constraints(curve: &CompositeCurve, layout: &Layout) -> (Vec<Row>, Vec<JointReport>) {
    let segs = curve.segments();
    let n = segs.len();
    let tol = JointTolerances::default();
    let g1: Vec<bool> = curve.joints(&tol).iter().map(|j| j.g1).collect();
    let count = if curve.is_closed() { n } else { n - 1 };
    let mut rows = Vec::new();
    let mut joints = Vec::new();
    for j in 0..count {
        let (l, r) = (j, (j + 1) % n);
        let (mut report, reach) = joint_report(curve, j, g1.get(j).copied().unwrap_or(false));
        match reach {
            Err(_) | Ok(false) => {}
            Ok(true) => {
                let (kl, _, _) = end_constant(&segs[l], true);
                let (kr, _, _) = end_constant(&segs[r], false);
                let mut row = Row { terms: Vec::new(), rhs: kr.ln() - kl.ln() };
                let nl = segs[l].degree();
                for (s, idx, coef) in
                    [(l, nl, 1.0), (l, nl - 2, 1.0), (l, nl - 1, -2.0), (r, 0, -1.0), (r, 2, -1.0), (r, 1, 2.0)]
                {
                    match layout.free[s].iter().position(|&f| f == idx) {
                        Some(k) => row.terms.push((s, k, coef)),
                        None => row.rhs -= coef * layout.normal[s][idx].ln(),
                    }
                }
                if row.terms.iter().all(|t| t.2 == 0.0) || row.terms.is_empty() {
                    if row.rhs.abs() > 1e-12 {
                        report.reachable = false;
                        report.reason = Some("every weight that sets the curvature at this joint is fixed".into());
                    }
                } else {
                    rows.push(row);
                }
            }
        }
        joints.push(report);
    }
    (rows, joints)
}

pub(super) fn start_point(layout: &Layout) -> DVector<f64> {
    let mut z = DVector::zeros(layout.dim);
    for (s, free) in layout.free.iter().enumerate() {
        for (k, &i) in free.iter().enumerate() {
            z[layout.offset[s] + k] = layout.normal[s][i].ln();
        }
    }
    z
}

pub(super) fn segment_x(layout: &Layout, s: usize, z: &DVector<f64>) -> Vec<f64> {
    if layout.held[s] {
        let c = layout.criteria[s].as_ref().expect("held segments keep their criterion");
        return c.free_indices().iter().map(|&i| layout.normal[s][i]).collect();
    }
    (0..layout.free[s].len()).map(|k| z[layout.offset[s] + k].exp()).collect()
}

pub(super) fn segment_weights(layout: &Layout, s: usize, z: &DVector<f64>) -> Vec<f64> {
    if layout.held[s] {
        return layout.normal[s].clone();
    }
    match &layout.criteria[s] {
        Some(c) => c.weights(&segment_x(layout, s, z)),
        None => layout.normal[s].clone(),
    }
}

pub(super) fn segment_value(layout: &Layout, s: usize, z: &DVector<f64>) -> f64 {
    match &layout.criteria[s] {
        Some(c) => c.value(&segment_x(layout, s, z)),
        // Lines and fully fixed segments: the value does not change; see `fair::segment_value`.
        None => 0.0,
    }
}

/// A as a dense-per-row sparse matrix times a vector, and Aᵀ times a vector.
pub(super) fn a_mul(rows: &[Row], layout: &Layout, z: &DVector<f64>) -> DVector<f64> {
    DVector::from_iterator(
        rows.len(),
        rows.iter().map(|r| r.terms.iter().map(|&(s, k, c)| c * z[layout.offset[s] + k]).sum()),
    )
}

pub(super) fn at_mul(rows: &[Row], layout: &Layout, mu: &DVector<f64>) -> DVector<f64> {
    let mut out = DVector::zeros(layout.dim);
    for (j, r) in rows.iter().enumerate() {
        for &(s, k, c) in &r.terms {
            out[layout.offset[s] + k] += c * mu[j];
        }
    }
    out
}
