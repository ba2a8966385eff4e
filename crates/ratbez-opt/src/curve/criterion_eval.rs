//! Evaluation of a [`SegmentCriterion`]: weights from the free ones, the constant gradient tables of every
//! node, the density by the recurrence (3.2) on numbers, on scalar jets, or on the vector jets of the fast
//! path, and the [`Objective`] implementation (see `segment_criterion` for the mathematics).

use glam::DVec3;
use nalgebra::{DMatrix, DVector};
use ratbez_core::ElementPath;

use super::segment_criterion::{Density, Node, SegmentCriterion};
use super::vector_jet::{stiffness_at_node, NodeData};
use crate::error::{OptError, Result};
use crate::jet::{Jet, Real, V3};
use crate::objective::Objective;
use crate::with_dim;

/// Where the derivative kernels accumulate: value, gradient, row-major Hessian.
struct Acc<'a> {
    f: &'a mut f64,
    g: &'a mut [f64],
    h: &'a mut [f64],
}

/// ∂ω_i/∂x_j from the table of [`SegmentCriterion::weight_jacobian`], or without one (no elimination) 1 where
/// x_j is ω_i itself and 0 elsewhere.
fn jacobian_entry(table: &[f64], free: &[usize], i: usize, j: usize) -> f64 {
    if table.is_empty() {
        if free[j] == i {
            1.0
        } else {
            0.0
        }
    } else {
        table[i * free.len() + j]
    }
}

impl SegmentCriterion {
    /// ∂ω_i/∂x_j for every weight i and free variable j, row-major (the weights are affine in the free
    /// variables); empty without an elimination, where it is 0/1 ([`jacobian_entry`]) and a table would be
    /// an allocation for nothing.
    pub(super) fn weight_jacobian(&self) -> Vec<f64> {
        if self.elim.is_none() {
            return Vec::new();
        }
        let n = self.base.len();
        let m = self.free.len();
        let mut a = vec![0.0; n * m];
        for (j, &i) in self.free.iter().enumerate() {
            a[i * m + j] = 1.0;
        }
        if let Some(e) = &self.elim {
            // ω_ia = (r_a B_ib(b) − r_b B_ib(a))/det with r = 1 − Σ_{others} ω B: ∂r_a/∂x_j = −B_free(j)(a).
            for (j, &i) in self.free.iter().enumerate() {
                let (da, db) = (-e.ba[i], -e.bb[i]);
                a[e.ia * m + j] = (da * e.bb[e.ib] - db * e.ba[e.ib]) / e.det;
                a[e.ib * m + j] = (db * e.ba[e.ia] - da * e.bb[e.ia]) / e.det;
            }
        }
        a
    }

    /// ∂ω_i/∂x_j.
    pub(super) fn jac(&self, i: usize, j: usize) -> f64 {
        jacobian_entry(&self.jac, &self.free, i, j)
    }

    /// Precompute the constant derivatives of P_k and w_k at every node.
    pub(super) fn link(&mut self) {
        let m = self.free.len();
        let a = |i: usize, j: usize| jacobian_entry(&self.jac, &self.free, i, j);
        let points = &self.points;
        for node in &mut self.nodes {
            for k in 0..4 {
                // Buffers are reused: after the first call this allocates nothing (the editor's path).
                node.dp[k].clear();
                node.dp[k].resize(m, [0.0; 3]);
                node.dw[k].clear();
                node.dw[k].resize(m, 0.0);
                for (i, &c) in node.table[k].iter().enumerate() {
                    if c == 0.0 {
                        continue;
                    }
                    for j in 0..m {
                        let d = c * a(i, j);
                        node.dw[k][j] += d;
                        for q in 0..3 {
                            node.dp[k][j][q] += d * points[i][q];
                        }
                    }
                }
            }
            // Constant up to rounding: exactly for a table that touches only fixed weights, and for the
            // two-point nodes, where w ≡ 1 by the elimination.
            let scale = node.table[0].iter().map(|c| c.abs()).sum::<f64>();
            node.w0_const = node.dw[0].iter().all(|d| d.abs() <= 1e-12 * scale);
            // Local variables by structure (a table entry times a Jacobian entry), not by value, so that the
            // set does not change when points move.
            node.local.clear();
            for j in 0..m {
                let touches =
                    (0..4).any(|k| node.table[k].iter().enumerate().any(|(i, &c)| c != 0.0 && a(i, j) != 0.0));
                if touches {
                    node.local.push(j);
                }
            }
            for k in 0..4 {
                node.ldp[k].clear();
                node.ldp[k].extend(node.local.iter().map(|&j| node.dp[k][j]));
                node.ldw[k].clear();
                node.ldw[k].extend(node.local.iter().map(|&j| node.dw[k][j]));
            }
        }
    }

    /// Move the control points (same count; the weights and their normal form stay): the per-frame path of
    /// an editor that keeps one criterion per segment and re-solves it warm-started. Allocates nothing.
    pub fn set_points(&mut self, points: &[DVec3]) -> Result<()> {
        if points.len() != self.points.len() {
            return Err(OptError::BadSettings {
                what: self.what.clone(),
                reason: format!("{} points given for a criterion of {}", points.len(), self.points.len()),
            });
        }
        if let Some(k) = points.iter().position(|p| !p.is_finite()) {
            return Err(OptError::Core(ratbez_core::CoreError::NonFinitePoint { what: self.what.point(k) }));
        }
        for (dst, p) in self.points.iter_mut().zip(points) {
            *dst = (*p - points[0]).to_array();
        }
        if let Some(e) = &mut self.ends {
            e.ends[0].set_points(&self.points, true);
            e.ends[1].set_points(&self.points, false);
        }
        self.link();
        Ok(())
    }

    /// The fast path for stiffness nodes with constant w (see [`super::vector_jet`]), scattered into (f, g, h).
    fn add_stiffness_node(&self, node: &Node, w: &[f64], alpha: f64, beta: f64, acc: &mut Acc) {
        let mut d = NodeData { p: [[0.0; 3]; 4], w: [0.0; 4], dp: &node.ldp, dw: &node.ldw };
        for k in 0..4 {
            for (i, &c) in node.table[k].iter().enumerate() {
                if c != 0.0 {
                    let cw = c * w[i];
                    d.w[k] += cw;
                    for q in 0..3 {
                        d.p[k][q] += cw * self.points[i][q];
                    }
                }
            }
        }
        let k = node.local.len();
        if k == 0 {
            *acc.f += node.coef * self.density_at(node, w);
            return;
        }
        with_dim!(k, K => {
            let (f, g, h) = stiffness_at_node::<K>(&d, alpha, beta);
            *acc.f += node.coef * f;
            let n = acc.g.len();
            for (a, &ja) in node.local.iter().enumerate() {
                acc.g[ja] += node.coef * g[a];
                for (b, &jb) in node.local.iter().enumerate().skip(a) {
                    acc.h[ja * n + jb] += node.coef * h[a][b];
                    if a != b {
                        acc.h[jb * n + ja] += node.coef * h[a][b];
                    }
                }
            }
        });
    }

    /// The element this criterion belongs to (for messages).
    pub fn what(&self) -> &ElementPath {
        &self.what
    }
    /// Indices of the free weights.
    pub fn free_indices(&self) -> &[usize] {
        &self.free
    }
    /// Indices of the weights eliminated by the two-point normalisation.
    pub fn eliminated(&self) -> Option<[usize; 2]> {
        self.elim.as_ref().map(|e| [e.ia, e.ib])
    }
    /// The density evaluated at each node.
    pub fn density(&self) -> Density {
        self.density
    }

    /// The highest derivative the density needs.
    pub(super) fn highest_order(&self) -> usize {
        match self.density {
            Density::Stiffness { beta, .. } => {
                if beta == 0.0 {
                    2
                } else {
                    3
                }
            }
            Density::Bending => 2,
        }
    }

    /// All weights (f64) into `out` (length = number of weights), without allocating.
    pub(super) fn full_into(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.base);
        for (k, &i) in self.free.iter().enumerate() {
            out[i] = x[k];
        }
        if let Some(e) = &self.elim {
            let (mut ra, mut rb) = (1.0, 1.0);
            for (j, wj) in out.iter().enumerate() {
                if j != e.ia && j != e.ib {
                    ra -= wj * e.ba[j];
                    rb -= wj * e.bb[j];
                }
            }
            out[e.ia] = (ra * e.bb[e.ib] - rb * e.ba[e.ib]) / e.det;
            out[e.ib] = (rb * e.ba[e.ia] - ra * e.bb[e.ia]) / e.det;
        }
    }

    /// Run `f` on all the weights, on a stack buffer when there are at most 32.
    pub(super) fn with_full<R>(&self, x: &[f64], f: impl FnOnce(&[f64]) -> R) -> R {
        let mut stack = [0.0; 32];
        if self.base.len() <= stack.len() {
            let w = &mut stack[..self.base.len()];
            self.full_into(x, w);
            f(w)
        } else {
            f(&self.full(x))
        }
    }

    /// All weights from the free ones, generic over the scalar.
    pub(super) fn full<T: Real>(&self, x: &[T]) -> Vec<T> {
        let mut w: Vec<T> = self.base.iter().map(|v| T::cst(*v)).collect();
        for (k, &i) in self.free.iter().enumerate() {
            w[i] = x[k];
        }
        if let Some(e) = &self.elim {
            let (mut ra, mut rb) = (T::cst(1.0), T::cst(1.0));
            for (j, wj) in w.iter().enumerate() {
                if j != e.ia && j != e.ib {
                    ra = ra - *wj * e.ba[j];
                    rb = rb - *wj * e.bb[j];
                }
            }
            let inv = 1.0 / e.det;
            w[e.ia] = (ra * e.bb[e.ib] - rb * e.ba[e.ib]) * inv;
            w[e.ib] = (rb * e.ba[e.ia] - ra * e.bb[e.ia]) * inv;
        }
        w
    }

    /// The density at one node, from the recurrence (3.2).
    pub(super) fn density_at<T: Real>(&self, node: &Node, w: &[T]) -> T {
        let mut p = [V3::<T>::zero(); 4];
        let mut wk = [T::cst(0.0); 4];
        let top = self.highest_order();
        for k in 0..=top {
            for (i, (&c, wi)) in node.table[k].iter().zip(w).enumerate() {
                if c != 0.0 {
                    let cw = *wi * c;
                    wk[k] = wk[k] + cw;
                    p[k] = p[k].plus(V3::from_point(self.points[i], cw));
                }
            }
        }
        let inv = T::cst(1.0) / wk[0];
        let x0 = p[0].scale(inv);
        let x1 = p[1].minus(x0.scale(wk[1])).scale(inv);
        let x2 = p[2].minus(x1.scale(wk[1] * 2.0)).minus(x0.scale(wk[2])).scale(inv);
        match self.density {
            Density::Stiffness { alpha, beta } => {
                let mut v = x2.norm2() * alpha;
                if top == 3 {
                    let x3 = p[3]
                        .minus(x2.scale(wk[1] * 3.0))
                        .minus(x1.scale(wk[2] * 3.0))
                        .minus(x0.scale(wk[3]))
                        .scale(inv);
                    v = v + x3.norm2() * beta;
                }
                v
            }
            Density::Bending => {
                let c = x1.cross(x2).norm2();
                let s2 = x1.norm2();
                c / (s2 * s2 * s2.sqrt())
            }
        }
    }

    pub(super) fn eval<T: Real>(&self, x: &[T]) -> T {
        let w = self.full(x);
        self.nodes.iter().fold(T::cst(0.0), |acc, node| acc + self.density_at(node, &w) * node.coef)
    }

    /// The density at one node on jets: P_k and w_k are built directly from their values and constant
    /// gradients (zero Hessian), and a constant w at the node is divided out as a number.
    pub(super) fn node_jet<const N: usize>(&self, node: &Node, w: &[f64]) -> Jet<N> {
        let top = self.highest_order();
        let mut p = [V3::<Jet<N>>::zero(); 4];
        let mut wk = [Jet::<N>::cst(0.0); 4];
        for k in 0..=top {
            let (mut pv, mut wv) = ([0.0; 3], 0.0);
            for (i, &c) in node.table[k].iter().enumerate() {
                if c != 0.0 {
                    let cw = c * w[i];
                    wv += cw;
                    for q in 0..3 {
                        pv[q] += cw * self.points[i][q];
                    }
                }
            }
            let mut g = [0.0; N];
            g.copy_from_slice(&node.dw[k]);
            wk[k] = Jet::affine(wv, g);
            for q in 0..3 {
                let mut g = [0.0; N];
                for (j, gj) in g.iter_mut().enumerate() {
                    *gj = node.dp[k][j][q];
                }
                p[k].0[q] = Jet::affine(pv[q], g);
            }
        }
        let div = |v: V3<Jet<N>>| -> V3<Jet<N>> {
            if node.w0_const {
                v.scale_f(1.0 / wk[0].v)
            } else {
                v.scale(wk[0].recip())
            }
        };
        let x0 = div(p[0]);
        let x1 = div(p[1].minus(x0.scale(wk[1])));
        let x2 = div(p[2].minus(x1.scale(wk[1] * 2.0)).minus(x0.scale(wk[2])));
        match self.density {
            Density::Stiffness { alpha, beta } => {
                let mut v = x2.norm2() * alpha;
                if top == 3 {
                    let x3 = div(p[3].minus(x2.scale(wk[1] * 3.0)).minus(x1.scale(wk[2] * 3.0)).minus(x0.scale(wk[3])));
                    v = v + x3.norm2() * beta;
                }
                v
            }
            Density::Bending => {
                let c = x1.cross(x2).norm2();
                let s2 = x1.norm2();
                c / (s2 * s2 * s2.sqrt())
            }
        }
    }

    fn jet_derivatives<const N: usize>(&self, w: &[f64], acc: &mut Acc) {
        let mut jet: Option<Jet<N>> = None;
        for node in &self.nodes {
            match self.density {
                Density::Stiffness { alpha, beta } if node.w0_const => {
                    self.add_stiffness_node(node, w, alpha, beta, acc)
                }
                _ => {
                    let v = self.node_jet::<N>(node, w) * node.coef;
                    jet = Some(jet.map_or(v, |r| r + v));
                }
            }
        }
        if let Some(r) = jet {
            *acc.f += r.v;
            for i in 0..N {
                acc.g[i] += r.g[i];
                for j in 0..N {
                    acc.h[i * N + j] += r.hess(i, j);
                }
            }
        }
    }

    /// F, ∇F, ∇²F by running the generic evaluator on jets seeded with the free weights (the slow,
    /// straightforward path; tests compare it with [`Objective::derivatives`]).
    /// Beyond `MAX_FREE` free weights it falls back to [`Objective::derivatives`].
    pub fn derivatives_generic(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
        if self.dim() > crate::objective::MAX_FREE {
            return self.derivatives(x);
        }
        if let Some(c) = self.with_generic_nodes() {
            return c.derivatives_generic(x);
        }
        with_dim!(self.dim(), N => {
            let xs: Vec<Jet<N>> = (0..N).map(|k| Jet::var(x[k], k)).collect();
            let r = self.eval(&xs);
            (r.v, DVector::from_column_slice(&r.g), DMatrix::from_fn(N, N, |i, j| r.hess(i, j)))
        })
    }
}

impl Objective for SegmentCriterion {
    fn dim(&self) -> usize {
        self.free.len()
    }
    fn start(&self) -> Vec<f64> {
        self.free.iter().map(|&i| self.base[i]).collect()
    }
    fn start_into(&self, out: &mut [f64]) {
        for (o, &i) in out.iter_mut().zip(&self.free) {
            *o = self.base[i];
        }
    }
    fn value(&self, x: &[f64]) -> f64 {
        if let Some(e) = &self.ends {
            return e.value(x);
        }
        self.with_full(x, |w| {
            if w.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
                return f64::INFINITY;
            }
            self.nodes.iter().map(|node| self.density_at(node, w) * node.coef).sum()
        })
    }
    fn weight_ratio(&self, x: &[f64]) -> f64 {
        if let Some(e) = &self.ends {
            return e.weight_ratio(x);
        }
        self.with_full(x, |w| crate::objective::range_ratio((f64::INFINITY, 0.0), w))
    }
    fn derivatives(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
        let n = self.dim();
        let (mut g, mut h) = (vec![0.0; n], vec![0.0; n * n]);
        let f = self.derivatives_into(x, &mut g, &mut h);
        (f, DVector::from_vec(g), DMatrix::from_row_slice(n, n, &h))
    }
    fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        g.fill(0.0);
        h.fill(0.0);
        if let Some(e) = &self.ends {
            return e.derivatives_into(x, g, h);
        }
        let mut f = 0.0;
        let mut stack = [0.0; 32];
        let heap;
        let w: &[f64] = if self.base.len() <= stack.len() {
            self.full_into(x, &mut stack[..self.base.len()]);
            &stack[..self.base.len()]
        } else {
            heap = self.full(x);
            &heap
        };
        let mut acc = Acc { f: &mut f, g, h };
        if let (true, Density::Stiffness { alpha, beta }) = (self.all_fast(), self.density) {
            for node in &self.nodes {
                self.add_stiffness_node(node, w, alpha, beta, &mut acc);
            }
        } else {
            with_dim!(self.dim(), N => self.jet_derivatives::<N>(w, &mut acc));
        }
        f
    }
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        self.full(x)
    }
    fn free_weight_indices(&self) -> Vec<usize> {
        self.free.clone()
    }
}
