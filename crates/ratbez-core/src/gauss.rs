//! Gauss–Legendre quadrature rules.
//!
//! An m-point rule integrates polynomials of degree 2m−1 exactly; for a function analytic in a Bernstein
//! ellipse around the interval its error decays like ρ^(−2m). Every integrand in ratbez (speeds and energy
//! densities of rational curves with positive weights) is analytic on the closed interval, so doubling
//! m or halving the interval gives a reliable error estimate, which [`integrate_adaptive`] uses.

use std::sync::OnceLock;

/// Nodes on [-1, 1] and weights of the m-point Gauss–Legendre rule, by Newton's method on P_m.
pub fn gauss_legendre(m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; m];
    let mut w = vec![0.0; m];
    for i in 0..m.div_ceil(2) {
        // Tricomi's initial guess for the i-th root.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(m, z);
            dp = d;
            let dz = p / d;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(m, z);
        dp = if d != 0.0 { d } else { dp };
        x[i] = -z;
        x[m - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[m - 1 - i] = wi;
    }
    (x, w)
}

/// P_m(z) and P_m'(z) by the three-term recurrence.
fn legendre(m: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    if m == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=m {
        let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    let d = m as f64 * (z * p1 - p0) / (z * z - 1.0);
    (p1, d)
}

/// A cached rule of `m` points, for m in 1..=64.
pub fn rule(m: usize) -> &'static (Vec<f64>, Vec<f64>) {
    static RULES: [OnceLock<(Vec<f64>, Vec<f64>)>; 65] = [const { OnceLock::new() }; 65];
    RULES[m.clamp(1, 64)].get_or_init(|| gauss_legendre(m.clamp(1, 64)))
}

/// ∫_a^b f with the m-point rule.
pub fn integrate(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64, m: usize) -> f64 {
    let (x, w) = rule(m);
    let h = 0.5 * (b - a);
    let c = 0.5 * (a + b);
    x.iter().zip(w).map(|(xi, wi)| wi * f(c + h * xi)).sum::<f64>() * h
}

/// Adaptive ∫_a^b f to a relative tolerance `rel` (and absolute floor `abs`).
///
/// On each interval the 10-point rule on the whole is compared with the 10-point rule on both halves; where
/// they agree to the tolerance the halves' sum is accepted. For analytic integrands the halves' error is
/// smaller than the difference by a factor that grows quickly with the rule size (about 2^20 for
/// polynomial-like behaviour), so the difference is a conservative estimate of the accepted value's error.
/// Returns the integral and the estimated absolute error.
pub fn integrate_adaptive(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, rel: f64, abs: f64) -> (f64, f64) {
    const M: usize = 10;
    let whole = integrate(&mut f, a, b, M);
    let mut total = 0.0;
    let mut err = 0.0;
    let mut stack = vec![(a, b, whole, 0u32)];
    // Tolerance relative to the magnitude of the first estimate; tightened as the total becomes known.
    let scale = whole.abs().max(abs);
    while let Some((lo, hi, est, depth)) = stack.pop() {
        let mid = 0.5 * (lo + hi);
        let l = integrate(&mut f, lo, mid, M);
        let r = integrate(&mut f, mid, hi, M);
        let diff = (l + r - est).abs();
        let share = (hi - lo) / (b - a);
        if diff <= (rel * scale).max(abs) * share || depth >= 40 {
            total += l + r;
            err += diff;
        } else {
            stack.push((mid, hi, r, depth + 1));
            stack.push((lo, mid, l, depth + 1));
        }
    }
    (total, err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_is_exact_for_polynomials() {
        for m in 1..12 {
            for p in 0..(2 * m) {
                let got = integrate(&mut |x| x.powi(p as i32), 0.0, 1.0, m);
                assert!((got - 1.0 / (p as f64 + 1.0)).abs() < 1e-13, "m={m} p={p}");
            }
        }
    }

    #[test]
    fn adaptive_on_peaked_function() {
        // ∫_0^1 1/(1e-4 + x^2) dx = 100 atan(100).
        let (v, _) = integrate_adaptive(|x| 1.0 / (1e-4 + x * x), 0.0, 1.0, 1e-12, 0.0);
        let exact = 100.0 * 100.0f64.atan();
        assert!(((v - exact) / exact).abs() < 1e-11, "{v} vs {exact}");
    }
}
