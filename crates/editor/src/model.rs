//! The editable document: commands applied to a copy and committed only when the result validates (a bad
//! edit leaves the document untouched), and an undo history in which a whole drag is one step.

use ratbez_core::document::{Document, FairingSpec};

/// Identifies a control point: curve, segment, index within the segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PointId {
    pub curve: usize,
    pub segment: usize,
    pub index: usize,
}

/// An edit.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Move a control point to model coordinates `to` (a junction point moves in both segments, and the
    /// seam of a closed curve at both ends).
    MovePoint { id: PointId, to: [f64; 3] },
    /// Set one weight (fairing off).
    SetWeight { id: PointId, value: f64 },
    /// Replace a segment's weights (the result of a re-fair).
    SetWeights { curve: usize, segment: usize, weights: Vec<f64> },
    /// Set or clear a curve's fairing criterion.
    SetFairing { curve: usize, spec: Option<FairingSpec> },
}

/// The document being edited, with its history.
#[derive(Debug, Clone)]
pub struct EditorDocument {
    doc: Document,
    undo: Vec<Document>,
    redo: Vec<Document>,
    /// Inside a drag: the first change of the group saved the state to return to.
    grouping: bool,
    group_started: bool,
    /// Unsaved changes.
    pub dirty: bool,
}

impl EditorDocument {
    pub fn new(doc: Document) -> Self {
        EditorDocument { doc, undo: Vec::new(), redo: Vec::new(), grouping: false, group_started: false, dirty: false }
    }

    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// Start a group (a drag): the changes until [`EditorDocument::end_group`] undo as one step.
    pub fn begin_group(&mut self) {
        self.grouping = true;
        self.group_started = false;
    }

    pub fn end_group(&mut self) {
        self.grouping = false;
        self.group_started = false;
    }

    /// The control point's model coordinates.
    pub fn point(&self, id: PointId) -> Option<[f64; 3]> {
        let p = self.doc.curves.get(id.curve)?.segments.get(id.segment)?.points.get(id.index)?;
        Some(match p.as_slice() {
            [x, y] => [*x, *y, 0.0],
            [x, y, z] => [*x, *y, *z],
            _ => return None,
        })
    }

    /// Every point that is the same point as `id` (junction neighbours, the seam of a closed curve).
    pub fn coincident(&self, id: PointId) -> Vec<PointId> {
        let mut out = vec![id];
        let Some(curve) = self.doc.curves.get(id.curve) else { return out };
        let segs = curve.segments.len();
        let last = |s: usize| curve.segments[s].points.len() - 1;
        if id.index == 0 {
            if id.segment > 0 {
                out.push(PointId { curve: id.curve, segment: id.segment - 1, index: last(id.segment - 1) });
            } else if curve.closed {
                out.push(PointId { curve: id.curve, segment: segs - 1, index: last(segs - 1) });
            }
        }
        if id.index == last(id.segment) {
            if id.segment + 1 < segs {
                out.push(PointId { curve: id.curve, segment: id.segment + 1, index: 0 });
            } else if curve.closed {
                out.push(PointId { curve: id.curve, segment: 0, index: 0 });
            }
        }
        out
    }

    /// Apply a command: on success the document changes (and the history records it); on error nothing
    /// changes and the message says why.
    pub fn apply(&mut self, cmd: &Command) -> Result<(), String> {
        let mut next = self.doc.clone();
        match cmd {
            Command::MovePoint { id, to } => {
                if !to.iter().all(|c| c.is_finite()) {
                    return Err("the new position is not finite".into());
                }
                for p in self.coincident(*id) {
                    let pts = &mut next
                        .curves
                        .get_mut(p.curve)
                        .ok_or("no such curve")?
                        .segments
                        .get_mut(p.segment)
                        .ok_or("no such segment")?
                        .points;
                    let q = pts.get_mut(p.index).ok_or("no such point")?;
                    // Keep the point's dimension: a 2-D point stays 2-D.
                    if q.len() == 2 {
                        *q = vec![to[0], to[1]];
                    } else {
                        *q = to.to_vec();
                    }
                }
            }
            Command::SetWeight { id, value } => {
                let w = next
                    .curves
                    .get_mut(id.curve)
                    .and_then(|c| c.segments.get_mut(id.segment))
                    .and_then(|s| s.weights.get_mut(id.index))
                    .ok_or("no such weight")?;
                *w = *value;
            }
            Command::SetWeights { curve, segment, weights } => {
                let s =
                    next.curves.get_mut(*curve).and_then(|c| c.segments.get_mut(*segment)).ok_or("no such segment")?;
                if s.weights.len() != weights.len() {
                    return Err(format!("{} weights for a segment of {}", weights.len(), s.weights.len()));
                }
                s.weights = weights.clone();
            }
            Command::SetFairing { curve, spec } => {
                next.curves.get_mut(*curve).ok_or("no such curve")?.fairing = spec.clone();
            }
        }
        next.validate().map_err(|e| e.to_string())?;
        if !(self.grouping && self.group_started) {
            self.undo.push(std::mem::replace(&mut self.doc, next));
            self.group_started = self.grouping;
        } else {
            self.doc = next;
        }
        self.redo.clear();
        self.dirty = true;
        Ok(())
    }

    /// Undo one step; false if there is none.
    pub fn undo(&mut self) -> bool {
        match self.undo.pop() {
            Some(d) => {
                self.redo.push(std::mem::replace(&mut self.doc, d));
                self.dirty = true;
                true
            }
            None => false,
        }
    }

    /// Redo one step; false if there is none.
    pub fn redo(&mut self) -> bool {
        match self.redo.pop() {
            Some(d) => {
                self.undo.push(std::mem::replace(&mut self.doc, d));
                self.dirty = true;
                true
            }
            None => false,
        }
    }
}
