//! Shared helpers of the exchange tests: a deterministic generator and random B-splines.
#![allow(dead_code)]

pub mod occt;

use glam::{DVec3, DVec4};
use ratbez_exchange::nurbs::{NurbsCurve, NurbsSurface};

#[allow(unused_imports)]
pub use ratbez_core::testing::Rng;

/// Random B-splines.
pub trait RandomBspline {
    /// Non-decreasing knots for `n` poles of degree `p`: clamped or not, interior knots of multiplicity up
    /// to p.
    fn knots(&mut self, n: usize, p: usize, clamped: bool) -> Vec<f64>;
    fn curve(&mut self, n: usize, p: usize, clamped: bool) -> NurbsCurve;
}

impl RandomBspline for Rng {
    fn knots(&mut self, n: usize, p: usize, clamped: bool) -> Vec<f64> {
        let mut k = Vec::new();
        let mut u = self.range(-1.0, 1.0);
        if clamped {
            k.extend(std::iter::repeat_n(u, p + 1));
        } else {
            k.push(u);
        }
        while k.len() < n + p + 1 - if clamped { p + 1 } else { 0 } {
            u += self.range(0.1, 1.0);
            let m = 1 + (self.next_f64() * p as f64) as usize;
            let room = n + p + 1 - if clamped { p + 1 } else { 0 } - k.len();
            k.extend(std::iter::repeat_n(u, m.min(room)));
        }
        if clamped {
            u += self.range(0.1, 1.0);
            k.extend(std::iter::repeat_n(u, p + 1));
        }
        k
    }
    fn curve(&mut self, n: usize, p: usize, clamped: bool) -> NurbsCurve {
        NurbsCurve {
            degree: p,
            knots: self.knots(n, p, clamped),
            poles: (0..n).map(|_| self.point()).collect(),
            weights: (0..n).map(|_| self.range(0.3, 3.0)).collect(),
        }
    }
}

/// The B-spline basis N_{i,p}(u) by the Cox–de Boor recursion (independent of the code under test),
/// right-continuous, with the last span closed.
pub fn basis(knots: &[f64], p: usize, i: usize, u: f64) -> f64 {
    if p == 0 {
        let (a, b) = (knots[i], knots[i + 1]);
        let last = knots.iter().rposition(|&k| k < *knots.last().unwrap()).map(|j| j + 1) == Some(i + 1);
        return if (a <= u && u < b) || (last && u == b && a < b) { 1.0 } else { 0.0 };
    }
    let mut s = 0.0;
    let d1 = knots[i + p] - knots[i];
    if d1 > 0.0 {
        s += (u - knots[i]) / d1 * basis(knots, p - 1, i, u);
    }
    let d2 = knots[i + p + 1] - knots[i + 1];
    if d2 > 0.0 {
        s += (knots[i + p + 1] - u) / d2 * basis(knots, p - 1, i + 1, u);
    }
    s
}

/// The curve at u by Σ N_i w_i P_i / Σ N_i w_i.
pub fn eval_curve(c: &NurbsCurve, u: f64) -> DVec3 {
    let h: DVec4 = (0..c.poles.len())
        .map(|i| (c.poles[i] * c.weights[i]).extend(c.weights[i]) * basis(&c.knots, c.degree, i, u))
        .sum();
    h.truncate() / h.w
}

/// The surface at (u, v) by the tensor basis.
pub fn eval_surface(s: &NurbsSurface, u: f64, v: f64) -> DVec3 {
    let mut h = DVec4::ZERO;
    for i in 0..s.poles.len() {
        let bu = basis(&s.knots_u, s.degree[0], i, u);
        for j in 0..s.poles[0].len() {
            let w = s.weights[i][j];
            h += (s.poles[i][j] * w).extend(w) * bu * basis(&s.knots_v, s.degree[1], j, v);
        }
    }
    h.truncate() / h.w
}
