//! A triangular patch as an exact degenerate tensor patch.
//!
//! The map φ(s, t) = (u, v, w) = (s, (1 − s)t, (1 − s)(1 − t)) sends the unit square onto the domain
//! triangle, the edge s = 1 to the u-corner. Each barycentric coordinate is bilinear in (s, t), so the
//! degree-n triangle X∘φ is a tensor polynomial of degree (n, n) (in homogeneous coordinates, hence
//! exactly rational). Its tensor blossom is the triangle blossom p̂ averaged over the pairings of the s and
//! t arguments, f(s_1…s_n; t_1…t_n) = (1/n!) Σ_σ p̂(φ(s_1, t_σ1), …, φ(s_n, t_σn)) — multi-affine and
//! symmetric in each group, and X∘φ on the diagonal — and the control point P_ab = f(1^a 0^(n−a); 1^b
//! 0^(n−b)). With a ones among the s and b among the t, a pairing with k (1, 1) pairs has a − k (1, 0),
//! b − k (0, 1) and n − a − b + k (0, 0) pairs; φ(1, ·) = e_u, φ(0, 1) = e_v, φ(0, 0) = e_w; the share of
//! pairings with k such pairs is hypergeometric. So, homogeneously,
//!
//! P_ab = Σ_k C(a, k) C(n − a, b − k) / C(n, b) · b_(a, b − k, n − a − b + k),  max(0, a + b − n) ≤ k ≤ min(a, b).
//!
//! The coefficients are positive and sum to 1, so the weights stay positive; row a = n is the u-corner
//! n + 1 times (the collapsed edge).

use glam::DVec4;
use ratbez_core::patch::{TensorPatch, TrianglePatch};

use crate::error::{ExchangeError, Result};

/// The degree-(n, n) tensor patch equal to `tri` under φ (module notes).
pub fn triangle_as_tensor(tri: &TrianglePatch) -> Result<TensorPatch> {
    let n = tri.degree();
    let binom = |n: usize, k: usize| -> f64 { (0..k).map(|i| (n - i) as f64 / (i + 1) as f64).product() };
    let hom = |i: usize, j: usize| -> DVec4 {
        let w = tri.weight(i, j);
        (tri.point(i, j) * w).extend(w)
    };
    let mut points = vec![Vec::with_capacity(n + 1); n + 1];
    let mut weights = vec![Vec::with_capacity(n + 1); n + 1];
    for a in 0..=n {
        for b in 0..=n {
            let h: DVec4 = ((a + b).saturating_sub(n)..=a.min(b))
                .map(|k| hom(a, b - k) * (binom(a, k) * binom(n - a, b - k) / binom(n, b)))
                .sum();
            points[a].push(h.truncate() / h.w);
            weights[a].push(h.w);
        }
    }
    TensorPatch::new(points, weights).map_err(|e| ExchangeError::export("a triangular patch", e.to_string()))
}
