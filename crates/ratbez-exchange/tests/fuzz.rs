//! Fuzzing the four readers (proptest): valid files — every asset exported in each format, and the
//! OpenCASCADE, ezdxf and Inkscape-style fixtures — mutated by byte edits, deletions, duplicated runs,
//! truncation and inserted tokens of the format. Every input must give a document or an error, never a
//! panic, and an accepted document must pass the document's own validation. `RATBEZ_FUZZ_CASES` sets the
//! cases per format (default 300).

use proptest::prelude::*;
use ratbez_core::document::Document;
use ratbez_exchange::{export, import, Format};

fn corpus(format: Format) -> Vec<Vec<u8>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut out = Vec::new();
    for e in std::fs::read_dir(format!("{root}/assets")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            let doc = Document::from_json(&std::fs::read_to_string(&p).unwrap()).unwrap();
            out.push(export(&doc, format, "fuzz").unwrap().bytes);
        }
    }
    let fixtures: &[&str] = match format {
        Format::Step => &["occt-shapes.step", "occt-box.step", "occt-units-in.step"],
        Format::Iges => &["occt-shapes.igs"],
        Format::Dxf => &["ezdxf-curves.dxf"],
        Format::Svg => &["inkscape-style.svg"],
    };
    for f in fixtures {
        out.push(std::fs::read(format!("{root}/tests/fixtures/{f}")).unwrap());
    }
    out
}

/// Tokens that make a mutation meaningful to each reader.
fn tokens(format: Format) -> &'static [&'static str] {
    match format {
        Format::Step => &[
            "#",
            "#0",
            "(",
            ")",
            "'",
            ",",
            ";",
            "$",
            "*",
            ".T.",
            "1.E400",
            "-0.",
            "#99999",
            "B_SPLINE_CURVE_WITH_KNOTS(",
            "/*",
        ],
        Format::Iges => &["126,", "128,", "1H", "99H", ";", ",", "-1,", "1.D300", "       0", "P", "D", "T"],
        Format::Dxf => {
            &["  0\r\n", "SPLINE\r\n", " 40\r\n", " 41\r\n", "-1.0\r\n", "1e308\r\n", "EOF\r\n", " 10\r\n", "nan\r\n"]
        }
        Format::Svg => &["<", ">", "\"", "M", "A", "1e308", "-", "0 0 1", "transform=\"scale(0)\"", "</g>", "z", "."],
    }
}

#[derive(Debug, Clone)]
enum Edit {
    Byte(usize, u8),
    Delete(usize, usize),
    Duplicate(usize, usize),
    Insert(usize, usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Edit::Byte(a, b)),
        (any::<usize>(), 1usize..64).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), 1usize..64).prop_map(|(a, n)| Edit::Duplicate(a, n)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, t)| Edit::Insert(a, t)),
        any::<usize>().prop_map(Edit::Truncate),
    ]
}

fn apply(mut b: Vec<u8>, edits: &[Edit], toks: &[&str]) -> Vec<u8> {
    for e in edits {
        if b.is_empty() {
            break;
        }
        let len = b.len();
        match *e {
            Edit::Byte(a, v) => b[a % len] = v,
            Edit::Delete(a, n) => {
                let a = a % len;
                b.drain(a..(a + n).min(len));
            }
            Edit::Duplicate(a, n) => {
                let a = a % len;
                let run: Vec<u8> = b[a..(a + n).min(len)].to_vec();
                b.splice(a..a, run);
            }
            Edit::Insert(a, t) => {
                let tok = toks[t % toks.len()].as_bytes().to_vec();
                b.splice(a % len..a % len, tok);
            }
            Edit::Truncate(a) => b.truncate(a % len),
        }
    }
    b
}

fn cases() -> u32 {
    std::env::var("RATBEZ_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300)
}

fn fuzz(format: Format) {
    let corpus = corpus(format);
    let toks = tokens(format);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    runner
        .run(&(0..corpus.len(), proptest::collection::vec(edit(), 1..6)), |(k, edits)| {
            let input = apply(corpus[k].clone(), &edits, toks);
            if let Ok((doc, _)) = import(&input, format) {
                prop_assert!(doc.validate().is_ok());
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn step_reader_never_panics() {
    fuzz(Format::Step);
}

#[test]
fn iges_reader_never_panics() {
    fuzz(Format::Iges);
}

#[test]
fn dxf_reader_never_panics() {
    fuzz(Format::Dxf);
}

#[test]
fn svg_reader_never_panics() {
    fuzz(Format::Svg);
}
