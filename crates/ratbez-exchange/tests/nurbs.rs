//! The exact B-spline ↔ Bézier conversions, against the Cox–de Boor basis evaluated directly.

mod common;

use common::{eval_curve, eval_surface, RandomBspline, Rng};
use glam::DVec3;
use ratbez_core::assert_near;
use ratbez_core::curve::ParamCurve;
use ratbez_core::patch::TrianglePatch;
use ratbez_exchange::nurbs::{de_boor, triangle_as_tensor, Ellipse, NurbsCurve, NurbsSurface};

#[test]
fn bspline_segments_trace_the_bspline_on_their_spans() {
    let mut rng = Rng::new(7);
    for case in 0..60 {
        let p = 1 + case % 5;
        let n = p + 1 + (case * 7) % 9;
        let c = rng.curve(n, p, case % 3 != 0);
        if c.knots[n] <= c.knots[p] {
            let e = c.to_segments("test").unwrap_err().to_string();
            assert!(e.contains("domain") && e.contains("empty"), "{e}");
            continue;
        }
        let segs = c.to_segments("test").unwrap_or_else(|e| panic!("case {case}: {e} {c:?}"));
        let spans = (p..n).filter(|&k| c.knots[k + 1] > c.knots[k]).count();
        assert_eq!(segs.len(), spans, "case {case}: one segment per non-empty span");
        let [a, b] = c.domain();
        assert_near!(segs[0].interval()[0], a, 0.0);
        assert_near!(segs.last().unwrap().interval()[1], b, 0.0);
        for s in &segs {
            // Right-continuous basis: the span's own points are t in [0, 1).
            for k in 0..8 {
                let t = k as f64 / 8.0;
                let u = s.to_global(t);
                let want = eval_curve(&c, u);
                assert_near!(s.eval(t), want, 1e-12 * (1.0 + want.length()), "case {case} u = {u}");
                assert_near!(de_boor(&c, u), want, 1e-12 * (1.0 + want.length()));
            }
        }
    }
}

#[test]
fn segments_to_bspline_and_back_is_the_same_curve() {
    let mut rng = Rng::new(11);
    // Mixed degrees (elevated to the highest) and C0 joints with weights that do not agree.
    let mut segs = Vec::new();
    let mut start = rng.point();
    let mut u = 0.0;
    for k in 0..5 {
        let n = 1 + k % 4;
        let mut pts: Vec<DVec3> = (0..=n).map(|_| rng.point()).collect();
        pts[0] = start;
        start = pts[n];
        let w = (0..=n).map(|_| rng.range(0.3, 3.0)).collect();
        let span = rng.range(0.5, 2.0);
        segs.push(ratbez_core::curve::RationalBezier::with_interval(pts, w, [u, u + span]).unwrap());
        u += span;
    }
    let c = NurbsCurve::from_segments(&segs).unwrap();
    c.validate("test").unwrap();
    assert_eq!(c.degree, 4);
    let back = c.to_segments("test").unwrap();
    assert_eq!(back.len(), segs.len());
    for (a, b) in segs.iter().zip(&back) {
        assert_near!(a.interval().to_vec(), b.interval().to_vec(), 1e-15);
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            assert_near!(a.eval(t), b.eval(t), 1e-13);
            assert_near!(eval_curve(&c, a.to_global(t).min(u - 1e-15)), a.eval(t), 1e-12);
        }
    }
}

#[test]
fn bspline_surface_patches_trace_the_surface() {
    let mut rng = Rng::new(3);
    for case in 0..8 {
        let (p, q) = (1 + case % 3, 2 + case % 2);
        let (nu, nv) = (p + 2 + case % 3, q + 1 + case % 4);
        let (ku, kv) = (rng.knots(nu, p, true), rng.knots(nv, q, case % 2 == 0));
        let s = NurbsSurface {
            degree: [p, q],
            knots_u: ku,
            knots_v: kv,
            poles: (0..nu).map(|_| (0..nv).map(|_| rng.point()).collect()).collect(),
            weights: (0..nu).map(|_| (0..nv).map(|_| rng.range(0.3, 3.0)).collect()).collect(),
        };
        let layout = s.to_patches("test").unwrap();
        assert_eq!(layout.patches.len(), layout.rows * layout.cols);
        let spans = |k: &[f64], d: usize, n: usize| {
            (d..n).filter(|&i| k[i + 1] > k[i]).map(|i| [k[i], k[i + 1]]).collect::<Vec<_>>()
        };
        let (su, sv) = (spans(&s.knots_u, p, nu), spans(&s.knots_v, q, nv));
        assert_eq!((layout.cols, layout.rows), (su.len(), sv.len()));
        for (r, v) in sv.iter().enumerate() {
            for (c, u) in su.iter().enumerate() {
                let patch = &layout.patches[r * layout.cols + c];
                for (a, b) in [(0.2, 0.7), (0.5, 0.5), (0.9, 0.1)] {
                    let want = eval_surface(&s, u[0] + a * (u[1] - u[0]), v[0] + b * (v[1] - v[0]));
                    assert_near!(patch.eval(a, b), want, 1e-12 * (1.0 + want.length()), "case {case} patch ({r}, {c})");
                }
            }
        }
        // A grid back to one surface traces the same points.
        if let Some(one) = NurbsSurface::from_grid(&layout) {
            let again = one.to_patches("again").unwrap();
            for (x, y) in layout.patches.iter().zip(&again.patches) {
                assert_near!(x.eval(0.3, 0.6), y.eval(0.3, 0.6), 1e-12);
            }
        } else {
            panic!("case {case}: a B-spline's own patches share their weights");
        }
    }
}

#[test]
fn a_triangle_is_an_exact_degenerate_tensor_patch() {
    let mut rng = Rng::new(5);
    for n in 1..=5 {
        let count = (n + 1) * (n + 2) / 2;
        let tri = TrianglePatch::new(
            n,
            (0..count).map(|_| rng.point()).collect(),
            (0..count).map(|_| rng.range(0.3, 3.0)).collect(),
        )
        .unwrap();
        let t = triangle_as_tensor(&tri).unwrap();
        assert_eq!(t.degree(), (n, n));
        for &(s, v) in &[(0.0, 0.0), (0.3, 0.2), (0.5, 0.9), (0.8, 0.4), (1.0, 0.5), (0.1, 1.0)] {
            let want = tri.eval([s, (1.0 - s) * v, (1.0 - s) * (1.0 - v)]);
            assert_near!(t.eval(s, v), want, 1e-12, "degree {n} at ({s}, {v})");
        }
        // The s = 1 edge is the u-corner.
        for j in 0..=n {
            assert_near!(t.point(n, j), tri.point(n, 0), 1e-13);
        }
    }
}

#[test]
fn elliptic_arcs_lie_on_the_ellipse_and_end_at_their_angles() {
    let e = Ellipse { center: DVec3::new(1.0, -2.0, 0.5), x: DVec3::X, y: DVec3::new(0.0, 0.6, 0.8), a: 3.0, b: 1.5 };
    for (t0, t1, pieces) in [(0.0, 1.0, 1), (0.3, 2.5, 2), (-1.0, 5.283, 3), (0.0, std::f64::consts::TAU, 3)] {
        let arc = e.arc(t0, t1, "test").unwrap();
        assert_eq!(arc.len(), pieces);
        assert_near!(arc[0].eval(0.0), e.at(t0), 1e-14);
        assert_near!(arc.last().unwrap().eval(1.0), e.at(t1), 1e-14);
        for s in &arc {
            for k in 0..=10 {
                let q = s.eval(k as f64 / 10.0) - e.center;
                let (x, y) = (q.dot(e.x) / e.a, q.dot(e.y) / e.b);
                assert_near!(x * x + y * y, 1.0, 1e-14);
                assert_near!(q.dot(e.x.cross(e.y)), 0.0, 1e-14);
            }
        }
    }
}
