//! CAD files in the editor: File → Import… opens a STEP, IGES, DXF or SVG file as a new, unsaved document
//! (Save asks where to write its JSON); File → Export… writes the document in one of those formats. The
//! conversions are `ratbez-exchange`'s; nothing here re-implements them.

use std::path::Path;

use ratbez_exchange::{export, import, Format};

use super::{Session, Status};

/// The extensions File → Import… and File → Export… offer.
pub const CAD_EXTENSIONS: &[&str] = &["step", "stp", "igs", "iges", "dxf", "svg"];

/// Whether `p` names a CAD file by its extension (Open and the command line import those).
pub fn is_cad(p: &Path) -> bool {
    p.extension().and_then(|e| e.to_str()).is_some_and(|e| CAD_EXTENSIONS.iter().any(|x| x.eq_ignore_ascii_case(e)))
}

impl Session {
    /// Import `p` as a new document (the old one is replaced only on success); the status says what was
    /// read and what was skipped.
    pub fn import(&mut self, p: &Path) -> bool {
        let result = Format::from_path(p)
            .map_err(|e| e.to_string())
            .and_then(|f| super::storage::read(p).map(|b| (f, b)))
            .and_then(|(f, bytes)| import(&bytes, f).map_err(|e| format!("{}: {e}", p.display())));
        match result {
            Ok((doc, report)) => {
                self.replace_with(doc, None);
                self.untitled = Some(format!("{} (imported, not saved as a document yet)", p.display()));
                let set = |name: Option<&str>, bounds: Option<(f64, f64)>| {
                    let within = bounds.map_or(String::new(), |(lo, hi)| format!(" within [{lo}, {hi}]"));
                    name.map(|n| format!("{n}{within}"))
                };
                let curves =
                    report.curve_fairing.as_ref().and_then(|f| set(Some(f.criterion.as_str()), f.weight_bounds()));
                let surfaces =
                    report.surface_fairing.as_ref().and_then(|f| set(Some(f.criterion.as_str()), f.weight_bounds()));
                let fairing: Vec<String> =
                    [curves.map(|c| format!("{c} on every curve")), surfaces.map(|c| format!("{c} on every surface"))]
                        .into_iter()
                        .flatten()
                        .collect();
                let mut msg = format!(
                    "imported {} ({}): {} curves, {} surfaces; fairing set: {} (\"Fair all segments now\" fairs a curve)",
                    p.display(),
                    report.format,
                    report.curves,
                    report.surfaces,
                    if fairing.is_empty() { "none".to_string() } else { fairing.join(", ") }
                );
                if let Some(n) = self.bspline_note.take() {
                    msg += &format!("; {n}");
                }
                if !report.skipped.is_empty() {
                    let names: Vec<String> =
                        report.skipped.iter().map(|s| format!("{} ({})", s.entity, s.reason)).collect();
                    msg += &format!("; skipped {}: {}", names.len(), names.join("; "));
                }
                let warn = !report.skipped.is_empty() || report.bsplines + report.bspline_surfaces > 0;
                self.status = if warn { Status::warn(msg) } else { Status::info(msg) };
                true
            }
            Err(e) => {
                self.status = Status::error(format!("not imported (document unchanged): {e}"));
                false
            }
        }
    }

    /// Export the document to `p` in the format of its extension; the status names what the format could
    /// not hold.
    pub fn export_cad(&mut self, p: &Path) -> bool {
        let result = Format::from_path(p).map_err(|e| e.to_string()).and_then(|f| {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let out = export(self.doc.document(), f, &name).map_err(|e| e.to_string())?;
            super::storage::write(p, &out.bytes)?;
            Ok(out.skipped)
        });
        match result {
            Ok(skipped) if skipped.is_empty() => {
                self.status = Status::info(format!("exported {}", p.display()));
                true
            }
            Ok(skipped) => {
                self.status = Status::warn(format!("exported {}; not written: {}", p.display(), skipped.join("; ")));
                true
            }
            Err(e) => {
                self.status = Status::error(format!("not exported: {e}"));
                false
            }
        }
    }
}
