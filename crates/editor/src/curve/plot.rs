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
}

impl CurvaturePlot {
    /// The plot of curve `ci` for the session's revision, with the view plane's normal `plane` (for the sign).
    pub fn update(&mut self, s: &Session, ci: usize, plane: ratbez_core::DVec3) {
        let key = Some((s.doc.revision(), ci));
        if self.key == key {
            return;
        }
        *self = CurvaturePlot { key, ..Default::default() };
        let segs: Vec<_> = s.geometry().segments(ci).collect();
        // In the view plane when every control point is: then the sign of (X'×X'')·n is the turning sense.
        self.signed = segs.iter().all(|(_, g)| g.points().iter().all(|p| (p - g.points()[0]).dot(plane).abs() < 1e-12));
        let mut arc = 0.0;
        for (k, (si, seg)) in segs.iter().enumerate() {
            if k > 0 {
                self.joints.push(arc);
            }
            let mut last = seg.eval(0.0);
            for j in 0..=SAMPLES {
                let t = j as f64 / SAMPLES as f64;
                let d = seg.eval_d3(t);
                arc += d[0].distance(last);
                last = d[0];
                let kappa = seg.curvature(t);
                let sign = if self.signed && d[1].cross(d[2]).dot(plane) < 0.0 { -1.0 } else { 1.0 };
                self.samples.push((*si, t, arc, sign * kappa));
            }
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
    let line: Vec<Pos2> = p.samples.iter().map(|x| to(x.2, x.3)).collect();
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
