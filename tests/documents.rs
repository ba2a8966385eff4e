//! Documents: every asset validates and round-trips exactly; thesis set-ups behave as the thesis says.

use std::path::Path;

use ratbez::geom::curve::{JointTolerances, ParamCurve};
use ratbez::geom::document::{
    read_document, save_atomic, At, CriterionName, Document, FairingSpec, DEFAULT_WEIGHT_BOUNDS,
};

fn asset(name: &str) -> Document {
    read_document(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(name)).unwrap()
}

#[test]
fn assets_round_trip_exactly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let doc = read_document(&p).unwrap();
        let again = Document::from_json(&doc.to_json()).unwrap();
        assert_eq!(doc, again, "{}", p.display());
        // The JSON values are equal too (no field invented or lost).
        let a: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        let b: serde_json::Value = serde_json::from_str(&doc.to_json()).unwrap();
        // Numbers compare as numbers (1 and 1.0 are the same value).
        assert_eq!(normalise(a), normalise(b), "{}", p.display());
    }
}

#[test]
fn defaults_and_two_dimensional_points() {
    let doc = Document::from_json(
        r#"{ "ratbez": 1, "curves": [ { "name": "c", "segments": [
            { "points": [[0,0],[1,1],[2,0]], "weights": [1,2,1] },
            { "points": [[2,0],[3,-1],[4,0]], "weights": [1,1,1] } ] } ] }"#,
    )
    .unwrap();
    let c = doc.composite(0).unwrap();
    assert_eq!(c.knots(), vec![0.0, 1.0, 2.0]);
    assert!(!c.is_closed());
    assert_eq!(c.segments()[0].points()[1].z, 0.0);
    assert!(doc.surfaces.is_empty());
    // Writing keeps 2-D points 2-D and leaves out absent intervals.
    let text = doc.to_json();
    assert!(!text.contains("interval"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["curves"][0]["segments"][0]["points"][1].as_array().unwrap().len(), 2, "{text}");
}

#[test]
fn fairing_object() {
    let doc = asset("fig17-cubic-3-3-3.json");
    let f = doc.curves[1].fairing.as_ref().unwrap();
    // Without `weight_bounds` the default applies; "none" leaves only ω > 0, and both write back as read.
    assert_eq!(f.weight_bounds(), Some(DEFAULT_WEIGHT_BOUNDS));
    for (text, bounds) in [(r#""none""#, None), ("[0.25, 4]", Some((0.25, 4.0)))] {
        let json = format!(r#"{{ "criterion": "stiffness", "weight_bounds": {text} }}"#);
        let spec: FairingSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(spec.weight_bounds(), bounds);
        let again: FairingSpec = serde_json::from_str(&serde_json::to_string(&spec).unwrap()).unwrap();
        assert_eq!(again, spec);
    }
    assert_eq!(f.criterion, CriterionName::Stiffness);
    assert_eq!(f.at(), At::Params(0.2, 0.8));
    assert_eq!(doc.curves[0].fairing.as_ref().unwrap().at(), At::Ends);
    assert_eq!((f.alpha(), f.beta(), f.a0(), f.a1()), (0.8, 0.2, 0.5, 0.5));
    let bad = [
        (r#"{ "criterion": "stiffness", "at": [0.5, 0.2] }"#, "needs 0 < a < b < 1"),
        (r#"{ "criterion": "stiffness", "at": "middle" }"#, "\"ends\" or a pair"),
        (r#"{ "criterion": "stiffness", "alpha": -1 }"#, "alpha: must be finite and ≥ 0"),
        (r#"{ "criterion": "stiffness", "fixed": [7] }"#, "weight index 7"),
        (r#"{ "criterion": "stiffness", "weight_bounds": [0, 1] }"#, "lower bound must be finite and > 0"),
        (r#"{ "criterion": "stiffness", "weight_bounds": [2, 1] }"#, "upper bound must be finite and ≥"),
        (r#"{ "criterion": "stiffness", "weight_bounds": "tight" }"#, "\"none\" or a pair [lo, hi]"),
        (r#"{ "criterion": "stiffness", "weight_bounds": [0.1, 1, 2] }"#, "invalid length 3"),
        (
            r#"{ "criterion": "bending", "weight_bounds": [0.1, 10] }"#,
            "weight_bounds: criterion \"bending\" is a closed form",
        ),
        (r#"{ "criterion": "stiffness", "continuity": "G2", "weight_bounds": [0.1, 10] }"#, "no weight bounds"),
        (r#"{ "criterion": "bending-integral", "alpha": 1 }"#, "has no α, β"),
        (r#"{ "criterion": "stiffness", "gamma": 1 }"#, "unknown field `gamma`"),
    ];
    for (fairing, needle) in bad {
        let text = format!(
            r#"{{ "ratbez": 1, "curves": [ {{ "name": "q", "segments": [ {{ "points": [[0,0],[1,1],[2,1],[3,0],[4,0]], "weights": [1,1,1,1,1] }} ], "fairing": {fairing} }} ] }}"#
        );
        let e = Document::from_json(&text).unwrap_err().to_string();
        assert!(e.contains(needle), "{fairing}: {e}");
    }
}

#[test]
fn fig13_standard_form_matches_the_thesis() {
    // Thesis Fig. 13: weights (1, 1, 1, 20) become (1, 0.37, 0.14, 1).
    let doc = asset("fig13-weights-1-1-1-20.json");
    let c = doc.composite(0).unwrap();
    let (s, r) = c.segments()[0].standard_form().unwrap();
    let w = s.weights();
    assert_eq!((w[0], w[3]), (1.0, 1.0));
    assert!((w[1] - 0.37).abs() < 0.005 && (w[2] - 0.14).abs() < 0.005, "{w:?}");
    for t in [0.1, 0.5, 0.9] {
        assert!((s.eval(r.new_of_old(t)) - c.segments()[0].eval(t)).length() < 1e-12);
    }
}

#[test]
fn composite_assets_have_the_joints_they_were_built_with() {
    for name in ["fig12-cubic-four-segments.json", "fig15-closed-5-4-4-5.json"] {
        let doc = asset(name);
        let c = doc.composite(0).unwrap();
        let joints = c.joints(&JointTolerances::default());
        assert_eq!(joints.len(), if c.is_closed() { c.segments().len() } else { c.segments().len() - 1 });
        assert!(joints.iter().all(|j| j.g1), "{name}: {joints:?}");
    }
    let degrees: Vec<usize> =
        asset("fig15-closed-5-4-4-5.json").composite(0).unwrap().segments().iter().map(|s| s.degree()).collect();
    assert_eq!(degrees, vec![5, 4, 4, 5]);
}

#[test]
fn atomic_save_replaces_the_file() {
    let dir = std::env::temp_dir().join(format!("ratbez-doc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("out.json");
    std::fs::write(&p, "old").unwrap();
    let doc = asset("fig14-degree4.json");
    save_atomic(&p, &doc.to_json()).unwrap();
    assert_eq!(read_document(&p).unwrap(), doc);
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 1, "{left:?}");
    // A target in a missing directory is an error, not a panic.
    assert!(save_atomic(&dir.join("missing/out.json"), "x").is_err());
}

fn normalise(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) => serde_json::json!(n.as_f64().unwrap()),
        Value::Array(a) => Value::Array(a.into_iter().map(normalise).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, normalise(v))).collect()),
        other => other,
    }
}
