//! The walk along a Newton step that fell short (see [`extrapolate`]).

/// The Newton step s from y fell short: F(y + s) decreased by more than the quadratic model predicted, as
/// it does for criteria that grow faster than quadratically (the stiffness at the ends is a polynomial of
/// degree 6 in the weights, and Newton's step on a p-th power goes 1/(p − 1) of the way). Walk on along s
/// with values only, φ(t) = F(y + ts) at t = 2, 4, … up to `t_max` while it decreases, then try the vertex
/// of the parabola through the last three samples. Returns the best t ≥ 1; φ(0), φ(1) are given.
/// A value costs a fraction of a Newton iteration (no gradient, no Hessian, no factorisation).
pub(super) fn extrapolate(mut phi: impl FnMut(f64) -> f64, (f0, f1): (f64, f64), t_max: f64) -> f64 {
    let (mut ta, mut fa) = (0.0, f0);
    let (mut tb, mut fb) = (1.0, f1);
    while 2.0 * tb <= t_max {
        let (tc, fc) = (2.0 * tb, phi(2.0 * tb));
        // NaN (a weight overflowed) stops the walk like an increase.
        if fc.partial_cmp(&fb) != Some(std::cmp::Ordering::Less) {
            // φ(ta) > φ(tb) ≤ φ(tc): a minimum lies in (ta, tc); the parabola's vertex is its estimate.
            let (p, q) = ((tb - ta) * (fb - fc), (tb - tc) * (fb - fa));
            let den = p - q;
            if den != 0.0 {
                let tv = tb - 0.5 * ((tb - ta) * p - (tb - tc) * q) / den;
                if tv > ta && tv < tc && tv != tb && phi(tv) < fb {
                    return tv;
                }
            }
            return tb;
        }
        (ta, fa, tb, fb) = (tb, fb, tc, fc);
    }
    tb
}
