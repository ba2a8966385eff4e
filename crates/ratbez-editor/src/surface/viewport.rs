//! The 3-D view of the document's surfaces: shaded patches coloured by the chosen map (rendered with wgpu
//! and a depth buffer by [`super::gpu`] when the window's device is there, else triangles sorted back to
//! front on the CPU; headlight shading either way), the control net and points, the
//! offset surface X + s·f·N as iso-lines, curvature hairs along iso-curves, the unit-weight ghost, a
//! ground grid with axes, and the legend. Primary drag on a control point moves it in the view plane (Alt:
//! along the world axis nearest to the motion); on empty space it orbits; secondary or middle drag pans; the
//! wheel zooms; F fits.

use egui::{Pos2, Sense};
use ratbez_core::curve::Frame;
use ratbez_core::document::{Document, Patch};
use ratbez_core::DVec3;

use super::camera::Camera;
use super::commands::{patch_points, SurfacePointId};
use super::mesh::PatchMesh;
use super::view::{auto_range, map_colour, to_rgba, SurfaceView};
use super::{SurfaceAction, SurfaceWorkspace};
use crate::render::palette::{AXES, BACKGROUND, GROUND, HAIR, HOT, NET, OFFSET, POINT, SURFACE_GHOST};
use crate::render::{Prim, Rgba, Scene};
use crate::session::Session;
use crate::workspace::Out;

/// The model box of every surface's control points.
pub fn surfaces_box(doc: &Document) -> Option<(DVec3, DVec3)> {
    let pts: Vec<DVec3> = doc.surfaces.iter().flat_map(|s| s.patches.iter().flat_map(patch_points)).collect();
    if pts.is_empty() {
        return None;
    }
    Some(pts.iter().fold((pts[0], pts[0]), |(l, h), p| (l.min(*p), h.max(*p))))
}

fn screen(c: &Camera, p: DVec3) -> [f32; 2] {
    let s = c.project(p).screen;
    [s[0] as f32, s[1] as f32]
}

/// The control point nearest to `at` within `radius` pixels.
pub fn pick(session: &Session, c: &Camera, at: Pos2, radius: f32) -> Option<SurfacePointId> {
    let mut best: Option<(f32, SurfacePointId)> = None;
    for si in 0..session.doc.document().surfaces.len() {
        let Some(s) = session.geometry().surface(si) else { continue };
        for (pi, p) in s.patches.iter().enumerate() {
            for (k, q) in points_of(p).iter().enumerate() {
                let d = Pos2::from(screen(c, *q)).distance(at);
                if d <= radius && best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, SurfacePointId { surface: si, patch: pi, index: k }));
                }
            }
        }
    }
    best.map(|(_, id)| id)
}

/// A validated patch's control points, flat in the order of [`SurfacePointId::index`].
pub fn points_of(p: &Patch) -> &[DVec3] {
    match p {
        Patch::Tensor(t) => t.points(),
        Patch::Triangle(t) => t.points(),
    }
}

/// The drag of a surface point: the point's position and the model point under the pointer at the press.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceDrag {
    pub id: SurfacePointId,
    pub start: DVec3,
    pub press: DVec3,
}

/// The view of one frame.
pub fn viewport(ws: &mut SurfaceWorkspace, session: &Session, ui: &mut egui::Ui, out: &mut Out<SurfaceAction>) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
    let rect = response.rect;
    let min = [rect.min.x as f64, rect.min.y as f64];
    let size = [rect.width() as f64, rect.height() as f64];
    let mut cam = match ws.view.camera {
        Some(c) => Camera { min, size, ..c },
        None => {
            let (lo, hi) = surfaces_box(session.doc.document()).unwrap_or((DVec3::splat(-1.0), DVec3::splat(1.0)));
            Camera::fit(lo, hi, min, size)
        }
    };
    let scroll = ui.input(|i| i.smooth_scroll_delta.y);
    if scroll != 0.0 && response.hovered() {
        cam.zoom((scroll as f64 * 0.002).exp());
    }
    let hover_pos = response.hover_pos();
    ws.view.hover = hover_pos.and_then(|p| pick(session, &cam, p, 9.0));
    if response.drag_started_by(egui::PointerButton::Primary) {
        let at = ui.input(|i| i.pointer.press_origin()).or(response.interact_pointer_pos());
        drag_started(ws, session, &cam, at, out);
    }
    if response.dragged() {
        let alt = ui.input(|i| i.modifiers.alt);
        drag_moved(ws, &mut cam, &response, alt, out);
    }
    if response.drag_stopped() && (ws.drag.is_some() || ws.whole_drag.is_some()) {
        out.push(SurfaceAction::EndDrag);
    }
    if response.clicked() {
        clicked(ws, session, &cam, response.interact_pointer_pos());
    }
    ws.view.camera = Some(cam);
    let gpu = ws.render_state.clone().filter(|_| !ws.view.cpu_surface);
    let s =
        build(session, &mut ws.view, &cam, [[rect.min.x, rect.min.y], [rect.width(), rect.height()]], gpu.is_none());
    let image = gpu.map(|rs| {
        let range = ws.view.shown_range.unwrap_or([0.0, 1.0]);
        let key = (session.doc.revision(), ws.view.map, range.map(f64::to_bits), ws.view.samples);
        let view = ws.gpu.get_or_insert_with(|| super::gpu::GpuView::new(&rs));
        if ws.gpu_key != Some(key) {
            let (v, i) = gpu_mesh(&ws.view, range);
            view.upload(&rs, &v, &i);
            ws.gpu_key = Some(key);
        }
        let ppp = ui.ctx().pixels_per_point();
        view.render(&rs, &cam, [(rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32])
    });
    ws.painted.paint(&painter.with_clip_rect(rect), s, image);
    if let Some(r) = ws.view.shown_range.filter(|_| ws.view.cache.all().next().is_some()) {
        let map = ws.view.map;
        crate::render::legend::legend(ui, rect, r, map.label(), |v| to_rgba(map_colour(map, v, r), 1.0));
    }
}

/// A primary drag began at `at`: on a point it drags the point, on the selected surface the whole surface.
fn drag_started(
    ws: &mut SurfaceWorkspace,
    session: &Session,
    cam: &Camera,
    at: Option<egui::Pos2>,
    out: &mut Out<SurfaceAction>,
) {
    if let Some(id) = at.and_then(|p| pick(session, cam, p, 9.0)) {
        let start = patch_points(&session.doc.document().surfaces[id.surface].patches[id.patch])[id.index];
        let p = at.unwrap_or_default();
        let press = cam.unproject_in_plane([p.x as f64, p.y as f64], start);
        ws.drag = Some(SurfaceDrag { id, start, press });
        ws.view.selected = Some(id);
        ws.view.active = id.surface;
        out.push(SurfaceAction::BeginDrag);
    } else if let Some(p) = at {
        // A drag on the selected surface (not a point) moves all of it, in the view plane.
        let surfaces = session.doc.document().surfaces.len();
        let under = super::select::surface_at(&ws.view.cache, surfaces, cam, p);
        if let Some(i) = ws.view.selected_surface.filter(|i| under == Some(*i)) {
            let reference = surfaces_box(session.doc.document()).map_or(DVec3::ZERO, |(lo, hi)| 0.5 * (lo + hi));
            let press = cam.unproject_in_plane([p.x as f64, p.y as f64], reference);
            ws.whole_drag = Some((i, press, DVec3::ZERO));
            out.push(SurfaceAction::BeginDrag);
        }
    }
}

/// A drag moved: the dragged point (along the nearest world axis with `alt`) or surface follows it, or the
/// camera orbits (primary button) or pans.
fn drag_moved(
    ws: &mut SurfaceWorkspace,
    cam: &mut Camera,
    response: &egui::Response,
    alt: bool,
    out: &mut Out<SurfaceAction>,
) {
    let d = response.drag_delta();
    match (ws.drag, response.interact_pointer_pos()) {
        (None, Some(p)) if ws.whole_drag.is_some() => {
            let (i, press, applied) = ws.whole_drag.expect("a whole-surface drag");
            let now = cam.unproject_in_plane([p.x as f64, p.y as f64], press);
            let by = now - press - applied;
            ws.whole_drag = Some((i, press, applied + by));
            out.push(SurfaceAction::Translate { surface: i, by: by.to_array() });
        }
        (Some(drag), Some(p)) => {
            let now = cam.unproject_in_plane([p.x as f64, p.y as f64], drag.start);
            let mut delta = now - drag.press;
            if alt {
                let axis = [DVec3::X, DVec3::Y, DVec3::Z]
                    .into_iter()
                    .max_by(|a, b| delta.dot(*a).abs().total_cmp(&delta.dot(*b).abs()))
                    .unwrap_or(DVec3::X);
                delta = axis * delta.dot(axis);
            }
            out.push(SurfaceAction::DragPoint(drag.id, (drag.start + delta).to_array()));
        }
        _ if response.dragged_by(egui::PointerButton::Primary) => cam.orbit([d.x as f64, d.y as f64]),
        _ => cam.pan([d.x as f64, d.y as f64]),
    }
}

/// A click at `at`: on a point it selects the point, elsewhere the surface under it (or nothing).
fn clicked(ws: &mut SurfaceWorkspace, session: &Session, cam: &Camera, at: Option<egui::Pos2>) {
    let surfaces = session.doc.document().surfaces.len();
    match at.and_then(|p| pick(session, cam, p, 9.0)) {
        Some(id) => {
            ws.view.selected = Some(id);
            ws.view.selected_surface = None;
            ws.view.active = id.surface;
        }
        None => {
            ws.view.selected = None;
            ws.view.selected_surface = at.and_then(|p| super::select::surface_at(&ws.view.cache, surfaces, cam, p));
            if let Some(i) = ws.view.selected_surface {
                ws.view.active = i;
            }
        }
    }
}

/// The range in use for the active map.
pub fn range_of<'a>(view: &SurfaceView, meshes: impl IntoIterator<Item = &'a PatchMesh>) -> [f64; 2] {
    view.range.unwrap_or_else(|| auto_range(meshes, view.map))
}

/// The scene of the 3-D view; with `cpu_surface` false the shaded triangles are left out and
/// [`Scene::image_at`] marks where the GPU image of the surfaces goes.
pub fn build(
    session: &Session,
    view: &mut SurfaceView,
    cam: &Camera,
    [min, size]: [[f32; 2]; 2],
    cpu_surface: bool,
) -> Scene {
    let doc = session.doc.document();
    let mut prims = Vec::new();
    let mut retessellated = 0;
    for i in 0..doc.surfaces.len() {
        view.cache.update(session, i, view.samples);
        retessellated += view.cache.retessellated;
    }
    view.cache.retessellated = retessellated;
    let range = range_of(view, view.cache.all());
    view.shown_range = Some(range);
    let view = &*view;
    let flat: Vec<&PatchMesh> = view.cache.all().collect();
    if view.ground {
        prims.extend(ground(doc, cam));
    }
    let image_at = if cpu_surface {
        prims.push(cpu_triangles(&flat, view, cam, range));
        None
    } else {
        Some(prims.len())
    };
    if view.offset {
        for m in flat.iter().copied() {
            prims.push(Prim::Lines { lines: offset_lines(m, view, cam), width: 1.0, colour: OFFSET });
        }
    }
    for i in 0..doc.surfaces.len() {
        let Some(surface) = session.geometry().surface(i) else { continue };
        for p in &surface.patches {
            if view.ghost {
                prims.push(Prim::Lines { lines: ghost_lines(p, cam), width: 1.0, colour: SURFACE_GHOST });
            }
            if view.hairs {
                prims.push(Prim::Lines { lines: hairs(p, view.hair_scale, cam), width: 1.0, colour: HAIR });
            }
            if view.net {
                let (width, colour) = if view.selected_surface == Some(i) { (2.0, HOT) } else { (1.0, NET) };
                prims.push(Prim::Lines { lines: net_lines(p, cam), width, colour });
            }
        }
        if view.net {
            for (pi, p) in surface.patches.iter().enumerate() {
                for (k, q) in points_of(p).iter().enumerate() {
                    let id = SurfacePointId { surface: i, patch: pi, index: k };
                    let hot = view.hover == Some(id) || view.selected == Some(id);
                    prims.push(Prim::Disc {
                        centre: screen(cam, *q),
                        radius: if hot { 6.0 } else { 3.5 },
                        colour: if hot { HOT } else { POINT },
                    });
                }
            }
        }
    }
    Scene { image_at, min, size, background: BACKGROUND, prims }
}

/// The shaded triangles drawn on the CPU, back to front (headless, and for the exports).
fn cpu_triangles(flat: &[&PatchMesh], view: &SurfaceView, cam: &Camera, range: [f64; 2]) -> Prim {
    // Shaded triangles, back to front.
    let (_, _, forward) = cam.frame();
    let proj = cam.projector();
    let total: usize = flat.iter().map(|m| m.positions.len()).sum();
    let mut points = Vec::with_capacity(total);
    let mut colours = Vec::with_capacity(total);
    let mut depth = Vec::with_capacity(total);
    let mut tris: Vec<[u32; 3]> = Vec::with_capacity(flat.iter().map(|m| m.triangles.len()).sum());
    for m in flat.iter().copied() {
        let base = points.len() as u32;
        for (k, p) in m.positions.iter().enumerate() {
            let pr = proj.project(*p);
            points.push([pr.screen[0] as f32, pr.screen[1] as f32]);
            depth.push(pr.depth);
            let shade = 0.3 + 0.7 * m.normals[k].dot(forward).abs().min(1.0);
            let shade = if shade.is_finite() { shade } else { 0.6 };
            colours.push(to_rgba(map_colour(view.map, m.value(k, view.map), range), shade));
        }
        tris.extend(m.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    let indices = back_to_front(&tris, &depth);
    Prim::Triangles { points, colours, indices }
}

/// The surfaces as GPU vertices (position, normal, mapped colour) and triangle indices.
pub fn gpu_mesh(view: &SurfaceView, range: [f64; 2]) -> (Vec<super::gpu::GpuVertex>, Vec<u32>) {
    let mut v = Vec::new();
    let mut idx = Vec::new();
    for m in view.cache.all() {
        let base = v.len() as u32;
        for (k, p) in m.positions.iter().enumerate() {
            let n = if m.normals[k].is_finite() { m.normals[k] } else { DVec3::Z };
            let c = to_rgba(map_colour(view.map, m.value(k, view.map), range), 1.0);
            v.push(super::gpu::GpuVertex {
                position: [p.x as f32, p.y as f32, p.z as f32],
                normal: [n.x as f32, n.y as f32, n.z as f32],
                colour: c,
            });
        }
        idx.extend(m.triangles.iter().flat_map(|t| t.map(|i| i + base)));
    }
    (v, idx)
}

/// The triangles' indices ordered far to near by their mean depth: a counting sort on the depth quantised
/// to 2¹⁶ levels (linear time: a comparison sort of a large view's triangles would take most of a frame).
fn back_to_front(tris: &[[u32; 3]], depth: &[f64]) -> Vec<u32> {
    const LEVELS: usize = 1 << 16;
    let key: Vec<f64> = tris.iter().map(|t| t.iter().map(|&i| depth[i as usize]).sum::<f64>()).collect();
    let (lo, hi) = key.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &d| (l.min(d), h.max(d)));
    let span = (hi - lo).max(1e-300);
    let bucket = |d: f64| LEVELS - 1 - (((d - lo) / span * (LEVELS - 1) as f64) as usize).min(LEVELS - 1);
    let mut start = vec![0usize; LEVELS + 1];
    for &d in &key {
        start[bucket(d) + 1] += 1;
    }
    for b in 0..LEVELS {
        start[b + 1] += start[b];
    }
    let mut out = vec![0u32; 3 * tris.len()];
    for (t, &d) in tris.iter().zip(&key) {
        let b = bucket(d);
        out[3 * start[b]..3 * start[b] + 3].copy_from_slice(t);
        start[b] += 1;
    }
    out
}

fn offset_lines(m: &PatchMesh, view: &SurfaceView, cam: &Camera) -> Vec<[[f32; 2]; 2]> {
    let tip = |k: usize| {
        let f = m.value(k, view.map);
        let f = if f.is_finite() { f } else { 0.0 };
        screen(cam, m.positions[k] + m.normals[k] * (view.offset_scale * f))
    };
    // Along the mesh's edges of every fourth row and column.
    let mut out = Vec::new();
    let step = (m.n / 8).max(1);
    for t in &m.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            let (pa, pb) = (m.params[a as usize], m.params[b as usize]);
            let on_row = |x: f64| ((x * m.n as f64).round() as usize).is_multiple_of(step);
            let along = (pa[0] == pb[0] && on_row(pa[0])) || (pa[1] == pb[1] && on_row(pa[1]));
            if along && a < b {
                out.push([tip(a as usize), tip(b as usize)]);
            }
        }
    }
    out
}

/// The control net: rows and columns of a tensor patch, the triangles of a triangular one.
fn net_lines(p: &Patch, cam: &Camera) -> Vec<[[f32; 2]; 2]> {
    let pts = points_of(p);
    let mut out = Vec::new();
    match p {
        Patch::Tensor(t) => {
            let (m, n) = t.degree();
            let at = |i: usize, j: usize| screen(cam, pts[i * (n + 1) + j]);
            for i in 0..=m {
                for j in 0..=n {
                    if i < m {
                        out.push([at(i, j), at(i + 1, j)]);
                    }
                    if j < n {
                        out.push([at(i, j), at(i, j + 1)]);
                    }
                }
            }
        }
        Patch::Triangle(t) => {
            let n = t.degree();
            let at = |i: usize, j: usize| screen(cam, t.point(i, j));
            for i in 0..=n {
                for j in 0..=n - i {
                    if i + j < n {
                        out.push([at(i, j), at(i + 1, j)]);
                        out.push([at(i, j), at(i, j + 1)]);
                        out.push([at(i + 1, j), at(i, j + 1)]);
                    }
                }
            }
        }
    }
    out
}

fn polyline_segments(pts: &[DVec3], cam: &Camera, out: &mut Vec<[[f32; 2]; 2]>) {
    for w in pts.windows(2) {
        out.push([screen(cam, w[0]), screen(cam, w[1])]);
    }
}

/// Iso-lines of the same net with unit weights (the "before").
fn ghost_lines(p: &Patch, cam: &Camera) -> Vec<[[f32; 2]; 2]> {
    let mut out = Vec::new();
    match p {
        Patch::Tensor(t) => {
            let Ok(g) = t.with_weights(vec![1.0; t.weights().len()]) else { return out };
            for k in 0..=4 {
                let c = k as f64 / 4.0;
                let a: Vec<DVec3> = (0..=24).map(|j| g.eval(c, j as f64 / 24.0)).collect();
                let b: Vec<DVec3> = (0..=24).map(|j| g.eval(j as f64 / 24.0, c)).collect();
                polyline_segments(&a, cam, &mut out);
                polyline_segments(&b, cam, &mut out);
            }
        }
        Patch::Triangle(t) => {
            let Ok(g) = t.with_weights(vec![1.0; t.weights().len()]) else { return out };
            for k in 0..4 {
                let c = k as f64 / 4.0;
                let a: Vec<DVec3> = (0..=24).map(|j| g.eval(bary(c, (1.0 - c) * j as f64 / 24.0))).collect();
                let b: Vec<DVec3> = (0..=24).map(|j| g.eval(bary((1.0 - c) * j as f64 / 24.0, c))).collect();
                polyline_segments(&a, cam, &mut out);
                polyline_segments(&b, cam, &mut out);
            }
        }
    }
    out
}

fn bary(u: f64, v: f64) -> [f64; 3] {
    [u, v, (1.0 - u - v).max(0.0)]
}

/// Curvature hairs along five iso-curves in each direction of a tensor patch: X → X − s·κN of the iso-curve
/// (outwards from its centre of curvature), with the hair tips joined.
fn hairs(p: &Patch, scale: f64, cam: &Camera) -> Vec<[[f32; 2]; 2]> {
    let mut out = Vec::new();
    let Patch::Tensor(t) = p else { return out };
    for k in 0..=4 {
        let c = k as f64 / 4.0;
        for curve in [t.iso_u(c), t.iso_v(c)] {
            let mut tips = Vec::new();
            for j in 0..=24 {
                let d = curve.eval_d3_u(j as f64 / 24.0);
                let f = Frame::from_derivatives(&d);
                let v = if f.normal.is_finite() { -f.normal * (f.curvature * scale) } else { DVec3::ZERO };
                out.push([screen(cam, d[0]), screen(cam, d[0] + v)]);
                tips.push(d[0] + v);
            }
            polyline_segments(&tips, cam, &mut out);
        }
    }
    out
}

/// A grid on the plane z = (lowest control point) under the surfaces, and the x, y, z axes at the origin.
fn ground(doc: &Document, cam: &Camera) -> Vec<Prim> {
    let Some((lo, hi)) = surfaces_box(doc) else { return Vec::new() };
    let ext = (hi - lo).max_element().max(1e-9);
    let step = 10f64.powf((ext / 8.0).log10().floor());
    let (x0, x1) = ((lo.x / step).floor() - 2.0, (hi.x / step).ceil() + 2.0);
    let (y0, y1) = ((lo.y / step).floor() - 2.0, (hi.y / step).ceil() + 2.0);
    let z = lo.z;
    let mut lines = Vec::new();
    let mut k = x0;
    while k <= x1 && lines.len() < 400 {
        lines.push([screen(cam, DVec3::new(k * step, y0 * step, z)), screen(cam, DVec3::new(k * step, y1 * step, z))]);
        k += 1.0;
    }
    let mut k = y0;
    while k <= y1 && lines.len() < 800 {
        lines.push([screen(cam, DVec3::new(x0 * step, k * step, z)), screen(cam, DVec3::new(x1 * step, k * step, z))]);
        k += 1.0;
    }
    let o = DVec3::new(0.0, 0.0, z);
    let axis = |d: DVec3, colour: Rgba| Prim::Lines {
        lines: vec![[screen(cam, o), screen(cam, o + d * ext * 0.3)]],
        width: 2.0,
        colour,
    };
    vec![
        Prim::Lines { lines, width: 1.0, colour: GROUND },
        axis(DVec3::X, AXES[0]),
        axis(DVec3::Y, AXES[1]),
        axis(DVec3::Z, AXES[2]),
    ]
}
