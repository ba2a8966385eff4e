//! The side panel of the 3-D view: the active surface's criterion with live fairing, the fixed toggle of
//! the selected weight, read-outs (criterion per patch with unit weights and now, the G1 report across
//! shared boundaries, what the last re-fair kept), and the display settings (colour map and range, offset
//! surface, curvature hairs, net, ghost, ground, tessellation density).

use ratbez_core::document::{Document, PatchDoc, SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::patch::tri_index;

use super::commands::patch_weights;
use super::mesh::ColourMap;
use super::{SurfaceAction, SurfaceWorkspace};
use crate::session::Session;
use crate::widgets::{
    criterion_choice, element_choice, error_label, layer_row, object_row, stiffness_ratio, value_table, warning_label,
    ObjectRequest,
};
use crate::workspace::Out;

const CRITERIA: [SurfaceCriterionName; 4] = [
    SurfaceCriterionName::Twist,
    SurfaceCriterionName::Plate,
    SurfaceCriterionName::PlateBoundary,
    SurfaceCriterionName::Stiffness,
];

/// The fixed-weight index of a point of a patch: [i, j] (tensor) or [i, j, k] (triangle).
fn weight_index(p: &PatchDoc, k: usize) -> Vec<usize> {
    match p {
        PatchDoc::Tensor { weights, .. } => {
            let cols = weights.first().map_or(1, |r| r.len());
            vec![k / cols, k % cols]
        }
        PatchDoc::Triangle { degree, .. } => {
            let n = *degree;
            for i in 0..=n {
                for j in 0..=n - i {
                    if tri_index(n, i, j) == k {
                        return vec![i, j, n - i - j];
                    }
                }
            }
            vec![k]
        }
    }
}

/// The side panel's sections.
pub fn surface_panel(ws: &mut SurfaceWorkspace, session: &Session, ui: &mut egui::Ui, out: &mut Out<SurfaceAction>) {
    let doc = session.doc.document();
    ui.heading("Surface fairing");
    if doc.surfaces.is_empty() {
        ui.label("the document has no surfaces");
    } else {
        let names: Vec<&str> = doc.surfaces.iter().map(|s| s.name.as_str()).collect();
        let active = element_choice(ui, "surface", &names, ws.view.active);
        ws.view.active = active;
        let sd = &doc.surfaces[active];
        match object_row(ui, "surface-name", &mut ws.name_edit, &sd.name) {
            Some(ObjectRequest::Rename(name)) => out.push(SurfaceAction::Rename { surface: active, name }),
            Some(ObjectRequest::Duplicate) => out.push(SurfaceAction::Duplicate(active)),
            Some(ObjectRequest::Delete) => out.push(SurfaceAction::Delete(active)),
            None => {}
        }
        if let Some(layer) = layer_row(ui, "surface-layer", &mut ws.layer_edit, sd.layer.as_deref()) {
            out.push(SurfaceAction::SetLayer { surface: active, layer });
        }
        let current = sd.fairing.clone();
        let off = "default (plate / stiffness)";
        let mut chosen: Option<Option<SurfaceFairingSpec>> =
            criterion_choice(ui, current.as_ref().map(|f| f.criterion), off, &CRITERIA, |c| c.as_str())
                .map(|c| c.map(SurfaceFairingSpec::new));
        if let Some(spec) = current.clone().filter(|s| s.criterion == SurfaceCriterionName::Stiffness) {
            if let Some((alpha, beta)) = stiffness_ratio(ui, spec.alpha(), spec.beta()) {
                chosen = Some(Some(SurfaceFairingSpec { alpha: Some(alpha), beta: Some(beta), ..spec }));
            }
        }
        ui.checkbox(&mut ws.view.live, "live fairing while dragging");
        if let Some(sel) = ws.view.selected.filter(|s| s.surface == active) {
            if let Some(p) = sd.patches.get(sel.patch) {
                let idx = weight_index(p, sel.index);
                let spec = current.clone().unwrap_or_else(|| default_for(doc, active));
                let mut on = spec.fixed().contains(&idx);
                let w = patch_weights(p).get(sel.index).copied().unwrap_or(f64::NAN);
                if ui.checkbox(&mut on, format!("fix weight {idx:?} of patch {} (now {w:.5})", sel.patch)).changed() {
                    let mut fixed: Vec<Vec<usize>> = spec.fixed().iter().filter(|f| **f != idx).cloned().collect();
                    if on {
                        fixed.push(idx);
                    }
                    let fixed = (!fixed.is_empty()).then_some(fixed);
                    chosen = Some(Some(SurfaceFairingSpec { fixed, ..spec }));
                }
            }
        } else {
            ui.label("click a control point to fix its weight");
        }
        if ui.button("Fair now").clicked() {
            chosen = Some(current.clone());
        }
        if let Some(spec) = chosen {
            out.push(SurfaceAction::SetCriterion { surface: active, spec });
        }
        ui.separator();
        readouts(ws, session, ui, active);
    }
    ui.separator();
    new_surface(ws, ui, out);
    ui.separator();
    display(ws, ui);
}

/// "New surface": a kind, its degrees (and grid size), its size; flat on the ground plane.
fn new_surface(ws: &mut SurfaceWorkspace, ui: &mut egui::Ui, out: &mut Out<SurfaceAction>) {
    use super::create::{flat, NewSurface};
    ui.heading("New surface");
    let (kind, size) = &mut ws.new_surface;
    let kinds = [
        NewSurface::Tensor { m: 3, n: 3 },
        NewSurface::Grid { m: 3, n: 3, rows: 2, cols: 2 },
        NewSurface::Triangle { n: 3 },
    ];
    egui::ComboBox::from_label("kind").selected_text(kind.label()).show_ui(ui, |ui| {
        for k in kinds {
            if ui.selectable_label(k.label() == kind.label(), k.label()).clicked() {
                *kind = k;
            }
        }
    });
    let degree = |ui: &mut egui::Ui, d: &mut usize, text: &str| ui.add(egui::Slider::new(d, 1..=7).text(text));
    match kind {
        NewSurface::Tensor { m, n } => {
            degree(ui, m, "degree in u");
            degree(ui, n, "degree in v");
        }
        NewSurface::Grid { m, n, rows, cols } => {
            degree(ui, m, "degree in u");
            degree(ui, n, "degree in v");
            ui.add(egui::Slider::new(rows, 1..=10).text("rows"));
            ui.add(egui::Slider::new(cols, 1..=10).text("columns"));
        }
        NewSurface::Triangle { n } => {
            degree(ui, n, "degree");
        }
    }
    ui.add(egui::Slider::new(size, 0.1..=100.0).logarithmic(true).text("size"));
    if ui.button("Add surface").clicked() {
        out.push(SurfaceAction::Add(Box::new(flat(*kind, *size, "surface"))));
    }
}

/// The criterion the panel edits when the surface has none: its first patch's default.
fn default_for(doc: &Document, i: usize) -> SurfaceFairingSpec {
    let sd = &doc.surfaces[i];
    match sd.patches.first() {
        Some(PatchDoc::Triangle { .. }) => SurfaceFairingSpec::new(SurfaceCriterionName::Stiffness),
        _ => SurfaceFairingSpec::new(SurfaceCriterionName::Plate),
    }
}

fn readouts(ws: &mut SurfaceWorkspace, session: &Session, ui: &mut egui::Ui, i: usize) {
    ui.heading("Read-outs");
    match ws.readout.get(session, i) {
        Ok(r) => {
            value_table(ui, "patch", &r.unit, &r.current);
            if !r.boundaries.is_empty() {
                let bad: Vec<String> = r
                    .boundaries
                    .iter()
                    .filter(|b| !b.g1)
                    .map(|b| format!("{}|{}: {:.2e} rad", b.between[0], b.between[1], b.normal_angle))
                    .collect();
                let worst = r.boundaries.iter().map(|b| b.normal_angle).fold(0.0, f64::max);
                if bad.is_empty() {
                    ui.label(format!(
                        "G1 across all {} shared boundaries (max normal angle {worst:.1e} rad)",
                        r.boundaries.len()
                    ));
                } else {
                    warning_label(ui, format!("not G1: {}", bad.join(", ")));
                }
                // G2: the normal curvature across each boundary, on both sides.
                if let Some(b) = r.boundaries.iter().max_by(|a, b| a.curvature_jump.total_cmp(&b.curvature_jump)) {
                    ui.label(format!(
                        "normal curvature jump across boundaries: at most {:.3e} ({}|{})",
                        b.curvature_jump, b.between[0], b.between[1]
                    ));
                }
            }
        }
        Err(e) => error_label(ui, e),
    }
    for (p, why) in &ws.view.last.kept {
        warning_label(ui, format!("patch {p}: {why}"));
    }
    for (p, why) in ws.view.last.notes.iter().take(20) {
        ui.label(egui::RichText::new(format!("patch {p}: {why}")).weak());
    }
    if ws.view.last.notes.len() > 20 {
        ui.label(egui::RichText::new(format!("… and {} more patches alike", ws.view.last.notes.len() - 20)).weak());
    }
    if !ws.view.last.reports.is_empty() {
        ui.label(format!("last re-fair: {:.1} µs", ws.view.last.time.as_secs_f64() * 1e6));
    }
}

fn display(ws: &mut SurfaceWorkspace, ui: &mut egui::Ui) {
    ui.heading("Display");
    let v = &mut ws.view;
    egui::ComboBox::from_label("colour").selected_text(v.map.label()).show_ui(ui, |ui| {
        for m in ColourMap::ALL {
            ui.selectable_value(&mut v.map, m, m.label());
        }
    });
    let mut manual = v.range.is_some();
    ui.checkbox(&mut manual, "fixed range (else 2nd–98th percentile)");
    if manual {
        let mut r = v.range.unwrap_or([0.0, 1.0]);
        ui.horizontal(|ui| {
            ui.add(egui::DragValue::new(&mut r[0]).speed(0.01).prefix("min "));
            ui.add(egui::DragValue::new(&mut r[1]).speed(0.01).prefix("max "));
        });
        if r[1] <= r[0] {
            r[1] = r[0] + 1e-9;
        }
        v.range = Some(r);
    } else {
        v.range = None;
    }
    ui.checkbox(&mut v.offset, "offset surface X + s·f·N");
    if v.offset {
        ui.add(egui::Slider::new(&mut v.offset_scale, 1e-6..=10.0).logarithmic(true).text("s"));
    }
    ui.checkbox(&mut v.hairs, "curvature hairs along iso-curves");
    if v.hairs {
        ui.add(egui::Slider::new(&mut v.hair_scale, 1e-4..=10.0).logarithmic(true).text("hair scale"));
    }
    ui.checkbox(&mut v.net, "control net");
    ui.checkbox(&mut v.ghost, "before (unit weights)");
    ui.checkbox(&mut v.ground, "ground grid and axes");
    ui.checkbox(&mut v.cpu_surface, "draw surfaces on the CPU (no depth buffer)");
    let mut adaptive = v.samples.is_none();
    ui.checkbox(&mut adaptive, "adaptive tessellation");
    if adaptive {
        v.samples = None;
    } else {
        let mut n = v.samples.unwrap_or(32);
        ui.add(egui::Slider::new(&mut n, 2..=128).text("samples per patch side"));
        v.samples = Some(n);
    }
}
