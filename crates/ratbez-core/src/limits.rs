//! The limits a user can rely on, enforced with a located error before any work starts.
//!
//! Each bound keeps the work of one element small and every printed number finite:
//! - degrees: the criteria solve a dense Newton system over an element's free weights, so cost grows like
//!   (free weights)³ per iteration; the bounds keep one element's solve in milliseconds;
//! - coordinates and parameters: squared second and third derivatives of points of size 10¹⁰⁰ on a unit
//!   interval stay far below f64's 1.8·10³⁰⁸;
//! - the weight ratio within one element: homogeneous points are scaled by a power of two so the largest
//!   weight is about 1; beyond a ratio of 10³⁰⁰ the smallest would then underflow;
//! - the document size: parsing streams the file and keeps memory linear in it.

pub use crate::error::show;
use crate::error::{CoreError, Result};
use crate::path::ElementPath;
use glam::DVec3;

/// Largest degree of a curve segment.
pub const MAX_CURVE_DEGREE: usize = 40;
/// Largest degree of a tensor-product patch in each direction.
pub const MAX_TENSOR_DEGREE: usize = 15;
/// Largest degree of a triangular patch.
pub const MAX_TRIANGLE_DEGREE: usize = 20;
/// Largest absolute value of a control-point coordinate or of an interval end.
pub const MAX_COORDINATE: f64 = 1e100;
/// Smallest length of a parameter interval.
pub const MIN_SPAN: f64 = 1e-100;
/// Largest ratio of the largest to the smallest weight within one segment or patch.
pub const MAX_WEIGHT_RATIO: f64 = 1e300;
/// Largest document read, in bytes (512 MiB).
pub const MAX_DOCUMENT_BYTES: u64 = 512 << 20;

/// Check control points and weights of one element; `at(k)` is the path of the k-th point (`points[2]`,
/// `points[1][0]`, …) and `weight_at(k)` of the k-th weight, so that curves and patches report the same
/// failure the same way.
pub fn check_values(
    points: &[DVec3],
    weights: &[f64],
    at: impl Fn(usize) -> ElementPath,
    weight_at: impl Fn(usize) -> ElementPath,
) -> Result<()> {
    if within_limits(points, weights) {
        return Ok(());
    }
    located_check(points, weights, at, weight_at)
}

/// [`check_values`] element by element, naming the first point or weight out of bounds.
fn located_check(
    points: &[DVec3],
    weights: &[f64],
    at: impl Fn(usize) -> ElementPath,
    weight_at: impl Fn(usize) -> ElementPath,
) -> Result<()> {
    for (k, p) in points.iter().enumerate() {
        if !p.is_finite() {
            return Err(CoreError::NonFinitePoint { what: at(k) });
        }
        if p.abs().max_element() > MAX_COORDINATE {
            return Err(CoreError::CoordinateTooLarge {
                what: at(k),
                value: p.abs().max_element(),
                limit: MAX_COORDINATE,
            });
        }
    }
    for (k, w) in weights.iter().enumerate() {
        if !(w.is_finite() && *w > 0.0) {
            return Err(CoreError::BadWeight {
                what: weight_at(k),
                reason: format!("weight is {}; weights must be finite and > 0", show(*w)),
            });
        }
    }
    let (lo, hi) = weights.iter().fold((f64::INFINITY, 0.0f64), |(l, h), w| (l.min(*w), h.max(*w)));
    if hi / lo > MAX_WEIGHT_RATIO || (hi / lo).is_infinite() {
        let k = weights.iter().position(|w| *w == lo).unwrap_or(0);
        return Err(CoreError::BadWeight {
            what: weight_at(k),
            reason: format!(
                "weight {} is {} times smaller than weight {}; the weights of one element must lie within a ratio of {}",
                show(lo),
                if (hi / lo).is_finite() { show(hi / lo) } else { "more than 1e308".into() },
                show(hi),
                show(MAX_WEIGHT_RATIO)
            ),
        });
    }
    Ok(())
}

/// Every bound of [`check_values`] at once, by plain comparisons (NaN fails each): the common case, checked on
/// every edit and for every element read, in under half the instructions of the located checks.
fn within_limits(points: &[DVec3], weights: &[f64]) -> bool {
    let inside = |v: f64| v.abs() <= MAX_COORDINATE;
    if !points.iter().all(|p| inside(p.x) && inside(p.y) && inside(p.z)) {
        return false;
    }
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for &w in weights {
        if !(w > 0.0 && w <= f64::MAX) {
            return false;
        }
        if w < lo {
            lo = w;
        }
        if w > hi {
            hi = w;
        }
    }
    hi / lo <= MAX_WEIGHT_RATIO
}

/// Check a parameter interval [u0, u1].
pub fn check_interval(interval: [f64; 2], what: &ElementPath) -> Result<()> {
    check_interval_at(interval, || what.clone())
}

/// [`check_interval`] with the path built only for an error (patches are validated on every edit).
pub fn check_interval_at([u0, u1]: [f64; 2], what: impl Fn() -> ElementPath) -> Result<()> {
    let ok = u0.is_finite() && u1.is_finite() && u0 < u1;
    if !ok {
        return Err(CoreError::BadInterval {
            what: what(),
            reason: format!("[{}, {}] must be finite with u0 < u1", show(u0), show(u1)),
        });
    }
    if u0.abs().max(u1.abs()) > MAX_COORDINATE || u1 - u0 < MIN_SPAN {
        return Err(CoreError::BadInterval {
            what: what(),
            reason: format!(
                "[{}, {}]: interval ends must lie within ±{} and the length must be at least {}",
                show(u0),
                show(u1),
                show(MAX_COORDINATE),
                show(MIN_SPAN)
            ),
        });
    }
    Ok(())
}

/// Check a degree against its limit; `kind` is `curve`, `tensor-patch` or `triangle`.
pub fn check_degree(degree: usize, max: usize, kind: &'static str, what: &ElementPath) -> Result<()> {
    check_degree_at(degree, max, kind, || what.clone())
}

/// [`check_degree`] with the path built only for an error.
pub fn check_degree_at(
    degree: usize,
    max: usize,
    kind: &'static str,
    what: impl FnOnce() -> ElementPath,
) -> Result<()> {
    if degree > max {
        return Err(CoreError::DegreeTooHigh { what: what(), kind, max, got: degree });
    }
    Ok(())
}

/// The power of two 2^-e that brings the largest weight into [0.5, 1) when it lies outside [2⁻⁶⁴, 2⁶⁴]
/// (else 1, so ordinary documents see their own weights). Scaling all weights by one factor does not
/// change a rational curve or patch, and a power of two scales exactly.
pub fn weight_scale(weights: &[f64]) -> f64 {
    let hi = weights.iter().fold(0.0f64, |h, w| h.max(*w));
    if (2f64.powi(-64)..=2f64.powi(64)).contains(&hi) {
        return 1.0;
    }
    let e = hi.log2().floor() as i32 + 1;
    2f64.powi(-e)
}

/// The homogeneous points (cω_i b_i, cω_i) of curves, tensor patches and triangles alike, with the exact
/// scale c of [`weight_scale`].
pub fn homogeneous(points: &[DVec3], weights: &[f64]) -> Vec<glam::DVec4> {
    let c = weight_scale(weights);
    points.iter().zip(weights).map(|(p, w)| (*p * (*w * c)).extend(*w * c)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_scale_is_exact_and_brings_the_largest_near_one() {
        for hi in [1e-300, 1e-30, 1e30, 1e300] {
            let s = weight_scale(&[hi, hi * 0.5]);
            let scaled = hi * s;
            assert!((0.5..1.0).contains(&scaled), "{hi}: {scaled}");
            assert_eq!(scaled / s, hi, "a power of two scales exactly");
        }
        assert_eq!(weight_scale(&[1.0, 3.0, 1e-10]), 1.0);
    }

    /// The one-pass test passes exactly what the located checks pass, at and around every bound.
    #[test]
    fn the_fast_test_agrees_with_the_located_checks() {
        let m = MAX_COORDINATE;
        let coords = [0.0, -0.0, 1.0, m, -m, m * (1.0 + f64::EPSILON), -m * 1.1, f64::INFINITY, f64::NAN, 1e-320];
        let weights: [&[f64]; 10] = [
            &[1.0, 2.0, 1.0],
            &[1.0, 1e300, 1.0],
            &[1.0, 1e300 * (1.0 + f64::EPSILON), 1.0],
            &[1e-300, 1.0],
            &[1e-160, 1e150],
            &[1.0, 0.0, 1.0],
            &[1.0, -1.0],
            &[1.0, f64::NAN],
            &[1.0, f64::INFINITY],
            &[f64::MIN_POSITIVE, 5e-324],
        ];
        let mut cases = 0;
        for &c in &coords {
            for w in weights {
                let points = vec![DVec3::new(1.0, c, 0.5); w.len()];
                let located = located_check(&points, w, |_| ElementPath::default(), |_| ElementPath::default());
                assert_eq!(within_limits(&points, w), located.is_ok(), "{c} {w:?}");
                cases += 1;
            }
        }
        assert_eq!(cases, 100);
        assert!(
            within_limits(&[], &[])
                && located_check(&[], &[], |_| ElementPath::default(), |_| ElementPath::default()).is_ok()
        );
    }

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(show(-1e-300), "-1e-300");
        assert_eq!(show(1e163), "1e163");
        assert_eq!(show(0.25), "0.25");
        assert_eq!(show(0.0), "0");
    }
}
