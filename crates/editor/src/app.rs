//! The editor's state and the actions the UI emits. Panels ([`crate::panels`]) and the canvas
//! ([`crate::canvas`]) only read the state and push [`Action`]s; [`EditorApp::ui`] applies them after the
//! frame, so every change goes through one place (validation, re-fairing, undo grouping, status).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ratbez_core::document::{read_document, save_atomic, Document, FairingSpec};

use crate::canvas::DragState;
use crate::fairing::{refair, refair_all, touched_segments, Refaired, FRAME_BUDGET, FULL_BUDGET};

/// Newton iterations per frame for a surface while a point is dragged.
pub const SURFACE_FRAME_BUDGET: u64 = 12;
use crate::files::Recent;
use crate::model::{Command, EditorDocument, PointId};
use crate::readout::ReadoutCache;
use crate::scene::{Display, Marks, SampleCache, Scene};
use crate::view::View;

/// The document opened when no file is given: the thesis' degree-4 example and a composite curve.
pub const DEFAULT_DOCUMENT: &str = include_str!("../../../assets/editor-default.json");

/// How serious a status message is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Warning,
    Error,
}

/// The status bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    pub text: String,
    pub level: Level,
}

impl Status {
    pub fn info(t: impl Into<String>) -> Self {
        Status { text: t.into(), level: Level::Info }
    }
    pub fn warn(t: impl Into<String>) -> Self {
        Status { text: t.into(), level: Level::Warning }
    }
    pub fn error(t: impl Into<String>) -> Self {
        Status { text: t.into(), level: Level::Error }
    }
}

/// The last re-fair, for the read-outs.
#[derive(Debug, Clone, Default)]
pub struct LastRefair {
    pub segments: Vec<Refaired>,
    pub time: Duration,
}

/// What waits behind the unsaved-changes prompt.
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    Open(PathBuf),
    New,
    Quit,
}

/// Which view the central area shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The 2-D curve canvas.
    Curves,
    /// The 3-D surface view.
    Surfaces,
}

/// A dialog window.
#[derive(Debug, Clone, PartialEq)]
pub enum Dialog {
    Open { path: String },
    SaveAs { path: String },
    Export { path: String },
    Unsaved { then: Pending },
}

/// Everything the UI can ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// A one-step edit; the curve is re-faired after structural edits.
    Edit(Command),
    /// Start a drag (the changes until `EndDrag` undo as one step).
    BeginDrag,
    /// Move points during a drag; the touched segments are re-faired within the frame budget.
    DragPoints(Vec<(PointId, [f64; 3])>),
    /// Set a weight during a drag of its handle (fairing off).
    DragWeight(PointId, f64),
    /// End a drag; the touched segments get a full re-fair.
    EndDrag,
    /// Set a curve's criterion and re-fair all of it (one undo step).
    SetCriterion {
        curve: usize,
        spec: Option<FairingSpec>,
    },
    /// With fairing off: the smallest change of the weights (least squares in log-weights) that makes every
    /// reachable joint of the curve G2 (one undo step).
    MakeG2 {
        curve: usize,
    },
    Undo,
    Redo,
    Fit,
    /// Open a file (asks first when there are unsaved changes).
    Open(PathBuf),
    /// A new document (asks first when there are unsaved changes).
    New,
    Save,
    SaveAs(PathBuf),
    Export(PathBuf),
    Quit,
    /// The prompt's answer: save (true) or discard (false) and go on, or cancel (`None`).
    Resolve(Option<bool>),
    DeleteSelection,
    ShowDialog(Option<Dialog>),
    /// Move a surface control point during a drag (the surface is re-faired when live fairing is on).
    DragSurfacePoint(crate::surface_edit::SurfacePointId, [f64; 3]),
    /// Set a surface's criterion and re-fair it (one undo step).
    SetSurfaceCriterion {
        surface: usize,
        spec: Option<ratbez_core::document::SurfaceFairingSpec>,
    },
}

/// The editor.
pub struct EditorApp {
    pub doc: EditorDocument,
    pub path: Option<PathBuf>,
    /// None: fit on the next frame.
    pub view: Option<View>,
    /// The projection (model axes shown); None: the two of largest extent.
    pub axes: Option<(usize, usize)>,
    pub display: Display,
    pub marks: Marks,
    pub cache: SampleCache,
    pub readout: ReadoutCache,
    /// The curve the side panel edits.
    pub active_curve: usize,
    pub status: Status,
    pub last_refair: LastRefair,
    pub dialog: Option<Dialog>,
    pub help: bool,
    pub snap: bool,
    pub recent: Recent,
    pub drag: Option<DragState>,
    /// The scene drawn in the last frame (exports write it).
    pub scene: Option<Scene>,
    pub mode: Mode,
    /// The 3-D view.
    pub surface: crate::surface_view::SurfaceView,
    pub surface_drag: Option<crate::viewport::SurfaceDrag>,
    /// Per-patch criterion values (unit weights, now) and the grid's boundary report, by revision.
    pub surface_readout: Option<(u64, usize, Result<crate::surface_panel::SurfaceReadout, String>)>,
    /// The wgpu device of the window (none headless: the 3-D view then draws on the CPU).
    pub render_state: Option<eframe::egui_wgpu::RenderState>,
    pub gpu: Option<crate::gpu::GpuView>,
    /// What the mesh on the GPU was made from (document revision, map, range, density).
    pub gpu_key: Option<(u64, crate::tessellate::ColourMap, [u64; 2], Option<usize>)>,
    /// The canvas mesh, kept so its memory is reused from frame to frame.
    pub mesh: [std::sync::Arc<egui::Mesh>; 2],
    /// The canvas' top-left corner in the last frame.
    pub canvas_min: Option<egui::Pos2>,
    /// The window title last sent (sent again only when it changes).
    pub shown_title: Option<String>,
    /// What the unsaved-changes prompt was asked for when "Save" needed a file name first: done after
    /// the save-as succeeds.
    pub after_save: Option<Pending>,
    /// Set once the user agreed to close.
    pub quit_confirmed: bool,
    pub(crate) actions: Vec<Action>,
}

impl EditorApp {
    /// The editor on a file (or the default document); `recent` is where the recent-files list lives.
    pub fn new(path: Option<PathBuf>, recent: Recent) -> Self {
        let default = || Document::from_json(DEFAULT_DOCUMENT).expect("the default document is valid");
        let (doc, status, path) = match path {
            Some(p) => match read_document(&p).map(|d| (d, std::fs::canonicalize(&p).unwrap_or(p.clone()))) {
                Ok((d, p)) => (d, Status::info(format!("opened {}", p.display())), Some(p)),
                Err(e) => (default(), Status::error(format!("{e} — showing the default document")), None),
            },
            None => (default(), Status::info("drag a control point: the segments it touches are re-faired"), None),
        };
        let mut app = EditorApp {
            doc: EditorDocument::new(doc),
            path: None,
            view: None,
            axes: None,
            display: Display::default(),
            marks: Marks::default(),
            cache: SampleCache::default(),
            readout: ReadoutCache::default(),
            active_curve: 0,
            status,
            last_refair: LastRefair::default(),
            dialog: None,
            help: false,
            snap: false,
            recent,
            drag: None,
            scene: None,
            canvas_min: None,
            mesh: Default::default(),
            mode: Mode::Curves,
            surface: Default::default(),
            surface_drag: None,
            surface_readout: None,
            render_state: None,
            gpu: None,
            gpu_key: None,
            shown_title: None,
            after_save: None,
            quit_confirmed: false,
            actions: Vec::new(),
        };
        if let Some(p) = path {
            app.recent.add(&p);
            app.path = Some(p);
        }
        app.auto_scale();
        app.mode = Self::mode_for(app.doc.document());
        app
    }

    /// The 3-D view for documents with surfaces and no curves.
    fn mode_for(d: &Document) -> Mode {
        if d.curves.is_empty() && !d.surfaces.is_empty() {
            Mode::Surfaces
        } else {
            Mode::Curves
        }
    }

    /// Size the offset curve to the document (about a sixth of its extent for the longest teeth).
    pub fn auto_scale(&mut self) {
        if let Some(k) = self.display.offset {
            if let Some(s) = crate::scene::auto_scale(self.doc.document(), k, 0.15) {
                self.display.scale = s;
            }
        }
    }

    pub fn push(&mut self, a: Action) {
        self.actions.push(a);
    }

    /// The window title.
    pub fn title(&self) -> String {
        let name = self.path.as_ref().map_or("default document".to_string(), |p| p.display().to_string());
        format!("ratbez — {name}{}", if self.doc.dirty { " (modified)" } else { "" })
    }

    /// One frame: panels, canvas, dialogs; then the actions they emitted.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        crate::panels::shortcuts(self, ui);
        crate::panels::top_bar(self, ui);
        crate::panels::status_bar(self, ui);
        crate::panels::side_panel(self, ui);
        egui::CentralPanel::default().show(ui, |ui| match self.mode {
            Mode::Curves => crate::canvas::canvas(self, ui),
            Mode::Surfaces => crate::viewport::viewport(self, ui),
        });
        crate::panels::dialogs(self, ui);
        if ui.ctx().input(|i| i.viewport().close_requested()) && !self.quit_confirmed {
            if self.doc.dirty {
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.dialog = Some(Dialog::Unsaved { then: Pending::Quit });
            } else {
                self.quit_confirmed = true;
            }
        }
        for a in std::mem::take(&mut self.actions) {
            self.act(a, ui.ctx());
        }
        let title = self.title();
        if self.shown_title.as_ref() != Some(&title) {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.shown_title = Some(title);
        }
    }

    /// Apply one action.
    pub fn act(&mut self, a: Action, ctx: &egui::Context) {
        match a {
            Action::Edit(cmd) => self.edit(cmd),
            Action::BeginDrag => self.doc.begin_group(),
            Action::DragPoints(moves) => self.drag_points(moves),
            Action::DragWeight(id, w) => {
                if let Err(e) = self.doc.apply(&Command::SetWeight { id, value: w }) {
                    self.status = Status::error(format!("weight refused: {e}"));
                }
            }
            Action::EndDrag => {
                if let Some(d) = self.surface_drag.take() {
                    if self.surface.live {
                        self.run_surface_refair(d.id.surface, FULL_BUDGET);
                    }
                }
                if let Some(DragState::Points { ids, .. }) = self.drag.take() {
                    if let Some(c) = ids.first().map(|i| i.curve) {
                        let touched = touched_segments(&self.doc, &ids);
                        self.run_refair(c, &touched, FULL_BUDGET);
                    }
                }
                self.drag = None;
                self.doc.end_group();
            }
            Action::SetCriterion { curve, spec } => {
                self.doc.begin_group();
                match self.doc.apply(&Command::SetFairing { curve, spec }) {
                    Ok(()) => {
                        let t0 = Instant::now();
                        match refair_all(&mut self.doc, curve) {
                            Ok(r) => self.report(r, t0.elapsed()),
                            Err(e) => self.status = Status::error(format!("fairing failed: {e}")),
                        }
                    }
                    Err(e) => self.status = Status::error(format!("criterion refused: {e}")),
                }
                self.doc.end_group();
            }
            Action::MakeG2 { curve } => self.make_g2(curve),
            Action::Undo => {
                if !self.doc.undo() {
                    self.status = Status::info("nothing to undo");
                }
                self.clamp_selection();
            }
            Action::Redo => {
                if !self.doc.redo() {
                    self.status = Status::info("nothing to redo");
                }
                self.clamp_selection();
            }
            Action::Fit => {
                self.view = None;
                self.surface.camera = None;
            }
            Action::Open(p) => self.guard(Pending::Open(p), ctx),
            Action::New => self.guard(Pending::New, ctx),
            Action::Quit => self.guard(Pending::Quit, ctx),
            Action::Save => match self.path.clone() {
                Some(p) => {
                    self.save_to(&p);
                }
                None => self.dialog = Some(Dialog::SaveAs { path: "untitled.json".into() }),
            },
            Action::SaveAs(p) => {
                if self.save_to(&p) {
                    self.dialog = None;
                    if let Some(then) = self.after_save.take() {
                        self.proceed(then, ctx);
                    }
                }
            }
            Action::Export(p) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) => {
                match self.export_obj(&p) {
                    Ok(()) => {
                        self.status = Status::info(format!("exported {}", p.display()));
                        self.dialog = None;
                    }
                    Err(e) => self.status = Status::error(format!("not exported: {e}")),
                }
            }
            Action::Export(p) => match self.export_scene().map(|s| crate::export::export(&s, &p)) {
                Some(Ok(())) => {
                    self.status = Status::info(format!("exported {}", p.display()));
                    self.dialog = None;
                }
                Some(Err(e)) => self.status = Status::error(format!("not exported: {e}")),
                None => self.status = Status::error("nothing drawn yet to export"),
            },
            Action::Resolve(answer) => {
                let Some(Dialog::Unsaved { then }) = self.dialog.take() else { return };
                match answer {
                    None => self.status = Status::info("cancelled"),
                    Some(save) => {
                        if save {
                            let Some(p) = self.path.clone() else {
                                self.dialog = Some(Dialog::SaveAs { path: "untitled.json".into() });
                                self.after_save = Some(then);
                                self.status = Status::warn("choose where to save first");
                                return;
                            };
                            if !self.save_to(&p) {
                                return;
                            }
                        }
                        self.proceed(then, ctx);
                    }
                }
            }
            Action::DeleteSelection => self.delete_selection(),
            Action::DragSurfacePoint(id, to) => {
                match self.doc.apply_surface(&crate::surface_edit::SurfaceCommand::MovePoint { id, to }) {
                    Ok(()) if self.surface.live => self.run_surface_refair(id.surface, SURFACE_FRAME_BUDGET),
                    Ok(()) => {}
                    Err(e) => self.status = Status::error(format!("move refused: {e}")),
                }
            }
            Action::SetSurfaceCriterion { surface, spec } => {
                self.doc.begin_group();
                match self.doc.apply_surface(&crate::surface_edit::SurfaceCommand::SetFairing { surface, spec }) {
                    Ok(()) => self.run_surface_refair(surface, FULL_BUDGET),
                    Err(e) => self.status = Status::error(format!("criterion refused: {e}")),
                }
                self.doc.end_group();
            }
            Action::ShowDialog(d) => {
                // Closing the save-as dialog gives up what was waiting for it.
                if !matches!(d, Some(Dialog::SaveAs { .. })) {
                    self.after_save = None;
                }
                self.dialog = d;
            }
        }
    }

    /// Run `then` now, or ask first when there are unsaved changes.
    fn guard(&mut self, then: Pending, ctx: &egui::Context) {
        if self.doc.dirty {
            self.dialog = Some(Dialog::Unsaved { then });
        } else {
            self.proceed(then, ctx);
        }
    }

    fn proceed(&mut self, then: Pending, ctx: &egui::Context) {
        match then {
            Pending::Open(p) => self.open_now(&p),
            Pending::New => {
                let empty = Document::from_json(DEFAULT_DOCUMENT).expect("the default document is valid");
                self.reset(empty, None);
                self.status = Status::info("new document (the default curves)");
            }
            Pending::Quit => {
                self.quit_confirmed = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    /// Open a file now; on failure the current document stays and the error is shown.
    pub fn open_now(&mut self, p: &Path) {
        match read_document(p) {
            Ok(d) => {
                self.reset(d, Some(std::fs::canonicalize(p).unwrap_or(p.to_path_buf())));
                self.recent.add(p);
                self.dialog = None;
                self.status = Status::info(format!("opened {}", p.display()));
            }
            Err(e) => self.status = Status::error(format!("not opened (document unchanged): {e}")),
        }
    }

    fn reset(&mut self, d: Document, path: Option<PathBuf>) {
        self.doc = EditorDocument::new(d);
        self.path = path;
        self.view = None;
        self.axes = None;
        self.marks = Marks::default();
        self.cache = SampleCache::default();
        self.active_curve = 0;
        self.last_refair = LastRefair::default();
        self.drag = None;
        self.surface =
            crate::surface_view::SurfaceView { camera: None, cache: Default::default(), ..self.surface.clone() };
        self.surface.hover = None;
        self.surface.selected = None;
        self.surface.active = 0;
        self.surface_drag = None;
        self.surface_readout = None;
        self.gpu_key = None;
        self.mode = Self::mode_for(self.doc.document());
        self.auto_scale();
    }

    /// Save atomically; true on success.
    fn save_to(&mut self, p: &Path) -> bool {
        match save_atomic(p, &self.doc.document().to_json()) {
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

    fn edit(&mut self, cmd: Command) {
        let structural = cmd.is_structural();
        let curve = cmd.curve();
        self.doc.begin_group();
        match self.doc.apply(&cmd) {
            Ok(()) => {
                if let (true, Some(c)) = (structural, curve) {
                    self.clamp_selection();
                    let t0 = Instant::now();
                    match refair_all(&mut self.doc, c) {
                        Ok(r) => self.report(r, t0.elapsed()),
                        Err(e) => self.status = Status::error(format!("fairing failed: {e}")),
                    }
                } else {
                    self.status = Status::info("done");
                }
            }
            Err(e) => self.status = Status::error(format!("refused (document unchanged): {e}")),
        }
        self.doc.end_group();
    }

    fn drag_points(&mut self, moves: Vec<(PointId, [f64; 3])>) {
        let Some(curve) = moves.first().map(|m| m.0.curve) else { return };
        let ids: Vec<PointId> = moves.iter().map(|m| m.0).collect();
        if let Err(e) = self.doc.apply(&Command::MovePoints { moves }) {
            self.status = Status::error(format!("move refused: {e}"));
            return;
        }
        let touched = touched_segments(&self.doc, &ids);
        self.run_refair(curve, &touched, FRAME_BUDGET);
    }

    fn run_refair(&mut self, curve: usize, segments: &[usize], budget: u64) {
        let t0 = Instant::now();
        match refair(&mut self.doc, curve, segments, budget) {
            Ok(r) if r.is_empty() => {}
            Ok(r) => self.report(r, t0.elapsed()),
            Err(e) => self.status = Status::error(format!("fairing failed: {e}")),
        }
    }

    /// Keep the read-outs and say in the status bar what the solver reached.
    /// Apply `ratbez_opt::curve::make_g2` to a curve as one undo step, saying which joints it could not reach.
    fn make_g2(&mut self, curve: usize) {
        let doc = self.doc.document();
        let Some(c) = doc.curves.get(curve) else { return };
        let path = ratbez_core::document::curve_path(curve, c);
        let result = doc
            .composite(curve)
            .map_err(|e| e.to_string())
            .and_then(|comp| ratbez_opt::curve::make_g2(&comp, &path).map_err(|e| e.to_string()));
        let (weights, joints) = match result {
            Ok(r) => r,
            Err(e) => {
                self.status = Status::error(format!("make G2 failed: {e}"));
                return;
            }
        };
        self.doc.begin_group();
        for (segment, w) in weights.into_iter().enumerate() {
            if let Err(e) = self.doc.apply(&Command::SetWeights { curve, segment, weights: w }) {
                self.status = Status::error(format!("make G2 refused: {e}"));
                self.doc.end_group();
                return;
            }
        }
        self.doc.end_group();
        let missed: Vec<String> = joints
            .iter()
            .filter(|j| !j.reachable)
            .map(|j| format!("joint {}: {}", j.index, j.reason.clone().unwrap_or_default()))
            .collect();
        self.status = if missed.is_empty() {
            Status::info("every joint is G2")
        } else {
            Status::error(format!("G2 where weights can reach it; not at {}", missed.join("; ")))
        };
    }

    fn report(&mut self, r: Vec<Refaired>, time: Duration) {
        let bad: Vec<String> = r
            .iter()
            .filter(|x| !x.ok())
            .map(|x| {
                let why = if !x.report.converged() { "not converged" } else { "not a local minimum (saddle)" };
                format!(
                    "segment {}: {why} after {} iterations ({})",
                    x.segment, x.report.iterations, x.report.termination
                )
            })
            .collect();
        let its: u64 = r.iter().map(|x| x.report.iterations).sum();
        self.status = if bad.is_empty() {
            Status::info(format!(
                "re-faired {} segment(s): {its} iterations, {:.1} µs",
                r.len(),
                time.as_secs_f64() * 1e6
            ))
        } else {
            Status::warn(format!("weights kept where the solver failed — {}", bad.join("; ")))
        };
        self.last_refair = LastRefair { segments: r, time };
    }

    /// Re-fair a surface and say what the solver reached.
    fn run_surface_refair(&mut self, surface: usize, budget: u64) {
        match crate::surface_edit::refair_surface(&mut self.doc, surface, budget) {
            Ok(r) => {
                let its: u64 = r.reports.iter().map(|x| x.iterations).max().unwrap_or(0);
                self.status = if r.kept.is_empty() {
                    Status::info(format!(
                        "re-faired {} patch(es): {its} iterations, {:.1} µs",
                        r.reports.len(),
                        r.time.as_secs_f64() * 1e6
                    ))
                } else {
                    let k: Vec<String> = r.kept.iter().map(|(p, why)| format!("patch {p}: {why}")).collect();
                    Status::warn(k.join("; "))
                };
                self.surface.last = r;
            }
            Err(e) => self.status = Status::error(format!("surface fairing failed: {e}")),
        }
    }

    /// The scene an export writes: what the view drew, with the surfaces drawn on the CPU when the view
    /// showed them as a GPU image.
    fn export_scene(&mut self) -> Option<crate::scene::Scene> {
        let s = self.scene.clone()?;
        match (s.image_at, self.surface.camera) {
            (Some(_), Some(cam)) => {
                Some(crate::viewport::build(self.doc.document(), &mut self.surface, &cam, s.min, s.size, true))
            }
            _ => Some(s),
        }
    }

    /// The tessellated surfaces as OBJ, coloured by the current map and range.
    pub fn export_obj(&mut self, p: &Path) -> Result<(), String> {
        let doc = self.doc.document();
        for i in 0..doc.surfaces.len() {
            self.surface.cache.update(doc, i, self.surface.samples);
        }
        let meshes: Vec<&crate::tessellate::PatchMesh> = self.surface.cache.all().collect();
        if meshes.is_empty() {
            return Err("the document has no surface to export".into());
        }
        let range = crate::viewport::range_of(&self.surface, meshes.iter().copied());
        let text = crate::surface_view::obj(&meshes, self.surface.map, range);
        ratbez_core::document::save_atomic(p, &text).map_err(|e| e.to_string())
    }

    fn delete_selection(&mut self) {
        let mut ids: Vec<PointId> = self.marks.selection.iter().copied().collect();
        if ids.is_empty() {
            self.status = Status::info("select points to delete (click, shift-click or drag a box)");
            return;
        }
        // From the back, so indices stay valid; all in one undo step.
        ids.sort_by(|a, b| b.cmp(a));
        self.doc.begin_group();
        let mut errors = Vec::new();
        let mut curves = Vec::new();
        for id in ids {
            match self.doc.apply(&Command::DeletePoint { id }) {
                Ok(()) => curves.push(id.curve),
                Err(e) => errors.push(e),
            }
        }
        curves.dedup();
        for c in curves {
            let t0 = Instant::now();
            if let Ok(r) = refair_all(&mut self.doc, c) {
                self.report(r, t0.elapsed());
            }
        }
        self.doc.end_group();
        self.marks.selection.clear();
        if !errors.is_empty() {
            self.status = Status::error(format!("not deleted: {}", errors.join("; ")));
        }
    }

    /// Drop selected or hovered points that no longer exist.
    fn clamp_selection(&mut self) {
        let doc = self.doc.document();
        let exists = |id: &PointId| {
            doc.curves.get(id.curve).and_then(|c| c.segments.get(id.segment)).is_some_and(|s| id.index < s.points.len())
        };
        self.marks.selection.retain(exists);
        if self.marks.hover.as_ref().is_some_and(|h| !exists(h)) {
            self.marks.hover = None;
        }
        if self.active_curve >= doc.curves.len() {
            self.active_curve = 0;
        }
    }
}
