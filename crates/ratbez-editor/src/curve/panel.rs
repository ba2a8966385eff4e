//! The curve workspace's side panel: the fairing criterion, the weights with their fixed toggles, the
//! read-outs and the display settings. It reads the session and emits [`CurveAction`]s; only its own
//! display settings change here.

use ratbez_core::document::{At, Continuity, CriterionName, FairingSpec, WeightBoundsSetting, DEFAULT_WEIGHT_BOUNDS};

use super::pen::PenAction;
use super::scene::OffsetKind;
use super::{Command, CurveAction, CurveWorkspace, PointId, Tool};
use crate::session::Session;
use crate::widgets::{
    criterion_choice, element_choice, error_label, layer_row, object_row, stiffness_ratio, value_table, ObjectRequest,
};
use crate::workspace::Out;

/// The side panel's sections.
pub fn side_panel(ws: &mut CurveWorkspace, s: &Session, ui: &mut egui::Ui, out: &mut Out<CurveAction>) {
    tools_section(ws, ui, out);
    ui.separator();
    fairing_section(ws, s, ui, out);
    ui.separator();
    weights_section(ws, s, ui, out);
    ui.separator();
    readout_section(ws, s, ui);
    ui.separator();
    display_section(ws, s, ui);
}

/// The tools: select or pen, and the pen's degree and joints.
fn tools_section(ws: &mut CurveWorkspace, ui: &mut egui::Ui, out: &mut Out<CurveAction>) {
    use crate::widgets::shortcuts::{text, PEN, SELECT};
    ui.horizontal(|ui| {
        let select = format!("Select ({})", text(ui.ctx(), &[SELECT]));
        if ui.selectable_label(ws.tool == Tool::Select, select).clicked() {
            if ws.pen.drawing.is_some() {
                out.push(CurveAction::Pen(PenAction::Finish));
            }
            ws.tool = Tool::Select;
        }
        let pen = format!("Pen ({})", text(ui.ctx(), &[PEN]));
        if ui.selectable_label(ws.tool == Tool::Pen, pen).clicked() {
            ws.tool = Tool::Pen;
        }
    });
    if ws.tool == Tool::Pen {
        ui.add(egui::Slider::new(&mut ws.pen.degree, 1..=7).text("degree of the segments drawn"));
        ui.horizontal(|ui| {
            ui.radio_value(&mut ws.pen.g1, true, "G1 joints");
            ui.radio_value(&mut ws.pen.g1, false, "free");
        });
        ui.label("click to place points · first point closes · Enter or double-click finishes · Esc drops · Backspace undoes a point");
    }
}

const CRITERIA: [CriterionName; 4] = [
    CriterionName::Stiffness,
    CriterionName::Bending,
    CriterionName::StiffnessIntegral,
    CriterionName::BendingIntegral,
];

fn fairing_section(ws: &mut CurveWorkspace, s: &Session, ui: &mut egui::Ui, out: &mut Out<CurveAction>) {
    ui.heading("Fairing");
    let doc = s.doc.document();
    if doc.curves.is_empty() {
        ui.label("the document has no curves");
        return;
    }
    let names: Vec<&str> = doc.curves.iter().map(|c| c.name.as_str()).collect();
    let active = element_choice(ui, "curve", &names, ws.active_curve);
    ws.active_curve = active;
    match object_row(ui, "curve-name", &mut ws.name_edit, &doc.curves[active].name) {
        Some(ObjectRequest::Rename(name)) => out.push(CurveAction::Edit(Command::Rename { curve: active, name })),
        Some(ObjectRequest::Duplicate) => out.push(CurveAction::DuplicateCurve(active)),
        Some(ObjectRequest::Delete) => out.push(CurveAction::DeleteCurve(active)),
        None => {}
    }
    if let Some(layer) = layer_row(ui, "curve-layer", &mut ws.layer_edit, doc.curves[active].layer.as_deref()) {
        out.push(CurveAction::Edit(Command::SetLayer { curve: active, layer }));
    }
    let curve = active;
    let current = doc.curves[curve].fairing.clone();
    // Joints exist between segments, and at the seam of a closed curve.
    let joined = doc.curves[curve].segments.len() > 1 || doc.curves[curve].closed;
    let mut chosen: Option<Option<FairingSpec>> =
        criterion_choice(ui, current.as_ref().map(|f| f.criterion), "off", &CRITERIA, |c| c.as_str())
            .map(|c| c.map(FairingSpec::new));
    if let Some(spec) = current.clone() {
        if matches!(spec.criterion, CriterionName::Stiffness | CriterionName::StiffnessIntegral) {
            if let Some((alpha, beta)) = stiffness_ratio(ui, spec.alpha(), spec.beta()) {
                chosen = Some(Some(FairingSpec { alpha: Some(alpha), beta: Some(beta), ..spec.clone() }));
            }
        }
        if spec.criterion == CriterionName::Stiffness {
            let at = spec.at();
            let mut two = matches!(at, At::Params(..));
            if ui.checkbox(&mut two, "at two parameters a, b (else at the ends)").changed() {
                let at = if two { At::Params(0.25, 0.75) } else { At::Ends };
                chosen = Some(Some(FairingSpec { at: Some(at), ..spec.clone() }));
            }
            if let At::Params(mut a, mut b) = at {
                let ra = ui.add(egui::Slider::new(&mut a, 0.01..=0.98).text("a"));
                let rb = ui.add(egui::Slider::new(&mut b, 0.02..=0.99).text("b"));
                if (ra.changed() || rb.changed()) && a < b {
                    chosen = Some(Some(FairingSpec { at: Some(At::Params(a, b)), ..spec.clone() }));
                }
            }
        }
    }
    if let Some(spec) = current.clone().filter(|s| joined && s.criterion != CriterionName::Bending) {
        let mut g2 = spec.continuity() == Continuity::G2;
        if ui.checkbox(&mut g2, "G2 joints (curvature continuous)").changed() {
            let continuity = if g2 { Some(Continuity::G2) } else { None };
            chosen = Some(Some(FairingSpec { continuity, ..spec }));
        }
    }
    if let Some(spec) =
        current.clone().filter(|s| s.criterion != CriterionName::Bending && s.continuity() != Continuity::G2)
    {
        if let Some(bounds) = bounds_row(ui, spec.weight_bounds()) {
            chosen = Some(Some(FairingSpec { weight_bounds: Some(bounds), ..spec }));
        }
    }
    if current.is_some() && ui.button("Fair all segments now").clicked() {
        chosen = Some(current.clone());
    }
    if current.is_none() && joined && ui.button("Make G2").clicked() {
        out.push(CurveAction::MakeG2 { curve });
    }
    if let Some(spec) = chosen {
        out.push(CurveAction::SetCriterion { curve, spec });
    }
}

fn weights_section(ws: &CurveWorkspace, s: &Session, ui: &mut egui::Ui, out: &mut Out<CurveAction>) {
    let curve = ws.active_curve;
    // Borrowed, not cloned: a copy of a 10,000-segment curve each frame cost more than drawing it.
    let Some(c) = s.doc.document().curves.get(curve) else { return };
    ui.heading("Weights");
    let spec = c.fairing.clone();
    if let Some(spec) = spec.as_ref().filter(|s| s.criterion != CriterionName::Bending) {
        let n = c.segments.iter().map(|s| s.points.len()).min().unwrap_or(0);
        ui.horizontal_wrapped(|ui| {
            ui.label("fixed:");
            for k in 0..n {
                let mut on = spec.fixed().contains(&k);
                if ui.checkbox(&mut on, format!("ω{k}")).changed() {
                    let mut fixed: Vec<usize> = spec.fixed().iter().copied().filter(|&j| j != k).collect();
                    if on {
                        fixed.push(k);
                        fixed.sort_unstable();
                    }
                    let fixed = if fixed.is_empty() { None } else { Some(fixed) };
                    out.push(CurveAction::SetCriterion { curve, spec: Some(FairingSpec { fixed, ..spec.clone() }) });
                }
            }
        });
    }
    let editable = spec.is_none();
    if editable {
        ui.label("fairing is off: edit the weights here or drag the green handles");
    }
    // Only the visible rows are laid out: a 200-segment curve costs what a screenful costs.
    let row = ui.spacing().interact_size.y + ui.spacing().item_spacing.y;
    egui::ScrollArea::vertical().id_salt("weights-rows").max_height(220.0).show_rows(
        ui,
        row,
        c.segments.len(),
        |ui, rows| {
            egui::Grid::new("weights").striped(true).show(ui, |ui| {
                for si in rows {
                    let s = &c.segments[si];
                    ui.label(format!("segment {si}"));
                    if editable {
                        ui.horizontal(|ui| {
                            for (k, w) in s.weights.iter().enumerate() {
                                let mut v = *w;
                                let r =
                                    ui.add(egui::DragValue::new(&mut v).speed(0.01).range(1e-6..=1e6).max_decimals(6));
                                if r.changed() && v != *w {
                                    let id = PointId { curve, segment: si, index: k };
                                    out.push(CurveAction::Edit(Command::SetWeight { id, value: v }));
                                }
                            }
                        });
                    } else {
                        weights_row(ws, s, ui, (curve, si));
                    }
                    ui.end_row();
                }
            });
        },
    );
}

/// The weight bounds: on or off, and lo ≤ hi when on; the new setting when it changed.
fn bounds_row(ui: &mut egui::Ui, current: Option<(f64, f64)>) -> Option<WeightBoundsSetting> {
    let mut changed = None;
    ui.horizontal(|ui| {
        let mut on = current.is_some();
        if ui
            .checkbox(&mut on, "weight bounds")
            .on_hover_text("keep every free weight in [lo, hi] (normal form)")
            .changed()
        {
            let (lo, hi) = DEFAULT_WEIGHT_BOUNDS;
            changed = Some(if on { WeightBoundsSetting::Range(lo, hi) } else { WeightBoundsSetting::Unbounded });
        }
        if let Some((mut lo, mut hi)) = current {
            let rl = ui.add(egui::DragValue::new(&mut lo).speed(0.01).range(1e-4..=1.0).prefix("lo "));
            let rh = ui.add(egui::DragValue::new(&mut hi).speed(0.1).range(1.0..=1e4).prefix("hi "));
            if (rl.changed() || rh.changed()) && lo <= hi {
                changed = Some(WeightBoundsSetting::Range(lo, hi));
            }
        }
    });
    changed
}

/// One segment's weights (fairing on): a weight on its bound marked "lo" or "hi" in the colour of
/// the canvas' ring, and what the last fair says of the segment where it is worth saying (why it was left
/// alone, which weights rest on a bound, why the weights were kept).
fn weights_row(ws: &CurveWorkspace, seg: &ratbez_core::document::SegmentDoc, ui: &mut egui::Ui, at: (usize, usize)) {
    let report = ws.outcomes.of_weights(at, &seg.weights);
    ui.horizontal(|ui| {
        for (k, w) in seg.weights.iter().enumerate() {
            let side = report.and_then(|r| r.active_bounds.iter().find(|b| b.index == k)).map(|b| b.side);
            match side {
                None => ui.add(egui::Label::new(format!("{w:.5}")).wrap_mode(egui::TextWrapMode::Extend)),
                Some(side) => {
                    let at = if side == ratbez_opt::Side::Lower { "lo" } else { "hi" };
                    let [r, g, b, _] = crate::render::palette::AT_BOUND;
                    let text = egui::RichText::new(format!("{w:.5} {at}")).color(egui::Color32::from_rgb(r, g, b));
                    ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend))
                        .on_hover_text("on its bound (fairing.weight_bounds)")
                }
            };
        }
        if let (Some(tag), Some(why)) =
            (report.and_then(super::outcomes::Outcomes::tag), report.and_then(super::outcomes::Outcomes::describe))
        {
            ui.add(egui::Label::new(egui::RichText::new(tag).weak())).on_hover_text(why);
        }
    });
}

fn readout_section(ws: &mut CurveWorkspace, s: &Session, ui: &mut egui::Ui) {
    ui.heading("Read-outs");
    let curve = ws.active_curve;
    match ws.readout.get(s, curve) {
        Ok(Some(r)) => value_table(ui, "segment", &r.unit, &r.current),
        Ok(None) => {
            ui.label("no criterion on this curve");
        }
        Err(e) => error_label(ui, e),
    }
    let last = &ws.last_refair;
    if !last.segments.is_empty() {
        let its: u64 = last.segments.iter().map(|r| r.report.iterations).sum();
        let bad = last.segments.iter().filter(|r| !r.ok()).count();
        ui.label(format!(
            "last re-fair: {} segment(s), {its} iterations, {:.1} µs{}",
            last.segments.len(),
            last.time.as_secs_f64() * 1e6,
            if bad > 0 { format!(", {bad} without a verified minimum") } else { String::new() }
        ));
    }
    // Why segments were left alone, rest on their bounds or kept their weights (the whole text, wrapped).
    let notes = ws.outcomes.notes(s.doc.document(), curve);
    for (k, why) in notes.iter().take(6) {
        ui.label(egui::RichText::new(format!("segment {k}: {why}")).weak());
    }
    if notes.len() > 6 {
        ui.label(egui::RichText::new(format!("… and {} more segments", notes.len() - 6)).weak());
    }
}

fn display_section(ws: &mut CurveWorkspace, s: &Session, ui: &mut egui::Ui) {
    ui.heading("Display");
    let mut rescale = false;
    let d = &mut ws.display;
    let mut on = d.offset.is_some();
    ui.checkbox(&mut on, "offset curve X + f·N");
    let mut kind = d.offset.unwrap_or(OffsetKind::Curvature);
    if on {
        egui::ComboBox::from_label("f").selected_text(kind.label()).show_ui(ui, |ui| {
            for k in OffsetKind::ALL {
                ui.selectable_value(&mut kind, k, k.label());
            }
        });
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut d.scale, 1e-6..=100.0).logarithmic(true).text("scale"));
            if ui.button("auto").clicked() {
                rescale = true;
            }
        });
        ui.add(egui::Slider::new(&mut d.samples, 4..=256).logarithmic(true).text("teeth per segment"));
    }
    let changed = d.offset != on.then_some(kind);
    d.offset = on.then_some(kind);
    if rescale || (changed && on) {
        ws.auto_scale(s);
    }
    let d = &mut ws.display;
    ui.checkbox(&mut d.ghost, "before (unit weights)");
    ui.checkbox(&mut d.polygon, "control polygon");
    ui.checkbox(&mut d.ticks, "parameter ticks");
    ui.checkbox(&mut d.joints, "joint markers (G0/G1/G2/C1/C2)");
    ui.checkbox(&mut d.segment_colours, "colour per segment");
    ui.checkbox(&mut d.density_colours, "colour by the density (legend)");
    ui.checkbox(&mut d.inflections, "inflection points and curvature extrema");
    ui.checkbox(&mut d.osculating, "osculating circle under the pointer");
    ui.checkbox(&mut d.plot, "curvature plot of the active curve");
    ui.checkbox(&mut d.grid, "grid");
    ui.checkbox(&mut ws.snap, "snap to grid");
}
