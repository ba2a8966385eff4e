//! The designer's round trip: import a STEP file, fair every curve's and surface's weights (the import sets
//! `stiffness-integral` and `plate` within the default weight bounds), and export the faired model as STEP.
//!
//!     cargo run --example step_round_trip -- [IN.step] [OUT.step]
//!
//! Without arguments it uses a file OpenCASCADE wrote (`tests/fixtures/occt-shapes.step`) and writes into the
//! system's temporary folder.

use std::path::PathBuf;

use ratbez::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let input = args
        .next()
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/occt-shapes.step"));
    let output = args.next().unwrap_or_else(|| std::env::temp_dir().join("ratbez-faired.step"));

    let (doc, imported) = import(&std::fs::read(&input)?, Format::Step)?;
    println!("read {} curves and {} surfaces ({} skipped)", imported.curves, imported.surfaces, imported.skipped.len());
    let (faired, report) = doc.fair(&SolveOptions::default())?;
    let elements = report.curves.iter().map(|c| c.segments.len()).sum::<usize>()
        + report.surfaces.iter().map(|s| s.patches.len()).sum::<usize>();
    let kept: Vec<_> = report.kept().collect();
    println!("faired {elements} segments and patches; {} kept their weights", kept.len());
    for (at, r) in kept {
        println!("  {at}: {} ({})", r.outcome.as_str(), r.termination);
    }
    let name = output.file_name().and_then(|n| n.to_str()).unwrap_or("faired.step");
    let step = export(&faired, Format::Step, name)?;
    std::fs::write(&output, &step.bytes)?;
    println!("written {} bytes to {}", step.bytes.len(), output.display());
    Ok(())
}
