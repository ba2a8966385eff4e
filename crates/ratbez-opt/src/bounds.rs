//! Box bounds lo ≤ ω_j ≤ hi on the free weights of a criterion (`fairing.weight_bounds`).
//!
//! In log-weights y = ln ω the box is ln lo ≤ y_j ≤ ln hi, and the sign of a bound's multiplier is the sign of
//! ∂F/∂y_j = ω_j ∂F/∂ω_j, the same as in weights. The derivation and its checks:
//! [`docs/derivations/bounds.md`](../../../docs/derivations/bounds.md).

/// Bounds lo ≤ ω ≤ hi on every free weight of a criterion, in the criterion's normal form (ends 1 for the
/// stiffness at the ends, corners 1 for the plate criteria and triangles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightBounds {
    /// The lower bound, > 0.
    pub lo: f64,
    /// The upper bound, ≥ lo and finite.
    pub hi: f64,
}

impl WeightBounds {
    /// The bounds, or why they are not bounds (lo must be > 0, hi finite and ≥ lo).
    pub fn try_new(lo: f64, hi: f64) -> Result<Self, String> {
        if !(lo > 0.0 && lo.is_finite()) {
            return Err(format!("the lower bound must be finite and > 0, got {lo}"));
        }
        if !(hi.is_finite() && hi >= lo) {
            return Err(format!("the upper bound must be finite and ≥ the lower bound {lo}, got {hi}"));
        }
        Ok(WeightBounds { lo, hi })
    }

    /// ω moved into [lo, hi].
    pub fn clamp(&self, w: f64) -> f64 {
        w.clamp(self.lo, self.hi)
    }

    /// Where ω stands: at a bound (ω ≤ lo or ω ≥ hi after the iteration's exact clamping) or inside.
    pub(crate) fn side(&self, w: f64) -> Side {
        if w <= self.lo {
            Side::Lower
        } else if w >= self.hi {
            Side::Upper
        } else {
            Side::Inside
        }
    }

    /// The bound holds ω: ω at it and the descent direction −∂F/∂y pointing out of the box.
    pub(crate) fn binding(&self, w: f64, gy: f64) -> bool {
        // Both tests, not `side`: with lo = hi a weight is on both bounds at once.
        (w <= self.lo && gy > 0.0) || (w >= self.hi && gy < 0.0)
    }

    /// The bound a weight at a bound rests on, given its gradient: the upper one where it is there and held
    /// by it (which with lo = hi is where the gradient pushes up), else the one it is at.
    pub(crate) fn resting_side(&self, w: f64, gy: f64) -> Side {
        if w >= self.hi && (gy < 0.0 || w > self.lo) {
            Side::Upper
        } else {
            self.side(w)
        }
    }

    /// The projected gradient's component: ∂F/∂y where −∂F/∂y points into the box, 0 where a bound holds.
    pub(crate) fn projected(&self, w: f64, gy: f64) -> f64 {
        if self.binding(w, gy) {
            0.0
        } else {
            gy
        }
    }
}

/// Where a weight stands against its bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// lo < ω < hi.
    Inside,
    /// ω = lo.
    Lower,
    /// ω = hi.
    Upper,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_checked() {
        assert!(WeightBounds::try_new(0.1, 10.0).is_ok());
        assert!(WeightBounds::try_new(1.0, 1.0).is_ok());
        for (lo, hi) in [(0.0, 1.0), (-1.0, 1.0), (2.0, 1.0), (0.1, f64::INFINITY), (f64::NAN, 1.0), (0.1, f64::NAN)] {
            assert!(WeightBounds::try_new(lo, hi).is_err(), "{lo} {hi}");
        }
    }
}
