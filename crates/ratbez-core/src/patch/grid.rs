//! [`PatchGrid`]: tensor-product patches in a rows × cols grid with shared boundaries (thesis §5.4,
//! Fig. 20), and the G1 report along each shared boundary.
//!
//! Layout: patches are listed row-major; within a row, column c + 1 follows column c in u (the u = 1
//! boundary of patch (r, c) is the u = 0 boundary of (r, c + 1)); row r + 1 follows row r in v (v = 1 of
//! (r, c) is v = 0 of (r + 1, c)).

use super::TensorPatch;
use crate::error::{CoreError, Result};

/// A grid of patches.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchGrid {
    rows: usize,
    cols: usize,
    patches: Vec<TensorPatch>,
}

/// Which sides of patch `k` (row-major) of a `rows` × `cols` grid another patch shares, in the order
/// u = 0, u = 1, v = 0, v = 1. A criterion faired patch by patch must keep the weights on those sides
/// (else the boundary curves part: a crack) and on the rows next to them (else the normals do: G1 lost).
pub fn shared_sides(rows: usize, cols: usize, k: usize) -> [bool; 4] {
    let (r, c) = (k / cols.max(1), k % cols.max(1));
    [c > 0, c + 1 < cols, r > 0, r + 1 < rows]
}

/// Continuity along one shared boundary, sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryReport {
    /// Indices of the two patches (row-major).
    pub between: [usize; 2],
    /// Largest distance between the two patches' boundary curves at the samples.
    pub position_gap: f64,
    /// Largest angle between the two normals, radians.
    pub normal_angle: f64,
    /// The patches meet along the boundary.
    pub g0: bool,
    /// Largest jump of the normal curvature across the boundary: κ_n in the tangent direction
    /// perpendicular to the boundary, on each side from its own fundamental forms (0 where the sides
    /// curve alike: the G2 condition for surfaces).
    pub curvature_jump: f64,
    /// Their normals agree along it (within the angle tolerance).
    pub g1: bool,
}

impl PatchGrid {
    /// Validates the layout: rows·cols patches, equal degrees across shared boundaries, and shared boundary
    /// control points that coincide (relative tolerance 1e-9).
    pub fn new(rows: usize, cols: usize, patches: Vec<TensorPatch>, what: &crate::ElementPath) -> Result<Self> {
        // rows · cols comes from the document: checked, so that a huge pair cannot wrap to the patch count.
        let needed = rows.checked_mul(cols);
        if rows == 0 || cols == 0 || needed != Some(patches.len()) {
            let needed = needed.map_or_else(|| "at least 2^64".to_string(), |n| n.to_string());
            return Err(CoreError::Invalid {
                path: what.field("grid"),
                reason: format!("a {rows} × {cols} grid needs {needed} patches, got {}", patches.len()),
            });
        }
        let g = PatchGrid { rows, cols, patches };
        let scale = g.patches.iter().flat_map(|p| p.points()).fold(1.0f64, |m, p| m.max(p.abs().max_element()));
        for (a, b, along_u) in g.neighbours() {
            let (pa, pb) = (&g.patches[a], &g.patches[b]);
            let ((ma, na), (mb, nb)) = (pa.degree(), pb.degree());
            let bad = |reason: String| CoreError::Invalid { path: what.patch(b), reason };
            if along_u {
                if na != nb {
                    return Err(bad(format!(
                        "degree {nb} in v differs from patch {a}'s {na} across their shared boundary"
                    )));
                }
                for j in 0..=na {
                    if pa.point(ma, j).distance(pb.point(0, j)) > 1e-9 * scale {
                        return Err(bad(format!("b_0{j} does not match b_{ma}{j} of patch {a} (shared boundary)")));
                    }
                }
            } else {
                if ma != mb {
                    return Err(bad(format!(
                        "degree {mb} in u differs from patch {a}'s {ma} across their shared boundary"
                    )));
                }
                for i in 0..=ma {
                    if pa.point(i, na).distance(pb.point(i, 0)) > 1e-9 * scale {
                        return Err(bad(format!("b_{i}0 does not match b_{i}{na} of patch {a} (shared boundary)")));
                    }
                }
            }
        }
        Ok(g)
    }

    /// Rows of patches.
    pub fn rows(&self) -> usize {
        self.rows
    }
    /// Columns of patches.
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// The patches, row-major.
    pub fn patches(&self) -> &[TensorPatch] {
        &self.patches
    }

    /// Which sides of patch `k` (row-major) another patch shares: see [`shared_sides`].
    pub fn shared_sides(&self, k: usize) -> [bool; 4] {
        shared_sides(self.rows, self.cols, k)
    }

    /// Pairs (a, b, along_u) of neighbouring patches: b follows a in u (same row) or in v (next row).
    pub fn neighbours(&self) -> Vec<(usize, usize, bool)> {
        let mut v = Vec::new();
        for r in 0..self.rows {
            for c in 0..self.cols {
                let a = r * self.cols + c;
                if c + 1 < self.cols {
                    v.push((a, a + 1, true));
                }
                if r + 1 < self.rows {
                    v.push((a, a + self.cols, false));
                }
            }
        }
        v
    }

    /// The G0/G1 report of every shared boundary, sampled at `samples` points (angle tolerance `angle`).
    pub fn boundary_report(&self, samples: usize, angle: f64) -> Vec<BoundaryReport> {
        self.neighbours()
            .into_iter()
            .map(|(a, b, along_u)| {
                let (pa, pb) = (&self.patches[a], &self.patches[b]);
                let (mut gap, mut ang, mut jump) = (0.0f64, 0.0f64, 0.0f64);
                for k in 0..=samples {
                    let t = k as f64 / samples.max(1) as f64;
                    let (ga, gb) = if along_u {
                        (pa.geometry(1.0, t), pb.geometry(0.0, t))
                    } else {
                        (pa.geometry(t, 1.0), pb.geometry(t, 0.0))
                    };
                    gap = gap.max(ga.point.distance(gb.point));
                    // atan2(|a×b|, a·b) keeps full precision for nearly parallel normals (acos does not).
                    let an = ga.normal.cross(gb.normal).length().atan2(ga.normal.dot(gb.normal));
                    ang = ang.max(if an.is_finite() { an } else { std::f64::consts::PI });
                    let (a_at, b_at) = if along_u { ([1.0, t], [0.0, t]) } else { ([t, 1.0], [t, 0.0]) };
                    let (da, db) = (pa.partials(a_at[0], a_at[1]), pb.partials(b_at[0], b_at[1]));
                    // Across the boundary: in the tangent plane, perpendicular to the boundary curve.
                    let along = if along_u { da.dv() } else { da.du() };
                    let across = ga.normal.cross(along).normalize_or_zero();
                    let k = (normal_curvature(&da, ga.normal, across) - normal_curvature(&db, ga.normal, across)).abs();
                    jump = jump.max(if k.is_finite() { k } else { f64::INFINITY });
                }
                BoundaryReport {
                    between: [a, b],
                    position_gap: gap,
                    normal_angle: ang,
                    curvature_jump: jump,
                    g0: gap <= 1e-9,
                    g1: gap <= 1e-9 && ang <= angle,
                }
            })
            .collect()
    }
}

/// κ_n = II(w, w) for the unit tangent `w` = αX_u + βX_v (α, β from the first fundamental form), with
/// the normal `n` both sides share at a G1 boundary.
fn normal_curvature(d: &super::Partials, n: glam::DVec3, w: glam::DVec3) -> f64 {
    let (xu, xv) = (d.du(), d.dv());
    let (g11, g12, g22) = (xu.dot(xu), xu.dot(xv), xv.dot(xv));
    let (r1, r2) = (w.dot(xu), w.dot(xv));
    let det = g11 * g22 - g12 * g12;
    let (a, b) = ((g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det);
    a * a * d.duu().dot(n) + 2.0 * a * b * d.duv().dot(n) + b * b * d.dvv().dot(n)
}
