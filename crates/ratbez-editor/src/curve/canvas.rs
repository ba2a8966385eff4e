//! The canvas: pointer interaction (hover, select, drag points, weight handles and two-parameter markers,
//! box selection, pan, zoom, context menu) turned into [`CurveAction`]s, and the painting of the
//! [`super::scene`]. Primary drag on empty space draws a selection box; secondary or middle drag pans.

use egui::{Pos2, Sense};
use ratbez_core::curve::ParamCurve;
use ratbez_core::document::{At, CriterionName, FairingSpec};

use super::scene;
use super::view::View;
use super::{Command, CurveAction, CurveWorkspace, PointId, Tool};
use crate::render::paint::pos;
use crate::session::{EditorDocument, Session};
use crate::workspace::Out;

pub use super::view::PICK;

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

fn screen(view: &View, p: [f64; 3]) -> Pos2 {
    let s = view.to_screen(p);
    egui::pos2(s[0] as f32, s[1] as f32)
}

/// The control point nearest to `at` within `radius` pixels.
pub fn nearest_point(doc: &EditorDocument, view: &View, at: Pos2, radius: f32) -> Option<PointId> {
    doc.point_ids()
        .filter_map(|id| Some((screen(view, doc.point(id)?).distance(at), id)))
        .filter(|(d, _)| *d <= radius)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, id)| id)
}

/// The weight handle under `at` (curves without a criterion only).
fn weight_handle_at(doc: &EditorDocument, view: &View, at: Pos2) -> Option<PointId> {
    doc.point_ids()
        .filter(|id| doc.document().curves[id.curve].fairing.is_none())
        .filter_map(|id| {
            let s = screen(view, doc.point(id)?);
            Some((pos(scene::weight_handle([s.x, s.y])).distance(at), id))
        })
        .filter(|(d, _)| *d <= 6.0)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, id)| id)
}

/// The two-parameter marker under `at`: (curve, segment, 0 for a / 1 for b).
fn marker_at(s: &Session, view: &View, at: Pos2) -> Option<(usize, usize, usize)> {
    for (ci, c) in s.doc.document().curves.iter().enumerate() {
        let Some(f) = c.fairing.as_ref().filter(|f| f.criterion == CriterionName::Stiffness) else { continue };
        for (si, seg) in s.geometry().segments(ci) {
            if let Some(ms) = scene::param_markers(seg, f.at()) {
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
fn nearest_parameter(s: &Session, view: &View, ci: usize, si: usize, at: Pos2) -> Option<f64> {
    let seg = s.geometry().segment(ci, si)?;
    (1..200)
        .map(|k| k as f64 / 200.0)
        .map(|t| (screen(view, seg.eval(t).to_array()).distance(at), t))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, t)| t)
}

/// The canvas of one frame.
pub fn canvas(ws: &mut CurveWorkspace, s: &Session, ui: &mut egui::Ui, out: &mut Out<CurveAction>) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
    let rect = response.rect;
    // The automatic projection is chosen when the view is fitted, not every frame.
    let axes = ws.axes.or(ws.view.map(|v| v.axes)).unwrap_or_else(|| scene::best_axes(s.doc.document()));
    let mut view = match ws.view {
        Some(v) if v.axes == axes => v,
        _ => fit_view(s, axes, rect),
    };
    // The drawing stays put when the canvas' top-left corner moves (a panel resized).
    if let Some(old) = ws.canvas_min.filter(|_| ws.view.is_some_and(|v| v.axes == axes)) {
        view.origin[0] += (rect.min.x - old.x) as f64;
        view.origin[1] += (rect.min.y - old.y) as f64;
    }
    ws.canvas_min = Some(rect.min);
    let hover_pos = response.hover_pos();
    let scroll = ui.input(|i| i.smooth_scroll_delta.y);
    if let (true, Some(p)) = (scroll != 0.0, hover_pos) {
        view.zoom_about([p.x as f64, p.y as f64], (scroll as f64 * 0.002).exp());
    }
    ws.marks.hover = hover_pos.and_then(|p| nearest_point(&s.doc, &view, p, PICK));
    ws.marks.on_curve = match (ws.marks.hover, hover_pos) {
        (None, Some(p)) => super::select::point_on_curve(s, &ws.cache, &view, p, PICK),
        _ => None,
    };
    let shift = ui.input(|i| i.modifiers.shift);
    let pen = ws.tool == Tool::Pen;
    if pen {
        super::pen::input(ws, s, ui, &response, &view, out);
    } else {
        ws.marks.pen = None;
    }

    if response.drag_started_by(egui::PointerButton::Primary) && !pen {
        // Hit-test where the button went down, not where the drag was recognised.
        if let Some(p) = ui.input(|i| i.pointer.press_origin()).or(response.interact_pointer_pos()) {
            ws.drag = start_drag(ws, s, &view, p, shift);
            if matches!(ws.drag, Some(DragState::Points { .. } | DragState::Weight { .. } | DragState::Marker { .. })) {
                out.push(CurveAction::BeginDrag);
            }
        }
    } else if response.drag_started_by(egui::PointerButton::Secondary)
        || response.drag_started_by(egui::PointerButton::Middle)
    {
        ws.drag = Some(DragState::Pan);
    }
    if response.dragged() {
        if let Some(p) = response.interact_pointer_pos() {
            drag_moved(ws, s, &mut view, (p, response.drag_delta()), out);
        }
    }
    if response.drag_stopped() {
        drag_stopped(ws, s, &view, shift, out);
    }
    if response.clicked() && !pen {
        clicked(ws, s, &view, hover_pos, shift);
    }
    let target = ws.marks.hover.or_else(|| ws.marks.selection.iter().next().copied());
    response.context_menu(|ui| context_menu(s, ui, target, out));
    ws.view = Some(view);

    let rect_px = [[rect.min.x, rect.min.y], [rect.width(), rect.height()]];
    let drawn = scene::build(s, &view, &ws.display, (&ws.marks, &ws.outcomes), &mut ws.cache, rect_px);
    ws.painted.paint(&painter.with_clip_rect(rect), drawn, None);
    if let Some(r) = ws.cache.colour_range {
        let label = ws.display.offset.map_or("curvature κ", |k| k.label());
        let colour = |v: f64| crate::render::palette::to_rgba(crate::render::palette::colour(v, r, false), 1.0);
        crate::render::legend::legend(ui, rect, r, label, colour);
    }
    if let Some(p) = hover_pos {
        joint_tooltip(ws, s, ui, &view, p);
        curvature_tooltip(ws, s, ui, p);
    }
}

/// A drag moved to `p` (by `delta` since the last frame): the dragged points, weight or marker follow it,
/// or the view pans, or the selection band grows.
fn drag_moved(
    ws: &mut CurveWorkspace,
    s: &Session,
    view: &mut View,
    (p, delta): (egui::Pos2, egui::Vec2),
    out: &mut Out<CurveAction>,
) {
    match ws.drag.clone() {
        Some(DragState::Points { ids, press, starts }) => {
            let now = view.to_model([p.x as f64, p.y as f64], press);
            let grabbed = [0, 1, 2].map(|k| starts[0][k] + now[k] - press[k]);
            let to = view.snapped(ws.snap, grabbed);
            let d = [0, 1, 2].map(|k| to[k] - starts[0][k]);
            let moves: Vec<(PointId, [f64; 3])> =
                ids.iter().zip(&starts).map(|(id, s)| (*id, [s[0] + d[0], s[1] + d[1], s[2] + d[2]])).collect();
            let mut curves: Vec<usize> = ids.iter().map(|i| i.curve).collect();
            curves.dedup();
            for c in curves {
                out.push(CurveAction::DragPoints(moves.iter().filter(|m| m.0.curve == c).cloned().collect()));
            }
        }
        Some(DragState::Weight { id, start, press_y }) => {
            let w = start * (-(p.y - press_y) as f64 / 60.0).exp();
            out.push(CurveAction::DragWeight(id, w));
        }
        Some(DragState::Marker { curve, segment, which }) => {
            if let Some(t) = nearest_parameter(s, view, curve, segment, p) {
                if let Some(spec) = moved_marker(s, curve, which, t) {
                    out.push(CurveAction::SetCriterion { curve, spec: Some(spec) });
                }
            }
        }
        Some(DragState::Pan) => {
            let d = delta;
            view.pan([d.x as f64, d.y as f64]);
        }
        Some(DragState::Band { start }) => ws.marks.rubber_band = Some([[start.x, start.y], [p.x, p.y]]),
        None => {}
    }
}

/// A drag ended: a band selects the points inside it (adding to the selection with Shift), a drag of the
/// document ends its undo step.
fn drag_stopped(ws: &mut CurveWorkspace, s: &Session, view: &View, shift: bool, out: &mut Out<CurveAction>) {
    match ws.drag.clone() {
        Some(DragState::Band { .. }) => {
            if let Some([a, b]) = ws.marks.rubber_band.take() {
                let r = egui::Rect::from_two_pos(pos(a), pos(b));
                if !shift {
                    ws.marks.selection.clear();
                }
                let inside: Vec<PointId> = s
                    .doc
                    .point_ids()
                    .filter(|id| s.doc.point(*id).is_some_and(|q| r.contains(screen(view, q))))
                    .collect();
                ws.marks.selection.extend(inside);
            }
            ws.drag = None;
        }
        Some(DragState::Pan) | None => ws.drag = None,
        Some(_) => out.push(CurveAction::EndDrag),
    }
}

/// A click: on a point it selects the point (toggles it with Shift), on a curve the whole curve.
fn clicked(ws: &mut CurveWorkspace, s: &Session, view: &View, hover_pos: Option<egui::Pos2>, shift: bool) {
    match hover_pos.and_then(|p| nearest_point(&s.doc, view, p, PICK)) {
        Some(id) => {
            ws.marks.curve = None;
            ws.active_curve = id.curve;
            if shift {
                if !ws.marks.selection.remove(&id) {
                    ws.marks.selection.insert(id);
                }
            } else {
                ws.marks.selection = [id].into();
            }
        }
        None => {
            if !shift {
                ws.marks.selection.clear();
            }
            // A click on a curve (not a point) selects it whole.
            ws.marks.curve = hover_pos.and_then(|p| super::select::curve_at(s, &ws.cache, view, p, PICK));
            if let Some(c) = ws.marks.curve {
                ws.active_curve = c;
            }
        }
    }
}

fn fit_view(s: &Session, axes: (usize, usize), rect: egui::Rect) -> View {
    let (lo, hi) = scene::model_box(s.doc.document(), axes).unwrap_or(([-1.0, -1.0], [1.0, 1.0]));
    View::fit(axes, lo, hi, [rect.left() as f64, rect.top() as f64], rect.width() as f64, rect.height() as f64, 40.0)
}

fn start_drag(ws: &mut CurveWorkspace, s: &Session, view: &View, p: Pos2, shift: bool) -> Option<DragState> {
    if let Some(id) = weight_handle_at(&s.doc, view, p) {
        let w = s.doc.document().curves[id.curve].segments[id.segment].weights[id.index];
        return Some(DragState::Weight { id, start: w, press_y: p.y });
    }
    if let Some((curve, segment, which)) = marker_at(s, view, p) {
        return Some(DragState::Marker { curve, segment, which });
    }
    if let Some(id) = nearest_point(&s.doc, view, p, PICK) {
        ws.active_curve = id.curve;
        if !ws.marks.selection.contains(&id) {
            if !shift {
                ws.marks.selection.clear();
            }
            ws.marks.selection.insert(id);
        }
        // The grabbed point first; junction twins are moved by the model, not twice here.
        let mut ids = vec![id];
        for q in &ws.marks.selection {
            if *q != id && !s.doc.coincident(id).contains(q) {
                ids.push(*q);
            }
        }
        let starts: Vec<[f64; 3]> = ids.iter().filter_map(|i| s.doc.point(*i)).collect();
        let press = view.to_model([p.x as f64, p.y as f64], starts[0]);
        return Some(DragState::Points { press, ids, starts });
    }
    // A drag on the selected curve moves all of it.
    if let Some(c) = ws.marks.curve.filter(|c| super::select::curve_at(s, &ws.cache, view, p, PICK) == Some(*c)) {
        let ids = super::select::curve_points(s, c);
        let starts: Vec<[f64; 3]> = ids.iter().filter_map(|i| s.doc.point(*i)).collect();
        if let Some(first) = starts.first() {
            let press = view.to_model([p.x as f64, p.y as f64], *first);
            return Some(DragState::Points { press, ids, starts });
        }
    }
    Some(DragState::Band { start: p })
}

/// The curve's spec with marker `which` moved to `t` (kept inside (0, 1) and apart from the other one).
fn moved_marker(s: &Session, curve: usize, which: usize, t: f64) -> Option<FairingSpec> {
    let spec = s.doc.document().curves.get(curve)?.fairing.clone()?;
    let At::Params(a, b) = spec.at() else { return None };
    let gap = 0.02;
    let (a, b) = if which == 0 { (t.clamp(gap, b - gap), b) } else { (a, t.clamp(a + gap, 1.0 - gap)) };
    Some(FairingSpec { at: Some(At::Params(a, b)), ..spec })
}

fn context_menu(session: &Session, ui: &mut egui::Ui, target: Option<PointId>, out: &mut Out<CurveAction>) {
    let Some(id) = target else {
        ui.label("right-click a control point for segment edits");
        return;
    };
    let (c, s) = (id.curve, id.segment);
    let closed = session.doc.document().curves[c].closed;
    let mut chosen = None;
    ui.label(format!("curve {c}, segment {s}, point {}", id.index));
    if ui.button("Insert point after").clicked() {
        let n = session.doc.document().curves[c].segments[s].points.len();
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
        out.push(CurveAction::Edit(cmd));
        ui.close();
    }
}

/// κ and the radius of curvature at the curve point under the pointer (with the osculating circle on).
fn curvature_tooltip(ws: &CurveWorkspace, s: &Session, ui: &egui::Ui, p: Pos2) {
    let Some((ci, si, t)) = ws.marks.on_curve.filter(|_| ws.display.osculating) else { return };
    let Some(seg) = s.geometry().segment(ci, si) else { return };
    let k = seg.curvature(t);
    let radius = if k > 0.0 { format!("{:.6}", 1.0 / k) } else { "∞".into() };
    let text = format!("curve {ci}, segment {si}, t = {t:.3}: κ = {k:.6}, radius {radius}");
    egui::Tooltip::always_open(
        ui.ctx().clone(),
        ui.layer_id(),
        egui::Id::unique("curvature"),
        p + egui::vec2(12.0, 12.0),
    )
    .show(|ui| ui.label(text));
}

fn joint_tooltip(ws: &mut CurveWorkspace, s: &Session, ui: &egui::Ui, view: &View, p: Pos2) {
    if !ws.display.joints || ws.marks.hover.is_some() {
        return;
    }
    let joints = ws.cache.joints(s);
    let unreachable = ws.cache.unreachable(s).to_vec();
    for (ci, js) in joints.iter().enumerate() {
        for j in js {
            let Some(q) = s.geometry().segment(ci, j.index).and_then(|seg| seg.points().last()) else { continue };
            if screen(view, q.to_array()).distance(p) <= 6.0 {
                let mut text = scene::joint_summary(j);
                if let Some(Some(why)) = unreachable.get(ci).and_then(|u| u.get(j.index)) {
                    text.push_str(&format!("\nG2 not reachable by weights: {why}"));
                }
                egui::Tooltip::always_open(ui.ctx().clone(), ui.layer_id(), egui::Id::unique("joint"), p)
                    .show(|ui| ui.label(text));
                return;
            }
        }
    }
}
