//! The speeds the surfaces issue names: bicubic evaluation with second derivatives, `plate` on one bicubic
//! and on a 10 × 10 bicubic grid, `twist` for 100 patches.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez_core::patch::{PatchGrid, TensorPatch};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::surface::{twist_weights, PlateCriterion};
use ratbez_opt::{minimise, SolveOptions};

/// A smooth bicubic (skewed, curved) with rational weights.
fn bicubic(shift: f64) -> TensorPatch {
    let pts = (0..4)
        .map(|i| {
            (0..4)
                .map(|j| {
                    DVec3::new(
                        i as f64 + 0.3 * j as f64 + shift,
                        j as f64 + 0.1 * (i * i) as f64,
                        0.25 * ((i * (3 - i) * j) as f64),
                    )
                })
                .collect()
        })
        .collect();
    TensorPatch::new(pts, vec![vec![1.0; 4]; 4]).unwrap()
}

/// A 10 × 10 grid of bicubics cut from one smooth bicubic surface of the height field z(x, y).
fn grid10() -> PatchGrid {
    let z = |x: f64, y: f64| 0.8 * (0.5 * x).sin() * (0.4 * y).cos();
    let mut patches = Vec::new();
    for r in 0..10 {
        for c in 0..10 {
            let pts = (0..4)
                .map(|i| {
                    (0..4)
                        .map(|j| {
                            let (x, y) = (c as f64 * 3.0 + i as f64, r as f64 * 3.0 + j as f64);
                            DVec3::new(x, y, z(x, y))
                        })
                        .collect()
                })
                .collect();
            patches.push(TensorPatch::new(pts, vec![vec![1.0; 4]; 4]).unwrap());
        }
    }
    PatchGrid::new(10, 10, patches, &ElementPath::element("grid")).unwrap()
}

fn benches(c: &mut Criterion) {
    let mut p = bicubic(0.0);
    let w: Vec<f64> = (0..16).map(|k| 0.7 + 0.05 * k as f64).collect();
    p = p.with_weights(w).unwrap();
    c.bench_function("bicubic_rational_partials_to_second_order", |b| {
        b.iter(|| black_box(p.partials_to(black_box(0.37), black_box(0.61), 2)))
    });
    c.bench_function("bicubic_rational_partials_to_third_order", |b| {
        b.iter(|| black_box(p.partials(black_box(0.37), black_box(0.61))))
    });

    let q = bicubic(0.0);
    let opts = SolveOptions::default();
    c.bench_function("plate_one_bicubic", |b| {
        b.iter(|| {
            let crit = PlateCriterion::corners(black_box(&q), &[], &ElementPath::element("p")).unwrap();
            minimise(&crit, &opts).unwrap()
        })
    });

    let grid = grid10();
    let at = [[0.5, 0.0], [1.0, 0.5], [0.5, 1.0], [0.0, 0.5]];
    // Bicubics have no weights with 2 ≤ i, j ≤ 1 free in a grid; the grid benchmark is the per-patch
    // corner criterion over all 100 patches (independent solves), the case a 10 × 10 plate fairing runs.
    c.bench_function("plate_10x10_bicubic_patches", |b| {
        b.iter(|| {
            for p in grid.patches() {
                let crit = PlateCriterion::corners(black_box(p), &[], &ElementPath::element("p")).unwrap();
                black_box(minimise(&crit, &opts).unwrap());
            }
        })
    });
    let _ = at;

    let patches: Vec<TensorPatch> = (0..100).map(|k| bicubic(4.0 * k as f64)).collect();
    c.bench_function("twist_100_bicubics", |b| {
        b.iter(|| {
            for p in &patches {
                black_box(twist_weights(black_box(p), &ElementPath::element("t")).unwrap());
            }
        })
    });
}

criterion_group!(surfaces, benches);
criterion_main!(surfaces);
