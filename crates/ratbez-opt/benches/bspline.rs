//! The speed the NURBS issue names for curves: fairing the weights of a 1,000-pole cubic B-spline
//! (`stiffness-integral`) from unit weights.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez_core::bspline::BSplineCurve;
use ratbez_core::document::{CriterionName, FairingSpec, WeightBoundsSetting};
use ratbez_core::{DVec3, ElementPath};
use ratbez_opt::bspline::{bspline_criterion, fair_bspline};
use ratbez_opt::SolveOptions;

/// A clamped uniform cubic through 1,000 poles on a wave with a slowly varying amplitude and pitch.
pub fn wave(n: usize) -> BSplineCurve {
    let points = (0..n)
        .map(|i| {
            let x = i as f64;
            DVec3::new(x, (0.7 * x).sin() * (1.0 + 0.5 * (0.05 * x).cos()), 0.2 * (0.3 * x).cos())
        })
        .collect();
    BSplineCurve::clamped_uniform(3, points, vec![1.0; n]).expect("a valid B-spline")
}

fn bench(c: &mut Criterion) {
    let curve = wave(1000);
    let what = ElementPath::element("B-spline");
    let bounded = FairingSpec::new(CriterionName::StiffnessIntegral);
    let unbounded = FairingSpec { weight_bounds: Some(WeightBoundsSetting::Unbounded), ..bounded.clone() };
    for (name, spec) in [("default bounds", &bounded), ("unbounded", &unbounded)] {
        let (_, r) = fair_bspline(&curve, spec, &SolveOptions::default(), &what).unwrap();
        assert!(r.is_verified_minimum(), "{:?}: {}", r.outcome, r.termination);
        eprintln!(
            "1,000-pole cubic, {name}: {} → {} in {} iterations ({:?})",
            r.before, r.after, r.iterations, r.outcome
        );
        c.bench_function(&format!("bspline/fair 1000-pole cubic stiffness-integral, {name}"), |b| {
            b.iter(|| fair_bspline(black_box(&curve), spec, &SolveOptions::default(), &what).unwrap())
        });
    }
    let crit = bspline_criterion(&curve, &bounded, &what).unwrap();
    let w = vec![1.0; curve.points().len()];
    c.bench_function("bspline/derivatives 1000-pole cubic stiffness-integral", |b| {
        b.iter(|| crit.derivatives(black_box(&w)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
