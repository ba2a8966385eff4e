//! Monomial (Ferguson), Hermite–Coons and Bézier forms (MIT 13.472, lecture 4, §4.3.1-4.3.4, "Basis conversion").
//!
//! Bernstein to monomial: expanding B_i^n(t) = C(n,i) t^i (1−t)^(n−i) binomially gives
//! a_j = C(n,j) Σ_{i≤j} (−1)^(j−i) C(j,i) b_i = C(n,j) Δ^j b_0, and conversely t^j = Σ_{i≥j} C(i,j)/C(n,j) B_i^n,
//! so b_i = Σ_{j≤i} C(i,j)/C(n,j) a_j.

use glam::DVec3;

use crate::bernstein::binomial;
use crate::curve::RationalBezier;
use crate::error::{CoreError, Result};

/// A polynomial curve R(u) = Σ a_j u^j (Ferguson / power form (4.3)).
#[derive(Debug, Clone, PartialEq)]
pub struct MonomialCurve {
    /// a_0 … a_n.
    pub coefficients: Vec<DVec3>,
}

impl MonomialCurve {
    /// R(u) by Horner's rule.
    pub fn eval(&self, u: f64) -> DVec3 {
        self.coefficients.iter().rev().fold(DVec3::ZERO, |acc, a| acc * u + *a)
    }
    /// The derivative curve.
    pub fn derivative(&self) -> MonomialCurve {
        let c = self.coefficients.iter().enumerate().skip(1).map(|(j, a)| *a * j as f64).collect();
        MonomialCurve { coefficients: c }
    }
    /// The Bézier control points of the same polynomial on [0, 1].
    pub fn to_bezier(&self) -> Vec<DVec3> {
        monomial_to_bezier(&self.coefficients)
    }
}

/// Monomial coefficients a_j of the Bézier curve with control points `b`.
pub fn bezier_to_monomial(b: &[DVec3]) -> Vec<DVec3> {
    let n = b.len() - 1;
    (0..=n)
        .map(|j| {
            let mut d = DVec3::ZERO;
            for (i, bi) in b.iter().enumerate().take(j + 1) {
                let s = if (j - i) % 2 == 0 { 1.0 } else { -1.0 };
                d += s * binomial(j, i) * *bi;
            }
            binomial(n, j) * d
        })
        .collect()
}

/// Bézier control points of the polynomial Σ a_j u^j on [0, 1].
pub fn monomial_to_bezier(a: &[DVec3]) -> Vec<DVec3> {
    let n = a.len() - 1;
    (0..=n).map(|i| (0..=i).fold(DVec3::ZERO, |acc, j| acc + binomial(i, j) / binomial(n, j) * a[j])).collect()
}

/// The matrix M_B of MIT 13.472, lecture 4, for degree n: rows are powers u^n … u^0 (the notes' order), columns b_0 … b_n,
/// so that R(u) = [u^n … 1] M_B [b_0 … b_n]^T. For n = 3 it is
/// `[[−1,3,−3,1],[3,−6,3,0],[−3,3,0,0],[1,0,0,0]]`.
pub fn bezier_matrix(n: usize) -> Vec<Vec<f64>> {
    (0..=n)
        .rev()
        .map(|j| {
            (0..=n)
                .map(|i| {
                    if i > j {
                        0.0
                    } else {
                        let s = if (j - i) % 2 == 0 { 1.0 } else { -1.0 };
                        s * binomial(n, j) * binomial(j, i)
                    }
                })
                .collect()
        })
        .collect()
}

/// M_H of MIT 13.472, lecture 4, §4.3.3: R(u) = [u³ u² u 1] M_H [R(0) R(1) Ṙ(0) Ṙ(1)]^T.
pub const HERMITE_MATRIX: [[f64; 4]; 4] =
    [[2.0, -2.0, 1.0, 1.0], [-3.0, 3.0, -2.0, -1.0], [0.0, 0.0, 1.0, 0.0], [1.0, 0.0, 0.0, 0.0]];

/// A Hermite–Coons cubic (MIT 13.472, lecture 4, (4.4)): end points and end tangents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteCubic {
    /// The point at t = 0.
    pub p0: DVec3,
    /// The point at t = 1.
    pub p1: DVec3,
    /// The tangent at t = 0.
    pub t0: DVec3,
    /// The tangent at t = 1.
    pub t1: DVec3,
}

impl HermiteCubic {
    /// The blending functions η_0 … η_3 at u.
    pub fn basis(u: f64) -> [f64; 4] {
        let (u2, u3) = (u * u, u * u * u);
        [1.0 - 3.0 * u2 + 2.0 * u3, 3.0 * u2 - 2.0 * u3, u - 2.0 * u2 + u3, u3 - u2]
    }
    /// R(u) = R(0)η_0 + R(1)η_1 + Ṙ(0)η_2 + Ṙ(1)η_3.
    pub fn eval(&self, u: f64) -> DVec3 {
        let e = Self::basis(u);
        self.p0 * e[0] + self.p1 * e[1] + self.t0 * e[2] + self.t1 * e[3]
    }
    /// Ferguson coefficients F_M = M_H F_H (a_0 … a_3).
    pub fn to_monomial(&self) -> MonomialCurve {
        let f = [self.p0, self.p1, self.t0, self.t1];
        let row = |r: usize| (0..4).fold(DVec3::ZERO, |acc, c| acc + HERMITE_MATRIX[r][c] * f[c]);
        // Rows of M_H are u³, u², u, 1.
        MonomialCurve { coefficients: vec![row(3), row(2), row(1), row(0)] }
    }
    /// Bézier points: b_0 = R(0), b_1 = R(0) + Ṙ(0)/3, b_2 = R(1) − Ṙ(1)/3, b_3 = R(1) (from Ṙ(0) = 3(b_1 − b_0)).
    pub fn to_bezier(&self) -> [DVec3; 4] {
        [self.p0, self.p0 + self.t0 / 3.0, self.p1 - self.t1 / 3.0, self.p1]
    }
    /// The Hermite data of a cubic Bézier curve.
    pub fn from_bezier(b: &[DVec3; 4]) -> HermiteCubic {
        HermiteCubic { p0: b[0], p1: b[3], t0: 3.0 * (b[1] - b[0]), t1: 3.0 * (b[3] - b[2]) }
    }
    /// As a (polynomial) [`RationalBezier`] segment.
    pub fn to_segment(&self) -> Result<RationalBezier> {
        let b = self.to_bezier();
        if b.iter().any(|p| !p.is_finite()) {
            return Err(CoreError::NonFinitePoint { what: crate::ElementPath::element("Hermite cubic").point(0) });
        }
        RationalBezier::polynomial(b.to_vec())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_round_trip_and_agree() {
        let b = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 2.0, 0.5),
            DVec3::new(3.0, -1.0, 2.0),
            DVec3::new(4.0, 1.0, 0.0),
        ];
        let m = MonomialCurve { coefficients: bezier_to_monomial(&b) };
        let seg = RationalBezier::polynomial(b.clone()).unwrap();
        for u in [0.0, 0.2, 0.5, 0.9, 1.0] {
            use crate::curve::ParamCurve;
            assert!((m.eval(u) - seg.eval(u)).length() < 1e-13);
        }
        let back = m.to_bezier();
        for (x, y) in back.iter().zip(&b) {
            assert!((*x - *y).length() < 1e-13);
        }
        let h = HermiteCubic::from_bezier(&[b[0], b[1], b[2], b[3]]);
        for u in [0.0, 0.3, 0.7, 1.0] {
            assert!((h.eval(u) - m.eval(u)).length() < 1e-13);
            assert!((h.to_monomial().eval(u) - m.eval(u)).length() < 1e-13);
        }
        // M_B for n = 3 as printed in MIT 13.472, lecture 4.
        let mb = bezier_matrix(3);
        assert_eq!(
            mb,
            vec![
                vec![-1.0, 3.0, -3.0, 1.0],
                vec![3.0, -6.0, 3.0, 0.0],
                vec![-3.0, 3.0, 0.0, 0.0],
                vec![1.0, 0.0, 0.0, 0.0]
            ]
        );
    }

    #[test]
    fn hermite_basis_end_conditions() {
        let e0 = HermiteCubic::basis(0.0);
        let e1 = HermiteCubic::basis(1.0);
        assert_eq!(e0, [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(e1, [0.0, 1.0, 0.0, 0.0]);
        // Derivatives by central differences: η2'(0) = 1, η3'(1) = 1.
        let h = 1e-6;
        let d = |u: f64, k: usize| (HermiteCubic::basis(u + h)[k] - HermiteCubic::basis(u - h)[k]) / (2.0 * h);
        assert!((d(0.0, 2) - 1.0).abs() < 1e-8 && (d(1.0, 3) - 1.0).abs() < 1e-8);
        assert!(d(0.0, 0).abs() < 1e-8 && d(1.0, 1).abs() < 1e-8 && d(1.0, 2).abs() < 1e-8);
    }
}
