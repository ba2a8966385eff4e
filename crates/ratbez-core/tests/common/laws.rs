//! The laws every curve-like type obeys, as helpers the tests run on segments, composite curves,
//! iso-curves of tensor patches and edge curves of triangles: derivatives agree with central differences
//! of the lower ones; subdivision, degree elevation, reparametrisation and reversal keep the point set.

use ratbez_core::assert_near;
use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::DVec3;

/// Something with a point and three derivatives along its own parameter on a domain.
pub trait CurveLike {
    /// The parameter domain.
    fn domain(&self) -> [f64; 2];
    /// X, X', X'', X''' at `u`.
    fn jet(&self, u: f64) -> [DVec3; 4];
    /// Parameters where the derivatives are smooth (inside segments, not at knots).
    fn smooth_parameters(&self) -> Vec<f64> {
        let [a, b] = self.domain();
        [0.13, 0.5, 0.87].iter().map(|t| a + t * (b - a)).collect()
    }
}

impl CurveLike for RationalBezier {
    fn domain(&self) -> [f64; 2] {
        [0.0, 1.0]
    }
    fn jet(&self, t: f64) -> [DVec3; 4] {
        self.eval_d3(t)
    }
}

impl CurveLike for CompositeCurve {
    fn domain(&self) -> [f64; 2] {
        CompositeCurve::domain(self)
    }
    fn jet(&self, u: f64) -> [DVec3; 4] {
        self.d3(u).expect("inside the domain")
    }
    fn smooth_parameters(&self) -> Vec<f64> {
        self.segments()
            .iter()
            .flat_map(|s| {
                let [a, b] = s.interval();
                [0.2, 0.7].map(|t| a + t * (b - a))
            })
            .collect()
    }
}

/// Derivative k = 1, 2, 3 against the central difference of derivative k − 1 (step `h` relative to the
/// domain, error O(h²)), at the curve's smooth parameters.
pub fn derivatives_match_central_differences(c: &dyn CurveLike, what: &str) {
    let [a, b] = c.domain();
    let h = 1e-5 * (b - a);
    for u in c.smooth_parameters() {
        let d = c.jet(u);
        let (lo, hi) = (c.jet(u - h), c.jet(u + h));
        for k in 1..=3 {
            let fd = (hi[k - 1] - lo[k - 1]) / (2.0 * h);
            let scale = 1.0 + d[k].length() + d[k - 1].length() / (b - a);
            assert_near!(fd, d[k], 1e-4 * scale, "{what}: derivative {k} at u = {u}");
        }
    }
}

/// `a` and `b` trace the same points: a(u) = b(map(u)) at a few parameters.
pub fn same_points(a: &dyn CurveLike, b: &dyn CurveLike, map: impl Fn(f64) -> f64, tol: f64, what: &str) {
    let [lo, hi] = a.domain();
    for t in [0.0, 0.17, 0.5, 0.83, 1.0] {
        let u = lo + t * (hi - lo);
        let (p, q) = (a.jet(u)[0], b.jet(map(u))[0]);
        assert_near!(p, q, tol * (1.0 + p.length()), "{what}: at u = {u}");
    }
}

/// The segment laws: subdivision at `t`, elevation, the standard and two-point forms and reversal keep the
/// point set (elevation keeps the derivatives too), and its derivatives match central differences.
pub fn segment_laws(c: &RationalBezier, t: f64, what: &str) {
    derivatives_match_central_differences(c, what);
    let (l, r) = c.subdivide(t).unwrap();
    same_points(&l, c, |s| s * t, 1e-11, &format!("{what}: left of {t}"));
    same_points(&r, c, |s| t + s * (1.0 - t), 1e-11, &format!("{what}: right of {t}"));
    let e = c.elevate().unwrap();
    for s in [0.0, 0.3, 0.71, 1.0] {
        let (x, y) = (c.eval_d3(s), e.eval_d3(s));
        for k in 0..4 {
            assert_near!(x[k], y[k], 1e-9 * (1.0 + x[k].length()), "{what}: elevation, derivative {k} at {s}");
        }
    }
    let (st, rep) = c.standard_form().unwrap();
    assert_eq!((st.weights()[0], st.weights()[c.degree()]), (1.0, 1.0), "{what}: standard form");
    same_points(&st, c, |s| rep.old_of_new(s), 1e-10, &format!("{what}: standard form"));
    if c.degree() >= 1 {
        let (tp, rep) = c.two_point_form(0.25, 0.75).unwrap();
        assert_near!(tp.weight_at(0.25), 1.0, 1e-10, "{what}: two-point form at a");
        assert_near!(tp.weight_at(0.75), 1.0, 1e-10, "{what}: two-point form at b");
        same_points(&tp, c, |s| rep.old_of_new(s), 1e-10, &format!("{what}: two-point form"));
    }
    same_points(&c.reversed(), c, |s| 1.0 - s, 1e-12, &format!("{what}: reversal"));
}
