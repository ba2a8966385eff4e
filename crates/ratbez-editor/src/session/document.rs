//! The document being edited: changes are made on a copy of the part they touch and committed only when
//! the result validates (a bad edit leaves the document untouched), with an undo [`History`] in which a
//! whole drag is one step. What the edits are lives with their workspace (`crate::curve::commands`,
//! `crate::surface::commands`); this type only guarantees validation, history and the revision count.

use ratbez_core::document::{curve_path, surface_path, CurveDoc, Document, SurfaceDoc};

use super::elements::Element;
use super::history::{History, Part};

/// How many steps the history keeps.
const HISTORY: usize = 500;

/// Revisions are unique across documents (a fresh document never shares one with the document it
/// replaces), so caches keyed on the revision cannot mistake one document for another.
static REVISIONS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

fn next_revision() -> u64 {
    REVISIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1
}

/// The document being edited, with its history.
#[derive(Debug, Clone)]
pub struct EditorDocument {
    doc: Document,
    history: History,
    /// Unsaved changes.
    pub dirty: bool,
    /// Changes with every change (edits, undo, redo) and differs between documents, for caches keyed on
    /// the document.
    revision: u64,
    /// The last changes: (revision before, revision after, the (curve, segment) entries it changed, or
    /// `None` for a change of anything else), so that caches can follow a drag segment by segment.
    changes: std::collections::VecDeque<Change>,
}

/// One logged change: revision before, revision after, the (curve, segment) entries changed (`None`:
/// something else).
type Change = (u64, u64, Option<Vec<(usize, usize)>>);

/// How many changes [`EditorDocument::changes_since`] can look back over.
const CHANGE_LOG: usize = 64;

impl EditorDocument {
    /// A document with an empty history. The editor edits segments and patches: B-spline curves and
    /// surfaces come in as their exact Bézier segments and patches (the session says so when it opens one).
    pub fn new(mut doc: Document) -> Self {
        // A B-spline that does not validate stays as it is, for the document's validation to report.
        let _ = doc.split_bsplines();
        EditorDocument {
            doc,
            history: History::new(HISTORY),
            dirty: false,
            revision: next_revision(),
            changes: Default::default(),
        }
    }

    /// The document as it is now.
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// The revision: it changes with every change.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Whether there is a step to undo.
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// Whether there is a step to redo.
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// Start a group (a drag): the changes until [`EditorDocument::end_group`] undo as one step.
    pub fn begin_group(&mut self) {
        self.history.begin_group();
    }

    /// End a group.
    pub fn end_group(&mut self) {
        self.history.end_group();
    }

    /// Change curve `ci` with `edit` on a copy; committed when the whole curve (and its criterion)
    /// validates.
    pub fn edit_curve(
        &mut self,
        ci: usize,
        edit: impl FnOnce(&mut CurveDoc) -> Result<(), String>,
    ) -> Result<(), String> {
        let old = self.doc.curves.get(ci).ok_or_else(|| format!("no curve {ci}"))?;
        let mut next = old.clone();
        edit(&mut next)?;
        let path = curve_path(ci, &next);
        next.to_composite(&path).map_err(|e| e.to_string())?;
        if let Some(f) = &next.fairing {
            f.validate(&path.field("fairing"), &next).map_err(|e| e.to_string())?;
        }
        if next != *old {
            self.history.record(&self.doc, Part::Curve(ci));
            self.doc.curves[ci] = next;
            self.changed();
        }
        Ok(())
    }

    /// Change `segments` of curve `ci` in place with `edit`, validated on those segments only: for edits
    /// that keep the curve's structure, junctions and criterion valid by construction (moving points, setting
    /// weights), so a drag costs what its segments cost, not what the whole curve costs.
    pub fn edit_segments(
        &mut self,
        ci: usize,
        segments: &[usize],
        edit: impl FnOnce(&mut CurveDoc) -> Result<(), String>,
    ) -> Result<(), String> {
        let c = self.doc.curves.get(ci).ok_or_else(|| format!("no curve {ci}"))?;
        let saved: Vec<(usize, ratbez_core::document::SegmentDoc)> = segments
            .iter()
            .map(|&s| c.segments.get(s).cloned().map(|d| (s, d)).ok_or_else(|| format!("no segment {s}")))
            .collect::<Result<_, String>>()?;
        let path = curve_path(ci, c);
        // The segments from the first one touched on are kept before the change, and only when the history
        // will save them (the first change of a drag; a pen's new segment is saved already).
        let from = segments.iter().copied().min().unwrap_or(0);
        let part = Part::CurveTail(ci, from);
        let before = self.history.saves(part).then(|| c.segments[from..].to_vec());
        let curve = &mut self.doc.curves[ci];
        let result = edit(curve).and_then(|()| {
            segments.iter().try_for_each(|&s| {
                curve.segments[s].to_segment(s, &path.segment(s)).map(|_| ()).map_err(|e| e.to_string())
            })
        });
        if let Err(e) = result {
            for (s, d) in saved {
                curve.segments[s] = d;
            }
            return Err(e);
        }
        if saved.iter().all(|(s, d)| curve.segments[*s] == *d) {
            return Ok(());
        }
        match before {
            Some(b) => self.history.record_tail(ci, from, b),
            None => self.history.record(&self.doc, part),
        }
        self.changed_segments(ci, segments);
        Ok(())
    }

    /// Append `segment` to open curve `ci`, validated on the new segment and its junction only (the rest
    /// of the curve is unchanged, so a pen click costs what one segment costs); the history keeps the
    /// length, not the curve.
    pub fn append_segment(&mut self, ci: usize, segment: ratbez_core::document::SegmentDoc) -> Result<(), String> {
        let c = self.doc.curves.get(ci).ok_or_else(|| format!("no curve {ci}"))?;
        if c.closed {
            return Err("the curve is closed; open it before adding a segment".into());
        }
        let last = c.segments.last().ok_or("the curve has no segment")?;
        if last.points.last() != segment.points.first() {
            return Err("a new segment starts at the curve's end".into());
        }
        if c.fairing.as_ref().is_some_and(|f| f.fixed().iter().any(|&k| k >= segment.points.len())) {
            return Err("a fixed weight index of the criterion does not exist in the new segment".into());
        }
        let n = c.segments.len();
        let path = curve_path(ci, c);
        let new = segment.to_segment(n, &path.segment(n)).map_err(|e| e.to_string())?;
        let prev = last.to_segment(n - 1, &path.segment(n - 1)).map_err(|e| e.to_string())?;
        // The intervals follow each other (CompositeCurve's rule) when both are given or both are implied.
        if new.interval()[0] != prev.interval()[1] && (last.interval.is_some() || segment.interval.is_some()) {
            return Err(format!("{}: the interval must start where the last one ends", path.segment(n)));
        }
        self.history.record(&self.doc, Part::CurveTail(ci, n));
        self.doc.curves[ci].segments.push(segment);
        self.changed();
        Ok(())
    }

    /// Change surface `i` with `edit` on a copy; committed when the surface validates.
    pub fn edit_surface(
        &mut self,
        i: usize,
        edit: impl FnOnce(&mut SurfaceDoc) -> Result<(), String>,
    ) -> Result<(), String> {
        let old = self.doc.surfaces.get(i).ok_or("no such surface")?;
        let mut next = old.clone();
        edit(&mut next)?;
        next.to_surface(&surface_path(i, &next)).map_err(|e| e.to_string())?;
        if next != *old {
            self.history.record(&self.doc, Part::Surface(i));
            self.doc.surfaces[i] = next;
            self.changed();
        }
        Ok(())
    }

    /// Add, remove or reorder curves or surfaces with `edit` on a copy of their list; committed when every
    /// element of it validates.
    pub fn edit_list<T: Element>(
        &mut self,
        edit: impl FnOnce(&mut Vec<T>) -> Result<(), String>,
    ) -> Result<(), String> {
        let mut next = T::list(&self.doc).clone();
        edit(&mut next)?;
        next.iter().enumerate().try_for_each(|(i, e)| e.validate(i))?;
        if next != *T::list(&self.doc) {
            self.history.record(&self.doc, T::LIST);
            *T::list_mut(&mut self.doc) = next;
            self.changed();
        }
        Ok(())
    }

    /// Add `e` at the end of its list (one undo step); its index.
    pub fn add<T: Element>(&mut self, e: T) -> Result<usize, String> {
        let i = T::list(&self.doc).len();
        self.edit_list(|l| {
            l.push(e);
            Ok(())
        })?;
        Ok(i)
    }

    /// Remove element `i` of its list (one undo step).
    pub fn delete<T: Element>(&mut self, i: usize) -> Result<(), String> {
        self.edit_list::<T>(|l| {
            if i >= l.len() {
                return Err(format!("no {} {i}", T::KIND));
            }
            l.remove(i);
            Ok(())
        })
    }

    /// A copy of element `i` moved by `offset`, named after it, at the end of its list; its index.
    pub fn duplicate<T: Element>(&mut self, i: usize, offset: [f64; 3]) -> Result<usize, String> {
        let mut e = T::list(&self.doc).get(i).cloned().ok_or_else(|| format!("no {} {i}", T::KIND))?;
        *e.name_mut() = format!("{} copy", e.name_mut());
        e.translate(offset);
        self.add(e)
    }

    /// Replace the whole document (e.g. a re-read file) as one undoable step.
    pub fn replace(&mut self, doc: Document) -> Result<(), String> {
        doc.validate().map_err(|e| e.to_string())?;
        self.history.record(&self.doc, Part::Whole);
        self.doc = doc;
        self.changed();
        Ok(())
    }

    fn changed(&mut self) {
        self.log(None);
    }

    /// A change of `segments` of curve `ci` only (their entries; the curve's structure is the same).
    fn changed_segments(&mut self, ci: usize, segments: &[usize]) {
        self.log(Some(segments.iter().map(|&s| (ci, s)).collect()));
    }

    fn log(&mut self, entries: Option<Vec<(usize, usize)>>) {
        self.dirty = true;
        let before = self.revision;
        self.revision = next_revision();
        if self.changes.len() == CHANGE_LOG {
            self.changes.pop_front();
        }
        self.changes.push_back((before, self.revision, entries));
    }

    /// The (curve, segment) entries changed from `revision` to now, when every change since was one of
    /// segments only (a drag, a re-fair) and is still in the log; `None` when something else changed or
    /// `revision` is too old or not this document's.
    pub fn changes_since(&self, revision: u64) -> Option<Vec<(usize, usize)>> {
        let start = self.changes.iter().position(|(before, _, _)| *before == revision);
        if revision == self.revision {
            return Some(Vec::new());
        }
        let mut out = Vec::new();
        let mut at = revision;
        for (before, after, entries) in self.changes.iter().skip(start?) {
            if *before != at {
                return None;
            }
            out.extend(entries.as_ref()?);
            at = *after;
        }
        out.sort_unstable();
        out.dedup();
        (at == self.revision).then_some(out)
    }

    /// Undo one step; false if there is none.
    pub fn undo(&mut self) -> bool {
        let done = self.history.undo(&mut self.doc);
        if done {
            self.changed();
        }
        done
    }

    /// Redo one step; false if there is none.
    pub fn redo(&mut self) -> bool {
        let done = self.history.redo(&mut self.doc);
        if done {
            self.changed();
        }
        done
    }
}
