//! `fair`, `fair_many`, `energy` and the report they give.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyModule};
use ratbez_core::document::Patch;
use ratbez_core::ElementPath;
use ratbez_opt::bspline::{energy_bspline, energy_bspline_surface, fair_bspline, fair_bspline_surface};
use ratbez_opt::curve::{fair_curve_g2, JointReport};
use ratbez_opt::document::DocumentFairing as _;
use ratbez_opt::surface::{energy_patch, fair_patch, FairedAs};
use ratbez_opt::{energy_curve_with, energy_segment_with, fair_curve_with, fair_segment_with, FairingReport};
use ratbez_opt::{Continuity, SolveOptions};
use rayon::prelude::*;

use crate::convert::{bad, core_err, numbers_out, opt_err};
use std::borrow::Cow;

use crate::element::{Element, Handle};
use crate::json::to_py;
use crate::settings::{weight_bounds, Settings, Spec};

/// What a fairing did: `before`, `after`, `iterations`, `converged`, `local_minimum`, `weights`,
/// `termination`, `outcome`; for a composite curve the sums and conjunctions over `segments` (each a
/// report of its own) and `joints` (G2).
#[pyclass(name = "FairReport", module = "ratbez", frozen)]
pub struct PyFairReport {
    report: FairingReport,
    /// Rows × columns of a net's weights (a tensor patch's, a B-spline surface's); `None`: a flat list.
    shape: Option<[usize; 2]>,
    segments: Vec<Py<PyFairReport>>,
    joints: Vec<JointReport>,
}

impl PyFairReport {
    fn single(report: FairingReport, shape: Option<[usize; 2]>) -> Self {
        PyFairReport { report, shape, segments: Vec::new(), joints: Vec::new() }
    }

    /// The report of a composite curve: the sums over its segments, `outcome` the first segment's that is
    /// not a verified minimum (or theirs when all are), and each segment's own report.
    fn composite(py: Python<'_>, reports: Vec<FairingReport>, joints: Vec<JointReport>) -> PyResult<Self> {
        let mut total = reports.first().cloned().ok_or_else(|| bad("a curve without segments"))?;
        total.before = reports.iter().map(|r| r.before).sum();
        total.after = reports.iter().map(|r| r.after).sum();
        total.iterations = reports.iter().map(|r| r.iterations).sum();
        total.gradient_norm = reports.iter().map(|r| r.gradient_norm).fold(0.0, f64::max);
        total.hessian_positive_definite = reports.iter().all(|r| r.hessian_positive_definite);
        // The outcome of the first segment that did not converge, else of the first not at a verified minimum
        // (a saddle), else theirs.
        let worst =
            reports.iter().find(|r| !r.converged()).or_else(|| reports.iter().find(|r| !r.is_verified_minimum()));
        if let Some(worst) = worst {
            total.outcome = worst.outcome;
        }
        let verified = reports.iter().filter(|r| r.is_verified_minimum()).count();
        total.termination = format!("{verified} of {} segments at a verified minimum", reports.len()).into();
        // Weights, bounds and normalisation are each segment's own (in `segments`): their indices are per segment.
        total.weights = Vec::new();
        total.active_bounds = Vec::new();
        total.normalisation = None;
        let segments =
            reports.into_iter().map(|r| Py::new(py, PyFairReport::single(r, None))).collect::<PyResult<Vec<_>>>()?;
        let out = PyFairReport { report: total, shape: None, segments, joints };
        Ok(out)
    }
}

#[pymethods]
impl PyFairReport {
    /// The criterion with the element's weights.
    #[getter]
    fn before(&self) -> f64 {
        self.report.before
    }
    /// The criterion with the weights written.
    #[getter]
    fn after(&self) -> f64 {
        self.report.after
    }
    /// Newton iterations (0 for closed forms).
    #[getter]
    fn iterations(&self) -> u64 {
        self.report.iterations
    }
    /// The stopping test passed (a minimum, or a saddle where the Hessian is not positive definite).
    #[getter]
    fn converged(&self) -> bool {
        self.report.converged() && self.segments.iter().all(|s| s.get().report.converged())
    }
    /// A verified (possibly bounded) minimum, a closed form or nothing to fair: the weights were written.
    #[getter]
    fn local_minimum(&self) -> bool {
        self.report.is_verified_minimum() && self.segments.iter().all(|s| s.get().report.is_verified_minimum())
    }
    /// How it ended: verified_minimum, bounded_minimum, closed_form, nothing_to_fair, saddle,
    /// iteration_budget, degenerate_drift, stalled, no_closed_form.
    #[getter]
    fn outcome(&self) -> &'static str {
        self.report.outcome.as_str()
    }
    /// Why it stopped, in words.
    #[getter]
    fn termination(&self) -> String {
        self.report.termination.to_string()
    }
    /// The weights written (the element's own where no minimum was verified): shape (n+1,), (m+1, n+1) for
    /// a net; for a composite curve a list, one array per segment.
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if !self.segments.is_empty() {
            let each: Vec<Bound<'py, PyAny>> =
                self.segments.iter().map(|s| s.get().weights(py)).collect::<PyResult<_>>()?;
            return Ok(PyList::new(py, each)?.into_any());
        }
        Ok(match self.shape {
            None => numbers_out(py, &self.report.weights),
            Some(shape) => crate::convert::grid_out(py, &self.report.weights, shape),
        })
    }
    /// max |ω ∂F/∂ω| at the result.
    #[getter]
    fn gradient_norm(&self) -> f64 {
        self.report.gradient_norm
    }
    /// The weights on a bound at the result: dicts with index, side, bound, multiplier.
    #[getter]
    fn active_bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(&self.report.active_bounds).map_err(|e| bad(e.to_string()))?;
        to_py(py, &v)
    }
    /// How the weights were normalised, where the criterion says (plate, B-splines).
    #[getter]
    fn normalisation(&self) -> Option<String> {
        self.report.normalisation.clone()
    }
    /// A composite curve's reports, one per segment (empty otherwise).
    #[getter]
    fn segments(&self, py: Python<'_>) -> Vec<Py<PyFairReport>> {
        self.segments.iter().map(|s| s.clone_ref(py)).collect()
    }
    /// G2: each joint's dict (index, reachable, reason, curvature_before, curvature_after).
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let list = PyList::empty(py);
        for j in &self.joints {
            let d = PyDict::new(py);
            d.set_item("index", j.index)?;
            d.set_item("reachable", j.reachable)?;
            d.set_item("reason", j.reason.clone())?;
            d.set_item("curvature_before", j.curvature_before.to_vec())?;
            d.set_item("curvature_after", j.curvature_after.to_vec())?;
            list.append(d)?;
        }
        Ok(list.into_any())
    }
    /// The report as `ratbez fair` prints it (a dict of plain values).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if self.segments.is_empty() {
            let v = serde_json::to_value(&self.report).map_err(|e| bad(e.to_string()))?;
            return to_py(py, &v);
        }
        let d = PyDict::new(py);
        let each: Vec<Bound<'py, PyAny>> =
            self.segments.iter().map(|s| s.get().to_dict(py)).collect::<PyResult<_>>()?;
        d.set_item("segments", each)?;
        d.set_item("joints", self.joints(py)?)?;
        Ok(d.into_any())
    }
    fn __repr__(&self) -> String {
        let r = &self.report;
        let parts =
            if self.segments.is_empty() { String::new() } else { format!(", segments={}", self.segments.len()) };
        format!(
            "FairReport(outcome='{}', before={}, after={}, iterations={}{parts}, termination={:?})",
            r.outcome.as_str(),
            r.before,
            r.after,
            r.iterations,
            r.termination
        )
    }
}

/// The faired element (the weights the report gives) and the report, without the GIL.
pub enum Faired {
    One(Element<'static>, FairingReport, Option<[usize; 2]>),
    Curve(Element<'static>, Vec<FairingReport>, Vec<JointReport>),
}

impl Faired {
    fn into_py(self, py: Python<'_>) -> PyResult<(Py<PyAny>, Py<PyFairReport>)> {
        match self {
            Faired::One(e, r, shape) => Ok((e.into_py(py)?, Py::new(py, PyFairReport::single(r, shape))?)),
            Faired::Curve(e, rs, joints) => {
                Ok((e.into_py(py)?, Py::new(py, PyFairReport::composite(py, rs, joints)?)?))
            }
        }
    }
}

fn net_shape(e: &Element<'_>) -> Option<[usize; 2]> {
    match e {
        Element::Tensor(t, _) => Some([t.degree().0 + 1, t.degree().1 + 1]),
        Element::BSplineSurface(s, _) => Some(s.counts()),
        _ => None,
    }
}

/// Fair one element by `spec`: pure Rust, so it runs on rayon's pool with the GIL released.
pub fn fair_element(e: &Element<'_>, spec: &Spec, opts: &SolveOptions, what: &ElementPath) -> PyResult<Faired> {
    let written = |r: FairingReport, own: &[f64]| r.written_or_kept(own);
    Ok(match (e, spec) {
        (Element::Segment(s, d), Spec::Curve(spec)) => {
            let r = written(fair_segment_with(s, spec, opts, what).map_err(opt_err)?, s.weights());
            Faired::One(Element::Segment(Cow::Owned(s.with_weights(r.weights.clone()).map_err(core_err)?), *d), r, None)
        }
        (Element::Composite(c, d), Spec::Curve(spec)) => {
            let (reports, joints) = if spec.continuity() == Continuity::G2 {
                let r = fair_curve_g2(c, spec, opts, what).map_err(opt_err)?;
                (r.segments, r.joints)
            } else {
                (fair_curve_with(c, spec, opts, what).map_err(opt_err)?, Vec::new())
            };
            let mut faired = c.as_ref().clone();
            let mut kept = Vec::with_capacity(reports.len());
            for (i, (r, s)) in reports.into_iter().zip(c.segments()).enumerate() {
                let r = written(r, s.weights());
                faired.set_weights(i, r.weights.clone()).map_err(core_err)?;
                kept.push(r);
            }
            Faired::Curve(Element::Composite(Cow::Owned(faired), *d), kept, joints)
        }
        (Element::BSpline(b, d), Spec::Curve(spec)) => {
            let (faired, r) = fair_bspline(b, spec, opts, what).map_err(opt_err)?;
            Faired::One(Element::BSpline(Cow::Owned(faired), *d), r, None)
        }
        (Element::BSplineSurface(s, d), Spec::Surface(spec)) => {
            let (faired, r) = fair_bspline_surface(s, Some(spec), opts, what).map_err(opt_err)?;
            Faired::One(Element::BSplineSurface(Cow::Owned(faired), *d), r, Some(s.counts()))
        }
        (e, Spec::Surface(spec)) => {
            let p = e.patch().ok_or_else(|| bad("a surface criterion on a curve"))?;
            let r = fair_patch(&p, Some(spec), [false; 4], opts, what).map_err(opt_err)?;
            let weights = if r.is_verified_minimum() { r.weights.clone() } else { own_weights(&p) };
            let faired = match &p {
                Patch::Tensor(t) => Element::Tensor(Cow::Owned(t.with_weights(weights).map_err(core_err)?), e.dim()),
                Patch::Triangle(t) => {
                    Element::Triangle(Cow::Owned(t.with_weights(weights).map_err(core_err)?), e.dim())
                }
            };
            Faired::One(faired, r, net_shape(e))
        }
        _ => return Err(bad("a curve criterion on a surface")),
    })
}

fn own_weights(p: &Patch) -> Vec<f64> {
    match p {
        Patch::Tensor(t) => t.weights().to_vec(),
        Patch::Triangle(t) => t.weights().to_vec(),
    }
}

/// The criterion on `e` with its weights: one value, or one per segment of a composite curve.
fn energy_element(e: &Element<'_>, spec: &Spec, what: &ElementPath) -> PyResult<Vec<f64>> {
    Ok(match (e, spec) {
        (Element::Segment(s, _), Spec::Curve(spec)) => vec![energy_segment_with(s, spec, what).map_err(opt_err)?],
        (Element::Composite(c, _), Spec::Curve(spec)) => energy_curve_with(c, spec, what).map_err(opt_err)?,
        (Element::BSpline(b, _), Spec::Curve(spec)) => vec![energy_bspline(b, spec, what).map_err(opt_err)?],
        (Element::BSplineSurface(s, _), Spec::Surface(_)) => vec![energy_bspline_surface(s, what).map_err(opt_err)?],
        (e, Spec::Surface(spec)) => {
            let p = e.patch().ok_or_else(|| bad("a surface criterion on a curve"))?;
            vec![energy_patch(&p, spec, FairedAs::Alone, what).map_err(opt_err)?]
        }
        _ => return Err(bad("a curve criterion on a surface")),
    })
}

/// Read the keyword arguments shared by `fair`, `fair_many` and `energy`.
#[allow(clippy::too_many_arguments)]
fn settings(
    criterion: Option<String>,
    alpha: f64,
    beta: f64,
    at: Option<Bound<'_, PyAny>>,
    g2: bool,
    weight_bounds_arg: Option<Bound<'_, PyAny>>,
    max_iters: Option<u64>,
    fixed: Option<Bound<'_, PyAny>>,
) -> PyResult<Settings> {
    Ok(Settings {
        criterion,
        alpha,
        beta,
        at: at.filter(|a| !a.is_none()).map(Bound::unbind),
        g2,
        weight_bounds: weight_bounds(weight_bounds_arg.as_ref())?,
        max_iters,
        fixed: fixed.filter(|f| !f.is_none()).map(Bound::unbind),
    })
}

/// Choose the weights of `curve` (a RationalBezier, CompositeCurve or BSplineCurve; or a TensorPatch,
/// TrianglePatch or BSplineSurface) that minimise the criterion; the control points stay. Returns the
/// element with the weights the report gives (the faired ones at a verified minimum, its own otherwise)
/// and a FairReport.
///
/// criterion: curves "stiffness" (default: α‖X''‖² + β‖X'''‖² at the segment ends, Bonneau 1993 (3.5)),
///     "stiffness-integral", "bending" (cubic chains, Prop. 2.5), "bending-integral" (∫κ² ds); tensor
///     patches "plate" (default), "plate-boundary", "twist"; triangles "stiffness" (default, (6.1)).
/// alpha, beta: the stiffness weights of ‖X''‖² and ‖X'''‖².
/// at: "stiffness" at two parameters (a, b), 0 < a < b < 1, (3.7); "plate-boundary": boundary points.
/// g2: a CompositeCurve faired jointly for equal curvature at its joints.
/// weight_bounds: None for the default bounds [0.1, 10], "none" for only ω > 0, or (lo, hi).
/// max_iters: the Newton iteration budget (default 100).
/// fixed: weight indices held (per segment; [i, j] for tensor patches, [i, j, k] for triangles).
///
/// Raises ValueError for settings that do not apply to the element, FairingError where a solve fails.
#[pyfunction]
#[pyo3(signature = (curve, criterion=None, alpha=0.8, beta=0.2, at=None, g2=false, weight_bounds=None, max_iters=None, fixed=None))]
#[allow(clippy::too_many_arguments)]
pub fn fair(
    py: Python<'_>,
    curve: &Bound<'_, PyAny>,
    criterion: Option<String>,
    alpha: f64,
    beta: f64,
    at: Option<Bound<'_, PyAny>>,
    g2: bool,
    weight_bounds: Option<Bound<'_, PyAny>>,
    max_iters: Option<u64>,
    fixed: Option<Bound<'_, PyAny>>,
) -> PyResult<(Py<PyAny>, Py<PyFairReport>)> {
    let s = settings(criterion, alpha, beta, at, g2, weight_bounds, max_iters, fixed)?;
    let handle = Handle::read(curve, "curve")?;
    let e = handle.element();
    let (spec, opts, what) = (s.spec(py, &e)?, s.options()?, e.path());
    py.detach(|| fair_element(&e, &spec, &opts, &what))?.into_py(py)
}

/// `fair` on every element of `curves` (any mix of the element types; the settings apply to each), in
/// parallel on Rust threads with the GIL released: a list of (faired, report), what `fair` gives one by
/// one, in order.
/// An element the settings do not apply to raises ValueError naming its index.
#[pyfunction]
#[pyo3(signature = (curves, criterion=None, alpha=0.8, beta=0.2, at=None, g2=false, weight_bounds=None, max_iters=None, fixed=None))]
#[allow(clippy::too_many_arguments)]
pub fn fair_many<'py>(
    py: Python<'py>,
    curves: &Bound<'py, PyAny>,
    criterion: Option<String>,
    alpha: f64,
    beta: f64,
    at: Option<Bound<'_, PyAny>>,
    g2: bool,
    weight_bounds: Option<Bound<'_, PyAny>>,
    max_iters: Option<u64>,
    fixed: Option<Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let s = settings(criterion, alpha, beta, at, g2, weight_bounds, max_iters, fixed)?;
    let opts = s.options()?;
    let mut jobs = Vec::new();
    // One spec per kind of element: the settings are checked once, not once per element.
    let mut specs: Vec<(std::mem::Discriminant<Handle>, Spec)> = Vec::new();
    for (i, obj) in curves.try_iter()?.enumerate() {
        let handle = Handle::read(&obj?, &format!("curves[{i}]"))?;
        let kind = std::mem::discriminant(&handle);
        let spec = match specs.iter().find(|(k, _)| *k == kind) {
            // Fixed indices are checked against each element's degree.
            Some((_, spec)) if s.fixed.is_none() => spec.clone(),
            _ => {
                let spec = s.spec(py, &handle.element()).map_err(|err| indexed(py, i, err))?;
                specs.push((kind, spec.clone()));
                spec
            }
        };
        jobs.push((handle, spec));
    }
    let results: Vec<PyResult<Faired>> = py.detach(|| {
        jobs.par_iter()
            .enumerate()
            .map(|(i, (handle, spec))| {
                let what = ElementPath::element("curves").index(i);
                fair_element(&handle.element(), spec, &opts, &what)
            })
            .collect()
    });
    let _paused = GcPause::new(py)?;
    let out = PyList::empty(py);
    for (i, r) in results.into_iter().enumerate() {
        let (element, report) = r.map_err(|err| indexed(py, i, err))?.into_py(py)?;
        out.append(pyo3::types::PyTuple::new(py, [element, report.into_any()])?)?;
    }
    Ok(out)
}

/// Python's cyclic collector paused while a batch's results are made, and resumed (if it ran) when dropped.
/// Every few hundred new tuples start a collection, and the older generations' passes walk every live
/// object: for 10⁴ results that was 3–8 ms of a 40 ms call. No Python code runs meanwhile, and nothing
/// made here is garbage, so nothing is left for the collector to find later.
struct GcPause<'py> {
    gc: Bound<'py, PyModule>,
    was_enabled: bool,
}

impl<'py> GcPause<'py> {
    fn new(py: Python<'py>) -> PyResult<Self> {
        let gc = py.import("gc")?;
        let was_enabled = gc.call_method0("isenabled")?.extract()?;
        if was_enabled {
            gc.call_method0("disable")?;
        }
        Ok(GcPause { gc, was_enabled })
    }
}

impl Drop for GcPause<'_> {
    fn drop(&mut self) {
        if self.was_enabled {
            // Enabling cannot fail short of the interpreter shutting down, when there is nothing to resume.
            let _ = self.gc.call_method0("enable");
        }
    }
}

/// `err` with the element's index in front of its message (same exception type).
fn indexed(py: Python<'_>, i: usize, err: PyErr) -> PyErr {
    let message = err.value(py).to_string();
    if message.starts_with("curves[") {
        return err;
    }
    let ty = err.get_type(py);
    match ty.call1((format!("curves[{i}]: {message}"),)) {
        Ok(v) => PyErr::from_value(v),
        Err(_) => err,
    }
}

/// The criterion of `fair` on `curve` with its current weights (after the criterion's normalisation): a
/// float, or for a CompositeCurve an array with each segment's value.
#[pyfunction]
#[pyo3(signature = (curve, criterion=None, alpha=0.8, beta=0.2, at=None, fixed=None))]
pub fn energy<'py>(
    py: Python<'py>,
    curve: &Bound<'py, PyAny>,
    criterion: Option<String>,
    alpha: f64,
    beta: f64,
    at: Option<Bound<'py, PyAny>>,
    fixed: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = settings(criterion, alpha, beta, at, false, None, None, fixed)?;
    let handle = Handle::read(curve, "curve")?;
    let e = handle.element();
    let (spec, what) = (s.spec(py, &e)?, e.path());
    let values = py.detach(|| energy_element(&e, &spec, &what))?;
    match e {
        Element::Composite(..) => Ok(numbers_out(py, &values)),
        _ => Ok(values[0].into_pyobject(py)?.into_any()),
    }
}

/// `Document.fair()`: every element by its own `fairing` (or the defaults).
pub fn fair_document(
    py: Python<'_>,
    doc: &ratbez_core::document::Document,
) -> PyResult<(ratbez_core::document::Document, ratbez_opt::document::DocumentReport)> {
    py.detach(|| doc.fair(&SolveOptions::default())).map_err(opt_err)
}

/// A FairReport of one element, for the document's report.
pub fn report_object(py: Python<'_>, r: &FairingReport, shape: Option<[usize; 2]>) -> PyResult<Py<PyFairReport>> {
    Py::new(py, PyFairReport::single(r.clone(), shape))
}
