//! The surface editor: the tessellator against the library's evaluation, crack-free grids, the OBJ export
//! read back, and the 3-D view driven with the pointer (egui_kittest), with one rendered image per colour map.

use ratbez_core::ElementPath;
use std::path::{Path, PathBuf};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use ratbez_core::document::{read_document, surface_path, Document, Patch, SurfaceFairingSpec};
use ratbez_editor::app::Mode;
use ratbez_editor::render::Prim;
use ratbez_editor::session::{EditorDocument, Recent};
use ratbez_editor::session::{Level, Session, ShellAction};
use ratbez_editor::surface::commands::{patch_points, SurfacePointId};
use ratbez_editor::surface::mesh::{tensor_mesh, triangle_mesh, ColourMap};
use ratbez_editor::surface::view::MeshCache;
use ratbez_editor::EditorApp;
use ratbez_opt::surface::fair_surface;
use ratbez_opt::SolveOptions;

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name)
}

fn surface(doc: &Document, i: usize) -> ratbez_core::document::Surface {
    doc.surfaces[i].to_surface(&surface_path(i, &doc.surfaces[i])).unwrap()
}

#[test]
fn tessellated_vertices_lie_on_the_surface_with_the_library_normals() {
    for name in ["fig18-high-corner-curvature.json", "fig22-cubic-triangle.json"] {
        let doc = read_document(&asset(name)).unwrap();
        let s = surface(&doc, 0);
        let spec = doc.surfaces[0].fairing.clone().unwrap();
        match &s.patches[0] {
            Patch::Tensor(t) => {
                let m = tensor_mesh(t, 9, &spec);
                assert_eq!(m.positions.len(), 100);
                assert_eq!(m.triangles.len(), 2 * 81);
                for (k, [u, v]) in m.params.iter().enumerate() {
                    // De Casteljau evaluation, a different code path from the mesh's partials.
                    assert!(m.positions[k].distance(t.eval(*u, *v)) < 1e-12);
                    let g = t.geometry(*u, *v);
                    assert!(m.normals[k].distance(g.normal) < 1e-12);
                    assert!((m.value(k, ColourMap::Gaussian) - g.gaussian).abs() <= 1e-9 * (1.0 + g.gaussian.abs()));
                    // Zebra: the light bars along x seen from +z, the reflected view ray's angle about x.
                    let n = g.normal;
                    let r = ratbez_core::DVec3::new(2.0 * n.z * n.x, 2.0 * n.z * n.y, -1.0 + 2.0 * n.z * n.z);
                    let phi = r.y.atan2(-r.z) / std::f64::consts::PI;
                    assert!((m.value(k, ColourMap::Zebra) - phi).abs() < 1e-9);
                }
            }
            Patch::Triangle(t) => {
                let m = triangle_mesh(t, 7, &spec);
                assert_eq!(m.positions.len(), 8 * 9 / 2);
                assert_eq!(m.triangles.len(), 49);
                for (k, [u, v]) in m.params.iter().enumerate() {
                    let x = [*u, *v, (1.0 - u - v).max(0.0)];
                    assert!(m.positions[k].distance(t.eval(x)) < 1e-12);
                    assert!(m.normals[k].distance(t.geometry(x).normal) < 1e-12);
                }
            }
        }
    }
}

#[test]
fn a_grid_has_no_cracks_and_only_changed_patches_are_retessellated() {
    let mut doc = read_document(&asset("fig20-biquintic-2x2.json")).unwrap();
    let mut cache = MeshCache::default();
    let meshes = cache.update(&Session::of(doc.clone()), 0, Some(12)).unwrap().to_vec();
    assert_eq!(cache.retessellated, 4);
    let grid = surface(&doc, 0).grid.unwrap();
    for (a, b, along_u) in grid.neighbours() {
        let n = 12;
        for k in 0..=n {
            let (ia, ib) = if along_u { (n * (n + 1) + k, k) } else { (k * (n + 1) + n, k * (n + 1)) };
            // Identical vertices, and on both patches' boundary curves.
            assert_eq!(meshes[a].positions[ia], meshes[b].positions[ib]);
            let t = k as f64 / n as f64;
            let on_b = if along_u { grid.patches()[b].eval(0.0, t) } else { grid.patches()[b].eval(t, 0.0) };
            assert!(meshes[b].positions[ib].distance(on_b) < 1e-12);
        }
    }
    // Move an inner point of patch 3: only patch 3 is tessellated again.
    if let ratbez_core::document::PatchDoc::Tensor { points, .. } = &mut doc.surfaces[0].patches[3] {
        points[2][2][2] += 0.1;
    }
    cache.update(&Session::of(doc), 0, Some(12)).unwrap();
    assert_eq!(cache.retessellated, 1);
}

#[test]
fn the_obj_export_reads_back_with_the_same_vertices() {
    let dir = std::env::temp_dir().join(format!("ratbez-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("fig20.obj");
    let mut app = EditorApp::new(Some(asset("fig20-biquintic-2x2.json")), Recent::default());
    app.surfaces.view.samples = Some(10);
    app.act(ShellAction::Export(file.clone()).into(), &egui::Context::default());
    assert_eq!(app.session.status.level, Level::Info, "{:?}", app.session.status);
    let text = std::fs::read_to_string(&file).unwrap();
    let read: Vec<[f64; 6]> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect();
    let meshes: Vec<_> = app.surfaces.view.cache.all().cloned().collect();
    let expect: Vec<ratbez_core::DVec3> = meshes.iter().flat_map(|m| m.positions.iter().copied()).collect();
    assert_eq!(read.len(), expect.len());
    assert_eq!(read.len(), 4 * 11 * 11);
    for (r, e) in read.iter().zip(&expect) {
        assert_eq!([r[0], r[1], r[2]], e.to_array());
        assert!(r[3..].iter().all(|c| (0.0..=1.0).contains(c)));
    }
    let faces = text.lines().filter(|l| l.starts_with("f ")).count();
    assert_eq!(faces, 4 * 2 * 10 * 10);
    let _ = std::fs::remove_dir_all(&dir);
}

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    Harness::builder().with_size([1200.0, 800.0]).build_ui_state(|ui, app: &mut EditorApp| app.ui(ui), app)
}

#[test]
fn every_surface_asset_opens_in_the_3d_view() {
    for name in [
        "fig18-high-corner-curvature.json",
        "fig19-planar-bicubic-8-1-8.json",
        "fig20-biquintic-2x2.json",
        "fig21-planar-cubic-triangle-10-5.json",
        "fig22-cubic-triangle.json",
    ] {
        let mut h = harness(EditorApp::new(Some(asset(name)), Recent::default()));
        h.run_steps(2);
        let app = h.state();
        assert_eq!(app.mode, Mode::Surfaces, "{name}");
        assert_ne!(app.session.status.level, Level::Error, "{name}: {:?}", app.session.status);
        let tris = app.scene().unwrap().prims.iter().find_map(|p| match p {
            Prim::Triangles { indices, .. } => Some(indices.len() / 3),
            _ => None,
        });
        assert!(tris.unwrap_or(0) > 50, "{name}: {tris:?}");
    }
}

#[test]
fn dragging_a_net_point_refairs_the_patch_as_the_library_says_and_undo_restores() {
    let mut h = harness(EditorApp::new(Some(asset("fig18-high-corner-curvature.json")), Recent::default()));
    h.run_steps(2);
    let original = h.state().session.doc.document().clone();
    // b11, an inner point whose twist weight the criterion sets.
    let id = SurfacePointId { surface: 0, patch: 0, index: 5 };
    let cam = h.state().surfaces.view.camera.unwrap();
    let p0 = patch_points(&original.surfaces[0].patches[0])[5];
    let s = cam.project(p0).screen;
    let from = egui::pos2(s[0] as f32, s[1] as f32);
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=5 {
        h.hover_at(from + egui::vec2(6.0 * k as f32, -4.0 * k as f32));
        h.step();
    }
    h.drop_at(from + egui::vec2(30.0, -20.0));
    h.run_steps(2);
    let doc = h.state().session.doc.document().clone();
    let p1 = patch_points(&doc.surfaces[0].patches[0])[5];
    assert!(p1.distance(p0) > 1e-3, "the point moved");
    // In the view plane: the displacement is perpendicular to the viewing direction at the point.
    let (_, _, forward) = cam.frame();
    assert!((p1 - p0).dot(forward).abs() < 1e-9 * (p1 - p0).length().max(1.0));
    // The weights are what the library computes for the new net (twist: a closed form).
    let mut moved = doc.clone();
    moved.surfaces[0].patches[0] = original.surfaces[0].patches[0].clone();
    if let (
        ratbez_core::document::PatchDoc::Tensor { points, .. },
        ratbez_core::document::PatchDoc::Tensor { points: now, .. },
    ) = (&mut moved.surfaces[0].patches[0], &doc.surfaces[0].patches[0])
    {
        *points = now.clone();
    }
    let spec: Option<SurfaceFairingSpec> = doc.surfaces[0].fairing.clone();
    let lib = fair_surface(&surface(&moved, 0), spec.as_ref(), &SolveOptions::default(), &ElementPath::element("test"))
        .unwrap();
    let w = ratbez_editor::surface::commands::patch_weights(&doc.surfaces[0].patches[0]);
    for (a, b) in lib[0].weights.iter().zip(&w) {
        assert!((a - b).abs() < 1e-9, "{:?} vs {w:?}", lib[0].weights);
    }
    assert_ne!(w, ratbez_editor::surface::commands::patch_weights(&original.surfaces[0].patches[0]));
    let _ = id;
    // One undo restores the net and the weights.
    h.state_mut().push(ShellAction::Undo);
    h.step();
    assert_eq!(h.state().session.doc.document(), &original);
}

/// The editor as the window runs it: an eframe app with the wgpu device, so the 3-D view renders its
/// surfaces on the GPU path (Mesa's llvmpipe here).
fn gpu_harness(app: EditorApp) -> Harness<'static, EditorApp> {
    Harness::builder().with_size([1200.0, 720.0]).wgpu().build_eframe(move |_cc| app)
}

#[test]
fn one_image_per_colour_map() {
    let mut results = egui_kittest::SnapshotResults::new();
    let mut images = Vec::new();
    for map in ColourMap::ALL {
        let mut app = EditorApp::new(Some(asset("fig18-high-corner-curvature.json")), Recent::default());
        app.surfaces.view.map = map;
        app.surfaces.view.samples = Some(24);
        let mut h = gpu_harness(app);
        h.run_steps(3);
        assert!(h.state().surfaces.gpu.is_some(), "the GPU path drew");
        let masks: Vec<egui::Rect> = h.get_all_by_label_contains(".json").map(|n| n.rect()).collect();
        // Whole rows: the labels' widths follow the checkout's path.
        for r in masks {
            h.mask(egui::Rect::from_x_y_ranges(0.0..=1200.0, r.y_range()));
        }
        let name = format!("fig18-{}", format!("{map:?}").to_lowercase());
        let options = egui_kittest::SnapshotOptions::new().max_failed_pixels(200);
        results.add(h.try_snapshot_options(&name, &options));
        images.push(h.render().unwrap());
    }
    results.unwrap();
    // Switching the map changes the picture: every map's image differs from every other's.
    for i in 0..images.len() {
        for j in i + 1..images.len() {
            let differ = images[i].pixels().zip(images[j].pixels()).filter(|(p, q)| p != q).count();
            assert!(differ > 5000, "maps {i} and {j}: {differ} pixels differ");
        }
    }
}

#[test]
fn the_gpu_image_matches_the_cpu_drawing() {
    let make = || {
        let mut app = EditorApp::new(Some(asset("fig18-high-corner-curvature.json")), Recent::default());
        app.surfaces.view.samples = Some(24);
        app.surfaces.view.net = false;
        app.surfaces.view.ground = false;
        app
    };
    let mut h = gpu_harness(make());
    h.run_steps(3);
    assert!(h.state().surfaces.gpu.is_some());
    let a = h.render().unwrap();
    h.state_mut().surfaces.view.cpu_surface = true;
    h.run_steps(2);
    let b = h.render().unwrap();
    assert_eq!(a.dimensions(), b.dimensions());
    // Same camera, same colours, same shading: apart from edge pixels, the two images agree.
    let view = h.state().surfaces.view.camera.unwrap();
    let (mut differ, mut inside) = (0usize, 0usize);
    for y in view.min[1] as u32 + 2..(view.min[1] + view.size[1]) as u32 - 2 {
        for x in view.min[0] as u32 + 2..(view.min[0] + view.size[0]) as u32 - 2 {
            let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
            inside += 1;
            if (0..3).any(|k| (p[k] as i32 - q[k] as i32).abs() > 40) {
                differ += 1;
            }
        }
    }
    assert!((differ as f64) < 0.02 * inside as f64, "{differ} of {inside} pixels differ");
}

/// Writes the README's picture of the 3-D view (`cargo test -p ratbez-editor --test surfaces -- --ignored`).
#[test]
#[ignore = "writes assets/editor-fig20.png for the README"]
fn readme_screenshot() {
    let app = EditorApp::new(Some(asset("fig20-biquintic-2x2.json")), Recent::default());
    let mut h =
        Harness::builder().with_size([1200.0, 720.0]).wgpu().build_ui_state(|ui, app: &mut EditorApp| app.ui(ui), app);
    h.run_steps(3);
    let image = h.render().expect("the software renderer draws");
    image.save(asset("editor-fig20.png")).expect("writes the picture");
}

#[test]
fn surface_read_outs_are_recomputed_for_the_patches_that_changed_only() {
    let doc = read_document(&asset("fig20-biquintic-2x2.json")).unwrap();
    let mut s = Session::of(doc);
    let mut cache = ratbez_editor::surface::readout::ReadoutCache::default();
    let first = cache.get(&s, 0).unwrap();
    assert_eq!(cache.evaluated, 4);
    // The library's energy of the whole surface, patch by patch.
    let sd = &s.doc.document().surfaces[0];
    let lib =
        ratbez_opt::surface::energy_surface(&surface(s.doc.document(), 0), sd.fairing.as_ref(), &surface_path(0, sd))
            .unwrap();
    assert_eq!(first.current, lib);
    // Nothing changed: nothing evaluated.
    assert_eq!(cache.get(&s, 0).unwrap(), first);
    assert_eq!(cache.evaluated, 0);
    // An inner point of patch 3 moves: patch 3 alone is evaluated, and agrees with a fresh read-out.
    let id = SurfacePointId { surface: 0, patch: 3, index: 14 };
    let p = patch_points(&s.doc.document().surfaces[0].patches[3])[14];
    s.doc
        .apply_surface(&ratbez_editor::surface::commands::SurfaceCommand::MovePoint { id, to: [p.x, p.y, p.z + 0.1] })
        .unwrap();
    s.refresh();
    let moved = cache.get(&s, 0).unwrap();
    assert_eq!(cache.evaluated, 1);
    assert_eq!(moved, ratbez_editor::surface::readout::ReadoutCache::default().get(&s, 0).unwrap());
    assert_ne!(moved.current[3], first.current[3]);
    assert_eq!(moved.current[..3], first.current[..3]);
}

/// A rows × cols grid of bicubics over a bumpy height field under `fairing` (`None`: the grid's default, the
/// joint plate).
fn bicubic_grid(rows: usize, cols: usize, fairing: Option<SurfaceFairingSpec>) -> Document {
    use ratbez_core::document::{PatchDoc, SurfaceDoc};
    let z = |i: usize, j: usize| {
        0.3 * (i as f64 * 0.7 + 0.5).sin() * (j as f64 * 0.5 + 0.3).cos() + 0.05 * ((i * j) % 3) as f64
    };
    let mut patches = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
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
        name: "grid".into(),
        patches,
        bspline: None,
        grid: Some([rows, cols]),
        fairing,
        reversed: false,
        layer: None,
        trim: None,
    };
    Document { ratbez: 1, curves: vec![], surfaces: vec![s] }
}

/// Move the corner shared by patches 0, 1, 3, 4 of a 3 × 3 grid and re-fair the patches holding it; the
/// document before the re-fair, a full re-fair of it, and the patches touched.
fn drag_shared_corner(s: &mut Session) -> (Document, EditorDocument, Vec<usize>) {
    use ratbez_editor::surface::commands::{coincident, refair_surface, SurfaceCommand};
    let id = SurfacePointId { surface: 0, patch: 0, index: 15 };
    let p = patch_points(&s.doc.document().surfaces[0].patches[0])[15];
    s.doc.apply_surface(&SurfaceCommand::MovePoint { id, to: (p + ratbez_core::DVec3::Z * 0.2).to_array() }).unwrap();
    let mut touched: Vec<usize> = coincident(s.doc.document(), id).iter().map(|q| q.patch).collect();
    touched.sort_unstable();
    touched.dedup();
    assert_eq!(touched, [0, 1, 3, 4]);
    let before = s.doc.document().clone();
    let mut full = EditorDocument::new(before.clone());
    refair_surface(&mut full, 0, 100).unwrap();
    (before, full, touched)
}

#[test]
fn a_drag_refairs_the_patches_that_hold_the_point_as_a_full_refair_would() {
    use ratbez_editor::surface::commands::refair_surface_patches;
    let twist = SurfaceFairingSpec::new(ratbez_core::document::SurfaceCriterionName::Twist);
    let mut s = Session::of(bicubic_grid(3, 3, Some(twist)));
    let (before, full, touched) = drag_shared_corner(&mut s);
    let r = refair_surface_patches(&mut s.doc, 0, 100, Some(&touched)).unwrap();
    assert_eq!(r.reports.len(), 4);
    let (now, all) = (&s.doc.document().surfaces[0].patches, &full.document().surfaces[0].patches);
    for k in 0..9 {
        if touched.contains(&k) {
            assert_eq!(now[k], all[k], "patch {k}: what a full re-fair gives it");
        } else {
            assert_eq!(now[k], before.surfaces[0].patches[k], "patch {k} untouched");
        }
    }
    // Patch 0 holds the grid's corner (0, 0), whose twist weight it solves; every twist weight of patches
    // 1, 3 and 4 is next to a shared boundary and stays (G1), which is no refusal.
    assert_ne!(now[0], before.surfaces[0].patches[0], "{:?}", r.reports[0]);
    for (k, rep) in touched.iter().zip(&r.reports).skip(1) {
        assert!(rep.nothing_to_fair(), "patch {k}: {rep:?}");
        assert_eq!(now[*k], before.surfaces[0].patches[*k]);
    }
    assert!(r.kept.is_empty(), "{:?}", r.kept);
    // Along the shared boundaries nothing moved: the sides' points and normals are what they were.
    let report = |d: &Document| d.surface(0).unwrap().grid.unwrap().boundary_report(16, 1e-6);
    for (a, b) in report(s.doc.document()).iter().zip(&report(&before)) {
        assert!((a.position_gap - b.position_gap).abs() < 1e-12 && (a.normal_angle - b.normal_angle).abs() < 1e-9);
    }
    // One undo step takes the re-fair back.
    s.doc.undo();
    assert_eq!(s.doc.document(), &before);
}

#[test]
fn a_grid_without_criterion_keeps_its_shared_boundaries_through_a_drag() {
    use ratbez_editor::surface::commands::refair_surface_patches;
    let mut s = Session::of(bicubic_grid(3, 3, None));
    let (before, full, touched) = drag_shared_corner(&mut s);
    // Faired jointly (plate on each patch alone moved the boundary weights of each side on its own: cracks),
    // and at the corners the joint plate has no free weight: nothing changes, and the reports say so.
    let r = refair_surface_patches(&mut s.doc, 0, 100, Some(&touched)).unwrap();
    assert!(r.reports.is_empty() && r.kept.is_empty(), "a drag skips a grid with nothing to fair: {r:?}");
    assert_eq!(s.doc.document(), &before);
    assert_eq!(full.document(), &before);
    let r = refair_surface_patches(&mut s.doc, 0, 100, None).unwrap();
    assert_eq!(r.reports.len(), 9);
    assert!(r.reports.iter().all(|rep| rep.nothing_to_fair()), "{:?}", r.reports);
    assert_eq!(s.doc.document(), &before);
    let grid = before.surface(0).unwrap().grid.unwrap();
    assert!(grid.boundary_report(16, 1e-6).iter().all(|b| b.g0));
}

/// A reversed face (STEP `same_sense` false) is drawn with its outward normals: the 3-D view's vertex
/// normals of the OpenCASCADE fixture's two faces are OpenCASCADE's outward normals, and toggling the flag
/// re-tessellates the surface.
#[test]
fn a_reversed_face_is_drawn_with_opencascades_outward_normals() {
    let fixtures = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures");
    let bytes = std::fs::read(format!("{fixtures}/occt-orientation.step")).unwrap();
    let (doc, _) = ratbez_exchange::import(&bytes, ratbez_exchange::Format::Step).unwrap();
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{fixtures}/occt-orientation-reference.json")).unwrap())
            .unwrap();
    let mut cache = MeshCache::default();
    let session = Session::of(doc.clone());
    for (i, face) in reference["faces"].as_array().unwrap().iter().enumerate() {
        assert_eq!(doc.surfaces[i].reversed, face["reversed"].as_bool().unwrap());
        // 10 samples a side: the reference's (u, v) = (0.2, 0.3) is the vertex (0.2, 0.2) of the first patch
        // (v on [0, 1.5]).
        let meshes = cache.update(&session, i, Some(10)).unwrap().to_vec();
        let m = &meshes[0];
        let k = m.params.iter().position(|p| (p[0] - 0.2).abs() < 1e-12 && (p[1] - 0.2).abs() < 1e-12).unwrap();
        let n = &face["samples"][0]["normal"];
        let occt = ratbez_core::DVec3::new(n[0].as_f64().unwrap(), n[1].as_f64().unwrap(), n[2].as_f64().unwrap());
        assert!(m.normals[k].distance(occt) < 1e-9, "face {i}: {} against {occt}", m.normals[k]);
    }
    let mut flipped = doc;
    flipped.surfaces[1].reversed = false;
    cache.update(&Session::of(flipped), 1, Some(10)).unwrap();
    assert_eq!(cache.retessellated, 2, "both patches of the surface are tessellated again");
}

/// A trimmed face shows only its trimmed region: the 3-D view's triangles of OpenCASCADE's patch with a
/// round hole (and of its wing faces) cover the face's area over its trim, not the whole surface's, to the
/// mesh's resolution, once the editor has split the B-spline surfaces into their patch grids.
#[test]
fn a_trimmed_face_is_drawn_inside_its_loops() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/occt-trimmed.step");
    let (mut doc, _) = ratbez_exchange::import(&std::fs::read(file).unwrap(), ratbez_exchange::Format::Step).unwrap();
    let areas: Vec<f64> = (0..doc.surfaces.len())
        .map(|i| doc.surfaces[i].area(&surface_path(i, &doc.surfaces[i])).unwrap().unwrap())
        .collect();
    doc.split_bsplines().unwrap();
    let session = Session::of(doc.clone());
    let mut cache = MeshCache::default();
    let last = doc.surfaces.len() - 1;
    for i in [0, last] {
        let meshes = cache.update(&session, i, Some(48)).unwrap().to_vec();
        let shown: f64 = meshes
            .iter()
            .flat_map(|m| m.triangles.iter().map(move |t| (m, t)))
            .map(|(m, t)| {
                let [a, b, c] = t.map(|k| m.positions[k as usize]);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum();
        let mut whole = doc.surfaces[i].clone();
        whole.trim = None;
        let untrimmed = whole.area(&surface_path(i, &whole)).unwrap().unwrap();
        assert!(
            (shown - areas[i]).abs() < 0.03 * areas[i],
            "surface {i}: {shown} drawn, {} trimmed, {untrimmed} whole",
            areas[i]
        );
    }
    let mut whole = doc.surfaces[last].clone();
    whole.trim = None;
    assert!(whole.area(&surface_path(last, &whole)).unwrap().unwrap() > 1.1 * areas[last], "the hole is large");
}
