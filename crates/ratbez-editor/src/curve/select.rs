//! Whole curves as objects: hit-testing a curve by its drawn shape, and the distinct control points that
//! move when it is dragged.

use egui::Pos2;
use ratbez_core::curve::ParamCurve;
use ratbez_core::DVec3;

use super::samples::SampleCache;
use super::view::View;
use super::PointId;
use crate::session::Session;

/// The curve whose drawn shape passes within `radius` pixels of `at` (the nearest one).
pub fn curve_at(s: &Session, cache: &SampleCache, view: &View, at: Pos2, radius: f32) -> Option<usize> {
    point_on_curve(s, cache, view, at, radius).map(|(c, _, _)| c)
}

/// The point of a curve's drawn shape nearest to `at` within `radius` pixels: (curve, segment, local t).
/// The drawn samples are used where they are current (a hover costs no evaluation), else the segment is
/// sampled here.
pub fn point_on_curve(
    s: &Session,
    cache: &SampleCache,
    view: &View,
    at: Pos2,
    radius: f32,
) -> Option<(usize, usize, f64)> {
    const STEPS: usize = 48;
    let mut best: Option<(f32, (usize, usize, f64))> = None;
    let screen = |p: DVec3| {
        let q = view.to_screen(p.to_array());
        egui::pos2(q[0] as f32, q[1] as f32)
    };
    for ci in 0..s.doc.document().curves.len() {
        for (si, seg) in s.geometry().segments(ci) {
            let pts: Vec<Pos2> = match cache.points(s, ci, si) {
                Some(drawn) => drawn.iter().map(|p| screen(*p)).collect(),
                None => (0..=STEPS).map(|k| screen(seg.eval(k as f64 / STEPS as f64))).collect(),
            };
            let steps = (pts.len() - 1).max(1) as f64;
            for (k, w) in pts.windows(2).enumerate() {
                let (d, f) = distance_to_segment(at, w[0], w[1]);
                if d <= radius && best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, (ci, si, (k as f64 + f as f64) / steps)));
                }
            }
        }
    }
    best.map(|(_, p)| p)
}

/// The distance from `p` to the screen segment [a, b] and where along it the nearest point lies.
fn distance_to_segment(p: Pos2, a: Pos2, b: Pos2) -> (f32, f32) {
    let ab = b - a;
    let t = if ab.length_sq() > 0.0 { ((p - a).dot(ab) / ab.length_sq()).clamp(0.0, 1.0) } else { 0.0 };
    (p.distance(a + ab * t), t)
}

/// Every control point of curve `c` once: a junction is the end of one segment and the start of the next,
/// and the seam of a closed curve its first point (the model moves their twins).
pub fn curve_points(s: &Session, c: usize) -> Vec<PointId> {
    let Some(curve) = s.doc.document().curves.get(c) else { return Vec::new() };
    let n = curve.segments.len();
    let mut ids = Vec::new();
    for (si, seg) in curve.segments.iter().enumerate() {
        let first = usize::from(si > 0);
        let last = if curve.closed && si + 1 == n { seg.points.len() - 1 } else { seg.points.len() };
        ids.extend((first..last).map(|k| PointId { curve: c, segment: si, index: k }));
    }
    ids
}
