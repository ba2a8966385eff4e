//! Curvature-continuous (G2) fairing of a composite curve by its weights alone.
//!
//! The derivation and its checks: [`docs/derivations/g2.md`](../../../../../docs/derivations/g2.md).

mod banded;
mod condition;
mod layout;
mod sqp;
mod window;

use nalgebra::DVector;
use ratbez_core::curve::{CompositeCurve, ParamCurve, RationalBezier};
use ratbez_core::document::{CriterionName, FairingSpec};
use ratbez_core::ElementPath;

use crate::error::{check_finite, OptError, Result};
use crate::objective::Objective;
use crate::report::{FairingReport, Outcome};
use crate::solve::SolveOptions;
use banded::project;
use condition::{constraints, linearise, values, Condition};
use layout::{build_layout, segment_value, segment_weights, start_point, Hold, Layout};
use sqp::newton;
pub use window::{refair_curve_g2, refair_curve_g2_within, refair_segments_g2_within, G2Window, WINDOW_TOLERANCE};

/// The G2 outcome at one joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointReport {
    /// The joint between segment `index` and the next (the first, at the seam of a closed curve).
    pub index: usize,
    /// Whether weights can make this joint G2; otherwise `reason` says why not.
    pub reachable: bool,
    /// Why weights cannot make it G2, when they cannot.
    pub reason: Option<String>,
    /// Curvatures at the end of the left and the start of the right segment, with the document's weights
    /// and after the solve (from the evaluated curve, not from the closed form).
    pub curvature_before: [f64; 2],
    /// The same after the solve.
    pub curvature_after: [f64; 2],
}

/// A G2 fairing: per segment as [`crate::fair_curve_with`] reports it, and per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveReport {
    /// Per segment.
    pub segments: Vec<FairingReport>,
    /// Per joint.
    pub joints: Vec<JointReport>,
}

/// Fair `curve` with `spec` jointly so that every joint where weights can reach G2 is G2.
pub fn fair_curve_g2(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<CurveReport> {
    let n = curve.segments().len();
    let global: Vec<usize> = (0..n).collect();
    Ok(solve(curve, &global, spec, opts, what, vec![Hold::Free; n], Start::Auto)?.report)
}

/// Where the joint solve starts.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Start {
    /// From the document's weights where they are (nearly) G2 already, else from the independent optima.
    Auto,
    /// From the document's weights: the last result, a small move ago (a window re-fair).
    Current,
}

/// A solve's report and the largest change of any log-weight per segment.
struct Solved {
    report: CurveReport,
    moved: Vec<f64>,
}

/// The joint solve of `curve` (a whole curve, or a window with its held neighbours), `global` naming each
/// segment by its index in the whole curve.
fn solve(
    curve: &CompositeCurve,
    global: &[usize],
    spec: &FairingSpec,
    opts: &SolveOptions,
    what: &ElementPath,
    mut held: Vec<Hold>,
    start: Start,
) -> Result<Solved> {
    if spec.criterion == CriterionName::Bending {
        return Err(OptError::BadSettings {
            what: what.clone(),
            reason: "\"bending\" with G2: the chain form ω_{3i±1} = ω_{3i} of Prop. 2.5 fixes every weight from \
                     the points, so the curvatures at the joints are what the points give; use \"stiffness\" or \
                     an integral criterion for G2"
                .into(),
        });
    }
    let segs = curve.segments();
    let mut first = Some(build_layout(segs, global, spec, what, &held)?);
    let (before, start_weights) = {
        let layout = first.as_ref().expect("just built");
        let z_doc = start_point(layout);
        ((0..segs.len()).map(|s| segment_value(layout, s, &z_doc)).collect::<Vec<f64>>(), layout.normal.clone())
    };
    // A segment whose joint solve slides into the degenerate valley of Remark 3.5c (the stiffness at the
    // ends has its infimum 0 at collapsing middle weights) is held at its own verified minimum and the
    // solve is repeated: its joints are then met by its neighbours' weights.
    let mut notes = Vec::new();
    let (layout, mut joints, z, outcome) = loop {
        let layout = match first.take() {
            Some(layout) => layout,
            None => build_layout(segs, global, spec, what, &held)?,
        };
        let z_here = start_point(&layout);
        let (conditions, joints) = constraints(curve, &layout, &z_here);
        // A document already (nearly) G2 — the last result, a small drag later — is its own warm start.
        // Otherwise start from the independent (G1) optima where they are verified minima; the SQP steps
        // reach the constraint surface along the criterion's quadratic model (a Euclidean projection would
        // move every weight alike and can land far up the criterion or in the degenerate valley).
        let warm = start == Start::Current || residual(&conditions, &layout, &z_here) <= WARM_RESIDUAL;
        let mut z = if warm { z_here } else { independent_optima(&layout, &z_here, opts) };
        let outcome = newton(&layout, &conditions, &mut z, opts);
        match outcome.degenerate.filter(|&s| held[s] == Hold::Free) {
            Some(s) => match own_optimum(&layout, s, opts) {
                Some(w) => {
                    notes.push(format!(
                        "segment {} held at its own minimum (the joint solve slid into the degenerate valley of \
                         Remark 3.5c)",
                        global[s]
                    ));
                    held[s] = Hold::At(w);
                }
                None => break (layout, joints, z, outcome),
            },
            None => break (layout, joints, z, outcome),
        }
    };
    let termination = if notes.is_empty() {
        outcome.termination.clone()
    } else {
        format!("{}; {}", outcome.termination, notes.join("; "))
    };
    let weights: Vec<Vec<f64>> = (0..segs.len()).map(|s| segment_weights(&layout, s, &z)).collect();
    let mut reports = Vec::with_capacity(segs.len());
    for (s, w) in weights.iter().enumerate() {
        let at = what.segment(global[s]);
        let after = segment_value(&layout, s, &z);
        check_finite(&[before[s], after], "the criterion", &at)?;
        check_finite(w, "a faired weight", &at)?;
        let own = if layout.criteria[s].is_none() { Outcome::NothingToFair } else { outcome.outcome(opts) };
        reports.push(FairingReport {
            outcome: own,
            active_bounds: Vec::new(),
            before: before[s],
            after,
            iterations: outcome.iterations,
            weights: w.clone(),
            gradient_norm: outcome.gradient_norm,
            hessian_positive_definite: outcome.local_minimum || own == Outcome::NothingToFair,
            termination: termination.clone().into(),
            normalisation: None,
            corners: Vec::new(),
        });
    }
    curvatures_after(segs, &weights, &mut joints);
    // By the weights, not by z: a segment held after the degenerate valley changes the layout's variables.
    let moved = weights
        .iter()
        .zip(&start_weights)
        .map(|(w, w0)| w.iter().zip(w0).map(|(a, b)| (a.ln() - b.ln()).abs()).fold(0.0, f64::max))
        .collect();
    for j in joints.iter_mut() {
        j.index = global[j.index];
    }
    Ok(Solved { report: CurveReport { segments: reports, joints }, moved })
}

/// Each joint's curvatures on both sides with the new weights, from the evaluated segments.
fn curvatures_after(segs: &[RationalBezier], weights: &[Vec<f64>], joints: &mut [JointReport]) {
    let n = segs.len();
    let mut at_joint = vec![false; n];
    for j in joints.iter() {
        at_joint[j.index] = true;
        at_joint[(j.index + 1) % n] = true;
    }
    let faired: Vec<Option<RationalBezier>> = (0..n)
        .map(|s| {
            let seg = &segs[s];
            at_joint[s]
                .then(|| RationalBezier::with_interval(seg.points().to_vec(), weights[s].clone(), seg.interval()).ok())
                .flatten()
        })
        .collect();
    let at = |s: usize, t: f64| faired[s].as_ref().map_or(f64::NAN, |c| c.curvature(t));
    for j in joints.iter_mut() {
        j.curvature_after = [at(j.index, 1.0), at((j.index + 1) % n, 0.0)];
    }
}

/// Largest |ln κ_L − ln κ_R| over the joints (about 0.1 % curvature mismatch) at which the document's own
/// weights are taken as the start.
const WARM_RESIDUAL: f64 = 1e-3;

/// max_j |c_j(z)|: the largest joint mismatch in log-curvature.
fn residual(conditions: &[Condition], layout: &Layout, z: &DVector<f64>) -> f64 {
    values(conditions, layout, z).amax()
}

/// Segment s's own verified minimum, as normal-form weights.
fn own_optimum(layout: &Layout, s: usize, opts: &SolveOptions) -> Option<Vec<f64>> {
    let c = layout.criteria[s].as_ref()?;
    let sol = crate::solve::minimise_with_restart(c, opts).ok()?;
    sol.is_verified_minimum().then(|| c.weights(&sol.weights))
}

/// z with each segment's free weights replaced by its own verified minimum (the segment's solve from its
/// normal-form weights, as `fair_segment_with` does it).
fn independent_optima(layout: &Layout, z_doc: &DVector<f64>, opts: &SolveOptions) -> DVector<f64> {
    let mut z = z_doc.clone();
    // Neighbouring segments of a designed curve are alike, so the last optimum is often a far better start
    // than the segment's own weights: taken where the criterion is lower there (a start, not a result:
    // only verified minima are kept).
    let mut last: Option<Vec<f64>> = None;
    for (s, c) in layout.criteria.iter().enumerate() {
        let Some(c) = c.as_ref().filter(|_| !layout.held[s]) else { continue };
        let own = c.start();
        let start = match last.as_ref().filter(|w| w.len() == own.len()) {
            Some(w) if c.value(w) < c.value(&own) => w.clone(),
            _ => own,
        };
        let Ok(sol) = crate::solve::minimise_from(c, &start, opts) else { continue };
        let sol = if sol.is_verified_minimum() {
            sol
        } else {
            match crate::solve::minimise_with_restart(c, opts) {
                Ok(sol) if sol.is_verified_minimum() => sol,
                _ => continue,
            }
        };
        for (k, x) in sol.weights.iter().enumerate() {
            z[layout.offset[s] + k] = x.ln();
        }
        last = Some(sol.weights);
    }
    z
}

/// Whether weights can make each joint of `curve` G2, from its control points alone: per joint, reachable
/// or the reason why not, with the curvatures on both sides now (what the editor marks and explains).
pub fn g2_reachability(curve: &CompositeCurve) -> Vec<JointReport> {
    let g1: Vec<bool> = curve.joints(&ratbez_core::curve::JointTolerances::default()).iter().map(|j| j.g1).collect();
    (0..g1.len()).map(|j| condition::joint_report(curve, j, g1[j]).0).collect()
}

/// With fairing off: the smallest change of the weights, least squares in log-weights over all weights of
/// all segments, that makes every reachable joint G2. Returns the new weights per segment and the joints.
pub fn make_g2(curve: &CompositeCurve, what: &ElementPath) -> Result<(Vec<Vec<f64>>, Vec<JointReport>)> {
    let segs = curve.segments();
    let mut layout = Layout::default();
    for seg in segs {
        layout.held.push(false);
        layout.offset.push(layout.dim);
        layout.dim += seg.weights().len();
        layout.criteria.push(None);
        layout.normal.push(seg.weights().to_vec());
        layout.free.push((0..seg.weights().len()).collect());
    }
    let z0 = start_point(&layout);
    let (conditions, mut joints) = constraints(curve, &layout, &z0);
    // Every weight is its own variable, so the conditions are linear in z and one projection is exact.
    let z = project(&linearise(&conditions, &layout, &z0).rows, &layout, &z0);
    let mut weights = Vec::with_capacity(segs.len());
    for (s, _) in segs.iter().enumerate() {
        let w: Vec<f64> = (0..layout.free[s].len()).map(|k| z[layout.offset[s] + k].exp()).collect();
        check_finite(&w, "a weight of make_g2", &what.segment(s))?;
        weights.push(w);
    }
    curvatures_after(segs, &weights, &mut joints);
    Ok((weights, joints))
}
