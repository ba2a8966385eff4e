//! The trust-region subproblem of the solver: min g·p + ½pᵀHp subject to ‖p‖ ≤ Δ for the small dense
//! Hessians of one segment or patch (the derivation: [`docs/derivations/solve.md`](../../../docs/derivations/solve.md)).

use nalgebra::allocator::Allocator;
use nalgebra::{Cholesky, Const, DMatrix, DVector, DefaultAllocator, Dim, OMatrix, OVector, SymmetricEigen};

type Vector<D> = OVector<f64, D>;
type Matrix<D> = OMatrix<f64, D, D>;

/// Exact solution of min g·p + ½pᵀHp subject to ‖p‖ ≤ Δ (small dense H).
pub(crate) fn trust_step<D: Dim + Copy>(
    g: &Vector<D>,
    h: &Matrix<D>,
    chol: Option<&Cholesky<f64, D>>,
    delta: f64,
) -> Vector<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let (dim, n) = (g.shape_generic().0, g.len());
    if let Some(ch) = chol {
        let p = -ch.solve(g);
        if p.norm() <= delta {
            return p;
        }
    }
    // The boundary case (indefinite H, or a Newton step longer than Δ) is rare; it works on a dynamic copy
    // because nalgebra's eigen-decomposition is not generic over const dimensions.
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

/// Eigenvalues and eigenvectors of a symmetric matrix (outside the generic code, whose where-clauses would
/// otherwise steer nalgebra's type inference).
fn eigen(m: DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let e = SymmetricEigen::new(m);
    (e.eigenvalues, e.eigenvectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trust_step_on_the_boundary_for_indefinite_hessians() {
        let g = nalgebra::Vector2::new(1.0, 0.0);
        let h = nalgebra::Matrix2::from_diagonal(&nalgebra::Vector2::new(1.0, -2.0));
        let p = trust_step(&g, &h, Cholesky::new(h).as_ref(), 0.5);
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
        assert!(Cholesky::new(h).unwrap().solve(&g).norm() > delta);
        let p = trust_step(&g, &h, Cholesky::new(h).as_ref(), delta);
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
