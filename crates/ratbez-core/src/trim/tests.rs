use std::f64::consts::{FRAC_1_SQRT_2, PI};

use glam::{DVec2, DVec3};

use super::*;
use crate::bspline::BSplineSurface;
use crate::patch::{PatchGrid, TensorPatch};
use crate::trim::AreaElement;

fn line(a: DVec2, b: DVec2) -> RationalBezier {
    RationalBezier::polynomial(vec![a.extend(0.0), b.extend(0.0)]).unwrap()
}

fn rect_chain(u: [f64; 2], v: [f64; 2]) -> Vec<RationalBezier> {
    let c = [DVec2::new(u[0], v[0]), DVec2::new(u[1], v[0]), DVec2::new(u[1], v[1]), DVec2::new(u[0], v[1])];
    (0..4).map(|k| line(c[k], c[(k + 1) % 4])).collect()
}

/// A circle of radius r about c as four exact rational quadratic arcs, clockwise when `cw`.
fn circle(c: DVec2, r: f64, cw: bool) -> Vec<RationalBezier> {
    let dirs = [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y];
    let mut arcs: Vec<RationalBezier> = (0..4)
        .map(|k| {
            let (a, b) = (dirs[k], dirs[(k + 1) % 4]);
            let pts = [c + a * r, c + (a + b) * r, c + b * r].map(|p| p.extend(0.0)).to_vec();
            RationalBezier::new(pts, vec![1.0, FRAC_1_SQRT_2, 1.0]).unwrap()
        })
        .collect();
    if cw {
        arcs = arcs.iter().rev().map(RationalBezier::reversed).collect();
    }
    arcs
}

fn unit_square_patch() -> TensorPatch {
    TensorPatch::new(
        vec![vec![DVec3::ZERO, DVec3::Y], vec![DVec3::X, DVec3::new(1.0, 1.0, 0.0)]],
        vec![vec![1.0; 2]; 2],
    )
    .unwrap()
}

/// A quarter cylinder of radius `r` and height `h`: u the angle 0 … π/2 (rational quadratic), v the height.
fn quarter_cylinder(r: f64, h: f64) -> TensorPatch {
    let ring = [DVec3::new(r, 0.0, 0.0), DVec3::new(r, r, 0.0), DVec3::new(0.0, r, 0.0)];
    let points = ring.iter().map(|&p| vec![p, p + DVec3::Z * h]).collect();
    TensorPatch::new(points, vec![vec![1.0; 2], vec![FRAC_1_SQRT_2; 2], vec![1.0; 2]]).unwrap()
}

#[test]
fn a_square_with_a_round_hole_has_the_area_of_the_square_less_the_disc() {
    for cw in [false, true] {
        let trim = Trim::new(vec![rect_chain([0.0, 1.0], [0.0, 1.0]), circle(DVec2::new(0.4, 0.55), 0.3, cw)]).unwrap();
        let region = trim.region();
        let expected = 1.0 - PI * 0.09;
        assert!((region.area(&unit_square_patch()) - expected).abs() < 1e-6, "{}", region.area(&unit_square_patch()));
        assert!((region.parameter_area() - expected).abs() < 1e-6);
        assert!(region.contains(DVec2::new(0.05, 0.05)));
        assert!(!region.contains(DVec2::new(0.4, 0.55)));
        assert!(!region.contains(DVec2::new(1.5, 0.5)));
    }
}

#[test]
fn holes_listed_first_or_outer_loops_clockwise_give_the_same_region() {
    let outer = rect_chain([0.0, 1.0], [0.0, 1.0]);
    let reversed_outer: Vec<_> = outer.iter().rev().map(RationalBezier::reversed).collect();
    let hole = rect_chain([0.2, 0.6], [0.3, 0.5]);
    let a = Trim::new(vec![outer.clone(), hole.clone()]).unwrap().region().area(&unit_square_patch());
    let b = Trim::new(vec![hole, reversed_outer]).unwrap().region().area(&unit_square_patch());
    assert!((a - 0.92).abs() < 1e-13 && (b - 0.92).abs() < 1e-13, "{a} {b}");
}

#[test]
fn a_band_of_a_cylinder_has_its_analytic_area() {
    let (r, h) = (2.0, 3.0);
    let cyl = quarter_cylinder(r, h);
    assert!((AreaElement::area(&cyl) - r * PI / 2.0 * h).abs() < 1e-9);
    // u ∈ [0, 0.5] is the angle 0 … π/4 (the weights' symmetry); v ∈ [0.25, 0.75] half the height.
    let trim = Trim::new(vec![rect_chain([0.0, 0.5], [0.25, 0.75])]).unwrap();
    let area = trim.region().area(&cyl);
    assert!((area - r * PI / 4.0 * h / 2.0).abs() < 1e-9, "{area}");
}

/// A curved bicubic patch with a hole: against a brute-force midpoint sum over a fine grid.
#[test]
fn a_curved_patch_with_a_hole_matches_a_brute_force_sum() {
    let points: Vec<Vec<DVec3>> = (0..4)
        .map(|i| (0..4).map(|j| DVec3::new(i as f64, j as f64, ((i * 7 + j * 3) % 5) as f64 * 0.6 - 1.0)).collect())
        .collect();
    let weights = vec![vec![1.0, 0.7, 1.3, 1.0], vec![0.8, 1.5, 0.9, 1.1], vec![1.2, 0.6, 1.0, 0.9], vec![1.0; 4]];
    let patch = TensorPatch::new(points, weights).unwrap();
    let trim = Trim::new(vec![rect_chain([0.0, 1.0], [0.1, 0.9]), circle(DVec2::new(0.5, 0.45), 0.2, false)]).unwrap();
    let area = trim.region().area(&patch);
    let n = 600;
    let mut brute = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (u, v) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
            let inside = (0.1..0.9).contains(&v) && DVec2::new(u, v).distance(DVec2::new(0.5, 0.45)) > 0.2;
            if inside {
                brute += patch.area_element([0, 0], u, v);
            }
        }
    }
    brute /= (n * n) as f64;
    assert!((area - brute).abs() < 2e-3 * area, "{area} against {brute}");
}

#[test]
fn a_bspline_surfaces_trim_moved_to_its_grid_keeps_its_points_and_area() {
    let (nu, nv) = (5, 4);
    let points: Vec<Vec<DVec3>> = (0..nu)
        .map(|i| (0..nv).map(|j| DVec3::new(i as f64, j as f64 * 1.3, ((i + 2 * j) % 3) as f64 * 0.4)).collect())
        .collect();
    let weights: Vec<Vec<f64>> = (0..nu).map(|i| (0..nv).map(|j| 1.0 + 0.1 * ((i * j) % 4) as f64).collect()).collect();
    let knots_u = vec![0.0, 0.0, 0.0, 0.3, 0.7, 1.0, 1.0, 1.0];
    let knots_v = vec![2.0, 2.0, 2.0, 2.5, 3.0, 3.0, 3.0];
    let s = BSplineSurface::named([2, 2], [knots_u, knots_v], points, weights, &ElementPath::element("s")).unwrap();
    let trim = Trim::new(vec![circle(DVec2::new(0.5, 2.5), 0.35, false)]).unwrap();
    let spans = [0, 1].map(|d| s.spans(d).into_iter().map(|(_, r)| r).collect::<Vec<_>>());
    let moved = trim.to_grid_space([&spans[0], &spans[1]]).unwrap();
    let (rows, cols, patches) = s.to_patches().unwrap();
    let grid = PatchGrid::new(rows, cols, patches, &ElementPath::element("g")).unwrap();
    // The same 3-D points along the loop: the B-spline at the old (u, v), the grid's patch at the new.
    for seg in &moved.loops()[0] {
        for t in [0.0, 0.3, 0.8] {
            let g = seg.eval(t);
            let (c, r) = ((g.x.floor() as usize).min(cols - 1), (g.y.floor() as usize).min(rows - 1));
            let u = spans[0][c][0] + (g.x - c as f64) * (spans[0][c][1] - spans[0][c][0]);
            let v = spans[1][r][0] + (g.y - r as f64) * (spans[1][r][1] - spans[1][r][0]);
            assert!((u - 0.5).hypot(v - 2.5) - 0.35 < 1e-12, "({u}, {v}) is off the circle");
            let on_grid = grid.patches()[r * cols + c].eval(g.x - c as f64, g.y - r as f64);
            assert!(on_grid.distance(s.partials(u, v)[0]) < 1e-12);
        }
    }
    let (a, b) = (trim.region().area(&s), moved.region().area(&grid));
    assert!((a - b).abs() < 1e-6 * a, "{a} {b}");
}

#[test]
fn a_loop_that_does_not_close_or_leaves_the_plane_is_refused_with_its_place() {
    let mut open = rect_chain([0.0, 1.0], [0.0, 1.0]);
    open.pop();
    let e = Trim::new(vec![open]).unwrap_err().to_string();
    assert!(e.contains("loops[0]") && e.contains("does not close"), "{e}");
    let lifted = vec![RationalBezier::polynomial(vec![DVec3::ZERO, DVec3::new(1.0, 0.0, 0.5)]).unwrap()];
    let e = Trim::new(vec![rect_chain([0.0, 1.0], [0.0, 1.0]), lifted]).unwrap_err().to_string();
    assert!(e.contains("loops[1]") && e.contains("z = 0.5"), "{e}");
    assert!(Trim::new(vec![]).is_err());
}

/// A B-spline surface with a round hole, as a document: it reads, writes back unchanged, and splitting it
/// into patches keeps the trimmed area.
#[test]
fn a_trimmed_surface_document_round_trips_and_splits_into_patches_with_its_area() {
    let hole = circle(DVec2::new(0.6, 0.5), 0.2, true);
    let outer = rect_chain([0.0, 1.0], [0.0, 1.0]);
    let trim = crate::document::TrimDoc::from_trim(&Trim::new(vec![outer, hole]).unwrap());
    let text = format!(
        r#"{{ "ratbez": 1, "surfaces": [ {{ "name": "s", "bspline": {{ "degree": [2, 1],
            "knots_u": [0, 0, 0, 0.5, 1, 1, 1], "knots_v": [0, 0, 1, 1],
            "points": [[[0,0,0],[0,1,0]], [[0.3,0,0.4],[0.3,1,0.4]], [[0.7,0,0.2],[0.7,1,0.2]], [[1,0,0],[1,1,0]]],
            "weights": [[1,1],[0.8,0.8],[1.2,1.2],[1,1]] }}, "trim": {} }} ] }}"#,
        serde_json::to_string(&trim).unwrap()
    );
    let mut doc = crate::document::Document::from_json(&text).unwrap();
    assert_eq!(crate::document::Document::from_json(&doc.to_json()).unwrap(), doc);
    let path = crate::document::surface_path(0, &doc.surfaces[0]);
    let bspline = doc.surfaces[0].to_bspline(&path).unwrap().unwrap();
    let before = doc.surfaces[0].to_trim(&path).unwrap().unwrap().region().area(&bspline);
    assert!(before < AreaElement::area(&bspline) - 0.1, "the hole is not cut: {before}");
    doc.split_bsplines().unwrap();
    let s = doc.surface(0).unwrap();
    let after = doc.surfaces[0].to_trim(&path).unwrap().unwrap().region().area(s.grid.as_ref().unwrap());
    assert!((after - before).abs() < 1e-6 * before, "{before} {after}");
}

#[test]
fn a_trim_on_triangles_is_refused() {
    let text = r#"{ "ratbez": 1, "surfaces": [ { "name": "t", "patches": [ { "type": "triangle", "degree": 1,
        "points": [[0,0,0],[1,0,0],[0,1,0]], "weights": [1,1,1] } ],
        "trim": { "loops": [[ { "segments": [ { "points": [[0,0],[1,0],[0,0]], "weights": [1,1,1] } ] } ]] } } ] }"#;
    let e = crate::document::Document::from_json(text).unwrap_err().to_string();
    assert!(e.contains("trim") && e.contains("triangular"), "{e}");
}

/// A loop side through an interior knot exactly at a sample parameter is split there too.
#[test]
fn a_side_through_a_knot_at_a_sample_is_split_there() {
    let trim = Trim::new(vec![rect_chain([0.0, 1.0], [0.0, 2.0])]).unwrap();
    let spans = [vec![[0.0, 1.0]], vec![[0.0, 1.5], [1.5, 2.0]]];
    let moved = trim.to_grid_space([&spans[0], &spans[1]]).unwrap();
    let ends: Vec<_> = moved.loops()[0].iter().map(|s| s.points()[1].truncate()).collect();
    assert_eq!(ends.len(), 6, "{ends:?}");
    assert!(ends.iter().all(|p| p.x >= 0.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 2.0 + 1e-12), "{ends:?}");
    assert!((moved.region().parameter_area() - 2.0).abs() < 1e-12);
}

/// A loop that encloses nothing (a line there and back) or a polygon of too few points is no region and
/// no panic: the area over it is 0.
#[test]
fn a_loop_enclosing_nothing_has_no_area() {
    let (a, b) = (DVec2::new(0.2, 0.2), DVec2::new(0.8, 0.6));
    let trim = Trim::new(vec![vec![line(a, b), line(b, a)]]).unwrap();
    assert_eq!(trim.region().area(&unit_square_patch()), 0.0);
    assert_eq!(Region::new(vec![vec![a], vec![]]).area(&unit_square_patch()), 0.0);
}
