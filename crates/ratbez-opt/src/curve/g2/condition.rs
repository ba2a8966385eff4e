//! The joints' G2 conditions: which joints weights can make G2 (from the points), and each reachable
//! joint's condition c(z) = φ_L(z_L) − φ_R(z_R) − ln(K_R/K_L) = 0 on the log free weights z, with its
//! linearisation and curvature (derivation in `docs/derivations/g2.md`).

use nalgebra::{DMatrix, DVector};
use ratbez_core::curve::{CompositeCurve, JointTolerances, ParamCurve, RationalBezier};
use ratbez_core::DVec3;

use super::layout::{Layout, Row};
use super::JointReport;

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

/// Joint `joint`'s G2 condition: the end of segment `left` against the start of `right`.
#[derive(Debug, Clone)]
pub(super) struct Condition {
    pub(super) left: usize,
    pub(super) right: usize,
    /// ln K_R − ln K_L: the points' part of the curvatures.
    pub(super) rhs: f64,
    /// The condition as a row when it is linear in z (neither side eliminates a weight): then
    /// c(z) = row·z − row.rhs for every z and its linearisation is the row itself.
    linear: Option<Row>,
}

/// The joints' reports and the G2 conditions of the reachable ones. A joint whose condition no free
/// weight touches is reported unreachable unless the points already make it G2.
pub(super) fn constraints(
    curve: &CompositeCurve,
    layout: &Layout,
    z: &DVector<f64>,
) -> (Vec<Condition>, Vec<JointReport>) {
    let segs = curve.segments();
    let n = segs.len();
    let tol = JointTolerances::default();
    let g1: Vec<bool> = curve.joints(&tol).iter().map(|j| j.g1).collect();
    let count = if curve.is_closed() { n } else { n - 1 };
    let mut conditions = Vec::new();
    let mut joints = Vec::new();
    for j in 0..count {
        let (l, r) = (j, (j + 1) % n);
        let (mut report, reach) = joint_report(curve, j, g1.get(j).copied().unwrap_or(false));
        if reach == Ok(true) {
            let (kl, _, _) = end_constant(&segs[l], true);
            let (kr, _, _) = end_constant(&segs[r], false);
            let mut cond = Condition { left: l, right: r, rhs: kr.ln() - kl.ln(), linear: None };
            let (left, right) = (side(layout, l, true, z), side(layout, r, false, z));
            let moved = left.grad.iter().chain(&right.grad).any(|g| *g != 0.0);
            if moved {
                if !layout.eliminates(l) && !layout.eliminates(r) {
                    cond.linear = Some(linearise_one(&cond, layout, z).0);
                }
                conditions.push(cond);
            } else if (left.value - right.value - cond.rhs).abs() > 1e-12 {
                report.reachable = false;
                report.reason = Some("every weight that sets the curvature at this joint is fixed".into());
            }
        }
        joints.push(report);
    }
    (conditions, joints)
}

/// φ = ln ω_a − 2 ln ω_b + ln ω_c (a, b, c = 0, 1, 2 at the start, n, n−1, n−2 at the end): the weights'
/// part of ln κ there, with its gradient and Hessian over the segment's variables z_s.
pub(super) struct Side {
    pub(super) value: f64,
    pub(super) grad: Vec<f64>,
    /// None where φ is linear in z_s (every weight a free one or a constant).
    pub(super) hess: Option<DMatrix<f64>>,
}

/// ω_i as a function of z_s: free weights are x = e^z, and the two-point form's eliminated weights are
/// affine in x with the criterion's constant Jacobian J, so ∂ω_i/∂z_k = J_ik x_k =: D_ik and
/// ∂D_ik/∂z_l = δ_kl D_ik. Hence ∂φ/∂z_k = Σ_i c_i D_ik/ω_i and
/// ∂²φ/∂z_k∂z_l = Σ_i c_i (δ_kl D_ik/ω_i − D_ik D_il/ω_i²), which vanishes when each ω_i is one x_k or fixed.
pub(super) fn side(layout: &Layout, s: usize, end: bool, z: &DVector<f64>) -> Side {
    let w = layout.weights_at(s, z);
    let n = w.len() - 1;
    let idx = if end { [n, n - 1, n - 2] } else { [0, 1, 2] };
    let coef = [1.0, -2.0, 1.0];
    let value = idx.iter().zip(coef).map(|(&i, c)| c * w[i].ln()).sum();
    let m = layout.variables(s);
    let d = |i: usize, k: usize| layout.weight_derivative(s, z, i, k);
    let grad = (0..m).map(|k| idx.iter().zip(coef).map(|(&i, c)| c * d(i, k) / w[i]).sum()).collect();
    let hess = layout.eliminates(s).then(|| {
        DMatrix::from_fn(m, m, |k, l| {
            idx.iter()
                .zip(coef)
                .map(|(&i, c)| {
                    let diag = if k == l { d(i, k) / w[i] } else { 0.0 };
                    c * (diag - d(i, k) * d(i, l) / (w[i] * w[i]))
                })
                .sum()
        })
    });
    Side { value, grad, hess }
}

impl Condition {
    /// Linear in z: its row is the same at every z.
    pub(super) fn is_linear(&self) -> bool {
        self.linear.is_some()
    }
}

/// The conditions' values c(z).
pub(super) fn values(conditions: &[Condition], layout: &Layout, z: &DVector<f64>) -> DVector<f64> {
    DVector::from_iterator(
        conditions.len(),
        conditions.iter().map(|c| match &c.linear {
            Some(row) => row_dot(row, layout, z) - row.rhs,
            None => side(layout, c.left, true, z).value - side(layout, c.right, false, z).value - c.rhs,
        }),
    )
}

fn row_dot(row: &Row, layout: &Layout, z: &DVector<f64>) -> f64 {
    row.terms.iter().map(|&(s, k, g)| g * z[layout.offset[s] + k]).sum()
}

/// The conditions linearised at z, as rows of A p = −c(z) in the step p (each row's `rhs` is (Az − c)_j,
/// so b − Az = −c), their values, and the Hessians ±∇²φ of the two sides (left, right) where not zero.
pub(super) struct Linearised {
    pub(super) rows: Vec<Row>,
    pub(super) values: DVector<f64>,
    pub(super) curvature: Vec<[Option<DMatrix<f64>>; 2]>,
}

pub(super) fn linearise(conditions: &[Condition], layout: &Layout, z: &DVector<f64>) -> Linearised {
    let mut rows = Vec::with_capacity(conditions.len());
    let mut vals = Vec::with_capacity(conditions.len());
    let mut curvature = Vec::with_capacity(conditions.len());
    for c in conditions {
        let (row, value, hess) = match &c.linear {
            Some(row) => (row.clone(), row_dot(row, layout, z) - row.rhs, [None, None]),
            None => linearise_one(c, layout, z),
        };
        rows.push(row);
        vals.push(value);
        curvature.push(hess);
    }
    Linearised { rows, values: DVector::from_vec(vals), curvature }
}

/// One condition's row, value and side Hessians at z.
fn linearise_one(c: &Condition, layout: &Layout, z: &DVector<f64>) -> (Row, f64, [Option<DMatrix<f64>>; 2]) {
    let (l, r) = (side(layout, c.left, true, z), side(layout, c.right, false, z));
    let value = l.value - r.value - c.rhs;
    let mut terms = Vec::with_capacity(l.grad.len() + r.grad.len());
    terms.extend(l.grad.iter().enumerate().filter(|g| *g.1 != 0.0).map(|(k, g)| (c.left, k, *g)));
    terms.extend(r.grad.iter().enumerate().filter(|g| *g.1 != 0.0).map(|(k, g)| (c.right, k, -*g)));
    let row = Row { terms, rhs: 0.0 };
    let rhs = row_dot(&row, layout, z) - value;
    (Row { rhs, ..row }, value, [l.hess, r.hess.map(|h| -h)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratbez_core::document::{At, CriterionName, FairingSpec};
    use ratbez_core::ElementPath;

    /// φ's gradient and Hessian on the two-point form (eliminated weights 1 and 2 of a cubic, so φ at the
    /// start is nonlinear in z) against central differences of the value.
    #[test]
    fn side_derivatives_match_central_differences() {
        let pts = [[0.0, 0.0], [1.0, 2.0], [3.0, 2.5], [4.0, 0.5]].map(|p| DVec3::new(p[0], p[1], 0.0)).to_vec();
        let seg = RationalBezier::new(pts, vec![1.0, 1.3, 0.8, 1.1]).unwrap();
        let spec = FairingSpec { at: Some(At::Params(0.2, 0.8)), ..FairingSpec::new(CriterionName::Stiffness) };
        let held = [super::super::layout::Hold::Free];
        let layout = super::super::layout::build_layout(&[seg], &[0], &spec, &ElementPath::default(), &held).unwrap();
        assert!(layout.eliminates(0));
        let z = super::super::layout::start_point(&layout) + DVector::from_vec(vec![0.1, -0.2]);
        for end in [false, true] {
            let s = side(&layout, 0, end, &z);
            let h = s.hess.expect("nonlinear");
            let h_step = 1e-5;
            for k in 0..2 {
                let mut zp = z.clone();
                zp[k] += h_step;
                let mut zm = z.clone();
                zm[k] -= h_step;
                let (p, m) = (side(&layout, 0, end, &zp), side(&layout, 0, end, &zm));
                let g = (p.value - m.value) / (2.0 * h_step);
                assert!((g - s.grad[k]).abs() <= 1e-8 * (1.0 + g.abs()), "end {end} ∂{k}: {g} vs {}", s.grad[k]);
                for l in 0..2 {
                    let hl = (p.grad[l] - m.grad[l]) / (2.0 * h_step);
                    assert!(
                        (hl - h[(k, l)]).abs() <= 1e-7 * (1.0 + hl.abs()),
                        "end {end} ∂{k}∂{l}: {hl} vs {}",
                        h[(k, l)]
                    );
                }
            }
        }
    }
}
