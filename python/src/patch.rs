//! The surface classes: `TensorPatch` (local (u, v) in [0, 1]²), `TrianglePatch` (barycentric (u, v,
//! 1 − u − v)) and `BSplineSurface` (on its knot domain). They share `eval`, `normal` and `curvature`.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use ratbez_core::bspline::BSplineSurface;
use ratbez_core::patch::{SurfaceGeometry, TensorPatch, TrianglePatch};
use ratbez_core::{DVec3, ElementPath};

use crate::convert::{
    bad, core_err, grid_out, net_in, net_out, numbers_in, numbers_out, points_in, points_out, rows_in, ENDS_TOL,
};

/// What the shared methods need of a surface.
pub trait Surface {
    /// 2 or 3: the coordinates of the points it was given.
    fn dim(&self) -> usize;
    /// (u, v) in the domain (a rounding off its boundary moved onto it), else the domain in words.
    fn within(&self, u: f64, v: f64) -> Result<[f64; 2], String>;
    /// X at (u, v).
    fn point(&self, u: f64, v: f64) -> DVec3;
    /// Normal and curvatures at (u, v).
    fn geometry(&self, u: f64, v: f64) -> SurfaceGeometry;
}

/// (u, v) as numbers or as equally long 1-D arrays, checked against the domain; `true` for arrays.
fn params(s: &impl Surface, u: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<(Vec<[f64; 2]>, bool)> {
    let read = |x: &Bound<'_, PyAny>| -> PyResult<(Vec<f64>, bool)> {
        if let Ok(x) = x.extract::<f64>() {
            return Ok((vec![x], false));
        }
        let a: numpy::PyArrayLike1<'_, f64, numpy::AllowTypeChange> =
            x.extract().map_err(|_| bad("u and v must be numbers or 1-D arrays of numbers"))?;
        Ok((a.as_array().to_vec(), true))
    };
    let ((us, many_u), (vs, many_v)) = (read(u)?, read(v)?);
    if many_u != many_v || us.len() != vs.len() {
        return Err(bad(format!(
            "u and v must both be numbers or arrays of one length, got {} and {}",
            us.len(),
            vs.len()
        )));
    }
    let uv = us.into_iter().zip(vs).map(|(u, v)| {
        s.within(u, v).map_err(|domain| bad(format!("(u, v) = ({u}, {v}) is outside the domain {domain}")))
    });
    Ok((uv.collect::<PyResult<_>>()?, many_u))
}

fn vectors<'py>(py: Python<'py>, values: Vec<DVec3>, many: bool, dim: usize) -> Bound<'py, PyAny> {
    if many {
        points_out(py, &values, dim)
    } else {
        numbers_out(py, &crate::convert::coords(values[0], dim).collect::<Vec<_>>())
    }
}

pub fn eval<'py>(
    s: &impl Surface,
    py: Python<'py>,
    u: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (uv, many) = params(s, u, v)?;
    Ok(vectors(py, uv.iter().map(|&[u, v]| s.point(u, v)).collect(), many, s.dim()))
}

pub fn normal<'py>(
    s: &impl Surface,
    py: Python<'py>,
    u: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (uv, many) = params(s, u, v)?;
    Ok(vectors(py, uv.iter().map(|&[u, v]| s.geometry(u, v).normal).collect(), many, 3))
}

/// Gaussian, mean and principal curvatures as a dict of floats (or arrays).
pub fn curvature<'py>(
    s: &impl Surface,
    py: Python<'py>,
    u: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (uv, many) = params(s, u, v)?;
    let g: Vec<SurfaceGeometry> = uv.iter().map(|&[u, v]| s.geometry(u, v)).collect();
    let out = PyDict::new(py);
    type Field = (&'static str, fn(&SurfaceGeometry) -> f64);
    let fields: [Field; 4] = [("gaussian", |g| g.gaussian), ("mean", |g| g.mean), ("k1", |g| g.k1), ("k2", |g| g.k2)];
    for (name, f) in fields {
        let values: Vec<f64> = g.iter().map(f).collect();
        if many {
            out.set_item(name, numbers_out(py, &values))?;
        } else {
            out.set_item(name, values[0])?;
        }
    }
    Ok(out.into_any())
}

/// The methods every surface class has, with the class's own (`$extra`) in the same block.
macro_rules! surface_class {
    ($t:ty, { $($extra:tt)* }) => {
        #[pymethods]
        impl $t {
            /// The point at (u, v): shape (d,) for numbers, (m, d) for arrays of m parameters.
            fn eval<'py>(&self, py: Python<'py>, u: &Bound<'py, PyAny>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                crate::patch::eval(self, py, u, v)
            }
            /// The unit normal Xu×Xv/‖Xu×Xv‖ at (u, v), shape (3,) or (m, 3).
            fn normal<'py>(&self, py: Python<'py>, u: &Bound<'py, PyAny>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                crate::patch::normal(self, py, u, v)
            }
            /// Gaussian, mean and principal curvatures (k1 ≥ k2) at (u, v): a dict of floats or arrays.
            fn curvature<'py>(&self, py: Python<'py>, u: &Bound<'py, PyAny>, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                crate::patch::curvature(self, py, u, v)
            }
            /// The coordinates of the control points: 2 or 3.
            #[getter]
            fn dim(&self) -> usize {
                crate::patch::Surface::dim(self)
            }
            $($extra)*
        }
    };
}

/// (u, v) within [u0, u1] × [v0, v1] to [`ENDS_TOL`] of the domain's magnitude, clamped onto it.
fn in_box(u: f64, v: f64, [[u0, u1], [v0, v1]]: [[f64; 2]; 2]) -> Result<[f64; 2], String> {
    let tol = |a: f64, b: f64| ENDS_TOL * a.abs().max(b.abs()).max(b - a).max(1.0);
    let (tu, tv) = (tol(u0, u1), tol(v0, v1));
    if (u0 - tu..=u1 + tu).contains(&u) && (v0 - tv..=v1 + tv).contains(&v) {
        Ok([u.clamp(u0, u1), v.clamp(v0, v1)])
    } else {
        Err(format!("[{u0}, {u1}] × [{v0}, {v1}]"))
    }
}

/// A tensor-product patch: `TensorPatch(points, weights=None)`, points of shape (m+1, n+1, 2|3), weights
/// (m+1, n+1) (all 1 when left out); (u, v) in [0, 1]².
#[pyclass(name = "TensorPatch", module = "ratbez", frozen)]
#[derive(Clone)]
pub struct PyTensorPatch {
    pub patch: TensorPatch,
    pub dim: usize,
}

impl Surface for PyTensorPatch {
    fn dim(&self) -> usize {
        self.dim
    }
    fn within(&self, u: f64, v: f64) -> Result<[f64; 2], String> {
        in_box(u, v, [[0.0, 1.0], [0.0, 1.0]])
    }
    fn point(&self, u: f64, v: f64) -> DVec3 {
        self.patch.eval(u, v)
    }
    fn geometry(&self, u: f64, v: f64) -> SurfaceGeometry {
        self.patch.geometry(u, v)
    }
}

fn net_weights(weights: Option<Bound<'_, PyAny>>, net: &[Vec<DVec3>]) -> PyResult<Vec<Vec<f64>>> {
    match weights.filter(|w| !w.is_none()) {
        None => Ok(net.iter().map(|r| vec![1.0; r.len()]).collect()),
        Some(w) => rows_in(&w, "weights"),
    }
}

surface_class!(PyTensorPatch, {
    #[new]
    #[pyo3(signature = (points, weights=None))]
    fn new(points: Bound<'_, PyAny>, weights: Option<Bound<'_, PyAny>>) -> PyResult<Self> {
        let (net, dim) = net_in(&points, "TensorPatch")?;
        let weights = net_weights(weights, &net)?;
        Ok(PyTensorPatch { patch: TensorPatch::new(net, weights).map_err(core_err)?, dim })
    }
    /// The control net, shape (m+1, n+1, d).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let (m, n) = self.patch.degree();
        net_out(py, self.patch.points(), [m + 1, n + 1], self.dim)
    }
    /// The weights, shape (m+1, n+1).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let (m, n) = self.patch.degree();
        grid_out(py, self.patch.weights(), [m + 1, n + 1])
    }
    /// The degrees (m, n).
    #[getter]
    fn degree(&self) -> (usize, usize) {
        self.patch.degree()
    }
    /// The same net with these weights, shape (m+1, n+1).
    fn with_weights(&self, weights: Bound<'_, PyAny>) -> PyResult<Self> {
        let flat = rows_in(&weights, "weights")?.concat();
        Ok(PyTensorPatch { patch: self.patch.with_weights(flat).map_err(core_err)?, dim: self.dim })
    }
    fn __repr__(&self) -> String {
        format!("TensorPatch(degree={:?}, dim={})", self.patch.degree(), self.dim)
    }
});

/// A triangular patch: `TrianglePatch(degree, points, weights=None)`, the (n+1)(n+2)/2 points b_ijk in the
/// document's order (i from n down, then j from n − i down); `eval(u, v)` at barycentric (u, v, 1 − u − v).
#[pyclass(name = "TrianglePatch", module = "ratbez", frozen)]
#[derive(Clone)]
pub struct PyTrianglePatch {
    pub patch: TrianglePatch,
    pub dim: usize,
}

impl Surface for PyTrianglePatch {
    fn dim(&self) -> usize {
        self.dim
    }
    fn within(&self, u: f64, v: f64) -> Result<[f64; 2], String> {
        if u >= -ENDS_TOL && v >= -ENDS_TOL && u + v <= 1.0 + ENDS_TOL {
            let (u, v) = (u.max(0.0), v.max(0.0));
            let excess = (u + v - 1.0).max(0.0);
            Ok([u - excess / 2.0, v - excess / 2.0])
        } else {
            Err("u ≥ 0, v ≥ 0, u + v ≤ 1".into())
        }
    }
    fn point(&self, u: f64, v: f64) -> DVec3 {
        self.patch.eval([u, v, 1.0 - u - v])
    }
    fn geometry(&self, u: f64, v: f64) -> SurfaceGeometry {
        self.patch.geometry([u, v, 1.0 - u - v])
    }
}

surface_class!(PyTrianglePatch, {
    #[new]
    #[pyo3(signature = (degree, points, weights=None))]
    fn new(degree: usize, points: Bound<'_, PyAny>, weights: Option<Bound<'_, PyAny>>) -> PyResult<Self> {
        let (points, dim) = points_in(&points, "TrianglePatch")?;
        let weights = match weights.filter(|w| !w.is_none()) {
            None => vec![1.0; points.len()],
            Some(w) => numbers_in(&w, "weights")?,
        };
        Ok(PyTrianglePatch { patch: TrianglePatch::new(degree, points, weights).map_err(core_err)?, dim })
    }
    /// The control points, shape ((n+1)(n+2)/2, d).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        points_out(py, self.patch.points(), self.dim)
    }
    /// The weights, shape ((n+1)(n+2)/2,).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        numbers_out(py, self.patch.weights())
    }
    /// The degree n.
    #[getter]
    fn degree(&self) -> usize {
        self.patch.degree()
    }
    /// The same points with these weights.
    fn with_weights(&self, weights: Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyTrianglePatch {
            patch: self.patch.with_weights(numbers_in(&weights, "weights")?).map_err(core_err)?,
            dim: self.dim,
        })
    }
    fn __repr__(&self) -> String {
        format!("TrianglePatch(degree={}, dim={})", self.patch.degree(), self.dim)
    }
});

/// A rational B-spline surface: `BSplineSurface(degree, knots_u, knots_v, points, weights=None)`, degree
/// (p, q), a net of shape (nu, nv, 2|3) with nu + p + 1 and nv + q + 1 knots; (u, v) on the knot domain.
#[pyclass(name = "BSplineSurface", module = "ratbez", frozen)]
#[derive(Clone)]
pub struct PyBSplineSurface {
    pub surface: BSplineSurface,
    pub dim: usize,
}

impl Surface for PyBSplineSurface {
    fn dim(&self) -> usize {
        self.dim
    }
    fn within(&self, u: f64, v: f64) -> Result<[f64; 2], String> {
        in_box(u, v, self.surface.domain())
    }
    fn point(&self, u: f64, v: f64) -> DVec3 {
        self.surface.partials(u, v)[0]
    }
    fn geometry(&self, u: f64, v: f64) -> SurfaceGeometry {
        let [x, xu, xv, xuu, xuv, xvv] = self.surface.partials(u, v);
        SurfaceGeometry::from_partials(x, xu, xv, xuu, xuv, xvv)
    }
}

surface_class!(PyBSplineSurface, {
    #[new]
    #[pyo3(signature = (degree, knots_u, knots_v, points, weights=None))]
    fn new(
        degree: (usize, usize),
        knots_u: Bound<'_, PyAny>,
        knots_v: Bound<'_, PyAny>,
        points: Bound<'_, PyAny>,
        weights: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (net, dim) = net_in(&points, "BSplineSurface")?;
        let weights = net_weights(weights, &net)?;
        let knots = [numbers_in(&knots_u, "knots_u")?, numbers_in(&knots_v, "knots_v")?];
        let what = ElementPath::element("BSplineSurface");
        let surface = BSplineSurface::named([degree.0, degree.1], knots, net, weights, &what).map_err(core_err)?;
        Ok(PyBSplineSurface { surface, dim })
    }
    /// The degrees (p, q).
    #[getter]
    fn degree(&self) -> (usize, usize) {
        let [p, q] = self.surface.degree();
        (p, q)
    }
    /// The knot vectors (knots_u, knots_v).
    #[getter]
    fn knots<'py>(&self, py: Python<'py>) -> (Bound<'py, PyAny>, Bound<'py, PyAny>) {
        let [u, v] = self.surface.knots();
        (numbers_out(py, u), numbers_out(py, v))
    }
    /// The poles, shape (nu, nv, d).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        net_out(py, self.surface.points(), self.surface.counts(), self.dim)
    }
    /// The weights, shape (nu, nv).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        grid_out(py, self.surface.weights(), self.surface.counts())
    }
    /// The domain ((u0, u1), (v0, v1)).
    #[getter]
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        let [[a, b], [c, d]] = self.surface.domain();
        ((a, b), (c, d))
    }
    /// The same net with these weights, shape (nu, nv).
    fn with_weights(&self, weights: Bound<'_, PyAny>) -> PyResult<Self> {
        let flat = rows_in(&weights, "weights")?.concat();
        Ok(PyBSplineSurface { surface: self.surface.with_weights(&flat).map_err(core_err)?, dim: self.dim })
    }
    /// The exact Bézier patches, row by row of knot spans: (rows, columns, patches).
    fn to_patches(&self) -> PyResult<(usize, usize, Vec<PyTensorPatch>)> {
        let (r, c, patches) = self.surface.to_patches().map_err(core_err)?;
        Ok((r, c, patches.into_iter().map(|patch| PyTensorPatch { patch, dim: self.dim }).collect()))
    }
    fn __repr__(&self) -> String {
        format!("BSplineSurface(degree={:?}, poles={:?})", self.surface.degree(), self.surface.counts())
    }
});
