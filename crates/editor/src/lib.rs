//! The ratbez editor, kept as a library so it can be tested headless: the editable document with its
//! commands and undo history ([`model`], [`structure`]), live re-fairing of the segments an edit touched
//! ([`fairing`]), the thesis' offset drawings ([`overlay`]), the scene the canvas draws and exports
//! ([`scene`], [`export`]), the model ↔ screen transform ([`view`]), and the egui application
//! ([`app`] with its [`panels`] and [`canvas`]).

pub mod app;
pub mod camera;
pub mod canvas;
pub mod export;
pub mod fairing;
pub mod files;
pub mod gpu;
pub mod headless;
pub mod model;
pub mod overlay;
pub mod panels;
pub mod readout;
pub mod scene;
pub mod structure;
pub mod surface_edit;
pub mod surface_panel;
pub mod surface_view;
pub mod tessellate;
pub mod view;
pub mod viewport;

pub use app::EditorApp;

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        // The 3-D view renders its surfaces with the window's wgpu device.
        self.render_state = frame.wgpu_render_state().cloned();
        // Files dropped on the window open (through the unsaved-changes prompt).
        let dropped: Vec<std::path::PathBuf> = ui.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        if let Some(p) = dropped.into_iter().next() {
            self.push(app::Action::Open(p));
        }
        EditorApp::ui(self, ui);
    }
}
