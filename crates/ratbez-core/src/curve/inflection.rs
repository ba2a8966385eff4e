//! Inflection points of planar rational segments, exactly (issue 10's analysis).
//!
//! With the homogeneous curve P(t) = (w x, w y, w) = Σ P_i B_i^n(t), X = (x, y), the signed curvature has
//! the sign of D(t) = det[P, P', P''] / w³: from P = wX̂ (X̂ = (x, y, 1)), P' = w'X̂ + wX̂', P'' = w''X̂ +
//! 2w'X̂' + wX̂'', and the determinant is multilinear and vanishes with a repeated column, so
//! det[P, P', P''] = w³ det[X̂, X̂', X̂''] = w³ (x'y'' − y'x''). Hence, w > 0, the inflections are the sign
//! changes of the polynomial det[P, P', P''] of degree ≤ 3n − 3, written in the Bernstein basis of that
//! degree by products of P (degree n), the hodograph P' (n − 1) and P'' (n − 2), and isolated by
//! subdivision ([`crate::bernstein::bernstein_roots`]), not by sampling.

use glam::DVec3;

use super::RationalBezier;
use crate::bernstein::{bernstein_product, bernstein_roots};

/// One inflection: local parameter and point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inflection {
    /// The local parameter in (0, 1).
    pub t: f64,
    /// The point of the curve there.
    pub point: DVec3,
}

impl RationalBezier {
    /// Whether every control point lies in the plane z = z(b0) (the plane the document's 2-D points use).
    pub fn is_planar_xy(&self) -> bool {
        let z = self.points()[0].z;
        self.points().iter().all(|p| p.z == z)
    }

    /// The inflection points in (0, 1) of a segment in a plane z = const, where the signed curvature
    /// changes sign; empty for degree < 3 (a conic has none) and for curves outside such a plane.
    pub fn inflections(&self) -> Vec<Inflection> {
        let n = self.degree();
        if n < 3 || !self.is_planar_xy() {
            return Vec::new();
        }
        // Homogeneous (x, y, w) control points; x, y relative to b0 (translations do not change the roots).
        let o = self.points()[0];
        let h: Vec<[f64; 3]> =
            self.points().iter().zip(self.weights()).map(|(p, w)| [(p.x - o.x) * w, (p.y - o.y) * w, *w]).collect();
        let comp = |k: usize| -> [Vec<f64>; 3] {
            let p: Vec<f64> = h.iter().map(|q| q[k]).collect();
            let d1: Vec<f64> = (0..n).map(|i| n as f64 * (p[i + 1] - p[i])).collect();
            let d2: Vec<f64> = (0..n - 1).map(|i| (n * (n - 1)) as f64 * (p[i + 2] - 2.0 * p[i + 1] + p[i])).collect();
            [p, d1, d2]
        };
        let [x, y, w] = [comp(0), comp(1), comp(2)];
        // det[P, P', P''] expanded along the first column: x(y'w'' − w'y'') − y(x'w'' − w'x'') + w(x'y'' − y'x'').
        let term = |a: &[f64], b: &[f64], c: &[f64], d: &[f64], e: &[f64]| -> Vec<f64> {
            let l = bernstein_product(b, c);
            let r = bernstein_product(d, e);
            let minor: Vec<f64> = l.iter().zip(&r).map(|(u, v)| u - v).collect();
            bernstein_product(a, &minor)
        };
        let t1 = term(&x[0], &y[1], &w[2], &w[1], &y[2]);
        let t2 = term(&y[0], &x[1], &w[2], &w[1], &x[2]);
        let t3 = term(&w[0], &x[1], &y[2], &y[1], &x[2]);
        let det: Vec<f64> = t1.iter().zip(&t2).zip(&t3).map(|((a, b), c)| a - b + c).collect();
        let scale = det.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let value = |t: f64| {
            crate::bernstein::bernstein_all(det.len() - 1, t).iter().zip(&det).map(|(b, c)| b * c).sum::<f64>()
        };
        bernstein_roots(&det, 1e-13 * scale)
            .into_iter()
            .filter(|&t| t > 0.0 && t < 1.0)
            // A root where the sign does not change (a flat point) is no inflection.
            .filter(|&t| {
                let d = 1e-7_f64.max(t * 1e-9);
                value((t - d).max(0.0)) * value((t + d).min(1.0)) < 0.0
            })
            .map(|t| Inflection { t, point: super::ParamCurve::eval(self, t) })
            .collect()
    }
}
