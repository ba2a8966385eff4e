//! The operating system's file dialogs (`rfd`: the XDG desktop portal on Linux, the system panels on
//! macOS and Windows), run off the UI thread.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

use web_time::Instant;

use crate::app::Action;
use crate::session::interchange::CAD_EXTENSIONS;
use crate::session::{Dialog, ShellAction};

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

    /// Whether the platform has a dialog for `d` (every file dialog here).
    pub fn shows(&self, d: &Dialog) -> bool {
        !matches!(d, Dialog::Unsaved { .. })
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
