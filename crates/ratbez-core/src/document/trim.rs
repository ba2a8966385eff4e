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
    /// The CAD file's edge this curve bounds the face along (STEP: `#id` of its EDGE_CURVE): faces whose
    /// curves name the same edge met there in the file (`analyse` reports how far apart they are now).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<String>,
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
            edge: None,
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

impl SurfaceDoc {
    /// The trim of this B-spline surface (non-empty spans `spans`) in its patch grid's (u, v), each curve
    /// keeping its edge; `None` without a trim.
    pub(crate) fn trim_in_grid_space(&self, path: &ElementPath, spans: [&[[f64; 2]]; 2]) -> Result<Option<TrimDoc>> {
        let Some(t) = &self.trim else { return Ok(None) };
        let tp = path.field("trim");
        t.to_trim(&tp)?;
        let moved = t
            .edges(&tp)?
            .iter()
            .map(|l| l.iter().map(|c| crate::trim::curve_to_grid_space(c, spans)).collect::<Result<Vec<_>>>())
            .collect::<Result<Vec<_>>>()?;
        let mut doc = TrimDoc::from_edges(&moved);
        for (l, old) in doc.loops.iter_mut().zip(&t.loops) {
            for (c, o) in l.iter_mut().zip(old) {
                c.edge.clone_from(&o.edge);
            }
        }
        doc.to_trim(&tp)?;
        Ok(Some(doc))
    }

    /// S(u, v) over the trim's parameter space (a B-spline's knot domain, a patch's or a grid's (u, v));
    /// `None` for triangles.
    pub fn uv_evaluator(&self, path: &ElementPath) -> Result<Option<UvEvaluator>> {
        if let Some(b) = self.to_bspline(path)? {
            return Ok(Some(Box::new(move |p| b.partials(p.x, p.y)[0])));
        }
        let surface = self.to_surface(path)?;
        if let Some(g) = surface.grid {
            let (rows, cols) = (g.rows(), g.cols());
            return Ok(Some(Box::new(move |p: glam::DVec2| {
                let (c, r) =
                    ((p.x.floor().max(0.0) as usize).min(cols - 1), (p.y.floor().max(0.0) as usize).min(rows - 1));
                g.patches()[r * cols + c].eval(p.x - c as f64, p.y - r as f64)
            })));
        }
        match surface.patches.into_iter().next() {
            Some(super::Patch::Tensor(t)) => Ok(Some(Box::new(move |p: glam::DVec2| t.eval(p.x, p.y)))),
            _ => Ok(None),
        }
    }
}

/// A surface's point at (u, v) of its trim's parameter space.
pub type UvEvaluator = Box<dyn Fn(glam::DVec2) -> glam::DVec3>;

/// Two faces that met along an edge of the CAD file, and how far apart their boundaries are there now.
#[derive(Debug, Clone, PartialEq)]
pub struct SharedEdge {
    /// The file's edge (`#id`).
    pub edge: String,
    /// The two surfaces (document indices).
    pub surfaces: [usize; 2],
    /// The largest distance from a point of the first face's boundary along the edge to the second's.
    pub gap: f64,
}

/// Every edge two trimmed surfaces of `doc` name: the gap between the two faces along it, each surface
/// as it is now (fairing moves a face's boundary with its surface; the file's faces met to its tolerance).
pub fn shared_edges(doc: &super::Document) -> Result<Vec<SharedEdge>> {
    let mut by_edge: std::collections::BTreeMap<&str, Vec<(usize, Vec<RationalBezier>)>> = Default::default();
    let mut evals = Vec::with_capacity(doc.surfaces.len());
    for (i, s) in doc.surfaces.iter().enumerate() {
        let path = super::surface_path(i, s);
        evals.push(s.uv_evaluator(&path)?);
        let Some(t) = &s.trim else { continue };
        let edges = t.edges(&path.field("trim"))?;
        for (l, el) in t.loops.iter().zip(edges) {
            for (c, segs) in l.iter().zip(el) {
                if let Some(e) = &c.edge {
                    by_edge.entry(e).or_default().push((i, segs));
                }
            }
        }
    }
    let mut out = Vec::new();
    for (edge, uses) in by_edge {
        let [(a, ca), (b, cb)] = match &uses[..] {
            [x, y] if x.0 != y.0 => [x, y],
            _ => continue,
        };
        let (Some(fa), Some(fb)) = (&evals[*a], &evals[*b]) else { continue };
        let sample = |f: &dyn Fn(glam::DVec2) -> glam::DVec3, segs: &[RationalBezier], n: usize| -> Vec<glam::DVec3> {
            use crate::curve::ParamCurve;
            segs.iter().flat_map(|s| (0..=n).map(move |k| f(s.eval(k as f64 / n as f64).truncate()))).collect()
        };
        let (pa, pb) = (sample(&**fa, ca, 8), sample(&**fb, cb, 64));
        let gap = pa.iter().map(|p| distance_to_polyline(*p, &pb)).fold(0.0, f64::max);
        out.push(SharedEdge { edge: edge.to_string(), surfaces: [*a, *b], gap });
    }
    Ok(out)
}

fn distance_to_polyline(p: glam::DVec3, line: &[glam::DVec3]) -> f64 {
    line.windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let t =
                if d.length_squared() > 0.0 { ((p - w[0]).dot(d) / d.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
            p.distance(w[0] + d * t)
        })
        .fold(f64::INFINITY, f64::min)
}
