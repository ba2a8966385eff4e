//! Widgets shared by the curve and surface panels: the criterion choice, the stiffness ratio, the value
//! tables; and the keyboard shortcuts, defined once for the handlers, the menus and the help window.

pub mod shortcuts;

/// The criterion combo box: `off` (no criterion of the document's own) first, then `options`; returns
/// the choice when one is clicked (`Some(None)` for `off`).
pub fn criterion_choice<'a, C: Copy + PartialEq>(
    ui: &mut egui::Ui,
    current: Option<C>,
    off: &'a str,
    options: &[C],
    name: impl Fn(C) -> &'a str,
) -> Option<Option<C>> {
    let mut chosen = None;
    let shown = current.map_or(off, &name);
    egui::ComboBox::from_label("criterion").selected_text(shown).show_ui(ui, |ui| {
        if ui.selectable_label(current.is_none(), off).clicked() {
            chosen = Some(None);
        }
        for &c in options {
            if ui.selectable_label(current == Some(c), name(c)).clicked() {
                chosen = Some(Some(c));
            }
        }
    });
    chosen
}

/// The stiffness weights as one ratio α/(α + β) with β = 1 − α; the new (α, β) when it moved.
pub fn stiffness_ratio(ui: &mut egui::Ui, alpha: f64, beta: f64) -> Option<(f64, f64)> {
    let mut a = alpha / (alpha + beta);
    ui.add(egui::Slider::new(&mut a, 0.0..=1.0).text("α (β = 1 − α)")).changed().then_some((a, 1.0 - a))
}

/// An element chooser (curve, surface) by name; returns the index chosen.
pub fn element_choice(ui: &mut egui::Ui, label: &str, names: &[&str], active: usize) -> usize {
    let mut chosen = active.min(names.len().saturating_sub(1));
    egui::ComboBox::from_label(label)
        .width(220.0)
        .selected_text(short(names.get(chosen).copied().unwrap_or("")))
        .show_ui(ui, |ui| {
            for (i, n) in names.iter().enumerate() {
                ui.selectable_value(&mut chosen, i, short(n));
            }
        });
    chosen
}

/// What the object row asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum ObjectRequest {
    /// The name typed, when it lost focus changed.
    Rename(String),
    /// The Duplicate button.
    Duplicate,
    /// The Delete button.
    Delete,
}

/// A curve's or surface's row: its name (typed into `buffer`, which follows `current` while the field is
/// not focused), Duplicate and Delete.
pub fn object_row(ui: &mut egui::Ui, salt: &str, buffer: &mut String, current: &str) -> Option<ObjectRequest> {
    let mut asked = None;
    ui.horizontal(|ui| {
        let id = egui::Id::unique(salt);
        if !ui.memory(|m| m.has_focus(id)) {
            *buffer = current.to_string();
        }
        let label = ui.label("name");
        let field = egui::TextEdit::singleline(buffer).desired_width(140.0).id(id);
        if ui.add(field).labelled_by(label.id).lost_focus() && buffer != current {
            asked = Some(ObjectRequest::Rename(buffer.clone()));
        }
        if ui.button("Duplicate").clicked() {
            asked = Some(ObjectRequest::Duplicate);
        }
        if ui.button("Delete").clicked() {
            asked = Some(ObjectRequest::Delete);
        }
    });
    asked
}

/// A curve's or surface's CAD layer, typed into `buffer` (which follows `current` while the field is not
/// focused): the new layer when the field lost focus changed, `None` inside for an emptied field.
pub fn layer_row(ui: &mut egui::Ui, salt: &str, buffer: &mut String, current: Option<&str>) -> Option<Option<String>> {
    let mut asked = None;
    ui.horizontal(|ui| {
        let id = egui::Id::unique(salt);
        let now = current.unwrap_or("");
        if !ui.memory(|m| m.has_focus(id)) {
            *buffer = now.to_string();
        }
        let label = ui.label("layer");
        let field = egui::TextEdit::singleline(buffer).desired_width(140.0).id(id).hint_text("none");
        if ui.add(field).labelled_by(label.id).lost_focus() && buffer != now {
            let typed = buffer.trim();
            asked = Some((!typed.is_empty()).then(|| typed.to_string()));
        }
    });
    asked
}

/// A message in the palette's error colour.
pub fn error_label(ui: &mut egui::Ui, text: impl Into<egui::RichText>) {
    ui.colored_label(crate::render::palette::egui_colour(crate::render::palette::ERROR_TEXT), text);
}

/// A message in the palette's warning colour.
pub fn warning_label(ui: &mut egui::Ui, text: impl Into<egui::RichText>) {
    ui.colored_label(crate::render::palette::egui_colour(crate::render::palette::WARNING_TEXT), text);
}

/// Criterion values per element (segment or patch) with unit weights and now, their totals first; only the
/// visible rows are laid out.
pub fn value_table(ui: &mut egui::Ui, label: &str, unit: &[f64], current: &[f64]) {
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
pub fn short(n: &str) -> String {
    if n.chars().count() > 30 {
        format!("{}…", n.chars().take(29).collect::<String>())
    } else {
        n.to_string()
    }
}
