//! Uniform cubic B-splines (MIT 13.472, lecture 5) and their Bézier segments.
//!
//! Span i uses V_i … V_{i+3} with R_i(u) = (1/6)[1 u u² u³] M [V_i … V_{i+3}]^T,
//! M = [[1,4,1,0],[−3,0,3,0],[3,−6,3,0],[−1,3,−3,1]]. Converting that cubic to Bézier form gives
//! b_0 = (V_i + 4V_{i+1} + V_{i+2})/6, b_1 = (2V_{i+1} + V_{i+2})/3, b_2 = (V_{i+1} + 2V_{i+2})/3,
//! b_3 = (V_{i+1} + 4V_{i+2} + V_{i+3})/6. Conversely V_{i+1} = 2b_1 − b_2 and V_{i+2} = 2b_2 − b_1.

use glam::DVec3;

use crate::curve::{CompositeCurve, RationalBezier};
use crate::error::{CoreError, Result};

/// A uniform cubic B-spline with control vertices V_0 … V_m (m ≥ 3): m − 2 spans.
#[derive(Debug, Clone, PartialEq)]
pub struct UniformCubicBSpline {
    /// The control vertices (at least four).
    pub vertices: Vec<DVec3>,
}

impl UniformCubicBSpline {
    /// Validates that there are ≥ 4 finite vertices.
    pub fn new(vertices: Vec<DVec3>) -> Result<Self> {
        if vertices.len() < 4 {
            return Err(CoreError::DegreeTooLow {
                what: crate::ElementPath::element("B-spline"),
                min: 4,
                got: vertices.len(),
            });
        }
        if let Some(index) = vertices.iter().position(|p| !p.is_finite()) {
            return Err(CoreError::NonFinitePoint { what: crate::ElementPath::element("B-spline").point(index) });
        }
        Ok(UniformCubicBSpline { vertices })
    }

    /// The spline through the end vertices, with the imaginary vertices V_{−1} = 2V_0 − V_1 and
    /// V_{m+1} = 2V_m − V_{m−1} added (MIT 13.472, lecture 5: R_{−1}(0) = V_0, R'_{−1}(0) = V_1 − V_0). Needs ≥ 2 vertices.
    pub fn with_imaginary_end_vertices(vertices: &[DVec3]) -> Result<Self> {
        if vertices.len() < 2 {
            return Err(CoreError::DegreeTooLow {
                what: crate::ElementPath::element("B-spline"),
                min: 2,
                got: vertices.len(),
            });
        }
        let m = vertices.len() - 1;
        let mut v = Vec::with_capacity(m + 3);
        v.push(2.0 * vertices[0] - vertices[1]);
        v.extend_from_slice(vertices);
        v.push(2.0 * vertices[m] - vertices[m - 1]);
        Self::new(v)
    }

    /// Number of spans.
    pub fn spans(&self) -> usize {
        self.vertices.len() - 3
    }

    /// Span i as Bézier control points.
    pub fn bezier_span(&self, i: usize) -> [DVec3; 4] {
        let v = &self.vertices[i..i + 4];
        [
            (v[0] + 4.0 * v[1] + v[2]) / 6.0,
            (2.0 * v[1] + v[2]) / 3.0,
            (v[1] + 2.0 * v[2]) / 3.0,
            (v[1] + 4.0 * v[2] + v[3]) / 6.0,
        ]
    }

    /// The spline as a composite curve of polynomial cubic segments on [i, i+1].
    pub fn to_composite(&self) -> Result<CompositeCurve> {
        let segs = (0..self.spans())
            .map(|i| {
                RationalBezier::with_interval(self.bezier_span(i).to_vec(), vec![1.0; 4], [i as f64, i as f64 + 1.0])
            })
            .collect::<Result<Vec<_>>>()?;
        CompositeCurve::new(segs, false)
    }

    /// The B-spline vertices of a C2 chain of cubic Bézier spans on unit intervals (the inverse of
    /// [`UniformCubicBSpline::bezier_span`]): V_{i+1} = 2b_1 − b_2, V_{i+2} = 2b_2 − b_1 from each span, and the
    /// outer vertices from b_0 = (V_0 + 4V_1 + V_2)/6 and b_3 of the last span.
    pub fn from_bezier_spans(spans: &[[DVec3; 4]]) -> Result<Self> {
        if spans.is_empty() {
            return Err(CoreError::DegreeTooLow { what: crate::ElementPath::element("Bézier spans"), min: 1, got: 0 });
        }
        let mut v = Vec::with_capacity(spans.len() + 3);
        let first = &spans[0];
        let (v1, v2) = (2.0 * first[1] - first[2], 2.0 * first[2] - first[1]);
        v.push(6.0 * first[0] - 4.0 * v1 - v2);
        v.push(v1);
        v.push(v2);
        for s in &spans[1..] {
            v.push(2.0 * s[2] - s[1]);
        }
        let last = spans.last().expect("non-empty");
        let n = v.len();
        let vm = 6.0 * last[3] - 4.0 * v[n - 1] - v[n - 2];
        v.push(vm);
        Self::new(v)
    }
}
