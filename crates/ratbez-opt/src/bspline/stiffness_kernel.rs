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

/// f, ∇f and the upper triangle of ∇²f at a node with basis table `t` (4 rows of N), the span's points and
/// weights; `top` is 3 when β ≠ 0, else 2.
pub(super) fn stiffness_node<const N: usize>(
    t: &[f64],
    pts: &[DVec3],
    w: &[f64],
    [alpha, beta]: [f64; 2],
    top: usize,
) -> (f64, [f64; N], [[f64; N]; N]) {
    let n = |d: usize, j: usize| t[d * N + j];
    let (mut wd, mut ad) = ([0.0; 4], [DVec3::ZERO; 4]);
    for d in 0..=top {
        for j in 0..N {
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
    let mut g = [[DVec3::ZERO; N]; 4];
    for d in 0..=top {
        for j in 0..N {
            let mut v = n(d, j) * pts[j] - n(0, j) * x[d];
            for i in 1..=d {
                v -= BINOMIAL[d][i] * (n(i, j) * x[d - i] + wd[i] * g[d - i][j]);
            }
            g[d][j] = v * inv;
        }
    }
    let mut h = [[[DVec3::ZERO; N]; N]; 4];
    for d in 0..=top {
        for j in 0..N {
            for k in j..N {
                let mut v = n(0, k) * g[d][j] + n(0, j) * g[d][k];
                for i in 1..=d {
                    v += BINOMIAL[d][i] * (n(i, j) * g[d - i][k] + n(i, k) * g[d - i][j] + wd[i] * h[d - i][j][k]);
                }
                h[d][j][k] = -v * inv;
            }
        }
    }
    let terms: &[(usize, f64)] = if top == 3 { &[(2, alpha), (3, beta)] } else { &[(2, alpha)] };
    let (mut f, mut grad, mut hess) = (0.0, [0.0; N], [[0.0; N]; N]);
    for &(d, c) in terms {
        f += c * x[d].length_squared();
        for j in 0..N {
            grad[j] += 2.0 * c * x[d].dot(g[d][j]);
            for k in j..N {
                hess[j][k] += 2.0 * c * (g[d][j].dot(g[d][k]) + x[d].dot(h[d][j][k]));
            }
        }
    }
    (f, grad, hess)
}
