//! Law tests every curve type runs: derivatives against central differences, subdivision, degree
//! elevation, reparametrisations and reversal leave the point set unchanged.

mod common;

use common::Rng;
use ratbez_core::curve::{ParamCurve, RationalBezier};
use ratbez_core::DVec3;

/// Central difference of order-k derivative from the (k−1)-th, step h, O(h²) error.
fn central(c: &RationalBezier, t: f64, k: usize, h: f64) -> DVec3 {
    (c.derivatives(t + h, k - 1)[k - 1] - c.derivatives(t - h, k - 1)[k - 1]) / (2.0 * h)
}

#[test]
fn derivatives_match_central_differences() {
    let mut rng = Rng::new(1);
    for n in 1..=12 {
        for _ in 0..6 {
            let c = rng.segment(n);
            for &t in &[0.13, 0.5, 0.87] {
                let d = c.derivatives(t, 3);
                let fast = c.eval_d3(t);
                let casteljau = c.eval_d3_casteljau(t);
                for k in 1..=3 {
                    let fd = central(&c, t, k, 1e-5);
                    let scale = 1.0 + d[k].length();
                    assert!((fd - d[k]).length() < 1e-5 * scale * 10.0, "n={n} k={k} t={t}: {fd} vs {}", d[k]);
                    assert!((fast[k] - d[k]).length() < 1e-10 * scale, "fast path n={n} k={k}");
                }
                assert!((fast[0] - c.eval(t)).length() < 1e-13);
                assert!((casteljau[0] - c.derivatives(t, 0)[0]).length() < 1e-13);
            }
        }
    }
}

#[test]
fn derivatives_beyond_third_order() {
    // Order 4 and 5 of a quintic by differences of order 3 and 4.
    let mut rng = Rng::new(2);
    let c = rng.segment(5);
    for k in 4..=5 {
        let t = 0.4;
        let d = c.derivatives(t, k);
        let fd = central(&c, t, k, 1e-4);
        assert!((fd - d[k]).length() < 1e-4 * (1.0 + d[k].length()) * 10.0, "k={k}");
    }
}

#[test]
fn u_derivatives_scale_with_interval() {
    let mut rng = Rng::new(3);
    let c = rng.segment(4);
    let h = c.span();
    let du = c.eval_d3_u(0.3);
    let dt = c.eval_d3(0.3);
    assert!((du[1] * h - dt[1]).length() < 1e-12);
    assert!((du[3] * h * h * h - dt[3]).length() < 1e-9);
    let g = c.derivatives_u(0.3, 2);
    assert!((g[2] * h * h - dt[2]).length() < 1e-10);
}

#[test]
fn subdivision_keeps_points() {
    let mut rng = Rng::new(4);
    for n in 1..=8 {
        let c = rng.segment(n);
        let t = rng.range(0.1, 0.9);
        let (l, r) = c.subdivide(t).unwrap();
        assert!((l.interval()[1] - c.to_global(t)).abs() < 1e-14);
        for &s in &[0.0, 0.25, 0.6, 1.0] {
            assert!((l.eval(s) - c.eval(s * t)).length() < 1e-12, "left n={n}");
            assert!((r.eval(s) - c.eval(t + s * (1.0 - t))).length() < 1e-12, "right n={n}");
        }
    }
    assert!(rng.segment(3).subdivide(1.0).is_err());
}

#[test]
fn elevation_keeps_points_and_derivatives() {
    let mut rng = Rng::new(5);
    for n in 1..=8 {
        let c = rng.segment(n);
        let e = c.elevate().unwrap().elevate().unwrap();
        assert_eq!(e.degree(), n + 2);
        for &t in &[0.0, 0.3, 0.71, 1.0] {
            let (a, b) = (c.eval_d3(t), e.eval_d3(t));
            for k in 0..4 {
                assert!((a[k] - b[k]).length() < 1e-9 * (1.0 + a[k].length()), "n={n} k={k}");
            }
        }
    }
}

#[test]
fn reversal() {
    let mut rng = Rng::new(6);
    for n in 1..=8 {
        let c = rng.segment(n);
        let r = c.reversed();
        for &t in &[0.0, 0.2, 0.5, 1.0] {
            assert!((r.eval(t) - c.eval(1.0 - t)).length() < 1e-13);
            // X_rev' = −X'.
            assert!(
                (r.eval_d3(t)[1] + c.eval_d3(1.0 - t)[1]).length() < 1e-10 * (1.0 + c.eval_d3(1.0 - t)[1].length())
            );
        }
    }
}

#[test]
fn standard_form_keeps_points() {
    let mut rng = Rng::new(7);
    for n in 1..=8 {
        let c = rng.segment(n);
        let (s, r) = c.standard_form().unwrap();
        assert_eq!(s.weights()[0], 1.0);
        assert_eq!(s.weights()[n], 1.0);
        assert!(s.weights().iter().all(|w| *w > 0.0));
        for &x in &[0.0, 0.17, 0.5, 0.9, 1.0] {
            assert!((s.eval(x) - c.eval(r.old_of_new(x))).length() < 1e-12, "n={n}");
            assert!((r.new_of_old(r.old_of_new(x)) - x).abs() < 1e-14);
        }
        // Curvature is a property of the point set.
        let t = 0.4;
        assert!((s.curvature(r.new_of_old(t)) - c.curvature(t)).abs() < 1e-8 * (1.0 + c.curvature(t)));
    }
}

#[test]
fn standard_form_of_equal_end_weights_only_divides() {
    // ω_0 = ω_n: ρ = (ω_0/ω_n)^(1/n) = 1 and c = 1/ω_0, so ω̃_i = ω_i/ω_0 — exact in binary for these.
    let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    let c = RationalBezier::new(p.clone(), vec![2.0, 3.0, 5.0, 2.0]).unwrap();
    let (s, r) = c.standard_form().unwrap();
    assert_eq!(s.weights(), &[1.0, 1.5, 2.5, 1.0]);
    assert_eq!((r.rho, r.scale), (1.0, 0.5));
    // Weights already in standard form come back bit for bit (through logarithms some moved by an ulp).
    let w = vec![1.0, 0.1, 1.0 / 3.0, 1.0];
    let (s, _) = RationalBezier::new(p, w.clone()).unwrap().standard_form().unwrap();
    assert_eq!(s.weights(), &w[..]);
}

#[test]
fn two_point_form_keeps_points() {
    let mut rng = Rng::new(8);
    for n in 1..=8 {
        let c = rng.segment(n);
        for &(a, b) in &[(0.25, 0.75), (0.1, 0.2), (0.05, 0.95), (0.6, 0.61)] {
            let (s, r) = c.two_point_form(a, b).unwrap();
            assert!((s.weight_at(a) - 1.0).abs() < 1e-12, "n={n} a={a}: {}", s.weight_at(a));
            assert!((s.weight_at(b) - 1.0).abs() < 1e-12, "n={n} b={b}: {}", s.weight_at(b));
            for &x in &[0.0, 0.3, 0.8, 1.0] {
                assert!((s.eval(x) - c.eval(r.old_of_new(x))).length() < 1e-11);
            }
        }
    }
    // Extreme weights still reparametrise.
    let c = RationalBezier::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z], vec![1e-6, 1.0, 1.0, 1e6]).unwrap();
    let (s, _) = c.two_point_form(0.3, 0.6).unwrap();
    assert!((s.weight_at(0.3) - 1.0).abs() < 1e-10 && (s.weight_at(0.6) - 1.0).abs() < 1e-10);
    assert!(c.two_point_form(0.6, 0.3).is_err());
}

#[test]
fn frame_is_parametrisation_invariant() {
    let mut rng = Rng::new(9);
    for n in 3..=6 {
        let c = rng.segment(n);
        let (s, r) = c.standard_form().unwrap();
        let t = 0.37;
        let (f, g) = (c.frame(t), s.frame(r.new_of_old(t)));
        assert!((f.tangent - g.tangent).length() < 1e-9);
        assert!((f.normal - g.normal).length() < 1e-8);
        assert!((f.torsion - g.torsion).abs() < 1e-7 * (1.0 + f.torsion.abs()));
        // Orthonormal.
        assert!(f.tangent.dot(f.normal).abs() < 1e-12 && (f.binormal.length() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn extreme_weights_normalise_or_say_why() {
    // Valid but extreme weights: the standard form is computed in logarithms.
    let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
    let c = RationalBezier::new(p.clone(), vec![1e-150, 1.0, 1e150]).unwrap();
    // ω̃_1 = ω_1 ρ / ω_0 with ρ = (ω_0/ω_2)^(1/2) = 1e-150: exactly 1.
    let (s, r) = c.standard_form().unwrap();
    assert!((s.weights()[1] - 1.0).abs() < 1e-12, "{:?}", s.weights());
    assert!((r.rho.ln() - (-300.0 * 10f64.ln() / 2.0)).abs() < 1e-9);
    // Weights further apart than the documented ratio (ratbez_core::limits::MAX_WEIGHT_RATIO) are refused
    // at construction, naming the weight; within it every standard weight ω_i/(ω_0^(1−i/n) ω_n^(i/n)) lies
    // within the same ratio and so is representable.
    let e = RationalBezier::new(p, vec![1e-300, 1e300, 1e-300]).unwrap_err().to_string();
    assert!(e.contains("weights[0]") && e.contains("within a ratio of 1e300"), "{e}");
}
