//! Export of the canvas scene: SVG (vector, the primitives as paths) and PNG (rasterised on the CPU with
//! vello_cpu, so it needs no window or GPU). Both write atomically.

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

/// The scene rasterised: width × height pixels, RGBA (premultiplied), anti-aliased; strokes with the SVG
/// defaults the vector export relies on (butt caps, miter joins with limit 4), so both exports draw alike.
/// vello_cpu is egui's own rasteriser, already in every build of the editor.
pub fn raster(scene: &Scene) -> Result<vello_cpu::Pixmap, String> {
    use vello_cpu::color::AlphaColor;
    use vello_cpu::kurbo::{Affine, BezPath, Cap, Circle, Join, Rect, Shape, Stroke};
    use vello_cpu::{Pixmap, RenderContext, Resources};
    let side = |v: f32| {
        let v = v.round();
        (v.is_finite() && v <= f32::from(u16::MAX)).then(|| v.max(1.0) as u16)
    };
    let (Some(w), Some(h)) = (side(scene.size[0]), side(scene.size[1])) else {
        return Err(format!("cannot make a {}×{} image (at most 65535 pixels a side)", scene.size[0], scene.size[1]));
    };
    let colour = |c: Rgba| AlphaColor::from_rgba8(c[0], c[1], c[2], c[3]);
    let mut ctx = RenderContext::new(w, h);
    ctx.set_paint(colour(scene.background));
    ctx.fill_rect(&Rect::new(0.0, 0.0, f64::from(w), f64::from(h)));
    let [ox, oy] = scene.min;
    ctx.set_transform(Affine::translate((-f64::from(ox), -f64::from(oy))));
    let at = |q: [f32; 2]| (f64::from(q[0]), f64::from(q[1]));
    let stroke = |width: f32| Stroke::new(f64::from(width)).with_caps(Cap::Butt).with_join(Join::Miter);
    for prim in &scene.prims {
        match prim {
            Prim::Polyline { points, width, colour: c } if points.len() >= 2 => {
                let mut path = BezPath::new();
                path.move_to(at(points[0]));
                for q in &points[1..] {
                    path.line_to(at(*q));
                }
                ctx.set_paint(colour(*c));
                ctx.set_stroke(stroke(*width));
                ctx.stroke_path(&path);
            }
            Prim::Polyline { .. } => {}
            Prim::Lines { lines, width, colour: c } => {
                let mut path = BezPath::new();
                for [a, b] in lines {
                    path.move_to(at(*a));
                    path.line_to(at(*b));
                }
                ctx.set_paint(colour(*c));
                ctx.set_stroke(stroke(*width));
                ctx.stroke_path(&path);
            }
            Prim::Disc { centre, radius, colour: c } => {
                ctx.set_paint(colour(*c));
                ctx.fill_path(&Circle::new(at(*centre), f64::from(*radius)).to_path(0.05));
            }
            Prim::Triangles { points, colours, indices } => {
                for t in indices.chunks_exact(3) {
                    let q = |i: u32| at(points[i as usize]);
                    let mut path = BezPath::new();
                    path.move_to(q(t[0]));
                    path.line_to(q(t[1]));
                    path.line_to(q(t[2]));
                    path.close_path();
                    ctx.set_paint(colour(colours[t[0] as usize]));
                    ctx.fill_path(&path);
                }
            }
            Prim::Square { centre, half, colour: c } => {
                let (x, y) = at(*centre);
                let r = f64::from(*half);
                ctx.set_paint(colour(*c));
                ctx.fill_rect(&Rect::new(x - r, y - r, x + r, y + r));
            }
        }
    }
    ctx.flush();
    let mut pixmap = Pixmap::new(w, h);
    ctx.render(&mut pixmap, &mut Resources::new());
    Ok(pixmap)
}

/// Write the scene as SVG or PNG (by the extension, `.svg` or `.png`), atomically.
pub fn export(scene: &Scene, path: &Path) -> Result<(), String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let bytes = match ext.as_deref() {
        Some("svg") => svg(scene).into_bytes(),
        Some("png") => raster(scene)?.into_png().map_err(|e| format!("PNG encoding failed: {e}"))?,
        _ => return Err(format!("{}: export writes .svg or .png files", path.display())),
    };
    crate::session::storage::write(path, &bytes)
}
