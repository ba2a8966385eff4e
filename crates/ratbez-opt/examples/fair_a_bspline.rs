//! Fair the weights of a cubic B-spline of 12 poles (the curve of `assets/bspline-cubic-wave.json`): the
//! knots and poles stay, so the curve stays C2 at every knot, and the criterion falls.
//!
//!     cargo run -p ratbez-opt --example fair_a_bspline

use ratbez_core::bspline::BSplineCurve;
use ratbez_core::document::{CriterionName, FairingSpec};
use ratbez_core::{DVec3, ElementPath};
use ratbez_opt::bspline::fair_bspline;
use ratbez_opt::{OptError, SolveOptions};

fn main() -> Result<(), OptError> {
    let points: Vec<DVec3> = (0..12).map(|i| DVec3::new(i as f64, 1.5 * (1.3 * i as f64).sin(), 0.0)).collect();
    let curve = BSplineCurve::clamped_uniform(3, points, vec![1.0; 12])?;
    let spec = FairingSpec::new(CriterionName::StiffnessIntegral);
    let (faired, report) = fair_bspline(&curve, &spec, &SolveOptions::default(), &ElementPath::element("wave"))?;
    println!(
        "{} ({}): {:.4} → {:.4} in {} iterations",
        report.outcome.as_str(),
        report.termination,
        report.before,
        report.after,
        report.iterations
    );
    println!("weights {:?}", faired.weights());
    for k in faired.interior_continuity() {
        let left = faired.derivatives_in_span(faired.find_span(k.knot - 1e-9), k.knot, 2);
        let right = faired.derivatives_in_span(faired.find_span(k.knot), k.knot, 2);
        println!(
            "knot {:.4} (×{}): C{} — X'' jumps by {:.2e}",
            k.knot,
            k.multiplicity,
            k.order,
            (left[2] - right[2]).length()
        );
    }
    Ok(())
}
