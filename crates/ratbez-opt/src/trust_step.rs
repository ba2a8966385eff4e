//! The trust-region subproblem of the solver: min g·p + ½pᵀHp subject to ‖p‖ ≤ Δ for the small dense
//! Hessians of one segment or patch (the derivation: [`docs/derivations/solve.md`](../../../docs/derivations/solve.md)).

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DMatrix, DVector, DefaultAllocator, Dim, OMatrix, OVector, SymmetricEigen};

use crate::factor::Factor;

type Vector<D> = OVector<f64, D>;
type Matrix<D> = OMatrix<f64, D, D>;

/// Exact solution of min g·p + ½pᵀHp subject to ‖p‖ ≤ Δ (small dense H).
pub(crate) fn trust_step<D: Dim + Copy>(g: &Vector<D>, h: &Matrix<D>, chol: Option<&Factor<D>>, delta: f64) -> Vector<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if let Some(ch) = chol {
        let p = -ch.solve(g);
        if p.norm() <= delta {
            return p;
        }
    }
    boundary_step(g, h, chol, delta).unwrap_or_else(|| eigen_step(g, h, delta))
}

/// The boundary step on the eigen-decomposition H = QΛQᵀ, the hard case included: the secular equation in
/// closed form per eigen-component. It works on a dynamic copy because nalgebra's eigen-decomposition is not
/// generic over const dimensions.
fn eigen_step<D: Dim + Copy>(g: &Vector<D>, h: &Matrix<D>, delta: f64) -> Vector<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let (dim, n) = (g.shape_generic().0, g.len());
    let (lam, q) = eigen(DMatrix::from_fn(n, n, |i, j| h[(i, j)]));
    let (lam, q) = (&lam, &q);
    let gq = q.transpose() * DVector::from_fn(n, |i, _| g[i]);
    let column = |i: usize| Vector::<D>::from_fn_generic(dim, Const::<1>, |r, _| q[(r, i)]);
    let lmin = lam.min();
    let step_norm =
        |l: f64| -> f64 { gq.iter().zip(lam.iter()).map(|(gi, li)| (gi / (li + l)).powi(2)).sum::<f64>().sqrt() };
    let lo0 = (-lmin).max(0.0);
    let scale = h.amax().max(g.norm() / delta).max(1e-300);
    let mut lo = lo0 + 1e-14 * scale;
    // Hard case: no λ > −λ_min reaches the boundary; move along the lowest eigenvector.
    if step_norm(lo) < delta {
        let mut p = Vector::<D>::zeros_generic(dim, Const::<1>);
        for i in 0..n {
            if (lam[i] - lmin).abs() > 1e-12 * scale {
                p -= column(i) * (gq[i] / (lam[i] + lo));
            }
        }
        let tau = (delta * delta - p.norm_squared()).max(0.0).sqrt();
        p += column(lam.imin()) * tau;
        return p;
    }
    let mut hi = lo0 + g.norm() / delta + scale;
    while step_norm(hi) > delta {
        hi *= 2.0;
    }
    // Newton's method on the secular equation 1/‖p(λ)‖ = 1/Δ (Moré–Sorensen): the left side is concave in λ,
    // so from a λ with ‖p(λ)‖ > Δ the iterates increase monotonically to the root; a step that leaves the
    // bracket [lo, hi] is replaced by bisection. A handful of iterations reach machine precision.
    let mut lambda = lo;
    for _ in 0..100 {
        let norm = step_norm(lambda);
        if norm > delta {
            lo = lambda;
        } else {
            hi = lambda;
        }
        if (norm - delta).abs() <= 1e-14 * delta || hi - lo <= 1e-15 * hi {
            break;
        }
        let d3: f64 = gq.iter().zip(lam.iter()).map(|(gi, li)| gi * gi / (li + lambda).powi(3)).sum();
        let phi = 1.0 / norm - 1.0 / delta;
        let dphi = d3 / (norm * norm * norm);
        let next = lambda - phi / dphi;
        lambda = if next > lo && next < hi && next.is_finite() { next } else { 0.5 * (lo + hi) };
    }
    let hi = if step_norm(lambda) <= delta * (1.0 + 1e-12) { lambda } else { hi };
    let mut p = Vector::<D>::zeros_generic(dim, Const::<1>);
    for i in 0..n {
        p -= column(i) * (gq[i] / (lam[i] + hi));
    }
    p
}

/// The step on the boundary ‖p‖ = Δ, by Moré–Sorensen's iteration on Cholesky factors (Nocedal & Wright,
/// Algorithm 4.3): p(λ) = −(H + λI)⁻¹g, and Newton's method on the secular equation
/// φ(λ) = 1/‖p(λ)‖ − 1/Δ = 0, whose step is λ ← λ + (‖p‖/‖q‖)² (‖p‖ − Δ)/Δ with ‖q‖² = pᵀ(H + λI)⁻¹p
/// (φ'(λ) = ‖q‖²/‖p‖³). φ is concave and increasing for λ > −λ_min, so from the left of the root (‖p‖ > Δ)
/// the iterates increase monotonically to it; from the right a step may fall below −λ_min, where no factor
/// exists, and is replaced by bisection of the bracket the signs of φ keep. It starts from λ = 0 when H is
/// positive definite (`chol`, its Newton step being longer than Δ), else from Gershgorin's bound on −λ_min.
/// The same step as the eigen-decomposition's, for a few 6 × 6 factorisations instead of an iterative
/// eigen-solver on a heap copy (a visible part of `ratbez fair` from unit weights, where the Hessian in
/// log-weights is mostly indefinite). `None` — the caller then uses the eigen path — when it has
/// not settled in 60 iterations or the bracket closes with ‖p‖ < Δ (the hard case, g ⟂ the lowest
/// eigenvector, which needs that eigenvector).
fn boundary_step<D: Dim + Copy>(g: &Vector<D>, h: &Matrix<D>, chol: Option<&Factor<D>>, delta: f64) -> Option<Vector<D>>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let n = g.len();
    let factor = |l: f64| Factor::shifted(h, l);
    let scale = h.amax().max(g.norm() / delta).max(1e-300);
    // λ ≤ lo: left of the root (or no factor); λ ≥ hi: right of it.
    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
    let (mut lambda, mut ch) = match chol {
        Some(c) => (0.0, c.clone()),
        None => {
            let gershgorin = (0..n)
                .map(|i| (0..n).filter(|&j| j != i).map(|j| h[(i, j)].abs()).sum::<f64>() - h[(i, i)])
                .fold(0.0f64, f64::max);
            let l = gershgorin + 1e-12 * scale;
            (l, factor(l)?)
        }
    };
    for _ in 0..60 {
        let p = -ch.solve(g);
        let norm = p.norm();
        if (norm - delta).abs() <= 1e-12 * delta {
            return Some(p);
        }
        if norm > delta {
            lo = lambda;
        } else {
            hi = lambda;
        }
        if hi - lo <= 1e-14 * scale {
            return None;
        }
        let q2 = p.dot(&ch.solve(&p));
        let mut next = lambda + norm * norm / q2 * (norm - delta) / delta;
        let mut factored = None;
        // Bounded: with a finite H a shift above ‖H‖ factors, and the doublings reach it in a few tries.
        for _ in 0..200 {
            if !(next > lo && next < hi) {
                next = if hi.is_finite() { 0.5 * (lo + hi) } else { 2.0 * lo.max(scale) };
            }
            match factor(next) {
                Some(c) => {
                    factored = Some(c);
                    break;
                }
                // Below −λ_min: the root is to the right of it.
                None => {
                    lo = next;
                    if hi - lo <= 1e-14 * scale {
                        return None;
                    }
                    next = f64::NAN;
                }
            }
        }
        ch = factored?;
        lambda = next;
    }
    None
}

/// Eigenvalues and eigenvectors of a symmetric matrix (outside the generic code, whose where-clauses would
/// otherwise steer nalgebra's type inference).
fn eigen(m: DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let e = SymmetricEigen::new(m);
    (e.eigenvalues, e.eigenvectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// For positive definite Hessians whose Newton step is too long and for indefinite ones, the Cholesky
    /// iteration gives the step the eigen-decomposition gives.
    #[test]
    fn the_cholesky_boundary_step_is_the_eigen_one() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for case in 0..200 {
            let a = nalgebra::Matrix5::from_fn(|_, _| rnd());
            // Positive definite (condition numbers up to ~10⁴) for even cases, indefinite for odd ones.
            let shift = if case % 2 == 0 { 1e-4 + 0.01 * (case % 7) as f64 } else { -0.3 * (case % 5 + 1) as f64 };
            let h = a * a.transpose() + nalgebra::Matrix5::identity() * shift;
            let g = nalgebra::Vector5::from_fn(|_, _| rnd());
            let newton = Factor::new(&h).map_or(1.0, |c| c.solve(&g).norm());
            let delta = newton * (0.05 + 0.9 * (rnd() + 0.5));
            let by_cholesky = boundary_step(&g, &h, Factor::new(&h).as_ref(), delta).expect("settles");
            let by_eigen = eigen_step(&g, &h, delta);
            assert!((by_cholesky.norm() - delta).abs() <= 1e-12 * delta, "case {case}");
            assert!((by_cholesky - by_eigen).norm() <= 1e-9 * delta, "case {case}: {by_cholesky} vs {by_eigen}");
        }
    }

    /// A gradient or Hessian that is not finite ends the iteration (no step from it, no hang).
    #[test]
    fn the_boundary_iteration_ends_on_values_that_are_not_finite() {
        let h = nalgebra::Matrix2::new(2.0, 0.5, 0.5, -1.0);
        let g = nalgebra::Vector2::new(f64::NAN, 1.0);
        assert!(boundary_step(&g, &h, None, 0.5).is_none_or(|p| !p.iter().all(|v| v.is_finite())));
        let h = nalgebra::Matrix2::new(f64::INFINITY, 0.0, 0.0, 1.0);
        let g = nalgebra::Vector2::new(1.0, 1.0);
        assert!(boundary_step(&g, &h, None, 0.5).is_none_or(|p| !p.iter().all(|v| v.is_finite())));
    }

    #[test]
    fn trust_step_on_the_boundary_for_indefinite_hessians() {
        let g = nalgebra::Vector2::new(1.0, 0.0);
        let h = nalgebra::Matrix2::from_diagonal(&nalgebra::Vector2::new(1.0, -2.0));
        let p = trust_step(&g, &h, Factor::new(&h).as_ref(), 0.5);
        assert!((p.norm() - 0.5).abs() < 1e-9, "{p}");
        let m = |p: &nalgebra::Vector2<f64>| g.dot(p) + 0.5 * p.dot(&(h * p));
        // Better than the Cauchy point.
        let c = -&g * (0.5 / g.norm());
        assert!(m(&p) <= m(&c) + 1e-12);
    }

    /// A positive definite H whose Newton step is longer than Δ: the step is the constrained minimiser of the
    /// model, checked against a brute-force scan of the boundary circle (the model's minimum over the
    /// ball lies on it).
    #[test]
    fn trust_step_is_the_model_minimiser_on_the_boundary() {
        let g = nalgebra::Vector2::new(3.0, -1.0);
        let h = nalgebra::Matrix2::new(2.0, 0.5, 0.5, 0.4);
        let delta = 0.7;
        assert!(Factor::new(&h).unwrap().solve(&g).norm() > delta);
        let p = trust_step(&g, &h, Factor::new(&h).as_ref(), delta);
        assert!((p.norm() - delta).abs() <= 1e-12 * delta, "{p}");
        let m = |p: &nalgebra::Vector2<f64>| g.dot(p) + 0.5 * p.dot(&(h * p));
        let best = (0..200_000)
            .map(|k| {
                let t = k as f64 / 200_000.0 * std::f64::consts::TAU;
                m(&nalgebra::Vector2::new(t.cos(), t.sin()).scale(delta))
            })
            .fold(f64::INFINITY, f64::min);
        assert!(m(&p) <= best + 1e-10 && m(&p) >= best - 1e-8, "{} vs scan {best}", m(&p));
    }
}
