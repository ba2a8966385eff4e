//! IGES 114, the parametric spline surface: an M × N grid of bicubic polynomial patches, each patch (i, j)
//! X(s, t) = Σ a_kl s^k t^l with s = u − TU(i) ∈ [0, TU(i+1) − TU(i)] and likewise t, written exactly as
//! Bézier patches (the monomial coefficients scaled to [0, 1] and moved to the Bernstein basis), joined
//! into one grid.

// Patch nets are indexed by (k, l) into the file's coefficients and the global net alike.
#![allow(clippy::needless_range_loop)]

use glam::DVec3;
use ratbez_core::patch::TensorPatch;

use super::entries::{err, int, need, num, Reader};
use super::file::Entry;
use crate::error::Result;
use crate::nurbs::PatchLayout;

/// The patch grid of a 114 (columns along u, rows along v).
pub(super) fn spline_surface(r: &Reader, e: &Entry) -> Result<PatchLayout> {
    let (m, n) = (int(e, 2)?, int(e, 3)?);
    if m == 0 || n == 0 || m * n > 1 << 20 {
        return Err(err(e, format!("a spline surface of {m} × {n} patches")));
    }
    let tu = (0..=m).map(|k| num(e, 4 + k)).collect::<Result<Vec<_>>>()?;
    let tv = (0..=n).map(|k| num(e, 5 + m + k)).collect::<Result<Vec<_>>>()?;
    let first = 6 + m + n;
    // (M + 1)(N + 1) sets of 48 coefficients, patch (i, j) at i(N + 1) + j; the last row and column only
    // repeat boundary values.
    need(e, first + 48 * (m + 1) * (n + 1))?;
    // One net of (3M + 1) × (3N + 1) points: a boundary point two patches share is their mean (files write
    // the coefficients to a few digits, so neighbours meet only to that precision).
    let (w, h) = (3 * m + 1, 3 * n + 1);
    let (mut sum, mut count) = (vec![DVec3::ZERO; w * h], vec![0.0; w * h]);
    let mut nets = Vec::with_capacity(m * n);
    for j in 0..n {
        for i in 0..m {
            let at = first + 48 * (i * (n + 1) + j);
            let a = (0..48).map(|k| num(e, at + k)).collect::<Result<Vec<_>>>()?;
            let (hu, hv) = (tu[i + 1] - tu[i], tv[j + 1] - tv[j]);
            if !(hu > 0.0 && hv > 0.0) {
                return Err(err(e, format!("patch ({}, {}) spans {hu} × {hv} in (u, v)", i + 1, j + 1)));
            }
            let net = bezier_net(&a, hu, hv);
            for k in 0..4 {
                for l in 0..4 {
                    let g = (3 * i + k) * h + 3 * j + l;
                    sum[g] += r.place(e, net[k][l])?;
                    count[g] += 1.0;
                }
            }
            nets.push((i, j, net));
        }
    }
    let net: Vec<DVec3> = sum.iter().zip(&count).map(|(s, c)| *s / c).collect();
    let (lo, hi) = net.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| (a.min(*p), b.max(*p)));
    let mut gap = 0.0f64;
    for (i, j, own) in &nets {
        for k in 0..4 {
            for l in 0..4 {
                gap = gap.max(r.place(e, own[k][l])?.distance(net[(3 * i + k) * h + 3 * j + l]));
            }
        }
    }
    if gap > JOIN_TOL * (hi - lo).length() {
        return Err(err(e, format!("its patches do not meet: {gap:.3e} apart")));
    }
    let mut patches = Vec::with_capacity(m * n);
    for &(i, j, _) in &nets {
        let points = (0..4).map(|k| (0..4).map(|l| net[(3 * i + k) * h + 3 * j + l]).collect()).collect();
        patches.push(TensorPatch::new(points, vec![vec![1.0; 4]; 4]).map_err(|x| err(e, x.to_string()))?);
    }
    Ok(PatchLayout { rows: n, cols: m, patches })
}

/// How far (relative to the surface's size) neighbouring patches of a 114 may miss each other and still be
/// joined as one grid.
const JOIN_TOL: f64 = 1e-5;

/// The Bézier net b[k][l] (k along u) of one patch: the coefficient of s^p t^q is a[16 d + p + 4 q] for
/// coordinate d; scaled to σ = s/hu, τ = t/hv, then b_kl = Σ_{p≤k, q≤l} C(k,p)/C(3,p) · C(l,q)/C(3,q) · m_pq.
fn bezier_net(a: &[f64], hu: f64, hv: f64) -> [[DVec3; 4]; 4] {
    const C: [[f64; 4]; 4] = [[1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0], [1.0, 3.0, 3.0, 1.0]];
    let mono = |p: usize, q: usize| {
        let scale = hu.powi(p as i32) * hv.powi(q as i32);
        DVec3::new(a[p + 4 * q], a[16 + p + 4 * q], a[32 + p + 4 * q]) * scale
    };
    let mut b = [[DVec3::ZERO; 4]; 4];
    for k in 0..4 {
        for l in 0..4 {
            for p in 0..=k {
                for q in 0..=l {
                    b[k][l] += mono(p, q) * (C[k][p] / C[3][p] * C[l][q] / C[3][q]);
                }
            }
        }
    }
    b
}
