//! [`SegmentCriterion`]: the stiffness criterion of chapter 3 at the ends (3.5) or at two parameters (3.7),
//! and the integral criteria, as exact functions of one segment's free weights.
//!
//! Every criterion here is Σ_nodes c_node · density(X at the node), with density
//! - stiffness: α‖X''‖² + β‖X'''‖² (derivatives with respect to the segment's parameter u, as in (3.5));
//! - bending: κ²‖X'‖ = ‖X'×X''‖²/‖X'‖⁵ (so Σ c·density with quadrature weights c is ∫ κ² ds).
//!
//! The derivatives come from the recurrence (3.2), X^(d) = (p^(d) − Σ_{k<d} C(d,k) X^(k) w^(d−k)) / w, with
//! p^(k) = Σ_i ω_i b_i B_i^(n)(k)(t), w^(k) = Σ_i ω_i B_i^(n)(k)(t) linear in the weights. Evaluated on
//! [`Jet`]s seeded with the free weights it gives F, ∇F and ∇²F exactly. With ω_0 = 1 (standard form) the
//! end values are polynomials in the weights, which is the thesis' Prop. 3.4; for instance for the degree-4
//! example X''(0) = (0,−32,−38.4)ω1² + (0,8,9.6)ω1 + (0,24,9.6)ω2 (tested).
//!
//! Normal forms (which weights are free):
//! - ends: the segment is put in standard form (Prop. 3.2: ω_0 = ω_n = 1); the free weights are ω_1 … ω_{n−1}
//!   minus `fixed`. The reparametrisation family ω_i → cρ^iω_i has two degrees of freedom and the two fixed
//!   end weights remove exactly them.
//! - two parameters a < b: the segment is put in two-point form (Prop. 3.6: w(a) = w(b) = 1). The conditions
//!   Σ ω_i B_i(a) = 1, Σ ω_i B_i(b) = 1 are linear, so two weights ω_ia, ω_ib (by default those whose
//!   abscissae i/n are closest to a and b, remark after Prop. 3.7) are affine functions of the others, found
//!   by Cramer's rule; the 2×2 determinant B_ia(a)B_ib(b) − B_ib(a)B_ia(b) is > 0 for ia < ib and a < b by
//!   the total positivity of the Bernstein basis. With w(a) = w(b) = 1 the values at a and b are again
//!   polynomials in the weights (Prop. 3.7). Eliminated weights are not sign-constrained by the
//!   parametrisation, so the value is +∞ where one becomes ≤ 0 and the solver treats that as infeasible.
//! - integrals: standard form, composite Gauss–Legendre (8 points a panel) on fixed nodes: the panels are
//!   doubled until the rule agrees with one of twice as many panels to 1e-11 relative, at the start and at
//!   a perturbed start; a fixed rule is a smooth function of the weights, so its derivatives are exact.
//!   [`crate::fair::fair_segment`] re-checks the rule at the result and re-solves on a finer one if needed.
//!
//! `fixed` weights keep their value *in the normal form*.
//!
//! The degenerate valley of the ends criterion (Remark 3.5c, made explicit). With ω_0 = 1,
//! X''(0) = n(n−1)[ω2(b2−b0) − 2ω1(b1−b0)] − 2n²ω1(ω1−1)(b1−b0), which at ω2 = 0 is 2nω1(1 − nω1)(b1−b0):
//! it vanishes for ω1 = 1/n. There, with ω2 = ω3 = 0, X''' = p''' − 3w''X' − w'''b0 =
//! 3n(n−1)(n−2)ω1(b1−b0) − 3(n−1)(n−2)(b1−b0) = 0 as well. So ω1 = ω_{n−1} = 1/n with all middle weights
//! → 0 drives the criterion to 0 at both ends for every n ≥ 4, with no positive minimiser; the solver
//! detects that drift and reports it instead of a result. For n ≥ 6 the ends share no weight but ω3 … and
//! starts from unit weights often lie in that basin.

use nalgebra::{DMatrix, DVector};
use ratbez_core::bernstein::bernstein_all;
use ratbez_core::curve::{collinear, RationalBezier};
use ratbez_core::gauss;
use ratbez_core::DVec3;

use super::vector_jet::{stiffness_at_node, NodeData};
use crate::basis::basis_derivatives;
use crate::criterion::{Criterion, MAX_FREE};
use crate::error::{OptError, Result};
use crate::jet::{Jet, Real, V3};
use crate::with_dim;

/// What is evaluated at each node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Density {
    /// α‖X''‖² + β‖X'''‖².
    Stiffness { alpha: f64, beta: f64 },
    /// κ²‖X'‖.
    Bending,
}

#[derive(Debug, Clone)]
struct Node {
    coef: f64,
    table: [Vec<f64>; 4],
    /// ∂P_k/∂x_j (3 components) and ∂w_k/∂x_j for the free variables x: constants, because every weight is
    /// an affine function of the free ones. Filled by `SegmentCriterion::link`.
    dp: [Vec<[f64; 3]>; 4],
    dw: [Vec<f64>; 4],
    /// w at the node does not depend on the free weights (ends after standard form, the two-point nodes).
    w0_const: bool,
    /// The free variables that touch this node, and ∂P_k, ∂w_k restricted to them (the fast path).
    local: Vec<usize>,
    ldp: [Vec<[f64; 3]>; 4],
    ldw: [Vec<f64>; 4],
}

#[derive(Debug, Clone)]
struct Elimination {
    ia: usize,
    ib: usize,
    ba: Vec<f64>,
    bb: Vec<f64>,
    det: f64,
}

/// A criterion on one segment; see the module documentation.
#[derive(Debug, Clone)]
pub struct SegmentCriterion {
    what: String,
    points: Vec<[f64; 3]>,
    span: f64,
    density: Density,
    nodes: Vec<Node>,
    base: Vec<f64>,
    free: Vec<usize>,
    elim: Option<Elimination>,
    panels: usize,
    /// ∂ω_i/∂x_j (constant: weights are affine in the free ones).
    jac: Vec<Vec<f64>>,
}

/// Where the derivative kernels accumulate: value, gradient, row-major Hessian.
struct Acc<'a> {
    f: &'a mut f64,
    g: &'a mut [f64],
    h: &'a mut [f64],
}

/// Points per Gauss–Legendre panel of the integral criteria.
const GL_POINTS: usize = 8;

impl SegmentCriterion {
    /// (3.5): a0(α‖X''(u0)‖² + β‖X'''(u0)‖²) + a1(α‖X''(u1)‖² + β‖X'''(u1)‖²) on the standard form.
    pub fn stiffness_at_ends(
        seg: &RationalBezier,
        [alpha, beta]: [f64; 2],
        [a0, a1]: [f64; 2],
        fixed: &[usize],
        what: &str,
    ) -> Result<Self> {
        check_stiffness(alpha, beta, what)?;
        check_coefficients(a0, a1, what)?;
        let (weights, _) = seg.standard_weights();
        let (n, span) = (seg.degree(), seg.span());
        let nodes = vec![node(n, 0.0, span, a0), node(n, 1.0, span, a1)];
        Self::build(what, seg.points(), weights, span, Density::Stiffness { alpha, beta }, nodes, fixed, None, 0)
    }

    /// (3.7): the same functional at local parameters a < b, on the two-point form w(a) = w(b) = 1.
    /// `eliminate` overrides the two weights solved from the normalisation conditions.
    #[allow(clippy::too_many_arguments)]
    pub fn stiffness_at_params(
        seg: &RationalBezier,
        [alpha, beta]: [f64; 2],
        [a0, a1]: [f64; 2],
        [a, b]: [f64; 2],
        fixed: &[usize],
        eliminate: Option<[usize; 2]>,
        what: &str,
    ) -> Result<Self> {
        check_stiffness(alpha, beta, what)?;
        check_coefficients(a0, a1, what)?;
        if !(a > 0.0 && a < b && b < 1.0) {
            return Err(OptError::BadSettings {
                what: what.into(),
                reason: format!("needs 0 < a < b < 1, got [{a}, {b}]"),
            });
        }
        let (normal, _) = seg.two_point_form(a, b)?;
        let n = normal.degree();
        let [ia, ib] = match eliminate {
            Some(e) => e,
            None => closest_abscissae(n, a, b, fixed).ok_or_else(|| OptError::NoFreeWeights { what: what.into() })?,
        };
        let (ia, ib) = (ia.min(ib), ia.max(ib));
        if ia == ib || ib > n || fixed.contains(&ia) || fixed.contains(&ib) {
            return Err(OptError::BadSettings {
                what: what.into(),
                reason: format!("cannot eliminate weights {ia} and {ib} (distinct, not fixed, ≤ {n})"),
            });
        }
        let ba = bernstein_all(n, a);
        let bb = bernstein_all(n, b);
        let det = ba[ia] * bb[ib] - ba[ib] * bb[ia];
        let elim = Elimination { ia, ib, ba, bb, det };
        let span = normal.span();
        let nodes = vec![node(n, a, span, a0), node(n, b, span, a1)];
        let w = normal.weights().to_vec();
        Self::build(what, normal.points(), w, span, Density::Stiffness { alpha, beta }, nodes, fixed, Some(elim), 0)
    }

    /// ∫_{u0}^{u1} α‖X''‖² + β‖X'''‖² du on the standard form.
    pub fn stiffness_integral(
        seg: &RationalBezier,
        [alpha, beta]: [f64; 2],
        fixed: &[usize],
        what: &str,
    ) -> Result<Self> {
        check_stiffness(alpha, beta, what)?;
        Self::integral(seg, Density::Stiffness { alpha, beta }, fixed, what)
    }

    /// ∫ κ² ds on the standard form.
    pub fn bending_integral(seg: &RationalBezier, fixed: &[usize], what: &str) -> Result<Self> {
        if collinear(seg.points(), 1e-12) {
            return Err(OptError::DegeneratePolygon {
                what: what.into(),
                reason: "the control points are collinear: κ = 0 for every choice of weights".into(),
            });
        }
        Self::integral(seg, Density::Bending, fixed, what)
    }

    fn integral(seg: &RationalBezier, density: Density, fixed: &[usize], what: &str) -> Result<Self> {
        let (weights, _) = seg.standard_weights();
        let (n, span) = (seg.degree(), seg.span());
        let mut c = Self::build(what, seg.points(), weights, span, density, panel_nodes(n, span, 1), fixed, None, 1)?;
        // Size the rule at the start and at a perturbed start: with unit weights the stiffness integrand is
        // a polynomial that any rule integrates exactly, which says nothing about rational neighbours.
        let x0 = c.start();
        let x1: Vec<f64> = x0.iter().enumerate().map(|(i, v)| v * if i % 2 == 0 { 1.5 } else { 0.6 }).collect();
        c.refine_quadrature(&x0);
        c.refine_quadrature(&x1);
        Ok(c)
    }

    /// The same criterion on `panels` quadrature panels.
    fn with_panels(&self, panels: usize) -> Self {
        let n = self.points.len() - 1;
        let mut c = SegmentCriterion { nodes: panel_nodes(n, self.span, panels), panels, ..self.clone() };
        c.link();
        c
    }

    /// For integral criteria: the relative difference between the current rule and one with twice the
    /// panels at free weights x (an estimate of the quadrature error); 0 for point criteria.
    pub fn quadrature_error(&self, x: &[f64]) -> f64 {
        if self.panels == 0 {
            return 0.0;
        }
        let v = self.value(x);
        let vf = self.with_panels(2 * self.panels).value(x);
        (vf - v).abs() / vf.abs().max(1e-300)
    }

    /// Refine the quadrature until it is accurate to 1e-11 relative at free weights x.
    pub fn refine_quadrature(&mut self, x: &[f64]) {
        while self.panels > 0 && self.panels < 512 && self.quadrature_error(x) > 1e-11 {
            *self = self.with_panels(2 * self.panels);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn build(
        what: &str,
        points: &[DVec3],
        weights: Vec<f64>,
        span: f64,
        density: Density,
        nodes: Vec<Node>,
        fixed: &[usize],
        elim: Option<Elimination>,
        panels: usize,
    ) -> Result<Self> {
        let n = points.len() - 1;
        if n < 2 {
            return Err(OptError::DegreeTooLow {
                what: what.into(),
                reason: format!("degree {n}: the criterion needs degree ≥ 2 (a weight it can move)"),
            });
        }
        if let Some(&k) = fixed.iter().find(|&&k| k > n) {
            return Err(OptError::BadSettings {
                what: what.into(),
                reason: format!("fixed weight {k} does not exist (degree {n})"),
            });
        }
        let free: Vec<usize> = match &elim {
            None => (1..n).filter(|i| !fixed.contains(i)).collect(),
            Some(e) => (0..=n).filter(|i| !fixed.contains(i) && *i != e.ia && *i != e.ib).collect(),
        };
        Self::assemble(what, points, weights, span, density, nodes, free, elim, panels)
    }

    /// A stiffness criterion from arbitrary nodes on lines through a patch or curve: `tables[k][i]` is the
    /// coefficient of P_i = (ω_i b_i, ω_i) in the k-th derivative of the homogeneous form along the line,
    /// and the weight function must be constant at every node (the corner weights are fixed). The
    /// derivatives then follow the curve recurrence (3.2) exactly as for a segment's ends.
    pub fn from_line_nodes(
        what: &str,
        points: &[DVec3],
        weights: Vec<f64>,
        nodes: Vec<(f64, [Vec<f64>; 4])>,
        free: Vec<usize>,
        [alpha, beta]: [f64; 2],
    ) -> Result<Self> {
        check_stiffness(alpha, beta, what)?;
        let nodes = nodes
            .into_iter()
            .map(|(coef, table)| {
                let mut nd = node(0, 0.0, 1.0, coef);
                nd.table = table;
                nd
            })
            .collect();
        let c = Self::assemble(what, points, weights, 1.0, Density::Stiffness { alpha, beta }, nodes, free, None, 0)?;
        if let Some(k) = c.nodes.iter().position(|n| !n.w0_const) {
            return Err(OptError::BadSettings {
                what: what.into(),
                reason: format!("node {k}: the weight function is not fixed there"),
            });
        }
        Ok(c)
    }

    #[allow(clippy::too_many_arguments)]
    fn assemble(
        what: &str,
        points: &[DVec3],
        weights: Vec<f64>,
        span: f64,
        density: Density,
        nodes: Vec<Node>,
        free: Vec<usize>,
        elim: Option<Elimination>,
        panels: usize,
    ) -> Result<Self> {
        if free.is_empty() {
            return Err(OptError::NoFreeWeights { what: what.into() });
        }
        let mut c = SegmentCriterion {
            what: what.into(),
            // Derivatives do not see translations; working relative to b0 keeps P_k free of the cancellation
            // that far-from-origin coordinates would cause.
            points: points.iter().map(|p| (*p - points[0]).to_array()).collect(),
            span,
            density,
            nodes,
            base: weights,
            free,
            elim,
            panels,
            jac: Vec::new(),
        };
        c.jac = c.weight_jacobian();
        c.link();
        // Scalar jets over all free weights are only needed off the fast path (integrals, bending).
        if !c.all_fast() && c.free.len() > MAX_FREE {
            return Err(OptError::TooManyFreeWeights { what: what.into(), count: c.free.len(), max: MAX_FREE });
        }
        Ok(c)
    }

    /// Every node takes the vector-jet path (stiffness with a constant weight function).
    fn all_fast(&self) -> bool {
        matches!(self.density, Density::Stiffness { .. }) && self.nodes.iter().all(|n| n.w0_const)
    }

    /// ∂ω_i/∂x_j for every weight i and free variable j (the weights are affine in the free variables).
    fn weight_jacobian(&self) -> Vec<Vec<f64>> {
        let n = self.base.len();
        let m = self.free.len();
        let mut a = vec![vec![0.0; m]; n];
        for (j, &i) in self.free.iter().enumerate() {
            a[i][j] = 1.0;
        }
        if let Some(e) = &self.elim {
            // ω_ia = (r_a B_ib(b) − r_b B_ib(a))/det with r = 1 − Σ_{others} ω B: ∂r_a/∂x_j = −B_free(j)(a).
            for (j, &i) in self.free.iter().enumerate() {
                let (da, db) = (-e.ba[i], -e.bb[i]);
                a[e.ia][j] = (da * e.bb[e.ib] - db * e.ba[e.ib]) / e.det;
                a[e.ib][j] = (db * e.ba[e.ia] - da * e.bb[e.ia]) / e.det;
            }
        }
        a
    }

    /// Precompute the constant derivatives of P_k and w_k at every node.
    fn link(&mut self) {
        let a = &self.jac;
        let m = self.free.len();
        let points = &self.points;
        for node in &mut self.nodes {
            for k in 0..4 {
                // Buffers are reused: after the first call this allocates nothing (the editor's path).
                node.dp[k].clear();
                node.dp[k].resize(m, [0.0; 3]);
                node.dw[k].clear();
                node.dw[k].resize(m, 0.0);
                for (i, &c) in node.table[k].iter().enumerate() {
                    if c == 0.0 {
                        continue;
                    }
                    for j in 0..m {
                        let d = c * a[i][j];
                        node.dw[k][j] += d;
                        for q in 0..3 {
                            node.dp[k][j][q] += d * points[i][q];
                        }
                    }
                }
            }
            // Constant up to rounding: exactly for a table that touches only fixed weights, and for the
            // two-point nodes, where w ≡ 1 by the elimination.
            let scale = node.table[0].iter().map(|c| c.abs()).sum::<f64>();
            node.w0_const = node.dw[0].iter().all(|d| d.abs() <= 1e-12 * scale);
            // Local variables by structure (a table entry times a Jacobian entry), not by value, so that the
            // set does not change when points move.
            node.local.clear();
            for j in 0..m {
                let touches =
                    (0..4).any(|k| node.table[k].iter().enumerate().any(|(i, &c)| c != 0.0 && a[i][j] != 0.0));
                if touches {
                    node.local.push(j);
                }
            }
            for k in 0..4 {
                node.ldp[k].clear();
                node.ldp[k].extend(node.local.iter().map(|&j| node.dp[k][j]));
                node.ldw[k].clear();
                node.ldw[k].extend(node.local.iter().map(|&j| node.dw[k][j]));
            }
        }
    }

    /// Move the control points (same count; the weights and their normal form stay): the per-frame path of
    /// an editor that keeps one criterion per segment and re-solves it warm-started. Allocates nothing.
    pub fn set_points(&mut self, points: &[DVec3]) -> Result<()> {
        if points.len() != self.points.len() {
            return Err(OptError::BadSettings {
                what: self.what.clone(),
                reason: format!("{} points given for a criterion of {}", points.len(), self.points.len()),
            });
        }
        if let Some(k) = points.iter().position(|p| !p.is_finite()) {
            return Err(OptError::Core(ratbez_core::CoreError::NonFinitePoint { what: self.what.clone(), index: k }));
        }
        for (dst, p) in self.points.iter_mut().zip(points) {
            *dst = (*p - points[0]).to_array();
        }
        self.link();
        Ok(())
    }

    /// The fast path for stiffness nodes with constant w (see [`super::vector_jet`]), scattered into (f, g, h).
    fn add_stiffness_node(&self, node: &Node, w: &[f64], alpha: f64, beta: f64, acc: &mut Acc) {
        let mut d = NodeData { p: [[0.0; 3]; 4], w: [0.0; 4], dp: &node.ldp, dw: &node.ldw };
        for k in 0..4 {
            for (i, &c) in node.table[k].iter().enumerate() {
                if c != 0.0 {
                    let cw = c * w[i];
                    d.w[k] += cw;
                    for q in 0..3 {
                        d.p[k][q] += cw * self.points[i][q];
                    }
                }
            }
        }
        let k = node.local.len();
        if k == 0 {
            *acc.f += node.coef * self.density_at(node, w);
            return;
        }
        with_dim!(k, K => {
            let (f, g, h) = stiffness_at_node::<K>(&d, alpha, beta);
            *acc.f += node.coef * f;
            let n = acc.g.len();
            for (a, &ja) in node.local.iter().enumerate() {
                acc.g[ja] += node.coef * g[a];
                for (b, &jb) in node.local.iter().enumerate().skip(a) {
                    acc.h[ja * n + jb] += node.coef * h[a][b];
                    if a != b {
                        acc.h[jb * n + ja] += node.coef * h[a][b];
                    }
                }
            }
        });
    }

    /// The element this criterion belongs to (for messages).
    pub fn what(&self) -> &str {
        &self.what
    }
    /// Indices of the free weights.
    pub fn free_indices(&self) -> &[usize] {
        &self.free
    }
    /// Indices of the weights eliminated by the two-point normalisation.
    pub fn eliminated(&self) -> Option<[usize; 2]> {
        self.elim.as_ref().map(|e| [e.ia, e.ib])
    }
    /// The density evaluated at each node.
    pub fn density(&self) -> Density {
        self.density
    }

    /// The highest derivative the density needs.
    fn highest_order(&self) -> usize {
        match self.density {
            Density::Stiffness { beta, .. } => {
                if beta == 0.0 {
                    2
                } else {
                    3
                }
            }
            Density::Bending => 2,
        }
    }

    /// All weights (f64) into `out` (length = number of weights), without allocating.
    fn full_into(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.base);
        for (k, &i) in self.free.iter().enumerate() {
            out[i] = x[k];
        }
        if let Some(e) = &self.elim {
            let (mut ra, mut rb) = (1.0, 1.0);
            for (j, wj) in out.iter().enumerate() {
                if j != e.ia && j != e.ib {
                    ra -= wj * e.ba[j];
                    rb -= wj * e.bb[j];
                }
            }
            out[e.ia] = (ra * e.bb[e.ib] - rb * e.ba[e.ib]) / e.det;
            out[e.ib] = (rb * e.ba[e.ia] - ra * e.bb[e.ia]) / e.det;
        }
    }

    /// Run `f` on all the weights, on a stack buffer when there are at most 32.
    fn with_full<R>(&self, x: &[f64], f: impl FnOnce(&[f64]) -> R) -> R {
        let mut stack = [0.0; 32];
        if self.base.len() <= stack.len() {
            let w = &mut stack[..self.base.len()];
            self.full_into(x, w);
            f(w)
        } else {
            f(&self.full(x))
        }
    }

    /// All weights from the free ones, generic over the scalar.
    fn full<T: Real>(&self, x: &[T]) -> Vec<T> {
        let mut w: Vec<T> = self.base.iter().map(|v| T::cst(*v)).collect();
        for (k, &i) in self.free.iter().enumerate() {
            w[i] = x[k];
        }
        if let Some(e) = &self.elim {
            let (mut ra, mut rb) = (T::cst(1.0), T::cst(1.0));
            for (j, wj) in w.iter().enumerate() {
                if j != e.ia && j != e.ib {
                    ra = ra - *wj * e.ba[j];
                    rb = rb - *wj * e.bb[j];
                }
            }
            let inv = 1.0 / e.det;
            w[e.ia] = (ra * e.bb[e.ib] - rb * e.ba[e.ib]) * inv;
            w[e.ib] = (rb * e.ba[e.ia] - ra * e.bb[e.ia]) * inv;
        }
        w
    }

    /// The density at one node, from the recurrence (3.2).
    fn density_at<T: Real>(&self, node: &Node, w: &[T]) -> T {
        let mut p = [V3::<T>::zero(); 4];
        let mut wk = [T::cst(0.0); 4];
        let top = self.highest_order();
        for k in 0..=top {
            for (i, (&c, wi)) in node.table[k].iter().zip(w).enumerate() {
                if c != 0.0 {
                    let cw = *wi * c;
                    wk[k] = wk[k] + cw;
                    p[k] = p[k].plus(V3::from_point(self.points[i], cw));
                }
            }
        }
        let inv = T::cst(1.0) / wk[0];
        let x0 = p[0].scale(inv);
        let x1 = p[1].minus(x0.scale(wk[1])).scale(inv);
        let x2 = p[2].minus(x1.scale(wk[1] * 2.0)).minus(x0.scale(wk[2])).scale(inv);
        match self.density {
            Density::Stiffness { alpha, beta } => {
                let mut v = x2.norm2() * alpha;
                if top == 3 {
                    let x3 = p[3]
                        .minus(x2.scale(wk[1] * 3.0))
                        .minus(x1.scale(wk[2] * 3.0))
                        .minus(x0.scale(wk[3]))
                        .scale(inv);
                    v = v + x3.norm2() * beta;
                }
                v
            }
            Density::Bending => {
                let c = x1.cross(x2).norm2();
                let s2 = x1.norm2();
                c / (s2 * s2 * s2.sqrt())
            }
        }
    }

    fn eval<T: Real>(&self, x: &[T]) -> T {
        let w = self.full(x);
        self.nodes.iter().fold(T::cst(0.0), |acc, node| acc + self.density_at(node, &w) * node.coef)
    }

    /// The density at one node on jets: P_k and w_k are built directly from their values and constant
    /// gradients (zero Hessian), and a constant w at the node is divided out as a number.
    fn node_jet<const N: usize>(&self, node: &Node, w: &[f64]) -> Jet<N> {
        let top = self.highest_order();
        let mut p = [V3::<Jet<N>>::zero(); 4];
        let mut wk = [Jet::<N>::cst(0.0); 4];
        for k in 0..=top {
            let (mut pv, mut wv) = ([0.0; 3], 0.0);
            for (i, &c) in node.table[k].iter().enumerate() {
                if c != 0.0 {
                    let cw = c * w[i];
                    wv += cw;
                    for q in 0..3 {
                        pv[q] += cw * self.points[i][q];
                    }
                }
            }
            let mut g = [0.0; N];
            g.copy_from_slice(&node.dw[k]);
            wk[k] = Jet::affine(wv, g);
            for q in 0..3 {
                let mut g = [0.0; N];
                for (j, gj) in g.iter_mut().enumerate() {
                    *gj = node.dp[k][j][q];
                }
                p[k].0[q] = Jet::affine(pv[q], g);
            }
        }
        let div = |v: V3<Jet<N>>| -> V3<Jet<N>> {
            if node.w0_const {
                v.scale_f(1.0 / wk[0].v)
            } else {
                v.scale(wk[0].recip())
            }
        };
        let x0 = div(p[0]);
        let x1 = div(p[1].minus(x0.scale(wk[1])));
        let x2 = div(p[2].minus(x1.scale(wk[1] * 2.0)).minus(x0.scale(wk[2])));
        match self.density {
            Density::Stiffness { alpha, beta } => {
                let mut v = x2.norm2() * alpha;
                if top == 3 {
                    let x3 = div(p[3].minus(x2.scale(wk[1] * 3.0)).minus(x1.scale(wk[2] * 3.0)).minus(x0.scale(wk[3])));
                    v = v + x3.norm2() * beta;
                }
                v
            }
            Density::Bending => {
                let c = x1.cross(x2).norm2();
                let s2 = x1.norm2();
                c / (s2 * s2 * s2.sqrt())
            }
        }
    }

    fn jet_derivatives<const N: usize>(&self, w: &[f64], acc: &mut Acc) {
        let mut jet: Option<Jet<N>> = None;
        for node in &self.nodes {
            match self.density {
                Density::Stiffness { alpha, beta } if node.w0_const => {
                    self.add_stiffness_node(node, w, alpha, beta, acc)
                }
                _ => {
                    let v = self.node_jet::<N>(node, w) * node.coef;
                    jet = Some(jet.map_or(v, |r| r + v));
                }
            }
        }
        if let Some(r) = jet {
            *acc.f += r.v;
            for i in 0..N {
                acc.g[i] += r.g[i];
                for j in 0..N {
                    acc.h[i * N + j] += r.hess(i, j);
                }
            }
        }
    }

    /// F, ∇F, ∇²F by running the generic evaluator on jets seeded with the free weights (the slow,
    /// straightforward path; tests compare it with [`Criterion::derivatives`]).
    pub fn derivatives_generic(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
        with_dim!(self.dim(), N => {
            let xs: Vec<Jet<N>> = (0..N).map(|k| Jet::var(x[k], k)).collect();
            let r = self.eval(&xs);
            (r.v, DVector::from_column_slice(&r.g), DMatrix::from_fn(N, N, |i, j| r.hess(i, j)))
        })
    }
}

impl Criterion for SegmentCriterion {
    fn dim(&self) -> usize {
        self.free.len()
    }
    fn start(&self) -> Vec<f64> {
        self.free.iter().map(|&i| self.base[i]).collect()
    }
    fn value(&self, x: &[f64]) -> f64 {
        self.with_full(x, |w| {
            if w.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
                return f64::INFINITY;
            }
            self.nodes.iter().map(|node| self.density_at(node, w) * node.coef).sum()
        })
    }
    fn weight_ratio(&self, x: &[f64]) -> f64 {
        self.with_full(x, |w| {
            let (lo, hi) = w.iter().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
            lo / hi
        })
    }
    fn derivatives(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
        let n = self.dim();
        let (mut g, mut h) = (vec![0.0; n], vec![0.0; n * n]);
        let f = self.derivatives_into(x, &mut g, &mut h);
        (f, DVector::from_vec(g), DMatrix::from_row_slice(n, n, &h))
    }
    fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        g.fill(0.0);
        h.fill(0.0);
        let mut f = 0.0;
        let mut acc = Acc { f: &mut f, g, h };
        let mut stack = [0.0; 32];
        let heap;
        let w: &[f64] = if self.base.len() <= stack.len() {
            self.full_into(x, &mut stack[..self.base.len()]);
            &stack[..self.base.len()]
        } else {
            heap = self.full(x);
            &heap
        };
        if let (true, Density::Stiffness { alpha, beta }) = (self.all_fast(), self.density) {
            for node in &self.nodes {
                self.add_stiffness_node(node, w, alpha, beta, &mut acc);
            }
        } else {
            with_dim!(self.dim(), N => self.jet_derivatives::<N>(w, &mut acc));
        }
        f
    }
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        self.full(x)
    }
}

fn node(n: usize, t: f64, span: f64, coef: f64) -> Node {
    Node {
        coef,
        table: basis_derivatives(n, t, span),
        dp: Default::default(),
        dw: Default::default(),
        w0_const: false,
        local: Vec::new(),
        ldp: Default::default(),
        ldw: Default::default(),
    }
}

fn panel_nodes(n: usize, span: f64, panels: usize) -> Vec<Node> {
    let (x, w) = gauss::rule(GL_POINTS);
    let h = 1.0 / panels as f64;
    let mut nodes = Vec::with_capacity(panels * GL_POINTS);
    for p in 0..panels {
        let c = (p as f64 + 0.5) * h;
        for (xi, wi) in x.iter().zip(w) {
            // ∫ f du = span ∫_0^1 f dt; each panel has half-width h/2.
            nodes.push(node(n, c + 0.5 * h * xi, span, wi * 0.5 * h * span));
        }
    }
    nodes
}

/// The two non-fixed indices whose abscissae i/n are closest to a and to b (distinct).
fn closest_abscissae(n: usize, a: f64, b: f64, fixed: &[usize]) -> Option<[usize; 2]> {
    let cand: Vec<usize> = (0..=n).filter(|i| !fixed.contains(i)).collect();
    let dist = |i: usize, p: f64| (i as f64 / n as f64 - p).abs();
    let ia = *cand.iter().min_by(|&&i, &&j| dist(i, a).total_cmp(&dist(j, a)).then(i.cmp(&j)))?;
    let ib = *cand.iter().filter(|&&i| i != ia).min_by(|&&i, &&j| dist(i, b).total_cmp(&dist(j, b)).then(j.cmp(&i)))?;
    Some([ia, ib])
}

/// A pair of factors (α, β or a0, a1) must be finite, ≥ 0 and not both 0.
fn check_pair([x, y]: [f64; 2], [nx, ny]: [&str; 2], what: &str) -> Result<()> {
    if !(x.is_finite() && y.is_finite() && x >= 0.0 && y >= 0.0 && x + y > 0.0) {
        return Err(OptError::BadSettings {
            what: what.into(),
            reason: format!("needs {nx}, {ny} ≥ 0 with {nx} + {ny} > 0, got {x}, {y}"),
        });
    }
    Ok(())
}

fn check_stiffness(alpha: f64, beta: f64, what: &str) -> Result<()> {
    check_pair([alpha, beta], ["α", "β"], what)
}

fn check_coefficients(a0: f64, a1: f64, what: &str) -> Result<()> {
    check_pair([a0, a1], ["a0", "a1"], what)
}
