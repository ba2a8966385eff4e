//! File → Import… and File → Export…: a file written by OpenCASCADE opens as a new unsaved document ready
//! to fair, the document goes out as STEP and comes back the same, bad files leave the document as it was.

use std::path::{Path, PathBuf};

use ratbez_editor::curve::commands::Command;
use ratbez_editor::curve::refair::{default_spec, refair_all};
use ratbez_editor::session::Recent;
use ratbez_editor::session::{Level, ShellAction};
use ratbez_editor::EditorApp;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures").join(name)
}

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("ratbez-editor-interchange-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn an_imported_file_opens_unsaved_and_ready_to_fair_and_exports_back() {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(None, Recent::default());
    app.act(ShellAction::Import(fixture("occt-shapes.step")).into(), &ctx);
    // Its B-spline curve is edited as its Bézier segments, and the status says so.
    assert_eq!(app.session.status.level, Level::Warning, "{:?}", app.session.status);
    assert!(app.session.status.text.contains("1 B-spline curve (\"curve #50\")"), "{:?}", app.session.status);
    assert!(app.session.doc.document().curves.iter().all(|c| c.bspline.is_none()));
    let doc = app.session.doc.document().clone();
    assert_eq!((doc.curves.len(), doc.surfaces.len()), (4, 1));
    assert!(app.session.path.is_none(), "Save asks where: the JSON is a new file");
    assert!(app.session.title().contains("occt-shapes.step (imported"), "{}", app.session.title());
    // Ready to fair: switch the B-spline curve's criterion on and fair it.
    let mut spec = default_spec();
    spec.alpha = Some(0.8);
    app.session.doc.apply(&Command::SetFairing { curve: 0, spec: Some(spec) }).unwrap();
    let r = refair_all(&mut app.session.doc, 0).unwrap();
    assert_eq!(r.len(), 3);
    assert!(r.iter().all(|s| s.ok()), "{r:?}");
    // Out as STEP and back: the same document.
    let out = scratch().join("back.step");
    app.act(ShellAction::ExportCad(out.clone()).into(), &ctx);
    assert_eq!(app.session.status.level, Level::Info, "{:?}", app.session.status);
    let faired = app.session.doc.document().clone();
    app.act(ShellAction::Import(out).into(), &ctx);
    let back = app.session.doc.document().clone();
    assert_eq!(back.curves.len(), faired.curves.len());
    for (a, b) in faired.curves.iter().zip(&back.curves) {
        assert_eq!(a.segments.len(), b.segments.len());
        for (s, t) in a.segments.iter().zip(&b.segments) {
            for (p, q) in s.points.iter().zip(&t.points) {
                assert!(p.iter().zip(q).all(|(x, y)| (x - y).abs() < 1e-12), "{p:?} {q:?}");
            }
        }
    }
    // DXF holds no surfaces: the export says which it left out.
    app.act(ShellAction::ExportCad(scratch().join("curves.dxf")).into(), &ctx);
    assert_eq!(app.session.status.level, Level::Warning, "{:?}", app.session.status);
    assert!(app.session.status.text.contains("not written"));
}

#[test]
fn a_bad_file_is_a_visible_message_and_the_document_stays() {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(None, Recent::default());
    let before = app.session.doc.document().clone();
    let bad = scratch().join("broken.igs");
    std::fs::write(&bad, "not an IGES file\n").unwrap();
    app.act(ShellAction::Import(bad).into(), &ctx);
    assert_eq!(app.session.status.level, Level::Error);
    assert!(app.session.status.text.contains("not imported (document unchanged)"), "{}", app.session.status.text);
    assert_eq!(app.session.doc.document(), &before);
    app.act(ShellAction::ExportCad(scratch().join("x.docx")).into(), &ctx);
    assert_eq!(app.session.status.level, Level::Error);
}

#[test]
fn a_cad_file_on_the_command_line_or_through_open_is_imported() {
    let app = EditorApp::new(Some(fixture("ezdxf-curves.dxf")), Recent::default());
    assert_eq!(app.session.status.level, Level::Warning, "{:?}", app.session.status);
    assert!(app.session.status.text.contains("2 B-spline curves"), "{:?}", app.session.status);
    assert_eq!(app.session.doc.document().curves.len(), 9);
    assert!(app.session.path.is_none());
    let mut app = EditorApp::new(None, Recent::default());
    app.act(ShellAction::Open(fixture("inkscape-style.svg")).into(), &egui::Context::default());
    assert_eq!(app.session.doc.document().curves.len(), 10, "{:?}", app.session.status);
}
