//! The ratbez editor window (a first version of the curve editor): open a document (the file given on the
//! command line, or the thesis' degree-4 example), drag control points with the mouse — the segments a point
//! touches are re-faired live with the curve's criterion — toggle a curvature comb, undo/redo (Ctrl+Z /
//! Ctrl+Y; a drag is one step), zoom with the wheel, F to fit. The logic lives in the `editor` library
//! (model, fairing, view), which is tested headless.

use editor::fairing::{refair, touched_segments, FRAME_BUDGET};
use editor::model::{Command, EditorDocument, PointId};
use editor::view::View;
use eframe::egui;
use ratbez_core::curve::{Frame, ParamCurve};
use ratbez_core::document::{read_document, Document};
use ratbez_core::DVec3;

const DEFAULT_DOCUMENT: &str = include_str!("../../../assets/fig14-degree4.json");

/// View axes and the model box [lo, hi] in them.
type ViewBox = ((usize, usize), [f64; 2], [f64; 2]);

struct App {
    title: String,
    doc: Option<EditorDocument>,
    view: Option<View>,
    drag: Option<PointId>,
    show_comb: bool,
    comb_scale: f64,
    status: String,
}

impl App {
    fn new(path: Option<std::path::PathBuf>) -> Self {
        let (title, loaded) = match path {
            Some(p) => (p.display().to_string(), read_document(&p).map_err(|e| e.to_string())),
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
        App { title, doc, view: None, drag: None, show_comb: true, comb_scale: 0.5, status }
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
        ui.horizontal(|ui| {
            ui.heading(format!("ratbez — {}", self.title));
            ui.checkbox(&mut self.show_comb, "curvature comb");
            ui.add(egui::Slider::new(&mut self.comb_scale, 0.05..=5.0).logarithmic(true).text("scale"));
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
        });
        ui.label(&self.status);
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
        for ci in 0..doc.document().curves.len() {
            let Ok(c) = doc.document().composite(ci) else { continue };
            for (si, s) in c.segments().iter().enumerate() {
                let poly: Vec<egui::Pos2> = s.points().iter().map(|p| to(*p)).collect();
                painter.add(egui::Shape::line(poly.clone(), egui::Stroke::new(1.0, egui::Color32::GRAY)));
                let line: Vec<egui::Pos2> = (0..=128).map(|k| to(s.eval(k as f64 / 128.0))).collect();
                painter.add(egui::Shape::line(line, egui::Stroke::new(2.0, egui::Color32::WHITE)));
                if self.show_comb {
                    // X + scale·κ_s·(n × T): teeth towards the centre of curvature, flipping at inflections.
                    let mut tips = Vec::new();
                    for k in 0..=64 {
                        let t = k as f64 / 64.0;
                        let d = s.eval_d3_u(t);
                        let tip = d[0]
                            + Frame::in_plane_normal(&d, plane)
                                * (self.comb_scale * Frame::signed_curvature(&d, plane));
                        painter.line_segment(
                            [to(d[0]), to(tip)],
                            egui::Stroke::new(1.0, egui::Color32::from_rgb(90, 160, 255)),
                        );
                        tips.push(to(tip));
                    }
                    painter
                        .add(egui::Shape::line(tips, egui::Stroke::new(1.0, egui::Color32::from_rgb(120, 190, 255))));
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
