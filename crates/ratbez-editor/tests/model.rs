//! The editor's logic without a window: edits, validation, undo, live re-fairing, the view transform.

use ratbez_core::document::Document;
use ratbez_core::ElementPath;
use ratbez_editor::curve::refair::{refair, touched_segments, FRAME_BUDGET};
use ratbez_editor::curve::view::View;
use ratbez_editor::curve::{Command, PointId};
use ratbez_editor::session::EditorDocument;
use ratbez_editor::session::Session;
use ratbez_opt::{fair_segment_with, SolveOptions};

fn asset(name: &str) -> Document {
    ratbez_core::document::read_document(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name),
    )
    .unwrap()
}

#[test]
fn a_drag_refairs_the_touched_segments_only_and_undoes_as_one_step() {
    let mut ed = EditorDocument::new(asset("fig15-closed-5-4-4-5.json"));
    let original = ed.document().clone();
    // Fair everything once, as the editor does on open.
    for s in 0..4 {
        refair(&mut ed, 0, &[s], 100).unwrap();
    }
    let faired = ed.document().clone();
    // Drag the interior point b2 of segment 1 in three moves.
    let id = PointId { curve: 0, segment: 1, index: 2 };
    ed.begin_group();
    let mut last = Vec::new();
    for k in 1..=3 {
        let p = ed.point(id).unwrap();
        ed.apply(&Command::MovePoint { id, to: [p[0] + 0.02 * k as f64, p[1] - 0.01, p[2]] }).unwrap();
        let touched = touched_segments(&ed, &[id]);
        assert_eq!(touched, vec![1]);
        last = refair(&mut ed, 0, &touched, FRAME_BUDGET).unwrap();
    }
    ed.end_group();
    assert!(last.iter().all(|r| r.report.converged() && r.report.local_minimum()), "{last:?}");
    let doc = ed.document();
    // Untouched segments keep their weights; the touched one has what the library computes for the polygon.
    for s in [0, 2, 3] {
        assert_eq!(doc.curves[0].segments[s].weights, faired.curves[0].segments[s].weights);
    }
    // The library's fairing of the moved polygon, from the weights the segment had before the drag.
    let moved_points = doc.composite(0).unwrap().segments()[1].points().to_vec();
    let before_drag = faired.composite(0).unwrap().segments()[1].weights().to_vec();
    let seg = ratbez_core::curve::RationalBezier::with_interval(moved_points, before_drag, [1.0, 2.0]).unwrap();
    let lib = fair_segment_with(
        &seg,
        doc.curves[0].fairing.as_ref().unwrap(),
        &SolveOptions::default(),
        &ElementPath::element("s"),
    )
    .unwrap();
    assert!(lib.converged() && lib.local_minimum());
    for (a, b) in lib.weights.iter().zip(&doc.curves[0].segments[1].weights) {
        assert!((a - b).abs() < 1e-8, "{:?} vs {:?}", lib.weights, doc.curves[0].segments[1].weights);
    }
    // One undo restores the document as it was before the drag.
    assert!(ed.undo());
    assert_eq!(ed.document(), &faired);
    assert!(ed.redo());
    assert!(ed.undo());
    let _ = original;
}

#[test]
fn junction_points_move_in_both_segments_and_bad_edits_change_nothing() {
    let mut ed = EditorDocument::new(asset("fig12-cubic-four-segments.json"));
    let end = PointId { curve: 0, segment: 0, index: 3 };
    assert_eq!(ed.coincident(end).len(), 2);
    ed.apply(&Command::MovePoint { id: end, to: [3.0, 1.5, 0.0] }).unwrap();
    assert_eq!(ed.document().curves[0].segments[1].points[0], vec![3.0, 1.5]);
    assert_eq!(ed.document().curves[0].segments[0].points[3], vec![3.0, 1.5]);
    let before = ed.document().clone();
    assert!(ed.apply(&Command::MovePoint { id: end, to: [f64::NAN, 0.0, 0.0] }).is_err());
    assert!(ed
        .apply(&Command::SetWeight { id: PointId { curve: 0, segment: 0, index: 1 }, value: -1.0 })
        .unwrap_err()
        .contains("weights[1]: weight is -1"));
    assert_eq!(ed.document(), &before);
    // The seam of a closed curve.
    let ed = EditorDocument::new(asset("fig15-closed-5-4-4-5.json"));
    assert_eq!(ed.coincident(PointId { curve: 0, segment: 0, index: 0 }).len(), 2);
}

#[test]
fn fairing_off_means_weights_are_edited_directly() {
    let mut ed = EditorDocument::new(asset("fig14-degree4.json"));
    ed.apply(&Command::SetFairing { curve: 0, spec: None }).unwrap();
    assert!(refair(&mut ed, 0, &[0], 8).unwrap().is_empty());
    let id = PointId { curve: 0, segment: 0, index: 2 };
    let x0 = ed.document().composite(0).unwrap().eval(0.5).unwrap();
    ed.apply(&Command::SetWeight { id, value: 3.0 }).unwrap();
    let x1 = ed.document().composite(0).unwrap().eval(0.5).unwrap();
    assert!((x1 - x0).length() > 1e-3);
    assert!(ed.dirty);
}

#[test]
fn view_transform_round_trips_and_zooms_about_the_cursor() {
    let mut v = View::fit((1, 2), [0.0, 0.0], [4.0, 1.2], [10.0, 20.0], 800.0, 600.0, 20.0);
    let p = [0.0, 1.0, 1.2];
    let s = v.to_screen(p);
    let q = v.to_model(s, [0.0, 0.0, 0.0]);
    assert!((q[1] - 1.0).abs() < 1e-12 && (q[2] - 1.2).abs() < 1e-12);
    // The box fits: its corners are inside the rectangle.
    for c in [[0.0, 0.0, 0.0], [0.0, 4.0, 1.2]] {
        let s = v.to_screen(c);
        assert!(s[0] >= 10.0 && s[0] <= 810.0 && s[1] >= 20.0 && s[1] <= 620.0, "{s:?}");
    }
    let at = [300.0, 200.0];
    let under = v.to_model(at, [0.0; 3]);
    v.zoom_about(at, 1.7);
    let after = v.to_model(at, [0.0; 3]);
    assert!((under[1] - after[1]).abs() < 1e-12 && (under[2] - after[2]).abs() < 1e-12);
    let before = v.to_screen(p);
    v.pan([5.0, -3.0]);
    let moved = v.to_screen(p);
    assert!((moved[0] - before[0] - 5.0).abs() < 1e-9 && (moved[1] - before[1] + 3.0).abs() < 1e-9);
}

#[test]
fn comb_teeth_have_the_density_as_length() {
    use ratbez_editor::curve::overlay::{teeth, OffsetMode};
    let doc = asset("fig14-degree4.json");
    let seg = doc.composite(0).unwrap().segments()[0].clone();
    let plane = ratbez_core::DVec3::X; // the curve lies in x = 0
                                       // At u = 0 (unit weights): X' = 4(b1 − b0) = (0,4,4.8), X'' = (0,0,−19.2) (the thesis polynomial), and
                                       // X''' from the recurrence: 4·3·2 Δ³b0 = 24·((0,3,1) − 3(0,2,0.8) + 3(0,1,1.2) − 0) = (0, 0, 52.8).
    let (d1, d2, d3) = (
        ratbez_core::DVec3::new(0.0, 4.0, 4.8),
        ratbez_core::DVec3::new(0.0, 0.0, -19.2),
        ratbez_core::DVec3::new(0.0, 0.0, 52.8),
    );
    let kappa = d1.cross(d2).length() / d1.length().powi(3);
    let bending = d1.cross(d2).length_squared() / d1.length().powi(5);
    let stiff = 0.8 * d2.length_squared() + 0.2 * d3.length_squared();
    for (mode, f) in [
        (OffsetMode::Curvature, kappa),
        (OffsetMode::BendingEnergy, bending),
        (OffsetMode::Stiffness { alpha: 0.8, beta: 0.2 }, stiff),
    ] {
        for scale in [0.5, 2.0] {
            let t = teeth(&seg, plane, mode, scale, 64);
            let (base, tip) = t[0];
            assert!(
                (tip.distance(base) - scale * f).abs() <= 1e-9 * scale * f,
                "{mode:?}: {} vs {}",
                tip.distance(base),
                scale * f
            );
            // Towards the centre of curvature: the curve bends to −z at the start.
            assert!((tip - base).dot(d2) > 0.0);
        }
    }
}

fn eval(doc: &Document, c: usize, u: f64) -> ratbez_core::DVec3 {
    doc.composite(c).unwrap().eval(u).unwrap()
}

#[test]
fn degree_elevation_keeps_the_curve_and_point_insertion_and_deletion_change_the_degree() {
    let mut ed = EditorDocument::new(asset("fig12-cubic-four-segments.json"));
    ed.apply(&Command::SetFairing { curve: 0, spec: None }).unwrap();
    ed.apply(&Command::SetWeight { id: PointId { curve: 0, segment: 1, index: 1 }, value: 2.5 }).unwrap();
    let before = ed.document().clone();
    ed.apply(&Command::ElevateDegree { curve: 0, segment: 1 }).unwrap();
    assert_eq!(ed.document().curves[0].segments[1].points.len(), 5);
    for k in 0..=40 {
        let u = 1.0 + k as f64 / 40.0;
        assert!(eval(ed.document(), 0, u).distance(eval(&before, 0, u)) < 1e-12);
    }
    // Inserting a point raises the degree and puts the point halfway; deleting it gives the cubic back.
    ed.apply(&Command::InsertPoint { curve: 0, segment: 0, index: 2 }).unwrap();
    let s = &ed.document().curves[0].segments[0];
    assert_eq!(s.points.len(), 5);
    assert_eq!(s.points[2], vec![1.5, 1.25]);
    ed.apply(&Command::DeletePoint { id: PointId { curve: 0, segment: 0, index: 2 } }).unwrap();
    assert_eq!(ed.document().curves[0].segments[0], before.curves[0].segments[0]);
    // End points join segments and degree 1 is the floor: clear errors, nothing changes.
    let now = ed.document().clone();
    let e = ed.apply(&Command::DeletePoint { id: PointId { curve: 0, segment: 0, index: 3 } }).unwrap_err();
    assert!(e.contains("end point"), "{e}");
    assert_eq!(ed.document(), &now);
}

#[test]
fn appended_segments_continue_with_g1_and_closing_adds_a_closing_segment() {
    let mut ed = EditorDocument::new(asset("fig12-cubic-four-segments.json"));
    ed.apply(&Command::AppendSegment { curve: 0 }).unwrap();
    let c = ed.document().composite(0).unwrap();
    assert_eq!(c.segments().len(), 5);
    let joints = c.joints(&ratbez_core::curve::JointTolerances::default());
    assert!(joints[3].g1, "{:?}", joints[3]);
    // Close: the ends are apart, so a straight segment joins them; the seam is exact.
    ed.apply(&Command::SetClosed { curve: 0, closed: true }).unwrap();
    let d = ed.document();
    assert!(d.curves[0].closed);
    assert_eq!(d.curves[0].segments.len(), 6);
    assert_eq!(d.curves[0].segments[5].points.last(), d.curves[0].segments[0].points.first());
    // Appending to a closed curve is refused with a reason.
    assert!(ed.apply(&Command::AppendSegment { curve: 0 }).unwrap_err().contains("closed"));
    // Deleting a segment of a closed curve opens it there: the others keep their shape, in order.
    let before = ed.document().clone();
    ed.apply(&Command::DeleteSegment { curve: 0, segment: 5 }).unwrap();
    let d = ed.document();
    assert!(!d.curves[0].closed);
    assert_eq!(d.curves[0].segments[..], before.curves[0].segments[..5]);
    // Deleting an inner segment of an open curve joins its neighbours.
    ed.apply(&Command::DeleteSegment { curve: 0, segment: 1 }).unwrap();
    let d = ed.document();
    assert_eq!(d.curves[0].segments.len(), 4);
    assert_eq!(d.curves[0].segments[1].points[0], d.curves[0].segments[0].points[3]);
    // The last segment cannot go.
    let mut one = EditorDocument::new(asset("fig14-degree4.json"));
    assert!(one.apply(&Command::DeleteSegment { curve: 0, segment: 0 }).unwrap_err().contains("at least one"));
}

#[test]
fn an_edit_the_criterion_does_not_apply_to_leaves_that_segment_alone() {
    // "bending" has its closed form for cubics: a segment of a bending curve elevated to degree 4 is left as
    // it is with its reason, and the other segments are faired as before.
    let mut ed = EditorDocument::new(asset("fig12-cubic-four-segments.json"));
    ed.apply(&Command::ElevateDegree { curve: 0, segment: 0 }).unwrap();
    assert_eq!(ed.document().curves[0].segments[0].points.len(), 5);
    let weights = ed.document().curves[0].segments[0].weights.clone();
    let r = ratbez_editor::curve::refair::refair_all(&mut ed, 0).unwrap();
    assert_eq!(r[0].report.outcome, ratbez_opt::Outcome::NothingToFair);
    assert!(r[0].report.termination.contains("degree 4"), "{:?}", r[0].report);
    assert_eq!(ed.document().curves[0].segments[0].weights, weights);
    assert!(r[1..].iter().all(|s| s.report.outcome == ratbez_opt::Outcome::ClosedForm), "{r:?}");
}

/// Issue 14: an outline of lines and cubics (as every glyph and CAD profile is) fairs its cubics, leaves its
/// lines, and the read-out names a failing segment once.
#[test]
fn outlines_with_lines_refair_and_read_out() {
    let doc = Document::from_json(
        r#"{ "ratbez": 1, "curves": [ { "name": "o", "closed": true, "segments": [
            { "points": [[0,0],[4,0]], "weights": [1,1] },
            { "points": [[4,0],[5.5,0.2],[6,1.5],[5,3]], "weights": [1,1,1,1] },
            { "points": [[5,3],[1,3]], "weights": [1,1] },
            { "points": [[1,3],[-0.8,2.5],[-1.2,0.8],[0,0]], "weights": [1,1,1,1] } ],
            "fairing": { "criterion": "stiffness" } } ] }"#,
    )
    .unwrap();
    let mut ed = EditorDocument::new(doc.clone());
    let done = ratbez_editor::curve::refair::refair_all(&mut ed, 0).unwrap();
    assert_eq!(done.len(), 4);
    assert!(done.iter().all(|r| r.ok()), "{done:?}");
    for (s, r) in done.iter().enumerate() {
        assert_eq!(r.report.nothing_to_fair(), s % 2 == 0, "segment {s}");
        let seg = doc.curves[0].segments[s].to_segment(s, &ElementPath::default()).unwrap();
        let spec = doc.curves[0].fairing.clone().unwrap();
        let lib = fair_segment_with(&seg, &spec, &SolveOptions::default(), &ElementPath::default()).unwrap();
        assert_eq!(ed.document().curves[0].segments[s].weights, lib.weights, "segment {s}");
    }
    let r = ratbez_editor::curve::readout::curve_readout(&Session::of(ed.document().clone()), 0).unwrap().unwrap();
    assert_eq!(r.current.len(), 4);
    assert_eq!((r.current[0], r.current[2]), (0.0, 0.0), "lines have no second derivative");
    assert!(r.current[1] < r.unit[1] && r.current[3] < r.unit[3]);
    // A segment whose criterion overflows is named once, not as segments[0].segments[0].
    let bad = Document::from_json(
        r#"{ "ratbez": 1, "curves": [ { "name": "x", "segments": [
            { "points": [[0,0],[5e99,1e99],[1e99,0]], "weights": [1,1e150,1] } ],
            "fairing": { "criterion": "stiffness" } } ] }"#,
    )
    .unwrap();
    let e = ratbez_editor::curve::readout::curve_readout(&Session::of(bad), 0).unwrap_err();
    assert!(e.contains("curves[0] \"x\".segments[0]: the criterion"), "{e}");
    assert_eq!(e.matches("segments[").count(), 1, "{e}");
}

#[test]
fn the_geometry_is_validated_once_per_change_and_only_where_it_changed() {
    let mut s = Session::of(asset("fig12-cubic-four-segments.json"));
    let segments: usize = s.doc.document().curves.iter().map(|c| c.segments.len()).sum();
    assert_eq!(s.geometry().rebuilt, segments, "every segment at the start");
    // A frame without a change validates nothing.
    s.refresh();
    assert_eq!(s.geometry().rebuilt, segments, "unchanged revision: the last count stands");
    // An inner point moves: its segment alone is validated again.
    let id = PointId { curve: 0, segment: 2, index: 1 };
    let p = s.doc.point(id).unwrap();
    s.doc.apply(&Command::MovePoint { id, to: [p[0] + 0.1, p[1], p[2]] }).unwrap();
    s.refresh();
    assert_eq!(s.geometry().rebuilt, 1);
    let seg = s.geometry().segment(0, 2).unwrap();
    assert_eq!(seg.points()[1].x, p[0] + 0.1);
    // A junction moves: both of its segments.
    let id = PointId { curve: 0, segment: 1, index: 3 };
    let p = s.doc.point(id).unwrap();
    s.doc.apply(&Command::MovePoint { id, to: [p[0], p[1] + 0.1, p[2]] }).unwrap();
    s.refresh();
    assert_eq!(s.geometry().rebuilt, 2);
    // Undo brings the geometry back with the document.
    assert!(s.doc.undo());
    s.refresh();
    assert_eq!(s.geometry().segment(0, 1).unwrap().points()[3].y, p[1]);
}

#[test]
fn the_history_keeps_only_the_curve_an_edit_changed() {
    // Undo and redo across two curves restore exactly the documents between the steps.
    let doc = asset("editor-default.json");
    let mut ed = EditorDocument::new(doc.clone());
    let a = PointId { curve: 0, segment: 0, index: 1 };
    let b = PointId { curve: 1, segment: 0, index: 1 };
    let mut states = vec![doc];
    for (k, id) in [a, b, a].into_iter().enumerate() {
        let p = ed.point(id).unwrap();
        ed.apply(&Command::MovePoint { id, to: [p[0], p[1] + 0.1 * (k + 1) as f64, p[2]] }).unwrap();
        states.push(ed.document().clone());
    }
    for k in (0..3).rev() {
        assert!(ed.undo());
        assert_eq!(ed.document(), &states[k], "undo to state {k}");
    }
    assert!(!ed.undo());
    for (k, state) in states.iter().enumerate().skip(1) {
        assert!(ed.redo());
        assert_eq!(ed.document(), state, "redo to state {k}");
    }
}

#[test]
fn a_replaced_document_gets_its_own_geometry_even_unedited() {
    // Both documents are fresh (no edit yet): their revisions must still differ.
    let mut s = Session::of(asset("fig14-degree4.json"));
    let b = asset("fig12-cubic-four-segments.json");
    s.replace_with(b.clone(), None);
    let seg = s.geometry().segment(0, 3).expect("fig12 has four segments");
    assert_eq!(seg.points()[0].x, b.curves[0].segments[3].points[0][0]);
    assert!(s.geometry().segment(0, 0).unwrap().degree() == 3);
}

/// The curvature on both sides of every joint of curve 0, from the evaluated curve.
fn joint_curvatures(doc: &Document) -> Vec<[f64; 2]> {
    use ratbez_core::curve::ParamCurve;
    let c = doc.composite(0).unwrap();
    let s = c.segments();
    (0..s.len()).map(|k| [s[k].curvature(1.0), s[(k + 1) % s.len()].curvature(0.0)]).collect()
}

#[test]
fn a_fast_g2_drag_keeps_every_joint_g2_at_every_frame_and_finishes_at_the_release() {
    let mut doc = asset("g2-oval-four-cubics.json");
    let mut spec = doc.curves[0].fairing.clone().unwrap_or_else(ratbez_editor::curve::refair::default_spec);
    spec.continuity = Some(ratbez_core::document::Continuity::G2);
    doc.curves[0].fairing = Some(spec);
    let mut ed = EditorDocument::new(doc);
    ratbez_editor::curve::refair::refair_all(&mut ed, 0).unwrap();
    // Pull the handle b1 of segment 0 far out along its tangent (G1 stays) in big steps: some frames end on
    // the iteration budget.
    let id = PointId { curve: 0, segment: 0, index: 1 };
    ed.begin_group();
    let mut interim = 0;
    for k in 1..=6 {
        let p = ed.point(id).unwrap();
        ed.apply(&Command::MovePoint { id, to: [p[0], p[1] + 0.3, p[2]] }).unwrap();
        let touched = touched_segments(&ed, &[id]);
        let r = refair(&mut ed, 0, &touched, 2).unwrap();
        interim += r.iter().filter(|x| x.interim).count();
        if !r.iter().all(|x| x.ok() || x.interim) {
            // G2 not restored within the budget: the weights are kept, as for any unfinished solve.
            continue;
        }
        // Finished, or stopped on the budget with G2 restored: either way every joint is G2.
        for [a, b] in joint_curvatures(ed.document()) {
            assert!((a - b).abs() <= 1e-8 * a.abs().max(b.abs()), "frame {k}: {a} vs {b}");
        }
    }
    assert!(interim > 0, "a two-iteration budget leaves some frames unfinished");
    let touched = touched_segments(&ed, &[id]);
    let r = refair(&mut ed, 0, &touched, ratbez_editor::curve::refair::FULL_BUDGET).unwrap();
    ed.end_group();
    assert!(r.iter().all(|x| x.ok() && !x.interim), "the release reaches the minimum: {r:?}");
}

/// Every file of the real-file corpus (`tests/fixtures/`, `tests/fixtures/real/`), imported and faired in the
/// editor with the import's defaults: each segment and patch reaches the outcome the library — and so
/// `ratbez fair` — reaches, and keeps or takes the weights it reports.
#[test]
fn the_editor_fairs_every_real_file_as_the_library_does() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let mut files: Vec<std::path::PathBuf> = [root.clone(), root.join("real")]
        .iter()
        .flat_map(|d| std::fs::read_dir(d).unwrap().map(|e| e.unwrap().path()))
        .filter(|p| ratbez_exchange::Format::from_path(p).is_ok())
        .collect();
    files.sort();
    assert!(files.len() >= 9);
    let opts = SolveOptions::default();
    for file in files {
        let format = ratbez_exchange::Format::from_path(&file).unwrap();
        let (doc, _) = ratbez_exchange::import(&std::fs::read(&file).unwrap(), format).unwrap();
        let mut ed = EditorDocument::new(doc.clone());
        for c in 0..doc.curves.len() {
            let spec = doc.curves[c].fairing.clone().unwrap();
            let what = ElementPath::element("c");
            let want = ratbez_opt::fair_curve_with(&doc.composite(c).unwrap(), &spec, &opts, &what).unwrap();
            let got = ratbez_editor::curve::refair::refair_all(&mut ed, c).unwrap();
            for (s, (g, w)) in got.iter().zip(&want).enumerate() {
                let at = format!("{} curve {c} segment {s}", file.display());
                assert_eq!(g.report.outcome, w.outcome, "{at}");
                assert_eq!(ed.document().curves[c].segments[s].weights, w.weights, "{at}");
            }
        }
        for i in 0..doc.surfaces.len() {
            let surface = doc.surface(i).unwrap();
            let want = ratbez_opt::surface::fair_surface(
                &surface,
                doc.surfaces[i].fairing.as_ref(),
                &opts,
                &ElementPath::element("s"),
            )
            .unwrap();
            let got =
                ratbez_editor::surface::commands::refair_surface(&mut ed, i, ratbez_editor::curve::refair::FULL_BUDGET)
                    .unwrap();
            for (k, (g, w)) in got.reports.iter().zip(&want).enumerate() {
                assert_eq!(g.outcome, w.outcome, "{} surface {i} patch {k}", file.display());
            }
        }
    }
}
