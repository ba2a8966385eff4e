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
        corners.iter().filter_map(|c| c.reason.map(|r| r.to_string())).collect::<Vec<_>>().join("; ")
    };
    // The corner density is a convex quadratic in the twist weight's h12: the closed form is its minimum.
    let outcome = if ok { Outcome::ClosedForm } else { Outcome::NoClosedForm };
    let (before, after) = (corners.iter().map(|c| c.before).sum(), corners.iter().map(|c| c.after).sum());
    Ok(FairingReport { corners, ..FairingReport::exact(outcome, before, after, weights, &termination) })
}

fn solved(c: &dyn Criterion, opts: &SolveOptions, normalisation: String) -> Result<FairingReport> {
    let s = crate::solve::minimise_with_restart(c, opts)?;
    let free = s.weights.clone();
    Ok(FairingReport { weights: c.weights(&free), normalisation: Some(normalisation), ..s })
}

/// How one patch is faired under `spec`: the one dispatch of [`fair_surface`] and [`energy_surface`].
enum PatchMethod<'a> {
    /// Prop. 4.4's closed form at the corners.
    Twist(&'a TensorPatch),
    /// An iterative criterion, and how it normalised the weights (in words).
    Solve(Box<dyn Criterion>, String),
}

/// The method for patch `p`; `with_fixed` applies the spec's fixed weights (the energy needs none).
fn patch_method<'a>(
    p: &'a Patch,
    spec: &SurfaceFairingSpec,
    with_fixed: bool,
    what: &ElementPath,
) -> Result<PatchMethod<'a>> {
    let (f2, f3) = if with_fixed { (fixed2(spec), fixed3(spec)) } else { (Vec::new(), Vec::new()) };
    match (p, spec.criterion) {
        (Patch::Tensor(t), SurfaceCriterionName::Twist) => Ok(PatchMethod::Twist(t)),
        (Patch::Tensor(t), SurfaceCriterionName::Plate) => {
            let c = PlateCriterion::corners(t, &f2, what)?;
            let n = describe(c.normalisation());
            Ok(PatchMethod::Solve(Box::new(c), n))
        }
        (Patch::Tensor(t), SurfaceCriterionName::PlateBoundary) => {
            let c = PlateCriterion::boundary(t, &spec.at(), &f2, what)?;
            let n = describe(c.normalisation());
            Ok(PatchMethod::Solve(Box::new(c), n))
        }
        (Patch::Triangle(t), SurfaceCriterionName::Stiffness) => {
            let c = triangle_stiffness(t, Stiffness { alpha: spec.alpha(), beta: spec.beta() }, &f3, what)?;
            Ok(PatchMethod::Solve(Box::new(c), "corner weights 1 by Prop. 6.1".into()))
        }
        (_, crit) => Err(OptError::BadSettings {
            what: what.clone(),
            reason: format!("criterion \"{}\" does not apply to this kind of patch", crit.as_str()),
        }),
    }
}

/// `f` on every patch with its own spec (the surface's, or the patch kind's default), errors located.
fn each_patch<T>(
    surface: &Surface,
    spec: Option<&SurfaceFairingSpec>,
    what: &ElementPath,
    f: impl Fn(&Patch, &SurfaceFairingSpec, &ElementPath) -> Result<T>,
) -> Result<Vec<T>> {
    let patches = surface.patches.iter().enumerate();
    patches
        .map(|(k, p)| {
            let own = spec.cloned().unwrap_or_else(|| default_spec(p));
            let what = what.patch(k);
            f(p, &own, &what).map_err(|e| e.located(&what))
        })
        .collect()
}

/// Whether the patches of a surface are faired jointly: a grid under `plate` or `plate-boundary` (then
/// moving one patch changes every patch's optimum); otherwise each patch is faired on its own.
pub fn faired_jointly(grid: bool, spec: Option<&SurfaceFairingSpec>) -> bool {
    grid && spec
        .is_some_and(|s| matches!(s.criterion, SurfaceCriterionName::Plate | SurfaceCriterionName::PlateBoundary))
}

/// Fair one patch on its own under `spec` (its kind's default when `None`): what [`fair_surface`] does for
/// each patch of a surface that is not [`faired_jointly`], and what an editor re-fairs after a point of
/// the patch moved.
pub fn fair_patch(
    p: &Patch,
    spec: Option<&SurfaceFairingSpec>,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<FairingReport> {
    let own = spec.cloned().unwrap_or_else(|| default_spec(p));
    match patch_method(p, &own, true, what)? {
        PatchMethod::Twist(t) => twist_report(t, what),
        PatchMethod::Solve(c, normalisation) => solved(&*c, opts, normalisation),
    }
    .map_err(|e| e.located(what))
}

/// The corners of the unit square, in local parameters.
const CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];

/// Fair every patch of a surface (jointly for a grid).
pub fn fair_surface(
    surface: &Surface,
    spec: Option<&SurfaceFairingSpec>,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<Vec<FairingReport>> {
    if let (Some(grid), Some(spec)) = (&surface.grid, spec.filter(|s| faired_jointly(true, Some(s)))) {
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
    let patches = surface.patches.iter().enumerate();
    patches.map(|(k, p)| fair_patch(p, spec, opts, &what.patch(k))).collect()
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
/// with a plate criterion is not normalised).
pub fn energy_surface(surface: &Surface, spec: Option<&SurfaceFairingSpec>, what: &ElementPath) -> Result<Vec<f64>> {
    let in_grid = surface.grid.is_some();
    each_patch(surface, spec, what, |p, own, what| energy_patch(p, own, in_grid && spec.is_some(), what))
}

/// The criterion `spec` on one patch with its weights; `grid_plate`: the patch belongs to a grid with the
/// document's own plate criterion, whose value is not normalised (the grid is faired jointly). A
/// read-out can keep this per patch and recompute only the patches that changed.
pub fn energy_patch(p: &Patch, spec: &SurfaceFairingSpec, grid_plate: bool, what: &ElementPath) -> Result<f64> {
    if let (true, Patch::Tensor(t)) = (grid_plate, p) {
        match spec.criterion {
            SurfaceCriterionName::Plate => return Ok(plate_sum(t, &CORNERS)),
            SurfaceCriterionName::PlateBoundary => return Ok(plate_sum(t, &spec.at())),
            _ => {}
        }
    }
    match patch_method(p, spec, false, what).map_err(|e| e.located(what))? {
        PatchMethod::Twist(t) => Ok(CORNERS.iter().map(|[s, u]| t.geometry(*s, *u).strain_density()).sum()),
        PatchMethod::Solve(c, _) => Ok(c.value(&c.start())),
    }
}
