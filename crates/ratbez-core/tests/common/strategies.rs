//! proptest strategies: random control points in [−2, 2]³ with random positive weights (log-uniform in
//! [0.2, 5]), for segments, composite curves, tensor-product and triangular patches.

use proptest::prelude::*;
use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::patch::{TensorPatch, TrianglePatch};
use ratbez_core::DVec3;

/// A point in [−2, 2]³.
pub fn point() -> impl Strategy<Value = DVec3> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// A positive weight, log-uniform in [0.2, 5].
pub fn weight() -> impl Strategy<Value = f64> {
    (0.2f64.ln()..5.0f64.ln()).prop_map(f64::exp)
}

/// A segment of degree 1..=`max` on a random interval.
pub fn segment(max: usize) -> impl Strategy<Value = RationalBezier> {
    (1..=max).prop_flat_map(|n| {
        (prop::collection::vec(point(), n + 1), prop::collection::vec(weight(), n + 1), -1.0..1.0f64, 0.5..2.0f64)
            .prop_map(|(p, w, u0, h)| RationalBezier::with_interval(p, w, [u0, u0 + h]).unwrap())
    })
}

/// A composite curve of 1..=4 segments of degrees 1..=`max`, each starting where the last one ends, on
/// consecutive intervals.
pub fn composite(max: usize) -> impl Strategy<Value = CompositeCurve> {
    prop::collection::vec(segment(max), 1..=4).prop_map(|segs| {
        let mut out: Vec<RationalBezier> = Vec::new();
        for s in segs {
            let (start, u0) = match out.last() {
                Some(l) => (l.points()[l.degree()], l.interval()[1]),
                None => (s.points()[0], s.interval()[0]),
            };
            let mut p = s.points().to_vec();
            let shift = start - p[0];
            for q in &mut p {
                *q += shift;
            }
            let u1 = u0 + s.span();
            out.push(RationalBezier::with_interval(p, s.weights().to_vec(), [u0, u1]).unwrap());
        }
        CompositeCurve::new(out, false).unwrap()
    })
}

/// A tensor-product patch of degrees 1..=`max` in each direction.
pub fn tensor(max: usize) -> impl Strategy<Value = TensorPatch> {
    (1..=max, 1..=max).prop_flat_map(|(m, n)| {
        let count = (m + 1) * (n + 1);
        (prop::collection::vec(point(), count), prop::collection::vec(weight(), count)).prop_map(move |(p, w)| {
            let rows = p.chunks(n + 1).map(|r| r.to_vec()).collect();
            let wr = w.chunks(n + 1).map(|r| r.to_vec()).collect();
            TensorPatch::new(rows, wr).unwrap()
        })
    })
}

/// A triangular patch of degree 1..=`max`.
pub fn triangle(max: usize) -> impl Strategy<Value = TrianglePatch> {
    (1..=max).prop_flat_map(|n| {
        let count = (n + 1) * (n + 2) / 2;
        (prop::collection::vec(point(), count), prop::collection::vec(weight(), count))
            .prop_map(move |(p, w)| TrianglePatch::new(n, p, w).unwrap())
    })
}
