//! Export of the canvas scene: SVG (vector, the primitives as paths) and PNG (rasterised with tiny-skia, so
//! it needs no window or GPU). Both write atomically.

use std::fmt::Write as _;
use std::path::Path;

use super::{Prim, Rgba, Scene};

fn css(c: Rgba) -> String {
    format!("rgb({},{},{})", c[0], c[1], c[2])
}

/// The scene as an SVG document, in the scene's pixel coordinates (origin at its top-left corner).
pub fn svg(scene: &Scene) -> String {
    let [ox, oy] = scene.min;
    let p = |q: [f32; 2]| format!("{:.2},{:.2}", q[0] - ox, q[1] - oy);
    let mut s = String::new();
    let [w, h] = scene.size;
    let _ = writeln!(s, r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#);
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="{}"/>"#, css(scene.background));
    for prim in &scene.prims {
        let _ = match prim {
            Prim::Polyline { points, width, colour } if points.len() >= 2 => writeln!(
                s,
                r#"<polyline fill="none" stroke="{}" stroke-width="{width}" points="{}"/>"#,
                css(*colour),
                points.iter().map(|q| p(*q)).collect::<Vec<_>>().join(" ")
            ),
            Prim::Polyline { .. } => Ok(()),
            Prim::Lines { lines, width, colour } if !lines.is_empty() => writeln!(
                s,
                r#"<path fill="none" stroke="{}" stroke-width="{width}" d="{}"/>"#,
                css(*colour),
                lines.iter().map(|[a, b]| format!("M{}L{}", p(*a), p(*b))).collect::<String>()
            ),
            Prim::Lines { .. } => Ok(()),
            Prim::Disc { centre, radius, colour } => writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="{radius}" fill="{}"/>"#,
                centre[0] - ox,
                centre[1] - oy,
                css(*colour)
            ),
            Prim::Triangles { points, colours, indices } => indices.chunks_exact(3).try_for_each(|t| {
                let c = colours[t[0] as usize];
                writeln!(
                    s,
                    r#"<polygon fill="{}" points="{} {} {}"/>"#,
                    css(c),
                    p(points[t[0] as usize]),
                    p(points[t[1] as usize]),
                    p(points[t[2] as usize])
                )
            }),
            Prim::Square { centre, half, colour } => writeln!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="{}" height="{}" fill="{}"/>"#,
                centre[0] - ox - half,
                centre[1] - oy - half,
                2.0 * half,
                2.0 * half,
                css(*colour)
            ),
        };
    }
    s.push_str("</svg>\n");
    s
}

/// The scene rasterised: width × height pixels, RGBA.
pub fn raster(scene: &Scene) -> Result<tiny_skia::Pixmap, String> {
    use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};
    let (w, h) = (scene.size[0].round().max(1.0) as u32, scene.size[1].round().max(1.0) as u32);
    let mut pm = Pixmap::new(w, h).ok_or_else(|| format!("cannot make a {w}×{h} image"))?;
    let c = |c: Rgba| Color::from_rgba8(c[0], c[1], c[2], c[3]);
    pm.fill(c(scene.background));
    let [ox, oy] = scene.min;
    let shift = Transform::from_translate(-ox, -oy);
    let paint = |col: Rgba| {
        let mut p = Paint::default();
        p.set_color(c(col));
        p.anti_alias = true;
        p
    };
    for prim in &scene.prims {
        match prim {
            Prim::Polyline { points, width, colour } => {
                let mut pb = PathBuilder::new();
                for (k, q) in points.iter().enumerate() {
                    if k == 0 {
                        pb.move_to(q[0], q[1]);
                    } else {
                        pb.line_to(q[0], q[1]);
                    }
                }
                if let Some(path) = pb.finish() {
                    pm.stroke_path(&path, &paint(*colour), &Stroke { width: *width, ..Stroke::default() }, shift, None);
                }
            }
            Prim::Lines { lines, width, colour } => {
                let mut pb = PathBuilder::new();
                for [a, b] in lines {
                    pb.move_to(a[0], a[1]);
                    pb.line_to(b[0], b[1]);
                }
                if let Some(path) = pb.finish() {
                    pm.stroke_path(&path, &paint(*colour), &Stroke { width: *width, ..Stroke::default() }, shift, None);
                }
            }
            Prim::Disc { centre, radius, colour } => {
                if let Some(path) = PathBuilder::from_circle(centre[0], centre[1], *radius) {
                    pm.fill_path(&path, &paint(*colour), FillRule::Winding, shift, None);
                }
            }
            Prim::Triangles { points, colours, indices } => {
                for t in indices.chunks_exact(3) {
                    let mut pb = PathBuilder::new();
                    let q = |i: u32| points[i as usize];
                    pb.move_to(q(t[0])[0], q(t[0])[1]);
                    pb.line_to(q(t[1])[0], q(t[1])[1]);
                    pb.line_to(q(t[2])[0], q(t[2])[1]);
                    pb.close();
                    if let Some(path) = pb.finish() {
                        pm.fill_path(&path, &paint(colours[t[0] as usize]), FillRule::Winding, shift, None);
                    }
                }
            }
            Prim::Square { centre, half, colour } => {
                if let Some(r) = Rect::from_xywh(centre[0] - half, centre[1] - half, 2.0 * half, 2.0 * half) {
                    pm.fill_rect(r, &paint(*colour), shift, None);
                }
            }
        }
    }
    Ok(pm)
}

/// Write the scene as SVG or PNG (by the extension, `.svg` or `.png`), atomically.
pub fn export(scene: &Scene, path: &Path) -> Result<(), String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let bytes = match ext.as_deref() {
        Some("svg") => svg(scene).into_bytes(),
        Some("png") => raster(scene)?.encode_png().map_err(|e| format!("PNG encoding failed: {e}"))?,
        _ => return Err(format!("{}: export writes .svg or .png files", path.display())),
    };
    crate::session::storage::write(path, &bytes)
}
