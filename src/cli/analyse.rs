//! `ratbez analyse FILE`: inflection points of planar segments and the continuity at every joint, with
//! numbers; for surfaces, their area (over the face's trim where it has one) and, for grids, the G1 report
//! across every shared boundary; for faces that met along an edge of the CAD file, the gap between them there.

use std::path::Path;

use ratbez_core::curve::curve_analysis;
use ratbez_core::document::read_document;
use serde_json::json;

use super::{to_json, Failure};

/// Samples per shared boundary for the surface G1 report, and its angle tolerance (radians).
const BOUNDARY_SAMPLES: usize = 17;
const BOUNDARY_ANGLE: f64 = 1e-7;

pub(crate) fn run(file: &Path) -> Result<String, Failure> {
    let doc = read_document(file)?;
    let mut curves = Vec::new();
    for i in 0..doc.curves.len() {
        let mut c = serde_json::Map::from_iter([("name".to_string(), json!(doc.curves[i].name))]);
        if let serde_json::Value::Object(fields) = curve_analysis(&doc.composite(i)?) {
            c.extend(fields);
        }
        if let Some(b) = &doc.curves[i].bspline {
            knot_continuity(&mut c, b);
        }
        curves.push(serde_json::Value::Object(c));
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
        let mut entry = json!({ "name": doc.surfaces[i].name, "boundaries": boundaries });
        // The face's area: over its trim where it has one.
        if let Some(area) = doc.surfaces[i].area(&ratbez_core::document::surface_path(i, &doc.surfaces[i]))? {
            entry["area"] = json!(area);
            entry["trimmed"] = json!(doc.surfaces[i].trim.is_some());
        }
        surfaces.push(entry);
    }
    let mut out = json!({ "curves": curves });
    if !surfaces.is_empty() {
        out["surfaces"] = json!(surfaces);
    }
    // Faces that met along an edge of the CAD file: how far apart they are along it now.
    let shared: Vec<_> = ratbez_core::document::shared_edges(&doc)?
        .into_iter()
        .map(|e| json!({ "edge": e.edge, "surfaces": e.surfaces, "gap": e.gap }))
        .collect();
    if !shared.is_empty() {
        out["shared_edges"] = json!(shared);
    }
    Ok(to_json(&out))
}

/// A B-spline's joints (its interior knots) with the knot's multiplicity k and the continuity C^(p−k) the
/// knot vector gives whatever the weights: `c1`, `c2` measured beside it should agree.
fn knot_continuity(c: &mut serde_json::Map<String, serde_json::Value>, b: &ratbez_core::document::BSplineDoc) {
    let Some(serde_json::Value::Array(joints)) = c.get_mut("joints") else { return };
    for j in joints {
        let Some(knot) = j["knot"].as_f64() else { continue };
        let k = b.knots.iter().filter(|&&x| x == knot).count();
        j["multiplicity"] = json!(k);
        j["knot_continuity"] = json!(b.degree.saturating_sub(k));
    }
}
