//! Rendered images of the editor on the thesis' degree-4 example, one per offset mode, on the wgpu
//! software renderer (Mesa's llvmpipe here). The images are in `tests/snapshots/` for a reviewer to look
//! at; a changed rendering fails the test (run with `UPDATE_SNAPSHOTS=1` to accept a deliberate change).

use std::path::Path;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use ratbez_editor::curve::scene::OffsetKind;
use ratbez_editor::curve::CurveAction;
use ratbez_editor::session::Recent;
use ratbez_editor::EditorApp;

fn editor_on_fig14(offset: Option<OffsetKind>) -> Harness<'static, EditorApp> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/fig14-degree4.json");
    let mut app = EditorApp::new(Some(path), Recent::default());
    app.curves.display.offset = offset;
    app.curves.display.ghost = true;
    app.curves.display.scale = match offset {
        Some(OffsetKind::Curvature) => 0.5,
        Some(OffsetKind::Bending) => 0.1,
        _ => 0.004,
    };
    let mut h =
        Harness::builder().with_size([1200.0, 720.0]).wgpu().build_ui_state(|ui, app: &mut EditorApp| app.ui(ui), app);
    h.run_steps(2);
    // Fair with the document's criterion (stiffness at the ends), as after a first edit.
    let spec = h.state().session.doc.document().curves[0].fairing.clone();
    h.state_mut().push(CurveAction::SetCriterion { curve: 0, spec });
    h.run_steps(3);
    h
}

#[test]
fn one_image_per_offset_mode() {
    let mut results = egui_kittest::SnapshotResults::new();
    for (name, offset) in [
        ("fig14-curvature-comb", Some(OffsetKind::Curvature)),
        ("fig14-bending-energy", Some(OffsetKind::Bending)),
        ("fig14-stiffness-density", Some(OffsetKind::Stiffness)),
        ("fig14-no-offset", None),
    ] {
        let mut h = editor_on_fig14(offset);
        // The thesis' optimum of this example: ω = (1, .72756, .65027, .71681, 1).
        let w = &h.state().session.doc.document().curves[0].segments[0].weights;
        assert!((w[2] - 0.65027).abs() < 1e-4, "{w:?}");
        // Solve times differ from run to run, and the file's path from checkout to checkout: mask them.
        let masks: Vec<egui::Rect> =
            h.get_all_by_label_contains("µs").chain(h.get_all_by_label_contains(".json")).map(|n| n.rect()).collect();
        // Whole rows: the labels' widths follow the checkout's path.
        for r in masks {
            h.mask(egui::Rect::from_x_y_ranges(0.0..=1200.0, r.y_range()));
        }
        let options = egui_kittest::SnapshotOptions::new().max_failed_pixels(200);
        results.add(h.try_snapshot_options(name, &options));
    }
    results.unwrap();
}

/// Writes the README's picture of the editor (`cargo test -p ratbez-editor --test snapshots -- --ignored`).
#[test]
#[ignore = "writes assets/editor-fig14.png for the README"]
fn readme_screenshot() {
    let mut h = editor_on_fig14(Some(OffsetKind::Curvature));
    let image = h.render().expect("the software renderer draws");
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/editor-fig14.png");
    image.save(out).expect("writes the picture");
}
