//! The workloads the editor's speeds are measured on, shared by the criterion benches (native) and the
//! browser page (`window.ratbezBench`), so that both figures time the same code on the same document.

use ratbez_core::document::{CriterionName, CurveDoc, Document, FairingSpec, SegmentDoc};

use crate::curve::refair::{refair, refair_all, touched_segments, Refaired, FRAME_BUDGET};
use crate::curve::scene::{Display, SampleCache};
use crate::curve::view::View;
use crate::curve::{Command, PointId};
use crate::session::{EditorDocument, Session};

/// A wavy G1 chain of `n` quintic segments in the plane, with the stiffness criterion; every segment has a
/// proper minimum (with end handles of 0.25 instead of 0.4 the inner weights drift to zero — Remark 3.5c —
/// and a drag event would never converge, so the benches would time a case no user has).
pub fn quintic_chain(n: usize) -> Document {
    let mut segments = Vec::new();
    let mut start = [0.0, 0.0];
    let mut tangent = [1.0, 0.6];
    for i in 0..n {
        let up = if i % 2 == 0 { 1.0 } else { -1.0 };
        let p1 = [start[0] + 0.4 * tangent[0], start[1] + 0.4 * tangent[1]];
        let end = [start[0] + 1.5, 0.0];
        let out = [1.0, -0.6 * up];
        let p4 = [end[0] - 0.4 * out[0], end[1] - 0.4 * out[1]];
        let points = vec![
            start.to_vec(),
            p1.to_vec(),
            vec![start[0] + 0.55, 0.55 * up],
            vec![start[0] + 0.95, 0.45 * up],
            p4.to_vec(),
            end.to_vec(),
        ];
        segments.push(SegmentDoc { points, weights: vec![1.0; 6], interval: None });
        start = end;
        tangent = out;
    }
    let curve = CurveDoc {
        name: format!("{n} quintics"),
        closed: false,
        segments,
        bspline: None,
        fairing: Some(FairingSpec::new(CriterionName::Stiffness)),
        layer: None,
    };
    let doc = Document { ratbez: 1, curves: vec![curve], surfaces: vec![] };
    doc.validate().expect("the benchmark chain is a valid document");
    doc
}

/// [`quintic_chain`] with every segment faired.
pub fn faired_chain(n: usize) -> EditorDocument {
    let mut ed = EditorDocument::new(quintic_chain(n));
    let r = refair_all(&mut ed, 0).expect("the chain fairs");
    assert!(r.iter().all(Refaired::ok), "every segment of the chain has a minimum: {}", r[0].report.termination);
    ed
}

/// The editor's drag event on the faired 200-quintic chain: move one point (up and down by up to 0.07
/// units, a few pixels at this zoom), re-fair the segments it touches warm-started within the frame
/// budget, resample their comb at 64 samples per segment — what a frame of a drag does before drawing.
pub struct DragEvent {
    session: Session,
    view: View,
    display: Display,
    cache: SampleCache,
    id: PointId,
    base: [f64; 3],
    k: u64,
}

impl DragEvent {
    /// The workload dragging point `index` of segment 100 (2: an inner point, one segment; 5: a junction,
    /// segments 100 and 101).
    pub fn new(index: usize) -> Self {
        Self::on(200, index)
    }

    /// The same on a chain of `n` ≥ 101 quintics, the view showing segments 0 … 199 (what the 200-segment
    /// chain shows).
    pub fn on(n: usize, index: usize) -> Self {
        let mut session = Session::of(faired_chain(n).document().clone());
        let view = View::fit((0, 1), [0.0, -1.0], [300.0, 1.0], [0.0, 0.0], 1600.0, 900.0, 20.0);
        let display = Display { samples: 64, ..Display::default() };
        let mut cache = SampleCache::default();
        cache.refresh(&session, &view, &display);
        let id = PointId { curve: 0, segment: 100, index };
        let base = session.doc.point(id).expect("segment 100 has the point");
        session.doc.begin_group();
        DragEvent { session, view, display, cache, id, base, k: 0 }
    }

    /// One event; returns what each re-faired segment reached and the number of segments resampled.
    pub fn event(&mut self) -> (Vec<Refaired>, usize) {
        self.k += 1;
        let dy = 0.02 * ((self.k % 8) as f64 - 3.5);
        let s = &mut self.session;
        let to = [self.base[0], self.base[1] + dy, 0.0];
        s.doc.apply(&Command::MovePoints { moves: vec![(self.id, to)] }).expect("the move is valid");
        let touched = touched_segments(&s.doc, &[self.id]);
        let r = refair(&mut s.doc, 0, &touched, FRAME_BUDGET).expect("the chain re-fairs");
        s.refresh();
        let n = self.cache.refresh(s, &self.view, &self.display);
        (r, n)
    }
}

/// Milliseconds per event of [`DragEvent::new`]`(2)` over `events` events after eight warm-up events: the
/// figure the native comparison (`examples/drag_event_ms.rs`) and the page (`window.ratbezBench`) both
/// report, timed by the same code.
pub fn drag_event_ms(events: u32) -> f64 {
    let mut w = DragEvent::new(2);
    for _ in 0..8 {
        w.event();
    }
    let t0 = web_time::Instant::now();
    for _ in 0..events {
        w.event();
    }
    t0.elapsed().as_secs_f64() * 1e3 / events.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drag_event_refairs_the_touched_segments_to_their_minimum() {
        let mut inner = DragEvent::new(2);
        let mut junction = DragEvent::new(5);
        // Events 2..=7 move the point by 0.02 (a pixel or two at the bench's zoom): each converges within
        // the frame budget; the first (0.05 from the faired polygon) and the wrap-around (0.14) may not,
        // and then keep their weights.
        for k in 1..=8 {
            let (r, resampled) = inner.event();
            assert_eq!((r.len(), resampled), (1, 1));
            let (j, _) = junction.event();
            assert_eq!(j.iter().map(|r| r.segment).collect::<Vec<_>>(), [100, 101]);
            if (2..=7).contains(&k) {
                assert!(r.iter().chain(&j).all(|r| r.ok()), "event {k}: {:?}", r[0].report.termination);
            }
        }
        let w = &inner.session.doc.document().curves[0].segments[100].weights;
        assert!(w.iter().all(|w| w.is_finite() && *w > 0.0), "{w:?}");
    }
}
