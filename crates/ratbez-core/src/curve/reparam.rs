//! Rational-linear reparametrisations that keep the point set of a segment and change its weights
//! (thesis Props. 3.2 and 3.6).
//!
//! For ρ > 0 and c > 0 the weights ω̃_i = c ρ^i ω_i describe the same curve: since
//! ρ^i B_i^n(s) = C(n,i)(ρs)^i(1−s)^(n−i), dividing numerator and denominator by ((1−s)+ρs)^n gives
//! X̃(s) = X(t(s)) with t(s) = ρs / ((1−s) + ρs), a monotone bijection of [0, 1]. (The factor c cancels.)

use super::RationalBezier;
use crate::bernstein::binomial;
use crate::error::{CoreError, Result};

/// The map between the new parameter s and the old t: t = ρs / ((1−s) + ρs); weights scaled by c ρ^i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reparametrisation {
    /// ρ of ω_i → cρ^i ω_i.
    pub rho: f64,
    /// c of ω_i → cρ^i ω_i.
    pub scale: f64,
}

impl Reparametrisation {
    /// Old parameter t of new parameter s.
    pub fn old_of_new(&self, s: f64) -> f64 {
        self.rho * s / ((1.0 - s) + self.rho * s)
    }
    /// New parameter s of old parameter t (the inverse map, which has ρ replaced by 1/ρ).
    pub fn new_of_old(&self, t: f64) -> f64 {
        t / (self.rho * (1.0 - t) + t)
    }
    /// Apply to weights: ω̃_i = c ρ^i ω_i.
    pub fn apply(&self, weights: &[f64]) -> Vec<f64> {
        let mut r = self.scale;
        weights
            .iter()
            .map(|w| {
                let v = w * r;
                r *= self.rho;
                v
            })
            .collect()
    }
}

impl RationalBezier {
    /// Reparametrise with (ρ, c).
    pub fn reparametrised(&self, r: Reparametrisation) -> Result<RationalBezier> {
        self.with_weights(r.apply(self.weights()))
    }

    /// Standard form (thesis Prop. 3.2): the same points with ω_0 = ω_n = 1.
    ///
    /// ω̃_n/ω̃_0 = ρ^n ω_n/ω_0 = 1 gives ρ = (ω_0/ω_n)^(1/n), and c = 1/ω_0 gives ω̃_0 = 1. Both are positive
    /// for positive weights, so the standard form always exists and is unique.
    pub fn standard_form(&self) -> Result<(RationalBezier, Reparametrisation)> {
        let (w, r) = self.standard_weights()?;
        Ok((self.with_weights(w)?, r))
    }

    /// The weights of [`RationalBezier::standard_form`] (ends exactly 1) without building the segment,
    /// computed in logarithms (ω̃_i = exp(ln ω_i + i ln ρ − ln ω_0)) so that extreme but valid weights do not
    /// overflow on the way; an error if the result itself is not representable. Where ω_0 = ω_n already
    /// (a faired segment, unit weights), ρ = 1 and ω̃_i = ω_i/ω_0: one exact division, which leaves weights
    /// already in standard form untouched (the logarithms would move some by an ulp) and costs no ln and exp
    /// (a tenth of a fairing solve's setup).
    pub fn standard_weights(&self) -> Result<(Vec<f64>, Reparametrisation)> {
        let w = self.weights();
        let n = self.degree();
        if w[0] == w[n] {
            let mut wt: Vec<f64> = w.iter().map(|wi| wi / w[0]).collect();
            (wt[0], wt[n]) = (1.0, 1.0);
            return checked_standard(wt, Reparametrisation { rho: 1.0, scale: 1.0 / w[0] });
        }
        let ln_rho = (w[0].ln() - w[n].ln()) / n as f64;
        let ln_w0 = w[0].ln();
        let mut wt: Vec<f64> =
            w.iter().enumerate().map(|(i, wi)| (wi.ln() + i as f64 * ln_rho - ln_w0).exp()).collect();
        wt[0] = 1.0;
        wt[n] = 1.0;
        checked_standard(wt, Reparametrisation { rho: ln_rho.exp(), scale: 1.0 / w[0] })
    }

    /// The two-point form (thesis Prop. 3.6): the same points with weight function w̃(a) = w̃(b) = 1, for
    /// 0 < a < b < 1.
    ///
    /// Why a positive solution exists and is unique: with c_i = ω_i B_i(a), d_i = ω_i B_i(b) (all > 0),
    /// the ratio g(ρ) = w̃(a)/w̃(b) = Σ c_i ρ^i / Σ d_i ρ^i does not depend on c. The quotients
    /// c_i/d_i = (a/b)^i ((1−a)/(1−b))^(n−i) strictly decrease in i because a/b < 1 < (1−a)/(1−b). Then
    /// d ln g / d ln ρ = E_c\[i\] − E_d\[i\], the difference of the means of i under the distributions ∝ c_i ρ^i
    /// and ∝ d_i ρ^i; a decreasing likelihood ratio makes the first mean smaller, so ln g is strictly
    /// decreasing in σ = ln ρ, from n ln((1−a)/(1−b)) > 0 (ρ → 0) to n ln(a/b) < 0 (ρ → ∞). Hence exactly one
    /// root σ*, found here by bracketing and safeguarded Newton on the monotone function ln g(e^σ) (evaluated
    /// with log-sum-exp so that large |σ| cannot overflow); then c = 1/w̃(a).
    pub fn two_point_form(&self, a: f64, b: f64) -> Result<(RationalBezier, Reparametrisation)> {
        if !(a > 0.0 && a < b && b < 1.0) {
            return Err(CoreError::Invalid {
                path: crate::ElementPath::element("segment"),
                reason: format!("two-point reparametrisation needs 0 < a < b < 1, got a = {a}, b = {b}"),
            });
        }
        let n = self.degree();
        let w = self.weights();
        let log_c: Vec<f64> = (0..=n).map(|i| w[i].ln() + log_bernstein(n, i, a)).collect();
        let log_d: Vec<f64> = (0..=n).map(|i| w[i].ln() + log_bernstein(n, i, b)).collect();
        // f(σ) = ln Σ c_i e^{iσ} − ln Σ d_i e^{iσ}, f'(σ) = E_c[i] − E_d[i].
        let f = |s: f64| -> (f64, f64) {
            let (lc, mc) = log_sum_exp_mean(&log_c, s);
            let (ld, md) = log_sum_exp_mean(&log_d, s);
            (lc - ld, mc - md)
        };
        let (mut lo, mut hi) = (-1.0, 1.0);
        let mut k = 0;
        while f(lo).0 <= 0.0 || f(hi).0 >= 0.0 {
            lo *= 2.0;
            hi *= 2.0;
            k += 1;
            if k > 12 {
                return Err(CoreError::NoConvergence {
                    what: crate::ElementPath::element("segment"),
                    reason: "two-point reparametrisation: no bracket for ρ (weights too extreme)".into(),
                });
            }
        }
        let mut s = 0.5 * (lo + hi);
        for _ in 0..200 {
            let (v, dv) = f(s);
            if v > 0.0 {
                lo = s;
            } else {
                hi = s;
            }
            let mut next = s - v / dv;
            if !(next > lo && next < hi && next.is_finite()) {
                next = 0.5 * (lo + hi);
            }
            if (next - s).abs() < 1e-15 * (1.0 + s.abs()) || hi - lo < 1e-15 {
                s = next;
                break;
            }
            s = next;
        }
        let rho = s.exp();
        let (lc, _) = log_sum_exp_mean(&log_c, s);
        let r = Reparametrisation { rho, scale: (-lc).exp() };
        Ok((self.reparametrised(r)?, r))
    }
}

fn log_bernstein(n: usize, i: usize, t: f64) -> f64 {
    binomial(n, i).ln() + i as f64 * t.ln() + (n - i) as f64 * (1.0 - t).ln()
}

/// ln Σ e^{l_i + iσ} and the mean of i under the weights e^{l_i + iσ}.
fn log_sum_exp_mean(l: &[f64], s: f64) -> (f64, f64) {
    let m = l.iter().enumerate().map(|(i, li)| li + i as f64 * s).fold(f64::NEG_INFINITY, f64::max);
    let mut sum = 0.0;
    let mut mean = 0.0;
    for (i, li) in l.iter().enumerate() {
        let e = (li + i as f64 * s - m).exp();
        sum += e;
        mean += i as f64 * e;
    }
    (m + sum.ln(), mean / sum)
}

/// The standard weights `wt` with `r`, or an error naming the first weight that is not representable.
fn checked_standard(wt: Vec<f64>, r: Reparametrisation) -> Result<(Vec<f64>, Reparametrisation)> {
    if let Some(index) = wt.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(CoreError::Degenerate {
            what: crate::ElementPath::element("segment").weight(index),
            reason: "standard form: the weights are too extreme to normalise to end weights 1 in floating point".into(),
        });
    }
    Ok((wt, r))
}
