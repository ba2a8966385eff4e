//! `ratbez import` and `ratbez export`: every asset through every format and back, the summaries, and
//! hostile files (truncated, binary, wrong references, bad weights and knots) that must fail with exit 1
//! and a message naming the entity or line, never a panic.

use std::path::PathBuf;

mod common;
use common::{assets, ratbez};

fn scratch(name: &str, contents: &[u8]) -> PathBuf {
    let p = common::scratch_in("exchange", name, "");
    std::fs::write(&p, contents).unwrap();
    p
}

fn json(bytes: &[u8]) -> serde_json::Value {
    serde_json::from_slice(bytes).unwrap()
}

#[test]
fn every_asset_goes_through_every_format_and_back() {
    for a in assets() {
        let doc = json(&std::fs::read(&a).unwrap());
        let curves = doc["curves"].as_array().map_or(0, Vec::len);
        let surfaces = doc["surfaces"].as_array().map_or(0, Vec::len);
        for ext in ["step", "stp", "igs", "iges", "dxf", "svg"] {
            let file = scratch(&format!("{}.{ext}", a.file_stem().unwrap().to_string_lossy()), b"");
            let out = ratbez(&["export", a.to_str().unwrap(), "-o", file.to_str().unwrap()]);
            assert!(out.status.success(), "{a:?} → {ext}: {}", String::from_utf8_lossy(&out.stderr));
            let summary = json(&out.stdout);
            assert_eq!(summary["curves"], curves);
            let holds_surfaces = matches!(ext, "step" | "stp" | "igs" | "iges");
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                summary["skipped"].as_array().unwrap().is_empty(),
                holds_surfaces || surfaces == 0,
                "{a:?} → {ext}: {summary}"
            );
            if !holds_surfaces && surfaces > 0 {
                assert!(stderr.contains("not written"), "{ext}: the surfaces left out are named on stderr: {stderr}");
            }
            let back = scratch(&format!("{}-{ext}.json", a.file_stem().unwrap().to_string_lossy()), b"");
            let out = ratbez(&["import", file.to_str().unwrap(), "-o", back.to_str().unwrap()]);
            assert!(out.status.success(), "{a:?} ← {ext}: {}", String::from_utf8_lossy(&out.stderr));
            let summary = json(&out.stdout);
            assert_eq!(summary["curves"], curves, "{a:?} ← {ext}");
            assert_eq!(summary["surfaces"], if holds_surfaces { surfaces } else { 0 }, "{a:?} ← {ext}");
            // The written document is a valid document the other commands read.
            let eval = ratbez(&["eval", back.to_str().unwrap(), "--at", "0.5"]);
            assert!(eval.status.success() || curves == 0, "{a:?} ← {ext}: {}", String::from_utf8_lossy(&eval.stderr));
        }
    }
}

fn expect_failure(name: &str, contents: &[u8], needles: &[&str]) {
    let file = scratch(name, contents);
    let out_json = scratch(&format!("{name}.json"), b"untouched");
    let out = ratbez(&["import", file.to_str().unwrap(), "-o", out_json.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{name}: exit 1, got {:?}: {stderr}", out.status);
    for n in needles {
        assert!(stderr.contains(n), "{name}: the message names {n:?}: {stderr}");
    }
    assert_eq!(std::fs::read(&out_json).unwrap(), b"untouched", "{name}: nothing written");
}

/// An import that reads the file but skips an entity: exit 0, the entity and the reason named in the summary's
/// `skipped` and on stderr, the document written.
fn expect_skipped(name: &str, contents: &[u8], needles: &[&str]) -> serde_json::Value {
    let file = scratch(name, contents);
    let out_json = scratch(&format!("{name}.json"), b"untouched");
    let out = ratbez(&["import", file.to_str().unwrap(), "-o", out_json.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{name}: read with the entity skipped, got {:?}: {stderr}", out.status);
    let summary = json(&out.stdout);
    let skipped = summary["skipped"].to_string();
    for n in needles {
        assert!(stderr.contains(n), "{name}: stderr names {n:?}: {stderr}");
        assert!(skipped.contains(n), "{name}: the skipped list names {n:?}: {skipped}");
    }
    assert_ne!(std::fs::read(&out_json).unwrap(), b"untouched", "{name}: the document is written");
    summary
}

fn step_of(asset: &str) -> String {
    let file = scratch(&format!("{asset}.step"), b"");
    let a = assets().into_iter().find(|p| p.file_name().unwrap() == asset).unwrap();
    assert!(ratbez(&["export", a.to_str().unwrap(), "-o", file.to_str().unwrap()]).status.success());
    std::fs::read_to_string(file).unwrap()
}

/// A file that is not STEP at all fails naming the line; an entity that cannot be read is skipped naming
/// itself and why, and the rest of the file is read (as OpenCASCADE reads such files).
#[test]
fn hostile_step_files_fail_or_skip_with_the_entity_or_line() {
    let good = step_of("fig12-cubic-four-segments.json");
    expect_failure("truncated.step", &good.as_bytes()[..good.len() / 2], &["STEP line"]);
    expect_failure("binary.step", b"ISO-10303-21;\0\x01\x02\xff", &["binary"]);
    expect_failure("empty.step", b"", &["not a STEP file"]);
    // The rational curve's first weight made negative, then zero.
    let rational = step_of("fig13-weights-1-1-1-20.json");
    for (w, name) in [("-1.0", "negative"), ("0.0", "zero")] {
        let bad = rational.replacen("RATIONAL_B_SPLINE_CURVE((1.0,", &format!("RATIONAL_B_SPLINE_CURVE(({w},"), 1);
        assert_ne!(bad, rational, "the fixture has the weight list");
        expect_skipped(&format!("{name}-weight.step"), bad.as_bytes(), &["B_SPLINE_CURVE", "weight 0 is"]);
    }
    // Knots that decrease: the interior knot 1 written as 5.
    let dec = good.replacen("(0.0,1.0,2.0,3.0,4.0)", "(0.0,5.0,2.0,3.0,4.0)", 1);
    assert_ne!(dec, good, "the fixture has the knot list");
    let summary = expect_skipped("decreasing-knots.step", dec.as_bytes(), &["B_SPLINE_CURVE", "knots decrease"]);
    assert_eq!(summary["curves"], 0, "the one curve was skipped");
    // A reference to an instance that does not exist.
    let at = good.find("GEOMETRIC_CURVE_SET('curves',(#").unwrap() + "GEOMETRIC_CURVE_SET('curves',(".len();
    let end = at + good[at..].find([',', ')']).unwrap();
    let bad = format!("{}#99999{}", &good[..at], &good[end..]);
    expect_skipped("dangling.step", bad.as_bytes(), &["#99999"]);
    expect_failure("unknown.xyz", b"whatever", &["unknown file format"]);
}

#[test]
fn hostile_iges_dxf_and_svg_files_fail_cleanly() {
    let a = assets().into_iter().find(|p| p.file_name().unwrap() == "fig14-degree4.json").unwrap();
    let igs = scratch("fig14.igs", b"");
    assert!(ratbez(&["export", a.to_str().unwrap(), "-o", igs.to_str().unwrap()]).status.success());
    let text = std::fs::read_to_string(&igs).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    expect_failure("truncated.igs", lines[..lines.len() - 3].join("\n").as_bytes(), &["IGES"]);
    expect_failure("binary.igs", b"\0\0\0\x07", &["binary"]);
    let short: String = text.lines().map(|l| &l[..40]).collect::<Vec<_>>().join("\n");
    expect_failure("short-records.igs", short.as_bytes(), &["IGES line 1", "columns"]);
    expect_failure("garbage.dxf", b"  0\nSECTION\n  2\nENTITIES\n  0\nLINE\n 10\nnot a number\n", &["DXF"]);
    expect_skipped(
        "broken.svg",
        b"<svg xmlns='http://www.w3.org/2000/svg'><path d='M 0 0 L'/></svg>",
        &["SVG", "path"],
    );
    expect_failure("not-xml.svg", b"<svg><g></svg>", &["SVG line 1"]);
}

/// `import` names the length unit, and for a STEP file with contexts in different units each context's.
#[test]
fn the_import_summary_names_each_contexts_unit() {
    let inch = std::fs::read(format!("{}/tests/fixtures/occt-units-in.step", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let file = scratch("inch.step", &inch);
    let out_json = scratch("inch.json", b"");
    let out = ratbez(&["import", file.to_str().unwrap(), "-o", out_json.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = json(&out.stdout);
    assert_eq!((summary["unit"].as_str(), summary["scale"].as_f64()), (Some("inch"), Some(25.4)));
    // OpenCASCADE writes a context per shape, all in inches: no list.
    assert!(summary.get("contexts").is_none(), "{summary}");
    // A second context in centimetres with a curve of its own.
    let extra = "#9001=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.CENTI.,.METRE.));\n\
        #9002=(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.));\n\
        #9003=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#9001,#9002))REPRESENTATION_CONTEXT('cm','3D'));\n\
        #9004=CARTESIAN_POINT('',(0.,0.,0.));\n#9005=CARTESIAN_POINT('',(1.,0.,0.));\n\
        #9006=B_SPLINE_CURVE_WITH_KNOTS('cm',1,(#9004,#9005),.UNSPECIFIED.,.F.,.F.,(2,2),(0.,1.),.UNSPECIFIED.);\n\
        #9007=GEOMETRIC_CURVE_SET('',(#9006));\n\
        #9008=GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('',(#9007),#9003);\nENDSEC;";
    let two = String::from_utf8(inch).unwrap().replacen("ENDSEC;\nEND-ISO", &format!("{extra}\nEND-ISO"), 1);
    let file = scratch("two.step", two.as_bytes());
    let out = ratbez(&["import", file.to_str().unwrap(), "-o", out_json.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = json(&out.stdout);
    let units: Vec<(String, f64)> = summary["contexts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["unit"].as_str().unwrap().to_string(), c["scale"].as_f64().unwrap()))
        .collect();
    assert!(units.len() >= 2 && units.iter().any(|u| u == &("centimetre".to_string(), 10.0)), "{units:?}");
    assert!(units.iter().any(|u| u == &("inch".to_string(), 25.4)), "{units:?}");
}

/// `eval` reports a reversed face's outward normal (OpenCASCADE's, tests/fixtures/occt-orientation-reference.json)
/// and the mean curvature of that side.
#[test]
fn eval_gives_a_reversed_faces_outward_normal() {
    let fixtures = format!("{}/tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let doc = scratch("orientation.json", b"");
    let out = ratbez(&["import", &format!("{fixtures}/occt-orientation.step"), "-o", doc.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // (u, v) = (0.2, 0.3) of the file is (0.2, 0.2) on the first patch of each surface.
    let out = ratbez(&["eval", doc.to_str().unwrap(), "--at", "0.5", "--at-uv", "0.2:0.2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report = json(&out.stdout);
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{fixtures}/occt-orientation-reference.json")).unwrap())
            .unwrap();
    let sample = |i: usize| report["surfaces"][i]["patches"][0]["samples"][0].clone();
    for i in 0..2 {
        let (ours, occt) = (&sample(i)["normal"], &reference["faces"][i]["samples"][0]["normal"]);
        for k in 0..3 {
            assert!(
                (ours[k].as_f64().unwrap() - occt[k].as_f64().unwrap()).abs() < 1e-9,
                "face {i}: {ours} against {occt}"
            );
        }
    }
    assert_eq!(sample(0)["mean"].as_f64().unwrap(), -sample(1)["mean"].as_f64().unwrap());
    assert_eq!(sample(0)["gaussian"], sample(1)["gaussian"]);
}
