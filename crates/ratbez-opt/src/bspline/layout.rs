//! Which variables the Newton solve moves: every weight of the curve, or for a periodic curve written out
//! with its wrapped poles ([`BSplineCurve::periodic_poles`]) one weight per distinct pole, the wrapped
//! poles' weights tied to theirs (docs/derivations/bspline.md, "Periodic curves").
//!
//! Tying folds the Hessian onto m variables with a cyclic band: weight j couples with j ± 1 … j ± p modulo
//! m. Ordered 0, m − 1, 1, m − 2, 2, … (a zig-zag), neighbours modulo m are at most 2p + 1 positions
//! apart, so the folded Hessian is again banded and the banded Cholesky serves it.

use ratbez_core::bspline::BSplineCurve;

use super::band::BandMatrix;
use super::Banded;

/// How the solve's variables make the curve's weights.
pub(super) enum Layout {
    /// One variable per weight.
    Plain,
    /// One variable per distinct pole of a periodic curve of `n` poles, `m` of them distinct.
    Periodic {
        n: usize,
        m: usize,
        /// The position of distinct pole j among the variables.
        pos: Vec<usize>,
        /// The half-bandwidth of the folded Hessian.
        bandwidth: usize,
    },
}

impl Layout {
    pub fn of(curve: &BSplineCurve) -> Layout {
        let Some(m) = curve.periodic_poles() else { return Layout::Plain };
        let (n, p) = (curve.points().len(), curve.degree());
        let mut pos = vec![0; m];
        for k in 0..m {
            let j = if k % 2 == 0 { k / 2 } else { m - 1 - k / 2 };
            pos[j] = k;
        }
        let mut bandwidth = 0;
        for i in 0..n {
            for l in i.saturating_sub(p)..i {
                bandwidth = bandwidth.max(pos[i % m].abs_diff(pos[l % m]));
            }
        }
        Layout::Periodic { n, m, pos, bandwidth }
    }

    /// The variable that weight i is (its own, or its distinct pole's).
    pub fn variable(&self, i: usize) -> usize {
        match self {
            Layout::Plain => i,
            Layout::Periodic { m, pos, .. } => pos[i % m],
        }
    }

    /// The variables of `weights` (the curve's, one per pole).
    pub fn variables(&self, weights: &[f64]) -> Vec<f64> {
        match self {
            Layout::Plain => weights.to_vec(),
            Layout::Periodic { m, pos, .. } => {
                let mut x = vec![0.0; *m];
                for (j, &k) in pos.iter().enumerate() {
                    x[k] = weights[j];
                }
                x
            }
        }
    }

    /// The curve's weights, one per pole, of the variables `x`.
    pub fn weights(&self, x: &[f64]) -> Vec<f64> {
        match self {
            Layout::Plain => x.to_vec(),
            Layout::Periodic { n, .. } => (0..*n).map(|i| x[self.variable(i)]).collect(),
        }
    }

    /// The weight index of variable k (a distinct pole's: the first of the poles it is).
    pub fn weight_of(&self, k: usize) -> usize {
        match self {
            Layout::Plain => k,
            Layout::Periodic { pos, .. } => pos.iter().position(|&q| q == k).expect("a variable's position"),
        }
    }

    /// ∇F and ∇²F in the variables from ∇F and ∇²F in the weights (summed over each tied group).
    fn fold(&self, g: Vec<f64>, h: BandMatrix) -> (Vec<f64>, BandMatrix) {
        let Layout::Periodic { m, bandwidth, .. } = self else { return (g, h) };
        let mut gx = vec![0.0; *m];
        let mut hx = BandMatrix::zeros(*m, *bandwidth);
        for (i, gi) in g.iter().enumerate() {
            gx[self.variable(i)] += gi;
            for l in i.saturating_sub(h.bandwidth())..=i {
                hx.add(self.variable(i), self.variable(l), h.get(i, l));
            }
        }
        (gx, hx)
    }
}

/// A criterion on the variables of a layout.
pub(super) struct Laid<'a, C: Banded> {
    pub criterion: &'a C,
    pub layout: &'a Layout,
}

impl<C: Banded> Banded for Laid<'_, C> {
    fn value(&self, x: &[f64]) -> f64 {
        self.criterion.value(&self.layout.weights(x))
    }
    fn derivatives(&self, x: &[f64]) -> (f64, Vec<f64>, BandMatrix) {
        let (f, g, h) = self.criterion.derivatives(&self.layout.weights(x));
        let (g, h) = self.layout.fold(g, h);
        (f, g, h)
    }
    fn rounding(&self, x: &[f64]) -> f64 {
        self.criterion.rounding(&self.layout.weights(x))
    }
}
