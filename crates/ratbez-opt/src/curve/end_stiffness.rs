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
    /// The Gram matrix d_i · d_j.
    gram: [[f64; 3]; 3],
    /// N_1, N_2, N_3.
    falling: [f64; 3],
    /// c·α/h⁴ and c·β/h⁶ (c the end's factor a0 or a1).
    alpha: f64,
    beta: f64,
}

/// Y'' and Y''' at an end as combinations of d_1, d_2, d_3, with w', w'' and Y' = N_1 a d_1.
struct Coefficients {
    w1: f64,
    w2: f64,
    /// N_1 a, the coefficient of Y' on d_1.
    y1: f64,
    /// Y'' = p_0 d_1 + p_1 d_2.
    p: [f64; 2],
    /// Y''' = q_0 d_1 + q_1 d_2 + q_2 d_3.
    q: [f64; 3],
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
            gram: [[0.0; 3]; 3],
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
        self.gram = self.d.map(|di| self.d.map(|dj| di.dot(dj)));
    }

    /// The coefficients of Y', Y'', Y''' on the d_i and w', w'' at the weights (a, b, c) (module doc).
    fn coefficients(&self, [a, b, c]: [f64; 3]) -> Coefficients {
        let [n1, n2, n3] = self.falling;
        let (w1, w2, y1) = (n1 * (a - 1.0), n2 * (b - 2.0 * a + 1.0), n1 * a);
        let p = [-2.0 * n2 * a - 2.0 * w1 * y1, n2 * b];
        let q = [3.0 * n3 * a - 3.0 * w2 * y1 - 3.0 * w1 * p[0], -3.0 * n3 * b - 3.0 * w1 * p[1], n3 * c];
        Coefficients { w1, w2, y1, p, q }
    }

    /// Y'' and Y''' from their coefficients.
    fn vectors(&self, k: &Coefficients) -> (DVec3, DVec3) {
        let [d1, d2, d3] = self.d;
        (d1 * k.p[0] + d2 * k.p[1], d1 * k.q[0] + d2 * k.q[1] + d3 * k.q[2])
    }

    /// The density c(α‖X''‖²/h⁴ + β‖X'''‖²/h⁶) at the weights (a, b, c) of this end.
    pub(super) fn value(&self, local: [f64; 3]) -> f64 {
        let (y2, y3) = self.vectors(&self.coefficients(local));
        self.alpha * y2.length_squared() + if self.beta != 0.0 { self.beta * y3.length_squared() } else { 0.0 }
    }

    /// Add the density's value, gradient and Hessian at the weights (a, b, c) into (f, g, h) (h row-major,
    /// dim × dim), where `free[j]` is the free variable of a, b or c (`None` for a fixed weight). Every
    /// weight is its own free variable here: the standard form eliminates nothing.
    ///
    /// Every derivative of Y'' and Y''' is a combination of d_1, d_2, d_3 with few terms: ∂_aY'' = s d_1,
    /// ∂_bY'' = N_2 d_2, ∂_aY''' = t_0 d_1 + t_1 d_2, ∂_bY''' = u_0 d_1 + u_1 d_2, ∂_cY''' = N_3 d_3,
    /// ∂_aaY'' = e d_1, ∂_aaY''' = k d_1, ∂_abY''' = m (d_1 + d_2) (the product rules of the module doc with
    /// ∂w' = (N_1, 0, 0), ∂w'' = (−2N_2, N_2, 0), ∂Y' = (N_1 d_1, 0, 0)); no other second derivative is
    /// non-zero. The dot products of the gradient and Hessian are then a few scalar products with the Gram
    /// matrix d_i · d_j (set with the points) — except those with Y'' and Y''' themselves, taken from the
    /// vectors (d_i · Y''), which keeps the gradient exact where Y'' or Y''' nearly cancel (a straight
    /// polygon, minimum 0). A fifth of the flops of the same sums on 3-vectors.
    pub(super) fn add_derivatives(
        &self,
        local: [f64; 3],
        free: [Option<usize>; 3],
        f: &mut f64,
        g: &mut [f64],
        h: &mut [f64],
    ) {
        let [n1, n2, n3] = self.falling;
        let [d1, d2, d3] = self.d;
        let gm = &self.gram;
        let k = self.coefficients(local);
        let (y2, y3) = self.vectors(&k);
        let (r2, r3) = ([y2.dot(d1), y2.dot(d2)], [y3.dot(d1), y3.dot(d2), y3.dot(d3)]);
        let (w1, w2, y1, p) = (k.w1, k.w2, k.y1, k.p);
        let s = -2.0 * n2 - 2.0 * (n1 * y1 + w1 * n1);
        let t = [3.0 * n3 - 3.0 * (-2.0 * n2 * y1 + w2 * n1) - 3.0 * (n1 * p[0] + w1 * s), -3.0 * n1 * p[1]];
        let u = [-3.0 * n2 * y1, -3.0 * n3 - 3.0 * w1 * n2];
        let e = -4.0 * n1 * n1;
        let kaa = 12.0 * n1 * n2 - 3.0 * (2.0 * n1 * s + w1 * e);
        let m = -3.0 * n1 * n2;
        // x · y for x = x_0 d_1 + x_1 d_2 and y likewise.
        let dot12 = |x: [f64; 2], y: [f64; 2]| {
            x[0] * y[0] * gm[0][0] + (x[0] * y[1] + x[1] * y[0]) * gm[0][1] + x[1] * y[1] * gm[1][1]
        };
        let (al, be) = (self.alpha, self.beta);
        *f += al * y2.length_squared() + be * y3.length_squared();
        // Half the gradient and Hessian in (a, b, c).
        let lg = [
            al * s * r2[0] + be * (t[0] * r3[0] + t[1] * r3[1]),
            al * n2 * r2[1] + be * (u[0] * r3[0] + u[1] * r3[1]),
            be * n3 * r3[2],
        ];
        let ab = al * s * n2 * gm[0][1] + be * (dot12(t, u) + m * (r3[0] + r3[1]));
        let ac = be * n3 * (t[0] * gm[0][2] + t[1] * gm[1][2]);
        let bc = be * n3 * (u[0] * gm[0][2] + u[1] * gm[1][2]);
        let lh = [
            [al * (s * s * gm[0][0] + e * r2[0]) + be * (dot12(t, t) + kaa * r3[0]), ab, ac],
            [ab, al * n2 * n2 * gm[1][1] + be * dot12(u, u), bc],
            [ac, bc, be * n3 * n3 * gm[2][2]],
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
        crate::objective::range_ratio(self.fixed_range, x)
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
