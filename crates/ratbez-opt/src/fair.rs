//! Fairing as the document describes it: a [`FairingSpec`] applied to a segment or a composite curve.

use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::{At, CriterionName, FairingSpec};
use ratbez_core::ElementPath;

use crate::curve::{bending_energy_sum, fair_bending_each, SegmentCriterion};
use crate::error::{check_finite, OptError, Result};
use crate::objective::Objective;
use crate::params::{EndFactors, Stiffness, TwoParameters};
use crate::report::{FairingReport, Outcome};
use crate::solve::{SolveOptions, WeightBounds};

/// Why a segment has no weight to fair under `spec`, if it has none.
fn nothing_to_fair(seg: &RationalBezier, spec: &FairingSpec) -> Option<&'static str> {
    let n = seg.degree();
    if n < 2 {
        return Some("nothing to fair: a line (degree 1) has no weight to move");
    }
    if is_a_point(seg) {
        return Some("nothing to fair: every control point is the same point, which every weight leaves as it is");
    }
    let fixed = spec.fixed();
    let movable = match (spec.criterion, spec.at()) {
        // Two-point form: two of the n + 1 weights are solved from w(a) = w(b) = 1.
        (CriterionName::Stiffness, At::Params(..)) => (0..=n).filter(|i| !fixed.contains(i)).count().saturating_sub(2),
        _ => (1..n).filter(|i| !fixed.contains(i)).count(),
    };
    if movable == 0 {
        return Some("nothing to fair: every weight is fixed");
    }
    if spec.criterion == CriterionName::BendingIntegral && ratbez_core::curve::collinear(seg.points(), 1e-12) {
        return Some("nothing to fair: the control points are collinear, so κ = 0 for every weight");
    }
    None
}

/// Every control point is the first one (a segment collapsed to a point, as CAD files hold for degenerate
/// edges): every criterion is 0 for every weight, and its Hessian too, so no weight has a minimum to find.
fn is_a_point(seg: &RationalBezier) -> bool {
    let p = seg.points();
    p.iter().all(|q| *q == p[0])
}

/// The criterion of `spec` on one segment at its weights (after the criterion's normalisation). It does
/// not depend on which weights are free, so it is evaluated with whichever are cheapest; a line has value 0 under
/// every criterion (its standard form, ω0 = ω1 = 1, is the linear parametrisation: X'' = X''' = 0, κ = 0),
/// and so does `bending-integral` on collinear points.
fn segment_value(seg: &RationalBezier, spec: &FairingSpec, what: &ElementPath) -> Result<f64> {
    if seg.degree() < 2
        || (spec.criterion == CriterionName::BendingIntegral && ratbez_core::curve::collinear(seg.points(), 1e-12))
    {
        return Ok(0.0);
    }
    // The integrals carry scalar jets over every free weight (at most MAX_FREE), so their value is taken with
    // one free weight; the point criteria carry only the weights that touch a node, so none need be fixed.
    let fixed = match spec.criterion {
        CriterionName::StiffnessIntegral | CriterionName::BendingIntegral => Some((2..seg.degree()).collect()),
        _ => None,
    };
    let c = segment_criterion(seg, &FairingSpec { fixed, ..spec.clone() }, what)?;
    let v = c.value(&c.start());
    check_finite(&[v], "the criterion at the document's weights", what)?;
    Ok(v)
}

/// The iterative criterion of `spec` for one segment (everything but `bending`, which is a closed form).
pub fn segment_criterion(seg: &RationalBezier, spec: &FairingSpec, what: &ElementPath) -> Result<SegmentCriterion> {
    let ab = Stiffness { alpha: spec.alpha(), beta: spec.beta() };
    let factors = EndFactors { a0: spec.a0(), a1: spec.a1() };
    match spec.criterion {
        CriterionName::Stiffness => match spec.at() {
            At::Ends => SegmentCriterion::stiffness_at_ends(seg, ab, factors, spec.fixed(), what),
            At::Params(a, b) => {
                SegmentCriterion::stiffness_at_params(seg, ab, factors, TwoParameters::new(a, b), spec.fixed(), what)
            }
        },
        CriterionName::StiffnessIntegral => SegmentCriterion::stiffness_integral(seg, ab, spec.fixed(), what),
        CriterionName::BendingIntegral => SegmentCriterion::bending_integral(seg, spec.fixed(), what),
        CriterionName::Bending => Err(OptError::BadSettings {
            what: what.clone(),
            reason: "\"bending\" is the closed form of Prop. 2.5 over a whole curve, not a per-segment criterion"
                .into(),
        }),
    }
}

/// Fair one segment from its current weights (a warm start when they are the previous result).
pub fn fair_segment_with(
    seg: &RationalBezier,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<FairingReport> {
    fair_segment_at(seg, spec, opts, what).map_err(|e| e.located(what))
}

fn fair_segment_at(
    seg: &RationalBezier,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<FairingReport> {
    if spec.criterion == CriterionName::Bending {
        let c = CompositeCurve::named(vec![seg.clone()], false, what)?;
        return Ok(fair_curve_with(&c, spec, opts, what)?.remove(0));
    }
    if let Some(why) = nothing_to_fair(seg, spec) {
        let value = segment_value(seg, spec, what)?;
        let weights = match spec.at() {
            At::Params(a, b) if spec.criterion == CriterionName::Stiffness && seg.degree() >= 2 => {
                seg.two_point_form(a, b)?.0.weights().to_vec()
            }
            _ => seg.standard_weights()?.0,
        };
        return Ok(FairingReport::exact(Outcome::NothingToFair, value, value, weights, why));
    }
    let mut c = match segment_criterion(seg, spec, what) {
        Err(e) if e.not_applicable().is_some() => return Ok(left_alone(seg.weights().to_vec(), f64::NAN, &e)),
        c => c?,
    };
    let opts = &with_bounds(opts, spec.weight_bounds(), what)?;
    let mut s = crate::solve::minimise_with_restart(&c, opts).or_else(|e| {
        // The solver refuses a start where the criterion is not finite; say so in the document's terms (only
        // here, so that a solve that starts well takes no extra value).
        check_finite(&[c.value(&c.start())], "the criterion at the document's weights", what)?;
        Err(e)
    })?;
    let before = s.before;
    let mut iterations = s.iterations;
    // Integral criteria: the quadrature was sized at the start; re-check it at the result.
    for _ in 0..3 {
        if c.quadrature_error(&s.weights) <= 1e-11 {
            break;
        }
        c.refine_quadrature(&s.weights);
        s = crate::solve::minimise_from(&c, &s.weights, opts)?;
        iterations += s.iterations;
    }
    let weights = c.weights(&s.weights);
    check_finite(&[before, s.after], "the criterion", what)?;
    check_finite(&weights, "a faired weight", what)?;
    Ok(FairingReport { before, iterations, weights, ..s }.written_or_kept(seg.weights()))
}

/// `opts` with the spec's weight bounds (lo, hi), or without bounds for `None`.
pub(crate) fn with_bounds(opts: &SolveOptions, bounds: Option<(f64, f64)>, what: &ElementPath) -> Result<SolveOptions> {
    let bounds = match bounds {
        None => None,
        Some((lo, hi)) => Some(
            WeightBounds::try_new(lo, hi)
                .map_err(|reason| OptError::BadSettings { what: what.field("weight_bounds"), reason })?,
        ),
    };
    Ok(SolveOptions { bounds, ..*opts })
}

/// The report of an element the criterion does not apply to (`why`, an error whose
/// [`OptError::not_applicable`] says so): left exactly as it is, with its value where it has one (NaN, and
/// no value printed, where it has none).
pub(crate) fn left_alone(weights: Vec<f64>, value: f64, why: &OptError) -> FairingReport {
    let reason = why.not_applicable().unwrap_or("the criterion does not apply");
    FairingReport::exact(Outcome::NothingToFair, value, value, weights, &format!("nothing to fair: {reason}"))
}

/// Re-fair a segment whose control points moved, warm-started from `previous_weights` (the last result,
/// in normal form), within `budget` Newton iterations (the editor's per-frame use).
pub fn refair_segment(
    points: Vec<ratbez_core::DVec3>,
    previous_weights: Vec<f64>,
    interval: [f64; 2],
    spec: &FairingSpec,
    budget: u64,
    what: &ElementPath,
) -> Result<FairingReport> {
    let seg = RationalBezier::named(points, previous_weights, interval, what)?;
    fair_segment_with(&seg, spec, &SolveOptions { max_iters: budget, ..Default::default() }, what)
}

/// Fair every segment of a curve: independently, `bending` by its closed form with chain weights, and
/// jointly with `continuity: "G2"` ([`crate::curve::fair_curve_g2`], whose joint report this drops).
pub fn fair_curve_with(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<Vec<FairingReport>> {
    fair_curve_observed(curve, spec, opts, what, &|_| {})
}

/// [`fair_curve_with`], calling `done(k)` as each k more segments are faired (from the pool's threads: a
/// progress count, in no particular order).
pub fn fair_curve_observed(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
    done: &(dyn Fn(usize) + Sync),
) -> Result<Vec<FairingReport>> {
    let whole = |r: Result<Vec<FairingReport>>| {
        done(curve.segments().len());
        r
    };
    if spec.criterion == CriterionName::Bending {
        return whole(bending_reports(curve, what));
    }
    if spec.continuity() == ratbez_core::document::Continuity::G2 {
        return whole(Ok(crate::curve::fair_curve_g2(curve, spec, opts, what)?.segments));
    }
    let segs = curve.segments();
    let one = |i: usize| {
        let r = fair_segment_with(&segs[i], spec, opts, &what.segment(i));
        done(1);
        r
    };
    // Long curves on rayon's pool (the caller's, e.g. `ratbez fair --jobs N`); short ones stay on this
    // thread, where a hand-off to the pool costs more than it saves.
    in_order(segs.len(), one)
}

/// `bending`'s closed form per segment as reports; a segment it does not apply to is left as it is.
fn bending_reports(curve: &CompositeCurve, what: &ElementPath) -> Result<Vec<FairingReport>> {
    fair_bending_each(curve, what)
        .into_iter()
        .enumerate()
        .map(|(i, b)| {
            let at = what.segment(i);
            let seg = &curve.segments()[i];
            let b = match b {
                Err(e) if e.not_applicable().is_some() => {
                    let value = bending_energy_sum(seg, &at).unwrap_or(f64::NAN);
                    return Ok(left_alone(seg.weights().to_vec(), value, &e));
                }
                b => b?,
            };
            check_finite(&[b.before], "the bending energy at the document's weights", &at)?;
            check_finite(&[b.after], "the faired bending energy", &at)?;
            check_finite(&b.weights, "a chain weight", &at)?;
            // D⁺α + D⁻/α is strictly convex in α > 0: the closed form is the (global) minimum.
            Ok(FairingReport::exact(
                Outcome::ClosedForm,
                b.before,
                b.after,
                b.weights.to_vec(),
                "closed form (Prop. 2.5)",
            ))
        })
        .collect()
}

/// The criterion of `spec` on one segment with its weights; `bending` as its end energies (2.3) (0 for a
/// line and at a collinear end). An error where the criterion does not apply ([`OptError::not_applicable`]).
pub fn energy_segment_with(seg: &RationalBezier, spec: &FairingSpec, what: &ElementPath) -> Result<f64> {
    if spec.criterion == CriterionName::Bending {
        let e = bending_energy_sum(seg, what)?;
        check_finite(&[e], "the bending energy", what)?;
        Ok(e)
    } else {
        segment_value(seg, spec, what).map_err(|e| e.located(what))
    }
}

/// The criterion of `spec` on each segment with its current weights (after the criterion's normalisation).
/// Long curves on rayon's pool, as [`fair_curve_with`] does it. The first segment the criterion does not apply
/// to is the error; [`energy_curve_each`] gives the others' values.
pub fn energy_curve_with(curve: &CompositeCurve, spec: &FairingSpec, what: &ElementPath) -> Result<Vec<f64>> {
    energy_curve_each(curve, spec, what)?
        .into_iter()
        .enumerate()
        .map(|(i, v)| v.map_err(|reason| OptError::BadSettings { what: what.segment(i), reason }))
        .collect()
}

/// The criterion of `spec` on each segment: its value, or why the criterion does not apply to it (as
/// [`fair_curve_with`] leaves it alone); other errors (values that are not finite) are the error.
pub fn energy_curve_each(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    what: &ElementPath,
) -> Result<Vec<std::result::Result<f64, String>>> {
    let segs = curve.segments();
    let one = |i: usize| match energy_segment_with(&segs[i], spec, &what.segment(i)) {
        Err(e) if e.not_applicable().is_some() => Ok(Err(e.not_applicable().unwrap_or_default().to_string())),
        v => v.map(Ok),
    };
    in_order(segs.len(), one)
}

/// Per-element work in parallel, in document order (it lives in the core, which builds documents with it).
pub(crate) use ratbez_core::parallel::in_order;
