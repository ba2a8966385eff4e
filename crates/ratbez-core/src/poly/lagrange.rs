//! Lagrange interpolation (MIT 13.472, lecture 4, §4.5): the polynomial of degree N − 1 through N points. Evaluated by the
//! barycentric formula, which is stable; kept to show its oscillation against the natural spline.

use glam::DVec3;

use crate::error::{CoreError, Result};

/// The interpolating polynomial through (u_i, R_i).
#[derive(Debug, Clone, PartialEq)]
pub struct LagrangeCurve {
    params: Vec<f64>,
    points: Vec<DVec3>,
    bary: Vec<f64>,
}

impl LagrangeCurve {
    /// Through `points` at the parameters `params` (distinct, finite).
    pub fn new(params: Vec<f64>, points: Vec<DVec3>) -> Result<Self> {
        if params.len() != points.len() || points.is_empty() {
            return Err(CoreError::LengthMismatch {
                what: crate::ElementPath::element("Lagrange data"),
                points: points.len(),
                weights: params.len(),
            });
        }
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(CoreError::NonFinitePoint { what: crate::ElementPath::element("Lagrange data").point(index) });
        }
        let mut bary = vec![1.0; params.len()];
        for i in 0..params.len() {
            for j in 0..params.len() {
                if i != j {
                    let d = params[i] - params[j];
                    if d == 0.0 || !d.is_finite() {
                        return Err(CoreError::Degenerate {
                            what: crate::ElementPath::element("Lagrange data").entry("params", j),
                            reason: "parameters must be finite and distinct".into(),
                        });
                    }
                    bary[i] /= d;
                }
            }
        }
        Ok(LagrangeCurve { params, points, bary })
    }

    /// Through `points` at uniform parameters 0, 1, …, N − 1.
    pub fn uniform(points: Vec<DVec3>) -> Result<Self> {
        let params = (0..points.len()).map(|i| i as f64).collect();
        Self::new(params, points)
    }

    /// The polynomial at u (second barycentric form).
    pub fn eval(&self, u: f64) -> DVec3 {
        let mut num = DVec3::ZERO;
        let mut den = 0.0;
        for ((ui, p), b) in self.params.iter().zip(&self.points).zip(&self.bary) {
            let d = u - ui;
            if d == 0.0 {
                return *p;
            }
            let c = b / d;
            num += c * *p;
            den += c;
        }
        num / den
    }
}
