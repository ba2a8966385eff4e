//! The curve classes: `RationalBezier` (one segment, its own parameter t in [0, 1]), `CompositeCurve`
//! (segments end to end, the global parameter over their intervals) and `BSplineCurve` (a rational B-spline
//! on its knot vector). They share the evaluation methods, written once in [`curve_class`].

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use ratbez_core::bspline::BSplineCurve;
use ratbez_core::curve::{CompositeCurve, Frame, ParamCurve, RationalBezier};
use ratbez_core::DVec3;

use crate::convert::{bad, core_err, numbers_in, numbers_out, points_in, points_out, Params};

/// Relative accuracy of `arclength()` by default.
const ARCLENGTH_TOL: f64 = 1e-10;

/// What the shared methods need of a curve.
pub trait Curve {
    /// 2 or 3: the coordinates of the points it was given.
    fn dim(&self) -> usize;
    /// The parameter domain of `eval`.
    fn domain(&self) -> [f64; 2];
    /// X, X', …, X^(order) at t (derivatives with respect to the curve's own parameter).
    fn derivatives_at(&self, t: f64, order: usize) -> Vec<DVec3>;
    /// Its rational Bézier pieces (sampled one by one for a comb).
    fn pieces(&self) -> PyResult<Vec<RationalBezier>>;
}

fn frame_at(c: &impl Curve, t: f64) -> Frame {
    let d = c.derivatives_at(t, 3);
    Frame::from_derivatives(&[d[0], d[1], d[2], d[3]])
}

pub fn eval<'py>(c: &impl Curve, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(Params::read(t, c.domain(), "t")?.points(py, c.dim(), |t| c.derivatives_at(t, 0)[0]))
}

pub fn derivative<'py>(
    c: &impl Curve,
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    order: usize,
) -> PyResult<Bound<'py, PyAny>> {
    if order > 32 {
        return Err(bad(format!("order must be at most 32, got {order}")));
    }
    Ok(Params::read(t, c.domain(), "t")?.points(py, c.dim(), |t| c.derivatives_at(t, order)[order]))
}

pub fn curvature<'py>(c: &impl Curve, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Params::read(t, c.domain(), "t")?.numbers(py, |t| frame_at(c, t).curvature)
}

pub fn torsion<'py>(c: &impl Curve, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Params::read(t, c.domain(), "t")?.numbers(py, |t| frame_at(c, t).torsion)
}

/// The Frenet frame as a dict of arrays (each with a leading axis where `t` is an array); the binormal
/// has 3 coordinates, the other vectors the curve's.
pub fn frame<'py>(c: &impl Curve, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let params = Params::read(t, c.domain(), "t")?;
    let frames: Vec<Frame> = params.values().iter().map(|&t| frame_at(c, t)).collect();
    let out = pyo3::types::PyDict::new(py);
    let dim = c.dim();
    let vector = |f: fn(&Frame) -> DVec3, dim: usize| {
        let mut k = frames.iter();
        params.points(py, dim, |_| f(k.next().expect("one frame per parameter")))
    };
    out.set_item("point", vector(|f| f.point, dim))?;
    out.set_item("tangent", vector(|f| f.tangent, dim))?;
    out.set_item("normal", vector(|f| f.normal, dim))?;
    // B = T×N leaves the plane of a 2-D curve: always 3 coordinates.
    out.set_item("binormal", vector(|f| f.binormal, 3))?;
    let scalar = |f: fn(&Frame) -> f64| {
        let mut k = frames.iter();
        params.numbers(py, |_| f(k.next().expect("one frame per parameter")))
    };
    out.set_item("curvature", scalar(|f| f.curvature)?)?;
    out.set_item("torsion", scalar(|f| f.torsion)?)?;
    out.set_item("speed", scalar(|f| f.speed)?)?;
    Ok(out.into_any())
}

/// The curvature comb: at `samples + 1` uniform parameters of every piece, the point X and the tooth's
/// tip X + scale·κ·N (N towards the centre of curvature; the tip is X where κ = 0).
pub fn comb<'py>(c: &impl Curve, py: Python<'py>, samples: usize, scale: f64) -> PyResult<Bound<'py, PyTuple>> {
    if samples == 0 || samples > 1_000_000 || !scale.is_finite() {
        return Err(bad(format!("comb needs 1 ≤ samples ≤ 10⁶ and a finite scale, got {samples} and {scale}")));
    }
    let (mut base, mut tips) = (Vec::new(), Vec::new());
    for seg in c.pieces()? {
        for k in 0..=samples {
            let f = Frame::from_derivatives(&seg.eval_d3(k as f64 / samples as f64));
            let tooth = f.normal * (f.curvature * scale);
            base.push(f.point);
            tips.push(if tooth.is_finite() { f.point + tooth } else { f.point });
        }
    }
    PyTuple::new(py, [points_out(py, &base, c.dim()), points_out(py, &tips, c.dim())])
}

/// The methods every curve class has, with the class's own (`$extra`) in the same `#[pymethods]` block.
macro_rules! curve_class {
    ($t:ty, { $($extra:tt)* }) => {
        #[pymethods]
        impl $t {
            /// The point at t: shape (d,) for a number, (m, d) for an array of m parameters.
            fn eval<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                crate::curve::eval(self, py, t)
            }
            /// The derivative of this order with respect to the parameter at t (shapes as `eval`).
            #[pyo3(signature = (t, order=1))]
            fn derivative<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>, order: usize) -> PyResult<Bound<'py, PyAny>> {
                crate::curve::derivative(self, py, t, order)
            }
            /// Curvature κ = ‖X'×X''‖/‖X'‖³ at t (1/length; NaN where X' = 0): a float or an (m,) array.
            fn curvature<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                crate::curve::curvature(self, py, t)
            }
            /// Torsion τ = det(X', X'', X''')/‖X'×X''‖² at t (NaN where κ = 0).
            fn torsion<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                crate::curve::torsion(self, py, t)
            }
            /// The Frenet frame at t: a dict with point, tangent, normal (towards the centre of curvature),
            /// binormal (always 3 coordinates), curvature, torsion, speed ‖X'‖.
            fn frame<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                crate::curve::frame(self, py, t)
            }
            /// The curvature comb for plotting: (points, tips), each of shape (pieces·(samples+1), d), a
            /// tooth from X to X + scale·κ·N at uniform parameters of each Bézier piece.
            #[pyo3(signature = (samples=64, scale=1.0))]
            fn comb<'py>(&self, py: Python<'py>, samples: usize, scale: f64) -> PyResult<Bound<'py, PyTuple>> {
                crate::curve::comb(self, py, samples, scale)
            }
            /// The coordinates of the control points: 2 or 3.
            #[getter]
            fn dim(&self) -> usize {
                crate::curve::Curve::dim(self)
            }
            /// The parameter domain (lo, hi) of `eval`.
            #[getter]
            fn domain(&self) -> (f64, f64) {
                let [a, b] = crate::curve::Curve::domain(self);
                (a, b)
            }
            $($extra)*
        }
    };
}

/// One rational Bézier segment: `RationalBezier(points, weights=None, interval=(0, 1))`, points of shape
/// (n+1, 2) or (n+1, 3), n+1 positive weights (all 1 when left out). `eval` and the other methods take the
/// segment's own parameter t in [0, 1]; `interval` is where it sits in a composite curve.
#[pyclass(name = "RationalBezier", module = "ratbez", frozen)]
#[derive(Clone)]
pub struct PyRationalBezier {
    pub seg: RationalBezier,
    pub dim: usize,
}

impl Curve for PyRationalBezier {
    fn dim(&self) -> usize {
        self.dim
    }
    fn domain(&self) -> [f64; 2] {
        [0.0, 1.0]
    }
    fn derivatives_at(&self, t: f64, order: usize) -> Vec<DVec3> {
        self.seg.derivatives(t, order)
    }
    fn pieces(&self) -> PyResult<Vec<RationalBezier>> {
        Ok(vec![self.seg.clone()])
    }
}

impl PyRationalBezier {
    pub fn of(seg: RationalBezier, dim: usize) -> Self {
        PyRationalBezier { seg, dim }
    }
}

fn weights_or_ones(weights: Option<Bound<'_, PyAny>>, n: usize) -> PyResult<Vec<f64>> {
    weights.filter(|w| !w.is_none()).map_or_else(|| Ok(vec![1.0; n]), |w| numbers_in(&w, "weights"))
}

curve_class!(PyRationalBezier, {
    #[new]
    #[pyo3(signature = (points, weights=None, interval=(0.0, 1.0)))]
    fn new(points: Bound<'_, PyAny>, weights: Option<Bound<'_, PyAny>>, interval: (f64, f64)) -> PyResult<Self> {
        let (points, dim) = points_in(&points, "RationalBezier")?;
        let weights = weights_or_ones(weights, points.len())?;
        let seg = RationalBezier::with_interval(points, weights, [interval.0, interval.1]).map_err(core_err)?;
        Ok(PyRationalBezier { seg, dim })
    }
    /// The control points, shape (n+1, d).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        points_out(py, self.seg.points(), self.dim)
    }
    /// The weights, shape (n+1,).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        numbers_out(py, self.seg.weights())
    }
    /// The degree n.
    #[getter]
    fn degree(&self) -> usize {
        self.seg.degree()
    }
    /// The segment's interval in a composite curve.
    #[getter]
    fn interval(&self) -> (f64, f64) {
        let [a, b] = self.seg.interval();
        (a, b)
    }
    /// The same control points with these weights.
    fn with_weights(&self, weights: Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyRationalBezier {
            seg: self.seg.with_weights(numbers_in(&weights, "weights")?).map_err(core_err)?,
            dim: self.dim,
        })
    }
    /// The length of the curve, to a relative accuracy `tol` (adaptive Gauss–Legendre).
    #[pyo3(signature = (tol=ARCLENGTH_TOL))]
    fn arclength(&self, tol: f64) -> PyResult<f64> {
        check_tol(tol)?;
        Ok(self.seg.arclength(tol).0)
    }
    /// The two halves at t (de Casteljau), each a segment of the same degree.
    fn split(&self, t: f64) -> PyResult<(Self, Self)> {
        let (a, b) = self.seg.subdivide(t).map_err(core_err)?;
        Ok((PyRationalBezier::of(a, self.dim), PyRationalBezier::of(b, self.dim)))
    }
    /// The same curve one degree higher.
    fn elevate(&self) -> PyResult<Self> {
        Ok(PyRationalBezier::of(self.seg.elevate().map_err(core_err)?, self.dim))
    }
    fn __repr__(&self) -> String {
        format!("RationalBezier(degree={}, dim={}, weights={:?})", self.seg.degree(), self.dim, self.seg.weights())
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyRationalBezier>().is_ok_and(|o| o.get().seg == self.seg && o.get().dim == self.dim)
    }
});

fn check_tol(tol: f64) -> PyResult<()> {
    if tol > 0.0 && tol < 1.0 {
        Ok(())
    } else {
        Err(bad(format!("tol must be in (0, 1), got {tol}")))
    }
}

/// Segments end to end: `CompositeCurve(segments, closed=False)`; each segment's interval places it on the
/// global parameter (`eval(u)`, u in `domain`).
#[pyclass(name = "CompositeCurve", module = "ratbez", frozen)]
#[derive(Clone)]
pub struct PyCompositeCurve {
    pub curve: CompositeCurve,
    pub dim: usize,
}

impl Curve for PyCompositeCurve {
    fn dim(&self) -> usize {
        self.dim
    }
    fn domain(&self) -> [f64; 2] {
        self.curve.domain()
    }
    fn derivatives_at(&self, u: f64, order: usize) -> Vec<DVec3> {
        let (i, t) = self.curve.locate(u).expect("u is within the domain (checked when read)");
        self.curve.segments()[i].derivatives_u(t, order)
    }
    fn pieces(&self) -> PyResult<Vec<RationalBezier>> {
        Ok(self.curve.segments().to_vec())
    }
}

impl PyCompositeCurve {
    pub fn of(curve: CompositeCurve, dim: usize) -> Self {
        PyCompositeCurve { curve, dim }
    }
}

curve_class!(PyCompositeCurve, {
    #[new]
    #[pyo3(signature = (segments, closed=false))]
    fn new(segments: Vec<Bound<'_, PyAny>>, closed: bool) -> PyResult<Self> {
        let mut segs = Vec::with_capacity(segments.len());
        let mut dim = 2;
        for (i, s) in segments.iter().enumerate() {
            let s = s.cast::<PyRationalBezier>().map_err(|_| {
                bad(format!("CompositeCurve: segment {i} is a {}, not a RationalBezier", crate::convert::type_name(s)))
            })?;
            dim = dim.max(s.get().dim);
            segs.push(s.get().seg.clone());
        }
        Ok(PyCompositeCurve { curve: CompositeCurve::new(segs, closed).map_err(core_err)?, dim })
    }
    /// The segments.
    #[getter]
    fn segments(&self) -> Vec<PyRationalBezier> {
        self.curve.segments().iter().map(|s| PyRationalBezier::of(s.clone(), self.dim)).collect()
    }
    /// Whether the last segment ends where the first starts.
    #[getter]
    fn closed(&self) -> bool {
        self.curve.is_closed()
    }
    /// The joints' parameters with the domain's ends, shape (segments+1,).
    #[getter]
    fn knots<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        numbers_out(py, &self.curve.knots())
    }
    /// The weights of each segment.
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyAny>> {
        self.curve.segments().iter().map(|s| numbers_out(py, s.weights())).collect()
    }
    /// The length of the curve, to a relative accuracy `tol`.
    #[pyo3(signature = (tol=ARCLENGTH_TOL))]
    fn arclength(&self, tol: f64) -> PyResult<f64> {
        check_tol(tol)?;
        Ok(self.curve.segments().iter().map(|s| s.arclength(tol).0).sum())
    }
    /// The curve as one rational B-spline (C0 knots at the joints, removed where the curve is smoother).
    fn to_bspline(&self) -> PyResult<PyBSplineCurve> {
        let b = BSplineCurve::from_segments(self.curve.segments()).map_err(core_err)?;
        Ok(PyBSplineCurve { curve: b, dim: self.dim })
    }
    fn __len__(&self) -> usize {
        self.curve.segments().len()
    }
    fn __repr__(&self) -> String {
        let degrees: Vec<usize> = self.curve.segments().iter().map(|s| s.degree()).collect();
        format!("CompositeCurve(segments={}, degrees={degrees:?}, closed={})", degrees.len(), self.curve.is_closed())
    }
});

/// A rational B-spline: `BSplineCurve(degree, knots, points, weights=None)`, with len(points) + degree + 1
/// knots (clamped or not); `eval(u)` on the knot domain [knots[p], knots[n+1]].
#[pyclass(name = "BSplineCurve", module = "ratbez", frozen)]
#[derive(Clone)]
pub struct PyBSplineCurve {
    pub curve: BSplineCurve,
    pub dim: usize,
}

impl Curve for PyBSplineCurve {
    fn dim(&self) -> usize {
        self.dim
    }
    fn domain(&self) -> [f64; 2] {
        self.curve.domain()
    }
    fn derivatives_at(&self, u: f64, order: usize) -> Vec<DVec3> {
        self.curve.derivatives_at(u, order)
    }
    fn pieces(&self) -> PyResult<Vec<RationalBezier>> {
        self.curve.to_segments().map_err(core_err)
    }
}

curve_class!(PyBSplineCurve, {
    #[new]
    #[pyo3(signature = (degree, knots, points, weights=None))]
    fn new(
        degree: usize,
        knots: Bound<'_, PyAny>,
        points: Bound<'_, PyAny>,
        weights: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (points, dim) = points_in(&points, "BSplineCurve")?;
        let weights = weights_or_ones(weights, points.len())?;
        let curve = BSplineCurve::new(degree, numbers_in(&knots, "knots")?, points, weights).map_err(core_err)?;
        Ok(PyBSplineCurve { curve, dim })
    }
    /// The degree p.
    #[getter]
    fn degree(&self) -> usize {
        self.curve.degree()
    }
    /// The knot vector, shape (n+p+2,).
    #[getter]
    fn knots<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        numbers_out(py, self.curve.knots())
    }
    /// The poles, shape (n+1, d).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        points_out(py, self.curve.points(), self.dim)
    }
    /// The weights, shape (n+1,).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        numbers_out(py, self.curve.weights())
    }
    /// The same knots and poles with these weights.
    fn with_weights(&self, weights: Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyBSplineCurve {
            curve: self.curve.with_weights(numbers_in(&weights, "weights")?).map_err(core_err)?,
            dim: self.dim,
        })
    }
    /// The length of the curve, to a relative accuracy `tol`.
    #[pyo3(signature = (tol=ARCLENGTH_TOL))]
    fn arclength(&self, tol: f64) -> PyResult<f64> {
        check_tol(tol)?;
        Ok(self.curve.arclength(tol).map_err(core_err)?.0)
    }
    /// The two parts at u (a knot inserted to full multiplicity), each a B-spline.
    fn split(&self, u: f64) -> PyResult<(Self, Self)> {
        let (a, b) = self.curve.split_at(u).map_err(core_err)?;
        Ok((PyBSplineCurve { curve: a, dim: self.dim }, PyBSplineCurve { curve: b, dim: self.dim }))
    }
    /// The same curve one degree higher (its continuity at every knot kept).
    fn elevate(&self) -> PyResult<Self> {
        Ok(PyBSplineCurve { curve: self.curve.elevate().map_err(core_err)?, dim: self.dim })
    }
    /// The exact rational Bézier segments, one per non-empty knot span.
    fn to_composite(&self) -> PyResult<PyCompositeCurve> {
        Ok(PyCompositeCurve { curve: self.curve.to_composite().map_err(core_err)?, dim: self.dim })
    }
    fn __repr__(&self) -> String {
        let c = &self.curve;
        format!("BSplineCurve(degree={}, poles={}, knots={:?})", c.degree(), c.points().len(), c.knots())
    }
});
