//! Build the bicubic patch of the thesis' Fig. 18 (high boundary rows, a lower middle) and fair its weights
//! twice: the minimum-energy twist weights
//! of its corners (Bonneau 1993, ch. 4, a closed form) and the plate criterion at its corners (§5.2).
//!
//!     cargo run -p ratbez-opt --example twist_a_patch

use ratbez_core::document::{Patch, SurfaceCriterionName, SurfaceFairingSpec};
use ratbez_core::ElementPath;
use ratbez_opt::prelude::*;

fn main() -> Result<(), OptError> {
    // Corners at height 0, the rest of the boundary at 1.5, the four inner points at 1.
    let on_boundary = |k: usize| k == 0 || k == 3;
    let height = |i: usize, j: usize| match (on_boundary(i), on_boundary(j)) {
        (true, true) => 0.0,
        (true, false) | (false, true) => 1.5,
        (false, false) => 1.0,
    };
    let points: Vec<Vec<DVec3>> =
        (0..4).map(|i| (0..4).map(|j| DVec3::new(i as f64, j as f64, height(i, j))).collect()).collect();
    let patch = Patch::Tensor(TensorPatch::new(points, vec![vec![1.0; 4]; 4])?);

    for criterion in [SurfaceCriterionName::Twist, SurfaceCriterionName::Plate] {
        let spec = SurfaceFairingSpec::new(criterion);
        let what = ElementPath::element("patch");
        let r = fair_patch(&patch, Some(&spec), [false; 4], &SolveOptions::default(), &what)?;
        println!(
            "{}: {} ({}), criterion {:.4} → {:.4}",
            criterion.as_str(),
            r.outcome.as_str(),
            r.termination,
            r.before,
            r.after
        );
        for row in r.weights.chunks(4) {
            println!("  {}", row.iter().map(|w| format!("{w:.4}")).collect::<Vec<_>>().join("  "));
        }
    }
    Ok(())
}
