//! What the shell is asked for by menus, shortcuts and dialogs: files, history, dialogs. The workspaces'
//! own actions are `crate::curve::CurveAction` and `crate::surface::SurfaceAction`.

use std::path::PathBuf;

/// What waits behind the unsaved-changes prompt.
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    /// Open a file.
    Open(PathBuf),
    /// Import a CAD file as a new document.
    Import(PathBuf),
    /// A new, empty document.
    New,
    /// A new document from example `k` of `examples::EXAMPLES`.
    Example(usize),
    /// Close the window.
    Quit,
}

/// A dialog window of the shell (the in-window fallback of the native file dialogs, and the prompt).
#[derive(Debug, Clone, PartialEq)]
pub enum Dialog {
    /// Type a file to open.
    Open { path: String },
    /// Type where to save.
    SaveAs { path: String },
    /// Type where to export the view.
    Export { path: String },
    /// Type a CAD file to import (STEP, IGES, DXF, SVG).
    Import { path: String },
    /// Type where to export the document as a CAD file.
    ExportCad { path: String },
    /// Unsaved changes: save, discard or cancel what waits.
    Unsaved { then: Pending },
}

/// A request to the shell.
#[derive(Debug, Clone, PartialEq)]
pub enum ShellAction {
    /// Undo one step.
    Undo,
    /// Redo one step.
    Redo,
    /// Zoom the active view to fit.
    Fit,
    /// Fair every curve and surface of the document by its own settings (one undo step).
    FairAll,
    /// Open a file (asks first when there are unsaved changes).
    Open(PathBuf),
    /// A new, empty document (asks first when there are unsaved changes).
    New,
    /// A new document from an example (asks first when there are unsaved changes).
    NewFromExample(usize),
    /// Save to the document's file (asks where when it has none).
    Save,
    /// Save to a file.
    SaveAs(PathBuf),
    /// Export the active view (SVG or PNG; OBJ for the surfaces).
    Export(PathBuf),
    /// Import a CAD file as a new document (asks first when there are unsaved changes).
    Import(PathBuf),
    /// Export the document as a CAD file (STEP, IGES, DXF, SVG).
    ExportCad(PathBuf),
    /// Close the window (asks first when there are unsaved changes).
    Quit,
    /// The prompt's answer: save (true) or discard (false) and go on, or cancel (`None`).
    Resolve(Option<bool>),
    /// Show a dialog, or close it.
    ShowDialog(Option<Dialog>),
}
