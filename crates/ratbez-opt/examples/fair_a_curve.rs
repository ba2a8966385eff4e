//! Build a composite curve of two cubics, fair its weights with the stiffness criterion, and print the
//! curvature comb of the result (the offset points X + s·κ·N a plot would draw).
//!
//!     cargo run -p ratbez-opt --example fair_a_curve

use ratbez_opt::prelude::*;

fn main() -> Result<(), OptError> {
    let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
    let first =
        RationalBezier::new(vec![p(0.0, 0.0), p(1.0, 1.5), p(2.0, 1.5), p(3.0, 0.5)], vec![1.0, 2.0, 0.5, 1.0])?;
    let second = RationalBezier::with_interval(
        vec![p(3.0, 0.5), p(4.0, -0.5), p(5.0, 0.0), p(6.0, 1.0)],
        vec![1.0, 0.6, 1.8, 1.0],
        [1.0, 2.0],
    )?;
    let curve = CompositeCurve::new(vec![first, second], false)?;

    let (faired, report) = fair_curve(&curve, Criterion::stiffness())?;
    for (i, (segment, r)) in faired.segments().iter().zip(&report.segments).enumerate() {
        println!("segment {i}: {} ({}), criterion {:.4} → {:.4}", r.outcome.as_str(), r.termination, r.before, r.after);
        println!("  weights {:?}", segment.weights());
    }

    // The comb: at each sample the point, and the point moved along the normal by the scaled curvature.
    let scale = 0.5;
    println!("comb (t, x, y, tooth x, tooth y):");
    for segment in faired.segments() {
        for k in 0..=8 {
            let t = k as f64 / 8.0;
            let f = segment.frame(t);
            let tooth = f.point + scale * f.curvature * f.normal;
            println!("  {t:.3} {:8.4} {:8.4} {:8.4} {:8.4}", f.point.x, f.point.y, tooth.x, tooth.y);
        }
    }
    Ok(())
}
