//! # ratbez-exchange
//!
//! CAD interchange for ratbez documents: STEP, IGES, DXF and SVG, read and written. Every B-spline is
//! split exactly into rational Bézier segments (one per knot span, the span as the segment's interval);
//! every composite curve is written as one rational B-spline with C0 joints at the segment intervals
//! ([`nurbs`] holds the conversions and their derivations). What a file holds that ratbez cannot represent
//! exactly is named in the import report's `skipped` list, never dropped silently.

#![warn(missing_docs)]

mod build;
pub mod dxf;
mod error;
mod export;
pub mod iges;
pub mod nurbs;
mod pcurve;
mod pieces;
pub mod step;
pub mod svg;

use std::path::Path;

pub use build::{imported_curve_fairing, imported_surface_fairing, ImportReport, Skipped};
pub use error::{ExchangeError, Result};
pub use export::{curve_nurbs, document_surface_nurbs, surface_nurbs};
use ratbez_core::document::Document;

/// The interchange formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// ISO 10303-21 (AP214).
    Step,
    /// IGES 5.3, fixed format.
    Iges,
    /// AutoCAD DXF (R2000 written; ASCII or binary read).
    Dxf,
    /// SVG 1.1 paths and shapes.
    Svg,
}

impl Format {
    /// The format a file name's extension names (case-insensitive).
    pub fn from_path(path: &Path) -> Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("step" | "stp") => Ok(Format::Step),
            Some("igs" | "iges") => Ok(Format::Iges),
            Some("dxf") => Ok(Format::Dxf),
            Some("svg") => Ok(Format::Svg),
            _ => Err(ExchangeError::UnknownFormat { path: path.display().to_string() }),
        }
    }

    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Format::Step => "STEP",
            Format::Iges => "IGES",
            Format::Dxf => "DXF",
            Format::Svg => "SVG",
        }
    }
}

/// Read a file's bytes into a validated document and the report of what was read and skipped.
pub fn import(bytes: &[u8], format: Format) -> Result<(Document, ImportReport)> {
    match format {
        Format::Step => step::read_step(bytes),
        Format::Iges => iges::read_iges(bytes),
        Format::Dxf => dxf::read_dxf(bytes),
        Format::Svg => svg::read_svg(bytes),
    }
}

/// A written file and what of the document it could not hold.
#[derive(Debug, Clone, PartialEq)]
pub struct Exported {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// Elements not written, each with the reason (DXF holds no surfaces).
    pub skipped: Vec<String>,
}

/// Settings of an export.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// SVG: the bound on the distance of the cubics that stand for rational segments SVG cannot hold,
    /// relative to the drawing's size (default [`svg::DEFAULT_RELATIVE_TOLERANCE`]).
    pub tolerance: f64,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions { tolerance: svg::DEFAULT_RELATIVE_TOLERANCE }
    }
}

/// Write a document in `format` with the default options; `file_name` goes into the file's header where
/// the format has one.
pub fn export(doc: &Document, format: Format, file_name: &str) -> Result<Exported> {
    export_with(doc, format, file_name, &ExportOptions::default())
}

/// [`export`] with options.
pub fn export_with(doc: &Document, format: Format, file_name: &str, options: &ExportOptions) -> Result<Exported> {
    if !(options.tolerance > 0.0 && options.tolerance.is_finite()) {
        return Err(ExchangeError::export(
            "the options",
            format!("the tolerance must be a positive number, got {}", options.tolerance),
        ));
    }
    doc.validate()?;
    match format {
        Format::Step => {
            step::write_step(doc, file_name).map(|(s, skipped)| Exported { bytes: s.into_bytes(), skipped })
        }
        Format::Iges => {
            iges::write_iges(doc, file_name).map(|(s, skipped)| Exported { bytes: s.into_bytes(), skipped })
        }
        Format::Dxf => dxf::write_dxf(doc).map(|(s, skipped)| Exported { bytes: s.into_bytes(), skipped }),
        Format::Svg => {
            svg::write_svg(doc, options.tolerance).map(|(s, skipped)| Exported { bytes: s.into_bytes(), skipped })
        }
    }
}
