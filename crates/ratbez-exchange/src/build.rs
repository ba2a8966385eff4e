//! What an import found, assembled into a ratbez document, and the summary the CLI prints.

use ratbez_core::bspline::BSplineCurve;
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{
    BSplineDoc, BSplineSurfaceDoc, CriterionName, CurveDoc, Document, FairingSpec, PatchDoc, SegmentDoc,
    SurfaceCriterionName, SurfaceDoc, SurfaceFairingSpec, WeightBoundsSetting, DEFAULT_WEIGHT_BOUNDS, VERSION,
};
use ratbez_core::patch::TensorPatch;

use crate::error::Result;
use crate::nurbs::{NurbsCurve, NurbsSurface, PatchLayout};
use crate::pcurve::OnSurface;

/// An entity that was not imported, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// The entity as the format names it (`#12 OFFSET_SURFACE`, `IGES 120 at D17`, `DXF TEXT at line 80`).
    pub entity: String,
    /// Why it was skipped.
    pub reason: String,
}

/// The length unit of one part of a file: a STEP representation context (each has its own).
#[derive(Debug, Clone, PartialEq)]
pub struct ContextUnit {
    /// The context as the file names it (`#12 REPRESENTATION_CONTEXT '3D'`).
    pub context: String,
    /// The length unit, in words.
    pub unit: String,
    /// Millimetres per unit (applied to the coordinates in that context).
    pub scale: f64,
}

/// What an import read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImportReport {
    /// `STEP`, `IGES`, `DXF` or `SVG`.
    pub format: &'static str,
    /// The file's length unit, in words.
    pub unit: String,
    /// Millimetres per file unit (applied to every coordinate; in a STEP file with several contexts, the
    /// first context's, and `contexts` has each).
    pub scale: f64,
    /// STEP: the length unit of every representation context that assigns units, in file order.
    pub contexts: Vec<ContextUnit>,
    /// Curves made.
    pub curves: usize,
    /// Their segments (a B-spline's: its non-empty knot spans).
    pub segments: usize,
    /// How many of the curves are B-splines kept as such.
    pub bsplines: usize,
    /// How many of the surfaces are B-spline surfaces kept as such.
    pub bspline_surfaces: usize,
    /// Surfaces made.
    pub surfaces: usize,
    /// Their patches.
    pub patches: usize,
    /// How many surfaces are faces kept with their boundary loops (a `trim`).
    pub trimmed_faces: usize,
    /// How many of those faces' edges had no curve in (u, v) in the file: computed by point inversion.
    pub computed_pcurves: usize,
    /// Entities not imported.
    pub skipped: Vec<Skipped>,
    /// The `fairing` given to every imported curve ([`imported_curve_fairing`]).
    pub curve_fairing: Option<FairingSpec>,
    /// The `fairing` given to every imported surface ([`imported_surface_fairing`]).
    pub surface_fairing: Option<SurfaceFairingSpec>,
}

/// The fairing an imported curve gets: `stiffness-integral` (α = 0.8, β = 0.2) within the default weight
/// bounds, written out so the document says what applies. Measured on real files (docs/fairing.md,
/// "Defaults"): every segment of theirs reached an interior verified minimum under it, where the stiffness at
/// the ends drifted towards zero weights on 5 % of them (Remark 3.5c) and needed its bounds.
pub fn imported_curve_fairing() -> FairingSpec {
    let (lo, hi) = DEFAULT_WEIGHT_BOUNDS;
    FairingSpec {
        weight_bounds: Some(WeightBoundsSetting::Range(lo, hi)),
        ..FairingSpec::new(CriterionName::StiffnessIntegral)
    }
}

/// The fairing an imported surface gets: the plate criterion at the corners (jointly for a grid) with the
/// default bounds written out.
pub fn imported_surface_fairing() -> SurfaceFairingSpec {
    let (lo, hi) = DEFAULT_WEIGHT_BOUNDS;
    SurfaceFairingSpec {
        weight_bounds: Some(WeightBoundsSetting::Range(lo, hi)),
        ..SurfaceFairingSpec::new(SurfaceCriterionName::Plate)
    }
}

/// A document under construction.
#[derive(Debug, Default)]
pub struct Builder {
    doc: Option<Document>,
    /// The report so far.
    pub report: ImportReport,
}

impl Builder {
    /// An empty document for `format`.
    pub fn new(format: &'static str) -> Self {
        Builder {
            doc: Some(Document { ratbez: VERSION, curves: Vec::new(), surfaces: Vec::new() }),
            report: ImportReport { format, unit: "millimetre".into(), scale: 1.0, ..Default::default() },
        }
    }

    fn doc(&mut self) -> &mut Document {
        self.doc.get_or_insert_with(|| Document { ratbez: VERSION, curves: Vec::new(), surfaces: Vec::new() })
    }

    /// Note an entity that was not imported.
    pub fn skip(&mut self, entity: impl Into<String>, reason: impl Into<String>) {
        self.report.skipped.push(Skipped { entity: entity.into(), reason: reason.into() });
    }

    /// Bound the surface added last by `trim` (a face's loops in its (u, v)); false, changing nothing,
    /// where that surface is not one B-spline surface or one patch (one split into patches has another
    /// (u, v)).
    pub fn trim_last_surface(&mut self, trim: ratbez_core::document::TrimDoc) -> bool {
        let one = |s: &&mut SurfaceDoc| s.bspline.is_some() || (s.patches.len() == 1 && s.grid.is_none());
        let Some(s) = self.doc().surfaces.last_mut().filter(one) else { return false };
        s.trim = Some(trim);
        self.report.trimmed_faces += 1;
        true
    }

    /// Bound the surface just added (the B-spline surface `n`) by the trim `bound` finds on it (with how
    /// many of its curves were computed rather than read), or name `entity` in the report with why the
    /// face's boundary is not kept: the whole surface stands for the face then.
    pub fn bound_last_surface(
        &mut self,
        entity: String,
        n: &NurbsSurface,
        bound: impl FnOnce(&OnSurface) -> std::result::Result<(ratbez_core::document::TrimDoc, usize), String>,
    ) {
        let whole = |why: String| format!("imported as its whole surface: the face's boundary is not kept ({why})");
        let path = ratbez_core::ElementPath::element("face");
        let surface = match n.to_bspline(&path) {
            Ok(s) => s,
            Err(e) => return self.skip(entity, whole(e.to_string())),
        };
        // The trim checked here, so that a face whose loops do not close is named, not the document refused.
        match bound(&OnSurface::new(&surface))
            .and_then(|(t, c)| t.to_trim(&path).map(|_| (t, c)).map_err(|e| e.to_string()))
        {
            Ok((trim, computed)) => {
                if self.trim_last_surface(trim) {
                    self.report.computed_pcurves += computed;
                } else {
                    self.skip(entity, whole("its surface was split into patches".into()));
                }
            }
            Err(why) => self.skip(entity, whole(why)),
        }
    }

    /// How many curves and surfaces the document has so far.
    pub fn counts(&mut self) -> (usize, usize) {
        let d = self.doc();
        (d.curves.len(), d.surfaces.len())
    }

    /// Put the curves and surfaces added since `before` ([`Builder::counts`]) on `layer`.
    pub fn layer_since(&mut self, (curves, surfaces): (usize, usize), layer: &str) {
        let d = self.doc();
        d.curves.iter_mut().skip(curves).for_each(|c| c.layer = Some(layer.to_string()));
        d.surfaces.iter_mut().skip(surfaces).for_each(|s| s.layer = Some(layer.to_string()));
    }

    /// The CAD layer of the curve added last (formats with layers: DXF).
    pub fn on_layer(&mut self, layer: String) {
        if let Some(c) = self.doc().curves.last_mut() {
            c.layer = Some(layer);
        }
    }

    /// Add a curve of consecutive segments; closed when its ends meet.
    pub fn curve(&mut self, name: String, segments: Vec<RationalBezier>) {
        let closed = closes(&segments);
        self.report.curves += 1;
        self.report.segments += segments.len();
        let segments = segments.iter().map(segment_doc).collect();
        let fairing = imported_curve_fairing();
        self.report.curve_fairing.get_or_insert_with(|| fairing.clone());
        self.doc().curves.push(CurveDoc { name, closed, segments, bspline: None, fairing: Some(fairing), layer: None });
    }

    /// Add a B-spline curve as it is (its own knots, poles and weights: export writes it back the same), or
    /// as its Bézier segments where ratbez's B-spline refuses it (an interior knot of multiplicity p + 1,
    /// which breaks the curve apart); `what` names the entity in errors.
    pub fn nurbs_curve(&mut self, name: String, c: &NurbsCurve, what: &str) -> Result<()> {
        let b = match BSplineCurve::new(c.degree, c.knots.clone(), c.poles.clone(), c.weights.clone()) {
            Ok(b) => b,
            Err(_) => {
                let segs = c.to_segments(what)?;
                self.curve(name, segs);
                return Ok(());
            }
        };
        let segs = b.to_segments().map_err(|e| crate::error::ExchangeError::entity(what, e.to_string()))?;
        self.report.curves += 1;
        self.report.bsplines += 1;
        self.report.segments += segs.len();
        let fairing = imported_curve_fairing();
        self.report.curve_fairing.get_or_insert_with(|| fairing.clone());
        let bspline = Some(BSplineDoc::from_curve(&b, false));
        let closed = closes(&segs);
        self.doc().curves.push(CurveDoc {
            name,
            closed,
            segments: Vec::new(),
            bspline,
            fairing: Some(fairing),
            layer: None,
        });
        Ok(())
    }

    /// Add a B-spline surface as it is (its knots, net and weights: export writes it back the same), or as
    /// its exact patches where ratbez's B-spline surface refuses it; `what` names the entity in errors.
    pub fn nurbs_surface(&mut self, name: String, n: &NurbsSurface, reversed: bool, what: &str) -> Result<()> {
        n.validate(what)?;
        let path = ratbez_core::ElementPath::element("B-spline surface");
        let b = match n.to_bspline(&path) {
            Ok(b) => b,
            Err(_) => {
                let layout = n.to_patches(what)?;
                self.oriented_surface(name, layout, reversed);
                return Ok(());
            }
        };
        let (rows, cols, _) = b.to_patches().map_err(|e| crate::error::ExchangeError::entity(what, e.to_string()))?;
        self.report.surfaces += 1;
        self.report.bspline_surfaces += 1;
        self.report.patches += rows * cols;
        let fairing = imported_surface_fairing();
        self.report.surface_fairing.get_or_insert_with(|| fairing.clone());
        let bspline = Some(BSplineSurfaceDoc::from_surface(&b));
        let doc = SurfaceDoc {
            name,
            patches: Vec::new(),
            bspline,
            grid: None,
            fairing: Some(fairing),
            reversed,
            layer: None,
            trim: None,
        };
        self.doc().surfaces.push(doc);
        Ok(())
    }

    /// Add a surface: a grid of patches (one patch: no grid).
    pub fn surface(&mut self, name: String, layout: PatchLayout) {
        self.oriented_surface(name, layout, false);
    }

    /// Add a surface whose outward side is against its parametrisation where `reversed`.
    pub fn oriented_surface(&mut self, name: String, layout: PatchLayout, reversed: bool) {
        self.report.surfaces += 1;
        self.report.patches += layout.patches.len();
        let grid = (layout.patches.len() > 1).then_some([layout.rows, layout.cols]);
        let patches = layout.patches.iter().map(tensor_doc).collect();
        let fairing = imported_surface_fairing();
        self.report.surface_fairing.get_or_insert_with(|| fairing.clone());
        self.doc().surfaces.push(SurfaceDoc {
            name,
            patches,
            bspline: None,
            grid,
            fairing: Some(fairing),
            reversed,
            layer: None,
            trim: None,
        });
    }

    /// The document, validated as a whole (every reader's result passes the document's own checks).
    pub fn finish(mut self) -> Result<(Document, ImportReport)> {
        let doc =
            self.doc.take().unwrap_or_else(|| Document { ratbez: VERSION, curves: Vec::new(), surfaces: Vec::new() });
        doc.validate()?;
        Ok((doc, self.report))
    }
}

/// The segment as the document writes it (3-D points, its interval).
pub fn segment_doc(s: &RationalBezier) -> SegmentDoc {
    SegmentDoc {
        points: s.points().iter().map(|p| p.to_array().to_vec()).collect(),
        weights: s.weights().to_vec(),
        interval: Some(s.interval()),
    }
}

/// The patch as the document writes it.
pub fn tensor_doc(t: &TensorPatch) -> PatchDoc {
    let (n, m) = t.degree();
    PatchDoc::Tensor {
        points: (0..=n).map(|i| (0..=m).map(|j| t.point(i, j).to_array().to_vec()).collect()).collect(),
        weights: t.weight_rows(),
    }
}

/// Whether the last point of the run is its first (relative 1e-12 of its size): a closed curve.
fn closes(segs: &[RationalBezier]) -> bool {
    let (Some(a), Some(b)) = (segs.first(), segs.last()) else { return false };
    let size = segs.iter().flat_map(|s| s.points()).fold(0.0f64, |m, p| m.max(p.abs().max_element())).max(1e-300);
    segs.len() > 1 && a.points()[0].distance(b.points()[b.degree()]) <= 1e-12 * size
}
