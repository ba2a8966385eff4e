//! `ratbez energy FILE` and `ratbez fair FILE [-o OUT]`: the library's document fairing
//! ([`ratbez_opt::document`]), printed as JSON.

use std::path::Path;

use ratbez_core::document::{read_document_built, save_atomic_with, Document, Patch, Surface};
use ratbez_opt::curve::JointReport;
use ratbez_opt::document::{energy_document, fair_document, DocumentReport};
use ratbez_opt::{FairingReport, SolveOptions};
use serde::Serialize;

use super::progress::Progress;
use super::{to_json, to_json_sized, Failure};

#[derive(Serialize)]
struct EnergyReport {
    curves: Vec<EnergyElement>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    surfaces: Vec<EnergySurface>,
}

#[derive(Serialize)]
struct EnergyElement {
    name: String,
    criterion: &'static str,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    segments: Vec<EnergySegment>,
    /// A B-spline curve's one value.
    #[serde(skip_serializing_if = "Option::is_none")]
    bspline: Option<EnergySegment>,
    total: f64,
}

#[derive(Serialize)]
struct EnergySurface {
    name: String,
    criterion: Vec<&'static str>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    patches: Vec<EnergySegment>,
    /// A B-spline surface's one value.
    #[serde(skip_serializing_if = "Option::is_none")]
    bspline: Option<EnergySegment>,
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
    let energy = energy_document(&doc, &built)?;
    let curves = energy.curves.into_iter().map(|c| {
        let (total, bspline) = (total(&c.values), c.bspline);
        let mut values: Vec<EnergySegment> = c.values.into_iter().map(EnergySegment::of).collect();
        let own = if bspline { values.pop() } else { None };
        EnergyElement { name: c.name, criterion: c.criterion.as_str(), total, segments: values, bspline: own }
    });
    let surfaces = energy.surfaces.into_iter().map(|s| {
        let (total, criterion) = (total(&s.values), s.criteria.iter().map(|c| c.as_str()).collect());
        let mut values: Vec<EnergySegment> = s.values.into_iter().map(EnergySegment::of).collect();
        let own = if s.bspline { values.pop() } else { None };
        EnergySurface { name: s.name, criterion, total, patches: values, bspline: own }
    });
    Ok(to_json(&EnergyReport { curves: curves.collect(), surfaces: surfaces.collect() }))
}

#[derive(Serialize)]
struct FairReport<'a> {
    curves: Vec<FairCurve<'a>>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    surfaces: Vec<FairSurface<'a>>,
}

#[derive(Serialize)]
struct FairCurve<'a> {
    name: &'a str,
    criterion: &'static str,
    #[serde(skip_serializing_if = "<[FairingReport]>::is_empty")]
    segments: &'a [FairingReport],
    /// A B-spline curve's report (all its weights).
    #[serde(skip_serializing_if = "Option::is_none")]
    bspline: Option<&'a FairingReport>,
    /// With `continuity: "G2"`: per joint, reachable or why not, curvatures on both sides before and after.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    joints: Vec<serde_json::Value>,
}

#[derive(Serialize)]
struct FairSurface<'a> {
    name: &'a str,
    criterion: Vec<&'static str>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    patches: Vec<serde_json::Value>,
    /// A B-spline surface's report, its weights in rows as the document writes them.
    #[serde(skip_serializing_if = "Option::is_none")]
    bspline: Option<serde_json::Value>,
}

fn joint_json(j: &JointReport) -> serde_json::Value {
    let mut v = serde_json::json!({
        "index": j.index, "reachable": j.reachable,
        "curvature_before": j.curvature_before, "curvature_after": j.curvature_after,
    });
    if let Some(r) = &j.reason {
        v["reason"] = serde_json::json!(r);
    }
    v
}

/// The report with the weights as the document writes them: rows for tensor patches, a list for triangles.
fn patch_json(p: &Patch, r: &FairingReport) -> serde_json::Value {
    let mut v = serde_json::json!(r);
    if let Patch::Tensor(t) = p {
        v["weights"] = serde_json::json!(r.weights.chunks(t.degree().1 + 1).collect::<Vec<_>>());
    }
    v
}

/// A B-spline surface's report with its weights in rows of the net's `nv` columns.
fn net_json(r: &FairingReport, nv: usize) -> serde_json::Value {
    let mut v = serde_json::json!(r);
    v["weights"] = serde_json::json!(r.weights.chunks(nv.max(1)).collect::<Vec<_>>());
    v
}

/// The JSON form of `report`; `built` are the document's surfaces and `doc` the document, for the shape of
/// their weights.
fn printed<'a>(report: &'a DocumentReport, built: &[Surface], doc: &Document) -> FairReport<'a> {
    let curves = report.curves.iter().map(|c| FairCurve {
        name: &c.name,
        criterion: c.criterion.as_str(),
        segments: &c.segments,
        bspline: c.bspline.as_ref(),
        joints: c.joints.iter().map(joint_json).collect(),
    });
    let columns = |i: usize| doc.surfaces[i].bspline.as_ref().map_or(1, |b| b.points.first().map_or(1, Vec::len));
    let surfaces = report.surfaces.iter().zip(built).enumerate().map(|(i, (s, built))| FairSurface {
        name: &s.name,
        criterion: s.criteria.iter().map(|c| c.as_str()).collect(),
        patches: built.patches.iter().zip(&s.patches).map(|(p, r)| patch_json(p, r)).collect(),
        bspline: s.bspline.as_ref().map(|r| net_json(r, columns(i))),
    });
    FairReport { curves: curves.collect(), surfaces: surfaces.collect() }
}

/// An upper estimate of the size of `fair`'s report of `doc`: per segment or patch ~200 bytes of fields and
/// a weight in at most 24 (a quintic's report is ~340 bytes). Only a hint (see [`to_json_sized`]).
fn report_bytes(doc: &Document) -> usize {
    let segments = doc.curves.iter().flat_map(|c| &c.segments).map(|s| 256 + 24 * s.weights.len());
    let bsplines = doc.curves.iter().flat_map(|c| &c.bspline).map(|b| 256 + 24 * b.weights.len());
    let segments = segments.chain(bsplines);
    let patches = doc.surfaces.iter().flat_map(|s| &s.patches).map(|p| 512 + 24 * p.weight_count());
    let nets =
        doc.surfaces.iter().flat_map(|s| &s.bspline).map(|b| 512 + 24 * b.weights.iter().map(Vec::len).sum::<usize>());
    let patches = patches.chain(nets);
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
    let items = doc.curves.iter().map(|c| c.segments.len() + usize::from(c.bspline.is_some())).sum::<usize>()
        + doc.surfaces.iter().map(|s| s.patches.len() + usize::from(s.bspline.is_some())).sum::<usize>();
    let progress = Progress::new(items, quiet);
    let result = fair_document(&mut doc, &built, &opts, &|k| progress.inc(k));
    progress.finish();
    let faired = result?;
    let failed = faired.kept().map(|(at, r)| format!("{at} ({}: {})", r.outcome.as_str(), r.termination)).collect();
    // Only verified minima were written into `doc`, each checked as the reader checks weights; the others keep
    // the weights they had. Everything else is as `read_document` validated it, so the document is not
    // validated a second time. The report and the document are written on two threads where the pool has
    // them: each is a serial pass of similar length. The document goes to its file as it is serialised, the
    // report into a string sized for it.
    let (report, saved) = rayon::join(
        || to_json_sized(&printed(&faired, &built.surfaces, &doc), report_bytes(&doc)),
        || out.map(|out| save_atomic_with(out, |w| doc.write_json(w))),
    );
    saved.transpose()?;
    discard((doc, built, faired), items >= LARGE);
    Ok((report, failed))
}

/// Items (segments and patches) from which a run's structures are freed off its critical path.
const LARGE: usize = 4096;

/// Drop `value`, on a thread of its own when it is `large`: the process exits once the report is printed, and
/// freeing a large document's curves and reports (~10 allocations a segment) would otherwise come after the
/// work is done. Where the process goes on (tests), the thread frees them.
fn discard<T: Send + 'static>(value: T, large: bool) {
    if large {
        // Where no thread can be started the closure, and `value` with it, is dropped here.
        let _ = std::thread::Builder::new().name("ratbez-free".into()).spawn(move || drop(value));
    }
}
