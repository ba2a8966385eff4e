//! The curve workspace: the 2-D canvas of the document's curves with their offset curves, the side panel
//! (criterion, weights, read-outs, display), and the actions they emit, applied with live re-fairing.

pub mod actions;
pub mod canvas;
pub mod commands;
pub mod display;
mod lod;
pub mod outcomes;
pub mod overlay;
pub mod panel;
pub mod pen;
pub mod plot;
pub mod readout;
pub mod refair;
pub mod samples;
pub mod scene;
pub mod select;
pub mod structure;
pub mod view;

use std::path::Path;
use std::time::Duration;

use ratbez_core::document::FairingSpec;

pub use commands::{Command, PointId};
use refair::Refaired;
use scene::{Display, Marks, SampleCache};
use view::View;

use crate::render::paint::Painted;
use crate::session::Session;
use crate::workspace::{Out, Workspace};

/// The last re-fair, for the read-outs.
#[derive(Debug, Clone, Default)]
pub struct LastRefair {
    /// What each re-faired segment reached.
    pub segments: Vec<Refaired>,
    /// Wall time of the whole re-fair.
    pub time: Duration,
    /// Re-fairs so far (the page's timing of a drag counts them).
    pub count: u64,
}

/// What the curve canvas and panel ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveAction {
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
        /// The curve.
        curve: usize,
        /// Its criterion, or none (fairing off).
        spec: Option<FairingSpec>,
    },
    /// With fairing off: the smallest change of the weights (least squares in log-weights) that makes every
    /// reachable joint of the curve G2 (one undo step).
    MakeG2 {
        /// The curve.
        curve: usize,
    },
    /// Delete the selected inner control points (one undo step).
    DeleteSelection,
    /// A setting of the view (the menus' View entries).
    View(ViewChange),
    /// What the pen does.
    Pen(pen::PenAction),
    /// Delete a whole curve (one undo step).
    DeleteCurve(usize),
    /// Duplicate a curve, moved a little, and select the copy (one undo step).
    DuplicateCurve(usize),
}

/// What a click on the canvas does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tool {
    /// Select and move points, or whole curves.
    #[default]
    Select,
    /// Place control points to draw a curve.
    Pen,
}

/// A setting of the curve view that the shell's menus change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewChange {
    /// The projection (model axes shown); `None`: the two of largest extent. The view is fitted anew.
    Projection(Option<(usize, usize)>),
    /// The grid on or off.
    Grid(bool),
    /// Snapping to the grid on or off.
    Snap(bool),
}

/// The curve workspace's own state: view, display settings, interaction, caches.
pub struct CurveWorkspace {
    /// None: fit on the next frame.
    pub view: Option<View>,
    /// The projection (model axes shown); None: the two of largest extent.
    pub axes: Option<(usize, usize)>,
    /// What is drawn.
    pub display: Display,
    /// Hover, selection and the selection box.
    pub marks: Marks,
    /// Per-segment samples of the drawing.
    pub cache: SampleCache,
    /// Per-segment criterion values of the side panel.
    pub readout: readout::ReadoutCache,
    /// The curve the side panel edits.
    pub active_curve: usize,
    /// The last re-fair.
    pub last_refair: LastRefair,
    /// What the last fair of each segment reached (the panel's reasons, the canvas' bound rings).
    pub outcomes: outcomes::Outcomes,
    /// Snap dragged points to the grid.
    pub snap: bool,
    /// The drag in progress.
    pub drag: Option<canvas::DragState>,
    /// The scene drawn in the last frame (exports write it) and its meshes.
    pub painted: Painted,
    /// The canvas' top-left corner in the last frame.
    pub canvas_min: Option<egui::Pos2>,
    /// The tool of a click.
    pub tool: Tool,
    /// The pen's settings and drawing.
    pub pen: pen::Pen,
    /// The active curve's name while it is being typed.
    pub name_edit: String,
    /// The layer field's text while it is edited.
    pub layer_edit: String,
    /// The curvature plot's data.
    pub plot: plot::CurvaturePlot,
}

impl CurveWorkspace {
    /// The workspace for `session`'s document.
    pub fn new(session: &Session) -> Self {
        let mut ws = CurveWorkspace {
            view: None,
            axes: None,
            display: Display::default(),
            marks: Marks::default(),
            cache: SampleCache::default(),
            readout: Default::default(),
            active_curve: 0,
            last_refair: LastRefair::default(),
            outcomes: Default::default(),
            snap: false,
            drag: None,
            painted: Painted::default(),
            canvas_min: None,
            tool: Tool::Select,
            pen: pen::Pen::default(),
            name_edit: String::new(),
            layer_edit: String::new(),
            plot: Default::default(),
        };
        ws.auto_scale(session);
        ws
    }

    /// Size the offset curve to the document (about a sixth of its extent for the longest teeth).
    pub fn auto_scale(&mut self, session: &Session) {
        if let Some(k) = self.display.offset {
            if let Some(s) = scene::auto_scale(session, k, 0.15) {
                self.display.scale = s;
            }
        }
    }
}

impl Workspace for CurveWorkspace {
    type Action = CurveAction;

    fn shortcuts(&mut self, _session: &Session, ui: &egui::Ui, out: &mut Out<CurveAction>) {
        use crate::widgets::shortcuts::{pressed, DELETE, DELETE_BACK, DUPLICATE, FINISH, PEN, SELECT, SNAP};
        let drawing = self.pen.drawing.is_some();
        if drawing && pressed(ui, FINISH) {
            out.push(CurveAction::Pen(pen::PenAction::Finish));
        }
        if drawing && pressed(ui, DELETE_BACK) {
            out.push(CurveAction::Pen(pen::PenAction::Backspace));
        } else if pressed(ui, DELETE) || pressed(ui, DELETE_BACK) {
            match self.marks.curve.filter(|_| self.marks.selection.is_empty()) {
                Some(c) => out.push(CurveAction::DeleteCurve(c)),
                None => out.push(CurveAction::DeleteSelection),
            }
        }
        if let Some(c) = self.marks.curve.filter(|_| pressed(ui, DUPLICATE)) {
            out.push(CurveAction::DuplicateCurve(c));
        }
        if pressed(ui, SNAP) {
            self.snap = !self.snap;
        }
        if pressed(ui, PEN) {
            self.tool = Tool::Pen;
        }
        if pressed(ui, SELECT) {
            if drawing {
                out.push(CurveAction::Pen(pen::PenAction::Finish));
            }
            self.tool = Tool::Select;
        }
    }

    fn side_panel(&mut self, session: &Session, ui: &mut egui::Ui, out: &mut Out<CurveAction>) {
        panel::side_panel(self, session, ui, out);
    }

    fn central(&mut self, session: &Session, ui: &mut egui::Ui, out: &mut Out<CurveAction>) {
        if !self.display.plot {
            self.marks.plot_hover = None;
            return canvas::canvas(self, session, ui, out);
        }
        let h = ui.available_height();
        let plot_h = (0.25 * h).clamp(90.0, 220.0);
        ui.allocate_ui(egui::vec2(ui.available_width(), h - plot_h), |ui| canvas::canvas(self, session, ui, out));
        plot::plot(self, session, ui);
    }

    fn apply(&mut self, session: &mut Session, action: CurveAction) {
        actions::apply(self, session, action);
    }

    fn after_history(&mut self, session: &Session) {
        // The curve being drawn may have lost its last segment: start again.
        self.pen.drawing = None;
        actions::clamp_selection(self, session);
    }

    fn fit(&mut self) {
        self.view = None;
    }

    fn reset(&mut self, session: &Session) {
        let (display, snap, tool) = (self.display.clone(), self.snap, self.tool);
        let pen = pen::Pen { drawing: None, ..self.pen.clone() };
        *self = CurveWorkspace { display, snap, tool, pen, ..CurveWorkspace::new(session) };
        // `new` scaled the offset for its default display; the kept display is scaled to the new document.
        self.auto_scale(session);
    }

    fn export(&mut self, _session: &Session, path: &Path) -> Result<(), String> {
        let s = self.painted.scene().ok_or("nothing drawn yet to export")?;
        crate::render::export::export(s, path)
    }

    fn escape(&mut self) {
        if self.pen.drawing.take().is_none() {
            self.marks.selection.clear();
            self.marks.curve = None;
        }
    }
}
