//! The stiffness density at a segment end of the standard form in closed form: the solver's innermost
//! kernel for criterion (3.5), a few hundred flops for the value, gradient and Hessian.
//!
//! At the end t = 0 of a degree-n segment with ω_0 = 1 (Prop. 3.2), write a = ω_1, b = ω_2, c = ω_3 (a
//! weight that does not exist counts 0), d_i = b_i − b_0 and N_k = n!/(n − k)!. Then Y = X − b_0 = Q/w
//! with Q = Σ ω_i d_i B_i (d_0 = 0), and at t = 0 (w = 1, Y = 0), from Q^(k) = Σ C(k, j) w^(j) Y^(k−j):
//!
//! - Y' = Q' = N_1 a d_1,
//! - Y'' = Q'' − 2w'Y' with Q'' = N_2 (b d_2 − 2a d_1), w' = N_1 (a − 1),
//! - Y''' = Q''' − 3w''Y' − 3w'Y'' with Q''' = N_3 (c d_3 − 3b d_2 + 3a d_1), w'' = N_2 (b − 2a + 1).
//!
//! (N_3 = 0 for n = 2, so c never enters there; w''' is not needed because Y = 0.) These are the
//! polynomials of Prop. 3.4: X''(0) = 2nω_1(1 − nω_1)d_1 + N_2 ω_2 d_2 expands the second. Q, w' and w''
//! are affine in (a, b, c) and Y' is affine, so the product rule needs no second derivatives of the
//! factors: ∂_jY'' = ∂_jQ'' − 2(∂_jw' Y' + w' ∂_jY'), ∂_jlY'' = −2(∂_jw' ∂_lY' + ∂_lw' ∂_jY'), and
//! ∂_jlY''' = −3(∂_jw'' ∂_lY' + ∂_lw'' ∂_jY') − 3(∂_jw' ∂_lY'' + ∂_lw' ∂_jY'' + w' ∂_jlY''). Derivatives
//! with respect to the segment's parameter u on an interval of length h divide the k-th by h^k. The end
//! t = 1 is the same with the indices mirrored (i → n − i): odd derivatives change sign, their squared
//! norms do not.
//!
//! Tests: the criterion's derivatives against the generic jet evaluation of the recurrence (3.2) and
//! against central differences (`tests/criteria.rs`), the expansion of Prop. 3.4 against the thesis' degree-4
//! example (`segment_criterion`'s tests).

use glam::DVec3;

/// One end of a segment in standard form: what the density there needs of the control points.
#[derive(Debug, Clone)]
pub(super) struct EndStiffness {
    /// The weights ω_1, ω_2, ω_3 counted from this end (`None` where the degree has no such weight).
    pub(super) index: [Option<usize>; 3],
    /// d_i = b_i − b_end, counted from this end (0 where the index does not exist).
    d: [DVec3; 3],
    /// N_1, N_2, N_3.
    falling: [f64; 3],
    /// c·α/h⁴ and c·β/h⁶ (c the end's factor a0 or a1).
    alpha: f64,
    beta: f64,
}

/// Y'', Y''' at the end with their gradients in (a, b, c) and the second derivatives that are not zero.
/// w' and Y' depend on a alone and w'' on a and b, so ∂²Y'' has only the (a, a) entry and ∂²Y''' only
/// (a, a) and (a, b): the (a, c), (b, b), (b, c), (c, c) entries of the formula all contain ∂_bY', ∂_cY',
/// ∂_bw', ∂_cw', ∂_cw'' or ∂_cY'', which vanish.
struct EndJets {
    y2: DVec3,
    y3: DVec3,
    g2: [DVec3; 3],
    g3: [DVec3; 3],
    h2aa: DVec3,
    h3aa: DVec3,
    h3ab: DVec3,
}

impl EndStiffness {
    /// The end `at_start` (t = 0) or t = 1 of the degree-n segment with `points` (relative to any origin),
    /// interval length `span`, factor `coef` and density α‖X''‖² + β‖X'''‖².
    pub(super) fn new(points: &[[f64; 3]], at_start: bool, span: f64, coef: f64, alpha: f64, beta: f64) -> Self {
        let n = points.len() - 1;
        let from_end = |i: usize| if at_start { i } else { n - i };
        let index = [1, 2, 3].map(|i| (i <= n).then(|| from_end(i)));
        let nf = n as f64;
        let mut e = EndStiffness {
            index,
            d: [DVec3::ZERO; 3],
            falling: [nf, nf * (nf - 1.0), nf * (nf - 1.0) * (nf - 2.0)],
            alpha: coef * alpha / span.powi(4),
            beta: coef * beta / span.powi(6),
        };
        e.set_points(points, at_start);
        e
    }

    /// The control points moved (same count).
    pub(super) fn set_points(&mut self, points: &[[f64; 3]], at_start: bool) {
        let n = points.len() - 1;
        let end = DVec3::from(points[if at_start { 0 } else { n }]);
        for (d, i) in self.d.iter_mut().zip(self.index) {
            *d = i.map_or(DVec3::ZERO, |i| DVec3::from(points[i]) - end);
        }
    }

    /// Y', Y'', Y''' and w', w'' at the end.
    fn values(&self, [a, b, c]: [f64; 3]) -> (DVec3, DVec3, DVec3, f64, f64) {
        let [n1, n2, n3] = self.falling;
        let [d1, d2, d3] = self.d;
        let (w1, w2) = (n1 * (a - 1.0), n2 * (b - 2.0 * a + 1.0));
        let y1 = n1 * a * d1;
        let y2 = n2 * (b * d2 - 2.0 * a * d1) - 2.0 * w1 * y1;
        let y3 = n3 * (c * d3 - 3.0 * b * d2 + 3.0 * a * d1) - 3.0 * w2 * y1 - 3.0 * w1 * y2;
        (y1, y2, y3, w1, w2)
    }

    /// The density c(α‖X''‖²/h⁴ + β‖X'''‖²/h⁶) at the weights (a, b, c) of this end.
    pub(super) fn value(&self, local: [f64; 3]) -> f64 {
        let (_, y2, y3, _, _) = self.values(local);
        self.alpha * y2.length_squared() + if self.beta != 0.0 { self.beta * y3.length_squared() } else { 0.0 }
    }

    #[inline]
    fn jets(&self, x: [f64; 3]) -> EndJets {
        let [n1, n2, n3] = self.falling;
        let [d1, d2, d3] = self.d;
        let (y1, y2, y3, w1, w2) = self.values(x);
        // ∂w' = (N_1, 0, 0), ∂w'' = (−2N_2, N_2, 0), ∂Y' = (N_1 d_1, 0, 0).
        let dy1a = n1 * d1;
        let g2 = [-2.0 * n2 * d1 - 2.0 * (n1 * y1 + w1 * dy1a), n2 * d2, DVec3::ZERO];
        let g3 = [
            3.0 * n3 * d1 - 3.0 * (-2.0 * n2 * y1 + w2 * dy1a) - 3.0 * (n1 * y2 + w1 * g2[0]),
            -3.0 * n3 * d2 - 3.0 * (n2 * y1) - 3.0 * (w1 * g2[1]),
            n3 * d3,
        ];
        let h2aa = -4.0 * n1 * dy1a;
        let h3aa = -3.0 * (2.0 * -2.0 * n2 * dy1a) - 3.0 * (2.0 * n1 * g2[0] + w1 * h2aa);
        let h3ab = -3.0 * (n2 * dy1a) - 3.0 * (n1 * g2[1]);
        EndJets { y2, y3, g2, g3, h2aa, h3aa, h3ab }
    }

    /// Add the density's value, gradient and Hessian at the weights (a, b, c) into (f, g, h) (h row-major,
    /// dim × dim), where `free[j]` is the free variable of a, b or c (`None` for a fixed weight). Every
    /// weight is its own free variable here: the standard form eliminates nothing.
    pub(super) fn add_derivatives(
        &self,
        local: [f64; 3],
        free: [Option<usize>; 3],
        f: &mut f64,
        g: &mut [f64],
        h: &mut [f64],
    ) {
        let e = self.jets(local);
        let (al, be) = (self.alpha, self.beta);
        *f += al * e.y2.length_squared() + be * e.y3.length_squared();
        // Half the gradient and Hessian in (a, b, c), written out: ∂_cY'' = 0, and the only second
        // derivatives are those of EndJets.
        let [g2a, g2b, _] = e.g2;
        let [g3a, g3b, g3c] = e.g3;
        let lg = [al * e.y2.dot(g2a) + be * e.y3.dot(g3a), al * e.y2.dot(g2b) + be * e.y3.dot(g3b), be * e.y3.dot(g3c)];
        let ab = al * g2a.dot(g2b) + be * (g3a.dot(g3b) + e.y3.dot(e.h3ab));
        let (ac, bc) = (be * g3a.dot(g3c), be * g3b.dot(g3c));
        let lh = [
            [al * (g2a.dot(g2a) + e.y2.dot(e.h2aa)) + be * (g3a.dot(g3a) + e.y3.dot(e.h3aa)), ab, ac],
            [ab, al * g2b.dot(g2b) + be * g3b.dot(g3b), bc],
            [ac, bc, be * g3c.dot(g3c)],
        ];
        let n = g.len();
        for j in 0..3 {
            let Some(sj) = free[j] else { continue };
            g[sj] += 2.0 * lg[j];
            for l in 0..3 {
                if let Some(sl) = free[l] {
                    h[sj * n + sl] += 2.0 * lh[j][l];
                }
            }
        }
    }
}

/// Where a weight of an end comes from: a free variable, or a constant (a fixed weight, the far end's 1,
/// or 0 for a weight the degree does not have).
#[derive(Debug, Clone, Copy)]
enum Source {
    Free(usize),
    Constant(f64),
}

/// The closed forms of (3.5) at t = 0 and t = 1 with the sources of their weights.
#[derive(Debug, Clone)]
pub(super) struct EndForm {
    pub(super) ends: [EndStiffness; 2],
    sources: [[Source; 3]; 2],
    /// The smallest and largest weight that is not free.
    fixed_range: (f64, f64),
    /// a0, a1.
    pub(super) factors: [f64; 2],
}

impl EndForm {
    /// The two ends of a segment whose weights are `base` (standard form) with free weights `free`.
    pub(super) fn new(ends: [EndStiffness; 2], base: &[f64], free: &[usize], factors: [f64; 2]) -> Self {
        let source = |i: Option<usize>| match i {
            None => Source::Constant(0.0),
            Some(i) => free.iter().position(|&k| k == i).map_or(Source::Constant(base[i]), Source::Free),
        };
        let sources = [ends[0].index.map(source), ends[1].index.map(source)];
        let fixed = base.iter().enumerate().filter(|(i, _)| !free.contains(i)).map(|(_, w)| *w);
        let fixed_range = fixed.fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
        EndForm { ends, sources, fixed_range, factors }
    }

    /// Smallest over largest of all the weights at the free weights x.
    pub(super) fn weight_ratio(&self, x: &[f64]) -> f64 {
        let (lo, hi) = x.iter().fold(self.fixed_range, |(l, h), v| (l.min(*v), h.max(*v)));
        lo / hi
    }

    fn local(&self, end: usize, x: &[f64]) -> [f64; 3] {
        self.sources[end].map(|s| match s {
            Source::Free(k) => x[k],
            Source::Constant(v) => v,
        })
    }

    /// (3.5) at the free weights x (+∞ unless they are positive and finite).
    pub(super) fn value(&self, x: &[f64]) -> f64 {
        if x.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
            return f64::INFINITY;
        }
        self.ends[0].value(self.local(0, x)) + self.ends[1].value(self.local(1, x))
    }

    /// (3.5) with its gradient and Hessian (row-major, zeroed by the caller) at the free weights x.
    pub(super) fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        let mut f = 0.0;
        for (k, end) in self.ends.iter().enumerate() {
            let free = self.sources[k].map(|s| match s {
                Source::Free(j) => Some(j),
                Source::Constant(_) => None,
            });
            end.add_derivatives(self.local(k, x), free, &mut f, g, h);
        }
        f
    }
}
