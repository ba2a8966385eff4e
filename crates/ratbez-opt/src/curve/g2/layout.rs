//! The layout of every segment's free weights in the global vector z of log-weights, and the sparse rows
//! of the joints' (linearised) conditions over it (derivation in `docs/derivations/g2.md`).

use nalgebra::DVector;
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::FairingSpec;
use ratbez_core::ElementPath;

use crate::error::{OptError, Result};
use crate::fair::segment_criterion;
use crate::objective::Objective;

/// One linear constraint Σ coef·z = rhs over the global variable vector (a joint's condition linearised).
#[derive(Debug, Clone)]
pub(super) struct Row {
    /// (segment, local variable, coefficient).
    pub(super) terms: Vec<(usize, usize, f64)>,
    pub(super) rhs: f64,
}

/// The per-segment criteria and where their variables sit in z. A held segment keeps its criterion (for
/// its value) but no variables; its `normal` weights are the held ones.
#[derive(Default)]
pub(super) struct Layout {
    pub(super) held: Vec<bool>,
    pub(super) criteria: Vec<Option<crate::curve::SegmentCriterion>>,
    /// Normal-form weights at the start, per segment.
    pub(super) normal: Vec<Vec<f64>>,
    /// Free weight indices per segment.
    pub(super) free: Vec<Vec<usize>>,
    pub(super) offset: Vec<usize>,
    pub(super) dim: usize,
}

impl Layout {
    /// How many of z's variables are segment s's.
    pub(super) fn variables(&self, s: usize) -> usize {
        if self.held[s] {
            0
        } else {
            self.free[s].len()
        }
    }

    /// Whether segment s's weights include eliminated ones (the two-point form): then they are not each a
    /// single e^{z_k} or a constant.
    pub(super) fn eliminates(&self, s: usize) -> bool {
        !self.held[s] && self.criteria[s].as_ref().is_some_and(|c| c.eliminated().is_some())
    }

    /// Every weight of segment s at z (normal form).
    pub(super) fn weights_at(&self, s: usize, z: &DVector<f64>) -> Vec<f64> {
        if self.criteria[s].is_none() && !self.held[s] {
            // Every weight its own variable where it has one (make_g2's layout), else the normal form's.
            let mut w = self.normal[s].clone();
            for (k, &i) in self.free[s].iter().enumerate() {
                w[i] = z[self.offset[s] + k].exp();
            }
            return w;
        }
        segment_weights(self, s, z)
    }

    /// ∂ω_i/∂z_k for segment s's local variable k: J_ik e^{z_k}, J the criterion's constant Jacobian of the
    /// weights in the free ones (the identity's columns without an elimination).
    pub(super) fn weight_derivative(&self, s: usize, z: &DVector<f64>, i: usize, k: usize) -> f64 {
        let x = z[self.offset[s] + k].exp();
        match &self.criteria[s] {
            Some(c) => c.jac(i, k) * x,
            None if self.free[s][k] == i => x,
            None => 0.0,
        }
    }
}

/// Whether a segment's weights are variables of the joint solve.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Hold {
    Free,
    /// Held at its current weights (normal form): a segment outside a re-fair's window.
    Current,
    /// Held at these normal-form weights (its own minimum, after the degenerate valley).
    At(Vec<f64>),
}

/// The layout of `segs`, where `global[s]` is segment s's index in the curve (the name in messages).
pub(super) fn build_layout(
    segs: &[RationalBezier],
    global: &[usize],
    spec: &FairingSpec,
    what: &ElementPath,
    held: &[Hold],
) -> Result<Layout> {
    let parts = (0..segs.len()).map(|s| -> Result<_> {
        let seg = &segs[s];
        let at = what.segment(global[s]);
        let movable = seg.degree() >= 2 && (1..seg.degree()).any(|i| !spec.fixed().contains(&i));
        Ok(if movable {
            let c = segment_criterion(seg, spec, &at).map_err(|e| e.located(&at))?;
            match &held[s] {
                Hold::At(w) => (Some(c), w.clone(), Vec::new()),
                Hold::Current => {
                    let normal = c.weights(&c.start());
                    (Some(c), normal, Vec::new())
                }
                Hold::Free => {
                    let normal = c.weights(&c.start());
                    let free = c.free_indices().to_vec();
                    (Some(c), normal, free)
                }
            }
        } else {
            let normal = seg.standard_weights().map_err(|e| OptError::from(e).located(&at))?.0;
            (None, normal, Vec::new())
        })
    });
    let mut layout = Layout::default();
    for (s, part) in parts.enumerate() {
        let (c, normal, free) = part?;
        layout.offset.push(layout.dim);
        layout.dim += free.len();
        layout.held.push(held[s] != Hold::Free);
        layout.criteria.push(c);
        layout.normal.push(normal);
        layout.free.push(free);
    }
    Ok(layout)
}

pub(super) fn start_point(layout: &Layout) -> DVector<f64> {
    let mut z = DVector::zeros(layout.dim);
    for (s, free) in layout.free.iter().enumerate() {
        for (k, &i) in free.iter().enumerate() {
            z[layout.offset[s] + k] = layout.normal[s][i].ln();
        }
    }
    z
}

pub(super) fn segment_x(layout: &Layout, s: usize, z: &DVector<f64>) -> Vec<f64> {
    with_x(layout, s, z, <[f64]>::to_vec)
}

/// `f` of segment s's free weights at z, without allocating for the usual few.
fn with_x<R>(layout: &Layout, s: usize, z: &DVector<f64>, f: impl FnOnce(&[f64]) -> R) -> R {
    let fill = |x: &mut [f64]| {
        if layout.held[s] {
            let c = layout.criteria[s].as_ref().expect("held segments keep their criterion");
            for (x, &i) in x.iter_mut().zip(c.free_indices()) {
                *x = layout.normal[s][i];
            }
        } else {
            for (k, x) in x.iter_mut().enumerate() {
                *x = z[layout.offset[s] + k].exp();
            }
        }
    };
    let n = if layout.held[s] {
        layout.criteria[s].as_ref().map_or(0, |c| c.free_indices().len())
    } else {
        layout.free[s].len()
    };
    let mut stack = [0.0; 16];
    if n <= stack.len() {
        fill(&mut stack[..n]);
        f(&stack[..n])
    } else {
        let mut heap = vec![0.0; n];
        fill(&mut heap);
        f(&heap)
    }
}

pub(super) fn segment_weights(layout: &Layout, s: usize, z: &DVector<f64>) -> Vec<f64> {
    if layout.held[s] {
        return layout.normal[s].clone();
    }
    match &layout.criteria[s] {
        Some(c) => with_x(layout, s, z, |x| c.weights(x)),
        None => layout.normal[s].clone(),
    }
}

pub(super) fn segment_value(layout: &Layout, s: usize, z: &DVector<f64>) -> f64 {
    match &layout.criteria[s] {
        Some(c) => with_x(layout, s, z, |x| c.value(x)),
        // Lines and fully fixed segments: the value does not change; see `fair::segment_value`.
        None => 0.0,
    }
}

/// A as a dense-per-row sparse matrix times a vector, and Aᵀ times a vector.
pub(super) fn a_mul(rows: &[Row], layout: &Layout, z: &DVector<f64>) -> DVector<f64> {
    DVector::from_iterator(
        rows.len(),
        rows.iter().map(|r| r.terms.iter().map(|&(s, k, c)| c * z[layout.offset[s] + k]).sum()),
    )
}

pub(super) fn at_mul(rows: &[Row], layout: &Layout, mu: &DVector<f64>) -> DVector<f64> {
    let mut out = DVector::zeros(layout.dim);
    for (j, r) in rows.iter().enumerate() {
        for &(s, k, c) in &r.terms {
            out[layout.offset[s] + k] += c * mu[j];
        }
    }
    out
}
