//! The curvature plot under the canvas: κ of the active curve against arclength (signed for a curve in the
//! view plane, positive turning counter-clockwise as seen; |κ| for a curve out of it), the joints as
//! vertical lines. Hovering the plot marks the point on the curve (with its osculating circle); hovering the
//! curve marks its place in the plot. Recomputed when the document changes, so it follows a drag.

use egui::{Pos2, Sense};
use ratbez_core::curve::ParamCurve;

use super::CurveWorkspace;
use crate::render::palette::{egui_colour, AXIS, CURVE, GRID, HOT, JOINT_G1};
use crate::session::Session;

/// Samples per segment.
const SAMPLES: usize = 64;

/// The plotted curve: per sample its segment, local t, arclength and curvature; the joints' arclengths.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CurvaturePlot {
    /// The document revision and curve it was made from.
    pub key: Option<(u64, usize)>,
    /// (segment, local t, arclength s, κ).
    pub samples: Vec<(usize, f64, f64, f64)>,
    /// Arclength at each joint.
    pub joints: Vec<f64>,
    /// Whether κ is signed (the curve lies in the view plane).
    pub signed: bool,
    /// Per segment, what its samples were made from and they: a drag changes a few segments of a long
    /// curve, and only those are sampled again (the arclengths are then summed anew).
    segments: Vec<SegmentPlot>,
}

#[derive(Debug, Clone, PartialEq)]
struct SegmentPlot {
    /// The segment's index, its document entry, the view plane's normal and whether κ is signed.
    made_from: (usize, ratbez_core::document::SegmentDoc, [u64; 3], bool),
    /// (local t, arclength from the segment's start, κ).
    samples: Vec<(f64, f64, f64)>,
}

impl SegmentPlot {
    fn new(
        si: usize,
        seg: &ratbez_core::curve::RationalBezier,
        doc: &ratbez_core::document::SegmentDoc,
        plane: ratbez_core::DVec3,
        signed: bool,
    ) -> Self {
        let mut arc = 0.0;
        let mut last = seg.eval(0.0);
        let samples = (0..=SAMPLES)
            .map(|j| {
                let t = j as f64 / SAMPLES as f64;
                let d = seg.eval_d3(t);
                arc += d[0].distance(last);
                last = d[0];
                let sign = if signed && d[1].cross(d[2]).dot(plane) < 0.0 { -1.0 } else { 1.0 };
                (t, arc, sign * seg.curvature(t))
            })
            .collect();
        SegmentPlot { made_from: (si, doc.clone(), plane.to_array().map(f64::to_bits), signed), samples }
    }
}

impl CurvaturePlot {
    /// The plot of curve `ci` for the session's revision, with the view plane's normal `plane` (for the sign).
    pub fn update(&mut self, s: &Session, ci: usize, plane: ratbez_core::DVec3) {
        let key = Some((s.doc.revision(), ci));
        if self.key == key {
            return;
        }
        let Some(curve) = s.doc.document().curves.get(ci) else {
            *self = CurvaturePlot { key, ..Default::default() };
            return;
        };
        let segs: Vec<_> = s.geometry().segments(ci).collect();
        // In the view plane when every control point is: then the sign of (X'×X'')·n is the turning sense.
        let signed = segs.iter().all(|(_, g)| g.points().iter().all(|p| (p - g.points()[0]).dot(plane).abs() < 1e-12));
        let bits = plane.to_array().map(f64::to_bits);
        let mut old = std::mem::take(&mut self.segments).into_iter();
        let segments = segs
            .iter()
            .map(|(si, seg)| {
                let doc = &curve.segments[*si];
                // Segments keep their order, so the old entry for this one is the next that matches or none.
                match old.next() {
                    Some(p)
                        if p.made_from.0 == *si
                            && p.made_from.1 == *doc
                            && p.made_from.2 == bits
                            && p.made_from.3 == signed =>
                    {
                        p
                    }
                    _ => SegmentPlot::new(*si, seg, doc, plane, signed),
                }
            })
            .collect();
        *self = CurvaturePlot { key, signed, segments, ..Default::default() };
        let mut offset = 0.0;
        for (k, p) in self.segments.iter().enumerate() {
            if k > 0 {
                self.joints.push(offset);
            }
            let si = p.made_from.0;
            self.samples.extend(p.samples.iter().map(|&(t, arc, kappa)| (si, t, offset + arc, kappa)));
            offset += p.samples.last().map_or(0.0, |x| x.1);
        }
    }
}

/// Draw the plot of the active curve in the rest of `ui`.
pub fn plot(ws: &mut CurveWorkspace, s: &Session, ui: &mut egui::Ui) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::hover());
    let rect = response.rect.shrink(6.0);
    painter.rect_filled(response.rect, 0.0, egui_colour(crate::render::BACKGROUND));
    let Some(view) = ws.view else { return };
    let ci = ws.active_curve;
    ws.plot.update(s, ci, view.plane());
    let p = &ws.plot;
    let Some(&(_, _, total, _)) = p.samples.last() else { return };
    let (lo, hi) = p.samples.iter().fold((0.0f64, 0.0f64), |(l, h), x| (l.min(x.3), h.max(x.3)));
    let span = (hi - lo).max(1e-12);
    let to = |arc: f64, k: f64| {
        Pos2::new(
            rect.left() + (arc / total.max(1e-300)) as f32 * rect.width(),
            rect.bottom() - ((k - lo) / span) as f32 * rect.height(),
        )
    };
    let stroke = |c| egui::Stroke::new(1.0, egui_colour(c));
    painter.line_segment([to(0.0, 0.0), to(total, 0.0)], stroke(AXIS));
    for j in &p.joints {
        painter.line_segment([to(*j, lo), to(*j, hi)], stroke(GRID));
    }
    let line = envelope(p.samples.iter().map(|x| to(x.2, x.3)));
    painter.add(egui::Shape::line(line, egui::Stroke::new(1.5, egui_colour(CURVE))));
    let label = if p.signed { "κ (signed) against arclength" } else { "|κ| against arclength" };
    let text = format!("{label}: {lo:.4} … {hi:.4}, length {total:.4}");
    painter.text(rect.left_top(), egui::Align2::LEFT_TOP, text, egui::FontId::proportional(12.0), egui_colour(AXIS));
    // Hover on the plot: the nearest sample marks the curve; hover on the curve: its place here.
    ws.marks.plot_hover = response.hover_pos().and_then(|h| {
        let arc = (h.x - rect.left()) as f64 / rect.width() as f64 * total;
        p.samples.iter().min_by(|a, b| (a.2 - arc).abs().total_cmp(&(b.2 - arc).abs())).map(|x| (ci, x.0, x.1))
    });
    let marked = ws.marks.plot_hover.or(ws.marks.on_curve.filter(|m| m.0 == ci));
    if let Some(x) = marked.and_then(|(_, si, t)| {
        let key = |x: &(usize, f64, f64, f64)| ((x.0 != si) as u8, (x.1 - t).abs());
        p.samples.iter().min_by(|a, b| key(a).0.cmp(&key(b).0).then(key(a).1.total_cmp(&key(b).1)))
    }) {
        painter.line_segment([to(x.2, lo), to(x.2, hi)], stroke(HOT));
        painter.circle_filled(to(x.2, x.3), 3.5, egui_colour(JOINT_G1));
    }
}

/// The polyline through `points` (left to right) as drawn on whole pixel columns: in each column its first,
/// lowest, highest and last point, in their order. Drawn, it covers the same pixels as the full polyline
/// (every vertical run of a column and the joins to its neighbours are kept) with at most four points a
/// column: 200 segments of 65 samples are ~13 000 points on ~1 000 columns.
fn envelope(points: impl IntoIterator<Item = Pos2>) -> Vec<Pos2> {
    let mut out = Vec::new();
    // The current column's first, lowest, highest and last points, as (order, point).
    let mut column: Option<(i64, [(usize, Pos2); 4])> = None;
    let flush = |out: &mut Vec<Pos2>, mut c: [(usize, Pos2); 4]| {
        c.sort_by_key(|x| x.0);
        let mut last = usize::MAX;
        for (k, p) in c {
            if k != last {
                out.push(p);
                last = k;
            }
        }
    };
    for (k, p) in points.into_iter().enumerate() {
        let x = p.x.floor() as i64;
        match &mut column {
            Some((cx, c)) if *cx == x => {
                if p.y < c[1].1.y {
                    c[1] = (k, p);
                }
                if p.y > c[2].1.y {
                    c[2] = (k, p);
                }
                c[3] = (k, p);
            }
            _ => {
                if let Some((_, c)) = column.take() {
                    flush(&mut out, c);
                }
                column = Some((x, [(k, p); 4]));
            }
        }
    }
    if let Some((_, c)) = column {
        flush(&mut out, c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// After a move of one point, the plot kept from before and updated equals one made afresh.
    #[test]
    fn an_updated_plot_equals_a_fresh_one() {
        let mut s = Session::of(crate::app::workloads::quintic_chain(12));
        let plane = ratbez_core::DVec3::Z;
        let mut kept = CurvaturePlot::default();
        kept.update(&s, 0, plane);
        let id = crate::curve::PointId { curve: 0, segment: 5, index: 2 };
        let p = s.doc.point(id).unwrap();
        s.doc.apply(&crate::curve::Command::MovePoints { moves: vec![(id, [p[0], p[1] + 0.2, 0.0])] }).unwrap();
        s.refresh();
        kept.update(&s, 0, plane);
        let mut fresh = CurvaturePlot::default();
        fresh.update(&s, 0, plane);
        assert_eq!(kept.samples.len(), 12 * (SAMPLES + 1));
        assert_eq!((kept.signed, &kept.joints), (fresh.signed, &fresh.joints));
        assert_eq!(kept.samples, fresh.samples);
        // And the moved segment's curvature did change.
        let mut before = CurvaturePlot::default();
        before.update(&Session::of(crate::app::workloads::quintic_chain(12)), 0, plane);
        let at = |p: &CurvaturePlot| p.samples.iter().find(|x| x.0 == 5 && x.1 == 0.5).unwrap().3;
        assert!((at(&kept) - at(&before)).abs() > 1e-3);
    }

    /// Per pixel column, the envelope's lowest and highest point are the polyline's, its points are some of
    /// the polyline's in their order, the ends are kept, and a column holds at most four.
    #[test]
    fn the_envelope_keeps_each_columns_range_and_the_order() {
        let points: Vec<Pos2> =
            (0..5000).map(|i| Pos2::new(i as f32 * 0.073, (i as f32 * 0.37).sin() * 40.0 + (i % 7) as f32)).collect();
        let e = envelope(points.iter().copied());
        assert!(e.len() < points.len() / 4, "{} of {}", e.len(), points.len());
        assert_eq!((e[0], *e.last().unwrap()), (points[0], *points.last().unwrap()));
        let mut at = 0;
        for p in &e {
            at += points[at..].iter().position(|q| q == p).expect("a point of the polyline, in order");
        }
        let range = |ps: &[Pos2], x: i64| {
            ps.iter()
                .filter(|p| p.x.floor() as i64 == x)
                .fold((f32::MAX, f32::MIN, 0), |(lo, hi, n), p| (lo.min(p.y), hi.max(p.y), n + 1))
        };
        for x in 0..=(points.last().unwrap().x as i64) {
            let (a, b) = (range(&points, x), range(&e, x));
            assert_eq!((a.0, a.1), (b.0, b.1), "column {x}");
            assert!(b.2 <= 4, "column {x} holds {}", b.2);
        }
    }
}
