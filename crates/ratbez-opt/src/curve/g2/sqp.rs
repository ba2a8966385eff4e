//! The SQP iteration of the joint solve: Newton–KKT steps with block inverses, an ℓ1 merit line search,
//! and the tests that end it (gradient on the constraint surface, degenerate drift, rounding level).

use nalgebra::{DMatrix, DVector};

use super::banded::{reduced_hessian_pd, schur, solve_banded};
use super::condition::{linearise, values, Condition, Linearised};
use super::layout::{a_mul, at_mul, segment_value, segment_weights, segment_x, Layout, Row};
use crate::criterion::Criterion;
use crate::report::Outcome;
use crate::solve::SolveOptions;

pub(super) struct SqpOutcome {
    /// The segment whose weights collapsed (Remark 3.5c), when that stopped the solve.
    pub(super) degenerate: Option<usize>,
    pub(super) iterations: u64,
    pub(super) converged: bool,
    pub(super) local_minimum: bool,
    pub(super) gradient_norm: f64,
    pub(super) termination: String,
}

impl SqpOutcome {
    /// The report's outcome: the iteration's test, ∇² on the constraint surface, a collapse, the budget.
    pub(super) fn outcome(&self, opts: &SolveOptions) -> Outcome {
        let budget_spent = self.iterations >= opts.max_iters && !self.converged;
        Outcome::of_iteration(self.converged, self.local_minimum, self.degenerate.is_some(), budget_spent)
    }
}

/// Per-segment value, gradient and Hessian in log-weights at z.
pub(super) fn log_derivatives(layout: &Layout, z: &DVector<f64>) -> (f64, DVector<f64>, Vec<DMatrix<f64>>) {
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

pub(super) fn total_value(layout: &Layout, z: &DVector<f64>) -> f64 {
    (0..layout.free.len()).map(|s| segment_value(layout, s, z)).sum()
}

/// The inverse of each block, shifted to positive definiteness where needed; whether none needed it.
pub(super) fn inverse_blocks(blocks: &[DMatrix<f64>]) -> (Vec<DMatrix<f64>>, bool) {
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

/// The model of the problem at one iterate: the criteria's value and gradient, the Lagrangian's Hessian
/// blocks (the criteria's plus Σ μ_j ∇²c_j with the least-squares multipliers μ, which the two-point
/// form's nonlinear conditions need for Newton's rate), the conditions linearised, and the gradient's
/// largest component off the constraints' tangent space.
struct Model {
    f: f64,
    g: DVector<f64>,
    blocks: Vec<DMatrix<f64>>,
    lin: Linearised,
    gradient_norm: f64,
}

fn model(layout: &Layout, conditions: &[Condition], z: &DVector<f64>, eye: &[DMatrix<f64>]) -> Model {
    let (f, g, mut blocks) = log_derivatives(layout, z);
    let lin = linearise(conditions, layout, z);
    let rows = &lin.rows;
    let mu = solve_banded(schur(rows, layout, eye), &(-a_mul(rows, layout, &g)))
        .unwrap_or_else(|| DVector::zeros(rows.len()));
    let gradient_norm = (&g + at_mul(rows, layout, &mu)).amax();
    for ((c, [hl, hr]), m) in conditions.iter().zip(&lin.curvature).zip(mu.iter()) {
        for (s, h) in [(c.left, hl), (c.right, hr)] {
            if let Some(h) = h.as_ref().filter(|h| h.nrows() == blocks[s].nrows()) {
                blocks[s] += h * *m;
            }
        }
    }
    Model { f, g, blocks, lin, gradient_norm }
}

pub(super) fn newton(
    layout: &Layout,
    conditions: &[Condition],
    z: &mut DVector<f64>,
    opts: &SolveOptions,
) -> SqpOutcome {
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
    let feasible_tol = 1e-12 * (1.0 + conditions.iter().map(|c| c.rhs.abs()).fold(0.0, f64::max));
    let eye: Vec<DMatrix<f64>> = layout.free.iter().map(|f| DMatrix::identity(f.len(), f.len())).collect();
    let f_start = total_value(layout, z);
    // The merit Σ F_s + ν‖c(z)‖₁ accepts the steps of an infeasible start (the independent optima).
    let mut nu = 0.0f64;
    let merit = |z: &DVector<f64>, nu: f64| total_value(layout, z) + nu * values(conditions, layout, z).abs().sum();
    for it in 0..opts.max_iters {
        out.iterations = it + 1;
        let Model { f, g, blocks, lin, gradient_norm } = model(layout, conditions, z, &eye);
        let rows = &lin.rows;
        let r = -&lin.values;
        let feasible = r.amax() <= feasible_tol;
        out.gradient_norm = gradient_norm;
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
            let m = model(layout, conditions, z, &eye);
            out.local_minimum = inverse_blocks(&m.blocks).1 || reduced_hessian_pd(layout, &m.lin.rows, &m.blocks);
            out.converged = out.local_minimum;
            out.termination = "Newton step below 1e-12 in every log-weight".into();
            return out;
        }
    }
    out.termination = "iteration budget reached".into();
    out
}

/// The KKT step for the block inverse `m` and the constraint residual `r` (A p = r), with its multipliers.
pub(super) fn kkt_step(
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
pub(super) fn exact_inverse(blocks: &[DMatrix<f64>]) -> Option<Vec<DMatrix<f64>>> {
    blocks.iter().map(|h| if h.nrows() == 0 { Some(h.clone()) } else { h.clone().try_inverse() }).collect()
}

/// pᵀHp for the block-diagonal H.
pub(super) fn quad(layout: &Layout, blocks: &[DMatrix<f64>], p: &DVector<f64>) -> f64 {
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

pub(super) fn block_mul(layout: &Layout, m: &[DMatrix<f64>], v: &DVector<f64>) -> DVector<f64> {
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

pub(super) fn degenerate_segment(layout: &Layout, z: &DVector<f64>) -> Option<usize> {
    (0..layout.free.len()).find(|&s| {
        let w = segment_weights(layout, s, z);
        let (lo, hi) = w.iter().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
        lo / hi < 1e-5
    })
}
