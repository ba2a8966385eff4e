//! [`BSplineCriterion`]: a criterion summed over the spans of a B-spline, as an exact function of all its
//! weights with a banded Hessian ([derivation](../../../../docs/derivations/bspline.md)).
//!
//! Every criterion is Σ_nodes c · density(X at the node), each node inside one span k, where
//! X^(d) = (A^(d) − Σ_{i=1}^{d} C(d,i) w^(i) X^(d−i)) / w with A^(d) = Σ_j N^(d)_{k−p+j}(u) ω_{k−p+j} P_{k−p+j}
//! and w^(d) = Σ_j N^(d)_{k−p+j}(u) ω_{k−p+j}, linear in the p + 1 weights of the span. On jets seeded
//! with those p + 1 weights the density gives its exact gradient and Hessian, which land in the rows and
//! columns k − p … k: the Hessian of the sum has half-bandwidth p.

use ratbez_core::bspline::{basis_derivatives_into, BSplineCurve};
use ratbez_core::gauss;
use ratbez_core::DVec3;

use super::band::BandMatrix;
use super::stiffness_kernel::{stiffness_node, NodeBuffers};
use crate::jet::{Jet, Real, V3};
use crate::with_dim;

/// Nodes summed by one task of the derivative evaluation.
const CHUNK: usize = 1024;

/// One chunk's sums over the weights lo … lo + g.len() − 1.
struct Part {
    lo: usize,
    f: f64,
    g: Vec<f64>,
    h: BandMatrix,
}

/// What is evaluated at each node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrand {
    /// α‖X''‖² + β‖X'''‖².
    Stiffness {
        /// α.
        alpha: f64,
        /// β.
        beta: f64,
    },
    /// κ²‖X'‖ = ‖X'×X''‖²/‖X'‖⁵ (so the quadrature sum is ∫ κ² ds).
    Bending,
}

/// Where the nodes are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Nodes {
    /// Gauss–Legendre on every span with `points` nodes: the integral criteria.
    Integral {
        /// Nodes per span.
        points: usize,
    },
    /// At the local parameters s0, s1 of every span (0 and 1: both sides of every knot), with the
    /// coefficients a0, a1: the stiffness criterion.
    Points {
        /// Local parameters in [0, 1].
        at: [f64; 2],
        /// Their coefficients.
        coef: [f64; 2],
    },
}

/// A criterion on a B-spline's weights (see the module documentation).
#[derive(Debug, Clone)]
pub struct BSplineCriterion {
    pub(super) degree: usize,
    pub(super) points: Vec<DVec3>,
    pub(super) integrand: Integrand,
    pub(super) nodes: Nodes,
    /// Per node: the index of its first weight (k − p) and its coefficient.
    first: Vec<usize>,
    coef: Vec<f64>,
    /// Per node: N^(d)_j for d = 0 … 3, j = 0 … p, row-major.
    table: Vec<f64>,
}

impl BSplineCriterion {
    /// The criterion on `curve`'s spans (its knots and points; the weights are the variables).
    pub fn new(curve: &BSplineCurve, integrand: Integrand, nodes: Nodes) -> Self {
        let p = curve.degree();
        let mut c = BSplineCriterion {
            degree: p,
            points: super::centred(curve.points()),
            integrand,
            nodes,
            first: Vec::new(),
            coef: Vec::new(),
            table: Vec::new(),
        };
        let mut scratch = Vec::new();
        let row = 4 * (p + 1);
        for (k, [a, b]) in curve.spans() {
            for (u, coef) in node_params(nodes, a, b) {
                c.first.push(k - p);
                c.coef.push(coef);
                let at = c.table.len();
                c.table.resize(at + row, 0.0);
                basis_derivatives_into(curve.knots(), k, u, p, &mut c.table[at..], &mut scratch);
            }
        }
        c
    }

    /// The same criterion with `points` nodes a span (integral criteria; point criteria are returned as
    /// they are).
    pub fn with_points(&self, curve: &BSplineCurve, points: usize) -> Self {
        match self.nodes {
            Nodes::Integral { .. } => Self::new(curve, self.integrand, Nodes::Integral { points }),
            Nodes::Points { .. } => self.clone(),
        }
    }

    /// The same criterion on the points translated by `by` (the same function of the weights, rounded
    /// otherwise).
    pub(super) fn translated(&self, by: DVec3) -> Self {
        let mut c = self.clone();
        c.points.iter_mut().for_each(|p| *p += by);
        c
    }

    /// The number of weights (poles).
    pub fn dim(&self) -> usize {
        self.points.len()
    }

    /// The highest derivative the density needs.
    fn top(&self) -> usize {
        match self.integrand {
            Integrand::Stiffness { beta, .. } if beta != 0.0 => 3,
            _ => 2,
        }
    }

    /// F at the weights ω (all of them).
    pub fn value(&self, w: &[f64]) -> f64 {
        let w1 = self.degree + 1;
        let mut f = 0.0;
        for (i, (&first, &c)) in self.first.iter().zip(&self.coef).enumerate() {
            let t = &self.table[i * 4 * w1..(i + 1) * 4 * w1];
            f += c * self.density(first, t, &w[first..first + w1]);
        }
        f
    }

    /// F, ∇F (all weights) and ∇²F (banded, half-bandwidth p) at ω, exact: the sums over the nodes,
    /// chunk by chunk on rayon's pool. Each chunk of a fixed number of nodes sums into its own band over the
    /// weights it touches, and the chunks are added in order, so the result does not depend on the number
    /// of threads.
    pub fn derivatives(&self, w: &[f64]) -> (f64, Vec<f64>, BandMatrix) {
        use rayon::prelude::*;
        let p = self.degree;
        let (mut f, mut g, mut h) = (0.0, vec![0.0; w.len()], BandMatrix::zeros(w.len(), p));
        let chunks = self.first.len().div_ceil(CHUNK);
        let parts: Vec<Part> = (0..chunks).into_par_iter().map(|k| self.chunk(w, k)).collect();
        for part in parts {
            f += part.f;
            for (a, v) in part.g.iter().enumerate() {
                g[part.lo + a] += v;
            }
            for a in 0..part.g.len() {
                for b in a.saturating_sub(p)..=a {
                    h.add(part.lo + a, part.lo + b, part.h.get(a, b));
                }
            }
        }
        (f, g, h)
    }

    /// Chunk k's sums over the weights it touches.
    fn chunk(&self, w: &[f64], k: usize) -> Part {
        let n1 = self.degree + 1;
        let range = k * CHUNK..((k + 1) * CHUNK).min(self.first.len());
        let lo = self.first[range.start];
        let hi = self.first[range.end - 1] + n1;
        let mut part = Part { lo, f: 0.0, g: vec![0.0; hi - lo], h: BandMatrix::zeros(hi - lo, self.degree) };
        let mut buf = NodeBuffers::default();
        for i in range {
            let (first, c) = (self.first[i], self.coef[i]);
            let t = &self.table[i * 4 * n1..(i + 1) * 4 * n1];
            let v = self.node_derivatives(first, t, &w[first..first + n1], &mut buf);
            part.f += c * v;
            let at = first - lo;
            for a in 0..n1 {
                part.g[at + a] += c * buf.grad[a];
                for b in a..n1 {
                    part.h.add(at + b, at + a, c * buf.hess[a * n1 + b]);
                }
            }
        }
        part
    }

    /// The density at one node with its gradient and upper Hessian in the span's p + 1 weights (into
    /// `buf`): the written-out derivatives for the stiffness, jets for the bending.
    fn node_derivatives(&self, first: usize, t: &[f64], w: &[f64], buf: &mut NodeBuffers) -> f64 {
        let n1 = w.len();
        match self.integrand {
            Integrand::Stiffness { alpha, beta } => {
                stiffness_node(t, &self.points[first..first + n1], w, [alpha, beta], self.top(), buf)
            }
            Integrand::Bending => with_dim!(n1, N => {
                let local: [Jet<N>; N] = std::array::from_fn(|j| Jet::var(w[j], j));
                let d = self.density(first, t, &local);
                buf.grad.clear();
                buf.grad.extend_from_slice(&d.g);
                buf.hess.clear();
                buf.hess.resize(N * N, 0.0);
                for a in 0..N {
                    buf.hess[a * N + a..(a + 1) * N].copy_from_slice(&d.h[a][a..]);
                }
                d.v
            }),
        }
    }

    /// F, ∇F and ∇²F by jets for every integrand (the reference the written-out derivatives are tested
    /// against).
    pub fn derivatives_by_jets(&self, w: &[f64]) -> (f64, Vec<f64>, BandMatrix) {
        let p = self.degree;
        let (mut f, mut g, mut h) = (0.0, vec![0.0; w.len()], BandMatrix::zeros(w.len(), p));
        with_dim!(p + 1, N => {
            for (i, (&first, &c)) in self.first.iter().zip(&self.coef).enumerate() {
                let t = &self.table[i * 4 * N..(i + 1) * 4 * N];
                let local: [Jet<N>; N] = std::array::from_fn(|j| Jet::var(w[first + j], j));
                let d = self.density(first, t, &local);
                f += c * d.v;
                for a in 0..N {
                    g[first + a] += c * d.g[a];
                    for b in a..N {
                        h.add(first + b, first + a, c * d.h[a][b]);
                    }
                }
            }
        });
        (f, g, h)
    }

    /// The density at a node of the span whose weights start at `first`, with basis table `t`.
    fn density<T: Real>(&self, first: usize, t: &[f64], w: &[T]) -> T {
        let w1 = self.degree + 1;
        let top = self.top();
        let mut a = [V3::<T>::zero(); 4];
        let mut wk = [T::cst(0.0); 4];
        for d in 0..=top {
            for j in 0..w1 {
                let n = t[d * w1 + j];
                if n != 0.0 {
                    let nw = w[j] * n;
                    wk[d] = wk[d] + nw;
                    a[d] = a[d].plus(V3::from_point(self.points[first + j].to_array(), nw));
                }
            }
        }
        let inv = T::cst(1.0) / wk[0];
        let x0 = a[0].scale(inv);
        let x1 = a[1].minus(x0.scale(wk[1])).scale(inv);
        let x2 = a[2].minus(x1.scale(wk[1] * 2.0)).minus(x0.scale(wk[2])).scale(inv);
        match self.integrand {
            Integrand::Stiffness { alpha, beta } => {
                let mut v = x2.norm2() * alpha;
                if top == 3 {
                    let x3 = a[3]
                        .minus(x2.scale(wk[1] * 3.0))
                        .minus(x1.scale(wk[2] * 3.0))
                        .minus(x0.scale(wk[3]))
                        .scale(inv);
                    v = v + x3.norm2() * beta;
                }
                v
            }
            Integrand::Bending => {
                let c = x1.cross(x2).norm2();
                let s2 = x1.norm2();
                c / (s2 * s2 * s2.sqrt())
            }
        }
    }
}

/// The nodes of span [a, b] with their coefficients.
fn node_params(nodes: Nodes, a: f64, b: f64) -> Vec<(f64, f64)> {
    match nodes {
        Nodes::Integral { points } => {
            let (x, wts) = gauss::rule(points);
            let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
            x.iter().zip(wts).map(|(xi, wi)| (c + h * xi, wi * h)).collect()
        }
        Nodes::Points { at, coef } => {
            at.iter().zip(coef).filter(|(_, c)| *c != 0.0).map(|(s, c)| (a + s * (b - a), c)).collect()
        }
    }
}
