//! [`TensorPatch`]: a rational tensor-product Bézier patch of degree (m, n) (thesis (1.32)),
//! X(u, v) = Σ ω_ij b_ij B_i^m(s) B_j^n(t) / Σ ω_ij B_i^m(s) B_j^n(t), s, t the local parameters of the
//! domain [u0, u1] × [v0, v1]. Homogeneous partials are Σ P_ij B_i^(m)(a)(s) B_j^(n)(b)(t) (basis derivative
//! tables); the rational ones follow by [`super::rational_partials`].

use glam::{DVec3, DVec4};

use super::{rational_partials_to, Partials, SurfaceGeometry};
use crate::bernstein::{basis_derivatives, basis_derivatives_fixed, bernstein_all, FIXED_MAX_DEGREE};
use crate::curve::RationalBezier;
use crate::error::{CoreError, Result};
use crate::gauss;
use crate::limits;
use crate::path::ElementPath;

/// A rational tensor-product patch. Points are stored row-major: b_ij at `i * (n + 1) + j`, i along u.
#[derive(Debug, Clone, PartialEq)]
pub struct TensorPatch {
    m: usize,
    n: usize,
    points: Vec<DVec3>,
    weights: Vec<f64>,
    homog: Vec<DVec4>,
    domain: [[f64; 2]; 2],
}

/// The outcome of the standard reparametrisation (Prop. 5.1).
#[derive(Debug, Clone, PartialEq)]
pub enum StandardForm {
    /// (5.4) holds: the same surface with corner weights 1; ω̄_ij = c ρu^i ρv^j ω_ij.
    Reparametrised {
        /// The patch with corner weights 1.
        patch: TensorPatch,
        /// ρu.
        rho_u: f64,
        /// ρv.
        rho_v: f64,
        /// c.
        scale: f64,
    },
    /// (5.4) fails: ω_m0/ω_00 ≠ ω_mn/ω_0n, no rational-linear reparametrisation gives corner weights 1.
    Impossible {
        /// ω_m0/ω_00.
        left: f64,
        /// ω_mn/ω_0n.
        right: f64,
    },
    /// (5.4) holds but the reparametrised weights are not representable in floating point (extreme weights).
    Unrepresentable,
}

impl TensorPatch {
    /// From rows `points[i][j]` = b_ij (i = 0..=m along u) and matching weights, on [0, 1]².
    pub fn new(points: Vec<Vec<DVec3>>, weights: Vec<Vec<f64>>) -> Result<Self> {
        Self::named(points, weights, &ElementPath::element("patch"))
    }

    /// Like [`TensorPatch::new`], naming the patch in errors.
    pub fn named(points: Vec<Vec<DVec3>>, weights: Vec<Vec<f64>>, what: &ElementPath) -> Result<Self> {
        let m1 = points.len();
        if m1 < 2 {
            return Err(CoreError::DegreeTooLow { what: what.field("points"), min: 1, got: m1.saturating_sub(1) });
        }
        let n1 = points[0].len();
        if n1 < 2 {
            return Err(CoreError::DegreeTooLow { what: what.point(0), min: 1, got: n1.saturating_sub(1) });
        }
        if weights.len() != m1 {
            return Err(CoreError::LengthMismatch { what: what.field("weights"), points: m1, weights: weights.len() });
        }
        for i in 0..m1 {
            if points[i].len() != n1 {
                return Err(CoreError::Invalid {
                    path: what.point(i),
                    reason: format!("row has {} points, row 0 has {n1}", points[i].len()),
                });
            }
            if weights[i].len() != n1 {
                return Err(CoreError::LengthMismatch { what: what.weight(i), points: n1, weights: weights[i].len() });
            }
        }
        let flat_p: Vec<DVec3> = points.into_iter().flatten().collect();
        let flat_w: Vec<f64> = weights.into_iter().flatten().collect();
        Self::from_flat(m1 - 1, n1 - 1, flat_p, flat_w, [[0.0, 1.0], [0.0, 1.0]], what)
    }

    /// From row-major arrays; validates values.
    pub fn from_flat(
        m: usize,
        n: usize,
        points: Vec<DVec3>,
        weights: Vec<f64>,
        domain: [[f64; 2]; 2],
        what: &ElementPath,
    ) -> Result<Self> {
        limits::check_degree_at(m.max(n), limits::MAX_TENSOR_DEGREE, "tensor-patch", || what.field("points"))?;
        let count = (m + 1).checked_mul(n + 1);
        if count != Some(points.len()) || points.len() != weights.len() {
            return Err(CoreError::LengthMismatch { what: what.clone(), points: points.len(), weights: weights.len() });
        }
        let at = |field: &'static str, k: usize| what.entry(field, k / (n + 1)).index(k % (n + 1));
        limits::check_values(&points, &weights, |k| at("points", k), |k| at("weights", k))?;
        for (axis, d) in domain.iter().enumerate() {
            limits::check_interval_at(*d, || what.entry("domain", axis))?;
        }
        let homog = limits::homogeneous(&points, &weights);
        Ok(TensorPatch { m, n, points, weights, homog, domain })
    }

    /// Degrees (m, n).
    pub fn degree(&self) -> (usize, usize) {
        (self.m, self.n)
    }
    /// b_ij.
    pub fn point(&self, i: usize, j: usize) -> DVec3 {
        self.points[i * (self.n + 1) + j]
    }
    /// ω_ij.
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        self.weights[i * (self.n + 1) + j]
    }
    /// All points, row-major.
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }
    /// All weights, row-major.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// Weights as rows.
    pub fn weight_rows(&self) -> Vec<Vec<f64>> {
        self.weights.chunks(self.n + 1).map(|r| r.to_vec()).collect()
    }
    /// The parameter domain [[u0, u1], [v0, v1]].
    pub fn domain(&self) -> [[f64; 2]; 2] {
        self.domain
    }
    /// The same control points with other weights (row-major).
    pub fn with_weights(&self, weights: Vec<f64>) -> Result<Self> {
        if weights.len() != self.weights.len() {
            return Err(CoreError::LengthMismatch {
                what: ElementPath::element("patch"),
                points: self.points.len(),
                weights: weights.len(),
            });
        }
        Self::from_flat(self.m, self.n, self.points.clone(), weights, self.domain, &ElementPath::element("patch"))
    }

    /// Partials X^(a,b), a + b ≤ 3, with respect to the domain parameters (u, v), at local (s, t) ∈ [0, 1]².
    pub fn partials(&self, s: f64, t: f64) -> Partials {
        self.partials_to(s, t, 3)
    }

    /// Partials up to total order `order` (≤ 3; higher entries are zero). Degrees up to 15 use stack tables.
    pub fn partials_to(&self, s: f64, t: f64, order: usize) -> Partials {
        let order = order.min(3);
        let su = self.domain[0][1] - self.domain[0][0];
        let sv = self.domain[1][1] - self.domain[1][0];
        let mut h = [[DVec4::ZERO; 4]; 4];
        if self.m <= FIXED_MAX_DEGREE && self.n <= FIXED_MAX_DEGREE {
            let bu = basis_derivatives_fixed(self.m, s, su, order);
            let bv = basis_derivatives_fixed(self.n, t, sv, order);
            self.contract(|a, i| bu[a][i], |b, j| bv[b][j], order, &mut h);
        } else {
            let bu = basis_derivatives(self.m, s, su);
            let bv = basis_derivatives(self.n, t, sv);
            self.contract(|a, i| bu[a][i], |b, j| bv[b][j], order, &mut h);
        }
        rational_partials_to(&h, order)
    }

    /// Partials up to total order 2 at the corner (cu, cv) ∈ {0, 1}² straight from the 3 × 3 corner net
    /// (entries of order 3 are zero). At u = 0 the Bernstein derivatives ∂ᵃB_i^m(0) vanish for i > a, so
    /// with forward differences from the corner the homogeneous partials are H_u = mΔ_uP, H_uu = m(m−1)Δ_u²P,
    /// H_uv = mnΔ_uΔ_vP (and likewise in v); at u = 1 the indices are reflected (i → m − i) and the u-order
    /// a brings the sign (−1)ᵃ; each derivative is divided by the domain span to its order. Then the
    /// quotient rule as in [`TensorPatch::partials_to`], which these values equal (tested), at a fraction
    /// of the cost (the twist criterion needs only corners).
    pub fn corner_partials(&self, cu: usize, cv: usize) -> Partials {
        let (m, n) = (self.m, self.n);
        let su = self.domain[0][1] - self.domain[0][0];
        let sv = self.domain[1][1] - self.domain[1][0];
        let p = |i: usize, j: usize| {
            let ii = if cu == 0 { i } else { m - i };
            let jj = if cv == 0 { j } else { n - j };
            self.homog[ii * (n + 1) + jj]
        };
        let fu = if cu == 0 { 1.0 } else { -1.0 };
        let fv = if cv == 0 { 1.0 } else { -1.0 };
        let (mf, nf) = (m as f64, n as f64);
        let mut h = [[DVec4::ZERO; 4]; 4];
        h[0][0] = p(0, 0);
        h[1][0] = fu * mf * (p(1, 0) - p(0, 0)) / su;
        h[0][1] = fv * nf * (p(0, 1) - p(0, 0)) / sv;
        h[1][1] = fu * fv * mf * nf * (p(1, 1) - p(1, 0) - p(0, 1) + p(0, 0)) / (su * sv);
        if m >= 2 {
            h[2][0] = mf * (mf - 1.0) * (p(2, 0) - 2.0 * p(1, 0) + p(0, 0)) / (su * su);
        }
        if n >= 2 {
            h[0][2] = nf * (nf - 1.0) * (p(0, 2) - 2.0 * p(0, 1) + p(0, 0)) / (sv * sv);
        }
        rational_partials_to(&h, 2)
    }

    /// h[a][b] = Σ_ij P_ij bu(a, i) bv(b, j) for a + b ≤ order.
    #[inline]
    fn contract(
        &self,
        bu: impl Fn(usize, usize) -> f64,
        bv: impl Fn(usize, usize) -> f64,
        order: usize,
        h: &mut [[DVec4; 4]; 4],
    ) {
        for i in 0..=self.m {
            // Contract over j first: one row's v-derivatives.
            let mut row = [DVec4::ZERO; 4];
            for j in 0..=self.n {
                let p = self.homog[i * (self.n + 1) + j];
                for (b, r) in row.iter_mut().enumerate().take(order + 1) {
                    *r += bv(b, j) * p;
                }
            }
            for a in 0..=order {
                let c = bu(a, i);
                if c == 0.0 {
                    continue;
                }
                for b in 0..=order - a {
                    h[a][b] += c * row[b];
                }
            }
        }
    }

    /// X(s, t).
    pub fn eval(&self, s: f64, t: f64) -> DVec3 {
        let bu = bernstein_all(self.m, s);
        let bv = bernstein_all(self.n, t);
        let mut acc = DVec4::ZERO;
        for i in 0..=self.m {
            for j in 0..=self.n {
                acc += bu[i] * bv[j] * self.homog[i * (self.n + 1) + j];
            }
        }
        acc.truncate() / acc.w
    }

    /// Differential geometry at (s, t).
    pub fn geometry(&self, s: f64, t: f64) -> SurfaceGeometry {
        let d = self.partials_to(s, t, 2);
        SurfaceGeometry::from_partials(d.point(), d.du(), d.dv(), d.duu(), d.duv(), d.dvv())
    }

    /// The strain energy W = ∫∫ (κ1² + κ2²)√g du dv (1.41) by a tensor Gauss–Legendre rule of `k`×`k` points
    /// on each of `panels`×`panels` sub-squares. The integrand is analytic on a regular patch, so doubling
    /// either gives an error estimate; [`TensorPatch::strain_energy_adaptive`] does that.
    pub fn strain_energy(&self, k: usize, panels: usize) -> f64 {
        let (x, w) = gauss::rule(k);
        let h = 1.0 / panels as f64;
        let mut total = 0.0;
        for pi in 0..panels {
            for pj in 0..panels {
                for (xi, wi) in x.iter().zip(w) {
                    for (xj, wj) in x.iter().zip(w) {
                        let s = (pi as f64 + 0.5 + 0.5 * xi) * h;
                        let t = (pj as f64 + 0.5 + 0.5 * xj) * h;
                        total += wi * wj * self.geometry(s, t).strain_density();
                    }
                }
            }
        }
        // The density is per unit of (u, v); local (s, t) cover [0,1]² with du dv = su sv ds dt, and the
        // quarter from the two half-widths of each panel.
        let (su, sv) = (self.domain[0][1] - self.domain[0][0], self.domain[1][1] - self.domain[1][0]);
        total * 0.25 * h * h * su * sv
    }

    /// Strain energy to relative accuracy `rel` (panels doubled until two estimates agree); returns
    /// (value, estimated relative error).
    pub fn strain_energy_adaptive(&self, rel: f64) -> (f64, f64) {
        let mut panels = 1;
        let mut v = self.strain_energy(8, panels);
        loop {
            let f = self.strain_energy(8, 2 * panels);
            let err = (f - v).abs() / f.abs().max(1e-300);
            panels *= 2;
            if err <= rel || panels >= 64 {
                return (f, err);
            }
            v = f;
        }
    }

    /// The iso-curve s = const (a curve in v) as a rational Bézier segment of degree n.
    pub fn iso_u(&self, s: f64) -> RationalBezier {
        let bu = bernstein_all(self.m, s);
        let h: Vec<DVec4> = (0..=self.n)
            .map(|j| (0..=self.m).fold(DVec4::ZERO, |acc, i| acc + bu[i] * self.homog[i * (self.n + 1) + j]))
            .collect();
        curve_from_homog(&h, self.domain[1])
    }

    /// The iso-curve t = const (a curve in u) as a rational Bézier segment of degree m.
    pub fn iso_v(&self, t: f64) -> RationalBezier {
        let bv = bernstein_all(self.n, t);
        let h: Vec<DVec4> = (0..=self.m)
            .map(|i| (0..=self.n).fold(DVec4::ZERO, |acc, j| acc + bv[j] * self.homog[i * (self.n + 1) + j]))
            .collect();
        curve_from_homog(&h, self.domain[0])
    }

    /// The transposed patch (u and v exchanged): b'_ji = b_ij.
    pub fn transposed(&self) -> TensorPatch {
        let (m, n) = (self.m, self.n);
        let mut p = Vec::with_capacity(self.points.len());
        let mut w = Vec::with_capacity(self.points.len());
        for j in 0..=n {
            for i in 0..=m {
                p.push(self.point(i, j));
                w.push(self.weight(i, j));
            }
        }
        let domain = [self.domain[1], self.domain[0]];
        TensorPatch::from_flat(n, m, p, w, domain, &ElementPath::element("patch"))
            .expect("a valid patch transposes to a valid patch")
    }

    /// Split at local s ∈ (0, 1) (de Casteljau on every column of the homogeneous net).
    pub fn subdivide_u(&self, s: f64) -> Result<(TensorPatch, TensorPatch)> {
        let mut left = Vec::new();
        let mut right = Vec::new();
        for j in 0..=self.n {
            let col: Vec<DVec4> = (0..=self.m).map(|i| self.homog[i * (self.n + 1) + j]).collect();
            let (l, r) = curve_from_homog(&col, [0.0, 1.0]).subdivide(s)?;
            left.push(l);
            right.push(r);
        }
        let um = self.domain[0][0] + s * (self.domain[0][1] - self.domain[0][0]);
        let build = |cols: &[RationalBezier], dom: [f64; 2]| -> TensorPatch {
            let mut p = Vec::new();
            let mut w = Vec::new();
            for i in 0..=self.m {
                for c in cols {
                    p.push(c.points()[i]);
                    w.push(c.weights()[i]);
                }
            }
            TensorPatch::from_flat(self.m, self.n, p, w, [dom, self.domain[1]], &ElementPath::element("patch"))
                .expect("subdivision keeps a valid patch")
        };
        Ok((build(&left, [self.domain[0][0], um]), build(&right, [um, self.domain[0][1]])))
    }

    /// Split at local t ∈ (0, 1).
    pub fn subdivide_v(&self, t: f64) -> Result<(TensorPatch, TensorPatch)> {
        let (a, b) = self.transposed().subdivide_u(t)?;
        Ok((a.transposed(), b.transposed()))
    }

    /// The same surface with degree (m + 1, n); fails only above [`limits::MAX_TENSOR_DEGREE`].
    pub fn elevate_u(&self) -> Result<TensorPatch> {
        let mut p = vec![DVec3::ZERO; (self.m + 2) * (self.n + 1)];
        let mut w = vec![0.0; (self.m + 2) * (self.n + 1)];
        for j in 0..=self.n {
            let col: Vec<DVec4> = (0..=self.m).map(|i| self.homog[i * (self.n + 1) + j]).collect();
            let e = curve_from_homog(&col, [0.0, 1.0]).elevate()?;
            for i in 0..=self.m + 1 {
                p[i * (self.n + 1) + j] = e.points()[i];
                w[i * (self.n + 1) + j] = e.weights()[i];
            }
        }
        TensorPatch::from_flat(self.m + 1, self.n, p, w, self.domain, &ElementPath::element("patch"))
    }

    /// The same surface with degree (m, n + 1).
    pub fn elevate_v(&self) -> Result<TensorPatch> {
        Ok(self.transposed().elevate_u()?.transposed())
    }

    /// Prop. 5.1: corner weights 1 by ω̄_ij = c ρu^i ρv^j ω_ij, possible iff ω_m0/ω_00 = ω_mn/ω_0n (5.4)
    /// (relative tolerance `tol`). The surface is X̄(s, t) = X(φ(s, t)) with φ the rational-linear map of each
    /// parameter (as for curves, one factor per direction).
    pub fn standard_form(&self, tol: f64) -> StandardForm {
        let (m, n) = (self.m, self.n);
        let (w00, wm0, w0n, wmn) = (self.weight(0, 0), self.weight(m, 0), self.weight(0, n), self.weight(m, n));
        let (left, right) = (wm0 / w00, wmn / w0n);
        if (left - right).abs() > tol * left.max(right) {
            return StandardForm::Impossible { left, right };
        }
        // In logarithms, so that extreme but valid weights do not overflow on the way.
        let ln_rho_u = (w00.ln() - wm0.ln()) / m as f64;
        let ln_rho_v = (w00.ln() - w0n.ln()) / n as f64;
        let mut w = Vec::with_capacity(self.weights.len());
        for i in 0..=m {
            for j in 0..=n {
                w.push((self.weight(i, j).ln() + i as f64 * ln_rho_u + j as f64 * ln_rho_v - w00.ln()).exp());
            }
        }
        for (i, j) in [(0, 0), (m, 0), (0, n), (m, n)] {
            w[i * (n + 1) + j] = 1.0;
        }
        let Ok(patch) = self.with_weights(w) else { return StandardForm::Unrepresentable };
        let (rho_u, rho_v, scale) = (ln_rho_u.exp(), ln_rho_v.exp(), 1.0 / w00);
        StandardForm::Reparametrised { patch, rho_u, rho_v, scale }
    }
}

fn curve_from_homog(h: &[DVec4], interval: [f64; 2]) -> RationalBezier {
    let p = h.iter().map(|q| q.truncate() / q.w).collect();
    let w = h.iter().map(|q| q.w).collect();
    RationalBezier::with_interval(p, w, interval).expect("combinations of positive weights are positive")
}
