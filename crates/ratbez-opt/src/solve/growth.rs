//! exp(s) for the solver's steps in log-weights: a weight w goes to w·exp(s).
//!
//! Near a minimum the steps are small (a warm re-fair's last three are 4e-3, 6e-5 and 1e-8), and there the
//! Taylor polynomial of degree 6 is exact to the last bit that matters: for |s| ≤ 2⁻⁶ its remainder is at most
//! |s|⁷/7! · e^|s| ≤ 2⁻⁴²/5040 · 1.016 < 4.6e-17, below half an ulp of exp(s) ≥ e^(−1/64) > 0.98 (2⁻⁵⁴ ≈
//! 5.6e-17), and the evaluation adds at most about an ulp of rounding. It takes about half the time of libm's
//! `exp`, which is called at every step; larger steps take `exp` itself.

/// The largest |s| the polynomial is used for.
const TAYLOR_LIMIT: f64 = 1.0 / 64.0;

/// exp(s), within 2 ulp (the polynomial) or libm's accuracy (|s| > 2⁻⁶, NaN, ±∞).
pub(super) fn exp_step(s: f64) -> f64 {
    if s.abs() <= TAYLOR_LIMIT {
        // Estrin's scheme in s²: a dependency chain of 7 operations instead of Horner's 12.
        let s2 = s * s;
        (1.0 + s) + s2 * ((0.5 + s * (1.0 / 6.0)) + s2 * ((1.0 / 24.0 + s * (1.0 / 120.0)) + s2 * (1.0 / 720.0)))
    } else {
        s.exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn agrees_with_libm_to_two_ulp() {
        // A dense sweep of the polynomial's range, its ends and the sizes a solve's last steps have.
        let n = 200_000;
        let mut worst = 0;
        for k in -n..=n {
            let s = TAYLOR_LIMIT * k as f64 / n as f64;
            worst = worst.max(ulps(exp_step(s), s.exp()));
        }
        for s in [1e-300, 1e-16, 1.2e-8, 6.1e-5, 4.3e-3, TAYLOR_LIMIT, -TAYLOR_LIMIT] {
            worst = worst.max(ulps(exp_step(s), s.exp())).max(ulps(exp_step(-s), (-s).exp()));
        }
        assert!(worst <= 2, "{worst} ulp");
        assert_eq!(exp_step(0.0), 1.0);
    }

    #[test]
    fn leaves_large_and_special_steps_to_libm() {
        for s in [TAYLOR_LIMIT * 1.0001, 0.5, -3.0, 700.0, -800.0, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(exp_step(s), s.exp(), "{s}");
        }
        assert!(exp_step(f64::NAN).is_nan());
    }
}
