//! A quarter circle as a rational quadratic (weights 1, √2/2, 1): its curvature is 1 everywhere, its
//! arclength π/2, and its standard form (end weights 1, Bonneau 1993, Prop. 3.2) is itself.
//!
//!     cargo run -p ratbez-core --example curvature_of_a_circle

use ratbez_core::curve::{ParamCurve, RationalBezier};
use ratbez_core::DVec3;

fn main() -> Result<(), ratbez_core::CoreError> {
    let arc = RationalBezier::new(
        vec![DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
        vec![1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0],
    )?;
    println!("   t   point                 curvature   torsion");
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let x = arc.eval(t);
        println!("{t:.2}  ({:.6}, {:.6})  {:.12}  {}", x.x, x.y, arc.curvature(t), arc.torsion(t));
    }
    let (length, error) = arc.arclength(1e-12);
    println!("arclength {length:.15} (π/2 = {:.15}, error bound {error:.1e})", std::f64::consts::FRAC_PI_2);
    let (standard, _) = arc.standard_form()?;
    println!("standard-form weights {:?}", standard.weights());
    Ok(())
}
