//! What the canvas shows, as a list of screen-space primitives built from the document, the view and the
//! display settings. The same scene is painted by egui, written as SVG and rasterised to PNG
//! ([`crate::render::export`]), so an export is exactly what is on screen. Curve samples are cached per segment and
//! recomputed only for segments whose document entry changed (a drag resamples the touched segments only).

use ratbez_core::curve::{Joint, ParamCurve, RationalBezier};
use ratbez_core::document::{At, CriterionName, Document};
use ratbez_core::DVec3;

use super::lod::{self, Detail, Run};
use super::outcomes::Outcomes;
use super::view::{grid_step, View};
use super::PointId;
use crate::render::palette::*;
use crate::render::{Prim, Scene};
use crate::session::Session;
use ratbez_opt::Side;

pub use super::display::{Display, Marks, OffsetKind};

/// The colour of a joint marker: green C2, teal G2, blue C1, yellow G1, orange G0, red broken.
pub fn joint_colour(j: &Joint) -> crate::render::Rgba {
    if j.c2 {
        JOINT_C2
    } else if j.g2 {
        JOINT_G2
    } else if j.c1 {
        JOINT_C1
    } else if j.g1 {
        JOINT_G1
    } else if j.g0 {
        JOINT_G0
    } else {
        JOINT_BROKEN
    }
}

/// A short text of the joint report.
pub fn joint_summary(j: &Joint) -> String {
    let flags: Vec<&str> = [(j.g0, "G0"), (j.g1, "G1"), (j.g2, "G2"), (j.c1, "C1"), (j.c2, "C2")]
        .iter()
        .filter(|f| f.0)
        .map(|f| f.1)
        .collect();
    format!(
        "joint after segment {} (u = {}): {}; gap {:.2e}, angle {:.2e} rad, κ {:.4} | {:.4}",
        j.index,
        j.knot,
        if flags.is_empty() { "broken".to_string() } else { flags.join(" ") },
        j.position_gap,
        j.tangent_angle,
        j.curvature[0],
        j.curvature[1]
    )
}

pub use super::display::offset_mode;

/// An offset scale that makes the longest teeth of `kind` about `share` of the document's size (the 95th
/// percentile of the density over every segment, so one spike does not flatten the rest).
pub fn auto_scale(session: &Session, kind: OffsetKind, share: f64) -> Option<f64> {
    let doc = session.doc.document();
    let mut f = Vec::new();
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for ci in 0..doc.curves.len() {
        let mode = offset_mode(kind, doc, ci);
        for (_, rb) in session.geometry().segments(ci) {
            let b = rb.control_box();
            lo = lo.min(b.min);
            hi = hi.max(b.max);
            f.extend((0..=32).map(|k| super::overlay::density(rb, k as f64 / 32.0, mode)).filter(|v| v.is_finite()));
        }
    }
    f.sort_by(|a, b| a.total_cmp(b));
    let top = *f.get((f.len() as f64 * 0.95) as usize).or(f.last())?;
    let size = (hi - lo).max_element();
    (top > 0.0 && size.is_finite() && size > 0.0).then(|| share * size / top)
}

pub use super::samples::SampleCache;
pub use super::view::view_plane;

/// The screen position of the weight handle of a control point (fairing off): above the point.
pub fn weight_handle(screen: [f32; 2]) -> [f32; 2] {
    [screen[0], screen[1] - 16.0]
}

/// The model points of the two-parameter markers of a segment (criterion stiffness at [a, b], local
/// parameters: `eval` takes the local t).
pub fn param_markers(seg: &RationalBezier, at: At) -> Option<[DVec3; 2]> {
    match at {
        At::Params(a, b) => Some([seg.eval(a), seg.eval(b)]),
        At::Ends => None,
    }
}

/// Build the scene of the session's document in the screen rectangle [min, min + size].
pub fn build(
    session: &Session,
    view: &View,
    display: &Display,
    (marks, outcomes): (&Marks, &Outcomes),
    cache: &mut SampleCache,
    [min, size]: [[f32; 2]; 2],
) -> Scene {
    let doc = session.doc.document();
    let to = |p: DVec3| {
        let s = view.to_screen(p.to_array());
        [s[0] as f32, s[1] as f32]
    };
    let plane = view_plane(view);
    let mut prims = Vec::new();
    if display.grid {
        prims.extend(grid(view, min, size));
    }
    cache.sync(session);
    cache.resampled = 0;
    let mut coloured: Vec<Coloured> = Vec::new();
    let scale = display.scale;
    let canvas = [min, size];
    // Per curve and segment, how much of it is drawn (culling and level of detail, see `lod`).
    let mut details: Vec<Vec<Detail>> = Vec::with_capacity(doc.curves.len());
    let mut run = Run::default();
    for (ci, c) in doc.curves.iter().enumerate() {
        let at = c.fairing.as_ref().filter(|f| f.criterion == CriterionName::Stiffness).map(|f| f.at());
        let mut detail = vec![Detail::Hidden; c.segments.len()];
        for si in 0..c.segments.len() {
            let colour = match (marks.curve == Some(ci), display.segment_colours) {
                (true, _) => SELECTED,
                (false, true) => SEGMENTS[si % SEGMENTS.len()],
                (false, false) => CURVE,
            };
            let Some(e) = cache.segment(session, ci, si, display.offset, display.samples, plane) else {
                run.flush(&mut prims);
                continue;
            };
            let Some(rb) = session.geometry().segment(ci, si) else { continue };
            let sb = lod::screen_box(e, view, display.offset.map(|_| scale));
            let d = lod::detail(sb, canvas);
            detail[si] = d;
            let (tc, ec) = if display.segment_colours { (colour, colour) } else { (TEETH, ENVELOPE) };
            if d == Detail::Hidden {
                run.flush(&mut prims);
                continue;
            }
            if d == Detail::Minimal && !display.density_colours {
                run.add(e, [colour, tc, ec], display.offset.map(|_| scale), &to, &mut prims);
                continue;
            }
            run.flush(&mut prims);
            let s = &e.samples;
            let idx = lod::sample_indices(s.points.len(), (sb[1][0] - sb[0][0]).max(sb[1][1] - sb[0][1]), e.peak, d);
            let pick = |v: &[DVec3]| -> Vec<DVec3> { idx.iter().filter_map(|&k| v.get(k).copied()).collect() };
            if display.polygon && d >= Detail::Reduced {
                let pts = rb.points().iter().map(|p| to(*p));
                prims.push(Prim::Polyline { points: pts.collect(), width: 1.0, colour: POLYGON });
            }
            if display.ghost {
                prims.push(Prim::Polyline { points: decimated(&pick(&e.ghost), to), width: 1.0, colour: GHOST });
            }
            if display.density_colours {
                // Coloured after the loop, once the range over every segment is known.
                for (j, &k) in idx.iter().enumerate() {
                    let f = s.offsets[k].length();
                    let tooth =
                        display.offset.is_some().then(|| [to(s.points[k]), to(s.points[k] + s.offsets[k] * scale)]);
                    let next = idx.get(j + 1).map(|&n| [to(s.points[k]), to(s.points[n])]);
                    let f_next = idx.get(j + 1).map_or(f, |&n| 0.5 * (f + s.offsets[n].length()));
                    coloured.push((f, f_next, next, tooth));
                }
            } else if display.offset.is_some() {
                let teeth: Vec<(DVec3, DVec3)> =
                    idx.iter().map(|&k| (s.points[k], s.points[k] + s.offsets[k] * scale)).collect();
                prims.push(Prim::Lines {
                    lines: teeth.iter().map(|(b, t)| [to(*b), to(*t)]).collect(),
                    width: 1.0,
                    colour: tc,
                });
                prims.push(Prim::Polyline {
                    points: teeth.iter().map(|(_, t)| to(*t)).collect(),
                    width: 1.0,
                    colour: ec,
                });
            }
            if !display.density_colours {
                prims.push(Prim::Polyline { points: decimated(&pick(&s.points), to), width: 2.0, colour });
            }
            if d < Detail::Full {
                continue;
            }
            if display.ticks {
                let lines = e
                    .ticks
                    .iter()
                    .map(|(p, d)| {
                        let (s, q) = (to(*p), to(*p + *d));
                        let (dx, dy) = (q[0] - s[0], q[1] - s[1]);
                        let l = (dx * dx + dy * dy).sqrt().max(1e-6);
                        let n = [-dy / l * 5.0, dx / l * 5.0];
                        [[s[0] - n[0], s[1] - n[1]], [s[0] + n[0], s[1] + n[1]]]
                    })
                    .collect();
                prims.push(Prim::Lines { lines, width: 1.5, colour: CURVE });
            }
            if display.inflections {
                for p in &e.inflections {
                    prims.push(Prim::Square { centre: to(*p), half: 3.5, colour: INFLECTION });
                }
                for p in &e.extrema {
                    prims.push(Prim::Disc { centre: to(*p), radius: 3.5, colour: EXTREMUM });
                }
            }
            if let Some(at) = at {
                for p in param_markers(rb, at).into_iter().flatten() {
                    prims.push(Prim::Disc { centre: to(p), radius: 5.0, colour: MARKER });
                }
            }
        }
        run.flush(&mut prims);
        details.push(detail);
    }
    run.flush(&mut prims);
    cache.checked();
    cache.colour_range = None;
    if display.density_colours && !coloured.is_empty() {
        prims.extend(density_prims(&coloured, &mut cache.colour_range));
    }
    if display.joints {
        let joints = cache.joints(session);
        let unreachable = cache.unreachable(session);
        for (ci, js) in joints.iter().enumerate() {
            for j in js {
                if details[ci].get(j.index).is_none_or(|d| *d < Detail::Reduced) {
                    continue;
                }
                let Some(p) = session.geometry().segment(ci, j.index).and_then(|s| s.points().last()) else { continue };
                let q = to(*p);
                prims.push(Prim::Square { centre: q, half: 6.0, colour: joint_colour(j) });
                // A joint weights cannot make G2 on a G2 curve: crossed out (its reason is in the hover).
                if unreachable.get(ci).and_then(|u| u.get(j.index)).is_some_and(|r| r.is_some()) {
                    let (a, b) = ([q[0] - 9.0, q[1] - 9.0], [q[0] + 9.0, q[1] + 9.0]);
                    let lines = vec![[a, b], [[a[0], b[1]], [b[0], a[1]]]];
                    prims.push(Prim::Lines { lines, width: 2.0, colour: JOINT_BROKEN });
                }
            }
        }
    }
    for (ci, c) in doc.curves.iter().enumerate() {
        let handles = c.fairing.is_none();
        for (si, s) in session.geometry().segments(ci) {
            let d = details[ci].get(si).copied().unwrap_or(Detail::Full);
            let last = s.points().len() - 1;
            for (k, p) in s.points().iter().enumerate() {
                let id = PointId { curve: ci, segment: si, index: k };
                let marked = marks.hover == Some(id) || marks.selection.contains(&id);
                let shown = match d {
                    Detail::Full => true,
                    Detail::Reduced => k == 0 || k == last,
                    Detail::Minimal | Detail::Hidden => false,
                };
                // A weight on its bound is shown at every level of detail of a segment on the canvas.
                let bound = if d == Detail::Hidden { None } else { outcomes.bound_of(doc, id) };
                if !(shown || marked || bound.is_some()) {
                    continue;
                }
                let q = to(*p);
                let (radius, colour) = if marks.hover == Some(id) {
                    (6.0, HOT)
                } else if marks.selection.contains(&id) {
                    (5.5, SELECTED)
                } else {
                    (4.0, POINT)
                };
                prims.push(Prim::Disc { centre: q, radius, colour });
                if let Some(side) = bound {
                    prims.push(bound_ring(q, side));
                }
                if handles {
                    prims.push(Prim::Square { centre: weight_handle(q), half: 3.0, colour: HANDLE });
                }
            }
        }
    }
    if let Some(c) = marks
        .on_curve
        .or(marks.plot_hover)
        .filter(|_| display.osculating)
        .and_then(|(ci, si, t)| session.geometry().segment(ci, si).and_then(|seg| osculating_circle(seg, t)))
    {
        prims.push(Prim::Polyline { points: c.iter().map(|p| to(*p)).collect(), width: 1.0, colour: OSCULATING });
    }
    if let Some(pts) = marks.pen.as_ref().filter(|p| !p.is_empty()) {
        prims.extend(pen_preview(pts, &to));
    }
    if let Some([a, b]) = marks.rubber_band {
        let pts = vec![a, [b[0], a[1]], b, [a[0], b[1]], a];
        prims.push(Prim::Polyline { points: pts, width: 1.0, colour: SELECTED });
    }
    Scene { image_at: None, min, size, background: BACKGROUND, prims }
}

/// The ring around a control point whose weight rests on its bound after fairing: a circle of 9 px, open at the
/// top for the lower bound and at the bottom for the upper one (the gap points the way the weight would go).
fn bound_ring(q: [f32; 2], side: Side) -> Prim {
    let gap = if side == Side::Lower { -std::f32::consts::FRAC_PI_2 } else { std::f32::consts::FRAC_PI_2 };
    let points = (0..=20)
        .map(|k| {
            let a = gap + 0.35 + (std::f32::consts::TAU - 0.7) * k as f32 / 20.0;
            [q[0] + 9.0 * a.cos(), q[1] + 9.0 * a.sin()]
        })
        .collect();
    Prim::Polyline { points, width: 2.0, colour: AT_BOUND }
}

/// One sample for the density colours: |f| there, |f| on the interval after it, that interval and the
/// sample's tooth, in screen points.
type Coloured = (f64, f64, Option<[[f32; 2]; 2]>, Option<[[f32; 2]; 2]>);

/// The curve and its teeth coloured by the density |f| (32 bands over 0 … the 98th percentile), one
/// primitive per band.
fn density_prims(coloured: &[Coloured], range: &mut Option<[f64; 2]>) -> Vec<Prim> {
    let mut values: Vec<f64> = coloured.iter().map(|c| c.0).filter(|v| v.is_finite()).collect();
    values.sort_by(|a, b| a.total_cmp(b));
    let top = values.get((values.len() as f64 * 0.98) as usize).or(values.last()).copied().unwrap_or(1.0).max(1e-300);
    *range = Some([0.0, top]);
    const BANDS: usize = 32;
    let band = |f: f64| (((f / top).clamp(0.0, 1.0) * (BANDS - 1) as f64).round()) as usize;
    let (mut curve, mut teeth) = (vec![Vec::new(); BANDS], vec![Vec::new(); BANDS]);
    for (f, f_next, interval, tooth) in coloured {
        if let Some(l) = interval {
            curve[band(*f_next)].push(*l);
        }
        if let Some(l) = tooth {
            teeth[band(*f)].push(*l);
        }
    }
    let colour =
        |b: usize| to_rgba(crate::render::palette::colour(b as f64 / (BANDS - 1) as f64, [0.0, 1.0], false), 1.0);
    let mut prims = Vec::new();
    for (b, lines) in teeth.into_iter().enumerate().filter(|(_, l)| !l.is_empty()) {
        prims.push(Prim::Lines { lines, width: 1.0, colour: colour(b) });
    }
    for (b, lines) in curve.into_iter().enumerate().filter(|(_, l)| !l.is_empty()) {
        prims.push(Prim::Lines { lines, width: 3.0, colour: colour(b) });
    }
    prims
}

/// The osculating circle at local `t` (centre X + N/κ, radius 1/κ, in the osculating plane), or `None`
/// where the curvature is 0 or not defined.
pub fn osculating_circle(seg: &RationalBezier, t: f64) -> Option<Vec<DVec3>> {
    let f = seg.frame(t);
    let k = f.curvature;
    if !(k.is_finite() && k > 1e-12 && f.normal.is_finite()) {
        return None;
    }
    let (r, centre) = (1.0 / k, seg.eval(t) + f.normal / k);
    Some(
        (0..=96)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 96.0;
                centre + r * (a.cos() * -f.normal + a.sin() * f.tangent)
            })
            .collect(),
    )
}

/// The pen's unfinished segment: its control polygon, the polynomial segment through it, its points.
fn pen_preview(pts: &[[f64; 3]], to: &impl Fn(DVec3) -> [f32; 2]) -> Vec<Prim> {
    let model: Vec<DVec3> = pts.iter().map(|p| DVec3::from_array(*p)).collect();
    let mut prims = vec![Prim::Polyline { points: model.iter().map(|p| to(*p)).collect(), width: 1.0, colour: HOT }];
    if let Ok(seg) = RationalBezier::polynomial(model.clone()) {
        let curve = (0..=64).map(|k| to(seg.eval(k as f64 / 64.0))).collect();
        prims.push(Prim::Polyline { points: curve, width: 2.0, colour: MARKER });
    }
    prims.extend(model.iter().map(|p| Prim::Disc { centre: to(*p), radius: 4.0, colour: HOT }));
    prims
}

/// Screen points of a polyline, dropping points within half a pixel of the last kept one (the last point is
/// always kept): a zoomed-out curve costs what its screen size costs.
fn decimated(points: &[DVec3], to: impl Fn(DVec3) -> [f32; 2]) -> Vec<[f32; 2]> {
    let mut out: Vec<[f32; 2]> = Vec::with_capacity(points.len());
    for (k, p) in points.iter().enumerate() {
        let q = to(*p);
        let keep = match out.last() {
            None => true,
            Some(l) => k + 1 == points.len() || (q[0] - l[0]).powi(2) + (q[1] - l[1]).powi(2) >= 0.25,
        };
        if keep {
            out.push(q);
        }
    }
    out
}

fn grid(view: &View, min: [f32; 2], size: [f32; 2]) -> Vec<Prim> {
    let step = grid_step(view);
    let lo = view.to_model([min[0] as f64, (min[1] + size[1]) as f64], [0.0; 3]);
    let hi = view.to_model([(min[0] + size[0]) as f64, min[1] as f64], [0.0; 3]);
    let (a, b) = view.axes;
    let mut lines = Vec::new();
    let mut axes = Vec::new();
    let mut k = (lo[a] / step).floor() as i64;
    while (k as f64) * step <= hi[a] && lines.len() < 400 {
        let x = view.to_screen(with(a, k as f64 * step))[0] as f32;
        let l = [[x, min[1]], [x, min[1] + size[1]]];
        if k == 0 {
            axes.push(l)
        } else {
            lines.push(l)
        }
        k += 1;
    }
    let mut k = (lo[b] / step).floor() as i64;
    while (k as f64) * step <= hi[b] && lines.len() < 800 {
        let y = view.to_screen(with(b, k as f64 * step))[1] as f32;
        let l = [[min[0], y], [min[0] + size[0], y]];
        if k == 0 {
            axes.push(l)
        } else {
            lines.push(l)
        }
        k += 1;
    }
    vec![Prim::Lines { lines, width: 1.0, colour: GRID }, Prim::Lines { lines: axes, width: 1.0, colour: AXIS }]
}

fn with(axis: usize, v: f64) -> [f64; 3] {
    let mut p = [0.0; 3];
    p[axis] = v;
    p
}

/// The model box of every control point and curve, in the view axes.
pub fn model_box(doc: &Document, axes: (usize, usize)) -> Option<([f64; 2], [f64; 2])> {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for i in 0..doc.curves.len() {
        let c = doc.composite(i).ok()?;
        for s in c.segments() {
            let b = s.bounding_box().union(&s.control_box());
            lo = lo.min(b.min);
            hi = hi.max(b.max);
        }
    }
    if !lo.is_finite() {
        return None;
    }
    let (a, b) = axes;
    Some(([lo[a], lo[b]], [hi[a], hi[b]]))
}

/// The two model axes in which the control points spread most (the default projection).
pub fn best_axes(doc: &Document) -> (usize, usize) {
    let Some((lo, hi)) = model_box(doc, (0, 1))
        .zip(model_box(doc, (1, 2)))
        .map(|((l0, h0), (l1, h1))| (DVec3::new(l0[0], l0[1], l1[1]), DVec3::new(h0[0], h0[1], h1[1])))
    else {
        return (0, 1);
    };
    let ext = hi - lo;
    let mut axes = [0usize, 1, 2];
    axes.sort_by(|a, b| ext[*b].total_cmp(&ext[*a]));
    (axes[0].min(axes[1]), axes[0].max(axes[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The markers sit on the curve at the local parameters a, b of a segment whose interval is not [0, 1]
    /// (de Casteljau's point, not the evaluation the markers use).
    #[test]
    fn two_parameter_markers_lie_on_a_segment_of_any_interval() {
        let pts = [[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]].map(|p| DVec3::new(p[0], p[1], 0.0)).to_vec();
        let seg = RationalBezier::with_interval(pts, vec![1.0, 0.8, 1.3, 1.0], [2.0, 3.5]).unwrap();
        let [pa, pb] = param_markers(&seg, At::Params(0.25, 0.75)).unwrap();
        assert!(pa.distance(seg.eval_d3_casteljau(0.25)[0]) < 1e-12, "{pa:?}");
        assert!(pb.distance(seg.eval_d3_casteljau(0.75)[0]) < 1e-12, "{pb:?}");
    }
}
