//! Derivatives of the Bernstein basis at one parameter, the fixed coefficients of the criteria.
//!
//! d^k/dt^k B_i^n(t) = n!/(n−k)! Σ_{j=0}^{k} (−1)^(k−j) C(k,j) B_{i−j}^{n−k}(t) (the k-th forward difference
//! of the hodograph), and d/du = d/dt / (u1 − u0).

use ratbez_core::bernstein::{bernstein_all, binomial};

/// `table[k][i]` = d^k B_i^n / du^k at t, for k = 0..=3, on an interval of length `span`.
pub fn basis_derivatives(n: usize, t: f64, span: f64) -> [Vec<f64>; 4] {
    let mut table: [Vec<f64>; 4] = Default::default();
    for (k, row) in table.iter_mut().enumerate() {
        *row = vec![0.0; n + 1];
        if k > n {
            continue;
        }
        let b = bernstein_all(n - k, t);
        let falling: f64 = (0..k).map(|m| (n - m) as f64).product();
        let scale = falling / span.powi(k as i32);
        for (i, r) in row.iter_mut().enumerate() {
            let mut s = 0.0;
            for j in 0..=k {
                if j <= i && i - j <= n - k {
                    let sign = if (k - j) % 2 == 0 { 1.0 } else { -1.0 };
                    s += sign * binomial(k, j) * b[i - j];
                }
            }
            *r = scale * s;
        }
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn against_central_differences() {
        let n = 5;
        let t = 0.37;
        let h = 1e-4;
        let tab = basis_derivatives(n, t, 1.0);
        let d0 = |t: f64| bernstein_all(n, t);
        for i in 0..=n {
            assert!((tab[0][i] - d0(t)[i]).abs() < 1e-15);
            let fd1 = (d0(t + h)[i] - d0(t - h)[i]) / (2.0 * h);
            assert!((tab[1][i] - fd1).abs() < 1e-6);
            let fd2 = (d0(t + h)[i] - 2.0 * d0(t)[i] + d0(t - h)[i]) / (h * h);
            assert!((tab[2][i] - fd2).abs() < 1e-4);
        }
        let t2 = basis_derivatives(n, t, 2.0);
        assert!((t2[3][2] * 8.0 - tab[3][2]).abs() < 1e-12);
    }
}
