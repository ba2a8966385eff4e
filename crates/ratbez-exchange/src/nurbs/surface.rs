//! Rational B-spline surfaces and their exact conversion to and from grids of rational tensor patches.
//!
//! A tensor-product B-spline is a B-spline in u whose coefficients are B-splines in v, so the curve
//! conversion of [`super::curve`] applies along u to every column of homogeneous poles, then along v to
//! every row of the result: span pair (ku, kv) gives one patch of degree (p, q) whose (s, t) ∈ [0, 1]² maps
//! linearly onto [U_ku, U_ku+1] × [V_kv, V_kv+1]. Patches are listed row-major with rows along v and
//! columns along u, the layout of [`ratbez_core::patch::PatchGrid`].
//!
//! Export of a grid as one surface needs one weight per shared control point: patch (r, c) is scaled by
//! s_rc so that its weights agree with its left and lower neighbours' on the shared boundary. That is
//! possible exactly when the ratio of the two patches' weights is one constant along each shared boundary
//! (otherwise the two sides are different rational curves and the grid is exported patch by patch).

use glam::{DVec3, DVec4};
use ratbez_core::patch::TensorPatch;

use super::curve::{bezier_spans, NurbsCurve};

/// Bézier spans of one direction: (span, homogeneous points).
type Spans = Vec<([f64; 2], Vec<DVec4>)>;
use crate::error::{ExchangeError, Result};

/// A rational B-spline surface. `poles[i][j]`: i along u, j along v.
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsSurface {
    /// Degrees (p along u, q along v).
    pub degree: [usize; 2],
    /// Knots in u.
    pub knots_u: Vec<f64>,
    /// Knots in v.
    pub knots_v: Vec<f64>,
    /// Control points, `poles[i][j]`.
    pub poles: Vec<Vec<DVec3>>,
    /// Weights, the same shape.
    pub weights: Vec<Vec<f64>>,
}

/// Patches in a grid: `rows` (along v) × `cols` (along u), row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchLayout {
    /// Rows (v spans).
    pub rows: usize,
    /// Columns (u spans).
    pub cols: usize,
    /// The patches.
    pub patches: Vec<TensorPatch>,
}

impl NurbsSurface {
    /// The surface as ratbez's B-spline surface (the same knots, net and weights); `what` names it in errors.
    pub fn to_bspline(
        &self,
        what: &ratbez_core::ElementPath,
    ) -> ratbez_core::Result<ratbez_core::bspline::BSplineSurface> {
        ratbez_core::bspline::BSplineSurface::named(
            self.degree,
            [self.knots_u.clone(), self.knots_v.clone()],
            self.poles.clone(),
            self.weights.clone(),
            what,
        )
    }

    /// Checks the shape and every value by the curve rules along each direction.
    pub fn validate(&self, what: &str) -> Result<()> {
        let rows = self.poles.len();
        let cols = self.poles.first().map_or(0, Vec::len);
        if rows == 0 || cols == 0 {
            return Err(ExchangeError::entity(what, "a surface without control points"));
        }
        if self.poles.iter().any(|r| r.len() != cols)
            || self.weights.len() != rows
            || self.weights.iter().any(|r| r.len() != cols)
        {
            return Err(ExchangeError::entity(what, "the control points or weights do not form a rectangular net"));
        }
        if self.degree.iter().any(|&d| d > ratbez_core::limits::MAX_TENSOR_DEGREE) {
            return Err(ExchangeError::entity(
                what,
                format!(
                    "degree {:?} is above the largest tensor degree ratbez accepts, {}",
                    self.degree,
                    ratbez_core::limits::MAX_TENSOR_DEGREE
                ),
            ));
        }
        for (i, row) in self.poles.iter().enumerate() {
            let c = NurbsCurve {
                degree: self.degree[1],
                knots: self.knots_v.clone(),
                poles: row.clone(),
                weights: self.weights[i].clone(),
            };
            c.validate(&format!("{what} (v direction, row {i})"))?;
        }
        let col: Vec<DVec3> = self.poles.iter().map(|r| r[0]).collect();
        let w: Vec<f64> = self.weights.iter().map(|r| r[0]).collect();
        NurbsCurve { degree: self.degree[0], knots: self.knots_u.clone(), poles: col, weights: w }
            .validate(&format!("{what} (u direction)"))
    }

    /// The exact patches, one per pair of non-empty spans (see the module notes).
    pub fn to_patches(&self, what: &str) -> Result<PatchLayout> {
        self.validate(what)?;
        let [p, q] = self.degree;
        let hom: Vec<Vec<DVec4>> = self
            .poles
            .iter()
            .zip(&self.weights)
            .map(|(r, w)| r.iter().zip(w).map(|(x, &w)| (*x * w).extend(w)).collect())
            .collect();
        let m = hom[0].len();
        // Along u for each j: spans_u[a] = (span, points[i][j]) with i the Bézier index in u.
        let columns: Vec<Spans> =
            (0..m).map(|j| bezier_spans(&hom.iter().map(|r| r[j]).collect::<Vec<_>>(), &self.knots_u, p)).collect();
        let cols = columns[0].len();
        let mut by_span: Vec<Vec<Spans>> = Vec::with_capacity(cols);
        for a in 0..cols {
            by_span.push(
                (0..=p)
                    .map(|i| bezier_spans(&columns.iter().map(|c| c[a].1[i]).collect::<Vec<_>>(), &self.knots_v, q))
                    .collect(),
            );
        }
        let rows = by_span[0][0].len();
        let mut patches = Vec::with_capacity(rows * cols);
        for r in 0..rows {
            for (c, span) in by_span.iter().enumerate() {
                let h: Vec<Vec<DVec4>> = span.iter().map(|v| v[r].1.clone()).collect();
                patches.push(patch_from_homogeneous(&h, &format!("{what} (span {c}, {r})"))?);
            }
        }
        Ok(PatchLayout { rows, cols, patches })
    }

    /// One B-spline surface of a single span through `patch`, parameter [0, 1]².
    pub fn from_patch(patch: &TensorPatch) -> NurbsSurface {
        let (n, m) = patch.degree();
        let ends = |d: usize| [vec![0.0; d + 1], vec![1.0; d + 1]].concat();
        NurbsSurface {
            degree: [n, m],
            knots_u: ends(n),
            knots_v: ends(m),
            poles: (0..=n).map(|i| (0..=m).map(|j| patch.point(i, j)).collect()).collect(),
            weights: patch.weight_rows(),
        }
    }

    /// One B-spline surface through a grid of patches of equal degrees whose shared weights can be made to
    /// agree (module notes), with knots 0, 1, …, cols in u and 0, …, rows in v; `None` where that is not
    /// possible.
    pub fn from_grid(layout: &PatchLayout) -> Option<NurbsSurface> {
        let PatchLayout { rows, cols, patches } = layout;
        let (rows, cols) = (*rows, *cols);
        let (p, q) = patches.first()?.degree();
        if patches.len() != rows * cols || patches.iter().any(|t| t.degree() != (p, q)) {
            return None;
        }
        let at = |r: usize, c: usize| &patches[r * cols + c];
        let mut scale = vec![1.0; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                let t = at(r, c);
                let s = if c > 0 {
                    constant_ratio(
                        (0..=q).map(|j| (at(r, c - 1).weight(p, j) * scale[r * cols + c - 1], t.weight(0, j))),
                    )?
                } else if r > 0 {
                    constant_ratio(
                        (0..=p).map(|i| (at(r - 1, c).weight(i, q) * scale[(r - 1) * cols + c], t.weight(i, 0))),
                    )?
                } else {
                    1.0
                };
                if r > 0 {
                    // The lower boundary must agree with the same factor.
                    let s2 = constant_ratio(
                        (0..=p).map(|i| (at(r - 1, c).weight(i, q) * scale[(r - 1) * cols + c], t.weight(i, 0))),
                    )?;
                    if (s2 - s).abs() > 1e-12 * s.abs() {
                        return None;
                    }
                }
                scale[r * cols + c] = s;
            }
        }
        let (nu, nv) = (cols * p + 1, rows * q + 1);
        let mut poles = vec![vec![DVec3::ZERO; nv]; nu];
        let mut weights = vec![vec![0.0; nv]; nu];
        for r in 0..rows {
            for c in 0..cols {
                let t = at(r, c);
                for i in 0..=p {
                    for j in 0..=q {
                        poles[c * p + i][r * q + j] = t.point(i, j);
                        weights[c * p + i][r * q + j] = t.weight(i, j) * scale[r * cols + c];
                    }
                }
            }
        }
        let knots = |spans: usize, d: usize| {
            let mut k = vec![0.0; d + 1];
            for s in 1..spans {
                k.extend(std::iter::repeat_n(s as f64, d));
            }
            k.extend(std::iter::repeat_n(spans as f64, d + 1));
            k
        };
        Some(NurbsSurface { degree: [p, q], knots_u: knots(cols, p), knots_v: knots(rows, q), poles, weights })
    }
}

/// The factor s with a·1 = s·b for every pair (a, b) (relative 1e-12), if there is one.
fn constant_ratio(pairs: impl Iterator<Item = (f64, f64)>) -> Option<f64> {
    let mut s: Option<f64> = None;
    for (a, b) in pairs {
        let x = a / b;
        match s {
            None => s = Some(x),
            Some(s0) if (x - s0).abs() > 1e-12 * s0.abs() => return None,
            _ => {}
        }
    }
    s
}

/// A patch from homogeneous points `h[i][j]`.
fn patch_from_homogeneous(h: &[Vec<DVec4>], what: &str) -> Result<TensorPatch> {
    let weights: Vec<Vec<f64>> = h.iter().map(|r| r.iter().map(|x| x.w).collect()).collect();
    if weights.iter().flatten().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(ExchangeError::entity(what, "a Bézier weight is not positive"));
    }
    let points = h.iter().map(|r| r.iter().map(|x| x.truncate() / x.w).collect()).collect();
    TensorPatch::new(points, weights).map_err(|e| ExchangeError::entity(what, e.to_string()))
}
