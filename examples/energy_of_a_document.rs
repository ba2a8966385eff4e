//! Each criterion's value on every element of a document with its current weights, and after fairing: what
//! `ratbez energy` and `ratbez fair` print, through the library.
//!
//!     cargo run --example energy_of_a_document -- [IN.json]

use std::path::PathBuf;

use ratbez::geom::document::read_document;
use ratbez::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let input = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/fig20-biquintic-2x2.json"));
    let doc = read_document(&input)?;
    let (faired, _) = doc.fair(&SolveOptions::default())?;
    let (now, then) = (doc.energy()?, faired.energy()?);
    for (c, after) in now.curves.iter().zip(&then.curves) {
        println!("curve {:?} ({}):", c.name, c.criterion.as_str());
        for (k, (v, a)) in c.values.iter().zip(&after.values).enumerate() {
            match (v, a) {
                (Ok(v), Ok(a)) => println!("  segment {k}: {v:.6} → {a:.6}"),
                (Err(why), _) | (_, Err(why)) => println!("  segment {k}: {why}"),
            }
        }
    }
    for (s, after) in now.surfaces.iter().zip(&then.surfaces) {
        println!("surface {:?}:", s.name);
        for (k, (v, a)) in s.values.iter().zip(&after.values).enumerate() {
            match (v, a) {
                (Ok(v), Ok(a)) => println!("  patch {k} ({}): {v:.6} → {a:.6}", s.criteria[k].as_str()),
                (Err(why), _) | (_, Err(why)) => println!("  patch {k}: {why}"),
            }
        }
    }
    Ok(())
}
