//! The shell: menus, shortcuts, dialogs and the status bar around the active workspace (the curve
//! canvas or the 3-D surface view), and the routing of every action emitted in a frame to the session,
//! the shell or the workspace it belongs to, after the frame.

pub mod dialogs;
pub mod headless;
pub mod menus;
pub mod probe;
pub mod workloads;

use std::path::PathBuf;

use crate::curve::{CurveAction, CurveWorkspace};
use crate::session::{Dialog, Pending, Recent, Session, ShellAction, Status};
use crate::surface::{SurfaceAction, SurfaceWorkspace};
use crate::workspace::{Emitted, Out, Workspace};

pub use crate::session::{Level, DEFAULT_DOCUMENT};

/// Which workspace the central area shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The 2-D curve canvas.
    Curves,
    /// The 3-D surface view.
    Surfaces,
}

/// Anything the UI can ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// For the shell.
    Shell(ShellAction),
    /// For the curve workspace.
    Curve(CurveAction),
    /// For the surface workspace.
    Surface(SurfaceAction),
}

impl From<ShellAction> for Action {
    fn from(a: ShellAction) -> Self {
        Action::Shell(a)
    }
}

impl From<CurveAction> for Action {
    fn from(a: CurveAction) -> Self {
        Action::Curve(a)
    }
}

impl From<SurfaceAction> for Action {
    fn from(a: SurfaceAction) -> Self {
        Action::Surface(a)
    }
}

/// The editor.
pub struct EditorApp {
    /// The document, its file and history.
    pub session: Session,
    /// The curve workspace.
    pub curves: CurveWorkspace,
    /// The surface workspace.
    pub surfaces: SurfaceWorkspace,
    /// The workspace shown.
    pub mode: Mode,
    /// The in-window dialog (the fallback of the native file dialogs) or the unsaved-changes prompt.
    pub dialog: Option<Dialog>,
    /// The help window.
    pub help: bool,
    /// The window title last sent (sent again only when it changes).
    pub shown_title: Option<String>,
    /// What the unsaved-changes prompt was asked for when "Save" needed a file name first: done after
    /// the save-as succeeds.
    pub after_save: Option<Pending>,
    /// Set once the user agreed to close.
    pub quit_confirmed: bool,
    /// The operating system's file dialogs (on in the window where one is available; off headless and in
    /// the tests, which use the in-window dialog).
    pub native: Option<dialogs::NativeDialogs>,
    actions: Vec<Action>,
}

impl EditorApp {
    /// The editor on a file (or the default document); `recent` is where the recent-files list lives.
    pub fn new(path: Option<PathBuf>, recent: Recent) -> Self {
        let session = Session::open_or_default(path, recent);
        let curves = CurveWorkspace::new(&session);
        let mode = mode_for(&session);
        EditorApp {
            session,
            curves,
            surfaces: SurfaceWorkspace::default(),
            mode,
            dialog: None,
            help: false,
            shown_title: None,
            after_save: None,
            quit_confirmed: false,
            native: None,
            actions: Vec::new(),
        }
    }

    /// The scene the active workspace drew in the last frame.
    pub fn scene(&self) -> Option<&crate::render::Scene> {
        match self.mode {
            Mode::Curves => self.curves.painted.scene(),
            Mode::Surfaces => self.surfaces.painted.scene(),
        }
    }

    /// Ask for `a`; it is applied after the frame.
    pub fn push(&mut self, a: impl Into<Action>) {
        self.actions.push(a.into());
    }

    /// One frame: menus, panels, the active workspace, dialogs; then the actions they emitted.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        self.session.refresh();
        if let Some(a) = self.native.as_mut().and_then(|n| n.poll()) {
            self.push(a);
        }
        menus::shortcuts(self, ui);
        menus::top_bar(self, ui);
        menus::status_bar(self, ui);
        let session = &self.session;
        let mut emitted = Vec::new();
        egui::Panel::right("side").default_size(330.0).resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| match self.mode {
                Mode::Curves => frame(&mut self.curves, &mut emitted, |w, o| w.side_panel(session, ui, o)),
                Mode::Surfaces => frame(&mut self.surfaces, &mut emitted, |w, o| w.side_panel(session, ui, o)),
            });
        });
        egui::CentralPanel::default().show(ui, |ui| match self.mode {
            Mode::Curves => frame(&mut self.curves, &mut emitted, |w, o| w.central(session, ui, o)),
            Mode::Surfaces => frame(&mut self.surfaces, &mut emitted, |w, o| w.central(session, ui, o)),
        });
        self.actions.extend(emitted);
        dialogs::dialogs(self, ui);
        if ui.ctx().input(|i| i.viewport().close_requested()) && !self.quit_confirmed {
            if self.session.doc.dirty {
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.dialog = Some(Dialog::Unsaved { then: Pending::Quit });
            } else {
                self.quit_confirmed = true;
            }
        }
        for a in std::mem::take(&mut self.actions) {
            self.act(a, ui.ctx());
        }
        let title = self.session.title();
        if self.shown_title.as_ref() != Some(&title) {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.shown_title = Some(title);
        }
    }

    /// The active workspace's shortcuts, routed like its other requests.
    pub(crate) fn workspace_shortcuts(&mut self, ui: &egui::Ui) {
        let session = &self.session;
        let mut emitted = Vec::new();
        match self.mode {
            Mode::Curves => frame(&mut self.curves, &mut emitted, |w, o| w.shortcuts(session, ui, o)),
            Mode::Surfaces => frame(&mut self.surfaces, &mut emitted, |w, o| w.shortcuts(session, ui, o)),
        }
        self.actions.extend(emitted);
    }

    /// Apply one action (tests call this directly; the frame calls it for what the UI emitted).
    pub fn act(&mut self, a: Action, ctx: &egui::Context) {
        match a {
            Action::Shell(a) => self.shell(a, ctx),
            Action::Curve(a) => self.curves.apply(&mut self.session, a),
            Action::Surface(a) => self.surfaces.apply(&mut self.session, a),
        }
        self.session.refresh();
    }

    fn shell(&mut self, a: ShellAction, ctx: &egui::Context) {
        let s = &mut self.session;
        match a {
            ShellAction::Undo | ShellAction::Redo => {
                let done = if a == ShellAction::Undo { s.doc.undo() } else { s.doc.redo() };
                if !done {
                    s.status = Status::info(if a == ShellAction::Undo { "nothing to undo" } else { "nothing to redo" });
                }
                s.refresh();
                self.curves.after_history(&self.session);
                self.surfaces.after_history(&self.session);
            }
            ShellAction::Fit => {
                self.curves.fit();
                self.surfaces.fit();
            }
            ShellAction::FairAll => {
                s.status = fair_everything(s);
                s.refresh();
                self.curves.after_history(&self.session);
                self.surfaces.after_history(&self.session);
            }
            ShellAction::Open(p) => self.guard(Pending::Open(p), ctx),
            ShellAction::Import(p) => self.guard(Pending::Import(p), ctx),
            ShellAction::ExportCad(p) => {
                if self.session.export_cad(&p) {
                    self.dialog = None;
                }
            }
            ShellAction::New => self.guard(Pending::New, ctx),
            ShellAction::NewFromExample(k) => self.guard(Pending::Example(k), ctx),
            ShellAction::Quit => self.guard(Pending::Quit, ctx),
            ShellAction::Save => match s.path.clone() {
                Some(p) => {
                    s.save_to(&p);
                }
                None => self.ask_save_as(),
            },
            ShellAction::SaveAs(p) => {
                if s.save_to(&p) {
                    self.dialog = None;
                    if let Some(then) = self.after_save.take() {
                        self.proceed(then, ctx);
                    }
                }
            }
            ShellAction::Export(p) => {
                let obj = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj"));
                let result = match (obj, self.mode) {
                    (true, _) | (false, Mode::Surfaces) => self.surfaces.export(&self.session, &p),
                    (false, Mode::Curves) => self.curves.export(&self.session, &p),
                };
                match result {
                    Ok(()) => {
                        self.session.status = Status::info(format!("exported {}", p.display()));
                        self.dialog = None;
                    }
                    Err(e) => self.session.status = Status::error(format!("not exported: {e}")),
                }
            }
            ShellAction::Resolve(answer) => {
                let Some(Dialog::Unsaved { then }) = self.dialog.take() else { return };
                match answer {
                    None => s.status = Status::info("cancelled"),
                    Some(save) => {
                        if save {
                            let Some(p) = s.path.clone() else {
                                self.after_save = Some(then);
                                self.ask_save_as();
                                self.session.status = Status::warn("choose where to save first");
                                return;
                            };
                            if !s.save_to(&p) {
                                return;
                            }
                        }
                        self.proceed(then, ctx);
                    }
                }
            }
            ShellAction::ShowDialog(d) => {
                // Closing the save-as dialog gives up what was waiting for it.
                if !matches!(d, Some(Dialog::SaveAs { .. })) {
                    self.after_save = None;
                }
                self.dialog = d;
            }
        }
    }

    /// Ask where to save: the native dialog, or the in-window one.
    fn ask_save_as(&mut self) {
        let path = self.session.path.as_ref().map_or("untitled.json".into(), |p| p.display().to_string());
        self.ask(Dialog::SaveAs { path });
    }

    /// Run `then` now, or ask first when there are unsaved changes.
    fn guard(&mut self, then: Pending, ctx: &egui::Context) {
        if self.session.doc.dirty {
            self.dialog = Some(Dialog::Unsaved { then });
        } else {
            self.proceed(then, ctx);
        }
    }

    fn proceed(&mut self, then: Pending, ctx: &egui::Context) {
        match then {
            Pending::Open(p) => {
                if self.session.open(&p) {
                    self.dialog = None;
                    self.reset();
                }
            }
            Pending::Import(p) => {
                if self.session.import(&p) {
                    self.dialog = None;
                    self.reset();
                }
            }
            Pending::New => {
                self.session.replace_with(crate::session::examples::empty(), None);
                self.reset();
                self.session.status =
                    Status::info("new document: draw with the pen (P), or add a surface in the 3-D view");
            }
            Pending::Example(k) => match crate::session::examples::example(k) {
                Ok(d) => {
                    self.session.replace_with(d, None);
                    self.reset();
                    self.session.status =
                        Status::info(format!("new document from {}", crate::session::examples::EXAMPLES[k].0));
                }
                Err(e) => self.session.status = Status::error(format!("not opened: {e}")),
            },
            Pending::Quit => {
                self.quit_confirmed = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    /// A new document is in the session: fresh workspaces, the mode its content asks for.
    fn reset(&mut self) {
        self.curves.reset(&self.session);
        self.surfaces.reset(&self.session);
        self.mode = mode_for(&self.session);
    }

    /// Open a file now; on failure the current document stays and the error is shown.
    pub fn open_now(&mut self, p: &std::path::Path) {
        if self.session.open(p) {
            self.dialog = None;
            self.reset();
        }
    }
}

/// The 3-D view for documents with surfaces and no curves.
fn mode_for(s: &Session) -> Mode {
    let d = s.doc.document();
    if d.curves.is_empty() && !d.surfaces.is_empty() {
        Mode::Surfaces
    } else {
        Mode::Curves
    }
}

/// Run `f` on a workspace and route what it asked for: its own actions to it, the rest to the shell.
fn frame<W: Workspace>(ws: &mut W, emitted: &mut Vec<Action>, f: impl FnOnce(&mut W, &mut Out<W::Action>))
where
    W::Action: Into<Action>,
{
    let mut out = Out::default();
    f(ws, &mut out);
    emitted.extend(out.items.into_iter().map(|e| match e {
        Emitted::Own(a) => a.into(),
        Emitted::Shell(a) => Action::Shell(a),
    }));
}

/// Fair the whole document as the library and `ratbez fair` do it
/// ([`ratbez_opt::document::DocumentFairing::fair`]), as one undo step; the status says how many elements
/// were faired and names those that kept their weights.
fn fair_everything(s: &mut Session) -> Status {
    use ratbez_opt::document::DocumentFairing;
    let (faired, report) = match s.doc.document().fair(&ratbez_opt::SolveOptions::default()) {
        Ok(r) => r,
        Err(e) => return Status::error(format!("not faired: {e}")),
    };
    let elements = report.curves.iter().map(|c| c.segments.len()).sum::<usize>()
        + report.surfaces.iter().map(|s| s.patches.len()).sum::<usize>();
    let kept: Vec<String> = report.kept().map(|(at, r)| format!("{at} ({})", r.outcome.as_str())).collect();
    if let Err(e) = s.doc.replace(faired) {
        return Status::error(format!("not faired: {e}"));
    }
    match kept.len() {
        0 => Status::info(format!("faired {elements} segments and patches")),
        n => Status::warn(format!(
            "faired {elements} segments and patches; {n} kept their weights (no verified minimum): {}",
            kept.join(", ")
        )),
    }
}
