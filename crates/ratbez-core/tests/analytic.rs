//! Analytic cases with known answers.

mod common;
use ratbez_core::curve::{plane_normal, CompositeCurve, Frame, JointTolerances, ParamCurve, RationalBezier};
use ratbez_core::poly::{natural_cubic_spline, LagrangeCurve, UniformCubicBSpline};
use ratbez_core::DVec3;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

fn arc(r: f64, angle: f64) -> RationalBezier {
    // Circular arc of radius r over `angle` (< π): middle point at the tangents' intersection, weight cos(angle/2).
    let h = angle / 2.0;
    let p0 = DVec3::new(r, 0.0, 0.0);
    let p2 = DVec3::new(r * angle.cos(), r * angle.sin(), 0.0);
    let p1 = DVec3::new(r, r * h.tan(), 0.0);
    RationalBezier::new(vec![p0, p1, p2], vec![1.0, h.cos(), 1.0]).unwrap()
}

#[test]
fn rational_quadratic_circle() {
    for (r, angle) in [(1.0, PI / 2.0), (2.5, 2.0), (0.3, 0.4)] {
        let c = arc(r, angle);
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            assert!((c.eval(t).length() - r).abs() < 1e-13);
            assert!((c.curvature(t) - 1.0 / r).abs() < 1e-11 / r, "t={t}");
            let d = c.eval_d3(t);
            assert!((Frame::signed_curvature(&d, DVec3::Z) - 1.0 / r).abs() < 1e-11 / r);
            // The normal points to the centre.
            assert!((c.frame(t).normal + c.eval(t) / r).length() < 1e-10);
        }
        // Planar: torsion 0 is the reported value where curvature is non-zero.
        assert!(c.torsion(0.5).abs() < 1e-12);
        let (len, err) = c.arclength(1e-12);
        assert!((len - r * angle).abs() < 1e-11 * r, "{len} vs {}", r * angle);
        assert!(err < 1e-10);
        // Tight box of the quarter circle is [0,1]x[0,1], control box is the same here.
        let bb = c.bounding_box();
        assert!(bb.max.x <= r + 1e-12 && bb.min.z == 0.0);
    }
}

#[test]
fn helix_like_cubic_torsion_sign_and_value() {
    // A polynomial cubic X(t) = (t, t², t³): κ and τ known in closed form.
    // X' = (1, 2t, 3t²), X'' = (0, 2, 6t), X''' = (0, 0, 6).
    let c = RationalBezier::polynomial(vec![
        DVec3::ZERO,
        DVec3::new(1.0 / 3.0, 0.0, 0.0),
        DVec3::new(2.0 / 3.0, 1.0 / 3.0, 0.0),
        DVec3::new(1.0, 1.0, 1.0),
    ])
    .unwrap();
    for &t in &[0.0, 0.3, 1.0] {
        let d1 = DVec3::new(1.0, 2.0 * t, 3.0 * t * t);
        let d2 = DVec3::new(0.0, 2.0, 6.0 * t);
        let cr = d1.cross(d2);
        let k = cr.length() / d1.length().powi(3);
        let tau = cr.dot(DVec3::new(0.0, 0.0, 6.0)) / cr.length_squared();
        assert!((c.curvature(t) - k).abs() < 1e-12);
        assert!((c.torsion(t) - tau).abs() < 1e-12);
        assert!((c.eval(t) - DVec3::new(t, t * t, t * t * t)).length() < 1e-14);
    }
}

#[test]
fn thesis_degree_four_second_derivative_polynomial() {
    // Seed 000 line ~1338: with ω0 = ω4 = 1,
    // X''(0) = (0,−32,−38.4)ω1² + (0,8,9.6)ω1 + (0,24,9.6)ω2.
    let pts = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 1.2),
        DVec3::new(0.0, 2.0, 0.8),
        DVec3::new(0.0, 3.0, 1.0),
        DVec3::new(0.0, 4.0, 0.0),
    ];
    for &(w1, w2, w3) in &[(1.0, 1.0, 1.0), (0.7, 1.3, 0.4), (2.0, 0.5, 1.7)] {
        let c = RationalBezier::new(pts.clone(), vec![1.0, w1, w2, w3, 1.0]).unwrap();
        let want = DVec3::new(0.0, -32.0, -38.4) * (w1 * w1)
            + DVec3::new(0.0, 8.0, 9.6) * w1
            + DVec3::new(0.0, 24.0, 9.6) * w2;
        assert!((c.eval_d3(0.0)[2] - want).length() < 1e-12, "{} vs {want}", c.eval_d3(0.0)[2]);
    }
}

#[test]
fn tight_box_of_parabola() {
    // b = (0,0),(1,2),(2,0): y(t) = 4t(1−t), max 1 at t = ½; the control box reaches 2.
    let c =
        RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::new(1.0, 2.0, 0.0), DVec3::new(2.0, 0.0, 0.0)]).unwrap();
    let bb = c.bounding_box();
    assert!((bb.max.y - 1.0).abs() < 1e-13 && bb.min.y.abs() < 1e-15);
    assert_eq!(c.control_box().max.y, 2.0);
    // Rational: the box contains dense samples and touches them.
    let r = RationalBezier::new(
        vec![DVec3::ZERO, DVec3::new(1.0, 3.0, -1.0), DVec3::new(2.0, -2.0, 2.0), DVec3::new(3.0, 1.0, 0.0)],
        vec![1.0, 3.0, 0.5, 1.0],
    )
    .unwrap();
    let bb = r.bounding_box();
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let mut lo = DVec3::splat(f64::INFINITY);
    for i in 0..=20000 {
        let p = r.eval(i as f64 / 20000.0);
        assert!(bb.contains(p, 1e-12));
        hi = hi.max(p);
        lo = lo.min(p);
    }
    assert!((bb.max - hi).abs().max_element() < 1e-7 && (bb.min - lo).abs().max_element() < 1e-7);
}

#[test]
fn plane_normals() {
    assert_eq!(plane_normal(&[DVec3::ZERO, DVec3::X, DVec3::Y], 1e-12), Some(DVec3::Z));
    assert_eq!(plane_normal(&[DVec3::ZERO, DVec3::Y, DVec3::new(0.0, 2.0, 1.0)], 1e-12), Some(DVec3::X));
    assert_eq!(plane_normal(&[DVec3::ZERO, DVec3::X, DVec3::X * 2.0], 1e-12), None);
    assert_eq!(plane_normal(&[DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z], 1e-12), None);
}

#[test]
fn composite_joint_report() {
    // A quarter circle followed by a tangent straight line: G1 (and C1 with matched speeds), not G2.
    let a = arc(1.0, PI / 2.0);
    let d = a.eval_d3(1.0)[1];
    let p = a.eval(1.0);
    let line = RationalBezier::with_interval(vec![p, p + d / 2.0, p + d], vec![1.0; 3], [1.0, 2.0]).unwrap();
    let c = CompositeCurve::new(vec![a.clone(), line], false).unwrap();
    let j = &c.joints(&JointTolerances::default())[0];
    assert!(j.g0 && j.g1 && j.c1 && !j.g2 && !j.c2, "{j:?}");
    assert!((j.curvature[0] - 1.0).abs() < 1e-12 && j.curvature[1] < 1e-12, "{j:?}");
    // Two halves of one segment are C2 (hence G2).
    let (l, r) = a.subdivide(0.4).unwrap();
    let c = CompositeCurve::new(vec![l, r], false).unwrap();
    let j = &c.joints(&JointTolerances::default())[0];
    assert!(j.g2 && j.c2, "{j:?}");
    // Global evaluation and the seam of a closed curve.
    assert!((c.eval(0.4).unwrap() - a.eval(0.4)).length() < 1e-13);
    assert!(c.eval(1.5).is_err());
    // A gap is an error naming the segment.
    let far =
        RationalBezier::with_interval(vec![DVec3::splat(5.0), DVec3::splat(6.0)], vec![1.0; 2], [1.0, 2.0]).unwrap();
    let e = CompositeCurve::new(vec![a, far], false).unwrap_err().to_string();
    assert!(e.contains("segments[1]"), "{e}");
}

#[test]
fn closed_curve_wraps() {
    // Four quarter circles make a full circle; the seam joint is reported too.
    let q = |k: usize| {
        let a = arc(1.0, PI / 2.0);
        let rot = |p: DVec3| {
            let (s, c) = (k as f64 * PI / 2.0).sin_cos();
            DVec3::new(c * p.x - s * p.y, s * p.x + c * p.y, 0.0)
        };
        RationalBezier::with_interval(
            a.points().iter().map(|p| rot(*p)).collect(),
            a.weights().to_vec(),
            [k as f64, k as f64 + 1.0],
        )
        .unwrap()
    };
    let c = CompositeCurve::new((0..4).map(q).collect(), true).unwrap();
    let joints = c.joints(&JointTolerances::default());
    assert_eq!(joints.len(), 4);
    assert!(joints.iter().all(|j| j.g2), "{joints:?}");
    assert!((c.eval(4.25).unwrap() - c.eval(0.25).unwrap()).length() < 1e-13);
    assert_eq!(c.knots(), vec![0.0, 1.0, 2.0, 3.0, 4.0]);
}

#[test]
fn bspline_bezier_round_trip() {
    let v: Vec<DVec3> = (0..7).map(|i| DVec3::new(i as f64, ((i * 7) % 5) as f64, (i % 2) as f64)).collect();
    let s = UniformCubicBSpline::new(v.clone()).unwrap();
    let c = s.to_composite().unwrap();
    // C2 everywhere.
    assert!(c.joints(&JointTolerances::default()).iter().all(|j| j.c2));
    // The B-spline formula R_i(u) = (1/6)[1 u u² u³] M V, evaluated directly.
    for i in 0..s.spans() {
        for &u in &[0.0f64, 0.3, 1.0] {
            let b = [
                (1.0f64 - u).powi(3),
                3.0 * u * u * u - 6.0 * u * u + 4.0,
                -3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0,
                u * u * u,
            ];
            let want = (v[i] * b[0] + v[i + 1] * b[1] + v[i + 2] * b[2] + v[i + 3] * b[3]) / 6.0;
            assert!((c.eval(i as f64 + u).unwrap() - want).length() < 1e-12);
        }
    }
    let spans: Vec<[DVec3; 4]> = (0..s.spans()).map(|i| s.bezier_span(i)).collect();
    let back = UniformCubicBSpline::from_bezier_spans(&spans).unwrap();
    for (a, b) in back.vertices.iter().zip(&v) {
        assert!((*a - *b).length() < 1e-12);
    }
    // Imaginary vertices: the curve starts at V_0 with derivative V_1 − V_0.
    let e = UniformCubicBSpline::with_imaginary_end_vertices(&v).unwrap().to_composite().unwrap();
    assert!((e.eval(0.0).unwrap() - v[0]).length() < 1e-14);
    assert!((e.d3(0.0).unwrap()[1] - (v[1] - v[0])).length() < 1e-13);
}

#[test]
fn natural_spline_interpolates_with_zero_end_curvature() {
    let data: Vec<DVec3> = [(0.0, 0.0), (1.0, 2.0), (2.0, -1.0), (3.5, 0.5), (4.0, 3.0), (6.0, 0.0)]
        .iter()
        .map(|(x, y)| DVec3::new(*x, *y, 0.0))
        .collect();
    let s = natural_cubic_spline(&data).unwrap();
    for (i, p) in data.iter().enumerate() {
        assert!((s.eval(i as f64).unwrap() - *p).length() < 1e-12, "node {i}");
    }
    let [lo, hi] = s.domain();
    assert!(s.d3(lo).unwrap()[2].length() < 1e-12);
    assert!(s.d3(hi).unwrap()[2].length() < 1e-12);
    assert!(s.segments().iter().all(|g| g.degree() == 3));
    assert!(s.joints(&JointTolerances::default()).iter().all(|j| j.c2));
    // Two points: the straight line.
    let l = natural_cubic_spline(&data[..2]).unwrap();
    assert!((l.eval(0.5).unwrap() - (data[0] + data[1]) / 2.0).length() < 1e-14);
    assert!(natural_cubic_spline(&data[..1]).is_err());
}

#[test]
fn lagrange_oscillates_where_the_spline_does_not() {
    // Runge's function sampled at 11 uniform points on [−1, 1].
    let f = |x: f64| 1.0 / (1.0 + 25.0 * x * x);
    let n = 11;
    let xs: Vec<f64> = (0..n).map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64).collect();
    let pts: Vec<DVec3> = xs.iter().map(|&x| DVec3::new(x, f(x), 0.0)).collect();
    let lag = LagrangeCurve::new(xs.clone(), pts.clone()).unwrap();
    let spl = natural_cubic_spline(&pts).unwrap();
    for (x, p) in xs.iter().zip(&pts) {
        assert!((lag.eval(*x) - *p).length() < 1e-12);
    }
    // Between the outer nodes the polynomial overshoots badly (≈1.9 for this data); the spline stays near f.
    let lag_err = (0..=200).map(|i| -1.0 + i as f64 / 100.0).map(|x| (lag.eval(x).y - f(x)).abs()).fold(0.0, f64::max);
    let spl_err = (0..=1000)
        .map(|i| i as f64 * (n - 1) as f64 / 1000.0)
        .map(|u| {
            let p = spl.eval(u).unwrap();
            (p.y - f(p.x)).abs()
        })
        .fold(0.0, f64::max);
    assert!(lag_err > 1.5, "{lag_err}");
    assert!(spl_err < 0.1, "{spl_err}");
    assert!(LagrangeCurve::new(vec![0.0, 0.0], pts[..2].to_vec()).is_err());
}

#[test]
fn constructors_name_what_is_wrong() {
    let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
    let e = RationalBezier::new(p.clone(), vec![1.0, 0.0, 1.0]).unwrap_err().to_string();
    assert!(e.contains("weights[1]: weight is 0"), "{e}");
    let e = RationalBezier::new(p.clone(), vec![1.0, f64::NAN, 1.0]).unwrap_err().to_string();
    assert!(e.contains("weights[1]: weight is NaN"), "{e}");
    let e = RationalBezier::new(p.clone(), vec![1.0, 1.0]).unwrap_err().to_string();
    assert!(e.contains("3 control points but 2 weights"), "{e}");
    let e = RationalBezier::new(vec![DVec3::ZERO], vec![1.0]).unwrap_err().to_string();
    assert!(e.contains("degree must be at least 1"), "{e}");
    let e = RationalBezier::new(vec![DVec3::ZERO, DVec3::splat(f64::INFINITY)], vec![1.0; 2]).unwrap_err().to_string();
    assert!(e.contains("points[1]"), "{e}");
    let e = RationalBezier::with_interval(p, vec![1.0; 3], [1.0, 1.0]).unwrap_err().to_string();
    assert!(e.contains("interval"), "{e}");
    let _ = FRAC_1_SQRT_2;
}

/// Inflections against the sign changes of the evaluated curvature (x'y'' − y'x'' from the library's
/// derivatives), found by dense sampling and bisection: independent of the Bernstein determinant.
#[test]
fn inflections_are_the_sign_changes_of_the_curvature() {
    // The symmetric S: its only inflection is at t = 1/2.
    let s = RationalBezier::polynomial(vec![
        DVec3::ZERO,
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(2.0, -1.0, 0.0),
        DVec3::new(3.0, 0.0, 0.0),
    ])
    .unwrap();
    let f = s.inflections();
    assert_eq!(f.len(), 1);
    assert!((f[0].t - 0.5).abs() < 1e-14 && (f[0].point - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-14);
    // A convex arch has none; nor does a conic.
    let arch = RationalBezier::polynomial(vec![
        DVec3::ZERO,
        DVec3::new(1.0, 2.0, 0.0),
        DVec3::new(3.0, 2.0, 0.0),
        DVec3::new(4.0, 0.0, 0.0),
    ])
    .unwrap();
    assert!(arch.inflections().is_empty());
    // Random rational planar quintics and sextics.
    let mut rng = common::Rng::new(71);
    let mut found = 0;
    for case in 0..60 {
        let n = 4 + case % 3;
        let pts: Vec<DVec3> =
            (0..=n).map(|i| DVec3::new(i as f64 + rng.range(-0.3, 0.3), rng.range(-2.0, 2.0), 0.0)).collect();
        let w: Vec<f64> = (0..=n).map(|_| rng.range(0.3, 3.0)).collect();
        let c = RationalBezier::new(pts, w).unwrap();
        let k = |t: f64| {
            let d = c.eval_d3(t);
            d[1].x * d[2].y - d[1].y * d[2].x
        };
        let mut expect = Vec::new();
        let m = 20000;
        for i in 0..m {
            let (mut a, mut b) = (i as f64 / m as f64, (i + 1) as f64 / m as f64);
            if a == 0.0 || k(a) * k(b) >= 0.0 {
                continue;
            }
            for _ in 0..60 {
                let mid = 0.5 * (a + b);
                if k(a) * k(mid) <= 0.0 {
                    b = mid;
                } else {
                    a = mid;
                }
            }
            expect.push(0.5 * (a + b));
        }
        let got: Vec<f64> = c.inflections().iter().map(|f| f.t).collect();
        found += expect.len();
        assert_eq!(got.len(), expect.len(), "case {case}: {got:?} vs {expect:?}");
        for (g, e) in got.iter().zip(&expect) {
            assert!((g - e).abs() < 1e-9, "case {case}: {got:?} vs {expect:?}");
        }
    }
    assert!(found > 30, "the random wiggles should inflect often: {found}");
}

/// Signed curvature of a planar segment from the evaluated derivatives.
fn signed_curvature(c: &RationalBezier, t: f64) -> f64 {
    let d = c.eval_d3(t);
    let cross = d[1].cross(d[2]).z;
    cross / d[1].length().powi(3)
}

/// Check `c`'s curvature extrema against a brute-force search of the evaluated curvature `k`: a dense scan
/// for changes of direction, each refined by golden-section search. Returns how many were compared.
fn check_extrema_against_a_scan(c: &RationalBezier, k: &dyn Fn(f64) -> f64, n: usize) -> usize {
    let lib = c.curvature_extrema();
    let steps = 4000;
    let mut brute = Vec::new();
    for i in 1..steps {
        let (a, b, m) =
            (k((i - 1) as f64 / steps as f64), k((i + 1) as f64 / steps as f64), k(i as f64 / steps as f64));
        let (max, min) = (m > a && m >= b, m < a && m <= b);
        if max || min {
            // Golden section on [t − h, t + h] for the maximum (or the minimum).
            let s = if max { 1.0 } else { -1.0 };
            let (mut lo, mut hi) = ((i - 1) as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            let g = (5f64.sqrt() - 1.0) / 2.0;
            for _ in 0..80 {
                let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if s * k(x1) > s * k(x2) {
                    hi = x2
                } else {
                    lo = x1
                }
            }
            brute.push((0.5 * (lo + hi), max));
        }
    }
    // Extrema too flat to be resolved by the scan (|κ''| tiny) are left out of the comparison.
    let sharp: Vec<_> = brute
        .iter()
        .filter(|(t, _)| {
            let h = 1e-3;
            (k(t + h) - 2.0 * k(*t) + k(t - h)).abs() > 1e-9
        })
        .collect();
    for (t, max) in &sharp {
        let hit = lib.iter().find(|e| (e.t - t).abs() < 1e-5);
        let e = hit.unwrap_or_else(|| panic!("degree {n}: extremum at {t} not found in {lib:?}"));
        assert_eq!(e.maximum, *max, "degree {n} at {t}");
        assert!((e.curvature - k(e.t)).abs() < 1e-9 * (1.0 + e.curvature.abs()));
    }
    for e in &lib {
        assert!(brute.iter().any(|(t, _)| (e.t - t).abs() < 1e-4), "degree {n}: {e:?} is no turning point of κ");
    }
    sharp.len()
}

#[test]
fn curvature_extrema_are_the_turning_points_of_the_evaluated_curvature() {
    // The library's roots of dκ/dt against a brute-force search of κ itself.
    let mut rng = common::Rng::new(41);
    let mut found = 0;
    for n in [2usize, 3, 4, 5] {
        for _ in 0..6 {
            let pts: Vec<DVec3> =
                (0..=n).map(|_| DVec3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), 0.0)).collect();
            let w: Vec<f64> = (0..=n).map(|_| rng.range(0.4, 2.5)).collect();
            let c = RationalBezier::new(pts, w).unwrap();
            found += check_extrema_against_a_scan(&c, &|t| signed_curvature(&c, t), n);
        }
    }
    assert!(found > 10, "the random segments had extrema to compare ({found})");
    // A circle arc has none; a line none either.
    let arc = RationalBezier::new(
        vec![DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
        vec![1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0],
    )
    .unwrap();
    assert!(arc.curvature_extrema().is_empty(), "{:?}", arc.curvature_extrema());
}

#[test]
fn curvature_extrema_of_space_curves_are_the_turning_points_of_the_evaluated_curvature() {
    // As for planar segments, with κ = |X'×X''|/|X'|³ ≥ 0, on random rational segments off every plane
    // z = const.
    let mut rng = common::Rng::new(43);
    let mut found = 0;
    for n in [2usize, 3, 4, 5] {
        for _ in 0..6 {
            let pts: Vec<DVec3> =
                (0..=n).map(|_| DVec3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-2.0, 2.0))).collect();
            let w: Vec<f64> = (0..=n).map(|_| rng.range(0.4, 2.5)).collect();
            let c = RationalBezier::new(pts, w).unwrap();
            let k = |t: f64| {
                let d = c.eval_d3(t);
                d[1].cross(d[2]).length() / d[1].length().powi(3)
            };
            found += check_extrema_against_a_scan(&c, &k, n);
            assert!(c.curvature_extrema().iter().all(|e| e.curvature >= 0.0));
        }
    }
    assert!(found > 10, "the random segments had extrema to compare ({found})");
    // A circle arc in a tilted plane has none (constant κ).
    let tilt = |x: f64, y: f64| DVec3::new(x, y * 0.6, y * 0.8);
    let arc = RationalBezier::new(
        vec![tilt(1.0, 0.0), tilt(1.0, 1.0), tilt(0.0, 1.0)],
        vec![1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0],
    )
    .unwrap();
    assert!(arc.curvature_extrema().is_empty(), "{:?}", arc.curvature_extrema());
}
