//! A colour legend in the corner of a view: the range as a bar of 32 bands with its ends and the map's
//! name (the 3-D view's colour maps, the canvas' curvature colouring).

use egui::Pos2;

use super::Rgba;

/// Draw the legend of `range` in the top right corner of `rect`, colouring a value with `colour`.
pub fn legend(ui: &egui::Ui, rect: egui::Rect, range: [f64; 2], label: &str, colour: impl Fn(f64) -> Rgba) {
    let painter = ui.painter_at(rect);
    let bar = egui::Rect::from_min_size(rect.right_top() + egui::vec2(-46.0, 40.0), egui::vec2(16.0, 200.0));
    let mut mesh = egui::Mesh::default();
    for k in 0..32 {
        let t0 = k as f32 / 32.0;
        let t1 = (k + 1) as f32 / 32.0;
        let v = range[1] - (range[1] - range[0]) * (t0 as f64 + 0.5 / 32.0);
        let c = colour(v);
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
    text(bar.left_top() + egui::vec2(-4.0, 0.0), format!("{:.3e}", range[1]), egui::Align2::RIGHT_TOP);
    text(bar.left_bottom() + egui::vec2(-4.0, 0.0), format!("{:.3e}", range[0]), egui::Align2::RIGHT_BOTTOM);
    text(bar.center_top() + egui::vec2(0.0, -6.0), label.to_string(), egui::Align2::RIGHT_BOTTOM);
}
