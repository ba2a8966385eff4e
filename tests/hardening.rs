//! Issue 14: the small hostile documents that once crashed, exhausted memory or printed wrong numbers,
//! each reproduced; limits refused before work starts; located messages; saves that cannot be subverted.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::ratbez;

use ratbez::geom::curve::{ParamCurve, RationalBezier};
use ratbez::geom::document::{read_document, read_document_limited, save_atomic};
use ratbez::geom::DVec3;

fn scratch(name: &str, contents: &str) -> PathBuf {
    common::scratch_in("hard", name, contents)
}

/// A new empty folder of this test process under the temporary directory.
fn empty_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ratbez-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 1, nothing on stdout, a message with `needle`, no panic.
fn refused(args: &[&str], needle: &str) {
    let o = ratbez(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
    assert!(e.contains(needle), "{args:?}: {e:?} should mention {needle:?}");
    assert!(!e.contains("panicked") && o.stdout.is_empty(), "{e}");
}

fn curve_doc(points: &str, weights: &str, extra: &str) -> String {
    faired_doc(points, weights, extra, "")
}

/// One curve "c" of one segment; `fairing` is the curve's fairing object or "".
fn faired_doc(points: &str, weights: &str, extra: &str, fairing: &str) -> String {
    let fairing = if fairing.is_empty() { String::new() } else { format!(r#", "fairing": {fairing}"#) };
    format!(
        r#"{{ "ratbez": 1, "curves": [ {{ "name": "c", "segments": [ {{ "points": {points}, "weights": {weights}{extra} }} ]{fairing} }} ] }}"#
    )
}

#[test]
fn huge_grids_are_refused_without_allocating() {
    let patch = r#"{ "type": "tensor", "points": [[[0,0,0],[1,0,0]],[[0,1,0],[1,1,0]]], "weights": [[1,1],[1,1]] }"#;
    for grid in
        ["[3, 12297829382473034411]", "[2, 9223372036854775808]", "[18446744073709551615, 18446744073709551615]"]
    {
        let doc =
            format!(r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "g", "grid": {grid}, "patches": [{patch}] }} ] }}"#);
        let p = scratch("grid.json", &doc);
        for cmd in ["energy", "fair"] {
            refused(&[cmd, p.to_str().unwrap()], "surfaces[0] \"g\".grid: a ");
        }
        let o = ratbez(&["energy", p.to_str().unwrap()]);
        assert!(!stderr(&o).contains("needs 0 patches") && !stderr(&o).contains("needs 1 patches"), "{}", stderr(&o));
    }
}

#[test]
fn degrees_above_the_limits_are_refused_before_any_work() {
    use ratbez::geom::limits::{MAX_CURVE_DEGREE, MAX_TENSOR_DEGREE, MAX_TRIANGLE_DEGREE};
    let n = MAX_CURVE_DEGREE + 1;
    let pts: Vec<String> = (0..=n).map(|i| format!("[{i},{}]", (i % 3) as f64)).collect();
    let p = scratch("deg.json", &curve_doc(&format!("[{}]", pts.join(",")), &format!("{:?}", vec![1.0; n + 1]), ""));
    refused(&["energy", p.to_str().unwrap()], &format!("degree {n} is above the largest curve degree ratbez accepts"));
    let m = MAX_TRIANGLE_DEGREE + 1;
    let count = (m + 1) * (m + 2) / 2;
    let tri = format!(
        r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "t", "patches": [ {{ "type": "triangle", "degree": {m}, "points": [{}], "weights": {:?} }} ] }} ] }}"#,
        vec!["[0,0,0]"; count].join(","),
        vec![1.0; count]
    );
    let p = scratch("tri.json", &tri);
    refused(&["fair", p.to_str().unwrap()], "surfaces[0] \"t\".patches[0].degree: degree 21");
    let k = MAX_TENSOR_DEGREE + 1;
    let row = format!("[{}]", vec!["[0,0,0]"; k + 1].join(","));
    let wrow = format!("{:?}", vec![1.0; k + 1]);
    let tensor = format!(
        r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "s", "patches": [ {{ "type": "tensor", "points": [{}], "weights": [{}] }} ] }} ] }}"#,
        vec![row; 2].join(","),
        vec![wrow; 2].join(",")
    );
    let p = scratch("tensor.json", &tensor);
    refused(&["energy", p.to_str().unwrap()], "degree 16 is above the largest tensor-patch degree");
}

#[test]
fn too_many_parameters_are_refused() {
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    let many = vec!["0.5"; ratbez::cli::MAX_PARAMETERS + 1].join(",");
    refused(&["eval", a.to_str().unwrap(), "--at", &many], "at most 10000");
}

#[test]
fn documents_above_the_size_bound_are_refused_and_streams_are_bounded() {
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    let len = std::fs::metadata(&a).unwrap().len();
    let e = read_document_limited(&a, len - 1).unwrap_err().to_string();
    assert!(e.contains("larger than") && e.contains("fig14-degree4.json"), "{e}");
    assert!(read_document_limited(&a, len).is_ok());
    // A character device streams without end: refused at its first byte, not read to exhaustion.
    let e = read_document(Path::new("/dev/zero")).unwrap_err().to_string();
    assert!(e.contains("/dev/zero") && e.contains("byte 0x00"), "{e}");
}

/// X(t) = Σ ω_i B_i(t) b_i / Σ ω_i B_i(t) with every term formed in logarithms: an evaluation that
/// shares nothing with the library's de Casteljau or power-basis paths.
fn reference_point(points: &[DVec3], weights: &[f64], t: f64) -> DVec3 {
    let n = points.len() - 1;
    let ln_binom = |k: usize| (1..=k).map(|j| ((n - k + j) as f64 / j as f64).ln()).sum::<f64>();
    let logs: Vec<f64> =
        (0..=n).map(|i| weights[i].ln() + ln_binom(i) + i as f64 * t.ln() + (n - i) as f64 * (1.0 - t).ln()).collect();
    let m = logs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let (mut num, mut den) = (DVec3::ZERO, 0.0);
    for (p, l) in points.iter().zip(&logs) {
        let c = (l - m).exp();
        num += c * *p;
        den += c;
    }
    num / den
}

#[test]
fn end_points_are_the_end_control_points_bit_for_bit() {
    let p = vec![DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), DVec3::new(2.0, 0.0, 0.0)];
    for w in [1e-12, 1e-16, 1e-100, 1e-300] {
        let c = RationalBezier::new(p.clone(), vec![w, 1.0, w]).unwrap();
        assert_eq!(c.eval(0.0), p[0]);
        assert_eq!(c.eval(1.0), p[2], "weights [{w}, 1, {w}]");
        assert_eq!(c.eval_d3(1.0)[0], p[2]);
        assert_eq!(c.derivatives(1.0, 2)[0], p[2]);
        let mid = c.eval(0.5);
        let r = reference_point(&p, &[w, 1.0, w], 0.5);
        assert!((mid - r).length() < 1e-12, "{w}: {mid} vs {r}");
    }
    // The thesis' degree-4 example through the CLI: z at t = 0 is 0, not 4.4e-16.
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    let o = ratbez(&["eval", a.to_str().unwrap(), "--at", "0,1"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&a).unwrap()).unwrap();
    let seg = &doc["curves"][0]["segments"][0]["points"];
    let last = seg.as_array().unwrap().len() - 1;
    let s = &v["curves"][0]["segments"][0]["samples"];
    let xyz =
        |v: &serde_json::Value| -> Vec<f64> { v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
    assert_eq!(xyz(&s[0]["point"]), xyz(&seg[0]), "X(0) = b0 exactly");
    assert_eq!(xyz(&s[1]["point"]), xyz(&seg[last]), "X(1) = bn exactly");
}

#[test]
fn weights_from_1e_minus_300_to_1e300_evaluate_correctly() {
    // Random segments whose weights span the whole range within the documented per-element ratio.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for case in 0..300 {
        let n = 1 + case % 7;
        let points: Vec<DVec3> = (0..=n).map(|_| DVec3::new(rnd() * 4.0 - 2.0, rnd() * 4.0 - 2.0, rnd())).collect();
        // A base exponent anywhere in ±300 and a spread of up to 250 decades around it, clamped to ±300.
        let base = rnd() * 600.0 - 300.0;
        let spread = if case % 3 == 0 { 0.5 } else { rnd() * 250.0 };
        let weights: Vec<f64> =
            (0..=n).map(|_| 10f64.powf((base + (rnd() - 0.5) * spread).clamp(-300.0, 300.0))).collect();
        let c = RationalBezier::new(points.clone(), weights.clone()).unwrap();
        assert_eq!(c.eval(0.0), points[0]);
        assert_eq!(c.eval(1.0), points[n]);
        for t in [0.1, 0.37, 0.5, 0.9] {
            let x = c.eval(t);
            let d = c.eval_d3(t);
            let r = reference_point(&points, &weights, t);
            assert!(x.is_finite() && d[0].is_finite(), "case {case}: {weights:?} at {t}");
            // Within rounding of the stable sum; the error of a convex combination of the points.
            assert!((x - r).length() < 1e-10, "case {case} t {t}: {x} vs {r} ({weights:?})");
            assert!((d[0] - r).length() < 1e-10, "case {case} t {t}: {} vs {r}", d[0]);
        }
    }
}

#[test]
fn numbers_that_would_overflow_are_refused_with_a_location() {
    let pts = "[[0,0],[1,1],[2,0]]";
    // An interval whose length overflows, one too short for third derivatives, coordinates beyond 1e100.
    refused(
        &[
            "eval",
            scratch("iv1.json", &curve_doc(pts, "[1,1,1]", r#", "interval": [-1e308, 1e308]"#)).to_str().unwrap(),
            "--at",
            "0.5",
        ],
        "curves[0] \"c\".segments[0].interval: [-1e308, 1e308]: interval ends must lie within ±1e100",
    );
    refused(
        &[
            "eval",
            scratch("iv2.json", &curve_doc(pts, "[1,1,1]", r#", "interval": [0, 1e-200]"#)).to_str().unwrap(),
            "--at",
            "0.5",
        ],
        "the length must be at least 1e-100",
    );
    refused(
        &["energy", scratch("big.json", &curve_doc("[[0,0],[1e200,1],[2,0]]", "[1,1,1]", "")).to_str().unwrap()],
        "curves[0] \"c\".segments[0].points[1]: coordinate 1e200 is beyond ±1e100",
    );
    // Allowed extremes whose derivatives still overflow: refused by name, never printed as null.
    let p = scratch(
        "d3.json",
        &curve_doc("[[0,0],[5e99,1e100],[1e100,0]]", "[1,1e-200,1]", r#", "interval": [0, 1e-100]"#),
    );
    refused(
        &["eval", p.to_str().unwrap(), "--at", "0.5"],
        "d3.json: curves[0] \"c\".segments[0]: d3 at t = 0.5 is not representable",
    );
    for cmd in ["energy", "fair"] {
        refused(
            &[cmd, p.to_str().unwrap()],
            "d3.json: curves[0] \"c\".segments[0]: the criterion at the document's weights is inf",
        );
    }
}

#[test]
fn bending_fair_never_prints_null() {
    let p = scratch(
        "bend2.json",
        r#"{ "ratbez": 1, "curves": [ { "name": "b", "segments": [ { "points": [[0,0],[1,1],[2,1],[3,0]], "weights": [1,1e-120,1e120,1] } ], "fairing": { "criterion": "bending" } } ] }"#,
    );
    let o = ratbez(&["fair", p.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!out.contains("null"), "{out}");
    if !o.status.success() {
        assert!(stderr(&o).contains("curves[0] \"b\".segments[0]"), "{}", stderr(&o));
    }
}

/// A glyph-like closed contour: two lines and two cubics, as font outlines and CAD profiles have.
const OUTLINE: &str = r#"{ "ratbez": 1, "curves": [ { "name": "S contour 0", "closed": true, "segments": [
    { "points": [[0,0],[4,0]], "weights": [1,1] },
    { "points": [[4,0],[5.5,0.2],[6,1.5],[5,3]], "weights": [1,1,1,1] },
    { "points": [[5,3],[1,3]], "weights": [1,1] },
    { "points": [[1,3],[-0.8,2.5],[-1.2,0.8],[0,0]], "weights": [1,1,1,1] } ], FAIRING } ] }"#;

#[test]
fn outlines_with_lines_fair_the_cubics_and_leave_the_lines() {
    for fairing in [
        r#""fairing": { "criterion": "stiffness" }"#,
        r#""fairing": { "criterion": "stiffness", "at": [0.2, 0.8] }"#,
        r#""fairing": { "criterion": "stiffness-integral" }"#,
        r#""fairing": { "criterion": "bending-integral" }"#,
    ] {
        let p = scratch("outline.json", &OUTLINE.replace("FAIRING", fairing));
        let out = p.with_file_name("outline-out.json");
        let o = ratbez(&["fair", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{fairing}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let segs = v["curves"][0]["segments"].as_array().unwrap();
        for k in [0, 2] {
            assert_eq!(segs[k]["nothing_to_fair"], true, "{fairing}: {}", segs[k]);
            assert!(segs[k]["termination"].as_str().unwrap().contains("degree 1"));
            assert_eq!(segs[k]["after"], 0.0, "a line has no second derivative");
        }
        for k in [1, 3] {
            assert!(segs[k].get("nothing_to_fair").is_none());
            assert_eq!(segs[k]["local_minimum"], true, "{fairing}: {}", segs[k]);
            assert!(segs[k]["after"].as_f64().unwrap() <= segs[k]["before"].as_f64().unwrap());
        }
        // The written document re-reads and its criterion is the reported `after`.
        let e = ratbez(&["energy", out.to_str().unwrap()]);
        assert!(e.status.success(), "{}", stderr(&e));
        let ev: serde_json::Value = serde_json::from_slice(&e.stdout).unwrap();
        for (k, s) in segs.iter().enumerate() {
            let (after, now) =
                (s["after"].as_f64().unwrap(), ev["curves"][0]["segments"][k]["value"].as_f64().unwrap());
            assert!((after - now).abs() <= 1e-9 * after.abs().max(1.0), "{fairing} segment {k}: {after} vs {now}");
        }
    }
    // Every weight fixed: nothing to fair, the value is still reported.
    let doc = faired_doc("[[0,0],[1,1],[2,0]]", "[1,2,1]", "", r#"{ "criterion": "stiffness", "fixed": [1] }"#);
    let o = ratbez(&["fair", scratch("fixed.json", &doc).to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = &v["curves"][0]["segments"][0];
    assert_eq!(s["nothing_to_fair"], true);
    assert_eq!(s["before"], s["after"]);
    assert!(s["before"].as_f64().unwrap() > 0.0);
}

#[test]
fn messages_say_where_once() {
    let iv = scratch("iv3.json", &curve_doc("[[0,0],[1,1]]", "[1,1]", r#", "interval": [0, 1, 2]"#));
    refused(
        &["energy", iv.to_str().unwrap()],
        "curves[0].segments[0].interval: an interval is two numbers [u0, u1], got 3",
    );
    let beta = faired_doc("[[0,0],[1,1],[2,0]]", "[1,1,1]", "", r#"{ "criterion": "bending-integral", "beta": 0.5 }"#);
    refused(
        &["energy", scratch("beta.json", &beta).to_str().unwrap()],
        "fairing.beta: criterion \"bending-integral\" has no α, β",
    );
    let v = scratch("v2.json", r#"{ "ratbez": 2, "curves": [] }"#);
    let o = ratbez(&["energy", v.to_str().unwrap()]);
    assert_eq!(stderr(&o).matches("ratbez:").count(), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("v2.json: \"ratbez\" (the version field): unsupported document version 2"));
    let o = ratbez(&[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).lines().count() == 1 && stderr(&o).contains("ratbez --help"), "{}", stderr(&o));
    let a = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/fig14-degree4.json");
    let o = ratbez(&["eval", a.to_str().unwrap(), "--at", "-1e-300"]);
    assert!(stderr(&o).contains("--at: -1e-300 is outside") && stderr(&o).len() < 120, "{}", stderr(&o));
    // A flag with nothing to evaluate is said; alone it is an error.
    refused(&["eval", a.to_str().unwrap(), "--at-bary", "1:0:0"], "--at-bary: ");
    let o = ratbez(&["eval", a.to_str().unwrap(), "--at", "0.5", "--at-bary", "1:0:0"]);
    assert!(
        o.status.success() && stderr(&o).contains("warning: --at-bary") && stderr(&o).contains("no triangular patches")
    );
    // Weights the document gives are reported as the document gives them.
    let p = scratch("w.json", &curve_doc("[[0,0],[1,1],[2,0]]", "[1e163,1,1e-300]", ""));
    refused(&["energy", p.to_str().unwrap()], "segments[0].weights[2]: weight 1e-300 is");
    // Names are escaped: no raw ESC, CR or LF reaches the terminal.
    let p = scratch(
        "name.json",
        r#"{ "ratbez": 1, "curves": [ { "name": "a\u001b[2J\r\nfake \"ok\"", "segments": [ { "points": [[0,0],[1,1],[2,0]], "weights": [1,0,1] } ] } ] }"#,
    );
    let o = ratbez(&["energy", p.to_str().unwrap()]);
    let e = stderr(&o);
    assert!(!e.contains('\u{1b}') && !e.contains('\r') && e.lines().count() == 1, "{e:?}");
    assert!(e.contains(r#"curves[0] "a\u{1b}[2J\r\nfake \"ok\"".segments[0].weights[1]"#), "{e}");
}

#[test]
fn a_streamed_save_that_fails_leaves_the_target_as_it_was() {
    use ratbez::geom::document::{save_atomic_with, Document};
    use std::io::Write;
    let dir = empty_dir("stream");
    let t = dir.join("doc.json");
    std::fs::write(&t, "old").unwrap();
    let e = save_atomic_with(&t, |w| {
        w.write_all(b"{ half a document")?;
        Err(std::io::Error::other("the serialiser gave up"))
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("doc.json") && e.contains("gave up"), "{e}");
    assert_eq!(std::fs::read_to_string(&t).unwrap(), "old");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "a temporary file was left behind");
    // What a document writes to a file as it is serialised is its `to_json`, byte for byte.
    let doc =
        Document::from_json(&std::fs::read_to_string(Path::new("assets/fig15-closed-5-4-4-5.json")).unwrap()).unwrap();
    save_atomic_with(&t, |w| doc.write_json(w)).unwrap();
    assert_eq!(std::fs::read_to_string(&t).unwrap(), doc.to_json());
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn saves_cannot_be_subverted() {
    use std::os::unix::fs::{symlink, PermissionsExt};
    let dir = empty_dir("save");
    // Permissions of the target are kept.
    let t = dir.join("private.json");
    std::fs::write(&t, "old").unwrap();
    std::fs::set_permissions(&t, std::fs::Permissions::from_mode(0o600)).unwrap();
    save_atomic(&t, "new").unwrap();
    assert_eq!(std::fs::read_to_string(&t).unwrap(), "new");
    assert_eq!(std::fs::metadata(&t).unwrap().permissions().mode() & 0o777, 0o600);
    // The owner is kept where the saver may set it (as root: a file of another user stays theirs).
    if std::os::unix::fs::chown(&t, Some(4321), Some(4321)).is_ok() {
        use std::os::unix::fs::MetadataExt;
        save_atomic(&t, "owned").unwrap();
        let m = std::fs::metadata(&t).unwrap();
        assert_eq!((m.uid(), m.gid()), (4321, 4321));
    }
    // A symlink is written through: the file it points to changes, the link stays a link.
    let real = dir.join("real.json");
    std::fs::write(&real, "old").unwrap();
    let link = dir.join("link.json");
    symlink(&real, &link).unwrap();
    save_atomic(&link, "through").unwrap();
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read_to_string(&real).unwrap(), "through");
    // A read-only target is not replaced, and says so.
    let ro = dir.join("ro.json");
    std::fs::write(&ro, "keep").unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o444)).unwrap();
    let e = save_atomic(&ro, "x").unwrap_err().to_string();
    assert!(e.contains("ro.json") && e.contains("read-only"), "{e}");
    assert_eq!(std::fs::read_to_string(&ro).unwrap(), "keep");
    // A special file (a FIFO) is refused, not replaced by a regular file.
    let fifo = dir.join("fifo");
    if Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
        let e = save_atomic(&fifo, "x").unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        assert!(!std::fs::metadata(&fifo).unwrap().is_file());
    }
    // A directory as target is refused; no temporary file is left behind by any of the failures.
    let e = save_atomic(&dir, "x").unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    // Files planted at likely temporary names are never followed.
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "untouched").unwrap();
    for pid in [std::process::id(), 0, 1] {
        let _ = symlink(&victim, dir.join(format!(".out.json.{pid}.tmp")));
    }
    save_atomic(&dir.join("out.json"), "result").unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "untouched");
    assert_eq!(std::fs::read_to_string(dir.join("out.json")).unwrap(), "result");
    let _ = std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o644));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn energy_of_a_high_degree_integral_with_fixed_weights_matches_its_fair() {
    // Degree 30 with all but three weights fixed: `fair` solves three, `energy` must not need all 29.
    let pts: Vec<String> =
        (0..=30).map(|i| format!("[{i},{},{}]", ((i * 7) % 5) as f64 * 0.3, (i % 3) as f64 * 0.2)).collect();
    let fixed: Vec<usize> = (4..30).collect();
    let doc = faired_doc(
        &format!("[{}]", pts.join(",")),
        &format!("{:?}", vec![1.0; 31]),
        "",
        &format!(r#"{{ "criterion": "stiffness-integral", "fixed": {fixed:?} }}"#),
    );
    let p = scratch("hi.json", &doc);
    let e = ratbez(&["energy", p.to_str().unwrap()]);
    assert!(e.status.success(), "{}", stderr(&e));
    let f = ratbez(&["fair", p.to_str().unwrap()]);
    let (ev, fv): (serde_json::Value, serde_json::Value) =
        (serde_json::from_slice(&e.stdout).unwrap(), serde_json::from_slice(&f.stdout).unwrap());
    let (a, b) = (
        ev["curves"][0]["segments"][0]["value"].as_f64().unwrap(),
        fv["curves"][0]["segments"][0]["before"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= 1e-9 * a, "energy {a} vs fair's before {b}");
}

/// Found by the fuzzer: `analyse` at a joint whose tangent vanishes (coincident control points) printed
/// `null` for the curvature jump without saying so; now the curvatures and jumps are `null` exactly where
/// a side's curvature is undefined, as the README says.
#[test]
fn analyse_at_a_degenerate_joint_says_undefined() {
    let doc = r#"{ "ratbez": 1, "curves": [ { "name": "d", "segments": [
        { "points": [[0,0],[1,1],[2,1],[2,1]], "weights": [1,1,1,1] },
        { "points": [[2,1],[3,1],[4,0],[5,0]], "weights": [1,1,1,1] } ] } ] }"#;
    let o = ratbez(&["analyse", scratch("degenerate.json", doc).to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let j = &v["curves"][0]["joints"][0];
    assert!(j["curvature"][0].is_null() && j["curvature_jump"].is_null(), "{j}");
    assert!(j["curvature"][1].as_f64().unwrap() > 0.0 && j["position_gap"] == 0.0);
}

/// Bounds at the edges of what they accept: a box of one point (every weight fixed on it, whichever way the
/// gradient pushes), a box wider than the degeneracy test, a box far from the start. No panic, no claim the
/// solver did not reach, and the report is what was written.
#[test]
fn extreme_weight_bounds_are_solved_or_reported_honestly() {
    let bulge = "[[-4,-1],[-4,-0.6],[-5.2,-0.8],[-5.2,0.8],[-4,0.6],[-4,1]]";
    for (bounds, outcome) in [
        ("[1, 1]", "bounded_minimum"),
        ("[5, 5]", "bounded_minimum"),
        ("[1e-300, 1e300]", "degenerate_drift"),
        ("[20, 30]", "bounded_minimum"),
    ] {
        let fairing = format!(r#"{{ "criterion": "stiffness", "weight_bounds": {bounds} }}"#);
        let p = scratch("bounds.json", &faired_doc(bulge, "[1,1,1,1,1,1]", "", &fairing));
        let out = p.with_file_name("bounds-out.json");
        let o = ratbez(&["fair", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert!(!stderr(&o).contains("panicked"), "{bounds}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let s = &v["curves"][0]["segments"][0];
        assert_eq!(s["outcome"], outcome, "{bounds}: {s}");
        let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(s["weights"], written["curves"][0]["segments"][0]["weights"], "{bounds}");
    }
}
