//! The keyboard shortcuts, once: the handlers test these, the menus print them, the help lists them.

use egui::{Key, KeyboardShortcut, Modifiers};

/// Open a document.
pub const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
/// Save (atomically).
pub const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
/// Save as.
pub const SAVE_AS: KeyboardShortcut = KeyboardShortcut::new(Modifiers { shift: true, ..Modifiers::COMMAND }, Key::S);
/// Export the view.
pub const EXPORT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::E);
/// Undo.
pub const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
/// Redo.
pub const REDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
/// Delete the selected points.
pub const DELETE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Delete);
/// Delete the selected points (the Mac key).
pub const DELETE_BACK: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Backspace);
/// Zoom to fit.
pub const FIT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F);
/// Snap to the grid on / off.
pub const SNAP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::G);
/// The help window.
pub const HELP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F1);
/// The help window (the "?" key).
pub const HELP_KEY: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Questionmark);
/// The pen tool.
pub const PEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::P);
/// The select tool.
pub const SELECT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::V);
/// Finish the curve being drawn.
pub const FINISH: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Enter);
/// Duplicate the selected curve.
pub const DUPLICATE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::D);
/// Close a dialog, clear the selection.
pub const ESCAPE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Escape);

/// The shortcuts with a key, as the help lists them.
pub const KEYS: &[(&[KeyboardShortcut], &str)] = &[
    (&[OPEN], "open a document"),
    (&[SAVE], "save (atomically)"),
    (&[SAVE_AS], "save as"),
    (&[EXPORT], "export the view (SVG or PNG; OBJ for surfaces)"),
    (&[UNDO, REDO], "undo / redo (a whole drag is one step)"),
    (&[DELETE], "delete the selected inner control points, or the selected curve"),
    (&[PEN], "pen: click to place points; a segment completes after n + 1"),
    (&[FINISH], "pen: finish the curve (or double-click)"),
    (&[DELETE_BACK], "pen: remove the last placed point"),
    (&[SELECT], "select: points, or a whole curve by clicking it"),
    (&[DUPLICATE], "duplicate the selected curve"),
    (&[FIT], "zoom to fit"),
    (&[SNAP], "snap to the grid on / off"),
    (&[HELP, HELP_KEY], "this help"),
    (&[ESCAPE], "close a dialog, clear the selection"),
];

/// What the pointer does, as the help lists it.
pub const POINTER: &[(&str, &str)] = &[
    ("drag a point", "move it; the segments it touches are re-faired live"),
    ("drag a selected curve", "move the whole curve"),
    ("pen: click the first point", "close the curve"),
    ("pen: Shift while placing", "keep a joint on the previous tangent (G1) with free joints"),
    ("shift-click / drag a box", "select points (shift adds)"),
    ("drag a green handle", "change a weight (fairing off): up makes it larger"),
    ("drag an orange marker", "move a or b of the two-parameter stiffness"),
    ("right-drag / wheel", "pan / zoom about the cursor"),
    ("right-click a point", "insert or delete points, elevate the degree, add or delete segments, open/close"),
];

/// Whether `s` was pressed this frame. Modifier-less shortcuts are ignored while a text field has the
/// keyboard; a shortcut with Shift is tested before the same one without (egui matches Ctrl+S on Ctrl+Shift+S).
pub fn pressed(ui: &egui::Ui, s: KeyboardShortcut) -> bool {
    if s.modifiers.is_none() && ui.ctx().egui_wants_keyboard_input() {
        return false;
    }
    ui.input_mut(|i| i.consume_shortcut(&s))
}

/// A shortcut as the menus and the help print it (Ctrl+S, ⌘S on a Mac).
pub fn text(ctx: &egui::Context, s: &[KeyboardShortcut]) -> String {
    s.iter().map(|k| ctx.format_shortcut(k)).collect::<Vec<_>>().join(" / ")
}
