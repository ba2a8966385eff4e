//! Bounded fairing against independent constrained minimisations: a brute-force grid for two free weights,
//! Nelder–Mead on an exact penalty for four, and the KKT conditions by finite differences on random
//! segments (`docs/derivations/bounds.md`).

mod common;

use common::{nelder_mead, Nets, Polygons, Rng};
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{CriterionName, FairingSpec, WeightBoundsSetting};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::objective::Objective;
use ratbez_opt::segment_criterion;
use ratbez_opt::{fair_segment_with, Outcome, Side, SolveOptions};

/// The quintic bulge of Remark 3.5c: from unit weights the stiffness at the ends falls towards ω2, ω3 → 0.
fn bulge() -> RationalBezier {
    let p = [(-4.0, -1.0), (-4.0, -0.6), (-5.2, -0.8), (-5.2, 0.8), (-4.0, 0.6), (-4.0, 1.0)];
    RationalBezier::polynomial(p.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect()).unwrap()
}

fn bounded(lo: f64, hi: f64, fixed: Option<Vec<usize>>) -> FairingSpec {
    FairingSpec {
        weight_bounds: Some(WeightBoundsSetting::Range(lo, hi)),
        fixed,
        ..FairingSpec::new(CriterionName::Stiffness)
    }
}

/// The criterion's value at all-weights `w` (in its normal form), evaluated by the criterion of the segment
/// with those weights: independent of the solver.
fn value_at(seg: &RationalBezier, spec: &FairingSpec, w: &[f64]) -> f64 {
    let s = RationalBezier::new(seg.points().to_vec(), w.to_vec()).unwrap();
    let c = segment_criterion(&s, &FairingSpec { fixed: None, ..spec.clone() }, &ElementPath::element("s")).unwrap();
    c.value(&c.start())
}

/// Two free weights (ω2, ω3 of the bulge, ω1 = ω4 held at 1): the bounded solve's minimum is the minimum of a
/// fine grid over the box in log-weights, refined around the grid's best point.
#[test]
fn two_free_weights_agree_with_a_brute_force_grid() {
    // ω1 = ω4 held at 1 (an interior minimum) and at 1/5, the valley of Remark 3.5c (a minimum on the bound).
    for (held, lo, hi) in [(1.0, 0.1, 10.0), (0.2, 0.1, 10.0), (0.2, 0.3, 3.0), (0.2, 0.05, 20.0)] {
        let seg = RationalBezier::new(bulge().points().to_vec(), vec![1.0, held, 1.0, 1.0, held, 1.0]).unwrap();
        let spec = bounded(lo, hi, Some(vec![1, 4]));
        let r = fair_segment_with(&seg, &spec, &SolveOptions::default(), &ElementPath::element("bulge")).unwrap();
        assert!(r.is_verified_minimum(), "[{lo}, {hi}]: {r:?}");
        let f = |a: f64, b: f64| value_at(&seg, &spec, &[1.0, held, a, b, held, 1.0]);
        let (mut best, mut at) = (f64::INFINITY, (0.0, 0.0));
        let k = 240;
        let (l0, l1) = (lo.ln(), hi.ln());
        for i in 0..=k {
            for j in 0..=k {
                let (a, b) =
                    ((l0 + (l1 - l0) * i as f64 / k as f64).exp(), (l0 + (l1 - l0) * j as f64 / k as f64).exp());
                let v = f(a, b);
                if v < best {
                    (best, at) = (v, (a, b));
                }
            }
        }
        // Refine: a finer grid of ± two cells around the best point, clamped to the box.
        let cell = (l1 - l0) / k as f64;
        let (ya, yb) = (at.0.ln(), at.1.ln());
        for i in -200..=200 {
            for j in -200..=200 {
                let a = (ya + cell * i as f64 / 100.0).clamp(l0, l1).exp();
                let b = (yb + cell * j as f64 / 100.0).clamp(l0, l1).exp();
                let v = f(a, b);
                if v < best {
                    (best, at) = (v, (a, b));
                }
            }
        }
        assert!(r.after <= best * (1.0 + 1e-9), "[{lo}, {hi}]: solver {} above the grid's {best}", r.after);
        assert!(r.after >= best * (1.0 - 1e-6), "[{lo}, {hi}]: solver {} far below the grid's {best}", r.after);
        let (wa, wb) = (r.weights[2], r.weights[3]);
        assert!((wa.ln() - at.0.ln()).abs() < 2.0 * cell / 100.0 + 1e-6, "[{lo}, {hi}]: ω2 {wa} vs grid {}", at.0);
        assert!((wb.ln() - at.1.ln()).abs() < 2.0 * cell / 100.0 + 1e-6, "[{lo}, {hi}]: ω3 {wb} vs grid {}", at.1);
        if held == 0.2 {
            // In the valley the infimum is at ω → 0, so the bounded minimum has a weight on the lower bound.
            assert_eq!(r.outcome, Outcome::BoundedMinimum, "[{lo}, {hi}]: {r:?}");
            assert!(r.active_bounds.iter().any(|b| b.side == Side::Lower && b.bound == lo), "{r:?}");
        } else {
            assert_eq!(r.outcome, Outcome::VerifiedMinimum, "{r:?}");
        }
    }
}

/// Four free weights: Nelder–Mead on F(clamp(y)) + ρ‖y − clamp(y)‖² in log-weights (an exact penalty: its
/// minimum is the constrained one). Started at the bounded solve's result it finds no lower point nearby (a
/// local minimum of the constrained problem); started from the document's weights it reaches the same
/// minimum in most cases (a local method may find another one), and where it does the weights agree.
#[test]
fn four_free_weights_agree_with_a_penalised_nelder_mead() {
    let mut rng = Rng::new(31);
    let mut cases = vec![bulge()];
    cases.extend((0..5).map(|_| rng.arch(5)));
    cases.extend((0..5).map(|_| rng.wiggly(5)));
    let (lo, hi) = (0.2, 5.0);
    let spec = bounded(lo, hi, None);
    let (mut bounded_seen, mut verified, mut same) = (0, 0, 0);
    for (k, seg) in cases.iter().enumerate() {
        let r = fair_segment_with(seg, &spec, &SolveOptions::default(), &ElementPath::element("s")).unwrap();
        if !r.is_verified_minimum() {
            continue;
        }
        verified += 1;
        bounded_seen += usize::from(r.outcome == Outcome::BoundedMinimum);
        let std = seg.standard_weights().unwrap().0;
        let (l0, l1) = (lo.ln(), hi.ln());
        let f = |y: &[f64]| {
            let mut w = std.clone();
            let mut penalty = 0.0;
            for (i, yi) in y.iter().enumerate() {
                let c = yi.clamp(l0, l1);
                penalty += (yi - c) * (yi - c);
                w[i + 1] = c.exp();
            }
            value_at(seg, &spec, &w) * (1.0 + 1e3 * penalty)
        };
        let at_result: Vec<f64> = r.weights[1..5].iter().map(|w| w.ln()).collect();
        let (_, near) = nelder_mead(&f, &at_result, 0.02, 3000);
        assert!(near >= r.after * (1.0 - 1e-8), "case {k}: Nelder–Mead found {near} below the solver's {}", r.after);
        let start: Vec<f64> = std[1..5].iter().map(|w| w.clamp(lo, hi).ln()).collect();
        let (mut y, mut best) = nelder_mead(&f, &start, 0.3, 3000);
        for _ in 0..3 {
            (y, best) = nelder_mead(&f, &y, 0.05, 3000);
        }
        if (r.after - best).abs() <= 1e-7 * best {
            same += 1;
            for (i, yi) in y.iter().enumerate() {
                let (yi, wi) = (yi.clamp(l0, l1), r.weights[i + 1]);
                assert!((wi.ln() - yi).abs() < 1e-3, "case {k}: ω{} {wi} vs {}", i + 1, yi.exp());
            }
        }
    }
    assert!(bounded_seen >= 1, "no case had a bound active");
    assert!(2 * same >= verified, "Nelder–Mead from the start met the solver in {same} of {verified} cases");
}

/// On random real-looking segments (noisy arches and wiggly polygons, degrees 3 to 6) every bounded result
/// reported verified satisfies the KKT conditions by central and one-sided differences of the criterion: no
/// free weight can move and no weight on a bound can move inward to decrease F, and the reported multiplier is
/// the derivative there.
#[test]
fn verified_bounded_results_satisfy_kkt_by_finite_differences() {
    let mut rng = Rng::new(7);
    let (mut verified, mut with_bounds) = (0, 0);
    for case in 0..60 {
        let n = 3 + case % 4;
        let seg = if case % 2 == 0 { rng.arch(n) } else { rng.wiggly(n) };
        let (lo, hi) = [(0.1, 10.0), (0.5, 2.0), (0.3, 3.0)][case % 3];
        let spec = bounded(lo, hi, None);
        let r = fair_segment_with(&seg, &spec, &SolveOptions::default(), &ElementPath::element("s")).unwrap();
        if !r.is_verified_minimum() {
            continue;
        }
        verified += 1;
        with_bounds += usize::from(!r.active_bounds.is_empty());
        let f = |w: &[f64]| value_at(&seg, &spec, w);
        let f0 = f(&r.weights);
        let scale = f0.abs().max(1e-300);
        for i in 1..n {
            let w = r.weights[i];
            let h = 1e-5 * w;
            let at = |d: f64| {
                let mut v = r.weights.clone();
                v[i] = w + d;
                f(&v)
            };
            let held = r.active_bounds.iter().find(|b| b.index == i);
            match held {
                None => {
                    let d = (at(h) - at(-h)) / (2.0 * h);
                    assert!((d * w).abs() <= 1e-5 * scale, "case {case}: ω{i} = {w} free, ω ∂F/∂ω = {}", d * w);
                }
                Some(b) => {
                    let inward = if b.side == Side::Lower { h } else { -h };
                    assert!(at(inward) >= f0 - 1e-9 * scale, "case {case}: ω{i} on its bound can move inward");
                    // The one-sided difference of second order.
                    let d = (-3.0 * f0 + 4.0 * at(inward) - at(2.0 * inward)) / (2.0 * inward);
                    assert!(
                        (d - b.multiplier).abs() <= 1e-3 * d.abs().max(1e-6 * scale / w),
                        "case {case}: {d} vs {b:?}"
                    );
                }
            }
        }
    }
    assert!(verified >= 50, "only {verified} of 60 verified");
    assert!(with_bounds >= 5, "only {with_bounds} results with a bound active");
}

/// Where no bound is active the bounded solve is the unbounded one.
#[test]
fn inactive_bounds_change_nothing() {
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        let seg = rng.arch(5);
        let free = FairingSpec {
            weight_bounds: Some(WeightBoundsSetting::Unbounded),
            ..FairingSpec::new(CriterionName::Stiffness)
        };
        let a = fair_segment_with(&seg, &free, &SolveOptions::default(), &ElementPath::element("s")).unwrap();
        if !a.is_verified_minimum() || a.weights.iter().any(|w| !(0.1..=10.0).contains(w)) {
            continue;
        }
        let b =
            fair_segment_with(&seg, &bounded(0.01, 100.0, None), &SolveOptions::default(), &ElementPath::element("s"))
                .unwrap();
        assert_eq!(a.outcome, b.outcome);
        assert!(b.active_bounds.is_empty());
        for (x, y) in a.weights.iter().zip(&b.weights) {
            assert!((x - y).abs() <= 1e-12 * x, "{x} vs {y}");
        }
    }
}

/// The plate criterion at the corners of single patches (bumpy nets of degrees 2 to 4 with random weights)
/// within tight bounds: every verified result satisfies the KKT conditions by differences of the criterion's
/// value, as for segments.
#[test]
fn bounded_plate_results_satisfy_kkt_by_finite_differences() {
    use ratbez_opt::surface::PlateCriterion;
    let mut rng = Rng::new(11);
    let (mut verified, mut with_bounds) = (0, 0);
    for case in 0..24 {
        let (m, n) = [(2, 2), (3, 3), (3, 2), (4, 4)][case % 4];
        let net = rng.bumpy(m, n);
        let weights: Vec<f64> = (0..(m + 1) * (n + 1)).map(|_| rng.range(0.5, 2.0)).collect();
        let patch = net.with_weights(weights).unwrap();
        let c = PlateCriterion::corners(&patch, &[], &ElementPath::element("p")).unwrap();
        let b = ratbez_opt::WeightBounds::try_new(0.6, 1.6).unwrap();
        let r = ratbez_opt::minimise(&c, &SolveOptions { bounds: Some(b), ..Default::default() }).unwrap();
        if !r.is_verified_minimum() {
            continue;
        }
        verified += 1;
        with_bounds += usize::from(!r.active_bounds.is_empty());
        let indices = c.free_weight_indices();
        let f0 = c.value(&r.weights);
        let scale = f0.abs().max(1e-300);
        for (j, &w) in r.weights.iter().enumerate() {
            assert!((0.6..=1.6).contains(&w), "case {case}: ω {w} outside the box");
            let h = 1e-5 * w;
            let at = |d: f64| {
                let mut x = r.weights.clone();
                x[j] = w + d;
                c.value(&x)
            };
            match r.active_bounds.iter().find(|a| a.index == indices[j]) {
                None => {
                    let d = (at(h) - at(-h)) / (2.0 * h);
                    assert!((d * w).abs() <= 1e-5 * scale, "case {case}: free ω{j}: ω ∂F/∂ω = {}", d * w);
                }
                Some(a) => {
                    let inward = if a.side == Side::Lower { h } else { -h };
                    assert!(at(inward) >= f0 - 1e-9 * scale, "case {case}: ω{j} on its bound can move inward");
                }
            }
        }
    }
    assert!(verified >= 18, "only {verified} of 24 verified");
    assert!(with_bounds >= 4, "only {with_bounds} with a bound active");
}
