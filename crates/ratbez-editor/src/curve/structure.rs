//! Edits of a curve's structure, on a copy of the curve (the caller validates the result): points shared
//! by neighbouring segments move together, degrees change by one (elevation keeps the shape, inserting or
//! deleting a point does not), segments are appended or removed, and curves open or close. Parameter
//! intervals stay contiguous and fixed-weight indices that no longer exist are dropped.

use ratbez_core::document::{point3, CurveDoc, SegmentDoc};
use ratbez_core::ElementPath;

use super::PointId;
pub use crate::session::coords::{point_of, set_coords};

/// Every point of curve `c` that is the same point as `id`.
pub fn coincident(c: &CurveDoc, id: PointId) -> Vec<PointId> {
    let mut out = vec![id];
    let segs = c.segments.len();
    let Some(seg) = c.segments.get(id.segment) else { return out };
    let last = |s: usize| c.segments[s].points.len() - 1;
    let at = |segment: usize, index: usize| PointId { curve: id.curve, segment, index };
    if id.index == 0 {
        if id.segment > 0 {
            out.push(at(id.segment - 1, last(id.segment - 1)));
        } else if c.closed {
            out.push(at(segs - 1, last(segs - 1)));
        }
    }
    if id.index + 1 == seg.points.len() {
        if id.segment + 1 < segs {
            out.push(at(id.segment + 1, 0));
        } else if c.closed {
            out.push(at(0, 0));
        }
    }
    out.dedup();
    out
}

/// Move a point (and the points coincident with it), keeping 2-D points 2-D.
pub fn move_point(c: &mut CurveDoc, id: PointId, to: [f64; 3]) -> Result<(), String> {
    if !to.iter().all(|x| x.is_finite()) {
        return Err("the new position is not finite".into());
    }
    for p in coincident(c, id) {
        let q = c
            .segments
            .get_mut(p.segment)
            .and_then(|s| s.points.get_mut(p.index))
            .ok_or_else(|| format!("no point {} in segment {}", p.index, p.segment))?;
        set_coords(q, to);
    }
    Ok(())
}

/// A document point: `[x, y]` for planar curves, else `[x, y, z]`.
fn coords(q: ratbez_core::DVec3, planar: bool) -> Vec<f64> {
    if planar {
        vec![q.x, q.y]
    } else {
        q.to_array().to_vec()
    }
}

fn segment_mut(c: &mut CurveDoc, s: usize) -> Result<&mut SegmentDoc, String> {
    let n = c.segments.len();
    c.segments.get_mut(s).ok_or_else(|| format!("no segment {s} (the curve has {n})"))
}

/// A new control point halfway between points `index − 1` and `index`, with the mean of their weights.
pub fn insert_point(c: &mut CurveDoc, segment: usize, index: usize) -> Result<(), String> {
    let s = segment_mut(c, segment)?;
    if index == 0 || index >= s.points.len() {
        return Err(format!(
            "a point is inserted between two control points; {index} is not inside 1..{}",
            s.points.len()
        ));
    }
    let (a, b) = (&s.points[index - 1], &s.points[index]);
    let p: Vec<f64> = (0..a.len().max(b.len()))
        .map(|k| 0.5 * (a.get(k).copied().unwrap_or(0.0) + b.get(k).copied().unwrap_or(0.0)))
        .collect();
    let w = 0.5 * (s.weights[index - 1] + s.weights[index]);
    s.points.insert(index, p);
    s.weights.insert(index, w);
    Ok(())
}

/// Remove inner control point `index` (end points join segments: delete the segment instead).
pub fn delete_point(c: &mut CurveDoc, segment: usize, index: usize) -> Result<(), String> {
    let s = segment_mut(c, segment)?;
    let n = s.points.len();
    if index == 0 || index + 1 >= n {
        return Err(format!("point {index} is an end point of segment {segment}; delete the segment to remove it"));
    }
    if n <= 3 {
        return Err(format!("segment {segment} has degree {}; it cannot go below 1", n - 1));
    }
    s.points.remove(index);
    s.weights.remove(index);
    drop_missing_fixed(c);
    Ok(())
}

/// Degree elevation of a segment by the library (the curve is unchanged).
pub fn elevate(c: &mut CurveDoc, segment: usize, ci: usize) -> Result<(), String> {
    let path = ElementPath::default().entry("curves", ci).segment(segment);
    let s = segment_mut(c, segment)?;
    let e = s.to_segment(segment, &path).and_then(|s| s.elevate()).map_err(|e| e.located(&path).to_string())?;
    let planar = s.points.iter().all(|p| p.len() == 2);
    s.points = e.points().iter().map(|p| coords(*p, planar)).collect();
    s.weights = e.weights().to_vec();
    Ok(())
}

/// A segment of the last one's degree after it: its first inner point continues the last tangent at the
/// same distance (G1), the others go on in a straight line; unit weights.
pub fn append_segment(c: &mut CurveDoc) -> Result<(), String> {
    if c.closed {
        return Err("the curve is closed; open it before appending a segment".into());
    }
    let last = c.segments.last().ok_or("the curve has no segment")?;
    let n = last.points.len();
    let p = |k: usize| point3(&last.points[k], &ElementPath::element("point")).map_err(|e| e.to_string());
    let end = p(n - 1)?;
    let mut step = end - p(n - 2)?;
    if step.length() == 0.0 {
        step = end - p(0)?;
    }
    if step.length() == 0.0 {
        return Err("the last segment has no direction to continue".into());
    }
    let planar = last.points.iter().all(|q| q.len() == 2);
    let points = (0..n).map(|k| coords(end + step * k as f64, planar)).collect();
    let interval = last.interval.map(|[a, b]| [b, 2.0 * b - a]);
    c.segments.push(SegmentDoc { points, weights: vec![1.0; n], interval });
    Ok(())
}

/// A segment after the last one: from the curve's end through `points`, with unit weights, on the next
/// unit interval (or the next one of the last segment's length).
pub fn add_segment(c: &mut CurveDoc, points: &[[f64; 3]]) -> Result<(), String> {
    let seg = next_segment(c, points)?;
    c.segments.push(seg);
    drop_missing_fixed(c);
    Ok(())
}

/// The segment [`add_segment`] appends (the curve unchanged).
pub fn next_segment(c: &CurveDoc, points: &[[f64; 3]]) -> Result<SegmentDoc, String> {
    if c.closed {
        return Err("the curve is closed; open it before adding a segment".into());
    }
    if points.is_empty() {
        return Err("a segment needs at least one point after the curve's end".into());
    }
    let last = c.segments.last().ok_or("the curve has no segment")?;
    let start = last.points.last().cloned().ok_or("the last segment has no point")?;
    let planar = start.len() == 2 && points.iter().all(|p| p[2] == 0.0);
    let mut seg: Vec<Vec<f64>> = vec![start];
    for p in points {
        let mut q = vec![0.0; if planar { 2 } else { 3 }];
        crate::session::coords::set_coords(&mut q, *p);
        seg.push(q);
    }
    let interval = last.interval.map(|[a, b]| [b, 2.0 * b - a]);
    Ok(SegmentDoc { weights: vec![1.0; seg.len()], points: seg, interval })
}

/// Remove a segment. Removing an inner segment of an open curve joins its neighbours at the end point of
/// the one before it; a closed curve opens at the removed segment.
pub fn delete_segment(c: &mut CurveDoc, segment: usize) -> Result<(), String> {
    let n = c.segments.len();
    if segment >= n {
        return Err(format!("no segment {segment} (the curve has {n})"));
    }
    if n == 1 {
        return Err("a curve needs at least one segment; delete the curve instead".into());
    }
    if c.closed {
        c.segments.rotate_left(segment + 1);
        c.segments.pop();
        c.closed = false;
    } else {
        c.segments.remove(segment);
        if segment > 0 && segment < c.segments.len() {
            let join = c.segments[segment - 1].points.last().cloned().unwrap_or_default();
            c.segments[segment].points[0] = join;
        }
    }
    reknot(c);
    Ok(())
}

/// Close a curve (adding a straight segment of the last degree from its end to its start when they are
/// apart), or open it.
pub fn set_closed(c: &mut CurveDoc, closed: bool) -> Result<(), String> {
    if !closed {
        c.closed = false;
        return Ok(());
    }
    let first = c.segments.first().ok_or("the curve has no segment")?.points[0].clone();
    let last = c.segments.last().ok_or("the curve has no segment")?;
    let end = last.points.last().cloned().unwrap_or_default();
    let (a, b) = (
        point3(&end, &ElementPath::element("end")).map_err(|e| e.to_string())?,
        point3(&first, &ElementPath::element("start")).map_err(|e| e.to_string())?,
    );
    if a.distance(b) > 1e-12 * (1.0 + a.length()) {
        let n = last.points.len();
        let planar = end.len() == 2 && first.len() == 2;
        let points = (0..n).map(|k| coords(a.lerp(b, k as f64 / (n - 1) as f64), planar)).collect();
        let interval = last.interval.map(|[u0, u1]| [u1, 2.0 * u1 - u0]);
        c.segments.push(SegmentDoc { points, weights: vec![1.0; n], interval });
    }
    // The seam is the same point exactly.
    let seam = c.segments[0].points[0].clone();
    if let Some(p) = c.segments.last_mut().and_then(|s| s.points.last_mut()) {
        *p = seam;
    }
    c.closed = true;
    Ok(())
}

/// Make explicit intervals contiguous again, each keeping its length, from the first one's start.
fn reknot(c: &mut CurveDoc) {
    if c.segments.iter().all(|s| s.interval.is_none()) {
        return;
    }
    let mut u = c.segments[0].interval.map_or(0.0, |i| i[0]);
    for s in &mut c.segments {
        let span = s.interval.map_or(1.0, |[a, b]| b - a);
        s.interval = Some([u, u + span]);
        u += span;
    }
}

/// Fixed-weight indices beyond the smallest segment no longer exist.
fn drop_missing_fixed(c: &mut CurveDoc) {
    let min = c.segments.iter().map(|s| s.points.len()).min().unwrap_or(0);
    if let Some(f) = c.fairing.as_mut() {
        if let Some(fixed) = f.fixed.as_mut() {
            fixed.retain(|&k| k < min);
            if fixed.is_empty() {
                f.fixed = None;
            }
        }
    }
}
