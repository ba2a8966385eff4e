//! What the shell needs of a workspace (the curve canvas, the 3-D surface view) to route to it without
//! knowing which it is: its side panel, its central view, its actions, and the few shell requests that
//! concern the view (fit, export, a new document).

use std::path::Path;

use crate::session::{Session, ShellAction};

/// What a frame of a workspace asks for: its own actions and requests to the shell, applied after the
/// frame in the order they were made.
#[derive(Debug)]
pub struct Out<A> {
    /// Requests, in order.
    pub items: Vec<Emitted<A>>,
}

/// One request of a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Emitted<A> {
    /// For the workspace itself.
    Own(A),
    /// For the shell (undo, files, dialogs).
    Shell(ShellAction),
}

impl<A> Default for Out<A> {
    fn default() -> Self {
        Out { items: Vec::new() }
    }
}

impl<A> Out<A> {
    /// Ask the workspace for `a`.
    pub fn push(&mut self, a: A) {
        self.items.push(Emitted::Own(a));
    }

    /// Ask the shell for `a`.
    pub fn shell(&mut self, a: ShellAction) {
        self.items.push(Emitted::Shell(a));
    }
}

/// A workspace: owns its interaction state, reads the session while drawing, changes it only in
/// [`Workspace::apply`].
pub trait Workspace {
    /// The workspace's own actions.
    type Action;

    /// Shortcuts of this workspace (not while a text field has the keyboard).
    fn shortcuts(&mut self, session: &Session, ui: &egui::Ui, out: &mut Out<Self::Action>);
    /// The side panel's contents.
    fn side_panel(&mut self, session: &Session, ui: &mut egui::Ui, out: &mut Out<Self::Action>);
    /// The central view.
    fn central(&mut self, session: &Session, ui: &mut egui::Ui, out: &mut Out<Self::Action>);
    /// Apply one of its actions to the session.
    fn apply(&mut self, session: &mut Session, action: Self::Action);
    /// After undo or redo: drop what no longer exists (selections, hover).
    fn after_history(&mut self, session: &Session);
    /// Zoom to fit on the next frame.
    fn fit(&mut self);
    /// A new document: forget the view and interaction state.
    fn reset(&mut self, session: &Session);
    /// Write the view (or its geometry) to `path`; the extension chooses the format.
    fn export(&mut self, session: &Session, path: &Path) -> Result<(), String>;
    /// Escape: clear the selection.
    fn escape(&mut self);
}
