//! Edges on surfaces: the part of a pcurve between an edge's vertices, and pcurves computed by point
//! inversion where a file has only the 3-D edge.

use glam::{DVec2, DVec3};
use ratbez_core::bspline::BSplineSurface;
use ratbez_core::curve::{ParamCurve, RationalBezier};

use crate::pieces::{chain, cut};

/// How far (relative to the surface's size) a vertex may be from the edge's pcurve on the surface: files
/// place vertices to their own tolerance, usually far tighter.
pub const VERTEX_TOL: f64 = 1e-3;

/// How far (relative to the surface's size) the surface at a file's pcurve may be from the edge's vertices
/// before the pcurve is computed anew from the 3-D edge.
pub const PCURVE_TOL: f64 = 1e-5;

/// The tolerance of a computed pcurve, relative to the surface's size: the polyline in (u, v) is refined
/// until the surface at the midpoint of each of its pieces is this close to the 3-D edge.
pub const FIT_TOL: f64 = 1e-6;

/// A B-spline surface with what inversion needs.
pub struct OnSurface<'a> {
    /// The surface.
    pub surface: &'a BSplineSurface,
    domain: [[f64; 2]; 2],
    /// Its size: the diagonal of its control points' box.
    pub size: f64,
    /// Starting points for inversion: a grid of parameters and their points.
    samples: Vec<(DVec2, DVec3)>,
}

impl<'a> OnSurface<'a> {
    /// Ready to evaluate and invert `surface`.
    pub fn new(surface: &'a BSplineSurface) -> Self {
        let (lo, hi) =
            surface.points().iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| (a.min(*p), b.max(*p)));
        let domain = surface.domain();
        // About eight samples per span, at most 64 per direction.
        let n = [0, 1].map(|d| (surface.spans(d).len() * 8).clamp(8, 64));
        let mut samples = Vec::with_capacity(n[0] * n[1]);
        for i in 0..=n[0] {
            for j in 0..=n[1] {
                let uv = DVec2::new(lerp(domain[0], i as f64 / n[0] as f64), lerp(domain[1], j as f64 / n[1] as f64));
                samples.push((uv, surface.partials(uv.x, uv.y)[0]));
            }
        }
        OnSurface { surface, domain, size: (hi - lo).length(), samples }
    }

    /// S(u, v); outside the domain (where pcurves stray by their tolerance, or an unbounded line runs) the
    /// end spans' polynomials continued, so that distinct parameters keep distinct points.
    pub fn point(&self, uv: DVec2) -> DVec3 {
        self.surface.partials(uv.x, uv.y)[0]
    }

    /// The parameters of the surface point nearest `p`: Gauss–Newton from `guess`, or from the nearest
    /// sample when there is none or it does not converge onto the point.
    pub fn invert(&self, p: DVec3, guess: Option<DVec2>) -> DVec2 {
        if let Some(g) = guess {
            let uv = self.newton(p, g);
            if self.point(uv).distance(p) <= FIT_TOL * self.size {
                return uv;
            }
        }
        let start = self.samples.iter().min_by(|a, b| a.1.distance_squared(p).total_cmp(&b.1.distance_squared(p)));
        self.newton(p, start.map_or(DVec2::ZERO, |s| s.0))
    }

    fn newton(&self, p: DVec3, mut uv: DVec2) -> DVec2 {
        for _ in 0..30 {
            let d = self.surface.partials(uv.x, uv.y);
            let r = d[0] - p;
            // The normal equations of min ‖S(u, v) − p‖² to first order.
            let (a, b, c) = (d[1].dot(d[1]), d[1].dot(d[2]), d[2].dot(d[2]));
            let det = a * c - b * b;
            if det.abs() < 1e-300 {
                break;
            }
            let (gu, gv) = (d[1].dot(r), d[2].dot(r));
            let step = DVec2::new((c * gu - b * gv) / det, (a * gv - b * gu) / det);
            let next = DVec2::new(
                (uv.x - step.x).clamp(self.domain[0][0], self.domain[0][1]),
                (uv.y - step.y).clamp(self.domain[1][0], self.domain[1][1]),
            );
            let moved = next.distance(uv);
            uv = next;
            if moved <= 1e-15 * (1.0 + uv.length()) {
                break;
            }
        }
        uv
    }
}

fn lerp([a, b]: [f64; 2], t: f64) -> f64 {
    a + (b - a) * t
}

/// A chain of segments evaluated at its own (global) parameter.
fn at(segs: &[RationalBezier], t: f64) -> DVec3 {
    let s = segs.iter().find(|s| t <= s.interval()[1]).unwrap_or_else(|| segs.last().expect("a chain has a segment"));
    s.eval(s.to_local(t).clamp(0.0, 1.0))
}

/// The parameter of `segs` where `dist` (of the curve's point) is least: the best of a sampling, refined by
/// golden sections between its neighbours.
fn nearest(segs: &[RationalBezier], dist: impl Fn(DVec3) -> f64) -> f64 {
    let ts: Vec<f64> = segs
        .iter()
        .flat_map(|s| {
            let [a, b] = s.interval();
            (0..16).map(move |k| a + (b - a) * k as f64 / 16.0)
        })
        .chain(std::iter::once(segs.last().expect("a chain has a segment").interval()[1]))
        .collect();
    let d: Vec<f64> = ts.iter().map(|&t| dist(at(segs, t))).collect();
    let mut order: Vec<usize> = (0..ts.len()).collect();
    order.sort_by(|&i, &j| d[i].total_cmp(&d[j]));
    // The three best samples' brackets: on a closed curve its two ends are one point, and the nearest
    // parameter may be next to either.
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let refine = |best: usize| {
        let (mut lo, mut hi) = (ts[best.saturating_sub(1)], ts[(best + 1).min(ts.len() - 1)]);
        for _ in 0..80 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if dist(at(segs, x1)) <= dist(at(segs, x2)) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        0.5 * (lo + hi)
    };
    order
        .iter()
        .take(3)
        .map(|&b| refine(b))
        .min_by(|&x, &y| dist(at(segs, x)).total_cmp(&dist(at(segs, y))))
        .unwrap_or(ts[0])
}

/// The part of a chain `segs` from the parameter nearest `a` to the one nearest `b` (by `dist_to`), its
/// own sense; across the start of a closed chain where the order needs it; the whole chain for a closed
/// edge (a = b) whose ends are at the vertex. `tol` bounds how far a vertex may be from the chain.
pub fn between(
    segs: &[RationalBezier],
    image: &impl Fn(DVec3) -> DVec3,
    [a, b]: [DVec3; 2],
    tol: f64,
) -> Result<Vec<RationalBezier>, String> {
    let (Some(first), Some(last)) = (segs.first(), segs.last()) else { return Err("an edge without a curve".into()) };
    let (lo, hi) = (first.interval()[0], last.interval()[1]);
    let closed = image(at(segs, lo)).distance(image(at(segs, hi))) <= tol;
    if a.distance(b) <= tol && closed && image(at(segs, lo)).distance(a) <= tol {
        return Ok(segs.to_vec());
    }
    let ta = nearest(segs, |p| image(p).distance(a));
    let tb = nearest(segs, |p| image(p).distance(b));
    for (t, v, name) in [(ta, a, "start"), (tb, b, "end")] {
        let off = image(at(segs, t)).distance(v);
        if off > tol {
            return Err(format!("the edge's {name} vertex is {off:.3e} from its curve on the surface"));
        }
    }
    let span = hi - lo;
    let snap = |t: f64| {
        if (t - lo).abs() < 1e-9 * span {
            lo
        } else if (hi - t).abs() < 1e-9 * span {
            hi
        } else {
            t
        }
    };
    let (ta, tb) = (snap(ta), snap(tb));
    if ta < tb {
        return cut(segs, ta, tb).ok_or_else(|| "the edge has no length on its curve".to_string());
    }
    if !closed {
        return Err("the edge's vertices are in the reverse order along its curve".into());
    }
    let parts: Vec<Vec<RationalBezier>> = [cut(segs, ta, hi), cut(segs, lo, tb)].into_iter().flatten().collect();
    chain(parts).ok_or_else(|| "the edge has no length on its curve".to_string())
}

/// The pcurve of a 3-D edge on `on` (the chain `edge` between the vertices): a polyline of (u, v) by
/// inversion, refined until the surface at each piece's midpoint is within [`FIT_TOL`] of the surface point
/// nearest the edge there. An edge farther than [`VERTEX_TOL`] from the surface is refused.
pub fn fit(on: &OnSurface, edge: &[RationalBezier]) -> Result<Vec<RationalBezier>, String> {
    let Some(last) = edge.last() else { return Err("an edge without a curve".into()) };
    let tol = FIT_TOL * on.size;
    // Eight samples per segment, from its own interval: a corner between segments is a sample.
    let ts = edge
        .iter()
        .flat_map(|s| {
            let [a, b] = s.interval();
            (0..8).map(move |k| a + (b - a) * k as f64 / 8.0)
        })
        .chain(std::iter::once(last.interval()[1]));
    let mut pts: Vec<(f64, DVec2)> = Vec::new();
    let mut guess = None;
    for t in ts {
        let uv = on.invert(at(edge, t), guess);
        guess = Some(uv);
        pts.push((t, uv));
    }
    let mut out: Vec<DVec2> = vec![pts[0].1];
    let (mut worst, mut away) = (0.0f64, 0.0f64);
    for w in pts.windows(2) {
        let (off, dist) = refine(on, edge, w[0], w[1], tol, 0, &mut out);
        (worst, away) = (worst.max(off), away.max(dist));
        out.push(w[1].1);
    }
    if away > VERTEX_TOL * on.size {
        return Err(format!("the edge is {away:.3e} off its surface"));
    }
    if worst > tol {
        return Err(format!("no curve in (u, v) follows the edge within {tol:.1e} (it crosses the surface's seam?)"));
    }
    let segs: Vec<RationalBezier> = out
        .windows(2)
        .filter(|w| w[0] != w[1])
        .map(|w| RationalBezier::polynomial(vec![w[0].extend(0.0), w[1].extend(0.0)]))
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    if segs.is_empty() {
        return Err("the edge is a single point on the surface".into());
    }
    Ok(segs)
}

/// The points strictly between two samples of the fitted polyline: bisected while the surface at a
/// piece's midpoint is more than `tol` from the surface point nearest the edge's midpoint (the edge itself
/// is only as close to the surface as the file's tolerance). Returns the largest such distance left where
/// [`MAX_DEPTH`] bisections did not reach `tol`, and the edge's largest distance from the surface.
fn refine(
    on: &OnSurface,
    edge: &[RationalBezier],
    (t0, a): (f64, DVec2),
    (t1, b): (f64, DVec2),
    tol: f64,
    depth: usize,
    out: &mut Vec<DVec2>,
) -> (f64, f64) {
    let tm = 0.5 * (t0 + t1);
    let target = at(edge, tm);
    let m = on.invert(target, Some((a + b) * 0.5));
    let foot = on.point(m);
    let (off, away) = (on.point((a + b) * 0.5).distance(foot), foot.distance(target));
    if off <= tol {
        return (0.0, away);
    }
    if depth >= MAX_DEPTH {
        return (off, away);
    }
    let left = refine(on, edge, (t0, a), (tm, m), tol, depth + 1, out);
    out.push(m);
    let right = refine(on, edge, (tm, m), (t1, b), tol, depth + 1, out);
    (left.0.max(right.0), left.1.max(right.1).max(away))
}

/// Bisections of a fitted pcurve's piece: 2^10 pieces between two of the first samples at most.
const MAX_DEPTH: usize = 10;

/// The 3-D curve of an edge whose (u, v) curve is `pcurve` on `surface`: cubic Hermite pieces through the
/// surface's points and the chain rule's tangents Su·u' + Sv·v', halved until the curve is within `tol` of
/// the surface at each piece's quarter points (C1 and as smooth as the surface at the pcurve).
pub fn edge_on_surface(
    surface: &BSplineSurface,
    pcurve: &[RationalBezier],
    tol: f64,
) -> ratbez_core::Result<Vec<RationalBezier>> {
    let mut out = Vec::new();
    for seg in pcurve {
        let point_and_tangent = |t: f64| {
            let d = seg.derivatives(t, 1);
            let s = surface.partials(d[0].x, d[0].y);
            (s[0], s[1] * d[1].x + s[2] * d[1].y)
        };
        hermite(&point_and_tangent, 0.0, 1.0, tol, 0, &mut out)?;
    }
    Ok(out)
}

fn hermite(
    f: &impl Fn(f64) -> (DVec3, DVec3),
    t0: f64,
    t1: f64,
    tol: f64,
    depth: usize,
    out: &mut Vec<RationalBezier>,
) -> ratbez_core::Result<()> {
    let ((p0, d0), (p1, d1)) = (f(t0), f(t1));
    let h = (t1 - t0) / 3.0;
    // A point that is not finite (a pcurve far off its surface's domain) is refused, not drawn.
    let piece = RationalBezier::polynomial(vec![p0, p0 + d0 * h, p1 - d1 * h, p1])?;
    let close = [0.25, 0.5, 0.75].iter().all(|&a| piece.eval(a).distance(f(t0 + a * (t1 - t0)).0) <= tol);
    // Depth 1 at least: a closed pcurve's single piece would otherwise collapse its tangents' check.
    if depth >= 1 && (close || depth >= 16) {
        out.push(piece);
        return Ok(());
    }
    let tm = 0.5 * (t0 + t1);
    hermite(f, t0, tm, tol, depth + 1, out)?;
    hermite(f, tm, t1, tol, depth + 1, out)
}

/// A loop's edges with a straight (u, v) piece (its tag the default) wherever one edge ends where the
/// next starts in 3-D but not in (u, v): a side of the surface collapsed to a point (a pole), which a file
/// need not list as an edge.
pub fn bridge_poles<T: Clone + Default>(
    chain: Vec<(Vec<RationalBezier>, T)>,
    on: &OnSurface,
) -> Vec<(Vec<RationalBezier>, T)> {
    let n = chain.len();
    let mut out = Vec::with_capacity(n + 2);
    let [[u0, u1], [v0, v1]] = on.surface.domain();
    for k in 0..n {
        let s = &chain[k].0[chain[k].0.len() - 1];
        let (end, next) = (s.points()[s.degree()], chain[(k + 1) % n].0[0].points()[0]);
        out.push(chain[k].clone());
        let far_in_uv = end.distance(next) > 1e-9 * (u1 - u0).hypot(v1 - v0);
        if far_in_uv && on.point(end.truncate()).distance(on.point(next.truncate())) <= VERTEX_TOL * on.size {
            if let Ok(l) = crate::nurbs::line(end, next, [0.0, 1.0], "a collapsed side") {
                out.push((vec![l], T::default()));
            }
        }
    }
    out
}
