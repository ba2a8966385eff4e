//! Curvature-continuous (G2) fairing of a composite curve by its weights alone.
//!
//! End curvature. With X(t) = p(t)/w(t), at t = 0: X' = n(ω1/ω0)Δ0 and the part of X'' normal to Δ0 is
//! n(n−1)(ω2/ω0)Δ1 (the terms along Δ0 drop out of the cross product), Δ_i = b_{i+1} − b_i. Hence
//!
//!   κ(0) = ‖X'×X''‖/‖X'‖³ = (n−1)/n · ω0ω2/ω1² · ‖Δ0×Δ1‖/‖Δ0‖³,
//!
//! and by reversal κ(1) = (n−1)/n · ω_nω_{n−2}/ω_{n−1}² · ‖Δ_{n−2}×Δ_{n−1}‖/‖Δ_{n−1}‖³ (the thesis' (2.3)
//! for the bending energy uses the same quotient). The binormal directions are Δ0×Δ1 at the start and
//! Δ_{n−2}×Δ_{n−1} at the end (X'×X'' is a positive multiple of them). A segment of degree 1 has κ = 0.
//!
//! The G2 condition. At a G1 joint of segment L's end and R's start the osculating planes and the sign of
//! the curvature are set by the points; G2 then is κ_L(1) = κ_R(0), which in log-weights y = ln ω is the
//! linear equation
//!
//!   (y^L_n + y^L_{n−2} − 2y^L_{n−1}) − (y^R_0 + y^R_2 − 2y^R_1) = ln(K_R) − ln(K_L),  K = (n−1)/n·‖Δ×Δ‖/‖Δ‖³.
//!
//! The weights are those of each segment's normal form (end weights 1 for the ends and the integrals);
//! the quotient is invariant under the reparametrisations ω_i → cρ^iω_i, so the normal form does not change
//! the curvature. Weights not free (ends, `fixed`) are constants and move to the right-hand side.
//!
//! The solve. Minimise Σ_s F_s subject to A z = b over z, the log free weights of all segments. F's Hessian
//! is block diagonal (segments are independent) and each row of A touches the two segments of its joint,
//! so the Newton–KKT step p = −H⁻¹(g + Aᵀμ), (AH⁻¹Aᵀ)μ = −AH⁻¹g needs only the blocks' factorisations and a
//! tridiagonal system (cyclic for closed curves): O(segments). A block that is not positive definite is
//! shifted by a multiple of the identity for the step (the result's check uses the unshifted Hessian), and
//! steps are accepted by an Armijo backtracking on Σ F_s; every step keeps A z = b.

use nalgebra::{DMatrix, DVector};
use ratbez_core::curve::{CompositeCurve, JointTolerances, ParamCurve, RationalBezier};
use ratbez_core::document::{At, CriterionName, FairingSpec};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;

use crate::criterion::Criterion;
use crate::error::{check_finite, OptError, Result};
use crate::fair::segment_criterion;
use crate::report::{FairingReport, Outcome};
use crate::solve::SolveOptions;

/// The G2 outcome at one joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointReport {
    /// The joint between segment `index` and the next (the first, at the seam of a closed curve).
    pub index: usize,
    /// Whether weights can make this joint G2; otherwise `reason` says why not.
    pub reachable: bool,
    pub reason: Option<String>,
    /// Curvatures at the end of the left and the start of the right segment, with the document's weights
    /// and after the solve (from the evaluated curve, not from the closed form).
    pub curvature_before: [f64; 2],
    pub curvature_after: [f64; 2],
}

/// A G2 fairing: per segment as [`crate::fair_curve`] reports it, and per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct G2Report {
    pub segments: Vec<FairingReport>,
    pub joints: Vec<JointReport>,
}

/// K = (n−1)/n·‖Δ×Δ‖/‖Δ‖³ and the binormal at the start (`end` false) or the end of a segment.
fn end_constant(seg: &RationalBezier, end: bool) -> (f64, DVec3, f64) {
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
fn reachability(l: &RationalBezier, r: &RationalBezier, g1: bool) -> std::result::Result<bool, String> {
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
struct Row {
    /// (segment, local variable, coefficient).
    terms: Vec<(usize, usize, f64)>,
    rhs: f64,
}

/// The per-segment criteria and where their variables sit in z. A held segment keeps its criterion (for
/// its value) but no variables; its `normal` weights are the held ones.
#[derive(Default)]
struct Layout {
    held: Vec<bool>,
    criteria: Vec<Option<crate::curve::SegmentCriterion>>,
    /// Normal-form weights at the start, per segment.
    normal: Vec<Vec<f64>>,
    /// Free weight indices per segment.
    free: Vec<Vec<usize>>,
    offset: Vec<usize>,
    dim: usize,
}

/// Fair `curve` with `spec` jointly so that every joint where weights can reach G2 is G2.
pub fn fair_curve_g2(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<G2Report> {
    match (spec.criterion, spec.at()) {
        (CriterionName::Bending, _) => {
            return Err(OptError::BadSettings {
                what: what.clone(),
                reason: "\"bending\" with G2: the chain form ω_{3i±1} = ω_{3i} of Prop. 2.5 fixes every weight from \
                         the points, so the curvatures at the joints are what the points give; use \"stiffness\" or \
                         an integral criterion for G2"
                    .into(),
            })
        }
        (CriterionName::Stiffness, At::Params(..)) => {
            return Err(OptError::BadSettings {
                what: what.clone(),
                reason: "G2 with the two-parameter form is not available yet: its eliminated weights make the joint \
                         condition nonlinear; use \"at\": \"ends\" or an integral criterion"
                    .into(),
            })
        }
        _ => {}
    }
    let segs = curve.segments();
    let before_layout = build_layout(segs, spec, what, &vec![None; segs.len()])?;
    let z_doc = start_point(&before_layout);
    let before: Vec<f64> = (0..segs.len()).map(|s| segment_value(&before_layout, s, &z_doc)).collect();
    // A segment whose joint solve slides into the degenerate valley of Remark 3.5c (the stiffness at the
    // ends has its infimum 0 at collapsing middle weights) is held at its own verified minimum and the
    // solve is repeated: its joints are then met by its neighbours' weights.
    let mut held: Vec<Option<Vec<f64>>> = vec![None; segs.len()];
    let mut notes = Vec::new();
    let (layout, mut joints, z, outcome) = loop {
        let layout = build_layout(segs, spec, what, &held)?;
        let (rows, joints) = constraints(curve, &layout);
        // A document already (nearly) G2 — the last result, a small drag later — is its own warm start.
        // Otherwise start from the independent (G1) optima where they are verified minima; the SQP steps
        // reach the constraint surface along the criterion's quadratic model (a Euclidean projection would
        // move every weight alike and can land far up the criterion or in the degenerate valley).
        let z_here = start_point(&layout);
        let mut z = if residual(&rows, &layout, &z_here) <= WARM_RESIDUAL {
            z_here
        } else {
            independent_optima(&layout, &z_here, opts)
        };
        let outcome = newton(&layout, &rows, &mut z, opts);
        match outcome.degenerate.filter(|&s| held[s].is_none()) {
            Some(s) => match own_optimum(&layout, s, opts) {
                Some(w) => {
                    notes.push(format!(
                        "segment {s} held at its own minimum (the joint solve slid into the degenerate valley of \
                         Remark 3.5c)"
                    ));
                    held[s] = Some(w);
                }
                None => break (layout, joints, z, outcome),
            },
            None => break (layout, joints, z, outcome),
        }
    };
    let termination = if notes.is_empty() {
        outcome.termination.clone()
    } else {
        format!("{}; {}", outcome.termination, notes.join("; "))
    };
    let weights: Vec<Vec<f64>> = (0..segs.len()).map(|s| segment_weights(&layout, s, &z)).collect();
    let mut reports = Vec::with_capacity(segs.len());
    for (s, w) in weights.iter().enumerate() {
        let at = what.segment(s);
        let after = segment_value(&layout, s, &z);
        check_finite(&[before[s], after], "the criterion", &at)?;
        check_finite(w, "a faired weight", &at)?;
        let own = if layout.criteria[s].is_none() { Outcome::NothingToFair } else { outcome.outcome(opts) };
        reports.push(FairingReport {
            outcome: own,
            before: before[s],
            after,
            iterations: outcome.iterations,
            weights: w.clone(),
            gradient_norm: outcome.gradient_norm,
            hessian_positive_definite: outcome.local_minimum || own == Outcome::NothingToFair,
            termination: termination.clone(),
            normalisation: None,
            corners: Vec::new(),
        });
    }
    let n = segs.len();
    for j in joints.iter_mut() {
        let (l, r) = (j.index, (j.index + 1) % n);
        let at = |s: usize, w: &[f64], t: f64| {
            RationalBezier::with_interval(segs[s].points().to_vec(), w.to_vec(), segs[s].interval())
                .map_or(f64::NAN, |c| c.curvature(t))
        };
        j.curvature_after = [at(l, &weights[l], 1.0), at(r, &weights[r], 0.0)];
    }
    Ok(G2Report { segments: reports, joints })
}

/// Largest |ln κ_L − ln κ_R| over the joints (about 0.1 % curvature mismatch) at which the document's own
/// weights are taken as the start.
const WARM_RESIDUAL: f64 = 1e-3;

/// max_j |(Az − b)_j|: the largest joint mismatch in log-curvature.
fn residual(rows: &[Row], layout: &Layout, z: &DVector<f64>) -> f64 {
    rows.iter().zip(a_mul(rows, layout, z).iter()).map(|(r, v)| (v - r.rhs).abs()).fold(0.0, f64::max)
}

/// Segment s's own verified minimum, as normal-form weights.
fn own_optimum(layout: &Layout, s: usize, opts: &SolveOptions) -> Option<Vec<f64>> {
    let c = layout.criteria[s].as_ref()?;
    let sol = crate::solve::minimise_with_restart(c, opts).ok()?;
    sol.is_verified_minimum().then(|| c.weights(&sol.weights))
}

/// z with each segment's free weights replaced by its own verified minimum (the segment's solve from its
/// normal-form weights, as `fair_segment` does it).
fn independent_optima(layout: &Layout, z_doc: &DVector<f64>, opts: &SolveOptions) -> DVector<f64> {
    let mut z = z_doc.clone();
    for (s, c) in layout.criteria.iter().enumerate() {
        let Some(c) = c.as_ref().filter(|_| !layout.held[s]) else { continue };
        if let Ok(sol) = crate::solve::minimise_with_restart(c, opts) {
            if sol.is_verified_minimum() {
                for (k, x) in sol.weights.iter().enumerate() {
                    z[layout.offset[s] + k] = x.ln();
                }
            }
        }
    }
    z
}

fn build_layout(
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
fn constraints(curve: &CompositeCurve, layout: &Layout) -> (Vec<Row>, Vec<JointReport>) {
    let segs = curve.segments();
    let n = segs.len();
    let tol = JointTolerances::default();
    let g1: Vec<bool> = curve.joints(&tol).iter().map(|j| j.g1).collect();
    let count = if curve.is_closed() { n } else { n - 1 };
    let mut rows = Vec::new();
    let mut joints = Vec::new();
    for j in 0..count {
        let (l, r) = (j, (j + 1) % n);
        let before = [segs[l].curvature(1.0), segs[r].curvature(0.0)];
        let mut report =
            JointReport { index: j, reachable: true, reason: None, curvature_before: before, curvature_after: before };
        match reachability(&segs[l], &segs[r], g1.get(j).copied().unwrap_or(false)) {
            Err(why) => {
                report.reachable = false;
                report.reason = Some(why);
            }
            Ok(false) => report.reason = Some("G2 by the points: zero curvature on both sides".into()),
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

fn start_point(layout: &Layout) -> DVector<f64> {
    let mut z = DVector::zeros(layout.dim);
    for (s, free) in layout.free.iter().enumerate() {
        for (k, &i) in free.iter().enumerate() {
            z[layout.offset[s] + k] = layout.normal[s][i].ln();
        }
    }
    z
}

fn segment_x(layout: &Layout, s: usize, z: &DVector<f64>) -> Vec<f64> {
    if layout.held[s] {
        let c = layout.criteria[s].as_ref().expect("held segments keep their criterion");
        return c.free_indices().iter().map(|&i| layout.normal[s][i]).collect();
    }
    (0..layout.free[s].len()).map(|k| z[layout.offset[s] + k].exp()).collect()
}

fn segment_weights(layout: &Layout, s: usize, z: &DVector<f64>) -> Vec<f64> {
    if layout.held[s] {
        return layout.normal[s].clone();
    }
    match &layout.criteria[s] {
        Some(c) => c.weights(&segment_x(layout, s, z)),
        None => layout.normal[s].clone(),
    }
}

fn segment_value(layout: &Layout, s: usize, z: &DVector<f64>) -> f64 {
    match &layout.criteria[s] {
        Some(c) => c.value(&segment_x(layout, s, z)),
        // Lines and fully fixed segments: the value does not change; see `fair::segment_value`.
        None => 0.0,
    }
}

/// A as a dense-per-row sparse matrix times a vector, and Aᵀ times a vector.
fn a_mul(rows: &[Row], layout: &Layout, z: &DVector<f64>) -> DVector<f64> {
    DVector::from_iterator(
        rows.len(),
        rows.iter().map(|r| r.terms.iter().map(|&(s, k, c)| c * z[layout.offset[s] + k]).sum()),
    )
}

fn at_mul(rows: &[Row], layout: &Layout, mu: &DVector<f64>) -> DVector<f64> {
    let mut out = DVector::zeros(layout.dim);
    for (j, r) in rows.iter().enumerate() {
        for &(s, k, c) in &r.terms {
            out[layout.offset[s] + k] += c * mu[j];
        }
    }
    out
}

/// S = A M Aᵀ for a block-diagonal M given per segment, as its non-zero entries (a ≤ b). Rows share a
/// segment only with their neighbours (and the first with the last on a closed curve), so S is tridiagonal,
/// or tridiagonal plus the corner (0, J − 1): O(J) entries, found through the rows of each segment.
fn schur(rows: &[Row], layout: &Layout, m: &[DMatrix<f64>]) -> Sym {
    let mut by_segment: Vec<Vec<(usize, usize, f64)>> = vec![Vec::new(); layout.free.len()];
    for (j, r) in rows.iter().enumerate() {
        for &(s, k, c) in &r.terms {
            by_segment[s].push((j, k, c));
        }
    }
    let mut entries = std::collections::BTreeMap::new();
    for (s, terms) in by_segment.iter().enumerate() {
        for &(a, ka, ca) in terms {
            for &(b, kb, cb) in terms {
                if a <= b {
                    *entries.entry((a, b)).or_insert(0.0) += ca * cb * m[s][(ka, kb)];
                }
            }
        }
    }
    Sym { n: rows.len(), entries }
}

/// A symmetric matrix by its upper entries.
#[derive(Clone)]
struct Sym {
    n: usize,
    entries: std::collections::BTreeMap<(usize, usize), f64>,
}

/// Solve S x = r: by the tridiagonal (Thomas) recurrence when S is tridiagonal, with the Sherman–Morrison–
/// Woodbury correction for the corner of a closed curve, and densely only for the tiny systems (J ≤ 3)
/// where the corner and the band overlap.
fn solve_banded(s: Sym, r: &DVector<f64>) -> Option<DVector<f64>> {
    let n = s.n;
    if n == 0 {
        return Some(DVector::zeros(0));
    }
    let get = |a: usize, b: usize| s.entries.get(&(a.min(b), a.max(b))).copied().unwrap_or(0.0);
    let banded = s.entries.keys().all(|&(a, b)| b <= a + 1);
    let corner_only = n > 3 && s.entries.keys().all(|&(a, b)| b <= a + 1 || (a == 0 && b == n - 1));
    if !banded && !corner_only {
        let dense = DMatrix::from_fn(n, n, get);
        return dense.cholesky().map(|c| c.solve(r));
    }
    let diag: Vec<f64> = (0..n).map(|i| get(i, i)).collect();
    let off: Vec<f64> = (0..n.saturating_sub(1)).map(|i| get(i, i + 1)).collect();
    let thomas = |rhs: &DVector<f64>| tridiagonal(&diag, &off, rhs);
    if banded {
        return thomas(r);
    }
    // S = T + c(e0 e_{n−1}ᵀ + e_{n−1} e0ᵀ) = T + U C Uᵀ with U = [e0, e_{n−1}], C = [[0, c], [c, 0]].
    let c = get(0, n - 1);
    let y = thomas(r)?;
    let mut e0 = DVector::zeros(n);
    e0[0] = 1.0;
    let mut e1 = DVector::zeros(n);
    e1[n - 1] = 1.0;
    let (z0, z1) = (thomas(&e0)?, thomas(&e1)?);
    // (C⁻¹ + Uᵀ T⁻¹ U) w = Uᵀ y; x = y − T⁻¹U w.
    let m = nalgebra::Matrix2::new(z0[0], 1.0 / c + z1[0], 1.0 / c + z0[n - 1], z1[n - 1]);
    let w = m.try_inverse()? * nalgebra::Vector2::new(y[0], y[n - 1]);
    Some(y - z0 * w[0] - z1 * w[1])
}

/// The Thomas algorithm for a symmetric tridiagonal system (no pivoting: S is positive definite).
fn tridiagonal(diag: &[f64], off: &[f64], r: &DVector<f64>) -> Option<DVector<f64>> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut piv = diag[0];
    if piv.abs() <= f64::MIN_POSITIVE {
        return None;
    }
    c[0] = if n > 1 { off[0] / piv } else { 0.0 };
    d[0] = r[0] / piv;
    for i in 1..n {
        piv = diag[i] - off[i - 1] * c[i - 1];
        if piv.is_nan() || piv.abs() <= 1e-300 {
            return None;
        }
        c[i] = if i + 1 < n { off[i] / piv } else { 0.0 };
        d[i] = (r[i] - off[i - 1] * d[i - 1]) / piv;
    }
    let mut x = DVector::zeros(n);
    x[n - 1] = d[n - 1];
    for i in (0..n - 1).rev() {
        x[i] = d[i] - c[i] * x[i + 1];
    }
    Some(x)
}

/// z − Aᵀ(AAᵀ)⁻¹(Az − b): the nearest point (least squares in log-weights) that satisfies every row.
fn project(rows: &[Row], layout: &Layout, z: &DVector<f64>) -> DVector<f64> {
    if rows.is_empty() {
        return z.clone();
    }
    let eye: Vec<DMatrix<f64>> = layout.free.iter().map(|f| DMatrix::identity(f.len(), f.len())).collect();
    let b = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.rhs));
    let res = a_mul(rows, layout, z) - b;
    match solve_banded(schur(rows, layout, &eye), &res) {
        Some(mu) => z - at_mul(rows, layout, &mu),
        None => z.clone(),
    }
}

struct SqpOutcome {
    /// The segment whose weights collapsed (Remark 3.5c), when that stopped the solve.
    degenerate: Option<usize>,
    iterations: u64,
    converged: bool,
    local_minimum: bool,
    gradient_norm: f64,
    termination: String,
}

impl SqpOutcome {
    /// The report's outcome: the iteration's test, ∇² on the constraint surface, a collapse, the budget.
    fn outcome(&self, opts: &SolveOptions) -> Outcome {
        let budget_spent = self.iterations >= opts.max_iters && !self.converged;
        Outcome::of_iteration(self.converged, self.local_minimum, self.degenerate.is_some(), budget_spent)
    }
}

/// Per-segment value, gradient and Hessian in log-weights at z.
fn log_derivatives(layout: &Layout, z: &DVector<f64>) -> (f64, DVector<f64>, Vec<DMatrix<f64>>) {
    let mut f = 0.0;
    let mut g = DVector::zeros(layout.dim);
    let mut blocks = Vec::with_capacity(layout.free.len());
    for (s, c) in layout.criteria.iter().enumerate() {
        let Some(c) = c.as_ref().filter(|_| !layout.held[s]) else {
            blocks.push(DMatrix::zeros(0, 0));
            continue;
        };
        let x = segment_x(layout, s, z);
        let (v, gx, hx) = c.derivatives(&x);
        f += v;
        let d = DVector::from_vec(x);
        let gy = gx.component_mul(&d);
        let mut hy = DMatrix::from_diagonal(&d) * hx * DMatrix::from_diagonal(&d);
        for k in 0..d.len() {
            hy[(k, k)] += gy[k];
            g[layout.offset[s] + k] = gy[k];
        }
        blocks.push(hy);
    }
    (f, g, blocks)
}

fn total_value(layout: &Layout, z: &DVector<f64>) -> f64 {
    (0..layout.free.len()).map(|s| segment_value(layout, s, z)).sum()
}

/// The inverse of each block, shifted to positive definiteness where needed; whether none needed it.
fn inverse_blocks(blocks: &[DMatrix<f64>]) -> (Vec<DMatrix<f64>>, bool) {
    let mut all_pd = true;
    let inv = blocks
        .iter()
        .map(|h| {
            if h.nrows() == 0 {
                return h.clone();
            }
            if let Some(c) = h.clone().cholesky() {
                return c.inverse();
            }
            all_pd = false;
            let e = h.clone().symmetric_eigen();
            let lo = e.eigenvalues.min();
            let scale = e.eigenvalues.amax().max(1e-300);
            let shift = -lo + 1e-3 * scale;
            let shifted = h + DMatrix::identity(h.nrows(), h.nrows()) * shift;
            shifted.cholesky().map_or_else(|| DMatrix::identity(h.nrows(), h.nrows()) / scale, |c| c.inverse())
        })
        .collect();
    (inv, all_pd)
}

fn newton(layout: &Layout, rows: &[Row], z: &mut DVector<f64>, opts: &SolveOptions) -> SqpOutcome {
    let mut out = SqpOutcome {
        degenerate: None,
        iterations: 0,
        converged: false,
        local_minimum: false,
        gradient_norm: f64::INFINITY,
        termination: String::new(),
    };
    if layout.dim == 0 {
        out.converged = true;
        out.local_minimum = true;
        out.gradient_norm = 0.0;
        out.termination = "nothing to fair: no free weight".into();
        return out;
    }
    let b = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.rhs));
    let feasible_tol = 1e-12 * (1.0 + b.amax());
    let eye: Vec<DMatrix<f64>> = layout.free.iter().map(|f| DMatrix::identity(f.len(), f.len())).collect();
    let projector = schur(rows, layout, &eye);
    let f_start = total_value(layout, z);
    // The merit Σ F_s + ν‖b − Az‖₁ accepts the steps of an infeasible start (the independent optima).
    let mut nu = 0.0f64;
    let merit = |z: &DVector<f64>, nu: f64| total_value(layout, z) + nu * (&b - a_mul(rows, layout, z)).abs().sum();
    for it in 0..opts.max_iters {
        out.iterations = it + 1;
        let (f, g, blocks) = log_derivatives(layout, z);
        let r = &b - a_mul(rows, layout, z);
        let feasible = r.amax() <= feasible_tol;
        // The Lagrangian gradient with least-squares multipliers: the gradient's part tangent to A z = b.
        let mu_ls =
            solve_banded(projector.clone(), &(-a_mul(rows, layout, &g))).unwrap_or_else(|| DVector::zeros(rows.len()));
        out.gradient_norm = (&g + at_mul(rows, layout, &mu_ls)).amax();
        let (inv, all_pd) = inverse_blocks(&blocks);
        let tol = opts.gtol * f.abs().max(1e-3 * f_start.abs()).max(1e-300);
        if feasible && out.gradient_norm <= tol {
            out.converged = true;
            out.local_minimum = all_pd || reduced_hessian_pd(layout, rows, &blocks);
            out.termination = "gradient tolerance on the constraint surface".into();
            return out;
        }
        // Newton–KKT step p = −M(g + Aᵀμ) with A p = r, i.e. (A M Aᵀ)μ = −A M g − r, M = H⁻¹: a block may be
        // indefinite while H on the constraint surface is positive definite, so the exact step is tried
        // first; where it lacks positive curvature along the surface, every block is shifted instead.
        let reduced_pd = all_pd || reduced_hessian_pd(layout, rows, &blocks);
        let exact =
            if reduced_pd { exact_inverse(&blocks).and_then(|m| kkt_step(layout, rows, &m, &g, &r)) } else { None };
        let curvature_ok = |(p, _): &(DVector<f64>, DVector<f64>)| quad(layout, &blocks, p) > 0.0;
        let Some((p, mu)) = exact.filter(curvature_ok).or_else(|| kkt_step(layout, rows, &inv, &g, &r)) else {
            out.termination = "the joint constraints are dependent (no multiplier solves the KKT system)".into();
            return out;
        };
        // At most a factor e per weight and step, like the trust region of the segment solver.
        let p = if p.amax() > 1.0 { &p / p.amax() } else { p };
        nu = nu.max(2.0 * mu.amax());
        let slope = g.dot(&p) - nu * r.abs().sum();
        if slope.is_nan() || slope >= 0.0 {
            // Rounding: the step is below what the values resolve.
            out.converged = feasible && out.gradient_norm <= 1e3 * tol;
            out.local_minimum = out.converged && (all_pd || reduced_hessian_pd(layout, rows, &blocks));
            out.termination = "no further descent on the constraint surface (rounding level)".into();
            return out;
        }
        let here = merit(z, nu);
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..40 {
            let trial = &*z + &p * alpha;
            let m = merit(&trial, nu);
            if m.is_finite() && m <= here + 1e-4 * alpha * slope {
                accepted = Some(trial);
                break;
            }
            alpha *= 0.5;
        }
        let Some(next) = accepted else {
            out.termination = "the line search found no decrease".into();
            return out;
        };
        let step = (&next - &*z).amax();
        *z = next;
        if let Some(s) = degenerate_segment(layout, z) {
            out.degenerate = Some(s);
            out.termination =
                format!("weights of segment {s} drift towards zero (the degenerate minimum of Remark 3.5c)");
            return out;
        }
        if step <= 1e-12 && feasible {
            let (_, _, blocks) = log_derivatives(layout, z);
            out.local_minimum = inverse_blocks(&blocks).1 || reduced_hessian_pd(layout, rows, &blocks);
            out.converged = out.local_minimum;
            out.termination = "Newton step below 1e-12 in every log-weight".into();
            return out;
        }
    }
    out.termination = "iteration budget reached".into();
    out
}

/// The KKT step for the block inverse `m` and the constraint residual `r` (A p = r), with its multipliers.
fn kkt_step(
    layout: &Layout,
    rows: &[Row],
    m: &[DMatrix<f64>],
    g: &DVector<f64>,
    r: &DVector<f64>,
) -> Option<(DVector<f64>, DVector<f64>)> {
    let mg = block_mul(layout, m, g);
    let mu = solve_banded(schur(rows, layout, m), &(-a_mul(rows, layout, &mg) - r))?;
    let p = -block_mul(layout, m, &(g + at_mul(rows, layout, &mu)));
    p.iter().all(|v| v.is_finite()).then_some((p, mu))
}

/// The blocks' inverses, unshifted (None when one is singular).
fn exact_inverse(blocks: &[DMatrix<f64>]) -> Option<Vec<DMatrix<f64>>> {
    blocks.iter().map(|h| if h.nrows() == 0 { Some(h.clone()) } else { h.clone().try_inverse() }).collect()
}

/// pᵀHp for the block-diagonal H.
fn quad(layout: &Layout, blocks: &[DMatrix<f64>], p: &DVector<f64>) -> f64 {
    blocks
        .iter()
        .enumerate()
        .filter(|(_, b)| b.nrows() > 0)
        .map(|(s, b)| {
            let v = p.rows(layout.offset[s], b.nrows());
            (v.transpose() * b * v)[(0, 0)]
        })
        .sum()
}

fn block_mul(layout: &Layout, m: &[DMatrix<f64>], v: &DVector<f64>) -> DVector<f64> {
    let mut out = DVector::zeros(layout.dim);
    for (s, b) in m.iter().enumerate() {
        let o = layout.offset[s];
        let n = b.nrows();
        if n == 0 {
            continue;
        }
        let part = b * v.rows(o, n);
        out.rows_mut(o, n).copy_from(&part);
    }
    out
}

fn degenerate_segment(layout: &Layout, z: &DVector<f64>) -> Option<usize> {
    (0..layout.free.len()).find(|&s| {
        let w = segment_weights(layout, s, z);
        let (lo, hi) = w.iter().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
        lo / hi < 1e-5
    })
}

/// Whether the Hessian restricted to the null space of A is positive definite (dense; for the verification
/// only, when some block alone is not).
fn reduced_hessian_pd(layout: &Layout, rows: &[Row], blocks: &[DMatrix<f64>]) -> bool {
    let n = layout.dim;
    if let Some(pd) = finsler_banded(layout, rows, blocks) {
        return pd;
    }
    if n > 400 {
        return false;
    }
    let mut a = DMatrix::zeros(rows.len(), n);
    for (j, r) in rows.iter().enumerate() {
        for &(s, k, c) in &r.terms {
            a[(j, layout.offset[s] + k)] += c;
        }
    }
    let mut h = DMatrix::zeros(n, n);
    for (s, b) in blocks.iter().enumerate() {
        let o = layout.offset[s];
        h.view_mut((o, o), (b.nrows(), b.ncols())).copy_from(b);
    }
    // The null space of A: eigenvectors of AᵀA with eigenvalue ~0 (nalgebra's SVD is thin).
    let ata: DMatrix<f64> = a.transpose() * &a;
    let e = ata.symmetric_eigen();
    let top: f64 = e.eigenvalues.amax().max(1e-300);
    let cols: Vec<usize> = (0..n).filter(|&k| e.eigenvalues[k] <= 1e-12 * top).collect();
    if cols.is_empty() {
        return true;
    }
    let null = DMatrix::from_fn(n, cols.len(), |i, j| e.eigenvectors[(i, cols[j])]);
    let reduced: DMatrix<f64> = null.transpose() * h * &null;
    reduced.cholesky().is_some()
}

/// Finsler's lemma for long curves: Zᵀ H Z ≻ 0 on the null space Z of A exactly when H + ρAᵀA ≻ 0 for
/// all large ρ. With the variables ordered by segment, H + ρAᵀA is banded (a row couples two neighbouring
/// segments), so a banded Cholesky decides it in O(n·bandwidth²). ρ = 10⁴·max|H| / max|AᵀA| leaves the
/// range of Aᵀ far more positive than any curvature of H while the rounding on the null space stays at
/// ~10⁻¹² relative. A closed curve's seam row makes the band as wide as the curve: such a long closed
/// curve goes to the dense test instead (None).
fn finsler_banded(layout: &Layout, rows: &[Row], blocks: &[DMatrix<f64>]) -> Option<bool> {
    let n = layout.dim;
    fn pairs<'a>(layout: &'a Layout, r: &'a Row) -> impl Iterator<Item = (usize, usize, f64)> + 'a {
        r.terms.iter().flat_map(move |&(sa, ka, ca)| {
            r.terms.iter().map(move |&(sb, kb, cb)| (layout.offset[sa] + ka, layout.offset[sb] + kb, ca * cb))
        })
    }
    let mut bw = blocks.iter().map(|b| b.nrows().saturating_sub(1)).max().unwrap_or(0);
    let mut ata_max = 0.0f64;
    for r in rows {
        for (i, k, c) in pairs(layout, r) {
            bw = bw.max(i.abs_diff(k));
            ata_max = ata_max.max(c.abs());
        }
    }
    if bw > 64 {
        return None;
    }
    let h_max = blocks.iter().map(|b| b.amax()).fold(0.0f64, f64::max);
    let rho = if ata_max > 0.0 { 1e4 * h_max.max(1e-300) / ata_max } else { 0.0 };
    // Lower band: band[i][i − j] for j ≤ i, i − j ≤ bw.
    let mut band = vec![vec![0.0; bw + 1]; n];
    for (s, b) in blocks.iter().enumerate() {
        let o = layout.offset[s];
        for i in 0..b.nrows() {
            for j in 0..=i {
                band[o + i][i - j] += b[(i, j)];
            }
        }
    }
    for r in rows {
        for (i, k, c) in pairs(layout, r) {
            if k <= i {
                band[i][i - k] += rho * c;
            }
        }
    }
    for i in 0..n {
        for j in i.saturating_sub(bw)..=i {
            let lo = i.saturating_sub(bw).max(j.saturating_sub(bw));
            let mut sum = band[i][i - j];
            for k in lo..j {
                sum -= band[i][i - k] * band[j][j - k];
            }
            if i == j {
                if sum.is_nan() || sum <= 0.0 {
                    return Some(false);
                }
                band[i][0] = sum.sqrt();
            } else {
                band[i][i - j] = sum / band[j][0];
            }
        }
    }
    Some(true)
}

/// With fairing off: the smallest change of the weights, least squares in log-weights over all weights of
/// all segments, that makes every reachable joint G2. Returns the new weights per segment and the joints.
pub fn make_g2(curve: &CompositeCurve, what: &ElementPath) -> Result<(Vec<Vec<f64>>, Vec<JointReport>)> {
    let segs = curve.segments();
    let mut layout = Layout::default();
    for seg in segs {
        layout.held.push(false);
        layout.offset.push(layout.dim);
        layout.dim += seg.weights().len();
        layout.criteria.push(None);
        layout.normal.push(seg.weights().to_vec());
        layout.free.push((0..seg.weights().len()).collect());
    }
    let (rows, mut joints) = constraints(curve, &layout);
    let z = project(&rows, &layout, &start_point(&layout));
    let mut weights = Vec::with_capacity(segs.len());
    for (s, _) in segs.iter().enumerate() {
        let w: Vec<f64> = (0..layout.free[s].len()).map(|k| z[layout.offset[s] + k].exp()).collect();
        check_finite(&w, "a weight of make_g2", &what.segment(s))?;
        weights.push(w);
    }
    let n = segs.len();
    for j in joints.iter_mut() {
        let (l, r) = (j.index, (j.index + 1) % n);
        let at = |s: usize, t: f64| {
            RationalBezier::with_interval(segs[s].points().to_vec(), weights[s].clone(), segs[s].interval())
                .map_or(f64::NAN, |c| c.curvature(t))
        };
        j.curvature_after = [at(l, 1.0), at(r, 0.0)];
    }
    Ok((weights, joints))
}
