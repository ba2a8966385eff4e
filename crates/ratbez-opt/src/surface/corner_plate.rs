//! The plate density at a patch corner with corner weight 1 in closed form: the solver's innermost kernel
//! for criterion (5.2) on one patch (every corner weight is 1 after Prop. 5.1, or imposed).
//!
//! At the corner (u, v) = (0, 0) of a degree (m, n) patch with ω_00 = 1, write a = ω_10, b = ω_01,
//! c = ω_20, d = ω_11, e = ω_02 (the only weights the second derivatives there see; one the degree lacks
//! counts 0) and d_ij = b_ij − b_00. Then Y = X − b_00 = Q/w with Q = Σ ω_ij d_ij B_i(u) B_j(v), and at the
//! corner (w = 1, Y = 0), from Q = wY differentiated (Q_uv = w_uv Y + w_u Y_v + w_v Y_u + w Y_uv):
//!
//! - Y_u = Q_u = m a d_10, Y_v = n b d_01, with w_u = m(a − 1), w_v = n(b − 1);
//! - Y_uu = m(m − 1)(c d_20 − 2a d_10) − 2 w_u Y_u, and Y_vv the same in v (b, e, d_01, d_02);
//! - Y_uv = mn(d d_11 − a d_10 − b d_01) − w_u Y_v − w_v Y_u (∂_u∂_v B_iB_j(0, 0) = mn(δ_i1 − δ_i0)(δ_j1 − δ_j0)).
//!
//! The density is ‖Y_uu‖²/h_u⁴ + 2‖Y_uv‖²/(h_u²h_v²) + ‖Y_vv‖²/h_v⁴ (derivatives with respect to the
//! patch's parameters on intervals of lengths h_u, h_v). The first derivatives of Y_uu, Y_uv, Y_vv in
//! (a, b, c, d, e) follow by the product rule, and their only second derivatives are
//! ∂_aa Y_uu = −4m² d_10, ∂_bb Y_vv = −4n² d_01 and ∂_ab Y_uv = −mn(d_01 + d_10). The other corners are the
//! same with the indices mirrored (i → m − i at u = 1, j → n − j at v = 1): mirroring changes the sign of
//! odd derivatives, not the squared norms.
//!
//! Tests: the criterion's derivatives against the generic jet evaluation and central differences
//! (`tests/surfaces.rs`).

use glam::DVec3;

/// Where a weight of a corner comes from: a free variable, or a constant (a fixed or never-free weight,
/// or 0 for one the degree lacks).
#[derive(Debug, Clone, Copy)]
enum Source {
    Free(usize),
    Constant(f64),
}

/// One corner: d_10, d_01, d_20, d_11, d_02, the sources of a … e and the density's scales.
#[derive(Debug, Clone)]
struct CornerPlate {
    d: [DVec3; 5],
    sources: [Source; 5],
    m: f64,
    n: f64,
    /// coef/h_u⁴, 2·coef/(h_u²h_v²), coef/h_v⁴.
    scale: [f64; 3],
}

/// Y_uu, Y_uv, Y_vv with their gradients in (a, b, c, d, e).
struct CornerJets {
    y: [DVec3; 3],
    g: [[DVec3; 5]; 3],
}

impl CornerPlate {
    #[inline]
    fn local(&self, x: &[f64]) -> [f64; 5] {
        self.sources.map(|s| match s {
            Source::Free(k) => x[k],
            Source::Constant(v) => v,
        })
    }

    /// Y_u, Y_v, w_u, w_v and Y_uu, Y_uv, Y_vv.
    #[inline]
    fn second(&self, [a, b, c, d, e]: [f64; 5]) -> ([DVec3; 2], [f64; 2], [DVec3; 3]) {
        let (m, n) = (self.m, self.n);
        let [d10, d01, d20, d11, d02] = self.d;
        let (wu, wv) = (m * (a - 1.0), n * (b - 1.0));
        let (yu, yv) = (m * a * d10, n * b * d01);
        let yuu = m * (m - 1.0) * (c * d20 - 2.0 * a * d10) - 2.0 * wu * yu;
        let yvv = n * (n - 1.0) * (e * d02 - 2.0 * b * d01) - 2.0 * wv * yv;
        let yuv = m * n * (d * d11 - a * d10 - b * d01) - wu * yv - wv * yu;
        ([yu, yv], [wu, wv], [yuu, yuv, yvv])
    }

    #[inline]
    fn jets(&self, local: [f64; 5]) -> CornerJets {
        let (m, n) = (self.m, self.n);
        let [d10, d01, d20, d11, d02] = self.d;
        let ([yu, yv], [wu, wv], [yuu, yuv, yvv]) = self.second(local);
        let z = DVec3::ZERO;
        let guu = [-2.0 * m * (m - 1.0) * d10 - 2.0 * m * (yu + wu * d10), z, m * (m - 1.0) * d20, z, z];
        let gvv = [z, -2.0 * n * (n - 1.0) * d01 - 2.0 * n * (yv + wv * d01), z, z, n * (n - 1.0) * d02];
        let guv = [-m * (n * d10 + yv + wv * d10), -n * (m * d01 + yu + wu * d01), z, m * n * d11, z];
        CornerJets { y: [yuu, yuv, yvv], g: [guu, guv, gvv] }
    }

    fn value(&self, x: &[f64]) -> f64 {
        let (_, _, y) = self.second(self.local(x));
        (0..3).map(|k| self.scale[k] * y[k].length_squared()).sum()
    }

    fn add_derivatives(&self, x: &[f64], f: &mut f64, g: &mut [f64], h: &mut [f64]) {
        let e = self.jets(self.local(x));
        let (m, n) = (self.m, self.n);
        let [d10, d01, ..] = self.d;
        // Which of (a, b, c, d, e) each of Y_uu, Y_uv, Y_vv depends on (the other gradients are zero).
        const DEPENDS: [&[usize]; 3] = [&[0, 2], &[0, 1, 3], &[1, 4]];
        let mut lg = [0.0; 5];
        let mut lh = [[0.0; 5]; 5];
        for (k, vars) in DEPENDS.iter().enumerate() {
            let (sk, yk, gk) = (self.scale[k], e.y[k], &e.g[k]);
            *f += sk * yk.length_squared();
            for (p, &j) in vars.iter().enumerate() {
                lg[j] += sk * yk.dot(gk[j]);
                for &l in &vars[p..] {
                    lh[j][l] += sk * gk[j].dot(gk[l]);
                }
            }
        }
        // The non-zero second derivatives: ∂_aa Y_uu, ∂_ab Y_uv, ∂_bb Y_vv.
        lh[0][0] += self.scale[0] * e.y[0].dot(-4.0 * m * m * d10);
        lh[0][1] += self.scale[1] * e.y[1].dot(-m * n * (d01 + d10));
        lh[1][1] += self.scale[2] * e.y[2].dot(-4.0 * n * n * d01);
        let dim = g.len();
        for j in 0..5 {
            let Source::Free(sj) = self.sources[j] else { continue };
            g[sj] += 2.0 * lg[j];
            for l in j..5 {
                let Source::Free(sl) = self.sources[l] else { continue };
                h[sj * dim + sl] += 2.0 * lh[j][l];
                if sl != sj {
                    h[sl * dim + sj] += 2.0 * lh[j][l];
                }
            }
        }
    }
}

/// The four corners of one patch in closed form.
#[derive(Debug, Clone)]
pub(super) struct CornerForms {
    corners: Vec<CornerPlate>,
}

impl CornerForms {
    /// The corners of a degree (m, n) patch with `points` (row-major, (m + 1)(n + 1)), weights `base` whose
    /// corner weights are 1, parameter interval lengths `h`, and the free variable of each weight (`free`,
    /// row-major indices). `None` when a corner weight is not 1.
    pub(super) fn new(
        m: usize,
        n: usize,
        points: &[[f64; 3]],
        base: &[f64],
        h: [f64; 2],
        free: &[usize],
    ) -> Option<Self> {
        let at = |i: usize, j: usize| i * (n + 1) + j;
        let [hu, hv] = h;
        let mut corners = Vec::with_capacity(4);
        for (flip_u, flip_v) in [(false, false), (true, false), (false, true), (true, true)] {
            // The corner's own frame: local (i, j) is the patch's (m − i, …) where mirrored.
            let index = |i: usize, j: usize| {
                (i <= m && j <= n).then(|| at(if flip_u { m - i } else { i }, if flip_v { n - j } else { j }))
            };
            let corner = index(0, 0)?;
            if (base[corner] - 1.0).abs() > 1e-12 {
                return None;
            }
            let origin = DVec3::from(points[corner]);
            let local = [(1, 0), (0, 1), (2, 0), (1, 1), (0, 2)].map(|(i, j)| index(i, j));
            let d = local.map(|k| k.map_or(DVec3::ZERO, |k| DVec3::from(points[k]) - origin));
            let sources = local.map(|k| match k {
                None => Source::Constant(0.0),
                Some(k) => free.iter().position(|&f| f == k).map_or(Source::Constant(base[k]), Source::Free),
            });
            let scale = [1.0 / hu.powi(4), 2.0 / (hu * hu * hv * hv), 1.0 / hv.powi(4)];
            corners.push(CornerPlate { d, sources, m: m as f64, n: n as f64, scale });
        }
        Some(CornerForms { corners })
    }

    /// (5.2) at the free weights x (+∞ unless they are positive and finite).
    pub(super) fn value(&self, x: &[f64]) -> f64 {
        if x.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
            return f64::INFINITY;
        }
        self.corners.iter().map(|c| c.value(x)).sum()
    }

    /// (5.2) with its gradient and Hessian (row-major, zeroed by the caller) at the free weights x.
    pub(super) fn derivatives_into(&self, x: &[f64], g: &mut [f64], h: &mut [f64]) -> f64 {
        let mut f = 0.0;
        for c in &self.corners {
            c.add_derivatives(x, &mut f, g, h);
        }
        f
    }
}
