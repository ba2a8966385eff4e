//! The shell's dialogs: the platform's file dialogs where there is one ([`NativeDialogs`]: the operating
//! system's on the desktop, the browser's file picker on the web), the in-window path dialogs as their
//! fallback (and in headless tests; on the web they name a download), the unsaved-changes prompt and the
//! help window.

use std::path::PathBuf;

use super::EditorApp;
use crate::session::{Dialog, Pending, ShellAction};
use crate::widgets::shortcuts as keys;

#[cfg(not(target_arch = "wasm32"))]
#[path = "native.rs"]
mod platform;
#[cfg(target_arch = "wasm32")]
#[path = "browser.rs"]
mod platform;
pub use platform::NativeDialogs;

impl EditorApp {
    /// Ask with a file dialog: the native one where it is usable, else the in-window one. Any other
    /// dialog than save-as gives up what waited for a save-as (as closing that dialog does).
    pub fn ask(&mut self, d: Dialog) {
        if !matches!(d, Dialog::SaveAs { .. }) {
            self.after_save = None;
        }
        match self.native.as_mut().filter(|n| n.usable() && n.shows(&d)) {
            Some(n) => n.ask(&d),
            None => self.dialog = Some(d),
        }
    }
}

/// The dialog windows and the help overlay.
pub fn dialogs(app: &mut EditorApp, ui: &mut egui::Ui) {
    let ctx = ui.ctx().clone();
    if app.help {
        help_window(app, &ctx);
    }
    let Some(dialog) = app.dialog.clone() else { return };
    match dialog {
        Dialog::Open { path } => open_dialog_window(app, &ctx, path),
        Dialog::SaveAs { path } | Dialog::Export { path } | Dialog::Import { path } | Dialog::ExportCad { path } => {
            path_dialog_window(app, &ctx, path)
        }
        Dialog::Unsaved { then } => unsaved_modal(app, &ctx, then),
    }
}

/// The shortcuts and the joint markers' colours.
fn help_window(app: &mut EditorApp, ctx: &egui::Context) {
    let mut open = true;
    egui::Window::new("Help").open(&mut open).collapsible(false).show(ctx, |ui| {
        egui::Grid::new("keys").striped(true).show(ui, |ui| {
            for (k, what) in keys::KEYS {
                ui.strong(keys::text(ui.ctx(), k));
                ui.label(*what);
                ui.end_row();
            }
            for (k, what) in keys::POINTER {
                ui.strong(*k);
                ui.label(*what);
                ui.end_row();
            }
        });
        ui.label("Joint markers: green C2, teal G2, blue C1, yellow G1, orange G0, red broken.");
    });
    app.help = open;
}

/// The in-window Open dialog: a path, the documents near it and the recent ones.
fn open_dialog_window(app: &mut EditorApp, ctx: &egui::Context, mut path: String) {
    let mut act = None;
    egui::Window::new("Open").collapsible(false).show(ctx, |ui| {
        ui.add(egui::TextEdit::singleline(&mut path).desired_width(420.0).id_salt("open-path"));
        egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
            for f in crate::session::files::json_files_near(&path) {
                if ui.selectable_label(false, f.display().to_string()).clicked() {
                    act = Some(ShellAction::Open(f));
                }
            }
            for f in &app.session.recent.files {
                if ui.selectable_label(false, format!("recent: {}", f.display())).clicked() {
                    act = Some(ShellAction::Open(f.clone()));
                }
            }
        });
        ui.horizontal(|ui| {
            if ui.button("Open").clicked() {
                act = Some(ShellAction::Open(PathBuf::from(&path)));
            }
            if ui.button("Cancel").clicked() {
                act = Some(ShellAction::ShowDialog(None));
            }
        });
    });
    if let Some(Dialog::Open { path: p }) = app.dialog.as_mut() {
        *p = path;
    }
    if let Some(a) = act {
        app.push(a);
    }
}

/// The in-window dialog that asks for one path: Save as, Import, Export and Export view.
fn path_dialog_window(app: &mut EditorApp, ctx: &egui::Context, mut path: String) {
    let kind = app.dialog.clone();
    let (title, hint, button) = match kind {
        Some(Dialog::Export { .. }) => {
            ("Export view", "the extension chooses the format: .svg or .png (the view), .obj (the surfaces)", "Export")
        }
        Some(Dialog::Import { .. }) => ("Import", "a CAD file: .step/.stp, .igs/.iges, .dxf or .svg", "Import"),
        Some(Dialog::ExportCad { .. }) => {
            ("Export", "the extension chooses the format: .step, .igs, .dxf or .svg", "Export")
        }
        _ => ("Save as", "", "Save"),
    };
    let mut act = None;
    egui::Window::new(title).collapsible(false).show(ctx, |ui| {
        if !hint.is_empty() {
            ui.label(hint);
        }
        ui.add(egui::TextEdit::singleline(&mut path).desired_width(420.0).id_salt("save-path"));
        ui.horizontal(|ui| {
            if ui.button(button).clicked() {
                let p = PathBuf::from(&path);
                act = Some(match kind {
                    Some(Dialog::Export { .. }) => ShellAction::Export(p),
                    Some(Dialog::Import { .. }) => ShellAction::Import(p),
                    Some(Dialog::ExportCad { .. }) => ShellAction::ExportCad(p),
                    _ => ShellAction::SaveAs(p),
                });
            }
            if ui.button("Cancel").clicked() {
                act = Some(ShellAction::ShowDialog(None));
            }
        });
    });
    match app.dialog.as_mut() {
        Some(Dialog::SaveAs { path: p })
        | Some(Dialog::Export { path: p })
        | Some(Dialog::Import { path: p })
        | Some(Dialog::ExportCad { path: p }) => *p = path,
        _ => {}
    }
    if let Some(a) = act {
        app.push(a);
    }
}

/// Save, discard or cancel before `then` replaces a document with unsaved changes.
fn unsaved_modal(app: &mut EditorApp, ctx: &egui::Context, then: Pending) {
    let what = match then {
        Pending::Open(p) => format!("opening {}", p.display()),
        Pending::Import(p) => format!("importing {}", p.display()),
        Pending::New | Pending::Example(_) => "starting a new document".into(),
        Pending::Quit => "quitting".into(),
    };
    egui::Modal::new(egui::Id::unique("unsaved")).show(ctx, |ui| {
        ui.heading("Unsaved changes");
        ui.label(format!("The document has unsaved changes. Save them before {what}?"));
        ui.horizontal(|ui| {
            if ui.button("Save").clicked() {
                app.push(ShellAction::Resolve(Some(true)));
            }
            if ui.button("Discard").clicked() {
                app.push(ShellAction::Resolve(Some(false)));
            }
            if ui.button("Cancel").clicked() {
                app.push(ShellAction::Resolve(None));
            }
        });
    });
}
