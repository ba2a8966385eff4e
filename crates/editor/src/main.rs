//! The ratbez editor window (a first version of the curve editor): open a document (the file given on the
//! command line, dropped on the window, or the thesis' degree-4 example), drag control points with the mouse —
//! the segments a point touches are re-faired live with the curves' criterion, chosen in the toolbar with α —
//! draw the thesis' offset curves (curvature, bending energy, stiffness density) and the unit-weight "before"
//! ghost, undo/redo (Ctrl+Z / Ctrl+Y; a drag is one step), save atomically (Ctrl+S), zoom with the wheel, pan
//! by dragging the background, F to fit. The logic lives in the `editor` library (model, fairing, overlay,
//! view), which is tested headless.

use editor::fairing::{refair, touched_segments, FRAME_BUDGET};
use editor::model::{Command, EditorDocument, PointId};
use editor::overlay::{teeth, OffsetMode};
use editor::view::View;
use eframe::egui;
use ratbez_core::curve::{ParamCurve, RationalBezier};
use ratbez_core::document::{read_document, save_atomic, CriterionName, Document, FairingSpec};
use ratbez_core::DVec3;

const DEFAULT_DOCUMENT: &str = include_str!("../../../assets/fig14-degree4.json");

/// View axes and the model box [lo, hi] in them.
type ViewBox = ((usize, usize), [f64; 2], [f64; 2]);

/// The offset drawings offered in the toolbar.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Offset {
    Curvature,
    Bending,
    Stiffness,
}

struct App {
    title: String,
    path: Option<std::path::PathBuf>,
    doc: Option<EditorDocument>,
    view: Option<View>,
    drag: Option<PointId>,
    show_comb: bool,
    offset: Offset,
    ghost: bool,
    comb_scale: f64,
    status: String,
}

impl App {
    fn new(path: Option<std::path::PathBuf>) -> Self {
        let (title, loaded) = match &path {
            Some(p) => (p.display().to_string(), read_document(p).map_err(|e| e.to_string())),
            None => (
                "fig14 (default document)".to_string(),
                Document::from_json(DEFAULT_DOCUMENT).map_err(|e| e.to_string()),
            ),
        };
        let (doc, status) = match loaded {
            Ok(d) => {
                (Some(EditorDocument::new(d)), "drag a control point; the touched segments are re-faired".to_string())
            }
            Err(e) => (None, e),
        };
        App {
            title,
            path,
            doc,
            view: None,
            drag: None,
            show_comb: true,
            offset: Offset::Curvature,
            ghost: true,
            comb_scale: 0.5,
            status,
        }
    }

    /// Open a file; on failure the current document stays and the error is shown.
    fn open(&mut self, path: std::path::PathBuf) {
        match read_document(&path) {
            Ok(d) => {
                self.doc = Some(EditorDocument::new(d));
                self.title = path.display().to_string();
                self.path = Some(path);
                self.view = None;
                self.status = "opened".into();
            }
            Err(e) => self.status = format!("not opened (document unchanged): {e}"),
        }
    }

    /// Save atomically to the document's path.
    fn save(&mut self) {
        let (Some(doc), Some(path)) = (self.doc.as_mut(), self.path.as_ref()) else {
            self.status = "no file to save to (the default document was opened)".into();
            return;
        };
        match save_atomic(path, &doc.document().to_json()) {
            Ok(()) => {
                doc.dirty = false;
                self.status = format!("saved {}", path.display());
            }
            Err(e) => self.status = format!("not saved: {e}"),
        }
    }

    /// Set the criterion of every curve and re-fair all their segments.
    fn set_criterion(&mut self, spec: Option<FairingSpec>) {
        let Some(doc) = self.doc.as_mut() else { return };
        for c in 0..doc.document().curves.len() {
            if let Err(e) = doc.apply(&Command::SetFairing { curve: c, spec: spec.clone() }) {
                self.status = format!("criterion refused: {e}");
                return;
            }
            let all: Vec<usize> = (0..doc.document().curves[c].segments.len()).collect();
            match refair(doc, c, &all, 100) {
                Ok(r) => {
                    let bad = r.iter().filter(|x| !(x.report.converged && x.report.local_minimum)).count();
                    let note = if bad > 0 {
                        format!(", {bad} without a verified minimum (weights kept)")
                    } else {
                        String::new()
                    };
                    self.status = format!("re-faired {} segment(s){note}", r.len());
                }
                Err(e) => self.status = format!("fairing failed: {e}"),
            }
        }
    }

    /// The two model axes with the largest extent of all control points, and the box in them.
    fn axes_and_box(doc: &Document) -> Option<ViewBox> {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for i in 0..doc.curves.len() {
            let c = doc.composite(i).ok()?;
            for s in c.segments() {
                let b = s.bounding_box().union(&s.control_box());
                lo = lo.min(b.min);
                hi = hi.max(b.max);
            }
        }
        if !lo.is_finite() {
            return None;
        }
        let ext = hi - lo;
        let mut axes = [0usize, 1, 2];
        axes.sort_by(|a, b| ext[*b].total_cmp(&ext[*a]));
        let (a, b) = (axes[0].min(axes[1]), axes[0].max(axes[1]));
        Some(((a, b), [lo[a], lo[b]], [hi[a], hi[b]]))
    }

    fn nearest_point(doc: &EditorDocument, view: &View, at: egui::Pos2, radius: f32) -> Option<PointId> {
        let mut best: Option<(f32, PointId)> = None;
        for (ci, c) in doc.document().curves.iter().enumerate() {
            for (si, s) in c.segments.iter().enumerate() {
                for k in 0..s.points.len() {
                    let id = PointId { curve: ci, segment: si, index: k };
                    let p = doc.point(id)?;
                    let q = view.to_screen(p);
                    let d = egui::pos2(q[0] as f32, q[1] as f32).distance(at);
                    if d <= radius && best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, id));
                    }
                }
            }
        }
        best.map(|(_, id)| id)
    }

    fn drag_to(&mut self, id: PointId, at: egui::Pos2) {
        let (Some(doc), Some(view)) = (self.doc.as_mut(), self.view.as_ref()) else { return };
        let Some(base) = doc.point(id) else { return };
        let to = view.to_model([at.x as f64, at.y as f64], base);
        if let Err(e) = doc.apply(&Command::MovePoint { id, to }) {
            self.status = format!("move refused: {e}");
            return;
        }
        let touched = touched_segments(doc, id);
        let t0 = std::time::Instant::now();
        match refair(doc, id.curve, &touched, FRAME_BUDGET) {
            Ok(r) if r.is_empty() => self.status = "moved (no fairing criterion on this curve)".into(),
            Ok(r) => {
                let bad: Vec<String> = r
                    .iter()
                    .filter(|x| !(x.report.converged && x.report.local_minimum))
                    .map(|x| format!("segment {}: {}", x.segment, x.report.termination))
                    .collect();
                let its: u64 = r.iter().map(|x| x.report.iterations).sum();
                self.status = if bad.is_empty() {
                    format!(
                        "re-faired {} segment(s), {its} iterations, {:.1} µs",
                        r.len(),
                        t0.elapsed().as_secs_f64() * 1e6
                    )
                } else {
                    format!("not converged (weights kept): {}", bad.join("; "))
                };
            }
            Err(e) => self.status = format!("fairing failed: {e}"),
        }
    }
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let current = self.doc.as_ref().and_then(|d| d.document().curves.first()).and_then(|c| c.fairing.clone());
        let mut chosen: Option<Option<FairingSpec>> = None;
        ui.horizontal_wrapped(|ui| {
            ui.heading(format!("ratbez — {}", self.title));
            let name = current.as_ref().map_or("off", |f| f.criterion.as_str());
            egui::ComboBox::from_id_salt("criterion").selected_text(format!("fairing: {name}")).show_ui(ui, |ui| {
                if ui.selectable_label(current.is_none(), "off").clicked() {
                    chosen = Some(None);
                }
                for c in [
                    CriterionName::Stiffness,
                    CriterionName::Bending,
                    CriterionName::StiffnessIntegral,
                    CriterionName::BendingIntegral,
                ] {
                    if ui.selectable_label(current.as_ref().is_some_and(|f| f.criterion == c), c.as_str()).clicked() {
                        chosen = Some(Some(FairingSpec::new(c)));
                    }
                }
            });
            if let Some(spec) = current
                .as_ref()
                .filter(|f| matches!(f.criterion, CriterionName::Stiffness | CriterionName::StiffnessIntegral))
            {
                let mut alpha = spec.alpha();
                if ui.add(egui::Slider::new(&mut alpha, 0.0..=1.0).text("α (β = 1 − α)")).changed() {
                    chosen = Some(Some(FairingSpec { alpha: Some(alpha), beta: Some(1.0 - alpha), ..spec.clone() }));
                }
            }
            ui.checkbox(&mut self.show_comb, "offset");
            egui::ComboBox::from_id_salt("offset").selected_text(format!("{:?}", self.offset)).show_ui(ui, |ui| {
                ui.selectable_value(&mut self.offset, Offset::Curvature, "curvature");
                ui.selectable_value(&mut self.offset, Offset::Bending, "bending energy κ²‖X'‖");
                ui.selectable_value(&mut self.offset, Offset::Stiffness, "stiffness α‖X''‖²+β‖X'''‖²");
            });
            ui.add(egui::Slider::new(&mut self.comb_scale, 0.0005..=5.0).logarithmic(true).text("scale"));
            ui.checkbox(&mut self.ghost, "before (unit weights)");
            if ui.button("Undo").clicked() {
                if let Some(d) = self.doc.as_mut() {
                    d.undo();
                }
            }
            if ui.button("Redo").clicked() {
                if let Some(d) = self.doc.as_mut() {
                    d.redo();
                }
            }
            if ui.button("Fit (F)").clicked() {
                self.view = None;
            }
            if ui.button("Save (Ctrl+S)").clicked() {
                self.save();
            }
        });
        if let Some(spec) = chosen {
            self.set_criterion(spec);
        }
        let dirty = self.doc.as_ref().is_some_and(|d| d.dirty);
        ui.label(format!("{}{}", if dirty { "● unsaved — " } else { "" }, self.status));
        let dropped: Vec<std::path::PathBuf> = ui.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        if let Some(p) = dropped.into_iter().next() {
            self.open(p);
        }
        if ui.input(|i| i.modifiers.command && i.key_pressed(egui::Key::S)) {
            self.save();
        }
        let Some(doc) = self.doc.as_ref() else { return };
        let (undo, redo, fit) = ui.input(|i| {
            (
                i.modifiers.command && i.key_pressed(egui::Key::Z),
                i.modifiers.command && i.key_pressed(egui::Key::Y),
                i.key_pressed(egui::Key::F),
            )
        });
        let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::click_and_drag());
        let rect = response.rect;
        if self.view.is_none() || fit {
            if let Some((axes, lo, hi)) = Self::axes_and_box(doc.document()) {
                self.view = Some(View::fit(
                    axes,
                    lo,
                    hi,
                    [rect.left() as f64, rect.top() as f64],
                    rect.width() as f64,
                    rect.height() as f64,
                    30.0,
                ));
            }
        }
        let Some(mut view) = self.view else { return };
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            if let Some(p) = response.hover_pos() {
                view.zoom_about([p.x as f64, p.y as f64], (scroll as f64 * 0.002).exp());
                self.view = Some(view);
            }
        }
        if response.drag_started() {
            if let Some(p) = response.interact_pointer_pos() {
                self.drag = Self::nearest_point(doc, &view, p, 10.0);
                if self.drag.is_some() {
                    if let Some(d) = self.doc.as_mut() {
                        d.begin_group();
                    }
                }
            }
        }
        if response.dragged() {
            match (self.drag, response.interact_pointer_pos()) {
                (Some(id), Some(p)) => self.drag_to(id, p),
                _ => {
                    let d = response.drag_delta();
                    view.pan([d.x as f64, d.y as f64]);
                    self.view = Some(view);
                }
            }
        }
        if response.drag_stopped() {
            self.drag = None;
            if let Some(d) = self.doc.as_mut() {
                d.end_group();
            }
        }
        if let Some(d) = self.doc.as_mut() {
            if undo {
                d.undo();
            }
            if redo {
                d.redo();
            }
        }
        let Some(doc) = self.doc.as_ref() else { return };
        let to = |p: DVec3| {
            let s = view.to_screen(p.to_array());
            egui::pos2(s[0] as f32, s[1] as f32)
        };
        let (a, b) = view.axes;
        let plane = DVec3::from_array(std::array::from_fn(|k| if k != a && k != b { 1.0 } else { 0.0 }));
        let hover = response.hover_pos().and_then(|p| Self::nearest_point(doc, &view, p, 10.0));
        let mode = match self.offset {
            Offset::Curvature => OffsetMode::Curvature,
            Offset::Bending => OffsetMode::BendingEnergy,
            Offset::Stiffness => {
                let f = doc
                    .document()
                    .curves
                    .first()
                    .and_then(|c| c.fairing.clone())
                    .unwrap_or_else(|| FairingSpec::new(CriterionName::Stiffness));
                OffsetMode::Stiffness { alpha: f.alpha(), beta: f.beta() }
            }
        };
        for ci in 0..doc.document().curves.len() {
            let Ok(c) = doc.document().composite(ci) else { continue };
            for (si, s) in c.segments().iter().enumerate() {
                let poly: Vec<egui::Pos2> = s.points().iter().map(|p| to(*p)).collect();
                painter.add(egui::Shape::line(poly.clone(), egui::Stroke::new(1.0, egui::Color32::GRAY)));
                if self.ghost {
                    if let Ok(g) =
                        RationalBezier::with_interval(s.points().to_vec(), vec![1.0; s.points().len()], s.interval())
                    {
                        let line: Vec<egui::Pos2> = (0..=128).map(|k| to(g.eval(k as f64 / 128.0))).collect();
                        painter.add(egui::Shape::line(line, egui::Stroke::new(1.0, egui::Color32::from_gray(110))));
                    }
                }
                let line: Vec<egui::Pos2> = (0..=128).map(|k| to(s.eval(k as f64 / 128.0))).collect();
                painter.add(egui::Shape::line(line, egui::Stroke::new(2.0, egui::Color32::WHITE)));
                if self.show_comb {
                    let t = teeth(s, plane, mode, self.comb_scale, 64);
                    for (base, tip) in &t {
                        painter.line_segment(
                            [to(*base), to(*tip)],
                            egui::Stroke::new(1.0, egui::Color32::from_rgb(90, 160, 255)),
                        );
                    }
                    let envelope: Vec<egui::Pos2> = t.iter().map(|(_, tip)| to(*tip)).collect();
                    painter.add(egui::Shape::line(
                        envelope,
                        egui::Stroke::new(1.0, egui::Color32::from_rgb(120, 190, 255)),
                    ));
                }
                for (k, p) in poly.iter().enumerate() {
                    let id = PointId { curve: ci, segment: si, index: k };
                    let hot = hover == Some(id) || self.drag == Some(id);
                    painter.circle_filled(
                        *p,
                        if hot { 6.0 } else { 4.0 },
                        if hot { egui::Color32::YELLOW } else { egui::Color32::LIGHT_BLUE },
                    );
                }
            }
        }
    }
}

fn main() -> eframe::Result {
    let path = std::env::args_os().nth(1).map(std::path::PathBuf::from);
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1100.0, 720.0]),
        ..Default::default()
    };
    eframe::run_native("ratbez", options, Box::new(move |_cc| Ok(Box::new(App::new(path)))))
}
