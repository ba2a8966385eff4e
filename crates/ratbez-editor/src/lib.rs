//! The ratbez editor, kept as a library so it can be tested headless. Layers, each using only those
//! above it in this list:
//! - [`session`]: the open document, its validated geometry, history, files, status — no egui;
//! - [`render`]: screen primitives, the palette, painting and SVG/PNG export;
//! - [`widgets`]: the criterion choice, value tables and shortcuts the panels share;
//! - [`workspace`]: what the shell needs of a workspace;
//! - [`curve`] and [`surface`]: the two workspaces (commands, re-fairing, read-outs, scene, view, panel);
//! - [`app`]: the shell (menus, dialogs, routing) that nothing else imports;
//! - `web` (wasm32 only): the page's entry point.

pub mod app;
pub mod curve;
pub mod render;
pub mod session;
pub mod surface;
pub mod widgets;
pub mod workspace;

#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::EditorApp;

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        // The 3-D view renders its surfaces with the window's wgpu device.
        self.surfaces.render_state = frame.wgpu_render_state().cloned();
        if self.native.is_none() {
            self.native = app::dialogs::NativeDialogs::available(ui.ctx());
        }
        // Files dropped on the window open (through the unsaved-changes prompt); in a browser a dropped
        // file is read first (asynchronously) and opens in a later frame.
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(p) =
            ui.input(|i| i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).find(|p| !p.as_os_str().is_empty()))
        {
            self.push(session::ShellAction::Open(p));
        }
        #[cfg(target_arch = "wasm32")]
        web::before_frame(self, ui);
        EditorApp::ui(self, ui);
        #[cfg(target_arch = "wasm32")]
        web::after_frame(self);
    }
}
