//! The surface read-outs of the side panel: each patch's criterion with unit weights (the "before") and
//! with its weights, by the library's `energy_patch`, kept per patch and recomputed only for patches (or
//! criteria) that changed, so a drag on a large grid recomputes the patches it moves; and the G1 report
//! across a grid's shared boundaries.

use ratbez_core::document::{surface_path, PatchDoc, SurfaceDoc, SurfaceFairingSpec};
use ratbez_core::patch::BoundaryReport;
use ratbez_opt::surface::{default_spec, energy_patch, faired_as, FairedAs};

use super::commands::patch_weights;
use crate::session::Session;

/// The numbers of one surface.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceReadout {
    /// Per patch: the criterion with unit weights.
    pub unit: Vec<f64>,
    /// Per patch: the criterion now.
    pub current: Vec<f64>,
    /// The G1 and G2 report of each shared boundary of a grid.
    pub boundaries: Vec<BoundaryReport>,
}

type Memo = (PatchDoc, Option<SurfaceFairingSpec>, FairedAs, Result<[f64; 2], String>);
type Boundaries = Vec<BoundaryReport>;

/// The read-outs, memoised per patch.
#[derive(Debug, Clone, Default)]
pub struct ReadoutCache {
    memo: Vec<Vec<Option<Memo>>>,
    boundaries: Vec<Option<(SurfaceDoc, Boundaries)>>,
    /// Patches evaluated by the last [`ReadoutCache::get`] (tests and benchmarks).
    pub evaluated: usize,
}

impl ReadoutCache {
    /// The read-out of surface `i`.
    pub fn get(&mut self, session: &Session, i: usize) -> Result<SurfaceReadout, String> {
        let doc = session.doc.document();
        let sd = doc.surfaces.get(i).ok_or_else(|| format!("no surface {i}"))?;
        let path = surface_path(i, sd);
        let surface = session.geometry().surface(i).ok_or_else(|| format!("{path}: the surface does not validate"))?;
        self.memo.resize_with(doc.surfaces.len(), Vec::new);
        self.boundaries.resize_with(doc.surfaces.len(), || None);
        let memo = &mut self.memo[i];
        memo.resize_with(sd.patches.len(), || None);
        memo.truncate(sd.patches.len());
        let grid_plate = faired_as(surface.grid.is_some(), sd.fairing.as_ref());
        self.evaluated = 0;
        let mut out = SurfaceReadout { unit: Vec::new(), current: Vec::new(), boundaries: Vec::new() };
        for (k, (pd, p)) in sd.patches.iter().zip(&surface.patches).enumerate() {
            let fresh = memo[k].as_ref().is_some_and(|(d, f, g, _)| d == pd && *f == sd.fairing && *g == grid_plate);
            if !fresh {
                let what = path.patch(k);
                let spec = sd.fairing.clone().unwrap_or_else(|| default_spec(p));
                let values = (|| {
                    let mut unit = pd.clone();
                    unit.set_weights(&vec![1.0; patch_weights(pd).len()]);
                    let unit = unit.to_patch(&what).map_err(|e| e.to_string())?;
                    let value = |q| energy_patch(q, &spec, grid_plate, &what).map_err(|e| e.to_string());
                    Ok([value(&unit)?, value(p)?])
                })();
                memo[k] = Some((pd.clone(), sd.fairing.clone(), grid_plate, values));
                self.evaluated += 1;
            }
            let [u, v] = memo[k].as_ref().expect("just set").3.clone()?;
            out.unit.push(u);
            out.current.push(v);
        }
        if self.boundaries[i].as_ref().is_none_or(|(d, _)| d != sd) {
            let report = surface.grid.as_ref().map(|g| g.boundary_report(16, 1e-6)).unwrap_or_default();
            self.boundaries[i] = Some((sd.clone(), report));
        }
        out.boundaries = self.boundaries[i].as_ref().map(|(_, b)| b.clone()).unwrap_or_default();
        Ok(out)
    }
}
