//! `import` and `export`: CAD files to and from ratbez documents (the formats are ratbez-exchange's).

use std::path::Path;

use ratbez_core::document::{read_document, save_atomic, save_atomic_bytes, FairingSpec, SurfaceFairingSpec};
use ratbez_core::limits::MAX_DOCUMENT_BYTES;
use ratbez_exchange::{export_with, import, ExportOptions, Format};
use serde::Serialize;

use super::{to_json, Failure, Output};

#[derive(Serialize)]
struct SkippedEntry {
    entity: String,
    reason: String,
}

#[derive(Serialize)]
struct ImportSummary {
    input: String,
    format: &'static str,
    output: String,
    /// The file's length unit; coordinates were multiplied by `scale` into millimetres.
    unit: String,
    scale: f64,
    /// STEP: every representation context's length unit, where the contexts are not all in one unit.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    contexts: Vec<ContextEntry>,
    curves: usize,
    /// How many curves are B-splines kept as such (with their own knots and poles).
    bsplines: usize,
    segments: usize,
    surfaces: usize,
    /// How many surfaces are B-spline surfaces kept as such (with their own knots and net).
    bspline_surfaces: usize,
    patches: usize,
    /// How many surfaces are faces bounded by their loops (`trim`), and how many of their edges had no
    /// (u, v) curve in the file (computed by point inversion).
    trimmed_faces: usize,
    computed_pcurves: usize,
    /// The `fairing` every imported curve and surface was given (the user changes it in the document).
    fairing: FairingSet,
    skipped: Vec<SkippedEntry>,
}

#[derive(Serialize)]
struct ContextEntry {
    context: String,
    unit: String,
    scale: f64,
}

#[derive(Serialize)]
struct FairingSet {
    #[serde(skip_serializing_if = "Option::is_none")]
    curves: Option<FairingSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    surfaces: Option<SurfaceFairingSpec>,
}

#[derive(Serialize)]
struct ExportSummary {
    input: String,
    format: &'static str,
    output: String,
    curves: usize,
    surfaces: usize,
    bytes: usize,
    /// Elements the format cannot hold, not written.
    skipped: Vec<String>,
}

/// `ratbez import IN -o OUT.json [--split]`.
pub fn run_import(input: &Path, output: &Path, split: bool) -> Result<Output, Failure> {
    let format = Format::from_path(input)?;
    let name = input.display().to_string();
    let size = std::fs::metadata(input).map_err(|e| Failure::Error(format!("{name}: {e}")))?.len();
    if size > MAX_DOCUMENT_BYTES {
        return Err(Failure::Error(format!(
            "{name}: {size} bytes, more than the {} MiB ratbez reads",
            MAX_DOCUMENT_BYTES >> 20
        )));
    }
    let bytes = std::fs::read(input).map_err(|e| Failure::Error(format!("{name}: {e}")))?;
    let (mut doc, report) = import(&bytes, format).map_err(|e| Failure::Error(format!("{name}: {e}")))?;
    let (bsplines, bspline_surfaces) = if split {
        doc.split_bsplines()?;
        (0, 0)
    } else {
        (report.bsplines, report.bspline_surfaces)
    };
    save_atomic(output, &doc.to_json())?;
    let warnings = report.skipped.iter().map(|s| format!("{name}: skipped {}: {}", s.entity, s.reason)).collect();
    let mixed = report.contexts.iter().any(|c| (&c.unit, c.scale) != (&report.unit, report.scale));
    let summary = ImportSummary {
        input: name,
        format: format.name(),
        output: output.display().to_string(),
        unit: report.unit,
        scale: report.scale,
        contexts: if mixed {
            report
                .contexts
                .into_iter()
                .map(|c| ContextEntry { context: c.context, unit: c.unit, scale: c.scale })
                .collect()
        } else {
            Vec::new()
        },
        curves: report.curves,
        bsplines,
        segments: report.segments,
        surfaces: report.surfaces,
        bspline_surfaces,
        patches: report.patches,
        trimmed_faces: report.trimmed_faces,
        computed_pcurves: report.computed_pcurves,
        fairing: FairingSet { curves: report.curve_fairing, surfaces: report.surface_fairing },
        skipped: report.skipped.into_iter().map(|s| SkippedEntry { entity: s.entity, reason: s.reason }).collect(),
    };
    Ok(Output { stdout: to_json(&summary), warnings })
}

/// `ratbez export DOC -o OUT.{step,stp,igs,iges,dxf,svg} [--tolerance REL]`.
pub fn run_export(input: &Path, output: &Path, tolerance: f64) -> Result<Output, Failure> {
    let format = Format::from_path(output)?;
    let doc = read_document(input)?;
    let file_name = output.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let out = export_with(&doc, format, &file_name, &ExportOptions { tolerance })
        .map_err(|e| Failure::Error(format!("{}: {e}", input.display())))?;
    save_atomic_bytes(output, &out.bytes)?;
    let warnings =
        out.skipped.iter().map(|s| format!("{}: not written to {}: {s}", input.display(), output.display())).collect();
    let summary = ExportSummary {
        input: input.display().to_string(),
        format: format.name(),
        output: output.display().to_string(),
        curves: doc.curves.len(),
        surfaces: doc.surfaces.len(),
        bytes: out.bytes.len(),
        skipped: out.skipped,
    };
    Ok(Output { stdout: to_json(&summary), warnings })
}
