//! The editor's warm re-fair on a kept criterion, 1,000 times, for instruction counts that do not drift with
//! the machine: `valgrind --tool=callgrind target/release/examples/warm_refair_counts` (divide by 1,000).
//! `bounded` as the first argument solves within the default weight bounds [0.1, 10] (inactive here).

use ratbez_core::curve::RationalBezier;
use ratbez_core::document::{CriterionName, FairingSpec};
use ratbez_core::{DVec3, ElementPath};
use ratbez_opt::curve::SegmentCriterion;
use ratbez_opt::objective::Objective;
use ratbez_opt::{fair_segment_with, minimise_from, EndFactors, SolveOptions, Stiffness, WeightBounds};

fn main() {
    let arch: Vec<DVec3> = [(-4.0, 1.0), (-4.0, 3.0), (-1.5, 4.0), (1.5, 4.0), (4.0, 3.0), (4.0, 1.0)]
        .iter()
        .map(|&(x, y)| DVec3::new(x, y, 0.0))
        .collect();
    let what = ElementPath::element("s");
    let quintic = RationalBezier::polynomial(arch.clone()).expect("a quintic");
    let spec = FairingSpec::new(CriterionName::Stiffness);
    let faired = fair_segment_with(&quintic, &spec, &SolveOptions::default(), &what).expect("faired");
    let mut moved = arch;
    moved[2] += DVec3::new(0.05, 0.08, 0.0);
    let seg = RationalBezier::new(moved.clone(), faired.weights.clone()).expect("a segment");
    let mut crit =
        SegmentCriterion::stiffness_at_ends(&seg, Stiffness { alpha: 0.8, beta: 0.2 }, EndFactors::EQUAL, &[], &what)
            .expect("a criterion");
    let x_prev = crit.start();
    let bounds =
        std::env::args().nth(1).is_some_and(|a| a == "bounded").then(|| WeightBounds::try_new(0.1, 10.0).unwrap());
    let budget = SolveOptions { max_iters: 8, bounds, ..Default::default() };
    let mut total = 0.0;
    for _ in 0..1000 {
        crit.set_points(std::hint::black_box(&moved)).expect("points");
        total += minimise_from(&crit, &x_prev, &budget).expect("solved").after;
    }
    println!("{total}");
}
