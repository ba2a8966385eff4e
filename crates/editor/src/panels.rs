//! The panels around the canvas: the menu bar, the side panel (fairing criterion, weights with their fixed
//! toggles, read-outs, display settings), the status bar, the dialogs and the help overlay. They read the
//! state and push [`Action`]s; nothing here changes the document directly.

use std::path::PathBuf;

use ratbez_core::document::{At, Continuity, CriterionName, FairingSpec};

use crate::app::{Action, Dialog, EditorApp, Level, Pending};
use crate::model::{Command, PointId};
use crate::scene::OffsetKind;

/// The shortcuts, as the help overlay lists them.
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Ctrl+O", "open a document"),
    ("Ctrl+S", "save (atomically)"),
    ("Ctrl+Shift+S", "save as"),
    ("Ctrl+E", "export the view (SVG or PNG)"),
    ("Ctrl+Z / Ctrl+Y", "undo / redo (a whole drag is one step)"),
    ("Delete", "delete the selected inner control points"),
    ("F", "zoom to fit"),
    ("G", "snap to the grid on / off"),
    ("F1 or ?", "this help"),
    ("Esc", "close a dialog, clear the selection"),
    ("drag a point", "move it; the segments it touches are re-faired live"),
    ("shift-click / drag a box", "select points (shift adds)"),
    ("drag a green handle", "change a weight (fairing off): up makes it larger"),
    ("drag an orange marker", "move a or b of the two-parameter stiffness"),
    ("right-drag / wheel", "pan / zoom about the cursor"),
    ("right-click a point", "insert or delete points, elevate the degree, add or delete segments, open/close"),
];

/// Keyboard shortcuts (not while a text field has the keyboard).
pub fn shortcuts(app: &mut EditorApp, ui: &egui::Ui) {
    let typing = ui.ctx().egui_wants_keyboard_input();
    let (cmd, shift) = ui.input(|i| (i.modifiers.command, i.modifiers.shift));
    let key = |k: egui::Key| ui.input(|i| i.key_pressed(k));
    if cmd && key(egui::Key::Z) {
        app.push(Action::Undo);
    }
    if cmd && key(egui::Key::Y) {
        app.push(Action::Redo);
    }
    if cmd && key(egui::Key::S) {
        if shift {
            app.push(save_as_dialog(app));
        } else {
            app.push(Action::Save);
        }
    }
    if cmd && key(egui::Key::O) {
        app.push(open_dialog(app));
    }
    if cmd && key(egui::Key::E) {
        app.push(Action::ShowDialog(Some(Dialog::Export { path: default_export(app) })));
    }
    if typing {
        return;
    }
    if key(egui::Key::Delete) || key(egui::Key::Backspace) {
        app.push(Action::DeleteSelection);
    }
    if !cmd && key(egui::Key::F) {
        app.push(Action::Fit);
    }
    if !cmd && key(egui::Key::G) {
        app.snap = !app.snap;
    }
    if key(egui::Key::F1) || key(egui::Key::Questionmark) {
        app.help = !app.help;
    }
    if key(egui::Key::Escape) {
        if app.dialog.is_some() {
            app.push(Action::ShowDialog(None));
        } else {
            app.marks.selection.clear();
            app.help = false;
        }
    }
}

fn open_dialog(app: &EditorApp) -> Action {
    let dir = app.path.as_ref().and_then(|p| p.parent()).map_or(".".into(), |d| d.display().to_string());
    Action::ShowDialog(Some(Dialog::Open { path: format!("{dir}/") }))
}

fn save_as_dialog(app: &EditorApp) -> Action {
    let path = app.path.as_ref().map_or("untitled.json".into(), |p| p.display().to_string());
    Action::ShowDialog(Some(Dialog::SaveAs { path }))
}

fn default_export(app: &EditorApp) -> String {
    app.path.as_ref().map_or("ratbez-view.svg".into(), |p| p.with_extension("svg").display().to_string())
}

/// The menu bar.
pub fn top_bar(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::top("menu").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").clicked() {
                    app.push(Action::New);
                }
                if ui.button("Open… (Ctrl+O)").clicked() {
                    app.push(open_dialog(app));
                }
                ui.menu_button("Open recent", |ui| {
                    if app.recent.files.is_empty() {
                        ui.label("(none yet)");
                    }
                    for f in app.recent.files.clone() {
                        if ui.button(f.display().to_string()).clicked() {
                            app.push(Action::Open(f));
                        }
                    }
                });
                if ui.button("Save (Ctrl+S)").clicked() {
                    app.push(Action::Save);
                }
                if ui.button("Save as… (Ctrl+Shift+S)").clicked() {
                    app.push(save_as_dialog(app));
                }
                if ui.button("Export view… (Ctrl+E)").clicked() {
                    app.push(Action::ShowDialog(Some(Dialog::Export { path: default_export(app) })));
                }
                if ui.button("Quit").clicked() {
                    app.push(Action::Quit);
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui.add_enabled(app.doc.can_undo(), egui::Button::new("Undo (Ctrl+Z)")).clicked() {
                    app.push(Action::Undo);
                }
                if ui.add_enabled(app.doc.can_redo(), egui::Button::new("Redo (Ctrl+Y)")).clicked() {
                    app.push(Action::Redo);
                }
                if ui.button("Delete selected points (Del)").clicked() {
                    app.push(Action::DeleteSelection);
                }
                let c = app.active_curve;
                if ui.button("Append segment").clicked() {
                    app.push(Action::Edit(Command::AppendSegment { curve: c }));
                }
                let closed = app.doc.document().curves.get(c).is_some_and(|c| c.closed);
                if ui.button(if closed { "Open curve" } else { "Close curve" }).clicked() {
                    app.push(Action::Edit(Command::SetClosed { curve: c, closed: !closed }));
                }
            });
            ui.menu_button("View", |ui| {
                use crate::app::Mode;
                if ui.radio(app.mode == Mode::Curves, "Curves (2-D)").clicked() {
                    app.mode = Mode::Curves;
                }
                if ui.radio(app.mode == Mode::Surfaces, "Surfaces (3-D)").clicked() {
                    app.mode = Mode::Surfaces;
                }
                ui.separator();
                if ui.button("Zoom to fit (F)").clicked() {
                    app.push(Action::Fit);
                }
                ui.label("projection");
                for (label, axes) in [("auto", None), ("xy", Some((0, 1))), ("yz", Some((1, 2))), ("xz", Some((0, 2)))]
                {
                    if ui.radio(app.axes == axes, label).clicked() {
                        app.axes = axes;
                        app.push(Action::Fit);
                    }
                }
                ui.checkbox(&mut app.display.grid, "grid");
                ui.checkbox(&mut app.snap, "snap to grid (G)");
            });
            if ui.button("Help (F1)").clicked() {
                app.help = !app.help;
            }
            ui.separator();
            ui.label(app.title());
        });
    });
}

/// The status bar: the last message, coloured by level, and the fairing summary.
pub fn status_bar(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::bottom("status").show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            let colour = match app.status.level {
                Level::Info => ui.visuals().text_color(),
                Level::Warning => egui::Color32::from_rgb(255, 200, 60),
                Level::Error => egui::Color32::from_rgb(255, 90, 90),
            };
            if app.doc.dirty {
                ui.label("unsaved changes");
            }
            ui.colored_label(colour, &app.status.text);
        });
    });
}

/// The side panel.
pub fn side_panel(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::right("side").default_size(330.0).resizable(true).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            if app.mode == crate::app::Mode::Surfaces {
                crate::surface_panel::surface_panel(app, ui);
                return;
            }
            fairing_section(app, ui);
            ui.separator();
            weights_section(app, ui);
            ui.separator();
            readout_section(app, ui);
            ui.separator();
            display_section(app, ui);
        });
    });
}

const CRITERIA: [CriterionName; 4] = [
    CriterionName::Stiffness,
    CriterionName::Bending,
    CriterionName::StiffnessIntegral,
    CriterionName::BendingIntegral,
];

fn fairing_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Fairing");
    let doc = app.doc.document();
    if doc.curves.is_empty() {
        ui.label("the document has no curves");
        return;
    }
    let mut active = app.active_curve.min(doc.curves.len() - 1);
    egui::ComboBox::from_label("curve").width(220.0).selected_text(short(&doc.curves[active].name)).show_ui(ui, |ui| {
        for (i, c) in doc.curves.iter().enumerate() {
            ui.selectable_value(&mut active, i, short(&c.name));
        }
    });
    app.active_curve = active;
    let curve = active;
    let current = doc.curves[curve].fairing.clone();
    // Joints exist between segments, and at the seam of a closed curve.
    let joined = doc.curves[curve].segments.len() > 1 || doc.curves[curve].closed;
    let mut chosen: Option<Option<FairingSpec>> = None;
    let name = current.as_ref().map_or("off", |f| f.criterion.as_str());
    egui::ComboBox::from_label("criterion").selected_text(name).show_ui(ui, |ui| {
        if ui.selectable_label(current.is_none(), "off").clicked() {
            chosen = Some(None);
        }
        for c in CRITERIA {
            if ui.selectable_label(current.as_ref().is_some_and(|f| f.criterion == c), c.as_str()).clicked() {
                chosen = Some(Some(FairingSpec { fixed: None, ..FairingSpec::new(c) }));
            }
        }
    });
    if let Some(spec) = current.clone() {
        if matches!(spec.criterion, CriterionName::Stiffness | CriterionName::StiffnessIntegral) {
            let mut alpha = spec.alpha() / (spec.alpha() + spec.beta());
            let r = ui.add(egui::Slider::new(&mut alpha, 0.0..=1.0).text("α (β = 1 − α)"));
            if r.changed() {
                chosen = Some(Some(FairingSpec { alpha: Some(alpha), beta: Some(1.0 - alpha), ..spec.clone() }));
            }
        }
        if spec.criterion == CriterionName::Stiffness {
            let at = spec.at();
            let mut two = matches!(at, At::Params(..));
            if ui.checkbox(&mut two, "at two parameters a, b (else at the ends)").changed() {
                let at = if two { At::Params(0.25, 0.75) } else { At::Ends };
                chosen = Some(Some(FairingSpec { at: Some(at), ..spec.clone() }));
            }
            if let At::Params(mut a, mut b) = at {
                let ra = ui.add(egui::Slider::new(&mut a, 0.01..=0.98).text("a"));
                let rb = ui.add(egui::Slider::new(&mut b, 0.02..=0.99).text("b"));
                if (ra.changed() || rb.changed()) && a < b {
                    chosen = Some(Some(FairingSpec { at: Some(At::Params(a, b)), ..spec.clone() }));
                }
            }
        }
    }
    if let Some(spec) =
        current.clone().filter(|s| joined && s.criterion != CriterionName::Bending && s.at() == At::Ends)
    {
        let mut g2 = spec.continuity() == Continuity::G2;
        if ui.checkbox(&mut g2, "G2 joints (curvature continuous)").changed() {
            let continuity = if g2 { Some(Continuity::G2) } else { None };
            chosen = Some(Some(FairingSpec { continuity, ..spec }));
        }
    }
    if current.is_some() && ui.button("Fair all segments now").clicked() {
        chosen = Some(current.clone());
    }
    if current.is_none() && joined && ui.button("Make G2").clicked() {
        app.push(Action::MakeG2 { curve });
    }
    if let Some(spec) = chosen {
        app.push(Action::SetCriterion { curve, spec });
    }
}

fn weights_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    let curve = app.active_curve;
    let Some(c) = app.doc.document().curves.get(curve).cloned() else { return };
    ui.heading("Weights");
    let spec = c.fairing.clone();
    if let Some(spec) = spec.as_ref().filter(|s| s.criterion != CriterionName::Bending) {
        let n = c.segments.iter().map(|s| s.points.len()).min().unwrap_or(0);
        ui.horizontal_wrapped(|ui| {
            ui.label("fixed:");
            for k in 0..n {
                let mut on = spec.fixed().contains(&k);
                if ui.checkbox(&mut on, format!("ω{k}")).changed() {
                    let mut fixed: Vec<usize> = spec.fixed().iter().copied().filter(|&j| j != k).collect();
                    if on {
                        fixed.push(k);
                        fixed.sort_unstable();
                    }
                    let fixed = if fixed.is_empty() { None } else { Some(fixed) };
                    app.push(Action::SetCriterion { curve, spec: Some(FairingSpec { fixed, ..spec.clone() }) });
                }
            }
        });
    }
    let editable = spec.is_none();
    if editable {
        ui.label("fairing is off: edit the weights here or drag the green handles");
    }
    // Only the visible rows are laid out: a 200-segment curve costs what a screenful costs.
    let row = ui.spacing().interact_size.y + ui.spacing().item_spacing.y;
    egui::ScrollArea::vertical().id_salt("weights-rows").max_height(220.0).show_rows(
        ui,
        row,
        c.segments.len(),
        |ui, rows| {
            egui::Grid::new("weights").striped(true).show(ui, |ui| {
                for si in rows {
                    let s = &c.segments[si];
                    ui.label(format!("segment {si}"));
                    if editable {
                        ui.horizontal(|ui| {
                            for (k, w) in s.weights.iter().enumerate() {
                                let mut v = *w;
                                let r =
                                    ui.add(egui::DragValue::new(&mut v).speed(0.01).range(1e-6..=1e6).max_decimals(6));
                                if r.changed() && v != *w {
                                    let id = PointId { curve, segment: si, index: k };
                                    app.push(Action::Edit(Command::SetWeight { id, value: v }));
                                }
                            }
                        });
                    } else {
                        let text: Vec<String> = s.weights.iter().map(|w| format!("{w:.5}")).collect();
                        ui.add(egui::Label::new(text.join("  ")).wrap_mode(egui::TextWrapMode::Extend));
                    }
                    ui.end_row();
                }
            });
        },
    );
}

fn readout_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Read-outs");
    let curve = app.active_curve;
    match app.readout.get(app.doc.document(), curve) {
        Ok(Some(r)) => value_table(ui, "segment", &r.unit, &r.current),
        Ok(None) => {
            ui.label("no criterion on this curve");
        }
        Err(e) => {
            ui.colored_label(egui::Color32::from_rgb(255, 90, 90), e);
        }
    }
    let last = &app.last_refair;
    if !last.segments.is_empty() {
        let its: u64 = last.segments.iter().map(|r| r.report.iterations).sum();
        let bad = last.segments.iter().filter(|r| !r.ok()).count();
        ui.label(format!(
            "last re-fair: {} segment(s), {its} iterations, {:.1} µs{}",
            last.segments.len(),
            last.time.as_secs_f64() * 1e6,
            if bad > 0 { format!(", {bad} without a verified minimum") } else { String::new() }
        ));
    }
}

/// Criterion values per element (segment or patch) with unit weights and now, their totals first; only the
/// visible rows are laid out.
pub(crate) fn value_table(ui: &mut egui::Ui, label: &str, unit: &[f64], current: &[f64]) {
    egui::Grid::new((label, "head")).num_columns(3).min_col_width(90.0).show(ui, |ui| {
        ui.label(label);
        ui.label("unit weights");
        ui.label("now");
        ui.end_row();
        ui.label("total");
        ui.label(format!("{:.6}", unit.iter().sum::<f64>()));
        ui.label(format!("{:.6}", current.iter().sum::<f64>()));
        ui.end_row();
    });
    let row = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    egui::ScrollArea::vertical().id_salt((label, "rows")).max_height(220.0).show_rows(
        ui,
        row,
        unit.len(),
        |ui, rows| {
            egui::Grid::new((label, "values")).num_columns(3).min_col_width(90.0).striped(true).show(ui, |ui| {
                for k in rows {
                    ui.label(k.to_string());
                    ui.label(format!("{:.6}", unit[k]));
                    ui.label(format!("{:.6}", current[k]));
                    ui.end_row();
                }
            });
        },
    );
}

/// A name cut to 30 characters for a combo box.
pub(crate) fn short(n: &str) -> String {
    if n.chars().count() > 30 {
        format!("{}…", n.chars().take(29).collect::<String>())
    } else {
        n.to_string()
    }
}

fn display_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Display");
    let mut rescale = false;
    let d = &mut app.display;
    let mut on = d.offset.is_some();
    ui.checkbox(&mut on, "offset curve X + f·N");
    let mut kind = d.offset.unwrap_or(OffsetKind::Curvature);
    if on {
        egui::ComboBox::from_label("f").selected_text(kind.label()).show_ui(ui, |ui| {
            for k in OffsetKind::ALL {
                ui.selectable_value(&mut kind, k, k.label());
            }
        });
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut d.scale, 1e-6..=100.0).logarithmic(true).text("scale"));
            if ui.button("auto").clicked() {
                rescale = true;
            }
        });
        ui.add(egui::Slider::new(&mut d.samples, 4..=256).logarithmic(true).text("teeth per segment"));
    }
    let changed = d.offset != on.then_some(kind);
    d.offset = on.then_some(kind);
    if rescale || (changed && on) {
        app.auto_scale();
    }
    let d = &mut app.display;
    ui.checkbox(&mut d.ghost, "before (unit weights)");
    ui.checkbox(&mut d.polygon, "control polygon");
    ui.checkbox(&mut d.ticks, "parameter ticks");
    ui.checkbox(&mut d.joints, "joint markers (G0/G1/G2/C1/C2)");
    ui.checkbox(&mut d.segment_colours, "colour per segment");
    ui.checkbox(&mut d.grid, "grid");
    ui.checkbox(&mut app.snap, "snap to grid");
}

/// The dialog windows and the help overlay.
pub fn dialogs(app: &mut EditorApp, ui: &mut egui::Ui) {
    let ctx = ui.ctx().clone();
    if app.help {
        let mut open = true;
        egui::Window::new("Help").open(&mut open).collapsible(false).show(&ctx, |ui| {
            egui::Grid::new("keys").striped(true).show(ui, |ui| {
                for (k, what) in SHORTCUTS {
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
                    for f in crate::files::json_files_near(&path) {
                        if ui.selectable_label(false, f.display().to_string()).clicked() {
                            act = Some(Action::Open(f));
                        }
                    }
                    for f in &app.recent.files {
                        if ui.selectable_label(false, format!("recent: {}", f.display())).clicked() {
                            act = Some(Action::Open(f.clone()));
                        }
                    }
                });
                ui.horizontal(|ui| {
                    if ui.button("Open").clicked() {
                        act = Some(Action::Open(PathBuf::from(&path)));
                    }
                    if ui.button("Cancel").clicked() {
                        act = Some(Action::ShowDialog(None));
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
        Dialog::SaveAs { mut path } | Dialog::Export { mut path } => {
            let export = matches!(app.dialog, Some(Dialog::Export { .. }));
            let mut act = None;
            egui::Window::new(if export { "Export view" } else { "Save as" }).collapsible(false).show(&ctx, |ui| {
                if export {
                    ui.label("the extension chooses the format: .svg or .png (the view), .obj (the surfaces)");
                }
                ui.add(egui::TextEdit::singleline(&mut path).desired_width(420.0).id_salt("save-path"));
                ui.horizontal(|ui| {
                    if ui.button(if export { "Export" } else { "Save" }).clicked() {
                        let p = PathBuf::from(&path);
                        act = Some(if export { Action::Export(p) } else { Action::SaveAs(p) });
                    }
                    if ui.button("Cancel").clicked() {
                        act = Some(Action::ShowDialog(None));
                    }
                });
            });
            match app.dialog.as_mut() {
                Some(Dialog::SaveAs { path: p }) | Some(Dialog::Export { path: p }) => *p = path,
                _ => {}
            }
            if let Some(a) = act {
                app.push(a);
            }
        }
        Dialog::Unsaved { then } => {
            let what = match then {
                Pending::Open(p) => format!("opening {}", p.display()),
                Pending::New => "starting a new document".into(),
                Pending::Quit => "quitting".into(),
            };
            egui::Modal::new(egui::Id::unique("unsaved")).show(&ctx, |ui| {
                ui.heading("Unsaved changes");
                ui.label(format!("The document has unsaved changes. Save them before {what}?"));
                ui.horizontal(|ui| {
                    if ui.button("Save").clicked() {
                        app.push(Action::Resolve(Some(true)));
                    }
                    if ui.button("Discard").clicked() {
                        app.push(Action::Resolve(Some(false)));
                    }
                    if ui.button("Cancel").clicked() {
                        app.push(Action::Resolve(None));
                    }
                });
            });
        }
    }
}
