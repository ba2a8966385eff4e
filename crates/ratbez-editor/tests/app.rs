//! The editor driven like a user drives it, headless with egui_kittest: pointer drags on the canvas, the
//! side panel's widgets, files and prompts. Expected weights come from `ratbez-opt` called directly.

use ratbez_core::{assert_near, ElementPath};
use std::path::{Path, PathBuf};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{read_document, CriterionName, Document, FairingSpec};
use ratbez_editor::curve::CurveAction;
use ratbez_editor::curve::PointId;
use ratbez_editor::session::Recent;
use ratbez_editor::session::{Dialog, Level, ShellAction};
use ratbez_editor::EditorApp;
use ratbez_opt::{fair_segment_with, SolveOptions};

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name)
}

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    Harness::builder().with_size([1200.0, 800.0]).build_ui_state(|ui, app: &mut EditorApp| app.ui(ui), app)
}

fn screen_of(h: &Harness<'_, EditorApp>, id: PointId) -> egui::Pos2 {
    let app = h.state();
    let s = app.curves.view.expect("a view after the first frame").to_screen(app.session.doc.point(id).unwrap());
    egui::pos2(s[0] as f32, s[1] as f32)
}

/// Hover, press, move in `steps` moves, release: a real pointer drag.
fn drag(h: &mut Harness<'_, EditorApp>, from: egui::Pos2, by: egui::Vec2, steps: usize) {
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=steps {
        h.hover_at(from + by * (k as f32 / steps as f32));
        h.step();
    }
    h.drop_at(from + by);
    h.step();
    h.step();
}

fn segment(doc: &Document, c: usize, s: usize) -> RationalBezier {
    doc.composite(c).unwrap().segments()[s].clone()
}

fn fair(seg: &RationalBezier, spec: &FairingSpec) -> Vec<f64> {
    let r = fair_segment_with(seg, spec, &SolveOptions::default(), &ElementPath::element("test")).unwrap();
    assert!(r.converged() && r.local_minimum(), "{r:?}");
    r.weights
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ratbez-editor-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_pointer_drag_moves_the_point_refairs_only_its_segment_and_undoes_in_one_step() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    let original = h.state().session.doc.document().clone();
    // Curve 1 is the composite cubic; point 2 of segment 1 is inside segment 1 only.
    let id = PointId { curve: 1, segment: 1, index: 2 };
    let from = screen_of(&h, id);
    let p0 = h.state().session.doc.point(id).unwrap();
    let by = egui::vec2(30.0, -24.0);
    drag(&mut h, from, by, 6);
    let app = h.state();
    let scale = app.curves.view.unwrap().scale;
    let (a, b) = app.curves.view.unwrap().axes;
    let p1 = app.session.doc.point(id).unwrap();
    assert!((p1[a] - p0[a] - by.x as f64 / scale).abs() < 1e-9, "{p0:?} → {p1:?}");
    assert!((p1[b] - p0[b] + by.y as f64 / scale).abs() < 1e-9, "{p0:?} → {p1:?}");
    let doc = app.session.doc.document();
    // The touched segment has what the library computes for the new polygon (from the weights it had).
    let moved = segment(doc, 1, 1);
    let from_before = RationalBezier::with_interval(moved.points().to_vec(), vec![1.0; 4], moved.interval()).unwrap();
    assert_near!(
        &doc.curves[1].segments[1].weights,
        &fair(&from_before, doc.curves[1].fairing.as_ref().unwrap()),
        1e-7,
    );
    // Untouched segments and the other curve keep their weights.
    for s in [0, 2, 3] {
        assert_eq!(doc.curves[1].segments[s].weights, original.curves[1].segments[s].weights);
    }
    assert_eq!(doc.curves[0], original.curves[0]);
    assert!(app.curves.last_refair.segments.iter().all(|r| r.ok()));
    // One undo restores everything.
    h.state_mut().push(ShellAction::Undo);
    h.step();
    assert_eq!(h.state().session.doc.document(), &original);
}

#[test]
fn criterion_switch_alpha_slider_and_fixed_toggle_refair_as_the_library_says() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    let original = h.state().session.doc.document().clone();
    let seg0 = segment(&original, 0, 0);
    // The criterion combo box: pick stiffness-integral.
    h.get_by_label("criterion").click();
    h.run_steps(2);
    h.get_by_label("stiffness-integral").click();
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    let spec = doc.curves[0].fairing.clone().unwrap();
    assert_eq!(spec.criterion, CriterionName::StiffnessIntegral);
    assert_near!(&doc.curves[0].segments[0].weights, &fair(&seg0, &spec), 1e-7);

    // The α slider: click on its rail; the weights are the library's for the α it set.
    let before_alpha = segment(&doc, 0, 0);
    let slider = h.get_by_role_and_label(egui::accesskit::Role::Slider, "α (β = 1 − α)");
    let r = slider.rect();
    slider.hover();
    h.step();
    h.drag_at(egui::pos2(r.left() + 0.3 * r.width(), r.center().y));
    h.step();
    h.drop_at(egui::pos2(r.left() + 0.3 * r.width(), r.center().y));
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    let spec = doc.curves[0].fairing.clone().unwrap();
    assert!((spec.alpha() - 0.8).abs() > 0.05 && (spec.alpha() + spec.beta() - 1.0).abs() < 1e-12, "{spec:?}");
    assert_near!(&doc.curves[0].segments[0].weights, &fair(&before_alpha, &spec), 1e-7);

    // Fix ω2: the others move, ω2 keeps its value.
    let before_fix = segment(&doc, 0, 0);
    h.get_by_label("ω2").click();
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    let spec = doc.curves[0].fairing.clone().unwrap();
    assert_eq!(spec.fixed(), &[2]);
    let expect = fair(&before_fix, &spec);
    assert_near!(&doc.curves[0].segments[0].weights, &expect, 1e-7);
}

#[test]
fn with_fairing_off_the_weight_handle_changes_the_weight_and_the_curve() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    h.state_mut().push(CurveAction::SetCriterion { curve: 0, spec: None });
    h.run_steps(2);
    let id = PointId { curve: 0, segment: 0, index: 2 };
    let before = h.state().session.doc.document().clone();
    let x0 = before.composite(0).unwrap().eval(0.5).unwrap();
    let handle = screen_of(&h, id) + egui::vec2(0.0, -16.0);
    // Up by 60 px multiplies the weight by e.
    drag(&mut h, handle, egui::vec2(0.0, -60.0), 4);
    let doc = h.state().session.doc.document().clone();
    let w = doc.curves[0].segments[0].weights[2];
    assert!((w - std::f64::consts::E).abs() < 1e-9, "{w}");
    let x1 = doc.composite(0).unwrap().eval(0.5).unwrap();
    assert!((x1 - x0).length() > 1e-3);
    // The point itself did not move, and one undo restores the weight.
    assert_eq!(doc.curves[0].segments[0].points, before.curves[0].segments[0].points);
    h.state_mut().push(ShellAction::Undo);
    h.step();
    assert_eq!(h.state().session.doc.document().curves[0].segments[0].weights[2], 1.0);
}

#[test]
fn open_edit_save_reopen_round_trips_and_a_bad_file_changes_nothing() {
    let dir = scratch("files");
    let file = dir.join("fig12.json");
    std::fs::copy(asset("fig12-cubic-four-segments.json"), &file).unwrap();
    let recent = Recent::load(Some(dir.join("recent.json")));
    let mut h = harness(EditorApp::new(Some(file.clone()), recent));
    h.run_steps(2);
    let id = PointId { curve: 0, segment: 2, index: 1 };
    let from = screen_of(&h, id);
    drag(&mut h, from, egui::vec2(12.0, 20.0), 3);
    assert!(h.state().session.doc.dirty);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    assert!(!h.state().session.doc.dirty, "{:?}", h.state().session.status);
    let edited = h.state().session.doc.document().clone();
    assert_eq!(read_document(&file).unwrap(), edited);
    // The recent list has the file.
    assert_eq!(Recent::load(Some(dir.join("recent.json"))).files, vec![std::fs::canonicalize(&file).unwrap()]);
    // A malformed file: an error that names the field, and the document is untouched.
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{ "ratbez": 1, "curves": [], "colour": "red" }"#).unwrap();
    h.state_mut().push(ShellAction::Open(bad));
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.session.status.level, Level::Error);
    assert!(app.session.status.text.contains("colour"), "{}", app.session.status.text);
    assert_eq!(app.session.doc.document(), &edited);
    assert_eq!(app.session.path.as_deref(), Some(file.as_path()));
    // Reopen: exactly what was saved.
    h.state_mut().push(ShellAction::Open(file.clone()));
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document(), &edited);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unsaved_changes_prompt_before_opening_another_file() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    let id = PointId { curve: 0, segment: 0, index: 1 };
    let from = screen_of(&h, id);
    drag(&mut h, from, egui::vec2(0.0, 25.0), 3);
    let edited = h.state().session.doc.document().clone();
    h.state_mut().push(ShellAction::Open(asset("fig11-cubic-segment.json")));
    h.run_steps(3);
    assert!(matches!(h.state().dialog, Some(Dialog::Unsaved { .. })));
    h.get_by_label("Unsaved changes");
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(h.state().dialog.is_none());
    assert_eq!(h.state().session.doc.document(), &edited);
    h.state_mut().push(ShellAction::Open(asset("fig11-cubic-segment.json")));
    h.run_steps(3);
    h.get_by_label("Discard").click();
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document(), &read_document(&asset("fig11-cubic-segment.json")).unwrap());
    assert!(!h.state().session.doc.dirty);
}

#[test]
fn delete_key_removes_selected_inner_points_and_undo_restores_them() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    let original = h.state().session.doc.document().clone();
    let id = PointId { curve: 0, segment: 0, index: 2 };
    let at = screen_of(&h, id);
    h.hover_at(at);
    h.step();
    h.drag_at(at);
    h.step();
    h.drop_at(at);
    h.run_steps(2);
    assert!(h.state().curves.marks.selection.contains(&id));
    h.key_press(egui::Key::Delete);
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    assert_eq!(doc.curves[0].segments[0].points.len(), 4, "{:?}", h.state().session.status);
    // The cubic that is left was re-faired with the curve's criterion.
    let seg = RationalBezier::with_interval(
        segment(&doc, 0, 0).points().to_vec(),
        vec![1.0; 4],
        segment(&doc, 0, 0).interval(),
    )
    .unwrap();
    assert_near!(&doc.curves[0].segments[0].weights, &fair(&seg, doc.curves[0].fairing.as_ref().unwrap()), 1e-7);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document(), &original);
}

#[test]
fn the_comb_tooth_at_u0_is_scale_times_the_curvature_on_screen() {
    let mut app = EditorApp::new(Some(asset("fig14-degree4.json")), Recent::default());
    app.curves.display.scale = 0.4;
    let mut h = harness(app);
    h.run_steps(2);
    let app = h.state();
    // κ(0) of a rational Bézier curve of degree n: (n−1)/n · w0 w2 / w1² · ‖Δb0 × Δb1‖ / ‖Δb0‖³.
    let (b0, b1, b2) = (
        ratbez_core::DVec3::new(0.0, 0.0, 0.0),
        ratbez_core::DVec3::new(0.0, 1.0, 1.2),
        ratbez_core::DVec3::new(0.0, 2.0, 0.8),
    );
    let (d0, d1) = (b1 - b0, b2 - b1);
    let kappa = 3.0 / 4.0 * d0.cross(d1).length() / d0.length().powi(3);
    let view = app.curves.view.unwrap();
    let base = view.to_screen([0.0, 0.0, 0.0]);
    let scene = app.scene().unwrap();
    let tooth = scene
        .prims
        .iter()
        .find_map(|p| match p {
            ratbez_editor::render::Prim::Lines { lines, .. }
                if (lines[0][0][0] as f64 - base[0]).abs() < 1e-3 && (lines[0][0][1] as f64 - base[1]).abs() < 1e-3 =>
            {
                Some(lines[0])
            }
            _ => None,
        })
        .expect("the teeth of the segment");
    let len = ((tooth[1][0] - tooth[0][0]).powi(2) + (tooth[1][1] - tooth[0][1]).powi(2)).sqrt() as f64;
    let expect = view.scale * 0.4 * kappa;
    assert!((len - expect).abs() < 1e-3 * expect + 1e-3, "{len} vs {expect}");
}

#[test]
fn export_writes_the_drawn_scene_as_svg_and_png() {
    let dir = scratch("export");
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    for name in ["view.svg", "view.png"] {
        h.state_mut().push(ShellAction::Export(dir.join(name)));
        h.run_steps(1);
        assert_eq!(h.state().session.status.level, Level::Info, "{:?}", h.state().session.status);
    }
    let scene = h.state().scene().cloned().unwrap();
    let svg = std::fs::read_to_string(dir.join("view.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    assert_eq!(
        svg.matches("<polyline").count(),
        scene
            .prims
            .iter()
            .filter(|p| matches!(p, ratbez_editor::render::Prim::Polyline { points, .. } if points.len() >= 2))
            .count()
    );
    let file = std::io::BufReader::new(std::fs::File::open(dir.join("view.png")).unwrap());
    let png = vello_cpu::Pixmap::from_png(file).unwrap();
    assert_eq!((png.width() as f32, png.height() as f32), (scene.size[0].round(), scene.size[1].round()));
    let bg = ratbez_editor::render::BACKGROUND;
    let drawn = png.data().iter().filter(|p| [p.r, p.g, p.b] != [bg[0], bg[1], bg[2]]).count();
    assert!(drawn > 1000, "{drawn}");
    // The last wide opaque polyline drawn (a curve) is in the picture where the scene puts it: a pixel next
    // to its middle edge (away from the joint markers at its ends) has its colour.
    let (points, colour) = scene
        .prims
        .iter()
        .rev()
        .find_map(|p| match p {
            ratbez_editor::render::Prim::Polyline { points, width, colour } if *width >= 1.5 && colour[3] == 255 => {
                Some((points, *colour))
            }
            _ => None,
        })
        .expect("the default scene has a wide polyline");
    let k = points.len() / 2;
    let mid = [
        0.5 * (points[k][0] + points[k + 1][0]) - scene.min[0],
        0.5 * (points[k][1] + points[k + 1][1]) - scene.min[1],
    ];
    let near = (-1..=1).flat_map(|dx| (-1..=1).map(move |dy| (dx, dy))).any(|(dx, dy)| {
        let p = png.sample((mid[0] as i32 + dx) as u16, (mid[1] as i32 + dy) as u16);
        [p.r, p.g, p.b].iter().zip(&colour).all(|(a, b)| a.abs_diff(*b) <= 8)
    });
    assert!(near, "no pixel of colour {colour:?} next to {mid:?}");
    // A file name without .svg / .png is refused with a message.
    h.state_mut().push(ShellAction::Export(dir.join("view.txt")));
    h.run_steps(1);
    assert_eq!(h.state().session.status.level, Level::Error);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_parameter_markers_drag_along_the_curve_and_refair_with_the_new_parameters() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    h.get_by_label("at two parameters a, b (else at the ends)").click();
    h.run_steps(2);
    let spec = h.state().session.doc.document().curves[0].fairing.clone().unwrap();
    assert_eq!(spec.at(), ratbez_core::document::At::Params(0.25, 0.75));
    // Drag the a marker of curve 0 towards the middle of the curve.
    let doc = h.state().session.doc.document().clone();
    let seg = segment(&doc, 0, 0);
    let view = h.state().curves.view.unwrap();
    let on = |t: f64| {
        let s = view.to_screen(ratbez_core::curve::ParamCurve::eval(&seg, t).to_array());
        egui::pos2(s[0] as f32, s[1] as f32)
    };
    let (from, to) = (on(0.25), on(0.4));
    drag(&mut h, from, to - from, 5);
    let doc = h.state().session.doc.document().clone();
    let spec = doc.curves[0].fairing.clone().unwrap();
    let ratbez_core::document::At::Params(a, b) = spec.at() else { panic!("{spec:?}") };
    assert!((a - 0.4).abs() < 0.02 && b == 0.75, "a = {a}, b = {b}");
    // The weights are the library's for the new a, b (fairing the polygon with the weights it had).
    let before = segment(&h.state().session.doc.document().clone(), 0, 0);
    let expect = fair(
        &RationalBezier::with_interval(before.points().to_vec(), before.weights().to_vec(), before.interval()).unwrap(),
        &spec,
    );
    let w = &doc.curves[0].segments[0].weights;
    // Normal form ω(a) = ω(b) = 1: the library's weights from its own result are a fixed point.
    assert_near!(w, &expect, 1e-6);
    let rb = segment(&doc, 0, 0);
    assert!((rb.weight_at(a) - 1.0).abs() < 1e-9 && (rb.weight_at(b) - 1.0).abs() < 1e-9);
}

#[test]
fn save_in_the_prompt_without_a_file_asks_where_then_opens_what_was_asked() {
    let dir = scratch("prompt-save");
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    let id = PointId { curve: 0, segment: 0, index: 1 };
    let from = screen_of(&h, id);
    drag(&mut h, from, egui::vec2(0.0, 25.0), 3);
    let edited = h.state().session.doc.document().clone();
    let other = asset("fig11-cubic-segment.json");
    h.state_mut().push(ShellAction::Open(other.clone()));
    h.run_steps(3);
    h.get_by_label("Save").click();
    h.run_steps(3);
    assert!(matches!(h.state().dialog, Some(Dialog::SaveAs { .. })), "{:?}", h.state().dialog);
    let target = dir.join("kept.json");
    h.state_mut().push(ShellAction::SaveAs(target.clone()));
    h.run_steps(2);
    // The edit is on disk and the file asked for is open.
    assert_eq!(read_document(&target).unwrap(), edited);
    assert_eq!(h.state().session.doc.document(), &read_document(&other).unwrap());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Curvature at the end of each segment and the start of the next, from the library's evaluation (what the
/// comb's teeth show, scaled).
fn joint_curvatures(doc: &Document) -> Vec<[f64; 2]> {
    use ratbez_core::curve::ParamCurve;
    let c = doc.composite(0).unwrap();
    let s = c.segments();
    (0..s.len()).map(|j| [s[j].curvature(1.0), s[(j + 1) % s.len()].curvature(0.0)]).collect()
}

#[test]
fn the_g2_switch_and_make_g2_make_every_joint_curvature_continuous() {
    let mut h = harness(EditorApp::new(Some(asset("g2-oval-four-cubics.json")), Recent::default()));
    h.run_steps(2);
    let g2 = |doc: &Document| joint_curvatures(doc).iter().all(|[a, b]| (a - b).abs() <= 1e-6 * a.max(*b));
    // G2 off: every segment is faired on its own, as the library does it.
    h.get_by_label("G2 joints (curvature continuous)").click();
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    let spec = doc.curves[0].fairing.clone().unwrap();
    assert_eq!(spec.continuity, None);
    for s in 0..4 {
        let unit = RationalBezier::with_interval(
            segment(&doc, 0, s).points().to_vec(),
            vec![1.0; 4],
            segment(&doc, 0, s).interval(),
        )
        .unwrap();
        assert_near!(&doc.curves[0].segments[s].weights, &fair(&unit, &spec), 1e-7);
    }
    assert!(!g2(&doc), "{:?}", joint_curvatures(&doc));
    // Fairing off on these G1 weights, then Make G2; one undo restores the weights exactly.
    h.state_mut().push(CurveAction::SetCriterion { curve: 0, spec: None });
    h.run_steps(2);
    let before = h.state().session.doc.document().clone();
    h.get_by_label("Make G2").click();
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    assert!(g2(&doc), "{:?}", joint_curvatures(&doc));
    assert_ne!(doc, before);
    h.state_mut().push(ShellAction::Undo);
    h.step();
    assert_eq!(h.state().session.doc.document(), &before);
    // Stiffness again, then the G2 switch on: the comb has the same tooth on both sides of every joint.
    h.state_mut().push(CurveAction::SetCriterion { curve: 0, spec: Some(FairingSpec::new(CriterionName::Stiffness)) });
    h.run_steps(2);
    assert!(!g2(h.state().session.doc.document()));
    h.get_by_label("G2 joints (curvature continuous)").click();
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    assert_eq!(doc.curves[0].fairing.as_ref().unwrap().continuity, Some(ratbez_core::document::Continuity::G2));
    assert!(g2(&doc), "{:?}", joint_curvatures(&doc));
    // A drag with G2 on re-solves a window around the moved point: every joint stays G2. The handle moves
    // along its tangent (away from its joint point), so the joint stays G1.
    let id = PointId { curve: 0, segment: 1, index: 2 };
    let p = h.state().session.doc.point(id).unwrap();
    let q = h.state().session.doc.point(PointId { index: 3, ..id }).unwrap();
    h.state_mut().push(CurveAction::BeginDrag);
    for k in 1..=3 {
        let f = 1.0 + 0.03 * k as f64;
        let to = [q[0] + (p[0] - q[0]) * f, q[1] + (p[1] - q[1]) * f, 0.0];
        h.state_mut().push(CurveAction::DragPoints(vec![(id, to)]));
        h.step();
        assert!(g2(h.state().session.doc.document()), "{:?}", joint_curvatures(h.state().session.doc.document()));
    }
    h.state_mut().push(CurveAction::EndDrag);
    h.run_steps(2);
    assert!(g2(h.state().session.doc.document()));
    // The two-parameter form keeps the switch, and the joints stay G2 with it.
    h.get_by_label("at two parameters a, b (else at the ends)").click();
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    let spec = doc.curves[0].fairing.as_ref().unwrap();
    assert!(matches!(spec.at, Some(ratbez_core::document::At::Params(..))) && spec.continuity.is_some());
    assert!(g2(&doc), "{:?}", joint_curvatures(&doc));
}

#[test]
fn ctrl_shift_s_asks_where_to_save_and_ctrl_s_saves() {
    // Without a native dialog (headless) the in-window one asks; Ctrl+S alone would save in place.
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::S);
    h.run_steps(2);
    assert!(matches!(h.state().dialog, Some(Dialog::SaveAs { .. })), "{:?}", h.state().dialog);
    assert!(h.state().session.path.is_none(), "nothing saved yet");
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures").join(name)
}

/// What the library (and so `ratbez fair`) reaches on each segment of curve `c`, with the weights it writes.
fn library_outcomes(doc: &Document, c: usize) -> Vec<ratbez_opt::Outcome> {
    let spec = doc.curves[c].fairing.clone().unwrap();
    let reports = ratbez_opt::fair_curve_with(
        &doc.composite(c).unwrap(),
        &spec,
        &SolveOptions::default(),
        &ElementPath::element("c"),
    )
    .unwrap();
    reports.iter().map(|r| r.outcome).collect()
}

/// A real DXF imported in the editor and faired with the import's defaults: each segment reaches what
/// `ratbez fair` reaches, and the panel says why the segments collapsed to a point were left alone.
#[test]
fn an_imported_real_file_fairs_as_the_cli_does_and_the_panel_says_why_a_segment_was_left() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    assert!(h.state_mut().session.import(&fixture("real/ezdxf-no_layouts.dxf")));
    h.run_steps(2);
    let imported = h.state().session.doc.document().clone();
    assert_eq!(imported.curves[0].fairing.as_ref().unwrap().criterion, CriterionName::StiffnessIntegral);
    let expected = library_outcomes(&imported, 0);
    h.get_by_label("Fair all segments now").click();
    h.run_steps(3);
    let app = h.state();
    let doc = app.session.doc.document();
    for (s, want) in expected.iter().enumerate() {
        let got = app.curves.outcomes.of(doc, 0, s).map(|r| r.outcome);
        assert_eq!(got, Some(*want), "segment {s}");
    }
    assert!(expected.contains(&ratbez_opt::Outcome::NothingToFair));
    // The point segments keep their weights; the panel's row says why.
    assert_eq!(doc.curves[0].segments[6].weights, imported.curves[0].segments[6].weights);
    assert!(!h.query_all_by_label_contains("every control point is the same point").collect::<Vec<_>>().is_empty());
}

/// Under the stiffness at the ends a real IGES curve's segments end on the default lower bound: the editor
/// reaches the library's bounded minima, marks the weights in the weights panel and rings the points on the
/// canvas.
#[test]
fn weights_on_their_bound_are_marked_in_the_panel_and_on_the_canvas() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    assert!(h.state_mut().session.import(&fixture("occt-shapes.igs")));
    // The view fitted to the imported curves (as F does), so that every point is on the canvas.
    h.state_mut().curves.view = None;
    h.run_steps(2);
    h.state_mut().curves.active_curve = 2;
    h.run_steps(2);
    h.get_by_label("criterion").click();
    h.run_steps(2);
    h.get_by_label("stiffness").click();
    h.run_steps(3);
    let app = h.state();
    let doc = app.session.doc.document().clone();
    assert_eq!(doc.curves[2].fairing.as_ref().unwrap().criterion, CriterionName::Stiffness);
    let before = {
        let mut d = doc.clone();
        // The library from the imported weights: the editor faired from them.
        d.curves[2].segments =
            Document::from_json(&std::fs::read_to_string(scratch_import("occt-shapes.igs")).unwrap()).unwrap().curves
                [2]
            .segments
            .clone();
        d
    };
    let expected = library_outcomes(&before, 2);
    assert!(expected.iter().all(|o| *o == ratbez_opt::Outcome::BoundedMinimum), "{expected:?}");
    for (s, want) in expected.iter().enumerate() {
        assert_eq!(app.curves.outcomes.of(&doc, 2, s).map(|r| r.outcome), Some(*want), "segment {s}");
    }
    assert!(!h.query_all_by_label_contains("at its lower bound 0.1").collect::<Vec<_>>().is_empty());
    assert!(!h.query_all_by_label_contains("0.10000 lo").collect::<Vec<_>>().is_empty());
    let scene = app.curves.painted.scene().expect("a painted scene");
    let rings = scene
        .prims
        .iter()
        .filter(|p| matches!(p, ratbez_editor::render::Prim::Polyline { colour, .. } if *colour == ratbez_editor::render::palette::AT_BOUND))
        .count();
    // Every weight on its bound whose point lies on the canvas has its ring.
    let on_canvas = |q: [f64; 2]| {
        let (lo, size) = (scene.min, scene.size);
        (0..2).all(|k| q[k] as f32 >= lo[k] && q[k] as f32 <= lo[k] + size[k])
    };
    let visible = (0..expected.len())
        .flat_map(|s| app.curves.outcomes.of(&doc, 2, s).unwrap().active_bounds.iter().map(move |b| (s, b.index)))
        .filter(|&(s, index)| {
            on_canvas(
                app.curves
                    .view
                    .unwrap()
                    .to_screen(app.session.doc.point(PointId { curve: 2, segment: s, index }).unwrap()),
            )
        })
        .count();
    assert!(visible >= 4, "{visible} weights on their bound on the canvas");
    assert_eq!(rings, visible);
}

/// The document `ratbez import` writes for a fixture (the editor's import is the same library call).
fn scratch_import(name: &str) -> PathBuf {
    let bytes = std::fs::read(fixture(name)).unwrap();
    let format = ratbez_exchange::Format::from_path(&fixture(name)).unwrap();
    let (mut doc, _) = ratbez_exchange::import(&bytes, format).unwrap();
    // As the editor edits it: B-spline curves as their Bézier segments.
    doc.split_bsplines().unwrap();
    let p = scratch("import").join(format!("{name}.json"));
    std::fs::write(&p, doc.to_json()).unwrap();
    p
}

/// Edit → "Fair every curve and surface" writes what the library's document fairing (and `ratbez fair`)
/// gives, as one undo step: the thesis' degree-4 example reaches its Fig. 14 weights from any start.
#[test]
fn fair_everything_is_the_library_document_fairing_in_one_undo_step() {
    use ratbez_opt::document::DocumentFairing;
    let mut doc = read_document(&asset("fig14-degree4.json")).unwrap();
    doc.curves[0].segments[0].weights = vec![1.0, 3.0, 0.2, 2.0, 1.0];
    doc.surfaces = read_document(&asset("fig20-biquintic-2x2.json")).unwrap().surfaces;
    let file = scratch("fair-all").join("both.json");
    std::fs::write(&file, doc.to_json()).unwrap();
    let mut h = harness(EditorApp::new(Some(file), Recent::default()));
    h.run_steps(2);
    let before = h.state().session.doc.document().clone();
    h.state_mut().push(ShellAction::FairAll);
    h.run_steps(2);
    let after = h.state().session.doc.document().clone();
    let w = &after.curves[0].segments[0].weights;
    assert_near!(w.as_slice(), [1.0, 0.72756, 0.65027, 0.71681, 1.0].as_slice(), 1e-5);
    let (library, report) = before.fair(&SolveOptions::default()).unwrap();
    assert_eq!(after, library);
    assert!(report.all_verified());
    assert_ne!(after.surfaces, before.surfaces, "the surfaces were faired too");
    assert!(
        h.state().session.status.text.starts_with("faired 5 segments and patches"),
        "{}",
        h.state().session.status.text
    );
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document(), &before);
}
