//! The Frenet frame, curvature and torsion of any regular parametrisation (thesis §1.1).
//!
//! With X', X'', X''' the derivatives with respect to any regular parameter u:
//! T = X'/‖X'‖, B = X'×X''/‖X'×X''‖, N = B×T, κ = ‖X'×X''‖/‖X'‖³, τ = det(X',X'',X''')/‖X'×X''‖².
//! These follow from the arclength formulas dT/ds = κN, dB/ds = −τN with ds/du = ‖X'‖; they are independent of
//! the parametrisation, which the law tests check by reparametrising.

use glam::DVec3;

/// Local differential geometry at one parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// X(u).
    pub point: DVec3,
    /// Unit tangent T; NaN where X' = 0.
    pub tangent: DVec3,
    /// Principal normal N (towards the centre of curvature); NaN where κ = 0.
    pub normal: DVec3,
    /// Binormal B = T×N; NaN where κ = 0.
    pub binormal: DVec3,
    /// κ ≥ 0.
    pub curvature: f64,
    /// τ (signed).
    pub torsion: f64,
    /// ‖X'‖, the speed of the parametrisation.
    pub speed: f64,
}

impl Frame {
    /// The frame from [X, X', X'', X'''].
    pub fn from_derivatives(d: &[DVec3; 4]) -> Self {
        let [x, d1, d2, d3] = *d;
        let speed = d1.length();
        let c = d1.cross(d2);
        let cl = c.length();
        let nan = DVec3::splat(f64::NAN);
        let tangent = if speed > 0.0 { d1 / speed } else { nan };
        let (binormal, normal) = if cl > 0.0 {
            let b = c / cl;
            (b, b.cross(tangent))
        } else {
            (nan, nan)
        };
        let curvature = if speed > 0.0 { cl / (speed * speed * speed) } else { f64::NAN };
        let torsion = if cl > 0.0 { c.dot(d3) / (cl * cl) } else { f64::NAN };
        Frame { point: x, tangent, normal, binormal, curvature, torsion, speed }
    }

    /// Signed curvature of a curve lying in the plane with unit normal `plane`: κ_s = (X'×X'')·n / ‖X'‖³.
    /// Positive where the curve turns counter-clockwise seen from +n.
    pub fn signed_curvature(d: &[DVec3; 4], plane: DVec3) -> f64 {
        let s = d[1].length();
        d[1].cross(d[2]).dot(plane) / (s * s * s)
    }

    /// The in-plane unit normal n×T used by curvature combs: with it, X + κ_s·(n×T) points to the centre of
    /// curvature on either side, so a comb drawn as X + f·κ_s·(n×T) flips side at inflections.
    pub fn in_plane_normal(d: &[DVec3; 4], plane: DVec3) -> DVec3 {
        plane.cross(d[1]).normalize()
    }
}

/// Unit normal of the plane that holds all `points` (within `tol` relative to their extent), oriented so
/// that its largest component is positive (so the xy plane gives +z). `None` if the points are collinear
/// or coincident (every plane through them would do) or not coplanar.
pub fn plane_normal(points: &[DVec3], tol: f64) -> Option<DVec3> {
    let p0 = *points.first()?;
    let far = points.iter().copied().max_by(|a, b| a.distance_squared(p0).total_cmp(&b.distance_squared(p0)))?;
    let extent = far.distance(p0);
    if extent == 0.0 {
        return None;
    }
    let axis = (far - p0) / extent;
    let off = points
        .iter()
        .copied()
        .max_by(|a, b| (*a - p0).cross(axis).length_squared().total_cmp(&(*b - p0).cross(axis).length_squared()))?;
    let c = (off - p0).cross(axis);
    if c.length() <= tol * extent {
        return None;
    }
    let mut n = c.normalize();
    let lead = if n.x.abs() >= n.y.abs() && n.x.abs() >= n.z.abs() {
        n.x
    } else if n.y.abs() >= n.z.abs() {
        n.y
    } else {
        n.z
    };
    if lead < 0.0 {
        n = -n;
    }
    if points.iter().all(|p| (*p - p0).dot(n).abs() <= tol * extent) {
        Some(n)
    } else {
        None
    }
}

/// Whether all `points` lie on one line (or coincide), within `tol` relative to their extent.
pub fn collinear(points: &[DVec3], tol: f64) -> bool {
    let Some(&p0) = points.first() else { return true };
    let Some(far) = points.iter().copied().max_by(|a, b| a.distance_squared(p0).total_cmp(&b.distance_squared(p0)))
    else {
        return true;
    };
    let extent = far.distance(p0);
    if extent == 0.0 {
        return true;
    }
    let axis = (far - p0) / extent;
    points.iter().all(|p| (*p - p0).cross(axis).length() <= tol * extent)
}
