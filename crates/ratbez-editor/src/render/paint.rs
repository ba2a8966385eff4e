//! Painting a [`Scene`] with egui: strokes and discs as feathered meshes whose buffers are reused from
//! frame to frame, and the GPU image of the 3-D view at its place among the primitives.

use egui::Pos2;

use super::palette::egui_colour as colour;
use super::{Prim, Scene};

/// A workspace's painted scene: the scene last drawn and the meshes it was painted into, kept from frame to
/// frame. Their memory is reused, and a frame whose scene equals the last one (an idle repaint, the pointer
/// over a panel or the plot) adds the same meshes again instead of building them: stroking a long combed
/// curve is a large part of a frame.
#[derive(Debug, Default, Clone)]
pub struct Painted {
    scene: Option<Scene>,
    layers: [std::sync::Arc<egui::Mesh>; 2],
    /// The feather the layers were built with (it follows the pixels per point).
    feather: f32,
}

impl Painted {
    /// The scene last painted.
    pub fn scene(&self) -> Option<&Scene> {
        self.scene.as_ref()
    }

    /// Paint `scene` (with the 3-D view's GPU image, if any, at [`Scene::image_at`]) and keep it.
    pub fn paint(&mut self, painter: &egui::Painter, scene: Scene, image: Option<egui::TextureId>) {
        let feather = 1.0 / painter.ctx().pixels_per_point();
        let unchanged = self.scene.as_ref() == Some(&scene) && self.feather == feather;
        paint_layers(painter, &scene, image, &mut self.layers, !unchanged);
        self.feather = feather;
        self.scene = Some(scene);
    }
}

/// A screen point.
pub fn pos(p: [f32; 2]) -> Pos2 {
    egui::pos2(p[0], p[1])
}

/// Paint a scene with egui. The strokes and discs go into one mesh built here (feathered edges one pixel
/// wide, like egui's own anti-aliasing), reusing `buffer`'s memory from frame to frame: tessellating
/// thousands of comb teeth as separate egui shapes would cost more than the rest of the frame.
pub fn paint(painter: &egui::Painter, s: &Scene, buffers: &mut [std::sync::Arc<egui::Mesh>; 2]) {
    paint_layers(painter, s, None, buffers, true)
}

/// Paint the background, the layer under the GPU image of the 3-D view's surfaces (the primitives before
/// [`Scene::image_at`]), the image and the layer over it; the layers' meshes
/// are built from `s` first when `build`, else added as they are.
fn paint_layers(
    painter: &egui::Painter,
    s: &Scene,
    image: Option<egui::TextureId>,
    [under, over]: &mut [std::sync::Arc<egui::Mesh>; 2],
    build: bool,
) {
    let rect = egui::Rect::from_min_size(pos(s.min), egui::vec2(s.size[0], s.size[1]));
    painter.rect_filled(rect, 0.0, colour(s.background));
    let feather = 1.0 / painter.ctx().pixels_per_point();
    let split = s.image_at.unwrap_or(s.prims.len()).min(s.prims.len());
    if build {
        layer(&s.prims[..split], under, feather);
    }
    painter.add(egui::Shape::Mesh(under.clone()));
    if let Some(id) = image {
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        painter.image(id, rect, uv, egui::Color32::WHITE);
    }
    if build {
        layer(&s.prims[split..], over, feather);
    }
    painter.add(egui::Shape::Mesh(over.clone()));
}

/// Build one layer's mesh from its primitives.
fn layer(prims: &[Prim], buffer: &mut std::sync::Arc<egui::Mesh>, feather: f32) {
    let mesh = std::sync::Arc::make_mut(buffer);
    // Not `Mesh::clear`, which frees the vertices (egui 0.37): their memory is what is reused.
    mesh.vertices.clear();
    mesh.indices.clear();
    for prim in prims {
        match prim {
            Prim::Polyline { points, width, colour: c } => stroke(mesh, points, *width, colour(*c), feather),
            Prim::Lines { lines, width, colour: c } => {
                for l in lines {
                    stroke(mesh, l, *width, colour(*c), feather);
                }
            }
            Prim::Disc { centre, radius, colour: c } => disc(mesh, pos(*centre), *radius, colour(*c), feather),
            Prim::Square { centre, half, colour: c } => {
                let r = egui::Rect::from_center_size(pos(*centre), egui::vec2(2.0 * half, 2.0 * half));
                mesh.add_colored_rect(r, colour(*c));
            }
            Prim::Triangles { points, colours, indices } => {
                let base = mesh.vertices.len() as u32;
                mesh.vertices.extend(points.iter().zip(colours).map(|(p, c)| egui::epaint::Vertex {
                    pos: pos(*p),
                    uv: egui::epaint::WHITE_UV,
                    color: colour(*c),
                }));
                mesh.indices.extend(indices.iter().map(|i| base + i));
            }
        }
    }
}

/// A polyline as a strip across it: transparent, opaque, transparent for hairlines (width ≤ 1.5 pixels),
/// transparent, opaque, opaque, transparent for wider strokes.
fn stroke(mesh: &mut egui::Mesh, points: &[[f32; 2]], width: f32, c: egui::Color32, feather: f32) {
    if points.len() < 2 {
        return;
    }
    let clear = egui::Color32::TRANSPARENT;
    let h = 0.5 * width;
    let profile: &[(f32, egui::Color32)] = if width <= 1.5 {
        &[(h + feather, clear), (0.0, c), (-h - feather, clear)]
    } else {
        &[(h + 0.5 * feather, clear), (h - 0.5 * feather, c), (0.5 * feather - h, c), (-h - 0.5 * feather, clear)]
    };
    let k = profile.len() as u32;
    let base = mesh.vertices.len() as u32;
    let n = points.len();
    mesh.vertices.reserve(n * profile.len());
    mesh.indices.reserve((n - 1) * 6 * (profile.len() - 1));
    let mut normal = egui::vec2(0.0, 1.0);
    for i in 0..n {
        let (a, b) = (pos(points[i.saturating_sub(1)]), pos(points[(i + 1).min(n - 1)]));
        let t = b - a;
        let l2 = t.length_sq();
        // Not `Vec2::normalized`, whose `hypot` was a twentieth of a frame of 200 combed segments.
        if l2 > 0.0 {
            let t = t / l2.sqrt();
            normal = egui::vec2(-t.y, t.x);
        }
        let p = pos(points[i]);
        mesh.vertices.extend(profile.iter().map(|(off, col)| egui::epaint::Vertex {
            pos: p + normal * *off,
            uv: egui::epaint::WHITE_UV,
            color: *col,
        }));
    }
    for i in 0..n as u32 - 1 {
        let (a, b) = (base + k * i, base + k * (i + 1));
        for j in 0..k - 1 {
            mesh.indices.extend_from_slice(&[a + j, a + j + 1, b + j, a + j + 1, b + j + 1, b + j]);
        }
    }
}

/// A filled disc: a fan of twelve triangles and a feathered rim.
fn disc(mesh: &mut egui::Mesh, centre: Pos2, r: f32, c: egui::Color32, feather: f32) {
    const N: u32 = 12;
    let base = mesh.vertices.len() as u32;
    let v = |p: Pos2, color| egui::epaint::Vertex { pos: p, uv: egui::epaint::WHITE_UV, color };
    mesh.vertices.push(v(centre, c));
    // cos and sin of k · 30°.
    const H: f32 = 0.866_025_4;
    const RIM: [[f32; 2]; N as usize] = [
        [1.0, 0.0],
        [H, 0.5],
        [0.5, H],
        [0.0, 1.0],
        [-0.5, H],
        [-H, 0.5],
        [-1.0, 0.0],
        [-H, -0.5],
        [-0.5, -H],
        [0.0, -1.0],
        [0.5, -H],
        [H, -0.5],
    ];
    for [x, y] in RIM {
        let d = egui::vec2(x, y);
        mesh.vertices.push(v(centre + d * r, c));
        mesh.vertices.push(v(centre + d * (r + feather), egui::Color32::TRANSPARENT));
    }
    for k in 0..N {
        let (i, j) = (base + 1 + 2 * k, base + 1 + 2 * ((k + 1) % N));
        mesh.add_triangle(base, i, j);
        mesh.add_triangle(i, i + 1, j);
        mesh.add_triangle(i + 1, j + 1, j);
    }
}
