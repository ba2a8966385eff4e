//! A triangular patch as an exact degenerate tensor patch ([derivation](../../../docs/derivations/interchange.md)).
//!
//! Through φ(s, t) = (s, (1 − s)t, (1 − s)(1 − t)) a degree-n triangle is a tensor patch of degree (n, n)
//! whose homogeneous control points are
//!
//! P_ab = Σ_k C(a, k) C(n − a, b − k) / C(n, b) · b_(a, b − k, n − a − b + k),  max(0, a + b − n) ≤ k ≤ min(a, b)
//!
//! (the triangle blossom averaged over the pairings of the s and t arguments); the edge s = 1 collapses to
//! the u-corner.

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
