//! The `ratbez` binary: every asset evaluates; malformed input gives exit 1 and a message naming the problem.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{assets, elements, ratbez};

const COMMANDS: &[&str] = &["eval", "energy", "fair", "analyse"];

fn scratch(name: &str, contents: &str) -> PathBuf {
    common::scratch_in("cli", name, contents)
}

#[test]
fn eval_every_asset() {
    for a in assets() {
        let out = ratbez(&[
            "eval",
            a.to_str().unwrap(),
            "--at",
            "0,0.25,0.5,1",
            "--at-uv",
            "0:0,0.5:0.5",
            "--at-bary",
            "1:0:0,0.2:0.3:0.5",
        ]);
        assert!(out.status.success(), "{}: {}", a.display(), String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        // A B-spline curve is evaluated span by span: its exact Bézier segments (checked against
        // OpenCASCADE in ratbez-core's tests) are what the samples belong to.
        let mut parsed = ratbez_core::document::Document::from_json(&std::fs::read_to_string(&a).unwrap()).unwrap();
        parsed.split_bsplines().unwrap();
        let doc: serde_json::Value = serde_json::from_str(&parsed.to_json()).unwrap();
        let curves = v["curves"].as_array().unwrap();
        assert_eq!(curves.len(), doc["curves"].as_array().unwrap().len());
        for (c, dc) in curves.iter().zip(doc["curves"].as_array().unwrap()) {
            assert_eq!(c["name"], dc["name"]);
            let segs = c["segments"].as_array().unwrap();
            assert_eq!(segs.len(), dc["segments"].as_array().unwrap().len());
            for (s, ds) in segs.iter().zip(dc["segments"].as_array().unwrap()) {
                let samples = s["samples"].as_array().unwrap();
                assert_eq!(samples.len(), 4);
                // X(0) and X(1) are the end control points.
                let pts = ds["points"].as_array().unwrap();
                let first = &pts[0];
                let last = &pts[pts.len() - 1];
                for (k, want) in [(0, first), (3, last)] {
                    for i in 0..2 {
                        let got = samples[k]["point"][i].as_f64().unwrap();
                        assert!((got - want[i].as_f64().unwrap()).abs() < 1e-12);
                    }
                }
                for smp in samples {
                    assert!(smp["curvature"].as_f64().unwrap() >= 0.0);
                }
            }
        }
    }
}

#[test]
fn eval_values_of_the_degree_four_example() {
    // X'(0) = n(b1 − b0) = (0,4,4.8); X''(0) at unit weights from the thesis polynomial: (0,0,−19.2).
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    let out = ratbez(&["eval", a.to_str().unwrap(), "--at", "0"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["curves"][0]["segments"][0]["samples"][0];
    let d1: Vec<f64> = s["d1"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let d2: Vec<f64> = s["d2"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((d1[1] - 4.0).abs() < 1e-12 && (d1[2] - 4.8).abs() < 1e-12);
    assert!(d2[1].abs() < 1e-12 && (d2[2] + 19.2).abs() < 1e-12);
    // κ = ‖X'×X''‖/‖X'‖³ = 4·19.2/‖(4,4.8)‖³.
    let k = 4.0 * 19.2 / (16.0f64 + 4.8 * 4.8).powf(1.5);
    assert!((s["curvature"].as_f64().unwrap() - k).abs() < 1e-12);
    // Planar curve: torsion 0.
    assert!(s["torsion"].as_f64().unwrap().abs() < 1e-12);
}

#[test]
fn derivatives_are_with_respect_to_the_interval_parameter() {
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "c", "segments": [
        { "points": [[0,0],[1,0]], "weights": [1,1], "interval": [0, 2] } ] } ] }"#;
    let p = scratch("interval.json", doc);
    let out = ratbez(&["eval", p.to_str().unwrap(), "--at", "0.5"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["curves"][0]["segments"][0]["samples"][0];
    assert_eq!(s["d1"][0].as_f64().unwrap(), 0.5);
    assert!(s["torsion"].is_null(), "straight line: torsion undefined");
    assert_eq!(s["curvature"].as_f64().unwrap(), 0.0);
}

/// `eval --at-u` on B-spline curves at OpenCASCADE's own evaluations (`Geom_BSplineCurve::D3` at the
/// same u, written by tests/fixtures/make_occt_bspline_fixture.py): point and three derivatives, 1e-9 of
/// their size.
#[test]
fn eval_at_u_matches_opencascade_on_b_splines() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/occt-bspline-reference.json"),
    )
    .unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    let curves = fixture["curves"].as_array().unwrap();
    for (i, c) in curves.iter().enumerate().take(12) {
        let bspline = serde_json::json!({ "degree": c["degree"], "knots": c["knots"], "points": c["points"], "weights": c["weights"] });
        let doc = serde_json::json!({ "ratbez": 1, "curves": [ { "name": format!("occt {i}"), "bspline": bspline } ] });
        let p = scratch(&format!("occt-bspline-{i}.json"), &doc.to_string());
        let evals = c["evaluations"].as_array().unwrap();
        let us: Vec<String> = evals.iter().map(|e| format!("{:e}", e["u"].as_f64().unwrap())).collect();
        let out = ratbez(&["eval", p.to_str().unwrap(), "--at-u", &us.join(",")]);
        assert!(out.status.success(), "curve {i}: {}", String::from_utf8_lossy(&out.stderr));
        let v = json(&out);
        let samples = v["curves"][0]["at_u"].as_array().unwrap();
        assert_eq!(samples.len(), evals.len());
        for (s, e) in samples.iter().zip(evals) {
            let ours = ["point", "d1", "d2", "d3"]
                .map(|k| s[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>());
            for (d, theirs) in e["d"].as_array().unwrap().iter().enumerate() {
                let theirs: Vec<f64> = theirs.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
                let size = theirs.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                for (a, b) in ours[d].iter().zip(&theirs) {
                    assert!(
                        (a - b).abs() <= 1e-9 * size,
                        "curve {i} at u = {}: X^({d}) {a} against OCCT's {b}",
                        e["u"]
                    );
                }
            }
        }
    }
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/bspline-cubic-wave.json");
    expect_error(&["eval", a.to_str().unwrap(), "--at-u", "99"], "outside the curve's domain [0, 9]");
}

fn expect_error(args: &[&str], needle: &str) {
    let out = ratbez(args);
    assert_eq!(out.status.code(), Some(1), "{args:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(needle), "{args:?}: stderr {err:?} should mention {needle:?}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn malformed_files_fail_cleanly() {
    let cases = [
        ("syntax.json", "{ \"ratbez\": 1, \"curves\": [", "EOF"),
        ("unknown.json", r#"{ "ratbez": 1, "curves": [], "colour": 3 }"#, "unknown field `colour`"),
        (
            "unknown-seg.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1,1]], "weights": [1,1], "knots": [0] } ] } ] }"#,
            "unknown field `knots`",
        ),
        ("version.json", r#"{ "ratbez": 2, "curves": [] }"#, "version 2"),
        (
            "zero-weight.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1,1],[2,0]], "weights": [1,0,1] } ] } ] }"#,
            "curves[0] \"a\".segments[0].weights[1]: weight is 0",
        ),
        (
            "negative-weight.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1,1],[2,0]], "weights": [1,-2,1] } ] } ] }"#,
            "segments[0].weights[1]: weight is -2",
        ),
        (
            "lengths.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1,1],[2,0]], "weights": [1,1] } ] } ] }"#,
            "3 control points but 2 weights",
        ),
        (
            "coords.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1]], "weights": [1,1] } ] } ] }"#,
            "points[1]: a point has 2 or 3 coordinates",
        ),
        (
            "degree0.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0]], "weights": [1] } ] } ] }"#,
            "degree must be at least 1",
        ),
        (
            "huge.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,1e999],[1,1]], "weights": [1,1] } ] } ] }"#,
            "number out of range",
        ),
        (
            "gap.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1,1]], "weights": [1,1] }, { "points": [[2,0],[3,1]], "weights": [1,1] } ] } ] }"#,
            "segments[1]: first point",
        ),
        (
            "open-closed.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "closed": true, "segments": [ { "points": [[0,0],[1,1],[2,0]], "weights": [1,1,1] } ] } ] }"#,
            "closed, but the last point",
        ),
        (
            "interval.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1,1]], "weights": [1,1], "interval": [1, 1] } ] } ] }"#,
            "segments[0].interval: [1, 1] must be finite with u0 < u1",
        ),
        (
            "criterion.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "a", "segments": [ { "points": [[0,0],[1,1]], "weights": [1,1] } ], "fairing": { "criterion": "smooth" } } ] }"#,
            "unknown variant `smooth`",
        ),
        ("not-object.json", "[1, 2, 3]", "a document is a JSON object"),
        ("empty.json", "", "EOF"),
    ];
    for (name, text, needle) in cases {
        let p = scratch(name, text);
        expect_error(&["eval", p.to_str().unwrap(), "--at", "0.5"], needle);
    }
}

#[test]
fn bad_arguments_fail_cleanly() {
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    let a = a.to_str().unwrap();
    expect_error(&["eval", a, "--at", "1.5"], "outside [0, 1]");
    expect_error(&["eval", a, "--at", "0.2,x"], "'x' is not a finite number");
    expect_error(&["eval", a, "--at", "nan"], "'nan' is not a finite number");
    expect_error(&["eval", a], "--at");
    expect_error(&["eval", "/no/such/file.json", "--at", "0"], "/no/such/file.json");
    expect_error(&["frobnicate"], "frobnicate");
    expect_error(&[], "no command given");
}

#[test]
fn help_documents_every_command() {
    let out = ratbez(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in COMMANDS {
        assert!(text.contains(cmd), "{text}");
        let sub = ratbez(&[cmd, "--help"]);
        assert!(sub.status.success());
        assert!(String::from_utf8_lossy(&sub.stdout).contains("Usage: ratbez"));
    }
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

#[test]
fn energy_and_fair_on_every_asset() {
    for a in assets() {
        let a = a.to_str().unwrap();
        let e = ratbez(&["energy", a]);
        assert!(e.status.success(), "{a}: {}", String::from_utf8_lossy(&e.stderr));
        let ev = json(&e);
        let dir = std::env::temp_dir().join(format!("ratbez-cli-fair-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("faired.json");
        let f = ratbez(&["fair", a, "-o", out.to_str().unwrap()]);
        assert!(f.status.success(), "{a}: {}", String::from_utf8_lossy(&f.stderr));
        let fv = json(&f);
        for (ec, fc) in ev["curves"].as_array().unwrap().iter().zip(fv["curves"].as_array().unwrap()) {
            let mut total = 0.0;
            for (es, fs) in elements(ec).iter().zip(&elements(fc)) {
                // `energy` on the document is `fair`'s "before"; fairing never increases it.
                let (v, before, after) =
                    (es["value"].as_f64().unwrap(), fs["before"].as_f64().unwrap(), fs["after"].as_f64().unwrap());
                assert!((v - before).abs() <= 1e-12 * v.abs(), "{a}");
                // Independent solves never increase a segment's value; a G2 solve trades between segments
                // (the document's weights are not G2, so they are no admissible point to compare with).
                if fc.get("joints").is_none() {
                    assert!(after <= before * (1.0 + 1e-12), "{a}");
                }
                assert_eq!(fs["converged"], true, "{a}");
                assert_eq!(fs["local_minimum"], true, "{a}");
                assert!(fs["weights"].as_array().unwrap().iter().all(|w| w.as_f64().unwrap() > 0.0));
                total += v;
            }
            assert!((ec["total"].as_f64().unwrap() - total).abs() <= 1e-9 * total.abs().max(1.0));
        }
        let empty = vec![];
        for (es, fs) in
            ev["surfaces"].as_array().unwrap_or(&empty).iter().zip(fv["surfaces"].as_array().unwrap_or(&empty))
        {
            for (ep, fp) in elements(es).iter().zip(&elements(fs)) {
                let (v, before, after) =
                    (ep["value"].as_f64().unwrap(), fp["before"].as_f64().unwrap(), fp["after"].as_f64().unwrap());
                assert!((v - before).abs() <= 1e-9 * v.abs().max(1e-12), "{a}: {v} vs {before}");
                assert!(after <= before * (1.0 + 1e-12), "{a}");
                assert_eq!(fp["converged"], true, "{a}");
                assert_eq!(fp["local_minimum"], true, "{a}");
            }
        }
        // The written document has the new weights, and its energy is the reported "after".
        let e2 = json(&ratbez(&["energy", out.to_str().unwrap()]));
        for (es, fs) in
            e2["surfaces"].as_array().unwrap_or(&empty).iter().zip(fv["surfaces"].as_array().unwrap_or(&empty))
        {
            for (ep, fp) in elements(es).iter().zip(&elements(fs)) {
                let (v, after) = (ep["value"].as_f64().unwrap(), fp["after"].as_f64().unwrap());
                assert!((v - after).abs() <= 1e-9 * after.abs().max(1e-9), "{a}: {v} vs {after}");
            }
        }
        for (ec, fc) in e2["curves"].as_array().unwrap().iter().zip(fv["curves"].as_array().unwrap()) {
            for (es, fs) in elements(ec).iter().zip(&elements(fc)) {
                let (v, after) = (es["value"].as_f64().unwrap(), fs["after"].as_f64().unwrap());
                assert!((v - after).abs() <= 1e-9 * after.abs().max(1e-12), "{a}: {v} vs {after}");
            }
        }
    }
}

#[test]
fn fair_reports_the_thesis_numbers() {
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    let v = json(&ratbez(&["fair", a.to_str().unwrap()]));
    let s = &v["curves"][0]["segments"][0];
    assert!((s["before"].as_f64().unwrap() - 695.808).abs() < 1e-9);
    assert!((s["after"].as_f64().unwrap() - 53.2738).abs() < 5e-5);
    let w: Vec<f64> = s["weights"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    for (got, want) in w.iter().zip([1.0, 0.72756, 0.65027, 0.71681, 1.0]) {
        assert!((got - want).abs() < 5e-5, "{w:?}");
    }
    assert!(s["iterations"].as_u64().unwrap() > 0);
}

#[test]
fn fair_without_a_minimum_exits_2_and_keeps_the_weights() {
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "bulge", "segments": [
        { "points": [[-4,-1],[-4,-0.6],[-5.2,-0.8],[-5.2,0.8],[-4,0.6],[-4,1]], "weights": [1,1,1,1,1,1] } ],
        "fairing": { "criterion": "stiffness", "weight_bounds": "none" } } ] }"#;
    let p = scratch("bulge.json", doc);
    let out = p.with_file_name("bulge-out.json");
    let f = ratbez(&["fair", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(f.status.code(), Some(2));
    let err = String::from_utf8_lossy(&f.stderr);
    assert!(err.contains("curves[0] \"bulge\".segments[0]") && err.contains("Remark 3.5c"), "{err}");
    let v = json(&f);
    let s = &v["curves"][0]["segments"][0];
    assert_eq!(
        (&s["converged"], &s["local_minimum"], &s["outcome"]),
        (&false.into(), &false.into(), &"degenerate_drift".into())
    );
    // The report says what was written: the document's weights, and their value as `after`.
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(written["curves"][0]["segments"][0]["weights"], serde_json::json!([1.0, 1.0, 1.0, 1.0, 1.0, 1.0]));
    assert_eq!(s["weights"], written["curves"][0]["segments"][0]["weights"]);
    assert_eq!(s["after"], s["before"]);
}

#[test]
fn the_default_bounds_give_the_degenerate_valley_a_bounded_minimum() {
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "bulge", "segments": [
        { "points": [[-4,-1],[-4,-0.6],[-5.2,-0.8],[-5.2,0.8],[-4,0.6],[-4,1]], "weights": [1,1,1,1,1,1] } ],
        "fairing": { "criterion": "stiffness" } } ] }"#;
    let p = scratch("bulge-bounded.json", doc);
    let out = p.with_file_name("bulge-bounded-out.json");
    let f = ratbez(&["fair", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(f.status.code(), Some(0), "{}", String::from_utf8_lossy(&f.stderr));
    let v = json(&f);
    let s = &v["curves"][0]["segments"][0];
    assert_eq!(s["outcome"], "bounded_minimum");
    assert!(s["converged"] == true && s["local_minimum"] == true);
    let held = s["active_bounds"].as_array().unwrap();
    assert!(
        held.iter().any(|b| b["bound"] == "lower" && b["value"] == 0.1 && b["multiplier"].as_f64().unwrap() > 0.0),
        "{held:?}"
    );
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(s["weights"], written["curves"][0]["segments"][0]["weights"]);
    let e = json(&ratbez(&["energy", out.to_str().unwrap()]));
    let (after, now) = (s["after"].as_f64().unwrap(), e["curves"][0]["segments"][0]["value"].as_f64().unwrap());
    assert!((after - now).abs() <= 1e-12 * after, "{after} vs {now}");
}

/// One element the criterion does not apply to is left as it is with its reason; the rest is faired, and
/// `energy` gives the values it has.
#[test]
fn bending_leaves_what_it_does_not_apply_to_and_fairs_the_rest() {
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "mixed", "segments": [
        { "points": [[0,0],[1,1],[2,1],[3,0]], "weights": [1,1,1,1] },
        { "points": [[3,0],[4,0]], "weights": [1,1] },
        { "points": [[4,0],[5,0],[6,0],[7,1]], "weights": [1,2,1,1] },
        { "points": [[7,1],[8,2],[9,2],[10,1],[11,1]], "weights": [1,1,1,1,1] },
        { "points": [[11,1],[12,2],[13,1],[14,3]], "weights": [1,1,1,1] } ],
        "fairing": { "criterion": "bending" } } ] }"#;
    let p = scratch("bending-mixed.json", doc);
    let out = p.with_file_name("bending-mixed-out.json");
    let f = ratbez(&["fair", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(f.status.code(), Some(0), "{}", String::from_utf8_lossy(&f.stderr));
    let v = json(&f);
    let segs = v["curves"][0]["segments"].as_array().unwrap();
    let outcomes: Vec<&str> = segs.iter().map(|s| s["outcome"].as_str().unwrap()).collect();
    assert_eq!(outcomes, ["closed_form", "nothing_to_fair", "nothing_to_fair", "nothing_to_fair", "closed_form"]);
    assert!(segs[1]["termination"].as_str().unwrap().contains("degree 1"), "{:?}", segs[1]);
    assert!(segs[2]["termination"].as_str().unwrap().contains("collinear"), "{:?}", segs[2]);
    assert!(segs[3]["termination"].as_str().unwrap().contains("degree 4"), "{:?}", segs[3]);
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    for (k, s) in segs.iter().enumerate() {
        assert_eq!(s["weights"], written["curves"][0]["segments"][k]["weights"], "segment {k}");
    }
    // The left segments keep their weights exactly.
    assert_eq!(written["curves"][0]["segments"][2]["weights"], serde_json::json!([1.0, 2.0, 1.0, 1.0]));
    let e = json(&ratbez(&["energy", p.to_str().unwrap()]));
    let values = e["curves"][0]["segments"].as_array().unwrap();
    // A line and a collinear end have κ = 0 there: values exist; the quartic's by Prop. 2.3.
    assert!(values.iter().all(|v| v["value"].as_f64().is_some()), "{values:?}");
    assert_eq!(values[1]["value"], 0.0);
}

#[test]
fn energy_and_fair_fail_cleanly_on_bad_input() {
    let cases = [
        (
            "bounds-inverted.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "q", "segments": [ { "points": [[0,0],[1,1],[2,1],[3,0]], "weights": [1,1,1,1] } ], "fairing": { "criterion": "stiffness", "weight_bounds": [2, 1] } } ] }"#,
            "curves[0] \"q\".fairing.weight_bounds: the upper bound must be finite and ≥ the lower bound 2",
        ),
        (
            "no-alpha-beta.json",
            r#"{ "ratbez": 1, "curves": [ { "name": "q", "segments": [ { "points": [[0,0],[1,1],[2,1],[3,0]], "weights": [1,1,1,1] } ], "fairing": { "criterion": "stiffness", "alpha": 0, "beta": 0 } } ] }"#,
            "α + β must be > 0",
        ),
    ];
    for cmd in ["energy", "fair"] {
        for (name, text, needle) in cases {
            let p = scratch(name, text);
            expect_error(&[cmd, p.to_str().unwrap()], needle);
        }
        expect_error(&[cmd, "/no/such.json"], "/no/such.json");
    }
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    expect_error(&["fair", a.to_str().unwrap(), "-o", "/no/such/dir/out.json"], "/no/such/dir/out.json");
}

#[test]
fn eval_surfaces() {
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig18-high-corner-curvature.json");
    let v = json(&ratbez(&["eval", a.to_str().unwrap(), "--at-uv", "0:0,0.5:0.5"]));
    let s = &v["surfaces"][0]["patches"][0]["samples"];
    // Bicubic, unit weights: X(0,0) = b00, Xu = 3(b10 − b00), Xv = 3(b01 − b00), Xuv = 9(b11 − b10 − b01 + b00).
    let f = |x: &serde_json::Value| -> Vec<f64> { x.as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect() };
    assert_eq!(f(&s[0]["point"]), vec![0.0, 0.0, 0.0]);
    assert_eq!(f(&s[0]["du"]), vec![3.0, 0.0, 4.5]);
    assert_eq!(f(&s[0]["dv"]), vec![0.0, 3.0, 4.5]);
    let duv = f(&s[0]["duv"]);
    assert!((duv[2] - 9.0 * (1.0 - 1.5 - 1.5)).abs() < 1e-12 && duv[0].abs() < 1e-12, "{duv:?}");
    // The normal is Xu×Xv normalised.
    let nrm = f(&s[0]["normal"]);
    let c: [f64; 3] = [0.0 * 4.5 - 4.5 * 3.0, 4.5 * 0.0 - 3.0 * 4.5, 9.0];
    let l = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    for k in 0..3 {
        assert!((nrm[k] - c[k] / l).abs() < 1e-12);
    }
    for key in ["gaussian", "mean", "k1", "k2", "duu", "dvv", "uv"] {
        assert!(!s[1][key].is_null(), "{key}");
    }
    // A plane: K = H = 0.
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig19-planar-bicubic-8-1-8.json");
    let v = json(&ratbez(&["eval", a.to_str().unwrap(), "--at-uv", "0.3:0.7"]));
    let s = &v["surfaces"][0]["patches"][0]["samples"][0];
    assert!(s["gaussian"].as_f64().unwrap().abs() < 1e-12 && s["mean"].as_f64().unwrap().abs() < 1e-12);
    // Triangles: the corner is b300.
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig22-cubic-triangle.json");
    let v = json(&ratbez(&["eval", a.to_str().unwrap(), "--at-bary", "1:0:0,0.2:0.3:0.5"]));
    let s = &v["surfaces"][0]["patches"][0]["samples"];
    assert_eq!(f(&s[0]["point"]), vec![0.0, 0.0, 0.0]);
    assert!(!s[1]["gaussian"].is_null() && !s[1]["normal"].is_null());
}

#[test]
fn malformed_surfaces_fail_cleanly() {
    let cases = [
        (r#"{ "type": "quad", "points": [], "weights": [] }"#, "unknown variant `quad`"),
        (
            r#"{ "type": "tensor", "points": [[[0,0],[1,0]],[[0,1],[1,1]]], "weights": [[1,1],[1,1]], "colour": 1 }"#,
            "unknown field `colour`",
        ),
        (
            r#"{ "type": "tensor", "points": [[[0,0],[1,0]],[[0,1]]], "weights": [[1,1],[1,1]] }"#,
            "patches[0].points[1]: row has 1 points",
        ),
        (
            r#"{ "type": "tensor", "points": [[[0,0],[1,0]],[[0,1],[1,1]]], "weights": [[1,1],[1,-1]] }"#,
            "patches[0].weights[1][1]",
        ),
        (
            r#"{ "type": "triangle", "degree": 2, "points": [[0,0],[1,0],[0,1]], "weights": [1,1,1] }"#,
            "degree 2 needs 6 points",
        ),
        (
            r#"{ "type": "triangle", "degree": 1, "points": [[0,0],[1,0],[0,1,"x"]], "weights": [1,1,1] }"#,
            "invalid type",
        ),
    ];
    for (k, (patch, needle)) in cases.iter().enumerate() {
        let doc = format!(r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "s", "patches": [ {patch} ] }} ] }}"#);
        let p = scratch(&format!("surface{k}.json"), &doc);
        expect_error(&["eval", p.to_str().unwrap(), "--at-uv", "0:0"], needle);
    }
    let tensor = r#"{ "type": "tensor", "points": [[[0,0],[1,0]],[[0,1],[1,1]]], "weights": [[1,1],[1,1]] }"#;
    let doc =
        format!(r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "g", "patches": [ {tensor} ], "grid": [2, 2] }} ] }}"#);
    expect_error(&["eval", scratch("grid.json", &doc).to_str().unwrap(), "--at-uv", "0:0"], "needs 4 patches");
    let doc = format!(
        r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "g", "patches": [ {tensor} ], "fairing": {{ "criterion": "stiffness" }} }} ] }}"#
    );
    expect_error(&["eval", scratch("crit.json", &doc).to_str().unwrap(), "--at-uv", "0:0"], "the triangle criterion");
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig18-high-corner-curvature.json");
    let a = a.to_str().unwrap();
    expect_error(&["eval", a, "--at-uv", "0.5"], "needs 2 numbers");
    expect_error(&["eval", a, "--at-uv", "2:0"], "outside [0, 1]²");
    expect_error(&["eval", a, "--at-bary", "0.5:0.5:0.5"], "not barycentric");
}

#[test]
fn fair_with_g2_reports_every_joint() {
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "oval", "closed": true, "segments": [
        { "points": [[3,0],[3,1],[1.8,2],[0,2]], "weights": [1,1,1,1] },
        { "points": [[0,2],[-1.2,2],[-3,1.4],[-3,0]], "weights": [1,1,1,1] },
        { "points": [[-3,0],[-3,-1.1],[-1.5,-2],[0,-2]], "weights": [1,1,1,1] },
        { "points": [[0,-2],[1.95,-2],[3,-0.9],[3,0]], "weights": [1,1,1,1] } ],
        "fairing": { "criterion": "stiffness", "continuity": "G2" } } ] }"#;
    let p = scratch("oval-g2.json", doc);
    let out = p.with_file_name("oval-g2-out.json");
    let f = ratbez(&["fair", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(f.status.success(), "{}", String::from_utf8_lossy(&f.stderr));
    let v = json(&f);
    let joints = v["curves"][0]["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 4);
    for j in joints {
        assert_eq!(j["reachable"], true);
        let k = j["curvature_after"].as_array().unwrap();
        let (a, b) = (k[0].as_f64().unwrap(), k[1].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-9 * a, "{j}");
    }
    // The written document keeps `continuity` and is G2 by the library's own joint report.
    let written = ratbez::geom::document::read_document(&out).unwrap();
    let c = written.composite(0).unwrap();
    let tol = ratbez::geom::curve::JointTolerances { relative: 1e-9, ..Default::default() };
    assert!(c.joints(&tol).iter().all(|j| j.g2), "{:?}", c.joints(&tol));
    assert_eq!(written.curves[0].fairing.as_ref().unwrap().continuity, Some(ratbez::geom::document::Continuity::G2));
    // With `bending` G2 has no meaning: said, naming the field.
    let bad = scratch("bend-g2.json", &doc.replace(r#""criterion": "stiffness""#, r#""criterion": "bending""#));
    expect_error(&["fair", bad.to_str().unwrap()], "fairing.continuity: \"bending\" fixes every weight");
}

#[test]
fn analyse_reports_inflections_and_joint_numbers() {
    // An S (inflection at t = 1/2 of the first segment) meeting an arch with a curvature jump.
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "s", "segments": [
        { "points": [[0,0],[1,1],[2,-1],[3,0]], "weights": [1,1,1,1] },
        { "points": [[3,0],[4,1],[5,1],[6,0]], "weights": [1,1,1,1] } ] } ] }"#;
    let p = scratch("analyse.json", doc);
    let out = ratbez(&["analyse", p.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    let c = &v["curves"][0];
    assert_eq!(c["planar"], true);
    let f = c["segments"][0]["inflections"].as_array().unwrap();
    assert_eq!(f.len(), 1);
    assert!((f[0]["t"].as_f64().unwrap() - 0.5).abs() < 1e-14);
    assert!(c["segments"][1]["inflections"].as_array().unwrap().is_empty());
    // At the joint: tangents (1, 1) on both sides, G1; curvatures from κ = (n−1)/n·|Δ0×Δ1|/|Δ0|³:
    // left end |(1,−2)×(1,1)|·(2/3)/|(1,1)|³ = 3·(2/3)/2^{3/2}, right start |(1,1)×(1,0)|·(2/3)/2^{3/2}.
    let j = &c["joints"][0];
    assert_eq!((j["g1"].clone(), j["g2"].clone()), (serde_json::json!(true), serde_json::json!(false)));
    let s = 2f64.powf(1.5);
    let (kl, kr) = (2.0 / s, (2.0 / 3.0) / s);
    let k = j["curvature"].as_array().unwrap();
    assert!((k[0].as_f64().unwrap() - kl).abs() < 1e-12 && (k[1].as_f64().unwrap() - kr).abs() < 1e-12, "{j}");
    // The S turns left into the joint ((1,−2)×(1,1) = 3 > 0), the arch right out of it ((1,1)×(1,0) = −1):
    // the curvature vectors point to opposite sides and differ by κl + κr.
    assert!((j["curvature_jump"].as_f64().unwrap() - (kl + kr)).abs() < 1e-12, "{j}");
    assert!((j["curvature_jump_relative"].as_f64().unwrap() - (kl + kr) / kl).abs() < 1e-12);
}

#[test]
fn analyse_reports_the_normal_curvature_jump_across_grid_boundaries() {
    // A plane (x ≤ 0) meets a quarter cylinder of radius 0.5 tangentially along x = 0: G1, and the normal
    // curvature across the boundary jumps from 0 to 1/r = 2.
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let doc = format!(
        r#"{{ "ratbez": 1, "curves": [], "surfaces": [ {{ "name": "plane and cylinder", "grid": [1, 2], "patches": [
        {{ "type": "tensor", "points": [[[-1,0,0],[-1,1,0]],[[0,0,0],[0,1,0]]], "weights": [[1,1],[1,1]] }},
        {{ "type": "tensor", "points": [[[0,0,0],[0,1,0]],[[0.5,0,0],[0.5,1,0]],[[0.5,0,0.5],[0.5,1,0.5]]],
          "weights": [[1,1],[{w},{w}],[1,1]] }} ] }} ] }}"#
    );
    let p = scratch("analyse-grid.json", &doc);
    let out = ratbez(&["analyse", p.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let b = &json(&out)["surfaces"][0]["boundaries"][0];
    assert_eq!(b["g1"], true, "{b}");
    assert!((b["normal_curvature_jump"].as_f64().unwrap() - 2.0).abs() < 1e-9, "{b}");
}

#[test]
fn analyse_reports_curvature_extrema_of_planar_segments() {
    // The symmetric S: κ(1 − t) = −κ(t), so its extrema come in a pair t, 1 − t with opposite curvature,
    // one maximum and one minimum.
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "s", "segments": [
        { "points": [[0,0],[1,1],[2,-1],[3,0]], "weights": [1,1,1,1] } ] } ] }"#;
    let p = scratch("analyse-extrema.json", doc);
    let out = ratbez(&["analyse", p.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let e = json(&out)["curves"][0]["segments"][0]["curvature_extrema"].as_array().unwrap().clone();
    assert_eq!(e.len(), 2, "{e:?}");
    let t = |k: usize| e[k]["t"].as_f64().unwrap();
    let c = |k: usize| e[k]["curvature"].as_f64().unwrap();
    assert!((t(0) + t(1) - 1.0).abs() < 1e-12, "{e:?}");
    assert!((c(0) + c(1)).abs() < 1e-9 * c(0).abs(), "{e:?}");
    assert_ne!(e[0]["kind"], e[1]["kind"]);
}

#[test]
fn a_large_faired_document_is_written_whole_and_the_same_for_every_thread_count() {
    // 5000 segments: from this many the document is parsed on the pool, written to its file as it is
    // serialised and freed off the critical path; the report string is sized in advance.
    let file = scratch("arches-5000.json", &common::fixtures::quintic_arches(5000));
    let outs: Vec<_> = ["1", "2"]
        .iter()
        .map(|jobs| {
            let out = file.with_file_name(format!("arches-5000-faired-{jobs}.json"));
            let run = ratbez(&["fair", file.to_str().unwrap(), "-o", out.to_str().unwrap(), "--jobs", jobs]);
            assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
            (run.stdout, std::fs::read(&out).unwrap())
        })
        .collect();
    assert!(outs[0] == outs[1], "--jobs 2 wrote another report or document");
    let report: serde_json::Value = serde_json::from_slice(&outs[0].0).unwrap();
    let doc = ratbez::geom::document::Document::from_json(std::str::from_utf8(&outs[0].1).unwrap()).unwrap();
    let reported = report["curves"][0]["segments"].as_array().unwrap();
    assert_eq!((reported.len(), doc.curves[0].segments.len()), (5000, 5000));
    for (r, s) in reported.iter().zip(&doc.curves[0].segments) {
        let w: Vec<f64> = r["weights"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(w, s.weights);
    }
}

#[test]
fn fair_energy_and_eval_give_the_same_report_for_every_thread_count() {
    // 600 segments: above the count from which segments are faired on the thread pool.
    let file = scratch("arches-600.json", &common::fixtures::quintic_arches(600));
    let run = |jobs: &str| ratbez(&["fair", file.to_str().unwrap(), "--jobs", jobs]);
    let one = run("1");
    assert!(one.status.success(), "{}", String::from_utf8_lossy(&one.stderr));
    assert_eq!(json(&one)["curves"][0]["segments"].as_array().unwrap().len(), 600);
    for jobs in ["2", "3"] {
        let many = run(jobs);
        assert_eq!(many.status.code(), one.status.code());
        assert!(many.stdout == one.stdout, "--jobs {jobs} printed a different report");
    }
    expect_error(&["fair", file.to_str().unwrap(), "--jobs", "0"], "--jobs");
    let energy = |jobs: &str| ratbez(&["energy", file.to_str().unwrap(), "--jobs", jobs]).stdout;
    assert!(energy("1") == energy("2"), "energy differs between thread counts");
    let eval = |jobs: &str| ratbez(&["eval", file.to_str().unwrap(), "--at", "0,0.3,1", "--jobs", jobs]).stdout;
    assert!(eval("1") == eval("2"), "eval differs between thread counts");
    // Not a terminal here: no progress bar on stderr, with or without --quiet, and the same report.
    let quiet = ratbez(&["fair", file.to_str().unwrap(), "--quiet"]);
    assert!(quiet.stdout == one.stdout);
    for out in [&one, &quiet] {
        assert!(!String::from_utf8_lossy(&out.stderr).contains("fairing"), "{}", String::from_utf8_lossy(&out.stderr));
    }
    // Patches faired on their own go on the pool too: 400 bicubics under plate and under twist.
    for criterion in [None, Some("twist")] {
        let file = scratch("patches-400.json", &common::fixtures::bicubic_patches(400, criterion));
        let run = |jobs: &str| ratbez(&["fair", file.to_str().unwrap(), "--jobs", jobs]);
        let one = run("1");
        // Under twist most of these corners are Remark 4.5's (a negative optimum): reported, exit code 1.
        assert_eq!(
            one.status.success(),
            criterion.is_none(),
            "{criterion:?}: {}",
            String::from_utf8_lossy(&one.stderr)
        );
        assert_eq!(json(&one)["surfaces"][0]["patches"].as_array().unwrap().len(), 400);
        let many = run("2");
        assert!(many.stdout == one.stdout && many.stderr == one.stderr, "{criterion:?}: --jobs 2 printed otherwise");
        assert_eq!(many.status.code(), one.status.code());
        let energy = |jobs: &str| ratbez(&["energy", file.to_str().unwrap(), "--jobs", jobs]).stdout;
        assert!(energy("1") == energy("2"), "{criterion:?}: energy differs between thread counts");
    }
}

/// A bilinear patch (as `import` makes of a planar face) and a triangle too small for (6.1) are left as they
/// are with their reasons; the bicubic patch beside them and the curve are faired, and `energy` gives the
/// values that exist.
#[test]
fn patches_the_criterion_does_not_apply_to_do_not_sink_the_document() {
    let doc = r#"{ "ratbez": 1,
      "curves": [ { "name": "c", "segments": [ { "points": [[0,0],[1,2],[3,2],[4,0]], "weights": [1,1,1,1] } ] } ],
      "surfaces": [
        { "name": "planar", "patches": [ { "type": "tensor", "points": [[[0,0,0],[0,1,0]],[[1,0,0],[1,1,0]]], "weights": [[1,2],[1,1]] } ] },
        { "name": "bump", "patches": [ { "type": "tensor",
            "points": [[[0,0,0],[0,1,0],[0,2,0],[0,3,0]],[[1,0,0],[1,1,2],[1,2,2],[1,3,0]],[[2,0,0],[2,1,2],[2,2,2],[2,3,0]],[[3,0,0],[3,1,0],[3,2,0],[3,3,0]]],
            "weights": [[1,1,1,1],[1,2,2,1],[1,2,2,1],[1,1,1,1]] } ] },
        { "name": "flat triangle", "patches": [ { "type": "triangle", "degree": 1, "points": [[0,0,0],[1,0,0],[0,1,0]], "weights": [1,1,1] } ] } ] }"#;
    let p = scratch("mixed-patches.json", doc);
    let out = p.with_file_name("mixed-patches-out.json");
    let f = ratbez(&["fair", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(f.status.code(), Some(0), "{}", String::from_utf8_lossy(&f.stderr));
    let v = json(&f);
    assert!(
        ["verified_minimum", "bounded_minimum"].contains(&v["curves"][0]["segments"][0]["outcome"].as_str().unwrap())
    );
    let planar = &v["surfaces"][0]["patches"][0];
    assert_eq!(planar["outcome"], "nothing_to_fair", "{planar}");
    assert!(planar["termination"].as_str().unwrap().contains("degree (1, 1)"), "{planar}");
    assert!(
        ["verified_minimum", "bounded_minimum"].contains(&v["surfaces"][1]["patches"][0]["outcome"].as_str().unwrap())
    );
    let triangle = &v["surfaces"][2]["patches"][0];
    assert_eq!(triangle["outcome"], "nothing_to_fair", "{triangle}");
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(written["surfaces"][0]["patches"][0]["weights"], serde_json::json!([[1.0, 2.0], [1.0, 1.0]]));
    let e = json(&ratbez(&["energy", p.to_str().unwrap()]));
    assert!(e["surfaces"][0]["patches"][0]["value"].is_null());
    assert!(e["surfaces"][0]["patches"][0]["reason"].as_str().unwrap().contains("degree (1, 1)"));
    assert!(e["surfaces"][1]["patches"][0]["value"].as_f64().unwrap() > 0.0);
}

/// `import` gives every curve and surface a fairing and says which; a user's own fairing stays.
#[test]
fn import_sets_and_reports_the_fairing() {
    let igs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/occt-shapes.igs");
    let out = scratch("imported.json", "");
    let r = ratbez(&["import", igs.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0));
    let v = json(&r);
    let want = serde_json::json!({ "criterion": "stiffness-integral", "weight_bounds": [0.1, 10.0] });
    assert_eq!(v["fairing"]["curves"], want);
    assert_eq!(v["fairing"]["surfaces"], serde_json::json!({ "criterion": "plate", "weight_bounds": [0.1, 10.0] }));
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    for c in doc["curves"].as_array().unwrap() {
        assert_eq!(c["fairing"], want);
    }
    // Changed by the user, the fairing is what `fair` uses.
    let mut edited = doc.clone();
    edited["curves"][0]["fairing"] = serde_json::json!({ "criterion": "bending-integral" });
    let p = scratch("imported-edited.json", &edited.to_string());
    let f = json(&ratbez(&["fair", p.to_str().unwrap()]));
    assert_eq!(f["curves"][0]["criterion"], "bending-integral");
    assert_eq!(f["curves"][1]["criterion"], "stiffness-integral");
}

/// A B-spline's joints are its interior knots: `analyse` gives each knot's multiplicity k and the C^(p−k)
/// its knot vector promises, which the measured `c1`/`c2` beside it confirm (OpenCASCADE's cubic with a
/// simple knot at 0.4 and a double one at 0.7), and each face's area over its trim.
#[test]
fn analyse_gives_a_bsplines_knot_continuity_and_a_faces_trimmed_area() {
    let dir = std::env::temp_dir().join(format!("ratbez-knots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let doc = dir.join("shapes.json");
    let fixture = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/occt-shapes.step");
    assert!(ratbez(&["import", fixture, "-o", doc.to_str().unwrap()]).status.success());
    let out = ratbez(&["analyse", doc.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let joints = v["curves"][0]["joints"].as_array().unwrap();
    let got: Vec<(f64, u64, u64)> = joints
        .iter()
        .map(|j| {
            (j["knot"].as_f64().unwrap(), j["multiplicity"].as_u64().unwrap(), j["knot_continuity"].as_u64().unwrap())
        })
        .collect();
    assert_eq!(got, vec![(0.4, 1, 2), (0.7, 2, 1)]);
    for j in joints {
        let k = j["knot_continuity"].as_u64().unwrap();
        assert_eq!(j["c1"] == true, k >= 1, "{j}");
        assert_eq!(j["c2"] == true, k >= 2, "{j}");
    }
    let face = &v["surfaces"][0];
    assert_eq!(face["trimmed"], true);
    assert!(face["area"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(&dir).ok();
}
