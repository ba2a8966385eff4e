//! Fairing surfaces as the document describes them.

use ratbez_core::document::{Patch, Surface, SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::patch::{PatchGrid, TensorPatch};
use ratbez_core::ElementPath;

use super::twist::{twist_weights_in_grid, TwistCorner};
use super::{triangle_stiffness, PlateCriterion, PlateNormalisation};
use crate::error::{OptError, Result};
use crate::fair::{in_order, left_alone, with_bounds};
use crate::objective::Objective;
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

fn twist_report(t: &TensorPatch, shared: [bool; 4], what: &ElementPath) -> Result<FairingReport> {
    let (corners, weights) = twist_weights_in_grid(t, shared, what)?;
    // A corner kept for its grid neighbour is not free, not a failure of the closed form.
    let ok = !corners.iter().any(TwistCorner::refused);
    let solved = corners.iter().filter(|c| c.ok).count();
    let termination = match (ok, solved) {
        (true, 0) => "nothing to fair: every twist weight is next to a boundary shared in the grid (G1 kept)".into(),
        (true, 4) => "closed form (Prop. 4.4)".to_string(),
        (true, k) => format!("closed form (Prop. 4.4) at {k} corners; the others are next to shared boundaries"),
        (false, _) => {
            let refused = corners.iter().filter(|c| c.refused());
            refused.filter_map(|c| c.reason.map(|r| r.to_string())).collect::<Vec<_>>().join("; ")
        }
    };
    // The corner density is a convex quadratic in the twist weight's h12: the closed form is its minimum.
    let outcome = match (ok, solved) {
        (true, 0) => Outcome::NothingToFair,
        (true, _) => Outcome::ClosedForm,
        (false, _) => Outcome::NoClosedForm,
    };
    let (before, after) = (corners.iter().map(|c| c.before).sum(), corners.iter().map(|c| c.after).sum());
    Ok(FairingReport { corners, ..FairingReport::exact(outcome, before, after, weights, &termination) })
}

fn solved(c: &dyn Objective, opts: &SolveOptions, normalisation: String, own: &[f64]) -> Result<FairingReport> {
    let s = crate::solve::minimise_with_restart(c, opts)?;
    let free = s.weights.clone();
    Ok(FairingReport { weights: c.weights(&free), normalisation: Some(normalisation), ..s }.written_or_kept(own))
}

/// The weights of a patch as the document lists them (row-major for a tensor patch).
fn own_weights(p: &Patch) -> &[f64] {
    match p {
        Patch::Tensor(t) => t.weights(),
        Patch::Triangle(t) => t.weights(),
    }
}

/// How one patch is faired under `spec`: the one dispatch of [`fair_surface`] and [`energy_surface`].
enum PatchMethod<'a> {
    /// Prop. 4.4's closed form at the corners.
    Twist(&'a TensorPatch),
    /// An iterative criterion, and how it normalised the weights (in words).
    Solve(Box<dyn Objective>, String),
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
fn each_patch<T: Send>(
    surface: &Surface,
    spec: Option<&SurfaceFairingSpec>,
    what: &ElementPath,
    f: impl Fn(&Patch, &SurfaceFairingSpec, &ElementPath) -> Result<T> + Sync + Send,
) -> Result<Vec<T>> {
    let patches = &surface.patches;
    in_order(patches.len(), |k| {
        let p = &patches[k];
        let own = spec.cloned().unwrap_or_else(|| default_spec(p));
        let what = what.patch(k);
        f(p, &own, &what).map_err(|e| e.located(&what))
    })
}

/// How the patches of a surface are faired: jointly for a grid under `plate` or `plate-boundary`, or
/// under no criterion (plate is then the default, and a grid must be faired jointly: plate on each patch
/// alone moves the boundary weights of each side on its own, which opens cracks). Moving one patch then
/// changes every patch's optimum; otherwise each patch is faired on its own.
pub fn faired_as(grid: bool, spec: Option<&SurfaceFairingSpec>) -> FairedAs {
    let joint =
        spec.is_none_or(|s| matches!(s.criterion, SurfaceCriterionName::Plate | SurfaceCriterionName::PlateBoundary));
    if grid && joint {
        FairedAs::Grid
    } else {
        FairedAs::Alone
    }
}

/// Whether a patch is faired on its own or with the rest of its grid ([`faired_as`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FairedAs {
    /// On its own (its sides shared with a grid held).
    Alone,
    /// Jointly with every patch of its grid, whose plate value is the grid's sum, not normalised per patch.
    Grid,
}

/// Fair one patch on its own under `spec` (its kind's default when `None`): what [`fair_surface`] does for
/// each patch of a surface that is not [`faired_as`] jointly, and what an editor re-fairs after a point of
/// the patch moved. `shared`: the sides of the patch its grid shares with other patches
/// ([`ratbez_core::patch::shared_sides`]; all `false` outside a grid), whose weights and neighbouring
/// rows stay as they are.
pub fn fair_patch(
    p: &Patch,
    spec: Option<&SurfaceFairingSpec>,
    shared: [bool; 4],
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<FairingReport> {
    let own = spec.cloned().unwrap_or_else(|| default_spec(p));
    let alone = |e: &OptError| left_alone(own_weights(p).to_vec(), f64::NAN, e);
    let method = match patch_method(p, &own, true, what) {
        Err(e) if e.not_applicable().is_some() => return Ok(alone(&e)),
        m => m.map_err(|e| e.located(what))?,
    };
    match method {
        PatchMethod::Twist(t) => twist_report(t, shared, what),
        PatchMethod::Solve(..) if shared.contains(&true) => Err(OptError::BadSettings {
            what: what.clone(),
            reason: format!("criterion \"{}\" fairs the patches of a grid jointly", own.criterion.as_str()),
        }),
        PatchMethod::Solve(c, normalisation) => {
            let opts = with_bounds(opts, own.weight_bounds(), what)?;
            solved(&*c, &opts, normalisation, own_weights(p))
        }
    }
    .or_else(|e| if e.not_applicable().is_some() { Ok(alone(&e)) } else { Err(e) })
    .map_err(|e| e.located(what))
}

/// The corners of the unit square, in local parameters.
const CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];

/// Whether a grid [`faired_as`] jointly under `spec` has no weight that may move, from its patches' degrees
/// alone (so a caller can skip validating and fairing it): the joint plate frees the inner weights,
/// i in 2..=m−2 and j in 2..=n−2 (see [`PlateCriterion::grid`]), and a corner's (5.2) reaches only
/// i + j ≤ 2, so `plate` (the default) never has one and `plate-boundary` has one from degree 4.
pub fn grid_has_nothing_to_fair(
    mut degrees: impl Iterator<Item = (usize, usize)>,
    spec: Option<&SurfaceFairingSpec>,
) -> bool {
    match spec.map_or(SurfaceCriterionName::Plate, |s| s.criterion) {
        SurfaceCriterionName::Plate => true,
        SurfaceCriterionName::PlateBoundary => !degrees.any(|(m, n)| m >= 4 && n >= 4),
        _ => false,
    }
}

/// Every patch of a grid left as it is, when the joint plate criterion has no free weight.
fn grid_unchanged(grid: &PatchGrid, at: Option<&[[f64; 2]]>) -> Vec<FairingReport> {
    let why = match at {
        None => {
            "nothing to fair: at the corners (5.2) depends only on the weights on a boundary or next to one, \
                 which a grid keeps (G1); `plate-boundary` reaches the inner weights"
        }
        Some(_) => {
            "nothing to fair: every weight of the grid is fixed, or on a boundary or next to one (G1 kept; \
                    degree ≥ 4 in u and v frees the inner ones)"
        }
    };
    let patches = grid.patches().iter();
    patches
        .map(|t| {
            let value = plate_sum(t, at.unwrap_or(&CORNERS));
            FairingReport::exact(Outcome::NothingToFair, value, value, t.weights().to_vec(), why)
        })
        .collect()
}

/// Fair every patch of a surface (jointly for a grid, see [`faired_as`] jointly).
pub fn fair_surface(
    surface: &Surface,
    spec: Option<&SurfaceFairingSpec>,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<Vec<FairingReport>> {
    // Patches faired on their own go on rayon's pool when there are many, in document order.
    let Some(grid) = &surface.grid else {
        let patches = &surface.patches;
        return in_order(patches.len(), |k| fair_patch(&patches[k], spec, [false; 4], opts, &what.patch(k)));
    };
    if faired_as(true, spec) == FairedAs::Alone {
        let patches = &surface.patches;
        return in_order(patches.len(), |k| fair_patch(&patches[k], spec, grid.shared_sides(k), opts, &what.patch(k)));
    }
    let spec = spec.cloned().unwrap_or_else(|| SurfaceFairingSpec::new(SurfaceCriterionName::Plate));
    let at = (spec.criterion == SurfaceCriterionName::PlateBoundary).then(|| spec.at());
    if grid_has_nothing_to_fair(grid.patches().iter().map(|t| t.degree()), Some(&spec)) {
        return Ok(grid_unchanged(grid, at.as_deref()));
    }
    let c = match PlateCriterion::grid(grid, at.as_deref(), &fixed2(&spec), what) {
        Err(OptError::NoFreeWeights { .. }) => return Ok(grid_unchanged(grid, at.as_deref())),
        c => c?,
    };
    let before = c.patch_values(&c.start());
    let opts = with_bounds(opts, spec.weight_bounds(), what)?;
    let s = minimise(&c, &opts).map_err(|e| e.located(&what.field("grid")))?;
    let after = c.patch_values(&s.weights);
    let weights = c.patch_weights(&s.weights);
    Ok((0..grid.patches().len())
        .map(|k| {
            // The joint solve's bounds, each named in its own patch.
            let active_bounds = s
                .active_bounds
                .iter()
                .filter_map(|b| {
                    let (patch, index) = grid_index(&c, b.index);
                    (patch == k).then_some(crate::report::ActiveBound { index, ..*b })
                })
                .collect();
            FairingReport {
                before: before[k],
                after: after[k],
                weights: weights[k].clone(),
                normalisation: Some(describe(c.normalisation())),
                active_bounds,
                ..s.clone()
            }
            .written_or_kept(grid.patches()[k].weights())
        })
        .collect())
}

/// The (patch, index in the patch) of the grid criterion's flat weight index.
fn grid_index(c: &PlateCriterion, flat: usize) -> (usize, usize) {
    let mut rest = flat;
    for (k, len) in c.patch_lengths().into_iter().enumerate() {
        if rest < len {
            return (k, rest);
        }
        rest -= len;
    }
    (usize::MAX, rest)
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
/// faired jointly is not normalised).
pub fn energy_surface(surface: &Surface, spec: Option<&SurfaceFairingSpec>, what: &ElementPath) -> Result<Vec<f64>> {
    let faired = faired_as(surface.grid.is_some(), spec);
    each_patch(surface, spec, what, |p, own, what| energy_patch(p, own, faired, what))
}

/// The criterion on each patch: its value, or why the criterion does not apply to the patch (as
/// [`fair_surface`] leaves it alone); other errors are the error.
pub fn energy_surface_each(
    surface: &Surface,
    spec: Option<&SurfaceFairingSpec>,
    what: &ElementPath,
) -> Result<Vec<std::result::Result<f64, String>>> {
    let faired = faired_as(surface.grid.is_some(), spec);
    each_patch(surface, spec, what, |p, own, what| match energy_patch(p, own, faired, what) {
        Err(e) if e.not_applicable().is_some() => Ok(Err(e.not_applicable().unwrap_or_default().to_string())),
        v => v.map(Ok),
    })
}

/// The criterion `spec` on one patch with its weights, as the patch is `faired` ([`faired_as`]: a grid's
/// plate value is not normalised). A
/// read-out can keep this per patch and recompute only the patches that changed.
pub fn energy_patch(p: &Patch, spec: &SurfaceFairingSpec, faired: FairedAs, what: &ElementPath) -> Result<f64> {
    if let (FairedAs::Grid, Patch::Tensor(t)) = (faired, p) {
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
