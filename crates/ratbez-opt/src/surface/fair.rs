//! Fairing surfaces as the document describes them.

use ratbez_core::document::{Patch, Surface, SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::patch::TensorPatch;
use ratbez_core::ElementPath;

use super::{triangle_stiffness, twist_weights, PlateCriterion, PlateNormalisation};
use crate::criterion::Criterion;
use crate::error::{OptError, Result};
use crate::params::Stiffness;
use crate::report::{FairingReport, Outcome};
use crate::solve::{minimise, SolveOptions};

/// The criterion a patch gets when the surface has no `fairing`: plate for tensor patches, stiffness
/// for triangles.
pub fn default_spec(patch: &Patch) -> SurfaceFairingSpec {
    match patch {
        Patch::Tensor(_) => SurfaceFairingSpec::new(SurfaceCriterionName::Plate),
        Patch::Triangle(_) => SurfaceFairingSpec::new(SurfaceCriterionName::Stiffness),
    }
}

fn describe(n: PlateNormalisation) -> String {
    match n {
        PlateNormalisation::Reparametrised => {
            "corner weights 1 by the reparametrisation of Prop. 5.1 ((5.4) holds)".into()
        }
        PlateNormalisation::CornersImposed => "corner weights set to 1: (5.4) fails, so the surface changes".into(),
        PlateNormalisation::BoundaryImposed { changed: false } => "boundary weights are 1".into(),
        PlateNormalisation::BoundaryImposed { changed: true } => {
            "boundary weights set to 1 (the surface changes)".into()
        }
        PlateNormalisation::GridFrozen => {
            "grid: boundary rows and columns and their neighbours frozen (G1 kept)".into()
        }
    }
}

fn fixed2(spec: &SurfaceFairingSpec) -> Vec<[usize; 2]> {
    spec.fixed().iter().filter(|f| f.len() == 2).map(|f| [f[0], f[1]]).collect()
}

fn fixed3(spec: &SurfaceFairingSpec) -> Vec<[usize; 3]> {
    spec.fixed().iter().filter(|f| f.len() == 3).map(|f| [f[0], f[1], f[2]]).collect()
}

fn twist_report(t: &TensorPatch, what: &ElementPath) -> Result<FairingReport> {
    let (corners, weights) = twist_weights(t, what)?;
    let ok = corners.iter().all(|c| c.ok);
    let termination = if ok {
        "closed form (Prop. 4.4)".to_string()
    } else {
        corners.iter().filter_map(|c| c.reason.clone()).collect::<Vec<_>>().join("; ")
    };
    // The corner density is a convex quadratic in the twist weight's h12: the closed form is its minimum.
    let outcome = if ok { Outcome::ClosedForm } else { Outcome::NoClosedForm };
    let (before, after) = (corners.iter().map(|c| c.before).sum(), corners.iter().map(|c| c.after).sum());
    Ok(FairingReport { corners, ..FairingReport::exact(outcome, before, after, weights, &termination) })
}

fn solved(c: &dyn Criterion, opts: &SolveOptions, normalisation: Option<String>) -> Result<(FairingReport, Vec<f64>)> {
    let s = crate::solve::minimise_with_restart(&DynCriterion(c), opts)?;
    let free = s.weights.clone();
    Ok((FairingReport { weights: c.weights(&free), normalisation, ..s }, free))
}

/// Lets the generic solver take a `&dyn Criterion`.
struct DynCriterion<'a>(&'a dyn Criterion);

impl Criterion for DynCriterion<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn start(&self) -> Vec<f64> {
        self.0.start()
    }
    fn value(&self, x: &[f64]) -> f64 {
        self.0.value(x)
    }
    fn derivatives(&self, x: &[f64]) -> (f64, nalgebra::DVector<f64>, nalgebra::DMatrix<f64>) {
        self.0.derivatives(x)
    }
    fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        self.0.derivatives_into(x, g, h)
    }
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        self.0.weights(x)
    }
    fn weight_ratio(&self, x: &[f64]) -> f64 {
        self.0.weight_ratio(x)
    }
}

/// Fair every patch of a surface (jointly for a grid).
pub fn fair_surface(
    surface: &Surface,
    spec: Option<&SurfaceFairingSpec>,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<Vec<FairingReport>> {
    let name = |k: usize| what.patch(k);
    if let (Some(grid), Some(spec)) = (&surface.grid, spec) {
        if matches!(spec.criterion, SurfaceCriterionName::Plate | SurfaceCriterionName::PlateBoundary) {
            let at = (spec.criterion == SurfaceCriterionName::PlateBoundary).then(|| spec.at());
            let c = PlateCriterion::grid(grid, at.as_deref(), &fixed2(spec), what)?;
            let before = c.patch_values(&c.start());
            let s = minimise(&c, opts).map_err(|e| e.located(&what.field("grid")))?;
            let after = c.patch_values(&s.weights);
            let weights = c.patch_weights(&s.weights);
            return Ok((0..grid.patches().len())
                .map(|k| FairingReport {
                    before: before[k],
                    after: after[k],
                    weights: weights[k].clone(),
                    normalisation: Some(describe(c.normalisation())),
                    ..s.clone()
                })
                .collect());
        }
    }
    surface
        .patches
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let own = spec.cloned().unwrap_or_else(|| default_spec(p));
            let what = name(k);
            let r = (|| match (p, own.criterion) {
                (Patch::Tensor(t), SurfaceCriterionName::Twist) => twist_report(t, &what),
                (Patch::Tensor(t), SurfaceCriterionName::Plate) => {
                    let c = PlateCriterion::corners(t, &fixed2(&own), &what)?;
                    Ok(solved(&c, opts, Some(describe(c.normalisation())))?.0)
                }
                (Patch::Tensor(t), SurfaceCriterionName::PlateBoundary) => {
                    let c = PlateCriterion::boundary(t, &own.at(), &fixed2(&own), &what)?;
                    Ok(solved(&c, opts, Some(describe(c.normalisation())))?.0)
                }
                (Patch::Triangle(t), SurfaceCriterionName::Stiffness) => {
                    let c = triangle_stiffness(
                        t,
                        Stiffness { alpha: own.alpha(), beta: own.beta() },
                        &fixed3(&own),
                        &what,
                    )?;
                    Ok(solved(&c, opts, Some("corner weights 1 by Prop. 6.1".into()))?.0)
                }
                (_, crit) => Err(OptError::BadSettings {
                    what: what.clone(),
                    reason: format!("criterion \"{}\" does not apply to this kind of patch", crit.as_str()),
                }),
            })();
            r.map_err(|e| e.located(&what))
        })
        .collect()
}

/// Σ ‖Xuu‖² + 2‖Xuv‖² + ‖Xvv‖² at local points, from the geometry crate.
fn plate_sum(t: &TensorPatch, at: &[[f64; 2]]) -> f64 {
    at.iter()
        .map(|[s, u]| {
            let d = t.partials(*s, *u);
            d.duu().length_squared() + 2.0 * d.duv().length_squared() + d.dvv().length_squared()
        })
        .sum()
}

/// The criterion on each patch with the document's weights (after the criterion's normalisation; a grid
/// is not normalised).
pub fn energy_surface(surface: &Surface, spec: Option<&SurfaceFairingSpec>, what: &ElementPath) -> Result<Vec<f64>> {
    if let (Some(grid), Some(spec)) = (&surface.grid, spec) {
        let at = match spec.criterion {
            SurfaceCriterionName::Plate => Some(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]),
            SurfaceCriterionName::PlateBoundary => Some(spec.at()),
            _ => None,
        };
        if let Some(at) = at {
            return Ok(grid.patches().iter().map(|t| plate_sum(t, &at)).collect());
        }
    }
    let reports: Result<Vec<f64>> = surface
        .patches
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let own = spec.cloned().unwrap_or_else(|| default_spec(p));
            let what = what.patch(k);
            let r = (|| match (p, own.criterion) {
                (Patch::Tensor(t), SurfaceCriterionName::Twist) => Ok([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
                    .iter()
                    .map(|[s, u]| t.geometry(*s, *u).strain_density())
                    .sum()),
                (Patch::Tensor(t), SurfaceCriterionName::Plate) => {
                    let c = PlateCriterion::corners(t, &[], &what)?;
                    Ok(c.value(&c.start()))
                }
                (Patch::Tensor(t), SurfaceCriterionName::PlateBoundary) => {
                    let c = PlateCriterion::boundary(t, &own.at(), &[], &what)?;
                    Ok(c.value(&c.start()))
                }
                (Patch::Triangle(t), SurfaceCriterionName::Stiffness) => {
                    let c = triangle_stiffness(t, Stiffness { alpha: own.alpha(), beta: own.beta() }, &[], &what)?;
                    Ok(c.value(&c.start()))
                }
                (_, crit) => Err(OptError::BadSettings {
                    what: what.clone(),
                    reason: format!("criterion \"{}\" does not apply to this kind of patch", crit.as_str()),
                }),
            })();
            r.map_err(|e| e.located(&what))
        })
        .collect();
    reports
}
