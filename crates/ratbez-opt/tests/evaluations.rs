//! How many evaluations a solve takes (the solver-floor work of the scale issue), and that taking fewer
//! changed no result: every minimum is compared with a plain Newton iteration written here, independent of
//! the solver's trust region and extrapolation.

use std::cell::Cell;

use nalgebra::{DMatrix, DVector};
use ratbez_core::curve::RationalBezier;
use ratbez_core::DVec3;
use ratbez_core::ElementPath;
use ratbez_opt::curve::SegmentCriterion;
use ratbez_opt::objective::Objective;
use ratbez_opt::{minimise, minimise_from, EndFactors, SolveOptions, Stiffness};

/// A criterion that counts how often it is evaluated.
struct Counted<'a> {
    inner: &'a SegmentCriterion,
    values: Cell<u64>,
    derivatives: Cell<u64>,
}

impl Objective for Counted<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn start(&self) -> Vec<f64> {
        self.inner.start()
    }
    fn value(&self, x: &[f64]) -> f64 {
        self.values.set(self.values.get() + 1);
        self.inner.value(x)
    }
    fn derivatives(&self, x: &[f64]) -> (f64, DVector<f64>, DMatrix<f64>) {
        self.derivatives.set(self.derivatives.get() + 1);
        self.inner.derivatives(x)
    }
    fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        self.derivatives.set(self.derivatives.get() + 1);
        self.inner.derivatives_into(x, g, h)
    }
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        self.inner.weights(x)
    }
}

/// Newton's method in log-weights with step halving, to a gradient of 1e-9 relative: the reference, with the
/// number of evaluations with derivatives it took.
fn plain_newton(c: &SegmentCriterion) -> Option<(Vec<f64>, u64)> {
    plain_newton_from(c, &c.start())
}

/// [`plain_newton`] from the weights `start`.
fn plain_newton_from(c: &SegmentCriterion, start: &[f64]) -> Option<(Vec<f64>, u64)> {
    let n = c.dim();
    let mut y: DVector<f64> = DVector::from_iterator(n, start.iter().map(|v| v.ln()));
    for k in 1..=200 {
        let x = y.map(f64::exp);
        let (f, g, h) = c.derivatives(x.as_slice());
        let gy = g.component_mul(&x);
        if gy.amax() <= 1e-9 * f.abs() {
            return Some((x.as_slice().to_vec(), k));
        }
        let hy = DMatrix::from_fn(n, n, |i, j| x[i] * h[(i, j)] * x[j] + if i == j { gy[i] } else { 0.0 });
        let s = -hy.cholesky()?.solve(&gy);
        let mut t = 1.0;
        // A step that raises F by no more than its rounding is taken: near the minimum the decrease is below
        // it, and a strict test stalls there (from the warm start of the re-fair test, at a gradient of 2e-5).
        while c.value((&y + &s * t).map(f64::exp).as_slice()) > f + 1e-13 * f.abs() {
            t *= 0.5;
            if t < 1e-12 {
                return None;
            }
        }
        y += s * t;
    }
    None
}

fn stiffness_at_ends(points: Vec<DVec3>) -> SegmentCriterion {
    let seg = RationalBezier::polynomial(points).unwrap();
    let ab = Stiffness { alpha: 0.8, beta: 0.2 };
    SegmentCriterion::stiffness_at_ends(&seg, ab, EndFactors::EQUAL, &[], &ElementPath::element("s")).unwrap()
}

/// The quintic arch of the fairing bench (the top segment of the Fig. 15 set-up).
fn arch() -> Vec<DVec3> {
    let p = [(-4.0, 1.0), (-4.0, 3.0), (-1.5, 4.0), (1.5, 4.0), (4.0, 3.0), (4.0, 1.0)];
    p.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect()
}

fn points(p: &[(f64, f64, f64)]) -> Vec<DVec3> {
    p.iter().map(|&(x, y, z)| DVec3::new(x, y, z)).collect()
}

/// Solve counted; the result must be a verified minimum equal to the reference's. Returns the solver's
/// evaluations with derivatives and values, and the reference's evaluations with derivatives.
fn counted_solve(c: &SegmentCriterion) -> Option<(u64, u64, Option<u64>)> {
    let counted = Counted { inner: c, values: Cell::new(0), derivatives: Cell::new(0) };
    let r = minimise(&counted, &SolveOptions::default()).unwrap();
    if !r.is_verified_minimum() {
        return None;
    }
    let reference = plain_newton(c);
    if let Some((w, _)) = &reference {
        for (a, b) in r.weights.iter().zip(w) {
            assert!((a - b).abs() <= 1e-8 * b, "solver {:?} vs plain Newton {w:?}", r.weights);
        }
    }
    Some((counted.derivatives.get(), counted.values.get(), reference.map(|(_, k)| k)))
}

#[test]
fn the_worked_examples_take_a_handful_of_newton_iterations() {
    let degree4 = points(&[(0.0, 0.0, 0.0), (0.0, 1.0, 1.2), (0.0, 2.0, 0.8), (0.0, 3.0, 1.0), (0.0, 4.0, 0.0)]);
    let cubic = points(&[(0.0, 0.0, 0.0), (0.0, 1.0, 1.0), (0.0, 2.0, 5.0), (0.0, 3.0, 0.0)]);
    // Never more evaluations with derivatives than plain Newton from the same start (to its looser 1e-9
    // test), and fewer on the arch, whose Newton steps go about a third of the way.
    for (name, p) in [("degree 4 (Fig. 14)", degree4), ("cubic 3.3.3", cubic), ("quintic arch", arch())] {
        let (d, v, plain) =
            counted_solve(&stiffness_at_ends(p)).unwrap_or_else(|| panic!("{name}: no verified minimum"));
        eprintln!("{name}: {d} evaluations with derivatives, {v} values; plain Newton {plain:?}");
        if let Some(plain) = plain {
            assert!(d <= plain, "{name}: {d} evaluations with derivatives, plain Newton {plain}");
            if name == "quintic arch" {
                assert!(d < plain, "{name}: {d} vs {plain}");
            }
        }
    }
}

#[test]
fn designer_like_quintics_take_fewer_newton_iterations() {
    let mut state = 7u64;
    let mut jitter = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let (mut solved, mut derivatives, mut values) = (0u64, 0u64, 0u64);
    let (mut both, mut ours, mut plain) = (0u64, 0u64, 0u64);
    for _ in 0..1000 {
        let p: Vec<DVec3> = arch().iter().map(|p| *p + 0.6 * DVec3::new(jitter(), jitter(), 0.0)).collect();
        if let Some((d, v, reference)) = counted_solve(&stiffness_at_ends(p)) {
            solved += 1;
            derivatives += d;
            values += v;
            if let Some(k) = reference {
                (both, ours, plain) = (both + 1, ours + d, plain + k);
            }
        }
    }
    let (d, v) = (derivatives as f64 / solved as f64, values as f64 / solved as f64);
    let (ours, plain) = (ours as f64 / both as f64, plain as f64 / both as f64);
    eprintln!("{solved} verified minima; per solve {d:.2} evaluations with derivatives, {v:.2} values");
    eprintln!("where plain Newton converged too ({both}): {ours:.2} against its {plain:.2}");
    assert!(solved >= 950, "{solved}");
    // Fewer Newton iterations than plain Newton by at least a fifth (the trust region without the
    // extrapolation took 8.92 on this set, 6.73 with it).
    assert!(ours <= 0.8 * plain, "{ours} vs plain Newton {plain}");
}

/// The editor's re-fair: the arch faired, one inner point moved by about 1 % of its size, solved again from
/// the last weights. Every Newton step is short, so each is evaluated with derivatives at once and no trial
/// costs a value of its own; the minimum is plain Newton's from the same start.
#[test]
fn a_warm_re_fair_after_a_small_move_takes_no_trial_values() {
    let faired = minimise(&stiffness_at_ends(arch()), &SolveOptions::default()).unwrap();
    assert!(faired.is_verified_minimum(), "{faired:?}");
    let mut moved = arch();
    moved[2] += DVec3::new(0.05, 0.08, 0.0);
    let c = stiffness_at_ends(moved);
    let counted = Counted { inner: &c, values: Cell::new(0), derivatives: Cell::new(0) };
    let budget = SolveOptions { max_iters: 8, ..Default::default() };
    let r = minimise_from(&counted, &faired.weights, &budget).unwrap();
    assert!(r.is_verified_minimum(), "{r:?}");
    let (d, v) = (counted.derivatives.get(), counted.values.get());
    assert_eq!(v, 0, "{d} evaluations with derivatives, {v} values");
    assert_eq!(d, r.iterations + 1, "one evaluation with derivatives a step, and the start's");
    let reference = plain_newton_from(&c, &faired.weights).expect("plain Newton converges from the old weights");
    for (a, b) in r.weights.iter().zip(&reference.0) {
        assert!((a - b).abs() <= 1e-8 * b, "solver {:?} vs plain Newton {:?}", r.weights, reference.0);
    }
}
