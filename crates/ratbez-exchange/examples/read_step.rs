//! Read a STEP file and list what came in: its unit, each curve's segments and degrees, each surface's
//! patches, and every entity ratbez skipped with the reason.
//!
//!     cargo run -p ratbez-exchange --example read_step -- [IN.step]
//!
//! Without an argument it reads a file OpenCASCADE wrote (`tests/fixtures/occt-shapes.step`).

use std::path::PathBuf;

use ratbez_exchange::{import, Format};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let input = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/occt-shapes.step"));
    let (doc, report) = import(&std::fs::read(&input)?, Format::from_path(&input)?)?;
    println!("{}: {} ({} mm per unit)", input.display(), report.unit, report.scale);
    for c in &doc.curves {
        let degrees: Vec<usize> = c.segments.iter().map(|s| s.points.len() - 1).collect();
        println!(
            "  curve {:?}: {} segments of degree {:?}{}",
            c.name,
            c.segments.len(),
            degrees,
            if c.closed { ", closed" } else { "" }
        );
    }
    for s in &doc.surfaces {
        println!(
            "  surface {:?}: {} patches{}",
            s.name,
            s.patches.len(),
            s.grid.map_or(String::new(), |[r, c]| format!(" in a {r} × {c} grid"))
        );
    }
    for s in &report.skipped {
        println!("  skipped {}: {}", s.entity, s.reason);
    }
    Ok(())
}
