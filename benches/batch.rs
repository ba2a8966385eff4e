//! The batch job's parts on generated documents (issue: scale and speed): parsing the JSON, fairing every
//! segment (stiffness at the ends, on rayon's pool), writing the report and the faired document — at
//! 10⁴ and 10⁵ quintic segments. The fixture is generated here, not stored.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez::fair::{fair_curve, SolveOptions};

#[path = "../tests/common/fixtures.rs"]
mod fixtures;
use fixtures::quintic_arches as arches;
use ratbez::geom::document::{curve_path, CriterionName, Document, FairingSpec};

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
            b.iter(|| fair_curve(black_box(&curve), &spec, &opts, &what).unwrap())
        });
        let reports = fair_curve(&curve, &spec, &opts, &what).unwrap();
        let mut faired = doc.clone();
        for (s, r) in faired.curves[0].segments.iter_mut().zip(&reports) {
            s.weights = r.weights.clone();
        }
        c.bench_function(&format!("batch {n} quintics: write report and document"), |b| {
            b.iter(|| (serde_json::to_string_pretty(black_box(&reports)).unwrap().len(), faired.to_json().len()))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(6));
    targets = batch
}
criterion_main!(benches);
