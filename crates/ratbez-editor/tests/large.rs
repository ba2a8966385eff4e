//! Large documents: re-fairing a long curve is one undo step and linear in its length, and the scene of a
//! long curve holds what the screen can show (culling off-canvas segments, fewer samples for small ones),
//! without losing the comb's peaks or the points the user works on.

use ratbez_editor::app::workloads::{faired_chain, quintic_chain};
use ratbez_editor::curve::refair::refair_all;
use ratbez_editor::curve::scene::{build, Display, Marks, SampleCache};
use ratbez_editor::curve::view::View;
use ratbez_editor::curve::PointId;
use ratbez_editor::render::palette::{CURVE, POINT, TEETH};
use ratbez_editor::render::Prim;
use ratbez_editor::session::{EditorDocument, Session};

const CANVAS: [[f32; 2]; 2] = [[0.0, 0.0], [1600.0, 900.0]];

fn scene_of(session: &Session, view: &View, marks: &Marks) -> Vec<Prim> {
    let display = Display { samples: 64, ..Display::default() };
    let outcomes = ratbez_editor::curve::outcomes::Outcomes::default();
    build(session, view, &display, (marks, &outcomes), &mut SampleCache::default(), CANVAS).prims
}

/// The view of the chain's model x from `x0` to `x1` (the chain runs along x, 1.5 units a segment).
fn view_of(x0: f64, x1: f64) -> View {
    View::fit((0, 1), [x0, -1.0], [x1, 1.0], [0.0, 0.0], CANVAS[1][0] as f64, CANVAS[1][1] as f64, 0.0)
}

fn curve_points(prims: &[Prim]) -> Vec<[f32; 2]> {
    prims
        .iter()
        .filter_map(|p| match p {
            Prim::Polyline { points, width, colour } if *width == 2.0 && *colour == CURVE => Some(points.clone()),
            _ => None,
        })
        .flatten()
        .collect()
}

#[test]
fn refairing_a_long_curve_is_one_undo_step() {
    let mut doc = EditorDocument::new(quintic_chain(400));
    let before = doc.document().clone();
    let r = refair_all(&mut doc, 0).unwrap();
    assert!(r.iter().all(|r| r.ok()));
    assert_ne!(doc.document(), &before);
    doc.undo();
    assert_eq!(doc.document(), &before);
    assert!(!doc.can_undo());
}

#[test]
fn a_fitted_long_curve_is_a_few_primitives_that_cover_it() {
    let n = 2000;
    let session = Session::of(faired_chain(n).document().clone());
    let view = view_of(0.0, 1.5 * n as f64);
    let prims = scene_of(&session, &view, &Marks::default());
    // 2,000 segments of under a pixel each: their curve, comb and envelope merged, no control points.
    assert!(prims.len() < 40, "{} primitives", prims.len());
    assert!(!prims.iter().any(|p| matches!(p, Prim::Disc { colour, .. } if *colour == POINT)));
    // The merged curve still spans the whole chain on screen.
    let xs: Vec<f32> = curve_points(&prims).iter().map(|p| p[0]).collect();
    let (lo, hi) = xs.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
    let (a, b) = (view.to_screen([0.0, 0.0, 0.0])[0] as f32, view.to_screen([1.5 * n as f64, 0.0, 0.0])[0] as f32);
    assert!((lo - a).abs() < 1.0 && (hi - b).abs() < 1.0, "{lo}..{hi} vs {a}..{b}");
}

#[test]
fn off_canvas_segments_are_not_drawn_and_on_canvas_ones_are_in_full() {
    let n = 2000;
    let session = Session::of(faired_chain(n).document().clone());
    // Segments 1000 … 1009 across the screen: 160 pixels each.
    let view = view_of(1500.0, 1515.0);
    let prims = scene_of(&session, &view, &Marks::default());
    let pts = curve_points(&prims);
    assert!(!pts.is_empty());
    assert!(pts.iter().all(|p| p[0] > -200.0 && p[0] < 1800.0), "a point far off the canvas was drawn");
    // Every control point of a visible segment is drawn (6 a segment, shared ends counted twice), none of
    // the others.
    let discs: Vec<[f32; 2]> = prims
        .iter()
        .filter_map(|p| match p {
            Prim::Disc { centre, colour, .. } if *colour == POINT => Some(*centre),
            _ => None,
        })
        .collect();
    assert!(discs.len() >= 60 && discs.len() <= 6 * 14, "{} points", discs.len());
    assert!(discs.iter().all(|c| c[0] > -200.0 && c[0] < 1800.0));
}

#[test]
fn a_small_segment_keeps_its_comb_peak_and_the_selected_point() {
    let n = 2000;
    let session = Session::of(faired_chain(n).document().clone());
    let view = view_of(0.0, 1.5 * n as f64);
    let selected = PointId { curve: 0, segment: 700, index: 2 };
    let marks = Marks { selection: [selected].into_iter().collect(), ..Marks::default() };
    let prims = scene_of(&session, &view, &marks);
    let p = session.doc.point(selected).unwrap();
    let at = view.to_screen(p);
    let found = prims.iter().any(|q| {
        matches!(q, Prim::Disc { centre, .. } if (centre[0] as f64 - at[0]).abs() < 1e-3 && (centre[1] as f64 - at[1]).abs() < 1e-3)
    });
    assert!(found, "the selected point of a small segment is drawn");
    // The longest tooth of the merged comb reaches as far as the longest tooth of the segments drawn in
    // full: the peaks survive.
    let longest = |prims: &[Prim]| {
        prims
            .iter()
            .filter_map(|p| match p {
                Prim::Lines { lines, colour, .. } if *colour == TEETH => Some(lines.clone()),
                _ => None,
            })
            .flatten()
            .map(|[a, b]| ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt())
            .fold(0.0f32, f32::max)
    };
    let fitted = longest(&prims);
    // The same comb scale at a zoom where segments are drawn in full: the teeth are scale × view scale long,
    // so compare in model units.
    let zoomed = view_of(0.0, 15.0);
    let full = longest(&scene_of(&session, &zoomed, &Marks::default()));
    let (m_fitted, m_full) = (fitted as f64 / view.scale, full as f64 / zoomed.scale);
    assert!((m_fitted - m_full).abs() <= 0.02 * m_full, "{m_fitted} vs {m_full}");
}

#[test]
fn the_document_says_which_segments_changed_until_something_else_changes() {
    use ratbez_editor::curve::Command;
    let mut doc = EditorDocument::new(quintic_chain(20));
    let r0 = doc.revision();
    assert_eq!(doc.changes_since(r0), Some(vec![]));
    let id = PointId { curve: 0, segment: 7, index: 5 };
    let p = doc.point(id).unwrap();
    // The end point of segment 7 is the start of segment 8: both change.
    doc.apply(&Command::MovePoints { moves: vec![(id, [p[0], p[1] + 0.1, 0.0])] }).unwrap();
    doc.apply(&Command::SetWeights { curve: 0, segment: 3, weights: vec![1.0, 0.9, 0.8, 0.8, 0.9, 1.0] }).unwrap();
    assert_eq!(doc.changes_since(r0), Some(vec![(0, 3), (0, 7), (0, 8)]));
    let r1 = doc.revision();
    doc.apply(&Command::Rename { curve: 0, name: "renamed".into() }).unwrap();
    assert_eq!(doc.changes_since(r1), None);
    assert_eq!(doc.changes_since(r0), None);
    assert_eq!(doc.changes_since(doc.revision()), Some(vec![]));
    // Another document's revision is not this one's.
    assert_eq!(EditorDocument::new(quintic_chain(2)).changes_since(r0), None);
}

#[test]
fn geometry_and_samples_follow_a_drag_segment_by_segment_and_match_a_fresh_build() {
    use ratbez_editor::curve::Command;
    let view = view_of(0.0, 30.0);
    let display = Display { samples: 32, ..Display::default() };
    let mut s = Session::of(faired_chain(40).document().clone());
    let mut cache = SampleCache::default();
    cache.refresh(&s, &view, &display);
    let id = PointId { curve: 0, segment: 10, index: 2 };
    let p = s.doc.point(id).unwrap();
    for k in 1..=5 {
        s.doc.apply(&Command::MovePoints { moves: vec![(id, [p[0], p[1] + 0.03 * k as f64, 0.0])] }).unwrap();
        s.refresh();
        assert_eq!(s.geometry().rebuilt, 1, "the drag revalidates its segment only");
        assert_eq!(cache.refresh(&s, &view, &display), 1, "and resamples it only");
    }
    // A structural change (a segment deleted) and an undo: everything is checked again.
    s.doc.apply(&Command::DeleteSegment { curve: 0, segment: 39 }).unwrap();
    s.doc.undo();
    s.refresh();
    cache.refresh(&s, &view, &display);
    let fresh = Session::of(s.doc.document().clone());
    let mut fresh_cache = SampleCache::default();
    fresh_cache.refresh(&fresh, &view, &display);
    for si in 0..40 {
        let (a, b) = (s.geometry().segment(0, si).unwrap(), fresh.geometry().segment(0, si).unwrap());
        assert_eq!((a.points(), a.weights()), (b.points(), b.weights()), "segment {si}");
        assert_eq!(cache.points(&s, 0, si), fresh_cache.points(&fresh, 0, si), "samples of segment {si}");
    }
}
