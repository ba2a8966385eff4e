//! Point + d1..d3 of a rational quintic in 3-D, per evaluation (issue goal ≤ 35 ns).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez_core::curve::{ParamCurve, RationalBezier};
use ratbez_core::DVec3;

fn quintic() -> RationalBezier {
    let pts = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 2.0, 0.5),
        DVec3::new(2.0, -1.0, 1.0),
        DVec3::new(3.0, 2.5, -0.5),
        DVec3::new(4.0, 0.5, 0.2),
        DVec3::new(5.0, 1.0, 0.0),
    ];
    RationalBezier::new(pts, vec![1.0, 0.8, 1.7, 0.6, 1.3, 1.0]).unwrap()
}

fn bench(c: &mut Criterion) {
    let q = quintic();
    c.bench_function("quintic_3d_point_d1_d2_d3", |b| {
        let mut t = 0.0f64;
        b.iter(|| {
            t += 0.618_033_988_749_895;
            t -= t.floor();
            black_box(q.eval_d3(black_box(t)))
        })
    });
    c.bench_function("quintic_3d_point_only", |b| b.iter(|| black_box(q.eval(black_box(0.37)))));
    c.bench_function("quintic_3d_frame", |b| b.iter(|| black_box(q.frame(black_box(0.37)))));
}

criterion_group!(benches, bench);
criterion_main!(benches);
