//! The side panel of the 3-D view: the active surface's criterion with live fairing, the fixed toggle of
//! the selected weight, read-outs (criterion per patch with unit weights and now, the G1 report across
//! shared boundaries, what the last re-fair kept), and the display settings (colour map and range, offset
//! surface, curvature hairs, net, ghost, ground, tessellation density).

use ratbez_core::document::{surface_path, Document, PatchDoc, SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::patch::tri_index;
use ratbez_opt::surface::energy_surface;

use crate::app::{Action, EditorApp};
use crate::panels::{short, value_table};
use crate::surface_edit::patch_weights;
use crate::tessellate::ColourMap;

/// The numbers of one surface.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceReadout {
    pub unit: Vec<f64>,
    pub current: Vec<f64>,
    /// (patches, normal angle in radians, G1) per shared boundary.
    pub boundaries: Vec<([usize; 2], f64, bool)>,
}

/// The read-out of surface `i`: its criterion per patch with unit weights and now, and the boundary report.
pub fn surface_readout(doc: &Document, i: usize) -> Result<SurfaceReadout, String> {
    let sd = doc.surfaces.get(i).ok_or_else(|| format!("no surface {i}"))?;
    let path = surface_path(i, sd);
    let surface = sd.to_surface(&path).map_err(|e| e.to_string())?;
    let mut unit_doc = sd.clone();
    for p in &mut unit_doc.patches {
        let n = patch_weights(p).len();
        p.set_weights(&vec![1.0; n]);
    }
    let unit_surface = unit_doc.to_surface(&path).map_err(|e| e.to_string())?;
    let spec = sd.fairing.as_ref();
    let boundaries = surface
        .grid
        .as_ref()
        .map(|g| g.boundary_report(16, 1e-6).into_iter().map(|b| (b.between, b.normal_angle, b.g1)).collect())
        .unwrap_or_default();
    Ok(SurfaceReadout {
        unit: energy_surface(&unit_surface, spec, &path).map_err(|e| e.to_string())?,
        current: energy_surface(&surface, spec, &path).map_err(|e| e.to_string())?,
        boundaries,
    })
}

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

pub fn surface_panel(app: &mut EditorApp, ui: &mut egui::Ui) {
    let doc = app.doc.document().clone();
    ui.heading("Surface fairing");
    if doc.surfaces.is_empty() {
        ui.label("the document has no surfaces");
    } else {
        let i = app.surface.active.min(doc.surfaces.len() - 1);
        let mut active = i;
        egui::ComboBox::from_label("surface").width(220.0).selected_text(short(&doc.surfaces[i].name)).show_ui(
            ui,
            |ui| {
                for (k, s) in doc.surfaces.iter().enumerate() {
                    ui.selectable_value(&mut active, k, short(&s.name));
                }
            },
        );
        app.surface.active = active;
        let sd = &doc.surfaces[active];
        let current = sd.fairing.clone();
        let name = current.as_ref().map_or("default (plate / stiffness)", |f| f.criterion.as_str());
        let mut chosen: Option<Option<SurfaceFairingSpec>> = None;
        egui::ComboBox::from_label("criterion").selected_text(name).show_ui(ui, |ui| {
            if ui.selectable_label(current.is_none(), "default (plate / stiffness)").clicked() {
                chosen = Some(None);
            }
            for c in CRITERIA {
                if ui.selectable_label(current.as_ref().is_some_and(|f| f.criterion == c), c.as_str()).clicked() {
                    chosen = Some(Some(SurfaceFairingSpec::new(c)));
                }
            }
        });
        if let Some(spec) = current.clone().filter(|s| s.criterion == SurfaceCriterionName::Stiffness) {
            let mut alpha = spec.alpha() / (spec.alpha() + spec.beta());
            if ui.add(egui::Slider::new(&mut alpha, 0.0..=1.0).text("α (β = 1 − α)")).changed() {
                chosen = Some(Some(SurfaceFairingSpec { alpha: Some(alpha), beta: Some(1.0 - alpha), ..spec }));
            }
        }
        ui.checkbox(&mut app.surface.live, "live fairing while dragging");
        if let Some(sel) = app.surface.selected.filter(|s| s.surface == active) {
            if let Some(p) = sd.patches.get(sel.patch) {
                let idx = weight_index(p, sel.index);
                let spec = current.clone().unwrap_or_else(|| default_for(&doc, active));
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
            app.push(Action::SetSurfaceCriterion { surface: active, spec });
        }
        ui.separator();
        readouts(app, ui, &doc, active);
    }
    ui.separator();
    display(app, ui);
}

/// The criterion the panel edits when the surface has none: its first patch's default.
fn default_for(doc: &Document, i: usize) -> SurfaceFairingSpec {
    let sd = &doc.surfaces[i];
    match sd.patches.first() {
        Some(PatchDoc::Triangle { .. }) => SurfaceFairingSpec::new(SurfaceCriterionName::Stiffness),
        _ => SurfaceFairingSpec::new(SurfaceCriterionName::Plate),
    }
}

fn readouts(app: &mut EditorApp, ui: &mut egui::Ui, doc: &Document, i: usize) {
    ui.heading("Read-outs");
    let rev = app.doc.revision();
    if app.surface_readout.as_ref().is_none_or(|(r, s, _)| *r != rev || *s != i) {
        app.surface_readout = Some((rev, i, surface_readout(doc, i)));
    }
    let Some((_, _, r)) = app.surface_readout.as_ref() else { return };
    match r {
        Ok(r) => {
            value_table(ui, "patch", &r.unit, &r.current);
            if !r.boundaries.is_empty() {
                let bad: Vec<String> = r
                    .boundaries
                    .iter()
                    .filter(|b| !b.2)
                    .map(|b| format!("{}|{}: {:.2e} rad", b.0[0], b.0[1], b.1))
                    .collect();
                let worst = r.boundaries.iter().map(|b| b.1).fold(0.0, f64::max);
                if bad.is_empty() {
                    ui.label(format!(
                        "G1 across all {} shared boundaries (max normal angle {worst:.1e} rad)",
                        r.boundaries.len()
                    ));
                } else {
                    ui.colored_label(egui::Color32::from_rgb(255, 200, 60), format!("not G1: {}", bad.join(", ")));
                }
            }
        }
        Err(e) => {
            ui.colored_label(egui::Color32::from_rgb(255, 90, 90), e);
        }
    }
    for (p, why) in &app.surface.last.kept {
        ui.colored_label(egui::Color32::from_rgb(255, 200, 60), format!("patch {p}: {why}"));
    }
    if !app.surface.last.reports.is_empty() {
        ui.label(format!("last re-fair: {:.1} µs", app.surface.last.time.as_secs_f64() * 1e6));
    }
}

fn display(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Display");
    let v = &mut app.surface;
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
