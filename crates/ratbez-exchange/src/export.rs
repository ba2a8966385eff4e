//! The document's elements as the B-spline geometry every format writes.

use ratbez_core::document::{Document, Patch, Surface};

use crate::error::{ExchangeError, Result};
use crate::nurbs::{triangle_as_tensor, NurbsCurve, NurbsSurface, PatchLayout};

/// Curve `i` of `doc` as one rational B-spline: a `bspline` curve as it is (the same knots and poles it
/// was read with), segments joined by [`NurbsCurve::from_segments`].
pub fn curve_nurbs(doc: &Document, i: usize) -> Result<NurbsCurve> {
    let path = ratbez_core::document::curve_path(i, &doc.curves[i]);
    if let Some(b) = doc.curves[i].to_bspline(&path)? {
        return Ok(NurbsCurve {
            degree: b.degree(),
            knots: b.knots().to_vec(),
            poles: b.points().to_vec(),
            weights: b.weights().to_vec(),
        });
    }
    let c = doc.composite(i)?;
    NurbsCurve::from_segments(c.segments()).map_err(|e| match e {
        ExchangeError::Export { reason, .. } => {
            ExchangeError::export(format!("curve {i} {:?}", doc.curves[i].name), reason)
        }
        e => e,
    })
}

/// Surface `i` of `doc` as B-spline surfaces: a `bspline` surface as it is (the knots and net it was read
/// with), otherwise as [`surface_nurbs`] writes its patches.
pub fn document_surface_nurbs(doc: &Document, i: usize) -> Result<Vec<(NurbsSurface, bool)>> {
    let s = &doc.surfaces[i];
    if let Some(b) = s.to_bspline(&ratbez_core::document::surface_path(i, s))? {
        let nv = b.counts()[1];
        let rows = |v: &[glam::DVec3]| v.chunks(nv).map(<[glam::DVec3]>::to_vec).collect();
        let n = NurbsSurface {
            degree: b.degree(),
            knots_u: b.knots()[0].clone(),
            knots_v: b.knots()[1].clone(),
            poles: rows(b.points()),
            weights: b.weights().chunks(nv).map(<[f64]>::to_vec).collect(),
        };
        return Ok(vec![(n, true)]);
    }
    surface_nurbs(&doc.surface(i)?, &s.name)
}

/// A surface as B-spline surfaces: a grid whose degrees and shared weights agree as one surface (the flag
/// is true), otherwise one surface per patch; a triangular patch as its exact degenerate tensor patch.
pub fn surface_nurbs(s: &Surface, name: &str) -> Result<Vec<(NurbsSurface, bool)>> {
    if let Some(g) = &s.grid {
        let layout = PatchLayout { rows: g.rows(), cols: g.cols(), patches: g.patches().to_vec() };
        if let Some(one) = NurbsSurface::from_grid(&layout) {
            return Ok(vec![(one, true)]);
        }
    }
    let whole = s.patches.len() == 1;
    s.patches
        .iter()
        .map(|p| {
            let t = match p {
                Patch::Tensor(t) => t.clone(),
                Patch::Triangle(t) => triangle_as_tensor(t)
                    .map_err(|e| ExchangeError::export(format!("surface {name:?}"), e.to_string()))?,
            };
            Ok((NurbsSurface::from_patch(&t), whole))
        })
        .collect()
}
