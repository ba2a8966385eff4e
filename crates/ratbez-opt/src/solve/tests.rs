//! The solver on small functions with known minima and saddles.

use super::*;
use crate::objective::MAX_FREE;
use nalgebra::{DMatrix, DVector};

/// A convex quadratic in weights with a known minimum, and a function with a saddle.
struct Quad {
    target: Vec<f64>,
    saddle: bool,
}

impl Objective for Quad {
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
    assert_eq!(s.termination, "Maximum number of iterations reached", "{s:?}");
}

/// (ln x − ln 3)², exactly quadratic in log-weights (every step's model is exact, so steps after the first
/// are optimistic), with an eliminated weight 2 − x that is negative at the unconstrained minimum x = 3:
/// there `value` is +∞ while the derivatives are finite.
struct EliminatedGoesNegative;

impl Objective for EliminatedGoesNegative {
    fn dim(&self) -> usize {
        1
    }
    fn start(&self) -> Vec<f64> {
        vec![1.0]
    }
    fn value(&self, x: &[f64]) -> f64 {
        if self.weights(x).iter().any(|w| w.is_nan() || *w <= 0.0) {
            return f64::INFINITY;
        }
        self.derivatives(x).0
    }
    fn derivatives(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
        let (r, x) = (x[0].ln() - 3f64.ln(), x[0]);
        (r * r, DVector::from_element(1, 2.0 * r / x), DMatrix::from_element(1, 1, (2.0 - 2.0 * r) / (x * x)))
    }
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        vec![x[0], 2.0 - x[0]]
    }
}

#[test]
fn a_step_to_a_non_positive_eliminated_weight_is_never_taken() {
    let c = EliminatedGoesNegative;
    let s = minimise(&c, &SolveOptions::default()).unwrap();
    assert!(s.weights[0] > 0.0 && s.weights[0] < 2.0, "{s:?}");
    assert!(c.value(&s.weights).is_finite(), "{s:?}");
    assert!(s.after.is_finite() && s.before == c.value(&[1.0]), "{s:?}");
}

/// The browser runs every solve on heap vectors through `&dyn Objective`; natively up to MAX_FREE weights
/// the solver has fixed-size vectors. Both must take the same steps: same iterations, same weights to
/// rounding, on a real criterion (the stiffness of a quintic, four free weights).
#[test]
fn the_heap_vector_solver_takes_the_fixed_size_solvers_steps() {
    use crate::curve::SegmentCriterion;
    use crate::params::{EndFactors, Stiffness};
    use glam::DVec3;
    use ratbez_core::curve::RationalBezier;
    use ratbez_core::ElementPath;
    let p = [(0.0, 0.0), (0.4, 0.24), (0.55, 0.55), (0.95, 0.45), (1.1, 0.24), (1.5, 0.0)];
    let points = p.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect();
    let seg = RationalBezier::polynomial(points).unwrap();
    let ab = Stiffness { alpha: 1.0, beta: 1.0 };
    let c = SegmentCriterion::stiffness_at_ends(&seg, ab, EndFactors::EQUAL, &[], &ElementPath::element("q")).unwrap();
    assert_eq!(c.dim(), 4);
    let opts = SolveOptions::default();
    let fixed = minimise_in(&c, &c.start(), &opts, Const::<4>).unwrap();
    let heap = minimise_in(&c as &dyn Objective, &c.start(), &opts, Dyn(4)).unwrap();
    assert!(fixed.converged() && fixed.local_minimum(), "{fixed:?}");
    assert_eq!((heap.iterations, heap.outcome), (fixed.iterations, fixed.outcome));
    for (a, b) in heap.weights.iter().zip(&fixed.weights) {
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{:?} vs {:?}", heap.weights, fixed.weights);
    }
}

/// The borrowed reason texts are argmin's own, and the others pass through.
#[test]
fn reason_texts_are_argmins() {
    for r in [TerminationReason::SolverConverged, TerminationReason::MaxItersReached, TerminationReason::Timeout] {
        assert_eq!(reason_text(Some(&r)), r.text());
    }
    let exit = TerminationReason::SolverExit("trust region collapsed".into());
    assert_eq!(reason_text(Some(&exit)), "trust region collapsed");
    assert_eq!(reason_text(None), "");
}
