//! Live re-fairing: after an edit, only the segments it touched are faired again, warm-started from their
//! current weights with a fixed iteration budget per frame (the library does the work; nothing is
//! re-implemented here).

use ratbez_core::document::{curve_path, CriterionName, FairingSpec};
use ratbez_opt::{fair_curve, fair_segment, SegmentReport, SolveOptions};

use crate::model::{Command, EditorDocument};

/// Newton iterations per segment per frame while dragging.
pub const FRAME_BUDGET: u64 = 8;

/// What a re-fair did to one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Refaired {
    pub curve: usize,
    pub segment: usize,
    pub report: SegmentReport,
}

/// Re-fair `segments` of `curve` with the curve's criterion (nothing without one). Segments that reach a
/// verified local minimum get the new weights; the others keep theirs and are returned with their report so
/// the status bar can show them. `bending` is a closed form over the whole chain and re-fairs all segments.
pub fn refair(
    doc: &mut EditorDocument,
    curve: usize,
    segments: &[usize],
    budget: u64,
) -> Result<Vec<Refaired>, String> {
    let Some(c) = doc.document().curves.get(curve) else { return Err("no such curve".into()) };
    let Some(spec) = c.fairing.clone() else { return Ok(Vec::new()) };
    let what = curve_path(curve, c);
    let composite = doc.document().composite(curve).map_err(|e| e.to_string())?;
    let opts = SolveOptions { max_iters: budget, ..Default::default() };
    let reports: Vec<(usize, SegmentReport)> = if spec.criterion == CriterionName::Bending {
        fair_curve(&composite, &spec, &opts, &what).map_err(|e| e.to_string())?.into_iter().enumerate().collect()
    } else {
        segments
            .iter()
            .map(|&s| {
                let seg = composite.segments().get(s).ok_or("no such segment")?;
                fair_segment(seg, &spec, &opts, &format!("{what}.segments[{s}]"))
                    .map(|r| (s, r))
                    .map_err(|e| e.to_string())
            })
            .collect::<Result<_, String>>()?
    };
    let mut out = Vec::new();
    for (s, r) in reports {
        if r.converged && r.local_minimum {
            doc.apply(&Command::SetWeights { curve, segment: s, weights: r.weights.clone() })?;
        }
        out.push(Refaired { curve, segment: s, report: r });
    }
    Ok(out)
}

/// The segments a moved point touches.
pub fn touched_segments(doc: &EditorDocument, id: crate::model::PointId) -> Vec<usize> {
    let mut s: Vec<usize> = doc.coincident(id).iter().map(|p| p.segment).collect();
    s.sort_unstable();
    s.dedup();
    s
}

/// The default criterion offered by the editor's fairing switch.
pub fn default_spec() -> FairingSpec {
    FairingSpec::new(CriterionName::Stiffness)
}
