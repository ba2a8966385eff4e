//! Test helpers: random curves, central differences and a derivative-free minimiser, all independent of
//! the code under test.
#![allow(dead_code)]

use ratbez_core::curve::RationalBezier;
use ratbez_core::DVec3;

#[path = "../../../ratbez-core/tests/common/mod.rs"]
mod rng;
pub use rng::Rng;

/// Polygons for the fairing tests, on top of the core tests' generator.
pub trait Polygons {
    fn arch(&mut self, n: usize) -> RationalBezier;
    fn wiggly(&mut self, n: usize) -> RationalBezier;
}

impl Polygons for Rng {
    /// A designer-like polygon: an arch with noise, unit weights.
    fn arch(&mut self, n: usize) -> RationalBezier {
        let pts = (0..=n)
            .map(|i| {
                let s = (std::f64::consts::PI * i as f64 / n as f64).sin();
                DVec3::new(i as f64 + self.range(-0.2, 0.2), 2.0 * s + self.range(-0.3, 0.3), self.range(-0.3, 0.3))
            })
            .collect();
        RationalBezier::polynomial(pts).unwrap()
    }

    /// A wiggly polygon (x increasing) in 3-D with random positive weights.
    fn wiggly(&mut self, n: usize) -> RationalBezier {
        let pts = (0..=n)
            .map(|i| DVec3::new(i as f64 + self.range(-0.2, 0.2), self.range(-1.5, 1.5), self.range(-1.0, 1.0)))
            .collect();
        let w = (0..=n).map(|_| self.range(0.5, 2.0)).collect();
        RationalBezier::new(pts, w).unwrap()
    }
}

/// Nets for the surface tests.
pub trait Nets {
    fn bumpy(&mut self, m: usize, n: usize) -> ratbez_core::patch::TensorPatch;
}

impl Nets for Rng {
    /// A bump over the unit grid with noise in z, unit weights.
    fn bumpy(&mut self, m: usize, n: usize) -> ratbez_core::patch::TensorPatch {
        let pts = (0..=m)
            .map(|i| {
                (0..=n)
                    .map(|j| {
                        let z = 1.5
                            * ((i as f64 / m as f64) * std::f64::consts::PI).sin()
                            * ((j as f64 / n as f64) * std::f64::consts::PI).sin();
                        DVec3::new(i as f64, j as f64, z + self.range(-0.3, 0.3))
                    })
                    .collect()
            })
            .collect();
        ratbez_core::patch::TensorPatch::new(pts, vec![vec![1.0; n + 1]; m + 1]).unwrap()
    }
}

/// Nelder–Mead on f, from x0 with initial simplex size `step`; returns (x, f(x)).
pub fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: f64, iters: usize) -> (Vec<f64>, f64) {
    let n = x0.len();
    let mut s: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        s.push(x);
    }
    let mut v: Vec<f64> = s.iter().map(|x| f(x)).collect();
    for _ in 0..iters {
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|a, b| v[*a].total_cmp(&v[*b]));
        s = idx.iter().map(|&i| s[i].clone()).collect();
        v = idx.iter().map(|&i| v[i]).collect();
        let c: Vec<f64> = (0..n).map(|j| s[..n].iter().map(|x| x[j]).sum::<f64>() / n as f64).collect();
        let at = |t: f64| -> Vec<f64> { (0..n).map(|j| c[j] + t * (s[n][j] - c[j])).collect() };
        let xr = at(-1.0);
        let fr = f(&xr);
        if fr < v[0] {
            let xe = at(-2.0);
            let fe = f(&xe);
            if fe < fr {
                s[n] = xe;
                v[n] = fe;
            } else {
                s[n] = xr;
                v[n] = fr;
            }
        } else if fr < v[n - 1] {
            s[n] = xr;
            v[n] = fr;
        } else {
            let xc = at(0.5);
            let fc = f(&xc);
            if fc < v[n] {
                s[n] = xc;
                v[n] = fc;
            } else {
                for i in 1..=n {
                    s[i] = (0..n).map(|j| s[0][j] + 0.5 * (s[i][j] - s[0][j])).collect();
                    v[i] = f(&s[i]);
                }
            }
        }
    }
    let best = (0..=n).min_by(|a, b| v[*a].total_cmp(&v[*b])).unwrap();
    (s[best].clone(), v[best])
}
