//! Fuzzing every command's pipeline in-process with proptest: documents mutated from the assets (the
//! corpus) and documents generated from scratch. Whatever the input, nothing panics, every error is a
//! message, every number printed is finite (`null` only where the README documents "undefined"), `fair -o`
//! output re-reads and re-evaluates to the reported `after`, and runs are deterministic.
//!
//! `RATBEZ_FUZZ_CASES` sets the number of mutated inputs (default 400; an eighth as many are generated; a longer run:
//! `RATBEZ_FUZZ_CASES=20000 cargo test --release --test fuzz`).

use std::ffi::OsString;
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use ratbez::cli::{run, Failure};

mod common;

static COUNTER: AtomicUsize = AtomicUsize::new(0);

fn cases() -> u32 {
    std::env::var("RATBEZ_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(400)
}

fn corpus() -> Vec<String> {
    common::assets().iter().map(|p| std::fs::read_to_string(p).unwrap()).collect()
}

/// Keys whose value may be `null` (the README: curvature and torsion where undefined, surface normal and
/// curvatures where the patch is singular; a twist corner's `reason` where the closed form applied; the
/// joint curvatures of `analyse` where a side's tangent vanishes).
const MAY_BE_NULL: &[&str] = &[
    "curvature",
    "torsion",
    "normal",
    "gaussian",
    "mean",
    "k1",
    "k2",
    "reason",
    "curvature_jump",
    "curvature_jump_relative",
];

fn no_stray_null(v: &serde_json::Value, key: &str, input: &str) {
    match v {
        serde_json::Value::Null => assert!(MAY_BE_NULL.contains(&key), "null at {key:?} for input\n{input}"),
        serde_json::Value::Array(a) => a.iter().for_each(|x| no_stray_null(x, key, input)),
        serde_json::Value::Object(o) => o.iter().for_each(|(k, x)| no_stray_null(x, k, input)),
        serde_json::Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{key}: {n}"),
        _ => {}
    }
}

fn call(args: &[&str]) -> Result<ratbez::cli::Output, Failure> {
    let args: Vec<OsString> = std::iter::once("ratbez").chain(args.iter().copied()).map(OsString::from).collect();
    match std::panic::catch_unwind(|| run(args.clone())) {
        Ok(r) => r,
        Err(_) => panic!("panicked on {args:?}"),
    }
}

/// Run every command on one document text and check the invariants.
fn check_document(text: &str) {
    let dir = std::env::temp_dir().join(format!("ratbez-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    let input = dir.join(format!("in-{k}.json"));
    let output = dir.join(format!("out-{k}.json"));
    std::fs::write(&input, text).unwrap();
    let (i, o) = (input.to_str().unwrap(), output.to_str().unwrap());
    let report = |r: &Result<ratbez::cli::Output, Failure>| -> Option<serde_json::Value> {
        match r {
            Ok(out) => Some(serde_json::from_str(&out.stdout).expect("stdout is JSON")),
            Err(Failure::NotConverged { report, segments }) => {
                assert!(!segments.is_empty());
                Some(serde_json::from_str(report).expect("stdout is JSON"))
            }
            Err(Failure::Error(m)) => {
                assert!(!m.trim().is_empty(), "an empty message for\n{text}");
                assert!(!m.contains('\u{1b}') && !m.contains('\r'), "raw control characters: {m:?}");
                None
            }
            Err(Failure::Help(_)) => panic!("help for a document"),
        }
    };
    let eval = call(&["eval", i, "--at", "0,0.3,1", "--at-uv", "0:0,0.5:0.25", "--at-bary", "1:0:0,0.2:0.3:0.5"]);
    if let Some(v) = report(&eval) {
        no_stray_null(&v, "", text);
    }
    if let Some(v) = report(&call(&["analyse", i])) {
        no_stray_null(&v, "", text);
    }
    let energy = call(&["energy", i]);
    if let Some(v) = report(&energy) {
        no_stray_null(&v, "", text);
    }
    let fair = call(&["fair", i, "-o", o, "--max-iters", "60"]);
    let again = call(&["fair", i, "--max-iters", "60"]);
    let stdout = |r: &Result<ratbez::cli::Output, Failure>| match r {
        Ok(out) => Some(out.stdout.clone()),
        Err(Failure::NotConverged { report, .. }) => Some(report.clone()),
        _ => None,
    };
    assert_eq!(stdout(&fair), stdout(&again), "fair is deterministic");
    if let Some(v) = report(&fair) {
        no_stray_null(&v, "", text);
        // What `-o` wrote re-reads, and each taken segment's criterion there is the reported `after`.
        let e = call(&["energy", o]);
        let message = |r: Result<ratbez::cli::Output, Failure>, file: &str| match r {
            Err(Failure::Error(m)) => Some(m.replacen(file, "FILE", 1)),
            _ => None,
        };
        let Some(ev) = report(&e) else {
            // A value not representable in f64 (an element's energy that overflows) is refused by `energy`
            // of the document as given too, and `fair` left that element as it was: the output then fails
            // exactly as its input does.
            let (after, before) = (message(e, o), message(call(&["energy", i]), i));
            assert!(
                after.is_some() && after == before,
                "fair -o output does not re-read: {after:?} (input: {before:?})"
            );
            let _ = (std::fs::remove_file(&input), std::fs::remove_file(&output));
            return;
        };
        let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
        for (i, (c, ec)) in v["curves"].as_array().unwrap().iter().zip(ev["curves"].as_array().unwrap()).enumerate() {
            for (j, (s, es)) in common::elements(c).iter().zip(&common::elements(ec)).enumerate() {
                // One truth: the reported weights are the written ones, and the flags agree with the outcome.
                assert_eq!(s["weights"], common::elements(&written["curves"][i])[j]["weights"], "{text}");
                let verified = ["verified_minimum", "bounded_minimum", "closed_form", "nothing_to_fair"]
                    .contains(&s["outcome"].as_str().unwrap());
                assert_eq!(s["local_minimum"] == true, verified, "{s}");
                assert!(s["local_minimum"] != true || s["converged"] == true, "{s}");
                if !verified {
                    assert_eq!(s["after"], s["before"], "kept weights report their value: {s}");
                }
                if es.get("value").is_none() {
                    assert_eq!(s["outcome"], "nothing_to_fair", "no value, yet faired: {s}\n{text}");
                    continue;
                }
                if verified {
                    let (after, now) = (s["after"].as_f64().unwrap(), es["value"].as_f64().unwrap());
                    // A minimum far below the start is a residual of terms of the start's size cancelling:
                    // each of its r_k carries a rounding error of ~ε·√before, so the value is known only to
                    // ~2ε·√(after·before) (seen: coordinates of 1e19 with β = 1e200, after/before = 1e-31).
                    let noise = 1e-13 * (after.abs() * s["before"].as_f64().unwrap().abs()).sqrt();
                    let tol = 1e-8 * after.abs().max(1e-300) + noise + 1e-300;
                    assert!((after - now).abs() <= tol, "{after} vs {now}\n{text}");
                }
            }
        }
        let surfaces = v.get("surfaces").and_then(|s| s.as_array()).cloned().unwrap_or_default();
        for (i, su) in surfaces.iter().enumerate() {
            for (k, p) in common::elements(su).iter().enumerate() {
                assert_eq!(p["weights"], common::elements(&written["surfaces"][i])[k]["weights"], "{text}");
                let verified = ["verified_minimum", "bounded_minimum", "closed_form", "nothing_to_fair"]
                    .contains(&p["outcome"].as_str().unwrap());
                assert_eq!(p["local_minimum"] == true, verified, "{p}");
                if !verified {
                    assert_eq!(p["after"], p["before"], "kept weights report their value: {p}");
                }
            }
        }
    }
    let _ = std::fs::remove_file(&input);
    let _ = std::fs::remove_file(&output);
}

/// Numbers that have broken parsers and kernels: zero, signs, the extremes of f64, huge integers.
const NASTY: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e-300",
    "1e300",
    "1e308",
    "-1e308",
    "1e-320",
    "1e999",
    "4.9e-324",
    "1e163",
    "1e-16",
    "1e200",
    "12297829382473034411",
    "9223372036854775808",
    "18446744073709551616",
    "3",
    "1000",
    "0.5",
    "2.0",
];

/// Byte offsets of the number tokens of a JSON text.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if (b[i] == b'-' || b[i].is_ascii_digit()) && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let s = i;
            while i < b.len() && (b[i].is_ascii_digit() || b"+-.eE".contains(&b[i])) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

#[derive(Debug, Clone)]
enum Mutation {
    Number { which: usize, nasty: usize },
    Delete { at: usize, len: usize },
    Duplicate { at: usize, len: usize },
    Insert { at: usize, what: usize },
}

const INSERTS: &[&str] = &["[", "]", ",", "{", "}", "\"", "null", "true", ":", "\"x\": 1,", "[0,0]", "\u{1b}"];

fn mutate(text: &str, muts: &[Mutation]) -> String {
    let mut t = text.to_string();
    for m in muts {
        let n = t.len().max(1);
        let at = |x: usize| {
            let mut p = x % n;
            while p > 0 && !t.is_char_boundary(p) {
                p -= 1;
            }
            p.min(t.len())
        };
        match *m {
            Mutation::Number { which, nasty } => {
                let nums = numbers(&t);
                if !nums.is_empty() {
                    let (s, e) = nums[which % nums.len()];
                    t.replace_range(s..e, NASTY[nasty % NASTY.len()]);
                }
            }
            Mutation::Delete { at: a, len } => {
                let s = at(a);
                let mut e = (s + len % 16).min(t.len());
                while !t.is_char_boundary(e) {
                    e -= 1;
                }
                t.replace_range(s..e.max(s), "");
            }
            Mutation::Duplicate { at: a, len } => {
                let s = at(a);
                let mut e = (s + len % 64).min(t.len());
                while !t.is_char_boundary(e) {
                    e -= 1;
                }
                let piece = t[s..e.max(s)].to_string();
                t.insert_str(s, &piece);
            }
            Mutation::Insert { at: a, what } => {
                let s = at(a);
                t.insert_str(s, INSERTS[what % INSERTS.len()]);
            }
        }
    }
    t
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), any::<usize>()).prop_map(|(which, nasty)| Mutation::Number { which, nasty }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(at, len)| Mutation::Delete { at, len }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(at, what)| Mutation::Insert { at, what }),
    ]
}

/// A generated valid curve document: 1-4 segments of degree 1-6 joined end to end, positive weights, and
/// one of the curve criteria.
fn generated() -> impl Strategy<Value = String> {
    let segment = (1usize..=6).prop_flat_map(|n| {
        (
            prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0, prop_oneof![Just(0.0), -1.0f64..1.0]), n),
            prop::collection::vec(prop_oneof![0.05f64..20.0, Just(1.0)], n + 1),
        )
    });
    let criterion = prop_oneof![
        Just(""),
        Just(r#", "fairing": { "criterion": "stiffness" }"#),
        Just(r#", "fairing": { "criterion": "stiffness", "alpha": 0.5, "beta": 0.5, "at": [0.25, 0.75] }"#),
        Just(r#", "fairing": { "criterion": "stiffness-integral" }"#),
        Just(r#", "fairing": { "criterion": "bending-integral" }"#),
        Just(r#", "fairing": { "criterion": "stiffness", "fixed": [1] }"#),
        Just(r#", "fairing": { "criterion": "stiffness", "continuity": "G2" }"#),
        Just(r#", "fairing": { "criterion": "stiffness-integral", "continuity": "G2" }"#),
        Just(r#", "fairing": { "criterion": "stiffness", "at": [0.2, 0.8], "continuity": "G2" }"#),
    ];
    (prop::collection::vec(segment, 1..=4), criterion, any::<bool>()).prop_map(|(segs, crit, smooth)| {
        let mut start = (0.0, 0.0, 0.0);
        let mut before_start: Option<(f64, f64, f64)> = None;
        let mut out = Vec::new();
        for (pts, w) in segs {
            let mut all = vec![start];
            all.extend(pts.iter().copied());
            // `smooth`: the first inner point continues the previous tangent (a G1 joint, for G2 to work on).
            if let (true, Some(q), true) = (smooth, before_start, all.len() > 2) {
                all[1] =
                    (start.0 + 0.7 * (start.0 - q.0), start.1 + 0.7 * (start.1 - q.1), start.2 + 0.7 * (start.2 - q.2));
            }
            before_start = Some(all[all.len() - 2]);
            start = *all.last().unwrap();
            let p: Vec<String> = all.iter().map(|(x, y, z)| format!("[{x},{y},{z}]")).collect();
            out.push(format!(r#"{{ "points": [{}], "weights": {:?} }}"#, p.join(","), w));
        }
        format!(r#"{{ "ratbez": 1, "curves": [ {{ "name": "g", "segments": [{}]{crit} }} ] }}"#, out.join(","))
    })
}

/// A case the fuzzer found: a coordinate of 1.2e19 under β = 1e200 at two parameters, whose minimum is
/// 1e-31 of its start (the faired value is then rounding noise of the start's terms).
#[test]
fn a_minimum_at_the_rounding_floor_rereads_within_its_noise() {
    check_document(
        r#"{ "ratbez": 1, "curves": [ { "name": "spike", "segments": [
            { "points": [[0, 0, 0], [0, 1, 12297829382473034411], [0, 2, 5], [0, 3, 0]], "weights": [1, 1, 1, 1] } ],
            "fairing": { "criterion": "stiffness", "alpha": 0.8, "beta": 1e200, "at": [0.2, 0.8] } } ] }"#,
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_assets_never_break_the_commands(k in any::<usize>(), muts in prop::collection::vec(mutation(), 1..4)) {
        let corpus = corpus();
        let text = mutate(&corpus[k % corpus.len()], &muts);
        check_document(&text);
    }

}

proptest! {
    // Generated documents are faired in full (integral criteria and G2 included), so an eighth as many.
    #![proptest_config(ProptestConfig { cases: cases() / 8, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn generated_documents_satisfy_the_invariants(text in generated()) {
        check_document(&text);
    }
}

/// Found by the fuzzer: a bending segment whose energy at one end overflows f64 (x = 1.2·10¹⁹, a weight
/// 1e-300) and whose other end is collinear. `fair` leaves it alone, and `energy` refuses the output as it
/// refuses the input, naming the segment.
#[test]
fn an_element_whose_energy_overflows_is_left_alone_and_refused_alike() {
    check_document(
        r#"{ "ratbez": 1, "curves": [ { "name": "c", "closed": false, "segments": [
            { "points": [[0, 0], [0.5, 2], [3, 2.5], [12297829382473034411, 0]], "weights": [1, 1e-300, 1, 1] } ],
            "fairing": { "criterion": "bending" } } ] }"#,
    );
}
