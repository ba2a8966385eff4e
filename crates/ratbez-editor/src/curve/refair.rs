//! Live re-fairing: after an edit, only the segments it touched are faired again, warm-started from their
//! current weights with a fixed iteration budget per frame (the library does the work; nothing is
//! re-implemented here).

use std::time::Duration;

use web_time::Instant;

use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{curve_path, Continuity, CriterionName, FairingSpec};
use ratbez_opt::curve::{refair_segments_g2_within, WINDOW_TOLERANCE};
use ratbez_opt::{fair_curve_with, fair_segment_with, FairingReport, Outcome, SolveOptions};

use super::commands::{Command, PointId};
use crate::session::{EditorDocument, Geometry};

/// Newton iterations per segment per frame while dragging.
pub const FRAME_BUDGET: u64 = 8;

pub use crate::session::FULL_BUDGET;

/// What a re-fair did to one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Refaired {
    pub curve: usize,
    pub segment: usize,
    pub report: FairingReport,
    /// Wall time of this segment's solve.
    pub time: Duration,
    /// A G2 drag frame's unfinished iterate, taken for the frame (every joint G2 already, the minimum not
    /// yet reached): the next frame continues from it and the release solves in full.
    pub interim: bool,
}

impl Refaired {
    /// A verified local minimum (the weights were taken).
    pub fn ok(&self) -> bool {
        self.report.converged() && self.report.local_minimum()
    }
}

/// Window tolerance of a G2 re-fair within a frame's budget (a drag event): the window's edges may move by
/// this much in log-weight; the re-fair at the drag's end uses the library's exact [`WINDOW_TOLERANCE`].
pub const DRAG_WINDOW_TOLERANCE: f64 = 1e-5;

/// Re-fair `segments` of `curve` with the curve's criterion (nothing without one). Segments that reach a
/// verified local minimum get the new weights; the others keep theirs and are returned with their report so
/// the status bar can show them. `bending` is a closed form over the whole chain and re-fairs all segments.
pub fn refair(
    doc: &mut EditorDocument,
    curve: usize,
    segments: &[usize],
    budget: u64,
) -> Result<Vec<Refaired>, String> {
    refair_with(doc, None, curve, segments, budget)
}

/// [`refair`] reading the curve's segments from `geometry` where it holds all of them (validated for the
/// document's current revision), instead of validating the whole curve again.
pub fn refair_with(
    doc: &mut EditorDocument,
    geometry: Option<&Geometry>,
    curve: usize,
    segments: &[usize],
    budget: u64,
) -> Result<Vec<Refaired>, String> {
    let Some(c) = doc.document().curves.get(curve) else { return Err(format!("no curve {curve}")) };
    let Some(spec) = c.fairing.clone() else { return Ok(Vec::new()) };
    let what = curve_path(curve, c);
    let opts = SolveOptions { max_iters: budget, ..Default::default() };
    let mut reports: Vec<(usize, FairingReport, Duration)> = Vec::new();
    let mut interim = false;
    let g2 = spec.continuity() == Continuity::G2;
    // `bending` (a closed form over the chain) and a G2 fair of every segment re-fair the whole curve; a G2
    // re-fair after an edit solves a window around the edited segments (the rest stays at the last result).
    if spec.criterion == CriterionName::Bending || (g2 && segments.len() >= c.segments.len()) {
        let t0 = Instant::now();
        let composite = c.to_composite(&what).map_err(|e| e.to_string())?;
        let r = fair_curve_with(&composite, &spec, &opts, &what).map_err(|e| e.to_string())?;
        let each = t0.elapsed() / r.len().max(1) as u32;
        reports.extend(r.into_iter().enumerate().map(|(s, r)| (s, r, each)));
    } else if g2 {
        let t0 = Instant::now();
        let tolerance = if budget < FULL_BUDGET { DRAG_WINDOW_TOLERANCE } else { WINDOW_TOLERANCE };
        // The session's validated segments by reference (the window checks its own junctions); the whole
        // curve is validated only where the geometry does not hold it.
        let cached: Option<Vec<&RationalBezier>> = geometry
            .map(|g| g.segments(curve).map(|(_, s)| s).collect::<Vec<_>>())
            .filter(|s| s.len() == c.segments.len());
        let owned;
        let segs = match cached {
            Some(segs) => segs,
            None => {
                owned = c.to_composite(&what).map_err(|e| e.to_string())?;
                owned.segments().iter().collect()
            }
        };
        let w = refair_segments_g2_within(&segs, c.closed, &spec, segments, &opts, &what, tolerance)
            .map_err(|e| e.to_string())?;
        let each = t0.elapsed() / w.report.segments.len().max(1) as u32;
        let n = c.segments.len();
        // A drag frame whose window ran out of its iteration budget once G2 held again at every joint (the
        // SQP restores the conditions in its first steps, then descends) keeps its iterate: the next
        // frame starts from there instead of from the old weights, so a fast drag catches up within a few
        // frames rather than stalling; the segments stay reported as short of a minimum.
        interim = budget < FULL_BUDGET
            && w.report.segments.iter().all(|r| r.converged() || r.outcome == Outcome::IterationBudget)
            && w.report.joints.iter().filter(|j| j.reachable).all(|j| {
                let [a, b] = j.curvature_after;
                (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300)
            });
        reports.extend(w.report.segments.into_iter().enumerate().map(|(i, r)| ((w.first + i) % n, r, each)));
    } else {
        for &s in segments {
            let t0 = Instant::now();
            let sp = what.segment(s);
            let seg = c.segments.get(s).ok_or_else(|| format!("no segment {s}"))?;
            let seg = seg.to_segment(s, &sp).map_err(|e| e.to_string())?;
            let r = fair_segment_with(&seg, &spec, &opts, &sp).map_err(|e| e.to_string())?;
            reports.push((s, r, t0.elapsed()));
        }
    }
    let mut out = Vec::new();
    // One undo step for the whole re-fair (inside a drag's group it joins the drag's): the first segment's
    // change saves the curve's tail from it once, instead of every segment saving the tail after it, which
    // made fairing a 10,000-segment curve quadratic (29 s).
    doc.begin_group();
    let applied = reports.into_iter().try_for_each(|(s, report, time)| {
        let r = Refaired {
            curve,
            segment: s,
            interim: interim && !(report.converged() && report.local_minimum()),
            report,
            time,
        };
        if r.ok() || r.interim {
            doc.apply(&Command::SetWeights { curve, segment: s, weights: r.report.weights.clone() })?;
        }
        out.push(r);
        Ok::<(), String>(())
    });
    doc.end_group();
    applied.map(|()| out)
}

/// Re-fair every segment of a curve with the full budget.
pub fn refair_all(doc: &mut EditorDocument, curve: usize) -> Result<Vec<Refaired>, String> {
    let n = doc.document().curves.get(curve).map_or(0, |c| c.segments.len());
    refair(doc, curve, &(0..n).collect::<Vec<_>>(), FULL_BUDGET)
}

/// The segments the moved points touch.
pub fn touched_segments(doc: &EditorDocument, ids: &[PointId]) -> Vec<usize> {
    let mut s: Vec<usize> = ids.iter().flat_map(|&id| doc.coincident(id)).map(|p| p.segment).collect();
    s.sort_unstable();
    s.dedup();
    s
}

/// The default criterion offered by the editor's fairing switch.
pub fn default_spec() -> FairingSpec {
    FairingSpec::new(CriterionName::Stiffness)
}
