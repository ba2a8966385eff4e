//! The shell's dialogs: the operating system's file dialogs where there is one (`rfd`: the XDG desktop
//! portal on Linux, the system panels on macOS and Windows), the in-window path dialogs as their
//! fallback (and in headless tests), the unsaved-changes prompt and the help window.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use super::{Action, EditorApp};
use crate::session::interchange::CAD_EXTENSIONS;
use crate::session::{Dialog, Pending, ShellAction};
use crate::widgets::shortcuts as keys;

/// A native dialog that answers (with nothing) faster than this was not shown: the platform has none
/// (no portal running), and the in-window dialog is used from then on.
const UNSHOWN: Duration = Duration::from_millis(250);

/// The operating system's file dialogs, run off the UI thread; their answer arrives as an action.
pub struct NativeDialogs {
    ctx: egui::Context,
    waiting: Option<(Receiver<Option<PathBuf>>, Dialog, Instant)>,
    /// The platform showed none: the in-window dialogs are used.
    broken: bool,
}

impl NativeDialogs {
    /// The native dialogs where the platform may have them (on Linux: a desktop session bus for the portal).
    pub fn available(ctx: &egui::Context) -> Option<Self> {
        let possible = !cfg!(target_os = "linux") || std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some();
        possible.then(|| NativeDialogs { ctx: ctx.clone(), waiting: None, broken: false })
    }

    /// Whether a native dialog can be asked for now.
    pub fn usable(&self) -> bool {
        !self.broken && self.waiting.is_none()
    }

    /// Show the native dialog for `d` (Open, SaveAs, Export).
    pub fn ask(&mut self, d: &Dialog) {
        let (tx, rx) = channel();
        let ctx = self.ctx.clone();
        let dialog = d.clone();
        std::thread::spawn(move || {
            let chosen = native(&dialog);
            let _ = tx.send(chosen);
            ctx.request_repaint();
        });
        self.waiting = Some((rx, d.clone(), Instant::now()));
    }

    /// The action the answered dialog asks for, if it answered: the file chosen; nothing when it was
    /// cancelled; the in-window dialog when the platform showed none.
    pub fn poll(&mut self) -> Option<Action> {
        let (rx, dialog, since) = self.waiting.as_ref()?;
        let answer = rx.try_recv().ok()?;
        let (dialog, quick) = (dialog.clone(), since.elapsed() < UNSHOWN);
        self.waiting = None;
        Some(match (answer, dialog) {
            (Some(p), Dialog::Open { .. }) => ShellAction::Open(p).into(),
            (Some(p), Dialog::SaveAs { .. }) => ShellAction::SaveAs(p).into(),
            (Some(p), Dialog::Export { .. }) => ShellAction::Export(p).into(),
            (Some(p), Dialog::Import { .. }) => ShellAction::Import(p).into(),
            (Some(p), Dialog::ExportCad { .. }) => ShellAction::ExportCad(p).into(),
            (None, d) if quick => {
                self.broken = true;
                ShellAction::ShowDialog(Some(d)).into()
            }
            _ => return None,
        })
    }
}

/// The file the native dialog for `d` returns (blocking).
fn native(d: &Dialog) -> Option<PathBuf> {
    let start = |path: &str| {
        let p = Path::new(path);
        let dir = if p.is_dir() { Some(p) } else { p.parent().filter(|d| !d.as_os_str().is_empty()) };
        let mut f = rfd::FileDialog::new();
        if let Some(dir) = dir {
            f = f.set_directory(dir);
        }
        if let Some(name) = p.file_name().filter(|_| !p.is_dir()) {
            f = f.set_file_name(name.to_string_lossy());
        }
        f
    };
    match d {
        Dialog::Open { path } => start(path).add_filter("ratbez document", &["json"]).pick_file(),
        Dialog::SaveAs { path } => start(path).add_filter("ratbez document", &["json"]).save_file(),
        Dialog::Export { path } => start(path)
            .add_filter("SVG drawing", &["svg"])
            .add_filter("PNG image", &["png"])
            .add_filter("OBJ mesh (surfaces)", &["obj"])
            .save_file(),
        Dialog::Import { path } => {
            start(path).add_filter("CAD file (STEP, IGES, DXF, SVG)", CAD_EXTENSIONS).pick_file()
        }
        Dialog::ExportCad { path } => start(path)
            .add_filter("STEP", &["step", "stp"])
            .add_filter("IGES", &["igs", "iges"])
            .add_filter("DXF", &["dxf"])
            .add_filter("SVG paths", &["svg"])
            .save_file(),
        Dialog::Unsaved { .. } => None,
    }
}

impl EditorApp {
    /// Ask with a file dialog: the native one where it is usable, else the in-window one. Any other
    /// dialog than save-as gives up what waited for a save-as (as closing that dialog does).
    pub fn ask(&mut self, d: Dialog) {
        if !matches!(d, Dialog::SaveAs { .. }) {
            self.after_save = None;
        }
        match self.native.as_mut().filter(|n| n.usable()) {
            Some(n) => n.ask(&d),
            None => self.dialog = Some(d),
        }
    }
}

/// The dialog windows and the help overlay.
pub fn dialogs(app: &mut EditorApp, ui: &mut egui::Ui) {
    let ctx = ui.ctx().clone();
    if app.help {
        let mut open = true;
        egui::Window::new("Help").open(&mut open).collapsible(false).show(&ctx, |ui| {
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
    let Some(dialog) = app.dialog.clone() else { return };
    match dialog {
        Dialog::Open { mut path } => {
            let mut act = None;
            egui::Window::new("Open").collapsible(false).show(&ctx, |ui| {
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
        Dialog::SaveAs { mut path }
        | Dialog::Export { mut path }
        | Dialog::Import { mut path }
        | Dialog::ExportCad { mut path } => {
            let kind = app.dialog.clone();
            let (title, hint, button) = match kind {
                Some(Dialog::Export { .. }) => (
                    "Export view",
                    "the extension chooses the format: .svg or .png (the view), .obj (the surfaces)",
                    "Export",
                ),
                Some(Dialog::Import { .. }) => ("Import", "a CAD file: .step/.stp, .igs/.iges, .dxf or .svg", "Import"),
                Some(Dialog::ExportCad { .. }) => {
                    ("Export", "the extension chooses the format: .step, .igs, .dxf or .svg", "Export")
                }
                _ => ("Save as", "", "Save"),
            };
            let mut act = None;
            egui::Window::new(title).collapsible(false).show(&ctx, |ui| {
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
        Dialog::Unsaved { then } => {
            let what = match then {
                Pending::Open(p) => format!("opening {}", p.display()),
                Pending::Import(p) => format!("importing {}", p.display()),
                Pending::New | Pending::Example(_) => "starting a new document".into(),
                Pending::Quit => "quitting".into(),
            };
            egui::Modal::new(egui::Id::unique("unsaved")).show(&ctx, |ui| {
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn waiting(answer: Option<PathBuf>, asked: Duration) -> NativeDialogs {
        let (tx, rx) = channel();
        tx.send(answer).unwrap();
        let since = Instant::now().checked_sub(asked).unwrap_or_else(Instant::now);
        let d = Dialog::Open { path: "./".into() };
        NativeDialogs { ctx: egui::Context::default(), waiting: Some((rx, d, since)), broken: false }
    }

    #[test]
    fn a_chosen_file_is_opened() {
        let mut n = waiting(Some(PathBuf::from("a.json")), Duration::from_secs(3));
        assert_eq!(n.poll(), Some(ShellAction::Open(PathBuf::from("a.json")).into()));
        assert!(n.usable());
    }

    #[test]
    fn a_late_nothing_is_a_cancel() {
        let mut n = waiting(None, Duration::from_secs(3));
        assert_eq!(n.poll(), None);
        assert!(n.usable());
    }

    #[test]
    fn an_instant_nothing_means_no_native_dialog_and_falls_back_to_the_window() {
        let mut n = waiting(None, Duration::ZERO);
        assert_eq!(n.poll(), Some(ShellAction::ShowDialog(Some(Dialog::Open { path: "./".into() })).into()));
        assert!(!n.usable(), "the in-window dialog from now on");
    }
}
