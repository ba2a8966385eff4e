//! Newton's method in log-weights on a B-spline criterion, with a banded Cholesky factor, a Levenberg
//! shift where the Hessian is not positive definite, a backtracking line search and box bounds held by an
//! active set (the KKT test of `docs/derivations/bounds.md`).
//!
//! In y = ln ω: ∂F/∂y_i = ω_i ∂F/∂ω_i and ∂²F/∂y_i∂y_j = ω_i ω_j ∂²F/∂ω_i∂ω_j + δ_ij ω_i ∂F/∂ω_i, banded like
//! the Hessian in weights.

use std::borrow::Cow;

use super::band::BandMatrix;
use super::Banded;
use crate::bounds::{Side, WeightBounds};
use crate::report::{ActiveBound, FairingReport, IterationEnd, Outcome};
use crate::solve::SolveOptions;

/// Values below this count as zero in the relative gradient test.
const FTINY: f64 = 1e-12;
/// Floor of the gradient test's scale relative to |F(start)| (as for segments).
const START_SHARE: f64 = 1e-3;
/// Weights are declared degenerate below this ratio of smallest to largest (Remark 3.5c).
const DEGENERATE_RATIO: f64 = 1e-5;
/// The longest Newton step in log-weights (a factor e² on a weight).
const MAX_STEP: f64 = 2.0;
/// A predicted decrease below this share of |F| is rounding: no step can realise it.
const NOISE: f64 = 1e-13;
/// A predicted decrease below this multiple of F's measured rounding error ([`Banded::rounding`]) is
/// rounding too.
const NOISE_MULTIPLE: f64 = 10.0;

/// The problem: the criterion, every weight (the fixed ones at their values), which are free, the bounds.
pub(super) struct Problem<'a> {
    pub criterion: &'a dyn Banded,
    pub weights: Vec<f64>,
    pub free: Vec<usize>,
    pub bounds: Option<WeightBounds>,
}

/// Where an iteration stands.
struct Iterate {
    f: f64,
    /// ∂F/∂y over the free weights.
    gy: Vec<f64>,
    /// The free weights (positions in `free`) that no bound holds.
    inactive: Vec<usize>,
    /// ∂²F/∂y² on the inactive weights.
    hy: BandMatrix,
    /// ∂F/∂ω of every weight (the multipliers of the held ones).
    gw: Vec<f64>,
    /// |∂²F/∂y_a²| over the free weights (the scale of the held weights' gradient steps).
    diag: Vec<f64>,
}

impl Problem<'_> {
    /// Minimise from `self.weights` (the free ones moved into the bounds first).
    pub fn solve(mut self, opts: &SolveOptions) -> FairingReport {
        let before = self.criterion.value(&self.weights);
        let mut iterations = 0;
        if let Some(b) = self.bounds {
            for &i in &self.free {
                self.weights[i] = b.clamp(self.weights[i]);
            }
        }
        let mut noise = NOISE_MULTIPLE * self.criterion.rounding(&self.weights);
        let mut it = self.iterate();
        let mut end = IterationEnd::default();
        let scale = |f: f64| f.abs().max(START_SHARE * before.abs()).max(FTINY);
        let reason: Cow<'static, str> = loop {
            if !it.f.is_finite() {
                break "the criterion is not finite at these weights".into();
            }
            if self.projected_gradient(&it.gy) <= opts.gtol * scale(it.f) {
                end.gradient_test = true;
                break "gradient test passed".into();
            }
            if self.degenerate() {
                end.degenerate = true;
                break "the weights drift towards 0 (Remark 3.5c): no positive minimiser".into();
            }
            if iterations >= opts.max_iters {
                end.budget_spent = true;
                break format!("the iteration budget of {} ran out", opts.max_iters).into();
            }
            iterations += 1;
            match self.step(&it, &mut noise) {
                Step::Taken(next) => it = next,
                Step::Rounding => {
                    end.gradient_test = true;
                    break "the Newton step's predicted decrease is below the rounding level of F".into();
                }
                Step::NoDescent => break "no further descent along the Newton direction".into(),
            }
        };
        // The report and the test of ∇²F on the exact active set: the weights on a bound that holds them.
        let it = self.iterate_with(0.0);
        end.positive_definite = it.hy.cholesky(0.0).is_some();
        self.report(it, end, before, iterations, reason)
    }

    /// max_a |∂F/∂y_a| over the free weights but those on a bound the gradient pushes them against.
    fn projected_gradient(&self, gy: &[f64]) -> f64 {
        let at_bound = |a: usize, g: f64| self.bounds.is_some_and(|b| b.binding(self.weights[self.free[a]], g));
        gy.iter().enumerate().filter(|&(a, &g)| !at_bound(a, g)).map(|(_, g)| g.abs()).fold(0.0, f64::max)
    }

    /// F, the gradient and Hessian in log-weights, and the weights held by the bounds (within the band of
    /// [`Problem::active_band`]) at the current weights.
    fn iterate(&self) -> Iterate {
        self.iterate_with(f64::NAN)
    }

    /// [`Problem::iterate`] with the band `eps` (NaN: the band of the current gradient).
    fn iterate_with(&self, eps: f64) -> Iterate {
        let (f, gw, hw) = self.criterion.derivatives(&self.weights);
        let gy: Vec<f64> = self.free.iter().map(|&i| self.weights[i] * gw[i]).collect();
        let diag: Vec<f64> = self
            .free
            .iter()
            .map(|&i| (self.weights[i] * self.weights[i] * hw.get(i, i) + self.weights[i] * gw[i]).abs())
            .collect();
        let eps = if eps.is_nan() { self.active_band(&gy, &diag) } else { eps };
        let inactive: Vec<usize> = (0..self.free.len()).filter(|&a| !self.held(a, gy[a], eps)).collect();
        let keep: Vec<usize> = inactive.iter().map(|&a| self.free[a]).collect();
        let mut hy = hw.restricted(&keep);
        for (a, &i) in keep.iter().enumerate() {
            for (b, &j) in keep[..=a].iter().enumerate().rev() {
                if a - b > hy.bandwidth() {
                    break;
                }
                let v = hy.get(a, b) * (self.weights[i] * self.weights[j] - 1.0);
                hy.add(a, b, v);
            }
            hy.add(a, a, self.weights[i] * gw[i]);
        }
        Iterate { f, gy, inactive, hy, gw, diag }
    }

    /// Whether free weight `a` is held by a bound: within `eps` of it in log-weights with the gradient
    /// pushing it outwards (Bertsekas' projected Newton method: weights about to reach a bound are held
    /// before they do, so the active set settles instead of gaining one weight an iteration).
    fn held(&self, a: usize, gy: f64, eps: f64) -> bool {
        let Some(b) = self.bounds else { return false };
        let y = self.weights[self.free[a]].ln();
        (y <= b.lo.ln() + eps && gy > 0.0) || (y >= b.hi.ln() - eps && gy < 0.0)
    }

    /// The width of the band near the bounds, ε = min(0.1, ‖y − P(y − D∇F)‖_∞) with D the inverse of
    /// ∇²F's diagonal (a scale-free measure of how far the weights are from a KKT point, where it is 0).
    fn active_band(&self, gy: &[f64], diag: &[f64]) -> f64 {
        let Some(b) = self.bounds else { return 0.0 };
        let (lo, hi) = (b.lo.ln(), b.hi.ln());
        let moved = self.free.iter().zip(gy).zip(diag).map(|((&i, g), d)| {
            let y = self.weights[i].ln();
            (y - (y - g / d.max(1e-300)).clamp(lo, hi)).abs()
        });
        moved.fold(0.0f64, f64::max).min(0.1)
    }

    fn degenerate(&self) -> bool {
        let (lo, hi) = self.weights.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &w| (l.min(w), h.max(w)));
        lo / hi < DEGENERATE_RATIO || (lo / hi).is_nan()
    }

    /// A Newton step on the inactive weights (shifted until the matrix is positive definite), then
    /// backtracking until F decreases by a share of the predicted decrease; a predicted decrease within
    /// F's measured rounding (`noise`, refreshed before it ends anything) or NOISE of |F| ends the iteration.
    fn step(&mut self, it: &Iterate, noise: &mut f64) -> Step {
        let g: Vec<f64> = it.inactive.iter().map(|&a| it.gy[a]).collect();
        let diag = (0..g.len()).map(|a| it.hy.get(a, a).abs()).fold(0.0, f64::max);
        let mut lambda = 0.0;
        let factor = loop {
            if let Some(f) = it.hy.cholesky(lambda) {
                break f;
            }
            lambda = if lambda == 0.0 { 1e-10 * diag.max(1e-300) } else { lambda * 10.0 };
        };
        let mut s: Vec<f64> = factor.solve(&g).iter().map(|v| -v).collect();
        let longest = s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if longest > MAX_STEP {
            s.iter_mut().for_each(|v| *v *= MAX_STEP / longest);
        }
        let slope: f64 = s.iter().zip(&g).map(|(a, b)| a * b).sum();
        if -slope <= NOISE * it.f.abs().max(FTINY) {
            return Step::Rounding;
        }
        if -slope <= *noise {
            // Within the start's rounding: measured again here (F, and its rounding, may have fallen much).
            *noise = NOISE_MULTIPLE * self.criterion.rounding(&self.weights);
            if -slope <= *noise {
                return Step::Rounding;
            }
        }
        // Every free weight moves along the projected arc y(t) = P(y + t s): the others by the Newton step,
        // the held ones by a gradient step scaled by ∇²F's diagonal (Bertsekas' projected Newton method).
        let mut full = vec![0.0; self.free.len()];
        for (a, g) in it.gy.iter().enumerate() {
            full[a] = -g / it.diag[a].max(1e-300);
        }
        for (&a, sa) in it.inactive.iter().zip(&s) {
            full[a] = *sa;
        }
        let start = self.weights.clone();
        let mut t = 1.0;
        for _ in 0..40 {
            let mut decrease = 0.0;
            for (a, &i) in self.free.iter().enumerate() {
                let w = start[i] * (t * full[a]).exp();
                self.weights[i] = self.bounds.map_or(w, |b| b.clamp(w));
                decrease -= it.gy[a] * (self.weights[i] / start[i]).ln();
            }
            let f = self.criterion.value(&self.weights);
            if f <= it.f - 1e-4 * decrease.max(-t * slope) {
                return Step::Taken(self.iterate());
            }
            t *= 0.5;
        }
        self.weights = start;
        Step::NoDescent
    }

    fn report(
        &self,
        it: Iterate,
        end: IterationEnd,
        before: f64,
        iterations: u64,
        reason: Cow<'static, str>,
    ) -> FairingReport {
        let outcome = match Outcome::of_iteration(end) {
            Outcome::VerifiedMinimum if it.inactive.len() < self.free.len() => Outcome::BoundedMinimum,
            o => o,
        };
        let active_bounds = match self.bounds {
            Some(b) => (0..self.free.len())
                .filter(|a| !it.inactive.contains(a))
                .map(|a| {
                    let i = self.free[a];
                    let side = b.side(self.weights[i]);
                    let bound = if side == Side::Lower { b.lo } else { b.hi };
                    ActiveBound { index: i, side, bound, multiplier: it.gw[i] }
                })
                .collect(),
            None => Vec::new(),
        };
        let gradient_norm = self.projected_gradient(&it.gy);
        FairingReport {
            outcome,
            active_bounds,
            before,
            after: it.f,
            iterations,
            weights: self.weights.clone(),
            gradient_norm,
            hessian_positive_definite: end.positive_definite,
            termination: reason,
            normalisation: None,
            corners: Vec::new(),
        }
    }
}

/// What a step did.
enum Step {
    Taken(Iterate),
    Rounding,
    NoDescent,
}
