//! The editor's speeds (issue: curve editor): one drag event on a 200-segment composite quintic (move,
//! re-fair of the touched segments warm-started within the frame budget, resampling of their comb), and the
//! CPU time of a whole frame with those 200 segments and the comb at 64 samples per segment (egui layout,
//! scene building, tessellation; no GPU).

use criterion::{criterion_group, criterion_main, Criterion};
use ratbez_core::document::{Continuity, CriterionName, CurveDoc, Document, FairingSpec, SegmentDoc};
use ratbez_editor::app::headless::Headless;
use ratbez_editor::app::workloads::{faired_chain, DragEvent};
use ratbez_editor::curve::refair::{refair_all, refair_with, touched_segments, FRAME_BUDGET};
use ratbez_editor::curve::scene::{Display, SampleCache};
use ratbez_editor::curve::view::View;
use ratbez_editor::curve::CurveAction;
use ratbez_editor::curve::{Command, PointId};
use ratbez_editor::session::Recent;
use ratbez_editor::session::{EditorDocument, Session};
use ratbez_editor::EditorApp;

/// The editor binary's allocator, so the benches measure what a user runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// A slowly opening spiral of `n` quintics (G1 joints, handle lengths varying so that the curvature jumps,
/// curvature of one sign: every joint reachable for G2) with the stiffness criterion and G2.
fn quintic_spiral(n: usize) -> Document {
    let at = |a: f64| {
        let r = 10.0 + 0.02 * a.to_degrees();
        [r * a.cos(), r * a.sin()]
    };
    let tangent = |a: f64| {
        let (p, q) = (at(a + 1e-6), at(a - 1e-6));
        let d = [p[0] - q[0], p[1] - q[1]];
        let l = d[0].hypot(d[1]);
        [d[0] / l, d[1] / l]
    };
    let segments = (0..n)
        .map(|k| {
            let (a0, a1) = (0.3 * k as f64, 0.3 * (k + 1) as f64);
            let (p0, p5) = (at(a0), at(a1));
            let chord = (p5[0] - p0[0]).hypot(p5[1] - p0[1]);
            let (h0, h1) = (0.3 + 0.01 * ((k * 7) % 5) as f64, 0.3 + 0.01 * ((k * 3 + 1) % 5) as f64);
            let (t0, t1) = (tangent(a0), tangent(a1));
            let mid = |f: f64| at(a0 + f * (a1 - a0)).map(|v| v * 1.002).to_vec();
            let points = vec![
                p0.to_vec(),
                vec![p0[0] + t0[0] * h0 * chord, p0[1] + t0[1] * h0 * chord],
                mid(0.4),
                mid(0.6),
                vec![p5[0] - t1[0] * h1 * chord, p5[1] - t1[1] * h1 * chord],
                p5.to_vec(),
            ];
            SegmentDoc { points, weights: vec![1.0; 6], interval: None }
        })
        .collect();
    let fairing = Some(FairingSpec { continuity: Some(Continuity::G2), ..FairingSpec::new(CriterionName::Stiffness) });
    let curve =
        CurveDoc { name: format!("{n} quintics, G2"), closed: false, segments, bspline: None, fairing, layer: None };
    let doc = Document { ratbez: 1, curves: vec![curve], surfaces: vec![] };
    doc.validate().expect("the benchmark spiral is a valid document");
    doc
}

/// The drag event as the page times it too (`ratbez_editor::app::workloads::DragEvent`).
fn drag_event(c: &mut Criterion) {
    for (name, index) in [("inner point (1 segment)", 2), ("junction (2 segments)", 5)] {
        let mut w = DragEvent::new(index);
        c.bench_function(&format!("drag event, 200 quintics, {name}: move + re-fair + resample comb"), |b| {
            b.iter(|| {
                let (r, n) = w.event();
                (r.len(), n)
            })
        });
    }
}

/// The drag event with G2 on: point 2 of segment 100 of the spiral dragged out and back in steps of 0.1
/// (a pixel at 1600 px for the spiral's 160 units), re-solving the window around it within the frame
/// budget, resampling the comb. Along the tangent the joint curvature barely changes; across it (radially)
/// it changes by a factor of up to 4 per step on this spiral (its inner points lie near the handles'
/// lines), which takes more Newton steps than one frame has: the share of such events whose window
/// converged within the budget is printed before the measurement.
fn g2_drag_event(c: &mut Criterion) {
    let mut ed = EditorDocument::new(quintic_spiral(200));
    refair_all(&mut ed, 0).expect("fairs");
    let doc = ed.document().clone();
    let view = View::fit((0, 1), [-80.0, -80.0], [80.0, 80.0], [0.0, 0.0], 1600.0, 900.0, 20.0);
    let display = Display { samples: 64, ..Display::default() };
    let id = PointId { curve: 0, segment: 100, index: 2 };
    for direction in ["tangential", "radial"] {
        let mut s = Session::of(doc.clone());
        let mut cache = SampleCache::default();
        cache.refresh(&s, &view, &display);
        let base = s.doc.point(id).unwrap();
        let next = s.doc.point(PointId { index: 1, ..id }).unwrap();
        let dir = match direction {
            "tangential" => [base[0] - next[0], base[1] - next[1]],
            _ => [base[0], base[1]],
        };
        let l = dir[0].hypot(dir[1]);
        let dir = [dir[0] / l, dir[1] / l];
        let mut event = |s: &mut Session, k: u64| {
            let d = 0.1 * [0.0, 1.0, 2.0, 3.0, 4.0, 3.0, 2.0, 1.0][(k % 8) as usize];
            let to = [base[0] + d * dir[0], base[1] + d * dir[1], 0.0];
            s.doc.apply(&Command::MovePoints { moves: vec![(id, to)] }).unwrap();
            let touched = touched_segments(&s.doc, &[id]);
            // As the editor does it: the curve's segments from the session's validated geometry.
            let (doc, geometry) = s.refreshed();
            let r = refair_with(doc, Some(geometry), 0, &touched, FRAME_BUDGET).unwrap();
            s.refresh();
            let n = cache.refresh(s, &view, &display);
            (r, n)
        };
        s.doc.begin_group();
        let converged = (0..32).filter(|&k| event(&mut s, k).0.iter().all(|r| r.ok())).count();
        eprintln!("G2 drag, {direction}: {converged} of 32 events converged within the frame budget");
        let mut k = 0u64;
        c.bench_function(
            &format!("drag event, 200 quintics with G2, {direction}: move + window re-fair + comb"),
            |b| {
                b.iter(|| {
                    k += 1;
                    let (r, n) = event(&mut s, k);
                    (r.len(), n)
                })
            },
        );
        s.doc.end_group();
    }
}

/// A frame of the G2 spiral with the curvature plot under the canvas.
fn frame_with_plot(c: &mut Criterion) {
    let mut app = EditorApp::new(None, Recent::default());
    let mut ed = EditorDocument::new(quintic_spiral(200));
    refair_all(&mut ed, 0).expect("fairs");
    app.session.doc = ed;
    app.curves.display.samples = 64;
    app.curves.display.plot = true;
    let frames = Headless::new(1600.0, 900.0);
    for _ in 0..3 {
        frames.frame(&mut app);
    }
    c.bench_function("frame, 200 quintics with G2, comb 64 samples, curvature plot", |b| {
        b.iter(|| frames.frame(&mut app))
    });
    // During a drag every frame draws a changed scene and a changed plot: point 2 of segment 100 moved
    // along its tangent by up to 0.04 (a third of a pixel at this zoom) and the G2 window re-faired.
    let id = PointId { curve: 0, segment: 100, index: 2 };
    let base = app.session.doc.point(id).unwrap();
    let next = app.session.doc.point(PointId { index: 1, ..id }).unwrap();
    let mut k = 0u64;
    app.push(CurveAction::BeginDrag);
    c.bench_function("frame during a G2 drag, 200 quintics, comb 64 samples, curvature plot", |b| {
        b.iter(|| {
            k += 1;
            let f = 0.01 * (k % 8) as f64;
            let to = [base[0] + f * (base[0] - next[0]), base[1] + f * (base[1] - next[1]), 0.0];
            app.push(CurveAction::DragPoints(vec![(id, to)]));
            frames.frame(&mut app)
        })
    });
}

fn frame(c: &mut Criterion) {
    let mut app = EditorApp::new(None, Recent::default());
    app.session.doc = faired_chain(200);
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
            ratbez_editor::curve::scene::build(
                &app.session,
                &view,
                &app.curves.display,
                (&app.curves.marks, &app.curves.outcomes),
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
                ratbez_editor::render::paint::paint(&painter, &scene, &mut buffer);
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

/// A 10,000-segment curve: a whole frame with the curve fitted to the window (every segment under a
/// pixel: culling and level of detail decide what is built), and a drag event on it.
fn large(c: &mut Criterion) {
    let mut app = EditorApp::new(None, Recent::default());
    app.session.doc = faired_chain(10_000);
    app.curves.display.samples = 64;
    let frames = Headless::new(1600.0, 900.0);
    for _ in 0..3 {
        frames.frame(&mut app);
    }
    c.bench_function("frame, 10,000 quintics fitted, comb 64 samples: egui pass + scene + tessellation", |b| {
        b.iter(|| frames.frame(&mut app))
    });
    let mut w = DragEvent::on(10_000, 2);
    c.bench_function("drag event, 10,000 quintics, inner point: move + re-fair + resample comb", |b| {
        b.iter(|| {
            let (r, n) = w.event();
            (r.len(), n)
        })
    });
}

/// The pen on a 200-segment curve: the click that completes a quintic (the segment added, faired within the
/// frame budget, the geometry revalidated where it changed), and a click that only places a point.
fn pen_event(c: &mut Criterion) {
    use ratbez_editor::curve::pen::{Drawing, PenAction};
    use ratbez_editor::curve::{CurveWorkspace, Tool};
    let doc = faired_chain(200).document().clone();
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
    use ratbez_editor::workspace::Workspace;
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
    targets = drag_event, g2_drag_event, frame, frame_with_plot, pen_event, large
}
criterion_main!(benches);
