//! G2 fairing by weights (issue 10): curvatures from the evaluated curve agree at every reachable joint,
//! the constrained optimum matches a penalty minimisation that never sees the closed form, the unreachable
//! joints say why, and `make_g2` is the least-squares change in log-weights.

mod common;

use common::nelder_mead;
use ratbez_core::curve::{CompositeCurve, ParamCurve, RationalBezier};
use ratbez_core::document::{At, Continuity, CriterionName, Document, FairingSpec};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::curve::{fair_curve_g2, make_g2};
use ratbez_opt::{energy_segment_with, SolveOptions};

/// A convex oval of four cubics with G1 but not G2 joints (handle lengths differ on the two sides).
const OVAL: [[[f64; 2]; 4]; 4] = [
    [[3.0, 0.0], [3.0, 1.0], [1.8, 2.0], [0.0, 2.0]],
    [[0.0, 2.0], [-1.2, 2.0], [-3.0, 1.4], [-3.0, 0.0]],
    [[-3.0, 0.0], [-3.0, -1.1], [-1.5, -2.0], [0.0, -2.0]],
    [[0.0, -2.0], [1.95, -2.0], [3.0, -0.9], [3.0, 0.0]],
];

fn oval(segments: usize, closed: bool) -> CompositeCurve {
    let segs = OVAL[..segments]
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let pts = p.iter().map(|q| DVec3::new(q[0], q[1], 0.0)).collect();
            RationalBezier::with_interval(pts, vec![1.0; 4], [i as f64, i as f64 + 1.0]).unwrap()
        })
        .collect();
    CompositeCurve::new(segs, closed).unwrap()
}

fn g2(criterion: CriterionName) -> FairingSpec {
    FairingSpec { continuity: Some(Continuity::G2), ..FairingSpec::new(criterion) }
}

fn with_weights(seg: &RationalBezier, w: &[f64]) -> RationalBezier {
    RationalBezier::with_interval(seg.points().to_vec(), w.to_vec(), seg.interval()).unwrap()
}

#[test]
fn curvatures_agree_at_every_joint_after_a_g2_fair() {
    for criterion in [CriterionName::Stiffness, CriterionName::StiffnessIntegral, CriterionName::BendingIntegral] {
        for (n, closed) in [(4, true), (3, false), (2, false)] {
            let c = oval(n, closed);
            let r = fair_curve_g2(&c, &g2(criterion), &SolveOptions::default(), &ElementPath::element("oval")).unwrap();
            assert_eq!(r.joints.len(), if closed { n } else { n - 1 });
            for s in &r.segments {
                assert!(s.converged() && s.local_minimum(), "{criterion:?} {n}: {}", s.termination);
            }
            for j in &r.joints {
                assert!(j.reachable, "{j:?}");
                let (l, rr) = (j.index, (j.index + 1) % n);
                // Curvature from the evaluated faired segments, not from the report or the closed form.
                let kl = with_weights(&c.segments()[l], &r.segments[l].weights).curvature(1.0);
                let kr = with_weights(&c.segments()[rr], &r.segments[rr].weights).curvature(0.0);
                assert!((kl - kr).abs() <= 1e-9 * kl.max(kr), "{criterion:?} {n} joint {}: {kl} vs {kr}", j.index);
                assert!((j.curvature_after[0] - kl).abs() <= 1e-12 * kl);
                // Before, with unit weights, the joints were not G2.
                assert!((j.curvature_before[0] - j.curvature_before[1]).abs() > 1e-3);
            }
        }
    }
}

/// Σ criterion + ρ Σ (ln κ_L − ln κ_R)², every curvature from the evaluated curve; variables: the log inner
/// weights of each cubic (end weights 1, the standard form every criterion here uses).
fn penalty(c: &CompositeCurve, spec: &FairingSpec, rho: f64, z: &[f64]) -> f64 {
    let n = c.segments().len();
    let segs: Vec<RationalBezier> =
        (0..n).map(|s| with_weights(&c.segments()[s], &[1.0, z[2 * s].exp(), z[2 * s + 1].exp(), 1.0])).collect();
    let f: f64 =
        segs.iter().map(|s| energy_segment_with(s, spec, &ElementPath::default()).unwrap_or(f64::INFINITY)).sum();
    let joints = if c.is_closed() { n } else { n - 1 };
    let v: f64 = (0..joints)
        .map(|j| {
            let d = segs[j].curvature(1.0).ln() - segs[(j + 1) % n].curvature(0.0).ln();
            d * d
        })
        .sum();
    f + rho * v
}

/// The G2 fair of `spec` (a stiffness form) on the closed oval against the penalty minimisation; the faired
/// weights compared in the standard form (end weights 1), where the penalty's variables live.
fn assert_matches_penalty(spec: FairingSpec) {
    let c = oval(4, true);
    let g2_spec = FairingSpec { continuity: Some(Continuity::G2), ..spec.clone() };
    let r = fair_curve_g2(&c, &g2_spec, &SolveOptions::default(), &ElementPath::element("oval")).unwrap();
    for s in &r.segments {
        assert!(s.is_verified_minimum(), "{:?}: {}", spec.at, s.termination);
    }
    let f_g2: f64 = r.segments.iter().map(|s| s.after).sum();
    // Increasing penalties, each warm-started, with restarts of the simplex.
    let mut z = vec![0.0; 8];
    for rho in [1e1, 1e3, 1e5, 1e7] {
        for _ in 0..3 {
            z = nelder_mead(&|x| penalty(&c, &spec, rho, x), &z, 0.05, 2500).0;
        }
    }
    let f_pen = penalty(&c, &spec, 0.0, &z);
    assert!((f_pen - f_g2).abs() <= 1e-4 * f_g2, "{:?}: penalty {f_pen} vs G2 {f_g2}", spec.at);
    for s in 0..4 {
        let standard = with_weights(&c.segments()[s], &r.segments[s].weights).standard_weights().unwrap().0;
        for k in 0..2 {
            let (a, b) = (z[2 * s + k].exp(), standard[k + 1]);
            assert!((a - b).abs() <= 2e-3 * b, "{:?} segment {s} weight {}: penalty {a} vs G2 {b}", spec.at, k + 1);
        }
    }
    // And G2 costs something: the G1 optimum (independent solves) is lower.
    let f_g1: f64 = (0..4)
        .map(|s| {
            ratbez_opt::fair_segment_with(&c.segments()[s], &spec, &SolveOptions::default(), &ElementPath::default())
                .unwrap()
                .after
        })
        .sum();
    assert!(f_g1 < f_g2);
}

#[test]
fn the_constrained_optimum_matches_a_penalty_minimisation() {
    assert_matches_penalty(FairingSpec::new(CriterionName::Stiffness));
}

/// The two-point form (3.7): the eliminated weights are affine in the free ones, so the joint condition is
/// nonlinear in the log free weights; the optimum still matches the penalty minimisation, which sees only
/// the evaluated curves and the criterion's value.
#[test]
fn the_two_parameter_form_reaches_the_penalty_minimum_too() {
    let spec = FairingSpec { at: Some(At::Params(0.2, 0.8)), ..FairingSpec::new(CriterionName::Stiffness) };
    assert_matches_penalty(spec.clone());
    // Open and closed, with curvatures from the evaluated curve.
    for (n, closed) in [(3, false), (2, false), (4, true)] {
        let c = oval(n, closed);
        let g2_spec = FairingSpec { continuity: Some(Continuity::G2), ..spec.clone() };
        let r = fair_curve_g2(&c, &g2_spec, &SolveOptions::default(), &ElementPath::element("oval")).unwrap();
        for j in &r.joints {
            let (l, rr) = (j.index, (j.index + 1) % n);
            let kl = with_weights(&c.segments()[l], &r.segments[l].weights).curvature(1.0);
            let kr = with_weights(&c.segments()[rr], &r.segments[rr].weights).curvature(0.0);
            assert!((kl - kr).abs() <= 1e-9 * kl.max(kr), "{n} joint {}: {kl} vs {kr}", j.index);
        }
        for s in &r.segments {
            assert!(s.is_verified_minimum() && s.weights.iter().all(|w| *w > 0.0), "{n}: {}", s.termination);
        }
    }
}

fn doc_curve(json: &str) -> CompositeCurve {
    Document::from_json(json).unwrap().composite(0).unwrap()
}

#[test]
fn unreachable_joints_say_why_and_the_rest_is_faired() {
    let spec = g2(CriterionName::Stiffness);
    let run =
        |c: &CompositeCurve| fair_curve_g2(c, &spec, &SolveOptions::default(), &ElementPath::element("c")).unwrap();
    // An inflection at the joint: an S of two cubics.
    let s = doc_curve(
        r#"{ "ratbez": 1, "curves": [ { "name": "s", "segments": [
        { "points": [[0,0],[1,1],[2,1.2],[3,1]], "weights": [1,1,1,1] },
        { "points": [[3,1],[4,0.8],[5,1],[6,2]], "weights": [1,1,1,1] } ] } ] }"#,
    );
    let r = run(&s);
    assert!(!r.joints[0].reachable && r.joints[0].reason.as_deref().unwrap().contains("opposite signs"));
    // A line meeting a curve: zero curvature on one side only.
    let l = doc_curve(
        r#"{ "ratbez": 1, "curves": [ { "name": "l", "segments": [
        { "points": [[0,0],[3,0]], "weights": [1,1] },
        { "points": [[3,0],[4,0],[5,1],[5,2]], "weights": [1,1,1,1] } ] } ] }"#,
    );
    let r = run(&l);
    assert!(r.joints[0].reason.as_deref().unwrap().contains("zero on one side only"), "{:?}", r.joints[0]);
    assert!(r.segments[0].nothing_to_fair() && r.segments[1].converged());
    // A line meeting a curve whose first three points are collinear: G2 already, by the points.
    let ll = doc_curve(
        r#"{ "ratbez": 1, "curves": [ { "name": "l", "segments": [
        { "points": [[0,0],[3,0]], "weights": [1,1] },
        { "points": [[3,0],[4,0],[5,0],[6,2]], "weights": [1,1,1,1] } ] } ] }"#,
    );
    let r = run(&ll);
    assert!(r.joints[0].reachable && r.joints[0].reason.as_deref().unwrap().contains("zero curvature on both sides"));
    // 3-D: different osculating planes on the two sides of a G1 joint.
    let p = doc_curve(
        r#"{ "ratbez": 1, "curves": [ { "name": "p", "segments": [
        { "points": [[0,0,0],[1,1,0],[2,1.3,0],[3,1.3,0]], "weights": [1,1,1,1] },
        { "points": [[3,1.3,0],[4,1.3,0],[5,1.3,1],[6,0,2]], "weights": [1,1,1,1] } ] } ] }"#,
    );
    let r = run(&p);
    assert!(r.joints[0].reason.as_deref().unwrap().contains("osculating planes"), "{:?}", r.joints[0]);
    // A corner: not G1.
    let k = doc_curve(
        r#"{ "ratbez": 1, "curves": [ { "name": "k", "segments": [
        { "points": [[0,0],[1,1],[2,1],[3,0]], "weights": [1,1,1,1] },
        { "points": [[3,0],[4,1],[5,1],[6,0]], "weights": [1,1,1,1] } ] } ] }"#,
    );
    let r = run(&k);
    assert!(r.joints[0].reason.as_deref().unwrap().contains("not G1"));
    // Every weight at the joint fixed.
    let fixed = FairingSpec { fixed: Some(vec![1, 2]), ..spec.clone() };
    let r = fair_curve_g2(&oval(2, false), &fixed, &SolveOptions::default(), &ElementPath::element("c")).unwrap();
    assert!(r.joints[0].reason.as_deref().unwrap().contains("fixed"), "{:?}", r.joints[0]);
    // Mixed: the oval's reachable joints are G2 while an S-joint elsewhere is only reported.
    let mixed = doc_curve(
        r#"{ "ratbez": 1, "curves": [ { "name": "m", "segments": [
        { "points": [[3,0],[3,1],[1.8,2],[0,2]], "weights": [1,1,1,1] },
        { "points": [[0,2],[-1.2,2],[-3,1.4],[-3,0]], "weights": [1,1,1,1] },
        { "points": [[-3,0],[-3,-1],[-4,-2],[-5,-2]], "weights": [1,1,1,1] } ] } ] }"#,
    );
    let r = run(&mixed);
    assert!(r.joints[0].reachable && !r.joints[1].reachable);
    let j = &r.joints[0];
    assert!((j.curvature_after[0] - j.curvature_after[1]).abs() <= 1e-9 * j.curvature_after[0]);
}

#[test]
fn bending_says_what_g2_means_for_it() {
    let e = fair_curve_g2(
        &oval(2, false),
        &g2(CriterionName::Bending),
        &SolveOptions::default(),
        &ElementPath::element("c"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("chain form"), "{e}");
}

#[test]
fn make_g2_is_the_least_squares_change_in_log_weights() {
    let c = oval(4, true);
    let (w, joints) = make_g2(&c, &ElementPath::element("oval")).unwrap();
    let n = 4;
    for j in &joints {
        let (l, r) = (j.index, (j.index + 1) % n);
        let kl = with_weights(&c.segments()[l], &w[l]).curvature(1.0);
        let kr = with_weights(&c.segments()[r], &w[r]).curvature(0.0);
        assert!((kl - kr).abs() <= 1e-9 * kl, "joint {}: {kl} vs {kr}", j.index);
    }
    // Least squares: the change δ = ln w − ln w_doc lies in the row space of the constraints' Jacobian,
    // here taken by central differences of ln κ_L − ln κ_R from the evaluated curve.
    let z0: Vec<f64> = c.segments().iter().flat_map(|s| s.weights().iter().map(|v| v.ln())).collect();
    let delta: Vec<f64> = w.iter().flatten().map(|v| v.ln()).zip(&z0).map(|(a, b)| a - b).collect();
    let constraint = |z: &[f64], j: usize| -> f64 {
        let seg =
            |s: usize| with_weights(&c.segments()[s], &z[4 * s..4 * s + 4].iter().map(|v| v.exp()).collect::<Vec<_>>());
        seg(j).curvature(1.0).ln() - seg((j + 1) % n).curvature(0.0).ln()
    };
    let m = z0.len();
    let h = 1e-6;
    let jac = nalgebra::DMatrix::from_fn(n, m, |j, k| {
        let mut a = z0.clone();
        let mut b = z0.clone();
        a[k] += h;
        b[k] -= h;
        (constraint(&a, j) - constraint(&b, j)) / (2.0 * h)
    });
    let d = nalgebra::DVector::from_vec(delta);
    let jjt = &jac * jac.transpose();
    let coef = jjt.clone().lu().solve(&(&jac * &d)).unwrap();
    let residual = &d - jac.transpose() * coef;
    assert!(residual.amax() <= 1e-6 * d.amax().max(1e-12), "δ has a part along the constraint surface: {residual}");
    assert!(d.amax() > 1e-3, "the oval was not G2, so something changed");
}

#[test]
fn reachability_from_the_points_alone_names_each_reason() {
    let seg = |p: [[f64; 2]; 4], u0: f64| {
        let pts = p.iter().map(|q| DVec3::new(q[0], q[1], 0.0)).collect();
        RationalBezier::with_interval(pts, vec![1.0; 4], [u0, u0 + 1.0]).unwrap()
    };
    // Bending the same way on both sides: reachable. Then an S at the joint: opposite signs. Then a corner.
    let a = seg([[0.0, 0.0], [1.0, 1.0], [2.0, 1.5], [3.0, 1.5]], 0.0);
    let b = seg([[3.0, 1.5], [4.0, 1.5], [5.0, 1.0], [6.0, 0.0]], 1.0);
    let c = seg([[6.0, 0.0], [7.0, -1.0], [8.0, -1.0], [9.0, -2.0]], 2.0);
    let d = seg([[9.0, -2.0], [9.0, 0.0], [10.0, 1.0], [11.0, 1.0]], 3.0);
    let curve = CompositeCurve::new(vec![a, b, c, d], false).unwrap();
    let r = ratbez_opt::curve::g2_reachability(&curve);
    assert_eq!(r.len(), 3);
    assert!(r[0].reachable && r[0].reason.is_none(), "{:?}", r[0]);
    assert!(!r[1].reachable && r[1].reason.as_deref().unwrap().contains("opposite signs"), "{:?}", r[1]);
    assert!(!r[2].reachable && r[2].reason.as_deref().unwrap().contains("not G1"), "{:?}", r[2]);
    // The curvatures reported are the evaluated curve's.
    let k = curve.segments()[0].curvature(1.0);
    assert_eq!(r[0].curvature_before[0], k);
}

/// Segment k of N quintics around the ellipse x²/36 + y²/16 = 1 (closed) or of a slowly opening spiral
/// (open): G1 joints (handles along the tangent), handle lengths varying so that the curvature jumps,
/// inner points just outside the curve: every joint is reachable.
fn quintic_loop(count: usize, closed: bool) -> CompositeCurve {
    let at = |a: f64| {
        if closed {
            DVec3::new(6.0 * a.cos(), 4.0 * a.sin(), 0.0)
        } else {
            let r = 10.0 + 0.02 * a.to_degrees();
            DVec3::new(r * a.cos(), r * a.sin(), 0.0)
        }
    };
    let tangent = |a: f64| (at(a + 1e-6) - at(a - 1e-6)).normalize();
    let step = if closed { std::f64::consts::TAU / count as f64 } else { 0.3 };
    let segs = (0..count)
        .map(|k| {
            let (a0, a1) = (step * k as f64, step * (k + 1) as f64);
            let chord = at(a0).distance(at(a1));
            let (h0, h1) = (0.3 + 0.01 * ((k * 7) % 5) as f64, 0.3 + 0.01 * ((k * 3 + 1) % 5) as f64);
            let mid = |f: f64| at(a0 + f * (a1 - a0)) * 1.002;
            let end = if closed && k + 1 == count { at(0.0) } else { at(a1) };
            let pts = vec![
                at(a0),
                at(a0) + tangent(a0) * h0 * chord,
                mid(0.4),
                mid(0.6),
                end - tangent(a1) * h1 * chord,
                end,
            ];
            RationalBezier::with_interval(pts, vec![1.0; 6], [k as f64, k as f64 + 1.0]).unwrap()
        })
        .collect();
    CompositeCurve::new(segs, closed).unwrap()
}

fn reweighted(c: &CompositeCurve, weights: &[Vec<f64>]) -> CompositeCurve {
    let segs = c.segments().iter().zip(weights).map(|(s, w)| with_weights(s, w)).collect();
    CompositeCurve::new(segs, c.is_closed()).unwrap()
}

/// The warm re-fair after one inner point moves: a window around it is solved again, and the result is the
/// full re-solve's (weights to 1e-7 in log) with every joint G2 from the evaluated curve; the edit's effect
/// dies away along the curve (each joint passes on a fraction of it), which is why a window is enough.
#[test]
fn a_window_around_an_edit_reaches_the_full_re_solve() {
    let spec = g2(CriterionName::Stiffness);
    let opts = SolveOptions::default();
    for (count, closed, edited) in [(40, false, 20), (24, true, 0)] {
        let c = quintic_loop(count, closed);
        let faired = fair_curve_g2(&c, &spec, &opts, &ElementPath::element("c")).unwrap();
        let weights: Vec<Vec<f64>> = faired.segments.iter().map(|s| s.weights.clone()).collect();
        // Move point 2 of the edited segment a little towards the polygon's centroid (it sets the curvature
        // at the segment's start, not G1, and keeps its sign).
        let mut segs: Vec<RationalBezier> = reweighted(&c, &weights).segments().to_vec();
        let mut pts = segs[edited].points().to_vec();
        let centroid = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
        pts[2] = pts[2] + (centroid - pts[2]) * 0.05;
        segs[edited] = RationalBezier::with_interval(pts, weights[edited].clone(), segs[edited].interval()).unwrap();
        let moved = CompositeCurve::new(segs, closed).unwrap();
        let win =
            ratbez_opt::curve::refair_curve_g2(&moved, &spec, &[edited], &opts, &ElementPath::element("c")).unwrap();
        let full = fair_curve_g2(&moved, &spec, &opts, &ElementPath::element("c")).unwrap();
        assert!(win.half_width < count / 2, "{count}: the window grew to {}", win.half_width);
        // A looser window (an editor's drag event) is narrower and within ten times its tolerance.
        let loose = ratbez_opt::curve::refair_curve_g2_within(
            &moved,
            &spec,
            &[edited],
            &opts,
            &ElementPath::element("c"),
            1e-5,
        )
        .unwrap();
        assert!(loose.half_width <= win.half_width);
        for (i, s) in loose.report.segments.iter().enumerate() {
            for (a, b) in s.weights.iter().zip(&full.segments[(loose.first + i) % count].weights) {
                assert!((a.ln() - b.ln()).abs() <= 1e-4, "{count}: loose window {a} vs full {b}");
            }
        }
        let mut after = weights.clone();
        for (i, s) in win.report.segments.iter().enumerate() {
            assert!(s.is_verified_minimum(), "{}", s.termination);
            after[(win.first + i) % count] = s.weights.clone();
        }
        let mut change_by_distance = vec![0.0f64; count];
        for s in 0..count {
            let d = s.abs_diff(edited).min(count - s.abs_diff(edited));
            for (a, b) in after[s].iter().zip(&full.segments[s].weights) {
                assert!((a.ln() - b.ln()).abs() <= 1e-7, "{count} segment {s}: window {a} vs full {b}");
            }
            for (b, w) in full.segments[s].weights.iter().zip(&weights[s]) {
                change_by_distance[d] = change_by_distance[d].max((b.ln() - w.ln()).abs());
            }
        }
        let result = reweighted(&moved, &after);
        for j in result.joints(&Default::default()).iter().take(if closed { count } else { count - 1 }).enumerate() {
            let (l, r) = (j.0, (j.0 + 1) % count);
            let (kl, kr) = (result.segments()[l].curvature(1.0), result.segments()[r].curvature(0.0));
            assert!((kl - kr).abs() <= 1e-9 * kl.max(kr), "{count} joint {l}: {kl} vs {kr}: {:?}", full.joints[l]);
        }
        // The decay that makes a window enough: five segments away the full re-solve's change is below a
        // thousandth of the change at the edit.
        assert!(change_by_distance[5] <= 1e-3 * change_by_distance[0], "{change_by_distance:?}");
        // An edited segment that is not there is an error naming it, not a panic.
        let e =
            ratbez_opt::curve::refair_curve_g2(&moved, &spec, &[count], &opts, &ElementPath::element("c")).unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
        let what = ElementPath::element("c");
        for bad in [0.0, -1e-5, f64::NAN] {
            let e = ratbez_opt::curve::refair_curve_g2_within(&moved, &spec, &[edited], &opts, &what, bad).unwrap_err();
            assert!(e.to_string().contains("tolerance"), "{e}");
        }
    }
}

/// A closed curve of four with one corner: three conditions whose Schur complement is not tridiagonal
/// (the first and last share a segment) and, with an indefinite block at the solution, indefinite; the
/// exact Newton–KKT step still solves it, so a frame's budget of 8 iterations reaches a verified minimum.
#[test]
fn a_corner_on_a_short_closed_curve_converges_within_a_frame_budget() {
    let spec = g2(CriterionName::Stiffness);
    let c = oval(4, true);
    let mut segs: Vec<RationalBezier> = c.segments().to_vec();
    let mut pts = segs[1].points().to_vec();
    pts[2].x *= 0.99;
    segs[1] = RationalBezier::with_interval(pts, vec![1.0; 4], segs[1].interval()).unwrap();
    let corner = CompositeCurve::new(segs, true).unwrap();
    let full = fair_curve_g2(&corner, &spec, &SolveOptions::default(), &ElementPath::element("c")).unwrap();
    assert!(!full.joints[1].reachable && full.joints.iter().filter(|j| j.reachable).count() == 3);
    let weights: Vec<Vec<f64>> = full.segments.iter().map(|s| s.weights.clone()).collect();
    // From the G2 result of the curve before the corner, as the editor's drag would.
    let before = fair_curve_g2(&c, &spec, &SolveOptions::default(), &ElementPath::element("c")).unwrap();
    let start: Vec<Vec<f64>> = before.segments.iter().map(|s| s.weights.clone()).collect();
    let opts = SolveOptions { max_iters: 8, ..Default::default() };
    let w = ratbez_opt::curve::refair_curve_g2(
        &reweighted(&corner, &start),
        &spec,
        &[1],
        &opts,
        &ElementPath::element("c"),
    )
    .unwrap();
    for (s, r) in w.report.segments.iter().enumerate() {
        assert!(r.is_verified_minimum(), "segment {s}: {}", r.termination);
        for (a, b) in r.weights.iter().zip(&weights[(w.first + s) % 4]) {
            assert!((a - b).abs() <= 1e-8 * b, "segment {s}: {a} vs {b}");
        }
    }
}
