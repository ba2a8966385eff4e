//! The colour legend in the corner of the 3-D view: the map's range as a bar with its ends and name.

use egui::Pos2;

use super::view::{map_colour, to_rgba};
use super::SurfaceWorkspace;

/// The colour legend in the view's corner.
pub fn legend(ws: &SurfaceWorkspace, ui: &egui::Ui, rect: egui::Rect) {
    let Some(r) = ws.view.shown_range.filter(|_| ws.view.cache.all().next().is_some()) else { return };
    let painter = ui.painter_at(rect);
    let bar = egui::Rect::from_min_size(rect.right_top() + egui::vec2(-46.0, 40.0), egui::vec2(16.0, 200.0));
    let mut mesh = egui::Mesh::default();
    for k in 0..32 {
        let t0 = k as f32 / 32.0;
        let t1 = (k + 1) as f32 / 32.0;
        let v = r[1] - (r[1] - r[0]) * (t0 as f64 + 0.5 / 32.0);
        let c = to_rgba(map_colour(ws.view.map, v, r), 1.0);
        let band = egui::Rect::from_min_max(
            egui::pos2(bar.left(), bar.top() + t0 * bar.height()),
            egui::pos2(bar.right(), bar.top() + t1 * bar.height()),
        );
        mesh.add_colored_rect(band, egui::Color32::from_rgb(c[0], c[1], c[2]));
    }
    painter.add(egui::Shape::mesh(mesh));
    let text = |p: Pos2, s: String, a: egui::Align2| {
        painter.text(p, a, s, egui::FontId::proportional(12.0), egui::Color32::LIGHT_GRAY);
    };
    text(bar.left_top() + egui::vec2(-4.0, 0.0), format!("{:.3e}", r[1]), egui::Align2::RIGHT_TOP);
    text(bar.left_bottom() + egui::vec2(-4.0, 0.0), format!("{:.3e}", r[0]), egui::Align2::RIGHT_BOTTOM);
    text(bar.center_top() + egui::vec2(0.0, -6.0), ws.view.map.label().to_string(), egui::Align2::RIGHT_BOTTOM);
}
