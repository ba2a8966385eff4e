//! Bernstein polynomials B_i^n(t) = C(n,i) t^i (1-t)^(n-i) (thesis (1.26), MIT 13.472, lecture 4, §4.3.2) and binomials.

mod roots;

pub use roots::bernstein_roots;

/// The largest n whose binomials are tabulated.
const TABLE_MAX: usize = 60;

/// C(n, k) for n ≤ 60, from Pascal's triangle in u64 (C(60, 30) < 2⁶³) rounded once to f64, at compile
/// time: the root isolation and the curvature extrema ask for rows of binomials of degree ~34 many times
/// a frame, and computing them by exact integer division was a third of a segment's extrema.
static TABLE: [[f64; TABLE_MAX + 1]; TABLE_MAX + 1] = pascal();

const fn pascal() -> [[f64; TABLE_MAX + 1]; TABLE_MAX + 1] {
    let mut exact = [[0u64; TABLE_MAX + 1]; TABLE_MAX + 1];
    let mut out = [[0.0; TABLE_MAX + 1]; TABLE_MAX + 1];
    let mut n = 0;
    while n <= TABLE_MAX {
        let mut k = 0;
        while k <= n {
            exact[n][k] = if k == 0 || k == n { 1 } else { exact[n - 1][k - 1] + exact[n - 1][k] };
            out[n][k] = exact[n][k] as f64;
            k += 1;
        }
        n += 1;
    }
    out
}

/// Binomial coefficient C(n, k) as f64: correctly rounded for n ≤ 60 (every n this library meets).
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    if n <= TABLE_MAX {
        return TABLE[n][k];
    }
    let k = k.min(n - k);
    let mut c = 1.0;
    for i in 0..k {
        c = c * (n - i) as f64 / (i + 1) as f64;
    }
    c.round()
}

/// All Bernstein values B_0^n(t) … B_n^n(t), computed by the triangular recurrence
/// B_i^n = (1-t) B_i^{n-1} + t B_{i-1}^{n-1}, which is stable for t in [0, 1].
pub fn bernstein_all(n: usize, t: f64) -> Vec<f64> {
    let mut b = vec![0.0; n + 1];
    b[0] = 1.0;
    let s = 1.0 - t;
    for j in 1..=n {
        let mut saved = 0.0;
        for bk in b.iter_mut().take(j) {
            let tmp = *bk;
            *bk = saved + s * tmp;
            saved = t * tmp;
        }
        b[j] = saved;
    }
    b
}

/// `table[k][i]` = d^k B_i^n / du^k at local t, for k = 0..=3, on an interval of length `span`:
/// d^k/dt^k B_i^n(t) = n!/(n−k)! Σ_{j=0}^{k} (−1)^(k−j) C(k,j) B_{i−j}^{n−k}(t) (the k-th forward difference
/// of the hodograph), and d/du = d/dt / span.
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

/// Largest degree [`basis_derivatives_fixed`] handles.
pub const FIXED_MAX_DEGREE: usize = 15;

/// [`basis_derivatives`] for n ≤ [`FIXED_MAX_DEGREE`] and orders ≤ `order`, into a stack table (no
/// allocation: this sits in the inner loop of patch evaluation). Uses the same formula: the Bernstein values
/// of degree n − k by the triangular recurrence, then the k-th forward difference.
pub fn basis_derivatives_fixed(n: usize, t: f64, span: f64, order: usize) -> [[f64; FIXED_MAX_DEGREE + 1]; 4] {
    debug_assert!(n <= FIXED_MAX_DEGREE);
    let mut out = [[0.0; FIXED_MAX_DEGREE + 1]; 4];
    let top = order.min(3).min(n);
    // Bernstein values of degree d, updated in place; the degrees n − top … n are kept.
    let mut b = [0.0; FIXED_MAX_DEGREE + 1];
    let mut keep = [[0.0; FIXED_MAX_DEGREE + 1]; 4];
    b[0] = 1.0;
    let s = 1.0 - t;
    if n <= top {
        keep[n] = b;
    }
    for d in 1..=n {
        for i in (1..=d).rev() {
            b[i] = s * b[i] + t * b[i - 1];
        }
        b[0] *= s;
        if d + top >= n {
            keep[n - d] = b;
        }
    }
    const BIN: [[f64; 4]; 4] = [[1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0], [1.0, 3.0, 3.0, 1.0]];
    for k in 0..=top {
        let bk = &keep[k];
        let falling: f64 = (0..k).map(|m| (n - m) as f64).product();
        let scale = falling / span.powi(k as i32);
        for i in 0..=n {
            let mut acc = 0.0;
            for j in 0..=k.min(i) {
                if i - j <= n - k {
                    let sign = if (k - j) % 2 == 0 { 1.0 } else { -1.0 };
                    acc += sign * BIN[k][j] * bk[i - j];
                }
            }
            out[k][i] = scale * acc;
        }
    }
    out
}

/// C(n, 0), …, C(n, n) (exact in u64 up to n = 60, then by the same recurrence in f64).
pub fn binomial_row(n: usize) -> Vec<f64> {
    if n <= TABLE_MAX {
        return TABLE[n][..=n].to_vec();
    }
    let mut b = Binomials::new(n);
    let mut r = vec![1.0; n + 1];
    for i in (0..n).rev() {
        r[i] = b.next_down(i);
    }
    r
}

/// Coefficients of the product of two scalar Bernstein polynomials of degrees `a.len()-1` and `b.len()-1`, in
/// the Bernstein basis of the summed degree: B_i^p B_j^q = C(p,i) C(q,j) / C(p+q,i+j) B_{i+j}^{p+q}.
pub fn bernstein_product(a: &[f64], b: &[f64]) -> Vec<f64> {
    let p = a.len() - 1;
    let q = b.len() - 1;
    // In the scaled basis C(n,i)B_i^n the product is a plain convolution; one row of binomials each.
    let row = |n: usize| -> std::borrow::Cow<'static, [f64]> {
        if n <= TABLE_MAX {
            std::borrow::Cow::Borrowed(&TABLE[n][..=n])
        } else {
            std::borrow::Cow::Owned(binomial_row(n))
        }
    };
    let (bp, bq, bs) = (row(p), row(q), row(p + q));
    let mut c = vec![0.0; p + q + 1];
    for (i, ai) in a.iter().zip(bp.iter()).map(|(x, c)| x * c).enumerate() {
        for (j, bj) in b.iter().zip(bq.iter()).map(|(x, c)| x * c).enumerate() {
            c[i + j] += ai * bj;
        }
    }
    c.iter_mut().zip(bs.iter()).for_each(|(x, b)| *x /= b);
    c
}

/// Value of a scalar Bernstein polynomial: Σ c_i C(n,i) tⁱ(1−t)ⁿ⁻ⁱ = (1−t)ⁿ Σ c_i C(n,i) sⁱ with
/// s = t/(1−t) by Horner's rule for t ≤ ½, and the mirror image for t > ½ (so |s| ≤ 1): O(n) and no
/// allocation, where de Casteljau is O(n²) — the root isolation evaluates often.
pub fn bernstein_eval(c: &[f64], t: f64) -> f64 {
    let n = c.len() - 1;
    if n == 0 {
        return c[0];
    }
    let horner = |coef: &dyn Fn(usize) -> f64, u: f64| {
        let s = u / (1.0 - u);
        let mut binom = Binomials::new(n);
        let mut acc = coef(n);
        for i in (0..n).rev() {
            acc = acc * s + coef(i) * binom.next_down(i);
        }
        acc * (1.0 - u).powi(n as i32)
    };
    if t <= 0.5 {
        horner(&|i| c[i], t)
    } else {
        horner(&|i| c[n - i], 1.0 - t)
    }
}

/// C(n, n), C(n, n − 1), … C(n, 0) in turn: from the table up to n = 60, else by the recurrence in f64.
pub(crate) struct Binomials {
    n: usize,
    approx: f64,
}

impl Binomials {
    pub(crate) fn new(n: usize) -> Self {
        Binomials { n, approx: 1.0 }
    }

    /// C(n, i) from the previous C(n, i + 1): C(n, i) = C(n, i + 1)(i + 1)/(n − i).
    pub(crate) fn next_down(&mut self, i: usize) -> f64 {
        if self.n <= TABLE_MAX {
            TABLE[self.n][i]
        } else {
            self.approx = self.approx * (i + 1) as f64 / (self.n - i) as f64;
            self.approx
        }
    }
}

/// Split a scalar Bernstein polynomial at t into the coefficients over [0, t] and over [t, 1].
pub fn bernstein_split(c: &[f64], t: f64) -> (Vec<f64>, Vec<f64>) {
    // de Casteljau in place: after level r the right piece's coefficient n − r is w[n − r], the left
    // piece's r is w[0]; the working array becomes the right piece.
    let n = c.len() - 1;
    let mut right = c.to_vec();
    let mut left = Vec::with_capacity(n + 1);
    left.push(right[0]);
    let s = 1.0 - t;
    for r in 1..=n {
        // On a slice of exactly the level's length the bounds checks go and the loop vectorises.
        let w = &mut right[..=n - r + 1];
        for i in 0..w.len() - 1 {
            w[i] = s * w[i] + t * w[i + 1];
        }
        left.push(right[0]);
    }
    (left, right)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The O(n) evaluation against de Casteljau's triangle, degrees 0–40, across [0, 1].
    #[test]
    fn horner_evaluation_matches_de_casteljau() {
        let casteljau = |c: &[f64], t: f64| {
            let mut w = c.to_vec();
            for r in 1..w.len() {
                for i in 0..w.len() - r {
                    w[i] = (1.0 - t) * w[i] + t * w[i + 1];
                }
            }
            w[0]
        };
        for n in 0..=40usize {
            let c: Vec<f64> = (0..=n).map(|i| ((i * 7919 + n * 104_729) % 997) as f64 / 498.5 - 1.0).collect();
            let size: f64 = c.iter().map(|v| v.abs()).sum();
            for k in 0..=50 {
                let t = k as f64 / 50.0;
                let (a, b) = (bernstein_eval(&c, t), casteljau(&c, t));
                assert!((a - b).abs() <= 1e-13 * size, "degree {n} at {t}: {a} vs {b}");
                // The root isolation's prepared form (second-order Horner), odd and even counts alike.
                let p = roots::Prepared::new(&c).eval(t);
                assert!((p - b).abs() <= 1e-13 * size, "prepared, degree {n} at {t}: {p} vs {b}");
            }
        }
    }

    /// The two pieces of a split are the polynomial on [0, t] and on [t, 1].
    #[test]
    fn a_split_is_the_polynomial_on_each_side() {
        for n in [0usize, 1, 2, 5, 17, 34] {
            let c: Vec<f64> = (0..=n).map(|i| ((i * 7919 + n * 104_729) % 997) as f64 / 498.5 - 1.0).collect();
            for t in [0.5, 0.3, 0.91] {
                let (l, r) = bernstein_split(&c, t);
                for k in 0..=20 {
                    let u = k as f64 / 20.0;
                    let (on_l, on_r) = (bernstein_eval(&c, t * u), bernstein_eval(&c, t + (1.0 - t) * u));
                    assert!((bernstein_eval(&l, u) - on_l).abs() < 1e-12, "degree {n}, t {t}, left at {u}");
                    assert!((bernstein_eval(&r, u) - on_r).abs() < 1e-12, "degree {n}, t {t}, right at {u}");
                }
            }
        }
    }

    #[test]
    fn binomials() {
        assert_eq!(binomial(5, 2), 10.0);
        assert_eq!(binomial(8, 0), 1.0);
        assert_eq!(binomial(3, 4), 0.0);
        assert_eq!(binomial(40, 20), 137846528820.0);
        // OEIS A000984: C(60, 30), beyond 2⁵³, correctly rounded.
        assert_eq!(binomial(60, 30), 118_264_581_564_861_424u64 as f64);
        // Every tabulated entry against the multiplicative formula in u128 (exact at each step).
        for n in 0..=TABLE_MAX {
            let mut c: u128 = 1;
            let row = binomial_row(n);
            for k in 0..=n {
                assert_eq!(binomial(n, k), c as f64, "C({n}, {k})");
                assert_eq!(row[k], c as f64, "row {n}, {k}");
                c = c * (n - k) as u128 / (k + 1) as u128;
            }
        }
        // Past the table, the recurrence in f64.
        assert!((binomial_row(64)[32] / 1.832_624_140_942_590_5e18 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn partition_of_unity_and_formula() {
        for n in 0..9 {
            let t = 0.37;
            let b = bernstein_all(n, t);
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            for (i, bi) in b.iter().enumerate() {
                let direct = binomial(n, i) * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32);
                assert!((bi - direct).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn basis_derivatives_against_central_differences() {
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

    #[test]
    fn fixed_tables_equal_the_allocating_ones() {
        for n in 0..=FIXED_MAX_DEGREE {
            for &t in &[0.0, 0.3, 1.0] {
                let a = basis_derivatives(n, t, 1.7);
                let b = basis_derivatives_fixed(n, t, 1.7, 3);
                for k in 0..4 {
                    for i in 0..=n {
                        assert!((a[k][i] - b[k][i]).abs() <= 1e-12 * (1.0 + a[k][i].abs()), "n {n} t {t} k {k} i {i}");
                    }
                }
            }
        }
    }
}
