//! The surface workspace: the 3-D view of the document's surfaces coloured by their energy, the side
//! panel (criterion with live fairing, fixed weights, read-outs, display), and the actions they emit.

pub mod actions;
pub mod camera;
pub mod commands;
pub mod create;
pub mod gpu;
pub mod mesh;
pub mod panel;
pub mod readout;
pub mod select;
pub mod view;
pub mod viewport;

use std::path::Path;

use ratbez_core::document::SurfaceFairingSpec;

use commands::SurfacePointId;
use view::SurfaceView;
use viewport::SurfaceDrag;

use crate::render::paint::Painted;
use crate::render::Scene;
use crate::session::Session;
use crate::workspace::{Out, Workspace};

/// Newton iterations per frame for a surface while a point is dragged.
pub const SURFACE_FRAME_BUDGET: u64 = 12;

/// What the 3-D view and its panel ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceAction {
    /// Start a drag (the changes until `EndDrag` undo as one step).
    BeginDrag,
    /// Move a surface control point during a drag (the surface is re-faired when live fairing is on).
    DragPoint(SurfacePointId, [f64; 3]),
    /// End a drag; the surface gets a full re-fair when live fairing is on.
    EndDrag,
    /// Add a surface (one undo step) and make it the active one.
    Add(Box<ratbez_core::document::SurfaceDoc>),
    /// Delete a surface (one undo step).
    Delete(usize),
    /// Duplicate a surface, moved a little, and select the copy (one undo step).
    Duplicate(usize),
    /// Put a surface on a CAD layer, or on none.
    SetLayer {
        /// The surface.
        surface: usize,
        /// Its layer.
        layer: Option<String>,
    },
    /// Rename a surface.
    Rename {
        /// The surface.
        surface: usize,
        /// Its new name.
        name: String,
    },
    /// Move all of a surface by `by` (a drag of the selected surface).
    Translate {
        /// The surface.
        surface: usize,
        /// The displacement.
        by: [f64; 3],
    },
    /// Set a surface's criterion and re-fair it (one undo step).
    SetCriterion {
        /// The surface.
        surface: usize,
        /// Its criterion, or none (each patch's default).
        spec: Option<SurfaceFairingSpec>,
    },
}

/// The surface workspace's own state.
pub struct SurfaceWorkspace {
    /// The view's settings, camera, meshes, hover and selection.
    pub view: SurfaceView,
    /// The drag of a point in progress.
    pub drag: Option<SurfaceDrag>,
    /// The drag of a whole surface in progress: the surface, the model point under the pointer at the
    /// press, and the displacement applied so far.
    pub whole_drag: Option<(usize, ratbez_core::DVec3, ratbez_core::DVec3)>,
    /// Per-patch criterion values and the boundary report.
    pub readout: readout::ReadoutCache,
    /// The wgpu device of the window (none headless: the view then draws on the CPU).
    pub render_state: Option<eframe::egui_wgpu::RenderState>,
    /// The GPU renderer, once made.
    pub gpu: Option<gpu::GpuView>,
    /// What the mesh on the GPU was made from (document revision, map, range, density).
    pub gpu_key: Option<(u64, mesh::ColourMap, [u64; 2], Option<usize>)>,
    /// The scene drawn in the last frame (exports write it) and its meshes.
    pub painted: Painted,
    /// What "Add surface" creates, and how large.
    pub new_surface: (create::NewSurface, f64),
    /// The active surface's name while it is being typed.
    pub name_edit: String,
    /// The layer field's text while it is edited.
    pub layer_edit: String,
}

impl Default for SurfaceWorkspace {
    fn default() -> Self {
        SurfaceWorkspace {
            view: SurfaceView::default(),
            drag: None,
            whole_drag: None,
            readout: Default::default(),
            render_state: None,
            gpu: None,
            gpu_key: None,
            painted: Painted::default(),
            new_surface: (create::NewSurface::Tensor { m: 3, n: 3 }, 2.0),
            name_edit: String::new(),
            layer_edit: String::new(),
        }
    }
}

impl SurfaceWorkspace {
    /// The tessellated surfaces as OBJ, coloured by the current map and range.
    pub fn export_obj(&mut self, session: &Session, p: &Path) -> Result<(), String> {
        for i in 0..session.doc.document().surfaces.len() {
            self.view.cache.update(session, i, self.view.samples);
        }
        let meshes: Vec<&mesh::PatchMesh> = self.view.cache.all().collect();
        if meshes.is_empty() {
            return Err("the document has no surface to export".into());
        }
        let range = viewport::range_of(&self.view, meshes.iter().copied());
        let text = view::obj(&meshes, self.view.map, range);
        crate::session::storage::write(p, text.as_bytes())
    }

    /// The scene an export writes: what the view drew, with the surfaces drawn on the CPU when the view
    /// showed them as a GPU image.
    fn export_scene(&mut self, session: &Session) -> Option<Scene> {
        let s = self.painted.scene()?.clone();
        match (s.image_at, self.view.camera) {
            (Some(_), Some(cam)) => Some(viewport::build(session, &mut self.view, &cam, [s.min, s.size], true)),
            _ => Some(s),
        }
    }
}

impl Workspace for SurfaceWorkspace {
    type Action = SurfaceAction;

    fn shortcuts(&mut self, _session: &Session, ui: &egui::Ui, out: &mut Out<SurfaceAction>) {
        use crate::widgets::shortcuts::{pressed, DELETE, DELETE_BACK, DUPLICATE};
        let Some(i) = self.view.selected_surface else { return };
        if pressed(ui, DUPLICATE) {
            out.push(SurfaceAction::Duplicate(i));
        }
        if pressed(ui, DELETE) || pressed(ui, DELETE_BACK) {
            out.push(SurfaceAction::Delete(i));
        }
    }

    fn side_panel(&mut self, session: &Session, ui: &mut egui::Ui, out: &mut Out<SurfaceAction>) {
        panel::surface_panel(self, session, ui, out);
    }

    fn central(&mut self, session: &Session, ui: &mut egui::Ui, out: &mut Out<SurfaceAction>) {
        viewport::viewport(self, session, ui, out);
    }

    fn apply(&mut self, s: &mut Session, action: SurfaceAction) {
        actions::apply(self, s, action);
    }

    fn after_history(&mut self, session: &Session) {
        let n = session.doc.document().surfaces.len();
        let exists = |id: &SurfacePointId| {
            session
                .doc
                .document()
                .surfaces
                .get(id.surface)
                .and_then(|s| s.patches.get(id.patch))
                .is_some_and(|p| id.index < commands::patch_weights(p).len())
        };
        if !self.view.selected.as_ref().is_none_or(exists) {
            self.view.selected = None;
        }
        if !self.view.hover.as_ref().is_none_or(exists) {
            self.view.hover = None;
        }
        if self.view.active >= n {
            self.view.active = 0;
        }
        if self.view.selected_surface.is_some_and(|i| i >= n) {
            self.view.selected_surface = None;
        }
    }

    fn fit(&mut self) {
        self.view.camera = None;
    }

    fn reset(&mut self, _session: &Session) {
        let settings = self.view.clone();
        self.view = SurfaceView {
            camera: None,
            cache: Default::default(),
            hover: None,
            selected: None,
            selected_surface: None,
            active: 0,
            last: Default::default(),
            ..settings
        };
        self.drag = None;
        self.readout = Default::default();
        self.gpu_key = None;
    }

    fn export(&mut self, session: &Session, path: &Path) -> Result<(), String> {
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) {
            return self.export_obj(session, path);
        }
        let s = self.export_scene(session).ok_or("nothing drawn yet to export")?;
        crate::render::export::export(&s, path)
    }

    fn escape(&mut self) {
        self.view.selected = None;
        self.view.selected_surface = None;
    }
}
