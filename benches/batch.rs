//! The batch job's parts on generated documents (issue: scale and speed): parsing the JSON, fairing every
//! segment (stiffness at the ends, on rayon's pool), writing the report and the faired document — at
//! 10⁴ and 10⁵ quintic segments, and 10⁴ bicubic patches (plate, twist). The fixtures are generated here,
//! not stored.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez::fair::{fair_curve_with, SolveOptions};

#[path = "../tests/common/fixtures.rs"]
mod fixtures;
use fixtures::{bicubic_patches, quintic_arches as arches};
use ratbez::geom::document::{curve_path, surface_path, CriterionName, Document, FairingSpec};

fn batch(c: &mut Criterion) {
    let spec = FairingSpec::new(CriterionName::Stiffness);
    let opts = SolveOptions::default();
    for n in [10_000usize, 100_000] {
        let json = arches(n);
        c.bench_function(&format!("batch {n} quintics: parse"), |b| b.iter(|| Document::from_json(black_box(&json))));
        let doc = Document::from_json(&json).unwrap();
        let curve = doc.composite(0).unwrap();
        let what = curve_path(0, &doc.curves[0]);
        c.bench_function(&format!("batch {n} quintics: solve"), |b| {
            b.iter(|| fair_curve_with(black_box(&curve), &spec, &opts, &what).unwrap())
        });
        let reports = fair_curve_with(&curve, &spec, &opts, &what).unwrap();
        let mut faired = doc.clone();
        for (s, r) in faired.curves[0].segments.iter_mut().zip(&reports) {
            s.weights = r.weights.clone();
        }
        c.bench_function(&format!("batch {n} quintics: write report and document"), |b| {
            b.iter(|| (serde_json::to_string_pretty(black_box(&reports)).unwrap().len(), faired.to_json().len()))
        });
    }
}

fn patches(c: &mut Criterion) {
    let opts = SolveOptions::default();
    let n = 10_000usize;
    for criterion in ["plate", "twist"] {
        let json = bicubic_patches(n, Some(criterion));
        c.bench_function(&format!("batch {n} bicubics ({criterion}): parse"), |b| {
            b.iter(|| Document::from_json(black_box(&json)))
        });
        let doc = Document::from_json(&json).unwrap();
        let surface = doc.surface(0).unwrap();
        let (spec, what) = (doc.surfaces[0].fairing.as_ref(), surface_path(0, &doc.surfaces[0]));
        c.bench_function(&format!("batch {n} bicubics ({criterion}): fair"), |b| {
            b.iter(|| ratbez::fair::surface::fair_surface(black_box(&surface), spec, &opts, &what).unwrap())
        });
        let reports = ratbez::fair::surface::fair_surface(&surface, spec, &opts, &what).unwrap();
        // Plate reaches a verified minimum on every patch; twist meets Remark 4.5 at many corners.
        assert!(criterion == "twist" || reports.iter().all(|r| r.is_verified_minimum()), "the fixture fairs");
        let mut faired = doc.clone();
        for (p, r) in faired.surfaces[0].patches.iter_mut().zip(&reports) {
            p.set_weights(&r.weights);
        }
        c.bench_function(&format!("batch {n} bicubics ({criterion}): write report and document"), |b| {
            b.iter(|| (serde_json::to_string_pretty(black_box(&reports)).unwrap().len(), faired.to_json().len()))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(6));
    targets = batch, patches
}
criterion_main!(benches);
