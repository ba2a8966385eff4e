//! The speed the NURBS issue names for curves: fairing the weights of a 1,000-pole cubic B-spline
//! (`stiffness-integral`) from unit weights.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez_core::bspline::BSplineCurve;
use ratbez_core::document::{CriterionName, FairingSpec};
use ratbez_core::{DVec3, ElementPath};
use ratbez_opt::bspline::fair_bspline;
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
    let spec = FairingSpec::new(CriterionName::StiffnessIntegral);
    let what = ElementPath::element("B-spline");
    let (_, r) = fair_bspline(&curve, &spec, &SolveOptions::default(), &what).unwrap();
    assert!(r.is_verified_minimum(), "{:?}: {}", r.outcome, r.termination);
    eprintln!("1,000-pole cubic: {} → {} in {} iterations ({:?})", r.before, r.after, r.iterations, r.outcome);
    c.bench_function("bspline/fair 1000-pole cubic stiffness-integral", |b| {
        b.iter(|| fair_bspline(black_box(&curve), &spec, &SolveOptions::default(), &what).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
