//! The plate criterion's data: each patch's points and weights, the nodes with their Bernstein tables and
//! stencils, and which free variables each node sees.

use ratbez_core::bernstein::basis_derivatives;
use ratbez_core::patch::TensorPatch;
use ratbez_core::ElementPath;

use crate::error::{OptError, Result};
use crate::objective::MAX_FREE;

/// One patch: its degree, domain, points (relative to its first) and weights in normal form.
#[derive(Debug, Clone)]
pub(super) struct PatchData {
    pub(super) m: usize,
    pub(super) n: usize,
    pub(super) domain: [[f64; 2]; 2],
    pub(super) points: Vec<[f64; 3]>,
    pub(super) base: Vec<f64>,
}

impl PatchData {
    pub(super) fn of(p: &TensorPatch) -> Self {
        let (m, n) = p.degree();
        let origin = p.points()[0];
        PatchData {
            m,
            n,
            domain: p.domain(),
            points: p.points().iter().map(|q| (*q - origin).to_array()).collect(),
            base: p.weights().to_vec(),
        }
    }
}

/// A parameter point of one patch at which the density is evaluated.
#[derive(Debug, Clone)]
pub(super) struct PlateNode {
    pub(super) patch: usize,
    pub(super) coef: f64,
    pub(super) bu: [Vec<f64>; 4],
    pub(super) bv: [Vec<f64>; 4],
    /// Flat indices (in the patch) whose basis products are non-zero here.
    pub(super) stencil: Vec<usize>,
    /// For each stencil entry, its local variable (index into `vars`), if free.
    pub(super) local: Vec<Option<usize>>,
    /// Global free-variable index of each local variable.
    pub(super) vars: Vec<usize>,
}

/// The smallest and largest of the weights that are not free.
pub(super) fn fixed_range(patches: &[PatchData], free: &[(usize, usize)]) -> (f64, f64) {
    let mut is_free: Vec<Vec<bool>> = patches.iter().map(|p| vec![false; p.base.len()]).collect();
    for &(k, i) in free {
        is_free[k][i] = true;
    }
    let fixed = patches.iter().zip(&is_free).flat_map(|(p, f)| p.base.iter().zip(f).filter(|(_, f)| !**f));
    fixed.fold((f64::INFINITY, 0.0f64), |(l, h), (w, _)| (l.min(*w), h.max(*w)))
}

/// The nodes at parameter points `points[k]` of each patch k, with their basis tables and stencils.
pub(super) fn stencil_nodes(data: &[PatchData], points: &[Vec<[f64; 2]>]) -> Vec<PlateNode> {
    let mut nodes = Vec::new();
    for (k, (d, pts)) in data.iter().zip(points).enumerate() {
        let (m, n) = (d.m, d.n);
        let [[u0, u1], [v0, v1]] = d.domain;
        for &[s, t] in pts {
            let bu = basis_derivatives(m, s, u1 - u0);
            let bv = basis_derivatives(n, t, v1 - v0);
            let mut stencil = Vec::new();
            for i in 0..=m {
                for j in 0..=n {
                    let touches = (0..3).any(|a| (0..3 - a).any(|b| bu[a][i] * bv[b][j] != 0.0));
                    if touches {
                        stencil.push(i * (n + 1) + j);
                    }
                }
            }
            nodes.push(PlateNode { patch: k, coef: 1.0, bu, bv, stencil, local: Vec::new(), vars: Vec::new() });
        }
    }
    nodes
}

/// Each node's local variables: the free weights among its stencil.
pub(super) fn assign_locals(nodes: &mut [PlateNode], free: &[(usize, usize)], what: &ElementPath) -> Result<()> {
    for nd in nodes {
        for &idx in &nd.stencil {
            match free.iter().position(|&(k, i)| k == nd.patch && i == idx) {
                Some(g) => {
                    nd.local.push(Some(nd.vars.len()));
                    nd.vars.push(g);
                }
                None => nd.local.push(None),
            }
        }
        if nd.vars.len() > MAX_FREE {
            return Err(OptError::TooManyFreeWeights { what: what.clone(), count: nd.vars.len(), max: MAX_FREE });
        }
    }
    Ok(())
}
