//! The curve laws (`common::laws`) on every curve-like type, over random points and positive weights
//! (proptest): segments, composite curves, iso-curves of tensor-product patches, edge curves of
//! triangular patches — the last two also against the patch they come from.

mod common;

use common::laws::{derivatives_match_central_differences, same_points, segment_laws, CurveLike};
use common::strategies;
use proptest::prelude::*;
use ratbez_core::assert_near;
use ratbez_core::curve::ParamCurve;
use ratbez_core::DVec3;

/// A patch's restriction to a line of its domain, as a curve-like thing (the reference the iso and edge
/// curves are checked against).
struct Restriction<F: Fn(f64) -> [DVec3; 4]>(F);

impl<F: Fn(f64) -> [DVec3; 4]> CurveLike for Restriction<F> {
    fn domain(&self) -> [f64; 2] {
        [0.0, 1.0]
    }
    fn jet(&self, t: f64) -> [DVec3; 4] {
        (self.0)(t)
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn segments(c in strategies::segment(9), t in 0.1..0.9f64) {
        segment_laws(&c, t, &format!("degree {}", c.degree()));
    }

    #[test]
    fn composite_curves(c in strategies::composite(6)) {
        derivatives_match_central_differences(&c, "composite");
        // Each segment is the curve on its interval.
        for s in c.segments() {
            let [a, b] = s.interval();
            same_points(s, &c, |t| a + t * (b - a), 1e-12, "composite segment");
        }
    }

    #[test]
    fn iso_curves_of_tensor_patches(p in strategies::tensor(5), s in 0.0..1.0f64, t in 0.1..0.9f64) {
        let (iu, iv) = (p.iso_u(s), p.iso_v(s));
        segment_laws(&iu, t, "iso-u curve");
        segment_laws(&iv, t, "iso-v curve");
        // They are the patch along its lines, with its partials as their derivatives.
        for x in [0.0, 0.3, 1.0] {
            assert_near!(iu.eval(x), p.eval(s, x), 1e-11);
            assert_near!(iv.eval(x), p.eval(x, s), 1e-11);
            let d = p.partials(x, s);
            assert_near!(iv.eval_d3(x)[1], d.du(), 1e-8 * (1.0 + d.du().length()));
            assert_near!(iv.eval_d3(x)[2], d.duu(), 1e-7 * (1.0 + d.duu().length()));
        }
    }

    #[test]
    fn edge_curves_of_triangles(p in strategies::triangle(6), t in 0.1..0.9f64) {
        let line = |c: usize, s: f64| match c {
            0 => [0.0, 1.0 - s, s],
            1 => [s, 0.0, 1.0 - s],
            _ => [1.0 - s, s, 0.0],
        };
        let direction = [[0.0, -1.0, 1.0], [1.0, 0.0, -1.0], [-1.0, 1.0, 0.0]];
        for (c, dir) in direction.into_iter().enumerate() {
            let e = p.edge(c).unwrap();
            segment_laws(&e, t, &format!("edge {c}"));
            // The edge is the patch along it, derivatives included (D_d along the edge's direction).
            let on_patch = Restriction(|s: f64| {
                let d = p.derivatives_along(line(c, s), dir, 3);
                [d[0], d[1], d[2], d[3]]
            });
            same_points(&e, &on_patch, |s| s, 1e-11, &format!("edge {c} on the patch"));
            for s in [0.2, 0.6] {
                let (a, b) = (e.eval_d3(s), on_patch.jet(s));
                for k in 1..4 {
                    assert_near!(a[k], b[k], 1e-8 * (1.0 + b[k].length()), "edge {c}, derivative {k} at {s}");
                }
            }
        }
        assert!(p.edge(3).is_err());
    }
}
