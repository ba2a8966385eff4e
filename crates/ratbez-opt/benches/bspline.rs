//! The speeds the NURBS issue names: fairing the weights of a 1,000-pole cubic B-spline
//! (`stiffness-integral`) and of a 50 × 50-pole bicubic B-spline surface (`plate` at the knot grid) from
//! unit weights.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez_core::bspline::{BSplineCurve, BSplineSurface};
use ratbez_core::document::{CriterionName, FairingSpec, WeightBoundsSetting};
use ratbez_core::{DVec3, ElementPath};
use ratbez_opt::bspline::{bspline_criterion, fair_bspline, fair_bspline_surface};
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

/// A clamped uniform bicubic of n × n poles on a gently waved sheet.
pub fn hull(n: usize) -> BSplineSurface {
    let knots = {
        let mut k = vec![0.0; 4];
        k.extend((1..n - 3).map(|i| i as f64));
        k.extend(std::iter::repeat_n((n - 3) as f64, 4));
        k
    };
    let points = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let (x, y) = (i as f64, j as f64);
                    DVec3::new(x, y, 0.8 * (0.4 * x).sin() * (0.3 * y).cos())
                })
                .collect()
        })
        .collect();
    BSplineSurface::named([3, 3], [knots.clone(), knots], points, vec![vec![1.0; n]; n], &ElementPath::element("hull"))
        .expect("a valid surface")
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
    let surface = hull(50);
    let (_, r) = fair_bspline_surface(&surface, None, &SolveOptions::default(), &what).unwrap();
    eprintln!("50 × 50 bicubic: {} → {} in {} iterations ({:?})", r.before, r.after, r.iterations, r.outcome);
    // Seconds a solve: ten samples.
    let mut group = c.benchmark_group("bspline surface");
    group.sample_size(10);
    group.bench_function("fair 50x50 bicubic surface plate at the knot grid", |b| {
        b.iter(|| fair_bspline_surface(black_box(&surface), None, &SolveOptions::default(), &what).unwrap())
    });
    group.finish();
    let crit = bspline_criterion(&curve, &bounded, &what).unwrap();
    let w = vec![1.0; curve.points().len()];
    c.bench_function("bspline/derivatives 1000-pole cubic stiffness-integral", |b| {
        b.iter(|| crit.derivatives(black_box(&w)))
    });
    c.bench_function("bspline/value 1000-pole cubic stiffness-integral", |b| b.iter(|| crit.value(black_box(&w))));
    c.bench_function("bspline/criterion 1000-pole cubic stiffness-integral (sized at unit weights)", |b| {
        b.iter(|| bspline_criterion(black_box(&curve), &bounded, &what).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
