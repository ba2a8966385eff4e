//! What the last fair of each segment reached, kept for the weights panel (why a segment was left alone, which
//! weight rests on its bound) and the canvas (a ring around a control point whose weight is on its bound).
//! A kept report is shown only while the segment's weights are still the ones it reported: an undo or an
//! edit of the weights makes it stale, and it is then not shown.

use std::collections::BTreeMap;

use ratbez_core::document::Document;
use ratbez_opt::{FairingReport, Outcome, Side};

use super::refair::Refaired;
use super::PointId;

/// The last report of each segment, by (curve, segment).
#[derive(Debug, Clone, Default)]
pub struct Outcomes {
    by_segment: BTreeMap<(usize, usize), FairingReport>,
}

impl Outcomes {
    /// Keep the reports of a re-fair. A re-fair of every segment of a curve drops the curve's older reports
    /// first (segments may have been inserted or deleted).
    pub fn record(&mut self, doc: &Document, refaired: &[Refaired]) {
        let mut curves: Vec<usize> = refaired.iter().map(|r| r.curve).collect();
        curves.dedup();
        for c in curves {
            let count = doc.curves.get(c).map_or(0, |c| c.segments.len());
            if refaired.iter().filter(|r| r.curve == c).count() >= count {
                self.by_segment.retain(|&(ci, _), _| ci != c);
            }
        }
        for r in refaired.iter().filter(|r| !r.interim) {
            self.by_segment.insert((r.curve, r.segment), r.report.clone());
        }
    }

    /// The segment's last report while its weights are still the reported ones.
    pub fn of(&self, doc: &Document, curve: usize, segment: usize) -> Option<&FairingReport> {
        let current = &doc.curves.get(curve)?.segments.get(segment)?.weights;
        self.of_weights((curve, segment), current)
    }

    /// The segment's last report while `weights` (the segment's current ones) are the reported ones.
    pub fn of_weights(&self, (curve, segment): (usize, usize), weights: &[f64]) -> Option<&FairingReport> {
        self.by_segment.get(&(curve, segment)).filter(|r| r.weights == weights)
    }

    /// Which bound the weight of control point `id` rests on, if the segment's last fair left it on one.
    pub fn bound_of(&self, doc: &Document, id: PointId) -> Option<Side> {
        if self.by_segment.is_empty() {
            return None;
        }
        let r = self.of(doc, id.curve, id.segment)?;
        r.active_bounds.iter().find(|b| b.index == id.index).map(|b| b.side)
    }

    /// A short tag for the weights row (the full text of [`Self::describe`] is its hover text).
    pub fn tag(r: &FairingReport) -> Option<&'static str> {
        match r.outcome {
            Outcome::VerifiedMinimum | Outcome::ClosedForm => None,
            Outcome::NothingToFair => Some("left alone"),
            Outcome::BoundedMinimum => Some("on its bounds"),
            _ => Some("weights kept"),
        }
    }

    /// The segments of `curve` whose last fair is worth a word, with that word, in segment order.
    pub fn notes(&self, doc: &Document, curve: usize) -> Vec<(usize, String)> {
        let Some(c) = doc.curves.get(curve) else { return Vec::new() };
        self.by_segment
            .range((curve, 0)..(curve + 1, 0))
            .filter(|((_, s), r)| c.segments.get(*s).is_some_and(|seg| seg.weights == r.weights))
            .filter_map(|(&(_, s), r)| Self::describe(r).map(|why| (s, why)))
            .collect()
    }

    /// What the panel says of a segment's last fair, where it is worth saying: why it was left alone, which
    /// weights rest on a bound, or why its weights were kept. `None` for a plain verified minimum.
    pub fn describe(r: &FairingReport) -> Option<String> {
        match r.outcome {
            Outcome::VerifiedMinimum | Outcome::ClosedForm => None,
            Outcome::NothingToFair => Some(r.termination.to_string()),
            Outcome::BoundedMinimum => {
                let held: Vec<String> = r
                    .active_bounds
                    .iter()
                    .map(|b| {
                        let side = if b.side == Side::Lower { "lower" } else { "upper" };
                        format!("ω{} at its {side} bound {}", b.index, b.bound)
                    })
                    .collect();
                Some(format!("minimum within the weight bounds: {}", held.join(", ")))
            }
            _ => Some(format!("weights kept ({}): {}", r.outcome.as_str().replace('_', " "), r.termination)),
        }
    }
}
