//! Frames of the whole editor without a window or GPU (benchmarks): one egui pass of the app and the
//! tessellation of what it painted, as the window would run them.

use crate::EditorApp;

pub struct Headless {
    ctx: egui::Context,
    size: egui::Vec2,
}

impl Headless {
    /// A screen of `width` × `height` points.
    pub fn new(width: f32, height: f32) -> Self {
        Headless { ctx: egui::Context::default(), size: egui::vec2(width, height) }
    }

    /// One frame; returns the number of clipped primitives egui produced.
    pub fn frame(&self, app: &mut EditorApp) -> usize {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, self.size)),
            ..Default::default()
        };
        let mut out = self.ctx.run_ui(input, |ui| app.ui(ui));
        // No GPU takes the font atlas: dropped on purpose.
        out.textures_delta.clear();
        self.ctx.tessellate(out.shapes, out.pixels_per_point).len()
    }

    pub fn context(&self) -> &egui::Context {
        &self.ctx
    }
}
