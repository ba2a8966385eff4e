//! A surface's `trim`: the face's boundary loops in the surface's (u, v) parameter space.
//!
//! ```json
//! "trim": { "loops": [
//!     [ { "bspline": { "degree": 1, "knots": [0,0,1,1], "points": [[0,0],[1,0]], "weights": [1,1] } },
//!       { "segments": [ { "points": [[1,0],[1,1],[0,1]], "weights": [1,0.5,1] } ] },
//!       { "segments": [ { "points": [[0,1],[0,0]], "weights": [1,1] } ] } ] ] }
//! ```
//! Each loop is a chain of curves, each a 2-D `bspline` or `segments`, every curve starting where the
//! previous one ends, the last ending at the first's start. The region is inside an odd number of loops
//! (an outer loop and its holes). (u, v) is the B-spline surface's knot domain; for patches see
//! [`crate::trim`].

use serde::{Deserialize, Serialize};

use super::{BSplineDoc, SegmentDoc, SurfaceDoc};
use crate::curve::RationalBezier;
use crate::error::{CoreError, Result};
use crate::path::ElementPath;
use crate::trim::Trim;

/// The loops bounding a face.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimDoc {
    /// The loops, each a chain of curves in (u, v).
    pub loops: Vec<Vec<TrimCurveDoc>>,
}

/// One curve of a loop: segments or one B-spline, with 2-D points (u, v).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimCurveDoc {
    /// The curve's segments (none for a B-spline).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<SegmentDoc>,
    /// The curve as one rational B-spline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bspline: Option<BSplineDoc>,
}

impl TrimDoc {
    /// The document form of a trim, one trim curve per segment.
    pub fn from_trim(trim: &Trim) -> TrimDoc {
        let edges: Vec<Vec<Vec<RationalBezier>>> =
            trim.loops().iter().map(|l| l.iter().map(|s| vec![s.clone()]).collect()).collect();
        TrimDoc::from_edges(&edges)
    }

    /// The document form of loops of edges, each edge's (u, v) curve a chain of segments (one trim curve
    /// per edge, as a face's edges are).
    pub fn from_edges(loops: &[Vec<Vec<RationalBezier>>]) -> TrimDoc {
        let curve = |segs: &Vec<RationalBezier>| TrimCurveDoc {
            segments: segs
                .iter()
                .map(|s| SegmentDoc {
                    points: s.points().iter().map(|p| vec![p.x, p.y]).collect(),
                    weights: s.weights().to_vec(),
                    interval: None,
                })
                .collect(),
            bspline: None,
        };
        TrimDoc { loops: loops.iter().map(|l| l.iter().map(curve).collect()).collect() }
    }

    /// Validate into a [`Trim`]; `path` names it in errors (`surfaces[0] "s".trim`).
    pub fn to_trim(&self, path: &ElementPath) -> Result<Trim> {
        let loops = self.edges(path)?.into_iter().map(|l| l.into_iter().flatten().collect()).collect();
        Trim::named(loops, path)
    }

    /// Each loop's curves as chains of segments, in the loop's order (before the loops are checked to
    /// close: [`TrimDoc::to_trim`] does that).
    pub fn edges(&self, path: &ElementPath) -> Result<Vec<Vec<Vec<RationalBezier>>>> {
        let mut loops = Vec::with_capacity(self.loops.len());
        for (k, l) in self.loops.iter().enumerate() {
            let lp = path.entry("loops", k);
            let mut edges = Vec::with_capacity(l.len());
            for (j, c) in l.iter().enumerate() {
                let cp = lp.index(j);
                edges.push(match (&c.bspline, c.segments.is_empty()) {
                    (Some(b), true) => b.to_curve(&cp.field("bspline"))?.to_segments()?,
                    (None, false) => c
                        .segments
                        .iter()
                        .enumerate()
                        .map(|(i, s)| s.to_segment(i, &cp.segment(i)))
                        .collect::<Result<Vec<_>>>()?,
                    _ => {
                        return Err(CoreError::Invalid {
                            path: cp,
                            reason: "a trim curve has either \"segments\" or a \"bspline\"".into(),
                        })
                    }
                });
            }
            loops.push(edges);
        }
        Ok(loops)
    }
}

impl SurfaceDoc {
    /// The surface's trim, validated, or `None` for an untrimmed surface. A trim needs a surface with a
    /// (u, v) parameter space: a B-spline or tensor-product patches (not triangles).
    pub fn to_trim(&self, path: &ElementPath) -> Result<Option<Trim>> {
        let Some(t) = &self.trim else { return Ok(None) };
        if self.bspline.is_none() && self.patches.iter().any(|p| matches!(p, super::PatchDoc::Triangle { .. })) {
            return Err(CoreError::Invalid {
                path: path.field("trim"),
                reason: "a trim bounds a region of (u, v): triangular patches have none".into(),
            });
        }
        if self.bspline.is_none() && self.patches.len() > 1 && self.grid.is_none() {
            return Err(CoreError::Invalid {
                path: path.field("trim"),
                reason: "a trim of several patches needs their \"grid\" (its (u, v) is the grid's)".into(),
            });
        }
        t.to_trim(&path.field("trim")).map(Some)
    }
}

impl SurfaceDoc {
    /// The face's area: ∫∫ ‖Xu × Xv‖ over its trim, or over the whole surface when it has none; `None` for
    /// a surface with triangular patches (no (u, v) rectangle to integrate over).
    pub fn area(&self, path: &ElementPath) -> Result<Option<f64>> {
        use crate::trim::AreaElement;
        let trim = self.to_trim(path)?.map(|t| t.region());
        let of = |s: &dyn Fn(&crate::trim::Region) -> f64, whole: f64| trim.as_ref().map_or(whole, s);
        if let Some(b) = self.to_bspline(path)? {
            return Ok(Some(of(&|r| r.area(&b), b.area())));
        }
        let surface = self.to_surface(path)?;
        if let Some(g) = &surface.grid {
            return Ok(Some(of(&|r| r.area(g), g.area())));
        }
        match &surface.patches[..] {
            [super::Patch::Tensor(t)] => Ok(Some(of(&|r| r.area(t), t.area()))),
            patches if patches.iter().all(|p| matches!(p, super::Patch::Tensor(_))) => {
                Ok(Some(patches.iter().map(|p| if let super::Patch::Tensor(t) = p { t.area() } else { 0.0 }).sum()))
            }
            _ => Ok(None),
        }
    }
}
