//! The keyword arguments of `fair`, `energy` and `fair_many`, read into the document's fairing settings
//! (the same checks and the same messages as a document's `fairing` object).

use pyo3::prelude::*;
use ratbez_core::document::{
    At, Continuity, CriterionName, FairingSpec, SurfaceCriterionName, SurfaceFairingSpec, WeightBoundsSetting,
};
use ratbez_core::ElementPath;
use ratbez_opt::SolveOptions;

use crate::convert::{bad, core_err, type_name};
use crate::element::Element;

/// The defaults of α and β (Bonneau 1993, §3.2), also of the triangle stiffness (6.1).
const ALPHA: f64 = 0.8;
const BETA: f64 = 0.2;

/// The arguments as given.
pub struct Settings {
    pub criterion: Option<String>,
    pub alpha: f64,
    pub beta: f64,
    pub at: Option<Py<PyAny>>,
    pub g2: bool,
    pub weight_bounds: Option<WeightBoundsSetting>,
    pub max_iters: Option<u64>,
    pub fixed: Option<Py<PyAny>>,
}

/// The fairing of one kind of element, ready to run without the GIL.
#[derive(Clone)]
pub enum Spec {
    Curve(FairingSpec),
    Surface(SurfaceFairingSpec),
}

/// `weight_bounds`: `None` (the default bounds), `"none"` or `False` (only ω > 0), or a pair (lo, hi).
pub fn weight_bounds(value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<WeightBoundsSetting>> {
    let Some(v) = value.filter(|v| !v.is_none()) else { return Ok(None) };
    if v.extract::<bool>().is_ok_and(|b| !b) || v.extract::<String>().is_ok_and(|s| s == "none") {
        return Ok(Some(WeightBoundsSetting::Unbounded));
    }
    let (lo, hi) = v.extract::<(f64, f64)>().map_err(|_| {
        bad(format!("weight_bounds must be None, \"none\" or a pair (lo, hi) with 0 < lo ≤ hi, got {}", type_name(v)))
    })?;
    Ok(Some(WeightBoundsSetting::Range(lo, hi)))
}

/// A criterion name as documents write it; underscores stand for hyphens.
fn name<T: serde::de::DeserializeOwned>(s: &str, names: &str) -> PyResult<T> {
    let kebab = s.replace('_', "-");
    serde_json::from_value(serde_json::Value::String(kebab))
        .map_err(|_| bad(format!("unknown criterion {s:?}: expected one of {names}")))
}

impl Settings {
    /// The solver's options.
    pub fn options(&self) -> PyResult<SolveOptions> {
        let mut opts = SolveOptions::default();
        if let Some(n) = self.max_iters {
            if n == 0 {
                return Err(bad("max_iters must be at least 1"));
            }
            opts.max_iters = n;
        }
        Ok(opts)
    }

    /// The settings for `element`, checked.
    pub fn spec(&self, py: Python<'_>, element: &Element) -> PyResult<Spec> {
        let what = element.path();
        if element.is_surface() {
            return self.surface_spec(py, element, &what).map(Spec::Surface);
        }
        self.curve_spec(py, element, &what).map(Spec::Curve)
    }

    fn curve_spec(&self, py: Python<'_>, element: &Element, what: &ElementPath) -> PyResult<FairingSpec> {
        let names = "\"stiffness\", \"stiffness-integral\", \"bending\", \"bending-integral\"";
        let criterion: CriterionName = name(self.criterion.as_deref().unwrap_or("stiffness"), names)?;
        let mut spec = FairingSpec::new(criterion);
        let uses_alpha = matches!(criterion, CriterionName::Stiffness | CriterionName::StiffnessIntegral);
        spec.alpha = (uses_alpha || self.alpha != ALPHA).then_some(self.alpha);
        spec.beta = (uses_alpha || self.beta != BETA).then_some(self.beta);
        if let Some(at) = &self.at {
            let (a, b) =
                at.bind(py).extract::<(f64, f64)>().map_err(|_| bad("at must be a pair (a, b), 0 < a < b < 1"))?;
            spec.at = Some(At::Params(a, b));
        }
        if let Some(fixed) = &self.fixed {
            let fixed: Vec<usize> =
                fixed.bind(py).extract().map_err(|_| bad("fixed must be a list of weight indices"))?;
            // The largest weight index: per segment, or over a B-spline's poles.
            let last = match element {
                Element::Segment(s, _) => s.degree(),
                Element::Composite(c, _) => c.segments().iter().map(|s| s.degree()).min().unwrap_or(0),
                Element::BSpline(b, _) => b.points().len() - 1,
                _ => usize::MAX,
            };
            if let Some(k) = fixed.iter().find(|&&k| k > last) {
                return Err(bad(format!("{what}.fixed: weight index {k} does not exist (the last is {last})")));
            }
            spec.fixed = Some(fixed);
        }
        if self.g2 {
            if !matches!(element, Element::Composite(..)) {
                return Err(bad(format!(
                    "{what}: g2 makes the joints of a CompositeCurve G2; a {what} has no joints to make G2 \
                     (a B-spline keeps the continuity of its knots)"
                )));
            }
            spec.continuity = Some(Continuity::G2);
        }
        spec.weight_bounds = self.weight_bounds;
        spec.check(what).map_err(core_err)?;
        Ok(spec)
    }

    fn surface_spec(&self, py: Python<'_>, element: &Element, what: &ElementPath) -> PyResult<SurfaceFairingSpec> {
        let names = "\"plate\", \"plate-boundary\", \"twist\" (tensor patches), \"stiffness\" (triangles)";
        let default = if matches!(element, Element::Triangle(..)) { "stiffness" } else { "plate" };
        let criterion: SurfaceCriterionName = name(self.criterion.as_deref().unwrap_or(default), names)?;
        let mut spec = SurfaceFairingSpec::new(criterion);
        let uses_alpha = criterion == SurfaceCriterionName::Stiffness;
        spec.alpha = (uses_alpha || self.alpha != ALPHA).then_some(self.alpha);
        spec.beta = (uses_alpha || self.beta != BETA).then_some(self.beta);
        if let Some(at) = &self.at {
            let at: Vec<(f64, f64)> = at
                .bind(py)
                .extract()
                .map_err(|_| bad("at must be a list of boundary points (u, v) for \"plate-boundary\""))?;
            spec.at = Some(at.into_iter().map(|(u, v)| [u, v]).collect());
        }
        if let Some(fixed) = &self.fixed {
            let fixed: Vec<Vec<usize>> = fixed
                .bind(py)
                .extract()
                .map_err(|_| bad("fixed must be a list of weight indices [i, j] ([i, j, k] for triangles)"))?;
            spec.fixed = Some(fixed);
        }
        if self.g2 {
            return Err(bad(format!("{what}: g2 is for the joints of a CompositeCurve")));
        }
        spec.weight_bounds = self.weight_bounds;
        match element {
            Element::BSplineSurface(..) if criterion != SurfaceCriterionName::Plate => {
                return Err(bad(format!(
                    "{what}: a B-spline surface is faired by \"plate\" at its knot grid, not \"{}\"",
                    criterion.as_str()
                )))
            }
            Element::BSplineSurface(..) => spec.validate(what, &[]).map_err(core_err)?,
            _ => spec.validate(what, &element.patch().into_iter().collect::<Vec<_>>()).map_err(core_err)?,
        }
        Ok(spec)
    }
}
