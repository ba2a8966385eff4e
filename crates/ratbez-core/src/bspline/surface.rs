//! [`BSplineSurface`]: a rational tensor-product B-spline surface, S(u, v) = Σ N_i(u) M_j(v) ω_ij P_ij /
//! Σ N_i(u) M_j(v) ω_ij, with exact partial derivatives and its exact grid of rational Bézier patches.
//!
//! A tensor-product B-spline is a B-spline in u whose coefficients are B-splines in v, so the curve
//! conversion applies along u to every column of homogeneous poles, then along v to every row of the
//! result: span pair (ku, kv) gives one patch of degree (p, q) whose (s, t) ∈ [0, 1]² maps linearly onto
//! [U_ku, U_ku+1] × [V_kv, V_kv+1].

use glam::{DVec3, DVec4};

use super::basis::basis_derivatives_into;
use super::convert::homogeneous_bezier_spans;
use super::{check_knots, BSplineCurve};
use crate::error::{CoreError, Result};
use crate::limits;
use crate::patch::TensorPatch;
use crate::path::ElementPath;

/// A rational B-spline surface of degrees (p, q): an n_u × n_v net, `knots_u` of n_u + p + 1 and `knots_v`
/// of n_v + q + 1 numbers. The net is stored row-major, point (i, j) (i along u) at i · n_v + j.
#[derive(Debug, Clone, PartialEq)]
pub struct BSplineSurface {
    degree: [usize; 2],
    knots: [Vec<f64>; 2],
    counts: [usize; 2],
    points: Vec<DVec3>,
    weights: Vec<f64>,
}

/// The partial derivatives of a surface at a point: S, Su, Sv, Suu, Suv, Svv.
pub type SurfacePartials = [DVec3; 6];

impl BSplineSurface {
    /// Validates degrees (1 … [`limits::MAX_TENSOR_DEGREE`]), the net's shape, both knot vectors (as for
    /// curves), the points and the weights; `what` names the surface in errors.
    pub fn named(
        degree: [usize; 2],
        knots: [Vec<f64>; 2],
        points: Vec<Vec<DVec3>>,
        weights: Vec<Vec<f64>>,
        what: &ElementPath,
    ) -> Result<Self> {
        let nu = points.len();
        let nv = points.first().map_or(0, Vec::len);
        let bad = |reason: String| CoreError::Invalid { path: what.field("points"), reason };
        if points.iter().any(|r| r.len() != nv) || weights.len() != nu || weights.iter().any(|r| r.len() != nv) {
            return Err(bad("the points and weights must form one rectangular net".into()));
        }
        for (d, &p) in degree.iter().enumerate() {
            if p == 0 {
                return Err(CoreError::DegreeTooLow { what: what.clone(), min: 1, got: 0 });
            }
            limits::check_degree(p, limits::MAX_TENSOR_DEGREE, "tensor-patch", &what.field("degree"))?;
            let n = [nu, nv][d];
            if n < p + 1 {
                return Err(bad(format!("{n} control points along {} for degree {p}", ["u", "v"][d])));
            }
        }
        let flat_points: Vec<DVec3> = points.into_iter().flatten().collect();
        let flat_weights: Vec<f64> = weights.into_iter().flatten().collect();
        let at = |k: usize| what.point(k / nv).index(k % nv);
        limits::check_values(&flat_points, &flat_weights, at, |k| what.weight(k / nv).index(k % nv))?;
        check_knots(degree[0], nu, &knots[0], &what.field("knots_u"))?;
        check_knots(degree[1], nv, &knots[1], &what.field("knots_v"))?;
        Ok(BSplineSurface { degree, knots, counts: [nu, nv], points: flat_points, weights: flat_weights })
    }

    /// The degrees (p, q).
    pub fn degree(&self) -> [usize; 2] {
        self.degree
    }
    /// The knot vectors in u and v.
    pub fn knots(&self) -> &[Vec<f64>; 2] {
        &self.knots
    }
    /// The net's size (n_u, n_v).
    pub fn counts(&self) -> [usize; 2] {
        self.counts
    }
    /// The control points, row-major (i along u).
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }
    /// The weights, row-major.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// The same net and knots with other weights (row-major), validated.
    pub fn with_weights(&self, weights: &[f64]) -> Result<Self> {
        let nv = self.counts[1];
        let rows = |v: &[f64]| v.chunks(nv).map(<[f64]>::to_vec).collect::<Vec<_>>();
        let points = self.points.chunks(nv).map(<[DVec3]>::to_vec).collect();
        Self::named(self.degree, self.knots.clone(), points, rows(weights), &ElementPath::element("B-spline surface"))
    }

    /// The direction-d B-spline of homogeneous coefficients: a curve along u (d = 0) of row-major column j,
    /// along v (d = 1) of row i.
    fn direction(&self, d: usize) -> BSplineCurve {
        let (p, n) = (self.degree[d], self.counts[d]);
        BSplineCurve::unchecked(p, self.knots[d].clone(), vec![DVec3::ZERO; n], vec![1.0; n])
    }

    /// The non-empty spans in direction d (0: u, 1: v) as (k, [a, b]).
    pub fn spans(&self, d: usize) -> Vec<(usize, [f64; 2])> {
        self.direction(d).spans().collect()
    }

    /// The domain [U_p, U_nu] × [V_q, V_nv].
    pub fn domain(&self) -> [[f64; 2]; 2] {
        [0, 1].map(|d| [self.knots[d][self.degree[d]], self.knots[d][self.counts[d]]])
    }

    /// S and its partial derivatives up to order 2 at (u, v) with the polynomial pieces of span (ku, kv):
    /// the homogeneous partials A^(a,b), w^(a,b) from the basis derivatives, then the quotient rule.
    pub fn partials_in_span(&self, [ku, kv]: [usize; 2], u: f64, v: f64) -> SurfacePartials {
        let [p, q] = self.degree;
        let nv = self.counts[1];
        let (mut nu_d, mut nv_d, mut scratch) = (vec![0.0; 3 * (p + 1)], vec![0.0; 3 * (q + 1)], Vec::new());
        basis_derivatives_into(&self.knots[0], ku, u, p, &mut nu_d, &mut scratch);
        basis_derivatives_into(&self.knots[1], kv, v, q, &mut nv_d, &mut scratch);
        // a[(a, b)] for (a, b) in (0,0) (1,0) (0,1) (2,0) (1,1) (0,2).
        const ORDERS: [(usize, usize); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];
        let mut a = [DVec4::ZERO; 6];
        for i in 0..=p {
            for j in 0..=q {
                let k = (ku - p + i) * nv + (kv - q + j);
                let h = (self.points[k] * self.weights[k]).extend(self.weights[k]);
                for (o, &(da, db)) in ORDERS.iter().enumerate() {
                    a[o] += h * (nu_d[da * (p + 1) + i] * nv_d[db * (q + 1) + j]);
                }
            }
        }
        let w = |o: usize| a[o].w;
        let s = a[0].truncate() / w(0);
        let su = (a[1].truncate() - w(1) * s) / w(0);
        let sv = (a[2].truncate() - w(2) * s) / w(0);
        let suu = (a[3].truncate() - 2.0 * w(1) * su - w(3) * s) / w(0);
        let suv = (a[4].truncate() - w(1) * sv - w(2) * su - w(4) * s) / w(0);
        let svv = (a[5].truncate() - 2.0 * w(2) * sv - w(5) * s) / w(0);
        [s, su, sv, suu, suv, svv]
    }

    /// [`BSplineSurface::partials_in_span`] in the spans holding (u, v) (the right and upper ones at a knot).
    pub fn partials(&self, u: f64, v: f64) -> SurfacePartials {
        self.partials_in_span([self.direction(0).find_span(u), self.direction(1).find_span(v)], u, v)
    }

    /// The exact patches, one per pair of non-empty spans, as (rows, cols, patches): rows along v, columns
    /// along u, row-major (the layout of [`crate::patch::PatchGrid`]).
    pub fn to_patches(&self) -> Result<(usize, usize, Vec<TensorPatch>)> {
        let [p, q] = self.degree;
        let [nu, nv] = self.counts;
        let scale = limits::weight_scale(&self.weights);
        let hom: Vec<DVec4> =
            self.points.iter().zip(&self.weights).map(|(x, &w)| (*x * (w * scale)).extend(w * scale)).collect();
        // Along u for every column j, then along v for every Bézier row i of every u span.
        let columns: Vec<_> = (0..nv)
            .map(|j| homogeneous_bezier_spans(&(0..nu).map(|i| hom[i * nv + j]).collect::<Vec<_>>(), &self.knots[0], p))
            .collect();
        let cols = columns[0].len();
        let by_span: Vec<Vec<_>> = (0..cols)
            .map(|a| {
                (0..=p)
                    .map(|i| {
                        let row: Vec<DVec4> = columns.iter().map(|c| c[a].1[i]).collect();
                        homogeneous_bezier_spans(&row, &self.knots[1], q)
                    })
                    .collect()
            })
            .collect();
        let rows = by_span[0][0].len();
        let mut patches = Vec::with_capacity(rows * cols);
        for r in 0..rows {
            for span in &by_span {
                let h: Vec<&Vec<DVec4>> = span.iter().map(|v| &v[r].1).collect();
                let points = h.iter().map(|row| row.iter().map(|x| x.truncate() / x.w).collect()).collect();
                let weights = h.iter().map(|row| row.iter().map(|x| x.w / scale).collect()).collect();
                patches.push(TensorPatch::new(points, weights)?);
            }
        }
        Ok((rows, cols, patches))
    }
}
