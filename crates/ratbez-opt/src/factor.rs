//! The Cholesky factor H = LLᵀ of the solver's small symmetric matrices, written as plain loops over the
//! column-major storage. For a static dimension the loops have constant bounds and unroll; nalgebra's
//! generic `Cholesky::new`, built from column views, and its triangular solves cost several times as much
//! at these sizes.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector};

type Vector<D> = OVector<f64, D>;
type Matrix<D> = OMatrix<f64, D, D>;

/// The lower-triangular L of a symmetric positive definite matrix (its upper triangle is not read).
#[derive(Clone, Debug)]
pub(crate) struct Factor<D: Dim>
where
    DefaultAllocator: Allocator<D, D>,
{
    l: Matrix<D>,
}

impl<D: Dim + Copy> Factor<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// The factor of `m`, or `None` when `m` is not positive definite (a pivot ≤ 0 or not a number).
    pub(crate) fn new(m: &Matrix<D>) -> Option<Self> {
        Self::shifted(m, 0.0)
    }

    /// The factor of m + λI.
    pub(crate) fn shifted(m: &Matrix<D>, lambda: f64) -> Option<Self> {
        let n = m.nrows();
        let mut l = m.clone();
        let a = l.as_mut_slice();
        // Column by column (left-looking): column j from the columns k < j already done.
        for j in 0..n {
            let mut d = a[j * n + j] + lambda;
            for k in 0..j {
                d -= a[k * n + j] * a[k * n + j];
            }
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            let d = d.sqrt();
            a[j * n + j] = d;
            for i in j + 1..n {
                let mut s = a[j * n + i];
                for k in 0..j {
                    s -= a[k * n + i] * a[k * n + j];
                }
                a[j * n + i] = s / d;
            }
        }
        Some(Factor { l })
    }

    /// x with LLᵀx = b.
    pub(crate) fn solve(&self, b: &Vector<D>) -> Vector<D> {
        let n = b.len();
        let l = self.l.as_slice();
        let mut x = b.clone();
        let v = x.as_mut_slice();
        for i in 0..n {
            let mut s = v[i];
            for k in 0..i {
                s -= l[k * n + i] * v[k];
            }
            v[i] = s / l[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = v[i];
            for k in i + 1..n {
                s -= l[i * n + k] * v[k];
            }
            v[i] = s / l[i * n + i];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Cholesky, DMatrix, DVector, Matrix4, Vector4};

    #[test]
    fn agrees_with_nalgebra_on_a_static_and_a_dynamic_matrix() {
        let a = Matrix4::new(4.0, 1.0, 0.5, 0.2, 1.0, 3.0, 0.3, 0.1, 0.5, 0.3, 2.0, 0.4, 0.2, 0.1, 0.4, 1.5);
        let b = Vector4::new(1.0, -2.0, 0.5, 3.0);
        let x = Factor::new(&a).unwrap().solve(&b);
        assert!((a * x - b).amax() < 1e-14, "{x}");
        let reference = Cholesky::new(a).unwrap().solve(&b);
        assert!((x - reference).amax() < 1e-14);
        let d = DMatrix::from_fn(7, 7, |i, j| if i == j { 8.0 } else { 1.0 / (1.0 + (i + j) as f64) });
        let e = DVector::from_fn(7, |i, _| i as f64 - 3.0);
        let y = Factor::shifted(&d, 0.5).unwrap().solve(&e);
        let shifted = &d + DMatrix::identity(7, 7) * 0.5;
        assert!((shifted * y - e).amax() < 1e-13);
    }

    #[test]
    fn refuses_indefinite_and_not_a_number() {
        let a = Matrix4::from_diagonal(&Vector4::new(1.0, 2.0, -1e-9, 3.0));
        assert!(Factor::new(&a).is_none());
        assert!(Factor::shifted(&a, 1e-8).is_some());
        let mut nan = Matrix4::identity();
        nan[(2, 1)] = f64::NAN;
        nan[(1, 2)] = f64::NAN;
        assert!(Factor::new(&nan).is_none());
    }
}
