//! Real files imported and faired with the defaults, as a user would: no document is refused, at least
//! 95 % of the fairable segments and patches of every file (99.5 % of all) reach a verified, possibly
//! bounded, minimum, the others are named with a reason, and the report says exactly what `-o` wrote.

mod common;

use std::path::{Path, PathBuf};

use common::{elements, ratbez};
use serde_json::Value;

/// The real and the OpenCASCADE/ezdxf-written files of `tests/fixtures/`.
fn corpus() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let mut files: Vec<PathBuf> = [root.clone(), root.join("real")]
        .iter()
        .flat_map(|d| std::fs::read_dir(d).unwrap().map(|e| e.unwrap().path()))
        .filter(|p| {
            p.extension().is_some_and(|e| ["step", "stp", "igs", "iges", "dxf", "svg"].contains(&&*e.to_string_lossy()))
        })
        .collect();
    files.sort();
    assert!(files.len() >= 9, "{files:?}");
    files
}

fn json(bytes: &[u8]) -> Value {
    serde_json::from_slice(bytes).unwrap()
}

const VERIFIED: [&str; 4] = ["verified_minimum", "bounded_minimum", "closed_form", "nothing_to_fair"];

/// One element's report against what was written and what `energy` of the written file gives.
fn check_element(r: &Value, written_weights: &Value, value: Option<f64>, at: &str) -> bool {
    let outcome = r["outcome"].as_str().unwrap();
    let verified = VERIFIED.contains(&outcome);
    assert_eq!(&r["weights"], written_weights, "{at}: the report's weights are not the written ones");
    assert_eq!(r["local_minimum"] == true, verified, "{at}: {r}");
    assert!(r["local_minimum"] != true || r["converged"] == true, "{at}: {r}");
    if !verified {
        assert_eq!(r["after"], r["before"], "{at}: kept weights, another value reported: {r}");
        assert!(!r["termination"].as_str().unwrap().is_empty(), "{at}: no reason");
    }
    match (value, r["after"].as_f64()) {
        (Some(v), Some(after)) => {
            assert!((v - after).abs() <= 1e-9 * v.abs().max(after.abs()) + 1e-300, "{at}: energy {v}, after {after}")
        }
        (None, _) => assert_eq!(outcome, "nothing_to_fair", "{at}: no value but {r}"),
        (Some(_), None) => panic!("{at}: a value but no `after`: {r}"),
    }
    outcome != "nothing_to_fair" && verified
}

#[test]
fn real_files_are_faired_with_the_defaults_and_the_report_is_what_was_written() {
    let dir = std::env::temp_dir().join(format!("ratbez-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mut all, mut all_ok) = (0usize, 0usize);
    for file in corpus() {
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let doc = dir.join(format!("{name}.json"));
        let out = dir.join(format!("{name}.faired.json"));
        let import = ratbez(&["import", file.to_str().unwrap(), "-o", doc.to_str().unwrap()]);
        assert_eq!(import.status.code(), Some(0), "{name}: {}", String::from_utf8_lossy(&import.stderr));
        let summary = json(&import.stdout);
        if summary["curves"].as_u64().unwrap() > 0 {
            assert_eq!(summary["fairing"]["curves"]["criterion"], "stiffness-integral", "{name}: {summary}");
            assert_eq!(summary["fairing"]["curves"]["weight_bounds"], serde_json::json!([0.1, 10.0]));
        }
        let fair = ratbez(&["fair", doc.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet"]);
        let code = fair.status.code();
        assert!(code == Some(0) || code == Some(2), "{name}: refused: {}", String::from_utf8_lossy(&fair.stderr));
        let report = json(&fair.stdout);
        let written = json(&std::fs::read(&out).unwrap());
        let energy = json(&ratbez(&["energy", out.to_str().unwrap()]).stdout);
        let (mut fairable, mut ok) = (0usize, 0usize);
        let value = |e: &Value| e.get("value").and_then(Value::as_f64);
        for (i, c) in report["curves"].as_array().unwrap().iter().enumerate() {
            for (j, s) in elements(c).iter().enumerate() {
                let at = format!("{name} curve {i} segment {j}");
                let w = &elements(&written["curves"][i])[j]["weights"];
                let verified = check_element(s, w, value(&elements(&energy["curves"][i])[j]), &at);
                fairable += usize::from(s["outcome"] != "nothing_to_fair");
                ok += usize::from(verified);
            }
        }
        let surfaces = report.get("surfaces").and_then(Value::as_array).cloned().unwrap_or_default();
        for (i, su) in surfaces.iter().enumerate() {
            for (k, p) in elements(su).iter().enumerate() {
                let at = format!("{name} surface {i} patch {k}");
                let w = &elements(&written["surfaces"][i])[k]["weights"];
                let verified = check_element(p, w, value(&elements(&energy["surfaces"][i])[k]), &at);
                fairable += usize::from(p["outcome"] != "nothing_to_fair");
                ok += usize::from(verified);
            }
        }
        assert!(100 * ok >= 95 * fairable, "{name}: {ok} of {fairable} verified");
        // Exit 2 exactly when some element has no verified minimum, each named on stderr.
        assert_eq!(code == Some(2), ok < fairable, "{name}");
        (all, all_ok) = (all + fairable, all_ok + ok);
    }
    assert!(1000 * all_ok >= 995 * all, "{all_ok} of {all} verified");
    assert!(all >= 100, "only {all} fairable elements");
}
