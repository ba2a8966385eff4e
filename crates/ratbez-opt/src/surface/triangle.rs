//! The stiffness criterion (6.1) of a rational triangular patch: Σ over the three corners c and the three
//! directions d ∈ {(0,−1,1), (1,0,−1), (−1,1,0)} (the domain edge vectors c − b, a − c, b − a in barycentric
//! coordinates) of α‖D_d²X‖² + β‖D_d³X‖², on the standard form of Prop. 6.1 (corner weights 1).
//!
//! Derivation. Along the line x(s) = e_c + s d the patch is a rational curve, so D_d^k X follows the curve
//! recurrence (3.2) from the homogeneous D_d^k P. At the corner the blossom gives
//! D_d^k P(e_c) = n!/(n−k)! Σ_{|J| = k} k!/(j1! j2! j3!) d1^j1 d2^j2 d3^j3 P_{(n−k)e_c + J}
//! (the closed form behind Prop. 6.2, checked in `ratbez-core` against de Casteljau), linear in the
//! weights; with ω_corner = 1 the weight function is 1 at the node and (6.1) is a polynomial in the free
//! weights (degree 4 for β = 0, 6 otherwise, as §6.2.2 says). The evaluation is the segment criterion's
//! fast path on these nine nodes.

use ratbez_core::patch::{corner_terms, tri_index, TrianglePatch};
use ratbez_core::ElementPath;

use crate::curve::SegmentCriterion;
use crate::error::{OptError, Result};
use crate::params::Stiffness;

/// The three directions of (6.1).
pub const TRIANGLE_DIRECTIONS: [[f64; 3]; 3] = [[0.0, -1.0, 1.0], [1.0, 0.0, -1.0], [-1.0, 1.0, 0.0]];

/// The criterion (6.1) for `patch`; `fixed` lists [i, j, k] weights held (in the standard form).
pub fn triangle_stiffness(
    patch: &TrianglePatch,
    stiffness: Stiffness,
    fixed: &[[usize; 3]],
    what: &ElementPath,
) -> Result<SegmentCriterion> {
    let n = patch.degree();
    if n < 2 {
        return Err(OptError::DegreeTooLow {
            what: what.clone(),
            reason: format!("degree {n}: (6.1) needs second derivatives"),
        });
    }
    let (normal, _) = patch.standard_form()?;
    let count = normal.points().len();
    let corners = [tri_index(n, n, 0), tri_index(n, 0, n), tri_index(n, 0, 0)];
    for f in fixed {
        if f.iter().sum::<usize>() != n {
            return Err(OptError::BadSettings {
                what: what.clone(),
                reason: format!("fixed weight {f:?} is not an index of degree {n}"),
            });
        }
    }
    let fixed_idx: Vec<usize> = fixed.iter().map(|f| tri_index(n, f[0], f[1])).collect();
    let free: Vec<usize> = (0..count).filter(|i| !corners.contains(i) && !fixed_idx.contains(i)).collect();
    let mut nodes = Vec::with_capacity(9);
    for corner in 0..3 {
        for d in TRIANGLE_DIRECTIONS {
            let mut table: [Vec<f64>; 4] = Default::default();
            for (k, row) in table.iter_mut().enumerate() {
                *row = vec![0.0; count];
                for (idx, c) in corner_terms(n, corner, d, k) {
                    row[idx] += c;
                }
            }
            nodes.push((1.0, table));
        }
    }
    SegmentCriterion::from_line_nodes(what, normal.points(), normal.weights().to_vec(), nodes, free, stiffness)
}
