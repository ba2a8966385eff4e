//! Surface edits and their live fairing. A control point is named by surface, patch and its flat index
//! (row-major for tensor patches, document order for triangles); moving a point that several patches of a
//! grid share moves it in all of them. After a move the surface is re-faired with its criterion (a grid's
//! plate criterion jointly, every other criterion per patch) and the weights of the patches that reached a
//! verified minimum (or the closed form) are taken; the others keep theirs and say why.

use ratbez_core::ElementPath;
use std::time::Duration;

use web_time::Instant;

use ratbez_core::document::{point3, surface_path, Document, PatchDoc, Surface, SurfaceDoc, SurfaceFairingSpec};
use ratbez_core::patch::shared_sides;
use ratbez_core::DVec3;
use ratbez_opt::surface::{fair_patch, fair_surface, faired_as, grid_has_nothing_to_fair, FairedAs};
use ratbez_opt::FairingReport;
use ratbez_opt::SolveOptions;

use crate::session::EditorDocument;

/// A surface control point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SurfacePointId {
    pub surface: usize,
    pub patch: usize,
    pub index: usize,
}

/// A surface edit.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceCommand {
    /// Move a control point (and the points of other patches at the same place) to `to`.
    MovePoint { id: SurfacePointId, to: [f64; 3] },
    /// Replace a patch's weights (flat, as [`SurfacePointId::index`]).
    SetWeights { surface: usize, patch: usize, weights: Vec<f64> },
    /// Replace the weights of several patches at once (one validation of the surface: a re-fair).
    SetPatchWeights { surface: usize, weights: Vec<(usize, Vec<f64>)> },
    /// Set or clear the surface's criterion (cleared: each patch's default, plate or stiffness).
    SetFairing { surface: usize, spec: Option<SurfaceFairingSpec> },
    /// Move every point of the surface by `by`.
    Translate { surface: usize, by: [f64; 3] },
    /// Rename the surface.
    Rename { surface: usize, name: String },
    /// Put the surface on a CAD layer, or on none.
    SetLayer { surface: usize, layer: Option<String> },
}

/// The control points of a patch, flat.
pub fn patch_points(p: &PatchDoc) -> Vec<DVec3> {
    // The document's own reading of a point (a validated document has no bad ones; NaN marks one anyway).
    let v = |q: &Vec<f64>| point3(q, &ElementPath::element("point")).unwrap_or(DVec3::NAN);
    match p {
        PatchDoc::Tensor { points, .. } => points.iter().flatten().map(v).collect(),
        PatchDoc::Triangle { points, .. } => points.iter().map(v).collect(),
    }
}

/// The weights of a patch, flat.
pub fn patch_weights(p: &PatchDoc) -> Vec<f64> {
    match p {
        PatchDoc::Tensor { weights, .. } => weights.iter().flatten().copied().collect(),
        PatchDoc::Triangle { weights, .. } => weights.clone(),
    }
}

fn point_mut(p: &mut PatchDoc, k: usize) -> Option<&mut Vec<f64>> {
    match p {
        PatchDoc::Tensor { points, .. } => {
            let cols = points.first()?.len();
            points.get_mut(k / cols)?.get_mut(k % cols)
        }
        PatchDoc::Triangle { points, .. } => points.get_mut(k),
    }
}

/// Every point of the surface at the position of `id` (itself first).
pub fn coincident(doc: &Document, id: SurfacePointId) -> Vec<SurfacePointId> {
    let Some(s) = doc.surfaces.get(id.surface) else { return vec![id] };
    let Some(at) = s.patches.get(id.patch).and_then(|p| patch_points(p).get(id.index).copied()) else {
        return vec![id];
    };
    let mut out = vec![id];
    for (pi, p) in s.patches.iter().enumerate() {
        for (k, q) in patch_points(p).iter().enumerate() {
            if (pi, k) != (id.patch, id.index) && *q == at {
                out.push(SurfacePointId { surface: id.surface, patch: pi, index: k });
            }
        }
    }
    out
}

impl SurfaceCommand {
    /// The surface the command changes.
    pub fn surface(&self) -> usize {
        match self {
            SurfaceCommand::MovePoint { id, .. } => id.surface,
            SurfaceCommand::SetWeights { surface, .. }
            | SurfaceCommand::SetPatchWeights { surface, .. }
            | SurfaceCommand::SetFairing { surface, .. }
            | SurfaceCommand::Translate { surface, .. }
            | SurfaceCommand::Rename { surface, .. }
            | SurfaceCommand::SetLayer { surface, .. } => *surface,
        }
    }
}

impl EditorDocument {
    /// Apply a surface command: validated on the surface it changes, one undo step (or part of a group).
    pub fn apply_surface(&mut self, cmd: &SurfaceCommand) -> Result<(), String> {
        let moved = match cmd {
            SurfaceCommand::MovePoint { id, .. } => coincident(self.document(), *id),
            _ => Vec::new(),
        };
        self.edit_surface(cmd.surface(), |s| edit(s, cmd, &moved))
    }
}

/// Replace the weights of patch `patch` (flat).
fn set_weights(s: &mut SurfaceDoc, patch: usize, weights: &[f64]) -> Result<(), String> {
    let p = s.patches.get_mut(patch).ok_or("no such patch")?;
    if patch_weights(p).len() != weights.len() {
        return Err(format!("{} weights for a patch of {}", weights.len(), patch_weights(p).len()));
    }
    p.set_weights(weights);
    Ok(())
}

/// Apply a surface command to a copy of its surface (`moved`: the points a move moves).
fn edit(s: &mut SurfaceDoc, cmd: &SurfaceCommand, moved: &[SurfacePointId]) -> Result<(), String> {
    match cmd {
        SurfaceCommand::MovePoint { to, .. } => {
            if !to.iter().all(|c| c.is_finite()) {
                return Err("the new position is not finite".into());
            }
            for q in moved {
                let p = s.patches.get_mut(q.patch).ok_or("no such patch")?;
                let pt = point_mut(p, q.index).ok_or_else(|| format!("no point {} in patch {}", q.index, q.patch))?;
                crate::session::coords::set_coords(pt, *to);
            }
            Ok(())
        }
        SurfaceCommand::SetWeights { patch, weights, .. } => set_weights(s, *patch, weights),
        SurfaceCommand::SetPatchWeights { weights, .. } => {
            weights.iter().try_for_each(|(patch, w)| set_weights(s, *patch, w))
        }
        SurfaceCommand::SetFairing { spec, .. } => {
            s.fairing = spec.clone();
            Ok(())
        }
        SurfaceCommand::Translate { by, .. } => {
            if !by.iter().all(|c| c.is_finite()) {
                return Err("the displacement is not finite".into());
            }
            crate::session::elements::Element::translate(s, *by);
            Ok(())
        }
        SurfaceCommand::Rename { name, .. } => {
            s.name = name.clone();
            Ok(())
        }
        SurfaceCommand::SetLayer { layer, .. } => {
            s.layer.clone_from(layer);
            Ok(())
        }
    }
}

/// What a surface re-fair did.
#[derive(Debug, Clone, Default)]
pub struct SurfaceRefair {
    pub reports: Vec<FairingReport>,
    pub time: Duration,
    /// Patches whose weights were kept, with the reason.
    pub kept: Vec<(usize, String)>,
    /// Patches with a verified result worth a word: left alone (why), or with weights on their bounds.
    pub notes: Vec<(usize, String)>,
}

/// Re-fair surface `i` and take the weights of every patch that reached its optimum.
pub fn refair_surface(ed: &mut EditorDocument, i: usize, budget: u64) -> Result<SurfaceRefair, String> {
    refair_surface_patches(ed, i, budget, None)
}

/// [`refair_surface`] of `patches` only (the patches a moved point belongs to), when the surface's
/// criterion fairs each patch on its own; a grid faired jointly is re-faired whole, or not at all when its
/// criterion frees no weight ([`grid_has_nothing_to_fair`]: no reports then).
pub fn refair_surface_patches(
    ed: &mut EditorDocument,
    i: usize,
    budget: u64,
    patches: Option<&[usize]>,
) -> Result<SurfaceRefair, String> {
    let t0 = Instant::now();
    let sd = ed.document().surfaces.get(i).ok_or_else(|| format!("no surface {i}"))?;
    let path = surface_path(i, sd);
    let opts = SolveOptions { max_iters: budget, ..Default::default() };
    let spec = sd.fairing.as_ref();
    let jointly = faired_as(sd.grid.is_some(), spec) == FairedAs::Grid;
    // A drag on a grid whose joint criterion frees no weight (plate, or low degrees) changes nothing: the
    // grid is not validated and solved on every event for that (a cost that grows with the grid).
    let degrees = sd.patches.iter().map(|p| match p {
        PatchDoc::Tensor { points, .. } => {
            (points.len().saturating_sub(1), points.first().map_or(0, |r| r.len().saturating_sub(1)))
        }
        PatchDoc::Triangle { degree, .. } => (*degree, *degree),
    });
    if patches.is_some() && jointly && grid_has_nothing_to_fair(degrees, spec) {
        return Ok(SurfaceRefair { reports: Vec::new(), time: t0.elapsed(), kept: Vec::new(), notes: Vec::new() });
    }
    let reports: Vec<(usize, FairingReport)> = match patches.filter(|_| !jointly) {
        // Each patch on its own: only the touched ones are read (validated) and faired.
        Some(ps) => ps
            .iter()
            .map(|&k| {
                let what = path.patch(k);
                let doc = sd.patches.get(k).ok_or_else(|| format!("no patch {k}"))?;
                let p = doc.to_patch(&what).map_err(|e| e.to_string())?;
                let shared = sd.grid.map_or([false; 4], |[rows, cols]| shared_sides(rows, cols, k));
                fair_patch(&p, spec, shared, &opts, &what).map(|r| (k, r)).map_err(|e| e.to_string())
            })
            .collect::<Result<_, String>>()?,
        None => {
            // The document changed since the frame's geometry was made (this is an action): validated here.
            let surface: Surface = sd.to_surface(&path).map_err(|e| e.to_string())?;
            fair_surface(&surface, spec, &opts, &path).map_err(|e| e.to_string())?.into_iter().enumerate().collect()
        }
    };
    let mut kept = Vec::new();
    let mut taken = Vec::new();
    let notes = reports
        .iter()
        .filter(|(_, r)| r.is_verified_minimum())
        .filter_map(|(k, r)| crate::curve::outcomes::Outcomes::describe(r).map(|why| (*k, why)))
        .collect();
    for (k, r) in &reports {
        // A corner next to a boundary shared in a grid is kept on purpose (G1), not refused.
        let bad_corner = r.corners.iter().find(|c| c.refused());
        if let Some(c) = bad_corner {
            let why = c.reason.map(|r| r.to_string()).unwrap_or_default();
            kept.push((*k, format!("twist weight {:?} kept (Remark 4.5): {why}", c.index)));
        }
        // Twist: the closed form's weights are optimal where it applies and unchanged elsewhere.
        if r.is_verified_minimum() || !r.corners.is_empty() {
            // Weights a re-fair left as they were (nothing to fair, a kept corner) are not set again: the
            // command would mark the patch changed and have it re-tessellated (every patch of a grid).
            if sd.patches.get(*k).is_none_or(|pd| patch_weights(pd) != r.weights) {
                taken.push((*k, r.weights.clone()));
            }
        } else {
            kept.push((*k, format!("weights kept: {} ({})", r.outcome.as_str().replace('_', " "), r.termination)));
        }
    }
    // One command: the surface is validated once, not once a patch (a 20 × 20 grid re-fair took 2 s).
    if !taken.is_empty() {
        ed.apply_surface(&SurfaceCommand::SetPatchWeights { surface: i, weights: taken })?;
    }
    let reports = reports.into_iter().map(|(_, r)| r).collect();
    Ok(SurfaceRefair { reports, time: t0.elapsed(), kept, notes })
}
