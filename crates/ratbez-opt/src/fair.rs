//! Fairing as the document describes it: a [`FairingSpec`] applied to a segment or a composite curve.

use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::{At, CriterionName, FairingSpec};

use crate::criterion::Criterion;
use crate::curve::{bending_energy_at_ends, fair_bending, SegmentCriterion};
use crate::error::{OptError, Result};
use crate::solve::SolveOptions;

/// The outcome for one segment. Weights are in the criterion's normal form: end weights 1 for `"ends"`
/// and the integrals, w(a) = w(b) = 1 for two parameters, chain form for `"bending"`.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentReport {
    pub before: f64,
    pub after: f64,
    pub iterations: u64,
    pub converged: bool,
    pub local_minimum: bool,
    pub weights: Vec<f64>,
    /// max_i |ω_i ∂F/∂ω_i| at the result (0 for closed forms).
    pub gradient_norm: f64,
    /// Why the solver stopped ("closed form" for `bending`).
    pub termination: String,
}

/// The iterative criterion of `spec` for one segment (everything but `bending`, which is a closed form).
pub fn segment_criterion(seg: &RationalBezier, spec: &FairingSpec, what: &str) -> Result<SegmentCriterion> {
    let ab = [spec.alpha(), spec.beta()];
    match spec.criterion {
        CriterionName::Stiffness => match spec.at() {
            At::Ends => SegmentCriterion::stiffness_at_ends(seg, ab, [spec.a0(), spec.a1()], spec.fixed(), what),
            At::Params(a, b) => {
                SegmentCriterion::stiffness_at_params(seg, ab, [spec.a0(), spec.a1()], [a, b], spec.fixed(), None, what)
            }
        },
        CriterionName::StiffnessIntegral => SegmentCriterion::stiffness_integral(seg, ab, spec.fixed(), what),
        CriterionName::BendingIntegral => SegmentCriterion::bending_integral(seg, spec.fixed(), what),
        CriterionName::Bending => Err(OptError::BadSettings {
            what: what.into(),
            reason: "\"bending\" is the closed form of Prop. 2.5 over a whole curve, not a per-segment criterion"
                .into(),
        }),
    }
}

/// Fair one segment from its current weights (a warm start when they are the previous result).
pub fn fair_segment(
    seg: &RationalBezier,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &str,
) -> Result<SegmentReport> {
    if spec.criterion == CriterionName::Bending {
        let c = CompositeCurve::named(vec![seg.clone()], false, what)?;
        return Ok(fair_curve(&c, spec, opts, what)?.remove(0));
    }
    let mut c = segment_criterion(seg, spec, what)?;
    let mut s = crate::solve::minimise_with_restart(&c, opts)?;
    let before = s.before;
    let mut iterations = s.iterations;
    // Integral criteria: the quadrature was sized at the start; re-check it at the result.
    for _ in 0..3 {
        if c.quadrature_error(&s.x) <= 1e-11 {
            break;
        }
        c.refine_quadrature(&s.x);
        s = crate::solve::minimise_from(&c, &s.x, opts)?;
        iterations += s.iterations;
    }
    Ok(SegmentReport {
        before,
        after: s.after,
        iterations,
        converged: s.converged,
        local_minimum: s.local_minimum,
        weights: c.weights(&s.x),
        gradient_norm: s.gradient_norm,
        termination: s.termination,
    })
}

/// Re-fair a segment whose control points moved, warm-started from `previous_weights` (the last result,
/// in normal form), within `budget` Newton iterations (the editor's per-frame use).
pub fn refair_segment(
    points: Vec<ratbez_core::DVec3>,
    previous_weights: Vec<f64>,
    interval: [f64; 2],
    spec: &FairingSpec,
    budget: u64,
    what: &str,
) -> Result<SegmentReport> {
    let seg = RationalBezier::named(points, previous_weights, interval, what)?;
    fair_segment(&seg, spec, &SolveOptions { max_iters: budget, ..Default::default() }, what)
}

/// Fair every segment of a curve (independently; `bending` by its closed form with chain weights).
pub fn fair_curve(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &str,
) -> Result<Vec<SegmentReport>> {
    if spec.criterion == CriterionName::Bending {
        return Ok(fair_bending(curve, what)?
            .into_iter()
            .map(|b| SegmentReport {
                before: b.before,
                after: b.after,
                iterations: 0,
                converged: true,
                // D⁺α + D⁻/α is strictly convex in α > 0: the closed form is the (global) minimum.
                local_minimum: true,
                weights: b.weights.to_vec(),
                gradient_norm: 0.0,
                termination: "closed form (Prop. 2.5)".into(),
            })
            .collect());
    }
    curve
        .segments()
        .iter()
        .enumerate()
        .map(|(i, s)| fair_segment(s, spec, opts, &format!("{what}.segments[{i}]")))
        .collect()
}

/// The criterion of `spec` on each segment with its current weights (after the criterion's normalisation).
pub fn energy_curve(curve: &CompositeCurve, spec: &FairingSpec, what: &str) -> Result<Vec<f64>> {
    curve
        .segments()
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let what = format!("{what}.segments[{i}]");
            if spec.criterion == CriterionName::Bending {
                Ok(bending_energy_at_ends(s, &what)?.iter().sum())
            } else {
                let c = segment_criterion(s, spec, &what)?;
                Ok(c.value(&c.start()))
            }
        })
        .collect()
}
