//! DXF: round trips of the assets' curves, the ezdxf fixture against ezdxf's own evaluation, bad files.

mod common;

use glam::DVec3;
use ratbez_core::assert_near;
use ratbez_core::curve::{CompositeCurve, ParamCurve};
use ratbez_core::document::Document;
use ratbez_exchange::dxf::layer_name;
use ratbez_exchange::{export, import, Format};
use serde_json::Value;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures");

/// The distance from `q` to the curve: the closest of 256 samples per segment, refined by golden-section
/// search on the neighbouring interval.
fn distance_to_curve(c: &CompositeCurve, q: DVec3) -> f64 {
    let mut best = f64::INFINITY;
    for s in c.segments() {
        let d = |t: f64| s.eval(t.clamp(0.0, 1.0)).distance_squared(q);
        let k = (0..=256).min_by(|&a, &b| d(a as f64 / 256.0).total_cmp(&d(b as f64 / 256.0))).unwrap();
        let (mut lo, mut hi) = (((k as f64 - 1.0) / 256.0).max(0.0), ((k as f64 + 1.0) / 256.0).min(1.0));
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if d(a) < d(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        best = best.min(d(0.5 * (lo + hi)).sqrt());
    }
    best
}

fn vec3(v: &Value) -> DVec3 {
    DVec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
}

#[test]
fn curves_written_by_ezdxf_read_as_ezdxf_evaluates_them() {
    let bytes = std::fs::read(format!("{FIXTURES}/ezdxf-curves.dxf")).unwrap();
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{FIXTURES}/ezdxf-reference.json")).unwrap()).unwrap();
    let (doc, report) = import(&bytes, Format::Dxf).unwrap();
    assert_eq!(report.unit, "millimetre");
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    let entities = reference.as_array().unwrap();
    assert_eq!(doc.curves.len(), entities.len());
    for (i, r) in entities.iter().enumerate() {
        let what = format!("{} on layer {}", r["type"], r["layer"]);
        assert_eq!(doc.curves[i].name, r["layer"].as_str().unwrap(), "{what}");
        let c = doc.composite(i).unwrap();
        for p in r["points"].as_array().unwrap() {
            let p = vec3(p);
            assert!(
                distance_to_curve(&c, p) < 1e-11 * (1.0 + p.length()),
                "{what}: {p} is {:e} from the curve",
                distance_to_curve(&c, p)
            );
        }
        // Same ends, in the same order (direction of arcs and bulges).
        let pts = r["points"].as_array().unwrap();
        let first = c.segments()[0].eval(0.0);
        assert_near!(first, vec3(&pts[0]), 1e-11, "{what}: start");
        if let Some(samples) = r["samples"].as_array() {
            for s in samples {
                let t = s["t"].as_f64().unwrap();
                let (k, local) = c.locate(t).unwrap();
                let d = c.segments()[k].eval_d3_u(local);
                assert_near!(d[0], vec3(&s["point"]), 1e-11, "{what}: point at {t}");
                assert_near!(d[1], vec3(&s["d1"]), 1e-10, "{what}: X' at {t}");
            }
        }
    }
    // The closed polyline closes, the arc does not.
    assert!(doc.curves[6].closed && !doc.curves[3].closed);
}

#[test]
fn every_assets_curves_survive_a_dxf_round_trip() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let doc = Document::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let out = export(&doc, Format::Dxf, "x.dxf").unwrap();
        assert_eq!(out.skipped.len(), doc.surfaces.len(), "{path:?}: every surface is named as not written");
        let (back, _) = import(&out.bytes, Format::Dxf).unwrap_or_else(|e| panic!("{path:?}: {e}"));
        assert_eq!(back.curves.len(), doc.curves.len());
        for (i, (a, b)) in doc.curves.iter().zip(&back.curves).enumerate() {
            assert_eq!(b.name, layer_name(&a.name, i), "{path:?}");
            assert_eq!(a.closed, b.closed, "{path:?}: curve {i} closed");
            let (x, y) = (doc.composite(i).unwrap(), back.composite(i).unwrap());
            for (s, t) in x.segments().iter().zip(y.segments()) {
                let s = ratbez_exchange::nurbs::curve::elevate_to(s, t.degree()).unwrap();
                assert_near!(s.interval().to_vec(), t.interval().to_vec(), 1e-15);
                assert_near!(s.points().to_vec(), t.points().to_vec(), 1e-12, "{path:?}: curve {i}");
                let (fs, ft) = (s.weights()[0], t.weights()[0]);
                let (ws, wt): (Vec<f64>, Vec<f64>) =
                    (s.weights().iter().map(|w| w / fs).collect(), t.weights().iter().map(|w| w / ft).collect());
                assert_near!(ws, wt, 1e-12, "{path:?}: curve {i} weights");
            }
        }
    }
}

/// Every handle the written file holds — the table headers' (which the DXF writer leaves out and the
/// exporter adds), the records' and the entities' — is distinct and below `$HANDSEED`, and each table
/// header's owner is the drawing (330 = 0): what ezdxf's audit checks (the interop check runs it).
#[test]
fn written_tables_and_entities_have_distinct_handles_below_the_seed() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/g2-oval-four-cubics.json");
    let doc = Document::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let text = String::from_utf8(export(&doc, Format::Dxf, "x.dxf").unwrap().bytes).unwrap();
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    let pairs: Vec<(&str, &str)> = lines.chunks(2).filter(|c| c.len() == 2).map(|c| (c[0], c[1])).collect();
    let seed_at = pairs.iter().position(|&(c, v)| c == "9" && v == "$HANDSEED").unwrap();
    let seed = u64::from_str_radix(pairs[seed_at + 1].1, 16).unwrap();
    // Group 5 is a handle everywhere but as the value of the header's `$HANDSEED` itself.
    let handles: Vec<u64> = (0..pairs.len())
        .filter(|&k| pairs[k].0 == "5" && k != seed_at + 1)
        .map(|k| u64::from_str_radix(pairs[k].1, 16).unwrap())
        .collect();
    let mut distinct = handles.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), handles.len(), "handles repeat: {handles:?}");
    assert!(handles.iter().all(|&h| h > 0 && h < seed), "{handles:?} against $HANDSEED {seed:X}");
    let tables: Vec<usize> = (0..pairs.len()).filter(|&k| pairs[k] == ("0", "TABLE")).collect();
    assert_eq!(tables.len(), 7, "the seven symbol tables");
    for k in tables {
        assert_eq!(pairs[k + 2].0, "5", "table {}: a handle after its name", pairs[k + 1].1);
        assert_eq!(pairs[k + 3], ("330", "0"), "table {}: owned by the drawing", pairs[k + 1].1);
    }
}

/// Every curve keeps its DXF layer: read from the real files, written back on it (no layer per curve), and
/// read again the same — a file's layers come back as they were.
#[test]
fn curves_keep_their_layers_through_a_round_trip() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/real");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "dxf") {
            continue;
        }
        let (doc, _) = import(&std::fs::read(&path).unwrap(), Format::Dxf).unwrap();
        let layers: Vec<Option<String>> = doc.curves.iter().map(|c| c.layer.clone()).collect();
        assert!(layers.iter().all(Option::is_some), "{path:?}: every imported curve has its layer");
        let out = export(&doc, Format::Dxf, "x.dxf").unwrap();
        let (back, _) = import(&out.bytes, Format::Dxf).unwrap();
        let again: Vec<Option<String>> = back.curves.iter().map(|c| c.layer.clone()).collect();
        assert_eq!(again, layers, "{path:?}");
        let mut distinct: Vec<&str> = layers.iter().flatten().map(String::as_str).collect();
        distinct.sort_unstable();
        distinct.dedup();
        let text = String::from_utf8(out.bytes).unwrap();
        let written =
            text.lines().map(str::trim).collect::<Vec<_>>().windows(2).filter(|w| w == &["0", "LAYER"]).count();
        // The file's layers and "0", which every drawing has.
        assert!(written <= distinct.len() + 1, "{path:?}: {written} layers written for {} used", distinct.len());
        checked += doc.curves.len();
    }
    assert!(checked > 0);
}

#[test]
fn degenerate_entities_are_skipped_by_name_and_the_rest_is_read() {
    let pair = |c: &str, v: &str| format!("{c:>3}\n{v}\n");
    let line = |x1: &str| {
        ["LINE"].iter().map(|t| pair("0", t)).collect::<String>()
            + &pair("8", "0")
            + &pair("10", "0")
            + &pair("20", "0")
            + &pair("30", "0")
            + &pair("11", x1)
            + &pair("21", "0")
            + &pair("31", "0")
    };
    let text = pair("0", "SECTION")
        + &pair("2", "ENTITIES")
        + &line("0")
        + &line("2")
        + &pair("0", "CIRCLE")
        + &pair("8", "0")
        + &pair("10", "1")
        + &pair("20", "1")
        + &pair("30", "0")
        + &pair("40", "0")
        + &pair("0", "ENDSEC")
        + &pair("0", "EOF");
    let (doc, report) = import(text.as_bytes(), Format::Dxf).unwrap();
    assert_eq!(doc.curves.len(), 1, "the real line");
    let reasons: Vec<&str> = report.skipped.iter().map(|s| s.reason.as_str()).collect();
    assert_eq!(reasons, ["a line of zero length", "a circle of radius ≤ 0"], "{:?}", report.skipped);
}

/// INSERT and MINSERT are expanded as ezdxf expands them (`multi_insert`, `virtual_entities`): block base
/// point, scale (an arc under unequal scales becomes an elliptic arc), rotation, array cells, a tilted
/// extrusion direction and a nested INSERT; each curve on its INSERT's layer (the block's entities are on
/// layer 0). tests/fixtures/make_ezdxf_insert_fixture.py wrote the file and ezdxf's expansion of it.
#[test]
fn inserts_expand_as_ezdxf_expands_them() {
    let bytes = std::fs::read(format!("{FIXTURES}/ezdxf-insert.dxf")).unwrap();
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{FIXTURES}/ezdxf-insert-reference.json")).unwrap())
            .unwrap();
    let (doc, report) = import(&bytes, Format::Dxf).unwrap();
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    let point = |v: &Value| DVec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap());
    let mut total = 0;
    for insert in reference.as_array().unwrap() {
        let layer = insert["layer"].as_str().unwrap();
        let mut ours: Vec<CompositeCurve> = (0..doc.curves.len())
            .filter(|&i| doc.curves[i].name == layer || doc.curves[i].name.starts_with(&format!("{layer} ")))
            .map(|i| doc.composite(i).unwrap())
            .collect();
        let expected = insert["curves"].as_array().unwrap();
        assert_eq!(ours.len(), expected.len(), "{layer}: curves");
        for r in expected {
            let p = r["points"].as_array().unwrap();
            let (start, mid, end) = (point(&p[0]), point(&p[1]), point(&p[2]));
            let ends = |c: &CompositeCurve| {
                let (first, last) = (&c.segments()[0], c.segments().last().unwrap());
                (first.points()[0], last.points()[last.degree()])
            };
            let k = ours
                .iter()
                .position(|c| {
                    let (a, b) = ends(c);
                    a.distance(start) < 1e-9 && b.distance(end) < 1e-9
                })
                .unwrap_or_else(|| panic!("{layer}: no curve from {start} to {end}"));
            let c = ours.remove(k);
            assert!(distance_to_curve(&c, mid) < 1e-9, "{layer}: ezdxf's middle point {mid} is on the curve");
            total += 1;
        }
    }
    assert_eq!(total, doc.curves.len());
}

/// Every entity of a real file is read or named in `skipped` with its type, those the `dxf` crate does not
/// load included: the counts per type are ezdxf's (its modelspace of each file), and POLYLINE counts once
/// per polyline read or skipped.
#[test]
fn every_entity_type_of_a_real_file_is_read_or_named_with_its_count() {
    let cases: [(&str, &[(&str, usize)]); 2] = [
        (
            "ezdxf-uncommon.dxf",
            &[
                ("MTEXT", 19),
                ("DIMENSION", 13),
                ("LARGE_RADIAL_DIMENSION", 2),
                ("ARC_DIMENSION", 1),
                ("MULTILEADER", 2),
                ("RAY", 3),
                ("POINT", 6),
                ("MESH", 1),
                ("SOLID", 1),
                ("XLINE", 2),
                ("3DSOLID", 1),
            ],
        ),
        ("ezdxf-hatches_2.dxf", &[("HATCH", 2), ("MTEXT", 2)]),
    ];
    for (file, not_curves) in cases {
        let bytes = std::fs::read(format!("{FIXTURES}/real/{file}")).unwrap();
        let (_, report) = import(&bytes, Format::Dxf).unwrap();
        let mut counts = std::collections::HashMap::<String, usize>::new();
        for s in &report.skipped {
            let rest = s.entity.strip_prefix("DXF ").unwrap_or(&s.entity);
            let (kind, n) = match rest.split_once(" × ") {
                Some((k, n)) => (k.to_string(), n.parse::<usize>().unwrap()),
                None => (rest.split(" (").next().unwrap().to_string(), 1),
            };
            *counts.entry(kind).or_insert(0) += n;
        }
        for (kind, n) in not_curves {
            assert_eq!(counts.get(*kind).copied().unwrap_or(0), *n, "{file}: {kind} in {:?}", report.skipped);
        }
    }
}
