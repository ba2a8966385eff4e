//! SVG export: one `<path>` per curve, y flipped back (y_svg = −y_doc). Polynomial segments of degree ≤ 3
//! are written exactly (L, Q, C), elliptic rational quadratics exactly as arcs (A), every other segment as
//! cubics within a tolerance that is a guaranteed bound ([derivations](../../../docs/derivations/interchange.md)):
//!
//! - the arc of a standard-form quadratic (middle weight w < 1): centre C = (M − w² P1)/(1 − w²), conjugate
//!   semi-diameters U = w (P1 − C) and V = (P2 − P0)/(2√(1 − w²)), radii the singular values of [U V];
//! - the Hermite cubic P of a segment X = N/w is within max_k |c_k| / min_i w_i of it at every parameter,
//!   c_k the Bernstein coefficients of N − w P (degree n + 3); pieces are halved until that is ≤ tol.

use std::fmt::Write;

use glam::{DVec2, DVec3};
use ratbez_core::bernstein::bernstein_product;
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::Document;

use crate::error::{ExchangeError, Result};

/// Relative tolerance of the cubic approximations: of the drawing's size (control-box diagonal).
pub const DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-4;

/// `(x, −y)`: document to SVG coordinates.
fn svg(p: DVec3) -> DVec2 {
    DVec2::new(p.x, -p.y)
}

/// An orthonormal basis (e1, e2) of the one plane through the origin's parallel that holds every point,
/// oriented so that the xy plane keeps (x, y); `None` when the points span space.
fn common_plane(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    let p0 = *points.first()?;
    let size = points.iter().map(|p| p.distance(p0)).fold(0.0, f64::max);
    if points.iter().all(|p| p.z == p0.z) {
        return Some((DVec3::X, DVec3::Y));
    }
    let a = points.iter().map(|p| *p - p0).find(|v| v.length() > 1e-9 * size)?.normalize();
    let n =
        points.iter().map(|p| a.cross(*p - p0)).max_by(|x, y| x.length().total_cmp(&y.length()))?.try_normalize()?;
    if points.iter().any(|p| (*p - p0).dot(n).abs() > 1e-12 * size) {
        return None;
    }
    // The axes of the plane closest to x and y (the yz plane: y then z).
    let e1 = [DVec3::X, DVec3::Y, DVec3::Z]
        .into_iter()
        .map(|e| e - n * e.dot(n))
        .max_by(|x, y| x.length().total_cmp(&y.length()))?
        .normalize();
    Some((e1, n.cross(e1)))
}

fn pt(p: DVec2) -> String {
    format!("{:?} {:?}", p.x, p.y)
}

/// The arc command of an elliptic rational quadratic (module notes), or `None` if it is not one.
pub fn arc_command(s: &RationalBezier) -> Option<String> {
    if s.degree() != 2 {
        return None;
    }
    let w = s.weights();
    let k = w[1] / (w[0] * w[2]).sqrt();
    if k >= 1.0 - 1e-12 {
        return None;
    }
    let p: Vec<DVec2> = s.points().iter().map(|q| svg(*q)).collect();
    let m = (p[0] + p[2]) * 0.5;
    let c = (m - p[1] * (k * k)) / (1.0 - k * k);
    let u = (p[1] - c) * k;
    let v = (p[2] - p[0]) / (2.0 * (1.0 - k * k).sqrt());
    // [U V][U V]ᵀ = R diag(rx², ry²) Rᵀ.
    let (a, b, d) = (u.x * u.x + v.x * v.x, u.x * u.y + v.x * v.y, u.y * u.y + v.y * v.y);
    let mean = 0.5 * (a + d);
    let diff = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let (rx, ry) = ((mean + diff).sqrt(), (mean - diff).max(0.0).sqrt());
    if ry.is_nan() || ry <= 0.0 {
        return None;
    }
    let phi = 0.5 * (2.0 * b).atan2(a - d);
    let sweep = u.perp_dot(v) > 0.0;
    Some(format!("A{:?} {:?} {:?} 0 {} {}", rx, ry, phi.to_degrees(), u8::from(sweep), pt(p[2])))
}

/// The most cubics one segment may become (a bound on the work and the file).
const MAX_PIECES: usize = 100_000;

/// A cubic's control points (SVG coordinates) and the range of the segment's parameter it stands for.
pub type CubicPiece = ([DVec2; 4], [f64; 2]);

/// Cubic Bézier pieces (SVG coordinates) within `tol` of `s` (module notes), each with the range of the
/// segment's local parameter it stands for; and the largest bound.
pub fn cubics(s: &RationalBezier, tol: f64) -> Result<(Vec<CubicPiece>, f64)> {
    let mut out = Vec::new();
    let mut worst = 0.0f64;
    let mut stack = vec![(s.clone(), 0usize, [0.0, 1.0])];
    while let Some((piece, depth, range)) = stack.pop() {
        let (cubic, bound) = hermite(&piece);
        if out.len() >= MAX_PIECES {
            return Err(ExchangeError::export(
                "a segment",
                format!("more than {MAX_PIECES} cubics would be needed for a tolerance of {tol:e}"),
            ));
        }
        if bound <= tol || depth >= 40 {
            if bound > tol {
                return Err(ExchangeError::export(
                    "a segment",
                    format!("no cubic approximation within {tol:e} after 2^40 pieces"),
                ));
            }
            worst = worst.max(bound);
            out.push((cubic.map(svg), range));
            continue;
        }
        let (a, b) = piece.subdivide(0.5).map_err(|e| ExchangeError::export("a segment", e.to_string()))?;
        let mid = 0.5 * (range[0] + range[1]);
        stack.push((b, depth + 1, [mid, range[1]]));
        stack.push((a, depth + 1, [range[0], mid]));
    }
    Ok((out, worst))
}

/// The Hermite cubic of a segment (same ends and end derivatives) and the bound on its distance.
fn hermite(s: &RationalBezier) -> ([DVec3; 4], f64) {
    let (a, b) = (s.eval_d3(0.0), s.eval_d3(1.0));
    let c = [a[0], a[0] + a[1] / 3.0, b[0] - b[1] / 3.0, b[0]];
    let w = s.weights();
    let h = s.homogeneous();
    let ones = [1.0; 4];
    let mut bound = 0.0f64;
    let wp: Vec<Vec<f64>> = (0..3).map(|k| bernstein_product(w, &c.iter().map(|p| p[k]).collect::<Vec<_>>())).collect();
    let nk: Vec<Vec<f64>> =
        (0..3).map(|k| bernstein_product(&h.iter().map(|q| q[k]).collect::<Vec<_>>(), &ones)).collect();
    for i in 0..wp[0].len() {
        let d = DVec3::new(nk[0][i] - wp[0][i], nk[1][i] - wp[1][i], nk[2][i] - wp[2][i]);
        bound = bound.max(d.length());
    }
    let wmin = w.iter().copied().fold(f64::INFINITY, f64::min);
    (c, bound / wmin)
}

/// The document's curves as an SVG drawing; also what it could not hold (surfaces, z coordinates).
pub fn write_svg(doc: &Document, relative_tolerance: f64) -> Result<(String, Vec<String>)> {
    let mut skipped: Vec<String> =
        doc.surfaces.iter().map(|s| format!("surface {:?}: SVG holds curves only", s.name)).collect();
    let curves: Vec<_> = (0..doc.curves.len()).map(|i| doc.composite(i)).collect::<std::result::Result<_, _>>()?;
    // A drawing in one plane (the thesis' examples lie in the yz plane) is drawn in that plane; curves that
    // span space are projected onto xy, and the export says so.
    let all: Vec<DVec3> =
        curves.iter().flat_map(|c| c.segments().iter().flat_map(|s| s.points().iter().copied())).collect();
    let plane = common_plane(&all);
    let (e1, e2) = plane.unwrap_or((DVec3::X, DVec3::Y));
    let curves: Vec<_> = curves
        .iter()
        .map(|c| {
            let segs = c.segments().iter().map(|s| {
                let pts = s.points().iter().map(|p| DVec3::new(p.dot(e1), p.dot(e2), 0.0)).collect();
                RationalBezier::with_interval(pts, s.weights().to_vec(), s.interval())
            });
            segs.collect::<std::result::Result<Vec<_>, _>>()
                .and_then(|segs| ratbez_core::curve::CompositeCurve::new(segs, c.is_closed()))
        })
        .collect::<std::result::Result<_, _>>()?;
    let pts: Vec<DVec2> =
        curves.iter().flat_map(|c| c.segments().iter().flat_map(|s| s.points().iter().map(|p| svg(*p)))).collect();
    let (lo, hi) = pts
        .iter()
        .fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(a, b), p| (a.min(*p), b.max(*p)));
    let size = if pts.is_empty() { 1.0 } else { (hi - lo).length().max(1e-300) };
    let tol = relative_tolerance * size;
    let mut body = String::new();
    let mut worst = 0.0f64;
    let mut approximated = 0usize;
    // Consecutive curves on one layer share a `<g>` (an Inkscape layer, named by its label).
    let mut open_layer: Option<&str> = None;
    for (i, c) in curves.iter().enumerate() {
        let name = &doc.curves[i].name;
        switch_layer(&mut body, &mut open_layer, doc.curves[i].layer.as_deref());
        if plane.is_none() {
            skipped
                .push(format!("curve {i} {name:?}: the curves do not lie in one plane; projected onto the xy plane"));
        }
        let mut d = format!("M{}", pt(svg(c.segments()[0].points()[0])));
        for s in c.segments() {
            let w = s.weights();
            let polynomial = w.iter().all(|&x| x == w[0]);
            let p: Vec<DVec2> = s.points().iter().map(|q| svg(*q)).collect();
            match (s.degree(), polynomial) {
                (1, true) => d += &format!(" L{}", pt(p[1])),
                (2, true) => d += &format!(" Q{} {}", pt(p[1]), pt(p[2])),
                (3, true) => d += &format!(" C{} {} {}", pt(p[1]), pt(p[2]), pt(p[3])),
                _ => match arc_command(s) {
                    Some(a) => d += &format!(" {a}"),
                    None => {
                        let (pieces, bound) = cubics(s, tol)?;
                        worst = worst.max(bound);
                        approximated += 1;
                        for (q, _) in pieces {
                            d += &format!(" C{} {} {}", pt(q[1]), pt(q[2]), pt(q[3]));
                        }
                    }
                },
            }
        }
        if c.is_closed() {
            d += " Z";
        }
        let id: String =
            name.chars().map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
        let id = format!("c{i}-{id}");
        let _ =
            writeln!(body, "  <path id=\"{}\" d=\"{d}\"><title>{}</title></path>", xml_escape(&id), xml_escape(name));
    }
    switch_layer(&mut body, &mut open_layer, None);
    let margin = 0.02 * size;
    let (x, y, w, h) = if pts.is_empty() {
        (0.0, 0.0, 1.0, 1.0)
    } else {
        (lo.x - margin, lo.y - margin, hi.x - lo.x + 2.0 * margin, hi.y - lo.y + 2.0 * margin)
    };
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    if plane.is_some() && (e1, e2) != (DVec3::X, DVec3::Y) {
        let _ = writeln!(out, "<!-- ratbez export: the drawing's plane drawn with x along {e1} and y along {e2} (document coordinates) -->");
    }
    let _ = writeln!(
        out,
        "<!-- ratbez export: polynomial segments (L, Q, C) and elliptic arcs (A) exact; {approximated} other rational segments as cubics within {tol:e} (guaranteed bound; largest bound reached {worst:e}) -->"
    );
    let _ = writeln!(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" viewBox=\"{x:?} {y:?} {w:?} {h:?}\" fill=\"none\" stroke=\"black\" stroke-width=\"{:?}\">", size * 2e-3);
    out.push_str(&body);
    out.push_str("</svg>\n");
    Ok((out, skipped))
}

/// Close the open layer group and open `layer`'s (an Inkscape layer) where the layer changes.
fn switch_layer<'a>(body: &mut String, open: &mut Option<&'a str>, layer: Option<&'a str>) {
    if layer == *open {
        return;
    }
    if open.is_some() {
        body.push_str("  </g>\n");
    }
    if let Some(l) = layer {
        let _ = writeln!(body, "  <g inkscape:groupmode=\"layer\" inkscape:label=\"{}\">", xml_escape(l));
    }
    *open = layer;
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
