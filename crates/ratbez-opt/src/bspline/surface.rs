//! The plate criterion (thesis ch. 5, (5.2)) over a B-spline surface's own weights: Σ over the four corners
//! of every knot span of ‖Suu‖² + 2‖Suv‖² + ‖Svv‖², each corner from inside its span — the patches' corner
//! form at every point of the knot grid, the surface's net and knots kept ([derivation](../../../../docs/derivations/bspline.md)).
//!
//! A node of span (ku, kv) depends on the (p + 1)(q + 1) weights of rows ku − p … ku and columns
//! kv − q … kv of the net; with the net's weights numbered row-major (i along u), those lie within
//! p · n_v + q of each other, so the Hessian is banded with that half-bandwidth; numbered column-major,
//! within q · n_u + p. The criterion takes its variables in whichever order gives the narrower band (a
//! degree-(6, 10) face of 7 × 286 poles: 76 instead of 1,726), and only the weights that some node's value
//! depends on are free (a weight no corner sees would be a flat direction of the Hessian).

use ratbez_core::bspline::{basis_derivatives_into, BSplineSurface};
use ratbez_core::document::{SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::{DVec3, ElementPath};

use super::band::BandMatrix;
use super::{newton, Banded};
use crate::error::{check_finite, OptError, Result};
use crate::fair::with_bounds;
use crate::jet::{Real, V3};
use crate::report::{FairingReport, Outcome};
use crate::solve::SolveOptions;

/// The plate criterion at the knot grid of a B-spline surface (see the module documentation).
#[derive(Debug, Clone)]
pub struct BSplineSurfaceCriterion {
    degree: [usize; 2],
    counts: [usize; 2],
    /// Variables numbered column-major (v outer) rather than row-major.
    v_major: bool,
    /// The points in variable order.
    points: Vec<DVec3>,
    /// Per node: the flat index of its span's first weight (row ku − p, column kv − q).
    first: Vec<(usize, usize)>,
    /// Per node: N^(d)_i(u) (3 × (p + 1)) then M^(d)_j(v) (3 × (q + 1)).
    table: Vec<f64>,
}

impl BSplineSurfaceCriterion {
    /// The criterion on `surface`'s net and knots.
    pub fn new(surface: &BSplineSurface) -> Self {
        let [p, q] = surface.degree();
        let [nu, nv] = surface.counts();
        let v_major = q * nu + p < p * nv + q;
        let own = super::centred(surface.points());
        let mut points = vec![DVec3::ZERO; nu * nv];
        for i in 0..nu {
            for j in 0..nv {
                points[if v_major { j * nu + i } else { i * nv + j }] = own[i * nv + j];
            }
        }
        let mut c = BSplineSurfaceCriterion {
            degree: [p, q],
            counts: [nu, nv],
            v_major,
            points,
            first: Vec::new(),
            table: Vec::new(),
        };
        let mut scratch = Vec::new();
        let (wu, wv) = (3 * (p + 1), 3 * (q + 1));
        let knots = surface.knots();
        for (ku, [u0, u1]) in surface.spans(0) {
            for (kv, [v0, v1]) in surface.spans(1) {
                for (u, v) in [(u0, v0), (u1, v0), (u0, v1), (u1, v1)] {
                    c.first.push((ku - p, kv - q));
                    let at = c.table.len();
                    c.table.resize(at + wu + wv, 0.0);
                    basis_derivatives_into(&knots[0], ku, u, p, &mut c.table[at..at + wu], &mut scratch);
                    basis_derivatives_into(&knots[1], kv, v, q, &mut c.table[at + wu..], &mut scratch);
                }
            }
        }
        c
    }

    /// The half-bandwidth of the Hessian: p · n_v + q row-major, q · n_u + p column-major.
    fn bandwidth(&self) -> usize {
        let ([p, q], [nu, nv]) = (self.degree, self.counts);
        if self.v_major {
            q * nu + p
        } else {
            p * nv + q
        }
    }

    /// The variable of net weight (i, j): the criterion's weights are in this order.
    pub fn variable_of(&self, i: usize, j: usize) -> usize {
        if self.v_major {
            j * self.counts[0] + i
        } else {
            i * self.counts[1] + j
        }
    }

    /// The variable of local weight k of the node whose span starts at (i0, j0).
    fn global(&self, (i0, j0): (usize, usize), k: usize) -> usize {
        let q1 = self.degree[1] + 1;
        self.variable_of(i0 + k / q1, j0 + k % q1)
    }

    /// Whether each variable enters some node's value (a basis product of order ≤ 2 not zero there).
    pub fn influenced(&self) -> Vec<bool> {
        let [p, q] = self.degree;
        let (wu, wv) = (3 * (p + 1), 3 * (q + 1));
        let mut seen = vec![false; self.points.len()];
        for n in 0..self.first.len() {
            let t = &self.table[n * (wu + wv)..(n + 1) * (wu + wv)];
            let (tu, tv) = t.split_at(wu);
            for k in 0..(p + 1) * (q + 1) {
                let (i, j) = (k / (q + 1), k % (q + 1));
                if ORDERS.iter().any(|&(a, b)| tu[a * (p + 1) + i] * tv[b * (q + 1) + j] != 0.0) {
                    seen[self.global(self.first[n], k)] = true;
                }
            }
        }
        seen
    }

    /// ‖Suu‖² + 2‖Suv‖² + ‖Svv‖² at node `n` from its local weights (row-major over the span's net).
    fn density<T: Real>(&self, n: usize, w: &[T]) -> T {
        let [p, q] = self.degree;
        let (wu, wv) = (3 * (p + 1), 3 * (q + 1));
        let t = &self.table[n * (wu + wv)..(n + 1) * (wu + wv)];
        let (tu, tv) = t.split_at(wu);
        // Homogeneous partials (a, b) for (0,0) (1,0) (0,1) (2,0) (1,1) (0,2).
        const ORDERS: [(usize, usize); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];
        let mut a = [V3::<T>::zero(); 6];
        let mut h = [T::cst(0.0); 6];
        for i in 0..=p {
            for j in 0..=q {
                let k = i * (q + 1) + j;
                let point = self.points[self.global(self.first[n], k)].to_array();
                for (o, &(da, db)) in ORDERS.iter().enumerate() {
                    let c = tu[da * (p + 1) + i] * tv[db * (q + 1) + j];
                    if c != 0.0 {
                        let cw = w[k] * c;
                        h[o] = h[o] + cw;
                        a[o] = a[o].plus(V3::from_point(point, cw));
                    }
                }
            }
        }
        let inv = T::cst(1.0) / h[0];
        let s = a[0].scale(inv);
        let su = a[1].minus(s.scale(h[1])).scale(inv);
        let sv = a[2].minus(s.scale(h[2])).scale(inv);
        let suu = a[3].minus(su.scale(h[1] * 2.0)).minus(s.scale(h[3])).scale(inv);
        let suv = a[4].minus(sv.scale(h[1])).minus(su.scale(h[2])).minus(s.scale(h[4])).scale(inv);
        let svv = a[5].minus(sv.scale(h[2] * 2.0)).minus(s.scale(h[5])).scale(inv);
        suu.norm2() + suv.norm2() * 2.0 + svv.norm2()
    }

    fn local<T: Copy>(&self, n: usize, w: &[f64], make: impl Fn(f64, usize) -> T) -> Vec<T> {
        let count = (self.degree[0] + 1) * (self.degree[1] + 1);
        (0..count).map(|k| make(w[self.global(self.first[n], k)], k)).collect()
    }

    /// The density at node `n` with its gradient and Hessian (row-major, N × N) in the span's N local
    /// weights, by the derivatives of the quotient recurrence written out (see [`plate_node`]).
    fn node_derivatives(&self, n: usize, w: &[f64], out: &mut NodeBuffers) -> f64 {
        let [p, q] = self.degree;
        let (wu, wv) = (3 * (p + 1), 3 * (q + 1));
        let t = &self.table[n * (wu + wv)..(n + 1) * (wu + wv)];
        let (tu, tv) = t.split_at(wu);
        let count = (p + 1) * (q + 1);
        out.basis.clear();
        out.points.clear();
        out.weights.clear();
        for o in ORDERS {
            for k in 0..count {
                let (i, j) = (k / (q + 1), k % (q + 1));
                out.basis.push(tu[o.0 * (p + 1) + i] * tv[o.1 * (q + 1) + j]);
            }
        }
        for k in 0..count {
            let g = self.global(self.first[n], k);
            out.points.push(self.points[g]);
            out.weights.push(w[g]);
        }
        plate_node(out)
    }
}

/// The orders (a, b) of ∂^(a+b)/∂u^a∂v^b the plate criterion needs, in the order the recurrence uses them.
const ORDERS: [(usize, usize); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];

/// W S_o = A_o − Σ coef · W_c · S_o' over these (coef, c, o') for each order o (the quotient rule of the
/// homogeneous surface, up to second order).
const TERMS: [&[(f64, usize, usize)]; 6] = [
    &[],
    &[(1.0, 1, 0)],
    &[(1.0, 2, 0)],
    &[(2.0, 1, 1), (1.0, 3, 0)],
    &[(1.0, 1, 2), (1.0, 2, 1), (1.0, 4, 0)],
    &[(2.0, 2, 2), (1.0, 5, 0)],
];

/// One node's inputs and outputs, reused from node to node.
#[derive(Default)]
struct NodeBuffers {
    /// n_ok = ∂W_o/∂ω_k, row o of `count` entries.
    basis: Vec<f64>,
    points: Vec<DVec3>,
    weights: Vec<f64>,
    /// ∂f/∂ω_k and ∂²f/∂ω_k∂ω_l (row-major, upper triangle filled).
    grad: Vec<f64>,
    hess: Vec<f64>,
    g: Vec<DVec3>,
    h: Vec<DVec3>,
}

/// ‖S_uu‖² + 2‖S_uv‖² + ‖S_vv‖² with its gradient and Hessian in the node's weights. With W_o = Σ_k n_ok ω_k
/// and A_o = Σ_k n_ok ω_k P_k, W S_o = A_o − Σ coef W_c S_o' ([`TERMS`]); differentiating,
/// G_ok = ∂S_o/∂ω_k = [n_ok P_k − n_0k S_o − Σ coef (n_ck S_o' + W_c G_o'k)] / W and
/// H_okl = −[n_0l G_ok + n_0k G_ol + Σ coef (n_ck G_o'l + n_cl G_o'k + W_c H_o'kl)] / W.
fn plate_node(b: &mut NodeBuffers) -> f64 {
    let m = b.weights.len();
    let n = |o: usize, k: usize| b.basis[o * m + k];
    let (mut wo, mut ao) = ([0.0; 6], [DVec3::ZERO; 6]);
    for o in 0..6 {
        for k in 0..m {
            wo[o] += n(o, k) * b.weights[k];
            ao[o] += (n(o, k) * b.weights[k]) * b.points[k];
        }
    }
    let inv = 1.0 / wo[0];
    let mut s = [DVec3::ZERO; 6];
    for o in 0..6 {
        let mut v = ao[o];
        for &(c, wc, op) in TERMS[o] {
            v -= c * wo[wc] * s[op];
        }
        s[o] = v * inv;
    }
    b.g.clear();
    b.g.resize(6 * m, DVec3::ZERO);
    for o in 0..6 {
        for k in 0..m {
            let mut v = n(o, k) * b.points[k] - n(0, k) * s[o];
            for &(c, wc, op) in TERMS[o] {
                v -= c * (n(wc, k) * s[op] + wo[wc] * b.g[op * m + k]);
            }
            b.g[o * m + k] = v * inv;
        }
    }
    b.h.clear();
    b.h.resize(6 * m * m, DVec3::ZERO);
    for o in 0..6 {
        for k in 0..m {
            for l in k..m {
                let mut v = n(0, l) * b.g[o * m + k] + n(0, k) * b.g[o * m + l];
                for &(c, wc, op) in TERMS[o] {
                    v += c
                        * (n(wc, k) * b.g[op * m + l]
                            + n(wc, l) * b.g[op * m + k]
                            + wo[wc] * b.h[(op * m + k) * m + l]);
                }
                b.h[(o * m + k) * m + l] = -v * inv;
            }
        }
    }
    b.grad.clear();
    b.grad.resize(m, 0.0);
    b.hess.clear();
    b.hess.resize(m * m, 0.0);
    let mut f = 0.0;
    for (o, c) in [(3, 1.0), (4, 2.0), (5, 1.0)] {
        f += c * s[o].length_squared();
        for k in 0..m {
            b.grad[k] += 2.0 * c * s[o].dot(b.g[o * m + k]);
            for l in k..m {
                b.hess[k * m + l] +=
                    2.0 * c * (b.g[o * m + k].dot(b.g[o * m + l]) + s[o].dot(b.h[(o * m + k) * m + l]));
            }
        }
    }
    f
}

impl Banded for BSplineSurfaceCriterion {
    fn value(&self, w: &[f64]) -> f64 {
        (0..self.first.len()).map(|n| self.density(n, &self.local(n, w, |v, _| v))).sum()
    }

    fn rounding(&self, w: &[f64]) -> f64 {
        let f = self.value(w);
        let shifted = |by: DVec3| {
            let mut c = self.clone();
            c.points.iter_mut().for_each(|p| *p += by);
            c.value(w)
        };
        super::translations(&self.points).iter().map(|&by| (shifted(by) - f).abs()).fold(0.0, f64::max)
    }

    fn derivatives(&self, w: &[f64]) -> (f64, Vec<f64>, BandMatrix) {
        let (mut f, mut g, mut h) = (0.0, vec![0.0; w.len()], BandMatrix::zeros(w.len(), self.bandwidth()));
        let count = (self.degree[0] + 1) * (self.degree[1] + 1);
        let mut buffers = NodeBuffers::default();
        for n in 0..self.first.len() {
            f += self.node_derivatives(n, w, &mut buffers);
            for a in 0..count {
                let ga = self.global(self.first[n], a);
                g[ga] += buffers.grad[a];
                for b in a..count {
                    h.add(self.global(self.first[n], b), ga, buffers.hess[a * count + b]);
                }
            }
        }
        (f, g, h)
    }
}

/// The plate criterion on `surface`.
pub fn bspline_surface_criterion(surface: &BSplineSurface, _what: &ElementPath) -> Result<BSplineSurfaceCriterion> {
    Ok(BSplineSurfaceCriterion::new(surface))
}

/// The normal form, in the variable order of `c`: weights scaled so ω_00 = 1; fixed are ω_00 and, for a
/// surface clamped in both directions, its four corner weights (as the curves' end weights), the spec's
/// `fixed` [i, j], and the weights no node depends on.
fn normal_form(surface: &BSplineSurface, c: &BSplineSurfaceCriterion, fixed: &[Vec<usize>]) -> (Vec<f64>, Vec<usize>) {
    let w00 = surface.weights()[0];
    let [nu, nv] = surface.counts();
    let mut weights = vec![0.0; nu * nv];
    for i in 0..nu {
        for j in 0..nv {
            weights[c.variable_of(i, j)] = surface.weights()[i * nv + j] / w00;
        }
    }
    let clamped = [0, 1].iter().all(|&d| {
        let (p, k) = (surface.degree()[d], &surface.knots()[d]);
        k[..=p].iter().all(|&x| x == k[0]) && k[k.len() - 1 - p..].iter().all(|&x| x == k[k.len() - 1])
    });
    let mut held = vec![c.variable_of(0, 0)];
    if clamped {
        held.extend([c.variable_of(0, nv - 1), c.variable_of(nu - 1, 0), c.variable_of(nu - 1, nv - 1)]);
    }
    held.extend(fixed.iter().filter(|k| k.len() == 2).map(|k| c.variable_of(k[0], k[1])));
    let seen = c.influenced();
    let free = (0..nu * nv).filter(|i| seen[*i] && !held.contains(i)).collect();
    (weights, free)
}

/// Weights and report indices in variable order back to the net's row-major order.
fn to_net(surface: &BSplineSurface, c: &BSplineSurfaceCriterion, mut r: FairingReport) -> FairingReport {
    let [nu, nv] = surface.counts();
    let mut net = vec![0.0; nu * nv];
    let mut back = vec![0; nu * nv];
    for i in 0..nu {
        for j in 0..nv {
            net[i * nv + j] = r.weights[c.variable_of(i, j)];
            back[c.variable_of(i, j)] = i * nv + j;
        }
    }
    r.weights = net;
    r.active_bounds.iter_mut().for_each(|b| b.index = back[b.index]);
    r
}

/// Fair the weights of `surface` by the plate criterion at its knot grid: the faired surface (the input
/// where no verified minimum was reached) and the report (every weight, row-major, in normal form).
pub fn fair_bspline_surface(
    surface: &BSplineSurface,
    spec: Option<&SurfaceFairingSpec>,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<(BSplineSurface, FairingReport)> {
    let default = SurfaceFairingSpec::new(SurfaceCriterionName::Plate);
    let spec = spec.unwrap_or(&default);
    let c = bspline_surface_criterion(surface, what)?;
    let (weights, free) = normal_form(surface, &c, spec.fixed());
    if surface.degree().iter().any(|&d| d < 2) || free.is_empty() {
        let why = if free.is_empty() {
            "every weight is fixed"
        } else {
            "the plate criterion needs degree ≥ 2 in both directions"
        };
        let value = if surface.degree().iter().any(|&d| d < 2) { f64::NAN } else { c.value(&weights) };
        let r = FairingReport::exact(Outcome::NothingToFair, value, value, weights, &format!("nothing to fair: {why}"));
        return Ok((surface.clone(), to_net(surface, &c, r)));
    }
    check_finite(&[c.value(&weights)], "the criterion at the document's weights", what)?;
    let opts = with_bounds(opts, spec.weight_bounds(), what)?;
    let problem = newton::Problem { criterion: &c, weights: weights.clone(), free, bounds: opts.bounds };
    let mut r = problem.solve(&opts);
    r.normalisation = Some("weights scaled so the first is 1; the corner weights are fixed".into());
    check_finite(&[r.before, r.after], "the criterion", what)?;
    check_finite(&r.weights, "a faired weight", what)?;
    // Kept weights are the surface's own (row-major), as the document keeps them.
    let r = to_net(surface, &c, r).written_or_kept(surface.weights());
    let faired = if r.is_verified_minimum() { surface.with_weights(&r.weights)? } else { surface.clone() };
    Ok((faired, r))
}

/// The plate criterion at the knot grid of `surface` with its weights (scaled so ω_00 = 1).
pub fn energy_bspline_surface(surface: &BSplineSurface, what: &ElementPath) -> Result<f64> {
    if let Some(&d) = surface.degree().iter().find(|&&d| d < 2) {
        let [p, q] = surface.degree();
        return Err(OptError::DegreeTooLow {
            what: what.clone(),
            reason: format!("degree ({p}, {q}): the plate criterion needs degree ≥ 2 in both directions, not {d}"),
        });
    }
    let c = bspline_surface_criterion(surface, what)?;
    let (weights, _) = normal_form(surface, &c, &[]);
    let v = c.value(&weights);
    check_finite(&[v], "the criterion", what)?;
    Ok(v)
}
