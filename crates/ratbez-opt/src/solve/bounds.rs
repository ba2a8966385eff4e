//! The solver's steps and tests within box bounds lo ≤ ω_j ≤ hi on the free weights ([`WeightBounds`]).
//!
//! In log-weights y = ln ω the box is ln lo ≤ y_j ≤ ln hi, and the sign of a bound's multiplier is the sign of
//! ∂F/∂y_j = ω_j ∂F/∂ω_j, the same as in weights. The derivation and its checks:
//! [`docs/derivations/bounds.md`](../../../../docs/derivations/bounds.md).

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DMatrix, DVector, DefaultAllocator, Dim, Dyn, OMatrix, OVector};

use crate::bounds::{Side, WeightBounds};
use crate::factor::Factor;
use crate::report::ActiveBound;
use crate::trust_step::trust_step;

type Vector<D> = OVector<f64, D>;
type Matrix<D> = OMatrix<f64, D, D>;

/// The largest t ≤ `t_max` with ω ⊙ e^{ts} inside the box.
pub(super) fn feasible_length<D: Dim>(w: &Vector<D>, s: &Vector<D>, b: WeightBounds, t_max: f64) -> f64
where
    DefaultAllocator: Allocator<D>,
{
    let mut t = t_max;
    for (wi, si) in w.iter().zip(s.iter()) {
        if *si > 0.0 {
            t = t.min((b.hi / wi).ln() / si);
        } else if *si < 0.0 {
            t = t.min((b.lo / wi).ln() / si);
        }
    }
    t.max(0.0)
}

/// ω ⊙ e^{s} with every weight a step takes to or past a bound set to that bound exactly, so that the next
/// iteration sees it there.
pub(super) fn apply<D: Dim>(w: &Vector<D>, s: &Vector<D>, b: WeightBounds) -> Vector<D>
where
    DefaultAllocator: Allocator<D>,
{
    w.zip_map(s, |wi, si| {
        let (to_lo, to_hi) = ((b.lo / wi).ln(), (b.hi / wi).ln());
        if si <= to_lo {
            b.lo
        } else if si >= to_hi {
            b.hi
        } else {
            b.clamp(wi * si.exp())
        }
    })
}

/// The quadratic model's decrease −(g·s + ½sᵀHs).
fn decrease<D: Dim>(g: &Vector<D>, h: &Matrix<D>, s: &Vector<D>) -> f64
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    -(g.dot(s) + 0.5 * s.dot(&(h * s)))
}

/// A feasible step of the bounded iteration at ω (gradient `gy`, Hessian `hy` in log-weights) within
/// `radius`, and the model's decrease along it (> 0 whenever the projected gradient is not 0):
/// 1. the trust-region step of the model with the weights on a bound held there, releasing one at a time
///    the held weight whose multiplier in the model, (g + Hs)_j, has the sign that moves it into the box
///    (an active-set solve of the model: the gradient's sign alone is not enough where the weights are
///    coupled, and a weight released on it is pushed out again by the step of the others);
/// 2. projected onto the box (ln lo − y ≤ s ≤ ln hi − y), or cut at the first bound it meets, whichever
///    decreases the model more;
/// 3. where neither does (no weight is free),  the Cauchy point of the projected gradient, shortened to stay in the box: a descent
///    direction of the model, so its decrease is positive for a short enough step.
pub(super) fn bounded_step<D: Dim + Copy>(
    w: &Vector<D>,
    gy: &Vector<D>,
    hy: &Matrix<D>,
    b: WeightBounds,
    radius: f64,
) -> (Vector<D>, f64)
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let (dim, n) = (gy.shape_generic().0, gy.len());
    let mut held: Vec<bool> = (0..n).map(|i| b.side(w[i]) != Side::Inside).collect();
    let mut step = Vector::<D>::zeros_generic(dim, Const::<1>);
    for _ in 0..=n {
        step = held_step(gy, hy, &held, radius);
        let model_gradient = gy + hy * &step;
        // The held weight whose multiplier most strongly says "move inward".
        // A weight with lo = hi is fixed, never released.
        let release = (0..n)
            .filter(|&i| held[i] && b.lo < b.hi)
            .map(|i| (i, if b.side(w[i]) == Side::Lower { -model_gradient[i] } else { model_gradient[i] }))
            .filter(|(_, pull)| *pull > 0.0)
            .max_by(|a, c| a.1.total_cmp(&c.1));
        match release {
            Some((i, _)) => held[i] = false,
            None => break,
        }
    }
    // The projected step and the step cut at the first bound it meets; the cut one decreases the model
    // whenever the step does (m(αs) ≤ α·m(s) for 0 < α ≤ 1, as g·s ≤ 0 at a trust-region step), the projected
    // one often decreases it more.
    let projected = step.zip_map(w, |si, wi| si.clamp((b.lo / wi).ln(), (b.hi / wi).ln()));
    let cut = &step * feasible_length(w, &step, b, 1.0);
    let (pred_projected, pred_cut) = (decrease(gy, hy, &projected), decrease(gy, hy, &cut));
    if pred_projected >= pred_cut && pred_projected > 0.0 && pred_projected.is_finite() {
        return (projected, pred_projected);
    }
    if pred_cut > 0.0 && pred_cut.is_finite() {
        return (cut, pred_cut);
    }
    let d = Vector::<D>::from_fn_generic(dim, Const::<1>, |i, _| -b.projected(w[i], gy[i]));
    let dd = d.norm_squared();
    if !(dd > 0.0 && dd.is_finite()) {
        // Every weight held (or a gradient that is not finite): no step.
        return (d.map(|_| 0.0), 0.0);
    }
    let curvature = d.dot(&(hy * &d));
    let mut t = radius / dd.sqrt();
    if curvature > 0.0 {
        t = t.min(dd / curvature);
    }
    let t = feasible_length(w, &d, b, t);
    let cauchy = d * t;
    let pred = decrease(gy, hy, &cauchy);
    (cauchy, pred)
}

/// The trust-region step of the model with the `held` weights fixed (0 in the step).
fn held_step<D: Dim + Copy>(gy: &Vector<D>, hy: &Matrix<D>, held: &[bool], radius: f64) -> Vector<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let free: Vec<usize> = (0..gy.len()).filter(|&i| !held[i]).collect();
    let mut step = Vector::<D>::zeros_generic(gy.shape_generic().0, Const::<1>);
    if !free.is_empty() {
        let g_free = DVector::from_fn(free.len(), |r, _| gy[free[r]]);
        let h_free = DMatrix::from_fn(free.len(), free.len(), |r, c| hy[(free[r], free[c])]);
        let s_free = reduced_trust_step(&g_free, &h_free, radius);
        for (r, &i) in free.iter().enumerate() {
            step[i] = s_free[r];
        }
    }
    step
}

/// The weights at a bound at `w` (gradient `gy` in log-weights), named by `indices` (their index among the
/// element's weights), with the multiplier ∂F/∂ω there (≥ 0 at a lower bound and ≤ 0 at an upper one at a KKT
/// point).
pub(super) fn active_bounds<D: Dim>(
    w: &Vector<D>,
    gy: &Vector<D>,
    b: WeightBounds,
    indices: impl Fn() -> Vec<usize>,
) -> Vec<ActiveBound>
where
    DefaultAllocator: Allocator<D>,
{
    let at: Vec<usize> = (0..w.len()).filter(|&j| b.side(w[j]) != Side::Inside).collect();
    if at.is_empty() {
        return Vec::new();
    }
    let indices = indices();
    at.into_iter()
        .map(|j| {
            let side = b.resting_side(w[j], gy[j]);
            let bound = if side == Side::Lower { b.lo } else { b.hi };
            ActiveBound { index: indices[j], side, bound, multiplier: gy[j] / w[j] }
        })
        .collect()
}

/// The trust-region step of the reduced model (outside the generic code, whose where-clauses would
/// otherwise steer nalgebra's type inference).
fn reduced_trust_step(g: &DVector<f64>, h: &DMatrix<f64>, radius: f64) -> DVector<f64> {
    let chol = Factor::<Dyn>::new(h);
    trust_step(g, h, chol.as_ref(), radius)
}

/// The reduced Hessian on the weights that no bound holds is positive definite (`true` when every weight
/// is held: the second-order condition then asks nothing).
pub(super) fn reduced_positive_definite<D: Dim>(w: &Vector<D>, gy: &Vector<D>, h: &Matrix<D>, b: WeightBounds) -> bool
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let free: Vec<usize> = (0..gy.len()).filter(|&i| !b.binding(w[i], gy[i])).collect();
    free.is_empty()
        || Factor::<Dyn>::new(&DMatrix::from_fn(free.len(), free.len(), |r, c| h[(free[r], free[c])])).is_some()
}

/// The Newton step on the weights no bound holds, for the convergence test's "already where Newton would
/// put it" branch: its largest component, or `None` where the reduced Hessian is not positive definite.
pub(super) fn reduced_newton_amax<D: Dim>(w: &Vector<D>, gy: &Vector<D>, hy: &Matrix<D>, b: WeightBounds) -> Option<f64>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let free: Vec<usize> = (0..gy.len()).filter(|&i| !b.binding(w[i], gy[i])).collect();
    if free.is_empty() {
        return Some(0.0);
    }
    let h = DMatrix::from_fn(free.len(), free.len(), |r, c| hy[(free[r], free[c])]);
    let g = DVector::from_fn(free.len(), |r, _| gy[free[r]]);
    Factor::<Dyn>::new(&h).map(|ch| ch.solve(&g).amax())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn a_step_past_a_bound_ends_on_it_exactly() {
        let b = WeightBounds { lo: 0.25, hi: 4.0 };
        let w = Vector2::new(0.5, 2.0);
        let s = Vector2::new(-3.0, 0.1);
        let out = apply(&w, &s, b);
        assert_eq!(out[0], 0.25);
        assert!((out[1] - 2.0 * 0.1f64.exp()).abs() < 1e-15);
        assert!((feasible_length(&w, &s, b, 10.0) - (0.5f64).ln() / -3.0).abs() < 1e-15);
    }

    /// At a lower bound with the gradient pushing out the weight is held and the step moves the other one
    /// only; the model decreases along it.
    #[test]
    fn a_held_weight_does_not_move() {
        let b = WeightBounds { lo: 0.5, hi: 2.0 };
        let w = Vector2::new(0.5, 1.0);
        let g = Vector2::new(1.0, -0.3);
        let h = Matrix2::new(2.0, 0.4, 0.4, 1.0);
        let (s, pred) = bounded_step(&w, &g, &h, b, 1.0);
        assert_eq!(s[0], 0.0);
        assert!((s[1] - 0.3).abs() < 1e-15, "{s}");
        assert!(pred > 0.0);
        assert!(reduced_positive_definite(&w, &g, &h, b));
    }

    /// When projecting the reduced step leaves no decrease (a coupled Hessian), the projected Cauchy step
    /// still descends.
    #[test]
    fn the_fallback_step_descends() {
        let b = WeightBounds { lo: 0.5, hi: 2.0 };
        // ω1 at the lower bound but its gradient points inward, so it is free; the Newton step of the coupled
        // model would take it further down, and projection cuts that part off.
        let w = Vector2::new(0.5, 1.0);
        let g = Vector2::new(-0.01, 1.0);
        let h = Matrix2::new(1.0, 0.99, 0.99, 1.0);
        let (s, pred) = bounded_step(&w, &g, &h, b, 1.0);
        assert!(pred > 0.0, "{s} {pred}");
        let out = apply(&w, &s, b);
        assert!(out.iter().all(|v| (0.5..=2.0).contains(v)));
    }
}
