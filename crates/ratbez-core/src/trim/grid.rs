//! A B-spline surface's trim in the parameter space of its patch grid.

use glam::DVec3;

use super::Trim;
use crate::curve::{ParamCurve, RationalBezier};
use crate::error::Result;

/// Samples per segment when looking for where it crosses a knot line.
const CROSSING_SAMPLES: usize = 64;

impl Trim {
    /// The trim of a B-spline surface, whose non-empty knot spans are `spans[0]` (u) and `spans[1]` (v),
    /// in the parameter space of the grid of its patches: span c of u becomes [c, c + 1] (and likewise v).
    /// Each segment is split exactly where it crosses an interior knot line and each piece mapped by its
    /// span's affine map, so the loops keep their shape.
    pub fn to_grid_space(&self, spans: [&[[f64; 2]]; 2]) -> Result<Trim> {
        let loops = self.loops.iter().map(|l| curve_to_grid_space(l, spans)).collect::<Result<Vec<_>>>()?;
        Trim::new(loops)
    }
}

/// A chain of (u, v) segments of a B-spline surface's trim in its patch grid's parameter space
/// ([`Trim::to_grid_space`] for one curve).
pub fn curve_to_grid_space(segs: &[RationalBezier], spans: [&[[f64; 2]]; 2]) -> Result<Vec<RationalBezier>> {
    let mut out = Vec::with_capacity(segs.len());
    for s in segs {
        for piece in split_at_knots(s, spans)? {
            out.push(to_grid(&piece, spans)?);
        }
    }
    Ok(out)
}

/// The pieces of `s` between the parameters where u or v crosses an interior knot.
fn split_at_knots(s: &RationalBezier, spans: [&[[f64; 2]]; 2]) -> Result<Vec<RationalBezier>> {
    let mut ts: Vec<f64> = Vec::new();
    for (axis, sp) in spans.iter().enumerate() {
        for w in sp.windows(2) {
            ts.extend(crossings(s, axis, w[0][1]));
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let mut pieces = Vec::with_capacity(ts.len() + 1);
    let (mut rest, mut done) = (s.clone(), 0.0);
    for t in ts {
        let local = (t - done) / (1.0 - done);
        if !(local > 1e-12 && local < 1.0 - 1e-12) {
            continue;
        }
        let (a, b) = rest.subdivide(local)?;
        pieces.push(a);
        (rest, done) = (b, t);
    }
    pieces.push(rest);
    Ok(pieces)
}

/// The local parameters in (0, 1) where coordinate `axis` of `s` crosses `knot`, by sampling and bisection.
fn crossings(s: &RationalBezier, axis: usize, knot: f64) -> Vec<f64> {
    let g = |t: f64| s.eval(t)[axis] - knot;
    let mut out = Vec::new();
    let mut prev = (0.0, g(0.0));
    for i in 1..=CROSSING_SAMPLES {
        let t = i as f64 / CROSSING_SAMPLES as f64;
        let cur = (t, g(t));
        if cur.1 == 0.0 && prev.1 != 0.0 && t < 1.0 {
            // A sample on the knot line itself (a line through a knot at a sample parameter).
            out.push(t);
        } else if prev.1 * cur.1 < 0.0 {
            let (mut lo, mut hi) = (prev, cur);
            for _ in 0..60 {
                let m = 0.5 * (lo.0 + hi.0);
                let gm = g(m);
                if gm == 0.0 {
                    (lo, hi) = ((m, gm), (m, gm));
                    break;
                }
                if gm * lo.1 < 0.0 {
                    hi = (m, gm);
                } else {
                    lo = (m, gm);
                }
            }
            out.push(0.5 * (lo.0 + hi.0));
        }
        prev = cur;
    }
    out
}

/// The piece moved into the grid's parameter space by the affine map of the span its midpoint is in.
fn to_grid(piece: &RationalBezier, spans: [&[[f64; 2]]; 2]) -> Result<RationalBezier> {
    let mid = piece.eval(0.5);
    let map = |axis: usize, x: f64, at: f64| -> f64 {
        let sp = spans[axis];
        let c = sp.iter().position(|s| at <= s[1]).unwrap_or(sp.len() - 1);
        let [a, b] = sp[c];
        c as f64 + (x - a) / (b - a)
    };
    let points = piece.points().iter().map(|p| DVec3::new(map(0, p.x, mid.x), map(1, p.y, mid.y), 0.0)).collect();
    RationalBezier::with_interval(points, piece.weights().to_vec(), piece.interval())
}
