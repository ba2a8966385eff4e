//! Law tests of rational B-splines over random positive weights: derivatives against central differences,
//! de Boor against the Bézier segments, knot insertion, degree elevation, reversal and splitting keep the
//! point set, the segments convert back exactly, and every interior knot of multiplicity k gives C^(p−k).

#![allow(clippy::needless_range_loop)]

mod common;

use common::Rng;
use ratbez_core::bspline::BSplineCurve;
use ratbez_core::curve::ParamCurve;
use ratbez_core::{CoreError, DVec3};

/// A random B-spline of degree p: `spans` spans with random lengths, interior knots of multiplicity 1 … p
/// (every third a double or more where p allows), clamped or with random knots beyond the domain.
fn random_bspline(rng: &mut Rng, p: usize, spans: usize, clamped: bool) -> BSplineCurve {
    let mut knots = Vec::new();
    let mut u = rng.range(-1.0, 1.0);
    let (a, ext) = (u, |rng: &mut Rng, u: f64, sign: f64| u + sign * rng.range(0.2, 1.0));
    let mut before: Vec<f64> = Vec::new();
    let mut lo = a;
    for _ in 0..p {
        lo = if clamped { a } else { ext(rng, lo, -1.0) };
        before.push(lo);
    }
    before.reverse();
    knots.extend(before);
    knots.push(a);
    for i in 1..spans {
        u += rng.range(0.3, 1.5);
        let m = if i % 3 == 0 { (1 + (rng.next_f64() * p as f64) as usize).min(p) } else { 1 };
        knots.extend(std::iter::repeat_n(u, m));
    }
    u += rng.range(0.3, 1.5);
    knots.push(u);
    let mut hi = u;
    for _ in 0..p {
        hi = if clamped { u } else { ext(rng, hi, 1.0) };
        knots.push(hi);
    }
    let n = knots.len() - p - 1;
    let points = (0..n).map(|_| rng.point()).collect();
    let weights = (0..n).map(|_| rng.range(0.2f64.ln(), 5.0f64.ln()).exp()).collect();
    BSplineCurve::new(p, knots, points, weights).expect("a valid random B-spline")
}

/// Random curves of degrees 1 … 5, clamped and not.
fn curves() -> Vec<BSplineCurve> {
    let mut rng = Rng::new(33);
    let mut out = Vec::new();
    for p in 1..=5 {
        for spans in [1, 2, 5] {
            for clamped in [true, false] {
                out.push(random_bspline(&mut rng, p, spans, clamped));
            }
        }
    }
    out
}

/// Parameters spread over the domain, away from the knots (so central differences stay in one span).
fn samples(c: &BSplineCurve) -> Vec<f64> {
    c.spans().flat_map(|(_, [a, b])| [0.17, 0.5, 0.83].map(|t| a + t * (b - a))).collect()
}

fn size(c: &BSplineCurve) -> f64 {
    1.0 + c.points().iter().fold(0.0f64, |m, q| m.max(q.length()))
}

#[test]
fn derivatives_match_central_differences() {
    for c in curves() {
        for u in samples(&c) {
            let d = c.derivatives_at(u, 3);
            assert!((d[0] - c.point(u)).length() < 1e-13 * size(&c), "de Boor vs basis at {u}");
            for k in 1..=3 {
                let h = 1e-5;
                let fd = (c.derivatives_at(u + h, k - 1)[k - 1] - c.derivatives_at(u - h, k - 1)[k - 1]) / (2.0 * h);
                let scale = 1.0 + d[k].length();
                assert!((fd - d[k]).length() < 1e-4 * scale, "p={} k={k} u={u}: {fd} vs {}", c.degree(), d[k]);
            }
        }
    }
}

#[test]
fn the_bezier_segments_trace_the_same_curve() {
    for c in curves() {
        let segs = c.to_segments().unwrap();
        assert_eq!(segs.len(), c.spans().count());
        for s in &segs {
            for t in [0.0, 0.3, 0.71, 1.0] {
                let u = s.to_global(t);
                let (a, b) = (s.eval_d3_u(t), c.derivatives_in_span(c.find_span(s.to_global(0.5)), u, 3));
                for k in 0..=3 {
                    let tol = 1e-9 * (1.0 + b[k].length());
                    assert!((a[k] - b[k]).length() < tol, "p={} k={k} u={u}: {} vs {}", c.degree(), a[k], b[k]);
                }
            }
        }
    }
}

#[test]
fn segments_convert_back_to_the_same_knots_and_poles() {
    for c in curves().into_iter().filter(BSplineCurve::is_clamped) {
        let back = BSplineCurve::from_segments(&c.to_segments().unwrap()).unwrap().remove_knots(1e-9);
        assert_eq!(back.knots().len(), c.knots().len(), "p={}: {:?} vs {:?}", c.degree(), back.knots(), c.knots());
        for (x, y) in back.knots().iter().zip(c.knots()) {
            assert!((x - y).abs() < 1e-12);
        }
        // The poles up to the scale of the weights, which the conversion normalises to the first one's.
        let s = back.weights()[0] / c.weights()[0];
        for i in 0..c.points().len() {
            assert!((back.points()[i] - c.points()[i]).length() < 1e-8 * size(&c), "pole {i}");
            assert!((back.weights()[i] / s - c.weights()[i]).abs() < 1e-8 * c.weights()[i], "weight {i}");
        }
    }
}

/// Same points at the same parameters.
fn assert_same_curve(a: &BSplineCurve, b: &BSplineCurve, what: &str) {
    assert_eq!(a.domain(), b.domain(), "{what}");
    for u in samples(b).into_iter().chain(b.domain()) {
        let tol = 1e-11 * size(a);
        assert!((a.point(u) - b.point(u)).length() < tol, "{what} p={} u={u}", a.degree());
    }
}

#[test]
fn insertion_elevation_and_clamping_keep_the_curve() {
    let mut rng = Rng::new(7);
    for c in curves() {
        let [a, b] = c.domain();
        let u = a + rng.range(0.1, 0.9) * (b - a);
        let room = c.degree() - c.multiplicity(u).min(c.degree());
        if room > 0 {
            let inserted = c.insert_knot(u, room).unwrap();
            assert_eq!(inserted.points().len(), c.points().len() + room);
            assert_same_curve(&inserted, &c, "insertion");
            let (removed, count) = inserted.remove_knot(u, room, 1e-9);
            assert_eq!(count, room, "an inserted knot can be removed again");
            assert_same_curve(&removed, &c, "removal");
        }
        let clamped = c.clamped().unwrap();
        assert!(clamped.is_clamped());
        assert_same_curve(&clamped, &c, "clamping");
        let up = c.elevate().unwrap();
        assert_eq!(up.degree(), c.degree() + 1);
        assert_same_curve(&up, &c, "elevation");
        for k in clamped.interior_continuity() {
            assert_eq!(up.multiplicity(k.knot), k.multiplicity + 1, "elevation keeps the continuity at {}", k.knot);
        }
    }
}

#[test]
fn reversal_and_splitting_keep_the_point_set() {
    for c in curves() {
        let [a, b] = c.domain();
        let r = c.reversed();
        for u in samples(&c) {
            assert!((r.point(a + b - u) - c.point(u)).length() < 1e-12 * size(&c));
        }
        let m = a + 0.37 * (b - a);
        let (left, right) = c.split_at(m).unwrap();
        assert_eq!((left.domain(), right.domain()), ([a, m], [m, b]));
        for u in samples(&c) {
            let piece = if u <= m { &left } else { &right };
            assert!((piece.point(u) - c.point(u)).length() < 1e-11 * size(&c), "split at {m}, u={u}");
        }
    }
}

/// At a knot of multiplicity k the one-sided derivatives agree up to order p − k (relative 1e-9), and
/// order p − k + 1 jumps for these random poles.
#[test]
fn a_knot_of_multiplicity_k_gives_c_p_minus_k() {
    let mut checked = 0;
    for c in curves() {
        for k in c.interior_continuity() {
            let left = c.find_span(k.knot - 1e-9 * (1.0 + k.knot.abs()));
            let right = c.find_span(k.knot);
            let (l, r) =
                (c.derivatives_in_span(left, k.knot, k.order + 1), c.derivatives_in_span(right, k.knot, k.order + 1));
            for d in 0..=k.order {
                let scale = 1.0 + l[d].length();
                assert!(
                    (l[d] - r[d]).length() < 1e-9 * scale,
                    "p={} knot {} (×{}) order {d}",
                    c.degree(),
                    k.knot,
                    k.multiplicity
                );
            }
            let top = k.order + 1;
            assert!((l[top] - r[top]).length() > 1e-6 * (1.0 + l[top].length()), "order {top} should jump");
            checked += 1;
        }
    }
    assert!(checked > 20, "{checked} knots checked");
}

#[test]
fn bad_knot_vectors_are_located_errors() {
    let p = |x: f64| DVec3::new(x, 0.0, 0.0);
    let pts: Vec<DVec3> = (0..4).map(|i| p(i as f64)).collect();
    let err = |knots: Vec<f64>| BSplineCurve::new(2, knots, pts.clone(), vec![1.0; 4]).unwrap_err().to_string();
    assert_eq!(
        err(vec![0.0; 6]),
        "B-spline.knots: 6 knots for 4 control points of degree 2: 7 expected (points + degree + 1)"
    );
    assert_eq!(
        err(vec![0.0, 0.0, 0.0, 0.5, 0.4, 1.0, 1.0]),
        "B-spline.knots[4]: knots must not decrease: 0.4 follows 0.5"
    );
    assert!(err(vec![0.0, 0.0, 0.0, f64::NAN, 1.0, 1.0, 1.0]).starts_with("B-spline.knots[3]: knot NaN"));
    assert!(err(vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).contains("knot 0 has multiplicity 4"));
    let six: Vec<DVec3> = (0..6).map(|i| p(i as f64)).collect();
    let triple = vec![0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 1.0, 1.0, 1.0];
    let e = BSplineCurve::new(2, triple.clone(), six.clone(), vec![1.0; 6]).unwrap_err().to_string();
    assert!(e.contains("knot 0.5 has multiplicity 3; at most 2 inside the domain"), "{e}");
    let cubic = vec![0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0];
    let seven: Vec<DVec3> = (0..7).map(|i| p(i as f64)).collect();
    assert!(BSplineCurve::new(3, cubic, seven, vec![1.0; 7]).is_ok(), "a triple knot of a cubic is C0");
    let w = BSplineCurve::new(2, vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0], pts.clone(), vec![1.0, -1.0, 1.0, 1.0]);
    assert!(matches!(w, Err(CoreError::BadWeight { .. })));
    let e = BSplineCurve::new(0, vec![0.0, 1.0], vec![p(0.0)], vec![1.0]);
    assert!(matches!(e, Err(CoreError::DegreeTooLow { .. })));
}

/// OpenCASCADE's `Geom_BSplineCurve::D3` on 30 random rational B-splines (degrees 1–5, clamped and not,
/// knots of multiplicity 1 … p), at 17 parameters and every knot of each domain: the point and the three
/// derivatives agree to 1e-12 relative (tests/fixtures/make_occt_bspline_fixture.py).
#[test]
fn evaluation_matches_opencascade() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/occt-bspline-reference.json"
    ))
    .unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    let v3 = |v: &serde_json::Value| DVec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap());
    let nums = |v: &serde_json::Value| v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<f64>>();
    let mut compared = 0;
    for c in fixture["curves"].as_array().unwrap() {
        let points = c["points"].as_array().unwrap().iter().map(v3).collect();
        let curve =
            BSplineCurve::new(c["degree"].as_u64().unwrap() as usize, nums(&c["knots"]), points, nums(&c["weights"]))
                .unwrap();
        assert_eq!(curve.domain().to_vec(), nums(&c["domain"]));
        for e in c["evaluations"].as_array().unwrap() {
            let u = e["u"].as_f64().unwrap();
            let ours = curve.derivatives_at(u, 3);
            assert!((curve.point(u) - ours[0]).length() < 1e-13 * (1.0 + ours[0].length()));
            for (k, want) in e["d"].as_array().unwrap().iter().map(v3).enumerate() {
                let tol = 1e-12 * (1.0 + want.length());
                assert!(
                    (ours[k] - want).length() < tol,
                    "p={} u={u} order {k}: {} vs OCCT {want}",
                    curve.degree(),
                    ours[k]
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 2000, "{compared}");
}

/// The full circle of radius 2 as the nine-pole rational quadratic with double knots (MIT 13.472,
/// lecture 5's conic arcs joined): curvature 1/2 everywhere (ParamCurve's frame on the global parameter),
/// length 4π, C1 in the parameter at the double knots only by its geometry (they are C0 knots).
#[test]
fn a_quadratic_nurbs_circle_has_constant_curvature() {
    let r = 2.0;
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let corners = [
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (-1.0, 1.0),
        (-1.0, 0.0),
        (-1.0, -1.0),
        (0.0, -1.0),
        (1.0, -1.0),
        (1.0, 0.0),
    ];
    let points = corners.iter().map(|&(x, y)| DVec3::new(r * x, r * y, 0.0)).collect();
    let weights = (0..9).map(|i| if i % 2 == 1 { s } else { 1.0 }).collect();
    let knots = vec![0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0, 1.0];
    let c = BSplineCurve::new(2, knots, points, weights).unwrap();
    for i in 0..=40 {
        let u = i as f64 / 40.0;
        assert!((c.curvature(u) - 0.5).abs() < 1e-12, "u={u}: {}", c.curvature(u));
        assert!((c.eval(u).length() - r).abs() < 1e-14);
    }
    let (length, _) = c.arclength(1e-13).unwrap();
    assert!((length - 4.0 * std::f64::consts::PI).abs() < 1e-11, "{length}");
    assert!(c.interior_continuity().iter().all(|k| k.multiplicity == 2 && k.order == 0));
    let b = c.bounding_box().unwrap();
    assert!((b.min - DVec3::new(-r, -r, 0.0)).length() < 1e-12 && (b.max - DVec3::new(r, r, 0.0)).length() < 1e-12);
}

/// OpenCASCADE's `Geom_BSplineSurface::D2` on 10 random rational B-spline surfaces (degrees 1–4, clamped
/// and not, interior knots of multiplicity up to the degree), on a 6 × 5 grid of each domain: the point
/// and the five partials agree to 1e-12 relative; the exact patches give the same point inside their
/// spans (tests/fixtures/make_occt_bspline_fixture.py).
#[test]
fn surface_evaluation_matches_opencascade() {
    use ratbez_core::bspline::BSplineSurface;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/occt-bspline-surface-reference.json"
    ))
    .unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    let v3 = |v: &serde_json::Value| DVec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap());
    let nums = |v: &serde_json::Value| v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<f64>>();
    let mut compared = 0;
    for s in fixture["surfaces"].as_array().unwrap() {
        let degree = [s["degree"][0].as_u64().unwrap() as usize, s["degree"][1].as_u64().unwrap() as usize];
        let points =
            s["points"].as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(v3).collect()).collect();
        let weights = s["weights"].as_array().unwrap().iter().map(nums).collect();
        let what = ratbez_core::ElementPath::element("surface");
        let surface =
            BSplineSurface::named(degree, [nums(&s["knots_u"]), nums(&s["knots_v"])], points, weights, &what).unwrap();
        assert_eq!(
            surface.domain().to_vec(),
            [nums(&s["domain"][0]), nums(&s["domain"][1])].iter().map(|d| [d[0], d[1]]).collect::<Vec<_>>()
        );
        let (rows, cols, patches) = surface.to_patches().unwrap();
        let (us, vs) = (surface.spans(0), surface.spans(1));
        assert_eq!((rows, cols), (vs.len(), us.len()));
        for e in s["evaluations"].as_array().unwrap() {
            let (u, v) = (e["u"].as_f64().unwrap(), e["v"].as_f64().unwrap());
            let ours = surface.partials(u, v);
            let d: Vec<DVec3> = e["d"].as_array().unwrap().iter().map(v3).collect();
            // OpenCASCADE's order: S, Su, Sv, Suu, Svv, Suv.
            let theirs = [d[0], d[1], d[2], d[3], d[5], d[4]];
            for k in 0..6 {
                let tol = 1e-12 * (1.0 + theirs[k].length());
                assert!(
                    (ours[k] - theirs[k]).length() < tol,
                    "{degree:?} ({u}, {v}) partial {k}: {} vs OCCT {}",
                    ours[k],
                    theirs[k]
                );
                compared += 1;
            }
            // The span holding the parameter (the last one for the domain's end and what rounds past it).
            let c = us.iter().position(|(_, [_, b])| u < *b).unwrap_or(us.len() - 1);
            let r = vs.iter().position(|(_, [_, b])| v < *b).unwrap_or(vs.len() - 1);
            let ([a, b], [c0, c1]) = (us[c].1, vs[r].1);
            let at = patches[r * cols + c].eval((u - a) / (b - a), (v - c0) / (c1 - c0));
            assert!((at - theirs[0]).length() < 1e-12 * (1.0 + at.length()), "patch ({r}, {c}) at ({u}, {v})");
        }
    }
    assert!(compared > 1500, "{compared}");
}
