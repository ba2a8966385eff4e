//! The criterion read-outs of the side panel: each segment's value with unit weights (the "before" of the
//! thesis figures) and with its current weights, both by the library's `energy_curve_with`. Values are kept per
//! segment and recomputed only for segments (or criteria) that changed, so a drag on a long curve
//! recomputes one or two segments, not all of them.

use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{curve_path, FairingSpec, SegmentDoc};
use ratbez_core::ElementPath;
use ratbez_opt::energy_segment_with;

use crate::session::Session;

/// Per-segment criterion values of one curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveReadout {
    pub unit: Vec<f64>,
    pub current: Vec<f64>,
}

type Memo = (SegmentDoc, FairingSpec, Result<[f64; 2], String>);

/// The read-outs, memoised per segment.
#[derive(Debug, Clone, Default)]
pub struct ReadoutCache {
    memo: Vec<Vec<Option<Memo>>>,
}

/// One segment's values: with unit weights, and as it is.
fn segment_values(
    rb: Option<&RationalBezier>,
    si: usize,
    spec: &FairingSpec,
    path: &ElementPath,
) -> Result<[f64; 2], String> {
    let what = path.segment(si);
    let rb = rb.ok_or_else(|| format!("{what}: not a valid segment"))?;
    let unit = RationalBezier::with_interval(rb.points().to_vec(), vec![1.0; rb.points().len()], rb.interval())
        .map_err(|e| e.to_string())?;
    let value = |s: &RationalBezier| energy_segment_with(s, spec, &what).map_err(|e| e.to_string());
    Ok([value(&unit)?, value(rb)?])
}

impl ReadoutCache {
    /// The read-out of curve `i` (`None` when it has no criterion).
    pub fn get(&mut self, session: &Session, i: usize) -> Result<Option<CurveReadout>, String> {
        let doc = session.doc.document();
        let Some(c) = doc.curves.get(i) else { return Ok(None) };
        let Some(spec) = c.fairing.as_ref() else { return Ok(None) };
        let path = curve_path(i, c);
        self.memo.resize_with(doc.curves.len(), Vec::new);
        let memo = &mut self.memo[i];
        memo.resize_with(c.segments.len(), || None);
        let mut out = CurveReadout { unit: Vec::new(), current: Vec::new() };
        for (si, seg) in c.segments.iter().enumerate() {
            let fresh = memo[si].as_ref().is_some_and(|(s, f, _)| s == seg && f == spec);
            if !fresh {
                memo[si] = Some((
                    seg.clone(),
                    spec.clone(),
                    segment_values(session.geometry().segment(i, si), si, spec, &path),
                ));
            }
            let [u, v] = memo[si].as_ref().expect("just set").2.clone()?;
            out.unit.push(u);
            out.current.push(v);
        }
        Ok(Some(out))
    }
}

/// The read-out of curve `i`, computed afresh.
pub fn curve_readout(session: &Session, i: usize) -> Result<Option<CurveReadout>, String> {
    ReadoutCache::default().get(session, i)
}
