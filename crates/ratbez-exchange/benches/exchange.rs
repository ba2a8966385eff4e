//! Import and export speed: a generated STEP file of 10,000 rational B-spline curves (degree 3–5, 4–12
//! spans, random knots and weights; about 20 MB) read into a document, and that document written back.
//! The file is also left at `target/bench-10000-curves.step` for `tests/interop/occt_time.py`, which
//! times OpenCASCADE's STEPControl_Reader on it.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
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

/// `curves` rational B-splines as OpenCASCADE writes them: each a complex `RATIONAL_B_SPLINE_CURVE` with
/// its own poles, single interior knots, inside a `TRIMMED_CURVE` at its domain ends, all in one
/// geometric curve set; reals with 17 significant digits.
pub fn fixture(curves: usize) -> Vec<u8> {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let mut out = String::from(
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('bench'),'2;1');\nFILE_NAME('bench.step','',(''),(''),'','','');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n",
    );
    out.push_str("#1=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\n");
    let mut id = 10u64;
    let mut trimmed = Vec::new();
    let real = |x: f64| format!("{x:.16E}");
    for i in 0..curves {
        let p = 3 + (rng.next() * 3.0) as usize;
        let spans = 4 + (rng.next() * 9.0) as usize;
        let n = p + spans;
        let first = id;
        for k in 0..n {
            let q = DVec3::new(k as f64 * 10.0 + rng.next(), 100.0 * rng.next(), 50.0 * rng.next());
            out.push_str(&format!("#{id}=CARTESIAN_POINT('',({},{},{}));\n", real(q.x), real(q.y), real(q.z)));
            id += 1;
        }
        let mut knots = vec![0.0];
        for _ in 0..spans {
            let last = *knots.last().unwrap();
            knots.push(last + 0.2 + rng.next());
        }
        let mults: Vec<String> =
            (0..=spans).map(|k| if k == 0 || k == spans { p + 1 } else { 1 }.to_string()).collect();
        let poles: Vec<String> = (first..first + n as u64).map(|r| format!("#{r}")).collect();
        let weights: Vec<String> = (0..n).map(|_| real(0.5 + rng.next())).collect();
        out.push_str(&format!(
            "#{id}=(BOUNDED_CURVE()B_SPLINE_CURVE({p},({}),.UNSPECIFIED.,.F.,.F.)B_SPLINE_CURVE_WITH_KNOTS(({}),({}),.UNSPECIFIED.)CURVE()GEOMETRIC_REPRESENTATION_ITEM()RATIONAL_B_SPLINE_CURVE(({}))REPRESENTATION_ITEM('curve {i}'));\n",
            poles.join(","),
            mults.join(","),
            knots.iter().map(|k| real(*k)).collect::<Vec<_>>().join(","),
            weights.join(",")
        ));
        let basis = id;
        id += 1;
        out.push_str(&format!(
            "#{id}=TRIMMED_CURVE('',#{basis},(#{first},PARAMETER_VALUE({})),(#{},PARAMETER_VALUE({})),.T.,.PARAMETER.);\n",
            real(0.0),
            first + n as u64 - 1,
            real(*knots.last().unwrap())
        ));
        trimmed.push(format!("#{id}"));
        id += 1;
    }
    // The product and wireframe representation a reader transfers the curves through.
    let set = id;
    out.push_str(&format!("#{set}=GEOMETRIC_CURVE_SET('',({}));\n", trimmed.join(",")));
    out.push_str(&format!(
        "#2=APPLICATION_CONTEXT('core data for automotive mechanical design processes');\n\
         #3=PRODUCT_CONTEXT('',#2,'mechanical');\n#4=PRODUCT('bench','bench','',(#3));\n\
         #5=PRODUCT_DEFINITION_FORMATION('','',#4);\n#6=PRODUCT_DEFINITION_CONTEXT('part definition',#2,'design');\n\
         #7=PRODUCT_DEFINITION('design','',#5,#6);\n#8=PRODUCT_DEFINITION_SHAPE('','',#7);\n\
         #9=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#1))REPRESENTATION_CONTEXT('',''));\n\
         #{}=GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('',(#{set}),#9);\n#{}=SHAPE_DEFINITION_REPRESENTATION(#8,#{});\n",
        set + 1,
        set + 2,
        set + 1
    ));
    out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
    out.into_bytes()
}

fn step(c: &mut Criterion) {
    let bytes = fixture(10_000);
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
