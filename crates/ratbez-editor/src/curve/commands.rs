//! The curve edits: commands on control points, weights, criteria and structure, applied through
//! [`EditorDocument`]'s validated edits (point and weight edits on the segments they touch only).

use ratbez_core::document::{CurveDoc, FairingSpec};

use super::structure;
use crate::session::EditorDocument;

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
    /// Add a segment after the last one through `points` (its first point is the curve's end, so `points`
    /// are the others), with unit weights.
    AddSegment { curve: usize, points: Vec<[f64; 3]> },
    /// Rename a curve.
    Rename { curve: usize, name: String },
    /// Put a curve on a CAD layer, or on none.
    SetLayer { curve: usize, layer: Option<String> },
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
            | Command::SetClosed { curve, .. }
            | Command::AddSegment { curve, .. }
            | Command::Rename { curve, .. }
            | Command::SetLayer { curve, .. } => *curve,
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
                | Command::AddSegment { .. }
        )
    }
}

impl EditorDocument {
    /// The control point's model coordinates.
    pub fn point(&self, id: PointId) -> Option<[f64; 3]> {
        let p = self.document().curves.get(id.curve)?.segments.get(id.segment)?.points.get(id.index)?;
        Some(match p.as_slice() {
            [x, y] => [*x, *y, 0.0],
            [x, y, z] => [*x, *y, *z],
            _ => return None,
        })
    }

    /// Every point id of the document.
    pub fn point_ids(&self) -> impl Iterator<Item = PointId> + '_ {
        self.document().curves.iter().enumerate().flat_map(|(ci, c)| {
            c.segments
                .iter()
                .enumerate()
                .flat_map(move |(si, s)| (0..s.points.len()).map(move |k| PointId { curve: ci, segment: si, index: k }))
        })
    }

    /// Every point that is the same point as `id` (junction neighbours, the seam of a closed curve).
    pub fn coincident(&self, id: PointId) -> Vec<PointId> {
        match self.document().curves.get(id.curve) {
            Some(c) => structure::coincident(c, id),
            None => vec![id],
        }
    }

    /// Apply a command: on success the document changes (and the history records it); on error nothing
    /// changes and the message says why.
    pub fn apply(&mut self, cmd: &Command) -> Result<(), String> {
        let ci = cmd.curve().ok_or("the command changes nothing")?;
        match self.local_segments(cmd) {
            Some(segments) => self.edit_segments(ci, &segments, |c| edit_curve(c, ci, cmd)),
            None => self.edit_curve(ci, |c| edit_curve(c, ci, cmd)),
        }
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
        Command::AddSegment { points, .. } => structure::add_segment(c, points),
        Command::Rename { name, .. } => {
            c.name = name.clone();
            Ok(())
        }
        Command::SetLayer { layer, .. } => {
            c.layer.clone_from(layer);
            Ok(())
        }
    }
}
