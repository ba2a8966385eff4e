//! The warm G2 re-fair after an edit: only a window of segments around the edited ones is solved again,
//! the segments beyond it held at their weights.
//!
//! Why a window is enough: the joint conditions couple each segment to its two neighbours only, so a change
//! at one segment reaches the k-th segment away through k joint multipliers, each passing on a fraction
//! of it (a factor of about 0.1–0.3 per joint on the test curves). The window is therefore widened until
//! its outermost re-solved segments moved by at most [`WINDOW_TOLERANCE`] in every log-weight (a relative
//! weight change of 1e-7, below what the full solve's own gradient test resolves): the held segments
//! beyond would have moved by less still, so the result is the full re-solve's to about that (tested
//! against it). G2 holds exactly at every joint either way: a joint at
//! the window's edge is one more condition on the window's weights, the held side a constant.

use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::FairingSpec;
use ratbez_core::ElementPath;

use super::layout::Hold;
use super::{solve, CurveReport, Start};
use crate::error::{OptError, Result};
use crate::solve::SolveOptions;

/// Largest change of a log-weight of the window's outermost re-solved segments at which the window is
/// taken as wide enough.
pub const WINDOW_TOLERANCE: f64 = 1e-7;

/// The first window's half width for `tolerance`: where a typical edit's change (≈ 0.05 in log-weight at
/// the edit) has fallen below it at ≈ 0.1 per joint (6 for [`WINDOW_TOLERANCE`]); a wider one is then
/// predicted from how fast the change fell along this one.
fn first_half_width(tolerance: f64) -> usize {
    ((tolerance / 0.05).log10() / -1.0).ceil().clamp(2.0, 12.0) as usize
}

/// A G2 re-fair of part of a curve: `report.segments[i]` is segment `(first + i) mod n`; the joints are
/// those inside the window and at its two edges, by their index in the whole curve.
#[derive(Debug, Clone, PartialEq)]
pub struct G2Window {
    /// The first re-solved segment.
    pub first: usize,
    /// Per re-solved segment and joint, as [`super::fair_curve_g2`] reports them.
    pub report: CurveReport,
    /// Segments re-solved on each side of the edited ones (the whole curve when it reached its size).
    pub half_width: usize,
}

/// After the points of segments `edited` moved: re-fair `curve` (whose weights are the last G2 result)
/// with G2 in a window around them, widened until it is wide enough (see the module documentation).
pub fn refair_curve_g2(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    edited: &[usize],
    opts: &SolveOptions,
    what: &ElementPath,
) -> Result<G2Window> {
    refair_curve_g2_within(curve, spec, edited, opts, what, WINDOW_TOLERANCE)
}

/// [`refair_curve_g2`] with the window accepted once its edges moved by at most `tolerance` in log-weight
/// (an editor's drag may take a looser one per event and [`WINDOW_TOLERANCE`] at the release; G2 holds
/// exactly either way).
pub fn refair_curve_g2_within(
    curve: &CompositeCurve,
    spec: &FairingSpec,
    edited: &[usize],
    opts: &SolveOptions,
    what: &ElementPath,
    tolerance: f64,
) -> Result<G2Window> {
    let segs: Vec<&RationalBezier> = curve.segments().iter().collect();
    refair_segments_g2_within(&segs, curve.is_closed(), spec, edited, opts, what, tolerance)
}

/// The window's settings are usable: a finite tolerance > 0 and the last edited segment `hi` one of the
/// curve's `n`.
fn check_window(tolerance: f64, hi: usize, n: usize, what: &ElementPath) -> Result<()> {
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(OptError::BadSettings {
            what: what.clone(),
            reason: format!("the window tolerance must be finite and > 0, got {tolerance}"),
        });
    }
    if hi >= n {
        return Err(OptError::BadSettings {
            what: what.segment(hi),
            reason: format!("edited segment {hi} does not exist (the curve has {n})"),
        });
    }
    Ok(())
}

/// The segments `global` of the curve as one open curve, each with its `seed` weights where it has them:
/// the intervals laid end to end from the first one (a window over a closed curve's seam wraps), each of
/// its own length (the criteria depend on the length, not on where the interval starts).
fn window_curve(segs: &[&RationalBezier], global: &[usize], seed: &[Option<Vec<f64>>]) -> Result<CompositeCurve> {
    let mut t = segs[global[0]].interval()[0];
    let mut parts = Vec::with_capacity(global.len());
    for &s in global {
        let [u0, u1] = segs[s].interval();
        parts.push(match (&seed[s], u0 == t) {
            (None, true) => segs[s].clone(),
            (weights, _) => RationalBezier::with_interval(
                segs[s].points().to_vec(),
                weights.clone().unwrap_or_else(|| segs[s].weights().to_vec()),
                [t, t + u1 - u0],
            )
            .map_err(OptError::from)?,
        });
        t += u1 - u0;
    }
    CompositeCurve::new(parts, false).map_err(OptError::from)
}

/// [`refair_curve_g2_within`] on the segments of a curve given by reference (consecutive, as a
/// [`CompositeCurve`] holds them; the window's own junctions are checked): an editor that keeps its
/// validated segments need not copy the whole curve for a window of a few.
pub fn refair_segments_g2_within(
    segs: &[&RationalBezier],
    closed: bool,
    spec: &FairingSpec,
    edited: &[usize],
    opts: &SolveOptions,
    what: &ElementPath,
    tolerance: f64,
) -> Result<G2Window> {
    let n = segs.len();
    let (Some(&lo), Some(&hi)) = (edited.iter().min(), edited.iter().max()) else {
        return Ok(G2Window {
            first: 0,
            report: CurveReport { segments: Vec::new(), joints: Vec::new() },
            half_width: 0,
        });
    };
    check_window(tolerance, hi, n, what)?;
    let mut w = first_half_width(tolerance);
    // A wider window starts from the narrower one's solution where it has one (those segments are
    // nearly where they end up: the re-solve then takes a step or two, not the whole path again).
    let mut seed: Vec<Option<Vec<f64>>> = vec![None; n];
    // The change at the edit relative to the document's weights, from the first solve (the decay-rate
    // prediction needs it; a seeded solve measures changes from its seed).
    let mut at_edit_first: Option<f64> = None;
    loop {
        // The window [first, last] (unwrapped indices) and its held neighbours, if any.
        let (first, last) = if closed {
            (lo as isize - w as isize, (hi + w) as isize)
        } else {
            (lo.saturating_sub(w) as isize, (hi + w).min(n - 1) as isize)
        };
        let span = (last - first + 1) as usize;
        let whole = if closed { span + 2 >= n } else { first == 0 && last as usize == n - 1 };
        if whole {
            let global: Vec<usize> = (0..n).collect();
            let curve =
                CompositeCurve::new(segs.iter().map(|s| (*s).clone()).collect(), closed).map_err(OptError::from)?;
            let solved = solve(&curve, &global, spec, opts, what, vec![Hold::Free; n], Start::Current)?;
            return Ok(G2Window { first: 0, report: solved.report, half_width: n });
        }
        let left = closed || first > 0;
        let right = closed || (last as usize) < n - 1;
        let from = first - left as isize;
        let to = last + right as isize;
        let global: Vec<usize> = (from..=to).map(|i| i.rem_euclid(n as isize) as usize).collect();
        let sub = window_curve(segs, &global, &seed)?;
        let mut held = vec![Hold::Free; global.len()];
        if left {
            held[0] = Hold::Current;
        }
        if right {
            held[global.len() - 1] = Hold::Current;
        }
        let solved = solve(&sub, &global, spec, opts, what, held, Start::Current)?;
        // The outermost re-solved segments, where they are not the curve's own ends.
        let edges = [left.then_some(1), right.then(|| global.len() - 2)];
        let edge_move = edges.iter().flatten().map(|&s| solved.moved[s]).fold(0.0, f64::max);
        // A solve that ran out of its iteration budget (an editor's frame) is reported as it is: a wider
        // window would only spend the next budget on the same unfinished step.
        let finished = solved.report.segments.iter().all(|r| r.converged());
        if edge_move <= tolerance || !finished {
            let mut report = solved.report;
            if right {
                report.segments.pop();
            }
            if left {
                report.segments.remove(0);
            }
            return Ok(G2Window { first: first.rem_euclid(n as isize) as usize, report, half_width: w });
        }
        // The change falls geometrically along the window, ρ^d at d segments from the edit: the width at
        // which it falls below the tolerance, with one segment to spare (and at least one more).
        let centre = edited.iter().filter_map(|&e| global.iter().position(|&g| g == e)).map(|s| solved.moved[s]);
        let at_edit = *at_edit_first.get_or_insert(centre.fold(0.0, f64::max));
        let last_i = global.len() - 1;
        for (i, &g) in global.iter().enumerate() {
            let is_held = (left && i == 0) || (right && i == last_i);
            if !is_held {
                seed[g] = Some(solved.report.segments[i].weights.clone());
            }
        }
        let predicted = if at_edit > edge_move && edge_move > 0.0 {
            let rate = (edge_move / at_edit).ln() / w as f64;
            ((tolerance / at_edit).ln() / rate).ceil() as usize + 1
        } else {
            2 * w
        };
        w = predicted.clamp(w + 1, 4 * w + 4);
    }
}
