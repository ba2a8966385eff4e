//! The SQP iteration of the joint solve: Newton–KKT steps with block inverses, an ℓ1 merit line search,
//! and the tests that end it (gradient on the constraint surface, degenerate drift, rounding level).

use nalgebra::{DMatrix, DVector};

use super::banded::{reduced_hessian_pd, schur, solve_banded, Sym};
use super::condition::{linearise, values, Condition, Linearised};
use super::layout::{a_mul, at_mul, segment_value, segment_weights, segment_x, Layout, Row};
use crate::objective::Objective;
use crate::report::{IterationEnd, Outcome};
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
        Outcome::of_iteration(IterationEnd {
            gradient_test: self.converged,
            positive_definite: self.local_minimum,
            degenerate: self.degenerate.is_some(),
            budget_spent,
        })
    }
}

/// Per-segment value, gradient and Hessian in log-weights at z.
pub(super) fn log_derivatives(layout: &Layout, z: &DVector<f64>) -> (f64, DVector<f64>, Vec<DMatrix<f64>>) {
    let parts = (0..layout.free.len()).map(|s| {
        let c = layout.criteria[s].as_ref().filter(|_| !layout.held[s])?;
        let x = segment_x(layout, s, z);
        let m = x.len();
        let mut gx = vec![0.0; m];
        let mut hx = vec![0.0; m * m];
        let v = c.derivatives_into(&x, &mut gx, &mut hx);
        // In log-weights: ∂F/∂z_k = x_k ∂F/∂x_k, ∂²F/∂z_k∂z_l = x_k x_l ∂²F/∂x_k∂x_l + δ_kl x_k ∂F/∂x_k.
        let gy = DVector::from_fn(m, |k, _| x[k] * gx[k]);
        let hy = DMatrix::from_fn(m, m, |k, l| x[k] * hx[k * m + l] * x[l] + if k == l { gy[k] } else { 0.0 });
        Some((v, gy, hy))
    });
    let mut f = 0.0;
    let mut g = DVector::zeros(layout.dim);
    let mut blocks = Vec::with_capacity(layout.free.len());
    for (s, part) in parts.enumerate() {
        match part {
            Some((v, gy, hy)) => {
                f += v;
                g.rows_mut(layout.offset[s], gy.len()).copy_from(&gy);
                blocks.push(hy);
            }
            None => blocks.push(DMatrix::zeros(0, 0)),
        }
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

/// AAᵀ for the least-squares multipliers: constant when every condition is linear, so kept.
enum Projector<'a> {
    Fixed(Sym),
    PerStep(&'a [DMatrix<f64>]),
}

fn model(layout: &Layout, conditions: &[Condition], z: &DVector<f64>, projector: &Projector) -> Model {
    let (f, g, mut blocks) = log_derivatives(layout, z);
    let lin = linearise(conditions, layout, z);
    let rows = &lin.rows;
    let per_step;
    let aat = match projector {
        Projector::Fixed(s) => s,
        Projector::PerStep(eye) => {
            per_step = schur(rows, layout, eye);
            &per_step
        }
    };
    let mu = solve_banded(aat, &(-a_mul(rows, layout, &g))).unwrap_or_else(|| DVector::zeros(rows.len()));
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
    let projector = if conditions.iter().all(Condition::is_linear) {
        Projector::Fixed(schur(&linearise(conditions, layout, z).rows, layout, &eye))
    } else {
        Projector::PerStep(&eye)
    };
    let f_start = total_value(layout, z);
    // The merit Σ F_s + ν‖c(z)‖₁ accepts the steps of an infeasible start (the independent optima).
    let mut nu = 0.0f64;
    // The merit's two parts (Σ F_s, ‖c‖₁) at a point: kept for the accepted trial, so each iteration
    // evaluates the criteria once per trial and not again at its start.
    let parts = |z: &DVector<f64>| (total_value(layout, z), values(conditions, layout, z).abs().sum());
    let mut at_z = parts(z);
    for it in 0..opts.max_iters {
        out.iterations = it + 1;
        let Model { f, g, blocks, lin, gradient_norm } = model(layout, conditions, z, &projector);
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
        let Some((p, mu)) = newton_kkt_step(layout, rows, &blocks, (&inv, all_pd), &g, &r) else {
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
        let here = at_z.0 + nu * at_z.1;
        let Some((next, next_parts)) = line_search(z, &p, (here, slope), nu, &parts) else {
            out.termination = "the line search found no decrease".into();
            return out;
        };
        let step = (&next - &*z).amax();
        *z = next;
        at_z = next_parts;
        if let Some(s) = degenerate_segment(layout, z) {
            out.degenerate = Some(s);
            out.termination =
                format!("weights of segment {s} drift towards zero (the degenerate minimum of Remark 3.5c)");
            return out;
        }
        if step <= 1e-12 && feasible {
            let m = model(layout, conditions, z, &projector);
            out.local_minimum = inverse_blocks(&m.blocks).1 || reduced_hessian_pd(layout, &m.lin.rows, &m.blocks);
            out.converged = out.local_minimum;
            out.termination = "Newton step below 1e-12 in every log-weight".into();
            return out;
        }
    }
    out.termination = "iteration budget reached".into();
    out
}

/// The Newton–KKT step p = −M(g + Aᵀμ) with A p = r, i.e. (A M Aᵀ)μ = −A M g − r, M = H⁻¹, and its
/// multipliers. A block may be indefinite while H on the constraint surface is positive definite, so the
/// exact step is tried first; where it lacks positive curvature along the surface, every block is shifted
/// instead (`inv`, with whether it needed no shift).
fn newton_kkt_step(
    layout: &Layout,
    rows: &[Row],
    blocks: &[DMatrix<f64>],
    (inv, all_pd): (&[DMatrix<f64>], bool),
    g: &DVector<f64>,
    r: &DVector<f64>,
) -> Option<(DVector<f64>, DVector<f64>)> {
    let exact = if all_pd {
        // Every block positive definite: `inv` holds the exact inverses (no shift applied).
        kkt_step(layout, rows, inv, g, r)
    } else if reduced_hessian_pd(layout, rows, blocks) {
        exact_inverse(blocks).and_then(|m| kkt_step(layout, rows, &m, g, r))
    } else {
        None
    };
    let curvature_ok = |(p, _): &(DVector<f64>, DVector<f64>)| quad(layout, blocks, p) > 0.0;
    exact.filter(curvature_ok).or_else(|| kkt_step(layout, rows, inv, g, r))
}

/// Armijo's backtracking on the merit Σ F_s + ν‖c‖₁ along `p` from `z`, whose merit and slope along `p` are
/// `here` and `slope`: the accepted point with its merit's two parts. Near the solution the predicted
/// decrease is below the merit's rounding level and Armijo's test measures noise: there a step that does not
/// measurably raise the merit is taken whole, as the segment solver does, so Newton's method keeps driving
/// the exact gradient down.
fn line_search(
    z: &DVector<f64>,
    p: &DVector<f64>,
    (here, slope): (f64, f64),
    nu: f64,
    parts: &dyn Fn(&DVector<f64>) -> (f64, f64),
) -> Option<(DVector<f64>, (f64, f64))> {
    let noise = 1e-13 * here.abs().max(1e-300);
    let unmeasurable = -slope <= noise;
    let mut alpha = 1.0;
    for _ in 0..40 {
        let trial = z + p * alpha;
        let (tf, tc) = parts(&trial);
        let m = tf + nu * tc;
        let armijo = m <= here + 1e-4 * alpha * slope || (unmeasurable && m <= here + noise);
        if m.is_finite() && armijo {
            return Some((trial, (tf, tc)));
        }
        alpha *= 0.5;
    }
    None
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
    let mu = solve_banded(&schur(rows, layout, m), &(-a_mul(rows, layout, &mg) - r))?;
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
        crate::objective::range_ratio((f64::INFINITY, 0.0), &w) < 1e-5
    })
}
