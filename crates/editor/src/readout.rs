//! The criterion read-outs of the side panel: each segment's value with unit weights (the "before" of the
//! thesis figures) and with its current weights, both by the library's `energy_curve`.

use ratbez_core::curve::{CompositeCurve, RationalBezier};
use ratbez_core::document::{curve_path, Document};
use ratbez_opt::energy_curve;

/// Per-segment criterion values of one curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveReadout {
    pub unit: Vec<f64>,
    pub current: Vec<f64>,
}

/// The read-out of curve `i` (`None` when it has no criterion).
pub fn curve_readout(doc: &Document, i: usize) -> Result<Option<CurveReadout>, String> {
    let Some(c) = doc.curves.get(i) else { return Ok(None) };
    let Some(spec) = c.fairing.as_ref() else { return Ok(None) };
    let what = curve_path(i, c);
    let composite = c.to_composite(&what).map_err(|e| e.to_string())?;
    let unit = CompositeCurve::named(
        composite
            .segments()
            .iter()
            .map(|s| RationalBezier::with_interval(s.points().to_vec(), vec![1.0; s.points().len()], s.interval()))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?,
        composite.is_closed(),
        &what,
    )
    .map_err(|e| e.to_string())?;
    Ok(Some(CurveReadout {
        unit: energy_curve(&unit, spec, &what).map_err(|e| e.to_string())?,
        current: energy_curve(&composite, spec, &what).map_err(|e| e.to_string())?,
    }))
}

/// [`curve_readout`] computed once per document revision and curve.
#[derive(Debug, Clone, Default)]
pub struct ReadoutCache {
    key: Option<(u64, usize)>,
    value: Option<Result<Option<CurveReadout>, String>>,
}

impl ReadoutCache {
    pub fn get(&mut self, doc: &Document, revision: u64, curve: usize) -> &Result<Option<CurveReadout>, String> {
        if self.key != Some((revision, curve)) || self.value.is_none() {
            self.key = Some((revision, curve));
            self.value = Some(curve_readout(doc, curve));
        }
        self.value.as_ref().expect("just set")
    }
}
