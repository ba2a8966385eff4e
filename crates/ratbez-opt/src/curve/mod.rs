//! Curve criteria: the closed-form bending optimum of chapter 2 and the stiffness / integral criteria of
//! chapter 3 (and beyond) as functions of a segment's free weights.

mod bending;
mod criterion_eval;
mod end_stiffness;
mod g2;
mod segment_criterion;
mod vector_jet;

pub use bending::{bending_energy_at_ends, bending_energy_sum, fair_bending, fair_bending_each, BendingSegment};
pub use g2::{
    fair_curve_g2, g2_reachability, make_g2, refair_curve_g2, refair_curve_g2_within, refair_segments_g2_within,
    CurveReport, G2Window, JointReport, WINDOW_TOLERANCE,
};
pub use segment_criterion::{Density, SegmentCriterion};
