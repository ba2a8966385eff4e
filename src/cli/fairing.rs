//! `ratbez energy FILE` and `ratbez fair FILE [-o OUT]`.

use ratbez_core::ElementPath;
use std::path::Path;

use ratbez_core::document::{
    curve_path, read_document_built, save_atomic_with, surface_path, Built, Continuity, CriterionName, Document,
    FairingSpec, Patch,
};
use ratbez_opt::curve::fair_curve_g2;
use ratbez_opt::surface::{default_spec, energy_surface_each, fair_surface};
use ratbez_opt::{energy_curve_each, fair_curve_observed, FairingReport, Outcome, SolveOptions};
use serde::Serialize;

use super::progress::Progress;
use super::{to_json, to_json_sized, Failure};

/// A curve without a `fairing` object is treated with `stiffness` and its defaults.
fn spec_of(doc: &Document, i: usize) -> FairingSpec {
    doc.curves[i].fairing.clone().unwrap_or_else(|| FairingSpec::new(CriterionName::Stiffness))
}

#[derive(Serialize)]
struct EnergyReport {
    curves: Vec<EnergyCurve>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    surfaces: Vec<EnergySurface>,
}

#[derive(Serialize)]
struct EnergySurface {
    name: String,
    criterion: Vec<&'static str>,
    patches: Vec<EnergySegment>,
    total: f64,
}

/// The criterion names per patch (the surface's, or each patch's default).
fn surface_criteria(doc: &Document, i: usize, patches: &[Patch]) -> Vec<&'static str> {
    patches
        .iter()
        .map(|p| {
            doc.surfaces[i]
                .fairing
                .as_ref()
                .map_or_else(|| default_spec(p).criterion.as_str(), |f| f.criterion.as_str())
        })
        .collect()
}

/// Weights as the document writes them: rows for tensor patches, a list for triangles.
fn weights_json(p: &Patch, flat: &[f64]) -> serde_json::Value {
    match p {
        Patch::Tensor(t) => serde_json::json!(flat.chunks(t.degree().1 + 1).collect::<Vec<_>>()),
        Patch::Triangle(_) => serde_json::json!(flat),
    }
}

#[derive(Serialize)]
struct EnergyCurve {
    name: String,
    criterion: &'static str,
    segments: Vec<EnergySegment>,
    total: f64,
}

/// An element's value, or why the criterion does not apply to it.
#[derive(Serialize)]
struct EnergySegment {
    #[serde(skip_serializing_if = "Option::is_none")]
    value: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
}

impl EnergySegment {
    fn of(v: Result<f64, String>) -> Self {
        match v {
            Ok(value) => EnergySegment { value: Some(value), reason: None },
            Err(reason) => EnergySegment { value: None, reason: Some(format!("nothing to fair: {reason}")) },
        }
    }
}

/// The sum of the values that exist.
fn total(values: &[Result<f64, String>]) -> f64 {
    values.iter().filter_map(|v| v.as_ref().ok()).sum()
}

pub(crate) fn energy(file: &Path) -> Result<String, Failure> {
    let (doc, built) = read_document_built(file)?;
    let mut curves = Vec::new();
    for (i, composite) in built.curves.iter().enumerate() {
        let spec = spec_of(&doc, i);
        let values = energy_curve_each(composite, &spec, &curve_path(i, &doc.curves[i]))?;
        curves.push(EnergyCurve {
            name: doc.curves[i].name.clone(),
            criterion: spec.criterion.as_str(),
            total: total(&values),
            segments: values.into_iter().map(EnergySegment::of).collect(),
        });
    }
    let mut surfaces = Vec::new();
    for (i, s) in built.surfaces.into_iter().enumerate() {
        let path = surface_path(i, &doc.surfaces[i]);
        let values = energy_surface_each(&s, doc.surfaces[i].fairing.as_ref(), &path)?;
        for (k, v) in values.iter().enumerate() {
            if let Ok(v) = v {
                finite(&[*v], "the criterion", &path.patch(k))?;
            }
        }
        surfaces.push(EnergySurface {
            name: doc.surfaces[i].name.clone(),
            criterion: surface_criteria(&doc, i, &s.patches),
            total: total(&values),
            patches: values.into_iter().map(EnergySegment::of).collect(),
        });
    }
    Ok(to_json(&EnergyReport { curves, surfaces }))
}

#[derive(Serialize)]
struct FairReport {
    curves: Vec<FairCurve>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    surfaces: Vec<FairSurface>,
}

#[derive(Serialize)]
struct FairSurface {
    name: String,
    criterion: Vec<&'static str>,
    patches: Vec<serde_json::Value>,
}

/// The report with the weights as the document writes them (rows for tensor patches).
fn patch_json(p: &Patch, r: &FairingReport) -> serde_json::Value {
    let mut v = serde_json::json!(r);
    v["weights"] = weights_json(p, &r.weights);
    v
}

#[derive(Serialize)]
struct FairCurve {
    name: String,
    criterion: &'static str,
    segments: Vec<FairingReport>,
    /// With `continuity: "G2"`: per joint, reachable or why not, curvatures on both sides before and after.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    joints: Vec<serde_json::Value>,
}

fn joint_json(j: &ratbez_opt::curve::JointReport) -> serde_json::Value {
    let mut v = serde_json::json!({
        "index": j.index, "reachable": j.reachable,
        "curvature_before": j.curvature_before, "curvature_after": j.curvature_after,
    });
    if let Some(r) = &j.reason {
        v["reason"] = serde_json::json!(r);
    }
    v
}

/// Every number a report prints must be one: a non-finite value is an error naming the element.
fn finite(values: &[f64], quantity: &str, what: &ElementPath) -> Result<(), Failure> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(Failure::Error(format!(
            "{what}: {quantity} is {v}, not representable in f64 for these points and weights"
        )));
    }
    Ok(())
}

/// Faired weights fit to be written: the reader's own check of an element's weights (finite, positive,
/// within its ratio), as the document is written without validating it again. `what` names the element,
/// built only for an error (this runs for every segment).
fn writable(weights: &[f64], what: impl Fn() -> ElementPath) -> Result<(), Failure> {
    ratbez_core::limits::check_values(&[], weights, |_| what(), |k| what().weight(k))?;
    Ok(())
}

/// An upper estimate of the size of `fair`'s report of `doc`: per segment or patch ~200 bytes of fields and
/// a weight in at most 24 (a quintic's report is ~340 bytes). Only a hint (see [`to_json_sized`]).
fn report_bytes(doc: &Document) -> usize {
    let segments = doc.curves.iter().flat_map(|c| &c.segments).map(|s| 256 + 24 * s.weights.len());
    let patches = doc.surfaces.iter().flat_map(|s| &s.patches).map(|p| 512 + 24 * p.weight_count());
    4096 + segments.sum::<usize>() + patches.sum::<usize>()
}

/// Exit code of `fair` when it ran but some segment did not reach a verified local minimum.
pub const NOT_CONVERGED: u8 = 2;

/// Runs the fairing; returns the report and the names of segments that did not reach a local minimum.
pub(crate) fn fair(
    file: &Path,
    out: Option<&Path>,
    max_iters: u64,
    quiet: bool,
) -> Result<(String, Vec<String>), Failure> {
    let (mut doc, built) = read_document_built(file)?;
    let opts = SolveOptions { max_iters, ..Default::default() };
    let items = doc.curves.iter().map(|c| c.segments.len()).sum::<usize>()
        + doc.surfaces.iter().map(|s| s.patches.len()).sum::<usize>();
    let progress = Progress::new(items, quiet);
    let result = fair_with(&mut doc, &built, &opts, &progress);
    progress.finish();
    let (report, failed) = result?;
    // Only verified minima were written into `doc`, each checked as the reader checks weights; the others keep
    // the weights they had. Everything else is as `read_document` validated it, so the document is not
    // validated a second time (at 10⁵ segments that was ~0.15 s of a ~2.2 s run). The report and the document
    // are written on two threads where the pool has them: each is a serial pass of similar length (at 10⁵
    // segments ~0.1 s), and one after the other they were a third of the `--jobs 2` run. The document goes
    // to its file as it is serialised, the report into a string sized for it.
    let faired = report;
    let (report, saved) = rayon::join(
        || to_json_sized(&faired, report_bytes(&doc)),
        || out.map(|out| save_atomic_with(out, |w| doc.write_json(w))),
    );
    saved.transpose()?;
    discard((doc, built, faired), items >= LARGE);
    Ok((report, failed))
}

/// Items (segments and patches) from which a run's structures are freed off its critical path.
const LARGE: usize = 4096;

/// Drop `value`, on a thread of its own when it is `large`: the process exits once the report is printed, and
/// freeing 10⁵ segments' documents, curves and reports (~10⁶ allocations) took 40-80 ms of `ratbez fair`,
/// 5-10 % of a `--jobs 2` run, after the work was done. Where the process goes on (tests), the thread frees
/// them.
fn discard<T: Send + 'static>(value: T, large: bool) {
    if large {
        // Where no thread can be started the closure, and `value` with it, is dropped here.
        let _ = std::thread::Builder::new().name("ratbez-free".into()).spawn(move || drop(value));
    }
}

/// The fairing of every curve and surface of `doc`, writing verified minima into it.
/// `built` is what reading `doc` built of it.
fn fair_with(
    doc: &mut Document,
    built: &Built,
    opts: &SolveOptions,
    progress: &Progress,
) -> Result<(FairReport, Vec<String>), Failure> {
    let mut curves = Vec::new();
    let mut failed = Vec::new();
    for (i, composite) in built.curves.iter().enumerate() {
        let spec = spec_of(doc, i);
        let path = curve_path(i, &doc.curves[i]);
        let (reports, joints) = if spec.continuity() == Continuity::G2 {
            let r = fair_curve_g2(composite, &spec, opts, &path)?;
            progress.inc(r.segments.len());
            for j in &r.joints {
                finite(&[j.curvature_before[0], j.curvature_before[1]], "a joint curvature", &path)?;
                finite(&[j.curvature_after[0], j.curvature_after[1]], "a joint curvature", &path)?;
            }
            (r.segments, r.joints.iter().map(joint_json).collect())
        } else {
            (fair_curve_observed(composite, &spec, opts, &path, &|k| progress.inc(k))?, Vec::new())
        };
        let mut segments = Vec::with_capacity(reports.len());
        for (j, r) in reports.into_iter().enumerate() {
            // One truth: the report's weights and `after` are what is written (a G2 solve's unverified iterate
            // is not).
            let r = r.written_or_kept(&doc.curves[i].segments[j].weights);
            if r.is_verified_minimum() {
                writable(&r.weights, || path.segment(j))?;
                doc.curves[i].segments[j].weights.clone_from(&r.weights);
            } else {
                failed.push(format!("{} ({}: {})", path.segment(j), r.outcome.as_str(), r.termination));
            }
            segments.push(r);
        }
        curves.push(FairCurve {
            name: doc.curves[i].name.clone(),
            criterion: spec.criterion.as_str(),
            segments,
            joints,
        });
    }
    let mut surfaces = Vec::new();
    for (i, s) in built.surfaces.iter().enumerate() {
        let path = surface_path(i, &doc.surfaces[i]);
        let reports = fair_surface(s, doc.surfaces[i].fairing.as_ref(), opts, &path)?;
        progress.inc(reports.len());
        let mut patches = Vec::new();
        for (k, (p, r)) in s.patches.iter().zip(reports).enumerate() {
            let at = path.patch(k);
            // One truth, as for curves (a twist corner that had no closed form leaves its patch as it was).
            let own = match p {
                Patch::Tensor(t) => t.weights(),
                Patch::Triangle(t) => t.weights(),
            };
            let r = &r.written_or_kept(own);
            // An element left alone may have no value (the report then prints none).
            if r.outcome != Outcome::NothingToFair {
                finite(&[r.before, r.after], "the criterion", &at)?;
            }
            finite(&r.weights, "a faired weight", &at)?;
            for c in &r.corners {
                finite(&[c.before, c.after, c.weight], &format!("corner {:?} of the twist report", c.index), &at)?;
            }
            if r.is_verified_minimum() {
                writable(&r.weights, || at.clone())?;
                doc.surfaces[i].patches[k].set_weights(&r.weights);
            } else {
                failed.push(format!("{at} ({}: {})", r.outcome.as_str(), r.termination));
            }
            patches.push(patch_json(p, r));
        }
        surfaces.push(FairSurface {
            name: doc.surfaces[i].name.clone(),
            criterion: surface_criteria(doc, i, &s.patches),
            patches,
        });
    }
    Ok((FairReport { curves, surfaces }, failed))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `fair` writes passes the checks the reader applies to weights, and a weight it would refuse is
    /// an error naming the element.
    #[test]
    fn faired_weights_are_checked_as_the_reader_checks_them() {
        let at = ElementPath::element("segment");
        assert!(writable(&[1.0, 0.7, 1e-250, 1.0], || at.clone()).is_ok());
        for bad in [vec![1.0, 0.0], vec![1.0, -2.0], vec![1.0, f64::NAN], vec![1.0, f64::INFINITY], vec![1e-160, 1e160]]
        {
            match writable(&bad, || at.clone()) {
                Err(Failure::Error(m)) => assert!(m.contains("segment") && m.contains("weight"), "{bad:?}: {m}"),
                other => panic!("{bad:?}: accepted or not an error message: {}", other.is_ok()),
            }
        }
    }
}
