//! Drawing from scratch, driven like a user with egui_kittest: the pen places points through the view
//! transform, completes segments of the chosen degree with G1 joints, closes, finishes, drops and takes
//! back points; whole curves are selected, moved, duplicated, renamed and deleted, one undo step each.

use std::path::{Path, PathBuf};

use egui_kittest::Harness;
use ratbez_core::assert_near;
use ratbez_core::curve::{JointTolerances, ParamCurve};
use ratbez_core::document::read_document;
use ratbez_editor::curve::{Command, CurveAction, Tool};
use ratbez_editor::session::{Recent, ShellAction};
use ratbez_editor::EditorApp;

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    Harness::builder().with_size([1200.0, 800.0]).build_ui_state(|ui, app: &mut EditorApp| app.ui(ui), app)
}

/// A fresh editor on an empty document with the pen.
fn empty_with_pen() -> Harness<'static, EditorApp> {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.state_mut().push(ShellAction::New);
    h.run_steps(2);
    assert!(h.state().session.doc.document().curves.is_empty());
    h.key_press(egui::Key::P);
    h.run_steps(2);
    assert_eq!(h.state().curves.tool, Tool::Pen);
    h
}

/// Press and release at `pos` with `modifiers`, then let the double-click time pass.
fn click(h: &mut Harness<'_, EditorApp>, pos: egui::Pos2, modifiers: egui::Modifiers) {
    h.hover_at(pos);
    h.step();
    let button = |pressed| egui::Event::PointerButton { pos, button: egui::PointerButton::Primary, pressed, modifiers };
    h.event_modifiers(button(true), modifiers);
    h.step();
    h.event_modifiers(button(false), modifiers);
    h.run_steps(4);
}

/// Press at `from`, move by `by` in four steps, release.
fn drag(h: &mut Harness<'_, EditorApp>, from: egui::Pos2, by: egui::Vec2) {
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=4 {
        h.hover_at(from + by * (k as f32 / 4.0));
        h.step();
    }
    h.drop_at(from + by);
    h.run_steps(2);
}

fn model(h: &Harness<'_, EditorApp>, p: egui::Pos2) -> [f64; 3] {
    h.state().curves.view.expect("a view").to_model([p.x as f64, p.y as f64], [0.0; 3])
}

fn screen(h: &Harness<'_, EditorApp>, q: [f64; 3]) -> egui::Pos2 {
    let s = h.state().curves.view.expect("a view").to_screen(q);
    egui::pos2(s[0] as f32, s[1] as f32)
}

fn points(h: &Harness<'_, EditorApp>, c: usize, s: usize) -> Vec<[f64; 3]> {
    let seg = &h.state().session.doc.document().curves[c].segments[s];
    seg.points.iter().map(|p| [p[0], p[1], p.get(2).copied().unwrap_or(0.0)]).collect()
}

#[test]
fn the_pen_draws_cubics_through_the_clicked_points_with_g1_joints() {
    let mut h = empty_with_pen();
    let first = [(150.0, 400.0), (250.0, 250.0), (400.0, 250.0), (500.0, 400.0)].map(|(x, y)| egui::pos2(x, y));
    for p in first {
        click(&mut h, p, egui::Modifiers::NONE);
    }
    // Four points make the first cubic: a curve with one segment through the clicked model points.
    let doc = h.state().session.doc.document().clone();
    assert_eq!(doc.curves.len(), 1);
    assert_eq!(doc.curves[0].segments.len(), 1);
    let expected: Vec<[f64; 3]> = first.iter().map(|p| model(&h, *p)).collect();
    for (got, want) in points(&h, 0, 0).iter().zip(&expected) {
        assert_near!(*got, *want, 1e-9);
    }
    // It has the default criterion and was faired: the weights are the library's minimum for these points.
    let spec = doc.curves[0].fairing.clone().expect("a criterion");
    let seg = doc.composite(0).unwrap().segments()[0].clone();
    let unit = ratbez_core::curve::RationalBezier::new(seg.points().to_vec(), vec![1.0; 4]).unwrap();
    let lib = ratbez_opt::fair_segment_with(&unit, &spec, &Default::default(), &ratbez_core::ElementPath::element("s"))
        .unwrap();
    assert!(lib.is_verified_minimum());
    assert_near!(doc.curves[0].segments[0].weights, lib.weights, 1e-7);
    assert!(lib.weights.iter().any(|w| (w - 1.0).abs() > 1e-3), "{:?}", lib.weights);
    // Three more points: the second cubic starts at the first's end, its first inner point on the tangent.
    for p in [(560.0, 520.0), (700.0, 520.0), (800.0, 400.0)].map(|(x, y)| egui::pos2(x, y)) {
        click(&mut h, p, egui::Modifiers::NONE);
    }
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    assert_eq!(doc.curves[0].segments.len(), 2);
    assert_eq!(doc.curves[0].segments.iter().map(|s| s.points.len() - 1).collect::<Vec<_>>(), vec![3, 3]);
    assert_eq!(points(&h, 0, 1)[0], points(&h, 0, 0)[3]);
    let joints = doc.composite(0).unwrap().joints(&JointTolerances::default());
    assert!(joints[0].g1, "{:?}", joints[0]);
    assert!(h.state().curves.pen.drawing.is_none(), "Enter finished the curve");
    // One undo takes back the last segment, another the curve.
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document().curves[0].segments.len(), 1);
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert!(h.state().session.doc.document().curves.is_empty());
}

#[test]
fn free_joints_keep_the_clicked_point_and_shift_makes_them_g1() {
    let mut h = empty_with_pen();
    h.state_mut().curves.pen.g1 = false;
    h.state_mut().curves.pen.degree = 2;
    for (x, y) in [(200.0, 400.0), (300.0, 250.0), (400.0, 400.0)] {
        click(&mut h, egui::pos2(x, y), egui::Modifiers::NONE);
    }
    let free = egui::pos2(380.0, 550.0);
    click(&mut h, free, egui::Modifiers::NONE);
    click(&mut h, egui::pos2(600.0, 500.0), egui::Modifiers::NONE);
    assert_near!(points(&h, 0, 1)[1], model(&h, free), 1e-9, "a free joint keeps the click");
    let joints = h.state().session.doc.document().composite(0).unwrap().joints(&JointTolerances::default());
    assert!(!joints[0].g1);
    // With Shift the next joint is G1.
    click(&mut h, egui::pos2(700.0, 300.0), egui::Modifiers::SHIFT);
    click(&mut h, egui::pos2(800.0, 400.0), egui::Modifiers::NONE);
    let joints = h.state().session.doc.document().composite(0).unwrap().joints(&JointTolerances::default());
    assert!(joints[1].g1, "{:?}", joints[1]);
}

#[test]
fn backspace_takes_a_point_back_escape_drops_the_segment_and_the_first_point_closes() {
    let mut h = empty_with_pen();
    for (x, y) in [(200.0, 300.0), (300.0, 200.0)] {
        click(&mut h, egui::pos2(x, y), egui::Modifiers::NONE);
    }
    h.key_press(egui::Key::Backspace);
    h.run_steps(1);
    assert_eq!(h.state().curves.pen.drawing.as_ref().unwrap().points.len(), 1);
    h.key_press(egui::Key::Escape);
    h.run_steps(1);
    assert!(h.state().curves.pen.drawing.is_none());
    assert!(h.state().session.doc.document().curves.is_empty(), "nothing unfinished reaches the document");
    // Four points, a cubic; two more and a click on the first point closes the curve with a third segment.
    let start = egui::pos2(200.0, 500.0);
    for p in [start, egui::pos2(200.0, 250.0), egui::pos2(450.0, 200.0), egui::pos2(700.0, 250.0)] {
        click(&mut h, p, egui::Modifiers::NONE);
    }
    click(&mut h, egui::pos2(800.0, 500.0), egui::Modifiers::NONE);
    let first = screen(&h, points(&h, 0, 0)[0]);
    click(&mut h, first, egui::Modifiers::NONE);
    let c = &h.state().session.doc.document().curves[0];
    assert!(c.closed, "clicking the first point closes");
    assert_eq!(c.segments.len(), 2);
    assert_eq!(c.segments[1].points.last().unwrap(), c.segments[0].points.first().unwrap());
    assert!(h.state().curves.pen.drawing.is_none());
}

#[test]
fn a_whole_curve_is_selected_moved_duplicated_renamed_and_deleted_one_undo_each() {
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    let before = h.state().session.doc.document().clone();
    // Click the curve between its control points: it is selected as a whole.
    let seg = before.composite(0).unwrap().segments()[0].clone();
    let on_curve = screen(&h, seg.eval(0.4).to_array());
    click(&mut h, on_curve, egui::Modifiers::NONE);
    assert_eq!(h.state().curves.marks.curve, Some(0));
    // Drag it: every point moves by the same model displacement.
    drag(&mut h, on_curve, egui::vec2(32.0, 20.0));
    let moved = h.state().session.doc.document().clone();
    let d = {
        let (a, b) = (&before.curves[0].segments[0].points[0], &moved.curves[0].segments[0].points[0]);
        [b[0] - a[0], b[1] - a[1]]
    };
    assert!(d[0] > 0.0 && d[1] < 0.0, "{d:?}");
    for (p, q) in before.curves[0].segments[0].points.iter().zip(&moved.curves[0].segments[0].points) {
        assert_near!([q[0] - p[0], q[1] - p[1]], d, 1e-9);
    }
    assert_eq!(moved.curves[1], before.curves[1], "the other curve stays");
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document(), &before, "one undo for the whole move");
    // Ctrl+D duplicates the selected curve, Delete removes the selection, each one undo step.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::D);
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    assert_eq!(doc.curves.len(), 3);
    assert_eq!(doc.curves[2].name, format!("{} copy", before.curves[0].name));
    assert_eq!(h.state().curves.marks.curve, Some(2), "the copy is selected");
    h.key_press(egui::Key::Delete);
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document().curves.len(), 2);
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document().curves.len(), 3);
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document(), &before);
    // Rename.
    h.state_mut().push(CurveAction::Edit(Command::Rename { curve: 1, name: "wing".into() }));
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document().curves[1].name, "wing");
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document(), &before);
}

#[test]
fn a_curve_drawn_in_an_opened_file_is_saved_by_ctrl_s() {
    let dir = std::env::temp_dir().join(format!("ratbez-drawing-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file: PathBuf = dir.join("fig14.json");
    let asset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/fig14-degree4.json");
    std::fs::copy(asset, &file).unwrap();
    let mut h = harness(EditorApp::new(Some(file.clone()), Recent::default()));
    h.run_steps(2);
    h.key_press(egui::Key::P);
    h.run_steps(1);
    for (x, y) in [(150.0, 650.0), (300.0, 600.0), (450.0, 650.0), (600.0, 600.0)] {
        click(&mut h, egui::pos2(x, y), egui::Modifiers::NONE);
    }
    h.key_press(egui::Key::Enter);
    h.run_steps(1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    assert!(h.state().dialog.is_none(), "Ctrl+S saves to the open file without asking");
    let saved = read_document(&file).unwrap();
    assert_eq!(saved.curves.len(), 2);
    assert_eq!(&saved, h.state().session.doc.document());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn new_surfaces_of_every_kind_are_valid_and_shown_and_a_surface_is_an_object() {
    use egui_kittest::kittest::Queryable;
    use ratbez_editor::app::Mode;
    use ratbez_editor::render::Prim;
    use ratbez_editor::surface::create::{flat, NewSurface};
    use ratbez_editor::surface::SurfaceAction;
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.state_mut().push(ShellAction::New);
    h.run_steps(2);
    h.state_mut().mode = Mode::Surfaces;
    h.run_steps(2);
    // The panel's button adds its default, a bicubic patch.
    h.get_by_label("Add surface").click();
    h.run_steps(3);
    for kind in [NewSurface::Grid { m: 2, n: 3, rows: 2, cols: 3 }, NewSurface::Triangle { n: 4 }] {
        h.state_mut().push(SurfaceAction::Add(Box::new(flat(kind, 1.5, "s"))));
        h.run_steps(3);
    }
    let doc = h.state().session.doc.document().clone();
    assert_eq!(doc.surfaces.len(), 3);
    doc.validate().unwrap();
    assert_eq!(doc.surfaces[1].grid, Some([2, 3]));
    assert!(matches!(doc.surfaces[2].patches[0], ratbez_core::document::PatchDoc::Triangle { degree: 4, .. }));
    let shaded = |h: &Harness<'_, EditorApp>| {
        h.state().scene().map_or(0, |s| {
            s.prims.iter().map(|p| if let Prim::Triangles { indices, .. } = p { indices.len() } else { 0 }).sum()
        })
    };
    assert!(shaded(&h) > 0, "the view draws them");
    // Keep only the first: click its middle to select it whole, then Ctrl+D and Delete, one undo each.
    for _ in 0..2 {
        h.state_mut().push(SurfaceAction::Delete(1));
        h.run_steps(2);
    }
    h.state_mut().curves.tool = Tool::Select;
    h.state_mut().push(ShellAction::Fit);
    h.run_steps(3);
    let cam = h.state().surfaces.view.camera.expect("a camera");
    let middle = ratbez_core::DVec3::ZERO;
    let s = cam.project(middle).screen;
    click(&mut h, egui::pos2(s[0] as f32, s[1] as f32), egui::Modifiers::NONE);
    assert_eq!(h.state().surfaces.view.selected_surface, Some(0));
    let one = h.state().session.doc.document().clone();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::D);
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document().surfaces.len(), 2);
    assert_eq!(h.state().session.doc.document().surfaces[1].name, "surface copy");
    h.key_press(egui::Key::Delete);
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document(), &one, "the copy deleted");
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document().surfaces.len(), 2);
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document(), &one);
    // Move it whole: a drag on the selected surface translates every point alike, one undo step.
    h.state_mut().surfaces.view.selected_surface = Some(0);
    let from = egui::pos2(s[0] as f32, s[1] as f32);
    drag(&mut h, from, egui::vec2(40.0, 0.0));
    let moved = h.state().session.doc.document().clone();
    let pts =
        |d: &ratbez_core::document::Document| ratbez_editor::surface::commands::patch_points(&d.surfaces[0].patches[0]);
    let shift = pts(&moved)[0] - pts(&one)[0];
    assert!(shift.length() > 1e-3, "it moved");
    for (a, b) in pts(&one).iter().zip(pts(&moved)) {
        assert_near!(b - *a, shift, 1e-9);
    }
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document(), &one, "one undo for the whole move");
}

#[test]
fn inflections_are_marked_and_the_osculating_circle_follows_the_pointer() {
    use ratbez_editor::render::palette::{INFLECTION, OSCULATING};
    use ratbez_editor::render::Prim;
    let mut h = harness(EditorApp::new(None, Recent::default()));
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    // One marker per inflection of every planar segment, where the library finds them.
    let expected: usize = (0..doc.curves.len())
        .flat_map(|c| doc.composite(c).unwrap().segments().to_vec())
        .map(|s| s.inflections().len())
        .sum();
    assert!(expected > 0, "the default composite cubic has inflections");
    let markers = |h: &Harness<'_, EditorApp>| {
        let s = h.state().scene().unwrap();
        s.prims.iter().filter(|p| matches!(p, Prim::Square { colour, .. } if *colour == INFLECTION)).count()
    };
    assert_eq!(markers(&h), expected);
    let extrema: usize = (0..doc.curves.len())
        .flat_map(|c| doc.composite(c).unwrap().segments().to_vec())
        .map(|s| s.curvature_extrema().len())
        .sum();
    let discs = h
        .state()
        .scene()
        .unwrap()
        .prims
        .iter()
        .filter(|p| matches!(p, Prim::Disc { colour, .. } if *colour == ratbez_editor::render::palette::EXTREMUM))
        .count();
    assert_eq!(discs, extrema);
    // Hover the fig14 curve: the circle drawn through the point, of radius 1/κ there.
    let seg = doc.composite(0).unwrap().segments()[0].clone();
    let at = screen(&h, seg.eval(0.4).to_array());
    h.hover_at(at);
    h.run_steps(2);
    let (c, s, t) = h.state().curves.marks.on_curve.expect("a point on the curve under the pointer");
    assert_eq!((c, s), (0, 0));
    assert!((t - 0.4).abs() < 0.03, "t = {t}");
    let scene = h.state().scene().unwrap().clone();
    let circle = scene
        .prims
        .iter()
        .find_map(|p| match p {
            Prim::Polyline { points, colour, .. } if *colour == OSCULATING => Some(points.clone()),
            _ => None,
        })
        .expect("the osculating circle");
    let view = h.state().curves.view.unwrap();
    let frame = seg.frame(t);
    let centre = view.to_screen((seg.eval(t) + frame.normal / frame.curvature).to_array());
    let r = view.scale / frame.curvature;
    for p in &circle {
        let d = ((p[0] as f64 - centre[0]).powi(2) + (p[1] as f64 - centre[1]).powi(2)).sqrt();
        assert!((d - r).abs() < 1e-3 * r + 0.01, "{d} vs {r}");
    }
}

#[test]
fn a_joint_weights_cannot_make_g2_is_crossed_out_and_says_why() {
    use ratbez_editor::render::palette::JOINT_BROKEN;
    use ratbez_editor::render::Prim;
    let dir = std::env::temp_dir().join(format!("ratbez-g2-marks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.json");
    // Two cubics bending opposite ways at their joint (an inflection there), faired with G2.
    std::fs::write(
        &file,
        r#"{ "ratbez": 1, "curves": [ { "name": "s", "segments": [
            { "points": [[0,0],[1,1],[2,1.5],[3,1.5]], "weights": [1,1,1,1] },
            { "points": [[3,1.5],[4,1.5],[5,1],[6,0]], "weights": [1,1,1,1] },
            { "points": [[6,0],[7,-1],[8,-1],[9,-2]], "weights": [1,1,1,1] } ],
          "fairing": { "criterion": "stiffness", "continuity": "G2" } } ] }"#,
    )
    .unwrap();
    let mut h = harness(EditorApp::new(Some(file), Recent::default()));
    h.run_steps(2);
    let app = h.state_mut();
    let reasons = app.curves.cache.unreachable(&app.session).to_vec();
    assert!(reasons[0][0].is_none(), "{reasons:?}");
    assert!(reasons[0][1].as_deref().is_some_and(|r| r.contains("opposite signs")), "{reasons:?}");
    let crosses = h
        .state()
        .scene()
        .unwrap()
        .prims
        .iter()
        .filter(|p| matches!(p, Prim::Lines { colour, lines, .. } if *colour == JOINT_BROKEN && lines.len() == 2))
        .count();
    assert_eq!(crosses, 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_curvature_plot_shows_kappa_against_arclength_links_to_the_curve_and_follows_a_drag() {
    use ratbez_editor::curve::PointId;
    use ratbez_editor::render::palette::OSCULATING;
    use ratbez_editor::render::Prim;
    let mut app = EditorApp::new(None, Recent::default());
    app.curves.display.plot = true;
    app.curves.active_curve = 1;
    let mut h = harness(app);
    h.run_steps(3);
    let check = |h: &Harness<'_, EditorApp>| {
        let doc = h.state().session.doc.document();
        let curve = doc.composite(1).unwrap();
        let p = &h.state().curves.plot;
        assert_eq!(p.key.map(|k| k.0), Some(h.state().session.doc.revision()), "made from this revision");
        assert!(p.signed, "a planar curve in its plane: signed curvature");
        assert_eq!(p.joints.len(), curve.segments().len() - 1);
        let mut last = 0.0;
        for &(si, t, arc, k) in &p.samples {
            let seg = &curve.segments()[si];
            let d = seg.eval_d3(t);
            let signed = seg.curvature(t) * d[1].cross(d[2]).z.signum();
            assert_near!(k, signed, 1e-12 * (1.0 + k.abs()));
            assert!(arc >= last, "arclength grows");
            last = arc;
        }
    };
    check(&h);
    // Hovering the plot marks the curve: the osculating circle is drawn there.
    let plot_y = 800.0 - 60.0;
    h.hover_at(egui::pos2(300.0, plot_y));
    h.run_steps(2);
    assert!(h.state().curves.marks.plot_hover.is_some_and(|m| m.0 == 1));
    let circles = h
        .state()
        .scene()
        .unwrap()
        .prims
        .iter()
        .filter(|p| matches!(p, Prim::Polyline { colour, .. } if *colour == OSCULATING))
        .count();
    assert_eq!(circles, 1);
    // A drag changes the curve: the plot is made again from the new revision.
    let id = PointId { curve: 1, segment: 2, index: 1 };
    let p = h.state().session.doc.point(id).unwrap();
    h.state_mut().push(CurveAction::BeginDrag);
    h.state_mut().push(CurveAction::DragPoints(vec![(id, [p[0], p[1] + 0.3, p[2]])]));
    h.state_mut().push(CurveAction::EndDrag);
    h.run_steps(2);
    check(&h);
}

#[test]
fn density_colours_band_the_curve_by_its_curvature_with_the_legend_range() {
    use ratbez_editor::render::Prim;
    let mut app = EditorApp::new(None, Recent::default());
    app.curves.display.density_colours = true;
    let mut h = harness(app);
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    // The range's top is the 98th percentile of κ at the drawn samples (the comb shows κ).
    let samples = h.state().curves.display.samples;
    let mut kappa: Vec<f64> = (0..doc.curves.len())
        .flat_map(|c| doc.composite(c).unwrap().segments().to_vec())
        .flat_map(|s| (0..=samples).map(move |k| s.curvature(k as f64 / samples as f64)).collect::<Vec<_>>())
        .collect();
    kappa.sort_by(|a, b| a.total_cmp(b));
    let top = kappa[(kappa.len() as f64 * 0.98) as usize];
    let range = h.state().curves.cache.colour_range.expect("a legend range");
    assert_near!(range[1], top, 1e-9 * top);
    // The curve is drawn in bands of the sequential palette, not as plain polylines.
    let scene = h.state().scene().unwrap();
    let bands: std::collections::BTreeSet<[u8; 4]> = scene
        .prims
        .iter()
        .filter_map(|p| match p {
            Prim::Lines { width, colour, .. } if *width == 3.0 => Some(*colour),
            _ => None,
        })
        .collect();
    assert!(bands.len() >= 4, "{bands:?}");
    let plain = scene.prims.iter().filter(|p| matches!(p, Prim::Polyline { width, .. } if *width == 2.0)).count();
    assert_eq!(plain, 0);
}

/// The panel's layer field puts the active curve on a CAD layer, one undo step.
#[test]
fn the_layer_field_puts_a_curve_on_a_layer() {
    use egui_kittest::kittest::Queryable;
    let asset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/fig14-degree4.json");
    let mut h = harness(EditorApp::new(Some(asset), Recent::default()));
    h.run_steps(2);
    let before = h.state().session.doc.document().clone();
    assert_eq!(before.curves[0].layer, None);
    h.get_by_label("layer").click();
    h.run_steps(1);
    h.get_by_label("layer").type_text("outline");
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    assert_eq!(h.state().session.doc.document().curves[0].layer.as_deref(), Some("outline"));
    h.state_mut().push(ShellAction::Undo);
    h.run_steps(1);
    assert_eq!(h.state().session.doc.document(), &before, "one undo");
}
