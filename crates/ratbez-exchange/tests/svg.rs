//! SVG: the hand-written Inkscape-style fixture against values worked out by hand, export → import
//! round trips (exact where SVG holds the segment, within the stated bound where it does not).

use glam::{DVec2, DVec3};
use ratbez_core::assert_near;
use ratbez_core::curve::{CompositeCurve, ParamCurve, RationalBezier};
use ratbez_core::document::{CurveDoc, Document, SegmentDoc};
use ratbez_exchange::{export, export_with, import, ExportOptions, Format};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures");

fn samples(c: &CompositeCurve) -> Vec<DVec3> {
    c.segments().iter().flat_map(|s| (0..=20).map(move |k| s.eval(k as f64 / 20.0))).collect()
}

/// Document coordinates of an SVG point of the fixture's layer (translate(100, 0), then y flipped).
fn doc(x: f64, y: f64) -> DVec3 {
    DVec3::new(x + 100.0, -y, 0.0)
}

#[test]
fn the_inkscape_style_fixture_reads_as_worked_out_by_hand() {
    let bytes = std::fs::read(format!("{FIXTURES}/inkscape-style.svg")).unwrap();
    let (d, report) = import(&bytes, Format::Svg).unwrap();
    let names: Vec<&str> = d.curves.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        ["outline", "quads", "semicircle", "tilted", "circle", "rounded", "ellipse", "line", "zigzag", "triangle"]
    );
    assert_eq!(report.skipped.len(), 1, "the text element, named: {:?}", report.skipped);
    assert!(report.skipped[0].entity.contains("<text>"));
    let c = |i: usize| d.composite(i).unwrap();
    let pts = |i: usize, k: usize| c(i).segments()[k].points().to_vec();

    // m 10,10 h 20 v 10 c 0,5 -5,10 -10,10 s -10,-5 -10,-10 z: the smooth cubic's first control point is
    // the reflection (15, 30) of (25, 30) about (20, 30).
    assert!(d.curves[0].closed);
    assert_near!(pts(0, 0), vec![doc(10.0, 10.0), doc(30.0, 10.0)], 1e-12);
    assert_near!(pts(0, 1), vec![doc(30.0, 10.0), doc(30.0, 20.0)], 1e-12);
    assert_near!(pts(0, 2), vec![doc(30.0, 20.0), doc(30.0, 25.0), doc(25.0, 30.0), doc(20.0, 30.0)], 1e-12);
    assert_near!(pts(0, 3), vec![doc(20.0, 30.0), doc(15.0, 30.0), doc(10.0, 25.0), doc(10.0, 20.0)], 1e-12);
    assert_near!(pts(0, 4), vec![doc(10.0, 20.0), doc(10.0, 10.0)], 1e-12);
    // T reflects (10, 40) about (20, 50): (30, 60).
    assert_near!(pts(1, 1), vec![doc(20.0, 50.0), doc(30.0, 60.0), doc(40.0, 50.0)], 1e-12);

    // Two arcs of radius 5 on chords of 5 (60° each), sweep 1: angle increasing in SVG's y-down space, so
    // the first runs over the top of the circle centred at (2.5, 80 + 5 sin 60°).
    let center = doc(2.5, 80.0 + 5.0 * 60f64.to_radians().sin());
    let semi = c(2);
    let first = &semi.segments()[..semi.segments().len() / 2];
    for p in first.iter().flat_map(|s| (0..=10).map(move |k| s.eval(k as f64 / 10.0))) {
        assert_near!(p.distance(center), 5.0, 1e-12);
    }
    let [a, b] = [first[0].interval()[0], first.last().unwrap().interval()[1]];
    assert_near!(
        semi.eval(0.5 * (a + b)).unwrap(),
        center + DVec3::new(0.0, 5.0, 0.0),
        1e-12,
        "the top of the first arc"
    );
    assert_near!(semi.segments().last().unwrap().eval(1.0), doc(10.0, 80.0), 1e-12);

    // A 20 10 30 1 0: on the ellipse of semi-axes 20, 10 turned by 30° through both ends; of the two such
    // ellipses (unit circles after x ↦ diag(1/20, 1/10) R(−30°) x) the large flag takes the arc over π.
    let (p0, p1) = (DVec2::new(100.0, -100.0), DVec2::new(130.0, -110.0));
    // In document space the flip turns the rotation to −30°.
    let rot = |v: DVec2| DVec2::from_angle(30f64.to_radians()).rotate(v);
    let to_unit = |v: DVec2| {
        let r = rot(v);
        DVec2::new(r.x / 20.0, r.y / 10.0)
    };
    let (u0, u1) = (to_unit(p0), to_unit(p1));
    let (m, h) = ((u0 + u1) * 0.5, (u1 - u0) * 0.5);
    let off = h.perp().normalize() * (1.0 - h.length_squared()).sqrt();
    let tilted = c(3);
    let on = |cu: DVec2| samples(&tilted).iter().all(|q| ((to_unit(q.truncate()) - cu).length() - 1.0).abs() < 1e-12);
    assert!(on(m + off) || on(m - off), "the tilted arc lies on one of the two ellipses");
    let span = tilted.domain()[1] - tilted.domain()[0];
    assert!(span > std::f64::consts::PI, "large arc: {span}");

    // circle cx 10 cy −20 r 5 under translate(100,0) · scale 2 · rotate(90): centre (140, 20) in SVG,
    // radius 10, starting at (cx + r, cy) ↦ (140, 30).
    assert!(d.curves[4].closed);
    for p in samples(&c(4)) {
        assert_near!(p.distance(doc(40.0, 20.0)), 10.0, 1e-12);
    }
    assert_near!(pts(4, 0)[0], doc(40.0, 30.0), 1e-12);
    // rect 40 × 20 at (0, 130), corner radius 5: inside its box, touching each side.
    let r = samples(&c(5));
    let (lo, hi) = r
        .iter()
        .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(a, b), p| (a.min(*p), b.max(*p)));
    assert_near!(lo, DVec3::new(100.0, -150.0, 0.0), 1e-12);
    assert_near!(hi, DVec3::new(140.0, -130.0, 0.0), 1e-12);
    assert_eq!(c(5).segments().len(), 8);
    for p in samples(&c(6)) {
        assert_near!(((p.x - 150.0) / 8.0).powi(2) + ((p.y + 60.0) / 3.0).powi(2), 1.0, 1e-12);
    }
    assert_near!(pts(7, 0), vec![doc(0.0, 160.0), doc(10.0, 170.0)], 1e-12);
    assert_eq!((c(8).segments().len(), d.curves[8].closed), (2, false));
    assert_eq!((c(9).segments().len(), d.curves[9].closed), (3, true));
}

fn segment(points: &[[f64; 2]], weights: &[f64]) -> SegmentDoc {
    SegmentDoc { points: points.iter().map(|p| p.to_vec()).collect(), weights: weights.to_vec(), interval: None }
}

/// A curve of every kind SVG treats differently: a line, a quadratic, a cubic, an elliptic rational
/// quadratic with weights not in standard form, a rational cubic and a polynomial quartic.
fn mixed() -> Document {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let segs = vec![
        segment(&[[0.0, 0.0], [2.0, 0.5]], &[1.0, 1.0]),
        segment(&[[2.0, 0.5], [3.0, 2.0], [4.0, 0.5]], &[1.0, 1.0, 1.0]),
        segment(&[[4.0, 0.5], [5.0, -1.0], [6.0, 2.0], [7.0, 0.0]], &[1.0, 1.0, 1.0, 1.0]),
        // A quarter of the circle of radius 2 about (7, 2), weights scaled by 3 and reweighted.
        segment(&[[7.0, 0.0], [9.0, 0.0], [9.0, 2.0]], &[3.0 * 0.5, 3.0 * h, 3.0 * 2.0]),
        segment(&[[9.0, 2.0], [9.0, 4.0], [7.0, 5.0], [5.0, 4.0]], &[1.0, 2.5, 0.4, 1.0]),
        segment(&[[5.0, 4.0], [4.0, 3.0], [3.0, 5.0], [1.0, 3.0], [0.0, 4.0]], &[1.0; 5]),
    ];
    Document {
        ratbez: 1,
        curves: vec![CurveDoc {
            name: "mixed <&> \"kinds\"".into(),
            closed: false,
            segments: segs,
            bspline: None,
            fairing: None,
            layer: None,
        }],
        surfaces: Vec::new(),
    }
}

/// The largest distance from `a`'s samples to `b` (dense sampling of b, then golden-section refinement).
fn hausdorff_one_way(a: &CompositeCurve, b: &CompositeCurve) -> f64 {
    let dist = |q: DVec3| -> f64 {
        let mut best = f64::INFINITY;
        for s in b.segments() {
            let d = |t: f64| s.eval(t.clamp(0.0, 1.0)).distance(q);
            let k = (0..=200).min_by(|&x, &y| d(x as f64 / 200.0).total_cmp(&d(y as f64 / 200.0))).unwrap();
            let (mut lo, mut hi) = (((k as f64 - 1.0) / 200.0).max(0.0), ((k as f64 + 1.0) / 200.0).min(1.0));
            for _ in 0..80 {
                let (x, y) = (hi - 0.618 * (hi - lo), lo + 0.618 * (hi - lo));
                if d(x) < d(y) {
                    hi = y;
                } else {
                    lo = x;
                }
            }
            best = best.min(d(0.5 * (lo + hi)));
        }
        best
    };
    samples(a).into_iter().map(dist).fold(0.0, f64::max)
}

#[test]
fn svg_round_trip_is_exact_where_svg_holds_the_segment_and_within_the_bound_elsewhere() {
    let d = mixed();
    let out = export(&d, Format::Svg, "x.svg").unwrap();
    let text = String::from_utf8(out.bytes.clone()).unwrap();
    assert!(text.contains("guaranteed bound"), "{text}");
    assert!(text.contains(" A"), "the elliptic quadratic is an arc: {text}");
    let (back, _) = import(&out.bytes, Format::Svg).unwrap();
    assert_eq!(back.curves[0].name, d.curves[0].name, "the name travels in <title>");
    let (a, b) = (d.composite(0).unwrap(), back.composite(0).unwrap());
    // The polynomial line, quadratic and cubic come back point for point.
    for k in 0..3 {
        assert_near!(a.segments()[k].points().to_vec(), b.segments()[k].points().to_vec(), 1e-12, "segment {k}");
    }
    // The arc: the same points of the same circle.
    let arc = CompositeCurve::new(vec![a.segments()[3].clone()], false).unwrap();
    let back_arc = CompositeCurve::new(vec![b.segments()[3].clone()], false).unwrap();
    assert!(hausdorff_one_way(&arc, &back_arc) < 1e-12 && hausdorff_one_way(&back_arc, &arc) < 1e-12);
    // The rest: within the tolerance (1e-4 of the drawing's size), both ways.
    let size = (DVec2::new(9.0, 5.0) - DVec2::new(0.0, -1.0)).length();
    let gap = hausdorff_one_way(&a, &b).max(hausdorff_one_way(&b, &a));
    assert!(gap <= 1e-4 * size, "{gap} > {}", 1e-4 * size);
    assert!(gap > 1e-9, "the rational cubic and the quartic are approximated, not exact");
    // A tighter tolerance is kept too.
    let fine = export_with(&d, Format::Svg, "x.svg", &ExportOptions { tolerance: 1e-8 }).unwrap();
    let (fine, _) = import(&fine.bytes, Format::Svg).unwrap();
    let f = fine.composite(0).unwrap();
    let (g1, g2) = (hausdorff_one_way(&a, &f), hausdorff_one_way(&f, &a));
    assert!(g1.max(g2) <= 1e-8 * size, "{g1} {g2}");
}

#[test]
fn the_approximation_bound_holds_on_random_rational_segments() {
    let mut seed = 12345u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..40 {
        let n = 2 + (rnd() * 5.0) as usize;
        let pts = (0..=n).map(|_| DVec3::new(rnd() * 4.0, rnd() * 4.0, 0.0)).collect();
        let w = (0..=n).map(|_| 0.2 + rnd() * 3.0).collect();
        let s = RationalBezier::new(pts, w).unwrap();
        let tol = 1e-3;
        let (pieces, bound) = ratbez_exchange::svg::cubics(&s, tol).unwrap();
        assert!(bound <= tol);
        // The bound is on the distance at equal parameters, the stronger statement: check it there.
        let mut worst = 0.0f64;
        for (q, [t0, t1]) in &pieces {
            for m in 0..=50 {
                let t = m as f64 / 50.0;
                let mt = 1.0 - t;
                let c = q[0] * mt.powi(3) + q[1] * (3.0 * mt * mt * t) + q[2] * (3.0 * mt * t * t) + q[3] * t.powi(3);
                let x = s.eval(t0 + t * (t1 - t0));
                worst = worst.max(x.distance(DVec3::new(c.x, -c.y, 0.0)));
            }
        }
        assert!(worst <= bound * (1.0 + 1e-9) + 1e-15, "measured {worst} above the bound {bound}");
    }
}

#[test]
fn bad_path_data_skips_the_path_naming_the_place_and_keeps_the_rest() {
    for (d, needle) in [
        ("M 0 0 L 1 1 Z 5", "after Z"),
        ("L 1 1", "moveto"),
        ("M 0 0 L 1", "number"),
        ("M 0 0 A 1 1 0 2 0 1 1", "arc flag"),
        ("M0 0 Q", "number"),
    ] {
        let svg = format!("<svg xmlns='http://www.w3.org/2000/svg'><path d='{d}'/><path d='M 0 0 L 1 1'/></svg>");
        let (doc, report) = import(svg.as_bytes(), Format::Svg).unwrap();
        assert_eq!(doc.curves.len(), 1, "{d}: the good path is read");
        let skipped: Vec<String> = report.skipped.iter().map(|s| format!("{}: {}", s.entity, s.reason)).collect();
        assert!(skipped.len() == 1 && skipped[0].contains(needle) && skipped[0].contains("<path>"), "{d}: {skipped:?}");
    }
    // A transform that cannot be read leaves out its element and everything inside it, named.
    let svg = "<svg xmlns='http://www.w3.org/2000/svg'><g transform='rotate(x)'><path d='M 0 0 L 1 1'/></g></svg>";
    let (doc, report) = import(svg.as_bytes(), Format::Svg).unwrap();
    assert!(doc.curves.is_empty());
    assert!(
        report.skipped[0].entity.contains("<g>") && report.skipped[0].reason.contains("transform"),
        "{:?}",
        report.skipped
    );
}

/// `<use>` draws what it refers to where it stands (moved by its x, y and its transform), a `<symbol>`'s
/// children too; Inkscape's and RDF metadata draw nothing and are not reported; an SVG font's glyphs are
/// curves named by their unicode and glyph name, laid out by their advances.
#[test]
fn uses_symbols_fonts_and_metadata_read_as_a_browser_draws_them() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"
     xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"
     xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">
  <metadata><rdf:RDF><rdf:Description about="x"/></rdf:RDF></metadata>
  <sodipodi:namedview pagecolor="#ffffff"/>
  <defs>
    <path id="dash" d="M 0 0 L 1 0"/>
    <symbol id="tick"><path d="M 0 0 L 0 2"/></symbol>
    <font horiz-adv-x="10">
      <glyph unicode="l" glyph-name="ell" d="M 1 0 L 1 7"/>
      <glyph unicode=" " glyph-name="space"/>
      <glyph unicode="v" glyph-name="vee" horiz-adv-x="6" d="M 0 5 L 3 0 L 6 5"/>
    </font>
  </defs>
  <use xlink:href="#dash" x="5" y="1"/>
  <use href="#tick" transform="translate(2 0)"/>
  <use href="#nowhere"/>
</svg>"##;
    let (doc, report) = import(svg.as_bytes(), Format::Svg).unwrap();
    let names: Vec<&str> = doc.curves.iter().map(|c| c.name.as_str()).collect();
    // The glyphs (in <defs>) come first, then the two uses; the space draws nothing.
    assert_eq!(names.len(), 4, "{names:?}");
    assert_eq!(names[..3], ["glyph \"l\" ell", "glyph \"v\" vee", "dash"]);
    let first = |name: &str| doc.curves.iter().find(|c| c.name == name).unwrap().segments[0].points.clone();
    // Glyphs in the font's coordinates (y up), the second after the first's and the space's advances.
    assert_eq!(first("glyph \"l\" ell"), [vec![1.0, 0.0, 0.0], vec![1.0, 7.0, 0.0]]);
    assert_eq!(first("glyph \"v\" vee")[0], [20.0, 5.0, 0.0]);
    // The used path at x = 5, y = 1 (y flipped as every SVG drawing is).
    assert_eq!(first("dash"), [vec![5.0, -1.0, 0.0], vec![6.0, -1.0, 0.0]]);
    // The symbol's path moved by the use's transform.
    let tick = &doc.curves[3].segments[0].points;
    assert_eq!(tick, &[vec![2.0, 0.0, 0.0], vec![2.0, -2.0, 0.0]]);
    let skipped: Vec<String> = report.skipped.iter().map(|s| format!("{}: {}", s.entity, s.reason)).collect();
    assert!(skipped.len() == 1 && skipped[0].contains("#nowhere"), "{skipped:?}");
}

/// Layers go through SVG as groups: an Inkscape layer (`<g inkscape:groupmode="layer" inkscape:label>`) or
/// a group's id is the layer of the curves in it, and export writes each layer's curves in one such group,
/// so a DXF drawing's layers come back from SVG.
#[test]
fn layers_are_svg_groups_both_ways() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape">
        <g inkscape:groupmode="layer" inkscape:label="Outline" id="layer1"><path d="M0 0 L10 0"/></g>
        <g id="holes"><path d="M1 1 L2 2"/></g><path d="M5 5 L6 6"/></svg>"#;
    let (doc, _) = import(svg.as_bytes(), Format::Svg).unwrap();
    let layers: Vec<Option<&str>> = doc.curves.iter().map(|c| c.layer.as_deref()).collect();
    assert_eq!(layers, [Some("Outline"), Some("holes"), None]);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures");
    let (dxf, _) = import(&std::fs::read(format!("{dir}/ezdxf-curves.dxf")).unwrap(), Format::Dxf).unwrap();
    let out = ratbez_exchange::export_with(&dxf, Format::Svg, "d.svg", &Default::default()).unwrap();
    let (back, _) = import(&out.bytes, Format::Svg).unwrap();
    let of = |d: &ratbez_core::document::Document| d.curves.iter().map(|c| c.layer.clone()).collect::<Vec<_>>();
    assert_eq!(of(&back), of(&dxf));
}
