//! The solver: a trust-region Newton method in log-weights, written as an argmin [`Solver`] so that argmin's
//! `Executor` drives the iterations and applies the iteration budget.
//!
//! The derivation and its checks: [`docs/derivations/solve.md`](../../../docs/derivations/solve.md).

use std::borrow::Cow;

use argmin::core::{Error, Executor, Problem, Solver, State, TerminationReason, TerminationStatus, KV};
use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector};
use ratbez_core::ElementPath;

pub use crate::bounds::{Side, WeightBounds};
use crate::error::{OptError, Result};
use crate::factor::Factor;
use crate::objective::Objective;
use crate::report::{FairingReport, IterationEnd, Outcome};
use crate::trust_step::trust_step;
use extrapolate::extrapolate;
pub use restart::minimise_with_restart;
use state::SolveState;

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Iteration budget (a warm-started editor re-fair uses a small one).
    pub max_iters: u64,
    /// Relative gradient tolerance.
    pub gtol: f64,
    /// Initial trust radius in log-weights.
    pub radius: f64,
    /// Bounds on every free weight (`None`: only ω > 0). A start outside them is moved onto them.
    pub bounds: Option<WeightBounds>,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions { max_iters: 100, gtol: 1e-10, radius: 1.0, bounds: None }
    }
}

/// Values below this count as zero in the relative gradient test.
const FTINY: f64 = 1e-12;
/// Floor of the gradient test's scale, relative to |F(start)|, so that a minimum value of 0 (a plane with
/// its linear parametrisation) is reachable in floating point. In the degenerate valley of Remark 3.5c
/// F → 0 like a power of the weights, |ω ∂F/∂ω| ~ F, so the gradient test could pass there only once F is
/// ~1e-10·F(start), long after the weight-ratio test has stopped the iteration and said why.
const START_SHARE: f64 = 1e-3;
/// When the last step's actual over predicted decrease was within this of 1, the quadratic model is
/// trusted: the next interior Newton step is evaluated with derivatives at once, which saves the value a
/// trial point otherwise costs (the last steps of any solve); were it rejected, the evaluation is lost.
const OPTIMISM: f64 = 0.1;
/// A Newton step shorter than this (in log-weights) is trusted as well, the first one of a warm re-fair
/// among them. At the Newton step s of F(y) = Σ c_k e^{ky} the actual over predicted decrease is
/// 1 − (F'''/F'') s/3 + O(s²), and |F'''/F''| ≤ p for a polynomial of degree p in the weights with positive
/// coefficients: p|s|/3 ≤ [`OPTIMISM`] for the stiffness at the ends (p = 6) at |s| ≤ 0.05. (The squares
/// of the criteria have coefficients of both signs, so this is a guide, not a bound: the warm re-fair's
/// first step has a ratio near 1.04 against the guide's 1 ± 0.05.) Evaluating such a step with derivatives at
/// once saves the value that would otherwise precede them (`tests/evaluations.rs` counts both).
const SHORT_STEP: f64 = 0.05;
/// Relative rounding level of a criterion value.
const NOISE: f64 = 1e-13;
/// Largest trust radius in log-weights (a factor e^20 on a weight in one step).
const MAX_RADIUS: f64 = 20.0;
/// Actual over predicted decrease above which a Newton step is taken to fall short (see [`extrapolate`]).
/// Just above 1 a good first step (ratio ~1.04: the model is good there) would walk on in vain; 1.1 is where
/// the jittered arches of `tests/evaluations.rs` need the fewest values for the same evaluations with
/// derivatives.
const UNDERSHOOT: f64 = 1.1;
/// The longest extrapolated step, in Newton steps. Going further (up to 8) reached the minimum along the
/// first direction on the bench's arch, but on jittered arches the Newton model at such points was often
/// poor enough to cost rejected steps: 7.0 evaluations with derivatives a solve against 6.7 (and 8.9 with
/// no extrapolation).
const EXTRAPOLATION: f64 = 2.0;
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
struct LogProblem<'a, C: Objective + ?Sized, D> {
    criterion: &'a C,
    dim: D,
}

/// Evaluation at one point in log-weights.
#[derive(Clone)]
struct Point<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The weights. The iteration is in the log-weights y = ln w, but a step s is taken as w ⊙ exp(s): y
    /// itself is never needed, so the start's logarithms are not taken.
    w: Vector<D>,
    f: f64,
    /// Gradient and Hessian in log-weights.
    gy: Vector<D>,
    hy: Matrix<D>,
    /// Hessian in weights.
    hw: Matrix<D>,
    /// Cholesky factor of `hy` when it is positive definite (shared by the step and the convergence test).
    chol: Option<Factor<D>>,
}

impl<C: Objective + ?Sized, D: SolverDim> LogProblem<'_, C, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The walk on along a Newton step `step` from `w` that fell short ([`extrapolate`]): the weights at the
    /// length t > 1 it reaches within `t_max`, and t; `None` where the step itself is best. `w_new` and
    /// `exp_s` are the step's end w ⊙ exp(s) and exp(s); (f, f_new) the values at its two ends.
    fn walk_on(
        &self,
        w: &Vector<D>,
        step: &Vector<D>,
        (w_new, exp_s): (&Vector<D>, &Vector<D>),
        values: (f64, f64),
        t_max: f64,
    ) -> Option<(Vector<D>, f64)> {
        // At t = 2, the walk's usual end, the weights are w ⊙ exp(s)², without a second exp per weight
        // (it differs from exp(2s) by rounding only).
        let along = |t: f64| {
            if t == 2.0 {
                w_new.component_mul(exp_s)
            } else {
                w.zip_map(step, |w, s| w * growth::exp_step(t * s))
            }
        };
        let t = extrapolate(|t: f64| self.criterion.value(along(t).as_slice()), values, t_max);
        (t > 1.0).then(|| (along(t), t))
    }

    /// The evaluation at the weights w (log-weights ln w), written over `p` (a point of a dozen free weights
    /// is kilobytes, and moving it each iteration would cost much of a solve), and the smallest over
    /// largest of all the weights (free, fixed and eliminated) there.
    fn evaluate(&self, w: &Vector<D>, p: &mut Point<D>) -> f64 {
        p.w.copy_from(w);
        let mut g = Vector::<D>::zeros_generic(self.dim, Const::<1>);
        // ∇²F is symmetric, so the criterion's row-major layout is nalgebra's column-major one; the criterion
        // overwrites all of it.
        p.f = self.criterion.derivatives_into(w.as_slice(), g.as_mut_slice(), p.hw.as_mut_slice());
        p.gy = w.component_mul(&g);
        let n = self.dim.value();
        let (hw, hy) = (p.hw.as_slice(), p.hy.as_mut_slice());
        for (j, (hy_col, hw_col)) in hy.chunks_exact_mut(n).zip(hw.chunks_exact(n)).enumerate() {
            for ((out, h), wi) in hy_col.iter_mut().zip(hw_col).zip(w.iter()) {
                *out = wi * h * w[j];
            }
            hy_col[j] += p.gy[j];
        }
        p.chol = Factor::new(&p.hy);
        self.criterion.weight_ratio(w.as_slice())
    }

    /// A point to evaluate into.
    fn blank(&self) -> Point<D> {
        let (d, one) = (self.dim, Const::<1>);
        let zero = Matrix::<D>::zeros_generic(d, d);
        let v = Vector::<D>::zeros_generic(d, one);
        Point { w: v.clone(), f: 0.0, gy: v, hy: zero.clone(), hw: zero, chol: None }
    }
}

/// Actual over predicted decrease of a step from F = `f` to `f_new` that the model predicted to decrease F
/// by `pred`. Near the minimum the predicted decrease falls below the rounding level of F (`noise`), and the
/// measured ratio is noise: a step that does not measurably increase F then counts as a full one, so
/// Newton's method keeps driving the (exact) gradient down.
fn measured_ratio(f: f64, f_new: f64, pred: f64, noise: f64) -> f64 {
    if !f_new.is_finite() || pred <= 0.0 {
        -1.0
    } else if pred <= noise && f_new - f <= noise {
        1.0
    } else {
        (f - f_new) / pred
    }
}

/// The problem inside argmin's wrapper. The solver calls it directly instead of through
/// `Problem::problem`, whose evaluation counter (a SipHash map keyed by name) cost more than a Newton
/// iteration. Nothing read the counts; `tests/evaluations.rs` counts evaluations with a counting criterion
/// instead.
fn inner<O>(problem: &Problem<O>) -> std::result::Result<&O, Error> {
    problem.problem.as_ref().ok_or_else(|| Error::msg("the problem was taken"))
}

/// The trust-region Newton solver (see the module documentation).
struct TrustNewton<'p, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    radius: f64,
    gtol: f64,
    bounds: Option<WeightBounds>,
    /// The starting weights until `init`, then unused.
    start: Option<Vector<D>>,
    /// The current point, `points[cur]`, and a second one that an optimistic step evaluates into (taken
    /// by flipping `cur`, not by moving a point of some hundred bytes). Borrowed from the caller's stack:
    /// argmin moves the solver into its executor and out again, and each move would copy both points; a box
    /// would cost an allocation a solve.
    points: &'p mut [Option<Point<D>>; 2],
    cur: usize,
    /// The last step's actual over predicted decrease (NaN before the first).
    last_ratio: f64,
    converged: bool,
    degenerate: bool,
    f_start: f64,
    /// The criterion's value at the start, for the report.
    before: f64,
}

/// argmin's state carries no parameter vector: the iterate lives in the solver's current point. With the
/// vector in it the state would be several hundred bytes, moved several times an iteration by
/// `Executor::run`; see [`SolveState`] for what is left of it.
type St = SolveState;

impl<C: Objective + ?Sized, D: SolverDim> Solver<LogProblem<'_, C, D>, St> for TrustNewton<'_, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    fn name(&self) -> &str {
        "trust-region Newton in log-weights"
    }

    fn init(
        &mut self,
        problem: &mut Problem<LogProblem<'_, C, D>>,
        state: St,
    ) -> std::result::Result<(St, Option<KV>), Error> {
        let w = self.start.take().ok_or_else(|| Error::msg("no initial weights"))?;
        let o = inner(problem)?;
        let mut p = o.blank();
        let weight_ratio = o.evaluate(&w, &mut p);
        if !p.f.is_finite() {
            return Err(Error::msg("the criterion is not finite at the starting weights"));
        }
        self.f_start = p.f;
        // `value` at the start: +∞ where an eliminated weight is not positive there.
        self.before = if weight_ratio > 0.0 { p.f } else { f64::INFINITY };
        self.converged = self.test(&p);
        let f = p.f;
        self.points[0] = Some(p);
        self.cur = 0;
        Ok((state.cost(f), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<LogProblem<'_, C, D>>,
        state: St,
    ) -> std::result::Result<(St, Option<KV>), Error> {
        let o = inner(problem)?;
        let trusted = (self.last_ratio - 1.0).abs() <= OPTIMISM;
        let [first, second] = &mut *self.points;
        let (cur_slot, spare_slot) = if self.cur == 0 { (first, second) } else { (second, first) };
        let cur = cur_slot.as_ref().ok_or_else(|| Error::msg("solver not initialised"))?;
        let newton = cur.chol.as_ref().map(|ch| -ch.solve(&cur.gy));
        let newton_norm = newton.as_ref().map_or(f64::INFINITY, |p| p.norm());
        let newton = newton.filter(|_| newton_norm <= self.radius);
        let mut interior = newton.is_some();
        let short = interior && newton_norm <= SHORT_STEP;
        let mut step = match newton {
            Some(p) => p,
            None => trust_step(&cur.gy, &cur.hy, cur.chol.as_ref(), self.radius),
        };
        // The model's decrease −(g·s + ½sᵀHs); at the Newton step Hs = −g it is −½g·s, without the product
        // Hs (and without its cancellation).
        let mut pred =
            if interior { -0.5 * cur.gy.dot(&step) } else { -(cur.gy.dot(&step) + 0.5 * step.dot(&(&cur.hy * &step))) };
        let exp_s = step.map(growth::exp_step);
        let mut w_new = cur.w.component_mul(&exp_s);
        // With bounds, the step above stands while no bound holds a weight and it stays in the box (then the
        // iteration is the unbounded one); otherwise the bounded step replaces it (see `bounds::bounded_step`).
        let mut clipped = false;
        if let Some(b) = self.bounds {
            let held = cur.w.iter().zip(cur.gy.iter()).any(|(w, g)| b.binding(*w, *g));
            if held || w_new.iter().any(|v| !(*v >= b.lo && *v <= b.hi)) {
                (step, pred) = bounds::bounded_step(&cur.w, &cur.gy, &cur.hy, b, self.radius);
                w_new = bounds::apply(&cur.w, &step, b);
                (interior, clipped) = (false, true);
            }
        }
        let optimistic = interior && (trusted || short);
        let (f_new, spare_weights) = if optimistic {
            let spare = spare_slot.get_or_insert_with(|| o.blank());
            let weight_ratio = o.evaluate(&w_new, spare);
            // As `value` does: +∞ where an eliminated weight is not positive (the derivatives are finite
            // there, and the step must not be taken).
            (if weight_ratio > 0.0 { spare.f } else { f64::INFINITY }, weight_ratio)
        } else {
            (o.criterion.value(w_new.as_slice()), f64::NAN)
        };
        let noise = NOISE * cur.f.abs().max(FTINY);
        let ratio = measured_ratio(cur.f, f_new, pred, noise);
        let snorm = step.norm();
        if ratio < 0.25 {
            self.radius = 0.25 * snorm.min(self.radius);
        } else if ratio > 0.75 && snorm >= 0.99 * self.radius {
            self.radius = (2.0 * self.radius).min(MAX_RADIUS);
        }
        self.last_ratio = ratio;
        let mut moved = false;
        if interior && !clipped && ratio > UNDERSHOOT && pred > 1e3 * noise {
            let mut t_max = (2.0 * self.radius / snorm).min(EXTRAPOLATION);
            if let Some(b) = self.bounds {
                t_max = bounds::feasible_length(&cur.w, &step, b, t_max);
            }
            if let Some((w, t)) = o.walk_on(&cur.w, &step, (&w_new, &exp_s), (cur.f, f_new), t_max) {
                // Within bounds, a walk to the box's edge may round an ulp past it.
                w_new = w;
                if let Some(b) = self.bounds {
                    w_new.apply(|w| *w = b.clamp(*w));
                }
                moved = true;
                self.radius = self.radius.max(t * snorm).min(MAX_RADIUS);
            }
        }
        if ratio > 1e-4 {
            let ratio = if optimistic && !moved {
                self.cur = 1 - self.cur;
                spare_weights
            } else {
                let p = cur_slot.as_mut().ok_or_else(|| Error::msg("solver not initialised"))?;
                o.evaluate(&w_new, p)
            };
            let p = self.points[self.cur].as_ref().ok_or_else(|| Error::msg("solver not initialised"))?;
            let f = p.f;
            self.converged = self.test(p);
            self.degenerate = ratio < DEGENERATE_RATIO || ratio.is_nan();
            return Ok((state.cost(f), None));
        }
        Ok((state, None))
    }

    fn terminate(&mut self, _state: &St) -> TerminationStatus {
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

impl<D: Dim> TrustNewton<'_, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Converged: the relative gradient test, or — for minima whose value is 0 up to rounding, where no
    /// relative test can pass — a positive definite Hessian whose Newton step changes no weight by more than
    /// 10⁻¹² relative (the iterate is where Newton's method would put it, to machine precision).
    /// With bounds: the projected gradient and the Newton step on the weights no bound holds (first-order
    /// KKT conditions; the second-order one is checked on the result, `reduced_positive_definite`).
    fn test(&self, p: &Point<D>) -> bool {
        let held = self.bounds.filter(|b| p.w.iter().zip(p.gy.iter()).any(|(w, g)| b.binding(*w, *g)));
        let g = match held {
            None => p.gy.amax(),
            Some(b) => p.w.iter().zip(p.gy.iter()).map(|(w, g)| b.projected(*w, *g).abs()).fold(0.0, f64::max),
        };
        if g <= self.gtol * p.f.abs().max(START_SHARE * self.f_start.abs()).max(FTINY) {
            return true;
        }
        if g <= 1e-6 * (p.f.abs() + self.f_start.abs()).max(p.hy.diagonal().amax()) {
            if let Some(b) = held {
                return bounds::reduced_newton_amax(&p.w, &p.gy, &p.hy, b).is_some_and(|s| s <= 1e-12);
            }
            if let Some(ch) = &p.chol {
                return ch.solve(&p.gy).amax() <= 1e-12;
            }
        }
        false
    }
}

/// Minimise `criterion` from its own start.
pub fn minimise<C: Objective + ?Sized>(criterion: &C, opts: &SolveOptions) -> Result<FairingReport> {
    let n = criterion.dim();
    if n <= crate::objective::MAX_FREE {
        // On the stack: the start's vector was an allocation a segment for `ratbez fair`.
        let mut start = [0.0; crate::objective::MAX_FREE];
        criterion.start_into(&mut start[..n]);
        return minimise_from(criterion, &start[..n], opts);
    }
    minimise_from(criterion, &criterion.start(), opts)
}

/// Minimise `criterion` from the free weights `start` (a warm start).
pub fn minimise_from<C: Objective + ?Sized>(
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
    // Fixed-size vectors (no allocation in an iteration) for each dimension up to MAX_FREE natively. In the
    // browser one solver, on heap vectors, for every criterion type and dimension: each further copy of the
    // solver adds tens of kB of wasm and the page's size is a goal of its own, while the page's drag event is
    // no slower on heap vectors (docs/performance.md).
    #[cfg(not(target_arch = "wasm32"))]
    if n <= crate::objective::MAX_FREE {
        return crate::with_dim!(n, N => minimise_in(criterion, start, opts, Const::<N>));
    }
    #[cfg(target_arch = "wasm32")]
    let criterion: &dyn Objective = &criterion;
    minimise_in(criterion, start, opts, Dyn(n))
}

fn minimise_in<C: Objective + ?Sized, D: SolverDim>(
    criterion: &C,
    start: &[f64],
    opts: &SolveOptions,
    dim: D,
) -> Result<FairingReport>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let solver_err = |e: Error| OptError::Solver { what: ElementPath::element("fairing"), reason: e.to_string() };
    let bounds = opts.bounds;
    let w0 = Vector::<D>::from_fn_generic(dim, Const::<1>, |i, _| bounds.map_or(start[i], |b| b.clamp(start[i])));
    let moved_start = w0.iter().zip(start).any(|(a, b)| a != b);
    let mut points = [None, None];
    let solver = TrustNewton::<D> {
        radius: opts.radius,
        gtol: opts.gtol,
        bounds,
        start: Some(w0),
        points: &mut points,
        cur: 0,
        last_ratio: f64::NAN,
        converged: false,
        degenerate: false,
        f_start: 0.0,
        before: f64::NAN,
    };
    let res = Executor::new(LogProblem { criterion, dim }, solver)
        .configure(|s| s.max_iters(opts.max_iters))
        .timer(false)
        .run()
        .map_err(solver_err)?;
    let iterations = res.state.get_iter();
    let reason = reason_text(res.state.get_termination_reason());
    let solver = res.solver;
    let cur = solver.points[solver.cur]
        .take()
        .ok_or_else(|| OptError::Solver { what: ElementPath::element("fairing"), reason: "no result".into() })?;
    let active_bounds =
        bounds.map_or_else(Vec::new, |b| bounds::active_bounds(&cur.w, &cur.gy, b, || criterion.free_weight_indices()));
    let positive_definite = match bounds {
        Some(b) if !active_bounds.is_empty() => bounds::reduced_positive_definite(&cur.w, &cur.gy, &cur.hw, b),
        _ => Factor::new(&cur.hw).is_some(),
    };
    let mut outcome = Outcome::of_iteration(IterationEnd {
        gradient_test: solver.converged,
        positive_definite,
        degenerate: solver.degenerate,
        budget_spent: iterations >= opts.max_iters,
    });
    if outcome == Outcome::VerifiedMinimum && !active_bounds.is_empty() {
        outcome = Outcome::BoundedMinimum;
    }
    // `before` is the criterion at the caller's start, also where the bounds moved it.
    let before = if moved_start { criterion.value(start) } else { solver.before };
    Ok(FairingReport {
        outcome,
        active_bounds,
        before,
        after: cur.f,
        iterations,
        weights: cur.w.iter().copied().collect(),
        gradient_norm: cur.gy.amax(),
        hessian_positive_definite: positive_definite && !solver.degenerate,
        termination: reason,
        normalisation: None,
        corners: Vec::new(),
    })
}

/// The report's text of argmin's termination reason. The two a solve ends with almost always are borrowed
/// as static texts (the same as `TerminationReason::text`, which a test checks), so a solve allocates no
/// string for them.
fn reason_text(reason: Option<&TerminationReason>) -> Cow<'static, str> {
    match reason {
        Some(TerminationReason::SolverConverged) => "Solver converged".into(),
        Some(TerminationReason::MaxItersReached) => "Maximum number of iterations reached".into(),
        Some(r) => r.text().to_string().into(),
        None => "".into(),
    }
}

mod bounds;
mod extrapolate;
mod growth;
mod restart;
mod state;
#[cfg(test)]
mod tests;
