//! The ratbez document, version 1 (JSON, serde), and its validation into core types.
//!
//! ```json
//! { "ratbez": 1,
//!   "curves": [ { "name": "fig14", "closed": false,
//!                 "segments": [ { "points": [[0,0,0],[0,1,1.2],[0,2,0.8],[0,3,1],[0,4,0]],
//!                                 "weights": [1,1,1,1,1], "interval": [0.0, 1.0] } ],
//!                 "fairing": { "criterion": "stiffness", "alpha": 0.8, "beta": 0.2 } } ],
//!   "surfaces": [ ] }
//! ```
//! A curve holds either `segments` or one `bspline` (a rational B-spline kept as such, with its own knots:
//! `{ "degree": 3, "knots": [0,0,0,0,0.5,1,1,1,1], "points": [...], "weights": [...] }`); everything that
//! reads a curve as a composite sees a B-spline's exact Bézier segments.
//! Unknown fields anywhere are errors naming the field. The model keeps exactly what the file said (2-D
//! points stay 2-D, absent intervals stay absent) so that open → save writes the same document back.

mod criterion;
mod fairing;
mod io;
pub mod json_format;
mod parse_parallel;
mod surface;
mod trim;

pub use criterion::{Criterion, Fairing};
pub use fairing::{At, Continuity, CriterionName, FairingSpec, WeightBoundsSetting, DEFAULT_WEIGHT_BOUNDS};
pub use io::{
    read_document, read_document_built, read_document_limited, save_atomic, save_atomic_bytes, save_atomic_with,
};
pub use surface::{BSplineSurfaceDoc, Patch, PatchDoc, Surface, SurfaceCriterionName, SurfaceDoc, SurfaceFairingSpec};
pub use trim::{shared_edges, SharedEdge, TrimCurveDoc, TrimDoc, UvEvaluator};

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::bspline::BSplineCurve;
use crate::curve::{CompositeCurve, RationalBezier};
use crate::error::{CoreError, Result};
use crate::path::ElementPath;

/// The document version this library reads and writes.
pub const VERSION: u32 = 1;

/// A whole document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Document {
    /// Format version; must be 1.
    pub ratbez: u32,
    #[serde(default)]
    /// The curves.
    pub curves: Vec<CurveDoc>,
    #[serde(default)]
    /// The surfaces (none by default).
    pub surfaces: Vec<SurfaceDoc>,
}

/// One (composite) curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveDoc {
    /// A name for messages and the editor.
    pub name: String,
    #[serde(default)]
    /// The last segment ends where the first starts.
    pub closed: bool,
    /// The segments, each starting where the previous ends (none for a B-spline curve).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<SegmentDoc>,
    /// The curve as one rational B-spline, instead of segments.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bspline: Option<BSplineDoc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// The criterion the curve is faired with, if any.
    pub fairing: Option<FairingSpec>,
    /// The CAD layer the curve is on (DXF reads and writes it), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer: Option<String>,
}

/// One rational Bézier segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentDoc {
    /// Control points, `[x, y]` or `[x, y, z]`.
    pub points: Vec<Vec<f64>>,
    /// One weight per point, finite and > 0.
    pub weights: Vec<f64>,
    /// Parameter interval; default [i, i+1] for segment i.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "interval_field")]
    pub interval: Option<[f64; 2]>,
}

/// A rational B-spline curve: `points.len() + degree + 1` knots, one weight per point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BSplineDoc {
    /// The degree p ≥ 1.
    pub degree: usize,
    /// The knot vector, non-decreasing, multiplicities written out.
    pub knots: Vec<f64>,
    /// Control points, `[x, y]` or `[x, y, z]`.
    pub points: Vec<Vec<f64>>,
    /// One weight per point, finite and > 0.
    pub weights: Vec<f64>,
}

impl BSplineDoc {
    /// Validate into a [`BSplineCurve`]; `path` names it in errors (`curves[0] "c".bspline`).
    pub fn to_curve(&self, path: &ElementPath) -> Result<BSplineCurve> {
        let points =
            self.points.iter().enumerate().map(|(k, p)| point3_at(p, || path.point(k))).collect::<Result<Vec<_>>>()?;
        BSplineCurve::named(self.degree, self.knots.clone(), points, self.weights.clone(), path)
    }

    /// The number of non-empty knot spans of the domain (its Bézier segments), before validation.
    pub fn span_count(&self) -> usize {
        let (p, n) = (self.degree, self.points.len());
        match self.knots.get(p..=n) {
            Some(k) => k.windows(2).filter(|w| w[1] > w[0]).count(),
            None => 0,
        }
    }

    /// The document form of `curve`, its points written `[x, y]` where `planar` (z = 0 throughout).
    pub fn from_curve(curve: &BSplineCurve, planar: bool) -> BSplineDoc {
        let points = curve.points().iter().map(|q| if planar { vec![q.x, q.y] } else { vec![q.x, q.y, q.z] }).collect();
        BSplineDoc { degree: curve.degree(), knots: curve.knots().to_vec(), points, weights: curve.weights().to_vec() }
    }
}

impl Document {
    /// Parse and validate a document: syntax and field names (serde), then every value (version, points,
    /// weights, intervals, junctions, closedness, fairing settings). The error names the element.
    pub fn from_json(text: &str) -> Result<Document> {
        if text.len() as u64 > crate::limits::MAX_DOCUMENT_BYTES {
            return Err(CoreError::parse(format!(
                "the document is larger than {} MiB, the largest document ratbez reads",
                crate::limits::MAX_DOCUMENT_BYTES >> 20
            )));
        }
        Document::from_slice(text.as_bytes())
    }

    /// Indented JSON, arrays of numbers on one line ([`json_format`]).
    pub fn to_json(&self) -> String {
        json_format::to_string(self).expect("a document always serialises")
    }

    /// [`Document::to_json`] written to `w` as it is serialised (a large document is never one string).
    pub fn write_json(&self, w: &mut (impl std::io::Write + ?Sized)) -> std::io::Result<()> {
        json_format::to_writer(w, self).map_err(std::io::Error::from)
    }

    /// Check every value; `from_json` calls this.
    pub fn validate(&self) -> Result<()> {
        self.build().map(drop)
    }

    /// Check every value, keeping the curves and surfaces built doing so (a batch job then does not build
    /// them a second time).
    pub fn build(&self) -> Result<Built> {
        if self.ratbez != VERSION {
            return Err(CoreError::Invalid {
                path: ElementPath::default().field("\"ratbez\" (the version field)"),
                reason: format!("unsupported document version {} (this ratbez reads version {VERSION})", self.ratbez),
            });
        }
        let surfaces =
            self.surfaces.iter().enumerate().map(|(i, s)| s.to_surface(&surface_path(i, s))).collect::<Result<_>>()?;
        let mut curves = Vec::with_capacity(self.curves.len());
        for (i, c) in self.curves.iter().enumerate() {
            curves.push(c.to_composite(&curve_path(i, c))?);
            if let Some(f) = &c.fairing {
                f.validate(&curve_path(i, c).field("fairing"), c)?;
            }
        }
        Ok(Built { curves, surfaces })
    }

    /// Curve `i` as a validated [`CompositeCurve`].
    pub fn composite(&self, i: usize) -> Result<CompositeCurve> {
        let c = self.curves.get(i).ok_or_else(|| CoreError::NoSuchElement {
            what: ElementPath::default().entry("curves", i),
            kind: "curve",
        })?;
        c.to_composite(&curve_path(i, c))
    }

    /// Every `bspline` curve replaced by its exact Bézier segments (each on its knot span) and every
    /// `bspline` surface by its exact grid of patches, for tools that want segments and patches only;
    /// returns how many elements were split. Nothing else changes.
    pub fn split_bsplines(&mut self) -> Result<usize> {
        let mut split = 0;
        for i in 0..self.surfaces.len() {
            let path = surface_path(i, &self.surfaces[i]);
            let Some(b) = self.surfaces[i].to_bspline(&path)? else { continue };
            let (rows, cols, patches) = b.to_patches()?;
            let spans = [0, 1].map(|d| b.spans(d).into_iter().map(|(_, r)| r).collect::<Vec<_>>());
            let trim = self.surfaces[i].trim_in_grid_space(&path, [&spans[0], &spans[1]])?;
            let s = &mut self.surfaces[i];
            s.trim = trim;
            s.patches = patches
                .iter()
                .map(|t| {
                    let (n, m) = t.degree();
                    let points =
                        (0..=n).map(|i| (0..=m).map(|j| t.point(i, j).to_array().to_vec()).collect()).collect();
                    PatchDoc::Tensor { points, weights: t.weight_rows() }
                })
                .collect();
            s.grid = (patches.len() > 1).then_some([rows, cols]);
            s.bspline = None;
            split += 1;
        }
        for i in 0..self.curves.len() {
            let path = curve_path(i, &self.curves[i]);
            let Some(b) = self.curves[i].to_bspline(&path)? else { continue };
            let planar = self.curves[i].bspline.as_ref().is_some_and(|d| d.points.iter().all(|p| p.len() == 2));
            let coords = |q: DVec3| if planar { vec![q.x, q.y] } else { q.to_array().to_vec() };
            let segments = b.to_segments()?;
            self.curves[i].segments = segments
                .iter()
                .map(|s| SegmentDoc {
                    points: s.points().iter().map(|&q| coords(q)).collect(),
                    weights: s.weights().to_vec(),
                    interval: Some(s.interval()),
                })
                .collect();
            self.curves[i].bspline = None;
            split += 1;
        }
        Ok(split)
    }

    /// Surface `i`, validated.
    pub fn surface(&self, i: usize) -> Result<Surface> {
        let s = self.surfaces.get(i).ok_or_else(|| CoreError::NoSuchElement {
            what: ElementPath::default().entry("surfaces", i),
            kind: "surface",
        })?;
        s.to_surface(&surface_path(i, s))
    }
}

/// A document's curves and surfaces as [`Document::build`] made them, in document order.
#[derive(Debug, Clone)]
pub struct Built {
    /// `curves[i]` validated.
    pub curves: Vec<CompositeCurve>,
    /// `surfaces[i]` validated.
    pub surfaces: Vec<Surface>,
}

/// `surfaces[i] "name"`: how errors name a surface (the name quoted with control characters escaped).
pub fn surface_path(i: usize, s: &SurfaceDoc) -> ElementPath {
    ElementPath::surface(i, &s.name)
}

/// `curves[i] "name"`: how errors name a curve.
pub fn curve_path(i: usize, c: &CurveDoc) -> ElementPath {
    ElementPath::curve(i, &c.name)
}

/// A name as it may be printed to a terminal: in double quotes, with quotes, backslashes and control
/// characters (ESC, CR, LF, …) escaped, so a document cannot move the cursor or fake a line of output.
pub fn quoted(name: &str) -> String {
    format!("{name:?}")
}

/// `interval` is exactly two numbers; a clearer message than serde's for any other length.
fn interval_field<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Option<[f64; 2]>, D::Error> {
    let v: Vec<f64> = Vec::deserialize(d)?;
    match v[..] {
        [u0, u1] => Ok(Some([u0, u1])),
        _ => Err(serde::de::Error::custom(format!(
            "an interval is two numbers [u0, u1], got {} number{}",
            v.len(),
            if v.len() == 1 { "" } else { "s" }
        ))),
    }
}

impl CurveDoc {
    /// The curve's B-spline, validated, or `None` for a curve of segments; `path` names the curve.
    pub fn to_bspline(&self, path: &ElementPath) -> Result<Option<BSplineCurve>> {
        let Some(b) = &self.bspline else { return Ok(None) };
        if !self.segments.is_empty() {
            return Err(CoreError::Invalid {
                path: path.clone(),
                reason: "a curve has either \"segments\" or a \"bspline\", not both".into(),
            });
        }
        b.to_curve(&path.field("bspline")).map(Some)
    }

    /// Validate into a composite curve (a B-spline's exact Bézier segments); `path` names the curve in
    /// errors.
    pub fn to_composite(&self, path: &ElementPath) -> Result<CompositeCurve> {
        if let Some(b) = self.to_bspline(path)? {
            return CompositeCurve::named(b.to_segments()?, self.closed, path);
        }
        // On rayon's pool for long curves: building the segments is a large part of reading them.
        let segs =
            crate::parallel::in_order(self.segments.len(), |j| self.segments[j].to_segment(j, &path.segment(j)))?;
        CompositeCurve::named(segs, self.closed, path)
    }
}

impl SegmentDoc {
    /// Validate segment `index` into a [`RationalBezier`].
    pub fn to_segment(&self, index: usize, path: &ElementPath) -> Result<RationalBezier> {
        let points =
            self.points.iter().enumerate().map(|(k, p)| point3_at(p, || path.point(k))).collect::<Result<Vec<_>>>()?;
        let interval = self.interval.unwrap_or([index as f64, index as f64 + 1.0]);
        RationalBezier::named(points, self.weights.clone(), interval, path)
    }
}

/// `[x, y]` (z = 0) or `[x, y, z]`, finite.
pub fn point3(p: &[f64], path: &ElementPath) -> Result<DVec3> {
    point3_at(p, || path.clone())
}

/// [`point3`] with the path built only for an error (validation runs per point on every edit).
pub(crate) fn point3_at(p: &[f64], path: impl FnOnce() -> ElementPath) -> Result<DVec3> {
    let v = match p {
        [x, y] => DVec3::new(*x, *y, 0.0),
        [x, y, z] => DVec3::new(*x, *y, *z),
        _ => {
            return Err(CoreError::Invalid {
                path: path(),
                reason: format!("a point has 2 or 3 coordinates, got {}", p.len()),
            })
        }
    };
    if !v.is_finite() {
        return Err(CoreError::NonFinitePoint { what: path() });
    }
    Ok(v)
}
