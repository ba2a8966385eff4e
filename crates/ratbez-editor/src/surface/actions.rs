//! The surface workspace's actions applied to the session: edits with live re-fairing, whole surfaces
//! added, removed, duplicated, renamed and moved, each one undo step.

use super::commands::{coincident, refair_surface_patches, SurfaceCommand};
use super::{SurfaceAction, SurfaceWorkspace, SURFACE_FRAME_BUDGET};
use crate::session::{Session, Status, FULL_BUDGET};

/// Apply one action.
pub fn apply(ws: &mut SurfaceWorkspace, s: &mut Session, action: SurfaceAction) {
    match action {
        SurfaceAction::BeginDrag => s.doc.begin_group(),
        SurfaceAction::DragPoint(id, to) => match s.doc.apply_surface(&SurfaceCommand::MovePoint { id, to }) {
            Ok(()) if ws.view.live => {
                // The patches that hold the point (it may be shared): the others' optima did not move.
                let mut touched: Vec<usize> = coincident(s.doc.document(), id).iter().map(|q| q.patch).collect();
                touched.sort_unstable();
                touched.dedup();
                refair_patches(ws, s, id.surface, SURFACE_FRAME_BUDGET, Some(&touched))
            }
            Ok(()) => {}
            Err(e) => s.status = Status::error(format!("move refused: {e}")),
        },
        SurfaceAction::EndDrag => {
            if let Some(d) = ws.drag.take() {
                if ws.view.live {
                    refair(ws, s, d.id.surface, FULL_BUDGET);
                }
            }
            ws.whole_drag = None;
            s.doc.end_group();
        }
        SurfaceAction::SetCriterion { surface, spec } => {
            s.doc.begin_group();
            match s.doc.apply_surface(&SurfaceCommand::SetFairing { surface, spec }) {
                Ok(()) => refair(ws, s, surface, FULL_BUDGET),
                Err(e) => s.status = Status::error(format!("criterion refused: {e}")),
            }
            s.doc.end_group();
        }
        SurfaceAction::Add(surface) => match s.doc.add(*surface) {
            Ok(i) => {
                ws.view.active = i;
                ws.view.selected_surface = Some(i);
                ws.view.camera = None;
                s.status = Status::info(format!("added surface {i}: drag its points"));
            }
            Err(e) => s.status = Status::error(format!("not added: {e}")),
        },
        SurfaceAction::Delete(i) => match s.doc.delete::<ratbez_core::document::SurfaceDoc>(i) {
            Ok(()) => {
                ws.view.selected_surface = None;
                ws.view.selected = None;
                ws.view.hover = None;
                ws.view.active = 0;
                s.status = Status::info(format!("deleted surface {i}"));
            }
            Err(e) => s.status = Status::error(format!("not deleted: {e}")),
        },
        SurfaceAction::Duplicate(i) => {
            let step =
                super::viewport::surfaces_box(s.doc.document()).map_or(0.1, |(lo, hi)| 0.1 * (hi - lo).max_element());
            match s.doc.duplicate::<ratbez_core::document::SurfaceDoc>(i, [step, step, 0.0]) {
                Ok(k) => {
                    ws.view.active = k;
                    ws.view.selected_surface = Some(k);
                    s.status = Status::info(format!("duplicated surface {i} as surface {k}"));
                }
                Err(e) => s.status = Status::error(format!("not duplicated: {e}")),
            }
        }
        SurfaceAction::SetLayer { surface, layer } => {
            if let Err(e) = s.doc.apply_surface(&SurfaceCommand::SetLayer { surface, layer }) {
                s.status = Status::error(format!("layer not set: {e}"));
            }
        }
        SurfaceAction::Rename { surface, name } => {
            if let Err(e) = s.doc.apply_surface(&SurfaceCommand::Rename { surface, name }) {
                s.status = Status::error(format!("not renamed: {e}"));
            }
        }
        SurfaceAction::Translate { surface, by } => {
            if let Err(e) = s.doc.apply_surface(&SurfaceCommand::Translate { surface, by }) {
                s.status = Status::error(format!("move refused: {e}"));
            }
        }
    }
}

/// Re-fair a surface and say what the solver reached.
pub(super) fn refair(ws: &mut SurfaceWorkspace, s: &mut Session, surface: usize, budget: u64) {
    refair_patches(ws, s, surface, budget, None)
}

/// [`refair`] of `patches` only where the criterion fairs patches on their own.
fn refair_patches(ws: &mut SurfaceWorkspace, s: &mut Session, surface: usize, budget: u64, patches: Option<&[usize]>) {
    match refair_surface_patches(&mut s.doc, surface, budget, patches) {
        Ok(r) => {
            let its: u64 = r.reports.iter().map(|x| x.iterations).max().unwrap_or(0);
            s.status = if r.kept.is_empty() {
                Status::info(format!(
                    "re-faired {} patch(es): {its} iterations, {:.1} µs",
                    r.reports.len(),
                    r.time.as_secs_f64() * 1e6
                ))
            } else {
                let k: Vec<String> = r.kept.iter().map(|(p, why)| format!("patch {p}: {why}")).collect();
                Status::warn(k.join("; "))
            };
            ws.view.last = r;
        }
        Err(e) => s.status = Status::error(format!("surface fairing failed: {e}")),
    }
}
