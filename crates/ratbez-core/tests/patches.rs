//! Law tests and analytic cases for tensor-product and triangular patches.

use ratbez_core::ElementPath;
mod common;

use common::Rng;
use ratbez_core::curve::ParamCurve;
use ratbez_core::patch::{PatchGrid, StandardForm, TensorPatch, TrianglePatch};
use ratbez_core::DVec3;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

fn random_tensor(rng: &mut Rng, m: usize, n: usize) -> TensorPatch {
    let pts =
        (0..=m).map(|i| (0..=n).map(|j| DVec3::new(i as f64, j as f64, 0.0) + rng.point() * 0.4).collect()).collect();
    let w = (0..=m).map(|_| (0..=n).map(|_| rng.range(0.4, 2.5)).collect()).collect();
    TensorPatch::new(pts, w).unwrap()
}

fn random_triangle(rng: &mut Rng, n: usize) -> TrianglePatch {
    let mut pts = Vec::new();
    for i in (0..=n).rev() {
        for j in (0..=n - i).rev() {
            let k = n - i - j;
            pts.push(DVec3::new(i as f64 + 0.5 * j as f64, j as f64, 0.3 * (k as f64)) + rng.point() * 0.3);
        }
    }
    let count = pts.len();
    let w = (0..count).map(|_| rng.range(0.4, 2.5)).collect();
    TrianglePatch::new(n, pts, w).unwrap()
}

#[test]
fn tensor_partials_match_central_differences() {
    let mut rng = Rng::new(31);
    for (m, n) in [(1, 1), (2, 3), (3, 3), (4, 2), (5, 5)] {
        let p = random_tensor(&mut rng, m, n);
        let (s, t, h) = (0.37, 0.61, 1e-5);
        let d = p.partials(s, t);
        let e = |s: f64, t: f64| p.partials(s, t);
        // Each partial of order k from central differences of order k−1.
        for a in 0..=3usize {
            for b in 0..=(3 - a) {
                if a + b == 0 {
                    assert!((d.d[0][0] - p.eval(s, t)).length() < 1e-13);
                    continue;
                }
                let fd = if a > 0 {
                    (e(s + h, t).d[a - 1][b] - e(s - h, t).d[a - 1][b]) / (2.0 * h)
                } else {
                    (e(s, t + h).d[a][b - 1] - e(s, t - h).d[a][b - 1]) / (2.0 * h)
                };
                let scale = 1.0 + d.d[a][b].length();
                assert!((fd - d.d[a][b]).length() < 1e-5 * scale, "({m},{n}) X^({a},{b}): {fd} vs {}", d.d[a][b]);
            }
        }
    }
}

#[test]
fn triangle_partials_and_directional_derivatives_match_central_differences() {
    let mut rng = Rng::new(32);
    for n in 1..=5 {
        let p = random_triangle(&mut rng, n);
        let x = [0.3, 0.45, 0.25];
        let h = 1e-5;
        let d = p.partials(x);
        let at = |du: f64, dv: f64| p.partials([x[0] + du, x[1] + dv, x[2] - du - dv]);
        for a in 0..=3usize {
            for b in 0..=(3 - a) {
                if a + b == 0 {
                    continue;
                }
                let fd = if a > 0 {
                    (at(h, 0.0).d[a - 1][b] - at(-h, 0.0).d[a - 1][b]) / (2.0 * h)
                } else {
                    (at(0.0, h).d[a][b - 1] - at(0.0, -h).d[a][b - 1]) / (2.0 * h)
                };
                let scale = 1.0 + d.d[a][b].length();
                assert!((fd - d.d[a][b]).length() < 1e-5 * scale, "n={n} X^({a},{b})");
            }
        }
        // Along a general direction: D_d X = d1 X_u + d2 X_v when d3 = −d1 − d2.
        let (d1, d2) = (0.4, -1.0);
        let along = p.derivatives_along(x, [d1, d2, -d1 - d2], 3);
        let lin = d.du() * d1 + d.dv() * d2;
        assert!((along[1] - lin).length() < 1e-10 * (1.0 + lin.length()));
        let second = d.duu() * (d1 * d1) + d.duv() * (2.0 * d1 * d2) + d.dvv() * (d2 * d2);
        assert!((along[2] - second).length() < 1e-9 * (1.0 + second.length()), "n={n}");
    }
}

#[test]
fn prop_6_2_corner_derivatives_agree_with_the_general_ones() {
    let mut rng = Rng::new(33);
    for n in 1..=6 {
        let p = random_triangle(&mut rng, n);
        let corners = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let dirs = [[0.0, -1.0, 1.0], [1.0, 0.0, -1.0], [-1.0, 1.0, 0.0]];
        for (c, x) in corners.iter().enumerate() {
            for d in dirs {
                let a = p.corner_derivatives(c, d);
                let b = p.derivatives_along(*x, d, 3);
                for k in 0..4 {
                    assert!((a[k] - b[k]).length() < 1e-9 * (1.0 + b[k].length()), "n={n} corner {c} k={k}");
                }
            }
        }
    }
}

#[test]
fn standard_forms_keep_the_surface_and_its_curvatures() {
    let mut rng = Rng::new(34);
    // Tensor: make (5.4) hold by construction, ω_ij = α_i β_j γ_ij with γ = 1 at the corners.
    let mut p = random_tensor(&mut rng, 3, 3);
    let mut w = p.weights().to_vec();
    let (a, b) = ([1.0, 1.3, 0.7, 2.0], [0.5, 1.1, 0.9, 3.0]);
    for i in 0..4 {
        for j in 0..4 {
            let corner = (i == 0 || i == 3) && (j == 0 || j == 3);
            w[i * 4 + j] = a[i] * b[j] * if corner { 1.0 } else { w[i * 4 + j] };
        }
    }
    p = p.with_weights(w).unwrap();
    match p.standard_form(1e-12) {
        StandardForm::Reparametrised { patch, rho_u, rho_v, .. } => {
            for (i, j) in [(0, 0), (3, 0), (0, 3), (3, 3)] {
                assert_eq!(patch.weight(i, j), 1.0);
            }
            // X̄(s, t) = X(φu(s), φv(t)) with the curve map t = ρs/((1−s)+ρs).
            let phi = |r: f64, s: f64| r * s / ((1.0 - s) + r * s);
            for (s, t) in [(0.2, 0.3), (0.5, 0.9), (0.8, 0.1)] {
                let (x, y) = (patch.eval(s, t), p.eval(phi(rho_u, s), phi(rho_v, t)));
                assert!((x - y).length() < 1e-12);
                let (g1, g2) = (patch.geometry(s, t), p.geometry(phi(rho_u, s), phi(rho_v, t)));
                assert!((g1.gaussian - g2.gaussian).abs() < 1e-8 * (1.0 + g2.gaussian.abs()));
                assert!((g1.mean - g2.mean).abs() < 1e-8 * (1.0 + g2.mean.abs()));
            }
        }
        other => panic!("(5.4) holds by construction: {other:?}"),
    }
    // Fig. 19: corner weights 8 and 1/8 on the diagonal satisfy (5.4); 8 alone does not.
    let plane: Vec<Vec<DVec3>> =
        (0..4).map(|i| (0..4).map(|j| DVec3::new(i as f64, j as f64, 0.0)).collect()).collect();
    let mut w19 = vec![vec![1.0; 4]; 4];
    w19[0][0] = 8.0;
    w19[3][3] = 0.125;
    assert!(matches!(
        TensorPatch::new(plane.clone(), w19.clone()).unwrap().standard_form(1e-12),
        StandardForm::Reparametrised { .. }
    ));
    w19[3][3] = 1.0;
    assert!(matches!(TensorPatch::new(plane, w19).unwrap().standard_form(1e-12), StandardForm::Impossible { .. }));

    // Triangle (Prop. 6.1): always possible; the surface and K, H are unchanged under φ.
    let t = random_triangle(&mut rng, 3);
    let (s, rho) = t.standard_form().unwrap();
    assert_eq!((s.weight(3, 0), s.weight(0, 3), s.weight(0, 0)), (1.0, 1.0, 1.0));
    for x in [[0.2, 0.3, 0.5], [0.6, 0.1, 0.3]] {
        let den = rho[0] * x[0] + rho[1] * x[1] + rho[2] * x[2];
        let y = [rho[0] * x[0] / den, rho[1] * x[1] / den, rho[2] * x[2] / den];
        assert!((s.eval(x) - t.eval(y)).length() < 1e-12);
        let (g1, g2) = (s.geometry(x), t.geometry(y));
        assert!((g1.gaussian - g2.gaussian).abs() < 1e-8 * (1.0 + g2.gaussian.abs()));
        assert!((g1.mean.abs() - g2.mean.abs()).abs() < 1e-8 * (1.0 + g2.mean.abs()));
    }
}

#[test]
fn iso_curves_subdivision_and_elevation_keep_the_surface() {
    let mut rng = Rng::new(35);
    let p = random_tensor(&mut rng, 3, 4);
    for (s, t) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7)] {
        let x = p.eval(s, t);
        assert!((p.iso_u(s).eval(t) - x).length() < 1e-12);
        assert!((p.iso_v(t).eval(s) - x).length() < 1e-12);
        // Iso-curve derivatives are the partials.
        assert!((p.iso_v(t).eval_d3(s)[1] - p.partials(s, t).du()).length() < 1e-9);
        let e = p.elevate_u().unwrap().elevate_v().unwrap();
        assert_eq!(e.degree(), (4, 5));
        assert!((e.eval(s, t) - x).length() < 1e-12);
    }
    let (l, r) = p.subdivide_u(0.4).unwrap();
    let (b, tp) = p.subdivide_v(0.3).unwrap();
    for (s, t) in [(0.25, 0.5), (0.75, 0.1)] {
        assert!((l.eval(s, t) - p.eval(0.4 * s, t)).length() < 1e-12);
        assert!((r.eval(s, t) - p.eval(0.4 + 0.6 * s, t)).length() < 1e-12);
        assert!((b.eval(s, t) - p.eval(s, 0.3 * t)).length() < 1e-12);
        assert!((tp.eval(s, t) - p.eval(s, 0.3 + 0.7 * t)).length() < 1e-12);
    }
}

/// A rational biquadratic surface of revolution: meridian arc (x, z) from latitude −h to h of radius r,
/// rotated through a quarter turn.
fn sphere_zone(r: f64, h: f64) -> TensorPatch {
    let meridian = [(r * h.cos(), -r * h.sin(), 1.0), (r / h.cos(), 0.0, h.cos()), (r * h.cos(), r * h.sin(), 1.0)];
    let circle = [(1.0, 0.0, 1.0), (1.0, 1.0, FRAC_1_SQRT_2), (0.0, 1.0, 1.0)];
    let pts = meridian
        .iter()
        .map(|(x, z, _)| circle.iter().map(|(cx, cy, _)| DVec3::new(x * cx, x * cy, *z)).collect())
        .collect();
    let w = meridian.iter().map(|(_, _, wm)| circle.iter().map(|(_, _, wc)| wm * wc).collect()).collect();
    TensorPatch::new(pts, w).unwrap()
}

#[test]
fn sphere_cylinder_and_plane() {
    let r = 2.0;
    let s = sphere_zone(r, 0.5);
    for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.3)] {
        let g = s.geometry(u, v);
        assert!((g.point.length() - r).abs() < 1e-12);
        assert!((g.gaussian - 1.0 / (r * r)).abs() < 1e-10, "K = {}", g.gaussian);
        assert!((g.mean.abs() - 1.0 / r).abs() < 1e-10, "H = {}", g.mean);
        assert!((g.curvature_sum_sq() - 2.0 / (r * r)).abs() < 1e-10);
        assert!((g.normal.cross(g.point / r)).length() < 1e-10);
    }
    // The strain energy of an umbilic surface is (2/r²)·area; the zone's area is r²·(2 sin h)·(π/2).
    let (w, err) = s.strain_energy_adaptive(1e-10);
    let area = r * r * 2.0 * 0.5f64.sin() * PI / 2.0;
    assert!((w - 2.0 / (r * r) * area).abs() < 1e-8 * w, "{w} vs {} (err {err})", 2.0 / (r * r) * area);

    // Cylinder of radius r: quarter circle × segment in z. K = 0, |H| = 1/(2r), κ1² + κ2² = 1/r².
    let circle = [(r, 0.0, 1.0), (r, r, FRAC_1_SQRT_2), (0.0, r, 1.0)];
    let pts = circle.iter().map(|(x, y, _)| (0..3).map(|j| DVec3::new(*x, *y, j as f64)).collect()).collect();
    let w = circle.iter().map(|(_, _, wc)| vec![*wc; 3]).collect();
    let c = TensorPatch::new(pts, w).unwrap();
    for (u, v) in [(0.2, 0.7), (0.6, 0.1)] {
        let g = c.geometry(u, v);
        assert!(g.gaussian.abs() < 1e-10 && (g.mean.abs() - 0.5 / r).abs() < 1e-10);
        assert!((g.curvature_sum_sq() - 1.0 / (r * r)).abs() < 1e-10);
        // The principal direction of the larger |κ| is horizontal.
        let dir = if g.k1.abs() > g.k2.abs() { g.dir1 } else { g.dir2 };
        assert!(dir.z.abs() < 1e-9, "{dir}");
    }

    // Planes: K = H = 0 for any weights.
    let mut rng = Rng::new(36);
    let mut flat = random_tensor(&mut rng, 3, 2);
    let pts: Vec<DVec3> = flat.points().iter().map(|p| DVec3::new(p.x, p.y, 0.0)).collect();
    flat = TensorPatch::from_flat(
        3,
        2,
        pts,
        flat.weights().to_vec(),
        [[0.0, 1.0], [0.0, 1.0]],
        &ElementPath::element("patch"),
    )
    .unwrap();
    let g = flat.geometry(0.3, 0.6);
    assert!(g.gaussian.abs() < 1e-12 && g.mean.abs() < 1e-12 && (g.normal.z.abs() - 1.0).abs() < 1e-12);
    let mut tri = random_triangle(&mut rng, 3);
    let flat_pts: Vec<DVec3> = tri.points().iter().map(|p| DVec3::new(p.x, p.y, 0.0)).collect();
    tri = TrianglePatch::new(3, flat_pts, tri.weights().to_vec()).unwrap();
    let g = tri.geometry([0.2, 0.5, 0.3]);
    assert!(g.gaussian.abs() < 1e-12 && g.mean.abs() < 1e-12);
}

#[test]
fn grids_report_g1_along_shared_boundaries() {
    // Split one patch into four: G1 (indeed C∞) everywhere.
    let mut rng = Rng::new(37);
    let p = random_tensor(&mut rng, 3, 3);
    let (l, r) = p.subdivide_u(0.5).unwrap();
    let (l0, l1) = l.subdivide_v(0.5).unwrap();
    let (r0, r1) = r.subdivide_v(0.5).unwrap();
    let g = PatchGrid::new(2, 2, vec![l0.clone(), r0.clone(), l1.clone(), r1.clone()], &ElementPath::element("patch"))
        .unwrap();
    let rep = g.boundary_report(8, 1e-9);
    assert_eq!(rep.len(), 4);
    assert!(rep.iter().all(|b| b.g0 && b.g1), "{rep:?}");
    // A kink: lift the inner row of the right patch.
    let mut pts = r0.points().to_vec();
    for j in 0..4 {
        pts[4 + j].z += 0.5;
    }
    let kinked =
        TensorPatch::from_flat(3, 3, pts, r0.weights().to_vec(), r0.domain(), &ElementPath::element("patch")).unwrap();
    let g = PatchGrid::new(1, 2, vec![l0.clone(), kinked], &ElementPath::element("patch")).unwrap();
    let rep = g.boundary_report(8, 1e-6);
    assert!(rep[0].g0 && !rep[0].g1, "{rep:?}");
    // Mismatched boundary points are an error naming the patch.
    let e = PatchGrid::new(1, 2, vec![l0, l1], &ElementPath::default().entry("surfaces", 0)).unwrap_err().to_string();
    assert!(e.contains("surfaces[0].patches[1]"), "{e}");
}

#[test]
fn constructors_validate() {
    let p = vec![vec![DVec3::ZERO, DVec3::X], vec![DVec3::Y, DVec3::ONE]];
    assert!(TensorPatch::new(p.clone(), vec![vec![1.0, 1.0], vec![1.0, 0.0]])
        .unwrap_err()
        .to_string()
        .contains("weights[1][1]"));
    assert!(TensorPatch::new(p.clone(), vec![vec![1.0, 1.0]]).is_err());
    assert!(TensorPatch::new(vec![vec![DVec3::ZERO, DVec3::X], vec![DVec3::Y]], vec![vec![1.0; 2], vec![1.0]]).is_err());
    assert!(TrianglePatch::new(2, vec![DVec3::ZERO; 5], vec![1.0; 5])
        .unwrap_err()
        .to_string()
        .contains("needs 6 points"));
    assert!(TrianglePatch::new(1, vec![DVec3::ZERO; 3], vec![1.0, -1.0, 1.0]).is_err());
}

#[test]
fn corner_partials_from_the_corner_net_equal_the_general_ones() {
    let mut rng = Rng::new(41);
    for (m, n) in [(1, 1), (1, 3), (2, 2), (3, 3), (5, 4)] {
        let t = random_tensor(&mut rng, m, n);
        // On a domain that is not the unit square too: derivatives scale with the spans.
        let on = TensorPatch::from_flat(
            m,
            n,
            t.points().to_vec(),
            t.weights().to_vec(),
            [[0.5, 2.0], [-1.0, 0.25]],
            &ElementPath::element("patch"),
        )
        .unwrap();
        for p in [&t, &on] {
            for (cu, cv) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let fast = p.corner_partials(cu, cv);
                let general = p.partials_to(cu as f64, cv as f64, 2);
                for a in 0..=2 {
                    for b in 0..=2 - a {
                        let (x, y) = (fast.d[a][b], general.d[a][b]);
                        assert!(
                            x.distance(y) <= 1e-11 * (1.0 + y.length()),
                            "({m},{n}) corner ({cu},{cv}) d{a}{b}: {x} vs {y}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn the_normal_curvature_jump_across_a_boundary_is_the_curvature_difference() {
    use ratbez_core::DVec3;
    // A plane (x ≤ 0) meets a quarter cylinder of radius r tangentially along x = 0: G1, and the normal
    // curvature across the boundary jumps from 0 to 1/r. Two planes (or the cylinder split at its middle)
    // do not jump.
    let r = 0.5;
    let plane = TensorPatch::new(
        vec![vec![DVec3::new(-1.0, 0.0, 0.0), DVec3::new(-1.0, 1.0, 0.0)], vec![DVec3::ZERO, DVec3::Y]],
        vec![vec![1.0; 2]; 2],
    )
    .unwrap();
    let arc = [DVec3::ZERO, DVec3::new(r, 0.0, 0.0), DVec3::new(r, 0.0, r)];
    let w = [1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0];
    let cylinder = TensorPatch::new(
        arc.iter().map(|p| vec![*p, *p + DVec3::Y]).collect(),
        w.iter().map(|w| vec![*w; 2]).collect(),
    )
    .unwrap();
    let grid = PatchGrid::new(1, 2, vec![plane.clone(), cylinder], &ElementPath::element("grid")).unwrap();
    let rep = grid.boundary_report(8, 1e-9);
    assert!(rep[0].g1, "{rep:?}");
    assert!((rep[0].curvature_jump - 1.0 / r).abs() < 1e-9, "{rep:?}");
    let shifted = TensorPatch::from_flat(
        1,
        1,
        plane.points().iter().map(|p| *p + DVec3::X).collect(),
        vec![1.0; 4],
        plane.domain(),
        &ElementPath::element("patch"),
    )
    .unwrap();
    let flat = PatchGrid::new(1, 2, vec![plane, shifted], &ElementPath::element("grid")).unwrap();
    assert!(flat.boundary_report(8, 1e-9)[0].curvature_jump < 1e-12);
}
