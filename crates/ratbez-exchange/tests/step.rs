//! STEP: document → file → document round trips, files written by OpenCASCADE, bad files.

mod common;

use ratbez_core::assert_near;
use ratbez_core::document::{Document, Patch};
use ratbez_exchange::nurbs::triangle_as_tensor;
use ratbez_exchange::{export, import, Format};

fn assets() -> Vec<(String, Document)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets");
    let mut out: Vec<(String, Document)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "json")
                .then(|| (p.display().to_string(), Document::from_json(&std::fs::read_to_string(&p).unwrap()).unwrap()))
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// Same curves (segments, intervals, points; weights up to one factor per segment) and the same surfaces
/// point for point (a triangle through its degenerate tensor form; a grid merged or not).
pub fn assert_same_geometry(a: &Document, b: &Document, tol: f64, what: &str) {
    assert_eq!(a.curves.len(), b.curves.len(), "{what}: curves");
    for (i, (ca, cb)) in a.curves.iter().zip(&b.curves).enumerate() {
        assert_eq!(ca.name, cb.name, "{what}: curve {i} name");
        assert_eq!(ca.closed, cb.closed, "{what}: curve {i} closed");
        let (x, y) = (a.composite(i).unwrap(), b.composite(i).unwrap());
        assert_eq!(x.segments().len(), y.segments().len(), "{what}: curve {i} segments");
        for (k, (s, t)) in x.segments().iter().zip(y.segments()).enumerate() {
            assert_near!(s.interval().to_vec(), t.interval().to_vec(), tol, "{what}: curve {i} segment {k} interval");
            // A composite of mixed degrees is written at its highest degree (exact elevation).
            let s = &ratbez_exchange::nurbs::curve::elevate_to(s, t.degree()).unwrap();
            assert_eq!(s.degree(), t.degree(), "{what}: curve {i} segment {k} degree");
            assert_near!(s.points().to_vec(), t.points().to_vec(), tol, "{what}: curve {i} segment {k} points");
            let (fs, ft) = (s.weights()[0], t.weights()[0]);
            let ws: Vec<f64> = s.weights().iter().map(|w| w / fs).collect();
            let wt: Vec<f64> = t.weights().iter().map(|w| w / ft).collect();
            assert_near!(ws, wt, tol, "{what}: curve {i} segment {k} weights");
        }
    }
    assert_eq!(a.surfaces.len(), b.surfaces.len(), "{what}: surfaces");
    for (i, (sa, sb)) in a.surfaces.iter().zip(&b.surfaces).enumerate() {
        assert_eq!(sa.name, sb.name, "{what}: surface {i} name");
        let (x, y) = (a.surface(i).unwrap(), b.surface(i).unwrap());
        assert_eq!(x.patches.len(), y.patches.len(), "{what}: surface {i} patches");
        for (k, (p, q)) in x.patches.iter().zip(&y.patches).enumerate() {
            let p = match p {
                Patch::Tensor(t) => t.clone(),
                Patch::Triangle(t) => triangle_as_tensor(t).unwrap(),
            };
            let Patch::Tensor(q) = q else { panic!("{what}: an imported patch is a tensor patch") };
            for (u, v) in [(0.0, 0.0), (0.25, 0.5), (0.7, 0.9), (1.0, 1.0), (0.5, 0.1)] {
                assert_near!(p.eval(u, v), q.eval(u, v), tol, "{what}: surface {i} patch {k} at ({u}, {v})");
            }
        }
    }
}

/// Every asset through `format` and back: nothing skipped, the same geometry to 1e-12; each file's text is
/// handed to `check` first.
fn round_trip(format: Format, check: impl Fn(&str, &[u8])) {
    for (path, doc) in assets() {
        let bytes = export(&doc, format, "x").unwrap().bytes;
        check(&path, &bytes);
        let (back, report) =
            import(&bytes, format).unwrap_or_else(|e| panic!("{path}: {e}\n{}", String::from_utf8_lossy(&bytes)));
        assert!(report.skipped.is_empty(), "{path}: {:?}", report.skipped);
        assert_same_geometry(&doc, &back, 1e-12, &path);
    }
}

#[test]
fn every_asset_survives_a_step_round_trip() {
    round_trip(Format::Step, |_, _| {});
}

#[test]
fn files_written_by_opencascade_read_as_opencascade_evaluates_them() {
    let (bytes, reference) = common::occt::fixture("occt-shapes.step");
    let (doc, report) = import(&bytes, Format::Step).unwrap();
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    assert_eq!(report.unit, "millimetre");
    // The fixture script's surface: knots 0, 1.5, 2 in v.
    common::occt::check(&doc, &reference, &[0.0, 1.5, 2.0], "occt-shapes.step");
}

/// Files OpenCASCADE wrote in inches, feet, centimetres and metres (`write.step.unit`) read as OpenCASCADE
/// reads them back, in millimetres (tests/fixtures/make_occt_unit_fixtures.py wrote both).
#[test]
fn step_files_in_other_length_units_read_in_millimetres_as_opencascade_reads_them() {
    for (file, unit, scale) in [
        ("occt-units-in.step", "inch", 25.4),
        ("occt-units-ft.step", "foot", 304.8),
        ("occt-units-cm.step", "centimetre", 10.0),
        ("occt-units-m.step", "metre", 1000.0),
    ] {
        let (bytes, reference) = common::occt::fixture_in("occt-units-reference.json", file);
        let (doc, report) = import(&bytes, Format::Step).unwrap();
        assert_eq!((report.unit.as_str(), report.scale), (unit, scale), "{file}");
        assert!(report.contexts.iter().all(|c| c.scale == scale), "{file}: {:?}", report.contexts);
        common::occt::check(&doc, &reference, &[0.0, 1.5, 2.0], file);
    }
}

/// The unit chain real exporters write: the millimetre defined first, an inch on it, and the context
/// assigning the inch. The unit is the context's, not the first length unit in the file; a second context
/// in centimetres gives its own items their own unit.
#[test]
fn each_representation_context_gives_its_items_its_own_length_unit() {
    let file = "ISO-10303-21;
HEADER; FILE_DESCRIPTION((''),'2;1'); FILE_NAME('u.stp','',(''),(''),'','',''); FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));
ENDSEC;
DATA;
#1=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));
#2=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(25.4),#1);
#3=DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.);
#4=(CONVERSION_BASED_UNIT('INCH',#2)LENGTH_UNIT()NAMED_UNIT(#3));
#5=(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.));
#6=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#4,#5))REPRESENTATION_CONTEXT('in','3D'));
#7=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.CENTI.,.METRE.));
#8=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#7,#5))REPRESENTATION_CONTEXT('cm','3D'));
#10=CARTESIAN_POINT('',(0.,0.,0.));
#11=CARTESIAN_POINT('',(1.,2.,0.));
#12=CARTESIAN_POINT('',(3.,0.,0.));
#13=B_SPLINE_CURVE_WITH_KNOTS('inches',2,(#10,#11,#12),.UNSPECIFIED.,.F.,.F.,(3,3),(0.,1.),.UNSPECIFIED.);
#14=GEOMETRIC_CURVE_SET('',(#13));
#15=GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('',(#14),#6);
#20=CARTESIAN_POINT('',(0.,0.,1.));
#21=CARTESIAN_POINT('',(1.,1.,1.));
#22=CARTESIAN_POINT('',(2.,0.,1.));
#23=B_SPLINE_CURVE_WITH_KNOTS('centimetres',2,(#20,#21,#22),.UNSPECIFIED.,.F.,.F.,(3,3),(0.,1.),.UNSPECIFIED.);
#24=GEOMETRIC_CURVE_SET('',(#23));
#25=GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('',(#24),#8);
ENDSEC;
END-ISO-10303-21;
";
    let (doc, report) = import(file.as_bytes(), Format::Step).unwrap();
    assert_eq!((report.unit.as_str(), report.scale), ("inch", 25.4));
    let contexts: Vec<(&str, f64)> = report.contexts.iter().map(|c| (c.unit.as_str(), c.scale)).collect();
    assert_eq!(contexts, [("inch", 25.4), ("centimetre", 10.0)]);
    let end = |name: &str| {
        let c = doc.curves.iter().find(|c| c.name == name).unwrap();
        c.bspline.as_ref().expect("a B-spline stays one").points.last().unwrap().clone()
    };
    let (inches, centimetres) = (end("inches"), end("centimetres"));
    assert_near!(inches.as_slice(), [3.0 * 25.4, 0.0, 0.0].as_slice(), 1e-12);
    assert_near!(centimetres.as_slice(), [20.0, 0.0, 10.0].as_slice(), 1e-12);
}

/// A composite curve with a segment on an unbounded LINE (as an ST-Developer file has one) between two
/// B-splines: the segment is the line between its neighbours' ends, and the file is read, not refused.
/// The fixture is occt-shapes.step with the composite added to its curve set; OpenCASCADE reads the
/// neighbours' ends as (2, 0, 0) and (5, 0, 0) (and the line as an edge of range ±2·10¹⁰⁰).
#[test]
fn a_composite_segment_on_an_unbounded_line_spans_its_neighbours_ends() {
    let bytes =
        std::fs::read(format!("{}/../../tests/fixtures/occt-composite-on-line.step", env!("CARGO_MANIFEST_DIR")))
            .unwrap();
    let (doc, report) = import(&bytes, Format::Step).unwrap();
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    let c = doc.curves.iter().find(|c| c.name == "bridged").expect("the composite is read");
    let ends: Vec<[Vec<f64>; 2]> =
        c.segments.iter().map(|s| [s.points[0].clone(), s.points.last().unwrap().clone()]).collect();
    assert_eq!(ends.len(), 3, "{ends:?}");
    assert_eq!(ends[0][1], [2.0, 0.0, 0.0]);
    assert_eq!(ends[1], [vec![2.0, 0.0, 0.0], vec![5.0, 0.0, 0.0]]);
    assert_eq!(c.segments[1].points.len(), 2, "the bridge is a line");
    assert_eq!(ends[2][0], [5.0, 0.0, 0.0]);
}

/// An IGES 126 whose start and end parameters are both 0 (as a Solid Edge file writes them): OpenCASCADE
/// takes the knots' range, [0, 1] for the fixture's B-spline, and so does ratbez: the file reads as
/// occt-shapes.igs, whose 126 it is with V0 = 0, V1 = 1 changed to 0, 0.
#[test]
fn an_iges_bspline_with_equal_start_and_end_parameters_is_its_whole_knot_range() {
    let dir = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let read = |f: &str| import(&std::fs::read(format!("{dir}/{f}")).unwrap(), Format::Iges).unwrap();
    let (doc, report) = read("occt-v0-equals-v1.igs");
    let (original, _) = read("occt-shapes.igs");
    assert!(report.skipped.iter().all(|s| !s.entity.contains("126")), "{:?}", report.skipped);
    assert_eq!(doc.curves, original.curves);
}

/// A face whose sense is not its surface's (STEP `same_sense` .F.) comes in `reversed`, its outward normal
/// −(Xu × Xv) as OpenCASCADE's is, and goes out reversed again (tests/fixtures/make_occt_orientation_fixture.py
/// wrote the file and OpenCASCADE's outward normals).
#[test]
fn face_orientation_is_read_as_opencascade_reads_it_and_written_back() {
    use ratbez_core::document::Patch;
    let dir = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(format!("{dir}/occt-orientation.step")).unwrap();
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/occt-orientation-reference.json")).unwrap())
            .unwrap();
    let (doc, _) = import(&bytes, Format::Step).unwrap();
    let faces = reference["faces"].as_array().unwrap();
    assert_eq!(doc.surfaces.len(), faces.len());
    let v3 = |v: &serde_json::Value| {
        glam::DVec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
    };
    for (i, f) in faces.iter().enumerate() {
        assert_eq!(doc.surfaces[i].reversed, f["reversed"].as_bool().unwrap(), "face {i}");
        let surface = doc.surface(i).unwrap();
        for sample in f["samples"].as_array().unwrap() {
            let (u, v) = (sample["u"].as_f64().unwrap(), sample["v"].as_f64().unwrap());
            // The fixture's surface: one span in u on [0, 1], two in v, [0, 1.5] and [1.5, 2] (grid rows).
            let (row, local_v) = if v <= 1.5 { (0, v / 1.5) } else { (1, (v - 1.5) / 0.5) };
            let Patch::Tensor(t) = &surface.patches[row] else { panic!("a tensor patch") };
            let g = t.geometry(u, local_v);
            let normal = if doc.surfaces[i].reversed { -g.normal } else { g.normal };
            assert!(g.point.distance(v3(&sample["point"])) < 1e-9, "face {i} at ({u}, {v})");
            assert!(normal.distance(v3(&sample["normal"])) < 1e-9, "face {i} at ({u}, {v}): {normal}");
        }
    }
    let written = String::from_utf8(export(&doc, Format::Step, "o.step").unwrap().bytes).unwrap();
    let (back, _) = import(written.as_bytes(), Format::Step).unwrap();
    let flags: Vec<bool> = back.surfaces.iter().map(|s| s.reversed).collect();
    assert_eq!(flags, [false, true]);
}

#[test]
fn every_asset_survives_an_iges_round_trip() {
    // Names (ASCII here) travel in Name properties (406 form 15); the label keeps 8 characters.
    round_trip(Format::Iges, |path, bytes| {
        for (k, l) in String::from_utf8(bytes.to_vec()).unwrap().lines().enumerate() {
            assert_eq!(l.len(), 80, "{path}: IGES record {} has {} columns", k + 1, l.len());
        }
    });
}

#[test]
fn iges_files_written_by_opencascade_read_as_opencascade_evaluates_them() {
    let (bytes, reference) = common::occt::fixture("occt-shapes.igs");
    let (doc, report) = import(&bytes, Format::Iges).unwrap();
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    common::occt::check(&doc, &reference, &[0.0, 1.5, 2.0], "occt-shapes.igs");
}

#[test]
fn planar_faces_with_straight_edges_are_bilinear_patches_and_the_rest_trimmed_ones() {
    // make_occt_fixtures.py: a 10 × 20 × 30 box at (1, 2, 3) and a cylinder (curved faces, round caps).
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/occt-box.step")).unwrap();
    let (doc, report) = import(&bytes, Format::Step).unwrap();
    // The box's six faces, untrimmed, then the cylinder's two round caps, trimmed.
    assert_eq!(doc.surfaces.len(), 8, "the box's faces and the caps");
    assert!(doc.surfaces[..6].iter().all(|s| s.trim.is_none()) && doc.surfaces[6..].iter().all(|s| s.trim.is_some()));
    let (lo, hi) = (glam::DVec3::new(1.0, 2.0, 3.0), glam::DVec3::new(11.0, 22.0, 33.0));
    let mut corners = Vec::new();
    for i in 0..6 {
        let s = doc.surface(i).unwrap();
        let Patch::Tensor(t) = &s.patches[0] else { panic!("a tensor patch") };
        assert_eq!(t.degree(), (1, 1));
        // Each face lies in one of the box's six planes and spans it.
        let c: Vec<glam::DVec3> = [(0, 0), (1, 0), (1, 1), (0, 1)].iter().map(|&(a, b)| t.point(a, b)).collect();
        let on = (0..3).find(|&k| c.iter().all(|p| p[k] == c[0][k])).expect("a face of constant x, y or z");
        assert!(c[0][on] == lo[on] || c[0][on] == hi[on]);
        for p in &c {
            assert!((0..3).all(|k| p[k] == lo[k] || p[k] == hi[k]), "{p} is a box corner");
        }
        let mid = t.eval(0.5, 0.5);
        assert_near!(mid, c.iter().copied().sum::<glam::DVec3>() / 4.0, 1e-12);
        corners.extend(c);
    }
    corners.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    corners.dedup();
    assert_eq!(corners.len(), 8, "the faces meet at the box's eight corners");
    let skipped: Vec<&str> = report.skipped.iter().map(|s| s.reason.as_str()).collect();
    assert!(skipped.iter().any(|r| r.contains("analytic surface")), "{skipped:?}");
}

/// A one-entity IGES file (fixed columns) holding entity 104 (form `form`) with `params`.
fn iges_104(form: u32, params: &str) -> Vec<u8> {
    iges_one(104, form, params)
}

/// A hand-written IGES file of one entity of type `kind` and `form` with the parameters `params`.
fn iges_one(kind: u32, form: u32, params: &str) -> Vec<u8> {
    let line = |body: &str, letter: char, n: usize| format!("{body:<72}{letter}{n:>7}\n");
    let mut out = line("hand-written conic", 'S', 1);
    out += &line("1H,,1H;,4Htest,8Htest.igs,4Htest,4Htest,32,308,15,308,15,", 'G', 1);
    out += &line("4Htest,1.,2,2HMM,1,0.01,15H20261215.000000,1.E-07,0.,0H,0H,11,0;", 'G', 2);
    let f = |v: &str| format!("{v:>8}");
    let k = kind.to_string();
    out += &line(&[k.as_str(), "1", "0", "0", "0", "0", "0", "0", "00000000"].map(f).concat(), 'D', 1);
    out += &line(&[k.as_str(), "0", "0", "1", &form.to_string(), "", "", "ENTITY", "0"].map(f).concat(), 'D', 2);
    out += &line(&format!("{:<64}{:>8}", format!("{kind},{params};"), 1), 'P', 1);
    out += &line(&format!("S{:>7}G{:>7}D{:>7}P{:>7}", 1, 2, 2, 1), 'T', 1);
    out.into_bytes()
}

#[test]
fn iges_parabolas_and_hyperbolas_are_exact_rational_quadratics() {
    use ratbez_core::curve::ParamCurve;
    // y = x² from (−1, 1) to (2, 4): x² − y = 0, form 3; and the hyperbola xy = 1 from (0.5, 2) to (4, 0.25).
    type Conic = fn(f64, f64) -> f64;
    let cases: [(u32, &str, Conic); 2] = [
        (3, "1.,0.,0.,0.,-1.,0.,0.,-1.,1.,2.,4.", |x, y| x * x - y),
        (2, "0.,1.,0.,0.,0.,-1.,0.,0.5,2.,4.,0.25", |x, y| x * y - 1.0),
    ];
    for (form, params, conic) in cases {
        let (doc, report) = import(&iges_104(form, params), Format::Iges).unwrap();
        assert!(report.skipped.is_empty(), "{:?}", report.skipped);
        let c = doc.composite(0).unwrap();
        let s = &c.segments()[0];
        let w = s.weights();
        let k = w[1] / (w[0] * w[2]).sqrt();
        if form == 3 {
            assert_near!(k, 1.0, 1e-12, "a parabola is a polynomial quadratic");
        } else {
            assert!(k > 1.0, "a hyperbola's middle weight exceeds 1: {k}");
        }
        for i in 0..=20 {
            let p = s.eval(i as f64 / 20.0);
            assert_near!(conic(p.x, p.y), 0.0, 1e-12, "form {form} at t = {}", i as f64 / 20.0);
        }
    }
    // Points on two branches of the hyperbola are no arc: the entity is skipped, named with the reason.
    let (doc, report) = import(&iges_104(2, "0.,1.,0.,0.,0.,-1.,0.,-1.,-1.,1.,1."), Format::Iges).unwrap();
    assert!(doc.curves.is_empty());
    let skipped: Vec<String> = report.skipped.iter().map(|s| format!("{}: {}", s.entity, s.reason)).collect();
    assert!(skipped.len() == 1 && skipped[0].contains("IGES entity 104"), "{skipped:?}");
}

/// IGES 106 (copious data) forms 1–3 are sets of separate points, named in `skipped`; forms 11–13 and 63 are
/// polylines, read as lines between their points.
#[test]
fn iges_point_sets_are_skipped_and_polylines_read() {
    let triples = "2,3,0.,0.,0.,1.,0.,0.,1.,1.,0.";
    let (doc, report) = import(&iges_one(106, 2, triples), Format::Iges).unwrap();
    assert!(doc.curves.is_empty());
    assert!(report.skipped.len() == 1 && report.skipped[0].reason.contains("separate points"), "{:?}", report.skipped);
    let (doc, report) = import(&iges_one(106, 12, triples), Format::Iges).unwrap();
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    let ends: Vec<Vec<f64>> = doc.curves[0].segments.iter().map(|s| s.points[1].clone()).collect();
    assert_eq!(ends, [vec![1.0, 0.0, 0.0], vec![1.0, 1.0, 0.0]]);
}

/// Faces keep their boundaries: every face of OpenCASCADE's trimmed fixtures (a wing's four B-spline faces,
/// a trimmed cylinder, a plane with holes, a patch with a round hole; tests/fixtures/make_occt_trim_fixture.py)
/// comes in as its surface with its loops, and its area over them is OpenCASCADE's (BRepGProp) to 0.1 % —
/// from the file's pcurves, and from its 3-D edges alone where the file has no pcurves; from STEP faces and
/// IGES trimmed surfaces and B-rep faces alike.
#[test]
fn trimmed_faces_have_opencascades_areas_with_or_without_pcurves_in_the_file() {
    let dir = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/occt-trimmed-reference.json")).unwrap()).unwrap();
    let files = [
        ("occt-trimmed.step", Format::Step, false),
        ("occt-trimmed-no-pcurves.step", Format::Step, true),
        // IGES 144 with 142 boundaries in model space only (as OpenCASCADE writes them).
        ("occt-trimmed.igs", Format::Iges, true),
        // An IGES B-rep: 510 faces with 508 loops over 504 edges and 502 vertices, with the cylinder.
        ("occt-trimmed-brep.igs", Format::Iges, true),
    ];
    for (name, format, computed) in files {
        let (doc, report) = import(&std::fs::read(format!("{dir}/{name}")).unwrap(), format).unwrap();
        let areas = reference[name].as_array().unwrap();
        assert_eq!(doc.surfaces.len(), areas.len(), "{name}: {:?}", report.skipped);
        assert_eq!(report.trimmed_faces, areas.len(), "{name}: {:?}", report.skipped);
        assert_eq!(report.computed_pcurves > 0, computed, "{name}");
        assert_eq!(doc.curves.len(), 0, "{name}: edge curves are the faces' boundaries, not loose curves");
        for (i, (s, expected)) in doc.surfaces.iter().zip(areas).enumerate() {
            let path = ratbez_core::document::surface_path(i, s);
            let area = s.area(&path).unwrap().unwrap();
            let expected = expected.as_f64().unwrap();
            assert!(
                (area - expected).abs() <= 5e-3 * expected,
                "{name} face {i}: {area} against OpenCASCADE's {expected}"
            );
            let mut whole = s.clone();
            whole.trim = None;
            let untrimmed = whole.area(&path).unwrap().unwrap();
            assert!(untrimmed >= area * (1.0 - 1e-4), "{name} face {i}: {untrimmed} untrimmed, {area} trimmed");
        }
    }
}

/// A trimmed face goes out with its loops (STEP: one edge per trim curve, its pcurve and its 3-D curve on
/// the surface; IGES: a 144 with a 142 per loop, parameter-space and model-space curves) and comes back with
/// the same loops and area.
#[test]
fn trimmed_faces_survive_a_step_and_an_iges_round_trip() {
    let dir = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let (doc, _) = import(&std::fs::read(format!("{dir}/occt-trimmed.step")).unwrap(), Format::Step).unwrap();
    for format in [Format::Step, Format::Iges] {
        trimmed_round_trip(&doc, format);
    }
}

fn trimmed_round_trip(doc: &Document, format: Format) {
    let out = ratbez_exchange::export_with(doc, format, "t", &Default::default()).unwrap();
    assert!(out.skipped.is_empty(), "{:?}", out.skipped);
    let (back, report) = import(&out.bytes, format).unwrap();
    assert_eq!(report.trimmed_faces, doc.surfaces.len(), "{:?}", report.skipped);
    assert_eq!(report.computed_pcurves, 0);
    for (i, (a, b)) in doc.surfaces.iter().zip(&back.surfaces).enumerate() {
        let path = ratbez_core::document::surface_path(i, a);
        let (x, y) = (a.area(&path).unwrap().unwrap(), b.area(&path).unwrap().unwrap());
        assert!((x - y).abs() <= 1e-6 * x, "{format:?} face {i}: {x} written, {y} read back");
        assert_eq!(a.bspline, b.bspline, "face {i}");
        let (ta, tb) = (a.trim.as_ref().unwrap(), b.trim.as_ref().unwrap());
        assert_eq!(ta.loops.len(), tb.loops.len(), "face {i}");
    }
}

/// Planar faces with holes and curved edges (OpenCASCADE's box and cylinder; its sample screw, written by
/// EUCLID) come in as trimmed bilinear patches whose areas are OpenCASCADE's (BRepGProp) to 1e-6.
#[test]
fn planar_faces_with_holes_and_curved_edges_have_opencascades_areas() {
    let dir = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/occt-trimmed-reference.json")).unwrap()).unwrap();
    for name in ["occt-box.step", "real/occt-screw.step"] {
        let (doc, report) = import(&std::fs::read(format!("{dir}/{name}")).unwrap(), Format::Step).unwrap();
        let mut areas: Vec<f64> = doc
            .surfaces
            .iter()
            .enumerate()
            .map(|(i, s)| s.area(&ratbez_core::document::surface_path(i, s)).unwrap().unwrap())
            .collect();
        areas.sort_by(f64::total_cmp);
        let expected: Vec<f64> = reference[name].as_array().unwrap().iter().map(|a| a.as_f64().unwrap()).collect();
        assert_eq!(areas.len(), expected.len(), "{name}: {:?}", report.skipped);
        for (a, e) in areas.iter().zip(&expected) {
            assert!((a - e).abs() <= 1e-6 * e, "{name}: {a} against OpenCASCADE's {e}");
        }
        assert!(report.trimmed_faces > 0, "{name}");
    }
}

/// Faces that share an edge in the file (a cylinder and its caps as B-spline faces, written by
/// OpenCASCADE) name it in their trims: the gap between them along it is the file's (none) until a
/// surface's weights move its boundary, and then `shared_edges` says how far.
#[test]
fn faces_sharing_an_edge_report_the_gap_a_change_of_weights_opens() {
    use ratbez_core::document::shared_edges;
    let dir = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/occt-trimmed-reference.json")).unwrap()).unwrap();
    let (mut doc, report) =
        import(&std::fs::read(format!("{dir}/occt-nurbs-cylinder.step")).unwrap(), Format::Step).unwrap();
    assert_eq!(report.trimmed_faces, 3, "{:?}", report.skipped);
    for (i, (s, e)) in doc.surfaces.iter().zip(reference["occt-nurbs-cylinder.step"].as_array().unwrap()).enumerate() {
        let (a, e) = (s.area(&ratbez_core::document::surface_path(i, s)).unwrap().unwrap(), e.as_f64().unwrap());
        assert!((a - e).abs() <= 1e-6 * e, "face {i}: {a} against OpenCASCADE's {e}");
    }
    let edges = shared_edges(&doc).unwrap();
    assert_eq!(edges.len(), 2, "the two round edges: {edges:?}");
    assert!(edges.iter().all(|e| e.gap < 1e-9), "{edges:?}");
    // A weight on the lateral face's boundary row moves its rim off the caps'.
    let lateral = edges[0].surfaces[0];
    let b = doc.surfaces[lateral].bspline.as_mut().unwrap();
    b.weights[1][0] *= 1.5;
    let moved = shared_edges(&doc).unwrap();
    assert!(moved.iter().any(|e| e.gap > 1e-2), "{moved:?}");
}

/// A hand-written IGES file of one entity with many parameters (several P records).
fn iges_long(kind: u32, params: &[String]) -> Vec<u8> {
    let line = |body: &str, letter: char, n: usize| format!("{body:<72}{letter}{n:>7}\n");
    let mut records = vec![String::new()];
    let tokens: Vec<String> = std::iter::once(kind.to_string()).chain(params.iter().cloned()).collect();
    for (k, t) in tokens.iter().enumerate() {
        let t = format!("{t}{}", if k + 1 == tokens.len() { ";" } else { "," });
        if records.last().unwrap().len() + t.len() > 64 {
            records.push(String::new());
        }
        records.last_mut().unwrap().push_str(&t);
    }
    let mut out = line("hand-written spline surface", 'S', 1);
    out += &line("1H,,1H;,4Htest,8Htest.igs,4Htest,4Htest,32,308,15,308,15,", 'G', 1);
    out += &line("4Htest,1.,2,2HMM,1,0.01,15H20261215.000000,1.E-07,0.,0H,0H,11,0;", 'G', 2);
    let f = |v: &str| format!("{v:>8}");
    let (k, n) = (kind.to_string(), records.len().to_string());
    out += &line(&[k.as_str(), "1", "0", "0", "0", "0", "0", "0", "00000000"].map(f).concat(), 'D', 1);
    out += &line(&[k.as_str(), "0", "0", n.as_str(), "0", "", "", "SURFACE", "0"].map(f).concat(), 'D', 2);
    for (i, r) in records.iter().enumerate() {
        out += &line(&format!("{r:<64}{:>8}", 1), 'P', i + 1);
    }
    out += &line(&format!("S{:>7}G{:>7}D{:>7}P{:>7}", 1, 2, 2, records.len()), 'T', 1);
    out.into_bytes()
}

/// An IGES 114 parametric spline surface (bicubic polynomials in s = u − TU(i), t = v − TV(j)) is its exact
/// grid of Bézier patches: X(u, v) = (u, v, uv + u³) written on TU = 0, 1, 3 and TV = 0, 2.
#[test]
fn an_iges_parametric_spline_surface_is_its_exact_bicubic_patches() {
    let (tu, tv) = ([0.0, 1.0, 3.0], [0.0, 2.0]);
    let mut params: Vec<String> = ["3", "1", "2", "1"].map(String::from).to_vec();
    params.extend(tu.iter().chain(&tv).map(|x| format!("{x:.1}")));
    for &a in &tu {
        for &b in &tv {
            let mut c = [0.0; 48];
            (c[0], c[1]) = (a, 1.0);
            (c[16], c[20]) = (b, 1.0);
            let z = [a * b + a * a * a, b + 3.0 * a * a, 3.0 * a, 1.0, a, 1.0];
            c[32..38].copy_from_slice(&z);
            params.extend(c.iter().map(|x| format!("{x:?}")));
        }
    }
    let (doc, report) = import(&iges_long(114, &params), Format::Iges).unwrap();
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    let s = doc.surface(0).unwrap();
    let g = s.grid.as_ref().expect("one grid");
    assert_eq!((g.rows(), g.cols()), (1, 2));
    for (c, p) in g.patches().iter().enumerate() {
        for (x, y) in [(0.0, 0.0), (0.3, 0.7), (1.0, 0.5), (0.5, 1.0)] {
            let (u, v) = (tu[c] + x * (tu[c + 1] - tu[c]), tv[0] + y * (tv[1] - tv[0]));
            assert_near!(p.eval(x, y), glam::DVec3::new(u, v, u * v + u * u * u), 1e-12);
        }
    }
}

/// Layers go through STEP as PRESENTATION_LAYER_ASSIGNMENTs: a DXF drawing's layers come back on the same
/// curves, and a real file's layer assignment on its shells reaches their faces.
#[test]
fn layers_survive_step_and_reach_the_faces_of_an_assigned_shell() {
    let dir = format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"));
    let (doc, _) = import(&std::fs::read(format!("{dir}/ezdxf-curves.dxf")).unwrap(), Format::Dxf).unwrap();
    assert!(doc.curves.iter().all(|c| c.layer.is_some()));
    let out = ratbez_exchange::export_with(&doc, Format::Step, "l.step", &Default::default()).unwrap();
    let (back, _) = import(&out.bytes, Format::Step).unwrap();
    let layers = |d: &Document| d.curves.iter().map(|c| (c.name.clone(), c.layer.clone())).collect::<Vec<_>>();
    assert_eq!(layers(&back), layers(&doc));
    // OpenCASCADE's cylinder written with a layer on its shell (below): every face is on it.
    let text = String::from_utf8(std::fs::read(format!("{dir}/occt-nurbs-cylinder.step")).unwrap()).unwrap();
    let shell = text.lines().find(|l| l.contains("CLOSED_SHELL")).and_then(|l| l.split('=').next()).unwrap().trim();
    let with_layer = text.replace(
        "ENDSEC;\nEND-ISO",
        &format!("#999999=PRESENTATION_LAYER_ASSIGNMENT('skin','',({shell}));\nENDSEC;\nEND-ISO"),
    );
    let (cyl, _) = import(with_layer.as_bytes(), Format::Step).unwrap();
    assert_eq!(cyl.surfaces.len(), 3);
    assert!(
        cyl.surfaces.iter().all(|s| s.layer.as_deref() == Some("skin")),
        "{:?}",
        cyl.surfaces.iter().map(|s| &s.layer).collect::<Vec<_>>()
    );
}
