//! The [`Objective`] trait: a fairing criterion as a function of the free weights with exact derivatives.

use nalgebra::{DMatrix, DVector};

/// A criterion F(x) of the free weights x (the weights themselves, not their logarithms; the solver works in
/// log-weights on top of this).
pub trait Objective {
    /// Number of free weights.
    fn dim(&self) -> usize;
    /// The free weights at the start (the document's weights in the criterion's normal form).
    fn start(&self) -> Vec<f64>;
    /// [`Objective::start`] written into `out` (length [`Objective::dim`]), for callers that keep it on the
    /// stack.
    fn start_into(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.start());
    }
    /// F(x); +∞ where x gives a non-positive weight (an eliminated weight can become one).
    fn value(&self, x: &[f64]) -> f64;
    /// F(x), ∇F(x), ∇²F(x), exact.
    fn derivatives(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>);
    /// F(x), writing ∇F into `g` and ∇²F (row-major, dim × dim) into `h`, every entry of both overwritten
    /// (the solver's allocation-free path).
    fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        let (f, dg, dh) = self.derivatives(x);
        let n = dg.len();
        g.copy_from_slice(dg.as_slice());
        for i in 0..n {
            for j in 0..n {
                h[i * n + j] = dh[(i, j)];
            }
        }
        f
    }
    /// All weights of the segment (in normal form) for free weights x.
    fn weights(&self, x: &[f64]) -> Vec<f64>;
    /// Smallest over largest of all the weights at x (the solver's degeneracy test).
    fn weight_ratio(&self, x: &[f64]) -> f64 {
        range_ratio((f64::INFINITY, 0.0), &self.weights(x))
    }
    /// For each free weight, its index among [`Objective::weights`] (how a report names a weight on a bound).
    fn free_weight_indices(&self) -> Vec<usize> {
        (0..self.dim()).collect()
    }
}

/// Smallest over largest of `values` and the (smallest, largest) pair `range`; NaN values are passed over as
/// `f64::min` and `f64::max` pass them over. Written with comparisons (the solver asks for it at every
/// evaluation, and the NaN-aware `min`/`max` cost several times as much).
pub(crate) fn range_ratio(range: (f64, f64), values: &[f64]) -> f64 {
    let (mut lo, mut hi) = range;
    for &v in values {
        if v < lo {
            lo = v;
        }
        if v > hi {
            hi = v;
        }
    }
    lo / hi
}

/// Most free weights the exact-derivative evaluator handles (jets are monomorphised per count).
pub const MAX_FREE: usize = 16;

/// Run `$body` with a const `N` equal to the runtime `$n` (1 ≤ n ≤ MAX_FREE).
#[macro_export]
#[doc(hidden)]
macro_rules! with_dim {
    ($n:expr, $N:ident => $body:expr) => {
        match $n {
            1 => {
                const $N: usize = 1;
                $body
            }
            2 => {
                const $N: usize = 2;
                $body
            }
            3 => {
                const $N: usize = 3;
                $body
            }
            4 => {
                const $N: usize = 4;
                $body
            }
            5 => {
                const $N: usize = 5;
                $body
            }
            6 => {
                const $N: usize = 6;
                $body
            }
            7 => {
                const $N: usize = 7;
                $body
            }
            8 => {
                const $N: usize = 8;
                $body
            }
            9 => {
                const $N: usize = 9;
                $body
            }
            10 => {
                const $N: usize = 10;
                $body
            }
            11 => {
                const $N: usize = 11;
                $body
            }
            12 => {
                const $N: usize = 12;
                $body
            }
            13 => {
                const $N: usize = 13;
                $body
            }
            14 => {
                const $N: usize = 14;
                $body
            }
            15 => {
                const $N: usize = 15;
                $body
            }
            16 => {
                const $N: usize = 16;
                $body
            }
            n => panic!("with_dim: {n} free variables (constructors reject more than MAX_FREE)"),
        }
    };
}

/// A reference to a criterion is the criterion (so `&dyn Objective` and borrowed criteria need no wrapper).
impl<C: Objective + ?Sized> Objective for &C {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn start(&self) -> Vec<f64> {
        (**self).start()
    }
    fn start_into(&self, out: &mut [f64]) {
        (**self).start_into(out)
    }
    fn value(&self, x: &[f64]) -> f64 {
        (**self).value(x)
    }
    fn derivatives(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
        (**self).derivatives(x)
    }
    fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        (**self).derivatives_into(x, g, h)
    }
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        (**self).weights(x)
    }
    fn weight_ratio(&self, x: &[f64]) -> f64 {
        (**self).weight_ratio(x)
    }
    fn free_weight_indices(&self) -> Vec<usize> {
        (**self).free_weight_indices()
    }
}

#[cfg(test)]
mod tests {
    /// The comparisons give what the NaN-aware fold they replace gave, NaN and infinite weights included.
    #[test]
    fn range_ratio_is_the_min_max_fold() {
        let fold = |r: (f64, f64), v: &[f64]| {
            let (lo, hi) = v.iter().fold(r, |(l, h), v| (l.min(*v), h.max(*v)));
            lo / hi
        };
        let cases: [&[f64]; 6] =
            [&[2.0, 0.5, 4.0], &[1.0], &[], &[f64::NAN, 3.0, 1.5], &[0.0, 1.0], &[f64::INFINITY, 2.0]];
        for v in cases {
            for r in [(f64::INFINITY, 0.0), (0.8, 1.2)] {
                let (a, b) = (super::range_ratio(r, v), fold(r, v));
                assert!(a == b || (a.is_nan() && b.is_nan()), "{v:?} {r:?}: {a} vs {b}");
            }
        }
    }
}
