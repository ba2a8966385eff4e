//! Minimum-energy twist weights (thesis ch. 4), closed form.
//!
//! The derivation and its checks: [`docs/derivations/twist.md`](../../../../docs/derivations/twist.md).

use ratbez_core::patch::TensorPatch;
use ratbez_core::ElementPath;

use crate::error::{OptError, Result};

/// The result at one corner.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistCorner {
    /// The twist weight's indices [i, j].
    pub index: [usize; 2],
    /// The corner in local parameters.
    pub corner: [f64; 2],
    /// The weight before and the optimal one (equal to `weight_before` when not `ok`).
    pub weight_before: f64,
    /// The optimal weight.
    pub weight: f64,
    /// (κ1² + κ2²)√g at the corner before and after.
    pub before: f64,
    /// The same after.
    pub after: f64,
    /// The closed form applied; otherwise `reason` says why not.
    pub ok: bool,
    /// Why not, when not `ok`.
    pub reason: Option<TwistRefusal>,
}

impl TwistCorner {
    /// The closed form was refused here: not applied for another reason than a grid's shared boundary
    /// ([`TwistRefusal::SharedBoundary`] keeps a weight on purpose, which is no failure).
    pub fn refused(&self) -> bool {
        !self.ok && !matches!(self.reason, Some(TwistRefusal::SharedBoundary { .. }))
    }
}

/// Why the closed form was not applied at a corner (its text is made only when it is shown: formatting it
/// for every refused corner cost more than the closed form itself).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TwistRefusal {
    /// The control points around the corner are coplanar with the twist point, so the corner energy does
    /// not depend on the twist weight.
    Coplanar {
        /// The corner in local parameters.
        corner: [f64; 2],
        /// The twist weight's indices.
        index: [usize; 2],
    },
    /// The twist weight is next to a side the patch shares with another patch of its grid: it is kept, so
    /// that the grid stays G1 there.
    SharedBoundary {
        /// The twist weight's indices.
        index: [usize; 2],
    },
    /// Remark 4.5: the minimum-energy twist weight is not a usable positive weight (≤ 10⁻³ of the patch's
    /// largest weight, or not finite).
    NotPositive {
        /// The twist weight's indices.
        index: [usize; 2],
        /// The closed form's weight.
        optimum: f64,
        /// The weight kept.
        kept: f64,
    },
}

impl std::fmt::Display for TwistRefusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            TwistRefusal::Coplanar { corner, index: [i, j] } => write!(
                f,
                "the control points around corner {corner:?} are coplanar with the twist point: the corner energy does not depend on ω{i}{j}"
            ),
            TwistRefusal::SharedBoundary { index: [i, j] } => write!(
                f,
                "ω{i}{j} kept: it is next to a boundary shared with another patch of the grid (moving it would lose G1 there)"
            ),
            TwistRefusal::NotPositive { index: [i, j], optimum, kept } => write!(
                f,
                "the minimum-energy twist weight is {optimum:.6e} (Remark 4.5: not a usable positive weight); ω{i}{j} left at {kept}"
            ),
        }
    }
}

/// The first and second fundamental forms at a corner.
struct Forms {
    g11: f64,
    g12: f64,
    g22: f64,
    h11: f64,
    h12: f64,
    h22: f64,
}

/// Prop. 4.4 at the four corners. Returns the corner reports and the new weights (row-major); corners that
/// are not `ok` keep their weight.
pub fn twist_weights(patch: &TensorPatch, what: &ElementPath) -> Result<(Vec<TwistCorner>, Vec<f64>)> {
    twist_weights_in_grid(patch, [false; 4], what)
}

/// [`twist_weights`] of a patch in a grid whose sides `shared` (u = 0, u = 1, v = 0, v = 1, as
/// [`ratbez_core::patch::shared_sides`] gives them) other patches share: a twist weight ω11 is next to
/// the sides u = 0 and v = 0, and moving it turns the cross-boundary tangent X_u(0, v) out of the
/// neighbour's tangent plane (G1 lost), so a corner touching a shared side keeps its weight
/// ([`TwistRefusal::SharedBoundary`]).
pub fn twist_weights_in_grid(
    patch: &TensorPatch,
    shared: [bool; 4],
    what: &ElementPath,
) -> Result<(Vec<TwistCorner>, Vec<f64>)> {
    let (m, n) = patch.degree();
    if m < 3 || n < 3 {
        return Err(OptError::DegreeTooLow {
            what: what.clone(),
            reason: format!("degree ({m}, {n}): twist weights need m, n ≥ 3 (four distinct twist weights)"),
        });
    }
    let mut weights = patch.weights().to_vec();
    let largest = weights.iter().fold(0.0f64, |m, v| m.max(*v));
    let mut corners = Vec::with_capacity(4);
    for (cu, cv) in [(0usize, 0usize), (1, 0), (0, 1), (1, 1)] {
        let index = [if cu == 0 { 1 } else { m - 1 }, if cv == 0 { 1 } else { n - 1 }];
        let corner = [cu as f64, cv as f64];
        let d = patch.corner_partials(cu, cv);
        // The fundamental forms at the corner (what SurfaceGeometry computes, without the principal
        // directions the closed form does not need).
        let (xu, xv) = (d.du(), d.dv());
        let cross = xu.cross(xv);
        let normal = cross / cross.length();
        let g = Forms {
            g11: xu.dot(xu),
            g12: xu.dot(xv),
            g22: xv.dot(xv),
            h11: d.duu().dot(normal),
            h12: d.duv().dot(normal),
            h22: d.dvv().dot(normal),
        };
        let wt = patch.weight(index[0], index[1]);
        let det = g.g11 * g.g22 - g.g12 * g.g12;
        let a = g.g11 * g.h22 + g.g22 * g.h11;
        let h12_opt = g.g12 * a / (det + 2.0 * g.g12 * g.g12);
        // The density (κ1² + κ2²)√g = ((2H)² − 2K)√g as a function of h12 alone (g, h11, h22 do not depend
        // on the twist weight).
        let density =
            |x: f64| ((a - 2.0 * g.g12 * x).powi(2) / (det * det) - 2.0 * (g.h11 * g.h22 - x * x) / det) * det.sqrt();
        let before = density(g.h12);
        // Scale of h12 for the coplanarity test: |X_uv| at the corner.
        let scale = d.duv().length().max(g.g11.sqrt() * g.g22.sqrt()).max(1e-300);
        let mut report = TwistCorner {
            index,
            corner,
            weight_before: wt,
            weight: wt,
            before,
            after: before,
            ok: false,
            reason: None,
        };
        if shared[cu] || shared[2 + cv] {
            report.reason = Some(TwistRefusal::SharedBoundary { index });
        } else if g.h12.abs() <= 1e-12 * scale {
            report.reason = Some(TwistRefusal::Coplanar { corner, index });
        } else {
            let w = wt * h12_opt / g.h12;
            // Remark 4.5: a non-positive optimum is no weight; a tiny one (below 10⁻³ of the patch's largest
            // weight) all but collapses the patch onto its corner polygon and is refused as well.
            if !(w > 1e-3 * largest && w.is_finite()) {
                report.reason = Some(TwistRefusal::NotPositive { index, optimum: w, kept: wt });
            } else {
                report.weight = w;
                report.after = density(h12_opt);
                report.ok = true;
                weights[index[0] * (n + 1) + index[1]] = w;
            }
        }
        corners.push(report);
    }
    Ok((corners, weights))
}
