//! The 3-D view's speeds (issue: surface editor): after a point drag on a 10×10 bicubic grid at 32×32
//! samples per patch, the re-tessellation of the changed patches and the colouring of every vertex; the
//! CPU side of a frame of that view drawn without a GPU (projection, shading, back-to-front sort, egui
//! tessellation); and a frame as the window draws it, on the software renderer (the surfaces through the
//! wgpu pipeline with its depth buffer, egui_kittest's wgpu renderer, Mesa's llvmpipe, read-back included).

use criterion::{criterion_group, criterion_main, Criterion};
use ratbez_core::document::{Document, PatchDoc, SurfaceDoc};
use ratbez_editor::app::headless::Headless;
use ratbez_editor::session::Recent;
use ratbez_editor::session::{EditorDocument, Session};
use ratbez_editor::surface::commands::{SurfaceCommand, SurfacePointId};
use ratbez_editor::surface::mesh::ColourMap;
use ratbez_editor::surface::view::{auto_range, colour, signed, MeshCache};
use ratbez_editor::EditorApp;

/// The editor binary's allocator, so the benches measure what a user runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// A 10×10 grid of bicubic patches on the height field z = 0.3 sin(x) cos(y), control points shared (the
/// grid runs in u along a row of patches).
fn grid_doc() -> Document {
    grid_of(10)
}

/// The same field as an n × n grid.
fn grid_of(n: usize) -> Document {
    let z = |i: usize, j: usize| 0.3 * (i as f64 * 0.35).sin() * (j as f64 * 0.35).cos();
    let mut patches = Vec::new();
    for r in 0..n {
        for c in 0..n {
            let points = (0..4)
                .map(|i| {
                    (0..4)
                        .map(|j| {
                            let (gi, gj) = (3 * c + i, 3 * r + j);
                            vec![gi as f64 / 3.0, gj as f64 / 3.0, z(gi, gj)]
                        })
                        .collect()
                })
                .collect();
            patches.push(PatchDoc::Tensor { points, weights: vec![vec![1.0; 4]; 4] });
        }
    }
    let s = SurfaceDoc {
        name: format!("{n}×{n} bicubic grid"),
        patches,
        bspline: None,
        grid: Some([n, n]),
        fairing: None,
        reversed: false,
        layer: None,
        trim: None,
    };
    let doc = Document { ratbez: 1, curves: vec![], surfaces: vec![s] };
    doc.validate().expect("the benchmark grid is valid");
    doc
}

/// The strain-density colour of every vertex of `meshes` over their automatic range (a checksum of the
/// red channels, so that nothing is optimised away).
fn colour_every_vertex(meshes: &[ratbez_editor::surface::mesh::PatchMesh]) -> usize {
    let map = ColourMap::StrainDensity;
    let range = auto_range(meshes, map);
    meshes
        .iter()
        .map(|m| (0..m.positions.len()).map(|v| colour(m.value(v, map), range, signed(map))[0] as usize).sum::<usize>())
        .sum()
}

fn retessellate(c: &mut Criterion) {
    let mut s = Session::of(grid_doc());
    let mut cache = MeshCache::default();
    cache.update(&s, 0, Some(32));
    for (name, id) in [
        ("inner point (1 patch)", SurfacePointId { surface: 0, patch: 55, index: 5 }),
        ("shared corner (4 patches)", SurfacePointId { surface: 0, patch: 55, index: 0 }),
    ] {
        let base =
            ratbez_editor::surface::commands::patch_points(&s.doc.document().surfaces[0].patches[id.patch])[id.index];
        let mut k = 0u64;
        s.doc.begin_group();
        c.bench_function(
            &format!("10x10 bicubic grid, 32x32 per patch, drag of an {name}: re-tessellate + colour"),
            |b| {
                b.iter(|| {
                    k += 1;
                    let to = base + ratbez_core::DVec3::Z * (0.01 * ((k % 8) as f64 - 3.5));
                    s.doc.apply_surface(&SurfaceCommand::MovePoint { id, to: to.to_array() }).unwrap();
                    s.refresh();
                    let colours = colour_every_vertex(cache.update(&s, 0, Some(32)).unwrap());
                    (cache.retessellated, colours)
                })
            },
        );
        s.doc.end_group();
    }
}

fn frame(c: &mut Criterion) {
    let mut app = EditorApp::new(None, Recent::default());
    app.session.doc = EditorDocument::new(grid_doc());
    app.mode = ratbez_editor::app::Mode::Surfaces;
    app.surfaces.view.samples = Some(32);
    let frames = Headless::new(1600.0, 900.0);
    for _ in 0..3 {
        frames.frame(&mut app);
    }
    c.bench_function("10x10 bicubic grid, 32x32 per patch: frame CPU (egui pass, shading, sort, tessellation)", |b| {
        b.iter(|| frames.frame(&mut app))
    });
    let mut app = EditorApp::new(None, Recent::default());
    app.session.doc = EditorDocument::new(grid_doc());
    app.mode = ratbez_editor::app::Mode::Surfaces;
    app.surfaces.view.samples = Some(32);
    // As the window runs it: an eframe app with the wgpu device, surfaces drawn into the depth-buffered target.
    let mut h = egui_kittest::Harness::builder().with_size([1600.0, 900.0]).wgpu().build_eframe(move |_cc| app);
    h.run_steps(2);
    c.bench_function(
        "10x10 bicubic grid, 32x32 per patch: frame on the software renderer (llvmpipe, wgpu depth-buffered surfaces)",
        |b| {
            b.iter(|| {
                h.step();
                h.render().map(|i| i.width()).unwrap_or(0)
            })
        },
    );
}

/// A drag event on a 20 × 20 bicubic grid with live fairing (no criterion: the grid's joint plate, which
/// finds every weight of a bicubic grid on a shared boundary or next to one, and leaves them): move an
/// inner point, re-fair, bring the geometry to the new revision, re-tessellate the changed patches at
/// 32 × 32 and colour every vertex.
fn drag_20x20(c: &mut Criterion) {
    use ratbez_editor::surface::commands::{coincident, refair_surface_patches};
    let mut s = Session::of(grid_of(20));
    refair_surface_patches(&mut s.doc, 0, ratbez_editor::session::FULL_BUDGET, None).unwrap();
    s.refresh();
    let mut cache = MeshCache::default();
    cache.update(&s, 0, Some(32));
    let id = SurfacePointId { surface: 0, patch: 210, index: 5 };
    let base =
        ratbez_editor::surface::commands::patch_points(&s.doc.document().surfaces[0].patches[id.patch])[id.index];
    let mut k = 0u64;
    s.doc.begin_group();
    let mut event = |s: &mut Session, cache: &mut MeshCache| {
        k += 1;
        let to = base + ratbez_core::DVec3::Z * (0.01 * ((k % 8) as f64 - 3.5));
        s.doc.apply_surface(&SurfaceCommand::MovePoint { id, to: to.to_array() }).unwrap();
        let mut touched: Vec<usize> = coincident(s.doc.document(), id).iter().map(|q| q.patch).collect();
        touched.sort_unstable();
        touched.dedup();
        let r = refair_surface_patches(&mut s.doc, 0, ratbez_editor::surface::SURFACE_FRAME_BUDGET, Some(&touched))
            .unwrap();
        s.refresh();
        cache.update(s, 0, Some(32)).unwrap();
        (r.reports.len(), cache.retessellated)
    };
    c.bench_function(
        "20x20 bicubic grid, drag of an inner point: move + re-fair + refresh + re-tessellate 32x32",
        |b| b.iter(|| event(&mut s, &mut cache)),
    );
    // The colour of every vertex of the 400 patches (440,000), which a frame recomputes when the range moves.
    c.bench_function("20x20 bicubic grid, drag of an inner point: the same + colour every vertex", |b| {
        b.iter(|| {
            event(&mut s, &mut cache);
            colour_every_vertex(cache.update(&s, 0, Some(32)).unwrap())
        })
    });
    s.doc.end_group();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(5));
    targets = retessellate, frame, drag_20x20
}
criterion_main!(benches);
