//! Cutting and joining runs of segments by their parameter intervals.

use ratbez_core::curve::RationalBezier;

/// The parts one after another from `start`: each segment keeps its span length, the intervals follow
/// each other (a composite curve's parameter). `None` for no segments.
pub fn chain_from(start: f64, parts: Vec<Vec<RationalBezier>>) -> Option<Vec<RationalBezier>> {
    let mut u = start;
    let mut out = Vec::new();
    for s in parts.into_iter().flatten() {
        let span = s.span();
        out.push(s.with_new_interval([u, u + span]).ok()?);
        u += span;
    }
    (!out.is_empty()).then_some(out)
}

/// [`chain_from`] the first segment's start.
pub fn chain(parts: Vec<Vec<RationalBezier>>) -> Option<Vec<RationalBezier>> {
    let start = parts.iter().flatten().next()?.interval()[0];
    chain_from(start, parts)
}

/// The part of `segs` (consecutive intervals) between the parameters `lo` < `hi`, cut exactly by de
/// Casteljau subdivision; `None` if nothing of positive length is left.
pub fn cut(segs: &[RationalBezier], lo: f64, hi: f64) -> Option<Vec<RationalBezier>> {
    let mut out = Vec::new();
    for s in segs {
        let [a, b] = s.interval();
        let (x, y) = (lo.max(a), hi.min(b));
        let tiny = 1e-13 * (b - a);
        if y - x <= tiny {
            continue;
        }
        let mut piece = s.clone();
        let (t0, mut t1) = ((x - a) / (b - a), (y - a) / (b - a));
        if t1 < 1.0 - 1e-13 {
            piece = piece.subdivide(t1).ok()?.0;
        } else {
            t1 = 1.0;
        }
        if t0 > 1e-13 {
            piece = piece.subdivide(t0 / t1).ok()?.1;
        }
        out.push(piece.with_new_interval([x, y]).ok()?);
    }
    (!out.is_empty()).then_some(out)
}

/// The segments in reverse order, each reversed, on the same overall parameter range.
pub fn reversed(segs: &[RationalBezier]) -> Vec<RationalBezier> {
    let Some(first) = segs.first() else { return Vec::new() };
    chain_from(first.interval()[0], vec![segs.iter().rev().map(RationalBezier::reversed).collect()]).unwrap_or_default()
}
