//! `ratbez analyse FILE`: inflection points of planar segments and the continuity at every joint, with
//! numbers; for surfaces laid out as grids, the G1 report across every shared boundary.

use std::path::Path;

use ratbez_core::curve::JointTolerances;
use ratbez_core::document::read_document;
use serde_json::json;

use super::{to_json, Failure};

/// Samples per shared boundary for the surface G1 report, and its angle tolerance (radians).
const BOUNDARY_SAMPLES: usize = 17;
const BOUNDARY_ANGLE: f64 = 1e-7;

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

pub(crate) fn run(file: &Path) -> Result<String, Failure> {
    let doc = read_document(file)?;
    let tol = JointTolerances::default();
    let mut curves = Vec::new();
    for i in 0..doc.curves.len() {
        let c = doc.composite(i)?;
        let planar = c.segments().iter().all(|s| s.is_planar_xy());
        let segments: Vec<_> = c
            .segments()
            .iter()
            .map(|s| {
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
            })
            .collect();
        let joints: Vec<_> = c
            .joints(&tol)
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
        curves.push(json!({ "name": doc.curves[i].name, "planar": planar, "segments": segments, "joints": joints }));
    }
    let mut surfaces = Vec::new();
    for i in 0..doc.surfaces.len() {
        let s = doc.surface(i)?;
        let boundaries: Vec<_> = s.grid.as_ref().map_or_else(Vec::new, |g| {
            g.boundary_report(BOUNDARY_SAMPLES, BOUNDARY_ANGLE)
                .iter()
                .map(|b| {
                    let mut v = json!({ "between": b.between, "position_gap": b.position_gap,
                                        "normal_angle": b.normal_angle, "g0": b.g0, "g1": b.g1 });
                    // Left out where the derivatives along the boundary are degenerate (never printed as null).
                    if b.curvature_jump.is_finite() {
                        v["normal_curvature_jump"] = json!(b.curvature_jump);
                    }
                    v
                })
                .collect()
        });
        surfaces.push(json!({ "name": doc.surfaces[i].name, "boundaries": boundaries }));
    }
    let mut out = json!({ "curves": curves });
    if !surfaces.is_empty() {
        out["surfaces"] = json!(surfaces);
    }
    Ok(to_json(&out))
}
