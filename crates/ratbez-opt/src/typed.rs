//! Fairing with the typed settings ([`Fairing`], [`Criterion`]) and no location: the entry points for a
//! program that holds a segment or a curve rather than a document. Errors name the element as `segment` or
//! `curve.segment[i]`; the `*_with` functions take a location and solve options.

use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::{Continuity, Fairing, FairingSpec};
use ratbez_core::{CoreError, ElementPath};

use crate::curve::{fair_curve_g2, CurveReport};
use crate::error::Result;
use crate::fair::{energy_curve_with, energy_segment_with, fair_curve_with, fair_segment_with};
use crate::report::FairingReport;
use crate::solve::SolveOptions;

/// The document form of `fairing`, checked as a document's settings are, its fixed indices against
/// `segments`.
fn spec_for(fairing: Fairing, segments: &[RationalBezier], what: &ElementPath) -> Result<FairingSpec> {
    let spec = fairing.to_spec(what)?;
    for &k in spec.fixed() {
        if let Some((j, _)) = segments.iter().enumerate().find(|(_, s)| k > s.degree()) {
            let reason = format!("weight index {k} does not exist in segment {j}");
            return Err(CoreError::Invalid { path: what.field("fixed"), reason }.into());
        }
    }
    Ok(spec)
}

/// Fair the weights of one segment: the segment with the weights the report gives (the faired ones, in the
/// criterion's normal form, where a verified minimum was reached; its own otherwise) and the report.
///
/// ```
/// use ratbez_opt::prelude::*;
///
/// let points = vec![DVec3::ZERO, DVec3::new(1.0, 2.0, 0.0), DVec3::new(3.0, 2.0, 0.0), DVec3::new(4.0, 0.0, 0.0)];
/// let segment = RationalBezier::new(points, vec![1.0; 4])?;
/// let (faired, report) = fair_segment(&segment, Criterion::stiffness())?;
/// assert!(report.is_verified_minimum() && report.after <= report.before);
/// assert_eq!(faired.points(), segment.points()); // the points stay, the weights move
/// # Ok::<(), ratbez_opt::OptError>(())
/// ```
pub fn fair_segment(segment: &RationalBezier, fairing: impl Into<Fairing>) -> Result<(RationalBezier, FairingReport)> {
    let what = ElementPath::element("segment");
    let spec = spec_for(fairing.into(), std::slice::from_ref(segment), &what)?;
    let report = fair_segment_with(segment, &spec, &SolveOptions::default(), &what)?;
    let faired = segment.with_weights(report.weights.clone())?;
    Ok((faired, report))
}

/// Fair the weights of every segment of a curve (jointly, for equal curvature at the joints, with
/// [`Fairing::g2`]): the curve with the weights the reports give and the report per segment and joint.
///
/// ```
/// use ratbez_opt::prelude::*;
///
/// let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
/// let first = RationalBezier::new(vec![p(0.0, 0.0), p(1.0, 1.0), p(2.0, 1.0), p(3.0, 0.0)], vec![1.0; 4])?;
/// let second = RationalBezier::with_interval(vec![p(3.0, 0.0), p(4.0, -1.0), p(5.0, -1.0), p(6.0, 0.0)], vec![1.0; 4], [1.0, 2.0])?;
/// let curve = CompositeCurve::new(vec![first, second], false)?;
/// let (faired, report) = fair_curve(&curve, Criterion::stiffness_integral())?;
/// assert_eq!(faired.segments().len(), 2);
/// assert!(report.segments.iter().all(|r| r.is_verified_minimum()));
/// # Ok::<(), ratbez_opt::OptError>(())
/// ```
pub fn fair_curve(curve: &CompositeCurve, fairing: impl Into<Fairing>) -> Result<(CompositeCurve, CurveReport)> {
    let what = ElementPath::element("curve");
    let spec = spec_for(fairing.into(), curve.segments(), &what)?;
    let opts = SolveOptions::default();
    let CurveReport { segments, joints } = if spec.continuity() == Continuity::G2 {
        fair_curve_g2(curve, &spec, &opts, &what)?
    } else {
        CurveReport { segments: fair_curve_with(curve, &spec, &opts, &what)?, joints: Vec::new() }
    };
    let mut faired = curve.clone();
    let mut written = Vec::with_capacity(segments.len());
    for (i, (r, s)) in segments.into_iter().zip(curve.segments()).enumerate() {
        // One truth: what the report says is what the curve has (a G2 solve's unverified iterate is not
        // written).
        let r = r.written_or_kept(s.weights());
        faired.set_weights(i, r.weights.clone())?;
        written.push(r);
    }
    Ok((faired, CurveReport { segments: written, joints }))
}

/// The criterion on one segment with its weights (after the criterion's normalisation).
///
/// ```
/// use ratbez_opt::prelude::*;
///
/// let line = RationalBezier::new(vec![DVec3::ZERO, DVec3::X], vec![1.0, 1.0])?;
/// assert_eq!(energy_segment(&line, Criterion::stiffness())?, 0.0);
/// # Ok::<(), ratbez_opt::OptError>(())
/// ```
pub fn energy_segment(segment: &RationalBezier, fairing: impl Into<Fairing>) -> Result<f64> {
    let what = ElementPath::element("segment");
    energy_segment_with(segment, &spec_for(fairing.into(), std::slice::from_ref(segment), &what)?, &what)
}

/// The criterion on each segment of a curve with its weights.
pub fn energy_curve(curve: &CompositeCurve, fairing: impl Into<Fairing>) -> Result<Vec<f64>> {
    let what = ElementPath::element("curve");
    energy_curve_with(curve, &spec_for(fairing.into(), curve.segments(), &what)?, &what)
}
