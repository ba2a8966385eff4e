//! The batch job's parts on generated documents (issue: scale and speed): parsing the JSON, fairing every
//! segment (stiffness at the ends, on rayon's pool), writing the report and the faired document — at
//! 10⁴ and 10⁵ quintic segments. The fixture is generated here, not stored.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ratbez::fair::{fair_curve, SolveOptions};
use ratbez::geom::document::{curve_path, CriterionName, Document, FairingSpec};

/// A curve of `n` quintic arches (the Fig. 15 set-up's top segment, mirrored for odd k, shifted by 8k)
/// with varied weights, as JSON.
fn arches(n: usize) -> String {
    let p = [(-4.0, 1.0), (-4.0, 3.0), (-1.5, 4.0), (1.5, 4.0), (4.0, 3.0), (4.0, 1.0)];
    let segs: Vec<String> = (0..n)
        .map(|k| {
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            let points: Vec<String> =
                p.iter().map(|(x, y)| format!("[{}, {}]", x + 8.0 * k as f64, 1.0 + s * (y - 1.0))).collect();
            let w: Vec<String> = (0..6).map(|i| format!("{}", 1.0 + 0.1 * ((k * 7 + i * 3) % 5) as f64)).collect();
            format!(r#"{{ "points": [{}], "weights": [{}] }}"#, points.join(", "), w.join(", "))
        })
        .collect();
    format!(r#"{{ "ratbez": 1, "curves": [ {{ "name": "arches", "segments": [{}] }} ] }}"#, segs.join(",\n"))
}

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
