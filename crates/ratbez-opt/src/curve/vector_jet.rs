//! The fast exact path for point criteria whose weight function is constant at the node (the segment ends
//! after the standard reparametrisation, and the two parameters after the two-point one).
//!
//! There w(t) = w0 is a number, so the recurrence (3.2) reads X_k = (P_k − Σ_{i=1}^{k} C(k,i) w_i X_{k−i}) / w0
//! with P_k and w_i affine in the free weights (constant gradients, zero Hessians). Every step is then
//! "subtract an affine scalar times a vector jet", whose product rule needs no Hessian of the scalar:
//! (wX)_j = w_j X + w X_j, (wX)_jl = w_j X_l + w_l X_j + w X_jl. Only the K free weights that touch the node
//! are carried (3 at a segment end: ω1, ω2, ω3 or their mirrors), which is what makes this path several
//! times cheaper than scalar jets over all free weights. Tests compare it with the generic jet evaluation.

/// A 3-vector with its gradient and the upper triangle of its Hessian in K local variables. `order` says
/// what is known to vanish (0: constant, 1: affine, 2: general), so products skip the zero parts — at a
/// segment end X = b0 is constant and X' is affine, which removes a third of the work.
#[derive(Clone, Copy)]
struct VJet<const K: usize> {
    v: [f64; 3],
    g: [[f64; 3]; K],
    h: [[[f64; 3]; K]; K],
    order: u8,
}

impl<const K: usize> VJet<K> {
    fn affine(v: [f64; 3], g: &[[f64; 3]]) -> Self {
        let mut r = VJet { v, g: [[0.0; 3]; K], h: [[[0.0; 3]; K]; K], order: 1 };
        r.g.copy_from_slice(g);
        if r.g.iter().all(|gj| *gj == [0.0; 3]) {
            r.order = 0;
        }
        r
    }

    /// self −= c · w · x for an affine scalar w = (wv, wg).
    #[inline]
    fn sub_affine_times(&mut self, c: f64, wv: f64, wg: &[f64], x: &VJet<K>) {
        let cw = c * wv;
        for q in 0..3 {
            self.v[q] -= cw * x.v[q];
        }
        for j in 0..K {
            let cwj = c * wg[j];
            for q in 0..3 {
                self.g[j][q] -= cwj * x.v[q] + cw * x.g[j][q];
            }
        }
        // (w x)_jl = w_j x_l + w_l x_j + w x_jl: nothing when x is constant, no x_jl when it is affine.
        if x.order >= 1 {
            for j in 0..K {
                let cwj = c * wg[j];
                for l in j..K {
                    let cwl = c * wg[l];
                    for q in 0..3 {
                        self.h[j][l][q] -= cwj * x.g[l][q] + cwl * x.g[j][q];
                    }
                }
            }
        }
        if x.order == 2 {
            for j in 0..K {
                for l in j..K {
                    for q in 0..3 {
                        self.h[j][l][q] -= cw * x.h[j][l][q];
                    }
                }
            }
        }
        let gained = if x.order >= 1 {
            2
        } else if wg.iter().any(|v| *v != 0.0) {
            1
        } else {
            0
        };
        self.order = self.order.max(gained).max(x.order);
    }

    fn scale(&mut self, s: f64) {
        for q in 0..3 {
            self.v[q] *= s;
        }
        for j in 0..K {
            for q in 0..3 {
                self.g[j][q] *= s;
            }
            for l in j..K {
                for q in 0..3 {
                    self.h[j][l][q] *= s;
                }
            }
        }
    }

    /// Add c‖self‖² (value, gradient, upper Hessian) into (f, g, h).
    fn add_norm2(&self, c: f64, f: &mut f64, g: &mut [f64; K], h: &mut [[f64; K]; K]) {
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        *f += c * dot(&self.v, &self.v);
        for j in 0..K {
            g[j] += 2.0 * c * dot(&self.v, &self.g[j]);
            for l in j..K {
                h[j][l] += 2.0 * c * (dot(&self.g[j], &self.g[l]) + dot(&self.v, &self.h[j][l]));
            }
        }
    }
}

/// Inputs of one node: values of P_k and w_k (k = 0..=3) and their local gradients.
pub(crate) struct NodeData<'a> {
    pub p: [[f64; 3]; 4],
    pub w: [f64; 4],
    pub dp: &'a [Vec<[f64; 3]>; 4],
    pub dw: &'a [Vec<f64>; 4],
}

/// α‖X''‖² + β‖X'''‖² at the node with value, local gradient and local upper Hessian.
pub(crate) fn stiffness_at_node<const K: usize>(d: &NodeData, alpha: f64, beta: f64) -> (f64, [f64; K], [[f64; K]; K]) {
    let inv = 1.0 / d.w[0];
    let mut x0 = VJet::<K>::affine(d.p[0], &d.dp[0]);
    x0.scale(inv);
    let mut x1 = VJet::<K>::affine(d.p[1], &d.dp[1]);
    x1.sub_affine_times(1.0, d.w[1], &d.dw[1], &x0);
    x1.scale(inv);
    let mut x2 = VJet::<K>::affine(d.p[2], &d.dp[2]);
    x2.sub_affine_times(2.0, d.w[1], &d.dw[1], &x1);
    x2.sub_affine_times(1.0, d.w[2], &d.dw[2], &x0);
    x2.scale(inv);
    let (mut f, mut g, mut h) = (0.0, [0.0; K], [[0.0; K]; K]);
    x2.add_norm2(alpha, &mut f, &mut g, &mut h);
    if beta != 0.0 {
        let mut x3 = VJet::<K>::affine(d.p[3], &d.dp[3]);
        x3.sub_affine_times(3.0, d.w[1], &d.dw[1], &x2);
        x3.sub_affine_times(3.0, d.w[2], &d.dw[2], &x1);
        x3.sub_affine_times(1.0, d.w[3], &d.dw[3], &x0);
        x3.scale(inv);
        x3.add_norm2(beta, &mut f, &mut g, &mut h);
    }
    (f, g, h)
}
