//! Any curve or surface a script passes to `fair`, `energy` or `fair_many`, as the Rust value it wraps, and
//! back. Reading copies the value out of its Python object, so a batch can be faired with the GIL released.

use pyo3::prelude::*;
use ratbez_core::bspline::{BSplineCurve, BSplineSurface};
use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::Patch;
use ratbez_core::patch::{TensorPatch, TrianglePatch};
use ratbez_core::ElementPath;

use crate::convert::{bad, type_name};
use crate::curve::{PyBSplineCurve, PyCompositeCurve, PyRationalBezier};
use crate::patch::{PyBSplineSurface, PyTensorPatch, PyTrianglePatch};

/// A curve or a surface with the dimension of its points (2 or 3).
#[derive(Clone)]
pub enum Element {
    Segment(RationalBezier, usize),
    Composite(CompositeCurve, usize),
    BSpline(BSplineCurve, usize),
    Tensor(TensorPatch, usize),
    Triangle(TrianglePatch, usize),
    BSplineSurface(BSplineSurface, usize),
}

impl Element {
    /// The element a Python object holds; `arg` names the argument in the error.
    pub fn read(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Element> {
        if let Ok(s) = obj.cast::<PyRationalBezier>() {
            let s = s.get();
            return Ok(Element::Segment(s.seg.clone(), s.dim));
        }
        if let Ok(c) = obj.cast::<PyCompositeCurve>() {
            let c = c.get();
            return Ok(Element::Composite(c.curve.clone(), c.dim));
        }
        if let Ok(c) = obj.cast::<PyBSplineCurve>() {
            let c = c.get();
            return Ok(Element::BSpline(c.curve.clone(), c.dim));
        }
        if let Ok(p) = obj.cast::<PyTensorPatch>() {
            let p = p.get();
            return Ok(Element::Tensor(p.patch.clone(), p.dim));
        }
        if let Ok(p) = obj.cast::<PyTrianglePatch>() {
            let p = p.get();
            return Ok(Element::Triangle(p.patch.clone(), p.dim));
        }
        if let Ok(s) = obj.cast::<PyBSplineSurface>() {
            let s = s.get();
            return Ok(Element::BSplineSurface(s.surface.clone(), s.dim));
        }
        Err(bad(format!(
            "{arg} must be a RationalBezier, CompositeCurve, BSplineCurve, TensorPatch, TrianglePatch or \
             BSplineSurface, got {}",
            type_name(obj)
        )))
    }

    /// The Python object of this element.
    pub fn into_py(self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(match self {
            Element::Segment(seg, dim) => Py::new(py, PyRationalBezier { seg, dim })?.into_any(),
            Element::Composite(curve, dim) => Py::new(py, PyCompositeCurve { curve, dim })?.into_any(),
            Element::BSpline(curve, dim) => Py::new(py, PyBSplineCurve { curve, dim })?.into_any(),
            Element::Tensor(patch, dim) => Py::new(py, PyTensorPatch { patch, dim })?.into_any(),
            Element::Triangle(patch, dim) => Py::new(py, PyTrianglePatch { patch, dim })?.into_any(),
            Element::BSplineSurface(surface, dim) => Py::new(py, PyBSplineSurface { surface, dim })?.into_any(),
        })
    }

    /// How errors name it.
    pub fn path(&self) -> ElementPath {
        ElementPath::element(match self {
            Element::Segment(..) => "segment",
            Element::Composite(..) => "curve",
            Element::BSpline(..) => "B-spline",
            Element::Tensor(..) | Element::Triangle(..) => "patch",
            Element::BSplineSurface(..) => "B-spline surface",
        })
    }

    /// Whether it is a surface (its criteria are the surface ones).
    pub fn is_surface(&self) -> bool {
        matches!(self, Element::Tensor(..) | Element::Triangle(..) | Element::BSplineSurface(..))
    }

    /// A patch as the fairing of patches takes it.
    pub fn patch(&self) -> Option<Patch> {
        match self {
            Element::Tensor(t, _) => Some(Patch::Tensor(t.clone())),
            Element::Triangle(t, _) => Some(Patch::Triangle(t.clone())),
            _ => None,
        }
    }
}
