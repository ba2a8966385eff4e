//! `Document` (a ratbez document: named curves and surfaces with their fairing settings), `import_cad`,
//! `export_cad` and `analyse`.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ratbez_core::curve::{curve_analysis, segment_analysis};
use ratbez_core::document::{
    curve_path, read_document, save_atomic, save_atomic_bytes, surface_path, BSplineDoc, BSplineSurfaceDoc, CurveDoc,
    Document, Patch, PatchDoc, SegmentDoc, SurfaceDoc, VERSION,
};
use ratbez_core::DVec3;
use ratbez_exchange::{export_with, import, ExportOptions, Format, ImportReport};
use ratbez_opt::document::DocumentReport;

use crate::convert::{bad, core_err, exchange_err, type_name};
use crate::curve::{PyBSplineCurve, PyCompositeCurve};
use crate::element::{Element, Handle};
use crate::fair::{fair_document, report_object};
use crate::json::to_py;
use crate::patch::{PyBSplineSurface, PyTensorPatch, PyTrianglePatch};

fn coords(p: DVec3, dim: usize) -> Vec<f64> {
    crate::convert::coords(p, dim).collect()
}

fn segment_doc(s: &ratbez_core::curve::RationalBezier, dim: usize) -> SegmentDoc {
    SegmentDoc {
        points: s.points().iter().map(|&p| coords(p, dim)).collect(),
        weights: s.weights().to_vec(),
        interval: Some(s.interval()),
    }
}

fn curve_doc(name: String, e: &Element<'_>) -> PyResult<CurveDoc> {
    let mut doc = CurveDoc { name, closed: false, segments: Vec::new(), bspline: None, fairing: None, layer: None };
    match e {
        Element::Segment(s, d) => doc.segments.push(segment_doc(s, *d)),
        Element::Composite(c, d) => {
            doc.closed = c.is_closed();
            doc.segments = c.segments().iter().map(|s| segment_doc(s, *d)).collect();
        }
        Element::BSpline(b, d) => doc.bspline = Some(BSplineDoc::from_curve(b, *d == 2)),
        _ => return Err(bad(format!("curves: {} is a surface", doc.name))),
    }
    Ok(doc)
}

fn patch_doc(p: &Patch, dim: usize) -> PatchDoc {
    match p {
        Patch::Tensor(t) => {
            let (m, n) = t.degree();
            PatchDoc::Tensor {
                points: (0..=m).map(|i| (0..=n).map(|j| coords(t.point(i, j), dim)).collect()).collect(),
                weights: t.weight_rows(),
            }
        }
        Patch::Triangle(t) => PatchDoc::Triangle {
            degree: t.degree(),
            points: t.points().iter().map(|&p| coords(p, dim)).collect(),
            weights: t.weights().to_vec(),
        },
    }
}

/// A surface from a patch, a B-spline surface, or a list of patches.
fn surface_doc(name: String, obj: &Bound<'_, PyAny>) -> PyResult<SurfaceDoc> {
    let mut doc = SurfaceDoc {
        name,
        patches: Vec::new(),
        bspline: None,
        grid: None,
        fairing: None,
        reversed: false,
        layer: None,
        trim: None,
    };
    let items: Vec<Bound<'_, PyAny>> = match Handle::read(obj, "surface") {
        Ok(Handle::BSplineSurface(s)) => {
            doc.bspline = Some(BSplineSurfaceDoc::from_surface(&s.get().surface));
            return Ok(doc);
        }
        Ok(_) => vec![obj.clone()],
        Err(_) if obj.cast::<PyList>().is_ok() || obj.cast::<pyo3::types::PyTuple>().is_ok() => {
            obj.try_iter()?.collect::<PyResult<_>>()?
        }
        Err(e) => return Err(e),
    };
    for (k, item) in items.iter().enumerate() {
        let handle = Handle::read(item, "surface patch")?;
        let p = handle.element();
        let (patch, dim) = match &p {
            Element::Tensor(_, d) | Element::Triangle(_, d) => (p.patch().expect("a patch"), *d),
            _ => return Err(bad(format!("{}: patch {k} is a {}, not a patch", doc.name, type_name(item)))),
        };
        doc.patches.push(patch_doc(&patch, dim));
    }
    Ok(doc)
}

/// 2 where every point of the document's element is written [x, y].
fn dim_of<'a>(points: impl IntoIterator<Item = &'a Vec<f64>>) -> usize {
    points.into_iter().map(Vec::len).max().unwrap_or(3).clamp(2, 3)
}

/// A ratbez document: `Document(curves=(), surfaces=(), names=None)`, or `Document.load(path)`.
/// Curves are RationalBezier, CompositeCurve or BSplineCurve; surfaces a TensorPatch, a TrianglePatch, a
/// list of patches, or a BSplineSurface.
#[pyclass(name = "Document", module = "ratbez")]
pub struct PyDocument {
    pub doc: Document,
}

impl PyDocument {
    fn curve_object(&self, py: Python<'_>, i: usize) -> PyResult<Py<PyAny>> {
        let c = &self.doc.curves[i];
        let path = curve_path(i, c);
        let dim = dim_of(c.segments.iter().flat_map(|s| &s.points).chain(c.bspline.iter().flat_map(|b| &b.points)));
        Ok(match c.to_bspline(&path).map_err(core_err)? {
            Some(curve) => Py::new(py, PyBSplineCurve { curve, dim })?.into_any(),
            None => Py::new(py, PyCompositeCurve::of(c.to_composite(&path).map_err(core_err)?, dim))?.into_any(),
        })
    }

    fn surface_object(&self, py: Python<'_>, i: usize) -> PyResult<Py<PyAny>> {
        let s = &self.doc.surfaces[i];
        if let Some(b) = s.to_bspline(&surface_path(i, s)).map_err(core_err)? {
            let dim = dim_of(s.bspline.iter().flat_map(|b| b.points.iter().flatten()));
            return Ok(Py::new(py, PyBSplineSurface { surface: b, dim })?.into_any());
        }
        let built = self.doc.surface(i).map_err(core_err)?;
        let list = PyList::empty(py);
        for (patch, pd) in built.patches.into_iter().zip(&s.patches) {
            match (patch, pd) {
                (Patch::Tensor(patch), PatchDoc::Tensor { points, .. }) => {
                    list.append(Py::new(py, PyTensorPatch { patch, dim: dim_of(points.iter().flatten()) })?)?
                }
                (Patch::Triangle(patch), PatchDoc::Triangle { points, .. }) => {
                    list.append(Py::new(py, PyTrianglePatch { patch, dim: dim_of(points) })?)?
                }
                _ => return Err(bad("a surface's patches do not match its document")),
            }
        }
        Ok(list.into_any().unbind())
    }
}

#[pymethods]
impl PyDocument {
    #[new]
    #[pyo3(signature = (curves=Vec::new(), surfaces=Vec::new()))]
    fn new(curves: Vec<Bound<'_, PyAny>>, surfaces: Vec<Bound<'_, PyAny>>) -> PyResult<Self> {
        let mut doc = Document { ratbez: VERSION, curves: Vec::new(), surfaces: Vec::new() };
        for (i, c) in curves.iter().enumerate() {
            doc.curves
                .push(curve_doc(format!("curve {}", i + 1), &Handle::read(c, &format!("curves[{i}]"))?.element())?);
        }
        for (i, s) in surfaces.iter().enumerate() {
            doc.surfaces.push(surface_doc(format!("surface {}", i + 1), s)?);
        }
        doc.validate().map_err(core_err)?;
        Ok(PyDocument { doc })
    }

    /// Read a ratbez document (JSON), validated; errors name the element and the value.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(PyDocument { doc: read_document(&path).map_err(core_err)? })
    }

    /// Parse a document from its JSON text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        Ok(PyDocument { doc: Document::from_json(text).map_err(core_err)? })
    }

    /// The document as JSON text.
    fn to_json(&self) -> String {
        self.doc.to_json()
    }

    /// Write the document as JSON (atomically: a failed write leaves the old file).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        save_atomic(&path, &self.doc.to_json()).map_err(core_err)
    }

    /// The curves: a BSplineCurve for a B-spline, else a CompositeCurve.
    #[getter]
    fn curves(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        (0..self.doc.curves.len()).map(|i| self.curve_object(py, i)).collect()
    }

    /// The surfaces: a BSplineSurface, or the list of a surface's patches.
    #[getter]
    fn surfaces(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        (0..self.doc.surfaces.len()).map(|i| self.surface_object(py, i)).collect()
    }

    /// The curves' names.
    #[getter]
    fn curve_names(&self) -> Vec<String> {
        self.doc.curves.iter().map(|c| c.name.clone()).collect()
    }

    /// The surfaces' names.
    #[getter]
    fn surface_names(&self) -> Vec<String> {
        self.doc.surfaces.iter().map(|s| s.name.clone()).collect()
    }

    /// The curves' CAD layers (a DXF import sets them, a DXF export writes each curve on its own), None where
    /// a curve has none.
    #[getter]
    fn curve_layers(&self) -> Vec<Option<String>> {
        self.doc.curves.iter().map(|c| c.layer.clone()).collect()
    }

    /// The surfaces' CAD layers, None where a surface has none.
    #[getter]
    fn surface_layers(&self) -> Vec<Option<String>> {
        self.doc.surfaces.iter().map(|s| s.layer.clone()).collect()
    }

    /// Fair every curve and surface by its own `fairing` settings (the defaults where it has none), as
    /// `ratbez fair` does: (faired document, report). The report is a dict with "curves" and "surfaces",
    /// each element's dict holding its name, criterion and FairReports.
    fn fair<'py>(&self, py: Python<'py>) -> PyResult<(PyDocument, Bound<'py, PyDict>)> {
        let (faired, report) = fair_document(py, &self.doc)?;
        let report = document_report(py, &self.doc, &report)?;
        Ok((PyDocument { doc: faired }, report))
    }

    fn __repr__(&self) -> String {
        format!("Document(curves={}, surfaces={})", self.doc.curves.len(), self.doc.surfaces.len())
    }
}

fn document_report<'py>(py: Python<'py>, doc: &Document, r: &DocumentReport) -> PyResult<Bound<'py, PyDict>> {
    let curves = PyList::empty(py);
    for c in &r.curves {
        let d = PyDict::new(py);
        d.set_item("name", &c.name)?;
        d.set_item("criterion", c.criterion.as_str())?;
        let segments = c.segments.iter().map(|s| report_object(py, s, None)).collect::<PyResult<Vec<_>>>()?;
        d.set_item("segments", segments)?;
        d.set_item("bspline", c.bspline.as_ref().map(|b| report_object(py, b, None)).transpose()?)?;
        let joints = c.joints.iter().map(|j| (j.index, j.reachable, j.reason.clone())).collect::<Vec<_>>();
        d.set_item("joints", joints)?;
        curves.append(d)?;
    }
    let surfaces = PyList::empty(py);
    for (i, s) in r.surfaces.iter().enumerate() {
        let d = PyDict::new(py);
        d.set_item("name", &s.name)?;
        d.set_item("criteria", s.criteria.iter().map(|c| c.as_str()).collect::<Vec<_>>())?;
        let shapes: Vec<Option<[usize; 2]>> = doc.surfaces[i]
            .patches
            .iter()
            .map(|p| match p {
                PatchDoc::Tensor { weights, .. } => Some([weights.len(), weights.first().map_or(0, Vec::len)]),
                PatchDoc::Triangle { .. } => None,
            })
            .collect();
        let patches =
            s.patches.iter().zip(shapes).map(|(p, shape)| report_object(py, p, shape)).collect::<PyResult<Vec<_>>>()?;
        d.set_item("patches", patches)?;
        let net = doc.surfaces[i].bspline.as_ref().map(|b| [b.weights.len(), b.weights.first().map_or(0, Vec::len)]);
        d.set_item("bspline", s.bspline.as_ref().map(|b| report_object(py, b, net)).transpose()?)?;
        surfaces.append(d)?;
    }
    let out = PyDict::new(py);
    out.set_item("curves", curves)?;
    out.set_item("surfaces", surfaces)?;
    Ok(out)
}

fn import_report<'py>(py: Python<'py>, r: &ImportReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("format", r.format)?;
    d.set_item("unit", &r.unit)?;
    d.set_item("scale", r.scale)?;
    let contexts: Vec<_> = r.contexts.iter().map(|c| (c.context.clone(), c.unit.clone(), c.scale)).collect();
    d.set_item("contexts", contexts)?;
    for (k, v) in [
        ("curves", r.curves),
        ("segments", r.segments),
        ("bsplines", r.bsplines),
        ("surfaces", r.surfaces),
        ("patches", r.patches),
        ("bspline_surfaces", r.bspline_surfaces),
    ] {
        d.set_item(k, v)?;
    }
    let skipped: Vec<_> = r.skipped.iter().map(|s| (s.entity.clone(), s.reason.clone())).collect();
    d.set_item("skipped", skipped)?;
    let fairing = |v: serde_json::Result<serde_json::Value>| -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &v.map_err(|e| bad(e.to_string()))?)
    };
    d.set_item("curve_fairing", fairing(serde_json::to_value(&r.curve_fairing))?)?;
    d.set_item("surface_fairing", fairing(serde_json::to_value(&r.surface_fairing))?)?;
    Ok(d)
}

/// Read a STEP, IGES, DXF or SVG file (by its extension) into a document, coordinates in millimetres.
/// B-splines stay B-splines (`split=True`: their exact Bézier segments and patches instead). The report
/// is a dict: format, unit, scale, counts, and `skipped` — (entity, reason) for everything not read.
#[pyfunction]
#[pyo3(signature = (path, split=false))]
pub fn import_cad<'py>(py: Python<'py>, path: PathBuf, split: bool) -> PyResult<(PyDocument, Bound<'py, PyDict>)> {
    let format = Format::from_path(&path).map_err(exchange_err)?;
    let bytes =
        std::fs::read(&path).map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", path.display())))?;
    let (mut doc, report) = py.detach(|| import(&bytes, format)).map_err(exchange_err)?;
    if split {
        doc.split_bsplines().map_err(core_err)?;
    }
    Ok((PyDocument { doc }, import_report(py, &report)?))
}

/// Write the document as STEP, IGES, DXF or SVG (by the extension; `.json` writes the ratbez document).
/// Returns what the format could not hold (DXF has no surfaces), each with the reason. `tolerance`: SVG's
/// bound on its cubic stand-ins for rational segments, relative to the drawing's size.
#[pyfunction]
#[pyo3(signature = (doc, path, tolerance=None))]
pub fn export_cad(py: Python<'_>, doc: &PyDocument, path: PathBuf, tolerance: Option<f64>) -> PyResult<Vec<String>> {
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
        save_atomic(&path, &doc.doc.to_json()).map_err(core_err)?;
        return Ok(Vec::new());
    }
    let format = Format::from_path(&path).map_err(exchange_err)?;
    let mut options = ExportOptions::default();
    if let Some(t) = tolerance {
        options.tolerance = t;
    }
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let out = py.detach(|| export_with(&doc.doc, format, &name, &options)).map_err(exchange_err)?;
    save_atomic_bytes(&path, &out.bytes).map_err(core_err)?;
    Ok(out.skipped)
}

/// Inflections (planar curves) and curvature extrema of every segment, at local parameters, and for a
/// CompositeCurve or BSplineCurve each joint's continuity (g0, g1, g2, c1, c2 with the gaps), as
/// `ratbez analyse` prints them. Points are [x, y, z].
#[pyfunction]
pub fn analyse<'py>(py: Python<'py>, curve: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let v = match Handle::read(curve, "curve")?.element() {
        Element::Segment(s, _) => {
            let mut v = segment_analysis(&s);
            v["planar"] = serde_json::json!(s.is_planar_xy());
            v
        }
        Element::Composite(c, _) => curve_analysis(&c),
        Element::BSpline(b, _) => curve_analysis(&b.to_composite().map_err(core_err)?),
        _ => return Err(bad("analyse takes a curve (RationalBezier, CompositeCurve or BSplineCurve)")),
    };
    to_py(py, &v)
}
