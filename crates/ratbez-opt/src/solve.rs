//! The solver: a trust-region Newton method in log-weights, written as an argmin [`Solver`] so that argmin's
//! `Executor` drives the iterations, counts evaluations and applies the iteration budget.
//!
//! The derivation and its checks: [`docs/derivations/solve.md`](../../../docs/derivations/solve.md).

use argmin::core::{Error, Executor, IterState, Problem, Solver, State, TerminationReason, TerminationStatus, KV};
use nalgebra::allocator::Allocator;
use nalgebra::{Cholesky, Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector};
use ratbez_core::ElementPath;

use crate::criterion::{Criterion, MAX_FREE};
use crate::error::{OptError, Result};
use crate::report::{FairingReport, Outcome};
use crate::trust_step::trust_step;
use crate::with_dim;

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Iteration budget (a warm-started editor re-fair uses a small one).
    pub max_iters: u64,
    /// Relative gradient tolerance.
    pub gtol: f64,
    /// Initial trust radius in log-weights.
    pub radius: f64,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions { max_iters: 100, gtol: 1e-10, radius: 1.0 }
    }
}

/// Values below this count as zero in the relative gradient test.
const FTINY: f64 = 1e-12;
/// Floor of the gradient test's scale, relative to |F(start)|, so that a minimum value of 0 (a plane with
/// its linear parametrisation) is reachable in floating point. In the degenerate valley of Remark 3.5c
/// F → 0 like a power of the weights, |ω ∂F/∂ω| ~ F, so the gradient test could pass there only once F is
/// ~1e-10·F(start), long after the weight-ratio test has stopped the iteration and said why.
const START_SHARE: f64 = 1e-3;
/// Relative rounding level of a criterion value.
const NOISE: f64 = 1e-13;
/// Weights are declared degenerate below this ratio of smallest to largest (Remark 3.5c): there a control
/// point has lost its influence, and a "minimum" is the criterion's infimum on the boundary ω → 0, where
/// |ω ∂F/∂ω| is small only because ω is.
const DEGENERATE_RATIO: f64 = 1e-5;

type Vector<D> = OVector<f64, D>;
type Matrix<D> = OMatrix<f64, D, D>;

/// The linear algebra the solver needs, for static dimensions (up to MAX_FREE free weights: the solver
/// is monomorphised per count and an iteration allocates nothing) and for `Dyn` (more free weights).
trait SolverDim: Dim + Copy
where
    DefaultAllocator: Allocator<Self> + Allocator<Self, Self>,
{
}
impl<D: Dim + Copy> SolverDim for D where DefaultAllocator: Allocator<D> + Allocator<D, D> {}

/// argmin problem: the criterion seen in log-weights.
struct LogProblem<'a, C: Criterion + ?Sized, D> {
    criterion: &'a C,
    dim: D,
}

/// Evaluation at one point in log-weights.
#[derive(Clone)]
struct Point<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    y: Vector<D>,
    f: f64,
    /// Gradient and Hessian in log-weights.
    gy: Vector<D>,
    hy: Matrix<D>,
    /// Hessian in weights.
    hw: Matrix<D>,
    /// Cholesky factor of `hy` when it is positive definite (shared by the step and the convergence test).
    chol: Option<Cholesky<f64, D>>,
}

impl<C: Criterion + ?Sized, D: SolverDim> LogProblem<'_, C, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn value(&self, y: &Vector<D>) -> f64 {
        let x = y.map(f64::exp);
        self.criterion.value(x.as_slice())
    }

    /// Smallest over largest of all the weights (free, fixed and eliminated) at y.
    fn weight_ratio(&self, y: &Vector<D>) -> f64 {
        self.criterion.weight_ratio(y.map(f64::exp).as_slice())
    }

    fn point(&self, y: Vector<D>) -> Point<D> {
        let n = self.dim.value();
        let w = y.map(f64::exp);
        let mut g = Vector::<D>::zeros_generic(self.dim, Const::<1>);
        let mut stack = [0.0; MAX_FREE * MAX_FREE];
        let mut heap;
        let h: &mut [f64] = if n * n <= stack.len() {
            &mut stack[..n * n]
        } else {
            heap = vec![0.0; n * n];
            &mut heap
        };
        let f = self.criterion.derivatives_into(w.as_slice(), g.as_mut_slice(), h);
        let hw = Matrix::<D>::from_fn_generic(self.dim, self.dim, |i, j| h[i * n + j]);
        let gy = w.component_mul(&g);
        let hy = Matrix::<D>::from_fn_generic(self.dim, self.dim, |i, j| {
            w[i] * hw[(i, j)] * w[j] + if i == j { gy[i] } else { 0.0 }
        });
        let chol = Cholesky::new(hy.clone());
        Point { y, f, gy, hy, hw, chol }
    }
}

/// The trust-region Newton solver (see the module documentation).
struct TrustNewton<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    radius: f64,
    gtol: f64,
    current: Option<Point<D>>,
    converged: bool,
    degenerate: bool,
    f_start: f64,
}

type St<D> = IterState<Vector<D>, (), (), (), (), f64>;

impl<C: Criterion + ?Sized, D: SolverDim> Solver<LogProblem<'_, C, D>, St<D>> for TrustNewton<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn name(&self) -> &str {
        "trust-region Newton in log-weights"
    }

    fn init(
        &mut self,
        problem: &mut Problem<LogProblem<'_, C, D>>,
        mut state: St<D>,
    ) -> std::result::Result<(St<D>, Option<KV>), Error> {
        let y = state.take_param().ok_or_else(|| Error::msg("no initial weights"))?;
        let p = problem.problem("hessian_count", |o| Ok(o.point(y)))?;
        if !p.f.is_finite() {
            return Err(Error::msg("the criterion is not finite at the starting weights"));
        }
        self.f_start = p.f;
        self.converged = self.test(&p);
        let (y, f) = (p.y.clone(), p.f);
        self.current = Some(p);
        Ok((state.param(y).cost(f), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<LogProblem<'_, C, D>>,
        state: St<D>,
    ) -> std::result::Result<(St<D>, Option<KV>), Error> {
        let cur = self.current.as_ref().ok_or_else(|| Error::msg("solver not initialised"))?;
        let step = trust_step(&cur.gy, &cur.hy, cur.chol.as_ref(), self.radius);
        let pred = -(cur.gy.dot(&step) + 0.5 * step.dot(&(&cur.hy * &step)));
        let y_new = &cur.y + &step;
        let f_new = problem.problem("cost_count", |o| Ok(o.value(&y_new)))?;
        // Near the minimum the predicted decrease falls below the rounding level of F, and the measured
        // ratio is noise. A step that does not measurably increase F is then taken as a full one, so
        // Newton's method keeps driving the (exact) gradient down.
        let noise = NOISE * cur.f.abs().max(FTINY);
        let ratio = if !f_new.is_finite() || pred <= 0.0 {
            -1.0
        } else if pred <= noise && f_new - cur.f <= noise {
            1.0
        } else {
            (cur.f - f_new) / pred
        };
        let snorm = step.norm();
        if ratio < 0.25 {
            self.radius = 0.25 * snorm.min(self.radius);
        } else if ratio > 0.75 && snorm >= 0.99 * self.radius {
            self.radius = (2.0 * self.radius).min(20.0);
        }
        if ratio > 1e-4 {
            let (p, ratio) = problem.problem("hessian_count", |o| {
                let r = o.weight_ratio(&y_new);
                Ok((o.point(y_new), r))
            })?;
            self.converged = self.test(&p);
            self.degenerate = ratio < DEGENERATE_RATIO || ratio.is_nan();
            let (y, f) = (p.y.clone(), p.f);
            self.current = Some(p);
            return Ok((state.param(y).cost(f), None));
        }
        Ok((state, None))
    }

    fn terminate(&mut self, _state: &St<D>) -> TerminationStatus {
        if self.degenerate {
            TerminationStatus::Terminated(TerminationReason::SolverExit(
                "weights drift towards zero (the degenerate minimum of Remark 3.5c)".into(),
            ))
        } else if self.converged {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else if self.radius < 1e-13 {
            TerminationStatus::Terminated(TerminationReason::SolverExit("trust region collapsed".into()))
        } else {
            TerminationStatus::NotTerminated
        }
    }
}

impl<D: Dim> TrustNewton<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Converged: the relative gradient test, or — for minima whose value is 0 up to rounding, where no
    /// relative test can pass — a positive definite Hessian whose Newton step changes no weight by more than
    /// 10⁻¹² relative (the iterate is where Newton's method would put it, to machine precision).
    fn test(&self, p: &Point<D>) -> bool {
        let g = p.gy.amax();
        if g <= self.gtol * p.f.abs().max(START_SHARE * self.f_start.abs()).max(FTINY) {
            return true;
        }
        if g <= 1e-6 * (p.f.abs() + self.f_start.abs()).max(p.hy.diagonal().amax()) {
            if let Some(ch) = &p.chol {
                return ch.solve(&p.gy).amax() <= 1e-12;
            }
        }
        false
    }
}

/// Minimise `criterion` from its own start.
pub fn minimise<C: Criterion + ?Sized>(criterion: &C, opts: &SolveOptions) -> Result<FairingReport> {
    minimise_from(criterion, &criterion.start(), opts)
}

/// Minimise `criterion` from the free weights `start` (a warm start).
pub fn minimise_from<C: Criterion + ?Sized>(
    criterion: &C,
    start: &[f64],
    opts: &SolveOptions,
) -> Result<FairingReport> {
    let n = criterion.dim();
    if n == 0 {
        return Err(OptError::NoFreeWeights { what: ElementPath::element("fairing") });
    }
    if start.len() != n || start.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
        return Err(OptError::Solver {
            what: ElementPath::element("fairing"),
            reason: "start weights must be finite and > 0".into(),
        });
    }
    if n <= MAX_FREE {
        with_dim!(n, N => minimise_in(criterion, start, opts, Const::<N>))
    } else {
        minimise_in(criterion, start, opts, Dyn(n))
    }
}

fn minimise_in<C: Criterion + ?Sized, D: SolverDim>(
    criterion: &C,
    start: &[f64],
    opts: &SolveOptions,
    dim: D,
) -> Result<FairingReport>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let solver_err = |e: Error| OptError::Solver { what: ElementPath::element("fairing"), reason: e.to_string() };
    let before = criterion.value(start);
    let y0 = Vector::<D>::from_fn_generic(dim, Const::<1>, |i, _| start[i].ln());
    let solver = TrustNewton::<D> {
        radius: opts.radius,
        gtol: opts.gtol,
        current: None,
        converged: false,
        degenerate: false,
        f_start: 0.0,
    };
    let res = Executor::new(LogProblem { criterion, dim }, solver)
        .configure(|s| s.param(y0).max_iters(opts.max_iters))
        .timer(false)
        .run()
        .map_err(solver_err)?;
    let iterations = res.state.get_iter();
    let reason = res.state.get_termination_reason().map(|r| r.text().to_string()).unwrap_or_default();
    let cur = res
        .solver
        .current
        .ok_or_else(|| OptError::Solver { what: ElementPath::element("fairing"), reason: "no result".into() })?;
    let positive_definite = Cholesky::new(cur.hw.clone()).is_some();
    let outcome = Outcome::of_iteration(
        res.solver.converged,
        positive_definite,
        res.solver.degenerate,
        iterations >= opts.max_iters,
    );
    Ok(FairingReport {
        outcome,
        before,
        after: cur.f,
        iterations,
        weights: cur.y.iter().map(|v| v.exp()).collect(),
        gradient_norm: cur.gy.amax(),
        hessian_positive_definite: positive_definite && !res.solver.degenerate,
        termination: reason,
        normalisation: None,
        corners: Vec::new(),
    })
}

/// [`minimise`], and when the iteration from the criterion's start collapses towards zero weights
/// (Remark 3.5c), once more from unit free weights (the polynomial-like start); the second result is taken
/// only if it is a verified local minimum, and its `termination` says that it came from the restart.
pub fn minimise_with_restart<C: Criterion + ?Sized>(criterion: &C, opts: &SolveOptions) -> Result<FairingReport> {
    let first = minimise(criterion, opts)?;
    let ones = vec![1.0; criterion.dim()];
    if first.outcome != Outcome::DegenerateDrift || criterion.start() == ones || criterion.value(&ones).is_infinite() {
        return Ok(first);
    }
    let second = minimise_from(criterion, &ones, opts)?;
    if second.is_verified_minimum() {
        Ok(FairingReport {
            before: first.before,
            iterations: first.iterations + second.iterations,
            termination: format!(
                "{} (restarted from unit weights: the document's weights drifted towards zero)",
                second.termination
            ),
            ..second
        })
    } else {
        Ok(first)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A convex quadratic in weights with a known minimum, and a function with a saddle.
    struct Quad {
        target: Vec<f64>,
        saddle: bool,
    }

    impl Criterion for Quad {
        fn dim(&self) -> usize {
            self.target.len()
        }
        fn start(&self) -> Vec<f64> {
            vec![1.0; self.target.len()]
        }
        fn value(&self, x: &[f64]) -> f64 {
            self.derivatives(x).0
        }
        fn derivatives(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
            let n = x.len();
            let s = if self.saddle { -1.0 } else { 1.0 };
            let sign = |i: usize| if i == 0 { s } else { 1.0 };
            let f = 1.0 + (0..n).map(|i| sign(i) * (x[i] - self.target[i]).powi(2)).sum::<f64>();
            let g = DVector::from_fn(n, |i, _| 2.0 * sign(i) * (x[i] - self.target[i]));
            let h = DMatrix::from_fn(n, n, |i, j| if i == j { 2.0 * sign(i) } else { 0.0 });
            (f, g, h)
        }
        fn weights(&self, x: &[f64]) -> Vec<f64> {
            x.to_vec()
        }
    }

    #[test]
    fn finds_the_minimum_of_a_quadratic() {
        let q = Quad { target: vec![0.3, 2.0, 5.0], saddle: false };
        let s = minimise(&q, &SolveOptions::default()).unwrap();
        assert!(s.converged() && s.local_minimum(), "{s:?}");
        for (a, b) in s.weights.iter().zip(&q.target) {
            assert!((a - b).abs() < 1e-8);
        }
    }

    #[test]
    fn more_free_weights_than_the_static_solver_takes() {
        let q = Quad { target: (0..(MAX_FREE + 4)).map(|i| 0.5 + 0.1 * i as f64).collect(), saddle: false };
        let s = minimise(&q, &SolveOptions::default()).unwrap();
        assert!(s.converged() && s.local_minimum(), "{s:?}");
        for (a, b) in s.weights.iter().zip(&q.target) {
            assert!((a - b).abs() < 1e-8);
        }
    }

    #[test]
    fn a_saddle_is_not_reported_as_a_minimum() {
        // Starting on the saddle's stable manifold direction the gradient test can pass at the saddle; the
        // Hessian test must say so. Start at x0 = target0 exactly.
        let q = Quad { target: vec![1.0, 2.0], saddle: true };
        let s = minimise_from(&q, &[1.0, 1.5], &SolveOptions::default()).unwrap();
        assert!(!s.local_minimum(), "{s:?}");
    }

    #[test]
    fn the_budget_is_reported_as_not_converged() {
        let q = Quad { target: vec![50.0, 0.02], saddle: false };
        let s = minimise(&q, &SolveOptions { max_iters: 1, ..Default::default() }).unwrap();
        assert!(!s.converged() && s.iterations == 1, "{s:?}");
    }
}
