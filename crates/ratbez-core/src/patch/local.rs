//! Local differential geometry of a parametric surface (thesis §1.2): fundamental forms,
//! normal, Gaussian and mean curvature, principal curvatures and directions, the strain-energy density.
//!
//! N = Xu×Xv/‖Xu×Xv‖; g11 = Xu·Xu, g12 = Xu·Xv, g22 = Xv·Xv, g = g11 g22 − g12²; h_ij = X_ij·N.
//! K = (h11 h22 − h12²)/g, H = (h11 g22 − 2 h12 g12 + h22 g11)/(2g) (signed against N), κ1,2 = H ± √(H² − K),
//! κ1² + κ2² = 4H² − 2K (1.3), and the strain-energy density of (1.41) is (κ1² + κ2²)√g.
//! Principal directions: (h − κ g)(du, dv)ᵀ = 0, mapped to du Xu + dv Xv.

use glam::DVec3;

/// Geometry at one point of a regular surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceGeometry {
    /// X.
    pub point: DVec3,
    /// The unit normal N = Xu × Xv / ‖Xu × Xv‖.
    pub normal: DVec3,
    /// First fundamental form g11 = Xu·Xu.
    pub g11: f64,
    /// g12 = Xu·Xv.
    pub g12: f64,
    /// g22 = Xv·Xv.
    pub g22: f64,
    /// Second fundamental form h11 = Xuu·N.
    pub h11: f64,
    /// h12 = Xuv·N.
    pub h12: f64,
    /// h22 = Xvv·N.
    pub h22: f64,
    /// Gaussian curvature K = det h / det g.
    pub gaussian: f64,
    /// Mean curvature H = (κ1 + κ2)/2.
    pub mean: f64,
    /// κ1 ≥ κ2.
    pub k1: f64,
    /// The smaller principal curvature.
    pub k2: f64,
    /// Unit principal directions for κ1 and κ2 (tangent vectors).
    pub dir1: DVec3,
    /// The principal direction of κ2.
    pub dir2: DVec3,
    /// √g, the area element.
    pub sqrt_g: f64,
}

impl SurfaceGeometry {
    /// From X, Xu, Xv, Xuu, Xuv, Xvv. A singular point (Xu×Xv = 0) gives NaN curvatures.
    pub fn from_partials(x: DVec3, xu: DVec3, xv: DVec3, xuu: DVec3, xuv: DVec3, xvv: DVec3) -> Self {
        let c = xu.cross(xv);
        let normal = c / c.length();
        let (g11, g12, g22) = (xu.dot(xu), xu.dot(xv), xv.dot(xv));
        let g = g11 * g22 - g12 * g12;
        let (h11, h12, h22) = (xuu.dot(normal), xuv.dot(normal), xvv.dot(normal));
        let gaussian = (h11 * h22 - h12 * h12) / g;
        let mean = (h11 * g22 - 2.0 * h12 * g12 + h22 * g11) / (2.0 * g);
        let disc = (mean * mean - gaussian).max(0.0).sqrt();
        let (k1, k2) = (mean + disc, mean - disc);
        let dir = |k: f64| {
            let (a, b) = (h11 - k * g11, h12 - k * g12);
            let (c2, d) = (h12 - k * g12, h22 - k * g22);
            // Either row of (h − κg) gives the direction; take the better conditioned one.
            let (du, dv) = if a * a + b * b >= c2 * c2 + d * d { (b, -a) } else { (d, -c2) };
            let t = xu * du + xv * dv;
            if t.length() > 1e-300 {
                t.normalize()
            } else {
                DVec3::splat(f64::NAN)
            }
        };
        let (mut dir1, mut dir2) = (dir(k1), dir(k2));
        if disc <= 1e-12 * mean.abs().max(1e-300) || disc.is_nan() || !dir1.is_finite() || !dir2.is_finite() {
            // Umbilic: every direction is principal.
            dir1 = xu.normalize();
            dir2 = normal.cross(dir1);
        }
        SurfaceGeometry {
            point: x,
            normal,
            g11,
            g12,
            g22,
            h11,
            h12,
            h22,
            gaussian,
            mean,
            k1,
            k2,
            dir1,
            dir2,
            sqrt_g: g.sqrt(),
        }
    }

    /// κ1² + κ2² = 4H² − 2K.
    pub fn curvature_sum_sq(&self) -> f64 {
        self.k1 * self.k1 + self.k2 * self.k2
    }

    /// (κ1² + κ2²)√g, the integrand of the strain energy (1.41).
    pub fn strain_density(&self) -> f64 {
        self.curvature_sum_sq() * self.sqrt_g
    }
}
