//! The canvas: pointer interaction (hover, select, drag points, weight handles and two-parameter markers,
//! box selection, pan, zoom, context menu) turned into [`Action`]s, and the painting of the
//! [`crate::scene`]. Primary drag on empty space draws a selection box; secondary or middle drag pans.

use egui::{Pos2, Sense};
use ratbez_core::curve::ParamCurve;
use ratbez_core::document::{At, CriterionName, FairingSpec};
use ratbez_core::ElementPath;

use crate::app::{Action, EditorApp};
use crate::model::{Command, PointId};
use crate::scene::{self, Prim, Rgba};
use crate::view::View;

/// Pick radius, pixels.
pub const PICK: f32 = 9.0;

/// What the current drag does.
#[derive(Debug, Clone, PartialEq)]
pub enum DragState {
    /// Moving points by the pointer's model displacement since the press (the grabbed point first, so
    /// snapping puts it on the grid and the others keep their offsets to it).
    Points {
        ids: Vec<PointId>,
        press: [f64; 3],
        starts: Vec<[f64; 3]>,
    },
    /// A weight handle (fairing off): up multiplies the weight by e per 60 pixels.
    Weight {
        id: PointId,
        start: f64,
        press_y: f32,
    },
    /// A two-parameter marker (0: a, 1: b) of a curve's stiffness criterion.
    Marker {
        curve: usize,
        segment: usize,
        which: usize,
    },
    Band {
        start: Pos2,
    },
    Pan,
}

fn pos(p: [f32; 2]) -> Pos2 {
    egui::pos2(p[0], p[1])
}

fn screen(view: &View, p: [f64; 3]) -> Pos2 {
    let s = view.to_screen(p);
    egui::pos2(s[0] as f32, s[1] as f32)
}

/// The control point nearest to `at` within `radius` pixels.
pub fn nearest_point(app: &EditorApp, view: &View, at: Pos2, radius: f32) -> Option<PointId> {
    app.doc
        .point_ids()
        .filter_map(|id| Some((screen(view, app.doc.point(id)?).distance(at), id)))
        .filter(|(d, _)| *d <= radius)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, id)| id)
}

/// The weight handle under `at` (curves without a criterion only).
fn weight_handle_at(app: &EditorApp, view: &View, at: Pos2) -> Option<PointId> {
    app.doc
        .point_ids()
        .filter(|id| app.doc.document().curves[id.curve].fairing.is_none())
        .filter_map(|id| {
            let s = screen(view, app.doc.point(id)?);
            Some((pos(scene::weight_handle([s.x, s.y])).distance(at), id))
        })
        .filter(|(d, _)| *d <= 6.0)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, id)| id)
}

/// The two-parameter marker under `at`: (curve, segment, 0 for a / 1 for b).
fn marker_at(app: &EditorApp, view: &View, at: Pos2) -> Option<(usize, usize, usize)> {
    let doc = app.doc.document();
    for (ci, c) in doc.curves.iter().enumerate() {
        let Some(f) = c.fairing.as_ref().filter(|f| f.criterion == CriterionName::Stiffness) else { continue };
        for si in 0..c.segments.len() {
            let Ok(seg) = c.segments[si].to_segment(si, &ElementPath::default()) else { continue };
            if let Some(ms) = scene::param_markers(&seg, f.at()) {
                for (k, m) in ms.iter().enumerate() {
                    if screen(view, m.to_array()).distance(at) <= 7.0 {
                        return Some((ci, si, k));
                    }
                }
            }
        }
    }
    None
}

/// The local parameter of segment `si` of curve `ci` nearest to `at` on screen.
fn nearest_parameter(app: &EditorApp, view: &View, ci: usize, si: usize, at: Pos2) -> Option<f64> {
    let seg = app.doc.document().curves.get(ci)?.segments.get(si)?.to_segment(si, &ElementPath::default()).ok()?;
    (1..200)
        .map(|k| k as f64 / 200.0)
        .map(|t| (screen(view, seg.eval(seg.to_global(t)).to_array()).distance(at), t))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, t)| t)
}

fn snap(app: &EditorApp, view: &View, mut p: [f64; 3]) -> [f64; 3] {
    if app.snap {
        let step = scene::grid_step(view);
        let (a, b) = view.axes;
        p[a] = (p[a] / step).round() * step;
        p[b] = (p[b] / step).round() * step;
    }
    p
}

/// The canvas of one frame.
pub fn canvas(app: &mut EditorApp, ui: &mut egui::Ui) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
    let rect = response.rect;
    // The automatic projection is chosen when the view is fitted, not every frame.
    let axes = app.axes.or(app.view.map(|v| v.axes)).unwrap_or_else(|| scene::best_axes(app.doc.document()));
    let mut view = match app.view {
        Some(v) if v.axes == axes => v,
        _ => fit_view(app, axes, rect),
    };
    // The drawing stays put when the canvas' top-left corner moves (a panel resized).
    if let Some(old) = app.canvas_min.filter(|_| app.view.is_some_and(|v| v.axes == axes)) {
        view.origin[0] += (rect.min.x - old.x) as f64;
        view.origin[1] += (rect.min.y - old.y) as f64;
    }
    app.canvas_min = Some(rect.min);
    let hover_pos = response.hover_pos();
    let scroll = ui.input(|i| i.smooth_scroll_delta.y);
    if let (true, Some(p)) = (scroll != 0.0, hover_pos) {
        view.zoom_about([p.x as f64, p.y as f64], (scroll as f64 * 0.002).exp());
    }
    app.marks.hover = hover_pos.and_then(|p| nearest_point(app, &view, p, PICK));
    let shift = ui.input(|i| i.modifiers.shift);

    if response.drag_started_by(egui::PointerButton::Primary) {
        // Hit-test where the button went down, not where the drag was recognised.
        if let Some(p) = ui.input(|i| i.pointer.press_origin()).or(response.interact_pointer_pos()) {
            app.drag = start_drag(app, &view, p, shift);
            if matches!(app.drag, Some(DragState::Points { .. } | DragState::Weight { .. } | DragState::Marker { .. }))
            {
                app.push(Action::BeginDrag);
            }
        }
    } else if response.drag_started_by(egui::PointerButton::Secondary)
        || response.drag_started_by(egui::PointerButton::Middle)
    {
        app.drag = Some(DragState::Pan);
    }
    if response.dragged() {
        if let Some(p) = response.interact_pointer_pos() {
            match app.drag.clone() {
                Some(DragState::Points { ids, press, starts }) => {
                    let now = view.to_model([p.x as f64, p.y as f64], press);
                    let grabbed = [0, 1, 2].map(|k| starts[0][k] + now[k] - press[k]);
                    let to = snap(app, &view, grabbed);
                    let d = [0, 1, 2].map(|k| to[k] - starts[0][k]);
                    let moves: Vec<(PointId, [f64; 3])> =
                        ids.iter().zip(&starts).map(|(id, s)| (*id, [s[0] + d[0], s[1] + d[1], s[2] + d[2]])).collect();
                    let mut curves: Vec<usize> = ids.iter().map(|i| i.curve).collect();
                    curves.dedup();
                    for c in curves {
                        app.push(Action::DragPoints(moves.iter().filter(|m| m.0.curve == c).cloned().collect()));
                    }
                }
                Some(DragState::Weight { id, start, press_y }) => {
                    let w = start * (-(p.y - press_y) as f64 / 60.0).exp();
                    app.push(Action::DragWeight(id, w));
                }
                Some(DragState::Marker { curve, segment, which }) => {
                    if let Some(t) = nearest_parameter(app, &view, curve, segment, p) {
                        if let Some(spec) = moved_marker(app, curve, which, t) {
                            app.push(Action::SetCriterion { curve, spec: Some(spec) });
                        }
                    }
                }
                Some(DragState::Pan) => {
                    let d = response.drag_delta();
                    view.pan([d.x as f64, d.y as f64]);
                }
                Some(DragState::Band { start }) => app.marks.rubber_band = Some([[start.x, start.y], [p.x, p.y]]),
                None => {}
            }
        }
    }
    if response.drag_stopped() {
        match app.drag.clone() {
            Some(DragState::Band { .. }) => {
                if let Some([a, b]) = app.marks.rubber_band.take() {
                    let r = egui::Rect::from_two_pos(pos(a), pos(b));
                    if !shift {
                        app.marks.selection.clear();
                    }
                    let inside: Vec<PointId> = app
                        .doc
                        .point_ids()
                        .filter(|id| app.doc.point(*id).is_some_and(|q| r.contains(screen(&view, q))))
                        .collect();
                    app.marks.selection.extend(inside);
                }
                app.drag = None;
            }
            Some(DragState::Pan) | None => app.drag = None,
            Some(_) => app.push(Action::EndDrag),
        }
    }
    if response.clicked() {
        match hover_pos.and_then(|p| nearest_point(app, &view, p, PICK)) {
            Some(id) => {
                app.active_curve = id.curve;
                if shift {
                    if !app.marks.selection.remove(&id) {
                        app.marks.selection.insert(id);
                    }
                } else {
                    app.marks.selection = [id].into();
                }
            }
            None if !shift => app.marks.selection.clear(),
            None => {}
        }
    }
    let target = app.marks.hover.or_else(|| app.marks.selection.iter().next().copied());
    response.context_menu(|ui| context_menu(app, ui, target));
    app.view = Some(view);

    let doc = app.doc.document();
    let s = scene::build(
        doc,
        &view,
        &app.display,
        &app.marks,
        &mut app.cache,
        [rect.min.x, rect.min.y],
        [rect.width(), rect.height()],
    );
    paint(&painter.with_clip_rect(rect), &s, &mut app.mesh);
    app.scene = Some(s);
    if let Some(p) = hover_pos {
        joint_tooltip(app, ui, &view, p);
    }
}

fn fit_view(app: &EditorApp, axes: (usize, usize), rect: egui::Rect) -> View {
    let (lo, hi) = scene::model_box(app.doc.document(), axes).unwrap_or(([-1.0, -1.0], [1.0, 1.0]));
    View::fit(axes, lo, hi, [rect.left() as f64, rect.top() as f64], rect.width() as f64, rect.height() as f64, 40.0)
}

fn start_drag(app: &mut EditorApp, view: &View, p: Pos2, shift: bool) -> Option<DragState> {
    if let Some(id) = weight_handle_at(app, view, p) {
        let w = app.doc.document().curves[id.curve].segments[id.segment].weights[id.index];
        return Some(DragState::Weight { id, start: w, press_y: p.y });
    }
    if let Some((curve, segment, which)) = marker_at(app, view, p) {
        return Some(DragState::Marker { curve, segment, which });
    }
    if let Some(id) = nearest_point(app, view, p, PICK) {
        app.active_curve = id.curve;
        if !app.marks.selection.contains(&id) {
            if !shift {
                app.marks.selection.clear();
            }
            app.marks.selection.insert(id);
        }
        // The grabbed point first; junction twins are moved by the model, not twice here.
        let mut ids = vec![id];
        for s in &app.marks.selection {
            if *s != id && !app.doc.coincident(id).contains(s) {
                ids.push(*s);
            }
        }
        let starts: Vec<[f64; 3]> = ids.iter().filter_map(|i| app.doc.point(*i)).collect();
        let press = view.to_model([p.x as f64, p.y as f64], starts[0]);
        return Some(DragState::Points { press, ids, starts });
    }
    Some(DragState::Band { start: p })
}

/// The curve's spec with marker `which` moved to `t` (kept inside (0, 1) and apart from the other one).
fn moved_marker(app: &EditorApp, curve: usize, which: usize, t: f64) -> Option<FairingSpec> {
    let spec = app.doc.document().curves.get(curve)?.fairing.clone()?;
    let At::Params(a, b) = spec.at() else { return None };
    let gap = 0.02;
    let (a, b) = if which == 0 { (t.clamp(gap, b - gap), b) } else { (a, t.clamp(a + gap, 1.0 - gap)) };
    Some(FairingSpec { at: Some(At::Params(a, b)), ..spec })
}

fn context_menu(app: &mut EditorApp, ui: &mut egui::Ui, target: Option<PointId>) {
    let Some(id) = target else {
        ui.label("right-click a control point for segment edits");
        return;
    };
    let (c, s) = (id.curve, id.segment);
    let closed = app.doc.document().curves[c].closed;
    let mut chosen = None;
    ui.label(format!("curve {c}, segment {s}, point {}", id.index));
    if ui.button("Insert point after").clicked() {
        let n = app.doc.document().curves[c].segments[s].points.len();
        chosen = Some(Command::InsertPoint { curve: c, segment: s, index: (id.index + 1).min(n - 1).max(1) });
    }
    if ui.button("Delete point").clicked() {
        chosen = Some(Command::DeletePoint { id });
    }
    if ui.button("Elevate degree").clicked() {
        chosen = Some(Command::ElevateDegree { curve: c, segment: s });
    }
    if ui.button("Append segment").clicked() {
        chosen = Some(Command::AppendSegment { curve: c });
    }
    if ui.button("Delete segment").clicked() {
        chosen = Some(Command::DeleteSegment { curve: c, segment: s });
    }
    if ui.button(if closed { "Open curve" } else { "Close curve" }).clicked() {
        chosen = Some(Command::SetClosed { curve: c, closed: !closed });
    }
    if let Some(cmd) = chosen {
        app.push(Action::Edit(cmd));
        ui.close();
    }
}

fn joint_tooltip(app: &mut EditorApp, ui: &egui::Ui, view: &View, p: Pos2) {
    if !app.display.joints || app.marks.hover.is_some() {
        return;
    }
    let doc = app.doc.document();
    let joints = app.cache.joints(doc);
    for (ci, js) in joints.iter().enumerate() {
        for j in js {
            let Some(q) = doc.curves[ci].segments[j.index].points.last() else { continue };
            let Ok(q) = ratbez_core::document::point3(q, &ElementPath::default()) else { continue };
            if screen(view, q.to_array()).distance(p) <= 6.0 {
                let text = scene::joint_summary(j);
                egui::Tooltip::always_open(ui.ctx().clone(), ui.layer_id(), egui::Id::unique("joint"), p)
                    .show(|ui| ui.label(text));
                return;
            }
        }
    }
}

fn colour(c: Rgba) -> egui::Color32 {
    egui::Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

/// Paint a scene with egui. The strokes and discs go into one mesh built here (feathered edges one pixel
/// wide, like egui's own anti-aliasing), reusing `buffer`'s memory from frame to frame: tessellating
/// ~13 000 comb teeth as separate egui shapes costs ~12 ms a frame.
pub fn paint(painter: &egui::Painter, s: &Scene, buffers: &mut [std::sync::Arc<egui::Mesh>; 2]) {
    paint_with_image(painter, s, None, buffers)
}

/// [`paint`], with the GPU image of the 3-D view's surfaces between the primitives before
/// [`Scene::image_at`] and those after it.
pub fn paint_with_image(
    painter: &egui::Painter,
    s: &Scene,
    image: Option<egui::TextureId>,
    buffers: &mut [std::sync::Arc<egui::Mesh>; 2],
) {
    let rect = egui::Rect::from_min_size(pos(s.min), egui::vec2(s.size[0], s.size[1]));
    painter.rect_filled(rect, 0.0, colour(s.background));
    let feather = 1.0 / painter.ctx().pixels_per_point();
    let split = s.image_at.unwrap_or(s.prims.len()).min(s.prims.len());
    let [under, over] = buffers;
    layer(painter, &s.prims[..split], under, feather);
    if let Some(id) = image {
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        painter.image(id, rect, uv, egui::Color32::WHITE);
    }
    layer(painter, &s.prims[split..], over, feather);
}

fn layer(painter: &egui::Painter, prims: &[Prim], buffer: &mut std::sync::Arc<egui::Mesh>, feather: f32) {
    let mesh = std::sync::Arc::make_mut(buffer);
    mesh.clear();
    for prim in prims {
        match prim {
            Prim::Polyline { points, width, colour: c } => stroke(mesh, points, *width, colour(*c), feather),
            Prim::Lines { lines, width, colour: c } => {
                for l in lines {
                    stroke(mesh, l, *width, colour(*c), feather);
                }
            }
            Prim::Disc { centre, radius, colour: c } => disc(mesh, pos(*centre), *radius, colour(*c), feather),
            Prim::Square { centre, half, colour: c } => {
                let r = egui::Rect::from_center_size(pos(*centre), egui::vec2(2.0 * half, 2.0 * half));
                mesh.add_colored_rect(r, colour(*c));
            }
            Prim::Triangles { points, colours, indices } => {
                let base = mesh.vertices.len() as u32;
                mesh.vertices.extend(points.iter().zip(colours).map(|(p, c)| egui::epaint::Vertex {
                    pos: pos(*p),
                    uv: egui::epaint::WHITE_UV,
                    color: colour(*c),
                }));
                mesh.indices.extend(indices.iter().map(|i| base + i));
            }
        }
    }
    painter.add(egui::Shape::Mesh(buffer.clone()));
}

/// A polyline as a strip across it: transparent, opaque, transparent for hairlines (width ≤ 1.5 pixels),
/// transparent, opaque, opaque, transparent for wider strokes.
fn stroke(mesh: &mut egui::Mesh, points: &[[f32; 2]], width: f32, c: egui::Color32, feather: f32) {
    if points.len() < 2 {
        return;
    }
    let clear = egui::Color32::TRANSPARENT;
    let h = 0.5 * width;
    let profile: &[(f32, egui::Color32)] = if width <= 1.5 {
        &[(h + feather, clear), (0.0, c), (-h - feather, clear)]
    } else {
        &[(h + 0.5 * feather, clear), (h - 0.5 * feather, c), (0.5 * feather - h, c), (-h - 0.5 * feather, clear)]
    };
    let k = profile.len() as u32;
    let base = mesh.vertices.len() as u32;
    let mut normal = egui::vec2(0.0, 1.0);
    for i in 0..points.len() {
        let (a, b) = (pos(points[i.saturating_sub(1)]), pos(points[(i + 1).min(points.len() - 1)]));
        let t = b - a;
        if t.length_sq() > 0.0 {
            let t = t.normalized();
            normal = egui::vec2(-t.y, t.x);
        }
        let p = pos(points[i]);
        for (off, col) in profile {
            mesh.vertices.push(egui::epaint::Vertex {
                pos: p + normal * *off,
                uv: egui::epaint::WHITE_UV,
                color: *col,
            });
        }
    }
    for i in 0..points.len() as u32 - 1 {
        let (a, b) = (base + k * i, base + k * (i + 1));
        for j in 0..k - 1 {
            mesh.add_triangle(a + j, a + j + 1, b + j);
            mesh.add_triangle(a + j + 1, b + j + 1, b + j);
        }
    }
}

/// A filled disc: a fan of twelve triangles and a feathered rim.
fn disc(mesh: &mut egui::Mesh, centre: Pos2, r: f32, c: egui::Color32, feather: f32) {
    const N: u32 = 12;
    let base = mesh.vertices.len() as u32;
    let v = |p: Pos2, color| egui::epaint::Vertex { pos: p, uv: egui::epaint::WHITE_UV, color };
    mesh.vertices.push(v(centre, c));
    for k in 0..N {
        let a = std::f32::consts::TAU * k as f32 / N as f32;
        let d = egui::vec2(a.cos(), a.sin());
        mesh.vertices.push(v(centre + d * r, c));
        mesh.vertices.push(v(centre + d * (r + feather), egui::Color32::TRANSPARENT));
    }
    for k in 0..N {
        let (i, j) = (base + 1 + 2 * k, base + 1 + 2 * ((k + 1) % N));
        mesh.add_triangle(base, i, j);
        mesh.add_triangle(i, i + 1, j);
        mesh.add_triangle(i + 1, j + 1, j);
    }
}

use crate::scene::Scene;
