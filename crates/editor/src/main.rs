//! The ratbez editor. For now a viewer: it opens a document (the file given on the command line, or the
//! thesis' degree-4 example) and draws each curve with its control polygon in the plane the curve spans.
//! The interactive editor (dragging, live fairing, combs) is built on this window.

use eframe::egui;
use ratbez_core::curve::ParamCurve;
use ratbez_core::document::{read_document, Document};
use ratbez_core::DVec3;

const DEFAULT_DOCUMENT: &str = include_str!("../../../assets/fig14-degree4.json");

struct Viewer {
    title: String,
    doc: Option<Document>,
    error: Option<String>,
}

impl Viewer {
    fn new(path: Option<std::path::PathBuf>) -> Self {
        match path {
            Some(p) => match read_document(&p) {
                Ok(doc) => Viewer { title: p.display().to_string(), doc: Some(doc), error: None },
                Err(e) => Viewer { title: p.display().to_string(), doc: None, error: Some(e.to_string()) },
            },
            None => match Document::from_json(DEFAULT_DOCUMENT) {
                Ok(doc) => Viewer { title: "fig14 (default document)".into(), doc: Some(doc), error: None },
                Err(e) => Viewer { title: "default document".into(), doc: None, error: Some(e.to_string()) },
            },
        }
    }

    /// Polylines in model space: (curve samples, control polygon) per segment.
    fn geometry(&self) -> Vec<(Vec<DVec3>, Vec<DVec3>)> {
        let mut out = Vec::new();
        let Some(doc) = &self.doc else { return out };
        for i in 0..doc.curves.len() {
            let Ok(c) = doc.composite(i) else { continue };
            for s in c.segments() {
                let samples = (0..=128).map(|k| s.eval(k as f64 / 128.0)).collect();
                out.push((samples, s.points().to_vec()));
            }
        }
        out
    }
}

/// The two model axes with the largest extent: the view plane of a planar curve.
fn view_axes(points: &[DVec3]) -> (usize, usize) {
    let (lo, hi) = points
        .iter()
        .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(l, h), p| (l.min(*p), h.max(*p)));
    let ext = hi - lo;
    let mut axes = [0usize, 1, 2];
    axes.sort_by(|a, b| ext[*b].total_cmp(&ext[*a]));
    let (a, b) = (axes[0].min(axes[1]), axes[0].max(axes[1]));
    (a, b)
}

impl eframe::App for Viewer {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        ui.heading(format!("ratbez — {}", self.title));
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::RED, e);
            return;
        }
        let geom = self.geometry();
        let all: Vec<DVec3> = geom.iter().flat_map(|(a, b)| a.iter().chain(b.iter()).copied()).collect();
        if all.is_empty() {
            ui.label("The document has no curves.");
            return;
        }
        let (ax, ay) = view_axes(&all);
        let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::hover());
        let rect = response.rect.shrink(24.0);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &all {
            lo = [lo[0].min(p[ax]), lo[1].min(p[ay])];
            hi = [hi[0].max(p[ax]), hi[1].max(p[ay])];
        }
        let scale =
            (rect.width() as f64 / (hi[0] - lo[0]).max(1e-9)).min(rect.height() as f64 / (hi[1] - lo[1]).max(1e-9));
        let to_screen = |p: &DVec3| {
            egui::pos2(rect.left() + ((p[ax] - lo[0]) * scale) as f32, rect.bottom() - ((p[ay] - lo[1]) * scale) as f32)
        };
        for (curve, polygon) in &geom {
            let poly: Vec<egui::Pos2> = polygon.iter().map(to_screen).collect();
            painter.add(egui::Shape::line(poly.clone(), egui::Stroke::new(1.0, egui::Color32::GRAY)));
            for p in poly {
                painter.circle_filled(p, 3.5, egui::Color32::LIGHT_BLUE);
            }
            let line: Vec<egui::Pos2> = curve.iter().map(to_screen).collect();
            painter.add(egui::Shape::line(line, egui::Stroke::new(2.0, egui::Color32::WHITE)));
        }
    }
}

fn main() -> eframe::Result {
    let path = std::env::args_os().nth(1).map(std::path::PathBuf::from);
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([960.0, 640.0]),
        ..Default::default()
    };
    eframe::run_native("ratbez", options, Box::new(move |_cc| Ok(Box::new(Viewer::new(path)))))
}
