//! The undo history: each step keeps only the parts of the document it changed (a curve, a surface, or
//! the whole document for a replace), so 500 steps of dragging one point of a large document hold 500
//! copies of one curve, not of the document. A group (a drag, an edit with its re-fair) is one step.

use std::collections::VecDeque;

use ratbez_core::document::{CurveDoc, Document, SurfaceDoc};

/// Which part of the document a change touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// `curves[i]`.
    Curve(usize),
    /// The segments of `curves[i]` from `from` on (an append saves none).
    CurveTail(usize, usize),
    /// `surfaces[i]`.
    Surface(usize),
    /// The list of curves (one added, removed or duplicated).
    Curves,
    /// The list of surfaces.
    Surfaces,
    /// Everything (a replaced document).
    Whole,
}

impl Part {
    /// Whether saving `self` also saves `other`.
    fn covers(self, other: Part) -> bool {
        match (self, other) {
            (Part::Whole, _) => true,
            (Part::Curves, Part::Curve(_) | Part::CurveTail(..)) | (Part::Surfaces, Part::Surface(_)) => true,
            (Part::Curve(i), Part::CurveTail(j, _)) => i == j,
            (Part::CurveTail(i, a), Part::CurveTail(j, b)) => i == j && a <= b,
            (a, b) => a == b,
        }
    }
}

/// A part as it was.
#[derive(Debug, Clone)]
enum Saved {
    Curve(usize, CurveDoc),
    CurveTail(usize, usize, Vec<ratbez_core::document::SegmentDoc>),
    Surface(usize, SurfaceDoc),
    Curves(Vec<CurveDoc>),
    Surfaces(Vec<SurfaceDoc>),
    Whole(Box<Document>),
}

impl Saved {
    fn part(&self) -> Part {
        match self {
            Saved::Curve(i, _) => Part::Curve(*i),
            Saved::CurveTail(i, from, _) => Part::CurveTail(*i, *from),
            Saved::Surface(i, _) => Part::Surface(*i),
            Saved::Curves(_) => Part::Curves,
            Saved::Surfaces(_) => Part::Surfaces,
            Saved::Whole(_) => Part::Whole,
        }
    }

    fn of(doc: &Document, part: Part) -> Saved {
        match part {
            Part::Curve(i) => Saved::Curve(i, doc.curves[i].clone()),
            Part::CurveTail(i, from) => Saved::CurveTail(i, from, doc.curves[i].segments[from..].to_vec()),
            Part::Surface(i) => Saved::Surface(i, doc.surfaces[i].clone()),
            Part::Curves => Saved::Curves(doc.curves.clone()),
            Part::Surfaces => Saved::Surfaces(doc.surfaces.clone()),
            Part::Whole => Saved::Whole(Box::new(doc.clone())),
        }
    }

    /// Put this into `doc` and return what was there.
    fn swap_into(self, doc: &mut Document) -> Saved {
        match self {
            Saved::Curve(i, c) => Saved::Curve(i, std::mem::replace(&mut doc.curves[i], c)),
            Saved::CurveTail(i, from, tail) => {
                // LIFO order keeps the curve at least `from` long here; the bound only keeps this total.
                let from = from.min(doc.curves[i].segments.len());
                let now = doc.curves[i].segments.split_off(from);
                doc.curves[i].segments.extend(tail);
                Saved::CurveTail(i, from, now)
            }
            Saved::Surface(i, s) => Saved::Surface(i, std::mem::replace(&mut doc.surfaces[i], s)),
            Saved::Curves(c) => Saved::Curves(std::mem::replace(&mut doc.curves, c)),
            Saved::Surfaces(s) => Saved::Surfaces(std::mem::replace(&mut doc.surfaces, s)),
            Saved::Whole(d) => Saved::Whole(Box::new(std::mem::replace(doc, *d))),
        }
    }
}

/// One undo step: the parts it changed, as they were, in the order they were first changed.
#[derive(Debug, Clone, Default)]
struct Step(Vec<Saved>);

/// Undo and redo steps with grouping.
#[derive(Debug, Clone)]
pub struct History {
    undo: VecDeque<Step>,
    redo: Vec<Step>,
    limit: usize,
    /// Open groups; nested groups join the outer one.
    depth: usize,
    /// Inside a group: its step has been opened by a first change.
    open: bool,
}

impl History {
    /// A history that keeps at most `limit` steps.
    pub fn new(limit: usize) -> Self {
        History { undo: VecDeque::new(), redo: Vec::new(), limit: limit.max(1), depth: 0, open: false }
    }

    /// Start a group: the changes until [`History::end_group`] undo as one step.
    pub fn begin_group(&mut self) {
        if self.depth == 0 {
            self.open = false;
        }
        self.depth += 1;
    }

    /// End a group.
    pub fn end_group(&mut self) {
        self.depth = self.depth.saturating_sub(1);
        if self.depth == 0 {
            self.open = false;
        }
    }

    /// Before `part` of `doc` changes: keep it as the undo step (or the open group's step) returns it.
    pub fn record(&mut self, doc: &Document, part: Part) {
        self.push(part, || Saved::of(doc, part));
    }

    /// [`History::record`] of curve `i`'s segments from `from` on, with their state `before` the change
    /// given by the caller.
    pub fn record_tail(&mut self, i: usize, from: usize, before: Vec<ratbez_core::document::SegmentDoc>) {
        self.push(Part::CurveTail(i, from), || Saved::CurveTail(i, from, before));
    }

    /// Whether a change of `part` now would save it (it opens a step, or the open step lacks it).
    pub fn saves(&self, part: Part) -> bool {
        if self.depth == 0 || !self.open {
            return true;
        }
        self.undo.back().is_none_or(|step| !step.0.iter().any(|s| s.part().covers(part)))
    }

    fn push(&mut self, part: Part, saved: impl FnOnce() -> Saved) {
        if self.depth == 0 || !self.open {
            self.undo.push_back(Step::default());
            if self.undo.len() > self.limit {
                self.undo.pop_front();
            }
            self.open = self.depth > 0;
        }
        let step = self.undo.back_mut().expect("just pushed or open");
        // A part already saved in this step (or the list it is in, or the whole document) keeps its first state.
        if !step.0.iter().any(|s| s.part().covers(part)) {
            step.0.push(saved());
        }
        self.redo.clear();
    }

    /// Whether there is a step to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is a step to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Undo one step in `doc`; false if there is none.
    pub fn undo(&mut self, doc: &mut Document) -> bool {
        let Some(step) = self.undo.pop_back() else { return false };
        self.redo.push(Self::swap(step, doc));
        true
    }

    /// Redo one step in `doc`; false if there is none.
    pub fn redo(&mut self, doc: &mut Document) -> bool {
        let Some(step) = self.redo.pop() else { return false };
        self.undo.push_back(Self::swap(step, doc));
        true
    }

    /// Restore a step's parts, last first, and return the step that undoes that.
    fn swap(step: Step, doc: &mut Document) -> Step {
        let mut back: Vec<Saved> = step.0.into_iter().rev().map(|s| s.swap_into(doc)).collect();
        back.reverse();
        Step(back)
    }

    /// How many steps can be undone.
    pub fn len(&self) -> usize {
        self.undo.len()
    }

    /// No step to undo.
    pub fn is_empty(&self) -> bool {
        self.undo.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Document {
        Document::from_json(crate::session::DEFAULT_DOCUMENT).unwrap()
    }

    #[test]
    fn a_group_is_one_step_and_redo_restores_it() {
        let mut d = doc();
        let original = d.clone();
        let mut h = History::new(10);
        h.begin_group();
        for k in 0..3 {
            h.record(&d, Part::Curve(0));
            d.curves[0].segments[0].weights[1] = 2.0 + k as f64;
        }
        h.record(&d, Part::Curve(1));
        d.curves[1].name = "renamed".into();
        h.end_group();
        let after = d.clone();
        assert_eq!(h.len(), 1);
        assert!(h.undo(&mut d));
        assert_eq!(d, original);
        assert!(h.redo(&mut d));
        assert_eq!(d, after);
        assert!(!h.redo(&mut d));
    }

    #[test]
    fn a_tail_step_keeps_only_the_segments_from_its_start() {
        let mut d = doc();
        let original = d.clone();
        let mut h = History::new(10);
        // An append saves no segment; a later edit of the appended segment in the same group none either.
        let n = d.curves[1].segments.len();
        h.begin_group();
        h.record(&d, Part::CurveTail(1, n));
        let appended = d.curves[1].segments[n - 1].clone();
        d.curves[1].segments.push(appended);
        assert!(!h.saves(Part::CurveTail(1, n)));
        d.curves[1].segments[n].weights[1] = 2.0;
        h.end_group();
        let after = d.clone();
        if let Some(Saved::CurveTail(_, _, tail)) = h.undo.back().map(|s| &s.0[0]) {
            assert!(tail.is_empty());
        }
        assert!(h.undo(&mut d));
        assert_eq!(d, original);
        assert!(h.redo(&mut d));
        assert_eq!(d, after);
    }

    #[test]
    fn the_oldest_steps_go_first() {
        let mut d = doc();
        let mut h = History::new(3);
        for k in 0..5 {
            h.record(&d, Part::Curve(0));
            d.curves[0].segments[0].weights[1] = 1.0 + k as f64;
        }
        assert_eq!(h.len(), 3);
        while h.undo(&mut d) {}
        assert_eq!(d.curves[0].segments[0].weights[1], 2.0);
    }

    #[test]
    fn a_whole_document_step_undoes_everything_after_it_in_the_group() {
        let mut d = doc();
        let original = d.clone();
        let mut h = History::new(10);
        h.begin_group();
        h.record(&d, Part::Curve(0));
        d.curves[0].segments[0].weights[1] = 3.0;
        h.record(&d, Part::Whole);
        d.curves.truncate(1);
        h.end_group();
        assert!(h.undo(&mut d));
        assert_eq!(d, original);
    }
}
