//! The editable document: commands applied to a copy of the curve they change and committed only when the
//! result validates (a bad edit leaves the document untouched), and an undo history in which a whole drag is
//! one step. Structural edits (points, segments, degree, closing) live in [`crate::structure`].

use ratbez_core::document::{curve_path, CurveDoc, Document, FairingSpec};

use crate::structure;

/// Identifies a control point: curve, segment, index within the segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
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
    /// Move several points of one curve at once (a dragged selection).
    MovePoints { moves: Vec<(PointId, [f64; 3])> },
    /// Set one weight (fairing off).
    SetWeight { id: PointId, value: f64 },
    /// Replace a segment's weights (the result of a re-fair).
    SetWeights { curve: usize, segment: usize, weights: Vec<f64> },
    /// Set or clear a curve's fairing criterion.
    SetFairing { curve: usize, spec: Option<FairingSpec> },
    /// Add a control point between points `index − 1` and `index` of a segment (its degree grows by one).
    InsertPoint { curve: usize, segment: usize, index: usize },
    /// Remove an inner control point (the degree drops by one).
    DeletePoint { id: PointId },
    /// Degree elevation: one degree more, the same curve.
    ElevateDegree { curve: usize, segment: usize },
    /// Add a segment after the last one, continuing its tangent (G1).
    AppendSegment { curve: usize },
    /// Remove a segment (a closed curve opens there).
    DeleteSegment { curve: usize, segment: usize },
    /// Open or close a curve (closing adds a straight segment when the ends are apart).
    SetClosed { curve: usize, closed: bool },
}

impl Command {
    /// The curve the command changes.
    pub fn curve(&self) -> Option<usize> {
        Some(match self {
            Command::MovePoint { id, .. } | Command::SetWeight { id, .. } | Command::DeletePoint { id } => id.curve,
            Command::MovePoints { moves } => moves.first()?.0.curve,
            Command::SetWeights { curve, .. }
            | Command::SetFairing { curve, .. }
            | Command::InsertPoint { curve, .. }
            | Command::ElevateDegree { curve, .. }
            | Command::AppendSegment { curve }
            | Command::DeleteSegment { curve, .. }
            | Command::SetClosed { curve, .. } => *curve,
        })
    }

    /// Whether the command changes the curve's structure (segments or degrees), so that all its segments
    /// need re-fairing.
    pub fn is_structural(&self) -> bool {
        matches!(
            self,
            Command::InsertPoint { .. }
                | Command::DeletePoint { .. }
                | Command::ElevateDegree { .. }
                | Command::AppendSegment { .. }
                | Command::DeleteSegment { .. }
                | Command::SetClosed { .. }
        )
    }
}

/// The document being edited, with its history.
#[derive(Debug, Clone)]
pub struct EditorDocument {
    doc: Document,
    undo: Vec<Document>,
    redo: Vec<Document>,
    /// Open groups (a drag, an edit with its re-fair); nested groups join the outer one.
    group_depth: usize,
    /// Inside a group: the first change saved the state to return to.
    group_started: bool,
    /// Unsaved changes.
    pub dirty: bool,
    /// Counts every change (edits, undo, redo), for caches keyed on the document.
    revision: u64,
}

/// How many steps the history keeps.
const HISTORY: usize = 500;

impl EditorDocument {
    pub fn new(doc: Document) -> Self {
        EditorDocument {
            doc,
            undo: Vec::new(),
            redo: Vec::new(),
            group_depth: 0,
            group_started: false,
            dirty: false,
            revision: 0,
        }
    }

    pub fn document(&self) -> &Document {
        &self.doc
    }

    pub fn revision(&self) -> u64 {
        self.revision
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Start a group (a drag): the changes until [`EditorDocument::end_group`] undo as one step.
    pub fn begin_group(&mut self) {
        if self.group_depth == 0 {
            self.group_started = false;
        }
        self.group_depth += 1;
    }

    pub fn end_group(&mut self) {
        self.group_depth = self.group_depth.saturating_sub(1);
        if self.group_depth == 0 {
            self.group_started = false;
        }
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

    /// Every point id of the document.
    pub fn point_ids(&self) -> impl Iterator<Item = PointId> + '_ {
        self.doc.curves.iter().enumerate().flat_map(|(ci, c)| {
            c.segments
                .iter()
                .enumerate()
                .flat_map(move |(si, s)| (0..s.points.len()).map(move |k| PointId { curve: ci, segment: si, index: k }))
        })
    }

    /// Every point that is the same point as `id` (junction neighbours, the seam of a closed curve).
    pub fn coincident(&self, id: PointId) -> Vec<PointId> {
        match self.doc.curves.get(id.curve) {
            Some(c) => structure::coincident(c, id),
            None => vec![id],
        }
    }

    /// Apply a command: on success the document changes (and the history records it); on error nothing
    /// changes and the message says why.
    pub fn apply(&mut self, cmd: &Command) -> Result<(), String> {
        let ci = cmd.curve().ok_or("the command changes nothing")?;
        if let Some(segments) = self.local_segments(cmd) {
            return self.apply_local(cmd, ci, segments);
        }
        let old = self.doc.curves.get(ci).ok_or_else(|| format!("no curve {ci}"))?;
        let mut next = old.clone();
        edit_curve(&mut next, ci, cmd)?;
        let path = curve_path(ci, &next);
        next.to_composite(&path).map_err(|e| e.to_string())?;
        if let Some(f) = &next.fairing {
            f.validate(&path.field("fairing"), &next).map_err(|e| e.to_string())?;
        }
        if next == *old {
            return Ok(());
        }
        if self.records() {
            self.record(self.doc.clone());
        }
        self.doc.curves[ci] = next;
        self.redo.clear();
        self.changed();
        Ok(())
    }

    /// The segments a point or weight edit changes (`None` for edits that change more).
    fn local_segments(&self, cmd: &Command) -> Option<Vec<usize>> {
        let mut s: Vec<usize> = match cmd {
            Command::MovePoint { id, .. } => self.coincident(*id).iter().map(|p| p.segment).collect(),
            Command::MovePoints { moves } => {
                moves.iter().flat_map(|(id, _)| self.coincident(*id)).map(|p| p.segment).collect()
            }
            Command::SetWeight { id, .. } => vec![id.segment],
            Command::SetWeights { segment, .. } => vec![*segment],
            _ => return None,
        };
        s.sort_unstable();
        s.dedup();
        Some(s)
    }

    /// A point or weight edit, validated on the segments it changes only: the curve's structure, its
    /// junctions (coincident points move together) and its criterion's settings stay valid by construction,
    /// so a drag costs what its segments cost, not what the whole curve costs.
    fn apply_local(&mut self, cmd: &Command, ci: usize, segments: Vec<usize>) -> Result<(), String> {
        let c = self.doc.curves.get(ci).ok_or_else(|| format!("no curve {ci}"))?;
        let saved: Vec<(usize, ratbez_core::document::SegmentDoc)> = segments
            .iter()
            .map(|&s| c.segments.get(s).cloned().map(|d| (s, d)).ok_or_else(|| format!("no segment {s}")))
            .collect::<Result<_, String>>()?;
        let path = curve_path(ci, c);
        let before = self.records().then(|| self.doc.clone());
        let curve = &mut self.doc.curves[ci];
        let result = edit_curve(curve, ci, cmd).and_then(|()| {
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
        if let Some(b) = before {
            self.record(b);
        }
        self.redo.clear();
        self.changed();
        Ok(())
    }

    /// Apply a surface command: validated on the surface it changes, one undo step (or part of a group).
    pub fn apply_surface(&mut self, cmd: &crate::surface_edit::SurfaceCommand) -> Result<(), String> {
        let mut next = self.doc.clone();
        let i = crate::surface_edit::edit(&mut next, cmd)?;
        let s = &next.surfaces[i];
        s.to_surface(&ratbez_core::document::surface_path(i, s)).map_err(|e| e.to_string())?;
        if next == self.doc {
            return Ok(());
        }
        let before = std::mem::replace(&mut self.doc, next);
        if self.records() {
            self.record(before);
        }
        self.redo.clear();
        self.changed();
        Ok(())
    }

    /// Replace the whole document (e.g. a re-read file) as one undoable step.
    pub fn replace(&mut self, doc: Document) -> Result<(), String> {
        doc.validate().map_err(|e| e.to_string())?;
        self.undo.push(std::mem::replace(&mut self.doc, doc));
        self.redo.clear();
        self.changed();
        Ok(())
    }

    /// Whether the next change opens an undo step (outside a group, or the first change of one).
    fn records(&self) -> bool {
        !(self.group_depth > 0 && self.group_started)
    }

    /// Keep `before` as the state one undo returns to.
    fn record(&mut self, before: Document) {
        self.undo.push(before);
        if self.undo.len() > HISTORY {
            self.undo.remove(0);
        }
        self.group_started = self.group_depth > 0;
    }

    fn changed(&mut self) {
        self.dirty = true;
        self.revision += 1;
    }

    /// Undo one step; false if there is none.
    pub fn undo(&mut self) -> bool {
        match self.undo.pop() {
            Some(d) => {
                self.redo.push(std::mem::replace(&mut self.doc, d));
                self.changed();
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
                self.changed();
                true
            }
            None => false,
        }
    }
}

/// Apply `cmd` to a copy of curve `ci`.
fn edit_curve(c: &mut CurveDoc, ci: usize, cmd: &Command) -> Result<(), String> {
    match cmd {
        Command::MovePoint { id, to } => structure::move_point(c, *id, *to),
        Command::MovePoints { moves } => {
            if let Some((id, _)) = moves.iter().find(|(id, _)| id.curve != ci) {
                return Err(format!("point {id:?} is not on curve {ci}"));
            }
            moves.iter().try_for_each(|(id, to)| structure::move_point(c, *id, *to))
        }
        Command::SetWeight { id, value } => {
            let w = c
                .segments
                .get_mut(id.segment)
                .and_then(|s| s.weights.get_mut(id.index))
                .ok_or_else(|| format!("no weight {} in segment {}", id.index, id.segment))?;
            *w = *value;
            Ok(())
        }
        Command::SetWeights { segment, weights, .. } => {
            let s = c.segments.get_mut(*segment).ok_or_else(|| format!("no segment {segment}"))?;
            if s.weights.len() != weights.len() {
                return Err(format!("{} weights for a segment of {}", weights.len(), s.weights.len()));
            }
            s.weights = weights.clone();
            Ok(())
        }
        Command::SetFairing { spec, .. } => {
            c.fairing = spec.clone();
            Ok(())
        }
        Command::InsertPoint { segment, index, .. } => structure::insert_point(c, *segment, *index),
        Command::DeletePoint { id } => structure::delete_point(c, id.segment, id.index),
        Command::ElevateDegree { segment, .. } => structure::elevate(c, *segment, ci),
        Command::AppendSegment { .. } => structure::append_segment(c),
        Command::DeleteSegment { segment, .. } => structure::delete_segment(c, *segment),
        Command::SetClosed { closed, .. } => structure::set_closed(c, *closed),
    }
}
