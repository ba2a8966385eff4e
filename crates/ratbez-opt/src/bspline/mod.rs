//! Fairing a rational B-spline's own weights: the knots and the control points stay, so the continuity
//! C^(p−k) at every knot of multiplicity k holds by construction (positive weights), and the criteria are
//! those of the segments summed over the spans ([derivation](../../../../docs/derivations/bspline.md)).
//!
//! ```
//! use ratbez_core::{bspline::BSplineCurve, DVec3};
//! use ratbez_opt::bspline::fair_bspline;
//! use ratbez_core::document::{CriterionName, FairingSpec};
//!
//! let points: Vec<DVec3> = (0..8).map(|i| DVec3::new(i as f64, (i as f64 * 1.3).sin(), 0.0)).collect();
//! let curve = BSplineCurve::clamped_uniform(3, points, vec![1.0; 8])?;
//! let spec = FairingSpec::new(CriterionName::StiffnessIntegral);
//! let (faired, report) = fair_bspline(&curve, &spec, &Default::default(), &ratbez_core::ElementPath::element("B-spline"))?;
//! assert!(report.is_verified_minimum() && report.after < report.before);
//! assert_eq!(faired.knots(), curve.knots());
//! # Ok::<(), ratbez_opt::OptError>(())
//! ```

pub mod band;
mod criterion;
mod layout;
mod newton;
mod stiffness_kernel;
mod surface;

pub use criterion::{BSplineCriterion, Integrand, Nodes};
use layout::{Laid, Layout};
pub use surface::{bspline_surface_criterion, energy_bspline_surface, fair_bspline_surface, BSplineSurfaceCriterion};

/// A criterion of many weights whose Hessian is banded, as the Newton solve of this module needs it.
pub trait Banded {
    /// F at the weights (all of them).
    fn value(&self, w: &[f64]) -> f64;
    /// F, ∇F and the banded ∇²F at the weights, exact.
    fn derivatives(&self, w: &[f64]) -> (f64, Vec<f64>, band::BandMatrix);
    /// An estimate of the rounding error in F at the weights (0: at the level of F's last digits).
    fn rounding(&self, _w: &[f64]) -> f64 {
        0.0
    }
}

impl Banded for BSplineCriterion {
    fn value(&self, w: &[f64]) -> f64 {
        BSplineCriterion::value(self, w)
    }
    fn rounding(&self, w: &[f64]) -> f64 {
        let f = self.value(w);
        translations(&self.points).iter().map(|&by| (self.translated(by).value(w) - f).abs()).fold(0.0, f64::max)
    }
    fn derivatives(&self, w: &[f64]) -> (f64, Vec<f64>, band::BandMatrix) {
        BSplineCriterion::derivatives(self, w)
    }
}

use ratbez_core::bspline::BSplineCurve;
use ratbez_core::curve::collinear;
use ratbez_core::document::{At, CriterionName, FairingSpec};
use ratbez_core::{DVec3, ElementPath};

use crate::error::{check_finite, OptError, Result};
use crate::fair::{energy_segment_with, fair_segment_with, with_bounds};
use crate::report::{FairingReport, Outcome};
use crate::solve::SolveOptions;

/// Largest degree faired by `bending-integral` (its exact derivatives run on jets over the p + 1 weights of
/// a span; the stiffness criteria take any degree).
pub const MAX_FAIRED_DEGREE: usize = crate::objective::MAX_FREE - 1;

/// The weights of `curve` in the criterion's normal form: scaled so ω_0 = 1 (the only change of weights
/// that leaves a B-spline on fixed knots, and its parametrisation, as they are), and which of them are
/// free: all but ω_0 and, for a clamped curve, ω_{n−1} (its end weights, as the segments' standard form
/// fixes them), and the spec's `fixed` indices.
pub fn normal_form(curve: &BSplineCurve, fixed: &[usize]) -> (Vec<f64>, Vec<usize>) {
    let w0 = curve.weights()[0];
    let weights: Vec<f64> = curve.weights().iter().map(|w| w / w0).collect();
    let n = weights.len();
    let last_fixed = curve.is_clamped();
    let end = |i: usize| last_fixed && i == n - 1;
    let free = (1..n).filter(|&i| !(end(i) || fixed.contains(&i))).collect();
    (weights, free)
}

/// The criterion of `spec` on `curve`, sized at its weights (integral criteria: the Gauss–Legendre rule of
/// every span grown until it agrees with the next larger one to 1e-11 relative; [`fair_bspline`] checks
/// the rule again at the result, where it matters, and re-solves on a finer one if it has to).
pub fn bspline_criterion(curve: &BSplineCurve, spec: &FairingSpec, what: &ElementPath) -> Result<BSplineCriterion> {
    let bending = matches!(spec.criterion, CriterionName::Bending | CriterionName::BendingIntegral);
    if curve.degree() > MAX_FAIRED_DEGREE && bending {
        // Not applicable rather than wrong: the element is left alone and the rest of the document faired.
        return Err(OptError::TooManyFreeWeights {
            what: what.clone(),
            count: curve.degree() + 1,
            max: crate::objective::MAX_FREE,
        });
    }
    let stiffness = Integrand::Stiffness { alpha: spec.alpha(), beta: spec.beta() };
    let (integrand, nodes) = match spec.criterion {
        CriterionName::StiffnessIntegral => (stiffness, Nodes::Integral { points: RULES[0] }),
        CriterionName::BendingIntegral => (Integrand::Bending, Nodes::Integral { points: RULES[0] }),
        CriterionName::Stiffness => {
            let at = match spec.at() {
                At::Ends => [0.0, 1.0],
                At::Params(a, b) => [a, b],
            };
            (stiffness, Nodes::Points { at, coef: [spec.a0(), spec.a1()] })
        }
        // The segments' `bending` (Bonneau 1993, ch. 2): κ²‖X'‖ at both ends of every span, each side of a
        // knot from its own span; solved numerically (the chain closed form of Prop. 2.5 is the cubic
        // segments').
        CriterionName::Bending => (Integrand::Bending, Nodes::Points { at: [0.0, 1.0], coef: [1.0, 1.0] }),
    };
    let mut c = BSplineCriterion::new(curve, integrand, nodes);
    refine(&mut c, curve, &normal_form(curve, spec.fixed()).0);
    Ok(c)
}

/// The Gauss–Legendre rules tried on every span, in order: a span's integrand is analytic (ω > 0), so the
/// error of a rule falls geometrically with its points and the next rule's value measures it.
const RULES: [usize; 7] = [8, 12, 16, 24, 32, 48, 64];

/// The rule grown until it agrees with the next one to 1e-11 relative at `w` (64 points at most): returns
/// whether it grew.
fn refine(c: &mut BSplineCriterion, curve: &BSplineCurve, w: &[f64]) -> bool {
    let mut grew = false;
    while let Nodes::Integral { points } = c.nodes {
        let Some(&next) = RULES.iter().find(|&&m| m > points) else { break };
        let finer = c.with_points(curve, next);
        let (v, vf) = (c.value(w), finer.value(w));
        if (vf - v).abs() <= 1e-11 * vf.abs().max(1e-300) {
            break;
        }
        *c = finer;
        grew = true;
    }
    grew
}

/// Fair the weights of `curve` by `spec`: the faired curve (the input where no verified minimum was
/// reached) and the report, whose weights are every weight in normal form. A clamped single span is a
/// Bézier segment and is faired exactly as one.
pub fn fair_bspline(
    curve: &BSplineCurve,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<(BSplineCurve, FairingReport)> {
    if let Some(seg) = single_segment(curve)? {
        let r = fair_segment_with(&seg, spec, opts, what)?;
        let faired = if r.is_verified_minimum() { curve.with_weights(r.weights.clone())? } else { curve.clone() };
        return Ok((faired, r));
    }
    let opts = with_bounds(opts, spec.weight_bounds(), what)?;
    let (weights, free) = normal_form(curve, spec.fixed());
    let layout = Layout::of(curve);
    let free = free_variables(&layout, free, spec.fixed());
    if let Some(why) = nothing_to_fair(curve, spec, &free) {
        let value = match bspline_criterion(curve, spec, what) {
            _ if why.contains("collinear") => 0.0,
            Err(e) if e.not_applicable().is_some() => f64::NAN,
            c => c?.value(&weights),
        };
        return Ok((curve.clone(), FairingReport::exact(Outcome::NothingToFair, value, value, weights, why)));
    }
    let mut c = match bspline_criterion(curve, spec, what) {
        Err(e) if e.not_applicable().is_some() => {
            let r = crate::fair::left_alone(weights, f64::NAN, &e);
            return Ok((curve.clone(), r));
        }
        c => c?,
    };
    check_finite(&[c.value(&weights)], "the criterion at the document's weights", what)?;
    let solve = |c: &BSplineCriterion, x: Vec<f64>| {
        let laid = Laid { criterion: c, layout: &layout };
        newton::Problem { criterion: &laid, weights: x, free: free.clone(), bounds: opts.bounds }.solve(&opts)
    };
    let mut r = solve(&c, layout.variables(&weights));
    let before = r.before;
    // The quadrature was sized at the start; re-check it at the result and re-solve on a finer rule.
    for _ in 0..3 {
        if !refine(&mut c, curve, &layout.weights(&r.weights)) {
            break;
        }
        let iterations = r.iterations;
        r = solve(&c, r.weights);
        r.iterations += iterations;
    }
    r.before = before;
    r.weights = layout.weights(&r.weights);
    r.active_bounds.iter_mut().for_each(|b| b.index = layout.weight_of(b.index));
    r.normalisation = Some(normalisation(curve, &layout));
    check_finite(&[r.before, r.after], "the criterion", what)?;
    check_finite(&r.weights, "a faired weight", what)?;
    // Kept weights are the curve's own, as the document keeps them (not their normal form).
    let r = r.written_or_kept(curve.weights());
    let faired = if r.is_verified_minimum() { curve.with_weights(r.weights.clone())? } else { curve.clone() };
    Ok((faired, r))
}

/// The free variables of `layout` given the free weights: the same for one variable a weight; for a
/// periodic curve every distinct pole's but the first's (the scale) and the fixed ones'.
fn free_variables(layout: &Layout, free: Vec<usize>, fixed: &[usize]) -> Vec<usize> {
    match layout {
        Layout::Plain => free,
        Layout::Periodic { m, .. } => {
            let held: Vec<usize> = fixed.iter().map(|&i| layout.variable(i)).collect();
            let mut x: Vec<usize> = (1..*m).map(|j| layout.variable(j)).filter(|k| !held.contains(k)).collect();
            x.sort_unstable();
            x
        }
    }
}

/// The criterion of `spec` on `curve` with its current weights (in normal form).
pub fn energy_bspline(curve: &BSplineCurve, spec: &FairingSpec, what: &ElementPath) -> Result<f64> {
    if let Some(seg) = single_segment(curve)? {
        return energy_segment_with(&seg, spec, what);
    }
    let (weights, _) = normal_form(curve, spec.fixed());
    if is_bending(spec) && collinear(curve.points(), 1e-12) {
        return Ok(0.0);
    }
    let v = bspline_criterion(curve, spec, what)?.value(&weights);
    check_finite(&[v], "the criterion", what)?;
    Ok(v)
}

/// A clamped B-spline of one span is its Bézier segment (same points and weights).
fn single_segment(curve: &BSplineCurve) -> Result<Option<ratbez_core::curve::RationalBezier>> {
    if curve.is_clamped() && curve.spans().count() == 1 {
        return Ok(Some(curve.to_segments()?.remove(0)));
    }
    Ok(None)
}

/// `bending` or `bending-integral`: κ-based criteria, 0 on collinear points.
fn is_bending(spec: &FairingSpec) -> bool {
    matches!(spec.criterion, CriterionName::Bending | CriterionName::BendingIntegral)
}

/// Why no weight can move, if none can.
fn nothing_to_fair(curve: &BSplineCurve, spec: &FairingSpec, free: &[usize]) -> Option<&'static str> {
    if curve.degree() < 2 {
        return Some("nothing to fair: a B-spline of degree 1 is a polyline whatever its weights");
    }
    if free.is_empty() {
        return Some("nothing to fair: every weight is fixed");
    }
    if is_bending(spec) && collinear(curve.points(), 1e-12) {
        return Some("nothing to fair: the control points are collinear (κ = 0 for every choice of weights)");
    }
    None
}

fn normalisation(curve: &BSplineCurve, layout: &Layout) -> String {
    if let Layout::Periodic { m, .. } = layout {
        return format!(
            "weights scaled so the first is 1 (fixed); periodic: the {m} distinct poles' weights, the wrapped poles' tied to theirs"
        );
    }
    if curve.is_clamped() {
        "weights scaled so the first is 1; the end weights are fixed".into()
    } else {
        "weights scaled so the first is 1 (fixed)".into()
    }
}

/// `points` relative to the centre of their bounding box. Every criterion here depends on differences of
/// points only (X^(d) for d ≥ 1; the plate's second partials), so it is the same function of the weights;
/// but X^(d) is computed from the points themselves, and with coordinates far from the curve's own size
/// (a part placed 20 m from its model's origin, its curves 0.5 m long) the cancellation put rounding noise
/// of 1e-11 F into F and ∇F, above what the Newton iteration's tests tolerate: it crept on noise until its
/// budget ran out instead of stopping at the minimum it had reached.
pub(crate) fn centred(points: &[DVec3]) -> Vec<DVec3> {
    let (lo, hi) = points.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| (l.min(*p), h.max(*p)));
    let centre = if lo.is_finite() && hi.is_finite() { (lo + hi) / 2.0 } else { DVec3::ZERO };
    points.iter().map(|p| *p - centre).collect()
}

/// Two translations of the size of `points` (centred), in general directions. F does not depend on a
/// translation, but its rounding does: F at translated points differs from F by about its rounding error
/// (measured rather than bounded: a bound from the magnitudes would be many times too large). It matters
/// where F is the small residue of large terms — a straight line stored as a B-spline with micrometre
/// deviations, F ~ 1e-3 with noise 1e-9 F — and the Newton iteration would chase that noise.
pub(crate) fn translations(points: &[DVec3]) -> [DVec3; 2] {
    let size = points.iter().fold(0.0f64, |m, p| m.max(p.abs().max_element()));
    [DVec3::new(0.37, 0.23, 0.11) * size, DVec3::new(-0.19, 0.41, -0.29) * size]
}
