//! The analysis of a curve as `ratbez analyse` prints it and the Python package returns it: per segment the
//! inflections and curvature extrema, per joint the continuity with its numbers.

use serde_json::{json, Value};

use super::{CompositeCurve, JointTolerances, RationalBezier};

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// One segment's inflections (planar segments) and curvature extrema, at local parameters.
pub fn segment_analysis(s: &RationalBezier) -> Value {
    let inflections: Vec<_> =
        s.inflections().iter().map(|f| json!({ "t": f.t, "point": f.point.to_array() })).collect();
    let extrema: Vec<_> = s
        .curvature_extrema()
        .iter()
        .filter(|e| e.curvature.is_finite())
        .map(|e| {
            json!({ "t": e.t, "curvature": e.curvature, "point": e.point.to_array(),
                    "kind": if e.maximum { "maximum" } else { "minimum" } })
        })
        .collect();
    json!({ "inflections": inflections, "curvature_extrema": extrema })
}

/// `planar`, each segment's [`segment_analysis`] and each joint's continuity (default tolerances).
pub fn curve_analysis(c: &CompositeCurve) -> Value {
    let planar = c.segments().iter().all(|s| s.is_planar_xy());
    let segments: Vec<_> = c.segments().iter().map(segment_analysis).collect();
    let joints: Vec<_> = c
        .joints(&JointTolerances::default())
        .iter()
        .map(|j| {
            json!({
                "index": j.index, "knot": j.knot, "position_gap": j.position_gap, "tangent_angle": j.tangent_angle,
                // The jump of the curvature vector κN (so an inflection at the joint counts both sides);
                // `null` where a side's curvature is undefined (X' = 0: coincident control points).
                "curvature": j.curvature.map(finite),
                "curvature_jump": finite(j.curvature_gap * j.curvature[0].max(j.curvature[1])),
                "curvature_jump_relative": finite(j.curvature_gap),
                "g0": j.g0, "g1": j.g1, "g2": j.g2, "c1": j.c1, "c2": j.c2,
            })
        })
        .collect();
    json!({ "planar": planar, "segments": segments, "joints": joints })
}
