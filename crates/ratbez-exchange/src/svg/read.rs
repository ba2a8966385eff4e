//! SVG import: `<path>` and the basic shapes (rect with rounded corners, circle, ellipse, line, polyline,
//! polygon), through the `transform`s of their groups (affine maps act on control points, weights kept,
//! so arcs stay exact), then y flipped (y_doc = −y_svg) so the drawing looks as in a browser. Lengths are
//! SVG user units, unchanged. A shape's name is its `id` (numbered per subpath), else `<tag> k`.

use glam::{DAffine2, DVec2, DVec3};
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::Document;

use super::path::parse_path;
use crate::build::{Builder, ImportReport};
use crate::error::{ExchangeError, Result};

/// Elements that draw nothing of their own or hold no geometry.
const SILENT: &[&str] = &["svg", "g", "defs", "title", "desc", "metadata", "style", "namedview", "a"];

/// Parse a `transform` attribute (matrix, translate, scale, rotate, skewX, skewY; composed left to right).
pub fn parse_transform(s: &str) -> Result<DAffine2> {
    let bad = |r: String| ExchangeError::entity("SVG transform", r);
    let mut m = DAffine2::IDENTITY;
    let mut rest = s.trim();
    while !rest.is_empty() {
        let open = rest.find('(').ok_or_else(|| bad(format!("'{}' has no '('", rest.escape_debug())))?;
        let close = rest.find(')').ok_or_else(|| bad(format!("'{}' has no ')'", rest.escape_debug())))?;
        let name = rest[..open].trim().trim_start_matches(',').trim();
        let args: Vec<f64> = rest[open + 1..close]
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|a| !a.is_empty())
            .map(|a| {
                a.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| bad(format!("'{a}' is not a number")))
            })
            .collect::<Result<_>>()?;
        let arg = |k: usize, d: f64| args.get(k).copied().unwrap_or(d);
        let t = match (name, args.len()) {
            ("matrix", 6) => DAffine2::from_cols_array(&[args[0], args[1], args[2], args[3], args[4], args[5]]),
            ("translate", 1 | 2) => DAffine2::from_translation(DVec2::new(arg(0, 0.0), arg(1, 0.0))),
            ("scale", 1 | 2) => DAffine2::from_scale(DVec2::new(arg(0, 1.0), arg(1, arg(0, 1.0)))),
            ("rotate", 1 | 3) => {
                let c = DVec2::new(arg(1, 0.0), arg(2, 0.0));
                DAffine2::from_translation(c)
                    * DAffine2::from_angle(arg(0, 0.0).to_radians())
                    * DAffine2::from_translation(-c)
            }
            ("skewX", 1) => DAffine2::from_cols_array(&[1.0, 0.0, arg(0, 0.0).to_radians().tan(), 1.0, 0.0, 0.0]),
            ("skewY", 1) => DAffine2::from_cols_array(&[1.0, arg(0, 0.0).to_radians().tan(), 0.0, 1.0, 0.0, 0.0]),
            _ => return Err(bad(format!("{name} with {} numbers is not a transform", args.len()))),
        };
        m *= t;
        rest = rest[close + 1..].trim_start_matches([',', ' ', '\n', '\t', '\r']);
    }
    Ok(m)
}

/// A number attribute (user units; a `px` suffix allowed), default 0.
fn length(node: &roxmltree::Node, name: &str, what: &str) -> Result<f64> {
    match node.attribute(name) {
        None => Ok(0.0),
        Some(v) => v.trim().trim_end_matches("px").parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
            ExchangeError::entity(what, format!("{name}=\"{}\" is not a length in user units", v.escape_debug()))
        }),
    }
}

/// The path data of a basic shape (SVG 1.1 §9: each shape is defined as an equivalent path).
fn shape_path(node: &roxmltree::Node, what: &str) -> Result<Option<String>> {
    let l = |n: &str| length(node, n, what);
    Ok(Some(match node.tag_name().name() {
        "path" => node.attribute("d").unwrap_or("").to_string(),
        "line" => format!("M{} {} L{} {}", l("x1")?, l("y1")?, l("x2")?, l("y2")?),
        "ellipse" | "circle" => {
            let (cx, cy) = (l("cx")?, l("cy")?);
            let (rx, ry) = if node.tag_name().name() == "circle" { (l("r")?, l("r")?) } else { (l("rx")?, l("ry")?) };
            if rx <= 0.0 || ry <= 0.0 {
                return Ok(None);
            }
            format!("M{} {cy} A{rx} {ry} 0 0 1 {cx} {} A{rx} {ry} 0 0 1 {} {cy} A{rx} {ry} 0 0 1 {cx} {} A{rx} {ry} 0 0 1 {} {cy} Z", cx + rx, cy + ry, cx - rx, cy - ry, cx + rx)
        }
        "rect" => {
            let (x, y, w, h) = (l("x")?, l("y")?, l("width")?, l("height")?);
            if w <= 0.0 || h <= 0.0 {
                return Ok(None);
            }
            // rx, ry: one defaults to the other, each at most half the side (§9.2).
            let (mut rx, mut ry) = (
                node.attribute("rx").map(|_| l("rx")).transpose()?,
                node.attribute("ry").map(|_| l("ry")).transpose()?,
            );
            if rx.is_none() {
                rx = ry;
            }
            if ry.is_none() {
                ry = rx;
            }
            let (rx, ry) = (rx.unwrap_or(0.0).clamp(0.0, w / 2.0), ry.unwrap_or(0.0).clamp(0.0, h / 2.0));
            if rx == 0.0 || ry == 0.0 {
                format!("M{x} {y} H{} V{} H{x} Z", x + w, y + h)
            } else {
                let a = |ex: f64, ey: f64| format!("A{rx} {ry} 0 0 1 {ex} {ey}");
                format!(
                    "M{} {y} H{} {} V{} {} H{} {} V{} {} Z",
                    x + rx,
                    x + w - rx,
                    a(x + w, y + ry),
                    y + h - ry,
                    a(x + w - rx, y + h),
                    x + rx,
                    a(x, y + h - ry),
                    y + ry,
                    a(x + rx, y)
                )
            }
        }
        "polyline" | "polygon" => {
            let pts = node.attribute("points").unwrap_or("").trim().to_string();
            if pts.is_empty() {
                return Ok(None);
            }
            format!("M{pts}{}", if node.tag_name().name() == "polygon" { " Z" } else { "" })
        }
        _ => return Ok(None),
    }))
}

/// Read an SVG file into a document.
pub fn read_svg(bytes: &[u8]) -> Result<(Document, ImportReport)> {
    let text =
        std::str::from_utf8(bytes).map_err(|e| ExchangeError::syntax("SVG", 1, format!("not UTF-8 text: {e}")))?;
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    let tree = roxmltree::Document::parse_with_options(text, opts)
        .map_err(|e| ExchangeError::syntax("SVG", e.pos().row as usize, e.to_string()))?;
    if tree.root_element().tag_name().name() != "svg" {
        return Err(ExchangeError::syntax(
            "SVG",
            1,
            format!("the root element is <{}>, not <svg>", tree.root_element().tag_name().name()),
        ));
    }
    let mut b = Builder::new("SVG");
    b.report.unit = "SVG user unit".into();
    let flip = DAffine2::from_scale(DVec2::new(1.0, -1.0));
    walk(&tree, tree.root_element(), flip, &mut b, &mut Walk { count: 0, uses: 0 })?;
    b.finish()
}

/// The SVG namespace; elements of any other (Inkscape's `sodipodi:namedview`, RDF metadata) draw nothing.
const SVG_NS: &str = "http://www.w3.org/2000/svg";

/// What the walk over the tree carries: the shapes counted so far (for names) and how many `<use>`
/// references it is inside (a reference cycle stops at [`MAX_USE_DEPTH`]).
struct Walk {
    count: usize,
    uses: usize,
}

/// The layer of a shape: its innermost enclosing `<g>`'s Inkscape label, else that group's id.
fn layer_of(node: roxmltree::Node) -> Option<String> {
    const INKSCAPE: &str = "http://www.inkscape.org/namespaces/inkscape";
    let g = node.ancestors().skip(1).find(|a| a.tag_name().name() == "g")?;
    g.attribute((INKSCAPE, "label")).or_else(|| g.attribute("id")).map(str::to_string)
}

/// `<use>` references followed inside one another at most.
const MAX_USE_DEPTH: usize = 16;

fn walk(
    tree: &roxmltree::Document,
    node: roxmltree::Node,
    parent: DAffine2,
    b: &mut Builder,
    w: &mut Walk,
) -> Result<()> {
    let tag = node.tag_name().name();
    if node.tag_name().namespace().is_some_and(|ns| ns != SVG_NS) || tag == "metadata" {
        return Ok(());
    }
    let line = tree.text_pos_at(node.range().start).row as usize;
    let what = format!("SVG <{tag}> at line {line}");
    let m = match node.attribute("transform").map(parse_transform) {
        Some(Ok(t)) => parent * t,
        Some(Err(e)) => {
            // Where its transform cannot be read, nothing inside the element can be placed.
            b.skip(what, format!("not read, nor anything inside it: its transform: {e}"));
            return Ok(());
        }
        None => parent,
    };
    if tag == "use" {
        use_element(tree, node, m, b, w, &what);
        return Ok(());
    }
    if matches!(tag, "defs" | "clipPath" | "mask" | "symbol" | "marker" | "pattern") {
        // Not drawn where they stand; a font's glyphs are read as curves wherever it is.
        for font in node.descendants().filter(|n| n.tag_name().name() == "font") {
            font_glyphs(tree, font, b);
        }
        return Ok(());
    }
    if tag == "font" {
        font_glyphs(tree, node, b);
        return Ok(());
    }
    match shape_path(&node, &what) {
        Ok(Some(d)) => match shape_curves(&d, m, &what) {
            Ok(curves) => {
                // The name: a <title> child (ratbez writes the full name there), else the id.
                let title =
                    node.children().find(|c| c.tag_name().name() == "title").and_then(|t| t.text()).map(str::to_string);
                let base = title.or_else(|| node.attribute("id").map(str::to_string));
                let layer = layer_of(node);
                for (k, segs) in curves.into_iter().enumerate() {
                    w.count += 1;
                    let name = match (&base, k) {
                        (Some(id), 0) => id.clone(),
                        (Some(id), k) => format!("{id} {}", k + 1),
                        (None, _) => format!("{tag} {}", w.count),
                    };
                    b.curve(name, segs);
                    if let Some(l) = &layer {
                        b.on_layer(l.clone());
                    }
                }
            }
            Err(e) => b.skip(what.clone(), format!("not read: {e}")),
        },
        Err(e) => b.skip(what.clone(), format!("not read: {e}")),
        Ok(None)
            if node.is_element()
                && !SILENT.contains(&tag)
                && node.children().all(|c| !c.is_element())
                && !tag.is_empty() =>
        {
            if !matches!(tag, "circle" | "ellipse" | "rect" | "polyline" | "polygon") {
                b.skip(what.clone(), "not a path or basic shape (text, images and the like have no curves)");
            } else {
                b.skip(what.clone(), "an empty shape (zero size or no points)");
            }
        }
        Ok(None) => {}
    }
    for c in node.children().filter(|c| c.is_element()) {
        walk(tree, c, m, b, w)?;
    }
    Ok(())
}

/// A `<use>`: the element it refers to (`href` or `xlink:href`, `#id`) drawn where it stands, moved by the
/// use's `x`, `y` and placed by `m`; a `<symbol>`'s children likewise. What cannot be drawn is named.
fn use_element(
    tree: &roxmltree::Document,
    node: roxmltree::Node,
    m: DAffine2,
    b: &mut Builder,
    w: &mut Walk,
    what: &str,
) {
    let href = node.attribute(("http://www.w3.org/1999/xlink", "href")).or_else(|| node.attribute("href"));
    let Some(id) = href.and_then(|h| h.strip_prefix('#')) else {
        return b.skip(what, "a <use> without a reference to an element of this file (#id)");
    };
    let Some(target) = tree.descendants().find(|n| n.attribute("id") == Some(id)) else {
        return b.skip(what, format!("refers to #{id}, which is not in the file"));
    };
    if w.uses >= MAX_USE_DEPTH {
        return b.skip(what, format!("<use> references nested deeper than {MAX_USE_DEPTH} (a cycle?)"));
    }
    let offset = |a: &str| node.attribute(a).and_then(|v| v.trim().parse::<f64>().ok()).unwrap_or(0.0);
    let m = m * DAffine2::from_translation(DVec2::new(offset("x"), offset("y")));
    w.uses += 1;
    let drawn = if target.tag_name().name() == "symbol" {
        if target.attribute("viewBox").is_some() {
            b.skip(what, format!("refers to <symbol id=\"{id}\"> with a viewBox, whose scaling ratbez does not apply"));
            Ok(())
        } else {
            target.children().filter(|c| c.is_element()).try_for_each(|c| walk(tree, c, m, b, w))
        }
    } else {
        walk(tree, target, m, b, w)
    };
    w.uses -= 1;
    if let Err(e) = drawn {
        b.skip(what, format!("not read: {e}"));
    }
}

/// The glyphs of an SVG font (`<glyph d=…>`, `<missing-glyph>`) as curves in a row along x, each advanced by
/// its `horiz-adv-x` (the font's by default), in the font's own coordinates (y up, as glyphs are drawn);
/// one curve per contour, named by the glyph's unicode and name.
fn font_glyphs(tree: &roxmltree::Document, font: roxmltree::Node, b: &mut Builder) {
    let number = |n: &roxmltree::Node, a: &str| n.attribute(a).and_then(|v| v.trim().parse::<f64>().ok());
    let default_advance = number(&font, "horiz-adv-x").unwrap_or(0.0);
    let mut x = 0.0;
    for glyph in font.children().filter(|c| matches!(c.tag_name().name(), "glyph" | "missing-glyph")) {
        let unicode = glyph.attribute("unicode").unwrap_or("");
        let name = match (glyph.tag_name().name(), glyph.attribute("glyph-name")) {
            ("missing-glyph", _) => "missing-glyph".to_string(),
            (_, Some(n)) => format!("glyph {unicode:?} {n}"),
            (_, None) => format!("glyph {unicode:?}"),
        };
        let line = tree.text_pos_at(glyph.range().start).row as usize;
        let what = format!("SVG <{}> {name} at line {line}", glyph.tag_name().name());
        let place = DAffine2::from_translation(DVec2::new(x, 0.0));
        x += number(&glyph, "horiz-adv-x").unwrap_or(default_advance);
        let Some(d) = glyph.attribute("d").filter(|d| !d.trim().is_empty()) else { continue };
        match shape_curves(d, place, &what) {
            Ok(curves) => {
                let many = curves.len() > 1;
                for (k, segs) in curves.into_iter().enumerate() {
                    b.curve(if many { format!("{name} {}", k + 1) } else { name.clone() }, segs);
                }
            }
            Err(e) => b.skip(what, format!("not read: {e}")),
        }
    }
}

/// The curves of a shape's path data `d`, one per subpath, placed by `m`; an error (bad path data, a
/// placement out of range) names the element.
fn shape_curves(d: &str, m: glam::DAffine2, what: &str) -> Result<Vec<Vec<RationalBezier>>> {
    let subpaths = parse_path(d).map_err(|e| ExchangeError::entity(what, e.to_string()))?;
    subpaths.iter().map(|sp| sp.segments.iter().map(|s| moved(s, m, what)).collect::<Result<Vec<_>>>()).collect()
}

/// A segment through the affine map `m` (control points; weights unchanged).
fn moved(s: &RationalBezier, m: DAffine2, what: &str) -> Result<RationalBezier> {
    let pts = s.points().iter().map(|p| m.transform_point2(p.truncate()).extend(0.0)).collect::<Vec<DVec3>>();
    RationalBezier::with_interval(pts, s.weights().to_vec(), s.interval())
        .map_err(|e| ExchangeError::entity(what, e.to_string()))
}
