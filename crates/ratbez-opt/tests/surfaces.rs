//! Surface criteria: closed forms against 1-D minimisations, values against the geometry crate, exact
//! derivatives against finite differences, minima against perturbations and Nelder–Mead, G1 of grids.

mod common;

use common::{nelder_mead, Nets, Rng};
use ratbez_core::document::{read_document, SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::patch::{shared_sides, tri_index, PatchGrid, TensorPatch, TrianglePatch};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::objective::Objective;
use ratbez_opt::surface::{
    energy_surface, fair_patch, fair_surface, faired_as, triangle_stiffness, twist_weights, FairedAs, PlateCriterion,
    PlateNormalisation, TwistRefusal, TRIANGLE_DIRECTIONS,
};
use ratbez_opt::Stiffness;
use ratbez_opt::{minimise, SolveOptions};

fn asset_patch(name: &str, k: usize) -> ratbez_core::document::Patch {
    let doc = read_document(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name)).unwrap();
    doc.surface(0).unwrap().patches[k].clone()
}

fn tensor(name: &str) -> TensorPatch {
    match asset_patch(name, 0) {
        ratbez_core::document::Patch::Tensor(t) => t,
        _ => panic!("tensor expected"),
    }
}

/// A designer-like bicubic (skewed, curved, no symmetry) with unit weights.
fn skew() -> TensorPatch {
    let pts = (0..4)
        .map(|i| {
            (0..4)
                .map(|j| {
                    DVec3::new(
                        i as f64 + 0.3 * j as f64,
                        j as f64 + 0.1 * (i * i) as f64,
                        0.25 * ((i * (3 - i) * j) as f64),
                    )
                })
                .collect()
        })
        .collect();
    TensorPatch::new(pts, vec![vec![1.0; 4]; 4]).unwrap()
}

fn bumpy(rng: &mut Rng, m: usize, n: usize) -> TensorPatch {
    rng.bumpy(m, n)
}

/// Central-difference checks of a criterion's exact gradient and Hessian.
fn check_derivatives(c: &dyn Objective, x: &[f64], label: &str) {
    let (f, g, h) = c.derivatives(x);
    assert!((f - c.value(x)).abs() <= 1e-12 * f.abs().max(1.0), "{label}");
    let scale = f.abs().max(1.0);
    for i in 0..c.dim() {
        let s = 1e-5 * x[i];
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[i] += s;
        xm[i] -= s;
        let fd = (c.value(&xp) - c.value(&xm)) / (2.0 * s);
        assert!((fd - g[i]).abs() <= 1e-6 * scale, "{label} g[{i}]: {fd} vs {}", g[i]);
        let (gp, gm) = (c.derivatives(&xp).1, c.derivatives(&xm).1);
        for j in 0..c.dim() {
            let fdh = (gp[j] - gm[j]) / (2.0 * s);
            assert!((fdh - h[(j, i)]).abs() <= 1e-5 * scale, "{label} H[{j},{i}]: {fdh} vs {}", h[(j, i)]);
        }
    }
}

#[test]
fn twist_closed_form_is_the_1d_minimum() {
    let mut rng = Rng::new(41);
    let fig18 = tensor("fig18-high-corner-curvature.json");
    assert!(twist_weights(&fig18, &ElementPath::element("s")).unwrap().0.iter().all(|c| c.ok));
    for p in [fig18, skew(), bumpy(&mut rng, 4, 5)] {
        let (corners, weights) = twist_weights(&p, &ElementPath::element("s")).unwrap();
        let (_, n) = p.degree();
        for c in corners.iter().filter(|c| c.ok) {
            // Golden-section search of the corner density over the twist weight alone.
            let density = |w: f64| {
                let mut ws = p.weights().to_vec();
                ws[c.index[0] * (n + 1) + c.index[1]] = w;
                p.with_weights(ws).unwrap().geometry(c.corner[0], c.corner[1]).strain_density()
            };
            let (mut lo, mut hi) = (1e-3f64.ln(), 1e3f64.ln());
            let phi = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..200 {
                let (a, b) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
                if density(a.exp()) < density(b.exp()) {
                    hi = b;
                } else {
                    lo = a;
                }
            }
            let best = (0.5 * (lo + hi)).exp();
            // The argmin of a flat quadratic is only known to ~√ε from a search; the value is exact.
            assert!((best - c.weight).abs() <= 1e-4 * best, "{best} vs {c:?}");
            assert!(density(c.weight) <= density(best) * (1.0 + 1e-12));
            assert!(c.after <= c.before * (1.0 + 1e-12) && (c.after - density(best)).abs() <= 1e-9 * c.after);
            assert!((c.before - density(c.weight_before)).abs() <= 1e-12 * c.before, "{c:?}");
            assert_eq!(weights[c.index[0] * (n + 1) + c.index[1]], c.weight);
        }
    }
}

#[test]
fn twist_reports_what_it_cannot_do() {
    // A plane: every twist point is coplanar with its corner's neighbours.
    let plane = tensor("fig19-planar-bicubic-8-1-8.json");
    let (corners, weights) = twist_weights(&plane, &ElementPath::element("s")).unwrap();
    assert!(corners.iter().all(|c| !c.ok && c.reason.unwrap().to_string().contains("coplanar")));
    assert_eq!(weights, plane.weights());
    // Remark 4.5: a twist point barely off the tangent plane, on the wrong side, asks for a negative weight.
    let mut rng = Rng::new(42);
    let p = bumpy(&mut rng, 3, 3);
    let mut pts = p.points().to_vec();
    let (mut found, mut tries) = (false, 0);
    while !found && tries < 40 {
        tries += 1;
        pts[5] += DVec3::new(0.0, 0.0, rng.range(-2.0, 2.0));
        let q = TensorPatch::from_flat(3, 3, pts.clone(), p.weights().to_vec(), p.domain(), &ElementPath::element("q"))
            .unwrap();
        let (corners, weights) = twist_weights(&q, &ElementPath::element("q")).unwrap();
        if let Some(c) = corners.iter().find(|c| !c.ok) {
            assert!(c.reason.unwrap().to_string().contains("Remark 4.5"), "{c:?}");
            assert_eq!(weights[5], q.weights()[5]);
            found = true;
        }
    }
    assert!(found, "no non-positive twist weight found");
    let e = twist_weights(&bumpy(&mut rng, 2, 3), &ElementPath::default().entry("surfaces", 0).entry("patches", 0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("surfaces[0].patches[0]") && e.contains("m, n ≥ 3"), "{e}");
}

/// The plate density at (s, t) by the geometry crate.
fn plate_density(p: &TensorPatch, s: f64, t: f64) -> f64 {
    let d = p.partials(s, t);
    d.duu().length_squared() + 2.0 * d.duv().length_squared() + d.dvv().length_squared()
}

#[test]
fn plate_values_derivatives_and_minimum() {
    let mut rng = Rng::new(43);
    let p = skew();
    let c = PlateCriterion::corners(&p, &[], &ElementPath::element("s")).unwrap();
    assert_eq!(c.normalisation(), PlateNormalisation::Reparametrised);
    assert_eq!(c.dim(), 12);
    let x: Vec<f64> = c.start().iter().map(|v| v * rng.range(0.8, 1.25)).collect();
    let w = c.weights(&x);
    let q = p.with_weights(w).unwrap();
    let want: f64 =
        [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]].iter().map(|[s, t]| plate_density(&q, *s, *t)).sum();
    assert!((c.value(&x) - want).abs() <= 1e-10 * want);
    check_derivatives(&c, &x, "plate bicubic");
    let s = minimise(&c, &SolveOptions::default()).unwrap();
    assert!(s.converged() && s.local_minimum(), "{s:?}");
    for i in 0..c.dim() {
        for d in [-1e-3, 1e-3] {
            let mut y = s.weights.clone();
            y[i] *= 1.0 + d;
            assert!(
                c.value(&y) > s.after,
                "i {i} d {d}: {} vs {} at {:?} {:?}",
                c.value(&y),
                s.after,
                s.weights,
                c.free_weights()
            );
        }
    }
    let f = |y: &[f64]| c.value(&y.iter().map(|v| v.exp()).collect::<Vec<_>>());
    let y0: Vec<f64> = s.weights.iter().map(|v| v.ln() + 0.03).collect();
    let (_, fmin) = nelder_mead(&f, &y0, 0.05, 20000);
    assert!(s.after <= fmin * (1.0 + 1e-9), "{} vs {fmin}", s.after);
    // (5.4) failing: corners imposed and reported.
    let mut w = p.weights().to_vec();
    w[0] = 3.0;
    let c = PlateCriterion::corners(&p.with_weights(w).unwrap(), &[], &ElementPath::element("s")).unwrap();
    assert_eq!(c.normalisation(), PlateNormalisation::CornersImposed);
    // Fig. 19 satisfies (5.4).
    assert_eq!(
        PlateCriterion::corners(&tensor("fig19-planar-bicubic-8-1-8.json"), &[], &ElementPath::element("s"))
            .unwrap()
            .normalisation(),
        PlateNormalisation::Reparametrised
    );
    // Fixed weights are not free.
    let c = PlateCriterion::corners(&p, &[[1, 1], [2, 2]], &ElementPath::element("s")).unwrap();
    assert_eq!(c.dim(), 10);
}

#[test]
fn plate_boundary_at_the_midpoints() {
    let mut rng = Rng::new(44);
    let p = skew().elevate_u().unwrap();
    let at = [[0.5, 0.0], [1.0, 0.5], [0.5, 1.0], [0.0, 0.5]];
    let c = PlateCriterion::boundary(&p, &at, &[], &ElementPath::element("s")).unwrap();
    assert_eq!(c.normalisation(), PlateNormalisation::BoundaryImposed { changed: false });
    assert_eq!(c.dim(), 3 * 2);
    let x: Vec<f64> = c.start().iter().map(|v| v * rng.range(0.8, 1.25)).collect();
    let q = p.with_weights(c.weights(&x)).unwrap();
    let want: f64 = at.iter().map(|[s, t]| plate_density(&q, *s, *t)).sum();
    assert!((c.value(&x) - want).abs() <= 1e-10 * want);
    check_derivatives(&c, &x, "plate-boundary");
    let s = minimise(&c, &SolveOptions::default()).unwrap();
    assert!(s.converged() && s.local_minimum(), "{s:?}");
}

#[test]
fn grid_fairing_keeps_g1() {
    let doc =
        read_document(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/fig20-biquintic-2x2.json"))
            .unwrap();
    let grid = doc.surface(0).unwrap().grid.unwrap();
    // At the corners ω22 … ω33 have no influence (i + j > 2 from every corner): nothing to move.
    assert!(PlateCriterion::grid(&grid, None, &[], &ElementPath::element("fig20"))
        .unwrap_err()
        .to_string()
        .contains("no free weights"));
    let at = [[0.5, 0.0], [1.0, 0.5], [0.5, 1.0], [0.0, 0.5]];
    let c = PlateCriterion::grid(&grid, Some(&at), &[], &ElementPath::element("fig20")).unwrap();
    // Fig. 20: ω22, ω23, ω32, ω33 of each patch.
    assert_eq!(c.dim(), 16);
    for &(_, idx) in c.free_weights() {
        let (i, j) = (idx / 6, idx % 6);
        assert!((2..=3).contains(&i) && (2..=3).contains(&j));
    }
    let s = minimise(&c, &SolveOptions::default()).unwrap();
    assert!(s.converged() && s.local_minimum(), "{s:?}");
    let new = c.patch_weights(&s.weights);
    let patches: Vec<TensorPatch> =
        grid.patches().iter().zip(&new).map(|(p, w)| p.with_weights(w.clone()).unwrap()).collect();
    let faired = PatchGrid::new(2, 2, patches, &ElementPath::element("fig20")).unwrap();
    let rep = faired.boundary_report(16, 1e-9);
    assert!(rep.iter().all(|b| b.g0 && b.g1), "{rep:?}");
    check_derivatives(&c, &s.weights, "grid");
}

#[test]
fn triangle_stiffness_values_derivatives_and_minimum() {
    let t = match asset_patch("fig22-cubic-triangle.json", 0) {
        ratbez_core::document::Patch::Triangle(t) => t,
        _ => panic!(),
    };
    let c = triangle_stiffness(&t, Stiffness { alpha: 0.8, beta: 0.2 }, &[], &ElementPath::element("t")).unwrap();
    assert_eq!(c.dim(), 7);
    let mut rng = Rng::new(45);
    let x: Vec<f64> = c.start().iter().map(|v| v * rng.range(0.8, 1.25)).collect();
    let q = TrianglePatch::new(3, t.points().to_vec(), c.weights(&x)).unwrap();
    let mut want = 0.0;
    for corner in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
        for d in TRIANGLE_DIRECTIONS {
            let k = q.derivatives_along(corner, d, 3);
            want += 0.8 * k[2].length_squared() + 0.2 * k[3].length_squared();
        }
    }
    assert!((c.value(&x) - want).abs() <= 1e-10 * want, "{} vs {want}", c.value(&x));
    check_derivatives(&c, &x, "triangle");
    let s = minimise(&c, &SolveOptions::default()).unwrap();
    assert!(s.converged() && s.local_minimum(), "{s:?}");
    let f = |y: &[f64]| c.value(&y.iter().map(|v| v.exp()).collect::<Vec<_>>());
    let y0: Vec<f64> = s.weights.iter().map(|v| v.ln() + 0.03).collect();
    let (_, fmin) = nelder_mead(&f, &y0, 0.05, 20000);
    assert!(s.after <= fmin * (1.0 + 1e-9), "{} vs {fmin}", s.after);
    // Corner weights are 1 and fixed weights stay.
    let w = c.weights(&s.weights);
    assert_eq!((w[tri_index(3, 3, 0)], w[tri_index(3, 0, 3)], w[tri_index(3, 0, 0)]), (1.0, 1.0, 1.0));
    let c2 =
        triangle_stiffness(&t, Stiffness { alpha: 0.8, beta: 0.2 }, &[[1, 1, 1]], &ElementPath::element("t")).unwrap();
    assert_eq!(c2.dim(), 6);
    assert!(
        triangle_stiffness(&t, Stiffness { alpha: 0.8, beta: 0.2 }, &[[1, 1, 0]], &ElementPath::element("t")).is_err()
    );
}

#[test]
fn corner_closed_form_equals_the_generic_jet_evaluation() {
    let mut rng = Rng::new(47);
    for (m, n) in [(2, 2), (2, 3), (3, 3), (3, 5), (4, 4), (5, 2)] {
        let p = bumpy(&mut rng, m, n);
        for fixed in [vec![], vec![[1, 1]], vec![[1, 0], [0, n - 1]]] {
            let c = PlateCriterion::corners(&p, &fixed, &ElementPath::element("s")).unwrap();
            let x: Vec<f64> = c.start().iter().map(|v| v * rng.range(0.7, 1.4)).collect();
            let (f, g, h) = c.derivatives(&x);
            let (f2, g2, h2) = c.derivatives_generic(&x).unwrap();
            let s = f.abs().max(1.0);
            assert!((f - f2).abs() <= 1e-12 * s, "({m}, {n}) {fixed:?}: {f} vs {f2}");
            assert!((c.value(&x) - f2).abs() <= 1e-12 * s, "({m}, {n}) {fixed:?}");
            assert!((&g - &g2).amax() <= 1e-10 * s, "({m}, {n}) {fixed:?}: {g} vs {g2}");
            assert!((&h - &h2).amax() <= 1e-9 * s, "({m}, {n}) {fixed:?}: {h} vs {h2}");
        }
    }
}

fn fig20() -> ratbez_core::document::Surface {
    let doc =
        read_document(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/fig20-biquintic-2x2.json"))
            .unwrap();
    doc.surface(0).unwrap()
}

fn regrid(grid: &PatchGrid, weights: impl Iterator<Item = Vec<f64>>) -> PatchGrid {
    let patches = grid.patches().iter().zip(weights).map(|(p, w)| p.with_weights(w).unwrap()).collect();
    PatchGrid::new(grid.rows(), grid.cols(), patches, &ElementPath::element("grid")).unwrap()
}

#[test]
fn a_grid_without_criterion_is_faired_jointly() {
    let surface = fig20();
    let grid = surface.grid.clone().unwrap();
    let what = ElementPath::element("fig20");
    assert!(faired_as(true, None) == FairedAs::Grid && faired_as(false, None) == FairedAs::Alone);
    // Plate on each patch alone (what a grid without criterion got before) moves each side's boundary
    // weights on its own: the shared boundary curves part.
    let alone = grid.patches().iter().map(|t| {
        let c = PlateCriterion::corners(t, &[], &what).unwrap();
        c.weights(&minimise(&c, &SolveOptions::default()).unwrap().weights)
    });
    let cracked = regrid(&grid, alone).boundary_report(16, 1e-6);
    assert!(cracked.iter().any(|b| !b.g0 && b.position_gap > 1e-3), "{cracked:?}");
    // Jointly at the corners no weight is free ((5.2) at a corner reaches i + j ≤ 2, the grid keeps
    // i, j < 2 and the rows next to them): every patch is left as it is, and says so.
    let reports = fair_surface(&surface, None, &SolveOptions::default(), &what).unwrap();
    for (r, t) in reports.iter().zip(grid.patches()) {
        assert!(r.nothing_to_fair() && r.termination.contains("plate-boundary"), "{r:?}");
        assert_eq!(r.weights, t.weights());
    }
    let energy = energy_surface(&surface, None, &what).unwrap();
    for (e, r) in energy.iter().zip(&reports) {
        assert_eq!(*e, r.after);
    }
    // A patch of a grid is not faired alone under plate.
    let p = &surface.patches[0];
    assert!(fair_patch(p, None, grid.shared_sides(0), &SolveOptions::default(), &what).is_err());
}

#[test]
fn twist_in_a_grid_keeps_the_shared_boundaries_g1() {
    use ratbez_core::document::{Patch, Surface};
    // A doubly curved bicubic split at u = 1/2: a 1 × 2 grid, C∞ across its shared boundary.
    let dome = |i: usize, j: usize| {
        let (x, y) = (i as f64, j as f64);
        DVec3::new(x + 0.2 * y, y, 0.3 * x * (3.0 - x) + 0.2 * y * (3.0 - y) + 0.05 * x * y * y)
    };
    let dome = TensorPatch::new((0..4).map(|i| (0..4).map(|j| dome(i, j)).collect()).collect(), vec![vec![1.0; 4]; 4]);
    let (a, b) = dome.unwrap().subdivide_u(0.5).unwrap();
    let what = ElementPath::element("split");
    let grid = PatchGrid::new(1, 2, vec![a.clone(), b.clone()], &what).unwrap();
    assert!(grid.boundary_report(16, 1e-6).iter().all(|r| r.g0 && r.g1));
    assert_eq!(shared_sides(1, 2, 0), [false, true, false, false]);
    assert_eq!(shared_sides(2, 2, 3), [true, false, true, false]);
    assert_eq!(shared_sides(3, 3, 4), [true; 4]);
    // Why such a twist weight stays: moving ω21 of the left half (next to the shared side u = 1) turns its
    // cross-boundary tangent out of the right half's tangent plane.
    let mut w = a.weights().to_vec();
    w[2 * 4 + 1] = 1.5;
    let moved = regrid(&grid, vec![w, b.weights().to_vec()].into_iter()).boundary_report(16, 1e-6);
    assert!(moved.iter().all(|r| r.g0) && moved.iter().all(|r| !r.g1 && r.normal_angle > 1e-2), "{moved:?}");
    // In the grid: the corners next to the shared side keep their weights and say why; the others are what
    // the closed form gives the patch alone.
    let surface = Surface { patches: vec![Patch::Tensor(a), Patch::Tensor(b)], grid: Some(grid.clone()) };
    let spec = SurfaceFairingSpec::new(SurfaceCriterionName::Twist);
    let reports = fair_surface(&surface, Some(&spec), &SolveOptions::default(), &what).unwrap();
    let mut solved = 0;
    for (k, r) in reports.iter().enumerate() {
        let alone = twist_weights(&grid.patches()[k], &what).unwrap().0;
        for (c, free) in r.corners.iter().zip(&alone) {
            if c.corner[0] as usize == 1 - k {
                assert!(matches!(c.reason, Some(TwistRefusal::SharedBoundary { .. })), "patch {k}: {c:?}");
                assert_eq!(c.weight, c.weight_before);
            } else {
                assert_eq!(c, free);
                solved += c.ok as usize;
            }
        }
    }
    assert!(solved > 0, "{reports:?}");
    let faired = regrid(&grid, reports.into_iter().map(|r| r.weights)).boundary_report(16, 1e-6);
    assert!(faired.iter().all(|r| r.g0 && r.g1), "{faired:?}");
}
