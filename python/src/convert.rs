//! Python values in and out: array-likes of points and weights (numpy arrays of any dtype or nested lists,
//! copied into f64), parameters as a scalar or an array, and the library's errors as Python exceptions.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike1, PyArrayLike2, PyArrayLike3};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use ratbez_core::{CoreError, DVec3};
use ratbez_exchange::ExchangeError;
use ratbez_opt::OptError;

use crate::FairingError;

/// A `ValueError` with `message`.
pub fn bad(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// The library's error as the exception a script expects: `OSError` for a file that cannot be read or
/// written, `FairingError` where a solve failed, `ValueError` for everything the input is to blame for.
pub fn core_err(e: CoreError) -> PyErr {
    match e {
        CoreError::Io { .. } => PyOSError::new_err(e.to_string()),
        CoreError::NoConvergence { .. } => FairingError::new_err(e.to_string()),
        e => bad(e.to_string()),
    }
}

/// [`core_err`] for the fairing crate's errors.
pub fn opt_err(e: OptError) -> PyErr {
    match e {
        OptError::Core(e) => core_err(e),
        e @ OptError::Solver { .. } => FairingError::new_err(e.to_string()),
        e => bad(e.to_string()),
    }
}

/// [`core_err`] for the exchange crate's errors.
pub fn exchange_err(e: ExchangeError) -> PyErr {
    match e {
        ExchangeError::Core(e) => core_err(e),
        e => bad(e.to_string()),
    }
}

/// The coordinates of one point, 2 or 3 of them (z = 0 for 2).
fn point_of(row: &[f64], arg: &str, k: usize) -> PyResult<DVec3> {
    let p = match *row {
        [x, y] => DVec3::new(x, y, 0.0),
        [x, y, z] => DVec3::new(x, y, z),
        _ => return Err(bad(format!("{arg}: a point has 2 or 3 coordinates, point {k} has {}", row.len()))),
    };
    if !p.is_finite() {
        return Err(bad(format!("{arg}: point {k} is not finite: {row:?}")));
    }
    Ok(p)
}

/// An array-like of numbers of `D` dimensions (numpy's conversion), or a `ValueError` saying what `arg`
/// must be.
fn array<'py, D: numpy::ndarray::Dimension + 'py>(
    v: &Bound<'py, PyAny>,
    arg: &str,
    shape: &str,
) -> PyResult<numpy::PyArrayLike<'py, f64, D, AllowTypeChange>> {
    v.extract()
        .map_err(|_| bad(format!("{arg} must be an array-like of numbers of shape {shape}, got {}", describe(v))))
}

/// A value for messages: its type, and its shape where it has one.
fn describe(v: &Bound<'_, PyAny>) -> String {
    match v.getattr("shape") {
        Ok(shape) => format!("{} of shape {shape}", type_name(v)),
        Err(_) => type_name(v),
    }
}

/// Points from an `(n, 2)` or `(n, 3)` array-like, with their dimension.
pub fn points_in(points: &Bound<'_, PyAny>, arg: &str) -> PyResult<(Vec<DVec3>, usize)> {
    let points: PyArrayLike2<'_, f64, AllowTypeChange> = array(points, &format!("{arg}: points"), "(n, 2) or (n, 3)")?;
    let a = points.as_array();
    let (n, d) = a.dim();
    if n == 0 {
        return Err(bad(format!("{arg}: no control points")));
    }
    if d != 2 && d != 3 {
        return Err(bad(format!("{arg}: points must have shape (n, 2) or (n, 3), got ({n}, {d})")));
    }
    let points: PyResult<Vec<DVec3>> =
        a.rows().into_iter().enumerate().map(|(k, r)| point_of(&r.to_vec(), arg, k)).collect();
    Ok((points?, d))
}

/// A net of points from an `(m, n, 2|3)` array-like: the rows, n points each, and the dimension.
pub fn net_in(points: &Bound<'_, PyAny>, arg: &str) -> PyResult<(Vec<Vec<DVec3>>, usize)> {
    let points: PyArrayLike3<'_, f64, AllowTypeChange> =
        array(points, &format!("{arg}: points"), "(m, n, 2) or (m, n, 3)")?;
    let a = points.as_array();
    let (m, n, d) = a.dim();
    if m == 0 || n == 0 || (d != 2 && d != 3) {
        return Err(bad(format!("{arg}: points must have shape (m, n, 2) or (m, n, 3), got ({m}, {n}, {d})")));
    }
    let rows = (0..m)
        .map(|i| (0..n).map(|j| point_of(&a.slice(numpy::ndarray::s![i, j, ..]).to_vec(), arg, i * n + j)).collect())
        .collect::<PyResult<Vec<Vec<DVec3>>>>()?;
    Ok((rows, d))
}

/// A 1-D array-like of numbers (weights, knots); `arg` names it in the error.
pub fn numbers_in(values: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<f64>> {
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = array(values, arg, "(n,)")?;
    Ok(a.as_array().to_vec())
}

/// A 2-D array-like of weights as rows.
pub fn rows_in(values: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<Vec<f64>>> {
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = array(values, arg, "(m, n)")?;
    Ok(a.as_array().rows().into_iter().map(|r| r.to_vec()).collect())
}

/// The first `dim` coordinates of a point.
pub fn coords(p: DVec3, dim: usize) -> impl Iterator<Item = f64> {
    p.to_array().into_iter().take(dim)
}

/// Points as an `(n, dim)` array.
pub fn points_out<'py>(py: Python<'py>, points: &[DVec3], dim: usize) -> Bound<'py, PyAny> {
    let flat: Vec<f64> = points.iter().flat_map(|p| coords(*p, dim)).collect();
    Array2::from_shape_vec((points.len(), dim), flat).expect("n·dim values").into_pyarray(py).into_any()
}

/// A net as an `(m, n, dim)` array.
pub fn net_out<'py>(py: Python<'py>, points: &[DVec3], [m, n]: [usize; 2], dim: usize) -> Bound<'py, PyAny> {
    let flat: Vec<f64> = points.iter().flat_map(|p| coords(*p, dim)).collect();
    Array3::from_shape_vec((m, n, dim), flat).expect("m·n·dim values").into_pyarray(py).into_any()
}

/// Numbers as a 1-D array.
pub fn numbers_out<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyAny> {
    Array1::from(values.to_vec()).into_pyarray(py).into_any()
}

/// Numbers as an `(m, n)` array.
pub fn grid_out<'py>(py: Python<'py>, values: &[f64], [m, n]: [usize; 2]) -> Bound<'py, PyAny> {
    Array2::from_shape_vec((m, n), values.to_vec()).expect("m·n values").into_pyarray(py).into_any()
}

/// How far outside its domain, relative to the domain's magnitude, a parameter is taken as the end.
pub const ENDS_TOL: f64 = 1e-12;

/// Parameters given as a scalar or as an array-like of them.
pub enum Params {
    /// One parameter: results without the leading axis.
    One(f64),
    /// Several: results with a leading axis of their count.
    Many(Vec<f64>),
}

impl Params {
    /// Read `t` (a Python number, a 0-d array, or an array-like of numbers), each within `[lo, hi]` (to
    /// [`ENDS_TOL`], and then clamped to it).
    pub fn read(t: &Bound<'_, PyAny>, [lo, hi]: [f64; 2], name: &str) -> PyResult<Params> {
        let params = match t.extract::<f64>() {
            Ok(v) => Params::One(v),
            Err(_) => {
                let a: PyArrayLike1<'_, f64, AllowTypeChange> = t.extract().map_err(|_| {
                    bad(format!("{name} must be a number or a 1-D array of numbers, got {}", type_name(t)))
                })?;
                Params::Many(a.as_array().to_vec())
            }
        };
        // A parameter a rounding off an end (as CAD files store an edge's range beside its curve's knots) is
        // that end.
        let tol = ENDS_TOL * lo.abs().max(hi.abs()).max(hi - lo).max(1.0);
        let clamp = |v: f64| -> PyResult<f64> {
            if (lo - tol..=hi + tol).contains(&v) {
                Ok(v.clamp(lo, hi))
            } else {
                Err(bad(format!("{name} = {v} is outside the domain [{lo}, {hi}]")))
            }
        };
        Ok(match params {
            Params::One(v) => Params::One(clamp(v)?),
            Params::Many(vs) => Params::Many(vs.into_iter().map(clamp).collect::<PyResult<_>>()?),
        })
    }

    /// The parameters.
    pub fn values(&self) -> &[f64] {
        match self {
            Params::One(v) => std::slice::from_ref(v),
            Params::Many(v) => v,
        }
    }

    /// Points at each parameter: shape `(dim,)` for one, `(m, dim)` for several.
    pub fn points<'py>(&self, py: Python<'py>, dim: usize, mut f: impl FnMut(f64) -> DVec3) -> Bound<'py, PyAny> {
        let pts: Vec<DVec3> = self.values().iter().map(|&t| f(t)).collect();
        match self {
            Params::One(_) => numbers_out(py, &coords(pts[0], dim).collect::<Vec<_>>()),
            Params::Many(_) => points_out(py, &pts, dim),
        }
    }

    /// A number at each parameter: a float for one, shape `(m,)` for several.
    pub fn numbers<'py>(&self, py: Python<'py>, mut f: impl FnMut(f64) -> f64) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Params::One(t) => Ok(f(*t).into_pyobject(py)?.into_any()),
            Params::Many(ts) => Ok(numbers_out(py, &ts.iter().map(|&t| f(t)).collect::<Vec<_>>())),
        }
    }
}

/// The Python type name of `v`, for messages.
pub fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}
