//! The speeds the fairing issue names: one quintic from unit weights, 1,000 quintics, the bending closed form
//! for 1,000 cubics, and one warm-started re-fair after a small point move.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::{Continuity, CriterionName, FairingSpec, WeightBoundsSetting};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::curve::{fair_bending, fair_curve_g2, make_g2, refair_curve_g2, SegmentCriterion};
use ratbez_opt::objective::Objective as _;
use ratbez_opt::{fair_curve_with, fair_segment_with, refair_segment, SolveOptions};
use ratbez_opt::{EndFactors, Stiffness};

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

/// Segment k of a slowly opening spiral of quintics: G1 joints (the handles lie along the spiral's tangent),
/// handle lengths varying from segment to segment so the curvature jumps, curvature of one sign: every
/// joint is reachable for G2.
fn spiral(k: usize) -> Vec<DVec3> {
    let at = |a: f64| {
        let r = 10.0 + 0.02 * a.to_degrees();
        DVec3::new(r * a.cos(), r * a.sin(), 0.0)
    };
    let tangent = |a: f64| (at(a + 1e-6) - at(a - 1e-6)).normalize();
    let (a0, a1) = (0.3 * k as f64, 0.3 * (k + 1) as f64);
    let chord = at(a0).distance(at(a1));
    let (h0, h1) = (0.3 + 0.01 * ((k * 7) % 5) as f64, 0.3 + 0.01 * ((k * 3 + 1) % 5) as f64);
    let mid = |f: f64| at(a0 + f * (a1 - a0)) * 1.002;
    vec![at(a0), at(a0) + tangent(a0) * h0 * chord, mid(0.4), mid(0.6), at(a1) - tangent(a1) * h1 * chord, at(a1)]
}

fn benches(c: &mut Criterion) {
    let spec = FairingSpec::new(CriterionName::Stiffness);
    let opts = SolveOptions::default();
    let quintic = RationalBezier::polynomial(arch(0)).unwrap();

    c.bench_function("stiffness_ends_quintic_from_unit_weights", |b| {
        b.iter(|| fair_segment_with(black_box(&quintic), &spec, &opts, &ElementPath::element("s")).unwrap())
    });
    // The same solve without bounds: the default bounds [0.1, 10] are inactive on this arch, so the two
    // differ only by the bounds' checks (the goal: at most 1.3× the unbounded solve).
    let unbounded = FairingSpec { weight_bounds: Some(WeightBoundsSetting::Unbounded), ..spec.clone() };
    c.bench_function("stiffness_ends_quintic_from_unit_weights_unbounded", |b| {
        b.iter(|| fair_segment_with(black_box(&quintic), &unbounded, &opts, &ElementPath::element("s")).unwrap())
    });
    let integral = FairingSpec::new(CriterionName::StiffnessIntegral);
    let integral_unbounded = FairingSpec { weight_bounds: Some(WeightBoundsSetting::Unbounded), ..integral.clone() };
    c.bench_function("stiffness_integral_quintic_from_unit_weights", |b| {
        b.iter(|| fair_segment_with(black_box(&quintic), &integral, &opts, &ElementPath::element("s")).unwrap())
    });
    c.bench_function("stiffness_integral_quintic_from_unit_weights_unbounded", |b| {
        b.iter(|| {
            fair_segment_with(black_box(&quintic), &integral_unbounded, &opts, &ElementPath::element("s")).unwrap()
        })
    });

    let crit = SegmentCriterion::stiffness_at_ends(
        &quintic,
        Stiffness { alpha: 0.8, beta: 0.2 },
        EndFactors::EQUAL,
        &[],
        &ElementPath::element("s"),
    )
    .unwrap();
    let x = crit.start();
    c.bench_function("stiffness_ends_quintic_value_gradient_hessian", |b| b.iter(|| crit.derivatives(black_box(&x))));

    let segs: Vec<RationalBezier> = (0..1000)
        .map(|k| RationalBezier::with_interval(arch(k), vec![1.0; 6], [k as f64, k as f64 + 1.0]).unwrap())
        .collect();
    let curve = CompositeCurve::new(segs, false).unwrap();
    c.bench_function("stiffness_ends_1000_quintics", |b| {
        b.iter(|| fair_curve_with(black_box(&curve), &spec, &opts, &ElementPath::element("c")).unwrap())
    });

    let cubics: Vec<RationalBezier> = (0..1000)
        .map(|k| RationalBezier::with_interval(cubic(k), vec![1.0; 4], [k as f64, k as f64 + 1.0]).unwrap())
        .collect();
    let chain = CompositeCurve::new(cubics, false).unwrap();
    c.bench_function("bending_closed_form_1000_cubics", |b| {
        b.iter(|| fair_bending(black_box(&chain), &ElementPath::element("c")).unwrap())
    });

    // Warm start: the faired weights of the quintic, then its b2 moved by 1 % of the arch's size.
    let faired = fair_segment_with(&quintic, &spec, &opts, &ElementPath::element("s")).unwrap();
    let mut moved = arch(0);
    moved[2] += DVec3::new(0.05, 0.08, 0.0);
    c.bench_function("stiffness_ends_quintic_warm_refair_after_small_move", |b| {
        b.iter(|| {
            refair_segment(
                black_box(moved.clone()),
                faired.weights.clone(),
                [0.0, 1.0],
                &spec,
                8,
                &ElementPath::element("s"),
            )
            .unwrap()
        })
    });
    // The editor's path: one criterion kept per segment, its points moved, re-solved from the last result.
    let seg = RationalBezier::new(arch(0), faired.weights.clone()).unwrap();
    let mut crit = SegmentCriterion::stiffness_at_ends(
        &seg,
        Stiffness { alpha: 0.8, beta: 0.2 },
        EndFactors::EQUAL,
        &[],
        &ElementPath::element("s"),
    )
    .unwrap();
    let x_prev = crit.start();
    let budget = SolveOptions { max_iters: 8, ..Default::default() };
    c.bench_function("stiffness_ends_quintic_warm_refair_cached_criterion", |b| {
        b.iter(|| {
            crit.set_points(black_box(&moved)).unwrap();
            ratbez_opt::minimise_from(&crit, &x_prev, &budget).unwrap()
        })
    });
}

fn g2_benches(c: &mut Criterion) {
    let spec = FairingSpec { continuity: Some(Continuity::G2), ..FairingSpec::new(CriterionName::Stiffness) };
    let opts = SolveOptions::default();
    let segs: Vec<RationalBezier> = (0..200)
        .map(|k| RationalBezier::with_interval(spiral(k), vec![1.0; 6], [k as f64, k as f64 + 1.0]).unwrap())
        .collect();
    let curve = CompositeCurve::new(segs, false).unwrap();
    let r = fair_curve_g2(&curve, &spec, &opts, &ElementPath::element("c")).unwrap();
    assert!(r.joints.iter().all(|j| j.reachable) && r.segments[0].local_minimum(), "{:?}", r.segments[0].termination);
    c.bench_function("g2_stiffness_ends_200_quintics_from_unit_weights", |b| {
        b.iter(|| fair_curve_g2(black_box(&curve), &spec, &opts, &ElementPath::element("c")).unwrap())
    });
    // The warm re-fair: the faired curve, point 2 of segment 100 moved a little (towards the polygon's
    // centroid and back, alternately), the window around it solved again.
    let weights: Vec<Vec<f64>> = r.segments.iter().map(|s| s.weights.clone()).collect();
    let faired: Vec<RationalBezier> = curve
        .segments()
        .iter()
        .zip(&weights)
        .map(|(s, w)| RationalBezier::with_interval(s.points().to_vec(), w.clone(), s.interval()).unwrap())
        .collect();
    let moved: Vec<CompositeCurve> = [0.01, -0.01]
        .iter()
        .map(|f| {
            let mut segs = faired.clone();
            let mut pts = segs[100].points().to_vec();
            let centroid = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
            pts[2] = pts[2] + (centroid - pts[2]) * *f;
            segs[100] = RationalBezier::with_interval(pts, weights[100].clone(), segs[100].interval()).unwrap();
            CompositeCurve::new(segs, false).unwrap()
        })
        .collect();
    let w = refair_curve_g2(&moved[0], &spec, &[100], &opts, &ElementPath::element("c")).unwrap();
    assert!(w.report.segments.iter().all(|s| s.is_verified_minimum()), "{}", w.report.segments[0].termination);
    let mut k = 0;
    c.bench_function("g2_warm_refair_200_quintics_after_one_point_moves", |b| {
        b.iter(|| {
            k += 1;
            refair_curve_g2(black_box(&moved[k % 2]), &spec, &[100], &opts, &ElementPath::element("c")).unwrap()
        })
    });
    c.bench_function("make_g2_200_quintics", |b| {
        b.iter(|| make_g2(black_box(&curve), &ElementPath::element("c")).unwrap())
    });
}

criterion_group!(fairing, benches, g2_benches);
criterion_main!(fairing);
