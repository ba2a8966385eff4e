//! Fairing a B-spline's own weights, against numbers from outside the code under test: the criterion's
//! gradient and banded Hessian against central differences of its value, its value against an adaptive
//! integration of the core's evaluation, the optimum against Nelder–Mead on that independent functional,
//! a single span against the segment criterion, and the faired curve's continuity at every knot.
#![allow(clippy::needless_range_loop)]

mod common;

use common::nelder_mead;
use ratbez_core::bspline::BSplineCurve;
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{At, CriterionName, FairingSpec, WeightBoundsSetting};
use ratbez_core::gauss::{integrate, integrate_adaptive};
use ratbez_core::{DVec3, ElementPath};
use ratbez_opt::bspline::{bspline_criterion, energy_bspline, fair_bspline, BSplineCriterion, Integrand, Nodes};
use ratbez_opt::{energy_segment_with, Outcome, SolveOptions};

fn what() -> ElementPath {
    ElementPath::element("B-spline")
}

/// A wavy space curve of degree p with `spans` non-uniform spans (a double knot in the middle where
/// asked), unit weights.
fn wavy(p: usize, spans: usize, double: bool) -> BSplineCurve {
    let mut knots = vec![0.0; p + 1];
    for i in 1..spans {
        let u = i as f64 + 0.3 * (i as f64 * 2.1).sin();
        knots.push(u);
        if double && i == spans / 2 && p >= 2 {
            knots.push(u);
        }
    }
    knots.extend(std::iter::repeat_n(spans as f64, p + 1));
    let n = knots.len() - p - 1;
    let points = (0..n)
        .map(|i| DVec3::new(i as f64 * 1.1, (i as f64 * 1.7).sin() * 1.5, 0.3 * (i as f64 * 0.9).cos()))
        .collect();
    BSplineCurve::polynomial(p, knots, points).unwrap()
}

/// ∫ α‖X''‖² + β‖X'''‖² du over the spans on the core's evaluation: adaptive Gauss–Legendre where
/// `adaptive`, else the 16-point rule on two panels a span (converged to rounding for these curves, and
/// cheap enough for Nelder–Mead).
fn integral_of(c: &BSplineCurve, alpha: f64, beta: f64, adaptive: bool) -> f64 {
    c.spans()
        .map(|(k, [a, b])| {
            let mut f = |u: f64| {
                let d = c.derivatives_in_span(k, u, 3);
                alpha * d[2].length_squared() + beta * d[3].length_squared()
            };
            if adaptive {
                return integrate_adaptive(f, a, b, 1e-13, 1e-300).0;
            }
            let h = (b - a) / 2.0;
            (0..2).map(|q| integrate(&mut f, a + q as f64 * h, a + (q + 1) as f64 * h, 16)).sum()
        })
        .sum()
}

fn stiffness_integral(c: &BSplineCurve, alpha: f64, beta: f64) -> f64 {
    integral_of(c, alpha, beta, true)
}

#[test]
fn gradient_and_banded_hessian_match_central_differences() {
    let c = wavy(3, 6, true);
    let criteria = [
        BSplineCriterion::new(&c, Integrand::Stiffness { alpha: 0.8, beta: 0.2 }, Nodes::Integral { points: 16 }),
        BSplineCriterion::new(&c, Integrand::Bending, Nodes::Integral { points: 16 }),
        BSplineCriterion::new(
            &c,
            Integrand::Stiffness { alpha: 1.0, beta: 0.5 },
            Nodes::Points { at: [0.0, 1.0], coef: [0.5, 0.5] },
        ),
    ];
    let w: Vec<f64> = (0..c.points().len()).map(|i| 1.0 + 0.3 * (i as f64 * 0.7).sin()).collect();
    for crit in &criteria {
        let (f, g, h) = crit.derivatives(&w);
        assert!((f - crit.value(&w)).abs() <= 1e-12 * f.abs());
        let e = 1e-5;
        for i in 0..w.len() {
            let (mut wp, mut wm) = (w.clone(), w.clone());
            wp[i] += e;
            wm[i] -= e;
            let fd = (crit.value(&wp) - crit.value(&wm)) / (2.0 * e);
            assert!((fd - g[i]).abs() < 1e-6 * (1.0 + g[i].abs()), "∂F/∂ω{i}: {fd} vs {}", g[i]);
            let (_, gp, _) = crit.derivatives(&wp);
            let (_, gm, _) = crit.derivatives(&wm);
            for j in 0..w.len() {
                let fd = (gp[j] - gm[j]) / (2.0 * e);
                let tol = 1e-5 * (1.0 + h.get(i, j).abs());
                assert!((fd - h.get(i, j)).abs() < tol, "∂²F/∂ω{i}∂ω{j}: {fd} vs {}", h.get(i, j));
                if i.abs_diff(j) > 3 {
                    assert_eq!(h.get(i, j), 0.0);
                }
            }
        }
    }
}

/// The written-out stiffness derivatives (and the chunked sums) give the jets' numbers, over several chunks.
#[test]
fn written_out_derivatives_are_the_jets() {
    for (p, spans) in [(3, 300), (2, 7), (5, 40)] {
        let c = wavy(p, spans, true);
        let w: Vec<f64> = (0..c.points().len()).map(|i| 1.0 + 0.4 * (i as f64 * 0.37).sin()).collect();
        for beta in [0.2, 0.0] {
            let crit =
                BSplineCriterion::new(&c, Integrand::Stiffness { alpha: 0.8, beta }, Nodes::Integral { points: 8 });
            let (f, g, h) = crit.derivatives(&w);
            let (fj, gj, hj) = crit.derivatives_by_jets(&w);
            assert!((f - fj).abs() <= 1e-12 * fj.abs(), "p={p}: {f} vs {fj}");
            let gs = gj.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..w.len() {
                assert!((g[i] - gj[i]).abs() <= 1e-11 * gs, "p={p} ∂F/∂ω{i}");
                for j in i.saturating_sub(p)..=i {
                    assert!(
                        (h.get(i, j) - hj.get(i, j)).abs() <= 1e-10 * (1.0 + hj.get(i, j).abs()),
                        "p={p} ({i}, {j})"
                    );
                }
            }
        }
    }
}

#[test]
fn the_integral_agrees_with_adaptive_integration_of_the_evaluated_curve() {
    let c = wavy(3, 7, true);
    let w: Vec<f64> = (0..c.points().len()).map(|i| 1.0 + 0.5 * (i as f64 * 1.3).cos()).collect();
    let c = c.with_weights(w).unwrap();
    let spec = FairingSpec::new(CriterionName::StiffnessIntegral);
    let ours = energy_bspline(&c, &spec, &what()).unwrap();
    let theirs = stiffness_integral(&c, 0.8, 0.2);
    assert!((ours - theirs).abs() < 1e-10 * theirs, "{ours} vs {theirs}");
}

/// On one clamped span the B-spline criterion and the segment criterion are two implementations of the
/// same integral (end weights 1, so the segment's standard form changes nothing).
#[test]
fn one_span_is_the_segment_criterion() {
    let pts: Vec<DVec3> = [(0.0, 0.0), (1.0, 2.0), (2.5, 2.2), (4.0, 0.5), (5.0, 1.0)]
        .iter()
        .map(|&(x, y)| DVec3::new(x, y, 0.1 * x))
        .collect();
    let w = vec![1.0, 1.4, 0.7, 1.2, 1.0];
    let seg = RationalBezier::new(pts.clone(), w.clone()).unwrap();
    let c = BSplineCurve::new(4, vec![0.0; 5].into_iter().chain(vec![1.0; 5]).collect(), pts, w.clone()).unwrap();
    for name in [CriterionName::StiffnessIntegral, CriterionName::BendingIntegral] {
        let spec = FairingSpec::new(name);
        let crit = bspline_criterion(&c, &spec, &what()).unwrap();
        let seg_value = energy_segment_with(&seg, &spec, &what()).unwrap();
        assert!((crit.value(&w) - seg_value).abs() < 1e-10 * seg_value, "{name:?}: {} vs {seg_value}", crit.value(&w));
        let (faired, r) = fair_bspline(&c, &spec, &SolveOptions::default(), &what()).unwrap();
        let s = ratbez_opt::fair_segment_with(&seg, &spec, &SolveOptions::default(), &what()).unwrap();
        assert_eq!(r.weights, s.weights, "a single span is faired as its segment");
        assert_eq!(faired.weights(), &s.weights[..]);
    }
}

/// The faired weights are a minimum of the independent functional: Nelder–Mead on the adaptive integral
/// of the evaluated curve, over the free log-weights, finds nothing lower, and started at the solver's
/// result it stays there.
#[test]
fn the_optimum_agrees_with_nelder_mead_on_the_evaluated_curve() {
    let c = wavy(3, 4, false);
    let spec = FairingSpec {
        weight_bounds: Some(WeightBoundsSetting::Unbounded),
        ..FairingSpec::new(CriterionName::StiffnessIntegral)
    };
    let (faired, r) = fair_bspline(&c, &spec, &SolveOptions::default(), &what()).unwrap();
    assert_eq!(r.outcome, Outcome::VerifiedMinimum, "{}", r.termination);
    let n = c.points().len();
    let f = |y: &[f64]| {
        let mut w = vec![1.0; n];
        for (k, v) in y.iter().enumerate() {
            w[k + 1] = v.exp();
        }
        integral_of(&c.with_weights(w).unwrap(), 0.8, 0.2, false)
    };
    let (_, best) = nelder_mead(&f, &vec![0.0; n - 2], 0.3, 1000);
    assert!(best >= r.after * (1.0 - 1e-7), "Nelder–Mead {best} below the solver's {}", r.after);
    assert!((best - r.after).abs() < 1e-5 * r.after, "Nelder–Mead {best} vs {}", r.after);
    let y: Vec<f64> = faired.weights()[1..n - 1].iter().map(|w| w.ln()).collect();
    let (_, near) = nelder_mead(&f, &y, 0.01, 300);
    assert!(near >= r.after * (1.0 - 1e-9), "{near} vs {}", r.after);
    assert!((f(&y) - r.after).abs() < 1e-9 * r.after, "the report's value is the functional's");
}

/// Fairing moves only weights: the knots, the points and the continuity C^(p−k) at every knot stay (one-
/// sided derivatives agree to 1e-9 relative up to order p − k).
#[test]
fn a_faired_b_spline_keeps_its_continuity_at_every_knot() {
    for (p, double) in [(3, false), (3, true), (4, true), (5, false)] {
        let c = wavy(p, 9, double);
        for name in [CriterionName::StiffnessIntegral, CriterionName::BendingIntegral, CriterionName::Stiffness] {
            let spec = FairingSpec::new(name);
            let (faired, r) = fair_bspline(&c, &spec, &SolveOptions::default(), &what()).unwrap();
            assert!(r.is_verified_minimum(), "p={p} {name:?}: {:?} {}", r.outcome, r.termination);
            assert!(r.after < r.before, "p={p} {name:?}: {} → {}", r.before, r.after);
            assert_eq!((faired.knots(), faired.points()), (c.knots(), c.points()));
            for k in faired.interior_continuity() {
                let left = faired.find_span(k.knot - 1e-9);
                let right = faired.find_span(k.knot);
                let (l, rr) = (
                    faired.derivatives_in_span(left, k.knot, k.order),
                    faired.derivatives_in_span(right, k.knot, k.order),
                );
                for d in 0..=k.order {
                    assert!((l[d] - rr[d]).length() <= 1e-9 * (1.0 + l[d].length()), "p={p} knot {} order {d}", k.knot);
                }
            }
        }
    }
}

/// With tight bounds the minimum rests on them: the bounded minimum's multipliers hold each weight.
#[test]
fn bounds_hold_and_are_reported() {
    let c = wavy(3, 6, false);
    let spec = FairingSpec {
        weight_bounds: Some(WeightBoundsSetting::Range(0.9, 1.1)),
        ..FairingSpec::new(CriterionName::StiffnessIntegral)
    };
    let (faired, r) = fair_bspline(&c, &spec, &SolveOptions::default(), &what()).unwrap();
    assert_eq!(r.outcome, Outcome::BoundedMinimum, "{}", r.termination);
    assert!(faired.weights().iter().all(|w| (0.9 - 1e-15..=1.1 + 1e-15).contains(w)));
    for b in &r.active_bounds {
        let held = if b.bound == 0.9 { b.multiplier >= 0.0 } else { b.multiplier <= 0.0 };
        assert!(held, "{b:?}");
    }
    let free = FairingSpec { weight_bounds: Some(WeightBoundsSetting::Unbounded), ..spec.clone() };
    let (_, unbounded) = fair_bspline(&c, &free, &SolveOptions::default(), &what()).unwrap();
    assert!(unbounded.after <= r.after);
}

/// A clamped uniform cubic of 22 poles: an arc of radius 300 with a wave, moved by `offset`.
fn arc_at(offset: DVec3) -> BSplineCurve {
    let points = (0..22)
        .map(|i| {
            let t = 1.2 * i as f64 / 21.0;
            DVec3::new(300.0 * t.cos(), 300.0 * t.sin() + 40.0 * (3.0 * t).sin(), 20.0 * t) + offset
        })
        .collect();
    BSplineCurve::clamped_uniform(3, points, vec![1.0; 22]).unwrap()
}

/// Where a part sits in its model does not change its fair weights. Far from the origin (a CAD model's
/// coordinates of 10⁵ to 10⁷ for curves 500 long) the criterion's rounding once grew with the coordinates,
/// and the iteration crept on it until its budget ran out (`stiffness` at 10⁵, `stiffness-integral` at 10⁷).
#[test]
fn a_curve_far_from_the_origin_fairs_as_at_the_origin() {
    let unbounded = Some(WeightBoundsSetting::Unbounded);
    for criterion in [CriterionName::Stiffness, CriterionName::StiffnessIntegral] {
        let spec = FairingSpec { weight_bounds: unbounded, ..FairingSpec::new(criterion) };
        let (_, home) = fair_bspline(&arc_at(DVec3::ZERO), &spec, &SolveOptions::default(), &what()).unwrap();
        assert_eq!(home.outcome, Outcome::VerifiedMinimum, "{}", home.termination);
        for offset in [DVec3::new(1e5, 1e5, 1e5), DVec3::new(-4e6, 2e7, 1.3e7)] {
            let (_, far) = fair_bspline(&arc_at(offset), &spec, &SolveOptions::default(), &what()).unwrap();
            assert_eq!(far.outcome, Outcome::VerifiedMinimum, "{criterion:?} at {offset}: {}", far.termination);
            for (a, b) in far.weights.iter().zip(&home.weights) {
                assert!((a - b).abs() <= 1e-7 * b, "{criterion:?} at {offset}: weight {a} against {b}");
            }
            assert!((far.after - home.after).abs() <= 1e-8 * home.after);
        }
    }
}

/// A straight line stored as a B-spline as CAD files hold one, 20 m from the model's origin: uniform knots,
/// the poles of a linear parametrisation written to micrometres (and the same poles unrounded). F is then
/// the small residue of large terms (10⁻³, or 10⁻¹⁴ unrounded, where the terms are 10⁵), its rounding a
/// billionth of it or more; the iteration ends when the decrease it predicts is below that rounding, at a
/// verified minimum, instead of chasing the rounding until its budget runs out.
#[test]
fn a_nearly_straight_b_spline_ends_at_its_rounding() {
    let (a, b) =
        (DVec3::new(-9160.479473, 19874.29569, 22090.22455), DVec3::new(-9156.47103, 19886.52453, 21823.58339));
    let line = BSplineCurve::clamped_uniform(3, vec![a; 22], vec![1.0; 22]).unwrap();
    let knots = line.knots().to_vec();
    // The Greville abscissae place the poles of a linearly parametrised line.
    let on_line: Vec<DVec3> = (0..22).map(|i| a.lerp(b, knots[i + 1..i + 4].iter().sum::<f64>() / 3.0)).collect();
    let round = |v: f64, digits: i32| (v * 10f64.powi(digits)).round() / 10f64.powi(digits);
    let written = on_line.iter().map(|p| DVec3::new(round(p.x, 6), round(p.y, 5), round(p.z, 5))).collect();
    for points in [written, on_line] {
        let c = line.with_points(points).unwrap();
        for criterion in [CriterionName::Stiffness, CriterionName::StiffnessIntegral] {
            let spec =
                FairingSpec { weight_bounds: Some(WeightBoundsSetting::Unbounded), ..FairingSpec::new(criterion) };
            let (_, r) = fair_bspline(&c, &spec, &SolveOptions::default(), &what()).unwrap();
            assert_eq!(r.outcome, Outcome::VerifiedMinimum, "{criterion:?}: {}", r.termination);
            assert!(r.after <= r.before && r.iterations < 20, "{criterion:?}: {r:?}");
        }
    }
}

/// A closed periodic curve as STEP and IGES write one: m distinct poles on a lopsided wobbly loop, the first p
/// repeated at the end, unclamped knots whose intervals repeat with period m (C^(p−1) at the seam).
fn periodic(p: usize, m: usize) -> BSplineCurve {
    let distinct: Vec<DVec3> = (0..m)
        .map(|j| {
            let t = std::f64::consts::TAU * j as f64 / m as f64;
            DVec3::new(
                t.cos() * (1.0 + 0.3 * (3.0 * t).sin()) + 0.4 * (t + 0.5).sin().powi(2),
                t.sin(),
                0.2 * (2.0 * t).cos(),
            )
        })
        .collect();
    let points: Vec<DVec3> = distinct.iter().chain(&distinct[..p]).copied().collect();
    // Knot intervals that repeat with period m, not uniform.
    let interval = |i: usize| 1.0 + 0.4 * (std::f64::consts::TAU * (i % m) as f64 / m as f64 + 1.0).sin();
    let knots = (0..m + 2 * p + 1).scan(0.0, |u, i| std::mem::replace(u, *u + interval(i)).into()).collect();
    BSplineCurve::polynomial(p, knots, points).unwrap()
}

/// A periodic curve's wrapped poles keep their weights tied to their distinct poles', so it stays closed
/// and C^(p−1) at its seam (its one-sided derivatives there, evaluated, agree); fairing each weight on its
/// own opened a closed loop by a third of its size.
#[test]
fn a_periodic_curve_stays_closed_and_smooth_at_its_seam() {
    for (p, m) in [(2, 6), (3, 8), (3, 20)] {
        let c = periodic(p, m);
        assert_eq!(c.periodic_poles(), Some(m));
        for criterion in [CriterionName::Stiffness, CriterionName::StiffnessIntegral, CriterionName::BendingIntegral] {
            let (faired, r) =
                fair_bspline(&c, &FairingSpec::new(criterion), &SolveOptions::default(), &what()).unwrap();
            assert!(r.is_verified_minimum(), "p = {p}, m = {m}, {criterion:?}: {}", r.termination);
            assert!(r.after < r.before, "p = {p}, m = {m}, {criterion:?}: {r:?}");
            let w = faired.weights();
            assert!((0..p).all(|i| w[i] == w[m + i]), "{criterion:?}: wrapped weights tied: {w:?}");
            assert!(w.iter().any(|&x| (x - 1.0).abs() > 1e-3), "{criterion:?}: the weights moved");
            let [lo, hi] = faired.domain();
            let (start, end) =
                (faired.derivatives_in_span(p, lo, p - 1), faired.derivatives_in_span(c.points().len() - 1, hi, p - 1));
            for d in 0..p {
                let scale = start[d].length().max(end[d].length()).max(1.0);
                assert!(
                    (start[d] - end[d]).length() <= 1e-9 * scale,
                    "{criterion:?}: X^({d}) at the seam {} vs {}",
                    start[d],
                    end[d]
                );
            }
        }
    }
}

/// The tied fairing's optimum is the functional's, by Nelder–Mead over the distinct poles' weights.
#[test]
fn a_periodic_optimum_agrees_with_nelder_mead() {
    let (p, m) = (2, 6);
    let c = periodic(p, m);
    let spec = FairingSpec {
        weight_bounds: Some(WeightBoundsSetting::Unbounded),
        ..FairingSpec::new(CriterionName::StiffnessIntegral)
    };
    let (_, r) = fair_bspline(&c, &spec, &SolveOptions::default(), &what()).unwrap();
    assert_eq!(r.outcome, Outcome::VerifiedMinimum, "{}", r.termination);
    let f = |y: &[f64]| {
        let distinct: Vec<f64> = std::iter::once(1.0).chain(y.iter().map(|v| v.exp())).collect();
        let w: Vec<f64> = (0..m + p).map(|i| distinct[i % m]).collect();
        integral_of(&c.with_weights(w).unwrap(), 0.8, 0.2, false)
    };
    let (_, best) = nelder_mead(&f, &vec![0.0; m - 1], 0.3, 2000);
    assert!(best >= r.after * (1.0 - 1e-7), "Nelder–Mead {best} below the solver's {}", r.after);
    assert!((best - r.after).abs() < 1e-5 * r.after, "Nelder–Mead {best} vs {}", r.after);
}

#[test]
fn settings_that_apply_and_settings_that_do_not() {
    let c = wavy(3, 5, false);
    let two = FairingSpec { at: Some(At::Params(0.25, 0.75)), ..FairingSpec::new(CriterionName::Stiffness) };
    assert!(fair_bspline(&c, &two, &SolveOptions::default(), &what()).unwrap().1.is_verified_minimum());
    let line = BSplineCurve::clamped_uniform(3, (0..6).map(|i| DVec3::X * i as f64).collect(), vec![1.0; 6]).unwrap();
    let (_, r) =
        fair_bspline(&line, &FairingSpec::new(CriterionName::BendingIntegral), &SolveOptions::default(), &what())
            .unwrap();
    assert_eq!(r.outcome, Outcome::NothingToFair);
    let (_, r) =
        fair_bspline(&line, &FairingSpec::new(CriterionName::Bending), &SolveOptions::default(), &what()).unwrap();
    assert_eq!(r.outcome, Outcome::NothingToFair, "collinear: κ = 0 at every span end");
}

mod surfaces {
    use super::*;
    use ratbez_core::bspline::BSplineSurface;
    use ratbez_core::document::SurfaceFairingSpec;
    use ratbez_core::patch::TensorPatch;
    use ratbez_opt::bspline::{fair_bspline_surface, BSplineSurfaceCriterion, Banded};
    use ratbez_opt::objective::Objective;
    use ratbez_opt::surface::PlateCriterion;

    /// A wavy clamped surface of degrees (p, q) on `su` × `sv` uniform spans, unit weights.
    pub fn wavy_surface(p: usize, q: usize, su: usize, sv: usize) -> BSplineSurface {
        let knots = |d: usize, s: usize| {
            let mut k = vec![0.0; d + 1];
            k.extend((1..s).map(|i| i as f64));
            k.extend(std::iter::repeat_n(s as f64, d + 1));
            k
        };
        let (nu, nv) = (su + p, sv + q);
        let points = (0..nu)
            .map(|i| {
                (0..nv)
                    .map(|j| {
                        let (x, y) = (i as f64, j as f64);
                        DVec3::new(x + 0.2 * (y * 1.3).sin(), y, 0.6 * (x * 1.1).sin() * (y * 0.7).cos())
                    })
                    .collect()
            })
            .collect();
        BSplineSurface::named([p, q], [knots(p, su), knots(q, sv)], points, vec![vec![1.0; nv]; nu], &what()).unwrap()
    }

    /// Σ over the corners of every span of ‖Suu‖² + 2‖Suv‖² + ‖Svv‖², from the core's evaluation.
    fn plate_at_knot_grid(s: &BSplineSurface) -> f64 {
        let mut f = 0.0;
        for (ku, [u0, u1]) in s.spans(0) {
            for (kv, [v0, v1]) in s.spans(1) {
                for (u, v) in [(u0, v0), (u1, v0), (u0, v1), (u1, v1)] {
                    let d = s.partials_in_span([ku, kv], u, v);
                    f += d[3].length_squared() + 2.0 * d[4].length_squared() + d[5].length_squared();
                }
            }
        }
        f
    }

    #[test]
    fn surface_plate_derivatives_match_central_differences_and_are_banded() {
        for (p, q, su, sv) in [(2, 3, 3, 2), (5, 3, 2, 1)] {
            check_surface_derivatives(&wavy_surface(p, q, su, sv));
        }
    }

    fn check_surface_derivatives(s: &BSplineSurface) {
        let [p, q] = s.degree();
        let c = BSplineSurfaceCriterion::new(s);
        let w: Vec<f64> = (0..s.weights().len()).map(|i| 1.0 + 0.3 * (i as f64 * 0.61).sin()).collect();
        let (f, g, h) = c.derivatives(&w);
        let at = s.with_weights(&w).unwrap();
        assert!((f - plate_at_knot_grid(&at)).abs() < 1e-10 * f, "the value is the evaluated surface's");
        let e = 1e-6;
        let nv = s.counts()[1];
        for i in 0..w.len() {
            let (mut wp, mut wm) = (w.clone(), w.clone());
            wp[i] += e;
            wm[i] -= e;
            let fd = (c.value(&wp) - c.value(&wm)) / (2.0 * e);
            assert!((fd - g[i]).abs() < 1e-6 * (1.0 + g[i].abs()), "∂F/∂ω{i}: {fd} vs {}", g[i]);
            let (gp, gm) = (c.derivatives(&wp).1, c.derivatives(&wm).1);
            for j in 0..w.len() {
                let fd = (gp[j] - gm[j]) / (2.0 * e);
                assert!((fd - h.get(i, j)).abs() < 1e-5 * (1.0 + h.get(i, j).abs()), "({i}, {j})");
                if i.abs_diff(j) > p * nv + q {
                    assert_eq!(h.get(i, j), 0.0);
                }
            }
        }
    }

    /// One clamped bicubic span is a patch: the knot-grid plate is the patches' corner plate (5.2),
    /// evaluated by the independent patch criterion.
    #[test]
    fn one_span_is_the_patch_corner_plate() {
        let s = wavy_surface(3, 3, 1, 1);
        let w: Vec<f64> =
            (0..16).map(|k| if [0, 3, 12, 15].contains(&k) { 1.0 } else { 1.0 + 0.2 * k as f64 / 16.0 }).collect();
        let s = s.with_weights(&w).unwrap();
        let (_, _, patches) = s.to_patches().unwrap();
        let patch: &TensorPatch = &patches[0];
        let plate = PlateCriterion::corners(patch, &[], &what()).unwrap();
        let theirs = plate.value(&plate.start());
        let ours = BSplineSurfaceCriterion::new(&s).value(&w);
        assert!((ours - theirs).abs() < 1e-10 * theirs, "{ours} vs {theirs}");
    }

    /// Fairing keeps the net, the knots and the continuity: the faired bicubic's second partials agree
    /// across its interior knots (C2), and Nelder–Mead on the independent functional finds nothing lower.
    #[test]
    fn a_faired_surface_keeps_its_knots_and_is_a_minimum() {
        let s = wavy_surface(2, 2, 2, 1);
        let (faired, r) = fair_bspline_surface(&s, None, &SolveOptions::default(), &what()).unwrap();
        assert!(
            r.is_verified_minimum() && r.after < r.before,
            "{:?} {}: {} → {}",
            r.outcome,
            r.termination,
            r.before,
            r.after
        );
        assert_eq!((faired.knots(), faired.points()), (s.knots(), s.points()));
        let f = |y: &[f64]| {
            let mut w = faired.weights().to_vec();
            let mut k = 0;
            for (i, wi) in w.iter_mut().enumerate() {
                if ![0, 2, 9, 11].contains(&i) {
                    *wi = y[k].exp();
                    k += 1;
                }
            }
            plate_at_knot_grid(&s.with_weights(&w).unwrap())
        };
        let y: Vec<f64> = (0..12).filter(|i| ![0, 2, 9, 11].contains(i)).map(|i| faired.weights()[i].ln()).collect();
        assert!((f(&y) - r.after).abs() < 1e-9 * r.after);
        let (_, near) = nelder_mead(&f, &y, 0.05, 1500);
        assert!(near >= r.after * (1.0 - 1e-8), "Nelder–Mead {near} below {}", r.after);
        let c2 = wavy_surface(3, 3, 3, 3);
        let spec = SurfaceFairingSpec::new(ratbez_core::document::SurfaceCriterionName::Plate);
        let (faired, r) = fair_bspline_surface(&c2, Some(&spec), &SolveOptions::default(), &what()).unwrap();
        assert!(r.is_verified_minimum(), "{:?} {}", r.outcome, r.termination);
        for (u, v) in [(1.0, 0.5), (2.0, 1.3), (0.4, 2.0)] {
            // The span on the left of (or holding) each parameter: [k − 1, k] is span 3 + k − 1.
            let left_of = |x: f64| 3 + x.ceil() as usize - 1;
            let left = faired.partials_in_span([left_of(u), left_of(v)], u, v);
            let right = faired.partials(u, v);
            for k in 0..6 {
                assert!((left[k] - right[k]).length() < 1e-9 * (1.0 + right[k].length()), "({u}, {v}) partial {k}");
            }
        }
    }
}

/// Σ over the spans of κ²‖X'‖ at both ends (each side of a knot from its own span), on the core's
/// one-sided evaluation: the `bending` functional, computed apart from the criterion's tables.
fn bending_at_span_ends(c: &BSplineCurve) -> f64 {
    c.spans()
        .map(|(k, [a, b])| {
            [a, b]
                .iter()
                .map(|&u| {
                    let d = c.derivatives_in_span(k, u, 2);
                    d[1].cross(d[2]).length_squared() / d[1].length().powi(5)
                })
                .sum::<f64>()
        })
        .sum()
}

/// `bending` on a B-spline: the segments' criterion at both ends of every span, solved numerically; its
/// optimum is the functional's (Nelder–Mead on the evaluated curve), and the knots' continuity stays.
#[test]
fn bending_at_the_span_ends_is_faired_numerically() {
    let c = wavy(3, 4, false);
    let spec = FairingSpec::new(CriterionName::Bending);
    let (faired, r) = fair_bspline(&c, &spec, &SolveOptions::default(), &what()).unwrap();
    assert!(r.is_verified_minimum(), "{}", r.termination);
    assert!(r.after < r.before);
    assert!(
        (r.before - bending_at_span_ends(&c)).abs() <= 1e-10 * r.before,
        "{} vs {}",
        r.before,
        bending_at_span_ends(&c)
    );
    assert!((r.after - bending_at_span_ends(&faired)).abs() <= 1e-10 * r.after);
    let n = c.points().len();
    let f = |y: &[f64]| {
        let mut w = vec![1.0; n];
        for (k, v) in y.iter().enumerate() {
            w[k + 1] = v.clamp(0.1f64.ln(), 10f64.ln()).exp();
        }
        bending_at_span_ends(&c.with_weights(w).unwrap())
    };
    let y: Vec<f64> = faired.weights()[1..n - 1].iter().map(|w| w.ln()).collect();
    let (_, near) = nelder_mead(&f, &y, 0.05, 2000);
    assert!(near >= r.after * (1.0 - 1e-7), "Nelder–Mead {near} below the solver's {}", r.after);
    // C2 at every simple knot of the cubic, whatever the weights.
    for (k, [_, b]) in faired.spans().take(3) {
        let (left, right) = (faired.derivatives_in_span(k, b, 2), faired.derivatives_in_span(k + 1, b, 2));
        for d in 0..=2 {
            assert!((left[d] - right[d]).length() <= 1e-9 * left[d].length().max(1.0), "X^({d}) at knot {b}");
        }
    }
}

/// A B-spline the criterion cannot take (degree 18 under `bending-integral`, beyond the jets) is left as it
/// is with the reason, in a document whose other curve is faired; `bending` likewise.
#[test]
fn a_curve_the_criterion_cannot_take_is_left_and_the_rest_faired() {
    use ratbez_core::document::Document;
    use ratbez_opt::document::DocumentFairing;
    let high = BSplineCurve::clamped_uniform(
        18,
        (0..22).map(|i| DVec3::new(i as f64, (i as f64).sin(), 0.0)).collect(),
        vec![1.0; 22],
    )
    .unwrap();
    let (_, r) =
        fair_bspline(&high, &FairingSpec::new(CriterionName::BendingIntegral), &SolveOptions::default(), &what())
            .unwrap();
    assert_eq!(r.outcome, Outcome::NothingToFair, "{}", r.termination);
    assert!(r.termination.contains("more free weights than the solver takes"), "{}", r.termination);
    let doc = |criterion: &str| {
        let b = ratbez_core::document::BSplineDoc::from_curve(&high, true);
        format!(
            r#"{{"ratbez": 1, "curves": [{{"name": "high", "bspline": {}, "fairing": {{"criterion": "{criterion}"}}}},
               {{"name": "wave", "bspline": {}, "fairing": {{"criterion": "stiffness-integral"}}}}]}}"#,
            serde_json::to_string(&b).unwrap(),
            serde_json::to_string(&ratbez_core::document::BSplineDoc::from_curve(&wavy(3, 5, false), false)).unwrap()
        )
    };
    let d = Document::from_json(&doc("bending-integral")).unwrap();
    let (_, report) = d.fair(&SolveOptions::default()).unwrap();
    assert_eq!(report.curves[0].bspline.as_ref().unwrap().outcome, Outcome::NothingToFair);
    assert!(report.curves[1].bspline.as_ref().unwrap().is_verified_minimum());
    let energy = d.energy().unwrap();
    assert!(energy.curves[0].values[0].is_err() && energy.curves[1].values[0].is_ok());
    // `bending` is left alone alike (beyond the jets), and the rest faired.
    let d = Document::from_json(&doc("bending")).unwrap();
    let (_, report) = d.fair(&SolveOptions::default()).unwrap();
    assert_eq!(report.curves[0].bspline.as_ref().unwrap().outcome, Outcome::NothingToFair);
}
