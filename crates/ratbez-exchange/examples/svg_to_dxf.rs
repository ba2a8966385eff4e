//! Convert an SVG drawing's paths to DXF splines: every cubic and quadratic exactly, arcs as exact rational
//! quadratics, with what was skipped and why.
//!
//!     cargo run -p ratbez-exchange --example svg_to_dxf -- [IN.svg] [OUT.dxf]
//!
//! Without arguments it converts the Inkscape-style fixture into the system's temporary folder.

use std::path::PathBuf;

use ratbez_exchange::{export, import, Format};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let input = args
        .next()
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/inkscape-style.svg"));
    let output = args.next().unwrap_or_else(|| std::env::temp_dir().join("ratbez-drawing.dxf"));

    let (doc, report) = import(&std::fs::read(&input)?, Format::Svg)?;
    println!("{}: {} curves of {} segments ({})", input.display(), report.curves, report.segments, report.unit);
    for s in &report.skipped {
        println!("  skipped {}: {}", s.entity, s.reason);
    }
    let name = output.file_name().and_then(|n| n.to_str()).unwrap_or("drawing.dxf");
    let dxf = export(&doc, Format::Dxf, name)?;
    std::fs::write(&output, &dxf.bytes)?;
    println!("written {} bytes to {}", dxf.bytes.len(), output.display());
    Ok(())
}
