//! The plate criterion (thesis ch. 5): Σ over parameter points of ‖Xuu‖² + 2‖Xuv‖² + ‖Xvv‖², at the four
//! corners ((5.1), (5.2)) or at boundary points ((5.8)), for one patch or jointly for a grid of patches.
//!
//! The derivation and its checks: [`docs/derivations/plate.md`](../../../../docs/derivations/plate.md).

use ratbez_core::patch::{PatchGrid, StandardForm, TensorPatch};
use ratbez_core::ElementPath;

use super::corner_plate::CornerForms;
use super::plate_nodes::{assign_locals, fixed_range, stencil_nodes, PatchData, PlateNode};
use crate::error::{OptError, Result};
use crate::jet::{Jet, Real, V3};
use crate::objective::Objective;
use crate::with_dim;

/// How the weights were normalised before the solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlateNormalisation {
    /// Prop. 5.1 applied: the same surface with corner weights 1.
    Reparametrised,
    /// (5.4) fails: corner weights set to 1 (the surface changes).
    CornersImposed,
    /// `plate-boundary`: boundary weights set to 1; `changed` says whether any was not 1 already.
    BoundaryImposed {
        /// Some boundary weight was not 1 before.
        changed: bool,
    },
    /// A grid: nothing reparametrised, boundary rows/columns and their neighbours frozen.
    GridFrozen,
}

/// The plate criterion over one or more patches.
#[derive(Debug, Clone)]
pub struct PlateCriterion {
    what: ElementPath,
    patches: Vec<PatchData>,
    /// (patch, flat index) of each free variable.
    free: Vec<(usize, usize)>,
    nodes: Vec<PlateNode>,
    normalisation: PlateNormalisation,
    /// (5.2) in closed form at the four corners of one patch with corner weights 1 (the solver's fast path).
    corner_forms: Option<Box<CornerForms>>,
    /// The smallest and largest weight that is not free.
    fixed_range: (f64, f64),
}

const CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];

impl PlateCriterion {
    /// `plate` on one patch: (5.2) at the four corners.
    pub fn corners(patch: &TensorPatch, fixed: &[[usize; 2]], what: &ElementPath) -> Result<Self> {
        let (m, n) = patch.degree();
        check_degree(m, n, what)?;
        let (normal, normalisation) = match patch.standard_form(1e-9) {
            StandardForm::Reparametrised { patch, .. } => (patch, PlateNormalisation::Reparametrised),
            StandardForm::Impossible { .. } | StandardForm::Unrepresentable => {
                let mut w = patch.weights().to_vec();
                for (i, j) in [(0, 0), (m, 0), (0, n), (m, n)] {
                    w[i * (n + 1) + j] = 1.0;
                }
                (patch.with_weights(w)?, PlateNormalisation::CornersImposed)
            }
        };
        let is_corner = |i: usize, j: usize| (i == 0 || i == m) && (j == 0 || j == n);
        // The second derivatives at a corner see the weights with i + j ≤ 2 counted from it (the Bernstein
        // derivatives of order ≤ 2 vanish beyond), the same set the generic nodes' stencils give.
        let near_corner = |i: usize, j: usize| i.min(m - i) + j.min(n - j) <= 2;
        let data = PatchData::of(&normal);
        let free: Vec<usize> = (0..=m)
            .flat_map(|i| (0..=n).map(move |j| (i, j)))
            .filter(|&(i, j)| !is_corner(i, j) && near_corner(i, j) && !fixed.contains(&[i, j]))
            .map(|(i, j)| i * (n + 1) + j)
            .collect();
        let [[u0, u1], [v0, v1]] = data.domain;
        let forms = CornerForms::new(m, n, &data.points, &data.base, [u1 - u0, v1 - v0], &free);
        match forms {
            Some(forms) if !free.is_empty() => {
                let patches = vec![data];
                let free: Vec<(usize, usize)> = free.into_iter().map(|i| (0, i)).collect();
                Ok(PlateCriterion {
                    what: what.clone(),
                    fixed_range: fixed_range(&patches, &free),
                    patches,
                    free,
                    nodes: Vec::new(),
                    normalisation,
                    corner_forms: Some(Box::new(forms)),
                })
            }
            _ => Self::build(what, &[normal], &[CORNERS.to_vec()], |_, i, j| !is_corner(i, j), fixed, normalisation),
        }
    }

    /// F, ∇F, ∇²F by the generic jet evaluation of the recurrence at every node, bypassing the corners'
    /// closed form (the reference it is tested against).
    pub fn derivatives_generic(&self, x: &[f64]) -> Result<(f64, nalgebra::DVector<f64>, nalgebra::DMatrix<f64>)> {
        Ok(self.with_generic_nodes()?.derivatives(x))
    }

    /// The criterion on the generic nodes (the corners' closed form carries none).
    fn with_generic_nodes(&self) -> Result<Self> {
        if self.corner_forms.is_none() {
            return Ok(self.clone());
        }
        let mut nodes = stencil_nodes(&self.patches, &[CORNERS.to_vec()]);
        assign_locals(&mut nodes, &self.free, &self.what)?;
        Ok(PlateCriterion { nodes, corner_forms: None, ..self.clone() })
    }

    /// `plate-boundary` on one patch: (5.8) at boundary points `at`, all boundary weights 1.
    pub fn boundary(patch: &TensorPatch, at: &[[f64; 2]], fixed: &[[usize; 2]], what: &ElementPath) -> Result<Self> {
        let (m, n) = patch.degree();
        check_degree(m, n, what)?;
        let on_boundary = |i: usize, j: usize| i == 0 || i == m || j == 0 || j == n;
        let mut w = patch.weights().to_vec();
        let mut changed = false;
        for i in 0..=m {
            for j in 0..=n {
                if on_boundary(i, j) {
                    changed |= w[i * (n + 1) + j] != 1.0;
                    w[i * (n + 1) + j] = 1.0;
                }
            }
        }
        let normal = patch.with_weights(w)?;
        Self::build(
            what,
            &[normal],
            &[at.to_vec()],
            |_, i, j| !on_boundary(i, j),
            fixed,
            PlateNormalisation::BoundaryImposed { changed },
        )
    }

    /// A grid of patches jointly, at the corners (`at` = None) or at boundary points of every patch.
    pub fn grid(grid: &PatchGrid, at: Option<&[[f64; 2]]>, fixed: &[[usize; 2]], what: &ElementPath) -> Result<Self> {
        let pts = at.map_or(CORNERS.to_vec(), |a| a.to_vec());
        let patches = grid.patches();
        for p in patches {
            let (m, n) = p.degree();
            check_degree(m, n, what)?;
        }
        let free = |k: usize, i: usize, j: usize| {
            let (m, n) = patches[k].degree();
            i >= 2 && i + 2 <= m && j >= 2 && j + 2 <= n
        };
        Self::build(what, patches, &vec![pts; patches.len()], free, fixed, PlateNormalisation::GridFrozen)
    }

    fn build(
        what: &ElementPath,
        patches: &[TensorPatch],
        points: &[Vec<[f64; 2]>],
        may_move: impl Fn(usize, usize, usize) -> bool,
        fixed: &[[usize; 2]],
        normalisation: PlateNormalisation,
    ) -> Result<Self> {
        let data: Vec<PatchData> = patches.iter().map(PatchData::of).collect();
        let mut nodes = stencil_nodes(&data, points);
        // Free: weights that may move, touch some node, and are not fixed.
        let mut free = Vec::new();
        for (k, d) in data.iter().enumerate() {
            for i in 0..=d.m {
                for j in 0..=d.n {
                    let idx = i * (d.n + 1) + j;
                    let touched = nodes.iter().any(|nd| nd.patch == k && nd.stencil.contains(&idx));
                    if may_move(k, i, j) && touched && !fixed.contains(&[i, j]) {
                        free.push((k, idx));
                    }
                }
            }
        }
        if free.is_empty() {
            return Err(OptError::NoFreeWeights { what: what.clone() });
        }
        assign_locals(&mut nodes, &free, what)?;
        let fixed_range = fixed_range(&data, &free);
        Ok(PlateCriterion {
            what: what.clone(),
            patches: data,
            free,
            nodes,
            normalisation,
            corner_forms: None,
            fixed_range,
        })
    }

    /// How the weights were normalised.
    pub fn normalisation(&self) -> PlateNormalisation {
        self.normalisation
    }
    /// The number of weights of each patch.
    pub fn patch_lengths(&self) -> Vec<usize> {
        self.patches.iter().map(|p| p.base.len()).collect()
    }

    /// (patch, row-major index) of each free weight.
    pub fn free_weights(&self) -> &[(usize, usize)] {
        &self.free
    }
    /// The element this criterion belongs to.
    pub fn what(&self) -> &ElementPath {
        &self.what
    }
    /// All weights of every patch (normal form) for free weights x.
    pub fn patch_weights(&self, x: &[f64]) -> Vec<Vec<f64>> {
        let mut w: Vec<Vec<f64>> = self.patches.iter().map(|p| p.base.clone()).collect();
        for (&(k, i), v) in self.free.iter().zip(x) {
            w[k][i] = *v;
        }
        w
    }

    /// The criterion's share of each patch at free weights x.
    pub fn patch_values(&self, x: &[f64]) -> Vec<f64> {
        if self.corner_forms.is_some() {
            return vec![self.value(x)];
        }
        let all = self.patch_weights(x);
        let mut v = vec![0.0; self.patches.len()];
        for nd in &self.nodes {
            v[nd.patch] += nd.coef * self.density(nd, |s| all[nd.patch][nd.stencil[s]]);
        }
        v
    }

    /// ‖Xuu‖² + 2‖Xuv‖² + ‖Xvv‖² at a node, the weights given by `weight(stencil position)`.
    fn density<T: Real>(&self, nd: &PlateNode, weight: impl Fn(usize) -> T) -> T {
        let d = &self.patches[nd.patch];
        // (a, b) for P, Pu, Pv, Puu, Puv, Pvv.
        const AB: [(usize, usize); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];
        let mut p = [V3::<T>::zero(); 6];
        let mut w = [T::cst(0.0); 6];
        for (s, &idx) in nd.stencil.iter().enumerate() {
            let (i, j) = (idx / (d.n + 1), idx % (d.n + 1));
            let wi = weight(s);
            for (q, &(a, b)) in AB.iter().enumerate() {
                let c = nd.bu[a][i] * nd.bv[b][j];
                if c != 0.0 {
                    let cw = wi * c;
                    w[q] = w[q] + cw;
                    p[q] = p[q].plus(V3::from_point(d.points[idx], cw));
                }
            }
        }
        let inv = T::cst(1.0) / w[0];
        let x = p[0].scale(inv);
        let xu = p[1].minus(x.scale(w[1])).scale(inv);
        let xv = p[2].minus(x.scale(w[2])).scale(inv);
        let xuu = p[3].minus(xu.scale(w[1] * 2.0)).minus(x.scale(w[3])).scale(inv);
        let xuv = p[4].minus(xv.scale(w[1])).minus(xu.scale(w[2])).minus(x.scale(w[4])).scale(inv);
        let xvv = p[5].minus(xv.scale(w[2] * 2.0)).minus(x.scale(w[5])).scale(inv);
        xuu.norm2() + xuv.norm2() * 2.0 + xvv.norm2()
    }

    /// The density on jets, built the cheap way: P_ab and w_ab are affine in the weights, so their jets are
    /// a value plus a constant gradient (no products of jets), and a weight function that no free weight
    /// touches at the node (a corner with its weight fixed) is divided out as a number.
    fn density_jet<const K: usize>(&self, nd: &PlateNode, x: &[f64], all: &[Vec<f64>]) -> Jet<K> {
        let d = &self.patches[nd.patch];
        const AB: [(usize, usize); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];
        let mut pv = [[0.0; 3]; 6];
        let mut pg = [[[0.0; K]; 3]; 6];
        let mut wv = [0.0; 6];
        let mut wg = [[0.0; K]; 6];
        for (s, &idx) in nd.stencil.iter().enumerate() {
            let (i, j) = (idx / (d.n + 1), idx % (d.n + 1));
            let wi = match nd.local[s] {
                Some(l) => x[nd.vars[l]],
                None => all[nd.patch][idx],
            };
            let b = d.points[idx];
            for (q, &(a, bb)) in AB.iter().enumerate() {
                let c = nd.bu[a][i] * nd.bv[bb][j];
                if c == 0.0 {
                    continue;
                }
                wv[q] += c * wi;
                for r in 0..3 {
                    pv[q][r] += c * wi * b[r];
                }
                if let Some(l) = nd.local[s] {
                    wg[q][l] += c;
                    for r in 0..3 {
                        pg[q][r][l] += c * b[r];
                    }
                }
            }
        }
        let p: [V3<Jet<K>>; 6] = std::array::from_fn(|q| V3(std::array::from_fn(|r| Jet::affine(pv[q][r], pg[q][r]))));
        let w: [Jet<K>; 6] = std::array::from_fn(|q| Jet::affine(wv[q], wg[q]));
        let w0_const = wg[0].iter().all(|v| *v == 0.0);
        let div = |v: V3<Jet<K>>| if w0_const { v.scale_f(1.0 / wv[0]) } else { v.scale(w[0].recip()) };
        let xx = div(p[0]);
        let xu = div(p[1].minus(xx.scale(w[1])));
        let xv = div(p[2].minus(xx.scale(w[2])));
        let xuu = div(p[3].minus(xu.scale(w[1] * 2.0)).minus(xx.scale(w[3])));
        let xuv = div(p[4].minus(xv.scale(w[1])).minus(xu.scale(w[2])).minus(xx.scale(w[4])));
        let xvv = div(p[5].minus(xv.scale(w[2] * 2.0)).minus(xx.scale(w[5])));
        xuu.norm2() + xuv.norm2() * 2.0 + xvv.norm2()
    }

    fn node_jet<const K: usize>(
        &self,
        nd: &PlateNode,
        x: &[f64],
        all: &[Vec<f64>],
        acc: (&mut f64, &mut [f64], &mut [f64]),
    ) {
        let n = self.free.len();
        let r: Jet<K> = self.density_jet(nd, x, all);
        *acc.0 += nd.coef * r.v;
        for a in 0..K {
            let ga = nd.vars[a];
            acc.1[ga] += nd.coef * r.g[a];
            for b in 0..K {
                acc.2[ga * n + nd.vars[b]] += nd.coef * r.hess(a, b);
            }
        }
    }
}

fn check_degree(m: usize, n: usize, what: &ElementPath) -> Result<()> {
    if m < 2 || n < 2 {
        return Err(OptError::DegreeTooLow {
            what: what.clone(),
            reason: format!("degree ({m}, {n}): the plate criterion needs m, n ≥ 2"),
        });
    }
    Ok(())
}

impl Objective for PlateCriterion {
    fn dim(&self) -> usize {
        self.free.len()
    }
    fn start(&self) -> Vec<f64> {
        self.free.iter().map(|&(k, i)| self.patches[k].base[i]).collect()
    }
    fn value(&self, x: &[f64]) -> f64 {
        if let Some(c) = &self.corner_forms {
            return c.value(x);
        }
        if x.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
            return f64::INFINITY;
        }
        let all = self.patch_weights(x);
        self.nodes.iter().map(|nd| nd.coef * self.density(nd, |s| all[nd.patch][nd.stencil[s]])).sum()
    }
    fn derivatives(&self, x: &[f64]) -> (f64, nalgebra::DVector<f64>, nalgebra::DMatrix<f64>) {
        let n = self.dim();
        let (mut g, mut h) = (vec![0.0; n], vec![0.0; n * n]);
        let f = self.derivatives_into(x, &mut g, &mut h);
        (f, nalgebra::DVector::from_vec(g), nalgebra::DMatrix::from_row_slice(n, n, &h))
    }
    fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        g.fill(0.0);
        h.fill(0.0);
        if let Some(c) = &self.corner_forms {
            return c.derivatives_into(x, g, h);
        }
        let all = self.patch_weights(x);
        let mut f = 0.0;
        for nd in &self.nodes {
            let k = nd.vars.len();
            if k == 0 {
                f += nd.coef * self.density(nd, |s| all[nd.patch][nd.stencil[s]]);
                continue;
            }
            with_dim!(k, K => self.node_jet::<K>(nd, x, &all, (&mut f, &mut *g, &mut *h)));
        }
        f
    }
    fn weights(&self, x: &[f64]) -> Vec<f64> {
        self.patch_weights(x).concat()
    }
    fn weight_ratio(&self, x: &[f64]) -> f64 {
        crate::objective::range_ratio(self.fixed_range, x)
    }
    fn free_weight_indices(&self) -> Vec<usize> {
        let offsets: Vec<usize> =
            self.patches.iter().scan(0, |acc, p| Some(std::mem::replace(acc, *acc + p.base.len()))).collect();
        self.free.iter().map(|&(k, i)| offsets[k] + i).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratbez_core::DVec3;

    /// The closed form's free weights (i + j ≤ 2 from a corner) are the ones the generic nodes' stencils
    /// give, in the same order.
    #[test]
    fn corner_free_weights_are_the_stencils_free_weights() {
        for (m, n) in [(2, 2), (2, 5), (3, 3), (5, 4), (6, 6)] {
            let pts = (0..=m)
                .map(|i| (0..=n).map(|j| DVec3::new(i as f64, j as f64, ((i * j) % 3) as f64 * 0.2)).collect())
                .collect();
            let p = TensorPatch::new(pts, vec![vec![1.0; n + 1]; m + 1]).unwrap();
            let what = ElementPath::element("p");
            for fixed in [vec![], vec![[1, 1]], vec![[0, 1], [2, 0]]] {
                let c = PlateCriterion::corners(&p, &fixed, &what).unwrap();
                assert!(c.corner_forms.is_some());
                let is_corner = |i: usize, j: usize| (i == 0 || i == m) && (j == 0 || j == n);
                let generic = PlateCriterion::build(
                    &what,
                    std::slice::from_ref(&p),
                    &[CORNERS.to_vec()],
                    |_, i, j| !is_corner(i, j),
                    &fixed,
                    c.normalisation,
                )
                .unwrap();
                assert_eq!(c.free, generic.free, "({m}, {n}) fixed {fixed:?}");
            }
        }
    }
}
