//! Fairing a whole document: every curve and surface by its own `fairing` settings, verified minima written
//! back, every other element kept as it was and reported with why.
//!
//! ```
//! use ratbez_opt::prelude::*;
//!
//! let doc = Document::from_json(r#"{"ratbez": 1, "curves": [{"name": "c", "segments": [
//!     {"points": [[0, 0], [1, 2], [3, 2], [4, 0]], "weights": [1, 3, 0.2, 1]}]}]}"#)?;
//! let (faired, report) = doc.fair(&SolveOptions::default())?;
//! assert!(report.all_verified());
//! assert!(report.curves[0].segments[0].after < report.curves[0].segments[0].before);
//! assert_ne!(faired.curves[0].segments[0].weights, doc.curves[0].segments[0].weights);
//! # Ok::<(), OptError>(())
//! ```

use ratbez_core::document::{
    curve_path, surface_path, Built, Continuity, CriterionName, Document, FairingSpec, Patch, SurfaceCriterionName,
};
use ratbez_core::ElementPath;

use crate::bspline::{energy_bspline, energy_bspline_surface, fair_bspline, fair_bspline_surface};
use crate::curve::{fair_curve_g2, JointReport};
use crate::error::{check_finite, Result};
use crate::fair::{energy_curve_each, fair_curve_observed};
use crate::report::{FairingReport, Outcome};
use crate::solve::SolveOptions;
use crate::surface::{default_spec, energy_surface_each, fair_surface};

/// The settings of curve `i`: its `fairing` object, or `stiffness` with its defaults where it has none.
pub fn curve_spec(doc: &Document, i: usize) -> FairingSpec {
    doc.curves[i].fairing.clone().unwrap_or_else(|| FairingSpec::new(CriterionName::Stiffness))
}

/// The criterion of each patch of surface `i`: the surface's, or each patch's default.
pub fn surface_criteria(doc: &Document, i: usize, patches: &[Patch]) -> Vec<SurfaceCriterionName> {
    let own = doc.surfaces[i].fairing.as_ref().map(|f| f.criterion);
    patches.iter().map(|p| own.unwrap_or_else(|| default_spec(p).criterion)).collect()
}

/// What fairing a document did, element by element, in document order.
#[derive(Debug, Clone)]
pub struct DocumentReport {
    /// Per curve.
    pub curves: Vec<CurveFairing>,
    /// Per surface.
    pub surfaces: Vec<SurfaceFairing>,
}

/// What fairing did to one curve.
#[derive(Debug, Clone)]
pub struct CurveFairing {
    /// Where the curve is in the document (for messages).
    pub path: ElementPath,
    /// The curve's name.
    pub name: String,
    /// The criterion it was faired by.
    pub criterion: CriterionName,
    /// Per segment: the weights written (or kept) and the values of the criterion (none for a B-spline).
    pub segments: Vec<FairingReport>,
    /// Per joint, with `continuity: "G2"`; empty otherwise.
    pub joints: Vec<JointReport>,
    /// A B-spline curve's report: its own weights, all of them, faired together.
    pub bspline: Option<FairingReport>,
}

/// What fairing did to one surface.
#[derive(Debug, Clone)]
pub struct SurfaceFairing {
    /// Where the surface is in the document.
    pub path: ElementPath,
    /// The surface's name.
    pub name: String,
    /// The criterion of each patch.
    pub criteria: Vec<SurfaceCriterionName>,
    /// Per patch, its weights flat (row by row for tensor patches); none for a B-spline surface.
    pub patches: Vec<FairingReport>,
    /// A B-spline surface's report: its own weights (row-major), faired together.
    pub bspline: Option<FairingReport>,
}

impl DocumentReport {
    /// Every element that did not reach a verified minimum (and kept its weights), with its report; an
    /// element left alone because the criterion does not apply to it is not one of them.
    pub fn kept(&self) -> impl Iterator<Item = (ElementPath, &FairingReport)> {
        let curves = self.curves.iter().flat_map(|c| {
            let own = c.bspline.iter().map(|r| (c.path.field("bspline"), r));
            c.segments.iter().enumerate().map(|(j, r)| (c.path.segment(j), r)).chain(own)
        });
        let surfaces = self.surfaces.iter().flat_map(|s| {
            let own = s.bspline.iter().map(|r| (s.path.field("bspline"), r));
            s.patches.iter().enumerate().map(|(k, r)| (s.path.patch(k), r)).chain(own)
        });
        curves.chain(surfaces).filter(|(_, r)| !r.is_verified_minimum())
    }

    /// Whether every element reached a verified minimum (or had nothing to fair).
    pub fn all_verified(&self) -> bool {
        self.kept().next().is_none()
    }
}

/// The criterion's value on each element of a document with its current weights, or why it has none.
#[derive(Debug, Clone)]
pub struct DocumentEnergy {
    /// Per curve.
    pub curves: Vec<CurveEnergy>,
    /// Per surface.
    pub surfaces: Vec<SurfaceEnergy>,
}

/// The criterion on one curve's segments: per segment its value, or why the criterion does not apply.
#[derive(Debug, Clone)]
pub struct CurveEnergy {
    /// The curve's name.
    pub name: String,
    /// Its criterion.
    pub criterion: CriterionName,
    /// Per segment (one value for a B-spline curve).
    pub values: Vec<std::result::Result<f64, String>>,
    /// Whether the curve is a B-spline (its one value is the whole curve's).
    pub bspline: bool,
}

/// The criterion on one surface's patches: per patch its value, or why there is none.
#[derive(Debug, Clone)]
pub struct SurfaceEnergy {
    /// The surface's name.
    pub name: String,
    /// The criterion of each patch.
    pub criteria: Vec<SurfaceCriterionName>,
    /// Per patch (one value for a B-spline surface).
    pub values: Vec<std::result::Result<f64, String>>,
    /// Whether the surface is a B-spline surface (its one value is the whole surface's).
    pub bspline: bool,
}

/// Fairing and energy on a whole [`Document`].
pub trait DocumentFairing {
    /// The document with every verified minimum's weights written, and what was done to each element.
    fn fair(&self, opts: &SolveOptions) -> Result<(Document, DocumentReport)>;
    /// The criterion on every element with its current weights.
    fn energy(&self) -> Result<DocumentEnergy>;
}

impl DocumentFairing for Document {
    fn fair(&self, opts: &SolveOptions) -> Result<(Document, DocumentReport)> {
        let built = self.build()?;
        let mut doc = self.clone();
        let report = fair_document(&mut doc, &built, opts, &|_| {})?;
        Ok((doc, report))
    }

    fn energy(&self) -> Result<DocumentEnergy> {
        energy_document(self, &self.build()?)
    }
}

/// The criterion on every element of `doc`, `built` what reading it built of it.
pub fn energy_document(doc: &Document, built: &Built) -> Result<DocumentEnergy> {
    let mut curves = Vec::new();
    for (i, composite) in built.curves.iter().enumerate() {
        let spec = curve_spec(doc, i);
        let path = curve_path(i, &doc.curves[i]);
        let bspline = doc.curves[i].to_bspline(&path)?;
        let values = match &bspline {
            Some(b) => vec![match energy_bspline(b, &spec, &path.field("bspline")) {
                Err(e) if e.not_applicable().is_some() => Err(e.not_applicable().unwrap_or_default().to_string()),
                v => Ok(v?),
            }],
            None => energy_curve_each(composite, &spec, &path)?,
        };
        let bspline = bspline.is_some();
        curves.push(CurveEnergy { name: doc.curves[i].name.clone(), criterion: spec.criterion, values, bspline });
    }
    let mut surfaces = Vec::new();
    for (i, s) in built.surfaces.iter().enumerate() {
        let path = surface_path(i, &doc.surfaces[i]);
        if let Some(b) = doc.surfaces[i].to_bspline(&path)? {
            let value = match energy_bspline_surface(&b, &path.field("bspline")) {
                Err(e) if e.not_applicable().is_some() => Err(e.not_applicable().unwrap_or_default().to_string()),
                v => Ok(v?),
            };
            let (name, criteria) = (doc.surfaces[i].name.clone(), vec![SurfaceCriterionName::Plate]);
            surfaces.push(SurfaceEnergy { name, criteria, values: vec![value], bspline: true });
            continue;
        }
        let values = energy_surface_each(s, doc.surfaces[i].fairing.as_ref(), &path)?;
        for (k, v) in values.iter().enumerate() {
            if let Ok(v) = v {
                check_finite(&[*v], "the criterion", &path.patch(k))?;
            }
        }
        surfaces.push(SurfaceEnergy {
            name: doc.surfaces[i].name.clone(),
            criteria: surface_criteria(doc, i, &s.patches),
            values,
            bspline: false,
        });
    }
    Ok(DocumentEnergy { curves, surfaces })
}

/// Faired weights fit to be written: the reader's own check of an element's weights (finite, positive,
/// within its ratio), as the document is written without validating it again. `what` names the element,
/// built only for an error (this runs for every segment).
fn writable(weights: &[f64], what: impl Fn() -> ElementPath) -> Result<()> {
    ratbez_core::limits::check_values(&[], weights, |_| what(), |k| what().weight(k))?;
    Ok(())
}

/// Fair every curve and surface of `doc` in place, writing verified minima into it; `built` is what reading
/// `doc` built of it, `done(k)` is called as k more elements are faired (from the pool's threads).
pub fn fair_document(
    doc: &mut Document,
    built: &Built,
    opts: &SolveOptions,
    done: &(dyn Fn(usize) + Sync),
) -> Result<DocumentReport> {
    let mut curves = Vec::with_capacity(built.curves.len());
    for (i, composite) in built.curves.iter().enumerate() {
        curves.push(fair_document_curve(doc, i, composite, opts, done)?);
    }
    let mut surfaces = Vec::with_capacity(built.surfaces.len());
    for (i, s) in built.surfaces.iter().enumerate() {
        surfaces.push(fair_document_surface(doc, i, s, opts, done)?);
    }
    Ok(DocumentReport { curves, surfaces })
}

fn fair_document_curve(
    doc: &mut Document,
    i: usize,
    composite: &ratbez_core::curve::CompositeCurve,
    opts: &SolveOptions,
    done: &(dyn Fn(usize) + Sync),
) -> Result<CurveFairing> {
    let spec = curve_spec(doc, i);
    let path = curve_path(i, &doc.curves[i]);
    if let Some(b) = doc.curves[i].to_bspline(&path)? {
        let at = path.field("bspline");
        let (_, r) = fair_bspline(&b, &spec, opts, &at)?;
        done(1);
        if r.is_verified_minimum() {
            writable(&r.weights, || at.clone())?;
            if let Some(own) = &mut doc.curves[i].bspline {
                own.weights.clone_from(&r.weights);
            }
        }
        let name = doc.curves[i].name.clone();
        return Ok(CurveFairing {
            name,
            criterion: spec.criterion,
            segments: Vec::new(),
            joints: Vec::new(),
            bspline: Some(r),
            path,
        });
    }
    let (reports, joints) = if spec.continuity() == Continuity::G2 {
        let r = fair_curve_g2(composite, &spec, opts, &path)?;
        done(r.segments.len());
        for j in &r.joints {
            check_finite(&j.curvature_before, "a joint curvature", &path)?;
            check_finite(&j.curvature_after, "a joint curvature", &path)?;
        }
        (r.segments, r.joints)
    } else {
        (fair_curve_observed(composite, &spec, opts, &path, done)?, Vec::new())
    };
    let mut segments = Vec::with_capacity(reports.len());
    for (j, r) in reports.into_iter().enumerate() {
        // One truth: the report's weights and `after` are what is written (a G2 solve's unverified iterate
        // is not).
        let r = r.written_or_kept(&doc.curves[i].segments[j].weights);
        if r.is_verified_minimum() {
            writable(&r.weights, || path.segment(j))?;
            doc.curves[i].segments[j].weights.clone_from(&r.weights);
        }
        segments.push(r);
    }
    Ok(CurveFairing {
        name: doc.curves[i].name.clone(),
        criterion: spec.criterion,
        segments,
        joints,
        bspline: None,
        path,
    })
}

fn fair_document_surface(
    doc: &mut Document,
    i: usize,
    s: &ratbez_core::document::Surface,
    opts: &SolveOptions,
    done: &(dyn Fn(usize) + Sync),
) -> Result<SurfaceFairing> {
    let path = surface_path(i, &doc.surfaces[i]);
    if let Some(b) = doc.surfaces[i].to_bspline(&path)? {
        let at = path.field("bspline");
        let (_, r) = fair_bspline_surface(&b, doc.surfaces[i].fairing.as_ref(), opts, &at)?;
        done(1);
        if r.is_verified_minimum() {
            writable(&r.weights, || at.clone())?;
            if let Some(own) = &mut doc.surfaces[i].bspline {
                let nv = b.counts()[1];
                own.weights = r.weights.chunks(nv).map(<[f64]>::to_vec).collect();
            }
        }
        let (name, criteria) = (doc.surfaces[i].name.clone(), vec![SurfaceCriterionName::Plate]);
        return Ok(SurfaceFairing { name, criteria, patches: Vec::new(), bspline: Some(r), path });
    }
    let reports = fair_surface(s, doc.surfaces[i].fairing.as_ref(), opts, &path)?;
    done(reports.len());
    let mut patches = Vec::with_capacity(reports.len());
    for (k, (p, r)) in s.patches.iter().zip(reports).enumerate() {
        let at = path.patch(k);
        // One truth, as for curves (a twist corner that had no closed form leaves its patch as it was).
        let own = match p {
            Patch::Tensor(t) => t.weights(),
            Patch::Triangle(t) => t.weights(),
        };
        let r = r.written_or_kept(own);
        // An element left alone may have no value (the report then prints none).
        if r.outcome != Outcome::NothingToFair {
            check_finite(&[r.before, r.after], "the criterion", &at)?;
        }
        check_finite(&r.weights, "a faired weight", &at)?;
        for c in &r.corners {
            let quantity = format!("corner {:?} of the twist report", c.index);
            check_finite(&[c.before, c.after, c.weight], &quantity, &at)?;
        }
        if r.is_verified_minimum() {
            writable(&r.weights, || at.clone())?;
            doc.surfaces[i].patches[k].set_weights(&r.weights);
        }
        patches.push(r);
    }
    let criteria = surface_criteria(doc, i, &s.patches);
    Ok(SurfaceFairing { name: doc.surfaces[i].name.clone(), criteria, patches, bspline: None, path })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::OptError;

    /// What `fair` writes passes the checks the reader applies to weights, and a weight it would refuse is
    /// an error naming the element.
    #[test]
    fn faired_weights_are_checked_as_the_reader_checks_them() {
        let at = ElementPath::element("segment");
        assert!(writable(&[1.0, 0.7, 1e-250, 1.0], || at.clone()).is_ok());
        for bad in [vec![1.0, 0.0], vec![1.0, -2.0], vec![1.0, f64::NAN], vec![1.0, f64::INFINITY], vec![1e-160, 1e160]]
        {
            match writable(&bad, || at.clone()) {
                Err(e @ OptError::Core(_)) => {
                    let m = e.to_string();
                    assert!(m.contains("segment") && m.contains("weight"), "{bad:?}: {m}")
                }
                other => panic!("{bad:?}: accepted or not a core error: {other:?}"),
            }
        }
    }
}
