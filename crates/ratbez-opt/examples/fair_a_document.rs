//! Read a ratbez document, fair every curve and surface by its own settings, print what was reached and
//! save the faired document next to it.
//!
//!     cargo run -p ratbez-opt --example fair_a_document -- [IN.json] [OUT.json]
//!
//! Without arguments it fairs the thesis' Fig. 12 curve (`assets/fig12-cubic-four-segments.json`) into the
//! system's temporary folder.

use std::path::PathBuf;

use ratbez_core::document::{read_document, save_atomic};
use ratbez_opt::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let input = args.next().unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/fig12-cubic-four-segments.json")
    });
    let output = args.next().unwrap_or_else(|| std::env::temp_dir().join("ratbez-faired.json"));

    let doc = read_document(&input)?;
    let (faired, report) = doc.fair(&SolveOptions::default())?;
    for curve in &report.curves {
        let before: f64 = curve.segments.iter().map(|r| r.before).sum();
        let after: f64 = curve.segments.iter().map(|r| r.after).sum();
        println!(
            "{}: {} over {} segments, {before:.4} → {after:.4}",
            curve.name,
            curve.criterion.as_str(),
            curve.segments.len()
        );
    }
    for surface in &report.surfaces {
        println!("{}: {} patches", surface.name, surface.patches.len());
    }
    for (at, r) in report.kept() {
        println!("kept its weights: {at} ({})", r.termination);
    }
    save_atomic(&output, &faired.to_json())?;
    println!("written to {}", output.display());
    Ok(())
}
