//! Trimmed surfaces: the part of a surface inside loops of curves in its (u, v) parameter space.
//!
//! A CAD face is a surface and its boundary: one outer loop and any number of holes, each loop a chain of
//! 2-D curves (the edges' pcurves) in the surface's parameter space. The region is the set of (u, v) that
//! a ray from the point leaves through the loops an odd number of times (the even–odd rule): an outer loop
//! and its holes, whatever order and direction a file gave them.
//!
//! The parameter space is a B-spline surface's knot domain, a single patch's [0, 1]², or for a grid of
//! `rows × cols` patches [0, cols] × [0, rows] with patch (r, c) on [c, c + 1] × [r, r + 1]
//! ([`Trim::to_grid_space`] maps a B-spline surface's trim there when the surface is split into its
//! patches).
//!
//! ```
//! use glam::DVec3;
//! use ratbez_core::curve::RationalBezier;
//! use ratbez_core::patch::TensorPatch;
//! use ratbez_core::trim::Trim;
//!
//! // The unit square, and a hole [0.25, 0.75]²: three quarters of the area remain.
//! let square = |a: f64, b: f64| {
//!     let c = [DVec3::new(a, a, 0.0), DVec3::new(b, a, 0.0), DVec3::new(b, b, 0.0), DVec3::new(a, b, 0.0)];
//!     (0..4).map(|k| RationalBezier::polynomial(vec![c[k], c[(k + 1) % 4]]).unwrap()).collect::<Vec<_>>()
//! };
//! let trim = Trim::new(vec![square(0.0, 1.0), square(0.25, 0.75)]).unwrap();
//! let flat = TensorPatch::new(vec![vec![DVec3::ZERO, DVec3::Y], vec![DVec3::X, DVec3::new(1.0, 1.0, 0.0)]],
//!                             vec![vec![1.0; 2]; 2]).unwrap();
//! assert!((trim.region().area(&flat) - 0.75).abs() < 1e-12);
//! ```

mod area;
mod grid;
mod region;

pub use area::{AreaCell, AreaElement};
pub use grid::curve_to_grid_space;
pub use region::Region;

use glam::DVec3;

use crate::curve::{ParamCurve, RationalBezier};
use crate::error::{CoreError, Result};
use crate::path::ElementPath;

/// How far a loop's curves may be from meeting, relative to the size of the trim (its control points'
/// bounding box): files join pcurves to their own tolerances, and the region closes each loop anyway.
pub const LOOP_GAP: f64 = 1e-3;

/// The loops bounding a face, in its surface's parameter space.
#[derive(Debug, Clone, PartialEq)]
pub struct Trim {
    loops: Vec<Vec<RationalBezier>>,
}

impl Trim {
    /// A trim from its loops, each a chain of 2-D segments (z = 0) in order; see [`Trim::named`].
    pub fn new(loops: Vec<Vec<RationalBezier>>) -> Result<Trim> {
        Trim::named(loops, &ElementPath::element("trim"))
    }

    /// A trim from its loops; `path` names it in errors. Every loop has a segment, lies in the plane
    /// z = 0, and closes: each segment starts where the previous one ends and the last ends at the first's
    /// start, within [`LOOP_GAP`] of the trim's size.
    pub fn named(loops: Vec<Vec<RationalBezier>>, path: &ElementPath) -> Result<Trim> {
        let invalid = |k: usize, reason: String| CoreError::Invalid { path: path.entry("loops", k), reason };
        if loops.is_empty() {
            return Err(CoreError::Invalid { path: path.field("loops"), reason: "a trim needs a loop".into() });
        }
        let all = || loops.iter().flatten().flat_map(|s| s.points().iter().copied());
        let (lo, hi) = all().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| (a.min(p), b.max(p)));
        let gap = LOOP_GAP * (hi - lo).length();
        for (k, l) in loops.iter().enumerate() {
            if l.is_empty() {
                return Err(invalid(k, "a loop of no curves".into()));
            }
            if let Some(p) = l.iter().flat_map(|s| s.points()).find(|p| p.z != 0.0) {
                return Err(invalid(k, format!("a point off the (u, v) plane: z = {}", p.z)));
            }
            for j in 0..l.len() {
                let next = &l[(j + 1) % l.len()];
                let (end, start) = (l[j].points()[l[j].degree()], next.points()[0]);
                if end.distance(start) > gap {
                    let which =
                        if j + 1 == l.len() { "the loop does not close:".to_string() } else { format!("curve {j}") };
                    return Err(invalid(
                        k,
                        format!(
                            "{which} ends at ({}, {}), {} from the next curve's start",
                            end.x,
                            end.y,
                            end.distance(start)
                        ),
                    ));
                }
            }
        }
        Ok(Trim { loops })
    }

    /// The loops, each a chain of segments.
    pub fn loops(&self) -> &[Vec<RationalBezier>] {
        &self.loops
    }

    /// The bounding box of the loops' control points, [[u0, u1], [v0, v1]] (the loops lie inside it).
    pub fn bounds(&self) -> [[f64; 2]; 2] {
        let pts = || self.loops.iter().flatten().flat_map(|s| s.points().iter().copied());
        let (lo, hi) = pts().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| (a.min(p), b.max(p)));
        [[lo.x, hi.x], [lo.y, hi.y]]
    }

    /// The region as polygons: each loop flattened to within `REGION_TOL` of the trim's size.
    pub fn region(&self) -> Region {
        let [[u0, u1], [v0, v1]] = self.bounds();
        let tol = REGION_TOL * (u1 - u0).hypot(v1 - v0);
        Region::new(self.loops.iter().map(|l| flatten(l, tol)).collect())
    }
}

/// How closely [`Trim::region`] follows the loops, relative to the trim's size: areas come out to about
/// this relative accuracy.
pub const REGION_TOL: f64 = 1e-7;

/// A chain of segments as a polyline within `tol` of it (each segment bisected until the midpoint of every
/// piece is within `tol` of its chord), without the closing point.
fn flatten(chain: &[RationalBezier], tol: f64) -> Vec<glam::DVec2> {
    let mut out = Vec::new();
    for s in chain {
        out.push(s.eval(0.0).truncate());
        // A line segment is its own chord.
        if s.degree() > 1 {
            flatten_piece(s, 0.0, 1.0, s.eval(0.0), s.eval(1.0), tol, 0, &mut out);
        }
    }
    out
}

/// The points of `s` strictly between t0 and t1 (whose points are a and b), bisecting while the curve's
/// points at the quarter, middle and three-quarter parameters are off the chord by more than `tol`.
#[allow(clippy::too_many_arguments)]
fn flatten_piece(
    s: &RationalBezier,
    t0: f64,
    t1: f64,
    a: DVec3,
    b: DVec3,
    tol: f64,
    depth: usize,
    out: &mut Vec<glam::DVec2>,
) {
    let tm = 0.5 * (t0 + t1);
    let m = s.eval(tm);
    let off = |p: DVec3| distance_to_chord(p, a, b);
    let flat = [0.25, 0.75].iter().all(|f| off(s.eval(t0 + f * (t1 - t0))) <= tol) && off(m) <= tol;
    // Depth 2 at least: a segment can cross its chord at the midpoint and the quarters (an S curve).
    if depth >= 2 && (flat || depth >= 30) {
        return;
    }
    flatten_piece(s, t0, tm, a, m, tol, depth + 1, out);
    out.push(m.truncate());
    flatten_piece(s, tm, t1, m, b, tol, depth + 1, out);
}

fn distance_to_chord(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    if l2 == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(d) / l2).clamp(0.0, 1.0);
    p.distance(a + d * t)
}

#[cfg(test)]
mod tests;
