//! Split a rational cubic at t = 0.3 (de Casteljau in homogeneous coordinates) and raise its degree: the
//! pieces and the quartic trace the same points as the original.
//!
//!     cargo run -p ratbez-core --example split_and_elevate

use ratbez_core::curve::{ParamCurve, RationalBezier};
use ratbez_core::DVec3;

fn main() -> Result<(), ratbez_core::CoreError> {
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let cubic = RationalBezier::new(
        vec![p(0.0, 0.0, 0.0), p(1.0, 2.0, 0.5), p(3.0, 2.0, -0.5), p(4.0, 0.0, 0.0)],
        vec![1.0, 2.0, 0.5, 1.0],
    )?;
    let (left, right) = cubic.subdivide(0.3)?;
    let quartic = cubic.elevate()?;
    println!("left  points {:?}\n      weights {:?}", left.points(), left.weights());
    println!("right points {:?}\n      weights {:?}", right.points(), right.weights());
    println!("quartic weights {:?}", quartic.weights());
    let mut worst: f64 = 0.0;
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        let split = if t <= 0.3 { left.eval(t / 0.3) } else { right.eval((t - 0.3) / 0.7) };
        worst = worst.max(split.distance(cubic.eval(t))).max(quartic.eval(t).distance(cubic.eval(t)));
    }
    println!("largest distance from the cubic over 11 samples: {worst:.1e}");
    assert!(worst < 1e-12);
    Ok(())
}
