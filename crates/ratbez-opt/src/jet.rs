//! Second-order forward-mode differentiation: [`Jet`] carries a value with its exact gradient and Hessian
//! with respect to N variables, and [`Real`] lets one generic evaluator run on plain `f64` (values) and on
//! jets (values, gradients and Hessians for Newton's method) — no finite differences anywhere.
//!
//! Product rule: (ab)_i = a_i b + a b_i, (ab)_ij = a_ij b + a b_ij + a_i b_j + a_j b_i. A unary function φ
//! composes as φ(a)_i = φ'(a) a_i, φ(a)_ij = φ'(a) a_ij + φ''(a) a_i a_j.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The scalar arithmetic the criteria need.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// A constant.
    fn cst(v: f64) -> Self;
    /// The plain value.
    fn value(&self) -> f64;
    /// √x.
    fn sqrt(self) -> Self;
}

impl Real for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn value(&self) -> f64 {
        *self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

/// A value with its gradient and symmetric Hessian in N variables. Only the upper triangle `h[i][j]`, j ≥ i,
/// is computed (halving the work); read entries with [`Jet::hess`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet<const N: usize> {
    /// The value.
    pub v: f64,
    /// The gradient.
    pub g: [f64; N],
    /// The Hessian's upper triangle (`h[i][j]`, j ≥ i).
    pub h: [[f64; N]; N],
}

impl<const N: usize> Jet<N> {
    /// Variable number `i` at value `v`.
    pub fn var(v: f64, i: usize) -> Self {
        let mut j = Self::cst(v);
        j.g[i] = 1.0;
        j
    }

    /// An affine function with value `v` and gradient `g`.
    pub fn affine(v: f64, g: [f64; N]) -> Self {
        Jet { v, g, h: [[0.0; N]; N] }
    }

    /// ∂²/∂x_i∂x_j (either order).
    pub fn hess(&self, i: usize, j: usize) -> f64 {
        if i <= j {
            self.h[i][j]
        } else {
            self.h[j][i]
        }
    }

    /// φ(self) given φ, φ', φ'' at self.v.
    #[inline]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        let mut r = Jet { v: f0, g: [0.0; N], h: [[0.0; N]; N] };
        for i in 0..N {
            r.g[i] = f1 * self.g[i];
            for j in i..N {
                r.h[i][j] = f1 * self.h[i][j] + f2 * self.g[i] * self.g[j];
            }
        }
        r
    }

    /// 1/x.
    pub fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }
}

impl<const N: usize> Real for Jet<N> {
    fn cst(v: f64) -> Self {
        Jet { v, g: [0.0; N], h: [[0.0; N]; N] }
    }
    fn value(&self) -> f64 {
        self.v
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s, -0.25 / (s * self.v))
    }
}

impl<const N: usize> Add for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for i in 0..N {
            self.g[i] += o.g[i];
            for j in i..N {
                self.h[i][j] += o.h[i][j];
            }
        }
        self
    }
}

impl<const N: usize> Sub for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for i in 0..N {
            self.g[i] -= o.g[i];
            for j in i..N {
                self.h[i][j] -= o.h[i][j];
            }
        }
        self
    }
}

impl<const N: usize> Neg for Jet<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self * -1.0
    }
}

impl<const N: usize> Mul for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut r = Jet { v: self.v * o.v, g: [0.0; N], h: [[0.0; N]; N] };
        for i in 0..N {
            r.g[i] = self.g[i] * o.v + self.v * o.g[i];
            for j in i..N {
                r.h[i][j] = self.h[i][j] * o.v + self.v * o.h[i][j] + self.g[i] * o.g[j] + self.g[j] * o.g[i];
            }
        }
        r
    }
}

impl<const N: usize> Div for Jet<N> {
    type Output = Self;
    #[inline]
    #[allow(clippy::suspicious_arithmetic_impl)] // a/b = a·(1/b): the chain rule through recip.
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

impl<const N: usize> Add<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.v += o;
        self
    }
}

impl<const N: usize> Sub<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: f64) -> Self {
        self.v -= o;
        self
    }
}

impl<const N: usize> Mul<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, o: f64) -> Self {
        self.v *= o;
        for i in 0..N {
            self.g[i] *= o;
            for j in i..N {
                self.h[i][j] *= o;
            }
        }
        self
    }
}

/// A 3-vector of scalars with the few operations the criteria use.
#[derive(Debug, Clone, Copy)]
pub struct V3<T>(pub [T; 3]);

impl<T: Real> V3<T> {
    /// (0, 0, 0).
    pub fn zero() -> Self {
        V3([T::cst(0.0); 3])
    }
    /// The sum.
    pub fn plus(self, o: Self) -> Self {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
    /// The difference.
    pub fn minus(self, o: Self) -> Self {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
    /// Times a scalar jet.
    pub fn scale(self, s: T) -> Self {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
    /// Times a number.
    pub fn scale_f(self, s: f64) -> Self {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
    /// The dot product.
    pub fn dot(self, o: Self) -> T {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// The squared length.
    pub fn norm2(self) -> T {
        self.dot(self)
    }
    /// The cross product.
    pub fn cross(self, o: Self) -> Self {
        let [a, b, c] = self.0;
        let [d, e, f] = o.0;
        V3([b * f - c * e, c * d - a * f, a * e - b * d])
    }
    /// s · p for a constant point p.
    pub fn from_point(p: [f64; 3], s: T) -> Self {
        V3([s * p[0], s * p[1], s * p[2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(x, y) = x² y / (1 + y) + √(x + y): gradient and Hessian against hand derivatives.
    #[test]
    fn jet_matches_hand_derivatives() {
        let f = |x: Jet<2>, y: Jet<2>| x * x * y / (y + 1.0) + (x + y).sqrt();
        let (x0, y0) = (0.7, 1.3);
        let r = f(Jet::var(x0, 0), Jet::var(y0, 1));
        let s = (x0 + y0).sqrt();
        let fx = 2.0 * x0 * y0 / (1.0 + y0) + 0.5 / s;
        let fy = x0 * x0 / ((1.0 + y0) * (1.0 + y0)) + 0.5 / s;
        let q = -0.25 / (s * s * s);
        let fxx = 2.0 * y0 / (1.0 + y0) + q;
        let fxy = 2.0 * x0 / ((1.0 + y0) * (1.0 + y0)) + q;
        let fyy = -2.0 * x0 * x0 / (1.0 + y0).powi(3) + q;
        assert!((r.v - (x0 * x0 * y0 / (1.0 + y0) + s)).abs() < 1e-15);
        assert!((r.g[0] - fx).abs() < 1e-14 && (r.g[1] - fy).abs() < 1e-14);
        assert!((r.hess(0, 0) - fxx).abs() < 1e-14 && (r.hess(1, 1) - fyy).abs() < 1e-14);
        assert!((r.hess(0, 1) - fxy).abs() < 1e-14 && (r.hess(1, 0) - fxy).abs() < 1e-14);
    }
}
