//! Chapter 2: the closed form of the end bending energy (Prop. 2.3) and the optimum of Prop. 2.5.

mod common;

use common::{Polygons, Rng};
use ratbez_core::curve::{CompositeCurve, JointTolerances, ParamCurve, RationalBezier};
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::curve::{bending_energy_at_ends, fair_bending};

/// κ²‖X'‖ at both ends from the curve code (u-derivatives).
fn direct(seg: &RationalBezier) -> [f64; 2] {
    let e = |t: f64| {
        let d = seg.eval_d3_u(t);
        let c = d[1].cross(d[2]);
        c.length_squared() / d[1].length().powi(5)
    };
    [e(0.0), e(1.0)]
}

#[test]
fn prop_2_3_matches_the_curve_code() {
    let mut rng = Rng::new(21);
    for n in 2..=8 {
        for _ in 0..4 {
            let s = rng.wiggly(n);
            let s = s.with_new_interval([0.5, 0.5 + rng.range(0.3, 3.0)]).unwrap();
            let (a, b) = (bending_energy_at_ends(&s, &ElementPath::element("s")).unwrap(), direct(&s));
            for k in 0..2 {
                assert!((a[k] - b[k]).abs() <= 1e-10 * b[k], "n {n}: {a:?} vs {b:?}");
            }
        }
    }
}

fn chain(rng: &mut Rng, p: usize) -> CompositeCurve {
    // G1 cubic chain: junction tangents shared, interior points random.
    let mut segs = Vec::new();
    let mut start = DVec3::ZERO;
    let mut tangent = DVec3::new(1.0, 0.5, 0.0);
    for i in 0..p {
        let end = start + DVec3::new(3.0, rng.range(-1.5, 1.5), rng.range(-0.5, 0.5));
        let t_end = DVec3::new(1.0, rng.range(-1.0, 1.0), rng.range(-0.3, 0.3));
        let b1 = start + tangent * rng.range(0.5, 1.2);
        let b2 = end - t_end * rng.range(0.5, 1.2);
        segs.push(
            RationalBezier::with_interval(vec![start, b1, b2, end], vec![1.0; 4], [i as f64, i as f64 + 1.0]).unwrap(),
        );
        start = end;
        tangent = t_end;
    }
    CompositeCurve::new(segs, false).unwrap()
}

#[test]
fn prop_2_5_is_the_minimum_and_balances_the_ends() {
    let mut rng = Rng::new(22);
    let curve = chain(&mut rng, 5);
    let r = fair_bending(&curve, &ElementPath::element("c")).unwrap();
    assert_eq!(r[0].weights[0], 1.0);
    for (i, (seg, b)) in curve.segments().iter().zip(&r).enumerate() {
        // Chain form: (c, c, d, d), junction weights shared.
        assert_eq!(b.weights[0], b.weights[1]);
        assert_eq!(b.weights[2], b.weights[3]);
        if i > 0 {
            assert_eq!(b.weights[0], r[i - 1].weights[3]);
        }
        let faired = seg.with_weights(b.weights.to_vec()).unwrap();
        let e = direct(&faired);
        // Remark 2.6b: equal energies at both ends, and they sum to `after`.
        assert!((e[0] - e[1]).abs() <= 1e-10 * e[0], "{e:?}");
        assert!((e[0] + e[1] - b.after).abs() <= 1e-10 * b.after);
        // A 1-D minimisation over d/c (golden section on the direct evaluation, conditions (2.6)) finds the
        // same optimum.
        let f = |r: f64| {
            let s = seg.with_weights(vec![1.0, 1.0, r, r]).unwrap();
            let e = direct(&s);
            e[0] + e[1]
        };
        let (mut lo, mut hi) = (1e-3f64.ln(), 1e3f64.ln());
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..200 {
            let a = hi - phi * (hi - lo);
            let bb = lo + phi * (hi - lo);
            if f(a.exp()) < f(bb.exp()) {
                hi = bb;
            } else {
                lo = a;
            }
        }
        let rbest = (0.5 * (lo + hi)).exp();
        assert!((rbest - b.weights[2] / b.weights[0]).abs() <= 1e-6 * rbest, "{rbest} vs {:?}", b.weights);
        assert!(b.after <= f(rbest) * (1.0 + 1e-12));
        assert!(b.after <= b.before * (1.0 + 1e-12));
    }
    // A C1 polynomial chain stays C1 with the chain weights (shared junction weights).
    let c1 = UniformLike::c1_chain();
    let r = fair_bending(&c1, &ElementPath::element("c1")).unwrap();
    let faired = CompositeCurve::new(
        c1.segments().iter().zip(&r).map(|(s, b)| s.with_weights(b.weights.to_vec()).unwrap()).collect(),
        false,
    )
    .unwrap();
    assert!(faired.joints(&JointTolerances::default()).iter().all(|j| j.c1));
}

struct UniformLike;
impl UniformLike {
    /// A C1 cubic chain on unit intervals: b_{3i+1} − b_{3i} = b_{3i} − b_{3i−1}.
    fn c1_chain() -> CompositeCurve {
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let s0 = vec![p(0.0, 0.0), p(1.0, 1.5), p(2.0, 2.0), p(3.0, 1.0)];
        let s1 = vec![p(3.0, 1.0), p(4.0, 0.0), p(5.0, 0.5), p(6.0, 2.0)];
        let s2 = vec![p(6.0, 2.0), p(7.0, 3.5), p(8.0, 1.0), p(9.0, 0.0)];
        let segs = [s0, s1, s2]
            .into_iter()
            .enumerate()
            .map(|(i, s)| RationalBezier::with_interval(s, vec![1.0; 4], [i as f64, i as f64 + 1.0]).unwrap())
            .collect();
        CompositeCurve::new(segs, false).unwrap()
    }
}

#[test]
fn degenerate_polygons_are_typed_errors() {
    let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
    let ok = RationalBezier::polynomial(vec![p(0.0, 0.0), p(1.0, 1.0), p(2.0, 1.0), p(3.0, 0.0)]).unwrap();
    let collinear = RationalBezier::with_interval(
        vec![p(3.0, 0.0), p(4.0, 0.0), p(5.0, 0.0), p(6.0, 1.0)],
        vec![1.0; 4],
        [1.0, 2.0],
    )
    .unwrap();
    let c = CompositeCurve::new(vec![ok.clone(), collinear], false).unwrap();
    let e = fair_bending(&c, &ElementPath::default().entry("curves", 0)).unwrap_err().to_string();
    assert!(e.contains("curves[0].segments[1]") && e.contains("collinear"), "{e}");
    let coincident = RationalBezier::polynomial(vec![p(0.0, 0.0), p(0.0, 0.0), p(2.0, 1.0), p(3.0, 0.0)]).unwrap();
    let c = CompositeCurve::new(vec![coincident], false).unwrap();
    let e = fair_bending(&c, &ElementPath::default().entry("curves", 0)).unwrap_err().to_string();
    assert!(e.contains("coincide"), "{e}");
    let quartic =
        RationalBezier::polynomial(vec![p(0.0, 0.0), p(1.0, 1.0), p(2.0, 1.0), p(3.0, 0.0), p(4.0, 1.0)]).unwrap();
    let e = fair_bending(&CompositeCurve::new(vec![quartic], false).unwrap(), &ElementPath::element("q"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cubic"), "{e}");
    let _ = ok.eval(0.5);
}
