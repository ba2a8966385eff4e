//! `ratbez energy FILE` and `ratbez fair FILE [-o OUT]`.

use std::path::Path;

use ratbez_core::document::{curve_path, read_document, save_atomic, CriterionName, Document, FairingSpec};
use ratbez_opt::{energy_curve, fair_curve, SolveOptions};
use serde::Serialize;

use super::{to_json, Failure};

/// A curve without a `fairing` object is treated with `stiffness` and its defaults.
fn spec_of(doc: &Document, i: usize) -> FairingSpec {
    doc.curves[i].fairing.clone().unwrap_or_else(|| FairingSpec::new(CriterionName::Stiffness))
}

#[derive(Serialize)]
struct EnergyReport {
    curves: Vec<EnergyCurve>,
}

#[derive(Serialize)]
struct EnergyCurve {
    name: String,
    criterion: &'static str,
    segments: Vec<EnergySegment>,
    total: f64,
}

#[derive(Serialize)]
struct EnergySegment {
    value: f64,
}

pub(crate) fn energy(file: &Path) -> Result<String, Failure> {
    let doc = read_document(file)?;
    let mut curves = Vec::new();
    for i in 0..doc.curves.len() {
        let spec = spec_of(&doc, i);
        let values = energy_curve(&doc.composite(i)?, &spec, &curve_path(i, &doc.curves[i]))?;
        curves.push(EnergyCurve {
            name: doc.curves[i].name.clone(),
            criterion: spec.criterion.as_str(),
            total: values.iter().sum(),
            segments: values.into_iter().map(|value| EnergySegment { value }).collect(),
        });
    }
    Ok(to_json(&EnergyReport { curves }))
}

#[derive(Serialize)]
struct FairReport {
    curves: Vec<FairCurve>,
}

#[derive(Serialize)]
struct FairCurve {
    name: String,
    criterion: &'static str,
    segments: Vec<FairSegment>,
}

#[derive(Serialize)]
struct FairSegment {
    before: f64,
    after: f64,
    iterations: u64,
    converged: bool,
    local_minimum: bool,
    weights: Vec<f64>,
    termination: String,
}

/// Exit code of `fair` when it ran but some segment did not reach a verified local minimum.
pub const NOT_CONVERGED: u8 = 2;

/// Runs the fairing; returns the report and the names of segments that did not reach a local minimum.
pub(crate) fn fair(file: &Path, out: Option<&Path>, max_iters: u64) -> Result<(String, Vec<String>), Failure> {
    let mut doc = read_document(file)?;
    let opts = SolveOptions { max_iters, ..Default::default() };
    let mut curves = Vec::new();
    let mut failed = Vec::new();
    for i in 0..doc.curves.len() {
        let spec = spec_of(&doc, i);
        let path = curve_path(i, &doc.curves[i]);
        let reports = fair_curve(&doc.composite(i)?, &spec, &opts, &path)?;
        let mut segments = Vec::new();
        for (j, r) in reports.into_iter().enumerate() {
            if r.converged && r.local_minimum {
                doc.curves[i].segments[j].weights = r.weights.clone();
            } else {
                failed.push(format!(
                    "{path}.segments[{j}] ({}{})",
                    r.termination,
                    if r.local_minimum { "" } else { ", Hessian not positive definite" }
                ));
            }
            segments.push(FairSegment {
                before: r.before,
                after: r.after,
                iterations: r.iterations,
                converged: r.converged,
                local_minimum: r.local_minimum,
                weights: r.weights,
                termination: r.termination,
            });
        }
        curves.push(FairCurve { name: doc.curves[i].name.clone(), criterion: spec.criterion.as_str(), segments });
    }
    if let Some(out) = out {
        // Only verified minima were written into `doc`; the others keep the weights they had.
        doc.validate()?;
        save_atomic(out, &doc.to_json())?;
    }
    Ok((to_json(&FairReport { curves }), failed))
}
