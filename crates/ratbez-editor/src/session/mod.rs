//! The open document and everything about it that is not drawing: its validated geometry, its history,
//! its file, the recent files and the status message. Nothing here knows egui; the workspaces read a
//! [`Session`] and change it only through their actions.

pub mod action;
pub mod coords;
pub mod document;
pub mod elements;
pub mod examples;
pub mod files;
pub mod geometry;
pub mod history;
pub mod interchange;
pub mod storage;

use std::path::{Path, PathBuf};

use ratbez_core::document::Document;

pub use action::{Dialog, Pending, ShellAction};
pub use document::EditorDocument;
pub use files::Recent;
pub use geometry::Geometry;

/// The document opened when no file is given: the thesis' degree-4 example and a composite curve.
pub const DEFAULT_DOCUMENT: &str = include_str!("../../../../assets/editor-default.json");

/// The default document, parsed.
pub fn default_document() -> Document {
    Document::from_json(DEFAULT_DOCUMENT).expect("the default document is valid")
}

/// Newton iterations for a full re-fair (after a drag ends, on a criterion change).
pub const FULL_BUDGET: u64 = 100;

/// How serious a status message is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// Something done.
    Info,
    /// Done in part, or something to look at.
    Warning,
    /// Refused: the document is unchanged.
    Error,
}

/// The status bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// The message.
    pub text: String,
    /// How serious it is.
    pub level: Level,
}

impl Status {
    /// An information.
    pub fn info(t: impl Into<String>) -> Self {
        Status { text: t.into(), level: Level::Info }
    }
    /// A warning.
    pub fn warn(t: impl Into<String>) -> Self {
        Status { text: t.into(), level: Level::Warning }
    }
    /// An error.
    pub fn error(t: impl Into<String>) -> Self {
        Status { text: t.into(), level: Level::Error }
    }
}

/// The open document, its file and its validated geometry.
pub struct Session {
    /// The document with its history.
    pub doc: EditorDocument,
    /// Its file, once opened or saved.
    pub path: Option<PathBuf>,
    /// The status bar's message.
    pub status: Status,
    /// The recent files.
    pub recent: Recent,
    /// What the title says of a document that has no file yet (an import names its source).
    pub untitled: Option<String>,
    geometry: Geometry,
    /// Set when the last document replaced had B-spline curves, which the editor edits as their Bézier
    /// segments: what the status must say once the caller has said what it did.
    pub bspline_note: Option<String>,
}

/// `doc` as the editor edits it: every `bspline` curve as its exact Bézier segments and every `bspline`
/// surface as its exact grid of patches (the editor edits segments and patches; `ratbez fair` and the
/// exchange formats keep B-splines), with the note that says so, or the document unchanged where it has
/// none or they cannot be split (validation then reports them).
fn editable(mut doc: Document) -> (Document, Option<String>) {
    let curves: Vec<String> =
        doc.curves.iter().filter(|c| c.bspline.is_some()).map(|c| format!("{:?}", c.name)).collect();
    let surfaces: Vec<String> =
        doc.surfaces.iter().filter(|s| s.bspline.is_some()).map(|s| format!("{:?}", s.name)).collect();
    if curves.is_empty() && surfaces.is_empty() {
        return (doc, None);
    }
    if doc.split_bsplines().is_err() {
        return (doc, None);
    }
    let count = |names: &[String], one: &str, many: &str| match names.len() {
        0 => None,
        1 => Some(format!("1 B-spline {one} ({})", names[0])),
        n => Some(format!("{n} B-spline {many} ({})", names.join(", "))),
    };
    let what: Vec<String> =
        [count(&curves, "curve", "curves"), count(&surfaces, "surface", "surfaces")].into_iter().flatten().collect();
    let as_what = match (curves.is_empty(), surfaces.is_empty()) {
        (false, true) => "exact Bézier segments",
        (true, false) => "exact Bézier patches",
        _ => "exact Bézier segments and patches",
    };
    let note = format!(
        "{} shown and edited as {as_what}: saving writes those (the command line keeps B-splines: ratbez fair)",
        what.join(" and ")
    );
    (doc, Some(note))
}

impl Session {
    /// A session on `doc`.
    pub fn new(doc: Document, path: Option<PathBuf>, status: Status, recent: Recent) -> Self {
        let (doc, note) = editable(doc);
        let status = note.map_or(status, Status::warn);
        let mut s = Session {
            doc: EditorDocument::new(doc),
            path,
            status,
            recent,
            untitled: None,
            geometry: Geometry::default(),
            bspline_note: None,
        };
        s.refresh();
        s
    }

    /// A session on `doc` with no file (tests, benchmarks).
    pub fn of(doc: Document) -> Self {
        Session::new(doc, None, Status::info(""), Recent::default())
    }

    /// A session on `path` (or the default document when it is `None` or cannot be read; the status says
    /// which).
    pub fn open_or_default(path: Option<PathBuf>, recent: Recent) -> Self {
        // A CAD file on the command line is imported as a new, unsaved document.
        if let Some(p) = path.as_ref().filter(|p| interchange::is_cad(p)) {
            let mut s = Session::new(default_document(), None, Status::info(""), recent);
            if !s.import(p) {
                let why = s.status.text.clone();
                s.status = Status::error(format!("{why} — showing the default document"));
            }
            return s;
        }
        let (doc, status, path) = match path {
            Some(p) => match storage::read_document(&p) {
                Ok(d) => {
                    let p = storage::canonical(&p);
                    (d, Status::info(format!("opened {}", p.display())), Some(p))
                }
                Err(e) => (default_document(), Status::error(format!("{e} — showing the default document")), None),
            },
            None => {
                (default_document(), Status::info("drag a control point: the segments it touches are re-faired"), None)
            }
        };
        let mut s = Session::new(doc, None, status, recent);
        if let Some(p) = path {
            s.recent.add(&p);
            s.path = Some(p);
        }
        s
    }

    /// Bring the validated geometry to the document's revision (cheap when it is there already).
    pub fn refresh(&mut self) {
        let changed = self.geometry.revision().and_then(|r| self.doc.changes_since(r));
        self.geometry.update(self.doc.document(), self.doc.revision(), changed.as_deref());
    }

    /// The document to edit and its validated geometry at the current revision (refreshed first): what a
    /// re-fair reads its segments from instead of validating the whole curve again.
    pub fn refreshed(&mut self) -> (&mut EditorDocument, &Geometry) {
        self.refresh();
        (&mut self.doc, &self.geometry)
    }

    /// The validated geometry of the current revision (as of the last [`Session::refresh`]).
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The window title.
    pub fn title(&self) -> String {
        let name = match (&self.path, &self.untitled) {
            (Some(p), _) => p.display().to_string(),
            (None, Some(u)) => u.clone(),
            (None, None) => "default document".to_string(),
        };
        format!("ratbez — {name}{}", if self.doc.dirty { " (modified)" } else { "" })
    }

    /// Read `p` as the new document; on failure the current one stays and the status says why.
    pub fn open(&mut self, p: &Path) -> bool {
        if interchange::is_cad(p) {
            return self.import(p);
        }
        match storage::read_document(p) {
            Ok(d) => {
                self.replace_with(d, Some(storage::canonical(p)));
                self.recent.add(p);
                self.status = match self.bspline_note.take() {
                    Some(n) => Status::warn(format!("opened {}: {n}", p.display())),
                    None => Status::info(format!("opened {}", p.display())),
                };
                true
            }
            Err(e) => {
                self.status = Status::error(format!("not opened (document unchanged): {e}"));
                false
            }
        }
    }

    /// A fresh history on `doc`.
    pub fn replace_with(&mut self, doc: Document, path: Option<PathBuf>) {
        let (doc, note) = editable(doc);
        self.doc = EditorDocument::new(doc);
        self.path = path;
        self.untitled = None;
        self.refresh();
        if let Some(n) = note {
            self.bspline_note = Some(n);
        }
    }

    /// Save atomically to `p`; true on success (the status says what happened).
    pub fn save_to(&mut self, p: &Path) -> bool {
        match storage::write(p, self.doc.document().to_json().as_bytes()) {
            Ok(()) => {
                self.doc.dirty = false;
                self.path = Some(p.to_path_buf());
                self.recent.add(p);
                self.status = Status::info(format!("saved {}", p.display()));
                true
            }
            Err(e) => {
                self.status = Status::error(format!("not saved: {e}"));
                false
            }
        }
    }
}
