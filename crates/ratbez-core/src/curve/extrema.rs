//! Curvature extrema of rational segments, exactly: the roots of dκ/dt as a polynomial in Bernstein form,
//! isolated by subdivision. Planar segments (in a plane z = const) have a signed curvature; any other
//! segment the curvature κ ≥ 0 of space curves.
//!
//! With P = (wx, wy, w) as in [`super::inflection`], X' = q/w² where q = p'w − pw' (p = (wx, wy)), and
//! X'×X'' = D/w³ with D = det[P, P', P'']; so the signed curvature is κ = w³D/|q|³. Differentiating,
//! κ' = [|q|²(3w'D + wD') − 3wD (q·q')] · w²/|q|⁵, and as w > 0 and |q| > 0 on a regular segment, the
//! extrema are the sign changes of M = |q|²(3w'D + wD') − 3wD(q·q'), a polynomial of degree ≤ 8n − 6
//! written here in the Bernstein basis of that degree from products of P, P', P'' and their derivatives.
//!
//! In space, with p = wX now three coordinates and q = p'w − pw' the same way: X'' = (q'w − 2qw')/w³, so
//! X'×X'' = (q×q')/w⁴ (q×q vanishes) and κ = w²|C|/|q|³ with C = q×q', C' = q×q''. Then
//! (κ²)' = w³|q|⁻⁸ · 2[(2w'|C|² + w C·C')|q|² − 3w|C|²(q·q')], and where κ > 0 the extrema of κ are
//! the sign changes of M₃ = (2w'|C|² + w C·C')|q|² − 3w|C|²(q·q'), of degree ≤ 13n − 9 (a point of
//! zero curvature, κ's minimum 0, is one of them).

use glam::DVec3;

use super::RationalBezier;
use crate::bernstein::{bernstein_roots, binomial_row};

/// A local maximum or minimum of the signed curvature inside a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvatureExtremum {
    /// The local parameter in (0, 1).
    pub t: f64,
    /// The curvature there: signed for a segment in a plane z = const (positive turning counter-clockwise
    /// in the xy plane), else κ ≥ 0.
    pub curvature: f64,
    /// The point of the curve there.
    pub point: DVec3,
    /// A maximum of the signed curvature (else a minimum).
    pub maximum: bool,
}

// The polynomial algebra below works in the scaled Bernstein basis t^i (1 − t)^(n−i): a coefficient is
// s_i = C(n, i) c_i, so a product is a plain convolution (t^i(1−t)^(m−i) · t^j(1−t)^(n−j) =
// t^(i+j)(1−t)^(m+n−i−j)), with no binomial in the inner loop and no table to build; the signs of the
// coefficients, which the root isolation counts, are those of the Bernstein form. Only the final M is
// converted back (one row of binomials) for the subdivision.

/// d/dt in the scaled basis: s'_i = (i + 1) s_{i+1} − (n − i) s_i (from p' = n Σ (c_{i+1} − c_i) B_i^{n−1}
/// and n C(n−1, i) = (i + 1) C(n, i + 1) = (n − i) C(n, i)).
fn derivative(s: &[f64]) -> Vec<f64> {
    let n = s.len() - 1;
    if n == 0 {
        return vec![0.0];
    }
    (0..n).map(|i| (i + 1) as f64 * s[i + 1] - (n - i) as f64 * s[i]).collect()
}

fn add(a: &[f64], b: &[f64], k: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + k * y).collect()
}

/// The product in the scaled basis: a convolution.
fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

/// Scaled coefficients from Bernstein ones, and back.
fn scaled(c: &[f64]) -> Vec<f64> {
    c.iter().zip(binomial_row(c.len() - 1)).map(|(x, b)| x * b).collect()
}

fn unscaled(s: &[f64]) -> Vec<f64> {
    s.iter().zip(binomial_row(s.len() - 1)).map(|(x, b)| x / b).collect()
}

fn value(c: &[f64], t: f64) -> f64 {
    crate::bernstein::bernstein_eval(c, t)
}

impl RationalBezier {
    /// The extrema in (0, 1) of the curvature: signed for a segment in a plane z = const, κ ≥ 0 for any
    /// other (empty for degree < 2: a line has κ = 0).
    pub fn curvature_extrema(&self) -> Vec<CurvatureExtremum> {
        if self.degree() < 2 {
            return Vec::new();
        }
        if self.is_planar_xy() {
            self.planar_extrema()
        } else {
            self.space_extrema()
        }
    }

    /// The homogeneous coordinates (wx, wy, wz relative to the first point, and w) as scaled Bernstein
    /// coefficients.
    fn relative_homogeneous(&self) -> [Vec<f64>; 4] {
        let o = self.points()[0];
        let comp = |f: &dyn Fn(DVec3, f64) -> f64| -> Vec<f64> {
            self.points().iter().zip(self.weights()).map(|(p, w)| f(*p - o, *w)).collect()
        };
        [comp(&|p, w| p.x * w), comp(&|p, w| p.y * w), comp(&|p, w| p.z * w), comp(&|_, w| w)].map(|c| scaled(&c))
    }

    fn space_extrema(&self) -> Vec<CurvatureExtremum> {
        let [x, y, z, w] = self.relative_homogeneous();
        let minor = |a: &[f64], b: &[f64], c: &[f64], d: &[f64]| add(&mul(a, b), &mul(c, d), -1.0);
        let w1 = derivative(&w);
        // q = p'w − pw' per coordinate, and its first two derivatives.
        let q: Vec<Vec<f64>> = [&x, &y, &z].iter().map(|p| minor(&derivative(p), &w, p, &w1)).collect();
        let q1: Vec<Vec<f64>> = q.iter().map(|c| derivative(c)).collect();
        let q2: Vec<Vec<f64>> = q1.iter().map(|c| derivative(c)).collect();
        let cross = |a: &[Vec<f64>], b: &[Vec<f64>]| -> Vec<Vec<f64>> {
            (0..3).map(|i| minor(&a[(i + 1) % 3], &b[(i + 2) % 3], &a[(i + 2) % 3], &b[(i + 1) % 3])).collect()
        };
        let dot = |a: &[Vec<f64>], b: &[Vec<f64>]| -> Vec<f64> {
            add(&add(&mul(&a[0], &b[0]), &mul(&a[1], &b[1]), 1.0), &mul(&a[2], &b[2]), 1.0)
        };
        let (c, c1) = (cross(&q, &q1), cross(&q, &q2));
        let (cc, ccp, qq, qqp) = (dot(&c, &c), dot(&c, &c1), dot(&q, &q), dot(&q, &q1));
        let wcc = mul(&w1, &cc);
        let inner = add(&add(&wcc, &wcc, 1.0), &mul(&w, &ccp), 1.0);
        let (t1, t2) = (mul(&qq, &inner), mul(&mul(&w, &cc), &qqp));
        let m = add(&t1, &t2, -3.0);
        self.sign_changes(&unscaled(&m), &unscaled(&t1), &unscaled(&t2), |f, _| f.curvature)
    }

    /// The sign changes of M = t1 − 3 t2 in (0, 1) as extrema, with `curvature` giving κ at each from the
    /// segment's frame and derivatives.
    fn sign_changes(
        &self,
        m: &[f64],
        t1: &[f64],
        t2: &[f64],
        curvature: impl Fn(&super::Frame, &[DVec3; 4]) -> f64,
    ) -> Vec<CurvatureExtremum> {
        // M is a difference of two large terms that cancel where κ is constant (a circle): zero is judged
        // against their size, not against M's.
        let scale = t1.iter().chain(t2).fold(0.0f64, |s, v| s.max(v.abs()));
        bernstein_roots(m, 1e-11 * scale)
            .into_iter()
            .filter(|&t| t > 0.0 && t < 1.0)
            .filter_map(|t| {
                // Only sign changes of κ' are extrema (a double root is a flat point of κ).
                let h = 1e-7_f64.max(t * 1e-9);
                let (before, after) = (value(m, (t - h).max(0.0)), value(m, (t + h).min(1.0)));
                (before * after < 0.0).then(|| {
                    let f = super::ParamCurve::frame(self, t);
                    let d = self.eval_d3(t);
                    CurvatureExtremum { t, curvature: curvature(&f, &d), point: f.point, maximum: before > 0.0 }
                })
            })
            .collect()
    }

    fn planar_extrema(&self) -> Vec<CurvatureExtremum> {
        let [x, y, _, w] = self.relative_homogeneous();
        let (x1, y1, w1) = (derivative(&x), derivative(&y), derivative(&w));
        let (x2, y2, w2) = (derivative(&x1), derivative(&y1), derivative(&w1));
        // D = x(y'w'' − w'y'') − y(x'w'' − w'x'') + w(x'y'' − y'x'').
        let minor = |a: &[f64], b: &[f64], c: &[f64], d: &[f64]| add(&mul(a, b), &mul(c, d), -1.0);
        let d = add(
            &add(&mul(&x, &minor(&y1, &w2, &w1, &y2)), &mul(&y, &minor(&x1, &w2, &w1, &x2)), -1.0),
            &mul(&w, &minor(&x1, &y2, &y1, &x2)),
            1.0,
        );
        // q = p'w − pw', per coordinate; |q|² and q·q'.
        let (qx, qy) = (minor(&x1, &w, &x, &w1), minor(&y1, &w, &y, &w1));
        let q2 = add(&mul(&qx, &qx), &mul(&qy, &qy), 1.0);
        let qq = add(&mul(&qx, &derivative(&qx)), &mul(&qy, &derivative(&qy)), 1.0);
        // 3w'D + wD'.
        let wd = mul(&w1, &d);
        let inner = add(&add(&wd, &wd, 2.0), &mul(&w, &derivative(&d)), 1.0);
        let (t1, t2) = (mul(&q2, &inner), mul(&mul(&w, &d), &qq));
        let m = add(&t1, &t2, -3.0);
        self.sign_changes(&unscaled(&m), &unscaled(&t1), &unscaled(&t2), |f, d| {
            if d[1].cross(d[2]).z < 0.0 {
                -f.curvature
            } else {
                f.curvature
            }
        })
    }
}
