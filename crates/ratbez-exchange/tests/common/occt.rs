//! Files written by OpenCASCADE (`tests/fixtures/make_occt_fixtures.py`) against OpenCASCADE's own
//! evaluation of them (`occt-reference.json`).

use ratbez_core::assert_near;
use ratbez_core::document::{Document, Patch};
use serde_json::Value;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures");

/// The fixture's bytes and its reference entry.
pub fn fixture(name: &str) -> (Vec<u8>, Value) {
    fixture_in("occt-reference.json", name)
}

/// A fixture file and OpenCASCADE's evaluation of it from the reference file `references`.
pub fn fixture_in(references: &str, name: &str) -> (Vec<u8>, Value) {
    let bytes = std::fs::read(format!("{FIXTURES}/{name}")).unwrap();
    let all: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{FIXTURES}/{references}")).unwrap()).unwrap();
    (bytes, all[name].clone())
}

fn vec3(v: &Value) -> glam::DVec3 {
    glam::DVec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
}

/// Every reference curve against the imported one of the same index: B-splines and lines at every
/// sample (point and X'(u): the document keeps the file's parameter), conics at the samples that fall on
/// a segment end (inside a piece the rational parameter is not the angle). `v_knots` are the surface's
/// knots in v (the fixture script's), to place the samples on the patches (one span in u).
pub fn check(doc: &Document, reference: &Value, v_knots: &[f64], what: &str) {
    let curves = reference["curves"].as_array().unwrap();
    assert_eq!(doc.curves.len(), curves.len(), "{what}: curves");
    for (i, r) in curves.iter().enumerate() {
        let c = doc.composite(i).unwrap();
        let kind = r["kind"].as_str().unwrap();
        let mut ends = 0;
        for s in r["samples"].as_array().unwrap() {
            let u = s["u"].as_f64().unwrap();
            let (p, d1) = (vec3(&s["point"]), vec3(&s["d1"]));
            let tol = 1e-11 * (1.0 + p.length());
            if kind == "Geom_Circle" || kind == "Geom_Ellipse" {
                for seg in c.segments() {
                    for (t, end) in [(0.0, seg.interval()[0]), (1.0, seg.interval()[1])] {
                        if (end - u).abs() < 1e-12 {
                            assert_near!(
                                seg.eval_d3(t)[0],
                                p,
                                tol,
                                "{what}: curve {i} ({kind}) at its segment end u = {u}"
                            );
                            ends += 1;
                        }
                    }
                }
                continue;
            }
            // A line's parameter is affine in any format's (IGES: [0, 1]; OpenCASCADE: arclength).
            let (ours, rate) = if kind == "Geom_Line" {
                let (r, d) = ([r["range"][0].as_f64().unwrap(), r["range"][1].as_f64().unwrap()], c.domain());
                (d[0] + (u - r[0]) / (r[1] - r[0]) * (d[1] - d[0]), (d[1] - d[0]) / (r[1] - r[0]))
            } else {
                (u, 1.0)
            };
            let (k, t) = c.locate(ours).unwrap();
            let d = c.segments()[k].eval_d3_u(t);
            assert_near!(d[0], p, tol, "{what}: curve {i} ({kind}) point at u = {u}");
            assert_near!(d[1] * rate, d1, 1e-11 * (1.0 + d1.length()), "{what}: curve {i} ({kind}) X' at u = {u}");
        }
        if kind == "Geom_Circle" || kind == "Geom_Ellipse" {
            assert!(ends >= 2, "{what}: curve {i} ({kind}): only {ends} segment ends among the samples");
        }
    }
    let surfaces = reference["surfaces"].as_array().unwrap();
    assert_eq!(doc.surfaces.len(), surfaces.len(), "{what}: surfaces");
    for (i, r) in surfaces.iter().enumerate() {
        let s = doc.surface(i).unwrap();
        let b: Vec<f64> = r["bounds"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert_eq!(s.patches.len(), v_knots.len() - 1, "{what}: surface {i}: one patch per v span");
        for smp in r["samples"].as_array().unwrap() {
            let (u, v) = (smp["u"].as_f64().unwrap(), smp["v"].as_f64().unwrap());
            let row = (0..v_knots.len() - 1).rev().find(|&k| v >= v_knots[k]).unwrap().min(v_knots.len() - 2);
            let Patch::Tensor(t) = &s.patches[row] else { panic!("{what}: a tensor patch") };
            let (a, bb) = ((u - b[0]) / (b[1] - b[0]), (v - v_knots[row]) / (v_knots[row + 1] - v_knots[row]));
            let p = vec3(&smp["point"]);
            assert_near!(t.eval(a, bb), p, 1e-11 * (1.0 + p.length()), "{what}: surface {i} at ({u}, {v})");
        }
    }
}
