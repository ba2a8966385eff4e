//! The menu bar, the status bar and the shell's shortcuts. They read the state and push actions; the
//! view menu's settings (mode, projection, grid, snap) belong to the shell and the curve workspace.

use super::{EditorApp, Mode};
use crate::curve::{Command, CurveAction, ViewChange};
use crate::render::palette::{egui_colour, ERROR_TEXT, WARNING_TEXT};
use crate::session::{Dialog, Level, ShellAction};
use crate::widgets::shortcuts::{self as keys, pressed};
use crate::workspace::Workspace;

/// The shell's shortcuts, then the active workspace's.
pub fn shortcuts(app: &mut EditorApp, ui: &egui::Ui) {
    // Save as before save: egui matches Ctrl+S on Ctrl+Shift+S too.
    if pressed(ui, keys::SAVE_AS) {
        app.ask(save_as_dialog(app));
    } else if pressed(ui, keys::SAVE) {
        app.push(ShellAction::Save);
    }
    if pressed(ui, keys::UNDO) {
        app.push(ShellAction::Undo);
    }
    if pressed(ui, keys::REDO) {
        app.push(ShellAction::Redo);
    }
    if pressed(ui, keys::OPEN) {
        app.ask(open_dialog(app));
    }
    if pressed(ui, keys::EXPORT) {
        app.ask(Dialog::Export { path: default_export(app) });
    }
    if pressed(ui, keys::FIT) {
        app.push(ShellAction::Fit);
    }
    if pressed(ui, keys::HELP) || pressed(ui, keys::HELP_KEY) {
        app.help = !app.help;
    }
    if pressed(ui, keys::ESCAPE) {
        if app.dialog.is_some() {
            app.push(ShellAction::ShowDialog(None));
        } else {
            app.curves.escape();
            app.surfaces.escape();
            app.help = false;
        }
    }
    app.workspace_shortcuts(ui);
}

fn open_dialog(app: &EditorApp) -> Dialog {
    let dir = app.session.path.as_ref().and_then(|p| p.parent()).map_or(".".into(), |d| d.display().to_string());
    Dialog::Open { path: format!("{dir}/") }
}

fn save_as_dialog(app: &EditorApp) -> Dialog {
    Dialog::SaveAs { path: app.session.path.as_ref().map_or("untitled.json".into(), |p| p.display().to_string()) }
}

fn default_export(app: &EditorApp) -> String {
    app.session.path.as_ref().map_or("ratbez-view.svg".into(), |p| p.with_extension("svg").display().to_string())
}

/// A menu button showing its shortcut.
fn item(ui: &mut egui::Ui, label: &str, key: &[egui::KeyboardShortcut]) -> egui::Response {
    ui.add(egui::Button::new(label).shortcut_text(keys::text(ui.ctx(), key)))
}

/// The menu bar.
pub fn top_bar(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::top("menu").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| file_menu(app, ui));
            ui.menu_button("Edit", |ui| edit_menu(app, ui));
            ui.menu_button("View", |ui| view_menu(app, ui));
            if item(ui, "Help", &[keys::HELP]).clicked() {
                app.help = !app.help;
            }
            ui.separator();
            ui.label(app.session.title());
        });
    });
}

/// File: new, open, save, import and export, quit.
fn file_menu(app: &mut EditorApp, ui: &mut egui::Ui) {
    if ui.button("New").clicked() {
        app.push(ShellAction::New);
    }
    ui.menu_button("New from example", |ui| {
        for (k, (what, _)) in crate::session::examples::EXAMPLES.iter().enumerate() {
            if ui.button(*what).clicked() {
                app.push(ShellAction::NewFromExample(k));
            }
        }
    });
    if item(ui, "Open…", &[keys::OPEN]).clicked() {
        app.ask(open_dialog(app));
    }
    ui.menu_button("Open recent", |ui| {
        if app.session.recent.files.is_empty() {
            ui.label("(none yet)");
        }
        for f in app.session.recent.files.clone() {
            if ui.button(f.display().to_string()).clicked() {
                app.push(ShellAction::Open(f));
            }
        }
    });
    if item(ui, "Save", &[keys::SAVE]).clicked() {
        app.push(ShellAction::Save);
    }
    if item(ui, "Save as…", &[keys::SAVE_AS]).clicked() {
        app.ask(save_as_dialog(app));
    }
    if ui.button("Import… (STEP, IGES, DXF, SVG)").clicked() {
        let dir = app.session.path.as_ref().and_then(|p| p.parent()).map_or(".".into(), |d| d.display().to_string());
        app.ask(Dialog::Import { path: format!("{dir}/") });
    }
    if ui.button("Export… (STEP, IGES, DXF, SVG)").clicked() {
        let path =
            app.session.path.as_ref().map_or("ratbez.step".into(), |p| p.with_extension("step").display().to_string());
        app.ask(Dialog::ExportCad { path });
    }
    if item(ui, "Export view…", &[keys::EXPORT]).clicked() {
        app.ask(Dialog::Export { path: default_export(app) });
    }
    // A page is closed by the browser (its tab asks nothing of the app).
    if cfg!(not(target_arch = "wasm32")) && ui.button("Quit").clicked() {
        app.push(ShellAction::Quit);
    }
}

/// Edit: undo and redo, and the structure of the active curve.
fn edit_menu(app: &mut EditorApp, ui: &mut egui::Ui) {
    let history = [
        ("Undo", keys::UNDO, app.session.doc.can_undo(), ShellAction::Undo),
        ("Redo", keys::REDO, app.session.doc.can_redo(), ShellAction::Redo),
    ];
    for (label, key, enabled, action) in history {
        let button = egui::Button::new(label).shortcut_text(keys::text(ui.ctx(), &[key]));
        if ui.add_enabled(enabled, button).clicked() {
            app.push(action);
        }
    }
    if ui.button("Fair every curve and surface").clicked() {
        app.push(ShellAction::FairAll);
    }
    if item(ui, "Delete selected points", &[keys::DELETE]).clicked() {
        app.push(CurveAction::DeleteSelection);
    }
    let c = app.curves.active_curve;
    if ui.button("Append segment").clicked() {
        app.push(CurveAction::Edit(Command::AppendSegment { curve: c }));
    }
    let closed = app.session.doc.document().curves.get(c).is_some_and(|c| c.closed);
    if ui.button(if closed { "Open curve" } else { "Close curve" }).clicked() {
        app.push(CurveAction::Edit(Command::SetClosed { curve: c, closed: !closed }));
    }
}

/// View: the workspace, fitting, the projection, grid and snap.
fn view_menu(app: &mut EditorApp, ui: &mut egui::Ui) {
    if ui.radio(app.mode == Mode::Curves, "Curves (2-D)").clicked() {
        app.mode = Mode::Curves;
    }
    if ui.radio(app.mode == Mode::Surfaces, "Surfaces (3-D)").clicked() {
        app.mode = Mode::Surfaces;
    }
    ui.separator();
    if item(ui, "Zoom to fit", &[keys::FIT]).clicked() {
        app.push(ShellAction::Fit);
    }
    ui.label("projection");
    for (label, axes) in [("auto", None), ("xy", Some((0, 1))), ("yz", Some((1, 2))), ("xz", Some((0, 2)))] {
        if ui.radio(app.curves.axes == axes, label).clicked() {
            app.push(CurveAction::View(ViewChange::Projection(axes)));
        }
    }
    let mut grid = app.curves.display.grid;
    if ui.checkbox(&mut grid, "grid").changed() {
        app.push(CurveAction::View(ViewChange::Grid(grid)));
    }
    let mut snap = app.curves.snap;
    if ui.checkbox(&mut snap, format!("snap to grid ({})", keys::text(ui.ctx(), &[keys::SNAP]))).changed() {
        app.push(CurveAction::View(ViewChange::Snap(snap)));
    }
}

/// The status bar: the last message, coloured by level.
pub fn status_bar(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::bottom("status").show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            let colour = match app.session.status.level {
                Level::Info => ui.visuals().text_color(),
                Level::Warning => egui_colour(WARNING_TEXT),
                Level::Error => egui_colour(ERROR_TEXT),
            };
            if app.session.doc.dirty {
                ui.label("unsaved changes");
            }
            ui.colored_label(colour, &app.session.status.text);
        });
    });
}
