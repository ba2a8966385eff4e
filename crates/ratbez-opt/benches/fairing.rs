//! The speeds the fairing issue names: one quintic from unit weights, 1,000 quintics, the bending closed form
//! for 1,000 cubics, and one warm-started re-fair after a small point move.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::{CriterionName, FairingSpec};
use ratbez_core::DVec3;
use ratbez_opt::criterion::Criterion as _;
use ratbez_opt::curve::{fair_bending, SegmentCriterion};
use ratbez_opt::{fair_curve, fair_segment, refair_segment, SolveOptions};

/// A quintic arch (the top segment of the Fig. 15 set-up), mirrored for odd k, shifted by 8k.
fn arch(k: usize) -> Vec<DVec3> {
    let p = [(-4.0, 1.0), (-4.0, 3.0), (-1.5, 4.0), (1.5, 4.0), (4.0, 3.0), (4.0, 1.0)];
    let s = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
    p.iter().map(|&(x, y)| DVec3::new(x + 8.0 * k as f64, 1.0 + s * (y - 1.0), 0.0)).collect()
}

/// Segment k of a C1 cubic wave with horizontal tangents at the junctions (y alternates 0, 1).
fn cubic(k: usize) -> Vec<DVec3> {
    let (y0, y1) = if k.is_multiple_of(2) { (0.0, 1.0) } else { (1.0, 0.0) };
    let x = 3.0 * k as f64;
    vec![
        DVec3::new(x, y0, 0.0),
        DVec3::new(x + 1.0, y0, 0.0),
        DVec3::new(x + 2.0, y1, 0.0),
        DVec3::new(x + 3.0, y1, 0.0),
    ]
}

fn benches(c: &mut Criterion) {
    let spec = FairingSpec::new(CriterionName::Stiffness);
    let opts = SolveOptions::default();
    let quintic = RationalBezier::polynomial(arch(0)).unwrap();

    c.bench_function("stiffness_ends_quintic_from_unit_weights", |b| {
        b.iter(|| fair_segment(black_box(&quintic), &spec, &opts, "s").unwrap())
    });

    let crit = SegmentCriterion::stiffness_at_ends(&quintic, [0.8, 0.2], [0.5, 0.5], &[], "s").unwrap();
    let x = crit.start();
    c.bench_function("stiffness_ends_quintic_value_gradient_hessian", |b| b.iter(|| crit.derivatives(black_box(&x))));

    let segs: Vec<RationalBezier> = (0..1000)
        .map(|k| RationalBezier::with_interval(arch(k), vec![1.0; 6], [k as f64, k as f64 + 1.0]).unwrap())
        .collect();
    let curve = CompositeCurve::new(segs, false).unwrap();
    c.bench_function("stiffness_ends_1000_quintics", |b| {
        b.iter(|| fair_curve(black_box(&curve), &spec, &opts, "c").unwrap())
    });

    let cubics: Vec<RationalBezier> = (0..1000)
        .map(|k| RationalBezier::with_interval(cubic(k), vec![1.0; 4], [k as f64, k as f64 + 1.0]).unwrap())
        .collect();
    let chain = CompositeCurve::new(cubics, false).unwrap();
    c.bench_function("bending_closed_form_1000_cubics", |b| b.iter(|| fair_bending(black_box(&chain), "c").unwrap()));

    // Warm start: the faired weights of the quintic, then its b2 moved by 1 % of the arch's size.
    let faired = fair_segment(&quintic, &spec, &opts, "s").unwrap();
    let mut moved = arch(0);
    moved[2] += DVec3::new(0.05, 0.08, 0.0);
    c.bench_function("stiffness_ends_quintic_warm_refair_after_small_move", |b| {
        b.iter(|| refair_segment(black_box(moved.clone()), faired.weights.clone(), [0.0, 1.0], &spec, 8, "s").unwrap())
    });
    // The editor's path: one criterion kept per segment, its points moved, re-solved from the last result.
    let seg = RationalBezier::new(arch(0), faired.weights.clone()).unwrap();
    let mut crit = SegmentCriterion::stiffness_at_ends(&seg, [0.8, 0.2], [0.5, 0.5], &[], "s").unwrap();
    let x_prev = crit.start();
    let budget = SolveOptions { max_iters: 8, ..Default::default() };
    c.bench_function("stiffness_ends_quintic_warm_refair_cached_criterion", |b| {
        b.iter(|| {
            crit.set_points(black_box(&moved)).unwrap();
            ratbez_opt::minimise_from(&crit, &x_prev, &budget).unwrap()
        })
    });
}

criterion_group!(fairing, benches);
criterion_main!(fairing);
