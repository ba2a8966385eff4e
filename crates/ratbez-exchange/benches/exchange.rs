//! Import and export speed: a generated STEP file of 10,000 rational B-spline curves (degree 3–5, 4–12
//! spans, random knots and weights; about 20 MB) read into a document, and that document written back.
//! The file is also left at `target/bench-10000-curves.step` for `tests/interop/occt_time.py`, which
//! times OpenCASCADE's STEPControl_Reader on it.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use ratbez_core::document::{CurveDoc, Document, VERSION};
use ratbez_exchange::nurbs::NurbsCurve;
use ratbez_exchange::{export, import, Format};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 10,000 curves as a document (their exact Bézier segments), written as STEP.
pub fn fixture(curves: usize) -> (Document, Vec<u8>) {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let mut doc = Document { ratbez: VERSION, curves: Vec::new(), surfaces: Vec::new() };
    for i in 0..curves {
        let p = 3 + (rng.next() * 3.0) as usize;
        let spans = 4 + (rng.next() * 9.0) as usize;
        let n = p + spans;
        let mut knots = vec![0.0; p + 1];
        let mut u = 0.0;
        for _ in 1..spans {
            u += 0.2 + rng.next();
            knots.push(u);
        }
        u += 0.2 + rng.next();
        knots.extend(std::iter::repeat_n(u, p + 1));
        let poles =
            (0..n).map(|k| DVec3::new(k as f64 * 10.0 + rng.next(), 100.0 * rng.next(), 50.0 * rng.next())).collect();
        let weights = (0..n).map(|_| 0.5 + rng.next()).collect();
        let c = NurbsCurve { degree: p, knots, poles, weights };
        let segs = c.to_segments("bench").unwrap();
        let segments = segs
            .iter()
            .map(|s| ratbez_core::document::SegmentDoc {
                points: s.points().iter().map(|q| q.to_array().to_vec()).collect(),
                weights: s.weights().to_vec(),
                interval: Some(s.interval()),
            })
            .collect();
        doc.curves.push(CurveDoc { name: format!("curve {i}"), closed: false, segments, fairing: None });
    }
    let bytes = export(&doc, Format::Step, "bench.step").unwrap().bytes;
    (doc, bytes)
}

fn step(c: &mut Criterion) {
    let (_, bytes) = fixture(10_000);
    let target = concat!(env!("CARGO_MANIFEST_DIR"), "/../../target/bench-10000-curves.step");
    let _ = std::fs::write(target, &bytes);
    eprintln!("STEP fixture: {} curves, {:.1} MB", 10_000, bytes.len() as f64 / 1e6);
    let (doc, _) = import(&bytes, Format::Step).unwrap();
    let mut g = c.benchmark_group("step");
    g.sample_size(10);
    g.bench_function("import 10,000 rational B-spline curves", |b| {
        b.iter(|| import(&bytes, Format::Step).unwrap().0.curves.len())
    });
    g.bench_function("export 10,000 curves", |b| b.iter(|| export(&doc, Format::Step, "x.step").unwrap().bytes.len()));
    g.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
