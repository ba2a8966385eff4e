//! Any curve or surface a script passes to `fair`, `energy` or `fair_many`, as the Rust value it wraps, and
//! back. Reading borrows the value of its (frozen) Python object, so a batch is faired with the GIL released
//! and without copies.

use std::borrow::Cow;

use pyo3::prelude::*;
use ratbez_core::bspline::{BSplineCurve, BSplineSurface};
use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::Patch;
use ratbez_core::patch::{TensorPatch, TrianglePatch};
use ratbez_core::ElementPath;

use crate::convert::{bad, type_name};
use crate::curve::{PyBSplineCurve, PyCompositeCurve, PyRationalBezier};
use crate::patch::{PyBSplineSurface, PyTensorPatch, PyTrianglePatch};

/// A curve or a surface with the dimension of its points (2 or 3): borrowed from its Python object when it
/// is read, owned when it is made.
#[derive(Clone)]
pub enum Element<'a> {
    Segment(Cow<'a, RationalBezier>, usize),
    Composite(Cow<'a, CompositeCurve>, usize),
    BSpline(Cow<'a, BSplineCurve>, usize),
    Tensor(Cow<'a, TensorPatch>, usize),
    Triangle(Cow<'a, TrianglePatch>, usize),
    BSplineSurface(Cow<'a, BSplineSurface>, usize),
}

/// A reference to a Python element object: its value can be read on any thread without the GIL (the
/// classes are frozen), so a batch is faired without copying its elements.
pub enum Handle {
    Segment(Py<PyRationalBezier>),
    Composite(Py<PyCompositeCurve>),
    BSpline(Py<PyBSplineCurve>),
    Tensor(Py<PyTensorPatch>),
    Triangle(Py<PyTrianglePatch>),
    BSplineSurface(Py<PyBSplineSurface>),
}

impl Handle {
    /// The element a Python object holds; `arg` names the argument in the error.
    pub fn read(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Handle> {
        if let Ok(s) = obj.cast::<PyRationalBezier>() {
            return Ok(Handle::Segment(s.clone().unbind()));
        }
        if let Ok(c) = obj.cast::<PyCompositeCurve>() {
            return Ok(Handle::Composite(c.clone().unbind()));
        }
        if let Ok(c) = obj.cast::<PyBSplineCurve>() {
            return Ok(Handle::BSpline(c.clone().unbind()));
        }
        if let Ok(p) = obj.cast::<PyTensorPatch>() {
            return Ok(Handle::Tensor(p.clone().unbind()));
        }
        if let Ok(p) = obj.cast::<PyTrianglePatch>() {
            return Ok(Handle::Triangle(p.clone().unbind()));
        }
        if let Ok(s) = obj.cast::<PyBSplineSurface>() {
            return Ok(Handle::BSplineSurface(s.clone().unbind()));
        }
        Err(bad(format!(
            "{arg} must be a RationalBezier, CompositeCurve, BSplineCurve, TensorPatch, TrianglePatch or \
             BSplineSurface, got {}",
            type_name(obj)
        )))
    }

    /// The element, borrowed.
    pub fn element(&self) -> Element<'_> {
        match self {
            Handle::Segment(p) => Element::Segment(Cow::Borrowed(&p.get().seg), p.get().dim),
            Handle::Composite(p) => Element::Composite(Cow::Borrowed(&p.get().curve), p.get().dim),
            Handle::BSpline(p) => Element::BSpline(Cow::Borrowed(&p.get().curve), p.get().dim),
            Handle::Tensor(p) => Element::Tensor(Cow::Borrowed(&p.get().patch), p.get().dim),
            Handle::Triangle(p) => Element::Triangle(Cow::Borrowed(&p.get().patch), p.get().dim),
            Handle::BSplineSurface(p) => Element::BSplineSurface(Cow::Borrowed(&p.get().surface), p.get().dim),
        }
    }
}

impl Element<'_> {
    /// The Python object of this element.
    pub fn into_py(self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(match self {
            Element::Segment(seg, dim) => Py::new(py, PyRationalBezier { seg: seg.into_owned(), dim })?.into_any(),
            Element::Composite(c, dim) => Py::new(py, PyCompositeCurve { curve: c.into_owned(), dim })?.into_any(),
            Element::BSpline(c, dim) => Py::new(py, PyBSplineCurve { curve: c.into_owned(), dim })?.into_any(),
            Element::Tensor(p, dim) => Py::new(py, PyTensorPatch { patch: p.into_owned(), dim })?.into_any(),
            Element::Triangle(p, dim) => Py::new(py, PyTrianglePatch { patch: p.into_owned(), dim })?.into_any(),
            Element::BSplineSurface(s, dim) => {
                Py::new(py, PyBSplineSurface { surface: s.into_owned(), dim })?.into_any()
            }
        })
    }

    /// Its dimension, 2 or 3.
    pub fn dim(&self) -> usize {
        match self {
            Element::Segment(_, d)
            | Element::Composite(_, d)
            | Element::BSpline(_, d)
            | Element::Tensor(_, d)
            | Element::Triangle(_, d)
            | Element::BSplineSurface(_, d) => *d,
        }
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
            Element::Tensor(t, _) => Some(Patch::Tensor(t.as_ref().clone())),
            Element::Triangle(t, _) => Some(Patch::Triangle(t.as_ref().clone())),
            _ => None,
        }
    }
}
