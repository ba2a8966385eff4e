//! The numbers of the thesis' worked examples, recomputed from their set-ups.

use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{At, CriterionName, FairingSpec, WeightBoundsSetting, DEFAULT_WEIGHT_BOUNDS};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::curve::SegmentCriterion;
use ratbez_opt::objective::Objective;
use ratbez_opt::{fair_segment_with, SolveOptions};
use ratbez_opt::{EndFactors, Stiffness};

fn degree4() -> RationalBezier {
    let p = [(0.0, 0.0, 0.0), (0.0, 1.0, 1.2), (0.0, 2.0, 0.8), (0.0, 3.0, 1.0), (0.0, 4.0, 0.0)];
    RationalBezier::polynomial(p.iter().map(|&(x, y, z)| DVec3::new(x, y, z)).collect()).unwrap()
}

fn cubic333() -> RationalBezier {
    let p = [(0.0, 0.0, 0.0), (0.0, 1.0, 1.0), (0.0, 2.0, 5.0), (0.0, 3.0, 0.0)];
    RationalBezier::polynomial(p.iter().map(|&(x, y, z)| DVec3::new(x, y, z)).collect()).unwrap()
}

fn stiffness() -> FairingSpec {
    FairingSpec::new(CriterionName::Stiffness)
}

#[test]
fn degree_four_example() {
    let r =
        fair_segment_with(&degree4(), &stiffness(), &SolveOptions::default(), &ElementPath::element("fig14")).unwrap();
    assert!((r.before - 695.808).abs() < 1e-9, "{}", r.before);
    assert!((r.after - 53.2738).abs() < 5e-5, "{}", r.after);
    let want = [1.0, 0.72756, 0.65027, 0.71681, 1.0];
    for (w, e) in r.weights.iter().zip(want) {
        assert!((w - e).abs() < 5e-5, "{:?}", r.weights);
    }
    assert!(r.converged() && r.local_minimum(), "{r:?}");
}

#[test]
fn degree_four_example_with_fixed_weights() {
    let spec = FairingSpec { fixed: Some(vec![1, 3]), ..stiffness() };
    let r = fair_segment_with(&degree4(), &spec, &SolveOptions::default(), &ElementPath::element("fig14")).unwrap();
    assert!((r.weights[2] - 1.08365).abs() < 5e-6, "{:?}", r.weights);
    assert_eq!((r.weights[1], r.weights[3]), (1.0, 1.0));
    assert!((r.after - 510.397).abs() < 5e-4, "{}", r.after);
    assert!(r.converged() && r.local_minimum());
}

#[test]
fn cubic_example_3_3_3() {
    let r =
        fair_segment_with(&cubic333(), &stiffness(), &SolveOptions::default(), &ElementPath::element("fig17")).unwrap();
    assert!((r.before - 2332.8).abs() < 1e-9, "{}", r.before);
    assert!((r.after - 415.898).abs() < 5e-4, "{}", r.after);
    assert!(r.converged() && r.local_minimum(), "{r:?}");
    eprintln!("cubic 3.3.3 weights: {:?}", r.weights);
}

#[test]
fn cubic_example_printed_polynomials() {
    // Seed 000 lines ~1590: d²X/dt²(0) = (0,−18,−18)ω1² + (0,6,6)ω1 + (0,12,30)ω2 with ω0 = ω3 = 1.
    let c = SegmentCriterion::stiffness_at_ends(
        &cubic333(),
        Stiffness { alpha: 0.8, beta: 0.2 },
        EndFactors::EQUAL,
        &[],
        &ElementPath::element("c"),
    )
    .unwrap();
    for (w1, w2) in [(1.0, 1.0), (0.6, 1.7), (2.0, 0.3)] {
        let seg = RationalBezier::new(cubic333().points().to_vec(), c.weights(&[w1, w2])).unwrap();
        let d = seg.eval_d3(0.0);
        let want2 = DVec3::new(0.0, -18.0, -18.0) * (w1 * w1)
            + DVec3::new(0.0, 6.0, 6.0) * w1
            + DVec3::new(0.0, 12.0, 30.0) * w2;
        assert!((d[2] - want2).length() < 1e-12);
        let want3 = DVec3::new(0.0, 162.0, 162.0) * w1.powi(3)
            + DVec3::new(0.0, -108.0, -108.0) * w1 * w1
            + DVec3::new(0.0, 18.0, 18.0) * w1
            + DVec3::new(0.0, -162.0, -324.0) * w1 * w2
            + DVec3::new(0.0, 18.0, 0.0)
            + DVec3::new(0.0, 72.0, 180.0) * w2;
        assert!((d[3] - want3).length() < 1e-10, "{} vs {want3}", d[3]);
    }
}

#[test]
fn two_parameter_example_runs() {
    let spec = FairingSpec { at: Some(At::Params(0.2, 0.8)), ..stiffness() };
    let r = fair_segment_with(&cubic333(), &spec, &SolveOptions::default(), &ElementPath::element("fig17")).unwrap();
    eprintln!("two-point: {r:?}");
    assert!(r.converged() && r.local_minimum(), "{r:?}");
    assert!(r.after < r.before);
}

#[test]
fn remark_3_5c_the_degenerate_valley_is_reported_not_claimed() {
    // A quintic bulge whose unit-weight start lies in the basin of ω1 = ω4 = 1/5, ω2, ω3 → 0, where the
    // second and third derivatives vanish at both ends (derivation in the criterion's docs).
    let p = [(-4.0, -1.0), (-4.0, -0.6), (-5.2, -0.8), (-5.2, 0.8), (-4.0, 0.6), (-4.0, 1.0)];
    let seg = RationalBezier::polynomial(p.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect()).unwrap();
    let unbounded = FairingSpec { weight_bounds: Some(WeightBoundsSetting::Unbounded), ..stiffness() };
    let what = ElementPath::element("bulge");
    let r = fair_segment_with(&seg, &unbounded, &SolveOptions::default(), &what).unwrap();
    assert!(!r.converged() && !r.local_minimum(), "{r:?}");
    assert_eq!(r.outcome, ratbez_opt::Outcome::DegenerateDrift);
    assert!(r.termination.contains("Remark 3.5c"), "{r:?}");
    // The document's weights are kept, and the report says so: `after` is their value.
    assert_eq!(r.weights, seg.weights());
    assert_eq!(r.after, r.before);
    // With the default bounds the same valley has a constrained minimum, on the lower bound.
    let r = fair_segment_with(&seg, &stiffness(), &SolveOptions::default(), &what).unwrap();
    assert_eq!(r.outcome, ratbez_opt::Outcome::BoundedMinimum, "{r:?}");
    assert!(r.after < r.before && r.active_bounds.iter().all(|b| b.multiplier >= 0.0), "{r:?}");
    assert!(r.active_bounds.iter().any(|b| b.index == 2 && b.bound == DEFAULT_WEIGHT_BOUNDS.0), "{r:?}");
}

#[test]
fn warm_started_refair_after_a_small_move() {
    // Fair, move b2 a little, re-fair from the previous weights with a small budget: the result is the cold
    // solve's result for the new polygon, reached in fewer iterations.
    let spec = stiffness();
    let first = fair_segment_with(&degree4(), &spec, &SolveOptions::default(), &ElementPath::element("s")).unwrap();
    let mut moved = degree4().points().to_vec();
    moved[2] += DVec3::new(0.0, 0.05, 0.03);
    let warm = ratbez_opt::refair_segment(
        moved.clone(),
        first.weights.clone(),
        [0.0, 1.0],
        &spec,
        6,
        &ElementPath::element("s"),
    )
    .unwrap();
    let cold = fair_segment_with(
        &RationalBezier::polynomial(moved).unwrap(),
        &spec,
        &SolveOptions::default(),
        &ElementPath::element("s"),
    )
    .unwrap();
    assert!(warm.converged() && warm.local_minimum(), "{warm:?}");
    assert!(warm.iterations < cold.iterations, "{} vs {}", warm.iterations, cold.iterations);
    for (a, b) in warm.weights.iter().zip(&cold.weights) {
        assert!((a - b).abs() < 1e-8);
    }
    // A budget of one iteration is honest about not being done.
    let mut far = degree4().points().to_vec();
    far[2] += DVec3::new(0.0, 0.5, 0.6);
    let short =
        ratbez_opt::refair_segment(far, first.weights, [0.0, 1.0], &spec, 1, &ElementPath::element("s")).unwrap();
    assert!(!short.converged() && short.iterations == 1, "{short:?}");
}

#[test]
fn a_kept_criterion_follows_moved_points() {
    // set_points + a warm solve equals building the criterion anew for the moved polygon.
    let spec = stiffness();
    let first = fair_segment_with(&degree4(), &spec, &SolveOptions::default(), &ElementPath::element("s")).unwrap();
    let seg = RationalBezier::new(degree4().points().to_vec(), first.weights.clone()).unwrap();
    let mut c = SegmentCriterion::stiffness_at_ends(
        &seg,
        Stiffness { alpha: 0.8, beta: 0.2 },
        EndFactors::EQUAL,
        &[],
        &ElementPath::element("s"),
    )
    .unwrap();
    let mut moved = degree4().points().to_vec();
    moved[1] += DVec3::new(0.0, 0.1, -0.05);
    c.set_points(&moved).unwrap();
    let fresh = SegmentCriterion::stiffness_at_ends(
        &RationalBezier::new(moved.clone(), first.weights.clone()).unwrap(),
        Stiffness { alpha: 0.8, beta: 0.2 },
        EndFactors::EQUAL,
        &[],
        &ElementPath::element("s"),
    )
    .unwrap();
    let x = c.start();
    assert!((c.value(&x) - fresh.value(&x)).abs() <= 1e-12 * fresh.value(&x));
    let (a, b) = (c.derivatives(&x), fresh.derivatives(&x));
    assert!((a.1 - b.1).amax() <= 1e-9 && (a.2 - b.2).amax() <= 1e-8);
    let s = ratbez_opt::minimise_from(&c, &x, &SolveOptions::default()).unwrap();
    assert!(s.converged() && s.local_minimum());
    assert!(c.set_points(&moved[..3]).is_err());
}
