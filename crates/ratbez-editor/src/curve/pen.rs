//! The pen: clicks on the canvas place control points; a segment of the chosen degree completes after
//! n + 1 points and the next one starts at its end, its first inner point on the previous tangent (a G1
//! joint) unless the joints are free (Shift makes a joint G1 either way). Clicking the curve's first point
//! closes it, Enter or a double-click finishes, Escape drops the unfinished segment, Backspace removes the
//! last placed point. Each completed segment is one undo step and is faired with the curve's criterion.

use ratbez_core::document::{CurveDoc, SegmentDoc};
use ratbez_core::DVec3;

use super::refair::{default_spec, refair, FRAME_BUDGET, FULL_BUDGET};
use super::structure::point_of;
use super::view::View;
use super::{Command, CurveAction, CurveWorkspace};
use crate::session::{Session, Status};
use crate::workspace::Out;

/// The pen's settings and the curve being drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Pen {
    /// The degree of the segments drawn.
    pub degree: usize,
    /// Joints on the previous tangent (G1); otherwise free (Shift makes one G1).
    pub g1: bool,
    /// The drawing in progress.
    pub drawing: Option<Drawing>,
}

impl Default for Pen {
    fn default() -> Self {
        Pen { degree: 3, g1: true, drawing: None }
    }
}

/// A curve being drawn: its index once its first segment is complete, and the points of the unfinished
/// segment (the first is the curve's end once there is a curve).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Drawing {
    /// The curve in the document, once it has a segment.
    pub curve: Option<usize>,
    /// The placed points of the unfinished segment.
    pub points: Vec<[f64; 3]>,
}

/// What the pen asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum PenAction {
    /// Place a point (`shift`: make this joint G1 even with free joints).
    Place { at: [f64; 3], shift: bool },
    /// End the unfinished segment at the curve's first point and close the curve.
    Close,
    /// Keep what is drawn (the unfinished segment too, when it has two points or more) and stop.
    Finish,
    /// Drop the unfinished segment and stop.
    Cancel,
    /// Remove the last placed point.
    Backspace,
}

/// The pen's part of a canvas frame: clicks, double-clicks and keys become [`PenAction`]s; the rubber
/// band (the unfinished segment through the pointer) is left in the marks for the scene.
pub fn input(
    ws: &mut CurveWorkspace,
    s: &Session,
    ui: &egui::Ui,
    response: &egui::Response,
    view: &View,
    out: &mut Out<CurveAction>,
) {
    let at = |p: egui::Pos2| view.snapped(ws.snap, view.to_model([p.x as f64, p.y as f64], [0.0; 3]));
    let pointer = response.hover_pos().map(at);
    if response.double_clicked() {
        out.push(CurveAction::Pen(PenAction::Finish));
    } else if response.clicked() {
        if let Some(p) = response.interact_pointer_pos() {
            let shift = ui.input(|i| i.modifiers.shift);
            let closing = first_point(ws, s).is_some_and(|q| {
                let sq = view.to_screen(q);
                egui::pos2(sq[0] as f32, sq[1] as f32).distance(p) <= super::view::PICK
            });
            out.push(CurveAction::Pen(if closing { PenAction::Close } else { PenAction::Place { at: at(p), shift } }));
        }
    }
    ws.marks.pen = ws.pen.drawing.as_ref().map(|d| {
        let mut pts = d.points.clone();
        pts.extend(pointer.map(|p| joint_point(ws, s, d, p, ui.input(|i| i.modifiers.shift))));
        pts
    });
}

/// The first point of the curve being drawn (what a click closes on): the curve's first point, or the
/// unfinished first segment's once it has two points.
fn first_point(ws: &CurveWorkspace, s: &Session) -> Option<[f64; 3]> {
    let d = ws.pen.drawing.as_ref()?;
    match d.curve {
        Some(c) => s.doc.document().curves.get(c)?.segments.first()?.points.first().map(|p| point_of(p)),
        None if d.points.len() >= 2 => d.points.first().copied(),
        None => None,
    }
}

/// Where a point placed at `at` goes: on the previous tangent when it is the first inner point of a G1 joint.
fn joint_point(ws: &CurveWorkspace, s: &Session, d: &Drawing, at: [f64; 3], shift: bool) -> [f64; 3] {
    let (Some(c), 1) = (d.curve, d.points.len()) else { return at };
    if !(ws.pen.g1 || shift) {
        return at;
    }
    let Some(last) = s.geometry().segments(c).last().map(|(_, seg)| seg.clone()) else { return at };
    let n = last.degree();
    let pts = last.points();
    let dir = (pts[n] - pts[n - 1]).normalize_or_zero();
    if dir == DVec3::ZERO {
        return at;
    }
    let end = pts[n];
    let along = (DVec3::from_array(at) - end).dot(dir).max(1e-9 * (1.0 + end.length()));
    (end + dir * along).to_array()
}

/// Apply a pen action.
pub fn apply(ws: &mut CurveWorkspace, s: &mut Session, a: PenAction) {
    match a {
        PenAction::Place { at, shift } => place(ws, s, at, shift),
        PenAction::Close => close(ws, s),
        PenAction::Finish => finish(ws, s),
        PenAction::Cancel => ws.pen.drawing = None,
        PenAction::Backspace => {
            if let Some(d) = ws.pen.drawing.as_mut() {
                let keep = usize::from(d.curve.is_some());
                if d.points.len() > keep {
                    d.points.pop();
                }
                if d.curve.is_none() && d.points.is_empty() {
                    ws.pen.drawing = None;
                }
            }
        }
    }
}

fn place(ws: &mut CurveWorkspace, s: &mut Session, at: [f64; 3], shift: bool) {
    if !at.iter().all(|v| v.is_finite()) {
        return;
    }
    let drawing = ws.pen.drawing.take().unwrap_or_default();
    let p = joint_point(ws, s, &drawing, at, shift);
    let mut d = drawing;
    d.points.push(p);
    ws.pen.drawing = Some(d);
    if ws.pen.drawing.as_ref().is_some_and(|d| d.points.len() > ws.pen.degree) {
        commit(ws, s, FRAME_BUDGET);
    }
}

/// Turn the unfinished segment into the curve's next segment (the first one makes the curve), faired
/// within `budget`; the next segment starts at its end.
fn commit(ws: &mut CurveWorkspace, s: &mut Session, budget: u64) -> Option<usize> {
    let d = ws.pen.drawing.as_mut()?;
    if d.points.len() < 2 {
        return d.curve;
    }
    let points = std::mem::take(&mut d.points);
    let end = *points.last().expect("two points or more");
    // The segment and its fairing are one undo step.
    s.doc.begin_group();
    let result = match d.curve {
        // Appended on the fast path (validated on the new segment); where the criterion's fixed weights do
        // not fit the new degree, the whole-curve command adjusts them.
        Some(c) => super::structure::next_segment(&s.doc.document().curves[c], &points[1..])
            .and_then(|seg| s.doc.append_segment(c, seg))
            .or_else(|_| s.doc.apply(&Command::AddSegment { curve: c, points: points[1..].to_vec() }))
            .map(|()| c),
        None => {
            let planar = points.iter().all(|p| p[2] == 0.0);
            let coords = |p: &[f64; 3]| if planar { vec![p[0], p[1]] } else { p.to_vec() };
            let name = format!("curve {}", s.doc.document().curves.len() + 1);
            let segment = SegmentDoc {
                weights: vec![1.0; points.len()],
                points: points.iter().map(coords).collect(),
                interval: None,
            };
            s.doc.add(CurveDoc {
                name,
                closed: false,
                segments: vec![segment],
                bspline: None,
                fairing: Some(default_spec()),
                layer: None,
            })
        }
    };
    let committed = match result {
        Ok(c) => {
            let last = s.doc.document().curves[c].segments.len() - 1;
            if let Err(e) = refair(&mut s.doc, c, &[last], budget) {
                s.status = Status::error(format!("fairing failed: {e}"));
            }
            Some(c)
        }
        Err(e) => {
            s.status = Status::error(format!("segment refused: {e}"));
            None
        }
    };
    s.doc.end_group();
    let d = ws.pen.drawing.as_mut()?;
    match committed {
        Some(c) => {
            d.curve = Some(c);
            d.points = vec![end];
            ws.active_curve = c;
        }
        // The points stay placed: nothing of the document changed.
        None => d.points = points,
    }
    committed
}

fn close(ws: &mut CurveWorkspace, s: &mut Session) {
    let Some(d) = ws.pen.drawing.clone() else { return };
    s.doc.begin_group();
    let curve = match d.curve {
        Some(c) => {
            let first = s.doc.document().curves[c].segments[0].points[0].clone();
            if d.points.len() >= 2 {
                ws.pen.drawing.as_mut().expect("drawing").points.push(point_of(&first));
                commit(ws, s, FULL_BUDGET);
            }
            Some(c)
        }
        None => {
            let first = d.points[0];
            ws.pen.drawing.as_mut().expect("drawing").points.push(first);
            commit(ws, s, FULL_BUDGET)
        }
    };
    if let Some(c) = curve {
        match s.doc.apply(&Command::SetClosed { curve: c, closed: true }) {
            Ok(()) => {
                let n = s.doc.document().curves[c].segments.len();
                let _ = refair(&mut s.doc, c, &(0..n).collect::<Vec<_>>(), FULL_BUDGET);
                s.status = Status::info("closed the curve");
            }
            Err(e) => s.status = Status::error(format!("not closed: {e}")),
        }
    }
    s.doc.end_group();
    ws.pen.drawing = None;
}

fn finish(ws: &mut CurveWorkspace, s: &mut Session) {
    if let Some(c) = commit(ws, s, FULL_BUDGET) {
        let n = s.doc.document().curves[c].segments.len();
        s.status = Status::info(format!("drew {n} segment(s)"));
    }
    ws.pen.drawing = None;
}
