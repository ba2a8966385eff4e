//! Whole surfaces as objects in the 3-D view: the surface whose shaded triangles are under the pointer
//! (the nearest one), from the meshes the view drew.

use egui::Pos2;

use super::camera::Camera;
use super::view::MeshCache;

/// The surface under `at` (the nearest along the view), if any.
pub fn surface_at(cache: &MeshCache, surfaces: usize, cam: &Camera, at: Pos2) -> Option<usize> {
    let proj = cam.projector();
    let mut best: Option<(f64, usize)> = None;
    for i in 0..surfaces {
        for m in cache.of(i) {
            let pr: Vec<_> = m.positions.iter().map(|p| proj.project(*p)).collect();
            for t in &m.triangles {
                let [a, b, c] = t.map(|k| &pr[k as usize]);
                if inside(at, [a.screen, b.screen, c.screen]) {
                    let depth = (a.depth + b.depth + c.depth) / 3.0;
                    if best.is_none_or(|(d, _)| depth < d) {
                        best = Some((depth, i));
                    }
                }
            }
        }
    }
    best.map(|(_, i)| i)
}

/// Whether `p` lies in the screen triangle (either orientation).
fn inside(p: Pos2, [a, b, c]: [[f64; 2]; 3]) -> bool {
    let (x, y) = (p.x as f64, p.y as f64);
    let side = |u: [f64; 2], v: [f64; 2]| (v[0] - u[0]) * (y - u[1]) - (v[1] - u[1]) * (x - u[0]);
    let (d1, d2, d3) = (side(a, b), side(b, c), side(c, a));
    let neg = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
    let pos = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
    !(neg && pos)
}
