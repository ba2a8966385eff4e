//! The stiffness density α‖X''‖² + β‖X'''‖² at one node with its exact gradient and Hessian in the p + 1
//! weights of the node's span, by the derivatives of the quotient recurrence written out (the jets of
//! [`crate::jet`] give the same numbers at several times the cost; the tests compare them).
//!
//! With W_d = Σ_j n_dj ω_j and A_d = Σ_j n_dj ω_j P_j (n_dj = N^(d)_j at the node), W_0 X_d = A_d −
//! Σ_{i=1}^{d} C(d,i) W_i X_{d−i}. Differentiating once in ω_j:
//! G_dj = ∂X_d/∂ω_j = [n_dj P_j − n_0j X_d − Σ_i C(d,i)(n_ij X_{d−i} + W_i G_{d−i,j})] / W_0,
//! and once more in ω_k:
//! H_djk = −[n_0k G_dj + n_0j G_dk + Σ_i C(d,i)(n_ij G_{d−i,k} + n_ik G_{d−i,j} + W_i H_{d−i,jk})] / W_0.
//! Then ∂f/∂ω_j = 2α X_2·G_2j + 2β X_3·G_3j and ∂²f/∂ω_j∂ω_k = 2α(G_2j·G_2k + X_2·H_2jk) + 2β(G_3j·G_3k + X_3·H_3jk).

use glam::DVec3;

/// C(d, i) for d ≤ 3.
const BINOMIAL: [[f64; 4]; 4] =
    [[1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0], [1.0, 3.0, 3.0, 1.0]];

/// Working memory and results of [`stiffness_node`], reused from node to node.
#[derive(Default)]
pub(super) struct NodeBuffers {
    /// ∂f/∂ω_j.
    pub grad: Vec<f64>,
    /// ∂²f/∂ω_j∂ω_k, row-major, the upper triangle filled.
    pub hess: Vec<f64>,
    g: Vec<DVec3>,
    h: Vec<DVec3>,
}

/// f with ∇f and the upper triangle of ∇²f (into `b`) at a node with basis table `t` (4 rows of m = p + 1),
/// the span's points and weights; `top` is 3 when β ≠ 0, else 2. One function for every degree: a copy per
/// degree would be most of the web page's share of this code.
pub(super) fn stiffness_node(
    t: &[f64],
    pts: &[DVec3],
    w: &[f64],
    [alpha, beta]: [f64; 2],
    top: usize,
    b: &mut NodeBuffers,
) -> f64 {
    let m = w.len();
    let n = |d: usize, j: usize| t[d * m + j];
    let (mut wd, mut ad) = ([0.0; 4], [DVec3::ZERO; 4]);
    for d in 0..=top {
        for j in 0..m {
            let nw = n(d, j) * w[j];
            wd[d] += nw;
            ad[d] += nw * pts[j];
        }
    }
    let inv = 1.0 / wd[0];
    let mut x = [DVec3::ZERO; 4];
    for d in 0..=top {
        let mut v = ad[d];
        for i in 1..=d {
            v -= BINOMIAL[d][i] * wd[i] * x[d - i];
        }
        x[d] = v * inv;
    }
    b.g.clear();
    b.g.resize(4 * m, DVec3::ZERO);
    for d in 0..=top {
        for j in 0..m {
            let mut v = n(d, j) * pts[j] - n(0, j) * x[d];
            for i in 1..=d {
                v -= BINOMIAL[d][i] * (n(i, j) * x[d - i] + wd[i] * b.g[(d - i) * m + j]);
            }
            b.g[d * m + j] = v * inv;
        }
    }
    b.h.clear();
    b.h.resize(4 * m * m, DVec3::ZERO);
    for d in 0..=top {
        for j in 0..m {
            for k in j..m {
                let mut v = n(0, k) * b.g[d * m + j] + n(0, j) * b.g[d * m + k];
                for i in 1..=d {
                    let (gk, gj) = (b.g[(d - i) * m + k], b.g[(d - i) * m + j]);
                    v += BINOMIAL[d][i] * (n(i, j) * gk + n(i, k) * gj + wd[i] * b.h[((d - i) * m + j) * m + k]);
                }
                b.h[(d * m + j) * m + k] = -v * inv;
            }
        }
    }
    let terms: &[(usize, f64)] = if top == 3 { &[(2, alpha), (3, beta)] } else { &[(2, alpha)] };
    b.grad.clear();
    b.grad.resize(m, 0.0);
    b.hess.clear();
    b.hess.resize(m * m, 0.0);
    let mut f = 0.0;
    for &(d, c) in terms {
        f += c * x[d].length_squared();
        for j in 0..m {
            b.grad[j] += 2.0 * c * x[d].dot(b.g[d * m + j]);
            for k in j..m {
                b.hess[j * m + k] +=
                    2.0 * c * (b.g[d * m + j].dot(b.g[d * m + k]) + x[d].dot(b.h[(d * m + j) * m + k]));
            }
        }
    }
    f
}
