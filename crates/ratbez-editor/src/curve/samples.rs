//! Per-segment samples of the drawing (curve points, the offset curve's teeth, the unit-weight ghost,
//! parameter ticks, inflections) and the joint reports, recomputed only for segments whose document entry
//! or the sampling settings changed: a drag resamples the touched segments only.

use ratbez_core::curve::{Joint, JointTolerances, ParamCurve, RationalBezier};
use ratbez_core::document::SegmentDoc;
use ratbez_core::DVec3;

use super::display::offset_mode;
use super::display::{Display, OffsetKind};
use super::overlay::{OffsetMode, SegmentSamples};
use super::view::{view_plane, View};
use crate::session::Session;

#[derive(Debug, Clone)]
pub(super) struct Entry {
    pub(super) seg: SegmentDoc,
    pub(super) key: (Option<OffsetKind>, usize, [u64; 3], [u64; 2]),
    pub(super) samples: SegmentSamples,
    pub(super) ghost: Vec<DVec3>,
    pub(super) ticks: Vec<(DVec3, DVec3)>,
    pub(super) inflections: Vec<DVec3>,
    pub(super) extrema: Vec<DVec3>,
    /// The model box of the samples, the ghost and the control points, and the box of the offsets (the
    /// teeth reach at most `bounds + scale · offset_bounds`): what culling and the level of detail read.
    pub(super) bounds: [DVec3; 2],
    pub(super) offset_bounds: [DVec3; 2],
    /// The sample with the largest offset (kept when a small segment is drawn with few samples).
    pub(super) peak: usize,
    /// False once the document says the segment changed: the entry is sampled again at its next lookup
    /// (and keeps what depends only on the control points, the ghost, when they did not move).
    current: bool,
}

/// The smallest box holding `points`.
fn bounds<'a>(points: impl IntoIterator<Item = &'a DVec3>) -> [DVec3; 2] {
    points
        .into_iter()
        .fold([DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)], |[lo, hi], p| [lo.min(*p), hi.max(*p)])
}

/// Per-segment samples, recomputed only when a segment's document entry or the sampling settings change.
#[derive(Debug, Default, Clone)]
pub struct SampleCache {
    /// Per curve, per segment (indexed, not hashed: a frame of a long curve visits every entry).
    entries: Vec<Vec<Option<Entry>>>,
    /// The document revision the entries were last checked against, and whether every entry that exists
    /// is known to match the document at it (then a lookup need not compare the segment's entry).
    revision: Option<u64>,
    trusted: bool,
    joints: Vec<Vec<(SegmentDoc, SegmentDoc, Joint)>>,
    /// The revision the joint reports were made at.
    joints_revision: Option<u64>,
    /// Per curve with `continuity: "G2"`: why each joint weights cannot make G2 (`None`: they can), by
    /// document revision.
    unreachable: Option<(u64, Vec<Vec<Option<String>>>)>,
    /// The range of the density colours the last scene used (its legend shows it).
    pub colour_range: Option<[f64; 2]>,
    /// Segments sampled by the last `SampleCache::segment` calls (for benchmarks and tests).
    pub resampled: usize,
}

impl SampleCache {
    pub(super) fn segment(
        &mut self,
        session: &Session,
        ci: usize,
        si: usize,
        kind: Option<OffsetKind>,
        samples: usize,
        plane: DVec3,
    ) -> Option<&Entry> {
        let doc = session.doc.document();
        let seg = doc.curves.get(ci)?.segments.get(si)?;
        let mode = kind.map(|k| offset_mode(k, doc, ci));
        let ab = match mode {
            Some(OffsetMode::Stiffness { alpha, beta }) => [alpha.to_bits(), beta.to_bits()],
            _ => [0, 0],
        };
        let key = (kind, samples, plane.to_array().map(f64::to_bits), ab);
        let trusted = self.trusted && self.revision == Some(session.doc.revision());
        let fresh = self.get(ci, si).is_some_and(|e| e.current && e.key == key && (trusted || e.seg == *seg));
        if !fresh {
            let rb = session.geometry().segment(ci, si)?;
            let s = SegmentSamples::new(rb, plane, mode.unwrap_or(OffsetMode::Curvature), samples);
            // The unit-weight ghost depends on the control points only: a re-fair (a G2 drag re-weights a
            // window of ~9 segments, of which one moved a point) keeps it.
            let kept = self.entries.get_mut(ci).and_then(|r| r.get_mut(si)).and_then(Option::as_mut).and_then(|e| {
                (e.key.1 == samples && e.seg.points == seg.points && e.seg.interval == seg.interval)
                    .then(|| std::mem::take(&mut e.ghost))
            });
            let ghost = kept.unwrap_or_else(|| {
                RationalBezier::with_interval(rb.points().to_vec(), vec![1.0; rb.points().len()], rb.interval())
                    .map(|g| (0..=samples).map(|k| g.eval(k as f64 / samples as f64)).collect())
                    .unwrap_or_default()
            });
            let ticks = (0..=10)
                .map(|k| {
                    let d = rb.eval_d3_u(k as f64 / 10.0);
                    (d[0], d[1])
                })
                .collect();
            self.resampled += 1;
            let inflections = rb.inflections().into_iter().map(|i| i.point).collect();
            let extrema = rb.curvature_extrema().into_iter().map(|e| e.point).collect();
            let [a, b] = bounds(s.points.iter().chain(&ghost).chain(rb.points()));
            let offset_bounds = bounds(&s.offsets);
            let peak = (0..s.offsets.len())
                .max_by(|&i, &j| s.offsets[i].length_squared().total_cmp(&s.offsets[j].length_squared()))
                .unwrap_or(0);
            let entry = Entry {
                seg: seg.clone(),
                key,
                samples: s,
                ghost,
                ticks,
                inflections,
                extrema,
                bounds: [a, b],
                offset_bounds,
                peak,
                current: true,
            };
            if self.entries.len() <= ci {
                self.entries.resize_with(ci + 1, Vec::new);
            }
            let row = &mut self.entries[ci];
            if row.len() <= si {
                row.resize_with(si + 1, || None);
            }
            row[si] = Some(entry);
        }
        self.get(ci, si)
    }

    /// Every segment was looked up since the last [`SampleCache::sync`]: every entry matches the document.
    pub(super) fn checked(&mut self) {
        self.trusted = true;
    }

    fn get(&self, ci: usize, si: usize) -> Option<&Entry> {
        self.entries.get(ci)?.get(si)?.as_ref()
    }

    /// Bring the entries to the document's revision: forget the segments that changed since the last
    /// check when the document can say which (a drag), else check every entry on its next lookup.
    /// Returns the segments known to have changed, `None` when unknown.
    pub(super) fn sync(&mut self, session: &Session) -> Option<Vec<(usize, usize)>> {
        let doc = session.doc.document();
        let rev = session.doc.revision();
        self.entries.resize_with(doc.curves.len(), Vec::new);
        for (row, c) in self.entries.iter_mut().zip(&doc.curves) {
            row.truncate(c.segments.len());
        }
        let changed = self.revision.and_then(|r| session.doc.changes_since(r));
        if let Some(ch) = &changed {
            for &(ci, si) in ch {
                if let Some(Some(e)) = self.entries.get_mut(ci).and_then(|r| r.get_mut(si)) {
                    e.current = false;
                }
            }
        }
        // Untrusted stays untrusted until every entry has been compared once (a full refresh).
        self.trusted = changed.is_some() && self.trusted;
        self.revision = Some(rev);
        changed
    }

    /// The drawn sample points of segment `si` of curve `ci` (at uniform local parameters), if they were
    /// made from its current document entry.
    pub fn points(&self, session: &Session, ci: usize, si: usize) -> Option<&[DVec3]> {
        let seg = session.doc.document().curves.get(ci)?.segments.get(si)?;
        self.get(ci, si).filter(|e| e.seg == *seg).map(|e| e.samples.points.as_slice())
    }

    /// Resample every segment whose document entry changed (what [`super::scene::build`] does before drawing); returns
    /// how many were resampled.
    pub fn refresh(&mut self, session: &Session, view: &View, display: &Display) -> usize {
        let doc = session.doc.document();
        let changed = self.sync(session);
        let plane = view_plane(view);
        let before = self.resampled;
        match changed.filter(|_| self.trusted) {
            // Every other entry matches the document: only the changed ones are sampled again.
            Some(ch) => {
                for (ci, si) in ch {
                    self.segment(session, ci, si, display.offset, display.samples, plane);
                }
            }
            None => {
                for (ci, c) in doc.curves.iter().enumerate() {
                    for si in 0..c.segments.len() {
                        self.segment(session, ci, si, display.offset, display.samples, plane);
                    }
                }
                self.trusted = true;
            }
        }
        self.resampled - before
    }

    /// Per curve and joint, why weights cannot make the joint G2 — for curves faired with
    /// `continuity: "G2"` (`ratbez_opt::curve::g2_reachability`); empty for the others.
    pub fn unreachable(&mut self, session: &Session) -> &[Vec<Option<String>>] {
        let rev = session.doc.revision();
        if self.unreachable.as_ref().is_none_or(|(r, _)| *r != rev) {
            let doc = session.doc.document();
            let per_curve = (0..doc.curves.len())
                .map(|ci| {
                    let g2 = doc.curves[ci]
                        .fairing
                        .as_ref()
                        .is_some_and(|f| f.continuity() == ratbez_core::document::Continuity::G2);
                    let segs: Vec<RationalBezier> = session.geometry().segments(ci).map(|(_, s)| s.clone()).collect();
                    match ratbez_core::curve::CompositeCurve::new(segs, doc.curves[ci].closed) {
                        Ok(c) if g2 => ratbez_opt::curve::g2_reachability(&c)
                            .into_iter()
                            .map(|j| j.reason.filter(|_| !j.reachable))
                            .collect(),
                        _ => Vec::new(),
                    }
                })
                .collect();
            self.unreachable = Some((rev, per_curve));
        }
        &self.unreachable.as_ref().expect("just set").1
    }

    /// The joint report of every curve; a junction is recomputed only when one of its two segments changed.
    pub fn joints(&mut self, session: &Session) -> Vec<Vec<Joint>> {
        let doc = session.doc.document();
        let tol = JointTolerances::default();
        // The junctions next to segments changed since the last call, when the document can say which: only
        // those are compared (a drag on a long curve); otherwise every junction is.
        let changed = self.joints_revision.and_then(|r| session.doc.changes_since(r));
        self.joints_revision = Some(session.doc.revision());
        let stale = |ci: usize, i: usize, n: usize| {
            changed.as_ref().map(|ch| ch.iter().any(|&(c, s)| c == ci && (s == i || s == (i + 1) % n.max(1))))
        };
        self.joints.resize_with(doc.curves.len(), Vec::new);
        let mut out = Vec::with_capacity(doc.curves.len());
        for (ci, c) in doc.curves.iter().enumerate() {
            let n = c.segments.len();
            let count = if c.closed { n } else { n.saturating_sub(1) };
            let memo = &mut self.joints[ci];
            memo.truncate(count);
            let mut js = Vec::with_capacity(count);
            for i in 0..count {
                let (a, b) = (&c.segments[i], &c.segments[(i + 1) % n]);
                let redo = match (memo.get(i), stale(ci, i, n)) {
                    (None, _) => true,
                    (Some(_), Some(known)) => known,
                    (Some(m), None) => m.0 != *a || m.1 != *b,
                };
                if redo {
                    let g = session.geometry();
                    let (Some(sa), Some(sb)) = (g.segment(ci, i), g.segment(ci, (i + 1) % n)) else { continue };
                    let j = Joint::between(i, sa, sb, &tol);
                    if i < memo.len() {
                        memo[i] = (a.clone(), b.clone(), j);
                    } else {
                        memo.push((a.clone(), b.clone(), j));
                    }
                }
                if let Some(m) = memo.get(i) {
                    js.push(m.2);
                }
            }
            out.push(js);
        }
        out
    }
}
