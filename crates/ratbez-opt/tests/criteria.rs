//! Every criterion: its value against an independent evaluation with the curve code, its exact gradient
//! and Hessian against central differences on random curves of degrees 3-8, and its minimum against a
//! derivative-free minimisation of the same functional.

mod common;

use common::{nelder_mead, Polygons, Rng};
use ratbez_core::curve::{ParamCurve, RationalBezier};
use ratbez_core::gauss::integrate_adaptive;
use ratbez_core::ElementPath;
use ratbez_opt::curve::SegmentCriterion;
use ratbez_opt::objective::Objective;
use ratbez_opt::{minimise, SolveOptions};
use ratbez_opt::{EndFactors, Stiffness, TwoParameters};

const AB: Stiffness = Stiffness { alpha: 0.8, beta: 0.2 };

/// α‖X''‖² + β‖X'''‖² at local t of the segment with `weights`, by the core's evaluator.
fn stiffness_density(seg: &RationalBezier, t: f64) -> f64 {
    let d = seg.eval_d3_u(t);
    AB.alpha * d[2].length_squared() + AB.beta * d[3].length_squared()
}

fn with_weights(c: &SegmentCriterion, base: &RationalBezier, x: &[f64]) -> RationalBezier {
    RationalBezier::with_interval(base.points().to_vec(), c.weights(x), base.interval()).unwrap()
}

/// Independent values of the four criteria.
fn reference(kind: usize, seg: &RationalBezier) -> f64 {
    match kind {
        0 => 0.5 * stiffness_density(seg, 0.0) + 0.5 * stiffness_density(seg, 1.0),
        1 => 0.5 * stiffness_density(seg, 0.25) + 0.5 * stiffness_density(seg, 0.7),
        2 => integrate_adaptive(|t| stiffness_density(seg, t), 0.0, 1.0, 1e-13, 0.0).0 * seg.span(),
        _ => {
            integrate_adaptive(
                |t| {
                    let f = seg.frame(t);
                    f.curvature * f.curvature * f.speed / seg.span()
                },
                0.0,
                1.0,
                1e-13,
                0.0,
            )
            .0 * seg.span()
        }
    }
}

fn build(kind: usize, seg: &RationalBezier, fixed: &[usize]) -> SegmentCriterion {
    match kind {
        0 => {
            SegmentCriterion::stiffness_at_ends(seg, AB, EndFactors::EQUAL, fixed, &ElementPath::element("s")).unwrap()
        }
        1 => SegmentCriterion::stiffness_at_params(
            seg,
            AB,
            EndFactors::EQUAL,
            TwoParameters::new(0.25, 0.7),
            fixed,
            &ElementPath::element("s"),
        )
        .unwrap(),
        2 => SegmentCriterion::stiffness_integral(seg, AB, fixed, &ElementPath::element("s")).unwrap(),
        _ => SegmentCriterion::bending_integral(seg, fixed, &ElementPath::element("s")).unwrap(),
    }
}

#[test]
fn values_match_the_curve_code() {
    let mut rng = Rng::new(11);
    for kind in 0..4 {
        for n in 3..=8 {
            let seg = rng.wiggly(n);
            let c = build(kind, &seg, &[]);
            let mut x = c.start();
            for v in x.iter_mut() {
                *v *= rng.range(0.7, 1.4);
            }
            let s = with_weights(&c, &seg, &x);
            let (got, want) = (c.value(&x), reference(kind, &s));
            assert!((got - want).abs() <= 1e-9 * want.abs(), "kind {kind} n {n}: {got} vs {want}");
            // Derivatives path gives the same value.
            assert!((c.derivatives(&x).0 - got).abs() <= 1e-12 * got.abs());
        }
    }
}

#[test]
fn normal_forms_keep_the_curve() {
    let mut rng = Rng::new(12);
    for kind in 0..4 {
        let seg = rng.wiggly(5);
        let c = build(kind, &seg, &[]);
        let s = with_weights(&c, &seg, &c.start());
        let w = s.weights();
        match kind {
            1 => {
                assert!((s.weight_at(0.25) - 1.0).abs() < 1e-12 && (s.weight_at(0.7) - 1.0).abs() < 1e-12);
            }
            _ => assert!(w[0] == 1.0 && w[5] == 1.0, "{w:?}"),
        }
        // Same point set: the curve's tight box is unchanged.
        let (a, b) = (seg.bounding_box(), s.bounding_box());
        assert!((a.min - b.min).length() < 1e-9 && (a.max - b.max).length() < 1e-9);
    }
}

#[test]
fn gradients_and_hessians_match_central_differences() {
    let mut rng = Rng::new(13);
    for kind in 0..4 {
        for n in 3..=8 {
            let seg = rng.wiggly(n);
            let c = build(kind, &seg, &[]);
            let x: Vec<f64> = c.start().iter().map(|v| v * rng.range(0.8, 1.25)).collect();
            let (f, g, h) = c.derivatives(&x);
            let scale = f.abs().max(1.0);
            for i in 0..c.dim() {
                let hstep = 1e-5 * x[i];
                let mut xp = x.clone();
                let mut xm = x.clone();
                xp[i] += hstep;
                xm[i] -= hstep;
                let fd = (c.value(&xp) - c.value(&xm)) / (2.0 * hstep);
                assert!((fd - g[i]).abs() <= 1e-6 * scale, "kind {kind} n {n} i {i}: {fd} vs {}", g[i]);
                let (_, gp, _) = c.derivatives(&xp);
                let (_, gm, _) = c.derivatives(&xm);
                for j in 0..c.dim() {
                    let fdh = (gp[j] - gm[j]) / (2.0 * hstep);
                    assert!(
                        (fdh - h[(j, i)]).abs() <= 1e-5 * scale,
                        "kind {kind} n {n} H[{j},{i}]: {fdh} vs {}",
                        h[(j, i)]
                    );
                }
            }
        }
    }
}

#[test]
fn minima_agree_with_nelder_mead() {
    // From unit weights on designer-like polygons (a wild zigzag may have no positive local minimum at all:
    // see `no_success_is_claimed_that_was_not_reached`).
    let mut rng = Rng::new(14);
    for kind in 0..4 {
        // At the ends only ω1, ω2, ω3 and their mirrors enter, and ω1 = ω_{n-1} = 1/n with the middle
        // weights → 0 makes X'' and X''' vanish at both ends (see the module docs): for n ≥ 6 the start is
        // usually in that valley's basin, so the ends criterion is checked up to degree 5.
        // At two interior parameters the outer weights have little leverage and one of them may run to the
        // boundary ω → 0 (an infimum with positive value, reported as drift); degrees 3-4 have minima here.
        let degrees: &[usize] = match kind {
            0 => &[3, 4, 5],
            1 => &[3, 4],
            _ => &[3, 4, 5, 6],
        };
        for &n in degrees {
            let seg = rng.arch(n);
            let c = build(kind, &seg, &[]);
            let s = minimise(&c, &SolveOptions::default()).unwrap();
            if !(s.converged() && s.local_minimum()) {
                panic!("kind {kind} n {n}: {s:?}");
            }
            // Derivative-free search from the Newton result's neighbourhood start (the same basin), in
            // log-weights so that weights stay positive, on the independent evaluation.
            let f = |y: &[f64]| {
                let x: Vec<f64> = y.iter().map(|v| v.exp()).collect();
                let w = c.weights(&x);
                if w.iter().any(|v| *v <= 0.0) {
                    return f64::INFINITY;
                }
                reference(kind, &RationalBezier::with_interval(seg.points().to_vec(), w, seg.interval()).unwrap())
            };
            let y0: Vec<f64> = s.weights.iter().map(|v| v.ln() + 0.05).collect();
            let (y, fmin) = nelder_mead(&f, &y0, 0.1, 3000);
            // The criterion's own value (for integrals: its fixed quadrature) is the independent value at the
            // Newton point to 1e-10, and no point the search found is lower.
            let at_newton = f(&s.weights.iter().map(|v| v.ln()).collect::<Vec<_>>());
            assert!(c.quadrature_error(&s.weights) <= 1e-10, "kind {kind} n {n}");
            assert!((s.after - at_newton).abs() <= 1e-10 * at_newton, "kind {kind} n {n}: {} vs {at_newton}", s.after);
            assert!(at_newton <= fmin * (1.0 + 1e-10), "kind {kind} n {n}: Newton {at_newton} vs NM {fmin}");
            assert!((at_newton - fmin).abs() <= 1e-7 * fmin, "kind {kind} n {n}: Newton {at_newton} vs NM {fmin}");
            for (a, b) in s.weights.iter().zip(&y) {
                assert!((a.ln() - b).abs() < 1e-3, "kind {kind} n {n}: {:?} vs {y:?}", s.weights);
            }
            // Perturbations increase the value.
            for i in 0..c.dim() {
                for d in [-1e-3, 1e-3] {
                    let mut x = s.weights.clone();
                    x[i] *= 1.0 + d;
                    assert!(c.value(&x) > s.after, "kind {kind} n {n} i {i}");
                }
            }
        }
    }
}

#[test]
fn fixed_weights_stay() {
    let mut rng = Rng::new(15);
    let seg = rng.wiggly(6);
    let c = build(0, &seg, &[2, 4]);
    assert_eq!(c.free_indices(), &[1, 3, 5]);
    let s = minimise(&c, &SolveOptions::default()).unwrap();
    let w = c.weights(&s.weights);
    let w0 = c.weights(&c.start());
    assert_eq!((w[2], w[4]), (w0[2], w0[4]));
    assert!(s.converged());
    // The start the solver takes on the stack is the criterion's start.
    let mut on_stack = [0.0; 3];
    c.start_into(&mut on_stack);
    assert_eq!(on_stack.to_vec(), c.start());
    assert_eq!(c.start(), [1, 3, 5].map(|i| seg.standard_weights().unwrap().0[i]));
}

#[test]
fn two_point_elimination_choice() {
    let mut rng = Rng::new(16);
    let seg = rng.wiggly(4);
    // Abscissae 0, .25, .5, .75, 1: a = 0.2 → 1 (0.25), b = 0.8 → 3 (0.75).
    let c = SegmentCriterion::stiffness_at_params(
        &seg,
        AB,
        EndFactors::EQUAL,
        TwoParameters::new(0.2, 0.8),
        &[],
        &ElementPath::element("s"),
    )
    .unwrap();
    assert_eq!(c.eliminated(), Some([1, 3]));
    // With 1 fixed the next closest to a is taken.
    let c = SegmentCriterion::stiffness_at_params(
        &seg,
        AB,
        EndFactors::EQUAL,
        TwoParameters::new(0.2, 0.8),
        &[1],
        &ElementPath::element("s"),
    )
    .unwrap();
    assert_eq!(c.eliminated(), Some([0, 3]));
}

#[test]
fn bad_settings_are_errors() {
    let mut rng = Rng::new(17);
    let seg = rng.wiggly(3);
    let line = RationalBezier::polynomial(vec![ratbez_core::DVec3::ZERO, ratbez_core::DVec3::X]).unwrap();
    let e = SegmentCriterion::stiffness_at_ends(
        &line,
        AB,
        EndFactors::EQUAL,
        &[],
        &ElementPath::element("c").entry("segments", 0),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("c.segments[0]") && e.contains("degree"), "{e}");
    let e = SegmentCriterion::stiffness_at_ends(&seg, AB, EndFactors::EQUAL, &[1, 2], &ElementPath::element("s"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no free weights"), "{e}");
    let e = SegmentCriterion::stiffness_at_ends(
        &seg,
        Stiffness { alpha: 0.0, beta: 0.0 },
        EndFactors::EQUAL,
        &[],
        &ElementPath::element("s"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("α + β > 0"), "{e}");
    let e = SegmentCriterion::stiffness_at_ends(&seg, AB, EndFactors::EQUAL, &[9], &ElementPath::element("s"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("fixed weight 9"), "{e}");
    let e = SegmentCriterion::stiffness_at_params(
        &seg,
        AB,
        EndFactors::EQUAL,
        TwoParameters::new(0.7, 0.2),
        &[],
        &ElementPath::element("s"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("0 < a < b < 1"), "{e}");
    let collinear = RationalBezier::polynomial((0..4).map(|i| ratbez_core::DVec3::X * i as f64).collect()).unwrap();
    let e = SegmentCriterion::bending_integral(&collinear, &[], &ElementPath::element("s")).unwrap_err().to_string();
    assert!(e.contains("collinear"), "{e}");
}

#[test]
fn no_success_is_claimed_that_was_not_reached() {
    // Random starting weights: some starts lie in the basin of the degenerate minimum at zero weights
    // (Remark 3.5c). Whatever happens, a reported success must be a verified local minimum.
    let mut rng = Rng::new(18);
    let (mut ok, mut refused) = (0, 0);
    for _ in 0..40 {
        let n = 3 + (rng.next_f64() * 5.0) as usize;
        let seg = rng.wiggly(n);
        let c = build(0, &seg, &[]);
        let s = minimise(&c, &SolveOptions::default()).unwrap();
        assert!(c.weights(&s.weights).iter().all(|w| *w > 0.0));
        if s.converged() {
            ok += 1;
            let (f, g, _) = c.derivatives(&s.weights);
            let gy = g.iter().zip(&s.weights).map(|(g, x)| (g * x).abs()).fold(0.0, f64::max);
            assert!(gy <= 1e-10 * f.abs().max(1e-14 * s.before), "{s:?}");
            if s.local_minimum() {
                for i in 0..c.dim() {
                    let mut x = s.weights.clone();
                    x[i] *= 1.0 + 1e-4;
                    assert!(c.value(&x) >= s.after, "{} vs {} {s:?}", c.value(&x), s.after);
                }
            }
        } else {
            refused += 1;
            assert!(!s.termination.is_empty(), "{s:?}");
        }
    }
    assert!(ok > 0, "{ok} converged, {refused} refused");
}

#[test]
fn fast_derivatives_equal_the_generic_jet_evaluation() {
    let mut rng = Rng::new(19);
    for kind in 0..4 {
        for n in 2..=9 {
            let seg = rng.wiggly(n);
            let c = build(kind, &seg, if n > 4 { &[2] } else { &[] });
            let x: Vec<f64> = c.start().iter().map(|v| v * rng.range(0.8, 1.25)).collect();
            let (f, g, h) = c.derivatives(&x);
            let (f2, g2, h2) = c.derivatives_generic(&x);
            let s = f.abs().max(1.0);
            assert!((f - f2).abs() <= 1e-12 * s);
            assert!((g - g2).amax() <= 1e-10 * s, "kind {kind} n {n}");
            assert!((h - h2).amax() <= 1e-9 * s, "kind {kind} n {n}");
        }
    }
}

#[test]
fn high_degrees_work_or_say_why() {
    // Degree 20: the ends criterion carries 3 weights per end (fine); two interior parameters touch all 19
    // free weights at once, more than the jets carry: a typed error, not a panic.
    let mut rng = Rng::new(20);
    let seg = rng.arch(20);
    let c = SegmentCriterion::stiffness_at_ends(&seg, AB, EndFactors::EQUAL, &[], &ElementPath::element("s")).unwrap();
    assert_eq!(c.dim(), 19);
    let s = minimise(&c, &SolveOptions::default()).unwrap();
    assert!(s.iterations > 0);
    let e = SegmentCriterion::stiffness_at_params(
        &seg,
        AB,
        EndFactors::EQUAL,
        TwoParameters::new(0.3, 0.6),
        &[],
        &ElementPath::element("s"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("free weights; at most 16"), "{e}");
    let e = SegmentCriterion::stiffness_integral(&seg, AB, &[], &ElementPath::element("s")).unwrap_err().to_string();
    assert!(e.contains("at most 16"), "{e}");
}
