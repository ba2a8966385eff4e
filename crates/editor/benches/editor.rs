//! The editor's speeds (issue: curve editor): one drag event on a 200-segment composite quintic (move,
//! re-fair of the touched segments warm-started within the frame budget, resampling of their comb), and the
//! CPU time of a whole frame with those 200 segments and the comb at 64 samples per segment (egui layout,
//! scene building, tessellation; no GPU).

use criterion::{criterion_group, criterion_main, Criterion};
use editor::app::headless::Headless;
use editor::curve::refair::{refair, refair_all, touched_segments, FRAME_BUDGET};
use editor::curve::scene::{Display, SampleCache};
use editor::curve::view::View;
use editor::curve::CurveAction;
use editor::curve::{Command, PointId};
use editor::session::Recent;
use editor::session::{EditorDocument, Session};
use editor::EditorApp;
use ratbez_core::document::{CriterionName, CurveDoc, Document, FairingSpec, SegmentDoc};

/// A wavy G1 chain of `n` quintic segments in the plane, with the stiffness criterion.
fn quintic_chain(n: usize) -> Document {
    let mut segments = Vec::new();
    let mut start = [0.0, 0.0];
    let mut tangent = [1.0, 0.6];
    for i in 0..n {
        let up = if i % 2 == 0 { 1.0 } else { -1.0 };
        let p1 = [start[0] + 0.25 * tangent[0], start[1] + 0.25 * tangent[1]];
        let end = [start[0] + 1.5, 0.0];
        let out = [1.0, -0.6 * up];
        let p4 = [end[0] - 0.25 * out[0], end[1] - 0.25 * out[1]];
        let points = vec![
            start.to_vec(),
            p1.to_vec(),
            vec![start[0] + 0.55, 0.55 * up],
            vec![start[0] + 0.95, 0.45 * up],
            p4.to_vec(),
            end.to_vec(),
        ];
        segments.push(SegmentDoc { points, weights: vec![1.0; 6], interval: None });
        start = end;
        tangent = out;
    }
    let curve = CurveDoc {
        name: format!("{n} quintics"),
        closed: false,
        segments,
        fairing: Some(FairingSpec::new(CriterionName::Stiffness)),
    };
    let doc = Document { ratbez: 1, curves: vec![curve], surfaces: vec![] };
    doc.validate().expect("the benchmark chain is a valid document");
    doc
}

fn faired(n: usize) -> EditorDocument {
    let mut ed = EditorDocument::new(quintic_chain(n));
    refair_all(&mut ed, 0).expect("fairs");
    ed
}

fn drag_event(c: &mut Criterion) {
    let mut s = Session::of(faired(200).document().clone());
    let view = View::fit((0, 1), [0.0, -1.0], [300.0, 1.0], [0.0, 0.0], 1600.0, 900.0, 20.0);
    let display = Display { samples: 64, ..Display::default() };
    let mut cache = SampleCache::default();
    cache.refresh(&s, &view, &display);
    for (name, id) in [
        ("inner point (1 segment)", PointId { curve: 0, segment: 100, index: 2 }),
        ("junction (2 segments)", PointId { curve: 0, segment: 100, index: 5 }),
    ] {
        let base = s.doc.point(id).unwrap();
        let mut k = 0u64;
        s.doc.begin_group();
        c.bench_function(&format!("drag event, 200 quintics, {name}: move + re-fair + resample comb"), |b| {
            b.iter(|| {
                k += 1;
                let dy = 0.02 * ((k % 8) as f64 - 3.5);
                s.doc.apply(&Command::MovePoints { moves: vec![(id, [base[0], base[1] + dy, 0.0])] }).unwrap();
                let touched = touched_segments(&s.doc, &[id]);
                let r = refair(&mut s.doc, 0, &touched, FRAME_BUDGET).unwrap();
                s.refresh();
                let n = cache.refresh(&s, &view, &display);
                (r.len(), n)
            })
        });
        s.doc.end_group();
    }
}

fn frame(c: &mut Criterion) {
    let mut app = EditorApp::new(None, Recent::default());
    app.session.doc = faired(200);
    app.curves.display.samples = 64;
    let frames = Headless::new(1600.0, 900.0);
    // Warm up: fit the view, fill the caches.
    for _ in 0..3 {
        frames.frame(&mut app);
    }
    c.bench_function("frame, 200 quintics, comb 64 samples: egui pass + scene + tessellation", |b| {
        b.iter(|| frames.frame(&mut app))
    });
    // Its parts: the scene alone, and egui's tessellation of the painted scene alone.
    let view = app.curves.view.unwrap();
    let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1200.0, 860.0));
    c.bench_function("scene build, 200 quintics, comb 64 samples (cached samples)", |b| {
        b.iter(|| {
            editor::curve::scene::build(
                &app.session,
                &view,
                &app.curves.display,
                &app.curves.marks,
                &mut app.curves.cache,
                [[0.0, 0.0], [rect.width(), rect.height()]],
            )
            .prims
            .len()
        })
    });
    let scene = app.scene().cloned().unwrap();
    let mut buffer: [std::sync::Arc<egui::Mesh>; 2] = Default::default();
    c.bench_function("paint + tessellate the scene, 200 quintics, comb 64 samples", |b| {
        b.iter(|| {
            let ctx = frames.context();
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1600.0, 900.0))),
                ..Default::default()
            };
            let out = ctx.run_ui(input, |ui| {
                let painter = ui.painter().clone();
                editor::render::paint::paint(&painter, &scene, &mut buffer);
            });
            ctx.tessellate(out.shapes, out.pixels_per_point).len()
        })
    });
    // A frame during a drag: one point moved, its segment re-faired and resampled, everything drawn.
    let id = PointId { curve: 0, segment: 100, index: 2 };
    let base = app.session.doc.point(id).unwrap();
    let mut k = 0u64;
    app.push(CurveAction::BeginDrag);
    c.bench_function("frame during a drag, 200 quintics, comb 64 samples", |b| {
        b.iter(|| {
            k += 1;
            let dy = 0.02 * ((k % 8) as f64 - 3.5);
            app.push(CurveAction::DragPoints(vec![(id, [base[0], base[1] + dy, 0.0])]));
            frames.frame(&mut app)
        })
    });
}

/// The pen on a 200-segment curve: the click that completes a quintic (the segment added, faired within the
/// frame budget, the geometry revalidated where it changed), and a click that only places a point.
fn pen_event(c: &mut Criterion) {
    use editor::curve::pen::{Drawing, PenAction};
    use editor::curve::{CurveWorkspace, Tool};
    let doc = faired(200).document().clone();
    let end = {
        let last = doc.curves[0].segments.last().unwrap().points.last().unwrap();
        [last[0], last[1], 0.0]
    };
    let drawing = |ws: &mut CurveWorkspace| {
        ws.tool = Tool::Pen;
        ws.pen.degree = 5;
        ws.pen.drawing = Some(Drawing { curve: Some(0), points: vec![end] });
    };
    let at = |k: usize| [end[0] + 0.3 * k as f64, 0.4 * (k % 2) as f64, 0.0];
    let place = |ws: &mut CurveWorkspace, s: &mut Session, k: usize| {
        ws.apply(s, CurveAction::Pen(PenAction::Place { at: at(k), shift: false }));
        s.refresh();
    };
    use editor::workspace::Workspace;
    c.bench_function("pen, 200 quintics: the click that completes a quintic (add + fair + revalidate)", |b| {
        b.iter_batched(
            || {
                let mut s = Session::of(doc.clone());
                let mut ws = CurveWorkspace::new(&s);
                drawing(&mut ws);
                for k in 1..5 {
                    place(&mut ws, &mut s, k);
                }
                (s, ws)
            },
            |(mut s, mut ws)| {
                place(&mut ws, &mut s, 5);
                assert_eq!(s.doc.document().curves[0].segments.len(), 201);
                (s, ws)
            },
            criterion::BatchSize::LargeInput,
        )
    });
    c.bench_function("pen, 200 quintics: a click that places a point", |b| {
        b.iter_batched(
            || {
                let s = Session::of(doc.clone());
                let mut ws = CurveWorkspace::new(&s);
                drawing(&mut ws);
                (s, ws)
            },
            |(mut s, mut ws)| {
                place(&mut ws, &mut s, 1);
                (s, ws)
            },
            criterion::BatchSize::LargeInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(4));
    targets = drag_event, frame, pen_event
}
criterion_main!(benches);
