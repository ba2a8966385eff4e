//! The curve workspace's actions applied to the session: every change goes through here (validation,
//! re-fairing of what an edit touched, undo grouping, the status message).

use std::time::Duration;

use web_time::Instant;

use super::canvas::DragState;
use super::refair::{refair_all, refair_with, touched_segments, Refaired, FRAME_BUDGET, FULL_BUDGET};
use super::{Command, CurveAction, CurveWorkspace, LastRefair, PointId, ViewChange};
use crate::session::{Session, Status};

/// Apply one action.
pub fn apply(ws: &mut CurveWorkspace, s: &mut Session, a: CurveAction) {
    match a {
        CurveAction::Edit(cmd) => edit(ws, s, cmd),
        CurveAction::BeginDrag => s.doc.begin_group(),
        CurveAction::DragPoints(moves) => drag_points(ws, s, moves),
        CurveAction::DragWeight(id, w) => {
            if let Err(e) = s.doc.apply(&Command::SetWeight { id, value: w }) {
                s.status = Status::error(format!("weight refused: {e}"));
            }
        }
        CurveAction::EndDrag => {
            if let Some(DragState::Points { ids, .. }) = ws.drag.take() {
                if let Some(c) = ids.first().map(|i| i.curve) {
                    let touched = touched_segments(&s.doc, &ids);
                    run_refair(ws, s, c, &touched, FULL_BUDGET);
                }
            }
            ws.drag = None;
            s.doc.end_group();
        }
        CurveAction::SetCriterion { curve, spec } => {
            s.doc.begin_group();
            match s.doc.apply(&Command::SetFairing { curve, spec }) {
                Ok(()) => refair_curve(ws, s, curve),
                Err(e) => s.status = Status::error(format!("criterion refused: {e}")),
            }
            s.doc.end_group();
        }
        CurveAction::MakeG2 { curve } => make_g2(s, curve),
        CurveAction::DeleteSelection => delete_selection(ws, s),
        CurveAction::View(ViewChange::Projection(axes)) => {
            ws.axes = axes;
            ws.view = None;
        }
        CurveAction::View(ViewChange::Grid(on)) => ws.display.grid = on,
        CurveAction::View(ViewChange::Snap(on)) => ws.snap = on,
        CurveAction::Pen(a) => super::pen::apply(ws, s, a),
        CurveAction::DeleteCurve(c) => match s.doc.delete::<ratbez_core::document::CurveDoc>(c) {
            Ok(()) => {
                ws.marks.curve = None;
                ws.pen.drawing = None;
                clamp_selection(ws, s);
                s.status = Status::info(format!("deleted curve {c}"));
            }
            Err(e) => s.status = Status::error(format!("not deleted: {e}")),
        },
        CurveAction::DuplicateCurve(c) => {
            // Moved by a tenth of the curve's extent, so the copy is seen beside the original.
            let (lo, hi) = super::scene::model_box(s.doc.document(), (0, 1)).unwrap_or(([0.0; 2], [1.0; 2]));
            let step = 0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
            match s.doc.duplicate::<ratbez_core::document::CurveDoc>(c, [step, -step, 0.0]) {
                Ok(i) => {
                    ws.marks.curve = Some(i);
                    ws.active_curve = i;
                    s.status = Status::info(format!("duplicated curve {c} as curve {i}"));
                }
                Err(e) => s.status = Status::error(format!("not duplicated: {e}")),
            }
        }
    }
}

fn edit(ws: &mut CurveWorkspace, s: &mut Session, cmd: Command) {
    let structural = cmd.is_structural();
    let curve = cmd.curve();
    s.doc.begin_group();
    match s.doc.apply(&cmd) {
        Ok(()) => match (structural, curve) {
            (true, Some(c)) => {
                clamp_selection(ws, s);
                refair_curve(ws, s, c);
            }
            _ => s.status = Status::info("done"),
        },
        Err(e) => s.status = Status::error(format!("refused (document unchanged): {e}")),
    }
    s.doc.end_group();
}

/// Re-fair all of a curve with the full budget and say what it reached.
fn refair_curve(ws: &mut CurveWorkspace, s: &mut Session, curve: usize) {
    let t0 = Instant::now();
    match refair_all(&mut s.doc, curve) {
        Ok(r) => report(ws, s, r, t0.elapsed()),
        Err(e) => s.status = Status::error(format!("fairing failed: {e}")),
    }
}

fn drag_points(ws: &mut CurveWorkspace, s: &mut Session, moves: Vec<(PointId, [f64; 3])>) {
    let Some(curve) = moves.first().map(|m| m.0.curve) else { return };
    let ids: Vec<PointId> = moves.iter().map(|m| m.0).collect();
    if let Err(e) = s.doc.apply(&Command::MovePoints { moves }) {
        s.status = Status::error(format!("move refused: {e}"));
        return;
    }
    let touched = touched_segments(&s.doc, &ids);
    run_refair(ws, s, curve, &touched, FRAME_BUDGET);
}

fn run_refair(ws: &mut CurveWorkspace, s: &mut Session, curve: usize, segments: &[usize], budget: u64) {
    let t0 = Instant::now();
    let (doc, geometry) = s.refreshed();
    match refair_with(doc, Some(geometry), curve, segments, budget) {
        Ok(r) if r.is_empty() => {}
        Ok(r) => report(ws, s, r, t0.elapsed()),
        Err(e) => s.status = Status::error(format!("fairing failed: {e}")),
    }
}

/// Apply `ratbez_opt::curve::make_g2` to a curve as one undo step, saying which joints it could not reach.
fn make_g2(s: &mut Session, curve: usize) {
    let doc = s.doc.document();
    let Some(c) = doc.curves.get(curve) else { return };
    let path = ratbez_core::document::curve_path(curve, c);
    let result = doc
        .composite(curve)
        .map_err(|e| e.to_string())
        .and_then(|comp| ratbez_opt::curve::make_g2(&comp, &path).map_err(|e| e.to_string()));
    let (weights, joints) = match result {
        Ok(r) => r,
        Err(e) => {
            s.status = Status::error(format!("make G2 failed: {e}"));
            return;
        }
    };
    s.doc.begin_group();
    for (segment, w) in weights.into_iter().enumerate() {
        if let Err(e) = s.doc.apply(&Command::SetWeights { curve, segment, weights: w }) {
            s.status = Status::error(format!("make G2 refused: {e}"));
            s.doc.end_group();
            return;
        }
    }
    s.doc.end_group();
    let missed: Vec<String> = joints
        .iter()
        .filter(|j| !j.reachable)
        .map(|j| format!("joint {}: {}", j.index, j.reason.clone().unwrap_or_default()))
        .collect();
    s.status = if missed.is_empty() {
        Status::info("every joint is G2")
    } else {
        Status::error(format!("G2 where weights can reach it; not at {}", missed.join("; ")))
    };
}

/// Keep the read-outs and say in the status bar what the solver reached.
fn report(ws: &mut CurveWorkspace, s: &mut Session, r: Vec<Refaired>, time: Duration) {
    let bad: Vec<String> = r
        .iter()
        .filter(|x| !x.ok() && !x.interim)
        .map(|x| {
            let why = x.report.outcome.as_str().replace('_', " ");
            format!("segment {}: {why} after {} iterations ({})", x.segment, x.report.iterations, x.report.termination)
        })
        .collect();
    let its: u64 = r.iter().map(|x| x.report.iterations).sum();
    let interim = r.iter().filter(|x| x.interim).count();
    s.status = if bad.is_empty() && interim > 0 {
        Status::info(format!(
            "re-faired {} segment(s): G2 holds; {interim} still descending to their minimum (the next frames or the release finish it)",
            r.len()
        ))
    } else if bad.is_empty() {
        Status::info(format!("re-faired {} segment(s): {its} iterations, {:.1} µs", r.len(), time.as_secs_f64() * 1e6))
    } else {
        Status::warn(format!("weights kept where the solver failed — {}", bad.join("; ")))
    };
    ws.outcomes.record(s.doc.document(), &r);
    ws.last_refair = LastRefair { segments: r, time, count: ws.last_refair.count + 1 };
}

fn delete_selection(ws: &mut CurveWorkspace, s: &mut Session) {
    let mut ids: Vec<PointId> = ws.marks.selection.iter().copied().collect();
    if ids.is_empty() {
        s.status = Status::info("select points to delete (click, shift-click or drag a box)");
        return;
    }
    // From the back, so indices stay valid; all in one undo step.
    ids.sort_by(|a, b| b.cmp(a));
    s.doc.begin_group();
    let mut errors = Vec::new();
    let mut curves = Vec::new();
    for id in ids {
        match s.doc.apply(&Command::DeletePoint { id }) {
            Ok(()) => curves.push(id.curve),
            Err(e) => errors.push(e),
        }
    }
    curves.dedup();
    for c in curves {
        let t0 = Instant::now();
        if let Ok(r) = refair_all(&mut s.doc, c) {
            report(ws, s, r, t0.elapsed());
        }
    }
    s.doc.end_group();
    ws.marks.selection.clear();
    if !errors.is_empty() {
        s.status = Status::error(format!("not deleted: {}", errors.join("; ")));
    }
}

/// Drop selected or hovered points that no longer exist.
pub fn clamp_selection(ws: &mut CurveWorkspace, s: &Session) {
    let doc = s.doc.document();
    let exists = |id: &PointId| {
        doc.curves.get(id.curve).and_then(|c| c.segments.get(id.segment)).is_some_and(|s| id.index < s.points.len())
    };
    ws.marks.selection.retain(exists);
    if ws.marks.hover.as_ref().is_some_and(|h| !exists(h)) {
        ws.marks.hover = None;
    }
    if ws.active_curve >= doc.curves.len() {
        ws.active_curve = 0;
    }
    if ws.marks.curve.is_some_and(|c| c >= doc.curves.len()) {
        ws.marks.curve = None;
    }
    if ws.pen.drawing.as_ref().and_then(|d| d.curve).is_some_and(|c| c >= doc.curves.len()) {
        ws.pen.drawing = None;
    }
}
