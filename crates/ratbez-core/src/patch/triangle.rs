//! [`TrianglePatch`]: a rational triangular Bézier patch of degree n (thesis (1.37), Def. 1.36),
//! X(x) = Σ ω_ijk b_ijk B_ijk^n(x) / Σ ω_ijk B_ijk^n(x) for barycentric x = (u, v, w), u + v + w = 1.
//!
//! Control points are listed as in the document: b_ijk for i = n down to 0, then j = n − i down to 0
//! (k = n − i − j): (n,0,0), (n−1,1,0), (n−1,0,1), (n−2,2,0), …, (0,0,n); index (n−i)(n−i+1)/2 + (n−i−j).
//!
//! Derivatives. The homogeneous patch is the diagonal of its blossom, P(x) = p̂(x, …, x), so directional
//! derivatives along barycentric directions d (components summing to 0) are
//! D_{d1} ⋯ D_{dr} P(x) = n!/(n−r)! p̂(d1, …, dr, x, …, x), evaluated by triangular de Casteljau steps with the
//! arguments in any order. Along one direction the rational derivatives follow the curve recurrence (3.2);
//! the (u, v) partials (directions (1,0,−1) and (0,1,−1)) follow the two-variable quotient rule.

use glam::{DVec3, DVec4};

use super::{rational_partials, Partials, SurfaceGeometry};
use crate::bernstein::binomial;
use crate::curve::project;
use crate::error::{CoreError, Result};

/// A rational triangular patch.
#[derive(Debug, Clone, PartialEq)]
pub struct TrianglePatch {
    n: usize,
    points: Vec<DVec3>,
    weights: Vec<f64>,
    homog: Vec<DVec4>,
}

pub use crate::limits::MAX_TRIANGLE_DEGREE;

/// Position of b_ijk (k = n − i − j) in the document order.
pub fn tri_index(n: usize, i: usize, j: usize) -> usize {
    (n - i) * (n - i + 1) / 2 + (n - i - j)
}

/// Barycentric unit directions of the domain parameters u and v (w = 1 − u − v).
pub const DIR_U: [f64; 3] = [1.0, 0.0, -1.0];
/// The barycentric direction of v.
pub const DIR_V: [f64; 3] = [0.0, 1.0, -1.0];

impl TrianglePatch {
    /// Degree `n` with (n+1)(n+2)/2 points and weights in the document order.
    pub fn new(n: usize, points: Vec<DVec3>, weights: Vec<f64>) -> Result<Self> {
        Self::named(n, points, weights, &crate::ElementPath::element("triangle"))
    }

    /// Like [`TrianglePatch::new`], naming the patch in errors.
    pub fn named(n: usize, points: Vec<DVec3>, weights: Vec<f64>, what: &crate::ElementPath) -> Result<Self> {
        if n < 1 {
            return Err(CoreError::DegreeTooLow { what: what.clone(), min: 1, got: n });
        }
        crate::limits::check_degree(n, MAX_TRIANGLE_DEGREE, "triangle", &what.field("degree"))?;
        let count = (n + 1) * (n + 2) / 2;
        if points.len() != count {
            return Err(CoreError::Invalid {
                path: what.field("points"),
                reason: format!("degree {n} needs {count} points, got {}", points.len()),
            });
        }
        if weights.len() != count {
            return Err(CoreError::LengthMismatch { what: what.clone(), points: count, weights: weights.len() });
        }
        crate::limits::check_values(&points, &weights, |k| what.point(k), |k| what.weight(k))?;
        let homog = crate::limits::homogeneous(&points, &weights);
        Ok(TrianglePatch { n, points, weights, homog })
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        self.n
    }
    /// The control points in the document order.
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }
    /// The weights in the document order.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// b_ijk.
    pub fn point(&self, i: usize, j: usize) -> DVec3 {
        self.points[tri_index(self.n, i, j)]
    }
    /// ω_ijk.
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        self.weights[tri_index(self.n, i, j)]
    }
    /// The same points with other weights.
    pub fn with_weights(&self, weights: Vec<f64>) -> Result<Self> {
        Self::new(self.n, self.points.clone(), weights)
    }

    /// The homogeneous blossom p̂(a_1, …, a_n) by triangular de Casteljau (one argument per level).
    pub fn blossom(&self, args: &[[f64; 3]]) -> DVec4 {
        debug_assert_eq!(args.len(), self.n);
        let mut d = self.n;
        // cur[tri_index(d, i, j)] holds the level's point with multi-index (i, j, d − i − j).
        let mut cur = self.homog.clone();
        for a in args {
            let mut next = vec![DVec4::ZERO; d * (d + 1) / 2];
            for i in 0..d {
                for j in 0..d - i {
                    let pi = cur[tri_index(d, i + 1, j)];
                    let pj = cur[tri_index(d, i, j + 1)];
                    let pk = cur[tri_index(d, i, j)];
                    next[tri_index(d - 1, i, j)] = a[0] * pi + a[1] * pj + a[2] * pk;
                }
            }
            cur = next;
            d -= 1;
        }
        cur[0]
    }

    /// n!/(n−r)! p̂(dirs…, x, …, x): the homogeneous mixed directional derivative.
    fn homogeneous_derivative(&self, x: [f64; 3], dirs: &[[f64; 3]]) -> DVec4 {
        let r = dirs.len();
        if r > self.n {
            return DVec4::ZERO;
        }
        let mut args: Vec<[f64; 3]> = dirs.to_vec();
        args.extend(std::iter::repeat_n(x, self.n - r));
        let falling: f64 = (0..r).map(|m| (self.n - m) as f64).product();
        falling * self.blossom(&args)
    }

    /// The boundary curve where barycentric coordinate `c` (0: u, 1: v, 2: w) is 0, as a rational
    /// Bézier segment of degree n on [0, 1]: B^n_ijk with one index 0 is the univariate Bernstein
    /// polynomial of the other two, so the edge's control points and weights are the patch's along it.
    /// Edge 0 runs from the v-corner to the w-corner, edge 1 from w to u, edge 2 from u to v: at t it is
    /// the patch at (0, 1−t, t), (t, 0, 1−t) and (1−t, t, 0).
    pub fn edge(&self, c: usize) -> Result<crate::curve::RationalBezier> {
        let n = self.n;
        if c > 2 {
            return Err(CoreError::NoSuchElement {
                what: crate::ElementPath::element("triangle").entry("edges", c),
                kind: "edge",
            });
        }
        let at = |k: usize| match c {
            0 => (0, n - k),
            1 => (k, 0),
            _ => (n - k, k),
        };
        let (points, weights) = (0..=n).map(at).map(|(i, j)| (self.point(i, j), self.weight(i, j))).unzip();
        crate::curve::RationalBezier::new(points, weights)
    }

    /// X at barycentric x.
    pub fn eval(&self, x: [f64; 3]) -> DVec3 {
        let h = self.homogeneous_derivative(x, &[]);
        h.truncate() / h.w
    }

    /// X, D_d X, …, D_d^order X along one barycentric direction d.
    pub fn derivatives_along(&self, x: [f64; 3], d: [f64; 3], order: usize) -> Vec<DVec3> {
        let h: Vec<DVec4> = (0..=order).map(|k| self.homogeneous_derivative(x, &vec![d; k])).collect();
        project(&h)
    }

    /// Partials with respect to the domain parameters (u, v), w = 1 − u − v, at barycentric x.
    pub fn partials(&self, x: [f64; 3]) -> Partials {
        let mut h = [[DVec4::ZERO; 4]; 4];
        for a in 0..4 {
            for b in 0..4 - a {
                let mut dirs = vec![DIR_U; a];
                dirs.extend(std::iter::repeat_n(DIR_V, b));
                h[a][b] = self.homogeneous_derivative(x, &dirs);
            }
        }
        rational_partials(&h)
    }

    /// Differential geometry at barycentric x (normal against the (u, v) orientation).
    pub fn geometry(&self, x: [f64; 3]) -> SurfaceGeometry {
        let d = self.partials(x);
        SurfaceGeometry::from_partials(d.point(), d.du(), d.dv(), d.duu(), d.duv(), d.dvv())
    }

    /// Derivatives X, D_d X, D_d² X, D_d³ X at corner `corner` (0: b_n00, 1: b_0n0, 2: b_00n), by the closed
    /// form of Prop. 6.2 generalised to any weights: at the corner e_c the blossom p̂(d^k, e_c^{n−k}) only
    /// involves the points within k of the corner, p̂ = Σ_{|J| = k} k!/(j1! j2! j3!) d^J P_{(n−k)e_c + J}, so
    /// D_d^k P = n!/(n−k)! Σ_J k!/J! d^J P_{(n−k)e_c + J}; then the curve recurrence. (This is a separate
    /// code path from the de Casteljau blossom; tests check the two against each other.)
    pub fn corner_derivatives(&self, corner: usize, d: [f64; 3]) -> [DVec3; 4] {
        let mut h = [DVec4::ZERO; 4];
        for (k, hk) in h.iter_mut().enumerate() {
            *hk = corner_terms(self.n, corner, d, k)
                .iter()
                .fold(DVec4::ZERO, |acc, (idx, c)| acc + *c * self.homog[*idx]);
        }
        let x = project(&h);
        [x[0], x[1], x[2], x[3]]
    }

    /// Prop. 6.1: the same surface with corner weights 1, always possible:
    /// ω̄_ijk = ρ1^i ρ2^j ρ3^k ω_ijk with ρ_c = ω_corner^(−1/n), and X̄(x) = X(φ(x)),
    /// φ(u, v, w) = (ρ1 u, ρ2 v, ρ3 w) / (ρ1 u + ρ2 v + ρ3 w). Returns the patch and (ρ1, ρ2, ρ3).
    pub fn standard_form(&self) -> Result<(TrianglePatch, [f64; 3])> {
        let n = self.n;
        let inv = 1.0 / n as f64;
        // In logarithms, so that extreme but valid weights do not overflow on the way.
        let ln_rho = [-self.weight(n, 0).ln() * inv, -self.weight(0, n).ln() * inv, -self.weight(0, 0).ln() * inv];
        let mut w = self.weights.clone();
        for i in 0..=n {
            for j in 0..=n - i {
                let k = n - i - j;
                let idx = tri_index(n, i, j);
                w[idx] = (w[idx].ln() + i as f64 * ln_rho[0] + j as f64 * ln_rho[1] + k as f64 * ln_rho[2]).exp();
            }
        }
        for (i, j) in [(n, 0), (0, n), (0, 0)] {
            w[tri_index(n, i, j)] = 1.0;
        }
        let rho = [ln_rho[0].exp(), ln_rho[1].exp(), ln_rho[2].exp()];
        Ok((self.with_weights(w)?, rho))
    }
}

/// The terms of D_d^k P at corner `corner` (0: b_n00, 1: b_0n0, 2: b_00n) as (point index, coefficient):
/// D_d^k P(e_c) = n!/(n−k)! Σ_{|J| = k} k!/(j1! j2! j3!) d^J P_{(n−k)e_c + J} (empty for k > n).
pub fn corner_terms(n: usize, corner: usize, d: [f64; 3], k: usize) -> Vec<(usize, f64)> {
    let mut terms = Vec::new();
    if k > n {
        return terms;
    }
    let falling: f64 = (0..k).map(|m| (n - m) as f64).product();
    for j1 in 0..=k {
        for j2 in 0..=k - j1 {
            let j3 = k - j1 - j2;
            let mut idx = [j1, j2, j3];
            idx[corner] += n - k;
            let c = binomial(k, j1)
                * binomial(k - j1, j2)
                * d[0].powi(j1 as i32)
                * d[1].powi(j2 as i32)
                * d[2].powi(j3 as i32);
            terms.push((tri_index(n, idx[0], idx[1]), falling * c));
        }
    }
    terms
}
