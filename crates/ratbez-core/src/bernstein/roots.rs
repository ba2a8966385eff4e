//! Roots of scalar Bernstein polynomials in [0, 1]: isolation by subdivision, then a bracketing solve.

use super::{bernstein_split, Binomials};

/// Roots in [0, 1] of a scalar polynomial given by Bernstein coefficients, in increasing order.
///
/// Subdivision with the variation-diminishing property: a Bernstein polynomial has at most as many roots in
/// its interval as its coefficient sequence has sign changes. No sign change: no root. Exactly one: the
/// polynomial changes sign once, so a bracketing solve (bisection safeguarded regula falsi) finds it.
/// Otherwise split in halves. An identically-zero polynomial (all coefficients below `zero_tol`) has no
/// isolated roots and returns none.
pub fn bernstein_roots(c: &[f64], zero_tol: f64) -> Vec<f64> {
    let scale = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut roots = Vec::new();
    if scale <= zero_tol || !scale.is_finite() {
        return roots;
    }
    let c: Vec<f64> = c.iter().map(|x| x / scale).collect();
    roots_rec(&c, 0.0, 1.0, 0, &mut roots);
    roots.sort_by(f64::total_cmp);
    roots.dedup_by(|a, b| (*a - *b).abs() < 1e-10);
    roots
}

fn sign_changes(c: &[f64]) -> usize {
    let mut changes = 0;
    let mut last = 0.0;
    for &x in c {
        if x.abs() < 1e-300 {
            continue;
        }
        if last != 0.0 && (x > 0.0) != (last > 0.0) {
            changes += 1;
        }
        last = x;
    }
    changes
}

fn roots_rec(c: &[f64], lo: f64, hi: f64, depth: usize, out: &mut Vec<f64>) {
    let n = c.len() - 1;
    // A root exactly at the left end.
    if c[0].abs() < 1e-14 {
        out.push(lo);
    }
    let changes = sign_changes(c);
    if changes == 0 {
        return;
    }
    if changes == 1 && c[0].abs() >= 1e-14 && c[n].abs() >= 1e-14 {
        out.push(lo + (hi - lo) * bracket_root(c));
        return;
    }
    if depth > 60 || hi - lo < 1e-13 {
        out.push(0.5 * (lo + hi));
        return;
    }
    let (l, r) = bernstein_split(c, 0.5);
    let mid = 0.5 * (lo + hi);
    roots_rec(&l, lo, mid, depth + 1, out);
    roots_rec(&r, mid, hi, depth + 1, out);
}

/// The single sign change of a Bernstein polynomial on [0, 1] whose end values have opposite signs: the
/// Illinois variant of regula falsi (an end kept twice in a row has its value halved, so neither end
/// stalls), which keeps the bracket and converges superlinearly — a dozen evaluations, not hundreds.
/// Two safeguards, both keeping the bracket: a bracket that has not halved in three evaluations is
/// bisected (regula falsi creeps from an end where the polynomial bends hard), and an iterate whose value
/// is within the evaluation's rounding error, 2nε·max|c|, is the root as far as f64 can tell (the last
/// halvings of the bracket below it would only chase rounding).
fn bracket_root(c: &[f64]) -> f64 {
    let n = c.len() - 1;
    let p = Prepared::new(c);
    let noise = 2.0 * n as f64 * f64::EPSILON * c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (mut a, mut b) = (0.0, 1.0);
    let (mut fa, mut fb) = (c[0], c[n]);
    let mut kept = 0i8;
    let mut previous = f64::NAN;
    // The bracket's width three evaluations ago, and the evaluations since.
    let (mut width, mut since) = (1.0, 0);
    for _ in 0..200 {
        let mut m = (a * fb - b * fa) / (fb - fa);
        if !(m > a && m < b) || since == 3 {
            m = 0.5 * (a + b);
        }
        if since == 3 {
            (width, since) = (b - a, 0);
        }
        // Converged when the iterate stops moving (regula falsi keeps one end far away for a while, so
        // the bracket alone would ask for many more evaluations than the root's precision needs).
        if (m - previous).abs() <= 1e-14 {
            return m;
        }
        previous = m;
        let fm = p.eval(m);
        if fm.abs() <= noise || b - a < 1e-15 {
            return m;
        }
        if (fm > 0.0) == (fa > 0.0) {
            a = m;
            fa = fm;
            if kept == 1 {
                fb *= 0.5;
            }
            kept = 1;
        } else {
            b = m;
            fb = fm;
            if kept == -1 {
                fa *= 0.5;
            }
            kept = -1;
        }
        if b - a <= 0.5 * width {
            (width, since) = (b - a, 0);
        } else {
            since += 1;
        }
        if b - a <= 4.0 * f64::EPSILON * m.abs().max(f64::MIN_POSITIVE) {
            return 0.5 * (a + b);
        }
    }
    0.5 * (a + b)
}

/// A Bernstein polynomial prepared for many evaluations: c_i C(n,i) from both ends, for the Horner form
/// of [`bernstein_eval`].
pub(super) struct Prepared {
    forward: Vec<f64>,
    backward: Vec<f64>,
}

impl Prepared {
    pub(super) fn new(c: &[f64]) -> Self {
        let n = c.len() - 1;
        let mut b = Binomials::new(n);
        let mut binom = vec![1.0; n + 1];
        for i in (0..n).rev() {
            binom[i] = b.next_down(i);
        }
        let forward: Vec<f64> = c.iter().zip(&binom).map(|(x, b)| x * b).collect();
        let backward = forward.iter().rev().copied().collect();
        Prepared { forward, backward }
    }

    pub(super) fn eval(&self, t: f64) -> f64 {
        let n = self.forward.len() - 1;
        let (coef, u) = if t <= 0.5 { (&self.forward, t) } else { (&self.backward, 1.0 - t) };
        let s = u / (1.0 - u);
        // Second-order Horner: the even and the odd coefficients in s² as two independent chains (half
        // the latency of one chain of n steps; the root isolation's evaluations are latency-bound).
        let s2 = s * s;
        // With an odd number of coefficients the top one (of even index) starts the even chain.
        let (body, mut even) = match coef.len() % 2 {
            1 => (&coef[..coef.len() - 1], coef[coef.len() - 1]),
            _ => (&coef[..], 0.0),
        };
        let mut odd = 0.0;
        for pair in body.rchunks_exact(2) {
            even = even * s2 + pair[0];
            odd = odd * s2 + pair[1];
        }
        let acc = even + s * odd;
        acc * (1.0 - u).powi(n as i32)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{bernstein_eval, bernstein_product};
    use super::*;

    #[test]
    fn roots_of_known_polynomial() {
        // (t - 0.2)(t - 0.5)(t - 0.9) in Bernstein form: sample and convert via the product rule.
        let f1 = [-0.2, 0.8];
        let f2 = [-0.5, 0.5];
        let f3 = [-0.9, 0.1];
        let c = bernstein_product(&bernstein_product(&f1, &f2), &f3);
        let r = bernstein_roots(&c, 1e-300);
        assert_eq!(r.len(), 3, "{r:?}");
        for (got, want) in r.iter().zip([0.2, 0.5, 0.9]) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        // Product matches pointwise.
        for t in [0.0, 0.3, 0.77, 1.0] {
            let direct = (t - 0.2) * (t - 0.5) * (t - 0.9);
            assert!((bernstein_eval(&c, t) - direct).abs() < 1e-14);
        }
    }

    #[test]
    fn no_roots_for_positive_polynomial() {
        assert!(bernstein_roots(&[1.0, -0.1, 1.0], 1e-300).is_empty());
        assert!(bernstein_roots(&[0.0, 0.0], 1e-300).is_empty());
    }
}
