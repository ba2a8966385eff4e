//! [`SegmentCriterion`]: the stiffness criterion of chapter 3 at the ends (3.5) or at two parameters (3.7),
//! and the integral criteria, as exact functions of one segment's free weights.
//!
//! The derivation and its checks: [`docs/derivations/segment-criterion.md`](../../../../docs/derivations/segment-criterion.md).

use ratbez_core::bernstein::bernstein_all;
use ratbez_core::curve::{collinear, RationalBezier};
use ratbez_core::gauss;
use ratbez_core::DVec3;
use ratbez_core::ElementPath;

use super::end_stiffness::{EndForm, EndStiffness};
use crate::basis::basis_derivatives;
use crate::error::{OptError, Result};
use crate::objective::{Objective, MAX_FREE};
use crate::params::{EndFactors, Stiffness, TwoParameters};

/// What is evaluated at each node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Density {
    /// α‖X''‖² + β‖X'''‖².
    Stiffness {
        /// α.
        alpha: f64,
        /// β.
        beta: f64,
    },
    /// κ²‖X'‖.
    Bending,
}

#[derive(Debug, Clone)]
pub(super) struct Node {
    pub(super) coef: f64,
    pub(super) table: [Vec<f64>; 4],
    /// ∂P_k/∂x_j (3 components) and ∂w_k/∂x_j for the free variables x: constants, because every weight is
    /// an affine function of the free ones. Filled by `SegmentCriterion::link`.
    pub(super) dp: [Vec<[f64; 3]>; 4],
    pub(super) dw: [Vec<f64>; 4],
    /// w at the node does not depend on the free weights (ends after standard form, the two-point nodes).
    pub(super) w0_const: bool,
    /// The free variables that touch this node, and ∂P_k, ∂w_k restricted to them (the fast path).
    pub(super) local: Vec<usize>,
    pub(super) ldp: [Vec<[f64; 3]>; 4],
    pub(super) ldw: [Vec<f64>; 4],
}

#[derive(Debug, Clone)]
pub(super) struct Elimination {
    pub(super) ia: usize,
    pub(super) ib: usize,
    pub(super) ba: Vec<f64>,
    pub(super) bb: Vec<f64>,
    pub(super) det: f64,
}

/// A criterion on one segment; see the module documentation.
#[derive(Debug, Clone)]
pub struct SegmentCriterion {
    pub(super) what: ElementPath,
    pub(super) points: Vec<[f64; 3]>,
    pub(super) span: f64,
    pub(super) density: Density,
    pub(super) nodes: Vec<Node>,
    pub(super) base: Vec<f64>,
    pub(super) free: Vec<usize>,
    pub(super) elim: Option<Elimination>,
    pub(super) panels: usize,
    /// ∂ω_i/∂x_j, row-major (constant: weights are affine in the free ones); empty without an elimination.
    pub(super) jac: Vec<f64>,
    /// (3.5) in closed form at the two ends, for the stiffness at the ends (the solver's fast path).
    pub(super) ends: Option<Box<EndForm>>,
}

/// What a criterion is made of, before its free weights are chosen.
struct Parts<'a> {
    what: &'a ElementPath,
    points: &'a [DVec3],
    weights: Vec<f64>,
    span: f64,
    density: Density,
    nodes: Vec<Node>,
    elim: Option<Elimination>,
    panels: usize,
}

/// Points per Gauss–Legendre panel of the integral criteria.
const GL_POINTS: usize = 8;

impl SegmentCriterion {
    /// (3.5): a0(α‖X''(u0)‖² + β‖X'''(u0)‖²) + a1(α‖X''(u1)‖² + β‖X'''(u1)‖²) on the standard form.
    pub fn stiffness_at_ends(
        seg: &RationalBezier,
        stiffness: Stiffness,
        EndFactors { a0, a1 }: EndFactors,
        fixed: &[usize],
        what: &ElementPath,
    ) -> Result<Self> {
        let density = check_stiffness(stiffness, what)?;
        check_coefficients(a0, a1, what)?;
        let (weights, _) = seg.standard_weights()?;
        let span = seg.span();
        // The closed form replaces the nodes' tables; [`Self::with_generic_nodes`] makes them for tests.
        let nodes = Vec::new();
        let mut c = Self::build(
            Parts { what, points: seg.points(), weights, span, density, nodes, elim: None, panels: 0 },
            fixed,
        )?;
        let Stiffness { alpha, beta } = stiffness;
        let end = |at_start, coef| EndStiffness::new(&c.points, at_start, span, coef, alpha, beta);
        let ends = [end(true, a0), end(false, a1)];
        c.ends = Some(Box::new(EndForm::new(ends, &c.base, &c.free, [a0, a1])));
        Ok(c)
    }

    /// The criterion with the generic nodes of the recurrence (3.2) in place of the closed form at the ends
    /// (the reference the closed form is tested against); `None` when it has them already.
    pub(super) fn with_generic_nodes(&self) -> Option<Self> {
        let e = self.ends.as_ref()?;
        let (n, [a0, a1]) = (self.points.len() - 1, e.factors);
        let mut c = SegmentCriterion {
            nodes: vec![node(n, 0.0, self.span, a0), node(n, 1.0, self.span, a1)],
            ends: None,
            ..self.clone()
        };
        c.link();
        Some(c)
    }

    /// (3.7): the same functional at local parameters a < b, on the two-point form w(a) = w(b) = 1.
    /// `at.eliminate` overrides the two weights solved from the normalisation conditions.
    pub fn stiffness_at_params(
        seg: &RationalBezier,
        stiffness: Stiffness,
        EndFactors { a0, a1 }: EndFactors,
        TwoParameters { a, b, eliminate }: TwoParameters,
        fixed: &[usize],
        what: &ElementPath,
    ) -> Result<Self> {
        let density = check_stiffness(stiffness, what)?;
        check_coefficients(a0, a1, what)?;
        if !(a > 0.0 && a < b && b < 1.0) {
            return Err(OptError::BadSettings {
                what: what.clone(),
                reason: format!("needs 0 < a < b < 1, got [{a}, {b}]"),
            });
        }
        let (normal, _) = seg.two_point_form(a, b)?;
        let n = normal.degree();
        let [ia, ib] = match eliminate {
            Some(e) => e,
            None => closest_abscissae(n, a, b, fixed).ok_or_else(|| OptError::NoFreeWeights { what: what.clone() })?,
        };
        let (ia, ib) = (ia.min(ib), ia.max(ib));
        if ia == ib || ib > n || fixed.contains(&ia) || fixed.contains(&ib) {
            return Err(OptError::BadSettings {
                what: what.clone(),
                reason: format!("cannot eliminate weights {ia} and {ib} (distinct, not fixed, ≤ {n})"),
            });
        }
        let ba = bernstein_all(n, a);
        let bb = bernstein_all(n, b);
        let det = ba[ia] * bb[ib] - ba[ib] * bb[ia];
        let elim = Elimination { ia, ib, ba, bb, det };
        let span = normal.span();
        let nodes = vec![node(n, a, span, a0), node(n, b, span, a1)];
        let weights = normal.weights().to_vec();
        let elim = Some(elim);
        Self::build(Parts { what, points: normal.points(), weights, span, density, nodes, elim, panels: 0 }, fixed)
    }

    /// ∫_{u0}^{u1} α‖X''‖² + β‖X'''‖² du on the standard form.
    pub fn stiffness_integral(
        seg: &RationalBezier,
        stiffness: Stiffness,
        fixed: &[usize],
        what: &ElementPath,
    ) -> Result<Self> {
        let density = check_stiffness(stiffness, what)?;
        Self::integral(seg, density, fixed, what)
    }

    /// ∫ κ² ds on the standard form.
    pub fn bending_integral(seg: &RationalBezier, fixed: &[usize], what: &ElementPath) -> Result<Self> {
        if collinear(seg.points(), 1e-12) {
            return Err(OptError::DegeneratePolygon {
                what: what.clone(),
                reason: "the control points are collinear: κ = 0 for every choice of weights".into(),
            });
        }
        Self::integral(seg, Density::Bending, fixed, what)
    }

    pub(super) fn integral(
        seg: &RationalBezier,
        density: Density,
        fixed: &[usize],
        what: &ElementPath,
    ) -> Result<Self> {
        let (weights, _) = seg.standard_weights()?;
        let (n, span) = (seg.degree(), seg.span());
        let nodes = panel_nodes(n, span, 1);
        let mut c = Self::build(
            Parts { what, points: seg.points(), weights, span, density, nodes, elim: None, panels: 1 },
            fixed,
        )?;
        // Size the rule at the start and at a perturbed start: with unit weights the stiffness integrand is
        // a polynomial that any rule integrates exactly, which says nothing about rational neighbours.
        let x0 = c.start();
        let x1: Vec<f64> = x0.iter().enumerate().map(|(i, v)| v * if i % 2 == 0 { 1.5 } else { 0.6 }).collect();
        c.refine_quadrature(&x0);
        c.refine_quadrature(&x1);
        Ok(c)
    }

    /// The same criterion on `panels` quadrature panels.
    pub(super) fn with_panels(&self, panels: usize) -> Self {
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
        self.error_against(&self.with_panels(2 * self.panels), x)
    }

    /// The relative difference of this rule and `finer` at free weights x.
    fn error_against(&self, finer: &Self, x: &[f64]) -> f64 {
        let (v, vf) = (self.value(x), finer.value(x));
        (vf - v).abs() / vf.abs().max(1e-300)
    }

    /// Refine the quadrature until it is accurate to 1e-11 relative at free weights x. The rule with twice
    /// the panels that measured the error becomes the criterion (building it a second time would cost as
    /// much as a large part of the solve).
    pub fn refine_quadrature(&mut self, x: &[f64]) {
        while self.panels > 0 && self.panels < 512 {
            let finer = self.with_panels(2 * self.panels);
            if self.error_against(&finer, x) <= 1e-11 {
                break;
            }
            *self = finer;
        }
    }

    /// The criterion on `parts` with the weights of its normal form free except `fixed`.
    fn build(parts: Parts, fixed: &[usize]) -> Result<Self> {
        let what = parts.what;
        let n = parts.points.len() - 1;
        if n < 2 {
            return Err(OptError::DegreeTooLow {
                what: what.clone(),
                reason: format!("degree {n}: the criterion needs degree ≥ 2 (a weight it can move)"),
            });
        }
        if let Some(&k) = fixed.iter().find(|&&k| k > n) {
            return Err(OptError::BadSettings {
                what: what.clone(),
                reason: format!("fixed weight {k} does not exist (degree {n})"),
            });
        }
        let free: Vec<usize> = match &parts.elim {
            None => (1..n).filter(|i| !fixed.contains(i)).collect(),
            Some(e) => (0..=n).filter(|i| !fixed.contains(i) && *i != e.ia && *i != e.ib).collect(),
        };
        Self::assemble(parts, free)
    }

    /// A stiffness criterion from arbitrary nodes on lines through a patch or curve: `tables[k][i]` is the
    /// coefficient of P_i = (ω_i b_i, ω_i) in the k-th derivative of the homogeneous form along the line,
    /// and the weight function must be constant at every node (the corner weights are fixed). The
    /// derivatives then follow the curve recurrence (3.2) exactly as for a segment's ends.
    pub fn from_line_nodes(
        what: &ElementPath,
        points: &[DVec3],
        weights: Vec<f64>,
        nodes: Vec<(f64, [Vec<f64>; 4])>,
        free: Vec<usize>,
        stiffness: Stiffness,
    ) -> Result<Self> {
        let density = check_stiffness(stiffness, what)?;
        let nodes = nodes
            .into_iter()
            .map(|(coef, table)| {
                let mut nd = node(0, 0.0, 1.0, coef);
                nd.table = table;
                nd
            })
            .collect();
        let c =
            Self::assemble(Parts { what, points, weights, span: 1.0, density, nodes, elim: None, panels: 0 }, free)?;
        if let Some(k) = c.nodes.iter().position(|n| !n.w0_const) {
            return Err(OptError::BadSettings {
                what: what.clone(),
                reason: format!("node {k}: the weight function is not fixed there"),
            });
        }
        Ok(c)
    }

    /// The criterion on `parts` with the weights `free` free.
    fn assemble(parts: Parts, free: Vec<usize>) -> Result<Self> {
        let Parts { what, points, weights, span, density, nodes, elim, panels } = parts;
        if free.is_empty() {
            return Err(OptError::NoFreeWeights { what: what.clone() });
        }
        let mut c = SegmentCriterion {
            what: what.clone(),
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
            ends: None,
        };
        c.jac = c.weight_jacobian();
        c.link();
        // Scalar jets over all free weights are only needed off the fast path (integrals, bending); the fast
        // path carries the weights that touch each node.
        let widest = c.nodes.iter().map(|n| n.local.len()).max().unwrap_or(0);
        let count = if c.all_fast() { widest } else { c.free.len() };
        if count > MAX_FREE {
            return Err(OptError::TooManyFreeWeights { what: what.clone(), count, max: MAX_FREE });
        }
        Ok(c)
    }

    /// Every node takes the vector-jet path (stiffness with a constant weight function).
    pub(super) fn all_fast(&self) -> bool {
        matches!(self.density, Density::Stiffness { .. }) && self.nodes.iter().all(|n| n.w0_const)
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
fn check_pair([x, y]: [f64; 2], [nx, ny]: [&str; 2], what: &ElementPath) -> Result<()> {
    if !(x.is_finite() && y.is_finite() && x >= 0.0 && y >= 0.0 && x + y > 0.0) {
        return Err(OptError::BadSettings {
            what: what.clone(),
            reason: format!("needs {nx}, {ny} ≥ 0 with {nx} + {ny} > 0, got {x}, {y}"),
        });
    }
    Ok(())
}

/// The density of valid stiffness settings.
fn check_stiffness(Stiffness { alpha, beta }: Stiffness, what: &ElementPath) -> Result<Density> {
    check_pair([alpha, beta], ["α", "β"], what)?;
    Ok(Density::Stiffness { alpha, beta })
}

fn check_coefficients(a0: f64, a1: f64, what: &ElementPath) -> Result<()> {
    check_pair([a0, a1], ["a0", "a1"], what)
}
